"""Standard condition-monitoring features of a sensor snapshot (the dataset baseline's).

Per accelerometer channel: RMS, kurtosis and crest factor (:func:`.envelope.condition_indicators`),
and the squared-envelope spectrum's amplitude at the first three harmonics of every bearing's
BPFO, BPFI, 2 x BSF and FTF, in the band the kurtogram picks (Antoni's, above 1 kHz: clear of the
shaft orders), each relative to the envelope spectrum's median (a line's prominence, not the
signal's level); per proximity probe: the 1x and 2x amplitudes, on the shaft angle integrated
from the tach channel (order tracking from the sensor, not the model's speed).
"""

from __future__ import annotations

import math

import numpy as np

from .envelope import condition_indicators, envelope_spectrum, kurtogram

LINES = ('bpfo', 'bpfi', 'bsf', 'ftf')  # bsf: its twice (a ball defect meets both races a spin)
BANDS_HZ = ((0.0, 1000.0), (1000.0, 3000.0), (3000.0, 6000.0), (6000.0, 10240.0))


def line_prominence(freqs: np.ndarray, amp: np.ndarray, f_hz: float, rel: float = 0.02) -> float:
    """Return the largest amplitude within ``rel`` of ``f_hz``, over the spectrum's median."""
    if not len(freqs) or f_hz <= 0 or f_hz >= freqs[-1]:
        return 1.0
    near = np.abs(freqs - f_hz) <= max(rel * f_hz, freqs[1] - freqs[0])
    floor = float(np.median(amp[1:])) if len(amp) > 1 else 0.0
    return float(amp[near].max() / floor) if floor > 0 and near.any() else 1.0


def snapshot_features(x: np.ndarray, names, kinds, fs_hz: float,
                      bearings: dict[str, dict[str, float]]) -> dict[str, float]:
    """Return the features of one snapshot (module docstring).

    ``x``: (channels, samples); ``names``, ``kinds``: the channels'; ``bearings``: per bearing
    its characteristic frequencies (Hz) at the snapshot's speed, keys of :data:`LINES`.
    """
    x = np.asarray(x, dtype=float)
    n = x.shape[1]
    t = np.arange(n) / fs_hz
    tach = [i for i, k in enumerate(kinds) if k == 'tach']
    speed = x[tach[0]] if tach else None
    psi = np.cumsum(speed) / fs_hz if speed is not None else None
    kp = [i for i, k in enumerate(kinds) if k == 'keyphasor']
    if psi is not None and kp:  # the angle from the keyphasor's first pulse: phases comparable
        pulse = x[kp[0]] - x[kp[0]].min()
        edges = np.flatnonzero((pulse[1:] > 0.5 * pulse.max()) & (pulse[:-1] <= 0.5 * pulse.max()))
        if len(edges):
            psi = psi - psi[edges[0] + 1]
    out: dict[str, float] = {}
    if speed is not None:
        out['speed_hz'] = float(np.mean(speed)) / (2 * math.pi)
    for i, (name, kind) in enumerate(zip(names, kinds)):
        xi = x[i] - x[i].mean()
        if kind == 'accelerometer':
            ci = condition_indicators(t, xi, np.zeros(n), n / fs_hz)
            for key in ('rms', 'kurtosis', 'crest'):
                out[f'{name}.{key}'] = float(ci[key][0])
            spec = np.abs(np.fft.rfft(xi)) ** 2
            freqs = np.fft.rfftfreq(n, 1.0 / fs_hz)
            for lo, hi in BANDS_HZ:  # where the energy is: shaft orders, modes, impacts
                band = (freqs >= lo) & (freqs < hi)
                out[f'{name}.band_{lo / 1e3:g}_{hi / 1e3:g}k'] = float(
                    np.log(np.sum(spec[band]) / max(np.sum(spec), 1e-300) + 1e-12))
            k = kurtogram(xi, fs_hz, n_levels=4, max_hz=0.4 * fs_hz, min_hz=1000.0)
            f, a = envelope_spectrum(xi, fs_hz, k.best_center_hz, k.best_bandwidth_hz)
            for bearing, freqs in bearings.items():
                for line in LINES:
                    f0 = freqs[line] * (2.0 if line == 'bsf' else 1.0)
                    out[f'{name}.{line}_{bearing}'] = float(np.mean(
                        [np.log(line_prominence(f, a, h * f0)) for h in (1, 2, 3)]))
        elif kind == 'probe' and psi is not None:
            ci = condition_indicators(t, xi, psi, n / fs_hz)
            out[f'{name}.amp_1x'] = float(ci['amp_1x'][0])
            out[f'{name}.amp_2x'] = float(ci['amp_2x'][0])
            # the 1x phase against the keyphasor (where an unbalance change shows) and the 1x per
            # speed^2 (the unbalance response's scaling)
            out[f'{name}.cos_1x'] = float(math.cos(ci['phase_1x_rad'][0]))
            out[f'{name}.sin_1x'] = float(math.sin(ci['phase_1x_rad'][0]))
            if 'speed_hz' in out and out['speed_hz'] > 0:
                out[f'{name}.amp_1x_per_speed2'] = float(ci['amp_1x'][0]) / out['speed_hz'] ** 2
            out[f'{name}.rms_residual'] = float(np.sqrt(max(
                np.mean(xi * xi) - 0.5 * ci['amp_1x'][0] ** 2 - 0.5 * ci['amp_2x'][0] ** 2, 0.0)))
    return out
