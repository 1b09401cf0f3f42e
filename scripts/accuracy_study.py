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
import math
from pathlib import Path
import sys
import time

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

SETTLE_S = 0.05
BAND_HZ = (1000.0, 10000.0)


def scenario(rate_hz: float, steps_per_sample: int, speed_rpm: float, duration_s: float,
             engine: str, cutoff_hz: float | None) -> dict:
    """Return the study's scenario as data (the packaged rotor on its flexible casings)."""
    sc = {
        'name': 'accuracy_study',
        'rotor': str(ROOT / 'config' / 'gas_generator.yaml'),
        'casing_model': 'flexible',
        'time_step_s': 1.0 / (rate_hz * steps_per_sample),
        'output_sample_rate_hz': rate_hz,
        'duration_s': duration_s,
        'speed_profile_rpm': [[0.0, speed_rpm]],
        'solver': {'engine': engine},
        'faults': [{'type': 'outer_race_spall', 'location': 'left', 'width_mm': 1.0,
                    'depth_mm': 0.02, 'clock_deg': 270, 'edge': 'smooth', 'slip_percent': 0.0,
                    'onset_s': 0.0, 'seed': 1}],
        'sensors': {'rate_hz': rate_hz, 'seed': 1, 'noise_scale': 0.0,
                    'steps_per_sample': steps_per_sample,
                    'channels': [{'type': 'accelerometer', 'name': 'acc_left_y', 'support': 'left',
                                  'angle_deg': 90, 'resonance_hz': 20000}]},
    }
    if cutoff_hz is not None:
        sc['solver']['cutoff_hz'] = cutoff_hz
    return sc


def run(sc: dict) -> dict:
    """Simulate a scenario; return the accelerometer, the journal's y, BPFO and the wall time."""
    from rotor_vib_node.offline import build_simulation
    from rotor_vib_node.scenario import parse_scenario

    sim = build_simulation(parse_scenario(sc, 'accuracy study'))
    t0 = time.perf_counter()
    journal = []
    for bb, _ in sim.run(sc['duration_s']):
        journal.append(bb.journal_xy_m[:, 0, 1])
    wall = time.perf_counter() - t0
    acc = np.concatenate([b.samples[:, 0] for b in sim.take_sensor_batches()])
    truth = sim.faults.truth(1.0, sc['speed_profile_rpm'][0][1] * math.pi / 30, sim.system)
    return {'acc': acc, 'journal_y_m': np.concatenate(journal), 'wall_s': wall,
            'bpfo_hz': truth[0].frequencies_hz['bpfo'], 'h_s': sim.h,
            'dof': sim.engine.n}


def envelope_lines(x: np.ndarray, fs_hz: float, bpfo_hz: float) -> list[float]:
    """Return the squared-envelope amplitudes at 1, 2, 3 x BPFO of ``x`` in BAND_HZ."""
    from rotor_vib_node.analysis.envelope import envelope_spectrum
    from rotor_vib_node.analysis.signals import line_amplitude

    x = x[int(SETTLE_S * fs_hz):]
    lo, hi = BAND_HZ
    freqs, amp = envelope_spectrum(x, fs_hz, (lo + hi) / 2, hi - lo)
    return [line_amplitude(freqs, amp, k * bpfo_hz, slip=0.005) for k in (1, 2, 3)]


def journal_acceleration(y_m: np.ndarray, fs_hz: float) -> np.ndarray:
    """Return the second central difference of a displacement (m/s^2)."""
    return (y_m[2:] - 2 * y_m[1:-1] + y_m[:-2]) * fs_hz ** 2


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
    ap.add_argument('--cutoffs', type=float, nargs='+', default=[10000.0],
                    help="the reduced model's cut-offs (Hz)")
    ap.add_argument('--out', default='accuracy_study.json')
    args = ap.parse_args(argv)
    fs = args.rate
    ref = run(scenario(fs, args.ref_steps, args.speed, args.duration, 'full', None))
    out_fs = fs
    ref_acc = envelope_lines(ref['acc'], fs, ref['bpfo_hz'])
    ref_jy = envelope_lines(journal_acceleration(ref['journal_y_m'], out_fs), out_fs,
                            ref['bpfo_hz'])
    print(f"reference: full order, h = {ref['h_s'] * 1e6:.3f} us, {ref['wall_s']:.1f} s; BPFO "
          f"{ref['bpfo_hz']:.1f} Hz; acc lines {[f'{v:.4g}' for v in ref_acc]}", flush=True)
    rows = []
    for engine in args.engines:
        for steps in args.steps:
            for cutoff in (args.cutoffs if engine == 'reduced' else [None]):
                r = run(scenario(fs, steps, args.speed, args.duration, engine, cutoff))
                acc = envelope_lines(r['acc'], fs, ref['bpfo_hz'])
                jy = envelope_lines(journal_acceleration(r['journal_y_m'], out_fs), out_fs,
                                    ref['bpfo_hz'])
                row = {
                    'engine': engine, 'h_us': r['h_s'] * 1e6, 'cutoff_hz': cutoff,
                    'dof': r['dof'], 'rtf': args.duration / r['wall_s'],
                    'acc_err_pct': [100 * (a / b - 1) for a, b in zip(acc, ref_acc)],
                    'journal_err_pct': [100 * (a / b - 1) for a, b in zip(jy, ref_jy)],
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
