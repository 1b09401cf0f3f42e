"""Casings (pedestals) under the supports: validation, the rigid limit, the reduced model, modes.

The paper's casing is rigid; a support may declare a casing (a mass on its mount to ground, x/y),
and two casings a link; the centering spring, the support's damping and the squeeze film then act
between the damper ring and the casing (``model/assembly.py``). ``casing_model: flexible`` puts the
declared casings in the model.
"""

from dataclasses import replace
import math

from conftest import REPO
import numpy as np
import pytest
from rotor_vib_node.analysis import linear
from rotor_vib_node.errors import ConfigError
from rotor_vib_node.model.assembly import assemble
from rotor_vib_node.model.definition import load_rotor, parse_rotor
from rotor_vib_node.sensors import parse_sensors
from rotor_vib_node.solver.engine import Engine
from rotor_vib_node.solver.newmark import Inputs
from rotor_vib_node.solver.simulation import Simulation
from rotors import small_nonlinear

RPM = math.pi / 30


@pytest.fixture(scope='module')
def paper():
    return load_rotor(REPO / 'config' / 'gas_generator.yaml')


def with_casing(data, **casing):
    for s in data['supports']:
        s['casing'] = dict(casing)
    data['casing_model'] = 'flexible'
    return data


@pytest.mark.parametrize(
    'edit, field',
    [
        (lambda d: d['supports'][0]['casing'].update(mass_kg=-1.0), 'supports[0].casing.mass_kg'),
        (lambda d: d['supports'][1]['casing'].update(stiffnes_N_m=1.0), 'supports[1].casing.'),
        (lambda d: d.update(casing_model='soft'), 'casing_model'),
        (
            lambda d: d.update(casing_links=[{'between': ['left', 'middle'], 'stiffness_N_m': 1}]),
            'casing_links[0].between[1]',
        ),
        (
            lambda d: (d['supports'][1].pop('casing'),
                       d.update(casing_links=[{'between': ['left', 'right'],
                                               'stiffness_N_m': 1e6}])),
            'casing_links[0].between[1]',
        ),
    ],
)
def test_a_bad_casing_is_refused_naming_the_field(edit, field):
    data = with_casing(small_nonlinear(), mass_kg=2.0, stiffness_N_m=1e8)
    edit(data)
    with pytest.raises(ConfigError) as e:
        parse_rotor(data, 'r.yaml')
    assert field in str(e.value)


def stiff(defn, k=1e13):
    """Return the paper's rotor on its declared casings, the mounts made very stiff, no link."""
    return replace(
        defn,
        casing_model='flexible',
        casing_links=[],
        supports=[
            replace(s, casing=replace(s.casing, stiffness_N_m=(k, k))) for s in defn.supports
        ],
    )


def test_the_declared_casings_are_off_in_the_paper_model(paper):
    assert paper.casing_model == 'rigid' and all(s.casing for s in paper.supports)
    rigid, flexible = assemble(paper), assemble(replace(paper, casing_model='flexible'))
    assert flexible.n_dof == rigid.n_dof + 4 and rigid.casing_dofs.size == 0
    assert flexible.mass_kg == pytest.approx(rigid.mass_kg + 8.0)


def test_the_rigid_casing_is_the_limit_of_a_stiff_mount(paper):
    """Modes and the transient response of today's model, with casings on 1e13 N/m mounts."""
    rigid, stiffened = assemble(paper), assemble(stiff(paper))
    f0 = [m.frequency_hz for m in linear.modes(rigid, 20000 * RPM, n_modes=8)]
    f1 = [m.frequency_hz for m in linear.modes(stiffened, 20000 * RPM, n_modes=8)]
    np.testing.assert_allclose(f1, f0, rtol=1e-5)
    w = 20000 * RPM
    runs = []
    for model in (rigid, stiffened):
        out = np.concatenate([model.journal_dofs.ravel(), [model.node_dof(model.disk_nodes[0])]])
        e = Engine(model, 2e-5, reduced=True, output_index=out)
        st = e.initial_state(Inputs(w))
        runs.append(np.concatenate([e.advance(st, 50, lambda t: Inputs(w))[:, :5]
                                    for _ in range(60)]))
    scale = np.abs(runs[0]).max()
    assert np.abs(runs[1] - runs[0]).max() < 1e-3 * scale


