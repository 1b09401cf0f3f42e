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
def _sommerfeld_end(theta, eps, a):
    """(f1, f2, f3) antiderivatives of the Sommerfeld integrals at the arc end theta (model/sfd.py)."""
    k = math.floor(theta / TWO_PI + 0.5)
    tr = theta - TWO_PI * k
    p = 2.0 * math.atan2(a * math.sin(0.5 * tr), math.cos(0.5 * tr)) + TWO_PI * k
    sp = math.sin(p)
    cp = math.cos(p)
    s2 = 2.0 * sp * cp
    return (p / 2.0 + s2 / 4.0 - 2.0 * eps * sp + eps * eps * p, sp * sp / 2.0 + eps * cp, p / 2.0 - s2 / 4.0)


@njit(cache=True)
def _sfd(x, y, vx, vy, R, L, C, mu, full, kc):
    """Damper force (model/sfd.py: sfd_force) in scalar form; the same formulas, fewer transcendental calls."""
    fx, fy, _, _, _, _, _, _, _ = _sfd_tangent(x, y, vx, vy, R, L, C, mu, full, kc)
    return fx, fy


@njit(cache=True)
def _sfd_tangent(x, y, vx, vy, R, L, C, mu, full, kc):
    """Damper force and its derivatives: (fx, fy, dvxx, dvxy, dvyx, dvyy, kpxx, kpxy, kpyy).

    Velocity derivative, exact: in the frame along the eccentricity F = -s [[I1, I2], [I2, I3]] v, and
    the film's ends move with v but the pressure vanishes there (the integrand carries the factor
    ``v_r cos + v_t sin``, zero at the ends), so by Leibniz' rule dF/dv = -s U [[I1, I2], [I2, I3]] U^T
    (U = [u_r u_t]). Position derivative: only the contact penalty's, ``-1.5 k_c sqrt(e - C) u_r u_r^T``;
    the film's (about s I' v / C, 1e-3 of the mass term of the ring's Newton matrix at whirl speeds of
    this rotor) is left out of the tangent, which only slows Newton a little: the residual is exact."""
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
    a = math.sqrt((1.0 - eps) / (1.0 + eps))
    a1, a2, a3 = _sommerfeld_end(t1, eps, a)
    b1, b2, b3 = _sommerfeld_end(t2, eps, a)
    w = 1.0 - eps * eps
    sw = math.sqrt(w)
    i1 = (b1 - a1) / (w * w * sw)
    i2 = (b2 - a2) / (w * w)
    i3 = (b3 - a3) / (w * sw)
    scale = mu * R * (L / C) ** 3
    fr = -scale * (i1 * vr + i2 * vt)
    ft = -scale * (i2 * vr + i3 * vt)
    kp = 0.0
    if e > C:
        d = e - C
        sd = math.sqrt(d)
        fr -= kc * d * sd
        kp = 1.5 * kc * sd
    # dF/dv = -scale U I U^T, U = [[urx, utx], [ury, uty]]
    m11 = i1 * urx + i2 * utx
    m12 = i1 * ury + i2 * uty
    m21 = i2 * urx + i3 * utx
    m22 = i2 * ury + i3 * uty
    dvxx = -scale * (urx * m11 + utx * m21)
    dvxy = -scale * (urx * m12 + utx * m22)
    dvyx = -scale * (ury * m11 + uty * m21)
    dvyy = -scale * (ury * m12 + uty * m22)
    return (fr * urx + ft * utx, fr * ury + ft * uty, dvxx, dvxy, dvyx, dvyy,
            -kp * urx * urx, -kp * urx * ury, -kp * ury * ury)


@njit(cache=True)
def ball_trig(cages, bp, trig):
    """cos and sin of every ball's angle, trig[k, 0, i] and trig[k, 1, i] for bearing k (once per step):
    one cos/sin pair of the cage angle, rotated by the balls' fixed pitch angles (angle addition)."""
    for k in range(bp.shape[0]):
        nballs = int(bp[k, 2])
        cc = math.cos(cages[k])
        sc = math.sin(cages[k])
        step_c = math.cos(TWO_PI / nballs)
        step_s = math.sin(TWO_PI / nballs)
        c, s = cc, sc
        for i in range(nballs):
            if i % 8 == 0:   # re-anchor every 8 balls so rounding does not accumulate
                th = cages[k] + TWO_PI * i / nballs
                c = math.cos(th)
                s = math.sin(th)
            trig[k, 0, i] = c
            trig[k, 1, i] = s
            c, s = c * step_c - s * step_s, s * step_c + c * step_s


@njit(cache=True)
def support_forces_core(qn, vn, trig, bj, br, bp, dr, dp, vel_weight, f, T, Td):
    """Forces f and tangent T (rebuilt) on the compact nonlinear vector, ball angles given by ``trig``
    (:func:`ball_trig`). Bearing tangents exact; damper tangents analytic in velocity and contact
    (:func:`_sfd_tangent`), also written to ``Td`` (nd, 2, 2)."""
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
            c = trig[k, 0, i]
            s = trig[k, 1, i]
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
        fx, fy, dxx, dxy, dyx, dyy, pxx, pxy, pyy = _sfd_tangent(x, y, vx, vy, R, L, C, mu, full, kc)
        f[rx] -= fx
        f[ry] -= fy
        # internal force -F: tangent -(dF/dq + vel_weight dF/dv)
        Td[k, 0, 0] = -(pxx + vel_weight * dxx)
        Td[k, 0, 1] = -(pxy + vel_weight * dxy)
        Td[k, 1, 0] = -(pxy + vel_weight * dyx)
        Td[k, 1, 1] = -(pyy + vel_weight * dyy)
        T[rx, rx] += Td[k, 0, 0]
        T[rx, ry] += Td[k, 0, 1]
        T[ry, rx] += Td[k, 1, 0]
        T[ry, ry] += Td[k, 1, 1]


@njit(cache=True)
def support_forces(qn, vn, cages, bj, br, bp, dr, dp, vel_weight, f, T):
    """Fill f (m,) and T (m, m) for the compact nonlinear state (qn, vn) and cage angles; module docstring."""
    nmax = 1
    for k in range(bp.shape[0]):
        nmax = max(nmax, int(bp[k, 2]))
    trig = np.empty((bp.shape[0], 2, nmax))
    ball_trig(cages, bp, trig)
    Td = np.empty((dr.shape[0], 2, 2))
    support_forces_core(qn, vn, trig, bj, br, bp, dr, dp, vel_weight, f, T, Td)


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
