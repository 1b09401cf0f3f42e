"""Parameter sweeps on Dask.

``rotor-vib sweep SWEEP.yaml --out DIR`` and ``rotor-vib bifurcation``.

A sweep file names a base scenario and the axes to vary::

    name: smoke
    base_scenario: ../scenarios/steady_20000_roll_1.yaml   # relative to the sweep file
    duration_s: 0.1            # each case's length (default: the base scenario's)
    transient_s: 0.05          # discarded before the outputs are taken (default: half of it)
    outputs: summary           # summary (Poincare samples, spectrum peaks: .npz, manifest) or bag
    sampling: grid             # grid (every combination) or random (n_cases draws, seeded)
    seed: 1
    n_cases: 10                # random only
    axes:                      # lists (grid) or {min, max} (random)
      speed_rpm: [10000, 20000]
      roll_rate_rad_s: [1.0, 5.0]      # also pitch_rate_rad_s (a pull-up for > 0), yaw_rate_rad_s,
      velocity_m_s: [50.0]             #   unbalance_scale, maneuver_model (a list of names)

Every case writes its own output (``case_NNNN.npz`` or ``case_NNNN/`` bag) and a line to
``manifest.jsonl`` (parameters, seed, status, timings, software version). A rerun of the same
command skips the finished cases and retries the failed ones, so a sweep interrupted or with a
crashed worker is completed by running it again; within a run, Dask reschedules the tasks of a
worker that dies. Runs on a LocalCluster of all cores (started and stopped here) or on
``--scheduler ADDRESS``.
"""

from __future__ import annotations

import itertools
import json
import os
from pathlib import Path
import time
from typing import Any

import numpy as np

from . import __version__
from .errors import ConfigError, RotorVibError
from .units import RAD_S_PER_RPM as RPM
from .validation import check_number, Fields, load_yaml

AXES = (
    'speed_rpm',
    'roll_rate_rad_s',
    'pitch_rate_rad_s',
    'yaw_rate_rad_s',
    'velocity_m_s',
    'unbalance_scale',
    'maneuver_model',
)


def load_sweep(path: str | Path) -> dict:
    """Validate a sweep file; returns a plain dict (sent to the workers)."""
    path = str(path)
    f = Fields(load_yaml(path), path)
    base = f.text('base_scenario')
    base_path = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), base))
    if not os.path.isfile(base_path):
        raise ConfigError(path, 'base_scenario', f'no such file: {base_path}')
    sweep = {
        'name': f.text('name'),
        'source': path,
        'base_scenario': base_path,
        'duration_s': f.number('duration_s', 0.0, nonnegative=True, maximum=600.0) or None,
        'transient_s': f.number('transient_s', -1.0, minimum=-1.0),
        'outputs': f.text('outputs', 'summary', choices=('summary', 'bag')),
        'sampling': f.text('sampling', 'grid', choices=('grid', 'random')),
        'seed': f.integer('seed', 0, minimum=0),
        'n_cases': f.integer('n_cases', 10, minimum=1, maximum=100000),
    }
    axes = f.sub('axes')
    values: dict[str, Any] = {}
    for key in list(axes.data):
        if key not in AXES:
            raise ConfigError(path, f'axes.{key}', f'unknown axis (known: {", ".join(AXES)})')
        raw = axes.raw(key)
        if key == 'maneuver_model':
            items = raw if isinstance(raw, list) else [raw]
            for i, v in enumerate(items):
                if v not in ('consistent', 'paper'):
                    raise ConfigError(
                        path, f'axes.{key}[{i}]', f'expected consistent or paper, got {v!r}'
                    )
            values[key] = items
        elif isinstance(raw, dict) and sweep['sampling'] == 'grid':
            raise ConfigError(
                path,
                f'axes.{key}',
                'a grid needs a list of values ({min, max} is for sampling: random)',
            )
        elif sweep['sampling'] == 'random' and isinstance(raw, dict):
            r = axes.sub(key)
            lo, hi = r.number('min'), r.number('max')
            r.done()
            if hi < lo:
                raise ConfigError(path, f'axes.{key}', 'max must not be below min')
            values[key] = {'min': lo, 'max': hi}
        else:
            values[key] = axes.numbers(key) if isinstance(raw, list) else [axes.number(key)]
    axes.done()
    if not values:
        raise ConfigError(path, 'axes', 'no axis to vary')
    f.done()
    sweep['axes'] = values
    sweep['cases'] = make_cases(sweep)
    return sweep


