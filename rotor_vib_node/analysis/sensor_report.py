"""The report's sensor section: what the recorded virtual sensors (rotor/sensors) show.

* Casing accelerometers: the amplitude spectrum (g) and the squared-envelope spectrum in the band
  the fast kurtogram picks, with the defect lines of the bearing under the accelerometer (from the
  rotor recorded in the bag) and their amplitudes; after the first bearing fault's onset when the
  ground truth has one (with the same length before it, grey), else the second half.
* Proximity probes: the orbit of each x/y pair at a station (two probes on the same mount at
  different angles; their readings solved back to the rotor's x and y), as API 670 monitors show.
* Keyphasor: the revolutions from its rising edges, the speed they give against the tach channel,
  and the order spectrum of the first accelerometer resampled at uniform shaft angle between the
  pulses (computed order tracking, the speed from the keyphasor, not the model's).
"""

from __future__ import annotations

import math

import numpy as np

from .bagread import Streams
from .fault_report import (
    _envelope_panel,
    _ratios_from_rotor,
    active_spans,
    before_onset_samples,
    defect_band,
    MARKERS,
    PASSBAND,
)
from ..sensors.base import direction, STANDARD_GRAVITY
from ..units import RPM_PER_RAD_S
from ..validation import Fields

SAMPLES_PER_REV = 64  # order spectrum: angle-domain samples a revolution (orders to 32)


def keyphasor_edges(t: np.ndarray, volts: np.ndarray) -> np.ndarray:
    """Return the times of the keyphasor's rising edges (half its pulse height crossed)."""
    top = np.max(volts) if len(volts) else 0.0
    if top <= 0.0:
        return np.zeros(0)
    high = volts > 0.5 * top
    return t[1:][high[1:] & ~high[:-1]]


def order_spectrum(t: np.ndarray, x: np.ndarray, edges: np.ndarray):
    """Return (orders, amplitude) of x resampled at uniform shaft angle between keyphasor edges.

    The angle grows by 2 pi from edge to edge, linearly in time between them.
    """
    if len(edges) < 5:
        return np.zeros(0), np.zeros(0)
    revs = np.arange(len(edges), dtype=float)
    inside = (t >= edges[0]) & (t <= edges[-1])
    angle_rev = np.interp(t[inside], edges, revs)
    uniform = np.arange(0.0, revs[-1], 1.0 / SAMPLES_PER_REV)
    y = np.interp(uniform, angle_rev, x[inside])
    y = (y - y.mean()) * np.hanning(len(y))
    amp = 2.0 * np.abs(np.fft.rfft(y)) / np.hanning(len(y)).sum()
    orders = np.fft.rfftfreq(len(y), 1.0 / SAMPLES_PER_REV)
    return orders, amp


def _probe_pairs(ss) -> list[tuple[str, str, str]]:
    """Return (station, x channel, y channel) of probes sharing a station and mount.

    At least 30 degrees apart (else the orbit cannot be solved for); none without the sensor
    configuration (a bag that lacks it).
    """
    groups = {}
    for name, kind in zip(ss.names, ss.kinds):
        c = ss.channel_config(name)
        if kind == 'probe' and c.get('station'):
            groups.setdefault((c.get('station'), c.get('mount')), []).append(name)
    pairs = []
    for (station, _mount), names in groups.items():
        if len(names) >= 2:
            gap = abs(math.sin(_angle_rad(ss, names[1]) - _angle_rad(ss, names[0])))
            if gap > math.sin(math.radians(30)):
                pairs.append((station, names[0], names[1]))
    return pairs


def _angle_rad(ss, name: str) -> float:
    """Return a channel's direction as its YAML entry gives it (``sensors.base.direction``)."""
    return direction(Fields(ss.channel_config(name), "the bag's sensor configuration"))


