"""``rotor-vib analyze BAG --out DIR``: the seed paper's figures from any rotor_vib bag.

For a chosen channel (a disk or a bearing journal; default: the first disk, the response node):
time history with envelope and speed (Figs. 7-8), shaft orbit (Fig. 11a), amplitude spectrum with
1x, harmonics, subharmonics and the bearing lines labelled (Fig. 11b), waterfall against speed
(Fig. 10), bifurcation diagram from once-per-revolution samples against speed (Fig. 9), order
tracking (orders against speed, for run-ups and run-downs). PNGs, ``summary.json`` and a
single-page ``report.html``. mm / um and rpm at this edge.
"""

from __future__ import annotations

import html
import json
import math
from pathlib import Path
import sys

import numpy as np

from .bagread import bearing_lines_hz, FlightInputs, mode_lines_hz, read_bag, Streams
from .signals import (
    amplitude_spectrum,
    distinct_peaks,
    once_per_rev,
    order_spectrum,
    order_track,
    Peak,
    spectral_peaks,
    steady_stretch,
    sweep_maxima,
    waterfall,
)
from ..errors import RotorVibError
from ..units import RAD_S_PER_RPM as RPM


def channel(streams: Streams, name: str | None) -> tuple[str, np.ndarray]:
    """(label, xy (n, 2)) of a disk or a bearing journal by name (default: the first disk)."""
    if name is None:
        name = streams.disk_names[0] if streams.disk_names else streams.bearing_names[0]
    if name in streams.disk_names:
        return f'disk {name}', streams.disk_xy_m[:, streams.disk_names.index(name), :]
    if name in streams.bearing_names:
        return f'journal {name}', streams.journal_xy_m[:, streams.bearing_names.index(name), :]
    raise RotorVibError(
        f'no channel {name!r} in the bag (disks: {", ".join(streams.disk_names)}; '
        f'bearings: {", ".join(streams.bearing_names)})'
    )


def _warn(message: str) -> None:
    print(f'warning: {message}', file=sys.stderr, flush=True)


