"""`rotor-vib modal | campbell | critical-speeds | unbalance-response` as a user runs them."""

import json
import subprocess
import sys

from conftest import REPO
import pytest

PAPER = str(REPO / 'config' / 'gas_generator.yaml')
CLI = [sys.executable, '-m', 'rotor_vib_node.cli']


def run(*args, cwd=None):
    return subprocess.run(CLI + list(args), capture_output=True, text=True, cwd=cwd, timeout=300)


def test_modal_json_schema_and_order(tmp_path):
    r = run(
        'modal',
        PAPER,
        '--speeds-rpm',
        '0,20000,45000',
        '--json',
        '--plot',
        str(tmp_path / 'm.png'),
    )
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data['speeds_rpm'] == [0.0, 20000.0, 45000.0]
    assert len(data['modes']) == 3
    for per_speed in data['modes']:
        f = [m['frequency_hz'] for m in per_speed]
        assert f == sorted(f) and all(m['whirl'] in ('forward', 'backward') for m in per_speed)
        assert all(0.0 <= m['damping_ratio'] < 1.0 for m in per_speed)
    assert (tmp_path / 'm.png').stat().st_size > 10_000


def test_critical_speeds_json_has_two_in_run_down_range():
    r = run('critical-speeds', PAPER, '--json')
    assert r.returncode == 0, r.stderr
    speeds = json.loads(r.stdout)['critical_speeds_rpm']
    assert len(speeds) == 2 and speeds == sorted(speeds) and 3000 < speeds[0] and speeds[1] < 45000


def test_campbell_writes_plot_and_reports_crossings(tmp_path):
    r = run('campbell', PAPER, '--max-rpm', '45000', '--n-speeds', '12', cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert 'forward critical speeds' in r.stdout and 'rpm' in r.stdout
    assert (tmp_path / 'campbell.png').stat().st_size > 10_000


def test_unbalance_response_peaks_near_a_critical_speed(tmp_path):
    crit = json.loads(run('critical-speeds', PAPER, '--json').stdout)['critical_speeds_rpm']
    r = run(
        'unbalance-response',
        PAPER,
        '--json',
        '--nodes',
        'disk1',
        '--min-rpm',
        '3000',
        '--max-rpm',
        '45000',
        '--n-speeds',
        '421',
        '--no-plot',
    )
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    amp = [row[0] for row in data['major_axis_m']]
    peak_rpm = data['speeds_rpm'][amp.index(max(amp))]
    assert min(abs(peak_rpm - c) for c in crit) < 300


@pytest.mark.parametrize(
    'args,phrase',
    [
        (['modal', '/nonexistent.yaml'], 'no such file'),
        (['campbell', PAPER, '--max-rpm', '-5'], 'expected a number >= 0'),
        (['modal', PAPER, '--speeds-rpm', 'fast'], 'expected comma-separated speeds'),
        (
            ['unbalance-response', PAPER, '--nodes', 'nowhere', '--no-plot'],
            "unknown station 'nowhere'",
        ),
        (['critical-speeds', PAPER, '--min-rpm', '5000', '--max-rpm', '4000'], 'must exceed'),
    ],
)
def test_bad_input_gives_one_line_not_a_traceback(args, phrase):
    r = run(*args)
    assert r.returncode == 2
    assert phrase in r.stderr and 'Traceback' not in r.stderr


def test_any_valid_rotor_yaml_works(tmp_path):
    from rotors import friswell_5_9_1
    import yaml

    path = tmp_path / 'friswell.yaml'
    path.write_text(yaml.safe_dump(friswell_5_9_1()))
    r = run('critical-speeds', str(path), '--min-rpm', '100', '--max-rpm', '3000', '--json')
    assert r.returncode == 0, r.stderr
    # first forward mode of Example 5.9.1 is ~13.8 Hz = ~830 rpm, and only weakly speed dependent
    speeds = json.loads(r.stdout)['critical_speeds_rpm']
    assert speeds and 780 < speeds[0] < 880
