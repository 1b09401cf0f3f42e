"""The report's bearing-diagnostics part: kurtogram, envelope spectrum, condition indicators.

With the fault ground truth recorded in the bag (``rotor/fault_state``) beside them: onsets and
active spans on the time axis, the defect frequencies (BPFO, BPFI, 2 BSF, FTF and harmonics) as
markers. The signal is the journal's acceleration (the displacement's second central difference),
the closest stand-in for a casing accelerometer until the sensor models exist.
"""

from __future__ import annotations

import math

import numpy as np

from .bagread import Streams
from .envelope import condition_indicators, envelope_spectrum, kurtogram
from .signals import line_amplitude
from ..units import RPM_PER_RAD_S

MARKERS = (
    ('bpfo', 'BPFO', 'tab:red'),
    ('bpfi', 'BPFI', 'tab:purple'),
    ('bsf', '2xBSF', 'tab:green'),
    ('ftf', 'FTF', 'tab:gray'),
)
HARMONICS = 3
PASSBAND = 0.4  # of the sample rate: the decimation filter's cut-off
MIN_ORDER = 5.0  # the demodulation band starts above this order of the shaft speed
WINDOW_S = 1.5  # longest stretch analysed after a fault's onset (and compared with before it)
MIN_COMPARE_SAMPLES = 256  # the shortest stretch before an onset that is compared with after it


def acceleration(x: np.ndarray, fs_hz: float) -> np.ndarray:
    """Return d2x/dt2 by the second central difference (one sample shorter at each end).

    Its gain is ``(2 sin(w h / 2) / (w h))^2`` of the true second derivative: 0.81 at a quarter of
    the sample rate. A spectral derivative would wrap the record's ends into spikes that dominate
    kurtosis and the kurtogram.
    """
    x = np.asarray(x, dtype=float)
    return (x[2:] - 2.0 * x[1:-1] + x[:-2]) * fs_hz * fs_hz


def active_spans(s: Streams, t0: float) -> dict[str, list[tuple[float, float]]]:
    """Return each fault's active spans on the report's time axis (t - t0), from the records."""
    spans: dict[str, list] = {}
    open_at: dict[str, float] = {}
    end = float(s.t[-1] - t0) if len(s.t) else 0.0
    for stamp, _, faults in s.faults:
        for f in faults:
            name, active, t = f['name'], bool(f['active']), stamp - t0
            if active and name not in open_at:
                open_at[name] = t
            elif not active and name in open_at:
                spans.setdefault(name, []).append((open_at.pop(name), t))
        names = {f['name'] for f in faults}
        for name in [n for n in open_at if n not in names]:  # removed from the set
            spans.setdefault(name, []).append((open_at.pop(name), stamp - t0))
    for name, start in open_at.items():
        spans.setdefault(name, []).append((start, end))
    return spans


