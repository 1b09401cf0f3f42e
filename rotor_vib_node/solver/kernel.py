"""The per-iteration nonlinear support forces in one compiled function.

:func:`support_forces` evaluates every ball bearing (eq. 15) and squeeze-film damper (eqs. 16-17) on
the compact vector of nonlinear DOFs and returns their internal force and tangent. It repeats the
formulas of :mod:`rotor_vib_node.model.bearings` and :mod:`rotor_vib_node.model.sfd` in scalar form so
that numba can compile it (``nopython``, cached on disk after the first use); tests check that both
give the same numbers. Without numba (or with ``ROTOR_VIB_NO_NUMBA=1``) the same Python code runs,
slower. Parameter arrays (float64 unless stated):

* bearings ``bj`` (nb, 2) int: journal x/y positions in the compact vector; ``br`` (nb, 2) int: ring;
  ``bp`` (nb, 3): clearance_m, C_b (N/m^1.5), n_balls
* dampers ``dr`` (nd, 2) int: ring positions; ``dp`` (nd, 6): radius, length, clearance, viscosity,
  full_film (0/1), contact stiffness
"""
from __future__ import annotations

import math
import os

import numpy as np

try:  # pragma: no cover - exercised by whichever path is installed
    if os.environ.get("ROTOR_VIB_NO_NUMBA") == "1":
        raise ImportError
    from numba import njit

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    HAVE_NUMBA = False

    def njit(*args, **kwargs):
        def wrap(f):
            return f
        return wrap if not (args and callable(args[0])) else args[0]

from ..model.sfd import EPS_CAP, EPS_KNEE

TWO_PI = 2.0 * math.pi


@njit(cache=True)
def _psi(theta, eps):
    k = math.floor(theta / TWO_PI + 0.5)
    tr = theta - TWO_PI * k
    a = math.sqrt((1.0 - eps) / (1.0 + eps))
    return 2.0 * math.atan2(a * math.sin(0.5 * tr), math.cos(0.5 * tr)) + TWO_PI * k


@njit(cache=True)
def _sfd(x, y, vx, vy, R, L, C, mu, full, kc):
    e = math.hypot(x, y)
    if e > 1e-15 * C:
        urx, ury = x / e, y / e
    else:
        urx, ury = 1.0, 0.0
    utx, uty = -ury, urx
    vr = vx * urx + vy * ury
    vt = vx * utx + vy * uty
    eps = e / C
    if eps > EPS_KNEE:
        span = EPS_CAP - EPS_KNEE
        eps = EPS_KNEE + span * math.tanh((eps - EPS_KNEE) / span)
    if full > 0.5:
        t1, t2 = 0.0, TWO_PI
    else:
        t1 = math.atan2(vt, vr) + 0.5 * math.pi
        t2 = t1 + math.pi
    p1 = _psi(t1, eps)
    p2 = _psi(t2, eps)
    w = 1.0 - eps * eps
    i1 = ((p2 / 2.0 + math.sin(2.0 * p2) / 4.0 - 2.0 * eps * math.sin(p2) + eps * eps * p2)
          - (p1 / 2.0 + math.sin(2.0 * p1) / 4.0 - 2.0 * eps * math.sin(p1) + eps * eps * p1)) / w ** 2.5
    i2 = ((math.sin(p2) ** 2 / 2.0 + eps * math.cos(p2)) - (math.sin(p1) ** 2 / 2.0 + eps * math.cos(p1))) / w ** 2
    i3 = ((p2 / 2.0 - math.sin(2.0 * p2) / 4.0) - (p1 / 2.0 - math.sin(2.0 * p1) / 4.0)) / w ** 1.5
    scale = mu * R * L ** 3 / C ** 3
    fr = -scale * (i1 * vr + i2 * vt)
    ft = -scale * (i2 * vr + i3 * vt)
    if e > C:
        fr -= kc * (e - C) ** 1.5
    return fr * urx + ft * utx, fr * ury + ft * uty


