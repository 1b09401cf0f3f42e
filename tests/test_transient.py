"""The transient solver against independent checks.

An implicit reference integrator, energy conservation, time-step convergence, the kernel against
the documented force functions, and the bearings' varying-compliance frequency in the spectrum of a
balanced rotor.
"""

import math

from conftest import REPO
import numpy as np
import pytest
from rotor_vib_node.model.assembly import assemble, load_model
from rotor_vib_node.model.definition import parse_rotor
from rotor_vib_node.model.maneuver import ManeuverState
from rotor_vib_node.solver.newmark import Inputs, NewmarkSolver, SolverSettings
from rotor_vib_node.solver.simulation import Simulation
from rotor_vib_node.solver.system import RotorSystem
from rotors import friswell_5_9_1, small_nonlinear
from scipy.integrate import solve_ivp

RPM = 2 * math.pi / 60


def test_kernel_matches_the_documented_force_functions():
    model = assemble(parse_rotor(small_nonlinear(), 'small'))
    system = RotorSystem(model)
    rng = np.random.default_rng(4)
    for _ in range(20):
        q = (
            rng.normal(size=model.n_dof) * 2.5e-5
        )  # rings inside the damper clearance (no contact penalty)
        v = rng.normal(size=model.n_dof) * 0.05
        cages = rng.uniform(0, 6.3, len(system.angle_ratios()))
        f1, t1 = system.nonlinear(q, v, cages, 3e4)
        # the kernel's tangents (the damper's too, position and velocity) against central
        # differences of the documented forces
        f2, t2 = system.nonlinear_reference(q, v, cages, 3e4)
        np.testing.assert_allclose(f1, f2, rtol=1e-12, atol=1e-12 * np.abs(f2).max())
        np.testing.assert_allclose(t1, t2, rtol=1e-5, atol=1e-5 * np.abs(t2).max())


def test_agrees_with_scipy_lsoda_on_a_small_nonlinear_rotor():
    """The full nonlinear model agrees with scipy's LSODA.

    Hertz bearings, pi-film dampers, unbalance, gyroscopics at 6000 rpm, integrated by scipy's
    LSODA (ODEPACK: stiff BDF / Adams, switching) on the first-order form with the reference force
    functions, against Newmark-NR at 2 us.
    """
    model = assemble(parse_rotor(small_nonlinear(), 'small'))
    speed = 6000 * RPM
    sim = Simulation(model, lambda t: Inputs(speed), 50000.0, 2e-6, engine='reference')
    system = sim.system
    n = model.n_dof
    Minv = np.linalg.inv(system.M)
    D, Kt = system.linear_operators(speed, 0.0, ManeuverState())
    ratios = system.angle_ratios()
    disk_x = 4 * 2

    def rhs(t, y):
        q, v = y[:n], y[n:]
        f, _ = system.nonlinear_reference(q, v, ratios * speed * t, 0.0)
        F = system.external_force(speed, 0.0, speed * t, ManeuverState())
        return np.concatenate([v, Minv @ (F - D @ v - Kt @ q - f)])

    nl = system.nl_dofs

    def jac(t, y):
        q, v = y[:n], y[n:]
        cages = ratios * speed * t
        dq = np.zeros((n, n))
        dv = np.zeros((n, n))
        t0 = system.nonlinear_reference(q, v, cages, 0.0)[1]
        dq[np.ix_(nl, nl)] = t0
        dv[np.ix_(nl, nl)] = system.nonlinear_reference(q, v, cages, 1.0)[1] - t0
        return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ (Kt + dq), -Minv @ (D + dv)]])

    T = 0.015
    ref = solve_ivp(
        rhs,
        (0, T),
        np.zeros(2 * n),
        method='LSODA',
        jac=jac,
        rtol=1e-9,
        atol=1e-13,
        dense_output=True,
        max_step=2e-5,
    )
    assert ref.success
    times, xs = [], []
    for b, d in sim.run(T):
        times.append(d.start_time_s + np.arange(d.n_samples) * d.sample_period_s)
        xs.append(d.xy_m[:, 0, 0])
    t = np.concatenate(times)
    x = np.concatenate(xs)
    x_ref = ref.sol(t)[disk_x]
    peak = np.abs(x_ref).max()
    assert peak > 5e-6  # a real response, with the bearings in and out of contact
    assert np.abs(x - x_ref).max() < 0.01 * peak


def test_energy_is_conserved_by_average_acceleration_on_the_undamped_linear_rotor():
    model = assemble(parse_rotor(friswell_5_9_1(), 'friswell'))
    system = RotorSystem(model)
    assert not np.any(system.C)
    solver = NewmarkSolver(system)
    speed = 3000 * RPM
    st = solver.initial_state(Inputs(speed))
    st.q = np.linalg.solve(
        model.K, np.ones(model.n_dof) * 10.0
    )  # released from a static deflection
    st.a = np.linalg.solve(model.M, -model.K @ st.q)

    def energy(s):
        return 0.5 * s.v @ model.M @ s.v + 0.5 * s.q @ model.K @ s.q

    e0 = energy(st)
    for _ in range(3000):
        st = solver.step(st, 2e-4, lambda t: Inputs(speed))
    # the gyroscopic forces do no work; average acceleration adds or removes none
    assert energy(st) == pytest.approx(e0, rel=1e-9)
    assert np.abs(st.v).max() > 0


