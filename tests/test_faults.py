"""Faults: the YAML schema and its errors, growth laws, and each fault's effect on the rotor."""

from dataclasses import replace
import math

from conftest import REPO
import numpy as np
import pytest
from rotor_vib_node.errors import ConfigError
from rotor_vib_node.model.assembly import assemble, load_model
from rotor_vib_node.model.definition import parse_rotor, Unbalance
from rotor_vib_node.model.faults import FAULT_TYPES, parse_faults
from rotor_vib_node.model.faults.base import Growth, seeded_uniform
from rotor_vib_node.model.maneuver import ManeuverState
from rotor_vib_node.solver.newmark import Inputs
from rotor_vib_node.solver.simulation import Simulation
from rotors import small_nonlinear
import scipy.signal as sg

RPM = 2 * math.pi / 60
RATE = 50000.0
GRAVITY = ManeuverState.from_body(
    np.zeros(3), np.zeros(3), gravity_body=np.array([0, 0, -9.80665])
)


@pytest.fixture(scope='module')
def paper():
    return load_model(REPO / 'config' / 'gas_generator.yaml')


def run(model, rpm, duration, faults=None, engine='reduced', dt=2e-5):
    sim = Simulation(model, lambda t: Inputs(rpm * RPM), RATE, dt, engine=engine)
    sim.faults = parse_faults(faults, 'test', sim.system)
    parts = [(b.journal_xy_m, d.xy_m) for b, d in sim.run(duration)]
    journal = np.concatenate([p[0] for p in parts])
    disk = np.concatenate([p[1] for p in parts])
    return journal, disk, sim


SPALL = {'location': 'left', 'width_mm': 1.0, 'depth_mm': 0.02, 'edge': 'sharp'}


@pytest.mark.parametrize(
    'fault, field, message',
    [
        ({'type': 'outer_spall', 'location': 'left'}, 'faults[0].type', 'expected one of'),
        (
            {**SPALL, 'type': 'outer_race_spall', 'location': 'middle'},
            'faults[0].location',
            'supports: left, right',
        ),
        ({'type': 'outer_race_spall', 'location': 'left'}, 'faults[0].width_mm', 'missing'),
        (
            {**SPALL, 'type': 'outer_race_spall', 'growth': {'law': 'linear'}},
            'faults[0].growth.rate_per_s',
            'missing',
        ),
        ({**SPALL, 'type': 'outer_race_spall', 'depth_mm': -1}, 'faults[0].depth_mm', '> 0'),
        ({**SPALL, 'type': 'outer_race_spall', 'colour': 'red'}, 'faults[0].colour', 'unknown'),
        (
            {'type': 'unbalance_change', 'location': 'nowhere', 'magnitude_kg_m': 1e-5},
            'faults[0].location',
            'no disk or station',
        ),
    ],
)
def test_bad_fault_specs_name_the_field(paper, fault, field, message):
    sim = Simulation(paper, lambda t: Inputs(1000.0), RATE, 2e-5)
    with pytest.raises(ConfigError) as err:
        parse_faults([fault], 'scenario.yaml', sim.system)
    assert field in str(err.value) and message in str(err.value), str(err.value)


def test_a_rub_where_the_simulation_has_no_rub_element_is_refused(paper):
    """The rub's station must be in the model's nonlinear DOFs (the reduced model's boundary)."""
    sim = Simulation(paper, lambda t: Inputs(1000.0), RATE, 2e-5)
    spec = {
        'type': 'rub',
        'location': 'disk1',
        'radial_clearance_mm': 0.1,
        'contact_stiffness_N_m': 1e7,
    }
    with pytest.raises(ConfigError, match='built without a rub element'):
        parse_faults([spec], 'scenario.yaml', sim.system)
    with pytest.raises(ConfigError, match='no station'):
        from rotor_vib_node.model.faults import fault_elements

        fault_elements([{**spec, 'location': 'nowhere'}], 'scenario.yaml', paper)


