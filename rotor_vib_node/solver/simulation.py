"""A running simulation: solver + state + decimation into output batches.

Shared by the offline ``simulate`` command and the live node, so both produce the same streams.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import math
from typing import Callable, Iterator

import numpy as np

from .engines import make_stepper, resolve_engine
from .modal import MODAL_SENSOR_STEP_S
from .newmark import InputFn, RotorState
from .reduced import sensor_band_cutoff_hz
from .stepper import engine_options, EngineOptions, Stepper
from ..batches import BearingBatch, DiskBatch
from ..model.assembly import NODE_DOF, RotorModel
from ..sampling import Decimator, internal_step


@dataclass
class OutputLayout:
    """Which state entries go into which output channel (filtered channels in this order)."""

    bearing_names: list[str]
    disk_names: list[str]
    disk_nodes: list[int]
    journal_dofs: np.ndarray  # (n_bearings, 2)
    ring_dofs: np.ndarray  # (n_bearings, 2)
    disk_dofs: np.ndarray  # (n_disks, 2)

    @property
    def index(self) -> np.ndarray:
        """State indices of the displacement channels: journals, rings, disks (x, y each)."""
        return np.concatenate(
            [self.journal_dofs.ravel(), self.ring_dofs.ravel(), self.disk_dofs.ravel()]
        )

    @property
    def n_filtered(self) -> int:
        """Return the number of filtered channels (displacements and the speed)."""
        return len(self.index) + 1  # + spool speed

    @staticmethod
    def of(model: RotorModel) -> 'OutputLayout':
        """Return the output layout of a model: bearings' journals and rings, then disks."""
        d = model.definition
        disk_dofs = np.array(
            [[NODE_DOF * n, NODE_DOF * n + 1] for n in model.disk_nodes], dtype=int
        ).reshape(-1, 2)
        return OutputLayout(
            [s.name for s in d.supports],
            [x.name for x in d.disks],
            list(model.disk_nodes),
            model.journal_dofs.reshape(-1, 2),
            model.ring_dofs.reshape(-1, 2),
            disk_dofs,
        )


FRAME_S = (
    1e-3  # the compiled engines hold the maneuver and interpolate the speed over frames this long
)


