"""Sweep throughput on this machine, measured in one run.

Cases per minute run one after another in a loop (in this process), and on a Dask LocalCluster with
1 and 2 workers; the speed-up over the loop; what the Fig. 9 sweep (71 speeds x 2 roll rates) costs
here, and an estimate for N machines.

    .venv/bin/python scripts/sweep_benchmark.py [--cases 12] [--duration 0.3]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
import sys
import tempfile
import time

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))


def main(argv=None) -> int:
    from rotor_vib_node.sweep import load_sweep, run_case, run_sweep

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--cases', type=int, default=12)
    ap.add_argument('--duration', type=float, default=0.3, help='simulated seconds per case')
    a = ap.parse_args(argv)
    sweep = load_sweep(REPO / 'config' / 'sweeps' / 'smoke.yaml')
    sweep['duration_s'], sweep['transient_s'] = a.duration, a.duration / 2
    sweep['cases'] = [
        {'speed_rpm': 10000.0 + 35000.0 * k / max(a.cases - 1, 1), 'roll_rate_rad_s': 1.0}
        for k in range(a.cases)
    ]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.time()
        for i, c in enumerate(sweep['cases']):
            assert run_case(i, c, sweep, tmp)['status'] == 'done'
        loop = time.time() - t0
        rows.append(
            {'mode': 'loop (one process)', 'wall_s': loop, 'cases_per_min': 60 * a.cases / loop}
        )
        for workers in (1, 2):
            r = run_sweep(
                sweep, Path(tmp) / f'w{workers}', n_workers=workers, progress=lambda *_: None
            )
            assert r['all_done']
            rows.append(
                {
                    'mode': f'Dask LocalCluster, {workers} worker(s)',
                    'wall_s': r['wall_s'],
                    'cases_per_min': 60 * a.cases / r['wall_s'],
                }
            )
    for r in rows:
        r['speedup_vs_loop'] = rows[0]['wall_s'] / r['wall_s']
    # wall seconds per simulated second, one core
    per_case_s = loop / a.cases / a.duration
    fig9_cases, fig9_duration = 142, 1.0
    fig9_here = fig9_cases * fig9_duration * per_case_s / 2
    result = {
        'cases': a.cases,
        'simulated_s_per_case': a.duration,
        'rows': rows,
        'wall_s_per_simulated_s_per_core': per_case_s,
        'fig9_sweep_estimate_s_here_2_workers': fig9_here,
        'fig9_sweep_estimate_s_on_N_machines_of_2_cores': {
            n: fig9_here / n for n in (1, 4, 16, 64)
        },
    }
    for r in rows:
        print(
            f'{r["mode"]:<32} {r["wall_s"]:7.1f} s  {r["cases_per_min"]:7.1f} cases/min  '
            f'x{r["speedup_vs_loop"]:.2f}'
        )
    print(
        f'Fig. 9 sweep ({fig9_cases} cases of {fig9_duration:g} s): about {fig9_here:.0f} s here '
        'with 2 workers; '
        + ', '.join(
            f'{n} machines: {v:.0f} s'
            for n, v in result['fig9_sweep_estimate_s_on_N_machines_of_2_cores'].items()
        )
    )
    print(json.dumps(result))
    return 0


if __name__ == '__main__':
    sys.exit(main())
