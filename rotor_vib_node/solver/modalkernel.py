"""The compiled exponential (modal) stepping kernel: the linear part exact, Newton on contacts.

:func:`run_modal_steps` advances the model of :mod:`rotor_vib_node.solver.modal` (its derivation
is there) by ``n_steps`` steps of ``h``. The state is carried in the modal coordinates ``z`` of the
linear system prepared at ``speed_ref`` (complex, one of each conjugate pair, ``r`` of them); the
physical ``q, v, a`` go in and come out at the call's ends. A step:

1. the modal load at the step's end (unbalance, maneuver and static loads, ``Bm F``), and the
   small linear terms the prepared modes lack (``E4``: :func:`~.modal.missing_terms`), held over
   the step at their value at its start;
2. the free response ``z_hat = e^(lambda h) z + cm p_(n-1) + c0 p_n + c1 p_(n+1)`` (the loads'
   quadratic through the three steps, :func:`~.modal.load_weights`; the contacts' part of
   ``p_(n+1)`` left out) and the contact DOFs' displacement and velocity it gives, ``u_hat,
   v_hat``;
3. Newton on the support elements' end forces ``f``: ``u = u_hat - Hu f``, ``v = v_hat - Hv f``,
   ``R(f) = g(u, v) - f`` (``g``: the elements' internal force, less the reference springs the
   modes hold), its matrix ``I + g_u Hu + g_v Hv`` from the elements' 2 x 2 tangents, factored
   when stale and kept across steps while it converges (chord iterations); a breathing crack,
   linear in the displacement, condensed into ``Hu`` and ``u_hat`` exactly
   (:func:`_crack_condense`). The part of ``g`` that varies inside the step (a ball crossing a
   spall: its mean's excess ``xa`` and first moment ``xb``, :func:`contact_forces`) moves ``u``
   by ``- Ga xa - Gb xb``, taken at the last iterate. It stops when the displacement increment
   (``Hu df`` and that part's change) times the iteration's contraction rate (measured on the
   current matrix, kept across steps and calls, 1 on a fresh one: CVODE's Newton test) is below
   ``qtol`` (relative);
4. ``z = z_hat - c1 B_P (f - xa) - wa B_P xa - wb B_P xb`` (the samples' part kept for the next
   two steps; :func:`~.modal.moment_weights`); the outputs.

It returns 0, or the 1-based number of the step that did not converge (the state arrays then hold
the last converged step, as :func:`rotor_vib_node.solver.fastkernel.run_steps`). Run without numba
it is the same Python code.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .fastkernel import _lu_factor, _lu_solve, CHORD_ITERATIONS, TWO_PI
from .kernel import (
    add_crack_force, crack_factor, element_force_ex, element_trig, phase_table, step_angles,
    trig_table,
)
from ..jit import njit, parallel_njit, prange


class Modes(NamedTuple):
    """The prepared propagator of one speed and step (:func:`~.modal.prepare_modes`).

    ``r`` kept modes (one of each conjugate pair), ``n`` DOF, ``m`` compact nonlinear DOFs,
    ``n_out`` / ``n_acc`` output rows. Complex quantities are split into real and imaginary parts
    (suffixes r, i) and the projections are stored transposed, mode by mode (``(r, rows)``), so
    every product is a sum of contiguous rows scaled by one mode's coordinate: independent
    updates the compiler vectorises, instead of complex dot products whose sums wait on each
    term.
    """

    lr: np.ndarray  # (r,) eigenvalues, real part, 1/s
    li: np.ndarray  # (r,) and imaginary part
    er: np.ndarray  # (r,) exp(lambda h)
    ei: np.ndarray
    cmr: np.ndarray  # (r,) weight of the load a step before the step's start, s
    cmi: np.ndarray
    c0r: np.ndarray  # (r,) of the load at the step's start, s
    c0i: np.ndarray
    c1r: np.ndarray  # (r,) and at its end, s (modal.load_weights)
    c1i: np.ndarray
    war: np.ndarray  # (r,) weight of a load's mean over the step, s (modal.moment_weights)
    wai: np.ndarray
    wbr: np.ndarray  # (r,) and of its first moment about the step's middle, s
    wbi: np.ndarray
    Wq: np.ndarray  # (r, n) complex: z = Wq q + Wv v
    Wv: np.ndarray  # (r, n) complex
    Bm: np.ndarray  # (r, n) complex: modal load per unit force, 1/kg
    BPr: np.ndarray  # (m, r) Bm's columns of the compact DOFs, transposed
    BPi: np.ndarray
    Vbr: np.ndarray  # (r, 2 m) the compact DOFs' displacement, then velocity: Re(z Vb)
    Vbi: np.ndarray
    HuT: np.ndarray  # (m, m) compact displacement at the step's end per unit end force, m/N (T)
    HvT: np.ndarray  # (m, m) and velocity, m/(N s)
    GaT: np.ndarray  # (m, m) the same per unit of a load's mean over the step, less HuT, m/N (T)
    GvaT: np.ndarray  # (m, m) and velocity, m/(N s)
    GbT: np.ndarray  # (m, m) per unit of its first moment, m/N (T)
    GvbT: np.ndarray  # (m, m) and velocity, m/(N s)
    Vqr: np.ndarray  # (r, n) q = Re(z Vq) (the pair's weight 2 folded in)
    Vqi: np.ndarray
    Vvr: np.ndarray  # (r, n) v = Re(z Vv)
    Vvi: np.ndarray
    Vor: np.ndarray  # (r, n_proj) the displacement outputs that are projected from the modes
    Voi: np.ndarray
    op: np.ndarray  # (n_proj,) their places among the n_out displacement outputs
    oj: np.ndarray  # (n_out,) the contact DOF a displacement output reads (the Newton's), or -1
    Var: np.ndarray  # (r, n_acc) acceleration outputs: Re(z' Va)
    Vai: np.ndarray
    ks: np.ndarray  # (ne,) reference spring of each element the modes hold, N/m


class ModalRotor(NamedTuple):
    """One rotor for :func:`run_modal_steps` (the physical state, updated in place)."""

    q: np.ndarray  # (n,) m
    v: np.ndarray  # (n,) m/s
    a: np.ndarray  # (n,) m/s^2
    ang: np.ndarray  # (1 + nb,) spin angle, then the cage angles, rad
    speed0: float  # rad/s at the call's start
    speed1: float  # and at its end
    unb_a: np.ndarray  # (n,) unbalance force per unit speed^2 along cos(psi), N s^2
    unb_b: np.ndarray  # (n,) and along sin(psi)
    speed_ref: float  # the speed the modes were prepared at, rad/s
    hist: np.ndarray  # (history_size(m, mN),) contact forces a step before the state's and at
    #                   it, N; their spacing, s (0: no history: the call starts from the state's
    #                   own forces); the Newton's matrix and its contraction rate (HISTORY_* below)
    out: np.ndarray  # (n_steps, n_out + n_acc + 2) outputs, speed, angle after each step
    stats: np.ndarray  # (3,) Newton iterations in total, most in one step, factorings


# the Newton's matrix carried from call to call in the history, after the forces and their spacing:
# whether it holds one (1.0; 0.0: factor at the first iteration), the contraction rate measured on
# it and the last increment, then its LU factors (mN x mN) and pivots; without them each call (a
# 1 ms frame) began with a factoring and about 15 more iterations (while its contraction rate was
# unknown): 0.15 iterations a step in 100-step calls at 20 us
HISTORY_MATRIX, HISTORY_RATE, HISTORY_INCREMENT, HISTORY_LU = 1, 2, 3, 4


def history_size(m: int, mN: int) -> int:
    """Return the length of a rotor's history for ``m`` compact and ``mN`` elements' DOFs."""
    return 2 * m + HISTORY_LU + mN * mN + mN


class ModalHeld(NamedTuple):
    """The linear terms the modes lack, and the held loads, over a call."""

    # (4, rE, rE) the modal load of the terms the modes lack (:func:`~.modal.missing_terms`) on
    # the first rE modes, by rows of their real and imaginary parts: pE = Er^T zr + Ei^T zi
    # with [Er_r, Er_i, Ei_r, Ei_i] (rE = 0: none)
    E4: np.ndarray
    F0: np.ndarray  # (n,) held force, N
    F1: np.ndarray  # (n,) its part per unit spin speed, N s/rad
    cage_ratios: np.ndarray  # (nb,) rotating angles' speeds per shaft speed
    nl: np.ndarray  # (m,) compact DOFs' indices


@njit
def contact_forces(qn, vn, trig, eph, ek, ed, ep, ks, cd, Bc, cracked, f, tk, tc, xa, xb, q0):
    """Set f (m) to the compact internal force less the reference springs; tk, tc: tangents.

    Element e's force on its point a (``kernel.element_force_ex``) plus ``ks[e] d`` (the spring
    the modes hold, taken out again); ``tk[e] = dF/dd + ks I``, ``tc[e] = dF/dd'``. The cracks'
    ``-B B^T q`` on their compact positions where ``cracked``. ``xa``, ``xb``: the part of f that
    varies within the step (a ball crossing a spall), its mean's excess over the force at the
    step's end and its first moment (``ball_bearing.kernel_force_ex``, with the displacement's
    change over the step from ``q0``, the compact positions at its start); returns whether any
    is not zero.
    """
    for i in range(f.shape[0]):
        f[i] = 0.0
        xa[i] = 0.0
        xb[i] = 0.0
    varying = False
    for e in range(ek.shape[0]):
        a0, a1, b0, b1 = ed[e, 0], ed[e, 1], ed[e, 2], ed[e, 3]
        dx, dy, vx, vy = qn[a0], qn[a1], vn[a0], vn[a1]
        ddx, ddy = dx - q0[a0], dy - q0[a1]
        if b0 >= 0:
            dx -= qn[b0]
            dy -= qn[b1]
            vx -= vn[b0]
            vy -= vn[b1]
            ddx -= qn[b0] - q0[b0]
            ddy -= qn[b1] - q0[b1]
        fx, fy, kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy, ax, ay, bx, by = element_force_ex(
            ek[e], ep, trig, eph, e, dx, dy, vx, vy, ddx, ddy
        )
        if ax != 0.0 or ay != 0.0 or bx != 0.0 or by != 0.0:
            varying = True
            xa[a0] -= ax
            xa[a1] -= ay
            xb[a0] -= bx
            xb[a1] -= by
            if b0 >= 0:
                xa[b0] += ax
                xa[b1] += ay
                xb[b0] += bx
                xb[b1] += by
        fx += ks[e] * dx
        fy += ks[e] * dy
        tk[e, 0, 0] = kxx + ks[e]
        tk[e, 0, 1] = kxy
        tk[e, 1, 0] = kyx
        tk[e, 1, 1] = kyy + ks[e]
        tc[e, 0, 0] = cxx
        tc[e, 0, 1] = cxy
        tc[e, 1, 0] = cyx
        tc[e, 1, 1] = cyy
        f[a0] -= fx
        f[a1] -= fy
        if b0 >= 0:
            f[b0] += fx
            f[b1] += fy
    if cracked:
        add_crack_force(Bc, cd, qn, f)
    return varying


@njit
def _jacobian(ed, tk, tc, HuT, HvT, cd, Bc, cracked, J, rows):
    """Set J = I + g_u Hu + g_v Hv (``g_u = -sum_e Q_e tk_e Q_e^T - B B^T``, module doc).

    ``HuT``, ``HvT``: Hu and Hv transposed.
    """
    m = J.shape[0]
    for r in range(m):
        for c in range(m):
            J[r, c] = 1.0 if r == c else 0.0
    for e in range(ed.shape[0]):
        a0, a1, b0, b1 = ed[e, 0], ed[e, 1], ed[e, 2], ed[e, 3]
        for c in range(m):  # rows[k] = Q_e^T Hu (k = 0, 1) and Q_e^T Hv (k = 2, 3)
            rows[0, c] = HuT[c, a0] - (HuT[c, b0] if b0 >= 0 else 0.0)
            rows[1, c] = HuT[c, a1] - (HuT[c, b1] if b1 >= 0 else 0.0)
            rows[2, c] = HvT[c, a0] - (HvT[c, b0] if b0 >= 0 else 0.0)
            rows[3, c] = HvT[c, a1] - (HvT[c, b1] if b1 >= 0 else 0.0)
        for i in range(2):
            ai = ed[e, i]
            bi = ed[e, 2 + i]
            for c in range(m):
                t = (tk[e, i, 0] * rows[0, c] + tk[e, i, 1] * rows[1, c]
                     + tc[e, i, 0] * rows[2, c] + tc[e, i, 1] * rows[3, c])
                J[ai, c] -= t
                if bi >= 0:
                    J[bi, c] += t
    if cracked:
        for cr in range(cd.shape[0]):
            for k in range(2):
                for c in range(m):
                    acc = 0.0
                    for j in range(8):
                        acc += Bc[cr, j, k] * HuT[c, cd[cr, j]]
                    for i in range(8):
                        J[cd[cr, i], c] -= Bc[cr, i, k] * acc


@njit
def _crack_projections(HuT, HvT, cd, cs, mN):
    """Project the cracks' factors U_x, U_y (``cs``) through Hu and Hv once a call.

    Column j = 2 c + k of crack c's factor ``B = W_x U_x + W_y U_y`` (``kernel.crack_weights``):
    ``UH[a, j] = U_a[:, k]^T Hu[cd[c], :mN]``, ``HU[a, :, j] = Hu[:mN, cd[c]] U_a[:, k]`` (HV:
    Hv's),
    ``UU[a, b, j, j2] = U_a[:, k]^T Hu[cd[c], cd[c2]] U_b[:, k2]``: a step's condensation
    (:func:`_crack_condense`) combines them by the cracks' weights. ``HuT[c, j] = Hu[j, c]``.
    """
    p = 2 * cd.shape[0]
    UH = np.zeros((2, p, mN))
    HU = np.zeros((2, mN, p))
    HV = np.zeros((2, mN, p))
    UU = np.zeros((2, 2, p, p))
    for j in range(p):
        c, k = j // 2, j % 2
        for a in range(2):
            for i in range(8):
                u = cs[c, a, i, k]
                d = cd[c, i]
                for col in range(mN):
                    UH[a, j, col] += u * HuT[col, d]
                    HU[a, col, j] += HuT[d, col] * u
                    HV[a, col, j] += HvT[d, col] * u
                for j2 in range(p):
                    c2, k2 = j2 // 2, j2 % 2
                    for b in range(2):
                        acc = 0.0
                        for i2 in range(8):
                            acc += HuT[cd[c2, i2], d] * cs[c2, b, i2, k2]
                        UU[a, b, j, j2] += u * acc
    return UH, HU, HV, UU


@njit
def _crack_condense(Wc, Bc, UH, HU, HV, UU, cd, ub, m, mN, S, spiv, Sinv, BtH, Xu, Xv, btu,
                    uN, vN, unit, col_):
    """Fold the open cracks into the elements' Newton (exact: their force is linear).

    A crack's force on its compact positions is ``f_C = -B y``, ``y = B^T u_C`` (``B``: the
    cracks' factors at the step's end, p = 2 a crack), and ``u = u_hat - Hu f``. So
    ``S y = B^T (u_hat_C - Hu_CN f_N)``, ``S = I - B^T Hu_CC B``, and on the elements' DOFs
    ``u_N = u_hat_N + X B^T u_hat_C - (Hu_NN + X B^T Hu_CN) f_N`` with ``X = Hu_NC B S^-1``
    (and v with Hv for Hu in X). Sets the free uN, vN (in: the elements' rows of u_hat, v_hat),
    X (Xu, Xv), ``S^-1``, ``B^T Hu_CN`` (BtH) and ``B^T u_hat_C`` (btu): the Newton applies the
    condensed ``Hu_NN + X B^T Hu_CN`` as its two terms (:func:`_influence`), and forms it only to
    factor its matrix (:func:`_condensed`); :func:`_crack_forces` follows. From the call's
    :func:`_crack_projections` (``unit``, ``col_``: scratch of p).
    """
    p = 2 * cd.shape[0]
    for j in range(p):
        c, k = j // 2, j % 2
        wx, wy = Wc[c, 0], Wc[c, 1]
        acc = 0.0
        for i in range(8):
            acc += Bc[c, i, k] * ub[cd[c, i]]
        btu[j] = acc
        for col in range(mN):
            BtH[j, col] = wx * UH[0, j, col] + wy * UH[1, j, col]
        for j2 in range(p):
            c2 = j2 // 2
            acc = 0.0
            for a in range(2):
                for b in range(2):
                    acc += Wc[c, a] * Wc[c2, b] * UU[a, b, j, j2]
            S[j, j2] = (1.0 if j == j2 else 0.0) - acc
    _lu_factor(S, spiv)
    for j2 in range(p):  # S^-1 column by column (p = 2 a crack)
        for j in range(p):
            unit[j] = 1.0 if j == j2 else 0.0
        _lu_solve(S, spiv, unit, col_)
        for j in range(p):
            Sinv[j, j2] = col_[j]
    for r in range(mN):  # X = (Hu_NC B) S^-1, with Hu_NC B = W_x HU_x + W_y HU_y
        for j in range(p):
            au = 0.0
            av = 0.0
            for j2 in range(p):
                c2 = j2 // 2
                hu = Wc[c2, 0] * HU[0, r, j2] + Wc[c2, 1] * HU[1, r, j2]
                hv = Wc[c2, 0] * HV[0, r, j2] + Wc[c2, 1] * HV[1, r, j2]
                au += hu * Sinv[j2, j]
                av += hv * Sinv[j2, j]
            Xu[r, j] = au
            Xv[r, j] = av
    for r in range(mN):
        au = 0.0
        av = 0.0
        for a in range(p):
            au += Xu[r, a] * btu[a]
            av += Xv[r, a] * btu[a]
        uN[r] += au
        vN[r] += av


@njit
def _condensed(HuN, HvN, Xu, Xv, BtH, p, HuC, HvC):
    """Set HuC, HvC (transposed) to ``Hu_NN + X B^T Hu_CN`` and Hv's (:func:`_crack_condense`)."""
    mN = HuN.shape[0]
    for c in range(mN):
        for r in range(mN):
            HuC[c, r] = HuN[c, r]
            HvC[c, r] = HvN[c, r]
    for a in range(p):
        for c in range(mN):
            bh = BtH[a, c]
            for r in range(mN):
                HuC[c, r] += Xu[r, a] * bh
                HvC[c, r] += Xv[r, a] * bh


@njit
def _influence(HT, X, BtH, p, f, out, sign):
    """Add ``sign H' f`` to out: ``H' = H + X B^T Hu_CN`` (p = 0: H; HT: H transposed)."""
    n = out.shape[0]
    for c in range(n):
        fc = sign * f[c]
        for j in range(n):
            out[j] += HT[c, j] * fc
    for a in range(p):
        t = 0.0
        for c in range(n):
            t += BtH[a, c] * f[c]
        t *= sign
        for j in range(n):
            out[j] += X[j, a] * t


@njit
def _crack_forces(mN, cd, Bc, Sinv, BtH, btu, f):
    """Add the open cracks' forces ``-B y`` to f, ``y = S^-1 (B^T u_hat_C - B^T Hu_CN f_N)``."""
    p = 2 * cd.shape[0]
    for a in range(p):
        y = 0.0
        for b in range(p):
            acc = btu[b]
            for c in range(mN):
                acc -= BtH[b, c] * f[c]
            y += Sinv[a, b] * acc
        ca, ka = a // 2, a % 2
        for i in range(8):
            f[cd[ca, i]] -= Bc[ca, i, ka] * y


@njit(inline=True)
def _wrap(x):
    """Return ``x % 2 pi`` for an angle a step past [0, 2 pi) (exact: Sterbenz), else by fmod."""
    if x >= TWO_PI:
        x -= TWO_PI
        return x if x < TWO_PI else x % TWO_PI
    if x < 0.0:
        return x % TWO_PI
    return x


@njit
def _project(Tr, Ti, zr, zi, out):
    """Set out = Re(z T) = zr Tr - zi Ti (T: (r, rows), by rows of T: the loop vectorises)."""
    for c in range(out.shape[0]):
        out[c] = 0.0
    for k in range(Tr.shape[0]):
        a = zr[k]
        b = zi[k]
        for c in range(out.shape[0]):
            out[c] += Tr[k, c] * a - Ti[k, c] * b


@njit
def _spread(Pr, Pi, f, sr, si, sign):
    """Add ``sign Bm_P f`` to (sr, si) (P: (m, r), Bm_P's transpose); ``sign`` 0: set it."""
    if sign == 0.0:
        for k in range(sr.shape[0]):
            sr[k] = 0.0
            si[k] = 0.0
        sign = 1.0
    for j in range(Pr.shape[0]):
        fj = sign * f[j]
        if fj == 0.0:
            continue
        for k in range(sr.shape[0]):
            sr[k] += Pr[j, k] * fj
            si[k] += Pi[j, k] * fj


@njit
def _modal_load(B, x, out_r, out_i):
    """Set out = B x (B complex (r, n), x real (n,)): once a call, or a step where E acts."""
    for k in range(B.shape[0]):
        acc = 0j
        for j in range(B.shape[1]):
            acc += B[k, j] * x[j]
        out_r[k] = acc.real
        out_i[k] = acc.imag


@njit
def _external(speed, psi, accel, L, dst_r, dst_i):
    """Set dst to the modal external load at ``speed``, ``psi`` (``system.external_force``).

    ``Omega^2 (a cos psi + b sin psi) + Omega' (a sin psi - b cos psi) + F0 + Omega F1``; ``L``
    (8, r): the modal loads of a, b, F0, F1, real parts then imaginary.
    """
    c, s = math.cos(psi), math.sin(psi)
    ka = speed * speed * c + accel * s
    kb = speed * speed * s - accel * c
    for k in range(dst_r.shape[0]):
        dst_r[k] = ka * L[0, k] + kb * L[1, k] + L[2, k] + speed * L[3, k]
        dst_i[k] = ka * L[4, k] + kb * L[5, k] + L[6, k] + speed * L[7, k]


@njit
def _derivative(zr, zi, lr, li, pr, pi, er, ei, sr, si, dr, di):
    """Set d = z' = lambda z + p + e - s.

    p: the external modal load, e: the held missing terms', s: the contacts'.
    """
    for k in range(zr.shape[0]):
        dr[k] = lr[k] * zr[k] - li[k] * zi[k] + pr[k] + er[k] - sr[k]
        di[k] = lr[k] * zi[k] + li[k] * zr[k] + pi[k] + ei[k] - si[k]


@njit
def run_modal_steps(n_steps, rotor, modes, held, tables, cfg):
    """Advance ``rotor`` by ``n_steps`` exponential steps (module docstring); 0 or the failed step.

    Inputs: :class:`ModalRotor`, :class:`Modes`, :class:`ModalHeld`,
    :class:`~rotor_vib_node.solver.kernel.SupportTables`,
    :class:`~rotor_vib_node.solver.fastkernel.Settings` (``gamma``, ``beta``, ``rtol`` unused).
    """
    q, v, a, ang, speed0, speed1, unb_a, unb_b, speed_ref, hist, out, stats = rotor
    (lr, li, er, ei, cmr, cmi, c0r, c0i, c1r, c1i, war, wai, wbr, wbi, Wq, Wv, Bm, BPr, BPi,
     Vbr, Vbi, HuT, HvT, GaT, GvaT, GbT, GvbT, Vqr, Vqi, Vvr, Vvi, Vor, Voi, op, oj, Var, Vai,
     ks) = modes
    E4, F0, F1, cage_ratios, nl = held
    ek, ed, ep, ea, en, cd, cs, cp = tables
    h, _gamma, _beta, _rtol, qtol, qref, max_iter = cfg
    # phase: call set-up
    n = q.shape[0]
    m = nl.shape[0]
    r = lr.shape[0]
    nb = cage_ratios.shape[0]
    ne = ek.shape[0]
    nc = cd.shape[0]
    n_out = oj.shape[0]
    n_acc = Var.shape[1]
    accel = (speed1 - speed0) / (n_steps * h)
    rE = E4.shape[1]  # the modes the terms the modes lack act on (0: none)
    # modal loads of the call: unbalance along cos and sin, the held force and its speed part
    L = np.empty((8, r))
    _modal_load(Bm, unb_a, L[0], L[4])
    _modal_load(Bm, unb_b, L[1], L[5])
    _modal_load(Bm, F0, L[2], L[6])
    _modal_load(Bm, F1, L[3], L[7])
    zr = np.empty(r)
    zi = np.empty(r)
    for k in range(r):
        acc = 0j
        for j in range(n):
            acc += Wq[k, j] * q[j] + Wv[k, j] * v[j]
        zr[k] = acc.real
        zi[k] = acc.imag
    hr = np.empty(r)  # z_hat, then scratch
    hi = np.empty(r)
    # the contacts' modal loads Bm_P f at the step's end, start and a step before (each step
    # projects its end forces once; the next two steps reuse them)
    sfr = np.zeros(r)
    sfi = np.zeros(r)
    s0r = np.zeros(r)
    s0i = np.zeros(r)
    smr = np.zeros(r)
    smi = np.zeros(r)
    pmr = np.empty(r)  # external load a step before the step's start
    pmi = np.empty(r)
    p0r = np.empty(r)  # at the step's start (external; the contacts apart)
    p0i = np.empty(r)
    p1r = np.empty(r)  # and at its end
    p1i = np.empty(r)
    pEr = np.zeros(r)  # the held E load of the step
    pEi = np.zeros(r)
    # the elements' compact positions come first (RotorSystem.nl_dofs): Newton runs on those mN;
    # the cracks' (after them) follow from them exactly (_crack_condense)
    mN = 0
    for e in range(ne):
        for k in range(4):
            mN = max(mN, ed[e, k] + 1)
    p = 2 * nc
    HuN = np.empty((mN, mN))  # Hu and Hv on the elements' DOFs (transposed), crack-free
    HvN = np.empty((mN, mN))
    GaN = np.empty((mN, mN))  # and the influences of the forces' part inside the step
    GvaN = np.empty((mN, mN))
    GbN = np.empty((mN, mN))
    GvbN = np.empty((mN, mN))
    for c in range(mN):
        for j in range(mN):
            HuN[c, j] = HuT[c, j]
            HvN[c, j] = HvT[c, j]
            GaN[c, j] = GaT[c, j]
            GvaN[c, j] = GvaT[c, j]
            GbN[c, j] = GbT[c, j]
            GvbN[c, j] = GvbT[c, j]
    ob = np.empty(Vor.shape[1])  # a step's projected outputs (contiguous: it vectorises)
    oa = np.empty(n_acc)
    HuC = np.empty((mN, mN))  # and with the open cracks condensed in
    HvC = np.empty((mN, mN))
    Sc = np.empty((p, p))  # the cracks' condensation (_crack_condense)
    spiv = np.empty(p, dtype=np.int64)
    Sinv = np.empty((p, p))
    BtH = np.empty((p, mN))
    Xu = np.empty((mN, p))
    Xv = np.empty((mN, p))
    btu = np.empty(p)
    unit_p = np.empty(p)
    col_p = np.empty(p)
    UH, HU, HV, UU = _crack_projections(HuT, HvT, cd, cs, mN)
    f = np.empty(m)  # the step's end forces (Newton's iterate)
    xa = np.zeros(m)  # their part inside the step (a ball crossing a spall): mean's excess
    xb = np.zeros(m)  # and first moment (contact_forces), at the iterate's displacement
    xa2 = np.zeros(m)  # the same at the next
    xb2 = np.zeros(m)
    txr = np.empty(r)  # their modal loads
    txi = np.empty(r)
    sdr = np.empty(r)  # the contacts' load at the step's end for the derivative
    sdi = np.empty(r)
    f0 = np.empty(m)  # at its start
    fm = np.empty(m)  # a step before
    fmm = np.empty(m)  # two steps before (the first guess's; at a call's start: on fm's slope)
    g = np.empty(m)
    R = np.empty(mN)
    df = np.empty(mN)
    ub = np.empty(2 * m)
    un = np.empty(m)
    vn = np.empty(m)
    u0 = np.empty(mN)  # the elements' DOFs' displacement at the step's start
    uN = np.empty(mN)  # the free end displacement and velocity of the elements' DOFs
    vN = np.empty(mN)
    tk = np.zeros((ne, 2, 2))
    tc = np.zeros((ne, 2, 2))
    J = np.empty((mN, mN))
    piv = np.empty(mN, dtype=np.int64)
    rows = np.empty((4, mN))
    Bc = np.zeros((max(nc, 1), 8, 2))
    Wc = np.zeros((max(nc, 1), 2))
    cages = np.empty(nb)
    trig = trig_table(en)
    eph = phase_table(en)
    # the contact force at the call's start (the state's own: the last step's end)
    psi = ang[0]
    dpsi = speed0 * h
    for k in range(nb):
        cages[k] = ang[1 + k]
    element_trig(psi, dpsi, cages, cage_ratios, ea, en, trig, eph)
    cracked = nc > 0 and crack_factor(psi, cs, cp, Bc, Wc) > 0
    h_hist = hist[2 * m]
    if h_hist > 0.0:  # the last call's forces; f_(n-1) interpolated to this call's step
        for j in range(m):
            f0[j] = hist[m + j]
            fm[j] = f0[j] - (f0[j] - hist[j]) * h / h_hist
    else:
        for j in range(m):
            un[j] = q[nl[j]]
            vn[j] = v[nl[j]]
        contact_forces(un, vn, trig, eph, ek, ed, ep, ks, cd, Bc, cracked, f0, tk, tc, xa2,
                       xb2, un)
        for j in range(m):
            f0[j] -= xa2[j]  # the forces at the state's instant, not over a step before it
            fm[j] = f0[j]
    for j in range(mN):
        u0[j] = q[nl[j]]
    _external(speed0, psi, accel, L, p0r, p0i)
    _external(speed0, psi - speed0 * h, accel, L, pmr, pmi)
    _spread(BPr, BPi, f0, s0r, s0i, 1.0)
    _spread(BPr, BPi, fm, smr, smi, 1.0)
    for j in range(m):
        fmm[j] = 2.0 * fm[j] - f0[j]
    # the iteration matrix (to be factored at the next step's first iteration while fresh) and
    # the Newton's contraction rate on it: the last call's, if it left them
    fresh = hist[2 * m + HISTORY_MATRIX] != 1.0
    crate = 1.0
    du_prev = 1.0
    if not fresh:
        crate = hist[2 * m + HISTORY_RATE]
        du_prev = hist[2 * m + HISTORY_INCREMENT]
        base = 2 * m + HISTORY_LU
        for i in range(mN):
            for j in range(mN):
                J[i, j] = hist[base + i * mN + j]
            piv[i] = np.int64(hist[base + mN * mN + i])
    refactored = 0
    speed_prev = speed0
    for step in range(n_steps):
        # phase: predictor
        speed = speed0 + (speed1 - speed0) * (step + 1) / n_steps
        psi, dpsi = step_angles(ang, speed_prev, speed, h, cage_ratios, cages, ea, en, trig, eph)
        cracked = nc > 0 and crack_factor(psi, cs, cp, Bc, Wc) > 0
        _external(speed, psi, accel, L, p1r, p1i)
        # phase: missing terms
        if rE > 0:
            # the modal load of the terms the modes lack, at the step's start, held over it
            for k in range(rE):
                pEr[k] = 0.0
                pEi[k] = 0.0
            for j in range(rE):
                a_, b_ = zr[j], zi[j]
                for k in range(rE):
                    pEr[k] += E4[0, j, k] * a_ + E4[2, j, k] * b_
                    pEi[k] += E4[1, j, k] * a_ + E4[3, j, k] * b_
        # phase: free response
        # z_hat = e z + cm (pm + pE - Bm_P f_(n-1)) + c0 (p0 + pE - Bm_P f_n) + c1 (p1 + pE):
        # the step without its end forces
        for k in range(r):
            sr, si = p0r[k] + pEr[k] - s0r[k], p0i[k] + pEi[k] - s0i[k]
            ur, ui = pmr[k] + pEr[k] - smr[k], pmi[k] + pEi[k] - smi[k]
            tr, ti = p1r[k] + pEr[k], p1i[k] + pEi[k]
            hr[k] = (er[k] * zr[k] - ei[k] * zi[k] + c0r[k] * sr - c0i[k] * si
                     + cmr[k] * ur - cmi[k] * ui + c1r[k] * tr - c1i[k] * ti)
            hi[k] = (er[k] * zi[k] + ei[k] * zr[k] + c0r[k] * si + c0i[k] * sr
                     + cmr[k] * ui + cmi[k] * ur + c1r[k] * ti + c1i[k] * tr)
        _project(Vbr, Vbi, hr, hi, ub)
        # phase: cracks
        # first guess: the forces extrapolated quadratically from the last three steps'; the open
        # cracks condensed into the elements' Newton
        for j in range(mN):
            f[j] = 3.0 * (f0[j] - fm[j]) + fmm[j]
            uN[j] = ub[j]
            vN[j] = ub[m + j]
        pc = 0  # the condensed cracks' rank this step (0: none open)
        if cracked:
            _crack_condense(Wc, Bc, UH, HU, HV, UU, cd, ub, m, mN, Sc, spiv, Sinv, BtH, Xu, Xv,
                            btu, uN, vN, unit_p, col_p)
            pc = p
        converged = False
        it = 0
        it_factored = -1 if fresh else 0  # the last step's factors while they converge
        varying = False  # whether the iterate's forces vary inside the step (xa, xb not 0)
        for j in range(mN):
            xa[j] = 0.0
            xb[j] = 0.0
        while it < max_iter:
            it += 1
            # phase: condensed solve
            for j in range(mN):
                un[j] = uN[j]
                vn[j] = vN[j]
            _influence(HuN, Xu, BtH, pc, f, un[:mN], -1.0)
            _influence(HvN, Xv, BtH, pc, f, vn[:mN], -1.0)
            if varying:  # the part inside the step acts by its own weights (modal.py)
                _influence(GaN, Xu, BtH, 0, xa, un[:mN], -1.0)
                _influence(GbN, Xu, BtH, 0, xb, un[:mN], -1.0)
                _influence(GvaN, Xv, BtH, 0, xa, vn[:mN], -1.0)
                _influence(GvbN, Xv, BtH, 0, xb, vn[:mN], -1.0)
            # phase: forces
            varying_next = contact_forces(un[:mN], vn[:mN], trig, eph, ek, ed, ep, ks, cd, Bc,
                                          False, g[:mN], tk, tc, xa2[:mN], xb2[:mN], u0)
            # phase: condensed solve
            for j in range(mN):
                R[j] = g[j] - f[j]
            if it_factored < 0 or it - it_factored >= CHORD_ITERATIONS:
                it_factored = it
                if pc > 0:
                    _condensed(HuN, HvN, Xu, Xv, BtH, pc, HuC, HvC)
                    _jacobian(ed, tk, tc, HuC, HvC, cd, Bc, False, J, rows)
                else:
                    _jacobian(ed, tk, tc, HuN, HvN, cd, Bc, False, J, rows)
                _lu_factor(J, piv)
                refactored += 1
            _lu_solve(J, piv, R, df)
            for j in range(mN):
                f[j] += df[j]
                g[j] = 0.0  # the displacement increment Hu df
            _influence(HuN, Xu, BtH, pc, df, g[:mN], 1.0)
            if varying or varying_next:
                # and of the part inside the step, taken at this iterate's displacement (a fixed
                # point: its influence is a small part of the Newton's, a ball's stiffness
                # against the bearing's)
                for j in range(mN):
                    xa[j] = xa2[j] - xa[j]
                    xb[j] = xb2[j] - xb[j]
                _influence(GaN, Xu, BtH, 0, xa, g[:mN], 1.0)
                _influence(GbN, Xu, BtH, 0, xb, g[:mN], 1.0)
                for j in range(mN):
                    xa[j] = xa2[j]
                    xb[j] = xb2[j]
                varying = varying_next
            dumax = 0.0
            umax = 0.0
            for j in range(mN):
                dumax = max(dumax, abs(g[j]))
                umax = max(umax, abs(un[j] - g[j]))
            if not (dumax == dumax):
                break
            # the error left after this update, estimated as in CVODE's Newton test: the
            # increment times the iteration's contraction rate (measured on this matrix's
            # iterations, kept across steps; 1 while unknown: a fresh matrix)
            if it_factored == it:
                crate = 1.0
            elif it > 1:
                crate = max(0.3 * crate, dumax / du_prev)
            du_prev = dumax
            if dumax * min(1.0, crate) <= qtol * max(umax, qref):
                converged = True
                break
        # phase: update
        # keep the factors for the next step while they converge in two iterations (a
        # contraction of |I - J_old^-1 J| per iteration); a slower step or a refactoring inside
        # the step asks for new ones (an open crack changes the matrix a little: chord iterations)
        fresh = it > 2 or it_factored > 1
        # the cracks' forces from the elements' (_crack_condense), zero where they are closed
        for j in range(mN, m):
            f[j] = 0.0
        if cracked:
            _crack_forces(mN, cd, Bc, Sinv, BtH, btu, f)
        if not converged:  # the state of the last converged step
            _derivative(zr, zi, lr, li, p0r, p0i, pEr, pEi, s0r, s0i, hr, hi)
            _physical(Vqr, Vqi, Vvr, Vvi, zr, zi, hr, hi, q, v, a)
            _keep_history(fm, f0, h, hist)
            hist[2 * m + HISTORY_MATRIX] = 0.0
            return step + 1
        if varying:
            for j in range(mN):
                f[j] -= xa[j]  # the end forces, less the part inside the step
        _spread(BPr, BPi, f, sfr, sfi, 0.0)
        for k in range(r):
            zr[k] = hr[k] - (c1r[k] * sfr[k] - c1i[k] * sfi[k])
            zi[k] = hi[k] - (c1r[k] * sfi[k] + c1i[k] * sfr[k])
        if varying:  # that part by its mean and first moment (modal.moment_weights)
            _spread(BPr, BPi, xa, txr, txi, 0.0)
            for k in range(r):
                zr[k] -= war[k] * txr[k] - wai[k] * txi[k]
                zi[k] -= war[k] * txi[k] + wai[k] * txr[k]
                sdr[k] = sfr[k] + txr[k]  # its value at the step's end: mean + 6 x moment
                sdi[k] = sfi[k] + txi[k]
            _spread(BPr, BPi, xb, txr, txi, 0.0)
            for k in range(r):
                zr[k] -= wbr[k] * txr[k] - wbi[k] * txi[k]
                zi[k] -= wbr[k] * txi[k] + wbi[k] * txr[k]
                sdr[k] += 6.0 * txr[k]
                sdi[k] += 6.0 * txi[k]
        # the histories move on a step: the arrays are renamed, not copied (the oldest becomes
        # the next step's scratch)
        pmr, p0r, p1r = p0r, p1r, pmr
        pmi, p0i, p1i = p0i, p1i, pmi
        smr, s0r, sfr = s0r, sfr, smr
        smi, s0i, sfi = s0i, sfi, smi
        fmm, fm, f0, f = fm, f0, f, fmm
        ang[0] = _wrap(psi)
        for k in range(nb):
            ang[1 + k] = _wrap(cages[k])
        speed_prev = speed
        stats[0] += it
        if it > stats[1]:
            stats[1] = it
        stats[2] += refactored
        refactored = 0
        for j in range(mN):
            u0[j] = un[j] - g[j]  # the next step's start
        # phase: outputs
        # the contact DOFs' displacements are the Newton's (the last iterate's, corrected by its
        # increment: exactly what the modes give); the others projected from the modes
        _project(Vor, Voi, zr, zi, ob)
        for c in range(ob.shape[0]):
            out[step, op[c]] = ob[c]
        for c in range(n_out):
            j = oj[c]
            if j >= 0:
                out[step, c] = un[j] - g[j]
        if n_acc > 0:
            if varying:
                _derivative(zr, zi, lr, li, p0r, p0i, pEr, pEi, sdr, sdi, hr, hi)
            else:
                _derivative(zr, zi, lr, li, p0r, p0i, pEr, pEi, s0r, s0i, hr, hi)
            _project(Var, Vai, hr, hi, oa)
            for c in range(n_acc):
                out[step, n_out + c] = oa[c]
        out[step, n_out + n_acc] = speed
        out[step, n_out + n_acc + 1] = ang[0]
    # phase: outputs
    _derivative(zr, zi, lr, li, p0r, p0i, pEr, pEi, s0r, s0i, hr, hi)
    _physical(Vqr, Vqi, Vvr, Vvi, zr, zi, hr, hi, q, v, a)
    _keep_history(fm, f0, h, hist)
    _keep_matrix(J, piv, fresh, crate, du_prev, m, hist)
    return 0


@parallel_njit
def run_modal_batch(n_steps, R, MODES, HELD, tables, cfg, CODES):
    """Run :func:`run_modal_steps` for many independent rotors of one model in parallel threads.

    ``R``, ``MODES`` and ``HELD``: a :class:`ModalRotor`, :class:`Modes` and :class:`ModalHeld`
    whose array fields carry a leading rotor axis (row r is rotor r's; the modes zero-padded to
    the most any rotor has: a zero mode stays zero and adds nothing); of ``HELD`` only ``E4`` is
    per rotor (zero-padded so too), the rest of it and ``tables``, ``cfg`` shared.
    """
    Q, V, A, ANG, S0, S1, UA, UB, SREF, HIST, OUT, STATS = R
    (lr, li, er, ei, cmr, cmi, c0r, c0i, c1r, c1i, war, wai, wbr, wbi, Wq, Wv, Bm, BPr, BPi,
     Vbr, Vbi, HuT, HvT, GaT, GvaT, GbT, GvbT, Vqr, Vqi, Vvr, Vvi, Vor, Voi, op, oj, Var, Vai,
     ks) = MODES
    E4, F0, F1, cage_ratios, nl = HELD
    for r in prange(Q.shape[0]):
        CODES[r] = run_modal_steps(
            n_steps,
            (Q[r], V[r], A[r], ANG[r], S0[r], S1[r], UA[r], UB[r], SREF[r], HIST[r], OUT[r],
             STATS[r]),
            (lr[r], li[r], er[r], ei[r], cmr[r], cmi[r], c0r[r], c0i[r], c1r[r], c1i[r], war[r],
             wai[r], wbr[r], wbi[r], Wq[r], Wv[r], Bm[r], BPr[r], BPi[r], Vbr[r], Vbi[r], HuT[r],
             HvT[r], GaT[r], GvaT[r], GbT[r], GvbT[r], Vqr[r], Vqi[r], Vvr[r], Vvi[r], Vor[r],
             Voi[r], op[r], oj[r], Var[r], Vai[r], ks[r]),
            (E4[r], F0, F1, cage_ratios, nl),
            tables,
            cfg,
        )


@njit
def _keep_history(fm, f0, h, hist):
    """Store the last two steps' contact forces and their spacing in ``hist``."""
    m = f0.shape[0]
    for j in range(m):
        hist[j] = fm[j]
        hist[m + j] = f0[j]
    hist[2 * m] = h


@njit
def _keep_matrix(J, piv, fresh, crate, du_prev, m, hist):
    """Store the Newton's matrix (LU factors, pivots) and its contraction rate in ``hist``."""
    mN = piv.shape[0]
    hist[2 * m + HISTORY_MATRIX] = 0.0 if fresh else 1.0
    hist[2 * m + HISTORY_RATE] = crate
    hist[2 * m + HISTORY_INCREMENT] = du_prev
    base = 2 * m + HISTORY_LU
    for i in range(mN):
        for j in range(mN):
            hist[base + i * mN + j] = J[i, j]
        hist[base + mN * mN + i] = piv[i]


@njit
def _physical(Vqr, Vqi, Vvr, Vvi, zr, zi, dr, di, q, v, a):
    """Set the physical q, v, a of the modal state z and its derivative d (``a = Re(d Vv)``)."""
    _project(Vqr, Vqi, zr, zi, q)
    _project(Vvr, Vvi, zr, zi, v)
    _project(Vvr, Vvi, dr, di, a)