def fault_section(s: Streams, t: np.ndarray, t0: float, seg: slice, save, plt) -> dict:
    """Draw the figures, return the summary's ``bearing_diagnostics`` part.

    ``t``: the analysed segment's time axis (``s.t[seg] - t0``). The bearing analysed is the one
    of the first bearing fault in the ground truth, else the first bearing.
    """
    faults = s.fault_onsets()
    bearing_faults = [f for f in faults.values() if f['bpfo'] > 0]
    names = s.bearing_names
    where = bearing_faults[0]['location'] if bearing_faults else names[0]
    b = names.index(where) if where in names else 0
    fs = s.fs_hz
    xy = s.journal_xy_m[seg, b, :]
    ok = np.all(np.isfinite(xy), axis=1)
    xy, tt = xy[ok], t[ok]
    psi = s.shaft_angle_rad[seg][ok]
    speed = s.speed_rad_s[seg][ok]
    spans = active_spans(s, t0)
    start, onset = _diagnosed_stretch(tt, spans, bearing_faults)
    # a window of at most WINDOW_S (the speed may change later in a flight), and the same length
    # just before the onset for comparison
    stop = min(len(tt), start + int(WINDOW_S * fs))
    f_rot = float(np.median(speed[start:stop])) / (2 * math.pi)
    lines = _defect_lines(s, bearing_faults, where, f_rot)
    truth = ', '.join(f'{f["name"]} ({f["type"]})' for f in bearing_faults) or 'no bearing fault'
    n_before, before_note = before_onset_samples(onset, stop - start, fs)
    by_direction = _envelope_figures(
        xy, fs, (start, stop, onset, n_before), lines, f_rot,
        (where, truth, before_note, tt), save, plt,
    )
    direction = max(by_direction, key=lambda k: _rise(by_direction[k]))
    head = by_direction[direction]
    x = xy[:, 'xy'.index(direction)]
    _condition_figure(tt, x, psi, fs, spans, f'journal {where} {direction}', save, plt)
    return {
        'bearing': where,
        'signal': f'journal {direction} acceleration (displacement differentiated twice)',
        'direction': direction,
        'from_s': float(tt[start]),
        'to_s': float(tt[stop - 1]),
        'kurtogram_band_hz': head['band_hz'],
        'kurtogram_level': head['level'],
        'band_kurtosis': head['band_kurtosis'],
        'defect_lines_hz': lines,
        'envelope_amplitudes_at_lines': head['at_lines'],
        'envelope_amplitudes_before_onset': head['before'],
        'before_onset_note': before_note,
        'by_direction': by_direction,
        'shaft_rpm': f_rot * 2 * math.pi * RPM_PER_RAD_S,
        'ground_truth': [
            {**f, 'active_spans_s': spans.get(f['name'], [])} for f in faults.values()
        ],
    }


def _diagnosed_stretch(tt: np.ndarray, spans: dict, bearing_faults: list) -> tuple:
    """Return where the diagnosed stretch starts and the onset's sample (None: no onset).

    After the first onset of a bearing fault (past its transient), else the second half.
    """
    n = len(tt)
    start, onset = n // 2, None
    if bearing_faults:
        names = {f['name'] for f in bearing_faults}
        first = min((sp[0][0] for k, sp in spans.items() if k in names and sp), default=None)
        if first is not None:
            onset = int(np.searchsorted(tt, first))
            start = int(np.searchsorted(tt, first + 0.02))  # past the onset's transient
    if n - start < 256:
        start, onset = n // 2, None
    return start, onset


def _defect_lines(s: Streams, bearing_faults: list, where: str, f_rot: float) -> dict:
    """Return the defect frequencies (Hz) at shaft frequency ``f_rot`` by marker label.

    From the recorded frequencies over the speed they were computed at (the bearing's ratios),
    else from the rotor's bearing geometry.
    """
    ratios = {}
    if bearing_faults:
        speed_at = next((w for _, w, fl in reversed(s.faults) if fl), 0.0)
        if speed_at > 0:
            shaft_hz = speed_at / (2 * math.pi)
            ratios = {k: bearing_faults[0][k] / shaft_hz for k, *_ in MARKERS}
    if not ratios:
        ratios = _ratios_from_rotor(s, where)
    return {
        label: ratios[key] * f_rot * (2.0 if key == 'bsf' else 1.0)
        for key, label, _ in MARKERS
        if key in ratios
    }