def make_cases(sweep: dict) -> list[dict]:
    """Return the cases of a validated sweep (grid or seeded random sampling)."""
    axes = sweep['axes']
    if sweep['sampling'] == 'grid':
        for k, v in axes.items():
            if isinstance(v, dict):
                raise ConfigError(sweep['source'], f'axes.{k}', 'a grid needs a list of values')
        names = list(axes)
        return [dict(zip(names, combo)) for combo in itertools.product(*(axes[n] for n in names))]
    rng = np.random.default_rng(sweep['seed'])
    cases = []
    for _ in range(sweep['n_cases']):
        c = {}
        for k, v in axes.items():
            if isinstance(v, dict):
                c[k] = float(rng.uniform(v['min'], v['max']))
            else:
                c[k] = v[int(rng.integers(len(v)))]
        cases.append(c)
    return cases


def case_scenario(base_path: str, case: dict, duration_s: float | None):
    """Return the base scenario with a case's values.

    Constant speed, a steady maneuver in REP-103 body rates.
    """
    from .scenario import load_scenario

    sc = load_scenario(base_path)
    bounds = {
        'speed_rpm': (0.0, 2e5),
        'roll_rate_rad_s': (-20.0, 20.0),
        'pitch_rate_rad_s': (-20.0, 20.0),
        'yaw_rate_rad_s': (-20.0, 20.0),
        'velocity_m_s': (-1000.0, 1000.0),
        'unbalance_scale': (0.0, 1e3),
    }
    for key, (lo, hi) in bounds.items():
        if key in case:
            check_number('case', key, case[key], minimum=lo, maximum=hi)
    if duration_s:
        sc.duration_s = duration_s
    if 'speed_rpm' in case:
        sc.speed_times_s, sc.speeds_rpm = [0.0], [float(case['speed_rpm'])]
    if 'unbalance_scale' in case:
        sc.unbalance_scale = float(case['unbalance_scale'])
    if 'maneuver_model' in case:
        sc.maneuver_model = case['maneuver_model']
    keys = ('roll_rate_rad_s', 'pitch_rate_rad_s', 'yaw_rate_rad_s', 'velocity_m_s')
    if any(k in case for k in keys):
        w = list(sc.angular_velocity_body[0]) if sc.maneuver_times_s else [0.0, 0.0, 0.0]
        v = list(sc.velocity_body[0]) if sc.maneuver_times_s else [0.0, 0.0, 0.0]
        if 'roll_rate_rad_s' in case:
            w[0] = float(case['roll_rate_rad_s'])
        if 'pitch_rate_rad_s' in case:
            w[1] = -float(case['pitch_rate_rad_s'])  # a pull-up (nose up) is q < 0 in REP-103
        if 'yaw_rate_rad_s' in case:
            w[2] = float(case['yaw_rate_rad_s'])
        if 'velocity_m_s' in case:
            v[0] = float(case['velocity_m_s'])
        sc.maneuver_times_s, sc.angular_velocity_body, sc.velocity_body = [0.0], [w], [v]
    return sc


def run_case(case_id: int, case: dict, sweep: dict, out: str) -> dict:
    """Run one case and write its output.

    Returns its manifest line (never raises: failures are reported).
    """
    t0 = time.time()
    line = {
        'case': case_id,
        'params': case,
        'seed': sweep['seed'],
        'version': __version__,
        'worker_pid': os.getpid(),
    }
    try:
        sc = case_scenario(sweep['base_scenario'], case, sweep['duration_s'])
        if sweep['outputs'] == 'bag':
            from .offline import simulate_to_bag

            s = simulate_to_bag(sc, Path(out) / f'case_{case_id:04d}')
            line['result'] = {'output_samples': s['output_samples']}
        else:
            line['result'] = _summary_case(sc, sweep, Path(out) / f'case_{case_id:04d}.npz')
        line['status'] = 'done'
    except Exception as err:  # noqa: BLE001 - a failing case is reported, the sweep goes on
        line['status'] = 'failed'
        line['error'] = f'{type(err).__name__}: {err}'
    line['wall_s'] = time.time() - t0
    return line


