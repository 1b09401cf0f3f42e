"""The kurtogram, envelope spectra and condition indicators on synthetic signals of known content.

Each signal's answer is known by construction.
"""

import math

import numpy as np
import pytest
from rotor_vib_node.analysis.envelope import (
    condition_indicators,
    envelope_kurtosis,
    envelope_spectrum,
    kurtogram,
)

FS = 25600.0


def impacts_ringing(fs, duration, rate_hz, resonance_hz, damping=0.03, jitter=0.0, seed=0):
    """Impulses at ``rate_hz`` ringing a resonance (a bearing fault seen through the casing)."""
    rng = np.random.default_rng(seed)
    n = int(duration * fs)
    x = np.zeros(n)
    t_imp = np.arange(0.0, duration, 1.0 / rate_hz)
    t_imp = t_imp + jitter / rate_hz * rng.uniform(-1, 1, len(t_imp))
    tau = np.arange(int(0.01 * fs)) / fs
    wn = 2 * math.pi * resonance_hz
    ring = np.exp(-damping * wn * tau) * np.sin(wn * np.sqrt(1 - damping**2) * tau)
    for ti in t_imp:
        i = int(ti * fs)
        m = min(len(ring), n - i)
        if m > 0 and i >= 0:
            x[i: i + m] += ring[:m]
    return x


def test_complex_gaussian_noise_has_zero_envelope_kurtosis():
    rng = np.random.default_rng(1)
    c = rng.normal(size=200000) + 1j * rng.normal(size=200000)
    assert abs(envelope_kurtosis(c)) < 0.03
    assert envelope_kurtosis(np.exp(1j * np.linspace(0, 100, 1000))) == pytest.approx(-1.0)


def _bands_above(kg, fs, min_hz):
    """Every band's kurtosis whose band starts at or above ``min_hz``."""
    out = []
    for row in kg.kurtosis:
        width = fs / 2 / len(row)
        out += [k for i, k in enumerate(row) if i * width >= min_hz]
    return np.array(out)


@pytest.mark.parametrize('seed', [0, 1, 2])
def test_the_kurtogram_of_noise_is_its_signal_not_the_records_edges(seed):
    """Issue 27: Gaussian noise scores about 0 in every band, with or without a large 1x below.

    A record whose last sample does not join its first (here a 1x 200 times the noise and a
    drift) used to score hundreds in the upper bands: the FFT's wrap is a step, band-passed into a
    burst at each end of the record. Tapered, with the envelopes' interiors, it is noise again.
    """
    n = int(0.5 * FS)
    t = np.arange(n) / FS
    noise = np.random.default_rng(seed).normal(size=n)
    for x in (noise, noise + 200.0 * np.sin(2 * math.pi * 333.3 * t + 0.4) + 50.0 * t):
        k = _bands_above(kurtogram(x, FS, n_levels=6), FS, 1000.0)
        assert abs(np.median(k)) < 0.1 and k.max() < 1.5, (np.median(k), k.max())


def test_the_kurtogram_finds_the_band_of_the_ringing_impacts():
    """Impacts at 97 Hz ring a 7 kHz resonance under strong noise and a large 1x at 300 Hz.

    The kurtogram's best band contains 7 kHz; the squared-envelope spectrum there peaks at 97 Hz
    and its harmonics; a band away from the resonance shows no such peak.
    """
    rng = np.random.default_rng(2)
    duration = 2.0
    t = np.arange(int(duration * FS)) / FS
    fault = impacts_ringing(FS, duration, 97.0, 7000.0, jitter=0.01)
    x = fault + 0.15 * rng.normal(size=len(t)) + 20.0 * np.sin(2 * math.pi * 300 * t)
    kg = kurtogram(x, FS, n_levels=6)
    lo, hi = (
        kg.best_center_hz - kg.best_bandwidth_hz / 2,
        kg.best_center_hz + kg.best_bandwidth_hz / 2,
    )
    assert lo <= 7000.0 <= hi, (lo, hi)
    assert kg.best_bandwidth_hz <= FS / 6  # a band, not the whole signal (nor the 300 Hz line)
    assert kg.kurtosis[0][0] < 0  # the whole signal: dominated by the sinusoid
    assert kg.best_kurtosis > 1.0
    f, a = envelope_spectrum(x, FS, kg.best_center_hz, kg.best_bandwidth_hz)
    df = f[1]
    for k in (1, 2, 3):
        near = np.abs(f - k * 97.0) <= 2 * df
        away = (np.abs(f - k * 97.0) > 5) & (np.abs(f - k * 97.0) < 40)
        assert a[near].max() > 5 * np.median(a[away]), k
    # demodulated off the resonance (the 300 Hz line's band) the fault is not seen
    f2, a2 = envelope_spectrum(x, FS, 1500.0, 2000.0)
    near = np.abs(f2 - 97.0) <= 2 * f2[1]
    away = (np.abs(f2 - 97.0) > 5) & (np.abs(f2 - 97.0) < 40)
    assert a2[near].max() < 3 * np.median(a2[away])