def _envelope_figures(xy, fs, stretch, lines, f_rot, labels, save, plt) -> dict:
    """Draw the kurtograms and envelope spectra in x and y; return each direction's panel data.

    ``stretch``: (start, stop, onset, n_before) samples; ``labels``: (bearing, ground truth,
    before-onset note, time axis). In x and y: a spall at a clock position shakes the journal
    mostly along it.
    """
    start, stop, onset, n_before = stretch
    where, truth, before_note, tt = labels
    fig_k, axes_k = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    fig_e, axes_e = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    by_direction = {}
    for axis, direction in enumerate('xy'):
        acc = acceleration(xy[start:stop, axis], fs)
        kg = defect_band(acc, fs, lines, f_rot)
        before = None
        if n_before:
            before = acceleration(xy[onset - n_before: onset, axis], fs)
        _plot_kurtogram(axes_k[axis], kg, fs, f'journal {where} {direction}')
        by_direction[direction] = _envelope_panel(
            axes_e[axis], acc, before, fs, kg, lines, f_rot, f'journal {where} {direction}'
        )
        if before_note:
            axes_e[axis].text(0.01, 0.97, before_note, transform=axes_e[axis].transAxes,
                              fontsize=7, va='top', color='0.3')
    axes_k[1].set_xlabel('frequency (Hz)')
    save(fig_k, 'kurtogram.png')
    axes_e[0].set_title(
        f'envelope spectra, {tt[start]:.2f}-{tt[stop - 1]:.2f} s; truth: {truth}\n'
        + axes_e[0].get_title()
    )
    axes_e[1].set_xlabel('frequency (Hz)')
    save(fig_e, 'envelope_spectrum.png')
    return by_direction


def _rise(d: dict) -> float:
    """Return how much a direction's defect lines rose over the onset (else its band kurtosis).

    The summary's headline direction is the one where they rose most.
    """
    r = [
        d['at_lines'].get(k, 0.0) / max(d['before'].get(k, 0.0), 1e-300)
        for k in d['at_lines']
        if d['before']
    ]
    return max(r, default=d['band_kurtosis'])


def _condition_figure(tt, x, psi, fs, spans, label, save, plt) -> None:
    """Draw the condition indicators of ``x`` over time with the ground truth shaded."""
    window = max(0.01, tt[-1] / 60)
    ci = condition_indicators(tt[1:-1], acceleration(x, fs), psi[1:-1], window_s=window)
    ci_disp = condition_indicators(tt, x, psi, window_s=window)
    fig, axes = plt.subplots(4, 1, figsize=(10, 8), sharex=True)
    axes[0].plot(ci['t_s'], ci['rms'], label='RMS')
    axes[0].plot(ci['t_s'], ci['peak'], label='peak')
    axes[0].set_ylabel('accel. (m/s^2)')
    axes[1].plot(ci['t_s'], ci['crest'], label='crest factor')
    axes[1].plot(ci['t_s'], ci['kurtosis'], label='kurtosis')
    axes[1].set_ylabel('-')
    axes[2].plot(ci_disp['t_s'], ci_disp['amp_1x'] * 1e6, label='1x')
    axes[2].plot(ci_disp['t_s'], ci_disp['amp_2x'] * 1e6, label='2x')
    axes[2].set_ylabel('displ. (um)')
    axes[3].plot(ci_disp['t_s'], np.degrees(ci_disp['phase_1x_rad']), label='1x phase')
    axes[3].plot(ci_disp['t_s'], np.degrees(ci_disp['phase_2x_rad']), label='2x phase')
    axes[3].set_ylabel('phase (deg)')
    axes[3].set_xlabel('time (s)')
    colours = iter(['tab:red', 'tab:purple', 'tab:brown', 'tab:olive', 'tab:cyan', 'tab:pink'])
    for name, sp in spans.items():
        c = next(colours, 'tab:gray')
        for k, (a, b_) in enumerate(sp):
            for ax in axes:
                ax.axvspan(a, b_, color=c, alpha=0.12, label=f'{name} active' if k == 0 else None)
                ax.axvline(a, color=c, lw=1)
    for ax in axes:
        ax.legend(loc='upper left', fontsize=7)
    axes[0].set_title(f'condition indicators, {label} (ground truth shaded)')
    save(fig, 'condition_indicators.png')