def _summary_case(sc, sweep: dict, npz: Path) -> dict:
    from .analysis.signals import amplitude_spectrum, once_per_rev, spectral_peaks
    from .offline import build_simulation

    sim = build_simulation(sc)
    transient = sweep['transient_s'] if sweep['transient_s'] >= 0 else 0.5 * sc.duration_s
    parts = [
        (b.start_time_s, b.sample_period_s, b.shaft_angle_rad, d.xy_m[:, 0, :])
        for b, d in sim.run(sc.duration_s)
    ]
    t = np.concatenate([s + np.arange(len(p)) * dt for s, dt, p, _ in parts])
    psi = np.concatenate([p for _, _, p, _ in parts])
    xy = np.concatenate([x for *_, x in parts])
    keep = t >= transient
    t, psi, xy = t[keep], psi[keep], xy[keep]
    tp, xp, yp = once_per_rev(t, psi, xy[:, 0], xy[:, 1])
    freqs, amp = amplitude_spectrum(xy[:, 0], sc.output_sample_rate_hz)
    f_rot = sc.speeds_rpm[-1] / 60.0
    peaks = spectral_peaks(freqs, amp, n=6, rotation_hz=f_rot)
    np.savez(npz, poincare_x_m=xp, poincare_y_m=yp, spectrum_hz=freqs, spectrum_m=amp)
    return {
        'poincare_points': int(len(xp)),
        'rms_x_um': float(np.std(xy[:, 0]) * 1e6),
        'pp_x_um': float(np.ptp(xy[:, 0]) * 1e6),
        'poincare_spread_um': float(np.hypot(np.ptp(xp), np.ptp(yp)) * 1e6) if len(xp) else 0.0,
        'peaks': [
            {'frequency_hz': p.frequency_hz, 'amplitude_um': p.amplitude * 1e6, 'label': p.label}
            for p in peaks
        ],
    }


def read_manifest(out: Path, key: str = 'case') -> dict[int, dict]:
    """Return the latest line of every case (or ``key``: a dataset's run) in the manifest.

    A line cut short by a killed process (the last, unterminated) is ignored: its task runs again.
    """
    lines = {}
    path = Path(out) / 'manifest.jsonl'
    if path.exists():
        for text in path.read_text().splitlines():
            if text.strip():
                try:
                    rec = json.loads(text)
                except json.JSONDecodeError:
                    continue
                lines[int(rec[key])] = rec
    return lines


def eta(k: int, total: int, elapsed_s: float, since_first_s: float | None, noun: str) -> str:
    """Return the rate and time left after ``k`` of ``total`` lines.

    Measured from the first line on (``since_first_s``): the first run of a process pays for
    loading or compiling the kernels, which the others do not, so a rate over it would
    overstate the time left (5 x, issue 29). After the first line only the time taken is known.
    """
    if since_first_s is None or k < 2 or since_first_s <= 0:
        return f'first after {elapsed_s:.0f} s (set-up and compilation included)'
    rate = (k - 1) / since_first_s
    return f'{rate * 60:.1f} {noun}s/min, ~{(total - k) / rate:.0f} s left'


def run_tasks(
    tasks: list,
    fn,
    manifest_path: Path,
    key_prefix: str,
    noun: str,
    scheduler: str | None = None,
    n_workers: int | None = None,
    progress=print,
    describe=None,
    total: int | None = None,
) -> dict:
    """Run ``fn(task_id, *args)`` for every ``(task_id, args)`` of ``tasks`` on Dask.

    ``fn`` returns its manifest line (a dict with ``status``: done or failed, and ``noun``: the
    task's id), or a list of them (a task that did several), appended to ``manifest_path`` as it
    finishes, with a progress line each (``describe(line)`` adds to it; ``total``: the lines to
    expect, default one a task). A LocalCluster of
    ``n_workers`` processes (all cores) is started and stopped here unless ``scheduler`` names
    one; Dask reruns a dead worker's tasks elsewhere.
    Returns the counts of done and failed tasks.
    """
    from distributed import as_completed, Client, LocalCluster

    counts = {'done': 0, 'failed': 0}
    if not tasks:
        return counts
    t0 = time.time()
    cluster = None
    if scheduler is None:
        cluster = LocalCluster(
            n_workers=n_workers or os.cpu_count() or 1,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=40,
        )
    try:
        with Client(scheduler or cluster) as client:
            futures = [
                client.submit(fn, i, *args, key=f'{key_prefix}-{i}', pure=False)
                for i, args in tasks
            ]
            total = total or len(tasks)
            k = 0
            first = None  # when the first line came: the rate is measured from there
            with open(manifest_path, 'a', encoding='utf-8') as manifest:
                for fut in as_completed(futures):
                    result = fut.result()
                    for line in result if isinstance(result, list) else [result]:
                        k += 1
                        manifest.write(json.dumps(line) + '\n')
                        manifest.flush()
                        counts[line['status']] += 1
                        failed = line['status'] == 'failed'
                        extra = describe(line) if describe and not failed else ''
                        now = time.time()
                        progress(
                            f'  [{k}/{total}] {noun} {line[noun]} {line["status"]}'
                            f'{" (" + line["error"] + ")" if failed else ""}{extra}; '
                            + eta(k, total, now - t0, None if first is None else now - first,
                                  noun)
                        )
                        first = now if first is None else first
    finally:
        if cluster is not None:
            cluster.close()
    return counts


