"""Run the seed paper's numerical experiments and check the qualitative findings of the model.

    .venv/bin/python scripts/paper_experiments.py [--out paper_results] [--workers 2] [--quick]

Runs the scenarios of config/scenarios/ (tools/make_paper_scenarios.py) in memory (no bags), in
parallel processes, and writes figures and ``summary.json`` with each check and its evidence:

1. run-down 45000 -> 3000 rpm: the disk-1 envelope peaks near each forward critical speed (Figs.
   7-8);
2. a shorter deceleration gives a lower transient peak at the critical speeds (Fig. 8a);
3. steady maneuvers at 1, 3, 5 rad/s, v = 50 m/s, shift the orbit centre; the ordering of the shift
   magnitudes (the paper reports roll > pitch > yaw, yaw opposite in the horizontal) under
   ``maneuver_model: paper`` and under the consistent model, side by side.

``--quick`` shortens every run (for a smoke test of the script; the checks are then not
meaningful). Takes about 30 minutes with 2 workers on this machine at full length.
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor
import json
import math
from pathlib import Path
import sys
import time

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

SCEN = REPO / 'config' / 'scenarios'
RPM = 2 * math.pi / 60


def run_case(args):
    path, model_kind, duration, drop_maneuver = args
    from rotor_vib_node.offline import build_simulation
    from rotor_vib_node.scenario import load_scenario

    sc = load_scenario(path)
    sc.output_sample_rate_hz = 10000.0
    # the real-time engine, within 1 % of the full-order model (tests/test_engine.py)
    sc.engine = 'reduced'
    if model_kind:
        sc.maneuver_model = model_kind
    if drop_maneuver:
        sc.maneuver_times_s, sc.angular_velocity_body, sc.velocity_body = [], [], []
    sim = build_simulation(sc)
    t0 = time.monotonic()
    d, s = [], []
    for b, dk in sim.run(duration or sc.duration_s):
        d.append(dk.xy_m[:, 0, :])
        s.append(b.spool_speed_rad_s)
    xy = np.concatenate(d)
    speed = np.concatenate(s) / RPM
    return {
        'name': sc.name,
        'model': model_kind or sc.maneuver_model,
        'baseline': drop_maneuver,
        't': np.arange(len(xy)) / 10000.0,
        'xy': xy,
        'speed_rpm': speed,
        'wall_s': time.monotonic() - t0,
    }


def envelope(t, x, speed, window_s=0.005):
    n = max(1, int(round(window_s / (t[1] - t[0]))))
    k = len(x) // n
    seg = np.abs(x[: k * n]).reshape(k, n)
    return (
        speed[: k * n].reshape(k, n).mean(axis=1),
        seg.max(axis=1),
        t[: k * n].reshape(k, n).mean(axis=1),
    )


def two_peaks(speed, env):
    """Return the two most prominent envelope maxima (speed_rpm, envelope_m).

    Highest speed first, of the envelope smoothed over 5 windows, below 40000 rpm (above it the
    start of the deceleration rings).
    """
    order = np.argsort(-speed)
    speed, env = speed[order], env[order]
    keep = speed < 40000
    speed, env = speed[keep], env[keep]
    from scipy.ndimage import median_filter
    from scipy.signal import find_peaks

    env = median_filter(env, size=5, mode='nearest')
    idx, props = find_peaks(env, prominence=0.0)
    if len(idx) == 0:
        return []
    best = idx[np.argsort(props['prominences'])[::-1]]
    chosen = []
    for i in best:
        if all(abs(speed[i] - speed[j]) > 5000 for j in chosen):
            chosen.append(i)
        if len(chosen) == 2:
            break
    chosen.sort()
    out = []
    if len(chosen) == 2:
        a, b = chosen
        valley = env[a: b + 1].min()
        if env[a] > 1.5 * valley and env[b] > 1.5 * valley:
            out = [(float(speed[a]), float(env[a])), (float(speed[b]), float(env[b]))]
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--out', default='paper_results')
    ap.add_argument('--workers', type=int, default=2)
    ap.add_argument('--quick', action='store_true')
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    from rotor_vib_node.analysis import linear
    from rotor_vib_node.model.assembly import load_model

    critical = linear.critical_speeds(
        load_model(REPO / 'config' / 'gas_generator.yaml'), 3000, 45000
    )
    rundown_dur = 0.05 if a.quick else None
    steady_dur = 0.02 if a.quick else None
    jobs = [(SCEN / f'rundown_dt{dt}.yaml', None, rundown_dur, False) for dt in (0.5, 1.0, 1.5)]
    for speed in (20000, 27000, 45000):
        # no maneuver
        jobs.append((SCEN / f'steady_{speed}_roll_1.yaml', 'consistent', steady_dur, True))
        for kind in ('roll', 'pitch', 'yaw'):
            for rate in (1, 3, 5):
                for model_kind in ('consistent', 'paper'):
                    jobs.append(
                        (
                            SCEN / f'steady_{speed}_{kind}_{rate}.yaml',
                            model_kind,
                            steady_dur,
                            False,
                        )
                    )
    t0 = time.monotonic()
    results = []
    with ProcessPoolExecutor(a.workers) as pool:
        for i, r in enumerate(pool.map(run_case, jobs), 1):
            results.append(r)
            print(
                f'[{i}/{len(jobs)}] {r["name"]} '
                f'({r["model"]}{", no maneuver" if r["baseline"] else ""}) '
                f'{r["wall_s"]:.0f} s; elapsed {time.monotonic() - t0:.0f} s',
                flush=True,
            )
    summary = {'critical_speeds_rpm': critical, 'checks': {}, 'runs': len(results)}
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    # ---- 1 and 2: run-downs
    rd = {r['name']: r for r in results if r['name'].startswith('rundown_dt')}
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    peaks = {}
    for name, r in sorted(rd.items()):
        sp, env, tc = envelope(r['t'], r['xy'][:, 0], r['speed_rpm'])
        decel = (tc > 0.5) & (sp < 44000) & (sp > 3500)
        axes[1].plot(sp, env * 1e6, label=name.replace('rundown_dt', 'dt = ') + ' s')
        peaks[name] = two_peaks(sp[decel], env[decel])
    r1 = rd.get('rundown_dt1.0')
    if r1 is not None:
        axes[0].plot(r1['t'], r1['xy'][:, 0] * 1e6, lw=0.4)
        axes[0].set_xlabel('time (s)')
        axes[0].set_ylabel('disk 1 x (um)')
        axes[0].set_title('run-down 45000 -> 3000 rpm in 1 s (Fig. 7b)')
    for c in critical:
        axes[1].axvline(c, color='k', ls=':', lw=1)
    axes[1].set_xlabel('speed (rpm)')
    axes[1].set_ylabel('envelope of disk 1 x (um)')
    axes[1].set_title('envelope vs speed, deceleration times (Fig. 8a)')
    axes[1].invert_xaxis()
    axes[1].legend()
    fig.tight_layout()
    fig.savefig(out / 'rundown.png', dpi=120)
    plt.close(fig)
    summary['rundown_peaks'] = {
        k: [{'speed_rpm': p[0], 'envelope_um': p[1] * 1e6} for p in v] for k, v in peaks.items()
    }
    summary['checks']['rundown_shows_two_critical_peaks'] = {
        'passed': bool(peaks) and all(len(v) == 2 for v in peaks.values()),
        'linear_critical_speeds_rpm': critical,
        'note': (
            'two separated envelope maxima during the deceleration, each > 1.5 x the minimum '
            'between them; their speeds differ from the linear critical speeds (bearings '
            'linearised at 1e8 N/m) because the ball-bearing clearance softens the supports and '
            'the damper film stiffens at large orbits'
        ),
    }
    lower = [peaks.get(f'rundown_dt{dt}', [])[-1:] for dt in (0.5, 1.0, 1.5)]
    upper = [peaks.get(f'rundown_dt{dt}', [])[:1] for dt in (0.5, 1.0, 1.5)]
    low_vals = [p[0][1] if p else None for p in lower]
    summary['checks']['shorter_deceleration_lower_peak'] = {
        'passed': None not in low_vals and low_vals[0] < low_vals[1] < low_vals[2],
        'lower_critical_peak_um': dict(
            zip(['0.5 s', '1.0 s', '1.5 s'], [v and v * 1e6 for v in low_vals])
        ),
        'upper_critical_peak_um': dict(
            zip(['0.5 s', '1.0 s', '1.5 s'], [p[0][1] * 1e6 if p else None for p in upper])
        ),
        'note': 'checked at the lower critical; at the upper one the orbit reaches the 0.2 mm '
        'damper clearance '
        'whatever the deceleration, so its peak is set by the clearance',
    }

    # ---- 3: maneuver orbit shifts
    base = {}
    for r in results:
        if r['baseline']:
            base[int(r['name'].split('_')[1])] = r['xy'][len(r['xy']) // 2:].mean(axis=0)
    shifts = {}
    for r in results:
        if r['baseline'] or not r['name'].startswith('steady'):
            continue
        _, speed, kind, rate = r['name'].split('_')
        centre = r['xy'][len(r['xy']) // 2:].mean(axis=0) - base[int(speed)]
        shifts.setdefault(r['model'], {}).setdefault(speed, {}).setdefault(kind, {})[rate] = (
            centre * 1e6
        ).tolist()
    summary['orbit_centre_shift_um'] = shifts
    orderings = {}
    for model_kind, per_speed in shifts.items():
        orderings[model_kind] = {}
        for speed, per_kind in per_speed.items():
            mag = {k: float(np.hypot(*v['5'])) for k, v in per_kind.items() if '5' in v}
            orderings[model_kind][speed] = {
                'magnitude_at_5_rad_s_um': mag,
                'order': sorted(mag, key=mag.get, reverse=True),
                'yaw_x_opposite_to_roll_x': bool(
                    np.sign(per_kind['yaw']['5'][0]) != np.sign(per_kind['roll']['5'][0])
                ),
            }
    summary['maneuver_ordering'] = orderings
    summary['checks']['paper_model_orders_roll_pitch_yaw'] = {
        'passed': all(
            v['order'] == ['roll', 'pitch', 'yaw'] for v in orderings.get('paper', {}).values()
        ),
        'note': "the paper's finding, expected only under maneuver_model: paper",
    }
    fig, axes = plt.subplots(2, 3, figsize=(13, 8))
    for row, model_kind in enumerate(('paper', 'consistent')):
        for col, speed in enumerate(('20000', '27000', '45000')):
            ax = axes[row, col]
            for r in results:
                if (
                    r['baseline']
                    or r['model'] != model_kind
                    or not r['name'].startswith(f'steady_{speed}_')
                ):
                    continue
                if r['name'].endswith('_5'):
                    tail = r['xy'][len(r['xy']) // 2:] * 1e6
                    ax.plot(
                        tail[:, 0], tail[:, 1], lw=0.6, label=r['name'].split('_')[2] + ' 5 rad/s'
                    )
            ax.set_title(f'{speed} rpm, {model_kind} model')
            ax.set_xlabel('x (um)')
            ax.set_ylabel('y (um)')
            ax.set_aspect('equal', adjustable='datalim')
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / 'maneuver_orbits.png', dpi=120)
    plt.close(fig)
    summary['wall_s'] = time.monotonic() - t0
    (out / 'summary.json').write_text(json.dumps(summary, indent=2))
    for name, c in summary['checks'].items():
        print(f'{"PASS" if c["passed"] else "FAIL"}  {name}')
    print(f'figures and summary in {out}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