def test_duplicate_fault_names_are_refused(paper):
    sim = Simulation(paper, lambda t: Inputs(1000.0), RATE, 2e-5)
    spec = {**SPALL, 'type': 'outer_race_spall'}
    with pytest.raises(ConfigError, match='unique'):
        parse_faults([spec, spec], 'scenario.yaml', sim.system)


def test_growth_laws():
    assert Growth().factor(-1.0) == 0.0 and Growth().factor(5.0) == 1.0
    assert Growth('linear', rate_per_s=0.5).factor(2.0) == pytest.approx(2.0)
    assert Growth('exponential', rate_per_s=0.1, max_factor=1.5).factor(100.0) == 1.5
    assert Growth('exponential', rate_per_s=0.1).factor(3.0) == pytest.approx(math.exp(0.3))
    assert Growth('ramp', duration_s=4.0).factor(1.0) == pytest.approx(0.25)
    assert Growth('ramp', duration_s=4.0).factor(9.0) == 1.0


def test_every_registered_type_has_a_schema_and_an_effect(paper):
    """Each type parses a minimal spec and changes the frame it is applied to."""
    from rotor_vib_node.model.faults import fault_cracks, fault_elements

    rub = {'location': 'disk1', 'radial_clearance_mm': 0.06, 'contact_stiffness_N_m': 1e7}
    crack = {'location': 'disk2', 'depth_ratio': 0.3}
    sim = Simulation(
        paper,
        lambda t: Inputs(1000.0),
        RATE,
        2e-5,
        fault_elements=fault_elements([{'type': 'rub', **rub}], 'x', paper),
        fault_cracks=fault_cracks([{'type': 'crack', **crack}], 'x', paper),
    )
    minimal = {
        'outer_race_spall': SPALL,
        'inner_race_spall': SPALL,
        'ball_spall': SPALL,
        'unbalance_change': {'location': 'disk1', 'magnitude_kg_m': 1e-5},
        'oil_loss': {'location': 'left'},
        'damper_wear': {'location': 'left'},
        'spring_crack': {'location': 'left'},
        'rub': rub,
        'crack': crack,
    }
    assert set(minimal) == set(FAULT_TYPES)
    for key, fields in minimal.items():
        faults = parse_faults([{'type': key, **fields}], 'x', sim.system)
        frame = faults.frame(0.1, sim.system)
        assert (
            frame.element_params
            or frame.stiffness_N_m is not None
            or frame.unbalance is not None
            or frame.crack_params
        ), key
        later = parse_faults([{'type': key, 'onset_s': 1.0, **fields}], 'x', sim.system)
        before = later.frame(0.5, sim.system)
        assert not before.element_params and before.stiffness_N_m is None, key
        assert not before.crack_params, key
        assert before.unbalance is None and before.angle_ratio_factors is None, key


def one_x(signal, t, speed_rad_s):
    """Complex 1x amplitude of a signal sampled at t (least squares on cos, sin)."""
    A = np.column_stack([np.cos(speed_rad_s * t), np.sin(speed_rad_s * t), np.ones_like(t)])
    c = np.linalg.lstsq(A, signal, rcond=None)[0]
    return c[0] - 1j * c[1]


