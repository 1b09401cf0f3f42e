"""Measured recordings in (issue 27): the readers, their refusals, and the diagnosis on real data.

The data are short excerpts of CWRU records (``tests/data/README.md``), written here in each
format the readers take.
"""

import json
import math
from pathlib import Path
import subprocess
import sys

from conftest import REPO
import numpy as np
import pytest
from rotor_vib_node.analysis.bearings import bearing, geometry
from rotor_vib_node.analysis.diagnosis import diagnose
from rotor_vib_node.analysis.recording import read_recording, tachometer_shaft_hz
from rotor_vib_node.errors import RotorVibError

DATA = np.load(Path(__file__).parent / 'data' / 'cwru_excerpts.npz')
SKF6205 = bearing('SKF-6205').orders()


def excerpt(key):
    """Return (signal, fs, rpm) of an excerpt."""
    return (DATA[f'{key}_DE_time'].astype(float), float(DATA[f'{key}_fs'][0]),
            float(DATA[f'{key}RPM'][0]))


def write_mat(path, key, var=None):
    from scipy.io import savemat

    x, _, rpm = excerpt(key)
    var = var or key
    savemat(path, {f'{var}_DE_time': x[:, None], f'{var}_FE_time': 0.5 * x[:, None],
                   f'{var}RPM': np.array([[rpm]])})
    return path


def test_the_catalogue_gives_the_cwru_orders():
    de, fe = bearing('SKF-6205').orders(), bearing('skf 6203').orders()
    assert de['bpfi'] == pytest.approx(5.4152, abs=2e-4) and de['bpfo'] == pytest.approx(
        3.5848, abs=2e-4)
    assert de['ftf'] == pytest.approx(0.3983, abs=2e-4) and de['bsf'] == pytest.approx(
        2.3568, abs=2e-4)
    assert fe['bpfi'] == pytest.approx(4.9469, abs=2e-4) and fe['bsf'] == pytest.approx(
        1.9937, abs=3e-4)
    with pytest.raises(RotorVibError, match='not in the catalogue.*SKF-6205'):
        bearing('SKF-9999')
    with pytest.raises(RotorVibError, match='ball_diameter_mm'):
        geometry('bad', 9, 40.0, 39.0)


def test_a_cwru_mat_file_is_read_by_suffix_with_its_speed_and_rate(tmp_path):
    # as in the snapshot: a record whose variables carry another record's number (174 holds X173)
    path = write_mat(tmp_path / '12k_Drive_End_IR014_0_174.mat', 'X105', var='X173')
    rec = read_recording(path)
    x, fs, rpm = excerpt('X105')
    assert rec.channel == 'X173_DE_time' and rec.fs_hz == 12000.0
    assert rec.shaft_hz == pytest.approx(rpm / 60) and 'X173RPM' in rec.speed_from
    np.testing.assert_allclose(rec.signal, x)
    fe = read_recording(path, channel='FE')
    np.testing.assert_allclose(fe.signal, 0.5 * x)


def test_every_format_reads_the_same_signal(tmp_path):
    import pandas as pd
    from scipy.io import wavfile

    x, fs, rpm = excerpt('X130')
    t = np.arange(len(x)) / fs
    pd.DataFrame({'time': t, 'accel_g': x}).to_csv(tmp_path / 'r.csv', index=False)
    pd.DataFrame({'time': t, 'accel_g': x}).to_parquet(tmp_path / 'r.parquet')
    np.save(tmp_path / 'r.npy', x)
    np.savez(tmp_path / 'r.npz', accel=x, fs=np.array(fs))
    scale = 0.9 / np.abs(x).max()
    wavfile.write(tmp_path / 'r.wav', int(fs), np.round(x * scale * 32767).astype(np.int16))
    for name, kwargs in (('r.csv', {}), ('r.parquet', {'channel': 'accel_g'}),
                         ('r.npy', {'fs_hz': fs}), ('r.npz', {'channel': 'accel'}),
                         ('r.wav', {})):
        rec = read_recording(tmp_path / name, rpm=rpm, **kwargs)
        assert rec.fs_hz == pytest.approx(fs, rel=1e-6), name
        got = rec.signal / scale if name == 'r.wav' else rec.signal
        np.testing.assert_allclose(got, x, atol=2e-4 / scale if name == 'r.wav' else 1e-9,
                                   err_msg=name)
        assert rec.shaft_hz == pytest.approx(rpm / 60)


