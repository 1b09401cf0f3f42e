"""The ``rotor_vib_node`` executable: the rclpy adapter around the rotor simulation.

Started by ``ros2 run rotor_vib_node rotor_vib_node --ros-args --params-file <file>``. It declares the
parameters of :mod:`rotor_vib_node.params`, validates them (a bad value ends the node with exit code 2
and one line naming the parameter), subscribes to the flight-simulator inputs with sensor-data QoS,
and publishes ``rotor/status``. SIGINT and SIGTERM end it cleanly (exit code 0, no traceback).
"""
from __future__ import annotations

import math
import sys
import time

import rclpy
from geometry_msgs.msg import TwistStamped
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data
from rotor_vib_msgs.msg import RotorStatus
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from ..errors import RotorVibError
from ..params import DEFAULTS, NodeParams, validate_node_params

NODE_NAME = "rotor_vib_node"
RPM_PER_RAD_S = 60.0 / (2.0 * math.pi)


def spool_speed_rad_s(value: float, unit: str, rated_speed_rad_s: float) -> float:
    """A spool-speed reading in ``unit`` (rpm, rad_s or percent of rated) converted to rad/s."""
    if unit == "rpm":
        return value / RPM_PER_RAD_S
    if unit == "rad_s":
        return value
    if unit == "percent":
        return value / 100.0 * rated_speed_rad_s
    raise ValueError(f"unknown spool speed unit {unit!r}")


class RotorVibNode(Node):
    """Reads parameters and inputs; publishes the rotor status."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        for name, default in DEFAULTS.items():
            # dynamic typing: a params file may write 25000 for 25000.0; validate_node_params checks types.
            self.declare_parameter(name, default, ParameterDescriptor(dynamic_typing=True))
        raw = {name: self.get_parameter(name).value for name in DEFAULTS}
        self.params: NodeParams = validate_node_params(raw)
        p = self.params
        self.speed_rad_s = spool_speed_rad_s(p.initial_speed_rpm, "rpm", p.rated_speed_rad_s)
        self.last_input_wall_s: float | None = None

        self.status_pub = self.create_publisher(RotorStatus, "rotor/status", 10)
        self.create_subscription(TwistStamped, p.twist_topic, self._on_twist, qos_profile_sensor_data)
        if p.spool_speed_source == "float64":
            self.create_subscription(Float64, p.spool_speed_topic, self._on_speed, qos_profile_sensor_data)
        else:
            self.create_subscription(JointState, p.spool_speed_topic, self._on_joint_state,
                                     qos_profile_sensor_data)
        self.create_timer(1.0 / p.status_rate_hz, self._publish_status)
        self.get_logger().info(
            f"started: rotor_config={p.rotor_config or '(packaged)'} output {p.output_sample_rate_hz:g} Hz, "
            f"batches of {p.publish_period_s * 1e3:g} ms, inputs {p.twist_topic} and {p.spool_speed_topic} "
            f"({p.spool_speed_source}, {p.spool_speed_unit})")

    def _mark_input(self) -> None:
        self.last_input_wall_s = time.monotonic()

    def _on_twist(self, msg: TwistStamped) -> None:
        self._mark_input()

    def _set_speed(self, value_rad_s: float) -> None:
        if math.isfinite(value_rad_s) and value_rad_s >= 0.0:
            self.speed_rad_s = value_rad_s
            self._mark_input()

    def _on_speed(self, msg: Float64) -> None:
        p = self.params
        self._set_speed(spool_speed_rad_s(msg.data, p.spool_speed_unit, p.rated_speed_rad_s))

    def _on_joint_state(self, msg: JointState) -> None:
        if self.params.spool_joint_name in msg.name:
            i = list(msg.name).index(self.params.spool_joint_name)
            if i < len(msg.velocity):
                self._set_speed(float(msg.velocity[i]))

    def _publish_status(self) -> None:
        status = RotorStatus()
        status.header.stamp = self.get_clock().now().to_msg()
        status.header.frame_id = self.params.rotor_frame_id
        status.spool_speed = self.speed_rad_s
        status.spool_speed_rpm = self.speed_rad_s * RPM_PER_RAD_S
        stale = (self.last_input_wall_s is None
                 or time.monotonic() - self.last_input_wall_s > self.params.stale_timeout_s)
        status.inputs_stale = stale
        status.message = "no recent input" if stale else ""
        self.status_pub.publish(status)


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run rotor_vib_node rotor_vib_node``; returns the process exit code."""
    rclpy.init(args=sys.argv if args is None else args)
    node = None
    code = 0
    try:
        node = RotorVibNode()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RotorVibError as err:
        print(f"{NODE_NAME}: error: {err}", file=sys.stderr)
        code = 2
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return code


if __name__ == "__main__":
    sys.exit(main())
