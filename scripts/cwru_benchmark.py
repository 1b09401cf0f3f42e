"""The CWRU bearing data as a benchmark of ``rotor-vib diagnose`` (issue 27).

    python3 scripts/cwru_benchmark.py DIR [--fit] [--json OUT.json]

``DIR`` holds the Case Western Reserve University records as MATLAB files named like
``12k_Drive_End_IR007_0_105.mat`` and ``normal_0_97.mat`` (the public snapshot
``yyxyz/CaseWesternReserveUniversityData``; ``../shared/notes/cwru-data.md``). Every 12 kHz
drive-end record (all loads, all sizes) and the normal baseline are diagnosed with the drive-end
bearing (SKF 6205) and the record's own speed (its ``*RPM`` variable; the 0.028 in records have
none: the nominal speed of their load, 1797 / 1772 / 1750 / 1730 rpm at 0-3 hp). Printed per class
(normal, inner, ball, outer @3 / @6 / @12): how many records each method diagnoses correctly, the
diagnosis (:func:`rotor_vib_node.analysis.diagnosis.diagnose`) beside the plain fixed-band rule
(2-5 kHz envelope, strongest of BPFO / BPFI / 2xBSF), both for the 0 hp records (where the
thresholds were fitted) and the 1-3 hp records (never used to fit), and the confusion matrices.

``--fit`` prints the thresholds that classify the 0 hp records best (the module constants are
these, frozen); the evaluation records take no part in it.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
import re
import sys

import numpy as np

CLASSES = ('normal', 'inner race', 'ball', 'outer race @3', 'outer race @6', 'outer race @12')
NOMINAL_RPM = {0: 1797.0, 1: 1772.0, 2: 1750.0, 3: 1730.0}


def record_class(name: str) -> tuple[str, int]:
    """Return (class, load in hp) from a CWRU file name."""
    m = re.match(r'normal_(\d)_', name)
    if m:
        return 'normal', int(m.group(1))
    m = re.match(r'\d+k_Drive_End_(IR|B|OR)\d+(@\d+)?_(\d)_', name)
    if not m:
        raise ValueError(f'not a CWRU drive-end record name: {name}')
    kind = {'IR': 'inner race', 'B': 'ball', 'OR': 'outer race'}[m.group(1)]
    if kind == 'outer race':
        kind += ' ' + m.group(2)
    return kind, int(m.group(3))


def found_class(fault: str | None) -> str:
    """Return the class a diagnosis names (outer race at any clock position is 'outer race')."""
    return fault or 'normal'


def correct(truth: str, fault: str | None) -> bool:
    """Return True if the diagnosis names the record's class."""
    return found_class(fault) == (truth.split(' @')[0])


def run(folder: Path) -> list[dict]:
    """Diagnose every 12 kHz drive-end record and the normal baseline in ``folder``."""
    from rotor_vib_node.analysis.bearings import bearing
    from rotor_vib_node.analysis.diagnosis import diagnose, fixed_band_rule
    from rotor_vib_node.analysis.recording import read_recording
    from rotor_vib_node.errors import RotorVibError

    orders = bearing('SKF-6205').orders()
    paths = sorted(folder.glob('12k_Drive_End_*.mat')) + sorted(folder.glob('normal_*.mat'))
    rows = []
    for k, path in enumerate(paths):
        truth, load = record_class(path.name)
        try:
            rec = read_recording(path, channel='DE')
        except RotorVibError as err:
            if 'no shaft speed' not in str(err):
                print(f'skipped {path.name}: {err}', file=sys.stderr)
                continue
            rec = read_recording(path, channel='DE', rpm=NOMINAL_RPM[load])
        d = diagnose(rec.signal, rec.fs_hz, rec.shaft_hz, orders)
        b = fixed_band_rule(rec.signal, rec.fs_hz, rec.shaft_hz, orders)
        rows.append({
            'record': path.name, 'class': truth, 'load_hp': load, 'rpm': rec.shaft_hz * 60,
            'fs_hz': rec.fs_hz, 'diagnosis': found_class(d.fault), 'score': d.strength,
            'evidence': {e.fault: e.score for e in d.evidence},
            'fixed_band': found_class(b.fault),
            'fixed_band_evidence': {e.fault: e.score for e in b.evidence},
        })
        print(f'[{k + 1}/{len(paths)}] {path.name}: {d.summary()}', file=sys.stderr)
    if not rows:
        raise SystemExit(f'cwru_benchmark: no CWRU records in {folder}')
    return rows


