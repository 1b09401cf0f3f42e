"""The internal step and the anti-aliased, streaming decimation of its samples to a stream's rate.

The one place that decides the internal step (:func:`internal_step`: the outputs and the sensors
both take their step from it) and that filters the steps down to a rate (:class:`Decimator`,
used by the solver's output streams and by the sensor streams alike).

A linear-phase FIR low-pass (Kaiser window, beta 8: about 80 dB stop band) with ``2 M K + 1`` taps
for a decimation factor M, evaluated only at the kept samples (polyphase in effect). Its delay is
``M K`` internal steps = K output samples exactly, so output sample j represents the internal step
``j M`` and carries that step's time: the streams are time-aligned, not shifted. Cut-off at
0.4 x the output rate; flat (< 0.1 %) to about 0.3 x, at least 60 dB down from 0.5 x (tested).
Channels that must not be filtered (the wrapped shaft angle) are passed at the filter's centre tap:
the exact value at the represented time.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.signal

K_OUTPUT_SAMPLES = 12  # filter half-length in output samples (the delay)


def internal_step(rate_hz: float, requested_step_s: float,
                  min_steps: int = 1) -> tuple[float, int]:
    """Return the internal step (s) and the steps a sample of a ``rate_hz`` stream.

    The step divides the stream's period, is no longer than ``requested_step_s`` and gives at
    least ``min_steps`` steps a sample (the sensors ask for two or more: Newmark's accuracy at
    their band, doc/sensors.md).
    """
    period = 1.0 / rate_hz
    factor = max(min_steps, math.ceil(period / requested_step_s - 1e-9))
    return period / factor, factor


def design(factor: int) -> np.ndarray:
    """FIR taps for decimation by ``factor`` (unit DC gain)."""
    if factor == 1:
        return np.ones(1)
    taps = scipy.signal.firwin(
        2 * factor * K_OUTPUT_SAMPLES + 1, 0.4 / factor * 2.0, window=('kaiser', 8.0)
    )
    return taps / taps.sum()


class Decimator:
    """Feed blocks of internal-rate samples; get the output-rate samples that are complete."""

    def __init__(self, factor: int, n_filtered: int, n_raw: int):
        self.factor = int(factor)
        self.taps = design(self.factor)[::-1].copy()  # correlation form
        self.n_taps = len(self.taps)
        self.half = (self.n_taps - 1) // 2
        self.n_filtered, self.n_raw = n_filtered, n_raw
        self._hist_f: np.ndarray | None = None
        self._hist_r: np.ndarray | None = None
        self._next = 0  # global internal index of the next output's centre
        self._count = 0  # internal samples received

    def push(self, filtered: np.ndarray, raw: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
        """Add (n, n_filtered) and (n, n_raw) samples.

        Returns (out_filtered, out_raw, first_output_index).
        """
        if self._hist_f is None:
            # before the first sample: pad with it (a steady start), so the first outputs are
            # defined
            self._hist_f = np.repeat(filtered[:1], self.half, axis=0)
            self._hist_r = np.repeat(raw[:1], self.half, axis=0)
            self._origin = -self.half
        buf_f = np.concatenate([self._hist_f, filtered])
        buf_r = np.concatenate([self._hist_r, raw])
        self._count += len(filtered)
        first_global = self._origin  # global internal index of buf[0]
        last_global = first_global + len(buf_f) - 1
        # outputs whose window [c - half, c + half] is inside the buffer
        centres = np.arange(self._next, last_global - self.half + 1, self.factor)
        first_out = self._next // self.factor
        if len(centres):
            idx = centres - first_global
            # the windows as a strided view (n, taps, ch), no copy: output k's starts `factor`
            # rows after output k - 1's
            buf_f = np.ascontiguousarray(buf_f)
            rows, cols = buf_f.strides
            windows = np.lib.stride_tricks.as_strided(
                buf_f[idx[0] - self.half:],
                shape=(len(idx), self.n_taps, buf_f.shape[1]),
                strides=(self.factor * rows, rows, cols),
                writeable=False,
            )
            out_f = np.matmul(windows.transpose(0, 2, 1), self.taps)  # 3-4x einsum's speed
            out_r = buf_r[idx]
            self._next = int(centres[-1]) + self.factor
        else:
            out_f = np.zeros((0, self.n_filtered))
            out_r = np.zeros((0, self.n_raw))
        keep_from = max(0, (self._next - self.half) - first_global)
        self._hist_f = buf_f[keep_from:]
        self._hist_r = buf_r[keep_from:]
        self._origin = first_global + keep_from
        return out_f, out_r, first_out