class Simulation:
    """Steps the rotor in fixed internal steps and yields anti-aliased output batches.

    ``engine``: "reduced" (Craig-Bampton model, compiled kernel: the real-time engine, default),
    "full" (full-order model, compiled kernel) or "reference" (full-order, :class:`NewmarkSolver`
    step by step, inputs evaluated at every step: the validated reference the others are tested
    against); all three behind the interface of :mod:`.stepper`, advanced in frames of ``FRAME_S``.
    """

    def __init__(
        self,
        model: RotorModel,
        inputs: InputFn,
        output_rate_hz: float,
        requested_step_s: float,
        options: EngineOptions | None = None,
        engine: str = 'reduced',
        t0: float = 0.0,
        faults=None,
        sensors=None,
        **fields_,
    ):
        """Build the simulation of ``model`` driven by ``inputs``.

        ``options``: :class:`~rotor_vib_node.solver.stepper.EngineOptions` of the engine (or its
        fields as keywords; its ``output_index`` is this simulation's: the layout's channels and
        the sensors'; with sensors and no ``cutoff_hz``, the reduced model keeps their band:
        ``reduced.sensor_band_cutoff_hz``); ``faults``: a ``model.faults.FaultSet`` applied frame
        by frame; ``sensors``: a ``sensors.SensorSet`` whose stream runs beside the others.
        """
        self.model = model
        engine = resolve_engine(engine, sensors)
        self.engine_kind = engine
        self.inputs = inputs
        self.sensors = sensors
        if sensors is None:
            self.h, self.factor = internal_step(output_rate_hz, requested_step_s)
        else:
            self.h, self.sensor_factor, self.factor = sensor_steps(
                sensors, output_rate_hz, requested_step_s, engine)
            sensors.check_step(self.h, 'sensors')
        self.output_rate_hz = output_rate_hz
        self.layout = OutputLayout.of(model)
        n_dof = model.n_dof
        s_disp = [] if sensors is None else sensors.displacement_dofs(model)
        s_acc = [] if sensors is None else sensors.acceleration_dofs(model)
        self._n_sensor = (len(s_disp), len(s_acc))
        s_disp, s_acc = np.asarray(s_disp, dtype=int), n_dof + np.asarray(s_acc, dtype=int)
        output_index = np.concatenate([self.layout.index, s_disp, s_acc]).astype(int)
        options = engine_options(options, **fields_)
        if options.cutoff_hz is None and sensors is not None:  # the reduction keeps their band
            options = engine_options(options, cutoff_hz=sensor_band_cutoff_hz(sensors.rate_hz))
        self.engine: Stepper = make_stepper(engine, model, self.h, options,
                                            output_index=output_index)
        self.system = self.engine.system
        self.faults = faults  # a model.faults.FaultSet (or None), applied frame by frame
        self._faulted = False  # the engine holds a fault frame (to undo when the faults go)
        self._period_max_iterations = 0
        self.reset(t0)

    def reset(self, t0: float = 0.0) -> None:
        """Start again from rest at ``t0`` with output index 0, keeping the prepared engine."""
        self.state: RotorState = self.engine.initial_state(self.inputs(t0), t0)
        self.decimator = Decimator(self.factor, self.layout.n_filtered, 1)
        self.t0 = t0  # time of output index `index_offset` (the current stream's origin)
        self.t_origin = t0  # time of output index 0
        self.index_offset = (
            0  # output index of the current stream's first sample (jumps after a skip)
        )
        self._fresh = True  # the next push starts a stream with the current state as its sample 0
        self._stream_steps = 0  # internal steps pushed into the current stream
        self.sensor_stream = None
        if self.sensors is not None:
            from ..sensors import SensorStream

            self.sensor_stream = SensorStream(
                self.sensors, self.model, self.h, self.sensor_factor, t0
            )
        self.sensor_batches = []  # SensorBatches completed so far (take_sensor_batches)

    def skip(self, n_steps: int) -> int:
        """Advance the clock by about ``n_steps`` internal steps without computing them.

        This is the live node's policy when it cannot catch up: the rotor's state is carried over
        as it is, the angles advance with the speed, the output stream restarts at the next output
        instant and its index jumps, so subscribers see the gap in ``first_sample_index``. Returns
        the internal steps skipped (rounded so the stream restarts on the output grid).
        """
        st = self.state
        total = self._stream_steps + n_steps
        grid = self.factor if self.sensors is None else math.lcm(self.factor, self.sensor_factor)
        n_steps += (-total) % grid  # land on the output grid (and the sensors')
        dt = n_steps * self.h
        st.t += dt
        st.spin_angle_rad = (st.spin_angle_rad + st.speed_rad_s * dt) % (2 * math.pi)
        st.cage_angles_rad = (
            st.cage_angles_rad + self.system.angle_ratios() * st.speed_rad_s * dt
        ) % (2 * math.pi)
        period = 1.0 / self.output_rate_hz
        self.index_offset = int(round((st.t - self.t_origin) / period))
        self.t0 = self.t_origin + self.index_offset * period
        self.decimator = Decimator(
            self.factor, self.layout.n_filtered, 1
        )  # the filter restarts after the gap
        if self.sensor_stream is not None:
            s_period = self.h * self.sensor_factor
            s_index = int(round((st.t - self.t_origin) / s_period))
            self.sensor_stream.restart(self.t_origin + s_index * s_period, s_index)
        self._fresh = True
        self._stream_steps = 0
        return n_steps

    @property
    def iterations(self) -> int:
        """Return the engine's Newton iterations so far."""
        return self.engine.iterations

    @property
    def halvings(self) -> int:
        """Return the engine's step halvings so far."""
        return self.engine.halvings

    def period_max_iterations(self) -> int:
        """Most Newton iterations of a step since the last call.

        RotorStatus's per-period maximum.
        """
        out, self._period_max_iterations = self._period_max_iterations, 0
        return out

    def prepare(self, max_speed_rad_s: float) -> None:
        """Prepare the engine up to ``max_speed_rad_s`` and load its compiled code.

        Off the real-time path.
        """
        self.engine.prepare(max_speed_rad_s)
        self.engine.warm_up(self.state, self.inputs)

    def _sample(self, st: RotorState, out_f, out_r, out_s, row: int) -> None:
        values = self.engine.outputs(st)
        n = len(self.layout.index)
        out_f[row, :-1] = values[:n]
        out_f[row, -1] = st.speed_rad_s
        out_r[row, 0] = st.spin_angle_rad
        out_s[row] = values[n:]

    def run_steps(self, n_steps: int, progress: Callable[[int], None] | None = None):
        """Advance ``n_steps`` internal steps.

        Returns (BearingBatch, DiskBatch) of the completed outputs (possibly empty). The state's
        first sample (t0) is output index 0.
        """
        n_s = sum(self._n_sensor)
        nl = len(self.layout.index)
        f = np.empty((n_steps, self.layout.n_filtered))
        r = np.empty((n_steps, 1))
        sr = np.empty((n_steps, n_s))
        st = self.state
        start = 0
        if self._fresh:
            # the initial state is sample 0
            f0 = np.empty((1, self.layout.n_filtered))
            r0 = np.empty((1, 1))
            s0 = np.empty((1, n_s))
            self._sample(st, f0, r0, s0, 0)
            f = np.concatenate([f0, f])
            r = np.concatenate([r0, r])
            sr = np.concatenate([s0, sr])
            start = 1
            self._fresh = False
        frame = max(1, int(round(FRAME_S / self.h)))
        k = 0
        while k < n_steps:
            m = min(frame, n_steps - k)
            if self.faults or self._faulted:
                self._apply_faults(st.t + 0.5 * m * self.h)
            out = self.engine.advance(st, m, self.inputs)
            self._period_max_iterations = max(self._period_max_iterations, st.iterations_last)
            rows = slice(start + k, start + k + m)
            f[rows, :-1] = out[:, :nl]
            f[rows, -1] = out[:, -2]
            r[rows, 0] = out[:, -1]
            sr[rows] = out[:, nl: nl + n_s]
            k += m
            if progress is not None:
                progress(m)
        self.state = st
        self._stream_steps += n_steps
        if self.sensor_stream is not None:
            nd = self._n_sensor[0]
            batch = self.sensor_stream.push(sr[:, :nd], sr[:, nd:], f[:, -1], r[:, 0])
            if batch is not None:
                self.sensor_batches.append(batch)
        out_f, out_r, first = self.decimator.push(f, r)
        return self._batches(out_f, out_r, first)

    def take_sensor_batches(self) -> list:
        """Return the SensorBatches completed since the last call (and forget them)."""
        out, self.sensor_batches = self.sensor_batches, []
        return out

    def _apply_faults(self, t_s: float) -> None:
        """Give the engine the faults' frame at ``t_s`` (the healthy rotor once they are gone)."""
        from ..model.faults import FaultFrame

        frame = (
            self.faults.frame(t_s, self.system, self.state.speed_rad_s)
            if self.faults
            else FaultFrame()
        )
        self.engine.apply_faults(frame)
        self._faulted = bool(self.faults)

    def _batches(self, out_f: np.ndarray, out_r: np.ndarray, first: int):
        n = len(out_f)
        nb, nd = len(self.layout.bearing_names), len(self.layout.disk_names)
        period = 1.0 / self.output_rate_hz
        disp = out_f[:, :-1]
        j = disp[:, : 2 * nb].reshape(n, nb, 2)
        rg = disp[:, 2 * nb: 4 * nb].reshape(n, nb, 2)
        dk = disp[:, 4 * nb: 4 * nb + 2 * nd].reshape(n, nd, 2)
        t_first = self.t0 + first * period
        first += self.index_offset
        bearing = BearingBatch(
            t_first,
            period,
            first,
            self.layout.bearing_names,
            out_f[:, -1].copy(),
            np.mod(out_r[:, 0], 2 * math.pi),
            j,
            rg,
        )
        disk = DiskBatch(
            t_first, period, first, self.layout.disk_names, self.layout.disk_nodes, dk
        )
        return bearing, disk

    def steps_for(self, duration_s: float, flush: bool = True) -> int:
        """Return the internal steps :meth:`run` takes for ``duration_s`` and the filter flush."""
        return int(round(duration_s / self.h)) + (self.decimator.half if flush else 0)

    def run(
        self,
        duration_s: float,
        batch_s: float = 0.02,
        progress: Callable[[int], None] | None = None,
        flush: bool = True,
    ) -> Iterator[tuple[BearingBatch, DiskBatch]]:
        """Simulate ``duration_s`` and yield batches of about ``batch_s`` of output.

        With ``flush``, the filter's delay (K output samples) is simulated past the end so every
        sample up to the end is output.
        """
        total = self.steps_for(duration_s, flush)
        per_batch = max(self.factor, int(round(batch_s / self.h)))
        done = 0
        emitted_until = int(round(duration_s * self.output_rate_hz))  # last output index to emit
        sensors_until = (
            None if self.sensors is None else int(round(duration_s * self.sensors.rate_hz))
        )
        while done < total:
            n = min(per_batch, total - done)
            b, d = self.run_steps(n, progress)
            done += n
            if sensors_until is not None:
                self.sensor_batches = _trim_sensors(self.sensor_batches, sensors_until)
            if b.n_samples:
                keep = _kept(b, emitted_until)
                if keep < b.n_samples:
                    b, d = _head(b, keep), _head_d(d, keep)
                if b.n_samples:
                    yield b, d