def test_blade_loss_adds_the_response_of_its_unbalance(paper):
    """A step unbalance at the disk: the 1x after it equals the rotor with that unbalance built in.

    Two code paths (the fault's frame-by-frame unbalance; the rotor definition's, assembled), the
    same change of the disk's 1x response: a fault injected at 0.1 s, compared over 0.2-0.3 s.
    """
    extra = {'magnitude_kg_m': 3e-5, 'phase_deg': 60.0}
    fault = [{'type': 'unbalance_change', 'location': 'disk1', 'onset_s': 0.1, **extra}]
    _, disk_f, _ = run(paper, 20000, 0.3, fault)
    _, disk_h, _ = run(paper, 20000, 0.3)
    defn = paper.definition
    disk_at = next(d.at for d in defn.disks if d.name == 'disk1')
    # with the unbalance in the definition from the start: the steady state the fault reaches
    built = assemble(
        replace(
            defn,
            unbalance=list(defn.unbalance) + [Unbalance(disk_at, 3e-5, math.radians(60.0))],
        )
    )
    _, disk_b, _ = run(built, 20000, 0.3)
    t = np.arange(len(disk_f)) / RATE
    w = 20000 * RPM
    late = t > 0.2
    early = (t > 0.05) & (t < 0.1)
    change_fault = one_x(disk_f[late, 0, 0], t[late], w) - one_x(disk_h[late, 0, 0], t[late], w)
    change_built = one_x(disk_b[late, 0, 0], t[late], w) - one_x(disk_h[late, 0, 0], t[late], w)
    assert abs(change_fault) > 1e-7  # the step is visible
    assert abs(change_fault - change_built) < 0.01 * abs(change_built)
    before = one_x(disk_f[early, 0, 0], t[early], w) - one_x(disk_h[early, 0, 0], t[early], w)
    assert abs(before) < 1e-3 * abs(change_built)  # nothing before the onset