def _disk1_history(dt, duration, speed_rpm):
    model = load_model(REPO / 'config' / 'gas_generator.yaml')
    sim = Simulation(model, lambda t: Inputs(speed_rpm * RPM), 25000.0, dt, engine='reference')
    out = np.concatenate([d.xy_m[:, 0, :] for _, d in sim.run(duration)])
    return out, sim


@pytest.mark.parametrize('coarse_dt', [2e-5, 1e-5])
def test_time_step_convergence_at_45000_rpm(coarse_dt):
    """Halving the internal step changes the response by less than 2 % of its peak.

    20 -> 10 us, 10 -> 5 us: the disk-1 response over the first 6 ms of a start at 45000 rpm (both
    bearings and dampers active). 20 us is the real-time engine's step (rotor-vib bench).
    """
    coarse, sim = _disk1_history(coarse_dt, 0.006, 45000.0)
    fine, _ = _disk1_history(coarse_dt / 2, 0.006, 45000.0)
    assert sim.h == pytest.approx(coarse_dt)
    peak = np.abs(fine).max()
    assert peak > 1e-5
    assert np.abs(coarse - fine).max() < 0.02 * peak


def test_varying_compliance_frequency_of_a_balanced_rotor():
    """No unbalance, gravity on, 3000 rpm.

    The only excitation of the (loaded) bearings is the balls passing the load zone, at N_b *
    f_cage of each bearing; the two strongest peaks of the journal's spectrum between 100 Hz and 1
    kHz are those two frequencies.
    """
    from rotor_vib_node.scenario import parse_scenario

    sc = parse_scenario(
        {
            'name': 'vc',
            'rotor': str(REPO / 'config' / 'gas_generator.yaml'),
            'duration_s': 0.25,
            'time_step_s': 2.5e-5,
            'output_sample_rate_hz': 5000.0,
            'speed_profile_rpm': [[0, 3000]],
            'unbalance_scale': 0.0,
            'maneuver': {'gravity': True},
        },
        'vc',
    )
    from rotor_vib_node.offline import build_simulation

    sim = build_simulation(sc)
    ys = np.concatenate([b.journal_xy_m[:, 0, 1] for b, _ in sim.run(sc.duration_s)])
    tail = ys[len(ys) // 2:]
    tail = (tail - tail.mean()) * np.hanning(len(tail))
    spec = np.abs(np.fft.rfft(tail))
    freqs = np.fft.rfftfreq(len(tail), 1 / 5000.0)
    band = np.nonzero((freqs > 100) & (freqs < 1000))[0]
    local_max = [i for i in band if spec[i] >= spec[i - 1] and spec[i] >= spec[i + 1]]
    two = sorted(sorted(local_max, key=lambda i: spec[i])[-2:])
    f_left = 17 * 50.0 * 46 / (46 + 73.7)  # 326.6 Hz
    f_right = (
        18 * 50.0 * 50 / (50 + 73.4)
    )  # 364.7 Hz: the stiffer right support shows at the left too
    assert abs(freqs[two[0]] - f_left) < 10.0 and abs(freqs[two[1]] - f_right) < 10.0, freqs[two]
    assert min(spec[two]) > 10 * np.median(spec[band])
    assert np.mean(ys) < -1e-5  # gravity sits the journal low in the clearance


def test_unbalance_phase_is_the_integral_of_speed_during_a_ramp():
    """During a linear run-up, psi = integral(Omega dt) = Omega0 t + alpha t^2 / 2.

    Not Omega(t) t.
    """
    model = assemble(parse_rotor(small_nonlinear(), 'small'))
    alpha = 2000.0
    sim = Simulation(
        model, lambda t: Inputs(100.0 + alpha * t, alpha), 20000.0, 5e-6, engine='reference'
    )
    batches = [b for b, _ in sim.run(0.01)]
    t = np.concatenate(
        [b.start_time_s + np.arange(b.n_samples) * b.sample_period_s for b in batches]
    )
    psi = np.concatenate([b.shaft_angle_rad for b in batches])
    expected = np.mod(100.0 * t + 0.5 * alpha * t**2, 2 * math.pi)
    diff = np.angle(np.exp(1j * (psi - expected)))
    assert np.abs(diff).max() < 1e-9


def test_failure_is_reported_and_the_state_is_kept():
    from rotor_vib_node.solver.newmark import SolverFailure

    model = assemble(parse_rotor(small_nonlinear(), 'small'))
    solver = NewmarkSolver(
        RotorSystem(model),
        SolverSettings(max_iterations=2, max_halvings=1, rtol=1e-30, qtol=1e-30),
    )
    st = solver.initial_state(Inputs(3000.0))
    before = st.q.copy()
    with pytest.raises(SolverFailure, match='did not converge'):
        solver.step(st, 1e-5, lambda t: Inputs(3000.0))
    np.testing.assert_array_equal(st.q, before)
    assert st.failures == 1 and np.all(np.isfinite(st.q))
