"""Breathing transverse crack: its stiffness model, the kernel against its reference, signatures.

On the Jeffcott-like rotor of tests/test_rub.py (600 mm, 20 mm shaft, pinned ends, 5 kg disk in
the middle, first critical 2390 rpm) and the paper's rotor.
"""

import math

import numpy as np
import pytest
from rotor_vib_node.model.assembly import assemble
from rotor_vib_node.model.definition import parse_rotor
from rotor_vib_node.model.faults import fault_cracks, parse_faults
from rotor_vib_node.model.faults.crack import (
    cracked_inertia_ratio,
    stiffness_loss,
)
from rotor_vib_node.model.maneuver import ManeuverState
from rotor_vib_node.solver.newmark import Inputs
from rotor_vib_node.solver.simulation import Simulation
from rotor_vib_node.solver.system import RotorSystem
from rotors import rigid_supports, uniform_shaft

STEEL = {'E_Pa': 2.06e11, 'nu': 0.3, 'rho_kg_m3': 7850.0}
GRAVITY = ManeuverState.from_body(
    np.zeros(3), np.zeros(3), gravity_body=np.array([0, 0, -9.80665])
)


def jeffcott_data(cracked_scale=None):
    data = uniform_shaft(600.0, 20.0, 4, material=dict(STEEL))
    data['linear_bearings'] = rigid_supports('n0', 'n4')
    data['disks'] = [
        {'name': 'disk', 'at': 'n2', 'mass_kg': 5.0, 'Jp_kg_m2': 1e-4, 'Jd_kg_m2': 5e-5}
    ]
    data['unbalance'] = [{'at': 'n2', 'magnitude_kg_m': 1e-6}]
    data['damping'] = {'rayleigh': {'modes': [1, 3], 'ratios': [0.02, 0.02]}}
    if cracked_scale is not None:  # the element n2-n3 of a softer material (E and G scaled)
        soft = dict(STEEL)
        soft['E_Pa'] = STEEL['E_Pa'] * cracked_scale
        soft['G_Pa'] = STEEL['E_Pa'] / (2 * 1.3) * cracked_scale
        data['materials']['soft'] = soft
        data['materials']['m'] = {**STEEL, 'G_Pa': STEEL['E_Pa'] / (2 * 1.3)}
        layer = data['layers'][0]
        layer['sections'][2] = {**layer['sections'][2], 'material': 'soft'}
    return data


def test_the_cracked_section_and_the_compliance_model():
    assert cracked_inertia_ratio(0.02, 0.0, 1e-9) == pytest.approx(1.0, abs=1e-6)
    # a half-depth crack leaves a half disk: I about its centroid (pi/8 - 8/(9 pi)) R^4
    half = (math.pi / 8 - 8 / (9 * math.pi)) / (math.pi / 4)
    assert cracked_inertia_ratio(0.02, 0.0, 0.5) == pytest.approx(half, rel=1e-3)
    ratios = [cracked_inertia_ratio(0.02, 0.0, mu) for mu in (0.1, 0.2, 0.3, 0.5)]
    assert all(b < a for a, b in zip(ratios, ratios[1:]))
    # in series over l of L: r = 1 - 1 / ((L - l) / L + l / (L I_cr))
    assert stiffness_loss(0.15, 0.02, half) == pytest.approx(
        1 - 0.15 / (0.13 + 0.02 / half), rel=1e-12
    )
    assert stiffness_loss(0.15, 0.02, 1.0) == pytest.approx(0.0)


def test_the_kernel_matches_the_reference_crack_force():
    """Compiled S0/S1/S2 split against B^T K_p B built directly, random states and angles."""
    model = assemble(parse_rotor(jeffcott_data(), 'j'))
    spec = [{'type': 'crack', 'location': 'n2', 'depth_ratio': 0.4, 'breathing': 'mayes'}]
    system = RotorSystem(model, fault_cracks=fault_cracks(spec, 'x', model))
    faults = parse_faults(spec, 'x', system)
    system.apply_element_faults(faults.frame(0.1, system))
    rng = np.random.default_rng(5)
    for _ in range(20):
        q = rng.normal(size=model.n_dof) * 1e-4
        psi = rng.uniform(0, 2 * math.pi)
        f1, t1 = system.nonlinear(q, q * 0, np.zeros(0), 0.0, psi)
        f2, t2 = system.nonlinear_reference(q, q * 0, np.zeros(0), 0.0, psi=psi)
        np.testing.assert_allclose(f1, f2, rtol=1e-9, atol=1e-12 * np.abs(f2).max())
        np.testing.assert_allclose(t1, t2, rtol=1e-9, atol=1e-9 * np.abs(t2).max())
        assert np.abs(f2).max() > 0