def sensor_section(s: Streams, t0: float, save, plt) -> dict | None:
    """Draw the sensor figures and return the summary's ``sensors`` part (None: no sensors)."""
    ss = s.sensors
    if ss is None:
        return None
    seg = ss.longest_segment()
    rec = _SensorRecord(ss, ss.t[seg] - t0, ss.samples[seg])
    t, fs = rec.t, ss.fs_hz
    tach = rec.by_kind.get('tach', [])
    out = {
        'sample_rate_hz': fs,
        'channels': [{'name': n, 'unit': u, 'kind': k} for n, u, k in
                     zip(ss.names, ss.units, ss.kinds)],
        'gaps': [{'first_missing_index': g[0], 'missing': g[1]} for g in ss.gaps],
    }
    edges = np.zeros(0)
    kp = rec.by_kind.get('keyphasor', [])
    if kp:
        edges = keyphasor_edges(t, rec.channel(kp[0]))
        rev_s = np.diff(edges)
        out['keyphasor'] = {
            'channel': kp[0],
            'revolutions': int(max(0, len(edges) - 1)),
            'speed_rpm_median': float(60.0 / np.median(rev_s)) if len(rev_s) else None,
        }
        if tach:
            out['keyphasor']['tach_rpm_median'] = float(
                np.median(rec.channel(tach[0])) * RPM_PER_RAD_S
            )
    stretch = _diagnosed_stretch(s, t, t0, fs)
    start, stop = stretch[:2]
    speed = rec.channel(tach[0])[start:stop] if tach else None
    f_rot = (float(np.median(speed)) / (2 * math.pi) if speed is not None
             else (out.get('keyphasor', {}).get('speed_rpm_median') or 0.0) / 60.0)
    accs = rec.by_kind.get('accelerometer', [])
    out['accelerometers'] = _accelerometer_figure(s, rec, accs, stretch, f_rot, save, plt)
    out['probe_orbits'] = _probe_orbit_figure(rec, save, plt)
    if accs and len(edges) >= 5:
        out['order_spectrum'] = _order_spectrum_figure(rec, accs[0], edges, save, plt)
    return out


class _SensorRecord:
    """The analysed segment of the sensor stream: time axis, samples, channels by name and kind."""

    def __init__(self, ss, t: np.ndarray, data: np.ndarray):
        self.ss, self.t, self.data = ss, t, data
        self.fs = ss.fs_hz
        self.col = {n: k for k, n in enumerate(ss.names)}
        self.by_kind: dict[str, list[str]] = {}
        for name, kind in zip(ss.names, ss.kinds):
            self.by_kind.setdefault(kind, []).append(name)

    def channel(self, name: str) -> np.ndarray:
        """Return one channel's samples."""
        return self.data[:, self.col[name]]


def _diagnosed_stretch(s: Streams, t: np.ndarray, t0: float, fs: float) -> tuple:
    """Return (start, stop, onset index, samples before the onset, their note).

    After the first bearing fault's onset (past its transient) when the ground truth has one,
    else the second half; at most 0.5 s.
    """
    bearing_faults = {f['name'] for f in s.fault_onsets().values() if f['bpfo'] > 0}
    spans = active_spans(s, t0)  # on this section's time axis, as the ground truth recorded
    onset = min((sp[0][0] for n, sp in spans.items() if n in bearing_faults and sp), default=None)
    start = int(np.searchsorted(t, onset + 0.02)) if onset is not None else len(t) // 2
    if len(t) - start < 1024:
        start, onset = len(t) // 2, None
    stop = min(len(t), start + int(0.5 * fs))
    onset_i = int(np.searchsorted(t, onset)) if onset is not None else None
    n_before, before_note = before_onset_samples(onset_i, stop - start, fs)
    return start, stop, onset_i, n_before, before_note


def _accelerometer_figure(s: Streams, rec: _SensorRecord, accs: list[str], stretch: tuple,
                          f_rot: float, save, plt) -> list[dict]:
    """Draw each accelerometer's spectrum and envelope spectrum; return their summaries."""
    if not accs:
        return []
    fig, axes = plt.subplots(len(accs), 2, figsize=(12, 3.4 * len(accs)), squeeze=False)
    results = [
        _accelerometer_row(s, rec, name, stretch, f_rot, axes[row])
        for row, name in enumerate(accs)
    ]
    save(fig, 'sensor_accelerometers.png')
    return results