def run_sweep(
    sweep: dict,
    out: str | Path,
    scheduler: str | None = None,
    n_workers: int | None = None,
    progress=print,
) -> dict:
    """Run the cases not yet done (module docstring); returns counts and timings."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / 'sweep.json').write_text(
        json.dumps({k: v for k, v in sweep.items() if k != 'cases'}, indent=2)
    )
    done = {c for c, rec in read_manifest(out).items() if rec.get('status') == 'done'}
    pending = [(i, c) for i, c in enumerate(sweep['cases']) if i not in done]
    total = len(sweep['cases'])
    progress(
        f'sweep {sweep["name"]}: {total} cases, {len(done)} already done, {len(pending)} to run'
    )
    t0 = time.time()
    counts = run_tasks(
        [(i, (c, sweep, str(out))) for i, c in pending],
        run_case,
        out / 'manifest.jsonl',
        f'{sweep["name"]}-case',
        'case',
        scheduler,
        n_workers,
        progress,
    )
    final = read_manifest(out)
    return {
        'cases': total,
        'ran': len(pending),
        'done': counts['done'],
        'failed': counts['failed'],
        'all_done': all(final.get(i, {}).get('status') == 'done' for i in range(total)),
        'wall_s': time.time() - t0,
    }


def bifurcation(
    maneuver: str,
    rates,
    speeds_rpm,
    out: str | Path,
    duration_s: float = 0.6,
    transient_s: float = 0.4,
    velocity_m_s: float = 50.0,
    scheduler: str | None = None,
    n_workers: int | None = None,
    progress=print,
    batched: bool = False,
) -> dict:
    """Figs. 9, 15, 21: Poincare samples of disk 1 x against speed for each maneuver rate.

    Writes a PNG and a JSON. ``batched``: all speeds of a rate stepped together in this process
    (:func:`poincare_batched`) instead of one Dask task per speed.
    """
    if maneuver not in ('roll', 'pitch', 'yaw'):
        raise RotorVibError(f'maneuver must be roll, pitch or yaw, got {maneuver!r}')
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    figure = {}
    for rate in rates:
        if batched:
            t0 = time.time()
            pts = poincare_batched(
                speeds_rpm,
                maneuver,
                float(rate),
                duration_s,
                transient_s,
                velocity_m_s,
                threads=n_workers or 2,
            )
            figure[rate] = [(float(sp), xy[0]) for sp, xy in zip(speeds_rpm, pts)]
            progress(
                f'{maneuver} {rate:g} rad/s: {len(speeds_rpm)} speeds batched in '
                f'{time.time() - t0:.1f} s'
            )
        else:
            sweep = _bifurcation_sweep(maneuver, rate, speeds_rpm, duration_s, transient_s,
                                       velocity_m_s)
            figure[rate] = _poincare_by_sweep(sweep, out, scheduler, n_workers, progress)
    png = _bifurcation_figure(figure, maneuver, rates, velocity_m_s, out)
    data = {
        str(rate): [
            {'speed_rpm': s, 'poincare_x_um': (xs * 1e6).tolist()} for s, xs in figure[rate]
        ]
        for rate in rates
    }
    (out / f'bifurcation_{maneuver}.json').write_text(json.dumps(data))
    return {'figure': str(png), 'rates': list(rates), 'speeds': len(speeds_rpm)}


def _bifurcation_sweep(maneuver: str, rate: float, speeds_rpm, duration_s: float,
                       transient_s: float, velocity_m_s: float) -> dict:
    """Return the sweep of one maneuver rate: a case per speed on the packaged steady scenario."""
    from .scenario import default_rotor_path

    base = Path(default_rotor_path()).parent / 'scenarios' / 'steady_20000_roll_1.yaml'
    return {
        'name': f'bifurcation_{maneuver}_{rate:g}',
        'source': 'bifurcation',
        'base_scenario': str(base),
        'duration_s': duration_s,
        'transient_s': transient_s,
        'outputs': 'summary',
        'sampling': 'grid',
        'seed': 0,
        'axes': {},
        'cases': [
            {
                'speed_rpm': float(s),
                f'{maneuver}_rate_rad_s': float(rate),
                'velocity_m_s': velocity_m_s,
            }
            for s in speeds_rpm
        ],
    }


def _poincare_by_sweep(sweep: dict, out: Path, scheduler, n_workers, progress) -> list:
    """Run ``sweep`` (one Dask task per speed); return its (speed rpm, Poincare x m) points."""
    case_dir = out / sweep['name']
    summary = run_sweep(sweep, case_dir, scheduler, n_workers, progress)
    if not summary['all_done']:
        raise RotorVibError(
            f'{sweep["name"]}: some cases failed, see {case_dir / "manifest.jsonl"}'
        )
    pts = []
    for i, c in enumerate(sweep['cases']):
        with np.load(case_dir / f'case_{i:04d}.npz') as d:
            pts.append((c['speed_rpm'], d['poincare_x_m'].copy()))
    return pts


def _bifurcation_figure(figure: dict, maneuver: str, rates, velocity_m_s: float,
                        out: Path) -> Path:
    """Draw the bifurcation diagram of each rate; return the PNG's path."""
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(rates), 1, figsize=(10, 3.6 * len(rates)), squeeze=False)
    for ax, rate in zip(axes[:, 0], rates):
        for speed, xs in figure[rate]:
            ax.plot(np.full(len(xs), speed), xs * 1e6, 'k.', ms=1.5)
        ax.set_title(
            f'bifurcation diagram, {maneuver} {rate:g} rad/s, v = {velocity_m_s:g} m/s (disk 1, '
            'once per rev)'
        )
        ax.set_xlabel('speed (rpm)')
        ax.set_ylabel('x (um)')
    fig.tight_layout()
    png = out / f'bifurcation_{maneuver}.png'
    fig.savefig(png, dpi=120)
    plt.close(fig)
    return png


