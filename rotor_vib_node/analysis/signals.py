"""Signal analysis for recorded rotor streams.

Spectra with orders labelled, Poincare sections, order tracking and waterfalls. Pure numpy; time in
s, angles in rad, displacements in m.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from ..units import RPM_PER_RAD_S


def amplitude_spectrum(x: np.ndarray, fs_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """Single-sided amplitude spectrum (same unit as x) with a Hann window, amplitude-corrected.

    A sinusoid of amplitude A at a bin frequency shows a peak of A.
    """
    x = np.asarray(x, dtype=float)
    x = x - x.mean()
    w = np.hanning(len(x))
    spec = np.abs(np.fft.rfft(x * w)) * 2.0 / w.sum()
    return np.fft.rfftfreq(len(x), 1.0 / fs_hz), spec


@dataclass
class Peak:
    """A spectral peak: frequency, amplitude and its label (an order or a named line)."""

    frequency_hz: float
    amplitude: float
    label: str  # "1x", "2x", "1/2x", "VC left", or "" when it is none of those


def spectral_peaks(
    freqs: np.ndarray,
    amp: np.ndarray,
    n: int = 8,
    min_separation_hz: float | None = None,
    rotation_hz: float | None = None,
    extra_lines: dict[str, float] | None = None,
    tolerance: float = 0.02,
) -> list[Peak]:
    """Return the ``n`` largest local maxima, labelled.

    Refined by log-parabolic interpolation (frequency to a fraction of a bin, amplitude within 3 %
    between bins), labelled as orders of the rotation frequency (integer harmonics kx, subharmonics
    1/kx for k <= 4) or named lines within ``tolerance`` (relative).
    """
    df = freqs[1] - freqs[0]
    sep = min_separation_hz or 3 * df
    idx = [i for i in range(1, len(amp) - 1) if amp[i] >= amp[i - 1] and amp[i] > amp[i + 1]]
    idx.sort(key=lambda i: amp[i], reverse=True)
    chosen: list[int] = []
    for i in idx:
        if all(abs(freqs[i] - freqs[j]) >= sep for j in chosen):
            chosen.append(i)
        if len(chosen) == n:
            break
    out = []
    tiny = 1e-300
    for i in sorted(chosen):
        # Gaussian (log-parabolic) interpolation: close to exact for the Hann window's main lobe
        a, b, c = (math.log(max(v, tiny)) for v in (amp[i - 1], amp[i], amp[i + 1]))
        denom = a - 2 * b + c
        d = 0.5 * (a - c) / denom if denom != 0 else 0.0
        f = freqs[i] + d * df
        peak_amp = math.exp(b - 0.25 * (a - c) * d)
        out.append(
            Peak(
                float(f),
                float(peak_amp),
                label_line(f, rotation_hz, extra_lines, tolerance, 1.5 * df),
            )
        )
    return out


def label_line(
    f: float,
    rotation_hz: float | None,
    extra: dict[str, float] | None,
    tol: float,
    resolution_hz: float = 0.0,
) -> str:
    """Return the name of the line at ``f``.

    Within ``tol`` (relative) or the spectral resolution, whichever is wider.
    """

    def near(line):
        return abs(f - line) <= max(tol * line, resolution_hz)

    if rotation_hz:
        for k in range(1, 9):
            if near(k * rotation_hz):
                return f'{k}x'
        for k in range(2, 5):
            if near(rotation_hz / k):
                return f'1/{k}x'
    for name, line in (extra or {}).items():
        if line > 0 and near(line):
            return name
    return ''


def distinct_peaks(peaks: list[Peak], relative: float = 0.03) -> list[Peak]:
    """Return the peaks with those closer than ``relative`` of their frequency merged.

    The larger of two close peaks stays: a line smeared by a changing speed counts once.
    """
    out: list[Peak] = []
    for p in sorted(peaks, key=lambda p: p.amplitude, reverse=True):
        if all(abs(p.frequency_hz - q.frequency_hz) > relative * q.frequency_hz for q in out):
            out.append(p)
    return sorted(out, key=lambda p: p.frequency_hz)


def steady_stretch(speed_rad_s: np.ndarray, fs_hz: float, tolerance: float = 0.005) -> slice:
    """Return the longest stretch over which the speed stays within ``tolerance`` of its median.

    A spectrum of it has sharp lines; 0-length when the speed never holds.
    """
    n = len(speed_rad_s)
    best = slice(0, 0)
    step = max(1, int(0.01 * fs_hz))  # candidate starts every 10 ms
    i = 0
    while i < n:
        ref = speed_rad_s[i]
        tol = tolerance * max(abs(ref), 1e-9)
        out = np.nonzero(np.abs(speed_rad_s[i:] - ref) > tol)[0]
        j = i + (int(out[0]) if len(out) else n - i)
        if j - i > best.stop - best.start:
            best = slice(i, j)
        i += step if j == i else max(step, (j - i) // 4)
    return best


def order_spectrum(
    psi: np.ndarray, x: np.ndarray, samples_per_rev: int = 64
) -> tuple[np.ndarray, np.ndarray]:
    """Amplitude spectrum of x against shaft orders (computed order tracking).

    x resampled at equal increments of the unwrapped shaft angle (``samples_per_rev`` per turn,
    linear interpolation), Hann-windowed; a component locked to k times the shaft speed is a line
    at order k however the speed varies.
    """
    unwrapped = np.unwrap(psi)
    d = 2 * math.pi / samples_per_rev
    grid = np.arange(unwrapped[0], unwrapped[-1], d)
    xs = np.interp(grid, unwrapped, x)
    orders, amp = amplitude_spectrum(xs, float(samples_per_rev))
    return orders, amp


def once_per_rev(t: np.ndarray, psi: np.ndarray, *signals: np.ndarray) -> tuple[np.ndarray, ...]:
    """Poincare (once-per-revolution) samples.

    The signals at the instants the wrapped shaft angle passes 0, linearly interpolated. Returns
    (times, samples...).
    """
    unwrapped = np.unwrap(psi)
    turns = np.floor(unwrapped / (2 * math.pi))
    cross = np.nonzero(np.diff(turns) > 0)[0]
    if len(cross) == 0:
        return (np.zeros(0),) + tuple(np.zeros(0) for _ in signals)
    target = (turns[cross] + 1) * 2 * math.pi
    frac = (target - unwrapped[cross]) / (unwrapped[cross + 1] - unwrapped[cross])
    times = t[cross] + frac * (t[cross + 1] - t[cross])
    out = [times]
    for s in signals:
        out.append(s[cross] + frac * (s[cross + 1] - s[cross]))
    return tuple(out)


def order_track(
    t: np.ndarray,
    psi: np.ndarray,
    speed_rad_s: np.ndarray,
    x: np.ndarray,
    orders=(0.5, 1, 2, 3),
    revolutions: int = 8,
):
    """Amplitude of each order vs speed.

    Over blocks of ``revolutions`` shaft turns, the component ``A cos(order psi + phase)`` by
    projection of x on exp(-i order psi) (the order's phase follows the measured shaft angle, so it
    tracks through run-ups and run-downs). Returns (speed_rpm per block, {order: amplitudes}).
    """
    unwrapped = np.unwrap(psi)
    turns = np.floor((unwrapped - unwrapped[0]) / (2 * math.pi * revolutions)).astype(int)
    speeds, amps = [], {o: [] for o in orders}
    for b in range(turns.max()):
        sel = turns == b
        if sel.sum() < 8:
            continue
        xs = x[sel] - x[sel].mean()
        speeds.append(float(np.mean(speed_rad_s[sel]) * RPM_PER_RAD_S))
        for o in orders:
            amps[o].append(float(2 * abs(np.mean(xs * np.exp(-1j * o * unwrapped[sel])))))
    return np.array(speeds), {o: np.array(v) for o, v in amps.items()}


def _bridge_pauses(sign: np.ndarray, max_len: int) -> np.ndarray:
    """Return ``sign`` (-1, 0, 1 per step) with short pauses inside a sweep filled in.

    A run of at most ``max_len`` zeros between two steps of the same sign takes that sign.
    """
    out = sign.copy()
    nz = np.flatnonzero(sign)
    for a, b in zip(nz[:-1], nz[1:]):
        if 1 < b - a <= max_len + 1 and sign[a] == sign[b]:
            out[a + 1: b] = sign[a]
    return out


def sweep_maxima(
    speed_rpm: np.ndarray,
    amplitude: np.ndarray,
    min_span_rpm: float = 1000.0,
    plateau_rpm: float = 1.0,
    prominence: float = 1.5,
    pause_blocks: int = 3,
) -> list[dict]:
    """Return the largest amplitude inside each monotonic speed sweep of an order track.

    A sweep is a run-up or a run-down, in time order; the result is a list of {speed_rpm,
    amplitude, direction}. Sweeps are split where the speed turns or stays within ``plateau_rpm``
    between blocks for more than ``pause_blocks`` blocks (a shorter pause between two steps the
    same way is part of the sweep: a speed that arrives in steps, as a live simulator's does, holds
    for a block or two between them); a sweep counts if it spans ``min_span_rpm``, and its maximum
    if it is inside the sweep (not at an end) and ``prominence`` x the sweep's median. Through a
    critical speed that maximum is the resonance; with a nonlinear support it can also be the
    speed where the response jumps down from a large-orbit branch.
    """
    speed_rpm = np.asarray(speed_rpm, dtype=float)
    amplitude = np.asarray(amplitude, dtype=float)
    step = np.diff(speed_rpm)
    sign = _bridge_pauses(
        np.where(step > plateau_rpm, 1, np.where(step < -plateau_rpm, -1, 0)), pause_blocks
    )
    out, start = [], 0
    for i in range(1, len(sign) + 1):
        if i == len(sign) or sign[i] != sign[start]:
            if sign[start] != 0:
                seg = slice(start, i + 1)  # blocks start .. i (step k joins blocks k and k + 1)
                s, a = speed_rpm[seg], amplitude[seg]
                k = int(np.argmax(a))
                if (
                    np.ptp(s) >= min_span_rpm
                    and len(a) >= 5
                    and 0 < k < len(a) - 1
                    and a[k] > prominence * np.median(a)
                ):
                    out.append(
                        {
                            'speed_rpm': float(s[k]),
                            'amplitude': float(a[k]),
                            'direction': 'run-up' if sign[start] > 0 else 'run-down',
                        }
                    )
            start = i
    return out


def waterfall(
    x: np.ndarray,
    fs_hz: float,
    speed_rad_s: np.ndarray,
    segment_s: float = 0.05,
    overlap: float = 0.5,
    t: np.ndarray | None = None,
):
    """Return spectra of overlapping segments against the mean speed of each.

    Returns (freqs, speeds_rpm, amplitudes (n_seg, n_freq)), and with ``t`` also the segments'
    mean times (a flight's speed is not monotonic: draw it against time, the speed beside it).
    """
    n = max(16, int(segment_s * fs_hz))
    step = max(1, int(n * (1 - overlap)))
    rows, speeds, times = [], [], []
    for start in range(0, len(x) - n + 1, step):
        f, a = amplitude_spectrum(x[start: start + n], fs_hz)
        rows.append(a)
        speeds.append(float(np.mean(speed_rad_s[start: start + n]) * RPM_PER_RAD_S))
        if t is not None:
            times.append(float(np.mean(t[start: start + n])))
    freqs = f if rows else np.zeros(0)
    if t is None:
        return freqs, np.array(speeds), np.array(rows)
    return freqs, np.array(speeds), np.array(rows), np.array(times)


SLIP_FRACTION = 0.01  # how far a bearing line may sit from its kinematic frequency (slip)


def line_amplitude(
    freqs: np.ndarray,
    amp: np.ndarray,
    line_hz: float,
    rotation_hz: float | None = None,
    slip: float = SLIP_FRACTION,
) -> float | None:
    """Return the largest amplitude of a bearing line at ``line_hz``, or None if it has no bins.

    The line is looked for within its expected slip (``slip`` of its frequency: rolling elements
    slip by 1-2 % at most, Randall & Antoni, MSSP 25 (2011) 485-520; CWRU's BPFO sits 0.3 % above
    its kinematic value) or two bins, whichever is wider. Bins within two bins of a harmonic of the
    shaft are not the bearing's: a shaft harmonic is named before any bearing line it coincides
    with (a +-2 % window once named the 5x shaft line "2xBSF", issue 27).
    """
    if len(freqs) < 2:
        return None
    df = freqs[1] - freqs[0]
    near = np.abs(freqs - line_hz) <= max(slip * line_hz, 2.0 * df)
    if rotation_hz:
        orders = np.round(freqs / rotation_hz)
        shaft = (orders >= 1) & (np.abs(freqs - orders * rotation_hz) <= 2.0 * df)
        if abs(line_hz - round(line_hz / rotation_hz) * rotation_hz) > 2.0 * df:
            near &= ~shaft  # (a line that is itself on a shaft harmonic keeps its bins)
    return float(amp[near].max()) if near.any() else None


SPEED_SEARCH_FRACTION = 0.04  # how far from the stated speed the shaft's comb is looked for
SPEED_HARMONICS = 30  # harmonics of the shaft in the comb (at most to 0.45 of the sample rate)
SPEED_CLEAR = 0.5  # comb clarity (mean log prominence) above which the signal's speed is used
BACKGROUND_HZ = 5.0  # the width of the running median a bin's prominence is taken over


def shaft_hz_from_harmonics(
    x: np.ndarray,
    fs_hz: float,
    near_hz: float,
    span: float = SPEED_SEARCH_FRACTION,
    harmonics: int = SPEED_HARMONICS,
) -> tuple[float, float]:
    """Return (shaft frequency in Hz, clarity): the rate whose harmonic comb the spectrum holds.

    A stated speed can be wrong (CWRU record 158, labelled 1 hp, says 1773 rpm; its shaft
    harmonics and its outer-race lines say 1797 rpm), and a nominal one is approximate. The
    amplitude spectrum (:func:`amplitude_spectrum`) is turned into log prominence, each bin over
    the median of the :data:`BACKGROUND_HZ` around it; every candidate within ``span`` of
    ``near_hz``, a twentieth of a bin apart, scores the mean log prominence at its ``harmonics``
    harmonics (those below 0.45 ``fs_hz``; the nearest bin each). The best candidate and its score
    are returned: the score (the clarity) is about 0.1-0.3 for noise, 1.4-3.3 for the CWRU
    records; below :data:`SPEED_CLEAR` the comb says nothing about the speed.
    """
    from scipy.ndimage import median_filter

    f, a = amplitude_spectrum(x, fs_hz)
    df = f[1] - f[0]
    top = min((1.0 + span) * near_hz * harmonics, 0.45 * fs_hz)
    keep = f <= top + BACKGROUND_HZ
    a = a[keep]
    background = median_filter(a, size=max(3, int(round(BACKGROUND_HZ / df)) | 1), mode='nearest')
    log_prominence = np.log(np.maximum(a, 1e-300) / np.maximum(background, 1e-300))
    candidates = np.arange((1.0 - span) * near_hz, (1.0 + span) * near_hz, df / 20.0)
    k = np.arange(1, harmonics + 1)
    bins = np.rint(np.outer(candidates, k) / df).astype(int)
    valid = np.outer(candidates, k) <= 0.45 * fs_hz
    if not valid[:, 0].all() or len(candidates) == 0:
        return float(near_hz), 0.0
    scores = (np.where(valid, log_prominence[np.minimum(bins, len(a) - 1)], 0.0).sum(axis=1)
              / valid.sum(axis=1))
    best = int(np.argmax(scores))
    return float(candidates[best]), float(scores[best])