def _accelerometer_row(s: Streams, rec: _SensorRecord, name: str, stretch: tuple, f_rot: float,
                       axes) -> dict:
    """Draw one accelerometer's spectrum and envelope spectrum (``axes``: the two panels)."""
    start, stop, onset_i, n_before, before_note = stretch
    t, fs = rec.t, rec.fs
    x = rec.channel(name)
    support = rec.ss.channel_config(name).get('support', '')
    ratios = _ratios_from_rotor(s, support)
    lines = {label: ratios[key] * f_rot * (2.0 if key == 'bsf' else 1.0)
             for key, label, _ in MARKERS if key in ratios}
    window = x[start:stop]
    n = 2 ** int(math.log2(max(256, min(len(window), 8192))))
    spec = np.abs(np.fft.rfft((window[-n:] - window[-n:].mean()) * np.hanning(n)))
    spec *= 2.0 / np.hanning(n).sum() / STANDARD_GRAVITY
    freq = np.fft.rfftfreq(n, 1.0 / fs)
    ax = axes[0]
    ax.semilogy(freq, spec + 1e-9, lw=0.6)
    ax.set_xlim(0, PASSBAND * fs)
    ax.set_xlabel('frequency (Hz)')
    ax.set_ylabel('amplitude (g)')
    ax.set_title(f'{name} (casing {support}) spectrum, {t[start]:.2f}-{t[stop - 1]:.2f} s',
                 fontsize=9)
    kg = defect_band(window, fs, lines, f_rot)
    before = x[onset_i - n_before: onset_i] if n_before else None
    env = _envelope_panel(axes[1], window, before, fs, kg, lines, f_rot, f'{name} envelope')
    if before_note:
        axes[1].text(0.01, 0.97, before_note, transform=axes[1].transAxes,
                     fontsize=7, va='top', color='0.3')
    axes[1].set_xlabel('frequency (Hz)')
    width = env['band_hz'][1] - env['band_hz'][0]
    race = min((lines[k] for k in ('BPFO', 'BPFI') if k in lines), default=0.0)
    note = ''
    if race and width < 2 * race:
        note = (f'the race lines ({race:.0f} Hz and up) do not fit an envelope at this '
                f'rate: the kept band is 0-{PASSBAND * fs:.0f} Hz and an envelope of a '
                f'line needs a band twice its frequency (a higher sensor rate would)')
    return {
        'channel': name,
        'note': note,
        'before_onset_note': before_note,
        'support': support,
        'rms_g': float(np.std(window) / STANDARD_GRAVITY),
        'kurtosis': float(np.mean((window - window.mean()) ** 4)
                          / max(np.var(window) ** 2, 1e-300)),
        'defect_lines_hz': lines,
        'envelope': env,
    }


def _probe_orbit_figure(rec: _SensorRecord, save, plt) -> list[dict]:
    """Draw the orbit of each x/y probe pair over the last 50 ms; return their peak-to-peaks."""
    orbits = []
    pairs = _probe_pairs(rec.ss)
    if not pairs:
        return orbits
    t = rec.t
    fig, axes = plt.subplots(1, len(pairs), figsize=(5 * len(pairs), 5), squeeze=False)
    tail = slice(max(0, len(t) - int(0.05 * rec.fs)), len(t))
    for k, (station, a, b) in enumerate(pairs):
        th = [_angle_rad(rec.ss, a), _angle_rad(rec.ss, b)]
        m = np.array([[math.cos(th[0]), math.sin(th[0])], [math.cos(th[1]), math.sin(th[1])]])
        uv = rec.data[tail][:, [rec.col[a], rec.col[b]]]
        xy = np.linalg.solve(m, uv.T).T * 1e6
        ax = axes[0, k]
        ax.plot(xy[:, 0], xy[:, 1], lw=0.6)
        ax.set_aspect('equal', adjustable='datalim')
        ax.set_xlabel('x (um)')
        ax.set_ylabel('y (um)')
        span = t[tail][-1] - t[tail][0]
        ax.set_title(f'probe orbit at {station} ({a}, {b}), last {span:.2f} s', fontsize=9)
        orbits.append({'station': station, 'channels': [a, b],
                       'peak_to_peak_um': [float(np.ptp(xy[:, 0])), float(np.ptp(xy[:, 1]))]})
    save(fig, 'sensor_probe_orbits.png')
    return orbits


def _order_spectrum_figure(rec: _SensorRecord, acc: str, edges: np.ndarray, save, plt) -> dict:
    """Draw the order spectrum of accelerometer ``acc`` from the keyphasor; return its peaks."""
    orders, amp = order_spectrum(rec.t, rec.channel(acc), edges)
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.semilogy(orders, amp / STANDARD_GRAVITY + 1e-9, lw=0.7)
    ax.set_xlim(0, SAMPLES_PER_REV / 2)
    ax.set_xlabel('order (from the keyphasor)')
    ax.set_ylabel(f'{acc} amplitude (g)')
    ax.set_title(f'order spectrum of {acc}: {len(edges) - 1} revolutions resampled at '
                 f'{SAMPLES_PER_REV} a revolution between keyphasor pulses', fontsize=9)
    save(fig, 'sensor_order_spectrum.png')
    top = np.argsort(amp)[::-1][:5]
    return {
        'channel': acc,
        'largest_orders': [{'order': float(orders[i]), 'amplitude_g':
                            float(amp[i] / STANDARD_GRAVITY)} for i in sorted(top)],
    }
