"""The ``rotor_vib_node`` executable.

Flight-simulator inputs in, real-time-paced simulation, streams out.

Started by ``ros2 run rotor_vib_node rotor_vib_node --ros-args --params-file <file>``. The node is
a thin adapter: the physics is :class:`~rotor_vib_node.solver.simulation.Simulation` with the
real-time engine (reduced model, compiled kernel); the input policy is
:mod:`rotor_vib_node.live_inputs`; messages come from :mod:`rotor_vib_node.formats.conversions`.

Pacing. A timer every ``publish_period_s`` (ROS clock: wall time, or ``/clock`` with use_sim_time)
integrates exactly the simulated time that has elapsed since the last tick, in fixed internal
steps, and publishes the completed output samples as one BearingDisplacement and one DiskOrbit
batch. If the computation falls behind, the backlog is caught up over the next ticks, at most three
periods' worth per tick (steps computed more than a period after their due tick are late, counted
in RotorStatus.late_steps: ``status.late_step_count``; timer jitter is not); a backlog beyond
``MAX_CATCHUP_S`` (0.5 s) is skipped: the state is carried over, the output stream restarts with
a jump in ``first_sample_index``, and the skipped steps are counted in RotorStatus.dropped_steps.
The executor is never blocked for long. A clock that jumps backwards (a simulator restarted or
rewound) resets the state, says so, and counts it in RotorStatus.state_resets and starts the
inputs afresh.

Start-up. The node joins the graph, answers its parameter services and publishes its status at
once; its simulation is prepared in a thread meanwhile (:mod:`rotor_vib_node.solver.preparation`:
the Jacobians, and the compiled kernel, loaded from numba's cache in about a second or, on the
first start after an install, compiled in tens of seconds). Until then RotorStatus.message and
``/diagnostics`` (WARN) say "preparing: ..., ~N s left"; then the step timer, ``~/set_faults`` and
the input subscriptions start. SIGINT and SIGTERM are honoured at any moment of it.

Status comes on the steady clock at ``status_rate_hz``, also when a simulator that drives
``/clock`` (use_sim_time) stops: inputs stale by ROS time or silent in wall time
(:mod:`rotor_vib_node.live_inputs`) are reported (RotorStatus.inputs_stale and its message).

Parameters (:mod:`rotor_vib_node.params`) are validated at start-up (exit code 2 and one line
naming the parameter). At run time ``stale_timeout_s``, ``maneuver_model`` and
``output_sample_rate_hz`` can be changed through the parameter service (the last two restart the
streams); other changes are rejected with a reason. SIGINT and SIGTERM end the node with exit code
0 after a last status.

Faults (doc/faults.md): set at start-up by ``faults_file`` / ``faults_yaml`` and at run time by
the ``~/set_faults`` service (rotor_vib_msgs/srv/SetFaults: replace, add, remove, clear; rubs and
cracks where ``rub_stations`` / ``crack_stations`` or the start-up faults prepared them; a bad
request is refused naming the field and the faults stay as they were). Their ground truth goes to
``rotor/fault_state`` (reliable, transient local) on every change, at each onset and at the status
rate. Fault times are simulated time since the node started (kept across a state reset).
"""

from __future__ import annotations

import gc
import sys
import time

from geometry_msgs.msg import AccelStamped, TwistStamped
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
from rotor_vib_msgs.msg import (
    BearingDisplacement,
    DiskOrbit,
    FaultState,
    RotorStatus,
    SensorBatch,
)
from rotor_vib_msgs.srv import SetFaults
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, String

from . import STARTED_LOG
from .diagnostics import DiagnosticsPublisher, node_health, WARN
from ..errors import RotorVibError
from ..formats import conversions as conv
from ..live_inputs import LiveInputs, TickRamp
from ..node_setup import node_setup, node_simulation
from ..params import DEFAULTS, NodeParams, validate_node_params
from ..solver.preparation import Preparation
from ..status import late_step_count, StatusPeriod
from ..units import RAD_S_PER_RPM

