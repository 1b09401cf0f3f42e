"""The viewer topics: one channel, one disk, one spectrum per message (doc/foxglove.md).

A viewer such as Foxglove's Plot draws one array of a message (against its index or another of
its arrays) or one number per message; it cannot pick every n-th element of an interleaved
array. The batches keep their compact row-major layout (``SensorBatch``, ``DiskOrbit``); these
topics repeat them one channel or disk per message, and add the amplitude spectrum of each
accelerometer and probe over its latest samples:

* ``/rotor/view/sensor/<channel>`` (rotor_vib_msgs/SensorChannel): the channel's samples of a
  batch: its waveform;
* ``/rotor/view/orbit/<disk>`` (rotor_vib_msgs/Orbit): the disk's x and y over a batch;
* ``/rotor/view/spectrum/<channel>`` (rotor_vib_msgs/Spectrum): every ``SPECTRUM_PERIOD_S`` of
  sensor time, the Hann-windowed amplitude spectrum of the channel's latest ``window`` samples
  (a power of two near ``SPECTRUM_WINDOW_S``;
  :func:`~rotor_vib_node.analysis.signals.amplitude_spectrum`).

Written by ``rotor-vib simulate`` into its bags and served live by ``rotor_vib_foxglove``, both
from these functions; the values are the batches' own (tested).
"""

from __future__ import annotations

import math

import numpy as np
from rotor_vib_msgs.msg import Orbit, SensorChannel, Spectrum

from .signals import amplitude_spectrum
from ..batches import DiskBatch, SensorBatch
from ..formats.conversions import float64_array, time_msg

VIEW_PREFIX = '/rotor/view'
SPECTRUM_KINDS = ('accelerometer', 'probe')  # the channels whose spectrum is published
SPECTRUM_PERIOD_S = 0.5  # sensor time between two spectra of a channel
SPECTRUM_WINDOW_S = 0.1  # about this long a window (rounded to a power of two of samples)


def sensor_topic(channel: str) -> str:
    """Return the topic of one sensor channel's waveform."""
    return f'{VIEW_PREFIX}/sensor/{channel}'


def spectrum_topic(channel: str) -> str:
    """Return the topic of one sensor channel's spectrum."""
    return f'{VIEW_PREFIX}/spectrum/{channel}'


def orbit_topic(disk: str) -> str:
    """Return the topic of one disk's orbit."""
    return f'{VIEW_PREFIX}/orbit/{disk}'


def view_topics(channels: list[tuple[str, str]], disks: list[str]) -> dict[str, str]:
    """Return the viewer topics and types of sensor ``channels`` ((name, kind)) and ``disks``."""
    topics = {orbit_topic(d): 'rotor_vib_msgs/msg/Orbit' for d in disks}
    for name, kind in channels:
        topics[sensor_topic(name)] = 'rotor_vib_msgs/msg/SensorChannel'
        if kind in SPECTRUM_KINDS:
            topics[spectrum_topic(name)] = 'rotor_vib_msgs/msg/Spectrum'
    return topics


def _viewer_msg(cls, name: str, t_s: float, frame_id: str):
    """Return a viewer message of type ``cls`` named ``name``, stamped ``t_s`` in ``frame_id``."""
    msg = cls()
    msg.header.stamp = time_msg(t_s)
    msg.header.frame_id = frame_id
    msg.name = name
    return msg


def sensor_channel_msgs(batch: SensorBatch, frame_id: str) -> list[tuple[str, SensorChannel]]:
    """Return (topic, message) of each channel of a sensor batch."""
    out = []
    for c, name in enumerate(batch.channel_names):
        msg = _viewer_msg(SensorChannel, name, batch.start_time_s, frame_id)
        msg.unit, msg.kind = batch.units[c], batch.kinds[c]
        msg.sample_period = float(batch.sample_period_s)
        msg.first_sample_index = int(batch.first_sample_index)
        msg.samples = float64_array(batch.samples[:, c])
        out.append((sensor_topic(name), msg))
    return out


def orbit_msgs(batch: DiskBatch, frame_id: str) -> list[tuple[str, Orbit]]:
    """Return (topic, message) of each disk of a disk batch."""
    out = []
    for d, name in enumerate(batch.disk_names):
        msg = _viewer_msg(Orbit, name, batch.start_time_s, frame_id)
        msg.sample_period = float(batch.sample_period_s)
        msg.x = float64_array(batch.xy_m[:, d, 0])
        msg.y = float64_array(batch.xy_m[:, d, 1])
        out.append((orbit_topic(name), msg))
    return out


def spectrum_window(sample_period_s: float) -> int:
    """Return the spectrum window in samples: the power of two nearest SPECTRUM_WINDOW_S."""
    n = SPECTRUM_WINDOW_S / sample_period_s
    return int(2 ** min(16, max(8, round(math.log2(max(n, 1.0))))))


class SpectrumView:
    """Spectra of a sensor stream's accelerometers and probes, every SPECTRUM_PERIOD_S.

    ``push(batch)`` keeps each channel's latest window of samples and returns the spectra due
    within the batch (a gap in ``first_sample_index`` starts the windows afresh).
    """

    def __init__(self, frame_id: str):
        self.frame_id = frame_id
        self._buffer: np.ndarray | None = None
        self._next_index = None  # the sample index the next batch continues from
        self._next_due = None  # sample index of the next spectrum

    def push(self, batch: SensorBatch) -> list[tuple[str, Spectrum]]:
        """Add a batch; return (topic, message) of the spectra that became due."""
        cols = [c for c, k in enumerate(batch.kinds) if k in SPECTRUM_KINDS]
        if not cols or batch.n_samples == 0:
            return []
        n = spectrum_window(batch.sample_period_s)
        period = max(1, int(round(SPECTRUM_PERIOD_S / batch.sample_period_s)))
        if self._buffer is None or batch.first_sample_index != self._next_index:
            self._buffer = np.zeros((0, len(cols)))
            self._next_due = batch.first_sample_index + n  # a whole window first
        data = np.concatenate([self._buffer, batch.samples[:, cols]])
        end_index = batch.first_sample_index + batch.n_samples  # index after the last sample
        out = []
        while self._next_due <= end_index:
            stop = len(data) - (end_index - self._next_due)  # samples up to the due one
            if stop >= n:
                t_last = batch.start_time_s + (
                    self._next_due - 1 - batch.first_sample_index) * batch.sample_period_s
                out += self._spectra(batch, cols, data[stop - n: stop], t_last)
            self._next_due += period
        self._buffer = data[-n:]
        self._next_index = end_index
        return out

    def _spectra(self, batch: SensorBatch, cols: list[int], window: np.ndarray,
                 t_last_s: float) -> list[tuple[str, Spectrum]]:
        out = []
        for j, c in enumerate(cols):
            freq, amp = amplitude_spectrum(window[:, j], 1.0 / batch.sample_period_s)
            msg = _viewer_msg(Spectrum, batch.channel_names[c], t_last_s, self.frame_id)
            msg.unit = batch.units[c]
            msg.window_s = len(window) * float(batch.sample_period_s)
            msg.frequency = float64_array(freq)
            msg.amplitude = float64_array(amp)
            out.append((spectrum_topic(msg.name), msg))
        return out