def test_envelope_spectrum_amplitude_of_a_modulated_carrier():
    """(1 + m cos(2 pi fm t)) cos(2 pi fc t): squared envelope (1 + m cos)^2 has 2m at fm."""
    t = np.arange(int(1.0 * FS)) / FS
    m, fm, fc = 0.3, 120.0, 6000.0
    x = (1 + m * np.cos(2 * math.pi * fm * t)) * np.cos(2 * math.pi * fc * t)
    f, a = envelope_spectrum(x, FS, fc, 1000.0)
    i = np.argmin(np.abs(f - fm))
    # |c|^2 = (1 + m cos)^2 = 1 + m^2 / 2 + 2 m cos + m^2 / 2 cos(2 .)
    assert a[i] == pytest.approx(2 * m, rel=0.02)
    assert a[np.argmin(np.abs(f - 2 * fm))] == pytest.approx(m * m / 2, rel=0.02)


def test_condition_indicators_of_known_signals():
    t = np.arange(int(1.0 * FS)) / FS
    w = 2 * math.pi * 50.0
    psi = w * t
    x = 3.0 * np.cos(psi - 0.4) + 1.0 * np.cos(2 * psi + 1.1)
    ci = condition_indicators(t, x, psi, 0.1)
    assert len(ci['t_s']) == 10
    np.testing.assert_allclose(ci['amp_1x'], 3.0, rtol=1e-9)
    np.testing.assert_allclose(ci['phase_1x_rad'], -0.4, atol=1e-9)
    np.testing.assert_allclose(ci['amp_2x'], 1.0, rtol=1e-9)
    np.testing.assert_allclose(ci['phase_2x_rad'], 1.1, atol=1e-9)
    np.testing.assert_allclose(ci['rms'], math.sqrt((9 + 1) / 2), rtol=1e-6)
    sine = condition_indicators(t, np.sin(psi), psi, 0.1)
    np.testing.assert_allclose(sine['crest'], math.sqrt(2), rtol=1e-3)
    np.testing.assert_allclose(sine['kurtosis'], 1.5, rtol=1e-3)


def test_snapshot_features_see_the_line_that_modulates_the_ringing():
    """The dataset baseline's features: impacts at a bearing's BPFO ringing at 6 kHz.

    The BPFO feature stands out, the other lines' far below it; the probe's 1x and 2x come from
    the tach's integrated angle; RMS as defined.
    """
    from rotor_vib_node.analysis.features import snapshot_features

    fs = 25600.0
    t = np.arange(int(0.5 * fs)) / fs
    rng = np.random.default_rng(2)
    bearings = {'left': {'bpfo': 303.0, 'bpfi': 467.0, 'bsf': 133.0, 'ftf': 14.0}}
    acc = 0.05 * rng.standard_normal(len(t))
    for t0 in np.arange(0.0, t[-1], 1 / 303.0):  # an impact every outer-race pass, ringing
        k = t >= t0
        acc[k] += np.exp(-(t[k] - t0) / 3e-4) * np.sin(2 * math.pi * 6000.0 * (t[k] - t0))
    speed = np.full(len(t), 2 * math.pi * 300.0)
    probe = 2e-6 * np.cos(2 * math.pi * 300.0 * t) + 0.5e-6 * np.cos(2 * math.pi * 600.0 * t)
    x = np.vstack([acc, probe, speed])
    f = snapshot_features(x, ['acc', 'prox', 'speed'], ['accelerometer', 'probe', 'tach'], fs,
                          bearings)
    assert f['acc.bpfo_left'] > 4.0  # log of the prominence: e^4 above the envelope's floor
    for line in ('bpfi', 'bsf', 'ftf'):
        assert f[f'acc.{line}_left'] < f['acc.bpfo_left'] - 3.0
    assert f['prox.amp_1x'] == pytest.approx(2e-6, rel=1e-3)
    assert f['prox.amp_2x'] == pytest.approx(0.5e-6, rel=1e-3)
    assert f['speed_hz'] == pytest.approx(300.0)
    assert f['acc.rms'] == pytest.approx(np.std(acc), rel=1e-6)


