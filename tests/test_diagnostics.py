"""/diagnostics: each executable's health levels and thresholds, and statuses over DDS.

The levels are pure functions; the node's and the recorder's statuses are received as
rqt_robot_monitor or Foxglove would receive them.
"""

import time

import pytest
from rotor_vib_node.ros import diagnostics as d


def test_node_levels_and_thresholds():
    period = 0.02
    ok = d.node_health(
        1.0, 0.021, period, 400, 0, 0, False, {'aircraft/twist': 100.0}, {'late_steps': 400}
    )
    assert (
        ok.level == d.OK
        and ok.message == 'ok'
        and ok.values['aircraft/twist rate (Hz)'] == '100.0'
    )
    assert (
        d.node_health(None, 0.0, period, 0, 0, 0, False, {}, {}).level == d.OK
    )  # before the first step
    at_limit = d.node_health(0.9, d.BACKLOG_WARN_PERIODS * period, period, 10, 0, 0, False, {}, {})
    assert at_limit.level == d.OK
    behind = d.node_health(
        0.8, d.BACKLOG_WARN_PERIODS * period + 0.001, period, 10, 0, 0, False, {}, {}
    )
    assert behind.level == d.WARN and 'behind the clock' in behind.message
    stale = d.node_health(0.0, 0.0, period, 0, 0, 0, True, {}, {})
    assert stale.level == d.WARN and stale.message.startswith('inputs stale')
    dropped = d.node_health(0.5, 0.5, period, 10, 3, 0, False, {}, {})
    assert (
        dropped.level == d.ERROR
        and '3 steps skipped' in dropped.message
        and 'behind' in dropped.message
    )
    assert d.node_health(1.0, 0.0, period, 0, 0, 1, False, {}, {}).level == d.ERROR


def test_recorder_levels_and_thresholds():
    gib = 1 << 30
    assert d.recorder_health({'/a': 3}, {'/a': 3}, 100, 10 * gib, None).level == d.OK
    lost = d.recorder_health({'/a': 3}, {'/a': 2}, 100, 10 * gib, None)
    assert lost.level == d.ERROR and '/a 1' in lost.message
    assert d.recorder_health({}, {}, 0, d.FREE_DISK_WARN_BYTES - 1, None).level == d.WARN
    assert d.recorder_health({}, {}, 0, d.FREE_DISK_ERROR_BYTES - 1, None).level == d.ERROR
    failed = d.recorder_health({'/a': 3}, {'/a': 2}, 0, None, 'No space left on device')
    assert failed.level == d.ERROR and failed.message == 'writing failed: No space left on device'


def test_bridge_levels_and_thresholds():
    assert d.bridge_health(1.0, 0.0, 100, False, False).level == d.OK
    assert d.bridge_health(1.0, d.BRIDGE_LAG_WARN_S + 0.05, 100, False, False).level == d.WARN
    waiting = d.bridge_health(0.0, 0.0, 0, True, False)
    assert waiting.level == d.WARN and 'waiting' in waiting.message


@pytest.mark.dds
def test_node_and_recorder_publish_their_health(ros_context, tmp_path):
    """Off real time (a /clock at half speed published here).

    So a busy machine cannot make the node late: OK while fed, WARN 'inputs stale' when the inputs
    stop; the recorder's counts agree.
    """
    from builtin_interfaces.msg import Time
    from conftest import REPO
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from geometry_msgs.msg import TwistStamped
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import qos_profile_sensor_data
    from rosgraph_msgs.msg import Clock
    from rosutil import package_executable, start_process, stop_process
    from std_msgs.msg import Float64

    sim = ['-p', 'use_sim_time:=true']
    node = start_process(
        [
            package_executable('rotor_vib_node'),
            '--ros-args',
            '--params-file',
            str(REPO / 'config' / 'rotor_vib_node.yaml'),
            '-p',
            'stale_timeout_s:=0.5',
            *sim,
        ]
    )
    rec = start_process(
        [
            package_executable('rotor_vib_recorder'),
            '--ros-args',
            '-p',
            f'bag_path:={tmp_path / "b"}',
            *sim,
        ]
    )
    probe = Node('diag_probe', context=ros_context)
    ex = SingleThreadedExecutor(context=ros_context)
    ex.add_node(probe)
    statuses = {}
    probe.create_subscription(
        DiagnosticArray,
        '/diagnostics',
        lambda m: [statuses.setdefault(s.name, []).append(s) for s in m.status],
        10,
    )
    clock = probe.create_publisher(Clock, '/clock', 10)
    speed = probe.create_publisher(Float64, 'engine/spool_speed', qos_profile_sensor_data)
    twist = probe.create_publisher(TwistStamped, 'aircraft/twist', qos_profile_sensor_data)
    t = [10.0]

    def run_until(done, feed=True, timeout_s=60.0):
        end = time.monotonic() + timeout_s
        while time.monotonic() < end and not done():
            t0 = time.monotonic()
            ex.spin_once(timeout_sec=0.01)
            t[0] += 0.5 * (time.monotonic() - t0)  # half real time
            stamp = Time(sec=int(t[0]), nanosec=int((t[0] % 1) * 1e9))
            clock.publish(Clock(clock=stamp))
            if feed:
                speed.publish(Float64(data=20000.0))
                msg = TwistStamped()
                msg.header.stamp = stamp
                msg.twist.linear.x = 50.0
                twist.publish(msg)
        return done()

    def latest(name):
        return statuses.get(name, [None])[-1]

    node_name, rec_name = 'rotor_vib_node: simulation', 'rotor_vib_recorder: bag'
    try:
        # OK while stepping (a pace is known) and fed: the twist we publish is counted. How many
        # arrive per status period depends on how often this loop gets the CPU, so the condition is
        # "some".
        def fed_ok(s):
            return (
                s.level == DiagnosticStatus.OK
                and _value(s, 'pace (simulated s per clock s)') != 'n/a'
                and float(_values(s).get('aircraft/twist rate (Hz)', 0)) > 0
            )

        assert run_until(lambda: any(fed_ok(s) for s in statuses.get(node_name, []))), [
            (s.level, s.message, _values(s).get('aircraft/twist rate (Hz)'))
            for s in statuses.get(node_name, [])
        ]
        assert latest(node_name).hardware_id == 'rotor_vib'
        r = latest(rec_name)
        assert r is not None and r.level == DiagnosticStatus.OK, r
        assert _value(r, '/rotor/bearing_displacement received') == _value(
            r, '/rotor/bearing_displacement written'
        )
        assert int(_value(r, 'free disk (bytes)')) > 0 and int(_value(r, 'bytes written')) > 0
        # the inputs stop (the clock goes on): WARN with the reason
        n = len(statuses[node_name])
        assert run_until(
            lambda: any(
                s.level == DiagnosticStatus.WARN and 'inputs stale' in s.message
                for s in statuses[node_name][n:]
            ),
            feed=False,
        )
    finally:
        ex.shutdown()
        probe.destroy_node()
        codes = [stop_process(p)[0] for p in (node, rec)]
    assert codes == [0, 0]


def _values(status):
    return {kv.key: kv.value for kv in status.values}


def _value(status, key):
    return _values(status)[key]
