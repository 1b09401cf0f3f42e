"""flight_sim_bridge over real DDS.

A short JSBSim flight publishes physically sensible values with /clock off real time; bad input is
a clear error; and bridge -> node -> recorder end to end, in real time and off it, with the bridge
stopped and restarted in the middle, analysed from the bag.
"""

import json
import math

from conftest import REPO
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import AccelStamped, QuaternionStamped, TwistStamped, Vector3Stamped
import numpy as np
import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from rosutil import package_executable, spin_until, start_process, stop_process
from rotor_vib_msgs.msg import ManeuverLabel, RotorStatus
from std_msgs.msg import Float64
import yaml

pytestmark = pytest.mark.dds

pytest.importorskip('jsbsim')

SHORT_FLIGHT = {
    'name': 'short',
    'aircraft': 'f16',
    'initial': {'altitude_m': 3048, 'airspeed_m_s': 180},
    'settle_s': 0.5,
    'duration_s': 4.0,
    'commands': [
        {'t_s': 0.8, 'label': 'roll left', 'roll_rate_rad_s': -1.0},
        {'t_s': 2.0, 'label': 'pull-up', 'bank_deg': 0, 'load_factor_g': 4.0},
        {'t_s': 3.0, 'label': 'chop', 'throttle': 0.0},
    ],
}


def write_script(tmp_path, data=SHORT_FLIGHT, name='flight.yaml'):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def bridge(script, *extra):
    return start_process(
        [package_executable('flight_sim_bridge'), '--ros-args', '-p', f'script:={script}', *extra]
    )


class Listener:
    """Everything the bridge publishes, as received."""

    def __init__(self, context):
        self.node = Node('bridge_listener', context=context)
        self.ex = SingleThreadedExecutor(context=context)
        self.ex.add_node(self.node)
        self.twist, self.speed, self.load, self.attitude, self.maneuver, self.clock = (
            [],
            [],
            [],
            [],
            [],
            [],
        )
        # best effort as the bridge offers, with a queue deep enough that a listener which gets
        # less CPU than the bridge for a moment does not overwrite what it has not taken yet (as
        # the recorder)
        sensor = QoSProfile(depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT)
        self.node.create_subscription(TwistStamped, 'aircraft/twist', self.twist.append, sensor)
        self.node.create_subscription(
            Float64, 'engine/spool_speed', lambda m: self.speed.append(m.data), sensor
        )
        self.node.create_subscription(
            Vector3Stamped, 'aircraft/load_factor', self.load.append, sensor
        )
        self.node.create_subscription(
            QuaternionStamped, 'aircraft/attitude', self.attitude.append, sensor
        )
        self.accel = []
        self.node.create_subscription(AccelStamped, 'aircraft/accel', self.accel.append, sensor)
        latched = QoSProfile(
            depth=5,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL,
        )
        self.node.create_subscription(
            ManeuverLabel, 'aircraft/maneuver', lambda m: self.maneuver.append(m.label), latched
        )
        self.node.create_subscription(Clock, '/clock', self.clock.append, 10)
        self.diagnostics = []
        self.node.create_subscription(
            DiagnosticArray, '/diagnostics', lambda m: self.diagnostics.extend(m.status), 10
        )

    def close(self):
        self.ex.shutdown()
        self.node.destroy_node()


def stamp(msg):
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


