"""The exponential (modal) engine, issue 31: its derivation checked piece by piece, then whole.

The phi functions against quadrature, the load weights' Adams-Moulton limit, the propagator
against the analytic response of a damped oscillator (free and under a ramp load), the split of
the bearings' stiffness (exact: another split gives the same response), the engine against the
Newmark engines on the paper's operating points (orbit metrics within 1 %), and the accuracy
where the sensors look: envelope lines at 1-3 x BPFO against a converged full-order reference.
"""

import math

from conftest import REPO
import numpy as np
import pytest
from rotor_vib_node.accuracy import envelope_study, relative_errors, spall_scenario
from rotor_vib_node.model.assembly import load_model
from rotor_vib_node.solver.modal import (
    load_weights, MODAL_SENSOR_STEP_S, ModalEngine, modes_at_step, phi_functions, prepare_modes,
)
from rotor_vib_node.solver.modalkernel import Modes
from rotor_vib_node.solver.newmark import Inputs
from rotor_vib_node.solver.simulation import Simulation
import scipy.integrate
from test_engine import assert_orbits_agree, CASES, histories

RPM = 2 * math.pi / 60


@pytest.fixture(scope='module')
def paper():
    return load_model(REPO / 'config' / 'gas_generator.yaml')


@pytest.mark.parametrize('x', [1e-7, 0.3 + 0.1j, 2.0j, -3.0 + 4.0j])
def test_moment_weights_integrate_a_load_of_that_mean_and_moment(x):
    """``wa m0 + wb m1 = int_0^h e^(lambda (h - s)) p(s) ds`` for p of mean m0, moment m1.

    By 80-point Gauss-Legendre quadrature: exact for a constant and a linear load; for a
    quadratic, the integral of the linear load with its mean and moment.
    """
    from rotor_vib_node.solver.modal import moment_weights

    h = 2e-5
    lam = x / h
    t, w = np.polynomial.legendre.leggauss(80)
    s = 0.5 * (t + 1.0) * h
    loads = [(lambda s: 3.0 + 0 * s, True), (lambda s: 2.0 - 5.0 * s / h, True),
             (lambda s: (s / h) ** 2, False)]
    for p, linear_load in loads:
        ps = p(s)
        m0 = 0.5 * np.sum(w * ps)
        m1 = 0.5 * np.sum(w * (s / h - 0.5) * ps)
        exact = 0.5 * h * np.sum(w * np.exp(lam * (h - s)) * ps)
        wa, wb = moment_weights(np.array([lam]), h)
        linear = 0.5 * h * np.sum(w * np.exp(lam * (h - s)) * (m0 + 12 * m1 * (s / h - 0.5)))
        assert wa[0] * m0 + wb[0] * m1 == pytest.approx(linear, rel=1e-12, abs=1e-18)
        if linear_load:  # exact
            assert wa[0] * m0 + wb[0] * m1 == pytest.approx(exact, rel=1e-12, abs=1e-18)


@pytest.mark.parametrize('x', [1e-7, 0.2, 0.45 + 0.2j, 0.6j, 3.0j, -2.0 + 5.0j, -40.0])
def test_phi_functions_are_the_integrals_they_stand_for(x):
    """``int_0^1 e^(x (1 - t)) t^j dt = j! phi_(j+1)(x)``, by 80-point Gauss-Legendre quadrature.

    (Exact to rounding for these smooth integrands: a polynomial of degree 159 matches
    ``e^(x (1 - t))`` on [0, 1] far below 1e-16 for ``|x| <= 40``.)
    """
    nodes, weights = np.polynomial.legendre.leggauss(80)
    t, w = 0.5 * (nodes + 1), 0.5 * weights
    got = phi_functions(np.array([x]))
    for j, phi in enumerate(got):
        ref = np.sum(w * np.exp(x * (1 - t)) * t ** j)
        assert abs(phi[0] * math.factorial(j) - ref) <= 1e-12 * abs(ref), (j, x)


def test_load_weights_tend_to_adams_moulton():
    cm, c0, c1 = load_weights(np.array([1e-9 + 1e-9j]), 1.0)
    np.testing.assert_allclose([cm[0], c0[0], c1[0]], [-1 / 12, 8 / 12, 5 / 12], atol=1e-8)