def before_onset_samples(onset: int | None, window_n: int, fs: float) -> tuple[int, str]:
    """Return how many samples before the onset to compare with after it, and why none if none.

    As many as the window after it, or all there are if fewer (a short run whose onset comes less
    than a window after its start: the envelope spectrum's line amplitudes do not depend on its
    length), but at least :data:`MIN_COMPARE_SAMPLES`; with fewer, none and a note saying so.
    """
    if onset is None:
        return 0, 'no onset of a bearing fault in the ground truth: nothing to compare before'
    n = min(window_n, onset)
    if n < MIN_COMPARE_SAMPLES:
        return 0, (f'no before-onset comparison: the onset leaves {onset / fs * 1e3:.1f} ms of '
                   f'signal before it ({MIN_COMPARE_SAMPLES / fs * 1e3:.1f} ms needed)')
    note = '' if n == window_n else f'before the onset: the {n / fs:.3f} s there are'
    return n, note


def defect_band(acc: np.ndarray, fs: float, lines: dict, f_rot: float):
    """Return the kurtogram whose best band the envelope of ``acc`` is demodulated in.

    The recording's anti-alias filter cuts at 0.4 x the rate (sampling.py); bands clear of
    the first shaft orders, where the unbalance response and the rotor's transients live, and
    wide enough for the envelope to hold the defect lines: the strictest of these that some band
    meets.
    """
    widest = max(lines.values(), default=0.0)
    race = min((lines[k] for k in ('BPFO', 'BPFI') if k in lines), default=0.0)
    bands = (
        (MIN_ORDER * f_rot, 2 * widest),
        (MIN_ORDER * f_rot, 2 * race),
        (0.0, 2 * race),
        (MIN_ORDER * f_rot, 0.0),
        (0.0, 0.0),
    )
    for min_hz, min_bw in bands:
        kg = kurtogram(acc, fs, 6, max_hz=PASSBAND * fs, min_hz=min_hz, min_bandwidth_hz=min_bw)
        if kg.best_kurtosis > 0.0:
            break
    return kg


def _plot_kurtogram(ax, kg, fs: float, what: str) -> None:
    """Draw a kurtogram (levels down, frequency across) in ``ax``."""
    nrow = len(kg.levels)
    width = max(len(r) for r in kg.kurtosis)
    img = np.zeros((nrow, width))
    shade = np.zeros((nrow, width, 4))
    for i, row in enumerate(kg.kurtosis):  # each band its own cells (no smearing across bands)
        cells = (np.arange(width) * len(row)) // width
        img[i] = row[cells]
        if kg.candidates is not None:  # bands that could not be chosen: greyed over
            shade[i, ~kg.candidates[i][cells]] = (0.55, 0.55, 0.55, 0.75)
    image = ax.imshow(img, aspect='auto', extent=[0, PASSBAND * fs, nrow, 0], cmap='magma')
    ax.imshow(shade, aspect='auto', extent=[0, PASSBAND * fs, nrow, 0])
    ax.figure.colorbar(image, ax=ax, pad=0.01, label='spectral kurtosis (0: Gaussian)')
    row = int(np.flatnonzero(np.asarray(kg.levels) == kg.best_level)[0])
    lo = kg.best_center_hz - kg.best_bandwidth_hz / 2
    ax.add_patch(matplotlib_rectangle((lo, row), kg.best_bandwidth_hz, 1.0))
    ax.set_yticks(np.arange(nrow) + 0.5)
    ax.set_yticklabels([f'{lv:g}' for lv in kg.levels])
    ax.set_ylabel('level')
    ax.set_title(
        f'kurtogram, {what} acceleration: chosen {lo:.0f}-{lo + kg.best_bandwidth_hz:.0f} Hz '
        f'(boxed), kurtosis {kg.best_kurtosis:.2f}\nthe largest of the bands above '
        f'{MIN_ORDER:g}x and wide enough for the defect lines (the others greyed)',
        fontsize=8,
    )


def matplotlib_rectangle(xy, width: float, height: float):
    """Return an unfilled cyan rectangle (the kurtogram's chosen band)."""
    from matplotlib.patches import Rectangle

    return Rectangle(xy, width, height, fill=False, edgecolor='cyan', lw=1.5)


