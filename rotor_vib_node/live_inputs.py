"""The latest flight-simulator inputs, validated, with the staleness policy (no ROS here).

Policy (documented in doc/node.md):

* Between messages the node holds the latest value (zero-order hold); the spool speed goes from
  where the simulation stands to the latest value evenly across the next tick (:class:`TickRamp`),
  so a step in the commanded speed becomes a ramp over one publish period.
* A value that is not finite, a negative spool speed, or one above ``MAX_SPEED_FACTOR`` x the rated
  speed is rejected (the previous value is kept) and counted; so is a message stamped before the
  previous one (out of order) while that stream is live; once a stream has gone stale the order
  check starts afresh, so a flight simulator that is restarted (its stamps start again from zero)
  is followed again. Stamps are otherwise not used for timing: a message from the future takes
  effect on arrival.
* Inputs older than ``stale_timeout_s`` (node clock), or inputs that have not arrived for
  ``max(stale_timeout_s, WALL_STALE_MIN_S)`` of wall time (:meth:`LiveInputs.silent`: a simulator
  driving ``/clock`` has stopped, so the node clock stopped too), are stale: the spool speed is
  held, the body rates go to zero and the flight velocity is held (a stale twist must not keep the
  aircraft turning), and the status says so. Body angular accelerations are not estimated from the
  twist messages.
* Flight loads from an inertial unit (``aircraft/accel``, geometry_msgs/AccelStamped, REP-103 body
  frame at the CG): ``linear`` is the specific force in m/s^2 (what an accelerometer at the CG
  reads: +9.81 up in level flight), ``angular`` the body angular acceleration in rad/s^2. While it
  is fresh, the maneuver loads come from it and the body rates
  (:meth:`~rotor_vib_node.model.maneuver.ManeuverState.from_specific_force`: gravity, thrust, drag,
  the load factor pulled and the Euler terms of a roll onset, all in the measurement); the
  transport from the CG to the engine is the maneuver model's (``engine_position_m``). Without the
  topic, or when it is stale, the twist-derived loads apply as before. Rejected: non-finite fields,
  ``|linear| > MAX_SPECIFIC_FORCE_M_S2`` or ``|angular| > MAX_ANGULAR_ACCEL_RAD_S2``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math

import numpy as np

from .model.maneuver import GRAVITY_M_S2, ManeuverState
from .solver.newmark import Inputs

MAX_SPEED_FACTOR = 1.5
MAX_SPECIFIC_FORCE_M_S2 = 30 * GRAVITY_M_S2  # far beyond any airframe's load factor
MAX_ANGULAR_ACCEL_RAD_S2 = 100.0
WALL_STALE_MIN_S = (
    1.0  # inputs silent this long in wall time are stale even if the node clock stopped
)


@dataclass
class InputEvents:
    """Counts of what the input policy did with the messages it was given."""

    rejected: int = 0
    out_of_order: int = 0
    last_problem: str = ''


@dataclass
class LiveInputs:
    """The node's latest inputs and the policy for stale, bad and out-of-order ones."""

    rated_speed_rad_s: float
    stale_timeout_s: float
    speed_rad_s: float = 0.0
    omega_body: np.ndarray = field(default_factory=lambda: np.zeros(3))
    velocity_body: np.ndarray = field(default_factory=lambda: np.zeros(3))
    gravity: bool = False
    speed_time_s: float | None = None  # arrival time (node clock) of the latest accepted message
    twist_time_s: float | None = None
    speed_stamp_s: float | None = None  # header stamp of the latest accepted message (order check)
    twist_stamp_s: float | None = None
    specific_force_body: np.ndarray = field(
        default_factory=lambda: np.zeros(3)
    )  # m/s^2, REP-103 at the CG
    omega_dot_body: np.ndarray = field(default_factory=lambda: np.zeros(3))  # rad/s^2
    accel_time_s: float | None = (
        None  # arrival of the latest accepted aircraft/accel (None: never)
    )
    accel_stamp_s: float | None = None
    accel_enabled: bool = (
        True  # False: the measured loads are ignored (the paper's maneuver model)
    )
    arrival_wall_s: dict = field(
        default_factory=lambda: {'twist': None, 'speed': None}
    )  # any message, accepted or not
    events: InputEvents = field(default_factory=InputEvents)

    def _reject(self, why: str) -> str:
        self.events.rejected += 1
        self.events.last_problem = why
        return why

    @staticmethod
    def _out_of_order(stamp_s: float | None, last_stamp_s: float | None, stale: bool) -> bool:
        """Stamped before the previous message of a stream that is still live.

        After a stale gap the order check starts afresh: a restarted simulator's stamps begin
        again.
        """
        return (
            stamp_s is not None
            and last_stamp_s is not None
            and stamp_s < last_stamp_s
            and not stale
        )

    def _late(self, stream: str) -> str:
        self.events.out_of_order += 1
        self.events.last_problem = f'{stream} message out of order (ignored)'
        return self.events.last_problem

    def set_speed(
        self,
        speed_rad_s: float,
        now_s: float,
        stamp_s: float | None = None,
        wall_s: float | None = None,
    ) -> str | None:
        """Accept a spool speed (rad/s); returns the reason if rejected.

        It arrived at ``now_s`` (node clock) and ``wall_s`` (monotonic wall time).
        """
        self.arrival_wall_s['speed'] = wall_s
        if not math.isfinite(speed_rad_s):
            return self._reject(f'spool speed {speed_rad_s!r} is not finite')
        if speed_rad_s < 0.0:
            return self._reject(f'negative spool speed {speed_rad_s:.1f} rad/s')
        if speed_rad_s > MAX_SPEED_FACTOR * self.rated_speed_rad_s:
            return self._reject(
                f'spool speed {speed_rad_s:.1f} rad/s above {MAX_SPEED_FACTOR} x rated'
            )
        if self._out_of_order(stamp_s, self.speed_stamp_s, self.speed_stale(now_s)):
            return self._late('spool speed')
        self.speed_rad_s = float(speed_rad_s)
        self.speed_time_s = now_s
        self.speed_stamp_s = stamp_s
        return None

    def set_twist(
        self,
        omega_body,
        velocity_body,
        now_s: float,
        stamp_s: float | None = None,
        wall_s: float | None = None,
    ) -> str | None:
        """Accept body rates (rad/s) and velocity (m/s), REP-103 body frame.

        Returns the reason if rejected.
        """
        self.arrival_wall_s['twist'] = wall_s
        w = np.asarray(omega_body, dtype=float)
        v = np.asarray(velocity_body, dtype=float)
        if not (np.all(np.isfinite(w)) and np.all(np.isfinite(v))):
            return self._reject('twist has a non-finite field')
        if np.max(np.abs(w)) > 20.0 or np.max(np.abs(v)) > 1000.0:
            return self._reject('twist out of range (|rate| > 20 rad/s or |velocity| > 1000 m/s)')
        if self._out_of_order(stamp_s, self.twist_stamp_s, self.twist_stale(now_s)):
            return self._late('twist')
        self.omega_body = w
        self.velocity_body = v
        self.twist_time_s = now_s
        self.twist_stamp_s = stamp_s
        return None

    def set_accel(
        self, specific_force_body, omega_dot_body, now_s: float, stamp_s: float | None = None
    ) -> str | None:
        """Accept the specific force (m/s^2) and body angular acceleration (rad/s^2) at the CG.

        REP-103 body frame (aircraft/accel); returns the reason if rejected. An optional input: it
        does not count toward staleness of the required inputs (:meth:`silent`).
        """
        f = np.asarray(specific_force_body, dtype=float)
        a = np.asarray(omega_dot_body, dtype=float)
        if not (np.all(np.isfinite(f)) and np.all(np.isfinite(a))):
            return self._reject('accel has a non-finite field')
        if (
            np.linalg.norm(f) > MAX_SPECIFIC_FORCE_M_S2
            or np.linalg.norm(a) > MAX_ANGULAR_ACCEL_RAD_S2
        ):
            return self._reject(
                f'accel out of range (|linear| > {MAX_SPECIFIC_FORCE_M_S2:.0f} m/s^2 or '
                f'|angular| > {MAX_ANGULAR_ACCEL_RAD_S2:g} rad/s^2)'
            )
        if self._out_of_order(stamp_s, self.accel_stamp_s, self.accel_stale(now_s)):
            return self._late('accel')
        self.specific_force_body, self.omega_dot_body = f, a
        self.accel_time_s, self.accel_stamp_s = now_s, stamp_s
        return None

    def forget_times(self) -> None:
        """Forget arrival times and stamps (the node's clock jumped back).

        The held values stay, and the inputs count as stale until new messages arrive.
        """
        self.speed_time_s = self.twist_time_s = self.speed_stamp_s = self.twist_stamp_s = None
        self.accel_time_s = self.accel_stamp_s = None

    def _stale(self, arrival_s: float | None, now_s: float) -> bool:
        # older than the timeout, or from "the future" of a clock that has since jumped back
        return arrival_s is None or not (-1e-6 <= now_s - arrival_s <= self.stale_timeout_s)

    def silent_limit_s(self) -> float:
        """Return how long an input may stay silent in wall time before it is stale (s)."""
        return max(self.stale_timeout_s, WALL_STALE_MIN_S)

    def silent(self, wall_now_s: float) -> list[str]:
        """Return the inputs ("twist", "speed") silent for :meth:`silent_limit_s` of wall time."""
        limit = self.silent_limit_s()
        return [k for k, t in self.arrival_wall_s.items() if t is None or wall_now_s - t > limit]

    def twist_stale(self, now_s: float) -> bool:
        """Return True if the twist is older than the stale timeout at ``now_s``."""
        return self._stale(self.twist_time_s, now_s)

    def speed_stale(self, now_s: float) -> bool:
        """Return True if the spool speed is older than the stale timeout at ``now_s``."""
        return self._stale(self.speed_time_s, now_s)

    def accel_stale(self, now_s: float) -> bool:
        """Return True if the measured loads are older than the stale timeout at ``now_s``."""
        return self._stale(self.accel_time_s, now_s)

    def loads_source(self, now_s: float) -> str:
        """Where the maneuver loads come from now.

        "accel" (the measured specific force) or "twist".
        """
        return 'accel' if self.accel_enabled and not self.accel_stale(now_s) else 'twist'

    def at(self, now_s: float) -> Inputs:
        """Return the inputs the engine uses now, after the staleness policy."""
        omega = np.zeros(3) if self.twist_stale(now_s) else self.omega_body
        if self.loads_source(now_s) == 'accel':
            m = ManeuverState.from_specific_force(
                omega, self.omega_dot_body, self.specific_force_body
            )
        else:
            gravity = np.array([0.0, 0.0, -GRAVITY_M_S2]) if self.gravity else np.zeros(3)
            m = ManeuverState.from_body(omega, self.velocity_body, gravity_body=gravity)
        return Inputs(self.speed_rad_s, 0.0, m)


