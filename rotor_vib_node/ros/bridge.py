"""The ``flight_sim_bridge`` executable.

A JSBSim aircraft flying a maneuver script, published over DDS.

``ros2 run rotor_vib_node flight_sim_bridge --ros-args -p script:=my_flight.yaml`` flies the script
(:mod:`rotor_vib_node.flight`) and publishes, every ``1 / publish_rate_hz`` of simulated time:

* ``aircraft/twist`` (geometry_msgs/TwistStamped, sensor-data QoS, frame ``base_link``): body
  angular velocity and velocity converted from JSBSim's forward-right-down axes and feet to REP-103
  forward-left-up and SI (:mod:`rotor_vib_node.flight.frames`);
* ``engine/spool_speed`` (std_msgs/Float64, rpm, sensor-data QoS): the engine's N2 (percent) times
  ``rated_speed_rpm`` / 100, the speed of our gas-generator rotor at 100 % (the node's default
  ``spool_speed_unit: rpm`` reads it as is);
* ``aircraft/load_factor`` (geometry_msgs/Vector3Stamped, g, REP-103 body axes; 1 g level flight is
  +z) and ``aircraft/attitude`` (geometry_msgs/QuaternionStamped, base_link in an ENU ``map``
  frame);
* ``aircraft/accel`` (geometry_msgs/AccelStamped, REP-103 body frame at the CG): ``linear`` the
  specific force in m/s^2 (what an accelerometer at the CG reads: JSBSim's load factors times
  9.80665), ``angular`` the body angular acceleration in rad/s^2; the node takes its maneuver loads
  from it (gravity, thrust, drag, the load factor pulled, the Euler terms of a roll onset);
* ``aircraft/maneuver`` (rotor_vib_msgs/ManeuverLabel, reliable, transient local): the label of
  the current script command, on change, stamped as the samples it starts with;
* ``/clock`` (rosgraph_msgs/Clock) when ``real_time_factor`` is not 1 (or ``publish_clock: true``):
  the flight's simulated time, which the node and recorder follow with ``use_sim_time:=true``. The
  stamps of everything above are then simulated time; otherwise they are the wall-clock ROS time.

Start: with ``wait_for_subscribers: N`` the flight holds at t = 0 until ``aircraft/twist`` (and,
when publishing it, ``/clock``) has N subscribers (e.g. 2: the node and the recorder, so that the
bag has the whole flight), at most ``wait_timeout_s``. Pacing: a steady-clock timer flies JSBSim up
to ``real_time_factor x`` the elapsed wall time, so jitter does not accumulate. At the end of the
script the bridge exits (``at_end: exit``, code 0) or keeps flying with the last commands
(``at_end: hold``). Fault events of the script (``faults:``) are sent to the node's
``~/set_faults`` service (``fault_service``, mode ``add``) when the flight reaches them; the answer
is logged (an error if the node refused or the service was missing). An aircraft, initial
condition or script JSBSim rejects is one line on stderr and exit code 2; so is a flight that fails
(the aircraft reaches the ground, the state stops being finite) after the last good sample was
published.
"""

from __future__ import annotations

import sys
import time

from geometry_msgs.msg import AccelStamped, QuaternionStamped, TwistStamped, Vector3Stamped
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
from rclpy.time import Time
from rosgraph_msgs.msg import Clock as ClockMsg
from rotor_vib_msgs.msg import ManeuverLabel
from std_msgs.msg import Float64

from .diagnostics import bridge_health, DiagnosticsPublisher
from ..flight import frames
from ..flight.jsbsim_flight import check_aircraft, Flight, FlightError
from ..flight.script import load_flight_script, packaged_flight
from ..model.maneuver import GRAVITY_M_S2
from ..validation import check_number, check_text