def _envelope_panel(ax, acc, before, fs: float, kg, lines: dict, f_rot: float, what: str) -> dict:
    """Draw the squared-envelope spectrum (and the one before the onset) with the defect lines.

    Returns the band and the amplitudes at the lines' harmonics, after and before.
    """
    f_env, a_env = envelope_spectrum(acc, fs, kg.best_center_hz, kg.best_bandwidth_hz)
    f_bef, a_bef = (
        envelope_spectrum(before, fs, kg.best_center_hz, kg.best_bandwidth_hz)
        if before is not None
        else (np.zeros(0), np.zeros(0))
    )
    top = f_env[-1] if len(f_env) else fs / 2
    # an envelope holds frequencies up to its band's width: beyond, nothing to look at
    fmax = min(top, kg.best_bandwidth_hz, 1.3 * HARMONICS * max(lines.values(), default=f_rot))
    floor = 1e-300
    if len(f_bef):
        kb = (f_bef > 0) & (f_bef <= fmax)
        ax.semilogy(f_bef[kb], a_bef[kb] + floor, lw=0.7, color='0.6', label='before the onset')
    keep = (f_env > 0) & (f_env <= fmax)
    ax.semilogy(f_env[keep], a_env[keep] + floor, lw=0.7, color='k',
                label='after' if len(f_bef) else None)
    after_amps, before_amps = {}, {}
    for key, label, colour in MARKERS:
        if label not in lines:
            continue
        for h in range(1, HARMONICS + 1):
            fh = h * lines[label]
            if fh >= fmax:
                continue
            for f, a, out in ((f_env, a_env, after_amps), (f_bef, a_bef, before_amps)):
                value = line_amplitude(f, a, fh, f_rot)
                if value is not None:
                    out[f'{h}x{label}'] = value
        # the legend: the line, and how its fundamental moved over the onset (the comparison an
        # engineer makes first)
        name = f'{label} {lines[label]:.1f} Hz and harmonics'
        first = f'1x{label}'
        if first in after_amps and before_amps.get(first, 0.0) > 0.0:
            name += f': {after_amps[first] / before_amps[first]:.2g} x before'
        for h in range(1, HARMONICS + 1):
            if h * lines[label] < fmax:
                ax.axvline(h * lines[label], color=colour, ls='--', lw=0.8,
                           label=name if h == 1 else None)
    ax.axvline(f_rot, color='tab:blue', ls=':', lw=0.8, label=f'1x shaft {f_rot:.1f} Hz')
    ax.set_ylabel('sq. envelope (m^2/s^4, log)')
    ax.set_xlim(0, fmax)
    if keep.any():  # the lines' level, not the DC bin's, sets the scale
        shown = a_env[keep][a_env[keep] > 0]
        if len(shown):
            ax.set_ylim(np.percentile(shown, 1) / 3, shown.max() * 3)
    ax.set_title(
        f'{what}, band {kg.best_center_hz - kg.best_bandwidth_hz / 2:.0f}-'
        f'{kg.best_center_hz + kg.best_bandwidth_hz / 2:.0f} Hz',
        fontsize=9,
    )
    ax.legend(loc='upper right', fontsize=7)
    return {
        'band_hz': [
            kg.best_center_hz - kg.best_bandwidth_hz / 2,
            kg.best_center_hz + kg.best_bandwidth_hz / 2,
        ],
        'level': kg.best_level,
        'band_kurtosis': kg.best_kurtosis,
        'at_lines': after_amps,
        'before': before_amps,
    }


def _ratios_from_rotor(s: Streams, support: str) -> dict[str, float]:
    """Return the bearing's frequency ratios from the rotor YAML in the bag ({} without one)."""
    text = s.custom_data.get('rotor_yaml')
    if not text:
        return {}
    from ..model.definition import parse_rotor
    from ..validation import parse_yaml

    defn = parse_rotor(parse_yaml(text, 'bag rotor'), 'bag rotor')
    for sup in defn.supports:
        if sup.name == support:
            return sup.ball_bearing.frequency_ratios()
    return {}