def _oscillator(omega, zeta, h):
    M, K, D = np.eye(1), np.array([[omega ** 2]]), np.array([[2 * zeta * omega]])
    return M, K, D, prepare_modes(M, D, K, h, np.array([0]), np.eye(1), np.eye(1), np.zeros(0))


def _modal(modes, q0, v0):
    W_q, W_v = modes.Wq, modes.Wv
    return W_q @ q0 + W_v @ v0


def test_the_propagator_is_exact_for_a_free_damped_oscillator():
    """One step of omega h = 3 (Newmark's period error there: 30 %) lands on the solution."""
    omega, zeta, h = 2 * math.pi * 1000, 0.02, 3.0 / (2 * math.pi * 1000)
    _, _, _, m = _oscillator(omega, zeta, h)
    z = _modal(m, np.array([1e-3]), np.array([0.0]))
    e = m.er + 1j * m.ei
    q = np.real((z * e) @ (m.Vqr + 1j * m.Vqi))
    wd = omega * math.sqrt(1 - zeta ** 2)
    ref = 1e-3 * math.exp(-zeta * omega * h) * (
        math.cos(wd * h) + zeta * omega / wd * math.sin(wd * h))
    assert q[0] == pytest.approx(ref, rel=1e-12)


def test_the_end_force_influence_is_the_response_to_a_ramp():
    """From rest, a load rising as s / h: Hu (the end force's weight) and cm's against an ODE.

    The quadratic through the load at -h, 0 and h is the ramp itself, so the step is exact.
    """
    omega, zeta, h = 2 * math.pi * 3000, 0.05, 40e-6
    M, K, D, m = _oscillator(omega, zeta, h)
    bm = m.BPr[0] + 1j * m.BPi[0]
    cm = m.cmr + 1j * m.cmi
    # applied force -f: f = -1 at t_(n+1), +1 at t_(n-1) (the ramp through 0 at t_n)
    z = -(m.c1r + 1j * m.c1i) * bm * (-1.0) - cm * bm * (+1.0)
    q = np.real(z @ (m.Vqr + 1j * m.Vqi))[0]
    sol = scipy.integrate.solve_ivp(
        lambda t, x: [x[1], t / h - K[0, 0] * x[0] - D[0, 0] * x[1]], (0, h), [0.0, 0.0],
        rtol=1e-12, atol=1e-20, method='DOP853')
    assert q == pytest.approx(sol.y[0, -1], rel=1e-9)
    assert -m.HuT[0, 0] * (-1.0) == pytest.approx(
        np.real(-(m.c1r + 1j * m.c1i) * bm * (-1.0) @ (m.Vqr + 1j * m.Vqi))[0], rel=1e-12)


def test_the_bearing_stiffness_split_is_exact(paper):
    """Half the split stiffness in the modes: the same response (it is moved, not added).

    Up to the step's error on what moved between the modes (exact) and the held loads (third
    order): 1e-5 of the peak here; a spring added rather than moved would shift the orbit by
    tens of percent.
    """
    inputs = lambda t: Inputs(27000 * RPM, 0.0)  # noqa: E731
    a, _ = histories(paper, inputs, 0.01, 'modal', dt=2e-5)
    sim = Simulation(paper, inputs, 25000.0, 2e-5, engine='modal')
    e = sim.engine
    assert isinstance(e, ModalEngine) and np.all(e.ks[:2] > 0)
    e.ks = e.ks * 0.5
    from rotor_vib_node.solver.modal import split_stiffness
    e.K_split = split_stiffness(e.n, e.nl, e.kargs.ed, e.ks)
    e._clear_factors()
    sim.reset(0.0)
    parts = [(b.journal_xy_m, d.xy_m[:, 0, :]) for b, d in sim.run(0.01)]
    b = np.column_stack([np.concatenate([p[1] for p in parts]),
                         np.concatenate([p[0] for p in parts]).reshape(-1, 4)])
    np.testing.assert_allclose(b, a, rtol=0, atol=1e-4 * np.abs(a).max())