@dataclass
class TickRamp:
    """The spool speed across one tick of the node: a ramp, not a step at the tick's start.

    The node steps the simulation once per ``publish_period_s`` (a tick) from where it stands
    (``t_start_s``, ``start_speed_rad_s``) to the tick's due time (``t_end_s``, simulated s), and
    the executor delivers the messages between ticks. Held for the whole tick and ramped by the
    engine across its first 1 ms frame, a new speed made the spool a staircase with one step a
    tick (a 20 ms tick, a 100 Hz simulator: 20-45 ms plateaus joined by 1 ms ramps, the angular
    acceleration 20-40x the flight's in bursts, and order tracks whose sweeps broke at the
    plateaus). :meth:`inputs` spreads the change over the tick instead: the speed is continuous
    and piecewise linear, one segment a tick, and reaches the latest accepted value at the tick's
    end (about one publish period after it arrived, as before the simulation saw it at the tick's
    start but only its first frame reached it).
    """

    start_speed_rad_s: float | None = None  # None: no tick begun (inputs pass through)
    t_start_s: float = 0.0
    t_end_s: float = 0.0

    def begin(self, speed_rad_s: float, t_start_s: float, t_end_s: float) -> None:
        """Start a tick: the simulation stands at ``t_start_s`` and ``speed_rad_s``."""
        self.start_speed_rad_s = float(speed_rad_s)
        self.t_start_s, self.t_end_s = float(t_start_s), float(t_end_s)

    def inputs(self, latest: Inputs, t_s: float) -> Inputs:
        """Return ``latest`` with the speed on the tick's ramp at simulated time ``t_s``.

        Outside the tick (or before any) the latest speed itself.
        """
        s0, span = self.start_speed_rad_s, self.t_end_s - self.t_start_s
        if s0 is None or span <= 0.0 or t_s >= self.t_end_s:
            return latest
        x = max(0.0, (t_s - self.t_start_s) / span)
        return Inputs(s0 + (latest.speed_rad_s - s0) * x, latest.accel_rad_s2, latest.maneuver)
