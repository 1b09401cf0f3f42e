"""How accurate an engine is where the health-monitoring algorithms look (issue 31).

An outer-race spall in the left bearing at a steady speed, on the flexible casings, with a
noise-free casing accelerometer (``acc_left_y``: its resonance and electronics, no noise, no
background) at the sensor rate: :func:`spall_scenario`. :func:`envelope_study` runs one and
returns the squared-envelope amplitudes at 1, 2 and 3 x BPFO of the accelerometer and of the left
journal's y acceleration (the second difference of its displacement at the output rate), in the
accelerometer's band (1-10 kHz), the first ``SETTLE_S`` (the start from rest) left out. Compared
against a converged full-order run of the same seeded fault they are the engines' accuracy
(``scripts/accuracy_study.py``; ``tests/test_modal.py``).
"""

from __future__ import annotations

import math
import time

import numpy as np

from .packaged import config_path

SETTLE_S = 0.05
BAND_HZ = (1000.0, 10000.0)


def spall_scenario(rate_hz: float, steps_per_sample: int, speed_rpm: float, duration_s: float,
                   engine: str, cutoff_hz: float | None = None) -> dict:
    """Return the study's scenario as data (the packaged rotor on its flexible casings).

    Internal step ``1 / (rate_hz steps_per_sample)``; ``cutoff_hz`` the reduced model's (None:
    the sensors' band).
    """
    sc = {
        'name': 'accuracy_study',
        'rotor': str(config_path('gas_generator.yaml')),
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


def envelope_lines(x: np.ndarray, fs_hz: float, bpfo_hz: float,
                   band_hz: tuple[float, float] = BAND_HZ) -> list[float]:
    """Return the squared-envelope amplitudes at 1, 2, 3 x BPFO of ``x`` past ``SETTLE_S``."""
    from .analysis.envelope import envelope_spectrum
    from .analysis.signals import line_amplitude

    x = x[int(SETTLE_S * fs_hz):]
    lo, hi = band_hz
    freqs, amp = envelope_spectrum(x, fs_hz, (lo + hi) / 2, hi - lo)
    return [line_amplitude(freqs, amp, k * bpfo_hz, slip=0.005) for k in (1, 2, 3)]


def journal_acceleration(y_m: np.ndarray, fs_hz: float) -> np.ndarray:
    """Return the second central difference of a displacement (m/s^2)."""
    return (y_m[2:] - 2 * y_m[1:-1] + y_m[:-2]) * fs_hz ** 2


def envelope_study(sc: dict, band_hz: tuple[float, float] = BAND_HZ) -> dict:
    """Simulate ``sc`` (:func:`spall_scenario`); return its lines and what it ran.

    Keys: ``acc`` and ``journal`` (the lines, module docstring), ``bpfo_hz``, ``h_s``, ``dof``,
    ``wall_s`` (the simulation's wall time), ``engine`` (the engine object).
    """
    from .offline import build_simulation
    from .scenario import parse_scenario

    sim = build_simulation(parse_scenario(sc, 'accuracy study'))
    t0 = time.perf_counter()
    journal = [bb.journal_xy_m[:, 0, 1] for bb, _ in sim.run(sc['duration_s'])]
    wall = time.perf_counter() - t0
    acc = np.concatenate([b.samples[:, 0] for b in sim.take_sensor_batches()])
    fs = sc['output_sample_rate_hz']
    speed = sc['speed_profile_rpm'][0][1] * math.pi / 30
    bpfo = sim.faults.truth(1.0, speed, sim.system)[0].frequencies_hz['bpfo']
    y = np.concatenate(journal)
    return {'acc': envelope_lines(acc, sc['sensors']['rate_hz'], bpfo, band_hz),
            'journal': envelope_lines(journal_acceleration(y, fs), fs, bpfo, band_hz),
            'bpfo_hz': bpfo, 'h_s': sim.h, 'dof': sim.engine.n, 'wall_s': wall,
            'engine': sim.engine}


def relative_errors(got: list[float], want: list[float]) -> list[float]:
    """Return ``got / want - 1`` line by line."""
    return [g / w - 1.0 for g, w in zip(got, want)]