@pytest.mark.parametrize('case', list(CASES))
def test_the_modal_engine_matches_the_newmark_reference(paper, case):
    """Orbit metrics within 1 % of the converged Newmark solution (full order at 5 us).

    Peak-to-peak and RMS at the response node and both bearings over the second half, and the
    dominant spectral peak in the same bin; the modal engine at the 20 us real-time step.
    """
    inputs, duration = CASES[case]
    ref, _ = histories(paper, inputs, duration, 'full', dt=5e-6)
    got, sim = histories(paper, inputs, duration, 'modal', dt=2e-5)
    assert sim.iterations / sim.state.steps < 4.0
    assert_orbits_agree(ref, got, 25000.0)


DURATION_S = 0.2


@pytest.fixture(scope='module')
def references():
    """Converged full-order lines at 51.2 kHz (0.5 us) and 25.6 kHz (0.61 us)."""
    return {rate: envelope_study(spall_scenario(rate, steps, 20000.0, DURATION_S, 'full'))
            for rate, steps in ((51200.0, 39), (25600.0, 64))}


@pytest.mark.parametrize('rate, tol', [(51200.0, 0.03), (25600.0, 0.05)])
def test_envelope_lines_at_the_real_time_step(references, rate, tol):
    """Casing accelerometer and journal: 1-3 x BPFO within 3 % (51.2 kHz) and 5 % (25.6 kHz).

    The modal engine at its sensor step (19.5 us: one step a sample at 51.2 kHz, two at 25.6 kHz;
    measured +2.2 / +2.0 / +1.4 % and +2.9 / +2.5 / +1.7 % at both rates), the Newmark engine at
    the same step failing the same check (it warps the band).
    """
    ref = references[rate]
    steps = math.ceil(1.0 / (rate * MODAL_SENSOR_STEP_S) - 1e-9)
    got = envelope_study(spall_scenario(rate, steps, 20000.0, DURATION_S, 'modal'))
    assert got['h_s'] <= MODAL_SENSOR_STEP_S
    for name in ('acc', 'journal'):
        err = relative_errors(got[name], ref[name])
        assert max(abs(e) for e in err) < tol, (name, err)
    if rate == 51200.0:
        newmark = envelope_study(spall_scenario(rate, steps, 20000.0, DURATION_S, 'reduced'))
        assert max(abs(e) for e in relative_errors(newmark['acc'], ref['acc'])) > tol


FAULT_CASES = {
    'crack': [{'type': 'crack', 'location': 'disk2', 'depth_ratio': 0.5}],
    'rub': [{'type': 'rub', 'location': 'disk1', 'radial_clearance_mm': 0.06,
             'contact_stiffness_N_m': 2e7, 'friction': 0.1}],
}


def _fault_history(defn, faults, engine, step_s):
    from rotor_vib_node.bench import sensor_simulation

    sim = sensor_simulation(defn, 27000 * RPM, None, faults, casing_model='rigid',
                            step_s=step_s, engine=engine)
    parts = [(b.journal_xy_m, d.xy_m[:, 0, :]) for b, d in sim.run(0.04)]
    return np.column_stack([np.concatenate([p[1] for p in parts]),
                            np.concatenate([p[0] for p in parts]).reshape(-1, 4)]), sim


@pytest.fixture(scope='module')
def healthy_27k():
    from rotor_vib_node.model.definition import load_rotor

    defn = load_rotor(REPO / 'config' / 'gas_generator.yaml')
    return defn, {e: _fault_history(defn, [], e, dt)[0] for e, dt in (('full', 5e-6),
                                                                      ('modal', 2e-5))}


@pytest.mark.parametrize('case', list(FAULT_CASES))
def test_the_modal_engine_steps_the_faults_as_the_newmark_reference(healthy_27k, case):
    """A breathing crack (condensed exactly into the contacts' Newton) and a rub at 27000 rpm.

    Orbit metrics within 1 % of the full-order Newmark engine at 5 us (the modal engine at 20
    us), and the fault's own effect (the faulted minus the healthy response: 2-4 % of it for
    the crack, 20 % for the rub) within 10 % of the reference's.
    """
    defn, healthy = healthy_27k
    ref, _ = _fault_history(defn, FAULT_CASES[case], 'full', 5e-6)
    got, sim = _fault_history(defn, FAULT_CASES[case], 'modal', 2e-5)
    assert isinstance(sim.engine, ModalEngine)
    if case == 'crack':
        assert sim.engine.kargs.cd.shape[0] == 1  # the crack is in the model, condensed
    assert_orbits_agree(ref, got)
    half = len(ref) // 2
    for k in range(ref.shape[1]):
        f, r = ref[half:, k], got[half:, k]
        effect_ref = f - healthy['full'][half:, k]
        effect = r - healthy['modal'][half:, k]
        assert np.std(effect) == pytest.approx(np.std(effect_ref), rel=0.1), k


