"""The reduced model keeps the sensors' band (issue 31, item 2).

With sensors, the Craig-Bampton cut-off is their Nyquist frequency (at least 18 kHz):
then the reduced engine's envelope lines of an outer-race spall at 1-3 x BPFO (the journal's
acceleration, where the reduction's bias showed) agree with the full-order engine's at the same
step, so the reduced engine converges to the reference as the full-order one does; with the old
10 kHz cut-off they sit 4-5 % above it (scripts/accuracy_study.py measures both against a 0.5 us
reference).
"""

import pytest
from rotor_vib_node.accuracy import envelope_study, spall_scenario
from rotor_vib_node.solver.reduced import BAND_CUTOFF_HZ, DEFAULT_CUTOFF_HZ, sensor_band_cutoff_hz

RATE_HZ = 51200.0
SPEED_RPM = 20000.0
DURATION_S = 0.3


def test_the_cut_off_follows_the_sensor_rate():
    assert sensor_band_cutoff_hz(None) == DEFAULT_CUTOFF_HZ
    # with sensors at least the analyses' band's 18 kHz (a 25.6 kHz set's 12.8 kHz Nyquist left
    # the journal's lines 4-5 % high), else their Nyquist
    assert sensor_band_cutoff_hz(12000.0) == sensor_band_cutoff_hz(25600.0) == BAND_CUTOFF_HZ
    assert sensor_band_cutoff_hz(51200.0) == 25600.0


def _journal_lines(engine, cutoff_hz=None):
    """Return the reduced model (None: full order) and the journal's lines at 1-3 x BPFO."""
    r = envelope_study(spall_scenario(RATE_HZ, 2, SPEED_RPM, DURATION_S, engine, cutoff_hz))
    return getattr(r['engine'], 'rom', None), r['journal']


@pytest.fixture(scope='module')
def full_order():
    return _journal_lines('full')[1]


def test_with_sensors_the_reduced_model_keeps_their_band(full_order):
    rom, lines = _journal_lines('reduced')
    assert rom.cutoff_hz == 25600.0
    assert rom.n_modes > 0
    for got, want in zip(lines, full_order):
        assert got == pytest.approx(want, rel=0.015), (lines, full_order)


def test_the_10_khz_cut_off_biases_the_lines_this_test_checks(full_order):
    """The check above can fail: the reduction's old bias, 4-5 %, is beyond its 1.5 %."""
    _, lines = _journal_lines('reduced', cutoff_hz=DEFAULT_CUTOFF_HZ)
    worst = max(abs(g / w - 1) for g, w in zip(lines, full_order))
    assert worst > 0.03, (lines, full_order)
