"""Linear rotordynamics: damped modes vs speed, Campbell diagram, critical speeds.

Unbalance response.

All of them use the linearised rotor ``M q'' + (C_linear + Omega G) q' + K_linear q = F``
(:mod:`rotor_vib_node.model.assembly`), solved as the first-order eigenproblem

    z' = [[0, I], [-M^-1 K, -M^-1 (C + Omega G)]] z,     z = (q, q').

A mode with eigenvalue ``lambda = -zeta w + i w_d`` has damped natural frequency ``w_d`` and
damping ratio ``zeta = -Re(lambda) / |lambda|``. Its whirl is forward (in the sense of spin, from x
toward y) when the orbit of its translational DOF, ``x = Re(X e^{i w_d t})``, ``y = Re(Y e^{i w_d
t})``, turns from x to y: ``sum Im(conj(X) Y) < 0`` (a forward circle has ``Y = -i X``).
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np
import scipy.linalg
import scipy.optimize

from ..model.assembly import NODE_DOF, RotorModel
from ..units import RAD_S_PER_RPM

# Modes damped more than this are overdamped in all but name (the stiff, short elements' modes
# under Rayleigh damping beta K; spin gives them a vanishing imaginary part) and are left out.
MAX_DAMPING_RATIO = 0.99
# At standstill the forward and backward modes of an axisymmetric rotor coincide and an eigensolver
# returns arbitrary (planar) combinations of them; a vanishing spin speed separates them into the
# circular forward and backward whirls with a frequency shift of order 0.1 rad/s * Jp / Jd, below
# 0.01 Hz.
STANDSTILL_SPEED_RAD_S = 0.1


@dataclass
class Mode:
    """One mode of the linearised rotor at a speed: frequency, damping, whirl direction, shape."""

    frequency_hz: float  # damped natural frequency
    damping_ratio: float
    whirl: str  # "forward" or "backward"
    shape: np.ndarray  # complex eigenvector (displacement part, n_dof), max |translation| = 1

    def as_dict(self) -> dict:
        """Return the mode as JSON-ready data."""
        return {
            'frequency_hz': self.frequency_hz,
            'damping_ratio': self.damping_ratio,
            'whirl': self.whirl,
        }


def whirl_direction(model: RotorModel, shape: np.ndarray) -> str:
    """'forward' or 'backward' from the shaft nodes' orbits (module docstring)."""
    n = model.n_nodes
    X = shape[0: NODE_DOF * n: NODE_DOF]
    Y = shape[1: NODE_DOF * n: NODE_DOF]
    return 'forward' if float(np.sum(np.imag(np.conj(X) * Y))) < 0.0 else 'backward'


def modes(
    model: RotorModel,
    speed_rad_s: float,
    n_modes: int | None = None,
    max_frequency_hz: float | None = None,
) -> list[Mode]:
    """Damped modes at one spin speed (rad/s), ascending in frequency.

    Real (static, overdamped) roots and modes with damping ratio >= MAX_DAMPING_RATIO are left out.
    """
    n = model.n_dof
    if speed_rad_s == 0.0 and np.any(model.G):
        speed_rad_s = STANDSTILL_SPEED_RAD_S
    D = model.C_linear + speed_rad_s * model.G
    # M is symmetric positive definite: a standard eigenproblem of M^-1 [K, D] is about 3x cheaper
    # than QZ.
    cho = scipy.linalg.cho_factor(model.M)
    A = np.block(
        [
            [np.zeros((n, n)), np.eye(n)],
            [-scipy.linalg.cho_solve(cho, model.K_linear), -scipy.linalg.cho_solve(cho, D)],
        ]
    )
    lam, vec = scipy.linalg.eig(A)
    finite = np.isfinite(lam)
    lam, vec = lam[finite], vec[:, finite]
    scale = max(np.abs(lam).max(), 1.0)
    keep = (lam.imag > 0.0) & (
        np.abs(lam) > 1e-12 * scale
    )  # zero (rigid-body) roots are numerical noise
    lam, vec = lam[keep], vec[:n, keep]
    order = np.argsort(lam.imag)
    out = []
    for k in order:
        f = lam[k].imag / (2.0 * math.pi)
        if max_frequency_hz is not None and f > max_frequency_hz:
            break
        zeta = float(-lam[k].real / abs(lam[k]))
        if zeta >= MAX_DAMPING_RATIO:
            continue
        shape = vec[:, k]
        trans = np.concatenate(
            [
                shape[0: NODE_DOF * model.n_nodes: NODE_DOF],
                shape[1: NODE_DOF * model.n_nodes: NODE_DOF],
            ]
        )
        peak = trans[np.argmax(np.abs(trans))]
        shape = shape / peak if abs(peak) > 0 else shape
        out.append(Mode(f, zeta, whirl_direction(model, shape), shape))
        if n_modes is not None and len(out) >= n_modes:
            break
    return out


@dataclass
class Campbell:
    """Modes against spin speed: the data of a Campbell diagram."""

    speeds_rpm: np.ndarray
    modes: list[list[Mode]]  # per speed, ascending

    def branch(self, whirl: str, k: int) -> np.ndarray:
        """Frequency (Hz) of the k-th (0-based) mode of a whirl direction at every speed.

        NaN if absent.
        """
        out = np.full(len(self.speeds_rpm), np.nan)
        for i, ms in enumerate(self.modes):
            fam = [m.frequency_hz for m in ms if m.whirl == whirl]
            if k < len(fam):
                out[i] = fam[k]
        return out

    def as_dict(self) -> dict:
        """Return the diagram as JSON-ready data."""
        return {
            'speeds_rpm': [float(s) for s in self.speeds_rpm],
            'modes': [[m.as_dict() for m in ms] for ms in self.modes],
        }