def test_a_fault_stiffness_that_holds_leaves_the_modes_no_terms(paper):
    """A spring crack's stiffness is in the modes; while it holds the kernel gets no E terms.

    (A zero matrix of terms once cost every step of the health-monitoring configuration 20 %.)
    At a steady speed without a maneuver: none; a maneuver brings them.
    """
    from rotor_vib_node.bench import sensor_simulation
    from rotor_vib_node.model.definition import load_rotor
    from rotor_vib_node.model.maneuver import ManeuverState

    defn = load_rotor(REPO / 'config' / 'gas_generator.yaml')
    sim = sensor_simulation(defn, 27000 * RPM, None, [{'type': 'spring_crack',
                                                       'location': 'right'}],
                            casing_model='rigid', step_s=2e-5, engine='modal')
    list(sim.run(0.003))
    e = sim.engine
    assert e._KF_jac is not None and np.abs(e._KF_jac).max() > 0  # the fault is in the modes
    s = sim.state.speed_rad_s
    modes, speed_ref = e._reference(s, s, 0)
    assert speed_ref == s
    assert e._missing(modes, s, s, s, 1e-3).shape == (4, 0, 0)
    e._maneuver(Inputs(s, 0.0, ManeuverState.from_body([0, -5.0, 0], [50.0, 0, 0])))
    assert e._missing(modes, s, s, s, 1e-3).shape[1] > 0