def test_an_open_crack_sags_like_the_softer_element_it_models():
    """Open, its normal along y: the gravity sag is the softer element's.

    That of the rotor whose cracked element has E and G scaled by 1 - r (assembled from YAML,
    another path).
    """
    data = jeffcott_data()
    data['materials']['m'] = {**STEEL, 'G_Pa': STEEL['E_Pa'] / (2 * 1.3)}
    model = assemble(parse_rotor(data, 'j'))
    spec = [{'type': 'crack', 'location': 'n2', 'depth_ratio': 0.4, 'breathing': 'open',
             'crack_angle_deg': 90.0}]
    sim = Simulation(model, lambda t: Inputs(0.0, 0.0, GRAVITY), 5000.0, 1e-4, engine='full',
                     fault_cracks=fault_cracks(spec, 'x', model))
    sim.faults = parse_faults(spec, 'x', sim.system)
    r = sim.faults.faults[0].kind.loss(sim.faults.faults[0], 1.0)
    assert 0.05 < r < 0.5
    cracked = np.concatenate([d.xy_m[:, 0, :] for _, d in sim.run(3.0)])[-1000:].mean(axis=0)
    soft = assemble(parse_rotor(jeffcott_data(cracked_scale=1 - r), 'j'))
    sim2 = Simulation(soft, lambda t: Inputs(0.0, 0.0, GRAVITY), 5000.0, 1e-4, engine='full')
    softer = np.concatenate([d.xy_m[:, 0, :] for _, d in sim2.run(3.0)])[-1000:].mean(axis=0)
    assert cracked[1] < 0 and cracked[1] == pytest.approx(softer[1], rel=2e-3)


def harmonic_amplitudes(x, psi, orders=(1, 2, 3)):
    out = []
    for k in orders:
        A = np.column_stack([np.cos(k * psi), np.sin(k * psi), np.ones_like(psi)])
        c = np.linalg.lstsq(A, x, rcond=None)[0]
        out.append(math.hypot(c[0], c[1]))
    return out


@pytest.fixture(scope='module')
def paper():
    from conftest import REPO
    from rotor_vib_node.model.assembly import load_model

    return load_model(REPO / 'config' / 'gas_generator.yaml')


