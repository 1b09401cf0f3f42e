"""The per-iteration nonlinear support forces in one compiled function.

:func:`support_forces` evaluates every support element (ball bearings, eq. 15; squeeze-film
dampers, eqs. 16-17; any kind of :mod:`rotor_vib_node.model.supports`) on the compact vector of
nonlinear DOFs and returns their internal force and tangent. Each kind's compiled ``kernel_force``
lives in the kind's module beside its documented reference; tests check that both give the same
numbers. This module only knows the shared layout (``model/supports/base.py``: ``ek, ed, ep, ea,
en``), how an element's force on its two points enters the internal force and tangent, and the
dispatch on kind codes (:func:`element_force`), which numba needs written out. Without numba (or
with ``ROTOR_VIB_NO_NUMBA=1``) the same Python code runs, slower.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..jit import HAVE_NUMBA, njit  # noqa: F401  (HAVE_NUMBA: re-exported for callers and tests)
from ..model.faults.crack import breathing_factor
from ..model.supports import ball_bearing, KINDS, rub, squeeze_film_damper
from ..model.supports.base import (
    CAGE,
    CAGE_STEP,
    N_PARAMETERS_MAX,
    N_PHASE,
    SHAFT,
    SHAFT_STEP,
    SPIN,
    SPIN_STEP,
)

TWO_PI = 2.0 * math.pi
NAN = math.nan


@njit(inline=True)
def element_force(kind, par, trig, eph, e, dx, dy, vx, vy):
    """Return the force on an element's first point and its derivatives, by kind code.

    The contract is ``base.kernel_force_signature``. One branch per kind of the registry;
    :func:`pack` refuses codes without one.
    """
    if kind == ball_bearing.CODE:
        return ball_bearing.kernel_force(par, trig, eph, e, dx, dy, vx, vy)
    elif kind == squeeze_film_damper.CODE:
        return squeeze_film_damper.kernel_force(par, trig, eph, e, dx, dy, vx, vy)
    elif kind == rub.CODE:
        return rub.kernel_force(par, trig, eph, e, dx, dy, vx, vy)
    return NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN


@njit(inline=True)
def element_force_ex(kind, par, trig, eph, e, dx, dy, vx, vy, ddx, ddy):
    """Return :func:`element_force`'s values, then a defect's excess force and its moment.

    ``ball_bearing.kernel_force_ex``'s last four (the part of the force that varies within the
    step: its excess over the force without the defects, x, y, and its first moment about the
    step's middle; ``ddx, ddy``: the relative displacement's change over the step); zero for
    the kinds without defects.
    """
    if kind == ball_bearing.CODE:
        return ball_bearing.kernel_force_ex(par, trig, eph, e, dx, dy, vx, vy, ddx, ddy)
    fx, fy, kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy = element_force(
        kind, par, trig, eph, e, dx, dy, vx, vy)
    return fx, fy, kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy, 0.0, 0.0, 0.0, 0.0


DISPATCHED_CODES = (ball_bearing.CODE, squeeze_film_damper.CODE, rub.CODE)


@njit
def element_trig(psi, dpsi, angles, ratios, ea, en, trig, eph):
    """Tabulate the rolling elements' cos and sin and the phase table (once per step).

    ``angles``: the rotating angles at the step's end (``ratios``: their speeds / shaft speed),
    ``psi`` and ``dpsi``: the shaft's angle at the step's end and its increment. ``trig[e, 0, i]``
    and ``trig[e, 1, i]``: element e's ``en[e]`` elements equally spaced from its first angle
    ``angles[ea[e, 0]]``; one cos/sin pair, rotated by the fixed pitch angle (angle addition),
    re-anchored every 8 so rounding does not add up. ``eph[e]``: the phase row of
    ``model/supports/base.py``.
    """
    for e in range(ea.shape[0]):
        if ea[e, 0] < 0:
            continue
        k0, k1 = ea[e, 0], ea[e, 1]
        eph[e, CAGE] = angles[k0]
        eph[e, CAGE_STEP] = ratios[k0] * dpsi
        eph[e, SHAFT] = psi
        eph[e, SHAFT_STEP] = dpsi
        if k1 >= 0:
            eph[e, SPIN] = angles[k1]
            eph[e, SPIN_STEP] = ratios[k1] * dpsi
        n = en[e]
        if n == 0:
            continue
        angle = angles[k0]
        step_c = math.cos(TWO_PI / n)
        step_s = math.sin(TWO_PI / n)
        c, s = 1.0, 0.0
        for i in range(n):
            if i % 8 == 0:
                th = angle + TWO_PI * i / n
                c = math.cos(th)
                s = math.sin(th)
            trig[e, 0, i] = c
            trig[e, 1, i] = s
            c, s = c * step_c - s * step_s, s * step_c + c * step_s


@njit(inline=True)
def step_angles(ang, speed_prev, speed, h, ratios, angles, ea, en, trig, eph):
    """Return the shaft's angle at a step's end and its increment; tabulate the rolling elements.

    ``ang`` = [shaft angle, rotating angles...] at the step's start, the speed linear over the
    step (``speed_prev`` to ``speed``: the trapezoid); ``angles`` (out) the rotating angles at its
    end (``ratios``: their speeds per shaft speed), and the tables of :func:`element_trig`.
    """
    dpsi = 0.5 * (speed_prev + speed) * h
    psi = ang[0] + dpsi
    for k in range(angles.shape[0]):
        angles[k] = ang[1 + k] + ratios[k] * dpsi
    element_trig(psi, dpsi, angles, ratios, ea, en, trig, eph)
    return psi, dpsi


@njit
def crack_weights(psi, cp, W):
    """Fill W (nc, 2) with sqrt(r b(theta)) (cos theta, sin theta) per crack; return the active.

    The crack's stiffness factor is ``B = W[c, 0] U_x + W[c, 1] U_y`` (:func:`crack_factor`;
    ``theta = psi + phi_c``, ``cp[c]`` = (loss r, breathing code, crack angle, load angle)); zero
    for a closed or inactive crack.
    """
    active = 0
    for c in range(cp.shape[0]):
        g = 0.0
        theta = psi + cp[c, 2]
        if cp[c, 0] != 0.0 and cp[c, 1] != 0.0:
            g = cp[c, 0] * breathing_factor(theta, cp[c, 3], cp[c, 1])
        w = math.sqrt(max(g, 0.0))
        W[c, 0] = w * math.cos(theta)
        W[c, 1] = w * math.sin(theta)
        if g > 0.0:
            active += 1
    return active


@njit
def crack_factor(psi, cu, cp, B, W):
    """Fill B (nc, 8, 2) with the cracks' stiffness factors at shaft angle psi; return the active.

    Crack c's stiffness loss on its element's 8 DOFs is ``B[c] B[c]^T`` = ``r b(theta) U U^T``
    (``model/faults/crack.py``: ``U = cos theta U_x + sin theta U_y``, ``cu[c]`` = U_x, U_y), with
    the weights of :func:`crack_weights` (filled into W).
    """
    active = crack_weights(psi, cp, W)
    for c in range(cu.shape[0]):
        for i in range(8):
            for k in range(2):
                B[c, i, k] = W[c, 0] * cu[c, 0, i, k] + W[c, 1] * cu[c, 1, i, k]
    return active


@njit
def crack_forces(qn, psi, cd, cu, cp, f, T):
    """Add the breathing cracks' forces and tangents (``model/faults/crack.py``) to f and T.

    Crack c acts on the compact positions ``cd[c]`` (its element's 8 DOFs): internal force
    ``-B B^T q`` with the factor B of :func:`crack_factor`.
    """
    B = np.empty((cd.shape[0], 8, 2))
    if crack_factor(psi, cu, cp, B, np.empty((cd.shape[0], 2))) == 0:
        return
    add_crack_force(B, cd, qn, f)
    for c in range(cd.shape[0]):
        for i in range(8):
            pi = cd[c, i]
            for j in range(8):
                T[pi, cd[c, j]] -= B[c, i, 0] * B[c, j, 0] + B[c, i, 1] * B[c, j, 1]


@njit
def add_crack_force(B, cd, qn, f):
    """Add the cracks' internal force ``-B B^T q`` (factors of :func:`crack_factor`) to f."""
    for c in range(cd.shape[0]):
        b0 = 0.0
        b1 = 0.0
        for j in range(8):
            b0 += B[c, j, 0] * qn[cd[c, j]]
            b1 += B[c, j, 1] * qn[cd[c, j]]
        for i in range(8):
            f[cd[c, i]] -= B[c, i, 0] * b0 + B[c, i, 1] * b1


@njit
def element_forces(qn, vn, trig, eph, ek, ed, ep, vel_weight, f, te):
    """Compute the internal force f (rebuilt) and each element's tangent ``te`` (ne, 2, 2).

    Rolling-element angles and phases given by ``trig`` and ``eph`` (:func:`element_trig`).

    An element's force F on point a (relative state a - b) is the internal force -F on a and +F on
    b; ``te[e]`` = t = dF/dd + vel_weight dF/dd'. The internal force's tangent on the compact
    vector is then ``-sum_e Q_e t_e Q_e^T`` (``Q_e``: +1 on a's DOFs, -1 on b's), which
    :func:`support_forces_core` writes out and the stepping kernel uses as it stands (rank 2 an
    element).
    """
    m = qn.shape[0]
    for i in range(m):
        f[i] = 0.0
    for e in range(ek.shape[0]):
        a0, a1, b0, b1 = ed[e, 0], ed[e, 1], ed[e, 2], ed[e, 3]
        dx, dy, vx, vy = qn[a0], qn[a1], vn[a0], vn[a1]
        if b0 >= 0:
            dx -= qn[b0]
            dy -= qn[b1]
            vx -= vn[b0]
            vy -= vn[b1]
        fx, fy, kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy = element_force(
            ek[e], ep, trig, eph, e, dx, dy, vx, vy
        )
        te[e, 0, 0] = kxx + vel_weight * cxx
        te[e, 0, 1] = kxy + vel_weight * cxy
        te[e, 1, 0] = kyx + vel_weight * cyx
        te[e, 1, 1] = kyy + vel_weight * cyy
        f[a0] -= fx
        f[a1] -= fy
        if b0 >= 0:
            f[b0] += fx
            f[b1] += fy


@njit
def support_forces_core(qn, vn, trig, eph, ek, ed, ep, vel_weight, f, T):
    """Compute the internal force f and tangent T (both rebuilt) on the compact nonlinear vector.

    :func:`element_forces`, the tangent written out: -t on (a, a) and (b, b), +t on (a, b) and
    (b, a).
    """
    te = np.empty((ek.shape[0], 2, 2))
    element_forces(qn, vn, trig, eph, ek, ed, ep, vel_weight, f, te)
    m = qn.shape[0]
    for i in range(m):
        for j in range(m):
            T[i, j] = 0.0
    for e in range(ek.shape[0]):
        a = (ed[e, 0], ed[e, 1])
        b = (ed[e, 2], ed[e, 3])
        for i in range(2):
            for j in range(2):
                t = te[e, i, j]
                T[a[i], a[j]] -= t
                if b[0] >= 0:
                    T[b[i], b[j]] -= t
                    T[a[i], b[j]] += t
                    T[b[i], a[j]] += t


@njit
def trig_table(en):
    """Return an empty (ne, 2, most rolling elements) table for :func:`element_trig`."""
    nmax = 1
    for e in range(en.shape[0]):
        nmax = max(nmax, en[e])
    return np.empty((en.shape[0], 2, nmax))


@njit
def phase_table(en):
    """Return a zeroed (ne, N_PHASE) phase table for :func:`element_trig`."""
    return np.zeros((en.shape[0], N_PHASE))


@njit
def support_forces(qn, vn, psi, dpsi, angles, ratios, tables, vel_weight, f, T):
    """Fill f (m,) and T (m, m) for the compact nonlinear state (qn, vn) and rotating angles.

    ``psi``, ``dpsi``, ``angles``, ``ratios``: as :func:`element_trig`; ``tables``: the
    :class:`SupportTables` (the cracks' among them: :func:`crack_forces`). See the module
    docstring.
    """
    ek, ed, ep, ea, en, cd, cs, cp = tables
    trig = trig_table(en)
    eph = phase_table(en)
    element_trig(psi, dpsi, angles, ratios, ea, en, trig, eph)
    support_forces_core(qn, vn, trig, eph, ek, ed, ep, vel_weight, f, T)
    crack_forces(qn, psi, cd, cs, cp, f, T)


class SupportTables(NamedTuple):
    """The support elements and cracks as the kernel reads them (:func:`pack`); ne elements.

    Updated in place by faults (``RotorSystem.set_crack`` writes ``cp``, a damper's wear ``ep``):
    an engine holding the tables sees the change at its next step.
    """

    ek: np.ndarray  # (ne,) int64: each element's kind code (model/supports, KINDS)
    ed: np.ndarray  # (ne, 4) int64: its compact DOFs (x_a, y_a, x_b, y_b; -1: ground)
    ep: np.ndarray  # (ne, N_PARAMETERS_MAX): its parameters, as its kind packs them
    ea: np.ndarray  # (ne, 2) int64: its rotating-angle slots (-1: none)
    en: np.ndarray  # (ne,) int64: its rolling elements (0: none)
    cd: np.ndarray  # (nc, 8) int64: each crack's compact DOFs
    cs: np.ndarray  # (nc, 2, 8, 2): its stiffness factors U_x and U_y (crack_factor)
    cp: np.ndarray  # (nc, 4): its parameters, zero (closed) until a fault sets them


def pack(elements, nl_dofs, cracks=()) -> SupportTables:
    """Return the kernel's :class:`SupportTables` ``(ek, ed, ep, ea, en, cd, cs, cp)``.

    The element layout is ``model/supports/base.py``'s, from ``RotorSystem.elements`` and the
    nonlinear DOFs that define the compact vector; ``cd, cs, cp`` the cracks' (compact positions,
    stiffness factors U_x and U_y, parameters: :func:`crack_factor`), parameters zero (closed)
    until a fault sets them.
    """
    pos = {int(d): i for i, d in enumerate(nl_dofs)}
    ne = len(elements)
    ek = np.zeros(ne, dtype=np.int64)
    ed = np.full((ne, 4), -1, dtype=np.int64)
    ep = np.zeros((ne, N_PARAMETERS_MAX))
    ea = np.full((ne, 2), -1, dtype=np.int64)
    en = np.zeros(ne, dtype=np.int64)
    for i, e in enumerate(elements):
        if e.kind.code not in DISPATCHED_CODES:
            raise RuntimeError(
                f'support kind {e.kind.key!r} (code {e.kind.code}) has no branch in '
                'solver.kernel.element_force'
            )
        ek[i] = e.kind.code
        ed[i, :2] = [pos[e.a[0]], pos[e.a[1]]]
        if e.b is not None:
            ed[i, 2:] = [pos[e.b[0]], pos[e.b[1]]]
        row = e.kind.pack(e.params)
        ep[i, : len(row)] = row
        if e.angle_slot is not None:
            n_angles = len(e.kind.angle_ratios(e.params))
            ea[i, :n_angles] = e.angle_slot + np.arange(n_angles)
            en[i] = e.kind.rolling_elements(e.params)
    nc = len(cracks)
    cd = np.zeros((nc, 8), dtype=np.int64)
    cs = np.zeros((nc, 2, 8, 2))
    cp = np.zeros((nc, 4))
    for c, crack in enumerate(cracks):
        cd[c] = [pos[int(d)] for d in crack.dofs]
        cs[c] = crack.U
    return SupportTables(ek, ed, ep, ea, en, cd, cs, cp)


def check_dispatch() -> None:
    """Every registered kind has a branch in :func:`element_force`.

    Tested; a new kind without one fails.
    """
    missing = [k.key for k in KINDS if k.code not in DISPATCHED_CODES]
    if missing:
        raise RuntimeError(f'support kinds without a kernel branch: {", ".join(missing)}')