@njit(cache=True)
def support_forces(qn, vn, cages, bj, br, bp, dr, dp, vel_weight, f, T):
    """Fill f (m,) and T (m, m) (zeroed here) for the compact nonlinear state (qn, vn); module docstring."""
    m = qn.shape[0]
    for i in range(m):
        f[i] = 0.0
        for j in range(m):
            T[i, j] = 0.0
    for k in range(bj.shape[0]):
        jx, jy = bj[k, 0], bj[k, 1]
        rx, ry = br[k, 0], br[k, 1]
        gap, cb, nballs = bp[k, 0], bp[k, 1], int(bp[k, 2])
        dx = qn[jx] - qn[rx]
        dy = qn[jy] - qn[ry]
        fx = fy = 0.0
        kxx = kxy = kyy = 0.0
        for i in range(nballs):
            th = cages[k] + TWO_PI * i / nballs
            c = math.cos(th)
            s = math.sin(th)
            d = dx * c + dy * s - gap
            if d > 0.0:
                sd = math.sqrt(d)
                mag = cb * d * sd
                fx -= mag * c
                fy -= mag * s
                kd = 1.5 * cb * sd
                kxx += kd * c * c
                kxy += kd * c * s
                kyy += kd * s * s
        # internal force: journal gets -F, ring +F; tangent d(f_journal)/d(dx) = +k (F = -k d)
        f[jx] -= fx
        f[jy] -= fy
        f[rx] += fx
        f[ry] += fy
        T[jx, jx] += kxx
        T[jx, jy] += kxy
        T[jy, jx] += kxy
        T[jy, jy] += kyy
        T[rx, rx] += kxx
        T[rx, ry] += kxy
        T[ry, rx] += kxy
        T[ry, ry] += kyy
        T[jx, rx] -= kxx
        T[jx, ry] -= kxy
        T[jy, rx] -= kxy
        T[jy, ry] -= kyy
        T[rx, jx] -= kxx
        T[rx, jy] -= kxy
        T[ry, jx] -= kxy
        T[ry, jy] -= kyy
    for k in range(dr.shape[0]):
        rx, ry = dr[k, 0], dr[k, 1]
        R, L, C, mu, full, kc = dp[k, 0], dp[k, 1], dp[k, 2], dp[k, 3], dp[k, 4], dp[k, 5]
        x, y, vx, vy = qn[rx], qn[ry], vn[rx], vn[ry]
        fx, fy = _sfd(x, y, vx, vy, R, L, C, mu, full, kc)
        f[rx] -= fx
        f[ry] -= fy
        hq = 1e-7 * C
        hv = max(1e-7 * C * 1000.0, 1e-7 * (abs(vx) + abs(vy)))
        gx, gy = _sfd(x + hq, y, vx, vy, R, L, C, mu, full, kc)
        T[rx, rx] -= (gx - fx) / hq
        T[ry, rx] -= (gy - fy) / hq
        gx, gy = _sfd(x, y + hq, vx, vy, R, L, C, mu, full, kc)
        T[rx, ry] -= (gx - fx) / hq
        T[ry, ry] -= (gy - fy) / hq
        gx, gy = _sfd(x, y, vx + hv, vy, R, L, C, mu, full, kc)
        T[rx, rx] -= vel_weight * (gx - fx) / hv
        T[ry, rx] -= vel_weight * (gy - fy) / hv
        gx, gy = _sfd(x, y, vx, vy + hv, R, L, C, mu, full, kc)
        T[rx, ry] -= vel_weight * (gx - fx) / hv
        T[ry, ry] -= vel_weight * (gy - fy) / hv


def pack(bearings, dampers, nl_dofs):
    """Parameter arrays for :func:`support_forces` from RotorSystem's BearingData / DamperData."""
    pos = {int(d): i for i, d in enumerate(nl_dofs)}
    nb, nd = len(bearings), len(dampers)
    bj = np.zeros((nb, 2), dtype=np.int64)
    br = np.zeros((nb, 2), dtype=np.int64)
    bp = np.zeros((nb, 3))
    for k, b in enumerate(bearings):
        bj[k] = [pos[b.journal[0]], pos[b.journal[1]]]
        br[k] = [pos[b.ring[0]], pos[b.ring[1]]]
        bp[k] = [b.clearance_m, b.contact_stiffness_N_m1_5, b.n_balls]
    dr = np.zeros((nd, 2), dtype=np.int64)
    dp = np.zeros((nd, 6))
    for k, d in enumerate(dampers):
        dr[k] = [pos[d.ring[0]], pos[d.ring[1]]]
        dp[k] = [d.radius_m, d.length_m, d.clearance_m, d.viscosity_Pa_s, 1.0 if d.cavitation == "full" else 0.0,
                 d.contact_stiffness_N_m1_5]
    return bj, br, bp, dr, dp
