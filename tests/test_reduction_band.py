"""The reduced model keeps the sensors' band (issue 31, item 2).

With sensors, the Craig-Bampton cut-off is their Nyquist frequency (at least the 10 kHz default):
then the reduced engine's envelope lines of an outer-race spall at 1-3 x BPFO (the journal's
acceleration, where the reduction's bias showed) agree with the full-order engine's at the same
step, so the reduced engine converges to the reference as the full-order one does; with the old
10 kHz cut-off they sit 4-5 % above it (scripts/accuracy_study.py measures both against a 0.5 us
reference).
"""

import math

from conftest import REPO
import numpy as np
import pytest
from rotor_vib_node.analysis.envelope import envelope_spectrum
from rotor_vib_node.analysis.signals import line_amplitude
from rotor_vib_node.offline import build_simulation
from rotor_vib_node.scenario import parse_scenario
from rotor_vib_node.solver.reduced import DEFAULT_CUTOFF_HZ, sensor_band_cutoff_hz

RATE_HZ = 51200.0
SPEED_RPM = 20000.0
DURATION_S = 0.3


def test_the_cut_off_follows_the_sensor_rate():
    assert sensor_band_cutoff_hz(None) == DEFAULT_CUTOFF_HZ
    assert sensor_band_cutoff_hz(12000.0) == DEFAULT_CUTOFF_HZ  # 6 kHz Nyquist: the default
    assert sensor_band_cutoff_hz(51200.0) == 25600.0


def _scenario(engine, cutoff_hz=None):
    sc = {
        'name': 'reduction_band',
        'rotor': str(REPO / 'config' / 'gas_generator.yaml'),
        'casing_model': 'flexible',
        'time_step_s': 1.0 / (2 * RATE_HZ),
        'output_sample_rate_hz': RATE_HZ,
        'duration_s': DURATION_S,
        'speed_profile_rpm': [[0.0, SPEED_RPM]],
        'solver': {'engine': engine},
        'faults': [{'type': 'outer_race_spall', 'location': 'left', 'width_mm': 1.0,
                    'depth_mm': 0.02, 'clock_deg': 270, 'edge': 'smooth', 'slip_percent': 0.0,
                    'onset_s': 0.0, 'seed': 1}],
        'sensors': {'rate_hz': RATE_HZ, 'noise_scale': 0.0,
                    'channels': [{'type': 'accelerometer', 'name': 'acc_left_y',
                                  'support': 'left', 'angle_deg': 90, 'resonance_hz': 20000}]},
    }
    if cutoff_hz is not None:
        sc['solver']['cutoff_hz'] = cutoff_hz
    return parse_scenario(sc, 'reduction band test')


def _journal_lines(engine, cutoff_hz=None):
    """Return the cut-off used and the squared-envelope lines at 1-3 x BPFO of the journal."""
    sim = build_simulation(_scenario(engine, cutoff_hz))
    y = np.concatenate([bb.journal_xy_m[:, 0, 1] for bb, _ in sim.run(DURATION_S)])
    acc = (y[2:] - 2 * y[1:-1] + y[:-2]) * RATE_HZ ** 2
    acc = acc[int(0.05 * RATE_HZ):]  # past the start from rest
    bpfo = sim.faults.truth(1.0, SPEED_RPM * math.pi / 30, sim.system)[0].frequencies_hz['bpfo']
    freqs, amp = envelope_spectrum(acc, RATE_HZ, 5500.0, 9000.0)
    rom = getattr(sim.engine, 'rom', None)
    return rom, [line_amplitude(freqs, amp, k * bpfo, slip=0.005) for k in (1, 2, 3)]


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