def test_a_short_flight_publishes_physically_sensible_values_with_clock(ros_context, tmp_path):
    listener = Listener(ros_context)
    # the flight holds at t = 0 until this listener subscribes, so it sees the flight from its
    # start
    proc = bridge(
        write_script(tmp_path), '-p', 'real_time_factor:=2.0', '-p', 'wait_for_subscribers:=1'
    )
    try:
        assert spin_until(listener.ex, lambda: proc.poll() is not None, 30.0), (
            'the bridge did not finish'
        )
        # the bridge waited for the last /clock to be acknowledged before it exited; the
        # best-effort samples published just before it may still be on their way: take them
        # (bounded)
        spin_until(
            listener.ex,
            lambda: bool(listener.twist) and stamp(listener.twist[-1]) >= 4.0 - 1e-6,
            5.0,
        )
    finally:
        code, _, err = stop_process(proc)
        listener.close()
    assert code == 0 and 'Traceback' not in err, err
    assert 'script finished at t = 4.00 s' in err
    t = np.array([stamp(m) for m in listener.twist])
    # off real time: /clock is the flight's simulated time, and the stamps are on it, 100 Hz
    clock = np.array([c.clock.sec + 1e-9 * c.clock.nanosec for c in listener.clock])
    assert (
        len(t) > 390
        and t.min() < 0.02
        and clock[-1] == pytest.approx(4.0, abs=0.011)
        and t.max() <= clock[-1] + 1e-9
    )
    assert np.median(np.diff(t)) == pytest.approx(0.01, abs=1e-6)
    p = np.array([m.twist.angular.x for m in listener.twist])
    q = np.array([m.twist.angular.y for m in listener.twist])
    nz = np.array([m.vector.z for m in listener.load])
    lt = np.array([stamp(m) for m in listener.load])
    # REP-103: the left roll is a negative rate about x; the pull-up a negative rate about y (left
    # wing)
    roll = (t > 1.2) & (t < 2.0)
    assert np.all(p[roll] < -0.5), p[roll]
    pull = (t > 2.5) & (t < 3.0)
    assert np.all(q[pull] < -0.05)
    # the pull-up (4 g commanded while rolling back to wings level) raises the load factor from 1 g
    assert np.all(np.abs(nz[lt < 0.7] - 1.0) < 0.05) and nz[(lt > 2.0) & (lt < 3.0)].max() > 2.5
    # body velocity forward, SI: 206 m/s true airspeed trimmed, slowing in the pull-up
    vx = np.array([m.twist.linear.x for m in listener.twist])
    assert vx[0] == pytest.approx(206.5, abs=2.0) and np.all((vx > 170) & (vx < 225))
    # attitude: a unit quaternion; the left roll leaves a negative bank (roll about x of base_link)
    qs = listener.attitude[len(listener.attitude) * 2 // 5]  # t ~ 1.6 s
    x, y, z, w = qs.quaternion.x, qs.quaternion.y, qs.quaternion.z, qs.quaternion.w
    roll_angle = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    assert roll_angle < -0.3 and math.isclose(x * x + y * y + z * z + w * w, 1.0, rel_tol=1e-9)
    # spool speed: N2 (percent) x 45000 rpm / 100; trimmed cruise near 88 %, running down after the
    # chop
    speed = np.array(listener.speed)
    assert 0.80 * 45000 < speed[0] < 0.95 * 45000 and speed[-1] < speed[0] - 5000
    assert listener.maneuver[-4:] == ['trimmed', 'roll left', 'pull-up', 'chop']
    # aircraft/accel: the specific force at the CG is the load factor times g0 (SI); the angular
    # acceleration integrates to the body rates published (the roll onset: p from 0 to -1 rad/s)
    acc_t = np.array([stamp(m) for m in listener.accel])
    f = np.array([[m.accel.linear.x, m.accel.linear.y, m.accel.linear.z] for m in listener.accel])
    alpha = np.array([m.accel.angular.x for m in listener.accel])
    by_stamp = {stamp(m): m.vector.z for m in listener.load}
    common = [k for k, ts in enumerate(acc_t) if ts in by_stamp]
    assert len(common) > 300
    np.testing.assert_allclose(
        f[common, 2], [9.80665 * by_stamp[acc_t[k]] for k in common], rtol=1e-12
    )
    onset = (acc_t >= 0.8) & (acc_t <= 1.3)
    ta = acc_t[onset]
    integral = np.sum(0.5 * (alpha[onset][1:] + alpha[onset][:-1]) * np.diff(ta))  # trapezoids
    p0, p1 = np.interp([ta[0], ta[-1]], t, p)
    assert integral == pytest.approx(p1 - p0, abs=0.1)
    assert np.abs(alpha[onset]).max() > 1.0
    # its health on /diagnostics (1 Hz): flight time and samples, as rqt_robot_monitor shows them
    flying = [st for st in listener.diagnostics if st.name == 'flight_sim_bridge: flight']
    assert flying and {'flight time (s)', 'samples published', 'behind schedule (s)'} <= {
        kv.key for kv in flying[-1].values
    }


def test_off_real_time_the_flight_waits_for_its_clock_subscribers(ros_context, tmp_path):
    """A subscriber that follows /clock must hear it from t = 0.

    Else its clock, and the node's output, start late: with wait_for_subscribers the flight holds
    until /clock has them too.
    """
    node = Node('clock_waiter', context=ros_context)
    ex = SingleThreadedExecutor(context=ros_context)
    ex.add_node(node)
    twist, clocks = [], []
    node.create_subscription(
        TwistStamped,
        'aircraft/twist',
        twist.append,
        QoSProfile(depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT),
    )
    proc = bridge(
        write_script(tmp_path),
        '-p',
        'real_time_factor:=2.0',
        '-p',
        'wait_for_subscribers:=1',
        '-p',
        'wait_timeout_s:=60.0',
    )
    try:
        # aircraft/twist has its subscriber, /clock none: the flight holds (nothing is published)
        assert not spin_until(ex, lambda: bool(twist) or proc.poll() is not None, 3.0), (
            "flew without /clock's subscriber"
        )
        node.create_subscription(Clock, '/clock', clocks.append, 10)
        assert spin_until(ex, lambda: bool(twist) and bool(clocks), 30.0), (
            'the flight did not start'
        )
        assert (clocks[0].clock.sec, clocks[0].clock.nanosec) == (0, 0) and stamp(twist[0]) == 0.0
    finally:
        ex.shutdown()
        node.destroy_node()
        stop_process(proc)


def test_what_jsbsim_rejects_is_one_clear_line_and_exit_code_2(ros_context, tmp_path):
    cases = [
        (
            ['-p', 'aircraft:=nope'],
            "flight_sim_bridge parameters: aircraft: JSBSim has no aircraft 'nope'",
        ),
        (
            [
                '-p',
                'script:='
                + str(
                    write_script(
                        tmp_path,
                        {**SHORT_FLIGHT, 'initial': {'altitude_m': 3048, 'airspeed_m_s': 20}},
                        'slow.yaml',
                    )
                ),
            ],
            'cannot trim f16',
        ),
        (
            [
                '-p',
                'script:='
                + str(
                    write_script(
                        tmp_path,
                        {**SHORT_FLIGHT, 'commands': [{'t_s': 1, 'aileron': 3}]},
                        'bad.yaml',
                    )
                ),
            ],
            'bad.yaml: commands[0].aileron: expected a number <= 1',
        ),
        (['-p', 'script:=/no/such/flight.yaml'], '/no/such/flight.yaml: no such file'),
        (['-p', 'real_time_factor:=0.0'], 'real_time_factor: expected a number >= 0.01'),
        # a flight that fails on the way: an error line after the last good sample, exit code 2
        (
            [
                '-p',
                'script:='
                + str(
                    write_script(
                        tmp_path,
                        {
                            **SHORT_FLIGHT,
                            'duration_s': 60,
                            'initial': {'altitude_m': 300, 'airspeed_m_s': 180},
                            'commands': [{'t_s': 0.2, 'pitch_deg': -60}],
                        },
                        'dive.yaml',
                    )
                ),
                '-p',
                'real_time_factor:=20.0',
            ],
            'the aircraft reached the ground at t = ',
        ),
    ]
    for extra, message in cases:
        cmd = [package_executable('flight_sim_bridge'), '--ros-args', *extra]
        proc = start_process(cmd)
        out, err = proc.communicate(timeout=30)
        code = proc.returncode
        assert code == 2, (extra, err)
        assert message in err and 'Traceback' not in err, (extra, err)
        assert len([line for line in err.splitlines() if 'error' in line.lower()]) == 1, err


def statuses_listener(context):
    node = Node('e2e_probe', context=context)
    ex = SingleThreadedExecutor(context=context)
    ex.add_node(node)
    statuses = []
    node.create_subscription(RotorStatus, 'rotor/status', statuses.append, 10)
    return node, ex, statuses


@pytest.mark.parametrize('real_time_factor', [1.0, 0.5])
def test_bridge_node_recorder_end_to_end_with_a_bridge_restart(
    ros_context, tmp_path, real_time_factor
):
    sim_time = real_time_factor != 1.0
    # with a fault injected by the bridge through the node's ~/set_faults at t = 1.5 s
    spall = {'type': 'outer_race_spall', 'location': 'left', 'width_mm': 1.0, 'depth_mm': 0.02}
    script = write_script(
        tmp_path, {**SHORT_FLIGHT, 'faults': [{'t_s': 1.5, 'label': 'spall', 'fault': spall}]}
    )
    bag = tmp_path / 'bag'
    use_sim = ['-p', f'use_sim_time:={"true" if sim_time else "false"}']
    node = start_process(
        [
            package_executable('rotor_vib_node'),
            '--ros-args',
            '--params-file',
            str(REPO / 'config' / 'rotor_vib_node.yaml'),
            '-p',
            'status_rate_hz:=5.0',
            *use_sim,
        ]
    )
    recorder = start_process(
        [
            package_executable('rotor_vib_recorder'),
            '--ros-args',
            '-p',
            f'bag_path:={bag}',
            *use_sim,
        ]
    )
    probe, ex, statuses = statuses_listener(ros_context)
    flights = []
    try:
        assert spin_until(
            ex,
            lambda: (
                {'rotor_vib_node', 'rotor_vib_recorder'} <= set(probe.get_node_names())
                and statuses
            ),
            60.0,
        ), 'node or recorder did not start'
        for _ in range(2):
            # fly; when the bridge has finished the node reports stale inputs and keeps running;
            # then the bridge is started again and the node follows it (off real time: /clock
            # restarts at 0)
            proc = bridge(
                script,
                '-p',
                f'real_time_factor:={real_time_factor}',
                '-p',
                'wait_for_subscribers:=2',
            )
            assert spin_until(ex, lambda: proc.poll() is not None, 60.0), (
                'the bridge did not finish'
            )
            flights.append(stop_process(proc))
            statuses.clear()
            assert spin_until(
                ex, lambda: any(s.inputs_stale for s in statuses) or node.poll() is not None, 10.0
            ), (
                "no status reported stale inputs within 10 s of the bridge's exit: "
                f'{len(statuses)} statuses, last '
                f'{statuses[-1].message if statuses else None!r}; node running: '
                f'{node.poll() is None}'
            )
            assert node.poll() is None, (
                f'the node stopped when the bridge did: {node.communicate()[1][-3000:]}'
            )
            stale = [s for s in statuses if s.inputs_stale][-1]
            assert 'inputs stale' in stale.message
    finally:
        ex.shutdown()
        probe.destroy_node()
        rec_code, _, rec_err = stop_process(recorder)
        node_code, _, node_err = stop_process(node)
    for code, _, err in flights:
        assert code == 0 and 'script finished' in err, err
        assert 't = 1.50 s: fault injected: spall' in err, err
    assert rec_code == 0 and node_code == 0, (rec_err, node_err)
    assert 'Traceback' not in node_err + rec_err
    if sim_time:
        assert 'clock jumped back' in node_err  # the restarted bridge's /clock began again at 0

    from rotor_vib_node.analysis.bagread import read_flight_inputs
    from rotor_vib_node.analysis.report import analyze

    summary = analyze(bag, tmp_path / 'report', progress=lambda *_: None)
    assert (tmp_path / 'report' / 'flight.png').is_file() and (
        tmp_path / 'report' / 'report.html'
    ).is_file()
    fi = read_flight_inputs(bag)
    # the bridge waited for node and recorder: both flights recorded whole (401 samples each)
    assert len(fi.twist_t) >= 790 and len(fi.speed_t) >= 790 and len(fi.load_t) >= 790, (
        len(fi.twist_t),
        len(fi.speed_t),
    )
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    counts = {
        t['topic_metadata']['name']: t['message_count'] for t in meta['topics_with_message_count']
    }
    assert counts['/aircraft/accel'] >= 790, counts  # the measured flight loads are recorded too
    labels = [m['maneuver'] for m in summary['maneuvers']]
    assert {'roll left', 'pull-up', 'chop'} <= set(labels), labels
    rows = {m['maneuver']: m for m in summary['maneuvers']}
    assert rows['roll left']['body_rate_peak_rad_s'][0] < -0.8
    assert rows['pull-up']['load_factor_max_g'] > 2.5
    # the rotor ran at the speeds the engine published and responded: sub-millimetre, finite,
    # non-zero
    lo, hi = summary['speed_rpm_range']
    assert 0.8 * 45000 < hi < 0.95 * 45000
    # the fault's ground truth, recorded: active from the injection (1.5 s into the first flight)
    truth = {f['name']: f for f in summary['bearing_diagnostics']['ground_truth']}
    spans = truth['outer_race_spall@left']['active_spans_s']
    assert spans and truth['outer_race_spall@left']['type'] == 'outer_race_spall', truth
    if not sim_time:  # (off real time the restarted flight's stamps begin again at 0)
        assert spans[0][0] > 1.4, spans  # not before the injection (the axis: the recording's)
    assert 1.0 < summary['rms_um'] < 1000.0
    json.dumps(summary)


def test_rotor_vib_fly_records_the_flight_and_writes_its_report(tmp_path):
    """`rotor-vib fly` (what `make demo` runs).

    Bridge + node + recorder started as `ros2 run` does, the whole flight in the bag, the report
    with the per-maneuver table; a bad script stops before anything.
    """
    import subprocess
    import sys

    data = {
        **SHORT_FLIGHT,
        'duration_s': 2.5,
        'commands': [
            {'t_s': 0.5, 'label': 'roll right', 'roll_rate_rad_s': 1.0},
            {'t_s': 1.5, 'label': 'chop', 'bank_deg': 0, 'throttle': 0.0},
        ],
    }
    out = tmp_path / 'run'
    # what is checked (the whole flight recorded, the report) is not about wall time: off real
    # time, on the bridge's /clock, so that a busy machine cannot make the node fall behind
    r = subprocess.run(
        [
            sys.executable,
            '-m',
            'rotor_vib_node.cli',
            'fly',
            str(write_script(tmp_path, data)),
            '--out',
            str(out),
            '--real-time-factor',
            '0.5',
        ],
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert 'Traceback' not in r.stderr
    summary = json.loads((out / 'report' / 'summary.json').read_text())
    rows = {m['maneuver']: m for m in summary['maneuvers']}
    assert set(rows) == {'trimmed', 'roll right', 'chop'}
    assert rows['roll right']['body_rate_peak_rad_s'][0] > 0.8
    assert rows['chop']['spool_speed_rpm'][0] < rows['trimmed']['spool_speed_rpm'][0] - 3000
    # the recorder wrote every input it received, and received the flight (251 samples; best
    # effort, so allow a loaded machine to lose one or two) and the streams have no gap
    import re

    received, written = map(
        int, re.search(r'/aircraft/twist: received (\d+), written (\d+)', r.stdout).groups()
    )
    assert received == written and 248 <= received <= 251, r.stdout
    assert summary['gaps'] == []
    assert 'roll right' in r.stdout and (out / 'report' / 'flight.png').is_file()
    bad = subprocess.run(
        [
            sys.executable,
            '-m',
            'rotor_vib_node.cli',
            'fly',
            str(write_script(tmp_path, {**data, 'duration_s': -1}, 'bad.yaml')),
            '--out',
            str(tmp_path / 'bad'),
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert bad.returncode == 2 and 'bad.yaml: duration_s: expected a number > 0' in bad.stderr, (
        bad.stderr
    )
    assert not (tmp_path / 'bad' / 'bag').exists()
