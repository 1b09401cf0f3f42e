"""Signal analysis on synthetic signals with known answers."""

import math

import numpy as np
import pytest
from rotor_vib_node.analysis.signals import (
    amplitude_spectrum,
    once_per_rev,
    order_track,
    spectral_peaks,
    sweep_maxima,
    waterfall,
)


def test_sum_of_sinusoids_amplitudes_frequencies_and_labels():
    fs, T = 25000.0, 1.0
    t = np.arange(int(fs * T)) / fs
    f_rot = 333.3
    x = (
        40e-6 * np.cos(2 * math.pi * f_rot * t)
        + 8e-6 * np.sin(2 * math.pi * 2 * f_rot * t)
        + 5e-6 * np.cos(2 * math.pi * f_rot / 2 * t + 0.3)
        + 3e-6 * np.cos(2 * math.pi * 1873.0 * t)
    )
    f, a = amplitude_spectrum(x, fs)
    peaks = spectral_peaks(f, a, n=4, rotation_hz=f_rot, extra_lines={'VC left': 1873.0})
    got = {p.label: p for p in peaks}
    assert set(got) == {'1x', '2x', '1/2x', 'VC left'}
    for label, freq, amp in (
        ('1x', f_rot, 40e-6),
        ('2x', 2 * f_rot, 8e-6),
        ('1/2x', f_rot / 2, 5e-6),
        ('VC left', 1873.0, 3e-6),
    ):
        assert got[label].frequency_hz == pytest.approx(freq, abs=0.2)
        assert got[label].amplitude == pytest.approx(
            amp, rel=0.03
        )  # off-bin Hann estimate: within 3 %


def test_chirp_through_a_resonance_order_tracking_finds_it():
    """A run-up 100 -> 400 rev/s through a single-degree resonance at 250 Hz (zeta 5 %).

    The 1x order amplitude must peak at 250 * 60 = 15000 rpm, and follow |H| of the oscillator.
    """
    fs = 50000.0
    T = 3.0
    t = np.arange(int(fs * T)) / fs
    f0, f1 = 100.0, 400.0
    freq = f0 + (f1 - f0) * t / T
    psi = 2 * math.pi * (f0 * t + 0.5 * (f1 - f0) * t**2 / T)
    fn, zeta = 250.0, 0.05
    r = freq / fn
    H = 1.0 / np.sqrt((1 - r**2) ** 2 + (2 * zeta * r) ** 2)
    phase = np.arctan2(2 * zeta * r, 1 - r**2)
    x = 1e-6 * H * np.cos(psi - phase)  # quasi-steady response, slow sweep
    speeds, amps = order_track(t, np.mod(psi, 2 * math.pi), 2 * math.pi * freq, x, orders=(1, 2))
    k = int(np.argmax(amps[1]))
    assert speeds[k] == pytest.approx(15000.0, rel=0.01)
    assert amps[1][k] == pytest.approx(1e-6 / (2 * zeta), rel=0.03)
    assert amps[2].max() < 0.01 * amps[1].max()


def test_sweep_maxima_finds_the_resonance_of_each_run_and_ignores_plateaus():
    """A flight's speed history.

    A plateau, a run-down through a resonance at 15000 rpm, a plateau at idle (constant, large
    response: no sweep there), a run-up through it again, a plateau. One maximum per sweep, at the
    resonance, with its direction; the plateaus contribute nothing.
    """
    fn, zeta = 15000.0, 0.05

    def response(rpm):
        r = rpm / fn
        return 1.0 / np.sqrt((1 - r**2) ** 2 + (2 * zeta * r) ** 2)

    speed = np.concatenate(
        [
            np.full(50, 30000.0),
            np.linspace(30000, 12000, 400),
            np.full(80, 12000.0),
            np.linspace(12000, 30000, 300),
            np.full(50, 30000.0),
        ]
    )
    found = sweep_maxima(speed, response(speed))
    assert [m['direction'] for m in found] == ['run-down', 'run-up']
    for m in found:
        assert m['speed_rpm'] == pytest.approx(fn, rel=0.01)
        assert m['amplitude'] == pytest.approx(1 / (2 * zeta), rel=0.01)
    # a monotonic sweep whose maximum is at its end (no resonance inside) and a short sweep:
    # nothing
    assert sweep_maxima(np.linspace(1000, 9000, 100), response(np.linspace(1000, 9000, 100))) == []
    assert (
        sweep_maxima(np.linspace(14800, 15200, 50), response(np.linspace(14800, 15200, 50))) == []
    )


def test_quasi_periodic_motion_closes_a_curve_in_the_poincare_section():
    """Quasi-periodic x = cos(w1 t) + 0.5 cos(w2 t) with w2 / w1 irrational.

    Once per revolution of w1 the samples lie on the closed curve traced by the second frequency (a
    circle of radius 0.5 about (1, 0)).
    """
    fs = 20000.0
    t = np.arange(int(fs * 20.0)) / fs
    w1 = 2 * math.pi * 50.0
    w2 = w1 * (math.sqrt(5) - 1) / 2 * 3
    x = np.cos(w1 * t) + 0.5 * np.cos(w2 * t)
    y = np.sin(w1 * t) + 0.5 * np.sin(w2 * t)
    ts, xs, ys = once_per_rev(t, np.mod(w1 * t, 2 * math.pi), x, y)
    assert len(ts) > 900
    radius = np.hypot(xs - 1.0, ys)
    assert np.allclose(radius, 0.5, atol=2e-3)  # on the closed curve
    angles = np.sort(np.arctan2(ys, xs - 1.0))
    assert np.max(np.diff(angles)) < 0.1  # and filling it (not a few points)
    # a periodic (single-frequency) motion gives one point instead
    ts1, xs1, ys1 = once_per_rev(t, np.mod(w1 * t, 2 * math.pi), np.cos(w1 * t), np.sin(w1 * t))
    assert np.ptp(xs1) < 1e-3 and np.ptp(ys1) < 1e-3


