"""The real-time engine: the compiled kernel against the reference solver.

The reduced model against the full-order model on the paper's operating points, and the engine's
bookkeeping.
"""

import math

from conftest import REPO
import numpy as np
import pytest
from rotor_vib_node.model.assembly import load_model
from rotor_vib_node.model.maneuver import ManeuverState
from rotor_vib_node.solver.engine import Engine
from rotor_vib_node.solver.newmark import Inputs
from rotor_vib_node.solver.simulation import Simulation

RPM = 2 * math.pi / 60


@pytest.fixture(scope='module')
def paper():
    return load_model(REPO / 'config' / 'gas_generator.yaml')


def histories(model, inputs, duration, engine, rate=25000.0, dt=1e-5, settings=None):
    sim = Simulation(model, inputs, rate, dt, engine=engine, settings=settings)
    parts = [(b.journal_xy_m, d.xy_m[:, 0, :]) for b, d in sim.run(duration)]
    journal = np.concatenate([p[0] for p in parts])
    disk = np.concatenate([p[1] for p in parts])
    # response node (disk 1) x, y and both journals x, y: (n, 6)
    return np.column_stack([disk, journal.reshape(len(journal), -1)[:, :4]]), sim


def steady(speed_rpm, maneuver=None):
    w = speed_rpm * RPM
    m = maneuver or ManeuverState()
    return lambda t: Inputs(w, 0.0, m)


@pytest.mark.parametrize('casing', ['rigid', 'flexible'])
def test_full_order_kernel_equals_the_reference_solver(paper, casing):
    """Same model, same scheme.

    The compiled full-order kernel reproduces NewmarkSolver during a speed ramp under a steady
    maneuver (speed linear per frame, as the reference sees it). The iterates differ (stale damper
    tangents within a step, grid Jacobians), so agreement is to the solver tolerance accumulated
    over the run, not to the last bit. On the flexible casings the condensed Newton matrix is
    solved in its Woodbury form (12 DOFs, rank 8), on the rigid ones directly.
    """
    if casing == 'flexible':
        paper = load_model(REPO / 'config' / 'gas_generator.yaml', casing_model='flexible')
    m = ManeuverState.from_body([0.0, -3.0, 0.0], [50.0, 0, 0])
    rate = -2e4

    def inputs(t):
        return Inputs(30000 * RPM + rate * t, rate, m)

    from rotor_vib_node.solver.newmark import SolverSettings

    ref, _ = histories(paper, inputs, 0.006, 'reference')
    fast, _ = histories(
        paper, inputs, 0.006, 'full', settings=SolverSettings()
    )  # the reference's tolerances
    np.testing.assert_allclose(fast, ref, rtol=0, atol=2e-5 * np.abs(ref).max())


def test_a_prepared_inverse_that_does_not_match_the_operators_is_caught(paper):
    """The kernel checks most steps' residual by a bound that trusts the prepared inverse.

    Every call's first step computes the full residual as well; where the two disagree it checks
    every step in full. Here the engine is handed the factors of a neighbouring grid speed (a
    Jacobian about 2 % off in its speed): the response is still the right one, to the solver's
    tolerance, under a maneuver and a speed ramp.
    """
    m = ManeuverState.from_body([0.0, -3.0, 0.0], [50.0, 0, 0])
    rate = -2e4

    def inputs(t):
        return Inputs(30000 * RPM + rate * t, rate, m)

    right, _ = histories(paper, inputs, 0.004, 'reduced', dt=2e-5)
    sim = Simulation(paper, inputs, 25000.0, 2e-5, engine='reduced')
    engine = sim.engine
    honest = engine.factors
    engine.factors = lambda speed, level=0: honest(speed * 1.03, level)
    parts = [(b.journal_xy_m, d.xy_m[:, 0, :]) for b, d in sim.run(0.004)]
    wrong = np.column_stack(
        [
            np.concatenate([p[1] for p in parts]),
            np.concatenate([p[0] for p in parts]).reshape(-1, 4),
        ]
    )
    assert engine.factors(30000 * RPM)[0] is not honest(30000 * RPM)[0]
    np.testing.assert_allclose(wrong, right, rtol=0, atol=1e-6 * np.abs(right).max())


def spectrum_peak(x, rate):
    x = (x - x.mean()) * np.hanning(len(x))
    spec = np.abs(np.fft.rfft(x))
    return np.fft.rfftfreq(len(x), 1 / rate)[np.argmax(spec[1:]) + 1]


