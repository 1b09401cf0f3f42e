"""A scripted flight played into a running rotor_vib_node over DDS.

With everything it publishes collected.

Used by the node's and the recorder's tests: phases of constant spool speed (rpm) and REP-103 body
rates and velocity, published at ``rate_hz`` of simulated time with sensor-data QoS, as a flight
simulator would. In real time by default (stamps are the ROS wall time); with ``real_time_factor``
the flight runs off real time, on a ``/clock`` this publishes, which a node and a recorder started
with ``use_sim_time:=true`` follow: what is checked is then independent of how busy the machine is.

Nothing is left to a fixed pause: the flight starts when the node has joined the graph, published a
status and (``subscribers``) as many subscriptions as asked for listen to the twist topic; after
the last phase its inputs are held until the node has published its output up to the end of the
flight.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import time

from geometry_msgs.msg import AccelStamped, TwistStamped
import numpy as np
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
from rclpy.time import Time
from rosgraph_msgs.msg import Clock
from rotor_vib_msgs.msg import BearingDisplacement, DiskOrbit, RotorStatus
from std_msgs.msg import Float64

from ..formats import conversions as conv


@dataclass
class Phase:
    """One phase of a scripted flight: constant inputs for a duration, with a label."""

    name: str
    duration_s: float
    rpm: float
    rates_body: tuple = (0.0, 0.0, 0.0)  # REP-103 p, q, r (rad/s)
    velocity_body: tuple = (50.0, 0.0, 0.0)
    # aircraft/accel at the CG (specific force m/s^2, angular acceleration rad/s^2); None: not
    # published
    specific_force_body: tuple | None = None
    angular_accel_body: tuple = (0.0, 0.0, 0.0)


@dataclass
class Recording:
    """What a scripted flight received back from the node."""

    bearings: list = field(default_factory=list)  # (wall time received, BearingBatch)
    disks: list = field(default_factory=list)
    statuses: list = field(default_factory=list)
    phase_marks: list = field(
        default_factory=list
    )  # (phase name, first output index after its start)


def play(
    context,
    phases: list[Phase],
    rate_hz: float = 100.0,
    node_name: str = 'rotor_vib_node',
    wait_s: float = 30.0,
    real_time_factor: float | None = None,
    subscribers: int = 1,
) -> Recording:
    """Fly ``phases`` into the node; returns what it published.

    ``real_time_factor``: None for real time (no /clock), else simulated seconds per wall second on
    a /clock published here (starting at 1 s). ``subscribers``: how many subscribe to the twist
    before the flight starts (a recorder beside: 2), and as many to the node's bearing output
    (this player's and theirs: a subscription discovered late would miss the flight's start).
    """
    player = _Player(context, rate_hz, real_time_factor)
    rec = player.rec
    try:
        player.wait_ready(node_name, subscribers, wait_s)
        factor = real_time_factor or 1.0
        for ph in phases:
            rec.phase_marks.append((ph.name, _next_index(rec)))
            t_end = player.now_s() + ph.duration_s
            player.fly(ph, lambda: player.now_s() >= t_end,
                       time.monotonic() + ph.duration_s / factor + wait_s)
        # hold the last inputs until the node has published its output up to the end of the flight
        end = player.now_s()
        player.fly(
            phases[-1],
            lambda: bool(rec.bearings) and _end_time(rec.bearings[-1][1]) >= end,
            time.monotonic() + wait_s,
        )
    finally:
        player.ex.shutdown()
        player.node.destroy_node()
    return rec


class _Player:
    """The test flight's ROS side: the inputs it publishes, the outputs it records, its clock."""

    SIM_T0_S = 1.0  # the /clock's first time

    def __init__(self, context, rate_hz: float, real_time_factor: float | None):
        node = self.node = Node('test_flight', context=context)
        self.ex = SingleThreadedExecutor(context=context)
        self.ex.add_node(node)
        self.rate_hz, self.real_time_factor = rate_hz, real_time_factor
        rec = self.rec = Recording()
        qos = QoSProfile(depth=200, reliability=ReliabilityPolicy.RELIABLE)
        node.create_subscription(
            BearingDisplacement,
            'rotor/bearing_displacement',
            lambda m: rec.bearings.append((time.monotonic(), conv.bearing_batch(m))),
            qos,
        )
        node.create_subscription(
            DiskOrbit, 'rotor/disk_orbit', lambda m: rec.disks.append(conv.disk_batch(m)), qos
        )
        node.create_subscription(RotorStatus, 'rotor/status', rec.statuses.append, 10)
        self.speed = node.create_publisher(Float64, 'engine/spool_speed', qos_profile_sensor_data)
        self.twist = node.create_publisher(TwistStamped, 'aircraft/twist', qos_profile_sensor_data)
        self.accel = node.create_publisher(AccelStamped, 'aircraft/accel', qos_profile_sensor_data)
        self.clock = node.create_publisher(Clock, '/clock', 10) if real_time_factor else None
        self.wall0 = time.monotonic()

    def now_s(self) -> float:
        """Return the flight's time base: ROS wall time, or the simulated time on /clock."""
        if self.clock is None:
            return self.node.get_clock().now().nanoseconds * 1e-9
        return self.SIM_T0_S + (time.monotonic() - self.wall0) * self.real_time_factor

    def wait_ready(self, node_name: str, subscribers: int, wait_s: float) -> None:
        """Wait until the node has joined, published its status and subscribed to the twist.

        Raises RuntimeError after ``wait_s``. The flight's clock starts when it returns.
        """
        deadline = time.monotonic() + wait_s

        def ready():
            return (
                node_name in self.node.get_node_names()
                and self.rec.statuses
                and self.twist.get_subscription_count() >= subscribers
                and self.node.count_subscribers('rotor/bearing_displacement') >= subscribers
            )

        while time.monotonic() < deadline and not ready():
            if self.clock is not None:
                stamp = Time(nanoseconds=int(self.SIM_T0_S * 1e9)).to_msg()
                self.clock.publish(Clock(clock=stamp))
            self.ex.spin_once(timeout_sec=0.05)
        if not ready():
            raise RuntimeError(
                f'{node_name} did not join the ROS graph and publish its status, or '
                f'aircraft/twist or rotor/bearing_displacement has fewer than {subscribers} '
                f'subscribers, within {wait_s:g} s'
            )
        self.wall0 = time.monotonic()

    def publish(self, ph: Phase, t_s: float) -> None:
        """Publish one sample of a phase's inputs (and the /clock) at flight time ``t_s``."""
        stamp = Time(nanoseconds=int(round(t_s * 1e9))).to_msg()
        if self.clock is not None:
            self.clock.publish(Clock(clock=stamp))
        self.speed.publish(Float64(data=float(ph.rpm)))
        msg = TwistStamped()
        msg.header.stamp = stamp
        msg.header.frame_id = 'base_link'
        msg.twist.angular.x, msg.twist.angular.y, msg.twist.angular.z = map(float, ph.rates_body)
        msg.twist.linear.x, msg.twist.linear.y, msg.twist.linear.z = map(float, ph.velocity_body)
        self.twist.publish(msg)
        if ph.specific_force_body is not None:
            a = AccelStamped()
            a.header = msg.header
            a.accel.linear.x, a.accel.linear.y, a.accel.linear.z = map(
                float, ph.specific_force_body
            )
            a.accel.angular.x, a.accel.angular.y, a.accel.angular.z = map(
                float, ph.angular_accel_body
            )
            self.accel.publish(a)

    def fly(self, ph: Phase, until, deadline_wall: float) -> None:
        """Publish ``ph`` at the input rate until ``until()`` or the wall-clock deadline."""
        next_pub = -1.0
        factor = self.real_time_factor or 1.0
        while not until() and time.monotonic() < deadline_wall:
            t = self.now_s()
            if t >= next_pub:
                self.publish(ph, t)
                next_pub = t + 1.0 / self.rate_hz
            # wait for messages until the next sample is due (no busy loop: the node needs the CPU)
            self.ex.spin_once(timeout_sec=min(max(next_pub - self.now_s(), 0.0) / factor, 0.01))


def _end_time(batch) -> float:
    return batch.start_time_s + batch.n_samples * batch.sample_period_s


def _next_index(rec: Recording) -> int:
    if not rec.bearings:
        return 0
    b = rec.bearings[-1][1]
    return b.first_sample_index + b.n_samples


def stitched(rec: Recording):
    """Return the received samples.

    (bearing index, journal_xy (n, nb, 2), speed (n,)), (disk index, disk_xy (n, nd, 2)).
    """
    b_idx = np.concatenate(
        [b.first_sample_index + np.arange(b.n_samples) for _, b in rec.bearings]
    )
    journal = np.concatenate([b.journal_xy_m for _, b in rec.bearings])
    speed = np.concatenate([b.spool_speed_rad_s for _, b in rec.bearings])
    d_idx = np.concatenate([d.first_sample_index + np.arange(d.n_samples) for d in rec.disks])
    disk = np.concatenate([d.xy_m for d in rec.disks])
    return (b_idx, journal, speed), (d_idx, disk)