def test_waterfall_rows_follow_the_speed():
    fs = 10000.0
    t = np.arange(int(fs * 2.0)) / fs
    f = 50 + 100 * t
    x = np.cos(2 * math.pi * np.cumsum(f) / fs)
    freqs, speeds, rows = waterfall(x, fs, 2 * math.pi * f, segment_s=0.1)
    peak_f = freqs[np.argmax(rows, axis=1)]
    np.testing.assert_allclose(peak_f, speeds / 60.0, atol=15.0)


def test_steady_stretch_finds_the_longest_hold():
    from rotor_vib_node.analysis.signals import steady_stretch

    fs = 1000.0
    speed = np.concatenate([np.full(300, 100.0), np.linspace(100, 50, 200), np.full(700, 50.0)])
    sl = steady_stretch(speed, fs)
    assert sl.stop == 1200 and 495 <= sl.start <= 510  # the 0.7 s hold at 50, not the 0.3 s one
    assert (
        steady_stretch(np.linspace(100, 50, 1000), fs).stop
        - steady_stretch(np.linspace(100, 50, 1000), fs).start
        < 20
    )  # a ramp never holds


def test_order_spectrum_keeps_an_order_locked_line_sharp_through_a_run_down():
    """2x of a run-down 600 -> 300 Hz: smeared over 600-1200 Hz, one line at order 2."""
    from rotor_vib_node.analysis.signals import order_spectrum

    fs = 20000.0
    t = np.arange(int(2.0 * fs)) / fs
    f = 600.0 - 150.0 * t
    psi = np.mod(2 * math.pi * np.cumsum(f) / fs, 2 * math.pi)
    x = 0.5 * np.cos(2 * np.unwrap(psi) + 0.3) + 0.2 * np.cos(np.unwrap(psi))
    orders, amp = order_spectrum(psi, x)
    for k, a in ((1, 0.2), (2, 0.5)):
        i = np.argmin(np.abs(orders - k))
        assert amp[i - 1: i + 2].max() == pytest.approx(a, rel=0.05), k
    freqs, famp = amplitude_spectrum(x, fs)
    assert famp.max() < 0.2  # smeared in frequency


def test_distinct_peaks_count_a_smeared_line_once():
    from rotor_vib_node.analysis.signals import distinct_peaks, Peak

    smeared = [Peak(397.1 + 0.3 * k, 1.0 - 0.01 * k, '') for k in range(9)] + [
        Peak(800.0, 0.5, '')
    ]
    out = distinct_peaks(smeared)
    assert [round(p.frequency_hz, 1) for p in out] == [397.1, 800.0]


def test_peak_labels_do_not_overlap():
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from rotor_vib_node.analysis.report import label_peaks

    fig, ax = plt.subplots(figsize=(10, 4))
    f = np.linspace(0, 5000, 5001)
    ax.semilogy(f, 1e-3 + np.exp(-((f - 400) ** 2) / 50))
    ax.set_xlim(0, 5000)
    peaks = [(390.0 + 3 * k, 1.0, f'{390 + 3 * k} Hz') for k in range(8)] + [(2000.0, 0.1, 'far')]
    label_peaks(ax, peaks)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    from matplotlib.text import Text

    boxes = [Text.get_window_extent(a, renderer) for a in ax.texts]  # the text, not its line
    assert len(boxes) == 9
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            assert not boxes[i].overlaps(boxes[j]), (
                ax.texts[i].get_text(),
                ax.texts[j].get_text(),
            )
    plt.close(fig)


def test_a_sweep_that_arrives_in_steps_is_one_sweep():
    """A live simulator's speed: each new value held for a block or two (the node's ticks).

    The run-down through the resonance is still one sweep with its maximum there (it used to break
    at every pause into pieces too short to count, the demo then finding no sweep in one flight of
    five); a pause longer than ``pause_blocks`` ends the sweep.
    """
    fn, zeta = 15000.0, 0.05

    def response(rpm):
        r = rpm / fn
        return 1.0 / np.sqrt((1 - r**2) ** 2 + (2 * zeta * r) ** 2)

    rng = np.random.default_rng(3)
    levels = np.linspace(30000, 12000, 90)
    holds = rng.integers(1, 4, size=len(levels))  # each level for 1-3 blocks (pauses of 0-2)
    speed = np.concatenate([np.full(50, 30000.0), np.repeat(levels, holds), np.full(50, 12000.0)])
    found = sweep_maxima(speed, response(speed))
    assert [m['direction'] for m in found] == ['run-down']
    assert found[0]['speed_rpm'] == pytest.approx(fn, rel=0.02)
    # the same levels held one block each, but for 10 blocks at the one nearest the resonance:
    # that pause ends the sweep, which leaves the maximum at the end of one and the start of the
    # next (neither counts); told that such a pause is part of a sweep, it is found again
    at = int(np.argmin(np.abs(levels - fn)))
    speed = np.repeat(levels, np.where(np.arange(len(levels)) == at, 10, 1))
    assert sweep_maxima(speed, response(speed)) == []
    found = sweep_maxima(speed, response(speed), pause_blocks=20)
    assert len(found) == 1 and found[0]['speed_rpm'] == pytest.approx(fn, rel=0.02)
