"""A scripted flight played into a running rotor_vib_node over DDS, with everything it publishes collected.

Used by ``make demo`` and by the node's tests: phases of constant spool speed (rpm) and REP-103 body
rates and velocity, published at ``rate_hz`` with sensor-data QoS, as a flight simulator would.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from geometry_msgs.msg import TwistStamped
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from std_msgs.msg import Float64

from rotor_vib_msgs.msg import BearingDisplacement, DiskOrbit, RotorStatus
from . import conversions as conv


@dataclass
class Phase:
    name: str
    duration_s: float
    rpm: float
    rates_body: tuple = (0.0, 0.0, 0.0)       # REP-103 p, q, r (rad/s)
    velocity_body: tuple = (50.0, 0.0, 0.0)


@dataclass
class Recording:
    bearings: list = field(default_factory=list)   # (wall time received, BearingBatch)
    disks: list = field(default_factory=list)
    statuses: list = field(default_factory=list)
    phase_marks: list = field(default_factory=list)   # (phase name, first output index after its start)


def play(context, phases: list[Phase], rate_hz: float = 100.0, node_name: str = "rotor_vib_node",
         wait_s: float = 30.0) -> Recording:
    node = Node("test_flight", context=context)
    ex = SingleThreadedExecutor(context=context)
    ex.add_node(node)
    rec = Recording()
    qos = QoSProfile(depth=200, reliability=ReliabilityPolicy.RELIABLE)
    node.create_subscription(BearingDisplacement, "rotor/bearing_displacement",
                             lambda m: rec.bearings.append((time.monotonic(), conv.bearing_batch(m))), qos)
    node.create_subscription(DiskOrbit, "rotor/disk_orbit", lambda m: rec.disks.append(conv.disk_batch(m)), qos)
    node.create_subscription(RotorStatus, "rotor/status", rec.statuses.append, 10)
    speed = node.create_publisher(Float64, "engine/spool_speed", qos_profile_sensor_data)
    twist = node.create_publisher(TwistStamped, "aircraft/twist", qos_profile_sensor_data)
    try:
        deadline = time.monotonic() + wait_s
        while time.monotonic() < deadline and (node_name not in node.get_node_names() or not rec.statuses):
            ex.spin_once(timeout_sec=0.05)
        if node_name not in node.get_node_names():
            raise RuntimeError(f"{node_name} did not join the ROS graph within {wait_s:g} s")
        for ph in phases:
            rec.phase_marks.append((ph.name, _next_index(rec)))
            t_end = time.monotonic() + ph.duration_s
            next_pub = 0.0
            while time.monotonic() < t_end:
                if time.monotonic() >= next_pub:
                    speed.publish(Float64(data=float(ph.rpm)))
                    msg = TwistStamped()
                    msg.header.stamp = node.get_clock().now().to_msg()
                    msg.header.frame_id = "base_link"
                    msg.twist.angular.x, msg.twist.angular.y, msg.twist.angular.z = map(float, ph.rates_body)
                    msg.twist.linear.x, msg.twist.linear.y, msg.twist.linear.z = map(float, ph.velocity_body)
                    twist.publish(msg)
                    next_pub = time.monotonic() + 1.0 / rate_hz
                ex.spin_once(timeout_sec=0.002)
        t_end = time.monotonic() + 0.5
        while time.monotonic() < t_end:
            ex.spin_once(timeout_sec=0.01)
    finally:
        ex.shutdown()
        node.destroy_node()
    return rec


def _next_index(rec: Recording) -> int:
    if not rec.bearings:
        return 0
    b = rec.bearings[-1][1]
    return b.first_sample_index + b.n_samples


def stitched(rec: Recording):
    """Received samples: (bearing index, journal_xy (n, nb, 2), speed (n,)), (disk index, disk_xy (n, nd, 2))."""
    b_idx = np.concatenate([b.first_sample_index + np.arange(b.n_samples) for _, b in rec.bearings])
    journal = np.concatenate([b.journal_xy_m for _, b in rec.bearings])
    speed = np.concatenate([b.spool_speed_rad_s for _, b in rec.bearings])
    d_idx = np.concatenate([d.first_sample_index + np.arange(d.n_samples) for d in rec.disks])
    disk = np.concatenate([d.xy_m for d in rec.disks])
    return (b_idx, journal, speed), (d_idx, disk)