NODE_NAME = 'rotor_vib_node'
RUNTIME_PARAMETERS = {'stale_timeout_s', 'maneuver_model', 'output_sample_rate_hz'}
OUTPUT_QOS = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
# ground truth: reliable and latched (a recorder or monitor that joins late gets the current state)
FAULT_QOS = QoSProfile(
    depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
)
SET_FAULTS_MODES = ('replace', 'add', 'remove', 'clear')
PREPARATION_POLL_S = 0.1  # how often the node looks whether its simulation is prepared
MAX_CATCHUP_S = 0.5  # backlog computed late (caught up at RTF ~2 in ~0.4 s); beyond it, skipped


def spool_speed_rad_s(value: float, unit: str, rated_speed_rad_s: float) -> float:
    """Return a spool-speed reading in ``unit`` converted to rad/s.

    ``unit``: rpm, rad_s or percent of rated.
    """
    if unit == 'rpm':
        return value * RAD_S_PER_RPM
    if unit == 'rad_s':
        return value
    if unit == 'percent':
        return value / 100.0 * rated_speed_rad_s
    raise ValueError(f'unknown spool speed unit {unit!r}')


class RotorVibNode(Node):
    """Reads parameters and inputs; steps the rotor in real time.

    Publishes its streams and status.
    """

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        for name, default in DEFAULTS.items():
            # dynamic typing: a params file may write 25000 for 25000.0; validate_node_params
            # checks types.
            self.declare_parameter(name, default, ParameterDescriptor(dynamic_typing=True))
        raw = {name: self.get_parameter(name).value for name in DEFAULTS}
        self.params: NodeParams = validate_node_params(raw)
        p = self.params
        self.setup = node_setup(p)  # the rotor, sensors and start-up faults (node_setup.py)
        self.model, self.sensors = self.setup.model, self.setup.sensors
        self.inputs = LiveInputs(
            p.rated_speed_rad_s,
            p.stale_timeout_s,
            speed_rad_s=spool_speed_rad_s(p.initial_speed_rpm, 'rpm', p.rated_speed_rad_s),
        )
        self._ramp = TickRamp()  # the speed across a tick (live_inputs.TickRamp)
        self.counters = {
            'late_steps': 0,
            'dropped_steps': 0,
            'state_resets': 0,
            'solver_failures': 0,
        }
        self.events: list[str] = []  # what happened since the last status (its message)
        from ..model.faults import parse_faults

        self._build_simulation(prepare=False)
        self.sim.faults = parse_faults(self.setup.fault_items, self.setup.fault_source,
                                       self.sim.system)
        self._origin = None  # ROS time (s) of simulated time 0
        self._last_now = None
        self._period = StatusPeriod(
            self.sim, time.monotonic()
        )  # what the next RotorStatus summarises

        self.bearing_pub = self.create_publisher(
            BearingDisplacement, 'rotor/bearing_displacement', OUTPUT_QOS
        )
        self.disk_pub = self.create_publisher(DiskOrbit, 'rotor/disk_orbit', OUTPUT_QOS)
        self.status_pub = self.create_publisher(RotorStatus, 'rotor/status', 10)
        self.fault_pub = self.create_publisher(FaultState, 'rotor/fault_state', FAULT_QOS)
        self.sensor_pub = None
        if self.sensors is not None:
            import yaml

            self.sensor_pub = self.create_publisher(SensorBatch, 'rotor/sensors', OUTPUT_QOS)
            # what the channels are (positions, sensitivities), once and latched: a recorder puts
            # it beside the samples
            self._sensor_config_pub = self.create_publisher(
                String, 'rotor/sensor_config', FAULT_QOS
            )
            self._sensor_config_pub.publish(
                String(data=yaml.safe_dump(self.sensors.config, sort_keys=False))
            )
        self._active_faults = self.sim.faults.active_names(0.0)
        self._publish_faults()
        # status on the steady clock: it keeps coming (and says the inputs are stale) when a
        # simulator that drives /clock stops
        self.status_timer = self.create_timer(
            1.0 / p.status_rate_hz,
            self._publish_status,
            clock=Clock(clock_type=ClockType.STEADY_TIME),
        )
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.input_counts = {p.twist_topic: 0, p.spool_speed_topic: 0}
        self._diag_mark = self._diagnostic_mark()
        self.diagnostics = DiagnosticsPublisher(self, self._health)
        # the Jacobians and the compiled kernel in a thread (solver/preparation.py): a first start
        # after an install compiles for tens of seconds, while the node answers and can be stopped;
        # stepping, ~/set_faults and the inputs start when it is done (_start_stepping)
        self.preparation = Preparation(self.sim, self._max_speed_rad_s())
        self._preparation_timer = self.create_timer(
            PREPARATION_POLL_S,
            self._check_preparation,
            clock=Clock(clock_type=ClockType.STEADY_TIME),
        )
        self.get_logger().info(self.preparation.describe())

    @property
    def ready(self) -> bool:
        """Return True once the simulation is prepared and stepping."""
        return self.preparation.done and self._preparation_timer is None

    def _check_preparation(self) -> None:
        prep = self.preparation
        if not prep.done:
            return
        self.destroy_timer(self._preparation_timer)
        self._preparation_timer = None
        if prep.error is not None:
            raise RotorVibError(f'preparing the simulation failed: {prep.error}')
        self._start_stepping()

    def _start_stepping(self) -> None:
        """Once prepared: the status period afresh, ~/set_faults, the step timer, the inputs."""
        p = self.params
        self._period = StatusPeriod(self.sim, time.monotonic())
        self.create_service(SetFaults, '~/set_faults', self._on_set_faults)
        self.step_timer = self.create_timer(p.publish_period_s, self._tick)
        gc.collect()
        # keep the start-up objects out of later collections (shorter pauses in the loop)
        gc.freeze()
        # the inputs last: a simulator that waits for its subscribers (flight_sim_bridge) starts
        # when the node is ready to step, not while it is still setting up (its clock would start
        # late)
        self.create_subscription(
            TwistStamped, p.twist_topic, self._on_twist, qos_profile_sensor_data
        )
        if p.accel_topic:  # measured flight loads (optional; see _build_simulation)
            self.create_subscription(
                AccelStamped, p.accel_topic, self._on_accel, qos_profile_sensor_data
            )
        if p.spool_speed_source == 'float64':
            self.create_subscription(
                Float64, p.spool_speed_topic, self._on_speed, qos_profile_sensor_data
            )
        else:
            self.create_subscription(
                JointState, p.spool_speed_topic, self._on_joint_state, qos_profile_sensor_data
            )
        self.get_logger().info(
            f'{STARTED_LOG}{self.model.definition.name} '
            f'({self.sim.engine.n} DOF reduced from {self.model.n_dof}), output '
            f'{p.output_sample_rate_hz:g} Hz in batches of {p.publish_period_s * 1e3:g} ms, '
            f'internal step {self.sim.h * 1e6:g} us; inputs {p.twist_topic} '
            f'and {p.spool_speed_topic} ({p.spool_speed_source}, {p.spool_speed_unit})'
            + (
                f'; flight loads from {p.accel_topic} when published'
                if self.inputs.accel_enabled
                else ''
            )
            + f' ({self.preparation.describe()})'
        )

    def _max_speed_rad_s(self) -> float:
        """Return the speed up to which the Jacobians are prepared (above rated and initial)."""
        return 1.1 * max(self.params.rated_speed_rad_s, self.inputs.speed_rad_s)

    # ------------------------------------------------------------------ simulation
    def _build_simulation(self, prepare: bool = True) -> None:
        p = self.params
        # the paper's printed equations take the twist only: measured loads with the consistent
        # model (maneuver_model can change at run time, which rebuilds the simulation here)
        self.inputs.accel_enabled = bool(p.accel_topic) and p.maneuver_model == 'consistent'
        faults = getattr(self, 'sim', None) and self.sim.faults
        self.sim = node_simulation(self.setup, p, self._engine_inputs)
        if prepare:
            # a rebuild at run time: the Jacobians up to above the rated speed now, so that the
            # first real frame does not pay for them (the kernel is compiled in this process)
            self.sim.prepare(self._max_speed_rad_s())
        if faults:  # a rebuild keeps the faults (their element indices do not change)
            self.sim.faults = faults

    def _engine_inputs(self, t_sim: float):
        return self._ramp.inputs(self.inputs.at(self._now_s()), t_sim)

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _event(self, text: str) -> None:
        if text not in self.events:
            self.events.append(text)

    def _reset(self, why: str, rebuild: bool = False) -> None:
        self.counters['state_resets'] += 1
        self._event(why)
        self.get_logger().warning(why)
        # the faults keep their state across the reset (onsets in the new simulated time)
        self.sim.faults = self.sim.faults.rebased(self.sim.state.t) if self.sim.faults else None
        if rebuild:
            self._build_simulation()
        else:
            self.sim.reset()
        self._origin = None
        self._ramp = TickRamp()
        self._period = StatusPeriod(self.sim, time.monotonic())

    def _tick(self) -> None:
        now = self._now_s()
        if self._last_now is not None and now < self._last_now - 1e-9:
            self.inputs.forget_times()
            self._reset(f'clock jumped back by {self._last_now - now:.3f} s: state reset')
        self._last_now = now
        if self._origin is None:
            self._origin = now
            return
        sim = self.sim
        backlog = (now - self._origin) - sim.state.t
        if backlog <= 0:
            return
        n = int(backlog / sim.h + 1e-9)
        max_n = int(MAX_CATCHUP_S / sim.h)
        period_n = max(1, int(round(self.params.publish_period_s / sim.h)))
        if n > max_n:
            skipped = sim.skip(n - max_n)
            self.counters['dropped_steps'] += skipped
            self._event(
                f'fell behind by {backlog:.3f} s: skipped {skipped * sim.h:.3f} s of simulation'
            )
            n = int(((now - self._origin) - sim.state.t) / sim.h + 1e-9)
        if n <= 0:
            return
        # catch up over several ticks: at most three periods' worth per tick, so that the
        # executor (inputs, parameters, status) is never held for long
        n = min(n, 3 * period_n)
        backlog = (now - self._origin) - sim.state.t
        self.counters['late_steps'] += late_step_count(
            backlog, n, sim.h, self.params.publish_period_s
        )
        self._ramp.begin(sim.state.speed_rad_s, sim.state.t, sim.state.t + n * sim.h)
        try:
            bb, db = sim.run_steps(n)
        except RotorVibError as err:
            self.counters['solver_failures'] += 1
            self._reset(f'solver failure ({err}): state reset')
            return
        if bb.n_samples == 0:
            return
        stamp_offset = self._origin
        bb.start_time_s += stamp_offset
        db.start_time_s += stamp_offset
        frame = self.params.rotor_frame_id
        self.bearing_pub.publish(conv.bearing_msg(bb, frame))
        self.disk_pub.publish(conv.disk_msg(db, frame))
        for sb in sim.take_sensor_batches():
            sb.start_time_s += stamp_offset
            self.sensor_pub.publish(conv.sensor_msg(sb, frame))
        self._period.add(bb)
        if self.sim.faults:
            active = self.sim.faults.active_names(sim.state.t)
            if active != self._active_faults:  # an onset passed: ground truth now
                self._active_faults = active
                self._publish_faults()

    # ------------------------------------------------------------------ faults
    def _sim_to_ros_s(self, t_sim: float) -> float:
        return t_sim + (self._origin if self._origin is not None else self._now_s())

    def _publish_faults(self) -> None:
        """Publish rotor/fault_state: every fault's ground truth now."""
        from ..model.faults import FaultSet

        sim = self.sim
        faults = sim.faults or FaultSet([])
        speed = sim.state.speed_rad_s
        truths = faults.truth(sim.state.t, speed, sim.system)
        stamp = self._sim_to_ros_s(sim.state.t)
        self.fault_pub.publish(
            conv.fault_state_msg(truths, speed, stamp, self.params.rotor_frame_id)
        )

    def _on_set_faults(self, request, response):
        """~/set_faults: replace, add, remove or clear faults; a bad request changes nothing."""
        from ..model.faults import FaultSet, fault_list_from_yaml, parse_faults

        sim = self.sim
        current = sim.faults or FaultSet([])
        mode = request.mode or 'replace'
        try:
            if mode not in SET_FAULTS_MODES:
                raise RotorVibError(
                    f'mode: expected one of {", ".join(SET_FAULTS_MODES)}, got {mode!r}'
                )
            if mode == 'clear':
                new = FaultSet([])
            elif mode == 'remove':
                unknown = sorted(set(request.names) - set(current.names()))
                if unknown:
                    raise RotorVibError(
                        f'names: no fault {", ".join(unknown)} (set: '
                        f'{", ".join(current.names()) or "none"})'
                    )
                new = current.without(request.names)
            else:
                items = fault_list_from_yaml(request.faults_yaml, 'request')
                for item in items:
                    # a fault without an onset starts now (simulated time)
                    if isinstance(item, dict) and 'onset_s' not in item:
                        item['onset_s'] = sim.state.t
                given = parse_faults(items, 'request', sim.system)
                new = given if mode == 'replace' else current.merged(given)
        except (RotorVibError, ValueError) as err:
            response.success = False
            response.message = f'faults unchanged: {err}'
            response.faults = current.names()
            self.get_logger().warning(response.message)
            return response
        sim.faults = new
        self._active_faults = new.active_names(sim.state.t)
        response.success = True
        response.message = f'{mode}: {len(new.faults)} fault(s) set'
        response.faults = new.names()
        self._event(f'faults {mode}: {", ".join(new.names()) or "none"}')
        self.get_logger().info(response.message + (f' ({", ".join(new.names())})' if new else ''))
        self._publish_faults()
        return response

    # ------------------------------------------------------------------ inputs
    def _note_problem(self, problem: str | None) -> None:
        if problem:
            self._event(problem)

    @staticmethod
    def _stamp_s(header) -> float:
        return header.stamp.sec + 1e-9 * header.stamp.nanosec

    def _on_twist(self, msg: TwistStamped) -> None:
        self.input_counts[self.params.twist_topic] += 1
        a, v = msg.twist.angular, msg.twist.linear
        self._note_problem(
            self.inputs.set_twist(
                (a.x, a.y, a.z),
                (v.x, v.y, v.z),
                self._now_s(),
                self._stamp_s(msg.header),
                time.monotonic(),
            )
        )

    def _on_accel(self, msg: AccelStamped) -> None:
        f, a = msg.accel.linear, msg.accel.angular
        self._note_problem(
            self.inputs.set_accel(
                (f.x, f.y, f.z), (a.x, a.y, a.z), self._now_s(), self._stamp_s(msg.header)
            )
        )

    def _on_speed(self, msg: Float64) -> None:
        p = self.params
        self.input_counts[p.spool_speed_topic] += 1
        self._note_problem(
            self.inputs.set_speed(
                spool_speed_rad_s(msg.data, p.spool_speed_unit, p.rated_speed_rad_s),
                self._now_s(),
                wall_s=time.monotonic(),
            )
        )

    def _on_joint_state(self, msg: JointState) -> None:
        self.input_counts[self.params.spool_speed_topic] += 1
        names = list(msg.name)
        if self.params.spool_joint_name in names:
            i = names.index(self.params.spool_joint_name)
            if i < len(msg.velocity):
                self._note_problem(
                    self.inputs.set_speed(
                        float(msg.velocity[i]),
                        self._now_s(),
                        self._stamp_s(msg.header),
                        time.monotonic(),
                    )
                )

    # ------------------------------------------------------------------ status
    def _ready_now(self) -> bool:
        """Return :attr:`ready`, starting to step first if the preparation has just finished.

        So that no status or diagnostic reports "prepared" of a node that does not step yet.
        """
        if not self.ready and self.preparation.done and self.preparation.error is None:
            self._check_preparation()  # (a failed preparation is raised by the poll's timer)
        return self.ready

    def _publish_status(self) -> None:
        ready = self._ready_now()
        now_wall = time.monotonic()
        silent = self.inputs.silent(now_wall)
        stale = self._inputs_stale(now_wall)
        events = list(self.events)
        if not ready:  # (the inputs are subscribed to once it is)
            events.insert(0, self.preparation.describe())
        elif stale:
            why = (
                f' (no {" or ".join(silent)} message for {self.inputs.silent_limit_s():g} s)'
                if silent
                else ''
            )
            events.append(f'inputs stale{why}: holding the spool speed, body rates zero')
        summary = self._period.close(self.sim, now_wall, self.counters, stale, '; '.join(events))
        status = conv.status_msg(summary, self._now_s(), self.params.rotor_frame_id)
        self.status_pub.publish(status)
        self.events = []
        if self.sim.faults:
            self._publish_faults()

    def _inputs_stale(self, now_wall: float) -> bool:
        now = self._now_s()
        return (
            self.inputs.twist_stale(now)
            or self.inputs.speed_stale(now)
            or bool(self.inputs.silent(now_wall))
        )

    # ------------------------------------------------------------------ diagnostics
    def _diagnostic_mark(self) -> dict:
        return {
            'ros': self._now_s(),
            'wall': time.monotonic(),
            'sim_t': self.sim.state.t,
            'counters': dict(self.counters),
            'inputs': dict(self.input_counts),
        }

    def _health(self) -> dict:
        """/diagnostics: this node's health over the period since the last call.

        Levels and thresholds: ``ros/diagnostics.py``.
        """
        last, mark = self._diag_mark, self._diagnostic_mark()
        self._diag_mark = mark
        dt_ros, dt_wall = mark['ros'] - last['ros'], max(mark['wall'] - last['wall'], 1e-9)
        pace = (
            (mark['sim_t'] - last['sim_t']) / dt_ros
            if self._origin is not None and dt_ros > 0
            else None
        )
        if pace is not None and pace < 0:
            pace = None  # the state was reset in the period
        delta = {k: v - last['counters'].get(k, 0) for k, v in mark['counters'].items()}
        rates = {t: (n - last['inputs'].get(t, 0)) / dt_wall for t, n in mark['inputs'].items()}
        backlog = (
            max(0.0, (mark['ros'] - self._origin) - mark['sim_t'])
            if self._origin is not None
            else 0.0
        )
        health = node_health(
            pace,
            backlog,
            self.params.publish_period_s,
            delta['late_steps'],
            delta['dropped_steps'],
            delta['solver_failures'],
            self._inputs_stale(mark['wall']),
            rates,
            dict(self.counters),
        )
        health.values['maneuver loads from'] = self.inputs.loads_source(mark['ros'])
        if not self._ready_now():
            health.flag(WARN, self.preparation.describe())
        return {f'{NODE_NAME}: simulation': health}

    # ------------------------------------------------------------------ parameters at run time
    def _on_set_parameters(self, parameters) -> SetParametersResult:
        changes = {p.name: p.value for p in parameters}
        fixed = sorted(set(changes) - RUNTIME_PARAMETERS)
        if fixed:
            return SetParametersResult(
                successful=False,
                reason=f'{", ".join(fixed)} can only be set at start-up '
                f'(run-time: {", ".join(sorted(RUNTIME_PARAMETERS))})',
            )
        merged = {**{f: getattr(self.params, f) for f in DEFAULTS}, **changes}
        try:
            new = validate_node_params(merged)
        except RotorVibError as err:
            return SetParametersResult(successful=False, reason=str(err))
        restart = (
            new.maneuver_model != self.params.maneuver_model
            or new.output_sample_rate_hz != self.params.output_sample_rate_hz
        )
        if new.output_sample_rate_hz * new.publish_period_s < 1.0:
            return SetParametersResult(
                successful=False, reason='a batch must hold at least one sample'
            )
        if restart and not self.ready:
            return SetParametersResult(
                successful=False,
                reason=f'the simulation is not ready yet ({self.preparation.describe()}); '
                'try again when rotor/status no longer says "preparing"',
            )
        if restart and self.sensors is not None:
            from ..solver.engines import resolve_engine
            from ..solver.simulation import sensor_steps

            try:  # the sensors' internal step must fit the new rate (else the rebuild would fail)
                sensor_steps(self.sensors, new.output_sample_rate_hz, new.internal_step_s,
                             resolve_engine(new.engine, self.sensors))
            except ValueError as err:
                return SetParametersResult(successful=False, reason=str(err))
        self.params = new
        self.inputs.stale_timeout_s = new.stale_timeout_s
        if restart:
            self._reset(
                f'parameters changed ({", ".join(sorted(changes))}): streams restarted',
                rebuild=True,
            )
        return SetParametersResult(successful=True)


def _finish(node: RotorVibNode, code: int) -> int:
    if rclpy.ok():
        # a last status and health report with the final counters; the streams are reliable: what
        # was published reaches the recorder before the process exits
        node._publish_status()
        node.diagnostics.final((node.bearing_pub, node.disk_pub, node.status_pub, node.fault_pub))
    return code


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run rotor_vib_node rotor_vib_node``; returns the process exit code."""
    from .runner import run

    return run(NODE_NAME, RotorVibNode, _finish, args)


if __name__ == '__main__':
    sys.exit(main())