def sensor_steps(sensors, output_rate_hz: float, requested_step_s: float,
                 engine: str) -> tuple[float, int, int]:
    """Return the internal step (s), the steps a sensor sample and the steps an output sample.

    The step divides the sensors' period (``sensors.internal_step``), at most the requested one
    and, for the modal engine, at most ``MODAL_SENSOR_STEP_S`` (its accuracy in the sensors'
    band; one step a sample unless the sensors ask for more). There, if the output rate is not a
    whole number of those steps (102.4 kHz outputs with 51.2 kHz sensors: one step a sample,
    19.5 us), the next shorter steps that fit are taken (two: 9.77 us), up to twice as many; else
    the output rate is refused (``whole_steps``).
    """
    modal = engine == 'modal'
    cap = min(requested_step_s, MODAL_SENSOR_STEP_S) if modal else requested_step_s
    h, k = sensors.internal_step(cap, 1 if modal else 2)
    if modal:
        for more in range(k, 2 * k + 1):
            step = 1.0 / (sensors.rate_hz * more)
            try:
                return step, more, whole_steps(output_rate_hz, step, sensors.rate_hz)
            except ValueError:
                continue
    return h, k, whole_steps(output_rate_hz, h, sensors.rate_hz)


def whole_steps(output_rate_hz: float, h: float, sensor_rate_hz: float) -> int:
    """Return the output period in internal steps h; a ValueError if it is not whole."""
    ratio = 1.0 / (output_rate_hz * h)
    if ratio < 1.0 - 1e-9 or abs(ratio - round(ratio)) > 1e-6:
        m = max(1, round(ratio))
        raise ValueError(
            f'output rate {output_rate_hz:g} Hz: its period is not a whole number of the internal '
            f'steps the sensor rate {sensor_rate_hz:g} Hz needs ({h * 1e6:.4g} us); nearest that '
            f'are: {1 / (m * h):g} or {1 / ((m + 1) * h):g} Hz'
        )
    return int(round(ratio))


def _kept(batch, last_index: int) -> int:
    """Return how many of a batch's samples are at or before output index ``last_index``."""
    return max(0, min(batch.n_samples, last_index + 1 - batch.first_sample_index))


def _trim_sensors(batches: list, last_index: int) -> list:
    """Return the SensorBatches cut after sample ``last_index`` (the end of a run)."""
    out = []
    for sb in batches:
        keep = _kept(sb, last_index)
        if keep:
            out.append(sb if keep == sb.n_samples else replace(sb, samples=sb.samples[:keep]))
    return out


def _head(b: BearingBatch, n: int) -> BearingBatch:
    return BearingBatch(
        b.start_time_s,
        b.sample_period_s,
        b.first_sample_index,
        b.bearing_names,
        b.spool_speed_rad_s[:n],
        b.shaft_angle_rad[:n],
        b.journal_xy_m[:n],
        b.ring_xy_m[:n],
    )


def _head_d(d: DiskBatch, n: int) -> DiskBatch:
    return DiskBatch(
        d.start_time_s,
        d.sample_period_s,
        d.first_sample_index,
        d.disk_names,
        d.node_indices,
        d.xy_m[:n],
    )
