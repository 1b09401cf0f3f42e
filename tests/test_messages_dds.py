"""Each rotor_vib_msgs message crosses real Fast DDS between two nodes, arrays intact."""

import numpy as np
import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosutil import spin_until
from rotor_vib_msgs.msg import BearingDisplacement, DiskOrbit, RotorStatus
from rotor_vib_node.batches import DiskBatch
from rotor_vib_node.formats import conversions as conv
from test_conversions import make_bearing_batch

pytestmark = pytest.mark.dds


def exchange(context, msg_type, msg, timeout_s=20.0):
    """Publish ``msg`` from one node until another node receives it; return what arrived."""
    talker = Node('test_talker', context=context)
    listener = Node('test_listener', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(talker)
    executor.add_node(listener)
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    received = []
    listener.create_subscription(msg_type, 'test/topic', received.append, qos)
    pub = talker.create_publisher(msg_type, 'test/topic', qos)
    try:
        assert spin_until(executor, lambda: pub.get_subscription_count() > 0, timeout_s), (
            'no DDS match'
        )
        pub.publish(msg)
        assert spin_until(executor, lambda: bool(received), timeout_s), 'message not received'
        return received[0]
    finally:
        executor.shutdown()
        talker.destroy_node()
        listener.destroy_node()


def test_bearing_displacement_over_dds(ros_context):
    batch = make_bearing_batch(n=1000)  # 40 ms at 25 kHz
    got = exchange(ros_context, BearingDisplacement, conv.bearing_msg(batch, 'rotor'))
    back = conv.bearing_batch(got)
    assert back.first_sample_index == batch.first_sample_index
    assert back.sample_period_s == batch.sample_period_s
    np.testing.assert_array_equal(back.journal_xy_m, batch.journal_xy_m)
    np.testing.assert_array_equal(back.ring_xy_m, batch.ring_xy_m)
    np.testing.assert_array_equal(back.shaft_angle_rad, batch.shaft_angle_rad)


def test_disk_orbit_over_dds(ros_context):
    xy = np.random.default_rng(3).normal(0, 1e-5, (500, 4, 2))
    batch = DiskBatch(2.5, 4e-5, 10_000, ['d1', 'd2', 'd3', 'd4'], [5, 8, 11, 14], xy)
    back = conv.disk_batch(exchange(ros_context, DiskOrbit, conv.disk_msg(batch, 'rotor')))
    assert back.disk_names == batch.disk_names and back.node_indices == [5, 8, 11, 14]
    np.testing.assert_array_equal(back.xy_m, xy)


def test_rotor_status_over_dds(ros_context):
    msg = RotorStatus(
        spool_speed=4712.0,
        spool_speed_rpm=45000.0,
        real_time_factor=2.5,
        steps_total=123456,
        solver_failures=1,
        dropped_steps=7,
        inputs_stale=True,
        message='stale twist',
        bearing_names=['left', 'right'],
    )
    msg.bearing_rms = conv.float64_array([1e-5, 2e-5])
    got = exchange(ros_context, RotorStatus, msg)
    assert got.spool_speed_rpm == 45000.0 and got.steps_total == 123456 and got.dropped_steps == 7
    assert got.inputs_stale and got.message == 'stale twist'
    assert list(got.bearing_rms) == pytest.approx([1e-5, 2e-5])
