"""Batches of consecutive output samples: the ROS-free form of what the node publishes.

The same dataclasses are produced by the live node and by the offline simulator, and are what
:mod:`rotor_vib_node.formats.conversions` turns into (and back from) ``rotor_vib_msgs`` messages.
Arrays are numpy, SI units: metres, rad/s, rad, seconds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def _check(name: str, array: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    array = np.asarray(array, dtype=np.float64)
    if array.shape != shape:
        raise ValueError(f'{name}: expected shape {shape}, got {array.shape}')
    return array


def _check_timing(batch) -> None:
    if batch.first_sample_index < 0:
        raise ValueError('first_sample_index must be >= 0')
    if not batch.sample_period_s > 0.0:
        raise ValueError('sample_period_s must be > 0')


@dataclass
class BearingBatch:
    """``n`` consecutive samples of every bearing.

    start_time_s: time of sample 0; sample k is at ``start_time_s + k * sample_period_s``.
    first_sample_index: global index of sample 0 (output samples since start).
    spool_speed_rad_s, shaft_angle_rad: shape (n,).
    journal_xy_m, ring_xy_m: shape (n, n_bearings, 2), last axis (x, y) in the rotor frame.
    """

    start_time_s: float
    sample_period_s: float
    first_sample_index: int
    bearing_names: list[str]
    spool_speed_rad_s: np.ndarray
    shaft_angle_rad: np.ndarray
    journal_xy_m: np.ndarray
    ring_xy_m: np.ndarray

    def __post_init__(self) -> None:
        n = int(np.shape(self.spool_speed_rad_s)[0])
        shape = (n, len(self.bearing_names), 2)
        self.spool_speed_rad_s = _check('spool_speed_rad_s', self.spool_speed_rad_s, (n,))
        self.shaft_angle_rad = _check('shaft_angle_rad', self.shaft_angle_rad, (n,))
        self.journal_xy_m = _check('journal_xy_m', self.journal_xy_m, shape)
        self.ring_xy_m = _check('ring_xy_m', self.ring_xy_m, shape)
        _check_timing(self)

    @property
    def n_samples(self) -> int:
        """Return the number of samples in the batch."""
        return int(self.spool_speed_rad_s.shape[0])


@dataclass
class DiskBatch:
    """``n`` consecutive samples of every disk centre.

    node_indices: 0-based FE node of each disk. xy_m: shape (n, n_disks, 2), (x, y) in the rotor
    frame. Timing fields as in :class:`BearingBatch`.
    """

    start_time_s: float
    sample_period_s: float
    first_sample_index: int
    disk_names: list[str]
    node_indices: list[int]
    xy_m: np.ndarray

    def __post_init__(self) -> None:
        if len(self.node_indices) != len(self.disk_names):
            raise ValueError('node_indices and disk_names differ in length')
        n = int(np.shape(self.xy_m)[0])
        self.xy_m = _check('xy_m', self.xy_m, (n, len(self.disk_names), 2))
        _check_timing(self)

    @property
    def n_samples(self) -> int:
        """Return the number of samples in the batch."""
        return int(self.xy_m.shape[0])


@dataclass
class SensorBatch:
    """``n`` consecutive samples of every sensor channel (:mod:`rotor_vib_node.sensors`).

    channel_names, units, kinds: one entry per channel; samples: shape (n, n_channels), row-major
    (sample by sample). Timing fields as in :class:`BearingBatch` (the sensor rate's).
    """

    start_time_s: float
    sample_period_s: float
    first_sample_index: int
    channel_names: list[str]
    units: list[str]
    kinds: list[str]
    samples: np.ndarray

    def __post_init__(self) -> None:
        if not (len(self.channel_names) == len(self.units) == len(self.kinds)):
            raise ValueError('channel_names, units and kinds differ in length')
        n = int(np.shape(self.samples)[0]) if np.ndim(self.samples) == 2 else 0
        self.samples = _check('samples', self.samples, (n, len(self.channel_names)))
        _check_timing(self)

    @property
    def n_samples(self) -> int:
        """Return the number of samples in the batch."""
        return int(self.samples.shape[0])