def table(rows: list[dict]) -> str:
    """Return the per-class counts, fit and evaluation loads apart, as Markdown."""
    lines = ['| class | records | diagnosis: 0 hp (fit) | 1-3 hp (evaluation) | all | '
             'fixed band: 0 hp | 1-3 hp | all |', '|' + ' --- |' * 8]
    for c in CLASSES:
        sel = [r for r in rows if r['class'] == c]
        if not sel:
            continue
        cells = []
        for key in ('diagnosis', 'fixed_band'):
            for part in ([r for r in sel if r['load_hp'] == 0], [r for r in sel if r['load_hp']],
                         sel):
                ok = sum(correct(r['class'], None if r[key] == 'normal' else r[key])
                         for r in part)
                cells.append(f'{ok}/{len(part)}' if part else '-')
        lines.append(f'| {c} | {len(sel)} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def confusion(rows: list[dict], key: str) -> str:
    """Return the confusion matrix of ``key`` (rows: truth, columns: found) as Markdown."""
    found = ('normal', 'inner race', 'ball', 'outer race')
    lines = ['| truth \\ found | ' + ' | '.join(found) + ' |',
             '| --- |' + ' --- |' * len(found)]
    for c in CLASSES:
        sel = [r for r in rows if r['class'] == c]
        if sel:
            lines.append(f'| {c} | ' + ' | '.join(str(sum(r[key] == f for r in sel))
                                                  for f in found) + ' |')
    return '\n'.join(lines)


def balanced_accuracy(rows: list[dict], evid: str, threshold: float) -> float:
    """Return the mean over the classes (normal, inner, ball, outer) of the share found right."""
    right: dict[str, list[bool]] = {}
    for r in rows:
        best = max(r[evid], key=r[evid].get)
        guess = best if r[evid][best] >= threshold else None
        right.setdefault(r['class'].split(' @')[0], []).append(correct(r['class'], guess))
    return float(np.mean([np.mean(v) for v in right.values()]))


def fit(rows: list[dict]) -> dict:
    """Return the thresholds of best balanced accuracy on the 0 hp records (ties: the middle).

    Balanced: the one normal record weighs as much as the 16 outer-race ones, so a threshold low
    enough to call the normal record faulty does not win by the faulty records it gains.
    """
    train = [r for r in rows if r['load_hp'] == 0]
    out = {}
    grid = np.round(np.arange(0.5, 4.01, 0.05), 2)
    for key, evid in (('diagnosis', 'evidence'), ('fixed_band', 'fixed_band_evidence')):
        scores = [balanced_accuracy(train, evid, th) for th in grid]
        top = max(scores)
        best = grid[[i for i, s in enumerate(scores) if s == top]]
        out[key] = {'threshold': float(np.median(best)), 'balanced_accuracy_0hp': top,
                    'records_0hp': len(train)}
    return out


def main(argv=None) -> int:
    """Run the benchmark (module docstring)."""
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('folder', help='folder of CWRU .mat records')
    ap.add_argument('--fit', action='store_true',
                    help='print the thresholds fitted on the 0 hp records')
    ap.add_argument('--json', default=None, help="write every record's result to this file")
    args = ap.parse_args(argv)
    folder = Path(args.folder)
    if not folder.is_dir():
        print(f'cwru_benchmark: {folder}: no such folder', file=sys.stderr)
        return 2
    rows = run(folder)
    print(table(rows))
    print('\nDiagnosis, confusion (all loads):\n' + confusion(rows, 'diagnosis'))
    print('\nFixed-band rule, confusion (all loads):\n' + confusion(rows, 'fixed_band'))
    if args.fit:
        print('\nThresholds fitted on the 0 hp records:', json.dumps(fit(rows)))
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == '__main__':
    sys.exit(main())
