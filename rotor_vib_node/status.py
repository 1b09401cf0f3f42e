"""Low-rate summaries of the output streams (what RotorStatus carries), from numpy batches."""
from __future__ import annotations

import numpy as np

from .batches import BearingBatch


def bearing_summary(batches: list[BearingBatch]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per bearing over the batches: RMS radial journal displacement (m), and the amplitude (m) and
    phase (rad) of the once-per-revolution component of journal x relative to the shaft angle,
    ``x ~ A cos(psi + phase)``, by projection on ``exp(-i psi)`` (exact for whole revolutions)."""
    if not batches:
        return np.zeros(0), np.zeros(0), np.zeros(0)
    journal = np.concatenate([b.journal_xy_m for b in batches])          # (n, nb, 2)
    psi = np.concatenate([b.shaft_angle_rad for b in batches])
    radial = np.hypot(journal[:, :, 0], journal[:, :, 1])
    rms = np.sqrt(np.mean(radial ** 2, axis=0))
    x = journal[:, :, 0] - journal[:, :, 0].mean(axis=0)
    c = 2.0 * np.mean(x * np.exp(-1j * psi)[:, None], axis=0)
    return rms, np.abs(c), np.angle(c)