def campbell(model: RotorModel, speeds_rpm, n_modes: int = 8, progress=None) -> Campbell:
    """Modes at each speed; ``progress`` (optional) has ``advance()`` called once per speed."""
    speeds_rpm = np.asarray(speeds_rpm, dtype=float)
    out = []
    for s in speeds_rpm:
        out.append(modes(model, s * RAD_S_PER_RPM, n_modes=n_modes))
        if progress is not None:
            progress.advance()
    return Campbell(speeds_rpm, out)


def _forward_frequency(model: RotorModel, speed_rpm: float, k: int, n_modes: int) -> float:
    fam = [
        m.frequency_hz
        for m in modes(model, speed_rpm * RAD_S_PER_RPM, n_modes=n_modes)
        if m.whirl == 'forward'
    ]
    return fam[k] if k < len(fam) else math.nan


def critical_speeds(
    model: RotorModel,
    min_rpm: float,
    max_rpm: float,
    n_grid: int = 40,
    n_modes: int = 12,
    harmonic: float = 1.0,
    progress=None,
) -> list[float]:
    """Forward critical speeds (rpm, ascending) in [min_rpm, max_rpm].

    Where a forward branch meets the ``harmonic`` x line, ``f_k(N) = harmonic N / 60``. Bracketed
    on a grid, refined by Brent's method.
    """
    if not 0.0 <= min_rpm < max_rpm:
        raise ValueError(f'need 0 <= min_rpm < max_rpm, got {min_rpm} and {max_rpm}')
    grid = np.linspace(min_rpm, max_rpm, n_grid)
    cb = campbell(model, grid, n_modes=n_modes, progress=progress)
    found = []
    for k in range(n_modes):
        f = cb.branch('forward', k)
        g = f - harmonic * grid / 60.0
        for i in range(len(grid) - 1):
            if (
                np.isfinite(g[i])
                and np.isfinite(g[i + 1])
                and g[i] * g[i + 1] <= 0.0
                and g[i] != g[i + 1]
            ):

                def h(s, k=k):
                    return _forward_frequency(model, s, k, n_modes) - harmonic * s / 60.0

                try:
                    root = scipy.optimize.brentq(h, grid[i], grid[i + 1], xtol=1e-6 * max_rpm)
                except ValueError:
                    continue
                found.append(float(root))
    found = sorted(found)
    merged = []
    for s in found:
        if not merged or s - merged[-1] > 1e-4 * max_rpm:
            merged.append(s)
    return merged


@dataclass
class UnbalanceResponse:
    """Steady unbalance response amplitudes against spin speed at chosen nodes."""

    speeds_rpm: np.ndarray
    nodes: list[int]
    x: np.ndarray  # complex amplitude (m), shape (n_speeds, n_nodes): x = Re(X e^{i Omega t})
    y: np.ndarray

    def amplitude_m(self) -> np.ndarray:
        """Semi-major axis of each node's elliptical orbit, (n_speeds, n_nodes)."""
        # orbit r(t) = Re((X, Y) e^{i w t}); semi-axes from the forward/backward circular parts
        fwd = np.abs(self.x + 1j * self.y) / 2.0
        bwd = np.abs(self.x - 1j * self.y) / 2.0
        return fwd + bwd

    def as_dict(self) -> dict:
        """Return the response as JSON-ready data."""
        return {
            'speeds_rpm': [float(s) for s in self.speeds_rpm],
            'nodes': self.nodes,
            'x_amplitude_m': np.abs(self.x).tolist(),
            'x_phase_deg': np.degrees(np.angle(self.x)).tolist(),
            'y_amplitude_m': np.abs(self.y).tolist(),
            'y_phase_deg': np.degrees(np.angle(self.y)).tolist(),
            'major_axis_m': self.amplitude_m().tolist(),
        }


def unbalance_response(
    model: RotorModel, speeds_rpm, nodes: list[int], progress=None
) -> UnbalanceResponse:
    """Steady synchronous response to the rotor's unbalance at each speed.

    With ``F = Omega^2 (a cos Omega t + b sin Omega t) = Re(Omega^2 (a - i b) e^{i Omega t})``
    (:meth:`RotorModel.unbalance_vector`) the response is ``Q = (K - Omega^2 M + i Omega (C + Omega
    G))^-1 F``.
    """
    a, b = model.unbalance_vector()
    if not np.any(a) and not np.any(b):
        raise ValueError('the rotor has no unbalance defined')
    speeds_rpm = np.asarray(speeds_rpm, dtype=float)
    xs = np.zeros((len(speeds_rpm), len(nodes)), dtype=complex)
    ys = np.zeros_like(xs)
    for i, s in enumerate(speeds_rpm):
        w = s * RAD_S_PER_RPM
        Z = model.K_linear - w * w * model.M + 1j * w * (model.C_linear + w * model.G)
        Q = np.linalg.solve(Z, w * w * (a - 1j * b))
        xs[i] = Q[[NODE_DOF * n for n in nodes]]
        ys[i] = Q[[NODE_DOF * n + 1 for n in nodes]]
        if progress is not None:
            progress.advance()
    return UnbalanceResponse(speeds_rpm, list(nodes), xs, ys)