@pytest.mark.parametrize('breathing', ['mayes', 'gasch'])
def test_2x_and_3x_grow_with_the_depth(paper, breathing):
    """A crack next to disk 2: its 2x and 3x grow with the depth; reduced = full within 1 %.

    The paper's rotor at 20000 rpm under gravity, disk 2's y.
    """
    w = 20000 * math.pi / 30
    amps = []
    for depth in (0.0, 0.2, 0.4):
        spec = [] if depth == 0 else [
            {'type': 'crack', 'location': 'disk2', 'depth_ratio': depth, 'breathing': breathing}
        ]
        runs = {}
        for engine in ('reduced', 'full'):
            sim = Simulation(paper, lambda t: Inputs(w, 0.0, GRAVITY), 25000.0, 2e-5,
                             engine=engine, fault_cracks=fault_cracks(spec, 'x', paper))
            sim.faults = parse_faults(spec, 'x', sim.system)
            parts = list(sim.run(0.3))
            y = np.concatenate([d.xy_m[:, 1, 1] for _, d in parts])
            psi = np.concatenate([b.shaft_angle_rad for b, _ in parts])
            runs[engine] = harmonic_amplitudes(y[len(y) // 2:], psi[len(psi) // 2:])
        np.testing.assert_allclose(runs['reduced'], runs['full'], rtol=0.01)
        amps.append(runs['full'])
    a = np.array(amps)
    assert np.all(np.diff(a[:, 1]) > 0), a  # 2x grows with the depth
    assert a[2, 1] > 2 * a[0, 1] and a[2, 2] > 2 * a[0, 2], a  # and the deep crack's 3x
    if breathing == 'mayes':
        assert np.all(np.diff(a[:, 2]) > 0), a
    # (Gasch's switching adds its 3x at a phase that first cancels part of the healthy rotor's
    # own small 3x, from the bearings: seen 9.5, 9.1, 24 nm at depths 0, 0.2, 0.4)


def test_the_2x_response_peaks_at_half_the_critical_speed_in_a_run_down():
    """The weight-opened crack excites 2x: resonance when 2 x speed = the critical.

    The critical of the cracked rotor's mean stiffness (the element at 1 - r/2: Mayes' breathing
    averages 1/2), about 2390 rpm; a slow run-down (100 rpm/s), so the peak lags little.
    """
    data = jeffcott_data()
    data['materials']['m'] = {**STEEL, 'G_Pa': STEEL['E_Pa'] / (2 * 1.3)}
    model = assemble(parse_rotor(data, 'j'))
    spec = [{'type': 'crack', 'location': 'n2', 'depth_ratio': 0.3, 'breathing': 'mayes'}]
    rate = (1000.0 - 1400.0) * math.pi / 30 / 4.0

    def inputs(t):
        return Inputs(1400 * math.pi / 30 + rate * t, rate, GRAVITY)

    sim = Simulation(model, inputs, 5000.0, 5e-5, engine='full',
                     fault_cracks=fault_cracks(spec, 'x', model))
    sim.faults = parse_faults(spec, 'x', sim.system)
    parts = list(sim.run(4.0))
    y = np.concatenate([d.xy_m[:, 0, 1] for _, d in parts])
    psi = np.concatenate([b.shaft_angle_rad for b, _ in parts])
    speed = np.concatenate([b.spool_speed_rad_s for b, _ in parts]) * 30 / math.pi
    # 2x amplitude in blocks of 4 revolutions
    unwrapped = np.unwrap(psi)
    block = np.floor((unwrapped - unwrapped[0]) / (8 * math.pi)).astype(int)
    amps, rpm = [], []
    for b in range(1, block.max()):
        sel = block == b
        amps.append(harmonic_amplitudes(y[sel], psi[sel], (2,))[0])
        rpm.append(speed[sel].mean())
    peak = rpm[int(np.argmax(amps))]
    from rotor_vib_node.analysis import linear

    r = sim.faults.faults[0].kind.loss(sim.faults.faults[0], 1.0)
    mean = assemble(parse_rotor(jeffcott_data(cracked_scale=1 - r / 2), 'j'))
    critical_rpm = linear.modes(mean, 0.0, n_modes=1)[0].frequency_hz * 60
    assert peak == pytest.approx(critical_rpm / 2, rel=0.02), (peak, critical_rpm)
    assert max(amps) > 3 * np.median(amps)


@pytest.mark.parametrize('station', ['n0', 'n1'])
def test_the_compiled_crack_step_matches_the_reference_solver(station):
    """The kernel folds the crack into its linear solve (Woodbury); the reference iterates on it.

    The small rotor on ball bearings and dampers under gravity, 15000 rpm from rest: a crack in the
    element at n0 shares the left journal's DOFs with the bearing (the Newton set), one at n1 does
    not. The full compiled engine against the reference solver, same step and tolerances; the
    crack changed the response (it is not closed); and it costs no Newton iterations: the step's
    exact residual check would also accept a crack merely lagged, but only after more iterations
    (at the real-time step, where the crack's stiffness is not small against M / (beta h^2)).
    """
    from rotors import small_nonlinear
    from rotor_vib_node.solver.newmark import SolverSettings

    model = assemble(parse_rotor(small_nonlinear(), 'small'))
    spec = [{'type': 'crack', 'location': station, 'depth_ratio': 0.5, 'breathing': 'mayes'}]
    settings = SolverSettings(rtol=1e-9, qtol=1e-10)
    w = 15000 * math.pi / 30

    def run(engine, faults):
        sim = Simulation(model, lambda t: Inputs(w, 0.0, GRAVITY), 50000.0, 2e-5, engine=engine,
                         settings=settings, fault_cracks=fault_cracks(faults, 'x', model))
        sim.faults = parse_faults(faults, 'x', sim.system)
        parts = list(sim.run(0.02))
        return np.concatenate([d.xy_m.reshape(len(d.xy_m), -1) for _, d in parts]), sim

    ref, _ = run('reference', spec)
    healthy, sim0 = run('full', [])
    full, sim = run('full', spec)
    assert sim.halvings == 0
    assert sim.engine.iterations <= 1.25 * sim0.engine.iterations  # seen 1.17; lagged: 1.39
    scale = np.abs(ref).max()
    assert np.abs(full - ref).max() < 1e-6 * scale
    assert np.abs(full - healthy).max() > 1e-3 * scale