def poincare_batched(
    speeds_rpm,
    maneuver: str,
    rate: float,
    duration_s: float,
    transient_s: float,
    velocity_m_s: float = 50.0,
    h: float = 1e-5,
    threads: int = 2,
    chunk_steps: int = 2000,
):
    """Return Poincare samples of disk 1 (x, y) for many steady speeds stepped together.

    In one process (:func:`rotor_vib_node.solver.fastkernel.run_batch`, numba threads): one model,
    one reduction, one kernel for all speeds, the maneuver matrices shared, a Jacobian per speed
    from the engine's grid. Returns a list of (x, y) arrays, one per speed.
    """
    from .analysis.signals import once_per_rev
    from .model.assembly import load_model
    from .model.maneuver import ManeuverState
    from .scenario import default_rotor_path
    from .solver.engine import Batch, Engine
    from .solver.simulation import OutputLayout

    model = load_model(default_rotor_path())
    disk = OutputLayout.of(model).disk_dofs[0]
    body = {'roll': [rate, 0.0, 0.0], 'pitch': [0.0, -rate, 0.0], 'yaw': [0.0, 0.0, rate]}[
        maneuver
    ]
    batch = Batch(
        Engine(model, h, reduced=True, output_index=np.array(disk)),
        np.asarray(speeds_rpm, float) * RPM,
        ManeuverState.from_body(body, [velocity_m_s, 0.0, 0.0]),
    )
    n_rot = len(batch.speeds)
    total = int(round(duration_s / h))
    keep_from = int(round(transient_s / h))
    xs = [[] for _ in range(n_rot)]
    ys = [[] for _ in range(n_rot)]
    ps = [[] for _ in range(n_rot)]
    done = 0
    while done < total:
        n = min(chunk_steps, total - done)
        OUT = batch.advance(n, threads)
        if done + n > keep_from:
            a0 = max(0, keep_from - done)
            for r in range(n_rot):
                xs[r].append(OUT[r, a0:, 0])
                ys[r].append(OUT[r, a0:, 1])
                ps[r].append(OUT[r, a0:, -1])
        done += n
    out = []
    for r in range(n_rot):
        x, y, psi = np.concatenate(xs[r]), np.concatenate(ys[r]), np.concatenate(ps[r])
        _, xp, yp = once_per_rev(np.arange(len(x)) * h, psi, x, y)
        out.append((xp, yp))
    return out