NODE_NAME = 'flight_sim_bridge'
BRIDGE_DEFAULTS = {
    'script': '',  # flight script YAML; "" = the packaged config/flights/default.yaml
    'aircraft': '',  # overrides the script's aircraft
    # JSBSim data folder (aircraft/, engine/, systems/); "" = the jsbsim package's
    'jsbsim_root': '',
    'publish_rate_hz': 100.0,
    'rated_speed_rpm': 45000.0,  # our rotor's speed at N2 = 100 %
    'real_time_factor': 1.0,  # simulated seconds per wall second
    'publish_clock': 'auto',  # auto (when real_time_factor != 1), true or false
    'at_end': 'exit',  # exit or hold
    # hold the flight at t = 0 until aircraft/twist has this many subscribers
    'wait_for_subscribers': 0,
    'wait_timeout_s': 10.0,  # ... or this long (then fly anyway, with a warning)
    'body_frame_id': 'base_link',
    'world_frame_id': 'map',
    # the node's fault service, called at the script's fault events ("" = do not inject)
    'fault_service': 'rotor_vib_node/set_faults',
}
SOURCE = 'flight_sim_bridge parameters'
MANEUVER_QOS = QoSProfile(
    depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
)


def validate_bridge_params(raw: dict) -> dict:
    """Check the bridge's parameters; errors name the parameter."""
    p = dict(raw)
    optional = ('script', 'aircraft', 'jsbsim_root', 'fault_service')
    for key in (*optional, 'body_frame_id', 'world_frame_id'):
        check_text(SOURCE, key, p[key], empty_ok=key in optional)
    p['publish_rate_hz'] = check_number(
        SOURCE, 'publish_rate_hz', p['publish_rate_hz'], minimum=1.0, maximum=1000.0
    )
    p['rated_speed_rpm'] = check_number(
        SOURCE, 'rated_speed_rpm', p['rated_speed_rpm'], positive=True, maximum=2e5
    )
    p['real_time_factor'] = check_number(
        SOURCE, 'real_time_factor', p['real_time_factor'], minimum=0.01, maximum=100.0
    )
    check_text(
        SOURCE, 'publish_clock', str(p['publish_clock']).lower(), choices=('auto', 'true', 'false')
    )
    check_text(SOURCE, 'at_end', p['at_end'], choices=('exit', 'hold'))
    p['wait_for_subscribers'] = int(
        check_number(
            SOURCE,
            'wait_for_subscribers',
            p['wait_for_subscribers'],
            integer=True,
            nonnegative=True,
            maximum=100,
        )
    )
    p['wait_timeout_s'] = check_number(
        SOURCE, 'wait_timeout_s', p['wait_timeout_s'], nonnegative=True, maximum=3600
    )
    mode = str(p['publish_clock']).lower()
    p['publish_clock'] = p['real_time_factor'] != 1.0 if mode == 'auto' else mode == 'true'
    return p