@pytest.mark.parametrize('case,kwargs,message', [
    ('missing', {}, 'no such file'),
    ('garbage', {}, 'cannot read it as mat'),
    ('channel', {'channel': 'XX'}, "no channel 'XX' \\(there are: .*X105_DE_time"),
    ('rate', {'fs_hz': 48000.0}, 'contradicts the file, which says 12000 Hz'),
    ('speed', {'speed_channel': 'nope'}, "no speed channel 'nope'"),
])
def test_bad_input_is_one_line_naming_the_problem(tmp_path, case, kwargs, message):
    path = tmp_path / '12k_x.mat'
    if case == 'garbage':
        path.write_bytes(b'not a MATLAB file at all' * 10)
    elif case != 'missing':
        write_mat(path, 'X105')
    with pytest.raises(RotorVibError, match=message):
        read_recording(path, **kwargs)


def test_no_rate_no_speed_and_non_finite_samples_are_refused(tmp_path):
    x, fs, _ = excerpt('X105')
    np.save(tmp_path / 'x.npy', x)
    with pytest.raises(RotorVibError, match='no sample rate'):
        read_recording(tmp_path / 'x.npy', rpm=1797)
    with pytest.raises(RotorVibError, match='no shaft speed'):
        read_recording(tmp_path / 'x.npy', fs_hz=fs)
    y = x.copy()
    y[100] = np.nan
    np.save(tmp_path / 'y.npy', y)
    with pytest.raises(RotorVibError, match='1 samples are not finite'):
        read_recording(tmp_path / 'y.npy', fs_hz=fs, rpm=1797)


def test_the_speed_from_a_tachometer():
    fs, shaft_hz = 12000.0, 29.95
    t = np.arange(int(2 * fs)) / fs
    once = (np.mod(t * shaft_hz, 1.0) < 0.05).astype(float)  # a keyphasor notch a turn
    assert tachometer_shaft_hz(once, fs) == pytest.approx(shaft_hz, rel=1e-3)
    twice = (np.mod(2 * t * shaft_hz, 1.0) < 0.05).astype(float)
    assert tachometer_shaft_hz(twice, fs, pulses_per_rev=2) == pytest.approx(shaft_hz, rel=1e-3)
    with pytest.raises(RotorVibError, match='flat'):
        tachometer_shaft_hz(np.zeros(100), fs)


@pytest.mark.parametrize('key,fault', [('X105', 'inner race'), ('X130', 'outer race'),
                                       ('X097', None)])
def test_the_diagnosis_on_measured_records(key, fault):
    """2 s of CWRU 105 (inner race) and 130 (outer race @6), 1 s of the normal baseline 97."""
    x, fs, rpm = excerpt(key)
    d = diagnose(x, fs, rpm / 60, SKF6205)
    assert d.fault == fault, d.summary()


