#!/usr/bin/env python3
"""Fly the seed paper's maneuver cases (config/flights/paper_*.yaml) through JSBSim.

The node and the recorder, analyse each bag, and print what the aircraft achieved next to what the
paper prescribes.

    .venv/bin/python scripts/paper_flights.py --out paper_flights [--only paper_roll ...]

Each flight runs in real time (about 10 s each plus start-up); the bags and reports go to
OUT/<name>/{bag,report}, the table to OUT/paper_flights.md and OUT/paper_flights.json.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import shutil
import sys

PAPER = {  # what Section 4 of the paper prescribes, for the table
    'paper_roll': 'roll at 1, 3, 5 rad/s, v = 50 m/s, 20000-45000 rpm',
    'paper_pullup': 'pitch at 1, 3, 5 rad/s, v = 50 m/s',
    'paper_yaw': 'yaw at 1, 3, 5 rad/s, v = 50 m/s',
    'paper_rundown': '45000 rpm run down in 0.5-1.5 s, also during a 3 rad/s roll',
}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--out', default='paper_flights')
    parser.add_argument(
        '--only', nargs='*', default=None, help='names of the scripts to fly (default: all)'
    )
    args = parser.parse_args(argv)
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    from rotor_vib_node.analysis.report import analyze, maneuver_lines
    from rotor_vib_node.flight.script import packaged_flight
    from rotor_vib_node.ros.flight_session import record_flight

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    names = args.only or list(PAPER)
    results, md = {}, ["# The paper's maneuvers flown by JSBSim's F-16 through rotor_vib_node", '']
    for name in names:
        print(f'== {name}: {PAPER.get(name, "")}', flush=True)
        case = out / name
        shutil.rmtree(case, ignore_errors=True)
        case.mkdir(parents=True)
        record_flight(packaged_flight(name), case / 'bag', progress=print)
        summary = analyze(case / 'bag', case / 'report', progress=lambda *_: None)
        lines = maneuver_lines(summary)
        print('\n'.join(lines), flush=True)
        results[name] = {
            'paper': PAPER.get(name, ''),
            'maneuvers': summary['maneuvers'],
            'report': str(case / 'report' / 'report.html'),
        }
        md += [
            f'## {name}',
            '',
            f'Paper: {PAPER.get(name, "")}. Report: `{case / "report" / "report.html"}`',
            '',
            '```',
            *lines,
            '```',
            '',
        ]
    (out / 'paper_flights.json').write_text(json.dumps(results, indent=2))
    (out / 'paper_flights.md').write_text('\n'.join(md))
    print(f'table: {out / "paper_flights.md"}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