CASES = {
    '20000 rpm': (steady(20000), 0.04),
    '27000 rpm': (steady(27000), 0.04),
    '45000 rpm': (steady(45000), 0.03),
    '45000 rpm pitch 5 rad/s': (
        steady(45000, ManeuverState.from_body([0, -5.0, 0], [50.0, 0, 0])),
        0.03,
    ),
    'run-down 30000->24000 rpm': (
        lambda t: Inputs(30000 * RPM - 6000 * RPM / 0.04 * t, -6000 * RPM / 0.04),
        0.04,
    ),
}


@pytest.mark.parametrize('case', list(CASES))
def test_reduced_model_matches_the_full_order_model(paper, case):
    """Peak-to-peak, RMS and the dominant spectral peak agree within 1 %.

    Peak-to-peak and RMS (about the mean) at the response node and both bearings, and the dominant
    spectral peak at the same frequency, over the second half of the run.
    """
    inputs, duration = CASES[case]
    # at the real-time step (20 us, which passes the time-step convergence test at 45000 rpm)
    full, _ = histories(paper, inputs, duration, 'full', dt=2e-5)
    red, sim = histories(paper, inputs, duration, 'reduced', dt=2e-5)
    assert sim.engine.n < 40
    # the modified Newton iteration (grid Jacobians, no film position derivative) stays fast: about
    # 2 per step in steady operation, up to 3.6 in these start-up transients
    assert sim.iterations / sim.state.steps < 4.0
    assert_orbits_agree(full, red, 25000.0)


def assert_orbits_agree(ref, got, rate_hz=None):
    """Assert peak-to-peak and RMS of every column within 1 % over the second half.

    With ``rate_hz``, the dominant spectral peak in the same bin too.
    """
    half = len(ref) // 2
    for k in range(ref.shape[1]):
        f, r = ref[half:, k], got[half:, k]
        assert np.ptp(r) == pytest.approx(np.ptp(f), rel=0.01), k
        assert np.std(r) == pytest.approx(np.std(f), rel=0.01), k
        if rate_hz is not None:
            assert spectrum_peak(r, rate_hz) == pytest.approx(
                spectrum_peak(f, rate_hz), abs=rate_hz / (len(f) - half)
            )


def test_reduced_model_size_and_cutoff(paper):
    e = Engine(paper, 1e-5, reduced=True)
    rom = e.rom
    assert e.n == rom.n_modes + 8  # modes + the 8 nonlinear DOFs kept exactly
    assert rom.frequencies_hz.max() <= rom.cutoff_hz
    assert e.n <= 30
    # the nonlinear DOFs are physical coordinates of the reduced model
    np.testing.assert_array_equal(rom.T[rom.boundary_dofs][:, rom.n_modes:], np.eye(8))
    np.testing.assert_array_equal(rom.T[rom.boundary_dofs][:, : rom.n_modes], 0.0)


def test_speed_grid_is_prepared_ahead_and_shared(paper):
    e = Engine(paper, 1e-5, reduced=True, max_speed_rad_s=46000 * RPM)
    prepared = len(e._factors)
    assert prepared > 100
    e.factors(30000 * RPM)
    e.factors(12345 * RPM)
    assert len(e._factors) == prepared  # nothing factorised on the hot path
    assert abs(e.grid_speed(e.grid_index(20000 * RPM)) / (20000 * RPM) - 1) < 0.003


def test_a_steady_speed_is_stepped_on_its_own_jacobian(paper):
    """From a steady speed's second call on, the Jacobian at exactly that speed; same answer.

    45000 rpm is not a grid speed: the first call runs on the nearest grid point's Jacobian, the
    next ones on one factored at 45000 rpm (no speed offset left for the kernel to check), and
    the response is the grid-stepped one within the engine's tolerances. A ramp never uses it.
    """
    w = 45000 * RPM
    steady = Engine(paper, 2e-5, reduced=True, output_index=np.arange(8))
    gridded = Engine(paper, 2e-5, reduced=True, output_index=np.arange(8))
    assert steady.grid_speed(steady.grid_index(w)) != w
    runs = {}
    for name, e in (('steady', steady), ('gridded', gridded)):
        st = e.initial_state(Inputs(w))
        parts = []
        for k in range(40):
            if name == 'gridded':
                e._last_steady = None  # as if the speed had just changed: the grid's Jacobian
            parts.append(e.advance(st, 50, lambda t: Inputs(w)))
            if name == 'steady':
                assert (e._exact is not None) == (k >= 1)
        runs[name] = np.concatenate(parts)
    assert steady._exact[0] == w and gridded._exact is None
    peak = np.abs(runs['gridded']).max()
    assert np.abs(runs['steady'] - runs['gridded']).max() < 1e-5 * peak
    # a ramp: the speed differs from call to call
    ramp = Engine(paper, 2e-5, reduced=True, output_index=np.arange(8))
    st = ramp.initial_state(Inputs(w))
    for k in range(5):
        ramp.advance(st, 50, lambda t: Inputs(w - 1000.0 * t, -1000.0))
    assert ramp._exact is None


