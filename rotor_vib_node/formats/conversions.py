"""numpy batches <-> rotor_vib_msgs messages, without per-element Python loops.

rclpy represents ``float64[]`` fields as ``array.array('d')``; assigning one built with
``frombytes`` from a contiguous float64 buffer is about 100x faster than assigning an ndarray
(which rclpy converts element by element). Reading back, ``np.frombuffer`` views the array.

Array layout in the messages is row-major ``[sample][bearing]`` (``[sample][disk]``), documented in
the .msg files: element ``k * n_bearings + b`` is bearing ``b`` at sample ``k``.
"""

from __future__ import annotations

import array
import math

from builtin_interfaces.msg import Time
import numpy as np
from rotor_vib_msgs.msg import BearingDisplacement, DiskOrbit, RotorStatus, SensorBatch

from ..batches import BearingBatch, DiskBatch, SensorBatch as SensorSamples


def float64_array(values) -> array.array:
    """Return a contiguous float64 copy of ``values`` as ``array.array('d')``.

    Any shape, flattened row-major.
    """
    out = array.array('d')
    out.frombytes(np.ascontiguousarray(values, dtype=np.float64).tobytes())
    return out


def uint32_array(values) -> array.array:
    """``values`` as ``array.array('I')`` (uint32), for ``uint32[]`` fields."""
    out = array.array('I')
    out.frombytes(np.ascontiguousarray(values, dtype=np.uint32).tobytes())
    return out


def time_msg(seconds: float) -> Time:
    """``builtin_interfaces/Time`` for a time in seconds (>= 0)."""
    sec = math.floor(seconds)
    nanosec = int(round((seconds - sec) * 1e9))
    if nanosec >= 1_000_000_000:
        sec, nanosec = sec + 1, nanosec - 1_000_000_000
    return Time(sec=int(sec), nanosec=nanosec)


def time_from_msg(stamp: Time) -> float:
    """Return a ``builtin_interfaces/Time`` in seconds."""
    return stamp.sec + 1e-9 * stamp.nanosec


def _fill_timing(msg, batch, frame_id: str):
    """Return the timing fields shared by BearingDisplacement and DiskOrbit."""
    msg.header.stamp = time_msg(batch.start_time_s)
    msg.header.frame_id = frame_id
    msg.sample_period = float(batch.sample_period_s)
    msg.first_sample_index = int(batch.first_sample_index)
    msg.n_samples = batch.n_samples
    return msg


def bearing_msg(batch: BearingBatch, frame_id: str) -> BearingDisplacement:
    """Return the ``BearingDisplacement`` message of one batch."""
    msg = _fill_timing(BearingDisplacement(), batch, frame_id)
    msg.spool_speed = float64_array(batch.spool_speed_rad_s)
    msg.shaft_angle = float64_array(batch.shaft_angle_rad)
    msg.bearing_names = list(batch.bearing_names)
    msg.journal_x = float64_array(batch.journal_xy_m[:, :, 0])
    msg.journal_y = float64_array(batch.journal_xy_m[:, :, 1])
    msg.ring_x = float64_array(batch.ring_xy_m[:, :, 0])
    msg.ring_y = float64_array(batch.ring_xy_m[:, :, 1])
    return msg


def sensor_msg(batch: SensorSamples, frame_id: str) -> SensorBatch:
    """Return the ``SensorBatch`` message of one batch of sensor samples."""
    msg = _fill_timing(SensorBatch(), batch, frame_id)
    msg.channel_names = list(batch.channel_names)
    msg.units = list(batch.units)
    msg.kinds = list(batch.kinds)
    msg.samples = float64_array(batch.samples)
    return msg


def sensor_batch(msg: SensorBatch) -> SensorSamples:
    """Inverse of :func:`sensor_msg`; a ValueError if the sizes disagree with the header."""
    n, c = int(msg.n_samples), len(msg.channel_names)
    return SensorSamples(
        time_from_msg(msg.header.stamp),
        msg.sample_period,
        int(msg.first_sample_index),
        list(msg.channel_names),
        list(msg.units),
        list(msg.kinds),
        _as_matrix(msg.samples, n, c, 'samples').copy(),
    )


def _as_matrix(field, n: int, m: int, name: str) -> np.ndarray:
    values = np.frombuffer(field, dtype=np.float64) if len(field) else np.zeros(0)
    if values.size != n * m:
        raise ValueError(f'{name}: expected {n}x{m} = {n * m} values, got {values.size}')
    return values.reshape(n, m)


