"""What RotorStatus says, computed in one place for the live node and the offline ``simulate``.

:class:`StatusPeriod` collects one status period (the output batches published in it, the solver's
counters at its start) and :meth:`StatusPeriod.close` turns it into a :class:`StatusSummary`, the
plain data of one ``rotor_vib_msgs/RotorStatus``
(:func:`rotor_vib_node.formats.conversions.status_msg`). The meaning of every field is the
message's (``msg_defs/msg/RotorStatus.msg``): speed and simulated time of the state, real-time
factor and Newton iterations over the period, counters since the start.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math

import numpy as np

from .batches import BearingBatch


def late_step_count(backlog_s: float, n_steps: int, h_s: float, period_s: float) -> int:
    """Return how many of a tick's ``n_steps`` are late (RotorStatus.late_steps).

    The tick computes the oldest ``n_steps`` of a backlog of ``backlog_s`` (wall or ROS time
    ahead of the simulation): step i (1 .. n) has simulated time ``backlog_s - i h`` before now.
    A step is due at the tick after its time (at most one publish period later); it is late when
    it is computed more than one further period after that, i.e. more than ``2 period_s`` after
    its time. Ordinary timer jitter (a tick up to a period late) counts nothing; a backlog
    computed over several ticks is counted once, by the tick that computes each step.
    """
    first_on_time = math.ceil((backlog_s - 2.0 * period_s) / h_s - 1e-9)  # i < this: late
    return max(0, min(int(n_steps), first_on_time - 1))


def bearing_summary(batches: list[BearingBatch]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per bearing over the batches.

    RMS radial journal displacement (m), and the amplitude (m) and phase (rad) of the
    once-per-revolution component of journal x relative to the shaft angle, ``x ~ A cos(psi +
    phase)``, by projection on ``exp(-i psi)`` (exact for whole revolutions).
    """
    if not batches:
        return np.zeros(0), np.zeros(0), np.zeros(0)
    journal = np.concatenate([b.journal_xy_m for b in batches])  # (n, nb, 2)
    psi = np.concatenate([b.shaft_angle_rad for b in batches])
    radial = np.hypot(journal[:, :, 0], journal[:, :, 1])
    rms = np.sqrt(np.mean(radial**2, axis=0))
    x = journal[:, :, 0] - journal[:, :, 0].mean(axis=0)
    c = 2.0 * np.mean(x * np.exp(-1j * psi)[:, None], axis=0)
    return rms, np.abs(c), np.angle(c)


@dataclass
class StatusSummary:
    """The fields of one RotorStatus, SI units (the message adds the rpm and the header)."""

    spool_speed_rad_s: float
    simulated_time_s: float
    real_time_factor: float
    steps_total: int
    newton_iterations_max: int
    newton_iterations_mean: float
    solver_failures: int
    late_steps: int = 0
    dropped_steps: int = 0
    state_resets: int = 0
    inputs_stale: bool = False
    message: str = ''
    bearing_names: list[str] = field(default_factory=list)
    bearing_rms_m: np.ndarray = field(default_factory=lambda: np.zeros(0))
    once_per_rev_amplitude_m: np.ndarray = field(default_factory=lambda: np.zeros(0))
    once_per_rev_phase_rad: np.ndarray = field(default_factory=lambda: np.zeros(0))


class StatusPeriod:
    """One status period of a :class:`~rotor_vib_node.solver.simulation.Simulation`.

    See the module docstring.

    ``wall_s``: a monotonic clock reading (the real-time factor is simulated seconds per such
    second).
    """

    def __init__(self, sim, wall_s: float):
        self.batches: list[BearingBatch] = []
        self._start(sim, wall_s)

    def _start(self, sim, wall_s: float) -> None:
        self.batches = []
        self._wall = wall_s
        self._sim_t = sim.state.t
        self._iterations = sim.iterations
        self._steps = sim.state.steps
        sim.period_max_iterations()  # the period's maximum starts now

    def add(self, batch: BearingBatch) -> None:
        """Return a bearing batch output in this period.

        For the bearings' RMS and once-per-rev.
        """
        if batch.n_samples:
            self.batches.append(batch)

    def close(
        self,
        sim,
        wall_s: float,
        counters: dict | None = None,
        inputs_stale: bool = False,
        message: str = '',
    ) -> StatusSummary:
        """Return the period's summary; a new period starts.

        ``counters`` (the node's): ``solver_failures``, ``late_steps``, ``dropped_steps``,
        ``state_resets`` since the start (default: the state's failures and zeros: an offline run
        is never late).
        """
        st = sim.state
        counters = counters or {}
        steps = st.steps - self._steps
        rms, amp, phase = bearing_summary(self.batches)
        out = StatusSummary(
            spool_speed_rad_s=float(st.speed_rad_s),
            simulated_time_s=float(st.t),
            real_time_factor=float((st.t - self._sim_t) / max(wall_s - self._wall, 1e-9)),
            steps_total=int(st.steps),
            newton_iterations_max=int(sim.period_max_iterations()),
            newton_iterations_mean=float((sim.iterations - self._iterations) / steps)
            if steps > 0
            else 0.0,
            solver_failures=int(counters.get('solver_failures', st.failures)),
            late_steps=int(counters.get('late_steps', 0)),
            dropped_steps=int(counters.get('dropped_steps', 0)),
            state_resets=int(counters.get('state_resets', 0)),
            inputs_stale=bool(inputs_stale),
            message=message,
            bearing_names=list(sim.layout.bearing_names),
            bearing_rms_m=rms,
            once_per_rev_amplitude_m=amp,
            once_per_rev_phase_rad=phase,
        )
        self._start(sim, wall_s)
        return out
