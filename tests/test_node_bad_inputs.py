"""Bad input never crashes the node or poisons its state.

Each case is sent over DDS to the running executable, which must keep publishing finite values and
report the event.
"""

import math
import time

from builtin_interfaces.msg import Time
from conftest import REPO
from geometry_msgs.msg import TwistStamped
import numpy as np
import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from rosutil import package_executable, spin_until, start_process, stop_process
from rotor_vib_msgs.msg import BearingDisplacement, RotorStatus
from rotor_vib_node.formats import conversions as conv
from std_msgs.msg import Float64

pytestmark = pytest.mark.dds


def node_cmd(*extra):
    exe = package_executable('rotor_vib_node')
    return [
        exe,
        '--ros-args',
        '--params-file',
        str(REPO / 'config' / 'rotor_vib_node.yaml'),
        '-p',
        'status_rate_hz:=10.0',
        *extra,
    ]


class Probe:
    """Publishes the node's inputs and collects its statuses."""

    def __init__(self, context):
        self.node = Node('test_bad_inputs', context=context)
        self.ex = SingleThreadedExecutor(context=context)
        self.ex.add_node(self.node)
        self.batches, self.statuses = [], []
        qos = QoSProfile(depth=200, reliability=ReliabilityPolicy.RELIABLE)
        self.node.create_subscription(
            BearingDisplacement,
            'rotor/bearing_displacement',
            lambda m: self.batches.append(conv.bearing_batch(m)),
            qos,
        )
        self.node.create_subscription(RotorStatus, 'rotor/status', self.statuses.append, 10)
        self.speed = self.node.create_publisher(
            Float64, 'engine/spool_speed', qos_profile_sensor_data
        )
        self.twist = self.node.create_publisher(
            TwistStamped, 'aircraft/twist', qos_profile_sensor_data
        )
        self.clock = self.node.create_publisher(Clock, '/clock', 10)
        self.sim_t = 100.0  # the simulator's clock (s) for a node with use_sim_time
        self.sim_rpm = 12000.0  # the spool speed sent with it

    def advance(self, until, timeout_s=30.0, step=0.005):
        """Run the simulator's clock on (``step`` per round) until ``until()`` holds.

        Each round publishes /clock and the spool speed ``sim_rpm``; False at the deadline.
        """
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if until():
                return True
            self.sim_t += step
            sec = int(self.sim_t)
            self.clock.publish(Clock(clock=Time(sec=sec, nanosec=int((self.sim_t - sec) * 1e9))))
            self.speed.publish(Float64(data=self.sim_rpm))
            self.spin(step)
        return until()

    def spin(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.ex.spin_once(timeout_sec=0.005)

    def send_twist(self, rates, velocity=(50.0, 0.0, 0.0), stamp=None):
        msg = TwistStamped()
        msg.header.stamp = stamp or self.node.get_clock().now().to_msg()
        msg.twist.angular.x, msg.twist.angular.y, msg.twist.angular.z = rates
        msg.twist.linear.x, msg.twist.linear.y, msg.twist.linear.z = velocity
        self.twist.publish(msg)

    def fly(self, n, rpm, rates):
        """``n`` rounds of spool speed and twist at 50 Hz, once the node is stepping.

        Its input subscriptions start with its stepping, after the preparation (which publishes
        statuses meanwhile, and on a slow machine takes seconds): inputs sent before are lost, and
        a bad one sent then is never reported. So wait for its first output batch.
        """
        assert spin_until(self.ex, lambda: len(self.statuses) > 2 and bool(self.batches), 90.0)
        for _ in range(n):
            self.speed.publish(Float64(data=rpm))
            self.send_twist(rates)
            self.spin(0.02)

    def messages(self):
        return ' | '.join(s.message for s in self.statuses if s.message)

    def close(self):
        self.ex.shutdown()
        self.node.destroy_node()


def assert_finite_and_flowing(probe, since):
    new = [b for b in probe.batches if b.first_sample_index >= since]
    assert new, 'the node stopped publishing'
    for b in new:
        assert np.all(np.isfinite(b.journal_xy_m)) and np.all(np.isfinite(b.ring_xy_m))
        assert np.all(np.isfinite(b.spool_speed_rad_s))


def last_index(probe):
    return (
        probe.batches[-1].first_sample_index + probe.batches[-1].n_samples if probe.batches else 0
    )


def test_bad_messages_are_rejected_and_reported(ros_context):
    proc = start_process(node_cmd())
    probe = Probe(ros_context)
    try:
        probe.fly(20, 15000.0, (0.0, -1.0, 0.0))
        cases = [
            ('nan twist', lambda: probe.send_twist((math.nan, 0.0, 0.0)), 'non-finite'),
            (
                'inf velocity',
                lambda: probe.send_twist((0.0, 0.0, 0.0), (math.inf, 0.0, 0.0)),
                'non-finite',
            ),
            (
                'negative speed',
                lambda: probe.speed.publish(Float64(data=-500.0)),
                'negative spool speed',
            ),
            ('absurd speed', lambda: probe.speed.publish(Float64(data=1e9)), 'above'),
            ('nan speed', lambda: probe.speed.publish(Float64(data=math.nan)), 'not finite'),
            # out of order while the twist stream is live (a fresh good message first); after a
            # stale gap the order check starts afresh (tests/test_live_inputs.py)
            (
                'out of order',
                lambda: (
                    probe.send_twist((0.0, -1.0, 0.0)),
                    probe.send_twist((0.0, -1.0, 0.0), stamp=Time(sec=1, nanosec=0)),
                ),
                'out of order',
            ),
        ]
        for name, send, phrase in cases:
            probe.statuses.clear()
            mark = last_index(probe)
            send()
            # the status that reports it, and output computed after it (waited for, with a
            # deadline)
            assert spin_until(
                probe.ex, lambda: phrase in probe.messages() and last_index(probe) > mark, 20.0
            ), (name, probe.messages())
            assert_finite_and_flowing(probe, mark)
        # a message stamped in the future takes effect on arrival; a burst of thousands is absorbed
        mark = last_index(probe)
        future = probe.node.get_clock().now().to_msg()
        future.sec += 3600
        probe.send_twist((0.0, -1.0, 0.0), stamp=future)
        for _ in range(5000):
            probe.speed.publish(Float64(data=16000.0))
        probe.statuses.clear()
        assert spin_until(
            probe.ex,
            lambda: (
                probe.statuses
                and last_index(probe) > mark
                and probe.statuses[-1].spool_speed_rpm == pytest.approx(16000.0, rel=1e-6)
            ),
            20.0,
        ), [s.spool_speed_rpm for s in probe.statuses]
        assert_finite_and_flowing(probe, mark)
        # the speed was never poisoned: it stayed within the range the inputs allowed
        assert all(0.0 <= b.spool_speed_rad_s.max() < 2000.0 for b in probe.batches)
    finally:
        probe.close()
        code, _, err = stop_process(proc)
    assert code == 0 and 'Traceback' not in err, err


def test_stale_inputs_are_reported(ros_context):
    # 1 s: longer than a busy machine holds up the probe's 50 Hz inputs, shorter than the wait
    # below
    proc = start_process(node_cmd('-p', 'stale_timeout_s:=1.0'))
    probe = Probe(ros_context)
    try:
        probe.fly(50, 10000.0, (0.0, -2.0, 0.0))
        assert not probe.statuses[-1].inputs_stale
        probe.statuses.clear()
        quiet_since = time.monotonic()  # the simulator goes quiet
        assert spin_until(
            probe.ex, lambda: probe.statuses and probe.statuses[-1].inputs_stale, 20.0
        )
        assert time.monotonic() - quiet_since >= 1.0 - 0.05  # not before the timeout
        assert 'stale' in probe.statuses[-1].message
        assert probe.statuses[-1].spool_speed_rpm == pytest.approx(10000.0)  # speed held
    finally:
        probe.close()
        code, _, err = stop_process(proc)
    assert code == 0, err


def test_clock_jumping_back_resets_the_state(ros_context):
    proc = start_process(node_cmd('-p', 'use_sim_time:=true'))
    probe = Probe(ros_context)
    try:
        assert spin_until(probe.ex, lambda: 'rotor_vib_node' in probe.node.get_node_names(), 30.0)
        assert probe.advance(lambda: len(probe.batches) >= 3), 'no output under sim time'
        stamp = probe.batches[-1].start_time_s
        assert 100.0 < stamp < probe.sim_t  # stamps follow /clock
        probe.sim_t -= 1.0  # the simulator rewinds
        probe.statuses.clear()
        assert probe.advance(
            lambda: (
                any(s.state_resets >= 1 for s in probe.statuses)
                and 'clock jumped back' in probe.messages()
            )
        )
        # a simulator that runs far ahead (2 s in one /clock step): the node computes at most 0.5 s
        # of backlog, skips the rest, counts it and leaves a gap in first_sample_index
        n = len(probe.batches)
        # running again
        assert probe.advance(lambda: len(probe.batches) >= n + 3 and probe.statuses)
        before = last_index(probe)
        dropped_before = probe.statuses[-1].dropped_steps
        probe.sim_t += 2.0
        probe.statuses.clear()

        def gap_marked():
            starts = [
                b.first_sample_index for b in probe.batches if b.first_sample_index >= before
            ]
            ends = [b.first_sample_index + b.n_samples for b in probe.batches]
            return any(s0 not in ends for s0 in starts)

        assert probe.advance(
            lambda: (
                probe.statuses
                and probe.statuses[-1].dropped_steps > dropped_before
                and 'fell behind' in probe.messages()
            )
        ), probe.messages()
        assert probe.advance(gap_marked), 'no gap marked in first_sample_index'
        assert_finite_and_flowing(probe, before)
    finally:
        probe.close()
        code, _, err = stop_process(proc)
    assert code == 0 and 'Traceback' not in err, err


def test_a_new_spool_speed_is_ramped_across_the_tick(ros_context):
    """Over DDS, on /clock: a speed step reaches the rotor as a ramp over one publish period.

    The node holds the latest speed between messages and steps a tick (20 ms) at a time; the
    tick's speed goes from where the simulation stood to the new value evenly across the tick
    (``live_inputs.TickRamp``), not within its first 1 ms frame (20x steeper: the spool a
    staircase).
    """
    proc = start_process(node_cmd('-p', 'use_sim_time:=true'))
    probe = Probe(ros_context)
    try:
        assert spin_until(probe.ex, lambda: 'rotor_vib_node' in probe.node.get_node_names(), 30.0)
        at = 12000.0 * 2 * math.pi / 60

        def settled():
            b = probe.batches[-3:]
            return len(b) == 3 and all(np.allclose(x.spool_speed_rad_s, at) for x in b)

        assert probe.advance(settled, timeout_s=60.0), 'no steady output at 12000 rpm'
        since = last_index(probe)
        probe.sim_rpm = 13000.0
        to = 13000.0 * 2 * math.pi / 60
        assert probe.advance(
            lambda: probe.batches[-1].spool_speed_rad_s[-1] == pytest.approx(to, rel=1e-9)
        ), 'the new speed was not reached'
        new = [b for b in probe.batches if b.first_sample_index >= since]
        speeds = np.concatenate([b.spool_speed_rad_s for b in new]) * 60 / (2 * math.pi)
        rate = 1.0 / new[0].sample_period_s
        rise = np.diff(speeds)
        assert rise.sum() == pytest.approx(1000.0, rel=1e-4)
        # a 20 ms tick at 25 kHz: 2 rpm a sample; the step within a 1 ms frame: 40. A tick that
        # comes late on a busy machine makes the next one shorter (steeper): a quarter of the
        # frame's slope still tells the two apart
        assert rise.max() < 0.25 * 1000.0 / (1e-3 * rate), rise.max()
    finally:
        probe.close()
        code, _, err = stop_process(proc)
    assert code == 0, err