def test_the_reduced_model_keeps_the_casings_physical_and_matches_the_full_one(paper):
    """The casings' DOFs join the Craig-Bampton boundary; their response within 1 % of full order.

    The paper's rotor on its declared casings at 20000 rpm: peak-to-peak and RMS of both casings'
    x and y over the last 0.03 s of 0.06 s.
    """
    model = assemble(replace(paper, casing_model='flexible'))
    cas = model.casing_dofs.ravel()
    w = 20000 * RPM
    runs = {}
    for reduced in (True, False):
        e = Engine(model, 2e-5, reduced=reduced, output_index=cas)
        if reduced:
            assert set(cas) <= set(e.rom.boundary_dofs)
            rows = e.out_rows
            assert np.all(np.sort(np.abs(rows), axis=1)[:, -1] == 1.0)
            assert np.count_nonzero(rows) == len(cas)  # unit rows: the DOFs are physical
            assert e.n < 40
        st = e.initial_state(Inputs(w))
        runs[reduced] = np.concatenate([e.advance(st, 50, lambda t: Inputs(w))[:, :4]
                                        for _ in range(60)])[-1500:]
    assert np.ptp(runs[True][:, 0]) > 1e-8  # the casing moves (about 0.1 um here)
    for k in range(4):
        assert np.ptp(runs[True][:, k]) == pytest.approx(np.ptp(runs[False][:, k]), rel=0.01)
        assert np.std(runs[True][:, k]) == pytest.approx(np.std(runs[False][:, k]), rel=0.01)


def test_an_impulse_on_a_casing_rings_at_the_natural_frequencies_of_the_linear_analysis():
    """A modal test: the casing struck (initial velocity), its accelerometer's spectrum peaks.

    The small rotor on casings (ring 1 kg on 2e7 N/m to a 3 kg casing on 4e7 N/m, damping on both:
    modes near 463 and 894 Hz); the balls clear of the races and no damper, so what rings is
    linear and the same in the transient engines and in the linear analysis; the two peaks of an
    accelerometer on the struck casing (x) at the two modes in which it moves, within the
    spectrum's resolution; and those two frequencies are the two-mass chain's, by hand.
    """
    data = with_casing(small_nonlinear(0.0), mass_kg=3.0, stiffness_N_m=4e7, damping_N_s_m=40.0)
    for s in data['supports']:
        s.pop('squeeze_film_damper')
        s.update(ring_mass_kg=1.0, centering_stiffness_N_m=2e7, damping_N_s_m=5.0)
        s['ball_bearing'].update(radial_clearance_mm=1.0, linearised_stiffness_N_m=1e-3)
    model = assemble(parse_rotor(data, 'casing test'))
    cx = model.casing_dofs[0, 0]
    modes = linear.modes(model, 0.0, n_modes=40)
    moving = sorted({round(m.frequency_hz, 1) for m in modes
                     if abs(m.shape[cx]) > 0.1 * np.abs(m.shape).max()})
    assert len(moving) == 2, moving  # ring and casing in and out of phase
    # the two-mass chain ring -(k1)- casing -(k2)- ground by hand: the assembly put them there
    m1, m2, k1, k2 = 1.0, 3.0, 2e7, 4e7
    a, b, c = m1 * m2, -(k1 * m2 + (k1 + k2) * m1), k1 * k2
    w2 = np.roots([a, b, c])
    np.testing.assert_allclose(moving, np.sort(np.sqrt(w2)) / (2 * math.pi), rtol=1e-3)
    # struck, as a modal test is read: through a casing accelerometer (the sensor stream; its
    # 20 kHz resonance far above these modes), with each compiled engine
    duration = 0.5
    for engine in ('full', 'reduced'):
        accelerometer = {'type': 'accelerometer', 'name': 'acc', 'support': 'left',
                         'angle_deg': 'x', 'noise_g_per_rtHz': 0.0}
        sensors = parse_sensors({'rate_hz': 25600.0, 'steps_per_sample': 4,
                                 'channels': [accelerometer]}, 'modal test', model)
        sim = Simulation(model, lambda t: Inputs(0.0), 5120.0, 1e-5, engine=engine,
                         sensors=sensors)
        e = sim.engine
        col = cx if engine == 'full' else e.rom.n_modes + list(e.rom.boundary_dofs).index(cx)
        sim.state.v[col] = 1e-3
        list(sim.run(duration))
        acc = np.concatenate([b.samples[:, 0] for b in sim.take_sensor_batches()])
        spec = np.abs(np.fft.rfft(acc * np.hanning(len(acc))))
        f = np.fft.rfftfreq(len(acc), 1 / 25600.0)
        top = 0.05 * spec.max()
        peaks = [i for i in range(1, len(spec) - 1)
                 if spec[i] > spec[i - 1] and spec[i] > spec[i + 1] and spec[i] > top]
        found = sorted(f[i] for i in sorted(peaks, key=lambda i: -spec[i])[:2])
        np.testing.assert_allclose(found, moving, atol=2.0 / duration)
