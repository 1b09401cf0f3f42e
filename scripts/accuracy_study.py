"""How accurate the engines are where the health-monitoring algorithms look (issue 31).

An outer-race spall in the left bearing at a steady speed, on the flexible casings, with a
noise-free casing accelerometer (``acc_left_y``: its resonance and electronics, no noise, no
background) at the sensor rate. For each engine, internal step and reduced-model cut-off: the
squared-envelope amplitudes at 1, 2 and 3 x BPFO of the accelerometer and of the left journal's
y acceleration (the accelerometer's band: 1-10 kHz unless given), against a converged full-order
reference at the same sensor rate (``--ref-steps`` internal steps per sample: 0.5 us at 51.2 kHz
with 39). Prints a table of relative errors and writes it as JSON.

    python scripts/accuracy_study.py --rate 51200 --duration 0.4 [--cutoffs 10000 25600]

The reference and each variant run the same seeded fault; the first 0.05 s (the start from rest)
are left out of the spectra.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
import sys

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from rotor_vib_node.accuracy import envelope_study, relative_errors, spall_scenario  # noqa: E402


def main(argv=None) -> int:
    """Run the study (module docstring); returns the exit code."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--rate', type=float, default=51200.0, help='sensor rate (Hz)')
    ap.add_argument('--speed', type=float, default=20000.0, help='speed (rpm)')
    ap.add_argument('--duration', type=float, default=0.4, help='simulated seconds')
    ap.add_argument('--ref-steps', type=int, default=39, help='reference steps per sample')
    ap.add_argument('--steps', type=int, nargs='+', default=[2, 4, 8],
                    help='internal steps per sensor sample of the variants')
    ap.add_argument('--engines', nargs='+', default=['reduced', 'full'])
    ap.add_argument('--cutoffs', type=float, nargs='+', default=[None],
                    help="the reduced model's cut-offs (Hz; default: the sensors' band)")
    ap.add_argument('--out', default='accuracy_study.json')
    args = ap.parse_args(argv)
    fs = args.rate
    ref = envelope_study(spall_scenario(fs, args.ref_steps, args.speed, args.duration, 'full'))
    ref_acc, ref_jy = ref['acc'], ref['journal']
    print(f"reference: full order, h = {ref['h_s'] * 1e6:.3f} us, {ref['wall_s']:.1f} s; BPFO "
          f"{ref['bpfo_hz']:.1f} Hz; acc lines {[f'{v:.4g}' for v in ref_acc]}", flush=True)
    rows = []
    for engine in args.engines:
        for steps in args.steps:
            for cutoff in (args.cutoffs if engine in ('reduced', 'modal') else [None]):
                r = envelope_study(spall_scenario(fs, steps, args.speed, args.duration, engine,
                                                  cutoff))
                row = {
                    'engine': engine, 'h_us': r['h_s'] * 1e6, 'cutoff_hz': cutoff,
                    'dof': r['dof'], 'rtf': args.duration / r['wall_s'],
                    'acc_err_pct': [100 * e for e in relative_errors(r['acc'], ref_acc)],
                    'journal_err_pct': [100 * e for e in relative_errors(r['journal'], ref_jy)],
                }
                rows.append(row)
                print(f"{engine:8s} h {row['h_us']:6.2f} us cut {cutoff or '-':>7} "
                      f"{row['dof']:3d} DOF RTF {row['rtf']:5.2f}  acc 1-3xBPFO "
                      + ' '.join(f'{e:+6.1f}%' for e in row['acc_err_pct'])
                      + '  journal ' + ' '.join(f'{e:+6.1f}%' for e in row['journal_err_pct']),
                      flush=True)
    Path(args.out).write_text(json.dumps({'reference': {'h_us': ref['h_s'] * 1e6,
                                                        'acc': ref_acc, 'journal': ref_jy},
                                          'rows': rows}, indent=2))
    return 0


if __name__ == '__main__':
    sys.exit(main())