def test_oil_loss_takes_the_dampers_effect_away():
    """With the film gone the journals move more; the same as a damper of negligible viscosity."""
    data = small_nonlinear(unbalance_kg_m=5e-5)
    model = assemble(parse_rotor(data, 'small'))
    for s in data['supports']:
        s['squeeze_film_damper'] = {**s['squeeze_film_damper'], 'viscosity_Pa_s': 1e-12}
    dry = assemble(parse_rotor(data, 'small'))
    rpm = 15000
    j_h, _, _ = run(model, rpm, 0.1, dt=1e-5)
    both = [{'type': 'oil_loss', 'location': 'left'}, {'type': 'oil_loss', 'location': 'right'}]
    j_f, _, _ = run(model, rpm, 0.1, both, dt=1e-5)
    j_d, _, _ = run(dry, rpm, 0.1, dt=1e-5)
    late = slice(len(j_h) // 2, None)
    amp = [np.ptp(j[late, 0, 0]) for j in (j_h, j_f, j_d)]
    assert amp[1] > 1.05 * amp[0], amp
    assert amp[1] == pytest.approx(amp[2], rel=1e-3), amp


def envelope_spectrum(x, rate, band):
    acc = np.diff(x, 2) * rate**2
    b, a = sg.butter(4, band, btype='band', fs=rate)
    env = np.abs(sg.hilbert(sg.filtfilt(b, a, acc)))
    env -= env.mean()
    spec = np.abs(np.fft.rfft(env * np.hanning(len(env)))) / len(env)
    return np.fft.rfftfreq(len(env), 1 / rate), spec


def peak_near(f, spec, f0, tol_hz):
    near = np.abs(f - f0) <= tol_hz
    return spec[near].max()


@pytest.mark.parametrize('where, key', [('outer', 'bpfo'), ('inner', 'bpfi')])
def test_a_race_spall_shows_at_its_defect_frequency_in_the_envelope(paper, where, key):
    """The envelope spectrum shows the spall's defect frequency.

    Of the left journal's acceleration in a 3-20 kHz band: a peak at BPFO (outer race) or BPFI
    (inner race) with the spall, five times what the healthy rotor has there.
    """
    fault = [{'type': f'{where}_race_spall', **SPALL}]
    j_f, _, sim = run(paper, 20000, 0.2, fault)
    j_h, _, _ = run(paper, 20000, 0.2)
    f0 = sim.faults.truth(0.1, 20000 * RPM, sim.system)[0].frequencies_hz[key]
    resolution = RATE / len(j_f)
    amps = []
    for j in (j_f, j_h):
        f, spec = envelope_spectrum(j[len(j) // 4:, 0, 0], RATE, [3000, 20000])
        amps.append(peak_near(f, spec, f0, 3 * resolution))
    assert amps[0] > 5 * amps[1], amps


def edited_fault_scenario(tmp_path, name, old, new):
    """Copy the packaged fault scenario ``name`` to tmp_path with ``old`` replaced by ``new``."""
    text = (REPO / 'config' / 'scenarios' / 'faults' / f'{name}.yaml').read_text()
    path = tmp_path / f'{name}_edited.yaml'
    path.write_text(
        text.replace('rotor: ../../gas_generator.yaml', f'rotor: {REPO}/config/gas_generator.yaml')
        .replace(old, new)
    )
    return path


FAULT_SCENARIOS = sorted((REPO / 'config' / 'scenarios' / 'faults').glob('*.yaml'))


def test_there_is_a_scenario_per_fault_type():
    from rotor_vib_node.validation import load_yaml

    used = {load_yaml(p)['faults'][0]['type'] for p in FAULT_SCENARIOS}
    assert used == set(FAULT_TYPES)


@pytest.mark.parametrize('path', FAULT_SCENARIOS, ids=lambda p: p.stem)
def test_each_fault_scenario_simulates_into_a_readable_bag(tmp_path, path):
    from bags import indexed_counts, simulate_bag

    simulate_bag(f'faults/{path.name}', tmp_path / 'bag', 0.2)
    counts = indexed_counts(tmp_path / 'bag')
    assert counts.get('/rotor/bearing_displacement', 0) > 0, counts


def test_a_bad_fault_in_a_scenario_is_one_clear_line(tmp_path):
    import subprocess

    from bags import CLI

    bad = edited_fault_scenario(tmp_path, 'oil_loss', 'location: left', 'location: centre')
    r = subprocess.run(
        CLI + ['simulate', str(bad), '--out', str(tmp_path / 'b')],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode != 0
    assert 'faults[0].location' in r.stderr and 'Traceback' not in r.stderr, r.stderr


def test_simulate_writes_the_ground_truth_and_lists_the_faults(tmp_path):
    """rotor/fault_state: before the onset (inactive), at it (active), then at the status rate.

    Read back with rosbags (the real rosbag2 reader's type system) from the bag `simulate` wrote;
    the bag's custom_data lists the faults and their YAML.
    """
    from bags import simulate_bag
    from rosbags.highlevel import AnyReader
    from rotor_vib_node.formats.bag import typestore
    import yaml

    simulate_bag('faults/blade_loss.yaml', tmp_path / 'bag', 0.3)
    with AnyReader([tmp_path / 'bag'], default_typestore=typestore()) as reader:
        cons = [c for c in reader.connections if c.topic == '/rotor/fault_state']
        assert len(cons) == 1
        states = [
            (t * 1e-9, reader.deserialize(raw, c.msgtype))
            for c, t, raw in reader.messages(connections=cons)
        ]
    assert [round(t, 6) for t, _ in states][:2] == [0.0, 0.15]
    first, at_onset = states[0][1].faults[0], states[1][1].faults[0]
    assert (first.active, first.severity, first.size) == (False, 0.0, 0.0)
    assert at_onset.active and at_onset.size == pytest.approx(3e-5)
    assert at_onset.type == 'unbalance_change' and at_onset.location == 'disk1'
    assert all(s.faults[0].active for _, s in states[1:]) and len(states) >= 3
    meta = yaml.safe_load((tmp_path / 'bag' / 'metadata.yaml').read_text())
    custom = meta['rosbag2_bagfile_information']['custom_data']
    assert 'unbalance_change@disk1' in custom['faults']
    assert yaml.safe_load(custom['faults_yaml'])[0]['magnitude_kg_m'] == 3e-5
    qos = next(
        t['topic_metadata']['offered_qos_profiles']
        for t in meta['rosbag2_bagfile_information']['topics_with_message_count']
        if t['topic_metadata']['name'] == '/rotor/fault_state'
    )
    assert 'transient_local' in str(qos)  # ros2 bag play offers it latched again


def test_analyze_shows_the_spall_and_its_ground_truth(tmp_path):
    """rotor-vib analyze on an outer-race-spall bag and on the same rotor healthy.

    The report's bearing diagnostics: the ground truth (type, location, active from the onset),
    the kurtogram's band inside the recording's pass band, and the squared envelope at BPFO far
    above the healthy rotor's; the figures exist.
    """
    from bags import analyze_json, simulate_bag

    healthy_yaml = edited_fault_scenario(
        tmp_path, 'outer_race_spall', 'onset_s: 0.1', 'onset_s: 100.0'
    )
    simulate_bag('faults/outer_race_spall.yaml', tmp_path / 'faulty', 0.3)
    simulate_bag(str(healthy_yaml), tmp_path / 'healthy', 0.3)
    faulty, _ = analyze_json(tmp_path / 'faulty', tmp_path / 'rf')
    healthy, _ = analyze_json(tmp_path / 'healthy', tmp_path / 'rh')
    d = faulty['bearing_diagnostics']
    truth = {f['name']: f for f in d['ground_truth']}
    spall = truth['outer_race_spall@left']
    assert spall['type'] == 'outer_race_spall' and spall['active_spans_s'][0][0] == pytest.approx(
        0.1
    )
    assert d['bearing'] == 'left' and d['from_s'] >= 0.1
    lo, hi = d['kurtogram_band_hz']
    assert 0 <= lo < hi <= 0.4 * faulty['sample_rate_hz'] + 1e-6
    bpfo_faulty = d['envelope_amplitudes_at_lines']['1xBPFO']
    bpfo_healthy = healthy['bearing_diagnostics']['envelope_amplitudes_at_lines'].get('1xBPFO', 0)
    assert bpfo_faulty > 20 * bpfo_healthy, (bpfo_faulty, bpfo_healthy)
    for fig in ('kurtogram', 'envelope_spectrum', 'condition_indicators'):
        assert (tmp_path / 'rf' / faulty['figures'][fig]).stat().st_size > 1000
    assert 'outer_race_spall@left' in (tmp_path / 'rf' / 'report.html').read_text()


def test_a_cracked_spring_doubles_the_rings_sag_under_gravity(paper):
    """Half the right spring's y stiffness lost: the right ring's sag doubles, the left stays.

    Statics: a damper film carries no static load, so a ring sags by its support's load over the
    centering spring's stiffness; two supports share the rotor's weight by statics alone.
    """
    crack = [{'type': 'spring_crack', 'location': 'right', 'stiffness_loss_percent': 50.0,
              'direction': 'y'}]
    sags = []
    for faults in (None, crack):
        sim = Simulation(paper, lambda t: Inputs(300 * RPM, 0.0, GRAVITY), 5000.0, 1e-4)
        sim.faults = parse_faults(faults, 'test', sim.system)
        ring = np.concatenate([b.ring_xy_m for b, _ in sim.run(1.5)])
        sags.append(ring[-500:, :, 1].mean(axis=0))
    healthy, cracked = sags
    assert healthy[1] < 0 and healthy[0] < 0  # both rings sag (-y: gravity in the rotor frame)
    assert cracked[1] / healthy[1] == pytest.approx(2.0, rel=0.01)
    assert cracked[0] / healthy[0] == pytest.approx(1.0, rel=0.01)


def _envelope_peaks(x, fs, band, lines, tol_hz):
    f, a = envelope_spectrum_band(x, fs, band)
    out = []
    for f0 in lines:
        near = np.abs(f - f0) <= tol_hz
        ring = (np.abs(f - f0) > 3 * tol_hz) & (np.abs(f - f0) < 15 * tol_hz)
        out.append(a[near].max() / np.median(a[ring]))
    return out


def envelope_spectrum_band(x, fs, band):
    from rotor_vib_node.analysis.envelope import envelope_spectrum
    from rotor_vib_node.analysis.fault_report import acceleration

    return envelope_spectrum(acceleration(x, fs), fs, 0.5 * (band[0] + band[1]), band[1] - band[0])


def spalled_journal_y_under_gravity(paper, spall_type):
    """Left journal y, 0.2-0.6 s at 20000 rpm under gravity, with a 1 mm spall of the type."""
    sim = Simulation(paper, lambda t: Inputs(20000 * RPM, 0.0, GRAVITY), 50000.0, 2e-5)
    sim.faults = parse_faults([{'type': spall_type, **SPALL}], 'test', sim.system)
    return np.concatenate([b.journal_xy_m for b, _ in sim.run(0.6)])[10000:, 0, 1]


def test_an_inner_race_spall_shows_bpfi_with_shaft_rate_sidebands(paper):
    """The spall turns with the shaft through the load zone: BPFI modulated at the shaft rate."""
    j = spalled_journal_y_under_gravity(paper, 'inner_race_spall')
    ratios = paper.definition.supports[0].ball_bearing.frequency_ratios()
    fr = 20000 / 60
    bpfi = ratios['bpfi'] * fr
    peaks = _envelope_peaks(j, 50000.0, (1000, 23000), [bpfi, bpfi - fr, bpfi + fr], 4.0)
    assert all(p > 10 for p in peaks), peaks  # (seen: over 1000 times the background)


def test_a_ball_spall_shows_twice_bsf_with_cage_rate_sidebands(paper):
    """The spalled ball meets both races each spin turn and is carried round by the cage."""
    j = spalled_journal_y_under_gravity(paper, 'ball_spall')
    ratios = paper.definition.supports[0].ball_bearing.frequency_ratios()
    fr = 20000 / 60
    bsf2, ftf = 2 * ratios['bsf'] * fr, ratios['ftf'] * fr
    peaks = _envelope_peaks(j, 50000.0, (1000, 23000), [bsf2, bsf2 - ftf, bsf2 + ftf], 4.0)
    # (seen: 46, 6.1 and 11.6 times the background; deterministic, no slip)
    assert peaks[0] > 10 and min(peaks[1:]) > 3, peaks


def test_slip_is_seeded_and_jitters_the_impact_times(paper):
    """Slip: seeded, and it smears the impacts' raw-spectrum lines.

    The same seed gives the same run, another seed another; with 2 % slip the raw-spectrum line at
    5 x BPFO is smeared (seen 0.13 and 0.33 of the periodic impacts' line for two seeds).
    """

    def journal(slip, seed):
        sim = Simulation(paper, lambda t: Inputs(20000 * RPM), RATE, 2e-5)
        spec = {'type': 'outer_race_spall', **SPALL, 'slip_percent': slip, 'seed': seed}
        sim.faults = parse_faults([spec], 'test', sim.system)
        return np.concatenate([b.journal_xy_m for b, _ in sim.run(0.4)])[5000:, 0, 0]

    a, b, c, none = journal(2.0, 1), journal(2.0, 1), journal(2.0, 2), journal(0.0, 1)
    np.testing.assert_array_equal(a, b)
    assert np.abs(a - c).max() > 1e-3 * np.abs(a).max()
    bpfo = paper.definition.supports[0].ball_bearing.frequency_ratios()['bpfo'] * 20000 / 60

    def line(x):
        acc = np.diff(x, 2)
        amp = np.abs(np.fft.rfft(acc * np.hanning(len(acc))))
        f = np.fft.rfftfreq(len(acc), 1 / RATE)
        return amp[np.abs(f - 5 * bpfo) < 3].max()
    assert line(a) < 0.5 * line(none)


def test_seeded_draws_are_uniform_reproducible_and_independent_per_seed():
    u = np.array([seeded_uniform(7, k) for k in range(50000)])
    assert u.min() >= -1.0 and u.max() < 1.0
    assert abs(u.mean()) < 0.01 and u.std() == pytest.approx(1 / math.sqrt(3), rel=0.01)
    assert np.histogram(u, bins=10, range=(-1, 1))[0].min() > 0.95 * 5000
    assert abs(np.corrcoef(u[:-1], u[1:])[0, 1]) < 0.02
    other = np.array([seeded_uniform(8, k) for k in range(50000)])
    assert abs(np.corrcoef(u, other)[0, 1]) < 0.02
    assert [seeded_uniform(7, k) for k in range(5)] == list(u[:5])
