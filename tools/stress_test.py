#!/usr/bin/env python3
"""Run the test suite several times on a clean clone with busy cores; report per test.

``make test-stress`` (``RUNS=5 BUSY=1``), or ``python3 tools/stress_test.py --runs 5 --busy 1``.

A test that fails one run in ten is a failing test: CI would reject good work with it at random.
This is how to find such tests before CI does. What it does:

1. clones the repository's committed HEAD into a temporary folder (uncommitted changes are not in
   it: it says so) and runs ``make setup`` there once, as a newcomer's machine would;
2. starts ``--busy`` processes that spin (``python3 -c "while True: pass"``), each keeping one core
   busy, as an editor, a package install or another job would on a shared machine;
3. runs ``make test`` ``--runs`` times in the clone, each with a JUnit XML report;
4. stops the spinning processes and prints, per run, the counts and wall time, and per test that
   failed at least once, how often and the first line of its first failure. Exit code 1 if any run
   failed.

``--busy 0`` gives the idle-machine figures; ``--repo`` another checkout; ``--keep`` keeps the
clone.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

SPIN = 'while True: pass'


def run_suite(clone: Path, k: int, report: Path) -> dict:
    """One ``make test`` in ``clone``.

    Returns counts, wall time and per-test outcomes from its JUnit XML.
    """
    t0 = time.monotonic()
    proc = subprocess.run(
        ['make', 'test', f'PYTEST_ARGS=--junitxml={report} -p no:cacheprovider'],
        cwd=clone,
        capture_output=True,
        text=True,
    )
    wall = time.monotonic() - t0
    (report.parent / f'run{k}.log').write_text(proc.stdout + proc.stderr)
    outcomes: dict[str, str] = {}
    messages: dict[str, str] = {}
    if report.is_file():
        for case in ET.parse(report).getroot().iter('testcase'):
            name = f'{case.get("classname", "")}::{case.get("name", "")}'
            status = 'passed'
            for child in case:
                if child.tag in ('failure', 'error'):
                    status = child.tag
                    text = (child.get('message') or child.text or '').strip()
                    messages[name] = text.splitlines()[0][:200] if text else child.tag
                elif child.tag == 'skipped':
                    status = 'skipped'
            outcomes[name] = status
    counts = {
        s: sum(1 for v in outcomes.values() if v == s)
        for s in ('passed', 'failure', 'error', 'skipped')
    }
    return {
        'run': k,
        'exit_code': proc.returncode,
        'wall_s': round(wall, 1),
        'counts': counts,
        'outcomes': outcomes,
        'messages': messages,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        '--runs', type=int, default=5, help='how many times to run the suite (default 5)'
    )
    parser.add_argument(
        '--busy',
        type=int,
        default=1,
        help='processes spinning beside it, one core each (default 1)',
    )
    parser.add_argument(
        '--repo', default=str(Path(__file__).resolve().parents[1]), help='the repository to clone'
    )
    parser.add_argument('--keep', action='store_true', help='keep the clone and the reports')
    parser.add_argument('--json', help='also write the results to this JSON file')
    args = parser.parse_args(argv)
    if args.runs < 1 or args.busy < 0:
        print('stress_test: --runs must be >= 1 and --busy >= 0', file=sys.stderr)
        return 2
    repo = Path(args.repo).resolve()
    dirty = subprocess.run(
        ['git', 'status', '--porcelain', '--untracked-files=no'],
        cwd=repo,
        capture_output=True,
        text=True,
    ).stdout.strip()
    if dirty:
        print(
            'stress_test: note: uncommitted changes are not tested (the clone has the committed '
            'HEAD)',
            flush=True,
        )
    work = Path(tempfile.mkdtemp(prefix='rotor_vib_stress_'))
    clone = work / 'clone'
    spinners: list[subprocess.Popen] = []
    results = []
    try:
        subprocess.run(['git', 'clone', '--quiet', str(repo), str(clone)], check=True)
        head = subprocess.run(
            ['git', 'rev-parse', '--short', 'HEAD'], cwd=clone, capture_output=True, text=True
        ).stdout.strip()
        print(
            f'stress_test: clean clone of {repo} at {head} in {clone}; make setup ...', flush=True
        )
        setup = subprocess.run(['make', 'setup'], cwd=clone, capture_output=True, text=True)
        if setup.returncode != 0:
            print(setup.stdout[-3000:] + setup.stderr[-3000:], file=sys.stderr)
            print('stress_test: make setup failed in the clone', file=sys.stderr)
            return 1
        spinners = [subprocess.Popen([sys.executable, '-c', SPIN]) for _ in range(args.busy)]
        print(
            f'stress_test: {args.runs} runs of make test with {args.busy} core(s) kept busy '
            f'({os.cpu_count()} cores here)',
            flush=True,
        )
        for k in range(1, args.runs + 1):
            r = run_suite(clone, k, work / f'run{k}.xml')
            results.append(r)
            c = r['counts']
            print(
                f'  run {k}/{args.runs}: exit {r["exit_code"]}, {c["passed"]} passed, '
                f'{c["failure"]} failed, '
                f'{c["error"]} errors, {c["skipped"]} skipped, {r["wall_s"]:.0f} s',
                flush=True,
            )
    finally:
        for p in spinners:
            p.kill()
            p.wait()
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
        else:
            print(f'stress_test: kept {work}')
    failing: dict[str, list] = {}
    for r in results:
        for name, status in r['outcomes'].items():
            if status in ('failure', 'error'):
                failing.setdefault(name, []).append((r['run'], r['messages'].get(name, '')))
    bad_runs = [r['run'] for r in results if r['exit_code'] != 0]
    print(
        f'\nstress_test: {len(results)} runs with {args.busy} busy core(s): '
        f'{len(results) - len(bad_runs)} passed, {len(bad_runs)} failed'
    )
    if failing:
        print('failures per test:')
        for name, where in sorted(failing.items(), key=lambda kv: -len(kv[1])):
            print(
                f'  {len(where)}/{len(results)}  {name}  (runs '
                f'{", ".join(str(w[0]) for w in where)}): {where[0][1]}'
            )
    elif bad_runs:
        print(
            'runs failed without a failing test in their reports (set-up or collection): see run '
            'logs with --keep'
        )
    else:
        print('no test failed')
    if args.json:
        Path(args.json).write_text(json.dumps({'busy': args.busy, 'runs': results}, indent=1))
    return 1 if bad_runs else 0


if __name__ == '__main__':
    sys.exit(main())
