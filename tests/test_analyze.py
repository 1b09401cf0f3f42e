"""`rotor-vib analyze` on a bag written by `rotor-vib simulate`."""

import subprocess
import sys

from bags import analyze_json, simulate_bag
import pytest


@pytest.fixture(scope='module')
def steady_bag(tmp_path_factory):
    out = tmp_path_factory.mktemp('an') / 'bag'
    simulate_bag('steady_20000_pitch_3.yaml', out, 0.2)
    return out


def test_analyze_writes_the_report_and_finds_1x(steady_bag, tmp_path):
    s, _ = analyze_json(steady_bag, tmp_path / 'rep')
    assert s['gaps'] == [] and s['samples'] == 5001
    one_x = [p for p in s['peaks'] if p['label'] == '1x']
    assert one_x and one_x[0]['frequency_hz'] == pytest.approx(20000 / 60, abs=2.5)
    assert max(s['peaks'], key=lambda p: p['amplitude_um'])['label'] == '1x'
    assert s['bearing_lines_hz']['VC left'] == pytest.approx(
        17 * 20000 / 60 * 46 / 119.7, rel=1e-6
    )
    for name in ('time_history', 'orbit', 'spectrum', 'bifurcation'):
        assert (tmp_path / 'rep' / s['figures'][name]).stat().st_size > 5000
    html = (tmp_path / 'rep' / 'report.html').read_text()
    assert '<img' in html and '1x' in html


def test_analyze_rejects_a_folder_that_is_not_a_bag(tmp_path):
    r = subprocess.run(
        [
            sys.executable,
            '-m',
            'rotor_vib_node.cli',
            'analyze',
            str(tmp_path),
            '--out',
            str(tmp_path / 'rep'),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert (
        r.returncode == 2
        and 'not a rosbag2 bag folder' in r.stderr
        and 'Traceback' not in r.stderr
    )


def flight_bag(steady_bag, path, dropped):
    """Return the steady bag's streams without the batches ``dropped``, with flight inputs.

    As from a node that fell behind, or started late; with 0.2 s of flight inputs from the first
    batch's stamp on: labels level (0 s), pull (0.01 s, 4 g) and level again (0.05 s).
    """
    from geometry_msgs.msg import TwistStamped, Vector3Stamped
    from rclpy.serialization import deserialize_message
    from rotor_vib_msgs.msg import BearingDisplacement, ManeuverLabel
    from rotor_vib_node.analysis.bagread import raw_messages, STREAM_TOPICS
    from rotor_vib_node.formats.bag import BagWriter

    raw, _ = raw_messages(steady_bag, STREAM_TOPICS)
    per_topic = {}
    for topic, _, data, log_ns in raw:
        per_topic.setdefault(topic, []).append((data, log_ns))
    assert len(per_topic['/rotor/bearing_displacement']) >= 8
    first = deserialize_message(
        per_topic['/rotor/bearing_displacement'][0][0], BearingDisplacement
    )
    t0 = first.header.stamp.sec + 1e-9 * first.header.stamp.nanosec
    with BagWriter(path) as bag:
        for topic, msgs in per_topic.items():
            for k, (data, log_ns) in enumerate(msgs):
                if k not in dropped:
                    bag.write_raw(topic, data, log_ns)
        for t_s, text in [(0.0, 'level'), (0.01, 'pull'), (0.05, 'level again')]:
            label = ManeuverLabel(label=text)
            stamp_ns = int((t0 + t_s) * 1e9)
            label.header.stamp.sec, label.header.stamp.nanosec = divmod(stamp_ns, 10**9)
            bag.write('/aircraft/maneuver', label, stamp_ns)
        for k in range(int(0.2 / 0.002)):
            t_s = k * 0.002
            stamp_ns = int((t0 + t_s) * 1e9)
            tw, lf = TwistStamped(), Vector3Stamped()
            for msg in (tw, lf):
                msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 10**9)
            tw.twist.linear.x = 50.0
            lf.vector.z = 4.0 if 0.01 <= t_s < 0.05 else 1.0
            bag.write('/aircraft/twist', tw, stamp_ns)
            bag.write('/aircraft/load_factor', lf, stamp_ns)
    return path


@pytest.mark.parametrize('case,dropped', [('a gap', {2, 3}), ('a late start', {0, 1, 2, 3})])
def test_the_flight_table_covers_the_whole_flight(steady_bag, tmp_path, case, dropped):
    """A node that fell behind once leaves a gap.

    One that started late misses the flight's beginning; the spectra use the longest stretch of
    rotor output without a gap, but the flight's per-maneuver table covers the whole flight: a
    maneuver flown before the gap, or before the output began, keeps its row and its load factor
    (they were dropped when the table was cut to the rotor's stretch).
    """
    from rotor_vib_node.analysis.report import analyze

    summary = analyze(
        flight_bag(steady_bag, tmp_path / 'bag', dropped),
        tmp_path / 'rep',
        progress=lambda *_: None,
    )
    assert len(summary['gaps']) == (1 if case == 'a gap' else 0)
    rows = {r['maneuver']: r for r in summary['maneuvers']}
    assert set(rows) == {'level', 'pull', 'level again'}
    assert (
        rows['pull']['load_factor_max_g'] == 4.0
        and rows['level again']['load_factor_max_g'] == 1.0
    )
    assert rows['level']['start_s'] == 0.0 and rows['pull']['start_s'] == pytest.approx(
        0.01, abs=1e-6
    )
    assert 'radial_peak_um' in rows['level again']
    assert (tmp_path / 'rep' / 'flight.png').stat().st_size > 5000


def test_a_run_down_is_analysed_against_orders_and_time(tmp_path):
    """Speed 45000 -> 30000 rpm from the start: no steady stretch.

    The spectrum is an order spectrum whose 1x is the largest line and whose title gives the speed
    spread; the peak table lists distinct lines, each named; the waterfall runs against time.
    """
    import json

    from conftest import REPO

    scenario = tmp_path / 'ramp.yaml'
    scenario.write_text(
        f'name: ramp\nrotor: {REPO}/config/gas_generator.yaml\ntime_step_s: 2.0e-5\n'
        'output_sample_rate_hz: 25000\nduration_s: 0.6\n'
        'speed_profile_rpm: [[0, 45000], [0.6, 30000]]\n'
    )
    simulate_bag(str(scenario), tmp_path / 'bag', 0.6)
    s, _ = analyze_json(tmp_path / 'bag', tmp_path / 'rep')
    assert s['spectrum']['kind'] == 'order', s['spectrum']
    assert 'rpm' in s['spectrum']['title'] and 'order spectrum' in s['spectrum']['title']
    top = max(s['peaks'], key=lambda p: p['amplitude_um'])
    assert top['label'] == '1x', s['peaks']
    freqs = sorted(p['frequency_hz'] for p in s['peaks'])
    assert all(b > 1.03 * a for a, b in zip(freqs, freqs[1:])), freqs  # distinct lines
    assert all(p['label'] for p in s['peaks'])
    assert (tmp_path / 'rep' / s['figures']['waterfall']).stat().st_size > 5000
    json.dumps(s)


def test_a_steady_stretch_gets_a_frequency_spectrum_at_its_speed(steady_bag, tmp_path):
    s, _ = analyze_json(steady_bag, tmp_path / 'rep')
    assert s['spectrum']['kind'] == 'frequency'
    assert s['spectrum']['rpm'] == pytest.approx(20000, rel=1e-3)