def test_the_diagnosis_on_synthetic_signals_of_known_content():
    """Noise alone: nothing. Impacts at BPFO ringing a 3 kHz resonance, under noise: outer race.

    The impacts jitter by 2 % of their period, as rolling elements slip (a strictly periodic train
    is a set of discrete lines, which pre-whitening flattens like any other).
    """
    fs, shaft_hz = 12000.0, 29.95
    n = int(4 * fs)
    rng = np.random.default_rng(5)
    noise = rng.normal(size=n)
    assert diagnose(noise, fs, shaft_hz, SKF6205).fault is None
    bpfo = SKF6205['bpfo'] * shaft_hz * 1.003  # a little slip
    x = np.zeros(n)
    tau = np.arange(int(0.004 * fs)) / fs
    ring = np.exp(-0.05 * 2 * math.pi * 3000 * tau) * np.sin(2 * math.pi * 3000 * tau)
    for k in range(int(4 * bpfo)):
        i = int(round((k / bpfo + rng.uniform(-0.02, 0.02) / bpfo) * fs))
        m = min(len(ring), n - i)
        if m > 0:
            x[i: i + m] += 3.0 * ring[:m]
    d = diagnose(x + noise, fs, shaft_hz, SKF6205)
    assert d.fault == 'outer race' and d.strength > 1.0, d.summary()


def test_rotor_vib_diagnose_writes_the_figure_and_summary(tmp_path):
    path = write_mat(tmp_path / '12k_Drive_End_IR007_0_105.mat', 'X105')
    out = tmp_path / 'diag'
    cmd = [sys.executable, '-m', 'rotor_vib_node.cli', 'diagnose', str(path),
           '--bearing', 'SKF-6205', '--out', str(out)]
    result = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO)
    assert result.returncode == 0, result.stderr
    summary = json.loads((out / 'summary.json').read_text())
    assert summary['diagnosis']['fault'] == 'inner race'
    assert summary['recording']['fs_hz'] == 12000.0 and summary['bearing']['name'] == 'SKF-6205'
    assert summary['bearing']['lines_hz']['bpfi'] == pytest.approx(5.4152 * 1797 / 60, rel=1e-3)
    assert (out / 'diagnosis.png').stat().st_size > 10000
    # the geometry instead of the name, from a small YAML
    spec = tmp_path / 'rec.yaml'
    spec.write_text('channel: DE\nbearing: {balls: 9, ball_diameter_mm: 7.94, '
                    'pitch_diameter_mm: 39.04}\n')
    result = subprocess.run(cmd[:5] + ['--spec', str(spec), '--out', str(out), '--no-plot',
                                       '--json'], capture_output=True, text=True, cwd=REPO)
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)['diagnosis']['fault'] == 'inner race'


@pytest.mark.parametrize('extra,message', [
    ([], 'no bearing'),
    (['--bearing', 'SKF-6205', '--fs', '48000'], 'contradicts the file'),
    (['--bearing', 'SKF-6205', '--channel', 'XY'], "no channel 'XY'"),
])
def test_rotor_vib_diagnose_refuses_bad_input_in_one_line(tmp_path, extra, message):
    path = write_mat(tmp_path / '12k_Drive_End_IR007_0_105.mat', 'X105')
    result = subprocess.run([sys.executable, '-m', 'rotor_vib_node.cli', 'diagnose', str(path),
                             '--out', str(tmp_path / 'o'), *extra],
                            capture_output=True, text=True, cwd=REPO)
    assert result.returncode == 2 and 'Traceback' not in result.stderr
    assert message in result.stderr and len(result.stderr.strip().splitlines()) == 1


def test_the_cwru_benchmark_script_on_a_folder_of_records(tmp_path):
    write_mat(tmp_path / '12k_Drive_End_IR007_0_105.mat', 'X105')
    write_mat(tmp_path / '12k_Drive_End_OR007@6_0_130.mat', 'X130')
    result = subprocess.run([sys.executable, str(REPO / 'scripts' / 'cwru_benchmark.py'),
                             str(tmp_path), '--json', str(tmp_path / 'r.json')],
                            capture_output=True, text=True, cwd=REPO)
    assert result.returncode == 0, result.stderr
    assert '| inner race | 1 | 1/1 |' in result.stdout, result.stdout
    assert '| outer race @6 | 1 | 1/1 |' in result.stdout, result.stdout
    rows = json.loads((tmp_path / 'r.json').read_text())
    assert {r['diagnosis'] for r in rows} == {'inner race', 'outer race'}