class FlightSimBridge(Node):
    """The flight_sim_bridge node: a JSBSim flight published as the node's inputs."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        from rcl_interfaces.msg import ParameterDescriptor

        for name, default in BRIDGE_DEFAULTS.items():
            self.declare_parameter(name, default, ParameterDescriptor(dynamic_typing=True))
        p = validate_bridge_params({n: self.get_parameter(n).value for n in BRIDGE_DEFAULTS})
        self.p = p
        script = load_flight_script(p['script'] or packaged_flight('default'))
        if p['aircraft']:
            check_aircraft(p['aircraft'], p['jsbsim_root'] or None, f'{SOURCE}: aircraft')
            script.aircraft = p['aircraft']
        self.flight = Flight(script, 1.0 / p['publish_rate_hz'], p['jsbsim_root'] or None)
        self.flight.start()
        self.exit_code = 0
        self.done = False
        self.twist_pub = self.create_publisher(
            TwistStamped, 'aircraft/twist', qos_profile_sensor_data
        )
        self.speed_pub = self.create_publisher(
            Float64, 'engine/spool_speed', qos_profile_sensor_data
        )
        self.load_pub = self.create_publisher(
            Vector3Stamped, 'aircraft/load_factor', qos_profile_sensor_data
        )
        self.accel_pub = self.create_publisher(
            AccelStamped, 'aircraft/accel', qos_profile_sensor_data
        )
        self.attitude_pub = self.create_publisher(
            QuaternionStamped, 'aircraft/attitude', qos_profile_sensor_data
        )
        self.maneuver_pub = self.create_publisher(ManeuverLabel, 'aircraft/maneuver', MANEUVER_QOS)
        self.clock_pub = (
            self.create_publisher(ClockMsg, '/clock', 10) if p['publish_clock'] else None
        )
        self._label = None
        self._wall0 = None
        self._created = time.monotonic()
        self.published = 0
        period = 1.0 / p['publish_rate_hz'] / p['real_time_factor']
        self.timer = self.create_timer(
            period, self._tick, clock=Clock(clock_type=ClockType.STEADY_TIME)
        )
        self.diagnostics = DiagnosticsPublisher(self, self._health)
        self._faults = list(script.faults)
        self.fault_client = None
        if p['fault_service'] and self._faults:
            from rotor_vib_msgs.srv import SetFaults

            self.fault_client = self.create_client(SetFaults, p['fault_service'])
        self.faults_injected: list[str] = []
        self.get_logger().info(
            f'flying {script.aircraft} through {script.name} ({script.source}, '
            f'{script.duration_s:g} s, '
            f'{len(script.commands)} commands) at {p["real_time_factor"]:g} x real time; '
            'publishing at '
            f'{p["publish_rate_hz"]:g} Hz{" with /clock" if p["publish_clock"] else ""}; spool '
            f'speed = N2 x {p["rated_speed_rpm"]:g} rpm / 100'
        )

    def _tick(self) -> None:
        now = time.monotonic()
        if self._wall0 is None:
            wanted = self.p['wait_for_subscribers']
            # off real time the subscribers follow /clock: they must hear it from its first
            # message, or their clock (and the node's output) would start late
            counts = {'aircraft/twist': self.twist_pub.get_subscription_count()}
            if self.clock_pub is not None:
                counts['/clock'] = self.clock_pub.get_subscription_count()
            if min(counts.values()) < wanted:
                if now - self._created < self.p['wait_timeout_s']:
                    return
                self.get_logger().warning(
                    'flying without waiting longer: '
                    + ', '.join(
                        f'{topic} has {n} of {wanted} subscribers' for topic, n in counts.items()
                    )
                )
            self._wall0 = now
            self._publish(self.flight.sample())
            return
        target = (now - self._wall0) * self.p['real_time_factor']
        f = self.flight
        try:
            while f.t_s + 0.5 * f.sample_period_s <= target:
                if f.finished and self.p['at_end'] == 'exit':
                    self.get_logger().info(
                        f'script finished at t = {f.t_s:.2f} s ({self.published} samples)'
                    )
                    self._stop(0)
                    return
                f.advance()
                self._publish(f.sample())
        except FlightError as err:
            print(
                f'{NODE_NAME}: error: {err} ({self.published} samples published)',
                file=sys.stderr,
                flush=True,
            )
            self._stop(2)

    def _health(self) -> dict:
        """/diagnostics: flight time, how far behind its wall-clock schedule, samples published."""
        f = self.flight
        lag = (
            0.0
            if self._wall0 is None
            else max(0.0, (time.monotonic() - self._wall0) * self.p['real_time_factor'] - f.t_s)
        )
        return {
            f'{NODE_NAME}: flight': bridge_health(
                f.t_s, lag, self.published, self._wall0 is None, self.done
            )
        }

    def _stop(self, code: int) -> None:
        self.exit_code = code
        self.timer.cancel()
        self.done = True  # the runner's loop ends; _finish runs with the context still valid

    def _publish(self, s) -> None:
        p = self.p
        if self.clock_pub is not None:
            stamp = Time(nanoseconds=int(round(s.t_s * 1e9))).to_msg()
            self.clock_pub.publish(ClockMsg(clock=stamp))
        else:
            stamp = self.get_clock().now().to_msg()
        tw = TwistStamped()
        tw.header.stamp, tw.header.frame_id = stamp, p['body_frame_id']
        tw.twist.angular.x, tw.twist.angular.y, tw.twist.angular.z = map(float, s.rates_flu_rad_s)
        tw.twist.linear.x, tw.twist.linear.y, tw.twist.linear.z = map(float, s.velocity_flu_m_s)
        self.twist_pub.publish(tw)
        self.speed_pub.publish(
            Float64(data=frames.spool_speed_rpm(s.n2_percent, p['rated_speed_rpm']))
        )
        lf = Vector3Stamped()
        lf.header.stamp, lf.header.frame_id = stamp, p['body_frame_id']
        lf.vector.x, lf.vector.y, lf.vector.z = map(float, s.load_factor_flu_g)
        self.load_pub.publish(lf)
        acc = AccelStamped()
        acc.header.stamp, acc.header.frame_id = stamp, p['body_frame_id']
        acc.accel.linear.x, acc.accel.linear.y, acc.accel.linear.z = map(
            float, s.load_factor_flu_g * GRAVITY_M_S2
        )
        acc.accel.angular.x, acc.accel.angular.y, acc.accel.angular.z = map(
            float, s.angular_accel_flu_rad_s2
        )
        self.accel_pub.publish(acc)
        att = QuaternionStamped()
        att.header.stamp, att.header.frame_id = stamp, p['world_frame_id']
        att.quaternion.x, att.quaternion.y, att.quaternion.z, att.quaternion.w = map(
            float, s.quaternion_enu_flu
        )
        self.attitude_pub.publish(att)
        if s.label != self._label:
            self._label = s.label
            label = ManeuverLabel(label=s.label)
            label.header.stamp, label.header.frame_id = stamp, p['body_frame_id']
            self.maneuver_pub.publish(label)
            self.get_logger().info(f't = {s.t_s:.2f} s: {s.label}')
        while self._faults and self._faults[0].t_s <= s.t_s + 1e-9:
            self._inject(self._faults.pop(0), s.t_s)
        self.published += 1

    def _inject(self, event, t_s: float) -> None:
        """Send a fault event to the node's ~/set_faults (asynchronous; the answer is logged)."""
        import yaml

        name = event.label or event.fault.get('type', 'fault')
        if self.fault_client is None:
            return
        if not self.fault_client.service_is_ready():
            self.get_logger().error(
                f't = {t_s:.2f} s: fault {name} not injected: no {self.p["fault_service"]} service'
            )
            return
        from rotor_vib_msgs.srv import SetFaults

        request = SetFaults.Request(mode='add', faults_yaml=yaml.safe_dump([event.fault]))
        future = self.fault_client.call_async(request)

        def answered(f) -> None:
            r = f.result()
            if r is not None and r.success:
                self.faults_injected.append(name)
                self.get_logger().info(f't = {t_s:.2f} s: fault injected: {name} ({r.message})')
            else:
                why = r.message if r is not None else 'no answer'
                self.get_logger().error(f't = {t_s:.2f} s: fault {name} refused: {why}')

        future.add_done_callback(answered)


def _finish(node: FlightSimBridge, code: int) -> int:
    # a last health report; it, the last /clock and the maneuver label are reliable: delivered
    # before the process exits
    if rclpy.ok():
        node.diagnostics.final([p for p in (node.maneuver_pub, node.clock_pub) if p is not None])
    return code or node.exit_code


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run rotor_vib_node flight_sim_bridge``.

    Returns the process exit code.
    """
    from .runner import run

    return run(NODE_NAME, FlightSimBridge, _finish, args)


if __name__ == '__main__':
    sys.exit(main())