def analyze(
    bag: str | Path, out: str | Path, channel_name: str | None = None, progress=print, warn=_warn
) -> dict:
    """Return the report of ``bag`` in ``out``; returns the summary.

    A damaged bag (a file cut short, no footer, a corrupt chunk) is analysed up to and past the
    damage; ``warn`` is told what was lost, and so are the summary (``damage``) and the HTML page.
    """
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    progress('reading the bag ...')
    s, flight = read_bag(bag)
    for line in s.damage:
        warn(line)
    seg = s.longest_segment()
    label, xy_all = channel(s, channel_name)
    t = s.t[seg] - s.t[seg][0]
    xy = xy_all[seg]
    ok = np.all(np.isfinite(xy), axis=1)
    t, xy = t[ok], xy[ok]
    speed = s.speed_rad_s[seg][ok]
    psi = s.shaft_angle_rad[seg][ok]
    fs = s.fs_hz
    if len(t) < 64:
        raise RotorVibError(f'{bag}: too few samples to analyse ({len(t)})')
    figs = {}

    def save(fig, name):
        fig.tight_layout()
        fig.savefig(out / name, dpi=110)
        plt.close(fig)
        figs[name.rsplit('.', 1)[0]] = name

    progress('time history and orbit ...')
    _time_history_and_orbit(t, xy, speed, fs, label, save, plt)
    progress('spectrum ...')
    half = slice(len(t) // 2, len(t))
    spectrum = steady_spectrum(t, xy[:, 0], speed, psi, fs, s.custom_data, half)
    _spectrum_figure(spectrum, label, save, plt)

    progress('bearing diagnostics (kurtogram, envelope spectrum, condition indicators) ...')
    from .fault_report import fault_section

    # on the flight figure's time axis when there is one (the node's output may begin after the
    # flight did)
    t0_diag = min(float(s.t[0]), flight.start_s) if not flight.empty else float(s.t[seg][0])
    diagnostics = fault_section(s, s.t[seg] - t0_diag, t0_diag, seg, save, plt)

    sensors = None
    if s.sensors is not None:
        progress('sensors (accelerometer spectra and envelopes, probe orbits, keyphasor) ...')
        from .sensor_report import sensor_section

        sensors = sensor_section(s, t0_diag, save, plt)

    progress('waterfall, bifurcation and order tracking ...')
    critical = _speed_figures(t, xy, speed, psi, fs, label, save, plt)

    maneuvers = _flight_section(s, flight, xy_all, label, save, progress)

    summary = _summary(bag, label, s, t, xy, speed, spectrum, half, {
        'critical_speed_peaks': critical, 'maneuvers': maneuvers,
        'bearing_diagnostics': diagnostics, 'sensors': sensors, 'figures': figs})
    (out / 'summary.json').write_text(json.dumps(summary, indent=2))
    (out / 'report.html').write_text(_html(summary))
    progress(f'report: {out / "report.html"}')
    return summary


def _summary(bag, label: str, s, t, xy, speed, spectrum: dict, half: slice,
             sections: dict) -> dict:
    """Return the report's summary.json: the stream, the channel's figures, and ``sections``."""
    um = 1e6
    fs = s.fs_hz
    peaks, f_rot = spectrum['peaks'], spectrum['rotation_hz']
    return {
        'bag': str(bag),
        'channel': label,
        'samples': int(len(s.index)),
        'analysed_samples': int(len(t)),
        'sample_rate_hz': fs,
        'gaps': [{'first_missing_index': g[0], 'missing': g[1]} for g in s.gaps],
        'truncated_bag': s.truncated,
        'damage': s.damage,
        'duration_s': float(t[-1]),
        'speed_rpm_range': [float(speed.min() / RPM), float(speed.max() / RPM)],
        'rms_um': float(np.std(xy[half, 0]) * um),
        'peak_to_peak_um': float(np.ptp(xy[half, 0]) * um),
        # every line named: an order, a bearing line, or its ratio to the shaft speed
        'peaks': [
            {
                'frequency_hz': p.frequency_hz,
                'amplitude_um': p.amplitude * um,
                'label': p.label or f'{p.frequency_hz / f_rot:.2f}x (not an order)',
            }
            for p in peaks
        ],
        'spectrum': {
            k: v for k, v in spectrum.items() if k in ('kind', 'title', 'from_s', 'to_s', 'rpm')
        },
        'bearing_lines_hz': spectrum['lines'],
        **sections,
    }


def _time_history_and_orbit(t, xy, speed, fs: float, label: str, save, plt) -> None:
    """Draw the channel's x against time (with its envelope and the speed) and its last orbit."""
    um = 1e6
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.plot(t, xy[:, 0] * um, lw=0.4, label='x')
    n_env = max(1, int(0.005 * fs))
    k = len(t) // n_env
    if k > 1:
        env = np.abs(xy[: k * n_env, 0]).reshape(k, n_env).max(axis=1)
        ax.plot(
            t[: k * n_env].reshape(k, n_env).mean(axis=1), env * um, 'k', lw=1, label='envelope'
        )
    ax.set_xlabel('time (s)')
    ax.set_ylabel(f'{label} x (um)')
    ax2 = ax.twinx()
    ax2.plot(t, speed / RPM, 'r', lw=1)
    ax2.set_ylabel('speed (rpm)', color='r')
    ax.legend(loc='upper left')
    save(fig, 'time_history.png')
    tail = slice(max(0, len(t) - int(0.1 * fs)), len(t))
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(xy[tail, 0] * um, xy[tail, 1] * um, lw=0.6)
    ax.set_xlabel('x (um)')
    ax.set_ylabel('y (um)')
    ax.set_title(f'{label} orbit, last {min(0.1, t[-1]):.2f} s')
    ax.set_aspect('equal', adjustable='datalim')
    save(fig, 'orbit.png')


def _spectrum_figure(spectrum: dict, label: str, save, plt) -> None:
    """Draw the report's spectrum (:func:`steady_spectrum`) with its peaks and bearing lines."""
    um = 1e6
    peaks, lines, f_rot = spectrum['peaks'], spectrum['lines'], spectrum['rotation_hz']
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.semilogy(spectrum['axis'], spectrum['amplitude'] * um + 1e-9, lw=0.7)
    if spectrum['kind'] == 'frequency':
        for name, f in lines.items():
            if name.startswith('VC') and f < spectrum['axis'][-1]:
                ax.axvline(f, color='g', ls=':', lw=0.8, label=f'{name} {f:.0f} Hz')
        ax.set_xlim(
            0,
            min(spectrum['axis'][-1], max(10 * f_rot, 1.2 * max(lines.values(), default=0), 100)),
        )
        ax.set_xlabel('frequency (Hz)')
    else:
        ax.set_xlim(0, 10)
        ax.set_xlabel('order (multiples of the shaft speed)')
    ax.set_ylabel('amplitude of x (um)')
    ax.set_title(f'{label}: {spectrum["title"]}', fontsize=10)
    order_axis = spectrum['kind'] == 'order'
    label_peaks(
        ax,
        [
            (
                p.frequency_hz / f_rot if order_axis else p.frequency_hz,
                p.amplitude * um,
                p.label or f'{p.frequency_hz:.0f} Hz',
            )
            for p in peaks
        ],
    )
    if ax.get_legend_handles_labels()[0]:  # the varying-compliance lines, named
        ax.legend(loc='upper right', fontsize=7)
    save(fig, 'spectrum.png')


def _speed_figures(t, xy, speed, psi, fs: float, label: str, save, plt) -> list[dict]:
    """Draw the waterfall, the bifurcation diagram and the order tracking; return the 1x maxima.

    The maxima of the speed sweeps (``critical_speed_peaks`` of the summary), where the speed
    swept over more than 1000 rpm.
    """
    um = 1e6
    wf, ws, rows, wt = waterfall(xy[:, 0], fs, speed, segment_s=min(0.05, t[-1] / 4), t=t)
    if len(rows) >= 2:
        # against time, the speed beside it: a flight's speed goes up and down, so speed cannot be
        # the axis (it would list speeds out of order)
        fig, (ax, ax_s) = plt.subplots(
            1, 2, figsize=(11, 5), sharey=True, gridspec_kw={'width_ratios': [5, 1]}
        )
        fmax = min(wf[-1], max(5 * float(np.max(speed)) / (2 * math.pi), 500.0))
        keep = wf <= fmax
        seg_dt = (wt[1] - wt[0]) if len(wt) > 1 else 0.0
        im = ax.imshow(
            np.log10(rows[:, keep] * um + 1e-6),
            aspect='auto',
            origin='lower',
            extent=[wf[0], fmax, wt[0] - seg_dt / 2, wt[-1] + seg_dt / 2],
            cmap='viridis',
            interpolation='nearest',
        )
        for k, style in ((1, '-'), (2, '--')):
            ax.plot(k * speed / (2 * math.pi), t, 'w', ls=style, lw=0.6, alpha=0.7, label=f'{k}x')
        ax.set_xlim(wf[0], fmax)
        ax.set_xlabel('frequency (Hz)')
        ax.set_ylabel('time (s)')
        ax.set_title('waterfall (log10 amplitude, um; white: 1x, 2x of the speed)')
        fig.colorbar(im, ax=ax, pad=0.01, label='log10 um')
        ax_s.plot(speed / RPM, t, 'r', lw=1)
        ax_s.set_xlabel('speed (rpm)')
        ax_s.set_title('speed')
        save(fig, 'waterfall.png')
    tp, xp, yp, sp = once_per_rev(t, psi, xy[:, 0], xy[:, 1], speed)
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.plot(sp / RPM, xp * um, '.', ms=2)
    ax.set_xlabel('speed (rpm)')
    ax.set_ylabel(f'{label} x once per revolution (um)')
    ax.set_title('bifurcation diagram (Poincare samples)')
    save(fig, 'bifurcation.png')
    o_speed, orders = order_track(t, psi, speed, xy[:, 0])
    critical = []
    if len(o_speed) > 4 and np.ptp(o_speed) > 1000:
        fig, ax = plt.subplots(figsize=(10, 4))
        for o, a in orders.items():
            ax.plot(o_speed, a * um, label=f'{o:g}x')
        critical = [
            {
                'speed_rpm': m['speed_rpm'],
                'amplitude_um': m['amplitude'] * um,
                'sweep': m['direction'],
            }
            for m in sweep_maxima(o_speed, orders[1])
        ]
        ax.set_xlabel('speed (rpm)')
        ax.set_ylabel('order amplitude (um)')
        ax.set_title('order tracking')
        ax.legend()
        save(fig, 'order_tracking.png')

    return critical


def _flight_section(s, flight, xy_all, label: str, save, progress) -> list[dict]:
    """Draw the flight's inputs beside the rotor's response; return the per-maneuver table."""
    maneuvers = []
    if not flight.empty:
        # the whole recording, not only the longest stretch without a gap that the spectra need: a
        # node that fell behind for a moment must not cut maneuvers out of the flight's table
        progress('flight inputs next to the rotor response ...')
        # ... nor the start of the flight, if the node's output began after it (a node that started
        # late)
        whole = np.all(np.isfinite(xy_all), axis=1)
        t0 = min(float(s.t[0]), flight.start_s)
        t_all = s.t - t0
        fig, maneuvers = flight_figure(
            flight,
            t0,
            t_all[whole],
            xy_all[whole],
            s.speed_rad_s[whole],
            label,
            gaps=gap_spans(s, t_all),
        )
        save(fig, 'flight.png')

    return maneuvers


def steady_spectrum(t, x, speed, psi, fs: float, custom: dict, fallback: slice) -> dict:
    """Return the report's spectrum: of the longest steady-speed stretch, else against orders.

    A spectrum over a varying speed smears each line over the speeds it swept (one line listed
    eight times as 397-400 Hz peaks); over a stretch whose speed holds within 0.5 % (at least
    0.2 s), lines are sharp and labelled as orders of that speed. Without one, an order spectrum
    of the ``fallback`` part (computed order tracking: lines locked to the shaft stay lines) and
    the speed spread in its title. Peaks closer than 3 % merge (distinct lines only).
    """
    stretch = steady_stretch(speed, fs)
    n = stretch.stop - stretch.start
    if n >= max(int(0.2 * fs), 1024):
        sl = stretch
        w = float(np.median(speed[sl]))
        f_rot = w / (2 * math.pi)
        lines = bearing_lines_hz(custom, w)
        axis, amp = amplitude_spectrum(x[sl], fs)
        # vibration lines: above a tenth of the shaft speed (below are the maneuvers' quasi-static
        # responses, seconds long); named as orders first, then the bearings' lines, then the
        # rotor's natural frequencies at this speed (the lines that are no order)
        keep = axis >= 0.1 * f_rot
        names = {**lines, **mode_lines_hz(custom, w, float(axis[-1]))}
        raw = spectral_peaks(axis[keep], amp[keep], n=400, rotation_hz=f_rot, extra_lines=names)
        peaks = sorted(
            sorted(distinct_peaks(raw), key=lambda p: -p.amplitude)[:8],
            key=lambda p: p.frequency_hz,
        )
        title = (
            f'spectrum of {t[sl][0]:.2f}-{t[sl][-1]:.2f} s at {w / RPM:.0f} rpm (speed within '
            '+-0.5 %; green: varying compliance)'
        )
        return {
            'kind': 'frequency',
            'axis': axis,
            'amplitude': amp,
            'peaks': peaks,
            'lines': lines,
            'rotation_hz': f_rot,
            'title': title,
            'from_s': float(t[sl][0]),
            'to_s': float(t[sl][-1]),
            'rpm': w / RPM,
        }
    sl = fallback
    w = float(np.median(speed[sl]))
    f_rot = w / (2 * math.pi)
    orders, amp = order_spectrum(psi[sl], x[sl])
    keep = orders >= 0.1
    raw = spectral_peaks(orders[keep], amp[keep], n=400, rotation_hz=1.0)
    peaks = [
        Peak(p.frequency_hz * f_rot, p.amplitude, p.label or f'{p.frequency_hz:.2f} order')
        for p in sorted(
            sorted(distinct_peaks(raw), key=lambda p: -p.amplitude)[:8],
            key=lambda p: p.frequency_hz,
        )
    ]
    lo, hi = float(np.min(speed[sl]) / RPM), float(np.max(speed[sl]) / RPM)
    title = (
        f'order spectrum of {t[sl][0]:.2f}-{t[sl][-1]:.2f} s (speed {lo:.0f}-{hi:.0f} rpm: no '
        'steady stretch; lines locked to the shaft)'
    )
    return {
        'kind': 'order',
        'axis': orders,
        'amplitude': amp,
        'peaks': peaks,
        'lines': {},
        'rotation_hz': f_rot,
        'title': title,
        'from_s': float(t[sl][0]),
        'to_s': float(t[sl][-1]),
        'rpm': w / RPM,
    }


def label_peaks(ax, peaks) -> None:
    """Annotate (x, y, text) peaks in rows above the data, no two labels overlapping.

    Labels sit in rows near the top of the axes (a label closer than 8 % of the width to one in a
    row goes to the next row down), each joined to its peak by a thin line; the y range grows by
    two decades (log axes) to make room.
    """
    lo, hi = ax.get_ylim()
    if ax.get_yscale() == 'log':
        ax.set_ylim(lo, hi * 100.0)
    x0, x1 = ax.get_xlim()
    span = max(x1 - x0, 1e-12)
    rows: list[list[float]] = []
    for x, y, text in sorted(peaks, key=lambda p: -p[1]):
        if not x0 <= x <= x1:
            continue
        row = next(
            (i for i, r in enumerate(rows) if all(abs(x - px) >= 0.08 * span for px in r)),
            len(rows),
        )
        if row == len(rows):
            rows.append([])
        rows[row].append(x)
        ax.annotate(
            text,
            xy=(x, y),
            xycoords='data',
            xytext=(x, 0.95 - 0.075 * row),
            textcoords=('data', 'axes fraction'),
            fontsize=8,
            ha='center',
            va='top',
            arrowprops={'arrowstyle': '-', 'lw': 0.4, 'color': '0.5', 'shrinkA': 0, 'shrinkB': 2},
        )


def maneuver_segments(
    flight: FlightInputs, t0: float, t_end: float
) -> list[tuple[str, float, float]]:
    """Return (label, start, end) in seconds after ``t0`` of the maneuver labels in [0, t_end].

    One "recording" segment if the bag has no labels.
    """
    marks = [(t - t0, text) for t, text in flight.maneuvers]
    if not marks:
        return [('recording', 0.0, t_end)]
    out = []
    for k, (start, text) in enumerate(marks):
        end = marks[k + 1][0] if k + 1 < len(marks) else t_end
        start, end = max(start, 0.0), min(end, t_end)
        if end > start:
            out.append((text, start, end))
    return out


def gap_spans(s: Streams, t) -> list[tuple[float, float]]:
    """Return (start, end) on the time axis ``t`` of every gap in the streams.

    ``t`` has one entry per sample of ``s``.
    """
    breaks = np.nonzero(np.diff(s.index) != 1)[0]
    return [(float(t[k] + s.sample_period_s), float(t[k + 1])) for k in breaks]


def flight_figure(flight: FlightInputs, t0: float, t, xy, speed, label: str, gaps=()):
    """Body rates, load factor and spool speed the flight simulator sent.

    Above the rotor's response, on one time axis; and per maneuver segment the figures of both (the
    paper's scenario table, flown). ``gaps``: (start, end) spans without rotor output (the node
    fell behind), shaded.
    """
    import matplotlib.pyplot as plt

    um = 1e6
    radial = np.hypot(xy[:, 0], xy[:, 1]) * um
    n_env = max(1, len(t) // 2000)
    k = len(t) // n_env
    t_env = t[: k * n_env].reshape(k, n_env).mean(axis=1)
    env = radial[: k * n_env].reshape(k, n_env).max(axis=1)
    segments = maneuver_segments(flight, t0, float(t[-1]))
    rows = 4 if len(flight.load_t) else 3
    fig, axes = plt.subplots(rows, 1, figsize=(10, 2.2 * rows + 0.6), sharex=True)
    tt = flight.twist_t - t0
    for i, name in enumerate(('p (x, roll)', 'q (y, left)', 'r (z, up)')):
        axes[0].plot(tt, flight.rates_rad_s[:, i], lw=1, label=name)
    axes[0].set_ylabel('body rate (rad/s)')
    axes[0].legend(loc='upper right', fontsize=8, ncol=3)
    ax = 1
    if len(flight.load_t):
        axes[1].plot(flight.load_t - t0, flight.load_factor_g[:, 2], 'k', lw=1)
        axes[1].set_ylabel('load factor n_z (g)')
        ax = 2
    axes[ax].plot(
        flight.speed_t - t0, flight.speed_rpm, lw=1.5, label='engine/spool_speed (input)'
    )
    axes[ax].plot(
        t[:: max(1, len(t) // 4000)],
        speed[:: max(1, len(t) // 4000)] / RPM,
        '--',
        lw=1,
        label='rotor speed (simulated)',
    )
    axes[ax].set_ylabel('spool speed (rpm)')
    axes[ax].legend(loc='lower left', fontsize=8)
    axes[-1].plot(t_env, env, 'r', lw=1)
    for k, (g0, g1) in enumerate(gaps):
        axes[-1].axvspan(
            g0, g1, color='0.85', label='no rotor output (node fell behind)' if k == 0 else None
        )
    if gaps:
        axes[-1].legend(loc='upper right', fontsize=8)
    axes[-1].set_ylabel(f'{label}\nradial peak (um)')
    axes[-1].set_xlabel('time (s)')
    for text, start, _ in segments:
        for a in axes:
            a.axvline(start, color='0.6', lw=0.6, ls=':')
        axes[0].annotate(
            text,
            (start, 1.0),
            xycoords=('data', 'axes fraction'),
            fontsize=7,
            rotation=20,
            va='bottom',
        )
    axes[-1].set_xlim(0, float(t[-1]))
    table = [_maneuver_row(flight, t0, t, xy, radial, seg) for seg in segments]
    return fig, table


def _maneuver_row(flight: FlightInputs, t0: float, t, xy, radial_um, segment) -> dict:
    """Return one maneuver segment's row: peak body rates, load factor, spool speed, response."""
    text, start, end = segment
    tt = flight.twist_t - t0
    sel = (tt >= start) & (tt < end)
    rsel = (t >= start) & (t < end)
    ssel = (flight.speed_t - t0 >= start) & (flight.speed_t - t0 < end)
    lsel = (flight.load_t - t0 >= start) & (flight.load_t - t0 < end)
    row = {'maneuver': text, 'start_s': round(start, 3), 'end_s': round(end, 3)}
    if sel.any():
        rates = flight.rates_rad_s[sel]
        row['body_rate_peak_rad_s'] = [
            float(v) for v in rates[np.argmax(np.abs(rates), axis=0), [0, 1, 2]]
        ]
    if lsel.any():
        row['load_factor_max_g'] = float(flight.load_factor_g[lsel, 2].max())
    if ssel.any():
        row['spool_speed_rpm'] = [
            float(flight.speed_rpm[ssel].min()),
            float(flight.speed_rpm[ssel].max()),
        ]
    if rsel.any():
        row['radial_peak_um'] = float(radial_um[rsel].max())
        row['radial_mean_um'] = float(radial_um[rsel].mean())
        row['centre_um'] = [float(v) for v in (xy[rsel].mean(axis=0) * 1e6)]
    return row


def maneuver_lines(summary: dict) -> list[str]:
    """Return the per-maneuver table of an analysis summary as text lines (for a terminal)."""
    rows = summary.get('maneuvers') or []
    if not rows:
        return []
    lines = [
        f'{"maneuver":<28} {"time (s)":>11} {"peak p, q, r (rad/s)":>22} {"n_z max":>7} '
        f'{"spool speed (rpm)":>17} {"peak radial":>11}  {summary["channel"]}'
    ]
    for r in rows:
        rates = ', '.join(f'{v:5.2f}' for v in r.get('body_rate_peak_rad_s', [])) or '-'
        speed = '-'.join(f'{v:.0f}' for v in r.get('spool_speed_rpm', [])) or '-'
        nz = f'{r["load_factor_max_g"]:.2f}' if 'load_factor_max_g' in r else '-'
        peak = f'{r["radial_peak_um"]:.1f} um' if 'radial_peak_um' in r else '-'
        lines.append(
            f'{r["maneuver"][:28]:<28} {r["start_s"]:5.1f}-{r["end_s"]:<5.1f} {rates:>22} {nz:>7} '
            f'{speed:>17} {peak:>11}'
        )
    return lines


def _maneuver_table(rows: list) -> str:
    if not rows:
        return ''

    def fmt(values, f='{:.2f}'):
        return ', '.join(f.format(v) for v in values) if values is not None else '-'

    body = ''.join(
        f'<tr><td>{html.escape(r["maneuver"])}</td><td>{r["start_s"]:.1f}-{r["end_s"]:.1f}</td>'
        f'<td>{fmt(r.get("body_rate_peak_rad_s"))}</td>'
        f'<td>{fmt([r["load_factor_max_g"]]) if "load_factor_max_g" in r else "-"}</td>'
        f'<td>{fmt(r.get("spool_speed_rpm"), "{:.0f}")}</td>'
        f'<td>{fmt([r["radial_peak_um"]], "{:.1f}") if "radial_peak_um" in r else "-"}</td>'
        f'<td>{fmt(r.get("centre_um"), "{:.1f}")}</td></tr>'
        for r in rows
    )
    return (
        "<h2>flight and rotor response per maneuver</h2><table border='1' "
        "cellpadding='4'><tr><th>maneuver</th>"
        '<th>time (s)</th><th>peak body rate p, q, r (rad/s, REP-103)</th><th>max n_z (g)</th>'
        '<th>spool speed (rpm)</th><th>peak radial (um)</th><th>orbit centre x, y (um)</th></tr>'
        f'{body}</table>'
    )


def _html(summary: dict) -> str:
    rows = ''.join(
        f'<tr><td>{p["frequency_hz"]:.1f}</td><td>{p["amplitude_um"]:.3f}</td>'
        f'<td>{html.escape(p["label"])}</td></tr>'
        for p in summary['peaks']
    )
    imgs = ''.join(
        f"<h2>{html.escape(k.replace('_', ' '))}</h2><img src='{html.escape(v)}' "
        "style='max-width:100%'>"
        for k, v in summary['figures'].items()
    )
    gaps = (
        ', '.join(f'{g["missing"]} at {g["first_missing_index"]}' for g in summary['gaps'])
        or 'none'
    )
    damage = ''.join(f'<li>{html.escape(d)}</li>' for d in summary.get('damage', []))
    damage = (
        (
            "<div style='border:2px solid #c00;padding:4px 12px'><b>The bag is damaged; analysed "
            f'up to and past the damage. Lost:</b><ul>{damage}</ul></div>'
        )
        if damage
        else ''
    )
    return (
        "<!doctype html><html><head><meta charset='utf-8'><title>rotor_vib report</title>"
        '</head><body '
        f"style='font-family:sans-serif;max-width:1100px;margin:auto'><h1>rotor_vib report: "
        f'{html.escape(summary["channel"])}</h1>{damage}<p>bag {html.escape(summary["bag"])}; '
        f'{summary["analysed_samples"]} samples at {summary["sample_rate_hz"]:.0f} Hz; speed '
        f'{summary["speed_rpm_range"][0]:.0f}-{summary["speed_rpm_range"][1]:.0f} rpm; gaps: '
        f'{gaps}; '
        f'RMS {summary["rms_um"]:.2f} um, peak-to-peak {summary["peak_to_peak_um"]:.2f} um '
        '(second half)</p>'
        f"<h2>spectrum lines</h2><p>{html.escape(summary.get('spectrum', {}).get('title', ''))}"
        "</p><table border='1' "
        f"cellpadding='4'><tr><th>Hz</th><th>um</th><th>line</th></tr>{rows}</table>"
        f'{_maneuver_table(summary.get("maneuvers", []))}'
        f'{_fault_table(summary.get("bearing_diagnostics", {}))}'
        f'{_sensor_table(summary.get("sensors"))}{imgs}</body></html>'
    )


def _sensor_table(sensors: dict | None) -> str:
    """Return the sensor channels and what they show (HTML; empty without sensors)."""
    if not sensors:
        return ''
    rows = ''.join(
        f'<tr><td>{html.escape(c["name"])}</td><td>{html.escape(c["kind"])}</td>'
        f'<td>{html.escape(c["unit"])}</td></tr>'
        for c in sensors['channels']
    )
    acc = ''.join(
        f'<tr><td>{html.escape(a["channel"])}</td><td>{a["rms_g"]:.4f}</td>'
        f'<td>{a["kurtosis"]:.2f}</td><td>{a["envelope"]["band_hz"][0]:.0f}-'
        f'{a["envelope"]["band_hz"][1]:.0f}</td><td>'
        + ', '.join(f'{k} {v:.3g}' for k, v in a['envelope']['at_lines'].items())
        + '</td></tr>'
        for a in sensors.get('accelerometers', [])
    )
    kp = sensors.get('keyphasor') or {}
    speed = (
        f"<p>keyphasor: {kp['revolutions']} revolutions, {kp['speed_rpm_median']:.0f} rpm "
        f"(tach {kp.get('tach_rpm_median', float('nan')):.0f} rpm)</p>"
        if kp.get('speed_rpm_median')
        else ''
    )
    return (
        f"<h2>sensors ({sensors['sample_rate_hz']:.0f} Hz)</h2><table border='1' cellpadding='4'>"
        f'<tr><th>channel</th><th>kind</th><th>unit</th></tr>{rows}</table>{speed}'
        "<table border='1' cellpadding='4'><tr><th>accelerometer</th><th>RMS (g)</th>"
        '<th>kurtosis</th><th>envelope band (Hz)</th><th>sq. envelope at the defect lines'
        f'</th></tr>{acc}</table>'
    )


def _fault_table(diag: dict) -> str:
    """Return the ground truth of the faults and the envelope's levels at their lines (HTML)."""
    truth = diag.get('ground_truth') or []
    if not diag:
        return ''
    rows = ''.join(
        '<tr>'
        + ''.join(
            f'<td>{html.escape(str(v))}</td>'
            for v in (
                f['name'],
                f['type'],
                f['location'],
                f'{f["severity"]:.3g}',
                f'{f["size"]:.3g} {f["size_unit"]}',
                ', '.join(f'{a:.3f}-{b:.3f}' for a, b in f['active_spans_s']) or 'not yet',
                f'{f["bpfo"]:.1f} / {f["bpfi"]:.1f} / {f["bsf"]:.1f} / {f["ftf"]:.1f}',
            )
        )
        + '</tr>'
        for f in truth
    )
    before = diag.get('envelope_amplitudes_before_onset', {})
    lines = ', '.join(
        f'{k} {v:.3g}' + (f' (before the onset {before[k]:.3g})' if k in before else '')
        for k, v in diag.get('envelope_amplitudes_at_lines', {}).items()
    )
    band = diag.get('kurtogram_band_hz', [0, 0])
    head = (
        '<tr><th>fault</th><th>type</th><th>location</th><th>severity</th><th>size</th>'
        '<th>active (s)</th><th>BPFO / BPFI / BSF / FTF (Hz)</th></tr>'
    )
    table = (
        f"<table border='1' cellpadding='4'>{head}{rows}</table>"
        if truth
        else '<p>no faults recorded</p>'
    )
    return (
        f'<h2>faults (ground truth) and bearing diagnostics</h2>{table}'
        f'<p>journal {html.escape(str(diag.get("bearing", "")))} '
        f'{html.escape(str(diag.get("direction", "")))}: kurtogram band '
        f'{band[0]:.0f}-{band[1]:.0f} Hz (kurtosis {diag.get("band_kurtosis", 0):.2f}); squared '
        f'envelope at the defect lines: {html.escape(lines) or "none in range"}</p>'
    )