def test_python_fallback_gives_the_same_numbers(paper, tmp_path):
    """The kernel without numba (same code, interpreted) against the compiled one, a few steps."""
    import subprocess
    import sys

    code = (
        'import numpy as np, math\nfrom rotor_vib_node.model.assembly import load_model\n'
        'from rotor_vib_node.solver.engine import Engine\n'
        'from rotor_vib_node.solver.newmark import Inputs\n'
        f"m = load_model(r'{REPO / 'config' / 'gas_generator.yaml'}')\n"
        'e = Engine(m, 1e-5, reduced=True, output_index=np.arange(8))\n'
        'w = 27000 * 2 * math.pi / 60\nst = e.initial_state(Inputs(w))\n'
        'out = e.advance(st, 30, lambda t: Inputs(w))\n'
        "np.save(r'%s', out)\n"
    )
    results = []
    for flag in ('0', '1'):
        path = tmp_path / f'out{flag}.npy'
        env = {**__import__('os').environ, 'ROTOR_VIB_NO_NUMBA': flag}
        r = subprocess.run(
            [sys.executable, '-c', code % path],
            env=env,
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert r.returncode == 0, r.stderr
        results.append(np.load(path))
    np.testing.assert_allclose(results[0], results[1], rtol=1e-9, atol=1e-15)


def test_state_saved_and_restored_continues_identically(paper, tmp_path):
    """Stepping in increments of any length, with a save/restore in between.

    Continues the same motion (to the solver tolerance: each call restarts the first-guess
    extrapolation and the residual scale).
    """
    from rotor_vib_node.solver.newmark import RotorState

    w = 27000 * RPM
    a = Engine(paper, 2e-5, reduced=True, output_index=np.arange(8))
    st = a.initial_state(Inputs(w))
    a.advance(st, 37, lambda t: Inputs(w))
    st.save(tmp_path / 'state.npz')
    straight = a.advance(st, 63, lambda t: Inputs(w))
    b = Engine(paper, 2e-5, reduced=True, output_index=np.arange(8))
    restored = RotorState.load(tmp_path / 'state.npz')
    parts = [b.advance(restored, n, lambda t: Inputs(w)) for n in (1, 20, 42)]
    np.testing.assert_allclose(
        np.concatenate(parts), straight, rtol=0, atol=1e-6 * np.abs(straight).max()
    )
    assert restored.steps == st.steps and restored.t == pytest.approx(st.t)


def test_bench_command_prints_the_documented_json():
    import json
    import subprocess
    import sys

    r = subprocess.run(
        [sys.executable, '-m', 'rotor_vib_node.cli', 'bench', '--quick', '--json', '--profile'],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data['dt_s'] == 2e-5
    assert [v['name'] for v in data['variants']] == ['naive', 'full', 'reduced', 'modal']
    for v in data['variants']:
        assert set(v) >= {'name', 'steps_per_s', 'rtf', 'ratio_to_baseline', 'peak_rss_mb'}
        assert v['steps_per_s'] > 0 and v['rtf'] == pytest.approx(v['steps_per_s'] * 2e-5)
    assert data['variants'][0]['ratio_to_baseline'] == 1.0
    f = data['frames']
    assert {'median_ms', 'p99_ms', 'max_ms'} <= set(f)
    assert len(f['p99_per_ramp_ms']) == f['ramps'] == 3  # the median of three ramps' p99s
    assert f['p99_ms'] == pytest.approx(float(np.median(f['p99_per_ramp_ms'])))
    assert f['max_ms'] >= max(f['p99_per_ramp_ms']) and f['frames'] >= 3 * 199
    assert [r['case'] for r in data['scaling']] == ['paper mesh', 'mesh 2x', 'mesh 4x', '2x balls']
    assert data['scaling'][1]['dof'] > data['scaling'][0]['dof']
    assert [r['faults'] for r in data['faults'][:2]] == ['none (1 ms frames)', 'all at once']
    for r in data['faults']:
        assert r['rtf_best'] >= r['rtf'] > 0 and r['iterations_per_step'] >= 1
    # the casings with the full sensor set, healthy, with every fault and with one, at 25.6 and
    # 51.2 kHz, by the Newmark engine (two steps a sample) and the exponential one (one a sample,
    # at most 19.6 us: two at 25.6 kHz)
    rows = data['sensors']
    cases = [(25600.0, 'none'), (51200.0, 'none'), (25600.0, 'every type'),
             (51200.0, 'every type'), (51200.0, 'outer_race_spall')]
    assert [(r['engine'], r['sensor_rate_hz'], r['faults']) for r in rows] == [
        (e, *c) for e in ('reduced', 'modal') for c in cases]
    for r in rows:
        assert r['rtf_best'] >= r['rtf'] > 0 and r['channels'] == 8
        steps = 2 if r['engine'] == 'reduced' or r['sensor_rate_hz'] == 25600.0 else 1
        assert r['internal_step_s'] == pytest.approx(1 / steps / r['sensor_rate_hz'])
    # the health-monitoring configuration built up ingredient by ingredient (the casings add
    # DOFs, and the sensors the modes up to their Nyquist; the crack's boundary DOFs take the
    # place of interior modes below it), the increments over the named rows; costs are figures
    ing = data['ingredients']
    assert [r['base'] for r in ing[:5]] == [None, 0, 1, 2, 3]
    assert ing[2]['dof'] > ing[1]['dof'] and ing[3]['dof'] > ing[2]['dof']
    assert ing[4]['dof'] >= ing[3]['dof']
    assert len(ing) == 5 + len(data['faults']) - 2  # and each fault type alone
    for r in ing[1:]:
        assert r['increment_us'] == pytest.approx(r['us_per_step'] - ing[r['base']]['us_per_step'])
    assert ing[1]['internal_step_s'] == pytest.approx(0.5 / 51200)
    assert [(b['engine'], b['threads']) for b in data['batched']] == [
        ('reduced', 1), ('reduced', 2), ('modal', 1), ('modal', 2)]
    for b in data['batched']:
        assert b['rotor_steps_per_s_best'] >= b['rotor_steps_per_s'] > 0 and b['rotors'] == 16
    # the targets are printed against this run's figures
    from rotor_vib_node.bench import target_figures

    figures = target_figures(data)
    assert figures['hm_rtf'] == rows[3]['rtf'] and figures['p99_ms'] == data['frames']['p99_ms']
    assert figures['hm_rtf_auto'] == rows[8]['rtf']
    assert figures['hm_one_fault_rtf'] == rows[9]['rtf']
    assert figures['healthy_rtf'] == max(v['rtf'] for v in data['variants'][2:])
    # the kernel's phases in three configurations, Python between frames last
    from rotor_vib_node.solver import kernel_profile

    assert [r['case'] for r in data['profile']][0] == 'healthy, rigid casings'
    assert [r['kernel'] for r in data['profile']] == ['newmark'] * 3 + ['modal'] * 2
    for r in data['profile']:
        assert list(r['phases_us']) == kernel_profile.phases(r['kernel']) + [
            kernel_profile.OUTSIDE]
        assert min(r['phases_us'].values()) >= 0 and r['phases_us']['forces'] > 0
        assert r['us_per_step_plain'] > 0 and r['us_per_step_instrumented'] > 0


def test_engines_output_their_own_accelerations():
    """``output_index`` entries n_dof + i: DOF i's acceleration, Newmark's own.

    The compiled full-order engine's equal the reference solver's; they obey the trapezoidal rule
    with the displacements (q_{n+1} - 2 q_n + q_{n-1} = h^2 / 4 (a_{n+1} + 2 a_n + a_{n-1})); an
    index with an acceleration before a displacement is refused.
    """
    import sys

    sys.path.insert(0, str(REPO / 'tests'))
    from rotors import small_nonlinear
    from rotor_vib_node.model.assembly import assemble
    from rotor_vib_node.model.definition import parse_rotor
    from rotor_vib_node.solver.newmark import SolverSettings
    from rotor_vib_node.solver.engines import make_stepper

    model = assemble(parse_rotor(small_nonlinear(), 'small'))
    w, h, n = 15000 * RPM, 1e-5, model.n_dof
    idx = np.r_[0, 1, n, n + 1]
    runs = {}
    for engine in ('reference', 'full'):
        e = make_stepper(engine, model, h, output_index=idx,
                         settings=SolverSettings(rtol=1e-10, qtol=1e-10))
        st = e.initial_state(Inputs(w))
        runs[engine] = np.concatenate([e.advance(st, 100, lambda t: Inputs(w)) for _ in range(5)])
    ref, fast = runs['reference'][:, 2:4], runs['full'][:, 2:4]
    assert np.abs(ref).max() > 10.0  # m/s^2: the start from rest at 15000 rpm
    assert np.abs(fast - ref).max() < 1e-6 * np.abs(ref).max()
    q, a = runs['full'][:, 0], runs['full'][:, 2]
    lhs = q[2:] - 2 * q[1:-1] + q[:-2]
    rhs = h * h / 4 * (a[2:] + 2 * a[1:-1] + a[:-2])
    assert np.abs(lhs - rhs).max() < 1e-9 * np.abs(lhs).max()
    with pytest.raises(ValueError):
        make_stepper('full', model, h, output_index=np.r_[n, 0])
