"""Rotor-stator rub: radial contact with a clearance, contact damping and Coulomb friction.

A shaft station (``journal`` of the element: the station's x, y) against the stator (``ground``),
whose centre may be offset by ``(o_x, o_y)``. With ``r = |d - o|`` (d: the station's displacement),
the radial unit vector ``u = (d - o) / r``, the forward tangent ``t = (-u_y, u_x)`` (the direction
the shaft surface moves for positive spin) and the penetration ``delta = r - c`` (c: the radial
clearance), in contact (``delta > 0``)::

    F_n = k delta + c_d (v . u)      (no pull: F_n >= 0)
    F   = -F_n u - mu s F_n t        (on the rotor)

the normal force of a linear contact stiffness ``k`` with damping ``c_d`` on the approach velocity,
and Coulomb friction ``mu F_n`` opposing the surface's slip, which is forward at the contact
point as long as the shaft spins (``s = tanh(Omega / 1 rad/s)``, set per frame: no friction
without spin). This is the rub model of ROSS (``ross/faults/rubbing.py``: normal stiffness and
damping at the clearance, friction along the tangent opposing the rotation) and of Muszynska,
Rotordynamics (2005), ch. 5, in the form of a support element
(:mod:`~rotor_vib_node.model.supports.base`): placed by a fault
(``rub`` in :mod:`rotor_vib_node.model.faults`), not read from a support's YAML, and with
stiffness 0 until the fault is active. The friction drives backward whirl (tested).

Tangent (exact, the friction factor s held): ``du/dd = t t^T / r``, ``dt/dd = -u t^T / r``,
``dF_n/dd = k u^T + c_d (v . t) t^T / r``, ``dF_n/dv = c_d u^T``; ``dF/dd = -(u + mu s t)
dF_n/dd - F_n (t t^T - mu s u t^T) / r``, ``dF/dv = -(u + mu s t) c_d u^T``.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from .base import ElementKind, GROUND, JOURNAL
from ...jit import njit

CLEARANCE, STIFFNESS, DAMPING, FRICTION, OFFSET_X, OFFSET_Y, SLIDE = range(7)
CODE = 2


@dataclass(frozen=True)
class Rub:
    """A rub's parameters (SI); ``stiffness_N_m`` 0: no contact (inactive)."""

    clearance_m: float
    stiffness_N_m: float = 0.0
    damping_N_s_m: float = 0.0
    friction: float = 0.0
    offset_m: tuple[float, float] = (0.0, 0.0)
    slide: float = 1.0  # tanh(Omega / 1 rad/s), set per frame


def rub_force(params: Rub, d, d_dot) -> np.ndarray:
    """Return the force on the rotor (2,) of the module docstring (the documented reference)."""
    rx, ry = float(d[0]) - params.offset_m[0], float(d[1]) - params.offset_m[1]
    r = math.hypot(rx, ry)
    pen = r - params.clearance_m
    if pen <= 0.0 or params.stiffness_N_m <= 0.0 or r == 0.0:
        return np.zeros(2)
    u = np.array([rx, ry]) / r
    t = np.array([-u[1], u[0]])
    fn = max(0.0, params.stiffness_N_m * pen + params.damping_N_s_m * float(np.dot(d_dot, u)))
    return -fn * (u + params.friction * params.slide * t)


@njit(inline=True)
def kernel_force(par, trig, eph, e, dx, dy, vx, vy):
    """Return the rub force and its exact tangent (module docstring), in compiled form."""
    c, k, cd = par[e, CLEARANCE], par[e, STIFFNESS], par[e, DAMPING]
    mus = par[e, FRICTION] * par[e, SLIDE]
    rx = dx - par[e, OFFSET_X]
    ry = dy - par[e, OFFSET_Y]
    r = math.hypot(rx, ry)
    if k <= 0.0 or r <= c or r == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    ux, uy = rx / r, ry / r
    tx, ty = -uy, ux
    vn = vx * ux + vy * uy
    vt = vx * tx + vy * ty
    fn = k * (r - c) + cd * vn
    if fn <= 0.0:  # separating faster than the stiffness pushes: no pull
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    gx, gy = ux + mus * tx, uy + mus * ty  # F = -fn g
    # dFn/dd = k u^T + cd vt t^T / r
    ax, ay = k * ux + cd * vt * tx / r, k * uy + cd * vt * ty / r
    # dF/dd = -g (dFn/dd)^T - fn (t t^T - mus u t^T) / r
    kxx = -gx * ax - fn * (tx * tx - mus * ux * tx) / r
    kxy = -gx * ay - fn * (tx * ty - mus * ux * ty) / r
    kyx = -gy * ax - fn * (ty * tx - mus * uy * tx) / r
    kyy = -gy * ay - fn * (ty * ty - mus * uy * ty) / r
    # dF/dv = -g cd u^T
    cxx, cxy, cyx, cyy = -gx * cd * ux, -gx * cd * uy, -gy * cd * ux, -gy * cd * uy
    return -fn * gx, -fn * gy, kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy


class RubKind(ElementKind):
    """The rub as an element, a shaft station to ground, placed by a fault (module docstring)."""

    key = 'rub'
    code = CODE
    between = (JOURNAL, GROUND)
    placed_by_faults = True
    n_columns = 7

    def parse(self, f):
        """Refuse: a rub is declared as a fault (``model.faults.rub``), not in a support."""
        raise NotImplementedError('a rub is declared as a fault, not in a support')

    def reference_force(self, params: Rub, d, d_dot, phase, velocity_weight):
        """Return :func:`rub_force` and its tangent by central differences (independent)."""
        F = rub_force(params, d, d_dot)
        T = np.zeros((2, 2))
        hq = 1e-9 + 1e-7 * params.clearance_m
        hv = 1e-6
        for col in (0, 1):
            e = np.zeros(2)
            e[col] = hq
            T[:, col] += (rub_force(params, d + e, d_dot) - rub_force(params, d - e, d_dot)) / (
                2 * hq
            )
            e[col] = hv
            T[:, col] += (
                velocity_weight
                * (rub_force(params, d, d_dot + e) - rub_force(params, d, d_dot - e))
                / (2 * hv)
            )
        return F, T

    def pack(self, params: Rub) -> list[float]:
        """Return the kernel row (columns CLEARANCE ... SLIDE)."""
        row = [0.0] * self.n_columns
        row[CLEARANCE] = params.clearance_m
        row[STIFFNESS] = params.stiffness_N_m
        row[DAMPING] = params.damping_N_s_m
        row[FRICTION] = params.friction
        row[OFFSET_X], row[OFFSET_Y] = params.offset_m
        row[SLIDE] = params.slide
        return row

    kernel_force = staticmethod(kernel_force)