def test_frames_cost_no_more_newton_work_than_one_call(paper):
    """The Newton's matrix and contraction rate go from one call (frame) to the next.

    At 45000 rpm, 20 us: 1 ms frames take as many iterations a step as one call of the same
    steps (without the carried matrix: a factoring and ~15 more iterations a frame, 1.23 against
    1.08 a step), no factoring; other modes (a speed on another grid point) are factored anew.
    """
    s = 45000 * RPM
    inputs = lambda t: Inputs(s)  # noqa: E731
    per_step = []
    for frame in (1000, 50):
        e = ModalEngine(paper, 2e-5, output_index=np.arange(8))
        st = e.initial_state(Inputs(s))
        e.advance(st, 1000, inputs)  # on the grid's modes, then at exactly the speed
        e.advance(st, 1000, inputs)
        i0, f0 = e.iterations, e.factorings
        for _ in range(1000 // frame):
            e.advance(st, frame, inputs)
        per_step.append((e.iterations - i0) / 1000)
        assert e.factorings == f0
    assert per_step[1] <= per_step[0] * 1.02 + 1e-9 and per_step[0] < 1.2
    e.advance(st, 50, lambda t: Inputs(0.9 * s))  # a ramp: the grid's modes
    assert e.factorings > f0


def test_the_modal_step_fits_the_output_rate():
    """One step a sample at 51.2 kHz, two at 25.6 kHz (19.5 us); shorter where outputs need it.

    25.6 kHz sensors: two steps a sample with 25.6 or 51.2 kHz outputs, four (9.77 us) with
    102.4 kHz; all at most MODAL_SENSOR_STEP_S; a scenario's ``steps_per_sample`` is a floor; the
    Newmark engine takes its two a sample.
    """
    from dataclasses import replace

    from rotor_vib_node.model.assembly import assemble
    from rotor_vib_node.model.definition import load_rotor
    from rotor_vib_node.sensors import parse_sensors

    paper = assemble(replace(load_rotor(REPO / 'config' / 'gas_generator.yaml'),
                             casing_model='flexible'))
    channels = [{'type': 'accelerometer', 'name': 'a', 'support': 'left', 'angle_deg': 90}]
    cases = ((25600.0, 25600.0, None, 2), (25600.0, 51200.0, None, 2),
             (25600.0, 102400.0, None, 4), (51200.0, 51200.0, None, 1), (51200.0, 51200.0, 2, 2))
    for rate, out_hz, floor, steps in cases:
        given = {} if floor is None else {'steps_per_sample': floor}
        sensors = parse_sensors({'rate_hz': rate, 'channels': channels, **given}, 'test', paper)
        sim = Simulation(paper, lambda t: Inputs(0.0), out_hz, 2e-5, sensors=sensors,
                         engine='auto')
        assert sim.engine_kind == 'modal' and sim.sensor_factor == steps, (rate, out_hz)
        assert sim.h == pytest.approx(1 / (rate * steps)) and sim.h <= MODAL_SENSOR_STEP_S
    sensors = parse_sensors({'rate_hz': 25600.0, 'channels': channels}, 'test', paper)
    sim = Simulation(paper, lambda t: Inputs(0.0), 51200.0, 2e-5, sensors=sensors)
    assert sim.engine_kind == 'reduced' and sim.h == pytest.approx(1 / 51200.0)


def test_a_modal_batch_steps_each_rotor_as_the_engine_does(paper):
    """A batch of modal rotors (threads, zero-padded modes) is each rotor's own run.

    Three speeds through a pitch maneuver (the terms the modes lack, per rotor): each row equals
    a batch of that rotor alone (to round-off: padding and threads change nothing), and the
    engine's own 1 ms frames at that steady speed within 2e-4 of the amplitude with a tight
    Newton (measured 2e-7 to 7e-5: its first frame steps the speed grid's modes; at the default
    tolerance the two differ by the Newton's error, up to 3e-3 from rest, doc/realtime.md).
    """
    from rotor_vib_node.model.maneuver import ManeuverState
    from rotor_vib_node.solver.engine import Batch
    from rotor_vib_node.solver.modal import ModalBatch

    from rotor_vib_node.solver.newmark import SolverSettings

    m = ManeuverState.from_body([0, -5.0, 0], [50.0, 0, 0])
    tight = {'output_index': np.arange(8), 'settings': SolverSettings(rtol=1e-9, qtol=1e-10)}
    e = ModalEngine(paper, 2e-5, **tight)
    speeds = np.array([12000.0, 27000.0, 45000.0]) * RPM
    batch = Batch(e, speeds, m)
    assert isinstance(batch, ModalBatch) and batch.E4.shape[2] > 0
    out = np.concatenate([batch.advance(500, threads=2), batch.advance(500, threads=2)], axis=1)
    for k, s in enumerate(speeds):
        one = Batch(e, [s], m)
        alone = np.concatenate([one.advance(500, threads=1), one.advance(500, threads=1)],
                               axis=1)[0]
        np.testing.assert_allclose(out[k], alone, rtol=0, atol=1e-12 * np.abs(alone).max())
        own = ModalEngine(paper, 2e-5, **tight)
        # a batch steps at h throughout; from rest the rings come near their housings, where the
        # engine's frames go to h / 2 (frame_level)
        own.substep_near = math.inf
        st = own.initial_state(Inputs(s, 0.0, m))
        got = np.concatenate([own.advance(st, 50, lambda t: Inputs(s, 0.0, m))
                              for _ in range(20)])
        scale = np.abs(got[:, :8]).max()
        np.testing.assert_allclose(out[k, :, :8], got[:, :8], rtol=0, atol=2e-4 * scale)


def _run_up_ring_radius(engine, step_s):
    """Return the rings' largest radius (m) over the last 0.1 s of a fast run-up.

    The flexible casings, from rest at 30000 rpm (the start's transient puts the rings on their
    housings), held 0.3 s, then 15000 rpm/s to 45000 rpm and held to 1.4 s: the converged
    solution leaves the housings at about 43000 rpm (the jump down of the damper's bistable
    response) and runs at 164 / 134 um at 45000 rpm.
    """
    model = load_model(REPO / 'config' / 'gas_generator.yaml', 'flexible')

    def inputs(t):
        ramp = min(max(t - 0.3, 0.0), 1.0)
        return Inputs((30000 + 15000 * ramp) * RPM, 15000 * RPM if 0.0 < ramp < 1.0 else 0.0)

    sim = Simulation(model, inputs, 51200.0, step_s, engine=engine)
    sim.run_steps(sim.steps_for(1.3))
    b, _ = sim.run_steps(sim.steps_for(0.1))
    return np.hypot(b.ring_xy_m[..., 0], b.ring_xy_m[..., 1]).max(axis=0), sim


def test_the_modal_engine_takes_the_dampers_jump_where_the_converged_solution_does():
    """Sub-stepped near the housing contact, the real-time step lands on the right branch.

    At 19.53 us through the rings' contact with their housings (a penalty spring of a few
    microseconds' dynamics) the exponential engine stayed on the housings, 236 um at 45000 rpm,
    where the Newmark reference at 4.88 us (and at 9.77 and 2.44 us, and the exponential engine
    at 9.77 and 4.88 us) jumps down to 164 um at 43000 rpm. Frames near a hard contact at h / 2
    (``ModalEngine.frame_level``): within 1 % of the reference, and away from it at h again.
    """
    ref, _ = _run_up_ring_radius('reduced', 4.8828125e-6)
    got, sim = _run_up_ring_radius('modal', MODAL_SENSOR_STEP_S)
    assert sim.h == pytest.approx(1 / 51200)
    assert ref.max() < 0.9e-3 * 0.2  # the reference is off the housings (0.2 mm clearance)
    np.testing.assert_allclose(got, ref, rtol=0.01)
    assert sim.engine.substepped_frames > 0  # it was sub-stepped on the housings
    assert sim.engine.frame_level(sim.state) == 0  # and off them, 0.2 s after the jump, not


def test_frames_near_a_hard_contact_go_to_half_the_step_and_stay_there_a_while(paper):
    """``frame_level``: 1 from a frame starting beyond 0.9 of a damper's clearance, for 20 ms.

    Each damper ring's displacement relative to ground (the paper's rigid casing) is what it
    reads; a state earlier than the last trigger (a reset) does not inherit the hold.
    """
    from rotor_vib_node.solver.modal import SUBSTEP_HOLD_S, SUBSTEP_NEAR

    e = ModalEngine(paper, 2e-5, output_index=np.arange(8))
    st = e.initial_state(Inputs(20000 * RPM))
    ring = [e.nl[i] for i in e.kargs.ed[[el.kind.key == 'squeeze_film_damper'
                                         for el in e.system.elements], :2].ravel()]
    clearance = paper.definition.supports[0].element('squeeze_film_damper').radial_clearance_m
    assert e.frame_level(st) == 0
    st.q[ring[2]], st.q[ring[3]] = 0.6 * clearance, -0.6 * clearance  # the right ring: 0.85 C
    assert SUBSTEP_NEAR > math.hypot(0.6, 0.6) and e.frame_level(st) == 0
    st.q[ring[3]] = -0.7 * clearance  # 0.92 C
    assert e.frame_level(st) == 1
    st.q[:] = 0.0
    st.t += 0.5 * SUBSTEP_HOLD_S
    assert e.frame_level(st) == 1  # held
    st.t += 0.6 * SUBSTEP_HOLD_S
    assert e.frame_level(st) == 0
    st.q[ring[0]] = 0.95 * clearance  # the left ring
    assert e.frame_level(st) == 1
    st.q[:] = 0.0
    st.t -= 0.01
    assert e.frame_level(st) == 0  # went back in time


def test_the_modes_at_another_step_are_the_modes_prepared_at_it(paper):
    """``modes_at_step``: the modes at h moved to h / 2 are those prepared at h / 2, by field.

    And the engine's h / 2 modes of a grid speed are those (``ModalEngine.factors``).
    """
    e = ModalEngine(paper, 2e-5, output_index=np.arange(8))
    s = e.grid_speed(e.grid_index(30000 * RPM))
    moved = modes_at_step(Modes(*e.factors_at(s)), 1e-5)
    prepared = Modes(*e.factors_at(s, 1))
    for name in Modes._fields:
        np.testing.assert_array_equal(getattr(moved, name), getattr(prepared, name), err_msg=name)
    for got, want in zip(e.factors(s, 1), prepared):
        np.testing.assert_array_equal(got, want)
