"""Reduced-order model: Craig-Bampton with the nonlinear DOFs as the boundary.

The bearing journals' and damper rings' x/y (the only DOFs the nonlinear forces act on) are kept
exactly as physical coordinates ``q_b``; the rest of the rotor, ``q_i``, is represented by its
static response to the boundary (constraint modes ``Psi = -K_ii^-1 K_ib``) plus the fixed-interface
normal modes ``Phi`` of ``(K_ii, M_ii)`` below a frequency cut-off::

    q = T [eta; q_b],   T = [[Phi, Psi], [0, I]]   (in interior/boundary order)

Every linear operator of the full model is projected, ``X_r = T^T X T`` (M, K, C, G, Kst; the
maneuver operators, linear in the body rates, are projected by the engine when they change), and
every load vector ``f_r = T^T f`` (unbalance, maneuver loads). The nonlinear forces are evaluated
on ``q_b`` directly, so the contact and film nonlinearities are as in the full model. Outputs at
other nodes (the disks) are recovered as ``q = T q_r`` rows. Why Craig-Bampton rather than a
free-interface modal basis: the boundary forces are large, local and nonlinear (Hertz contact);
keeping those DOFs physical makes the reduction exact for any boundary motion in the quasi-static
range, and the modes above the cut-off only matter dynamically above it. The cut-off is stated by
the caller (default 10 kHz: above the highest bearing frequency, about 5.5 kHz at 45000 rpm, and
twice the 25 kHz output's pass band; with sensors, their Nyquist frequency, at least 18 kHz:
:func:`sensor_band_cutoff_hz`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..model.assembly import RotorModel

DEFAULT_CUTOFF_HZ = 10000.0
# with sensors at least this: 1.8 x the top of the envelope analyses' band (accuracy.BAND_HZ),
# measured (sensor_band_cutoff_hz)
BAND_CUTOFF_HZ = 18000.0


def sensor_band_cutoff_hz(sensor_rate_hz: float | None) -> float:
    """Return the cut-off that keeps a sensor set's band: its Nyquist, at least ``BAND_CUTOFF_HZ``.

    Measured (scripts/accuracy_study.py, a casing accelerometer, an outer-race spall at 20000 rpm,
    against a converged full-order run): with the 10 kHz cut-off the reduced model's envelope
    lines at 1-3 x BPFO of the journal's acceleration sit 4-5 % above the full-order model's at
    the same step and level off there as the step shrinks (+2.3 / +3.3 / +4.0 % at 4.9 us); with
    the cut-off at the sensor Nyquist (25.6 kHz at 51.2 kHz: 50 DOF instead of 30) they are
    within 0.5 % of the full order's at every step, so the reduced engine converges to the
    reference as the full-order one does. At 25.6 kHz sensors their Nyquist, 12.8 kHz (32 DOF),
    is not enough: +3.9 / +4.2 / +4.9 % at 2.44 us (the modes just above the analyses' 10 kHz
    band still carry the journal's response); 18 kHz (42 DOF) +0.5 %, as 25.6 kHz.
    """
    if not sensor_rate_hz:
        return DEFAULT_CUTOFF_HZ
    return max(BAND_CUTOFF_HZ, 0.5 * float(sensor_rate_hz))


@dataclass
class ReducedModel:
    """Projected operators (see module docstring); ``T`` maps reduced to full coordinates."""

    T: np.ndarray
    n_modes: int
    cutoff_hz: float
    boundary_dofs: np.ndarray  # full-model indices of q_b, in the order they sit at the end of q_r
    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    G: np.ndarray
    Kst: np.ndarray
    unb_a: np.ndarray
    unb_b: np.ndarray
    frequencies_hz: np.ndarray  # the retained fixed-interface modes

    @property
    def n(self) -> int:
        """Return the number of reduced coordinates."""
        return self.T.shape[1]


def craig_bampton(
    model: RotorModel,
    boundary_dofs: np.ndarray,
    C_full: np.ndarray,
    unb_a: np.ndarray,
    unb_b: np.ndarray,
    cutoff_hz: float = DEFAULT_CUTOFF_HZ,
    min_modes: int = 4,
) -> ReducedModel:
    """Reduce ``model`` keeping ``boundary_dofs`` (see module docstring)."""
    n = model.n_dof
    b = np.asarray(boundary_dofs, dtype=int)
    i = np.setdiff1d(np.arange(n), b)
    M, K = model.M, model.K
    Kii = K[np.ix_(i, i)]
    Kib = K[np.ix_(i, b)]
    Psi = -scipy.linalg.solve(Kii, Kib, assume_a='sym')
    w2, Phi = scipy.linalg.eigh(Kii, M[np.ix_(i, i)])
    f = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    keep = max(min_modes, int(np.sum(f <= cutoff_hz)))
    keep = min(keep, len(i))
    T = np.zeros((n, keep + len(b)))
    T[np.ix_(i, np.arange(keep))] = Phi[:, :keep]
    T[np.ix_(i, np.arange(keep, keep + len(b)))] = Psi
    T[b, keep + np.arange(len(b))] = 1.0

    def proj(X):
        return T.T @ X @ T

    return ReducedModel(
        T,
        keep,
        cutoff_hz,
        b,
        proj(M),
        proj(K),
        proj(C_full),
        proj(model.G),
        proj(model.Kst),
        T.T @ unb_a,
        T.T @ unb_b,
        f[:keep],
    )