def test_a_pure_1x_has_no_2x():
    """Issue 27: 100 um of 1x at 20000 rpm, 5120 Hz, windows of 3.33 revolutions.

    Fitted separately over part of a revolution, 1x leaked into 2x (7.6-8.0 um, a sawtoothing
    phase): read as misalignment or a crack. Fitted together over whole revolutions: none.
    """
    fs, rpm = 5120.0, 20000.0
    t = np.arange(int(1.0 * fs)) / fs
    psi = 2 * math.pi * rpm / 60 * t + 0.3
    x = 100e-6 * np.cos(psi + 0.7)
    ci = condition_indicators(t, x, psi, window_s=0.01)
    assert len(ci['amp_1x']) > 50
    np.testing.assert_allclose(ci['amp_1x'], 100e-6, rtol=1e-9)
    np.testing.assert_allclose(ci['phase_1x_rad'], 0.7, atol=1e-9)
    assert ci['amp_2x'].max() < 1e-12


def test_a_shaft_harmonic_is_not_read_as_the_bearing_line_beside_it():
    """Issue 27: the 5x shaft line 1.5 % from a 2xBSF harmonic.

    A +-2 % window gave the bearing line the shaft line's amplitude (an inner-race spall read as a
    ball defect). Now the line is looked for within its slip and two bins, shaft harmonics
    excluded: it gets its own amplitude (2 m of a carrier modulated by m).
    """
    import types

    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from rotor_vib_node.analysis.fault_report import _envelope_panel

    f_rot, fs = 100.0, FS
    line = 5 * f_rot * 1.015 / 3  # its 3rd harmonic 1.5 % above 5x
    t = np.arange(int(1.0 * fs)) / fs
    shaft_5x = 0.5 * np.cos(2 * math.pi * 5 * f_rot * t)
    envelope = 1 + shaft_5x + 0.05 * np.cos(2 * math.pi * 3 * line * t)
    x = envelope * np.cos(2 * math.pi * 7000.0 * t)
    kg = types.SimpleNamespace(best_center_hz=7000.0, best_bandwidth_hz=3000.0, best_level=3.0,
                               best_kurtosis=0.0)
    fig, ax = plt.subplots()
    try:
        out = _envelope_panel(ax, x, None, fs, kg, {'2xBSF': line}, f_rot, 'test')
    finally:
        plt.close(fig)
    assert out['at_lines']['3x2xBSF'] == pytest.approx(0.1, rel=0.25), out['at_lines']


def test_bands_that_cannot_be_chosen_still_show_their_kurtosis():
    """Issue 27: a kurtogram restricted to wide bands lit only its first level (the rest 0)."""
    fs = 25600.0
    rng = np.random.default_rng(4)
    x = impacts_ringing(fs, 1.0, 97.0, 7000.0, jitter=0.01) + 0.15 * rng.normal(size=int(fs))
    kg = kurtogram(x, fs, n_levels=6, min_hz=1000.0, min_bandwidth_hz=4000.0)
    narrow = [row for row, mask in zip(kg.kurtosis, kg.candidates) if not mask.any()]
    assert narrow and max(r.max() for r in narrow) > 1.0  # the resonance's narrow bands
    assert kg.best_bandwidth_hz >= 4000.0  # the choice stays within the candidates