def bearing_batch(msg: BearingDisplacement) -> BearingBatch:
    """Inverse of :func:`bearing_msg`.

    Raises ValueError if the array sizes disagree with the header.
    """
    n, b = int(msg.n_samples), len(msg.bearing_names)
    journal = np.stack(
        [
            _as_matrix(msg.journal_x, n, b, 'journal_x'),
            _as_matrix(msg.journal_y, n, b, 'journal_y'),
        ],
        axis=-1,
    )
    ring = np.stack(
        [_as_matrix(msg.ring_x, n, b, 'ring_x'), _as_matrix(msg.ring_y, n, b, 'ring_y')], axis=-1
    )
    return BearingBatch(
        start_time_s=time_from_msg(msg.header.stamp),
        sample_period_s=msg.sample_period,
        first_sample_index=int(msg.first_sample_index),
        bearing_names=list(msg.bearing_names),
        spool_speed_rad_s=_as_matrix(msg.spool_speed, n, 1, 'spool_speed')[:, 0].copy(),
        shaft_angle_rad=_as_matrix(msg.shaft_angle, n, 1, 'shaft_angle')[:, 0].copy(),
        journal_xy_m=journal,
        ring_xy_m=ring,
    )


def status_msg(summary, stamp_s: float, frame_id: str) -> RotorStatus:
    """Return a RotorStatus from a :class:`rotor_vib_node.status.StatusSummary`.

    Stamped ``stamp_s``.
    """
    from ..units import RPM_PER_RAD_S

    msg = RotorStatus()
    msg.header.stamp = time_msg(stamp_s)
    msg.header.frame_id = frame_id
    msg.spool_speed = summary.spool_speed_rad_s
    msg.spool_speed_rpm = summary.spool_speed_rad_s * RPM_PER_RAD_S
    msg.simulated_time = summary.simulated_time_s
    msg.real_time_factor = summary.real_time_factor
    msg.steps_total = summary.steps_total
    msg.newton_iterations_max = summary.newton_iterations_max
    msg.newton_iterations_mean = summary.newton_iterations_mean
    msg.solver_failures = summary.solver_failures
    msg.late_steps = summary.late_steps
    msg.dropped_steps = summary.dropped_steps
    msg.state_resets = summary.state_resets
    msg.inputs_stale = summary.inputs_stale
    msg.message = summary.message
    msg.bearing_names = list(summary.bearing_names)
    msg.bearing_rms = float64_array(summary.bearing_rms_m)
    msg.once_per_rev_amplitude = float64_array(summary.once_per_rev_amplitude_m)
    msg.once_per_rev_phase = float64_array(summary.once_per_rev_phase_rad)
    return msg


def disk_msg(batch: DiskBatch, frame_id: str) -> DiskOrbit:
    """Return the ``DiskOrbit`` message of one batch."""
    msg = _fill_timing(DiskOrbit(), batch, frame_id)
    msg.disk_names = list(batch.disk_names)
    msg.node_indices = uint32_array(batch.node_indices)
    msg.x = float64_array(batch.xy_m[:, :, 0])
    msg.y = float64_array(batch.xy_m[:, :, 1])
    return msg


def disk_batch(msg: DiskOrbit) -> DiskBatch:
    """Inverse of :func:`disk_msg`."""
    n, d = int(msg.n_samples), len(msg.disk_names)
    xy = np.stack([_as_matrix(msg.x, n, d, 'x'), _as_matrix(msg.y, n, d, 'y')], axis=-1)
    return DiskBatch(
        start_time_s=time_from_msg(msg.header.stamp),
        sample_period_s=msg.sample_period,
        first_sample_index=int(msg.first_sample_index),
        disk_names=list(msg.disk_names),
        node_indices=[int(i) for i in msg.node_indices],
        xy_m=xy,
    )


def fault_state_msg(truths, speed_rad_s: float, stamp_s: float, frame_id: str):
    """Return a FaultState from :meth:`rotor_vib_node.model.faults.FaultSet.truth`."""
    from rotor_vib_msgs.msg import Fault, FaultState

    msg = FaultState()
    msg.header.stamp = time_msg(stamp_s)
    msg.header.frame_id = frame_id
    msg.spool_speed = float(speed_rad_s)
    for t in truths:
        f = Fault()
        f.name, f.type, f.location = t.name, t.fault_type, t.location
        f.severity, f.size, f.size_unit = float(t.severity), float(t.size), t.size_unit
        f.onset_time, f.active = float(t.onset_s), bool(t.active)
        fr = t.frequencies_hz
        f.bpfo, f.bpfi = float(fr.get('bpfo', 0.0)), float(fr.get('bpfi', 0.0))
        f.bsf, f.ftf = float(fr.get('bsf', 0.0)), float(fr.get('ftf', 0.0))
        msg.faults.append(f)
    return msg
