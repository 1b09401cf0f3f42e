"""This tree's ``rotor-vib bench`` against an earlier commit's, in one run: the ratios.

``python scripts/bench_against.py [REV] [--rounds N] [--quick] [--json OUT]``

REV (default ``a5369ee``, the code before this round's faults, sensors and speed work: issue 19's
"today") is checked out into a temporary git worktree and benchmarked with this environment's
Python, its own package and its own rotor YAML; this tree the same way. The two alternate for
``--rounds`` rounds (default 2; the machine's speed drifts by up to 1.7x from minute to minute,
so one of each is not enough) and each figure is the best of its rounds. Printed: the figures
both benchmarks have (engine steps per second, the ramp's frame costs, batched rotor-steps per
second per engine and thread count) with the ratio this tree / REV, then this tree's rows REV
lacks (the exponential engine's against REV's Newmark row of the same configuration).
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import subprocess
import sys
import tempfile

from rotor_vib_node.ros.entry import BLAS_THREAD_VARIABLES

REPO = Path(__file__).resolve().parents[1]
BASELINE = 'a5369ee'


def bench_json(tree: Path, quick: bool) -> dict:
    """Run ``rotor-vib bench --json`` of the package in ``tree`` on its own paper rotor."""
    # BLAS on one thread, as the executables run (ros/entry.py), for both trees: otherwise
    # OpenBLAS's worker spins on the second core, which the node shares with recorder and JSBSim
    env = dict(os.environ, PYTHONPATH=str(tree), **dict.fromkeys(BLAS_THREAD_VARIABLES, '1'))
    cmd = [sys.executable, '-m', 'rotor_vib_node.cli', 'bench', '--json',
           str(tree / 'config' / 'gas_generator.yaml')]
    if quick:
        cmd.append('--quick')
    r = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f'bench in {tree} failed ({r.returncode}):\n{r.stderr[-2000:]}')
    return json.loads(r.stdout)


def figures(result: dict) -> dict[str, tuple[float, bool]]:
    """Return {name: (value, higher is better)} of the figures every version of bench prints."""
    out = {}
    for v in result['variants']:
        out[f'{v["name"]} engine, steps/s'] = (v['steps_per_s'], True)
    f = result['frames']
    out['ramp frames, median ms'] = (f['median_ms'], False)
    out['ramp frames, p99 ms'] = (f['p99_ms'], False)
    if isinstance(result.get('batched'), list):
        for b in result['batched']:
            engine = b.get('engine', 'reduced')  # (benches before issue 31: Newmark's only)
            out[f'{engine} batched, {b["threads"]} thread(s), rotor-steps/s'] = (
                b['rotor_steps_per_s'], True)
    for r in result.get('faults') or []:
        out[f'reduced+faults {r["faults"]}, RTF'] = (r['rtf'], True)
    for r in result.get('sensors') or []:
        engine = r.get('engine', 'reduced')  # (benches before issue 31: the Newmark engine's)
        out[f'{engine}+casings+sensors {r["sensor_rate_hz"] / 1e3:g} kHz faults {r["faults"]}, '
            'RTF'] = (r['rtf'], True)
    return out


def against(key: str) -> str:
    """Return the old bench's row a new row is held against: a modal row against Newmark's."""
    return key.replace('modal', 'reduced', 1)


def best(runs: list[dict]) -> dict[str, tuple[float, bool]]:
    """Return each figure's best over the runs."""
    out: dict[str, tuple[float, bool]] = {}
    for run in runs:
        for k, (x, up) in figures(run).items():
            if k not in out or (x > out[k][0] if up else x < out[k][0]):
                out[k] = (x, up)
    return out


def main(argv=None) -> int:
    """Benchmark REV and this tree alternately; print the figures and their ratios."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('rev', nargs='?', default=BASELINE)
    ap.add_argument('--rounds', type=int, default=2)
    ap.add_argument('--quick', action='store_true', help='short benchmarks (noisier)')
    ap.add_argument('--json', help='also write both runs and the ratios here')
    args = ap.parse_args(argv)
    if args.rounds < 1:
        ap.error('--rounds must be at least 1')
    with tempfile.TemporaryDirectory() as tmp:
        old = Path(tmp) / 'baseline'
        r = subprocess.run(['git', 'worktree', 'add', '--detach', str(old), args.rev], cwd=REPO,
                           capture_output=True, text=True)
        if r.returncode != 0:
            ap.error(f'cannot check out {args.rev}: {r.stderr.strip()}')
        try:
            runs: dict[str, list[dict]] = {'old': [], 'new': []}
            for k in range(args.rounds):
                for name, tree in (('old', old), ('new', REPO)):
                    print(f'round {k + 1}/{args.rounds}: bench of {name} ({tree}) ...',
                          file=sys.stderr, flush=True)
                    runs[name].append(bench_json(tree, args.quick))
        finally:
            subprocess.run(['git', 'worktree', 'remove', '--force', str(old)], cwd=REPO,
                           capture_output=True)
    a, b = best(runs['old']), best(runs['new'])
    print(f'best of {args.rounds} round(s), alternating; old = {args.rev}, new = this tree')
    print(f'{"figure":<58}{"old":>12}{"new":>12}{"new/old":>9}')
    ratios = {}
    for k, (x, up) in b.items():
        if k in a:
            ratios[k] = x / a[k][0]
            better = ratios[k] if up else 1.0 / ratios[k]
            print(f'{k:<58}{a[k][0]:>12.4g}{x:>12.4g}{ratios[k]:>9.2f}'
                  f'{"" if abs(better - 1) < 0.05 else (" better" if better > 1 else " worse")}')
    extra = [k for k in b if k not in a]
    if extra:
        print('only in the new bench (the modal engine against the old Newmark one where it has '
              'the row):')
        for k in extra:
            x = b[k][0]
            old_row = against(k)
            if old_row in a:
                ratios[k] = x / a[old_row][0]
                print(f'  {k:<56}{a[old_row][0]:>12.4g}{x:>12.4g}{ratios[k]:>9.2f}')
            else:
                print(f'  {k}: {x:.4g}')
    if args.json:
        Path(args.json).write_text(json.dumps({'rev': args.rev, 'runs': runs, 'ratios': ratios},
                                              indent=1))
    return 0


if __name__ == '__main__':
    sys.exit(main())
