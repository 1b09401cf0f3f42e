"""The compiled Newmark-NR stepping kernel.

Many steps per call, no Python and no allocation per step.

:func:`run_steps` advances a linear system with nonlinear supports (``n`` DOF, the nonlinear DOFs
at the compact positions ``nl``) by ``n_steps`` steps of length ``h``. It is the algorithm of
:mod:`rotor_vib_node.solver.newmark` (same predictor, residual, convergence test), specialised:

* the Jacobian's linear part ``A = M/(beta h^2) + gamma/(beta h)(C + Omega_ref G) + K`` is inverted
  outside (on a speed grid, ahead of need) and passed in as a dense inverse; maneuver and
  angular-acceleration terms, ten orders of magnitude below ``M/(beta h^2)``, stay out of the
  Jacobian (modified Newton) but are in the residual, which is exact;
* Newton runs condensed on the nonlinear DOFs: with ``Z = A^-1 P`` precomputed, the linear DOFs
  follow from the nonlinear ones, ``q = y - Z f``, so an iteration costs one force evaluation and
  a solve on the support elements' DOFs (8 for the paper's rotor, 12 on flexible casings), its
  matrix ``I + ZP T`` built from the elements' 2 x 2 tangents (``T = -Q t Q^T``, rank 2 an
  element), directly or, where the elements' rank is below the DOFs' number, in its Woodbury
  form (:func:`_factor_iteration`), factored at a step's first iteration, then kept (chord
  iterations; refactored after ``CHORD_ITERATIONS``); one dense ``A^-1`` product per step and
  sparse products for the banded full-order operators;
* a breathing crack's force is linear in the displacement with a stiffness known before the step
  (``B B^T``, rank 2 per crack, :func:`rotor_vib_node.solver.kernel.crack_factor`), so its DOFs
  (the compact positions after the elements') are not iterated on: each step folds it into the
  condensed operator exactly by a Woodbury update (see the step's comments);
* the spin speed varies linearly over the call (``speed0`` at its start, ``speed1`` at its end),
  the maneuver terms are held (``D_B``, ``K_B``, ``F0 + Omega F1``).

The step is accepted when the condensed Newton increment is below ``qtol`` (relative) and the full
residual, with the forces updated by the tangent over that last increment, below ``rtol`` times the
largest of its terms. That residual is ``E (d - d_guess)`` (``E``: what the prepared Jacobian
lacks of the exact linear operator), bounded by norms at O(n) and computed only where the bound
does not settle it; each call's first step also computes it from the operators, and a call whose
prepared inverse does not match them checks every step so (see the step's comments). It returns
0, or the 1-based number of the step that did not converge (the state arrays then hold the last
converged step; the caller retries that step with halved steps).

Run without numba it is the same Python code (tests compare the two).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .kernel import (
    add_crack_force,
    crack_factor,
    element_forces,
    phase_table,
    step_angles,
    trig_table,
)
from ..jit import njit, parallel_njit, prange

# The kernel's inputs, in named groups: built by name (these classes), handed to the kernel as
# plain tuples in the fields' order (numba's dispatcher types an exact tuple in C, a named one in
# Python: 5-10 % of a 1 ms frame), unpacked at the kernel's start, so its body reads the same
# names. Shapes: n DOF, m compact nonlinear DOFs, nb rolling-element sets, n_out / n_acc output
# rows; SI units.


class Settings(NamedTuple):
    """The step and Newmark's parameters, and the convergence test (SolverSettings)."""

    h: float  # step, s
    gamma: float  # Newmark gamma
    beta: float  # Newmark beta
    rtol: float  # residual tolerance, relative to the largest term
    qtol: float  # Newton increment tolerance, relative
    qref: float  # displacement scale of the increment test, m
    max_iter: int  # Newton iterations a step, at most


class Operators(NamedTuple):
    """The model's operators and output rows: constant over a call, shared by a batch's rotors."""

    M: np.ndarray  # (n, n) mass, kg
    K: np.ndarray  # (n, n) stiffness, N/m (the Jacobian's: with a fault's added stiffness)
    C: np.ndarray  # (n, n) damping, N s/m
    G: np.ndarray  # (n, n) gyroscopic matrix per unit spin speed
    Kst: np.ndarray  # (n, n) spin-acceleration (circulatory) matrix per unit spin acceleration
    cage_ratios: np.ndarray  # (nb,) cage speed per shaft speed
    nl: np.ndarray  # (m,) the compact nonlinear DOFs' full-order indices
    out_rows: np.ndarray  # (n_out, n) displacement output rows
    acc_rows: np.ndarray  # (n_acc, n) acceleration output rows


class Held(NamedTuple):
    """The maneuver's terms, held over a call (``ManeuverLoads``)."""

    D_B: np.ndarray  # (n, n) maneuver damping, N s/m
    K_B: np.ndarray  # (n, n) maneuver stiffness, N/m
    F0: np.ndarray  # (n,) maneuver force, N
    F1: np.ndarray  # (n,) its part per unit spin speed, N s/rad


class Rotor(NamedTuple):
    """One rotor: its state (updated in place), speed, unbalance, prepared Jacobian, outputs."""

    q: np.ndarray  # (n,) displacements, m
    v: np.ndarray  # (n,) velocities, m/s
    a: np.ndarray  # (n,) accelerations, m/s^2
    ang: np.ndarray  # (1 + nb,) spin angle, then the cage angles, rad
    speed0: float  # spin speed at the call's start, rad/s
    speed1: float  # and at its end (linear between)
    unb_a: np.ndarray  # (n,) unbalance force per unit speed^2 along cos(psi), N s^2
    unb_b: np.ndarray  # (n,) and along sin(psi)
    Ainv: np.ndarray  # (n, n) inverse of the Jacobian's linear part at speed_ref
    speed_ref: float  # the speed Ainv was prepared at, rad/s
    Z: np.ndarray  # (n, m) Ainv P
    ZP: np.ndarray  # (m, m) P^T Ainv P
    out: np.ndarray  # (n_steps, n_out + n_acc + 2) the outputs after each step
    stats: np.ndarray  # (2,) Newton iterations in total, most in one step


TWO_PI = 2.0 * math.pi
CHORD_ITERATIONS = 3  # Newton iterations on one factored iteration matrix before refactoring


@njit
def _lu_factor(A, piv):
    """Factor A in place (LU with partial pivoting, the row order in piv) for :func:`_lu_solve`.

    The diagonal holds U's reciprocals (the solves then multiply: a division's latency is the
    substitution's critical path at these sizes).
    """
    m = A.shape[0]
    for k in range(m):
        piv[k] = k
    for k in range(m):
        p = k
        best = abs(A[k, k])
        for i in range(k + 1, m):
            if abs(A[i, k]) > best:
                best = abs(A[i, k])
                p = i
        if p != k:
            for j in range(m):
                tmp = A[k, j]
                A[k, j] = A[p, j]
                A[p, j] = tmp
            t = piv[k]
            piv[k] = piv[p]
            piv[p] = t
        r = 1.0 / A[k, k]
        A[k, k] = r
        for i in range(k + 1, m):
            f = A[i, k] * r
            A[i, k] = f
            if f != 0.0:
                for j in range(k + 1, m):
                    A[i, j] -= f * A[k, j]


@njit
def _lu_solve(A, piv, b, x):
    """Solve A x = b with the factors of :func:`_lu_factor` (b is kept).

    Column by column: each solved unknown is eliminated from the rows still to solve at once
    (independent updates the compiler pipelines), instead of one dot product per row whose sum
    waits on every unknown before it.
    """
    m = A.shape[0]
    for i in range(m):
        x[i] = b[piv[i]]
    for j in range(m):  # L (unit diagonal)
        xj = x[j]
        for i in range(j + 1, m):
            x[i] -= A[i, j] * xj
    for j in range(m - 1, -1, -1):  # U (its reciprocal diagonal)
        xj = x[j] * A[j, j]
        x[j] = xj
        for i in range(j):
            x[i] -= A[i, j] * xj


@njit(inline=True)
def _element_columns(ZPn, ed, mN, U):
    """Set ``U = ZPn[:mN] Q`` (mN, 2 ne): column 2e + i is a's column minus b's (a grounded: a's).

    The elements' tangent on the compact vector is ``-Q tau Q^T`` with ``tau`` the elements' 2 x 2
    tangents (:func:`rotor_vib_node.solver.kernel.element_forces`): rank 2 an element.
    """
    for e in range(ed.shape[0]):
        for i in range(2):
            a, b = ed[e, i], ed[e, 2 + i]
            for r in range(mN):
                U[r, 2 * e + i] = ZPn[r, a] - (ZPn[r, b] if b >= 0 else 0.0)


@njit(inline=True)
def _factor_iteration(ZPn, ed, te, mN, woodbury, U, Mr, S, piv):
    """Build and factor the condensed Newton matrix ``I + ZPn Tn``, ``Tn = -Q te Q^T``.

    Directly (``S``, mN x mN) or, where the elements' rank 2 ne is below mN (flexible casings: 8
    against 12), as its Woodbury form: ``(I - U te Q^T)^-1 = I + U (I - te W)^-1 te Q^T``,
    ``W = Q^T U`` (``Mr = I - te W``, 2 ne x 2 ne; :func:`_solve_iteration`).
    """
    _element_columns(ZPn, ed, mN, U)
    ne = ed.shape[0]
    if woodbury:
        for e in range(ne):
            for i in range(2):
                row = 2 * e + i
                for c in range(2 * ne):
                    acc = 1.0 if row == c else 0.0
                    for j in range(2):
                        a, b = ed[e, j], ed[e, 2 + j]
                        acc -= te[e, i, j] * (U[a, c] - (U[b, c] if b >= 0 else 0.0))
                    Mr[row, c] = acc
        _lu_factor(Mr, piv)
    else:
        for r in range(mN):
            for c in range(mN):
                S[r, c] = 1.0 if r == c else 0.0
        for e in range(ne):
            for i in range(2):  # column i of U_e te_e goes to -Q_e^T's column: a_i minus, b_i plus
                a, b = ed[e, i], ed[e, 2 + i]
                for r in range(mN):
                    ut = U[r, 2 * e] * te[e, 0, i] + U[r, 2 * e + 1] * te[e, 1, i]
                    S[r, a] -= ut
                    if b >= 0:
                        S[r, b] += ut
        _lu_factor(S, piv)


@njit(inline=True)
def _solve_iteration(ed, tf, mN, woodbury, U, Mr, S, piv, rhs, corr, g, z):
    """Solve ``(I + ZPn Tn) corr = rhs`` with the factors of :func:`_factor_iteration`.

    ``tf``: the element tangents it was factored with (chord iterations keep them).
    """
    if not woodbury:
        _lu_solve(S, piv, rhs, corr)
        return
    ne = ed.shape[0]
    for e in range(ne):
        a0, a1, b0, b1 = ed[e, 0], ed[e, 1], ed[e, 2], ed[e, 3]
        g0 = rhs[a0] - (rhs[b0] if b0 >= 0 else 0.0)
        g1 = rhs[a1] - (rhs[b1] if b1 >= 0 else 0.0)
        for i in range(2):
            z[2 * e + i] = tf[e, i, 0] * g0 + tf[e, i, 1] * g1
    _lu_solve(Mr, piv, z, g)
    for r in range(mN):
        acc = rhs[r]
        for c in range(2 * ne):
            acc += U[r, c] * g[c]
        corr[r] = acc


@njit(inline=True)
def _add_element_tangent(ed, te, dq, f):
    """Add ``Tn dq`` to f, ``Tn = -Q te Q^T`` (the elements' tangent, :func:`_element_columns`)."""
    for e in range(ed.shape[0]):
        a0, a1, b0, b1 = ed[e, 0], ed[e, 1], ed[e, 2], ed[e, 3]
        d0 = dq[a0] - (dq[b0] if b0 >= 0 else 0.0)
        d1 = dq[a1] - (dq[b1] if b1 >= 0 else 0.0)
        for i in range(2):
            df = te[e, i, 0] * d0 + te[e, i, 1] * d1
            f[ed[e, i]] -= df
            if ed[e, 2 + i] >= 0:
                f[ed[e, 2 + i]] += df


@njit
def _crack_projections(ZP, cd, cs, mN, ZUx, ZUy, UZx, UZy, UU):
    """Project the cracks' factors U_x, U_y (``cs``) through ZP once a call.

    Column j = 2 c + k: ``ZU = ZP[:, cd[c]] U[:, k]``, ``UZ = U[:, k]^T ZP[cd[c], :mN]``, and
    ``UU[2 a + b, j, j2] = U_a[:, k]^T ZU_b[cd[c], j2]`` (a, b: x, y), from which a step's
    Woodbury terms follow by the cracks' weights (``kernel.crack_weights``).
    """
    p = 2 * cd.shape[0]
    for j in range(p):
        c, k = j // 2, j % 2
        for r in range(ZP.shape[0]):
            ax = 0.0
            ay = 0.0
            for i in range(8):
                ax += ZP[r, cd[c, i]] * cs[c, 0, i, k]
                ay += ZP[r, cd[c, i]] * cs[c, 1, i, k]
            ZUx[r, j] = ax
            ZUy[r, j] = ay
        for c2 in range(mN):
            ax = 0.0
            ay = 0.0
            for i in range(8):
                ax += cs[c, 0, i, k] * ZP[cd[c, i], c2]
                ay += cs[c, 1, i, k] * ZP[cd[c, i], c2]
            UZx[j, c2] = ax
            UZy[j, c2] = ay
    for j in range(p):
        c, k = j // 2, j % 2
        for j2 in range(p):
            for a in range(2):
                for b in range(2):
                    acc = 0.0
                    for i in range(8):
                        zu = ZUx[cd[c, i], j2] if b == 0 else ZUy[cd[c, i], j2]
                        acc += cs[c, a, i, k] * zu
                    UU[2 * a + b, j, j2] = acc


DENSE, ZERO = -1, -2  # ptr[0] of a dense or an all-zero operator (_csr)


@njit
def _csr(A):
    """Return ``(AT, data, idx, ptr)``: the copy of the square matrix A its products use.

    The finite-element operators of a full-order model are banded, so their products cost O(n)
    instead of O(n^2): compressed sparse rows (exact zeros dropped) in ``data, idx, ptr``. A
    matrix with 30 % or more nonzeros is kept dense, transposed, in ``AT`` (``ptr[0] = DENSE``;
    :func:`_dense_matvec`); an all-zero one (``ptr[0] = ZERO``: the maneuver terms at rest) costs
    a fill of zeros.
    """
    n = A.shape[0]
    nnz = 0
    for i in range(n):
        for j in range(n):
            if A[i, j] != 0.0:
                nnz += 1
    no_data, no_idx = np.empty(0), np.empty(0, dtype=np.int64)
    if nnz == 0:
        return np.empty((0, 0)), no_data, no_idx, np.full(n + 1, ZERO, np.int64)
    if nnz >= 0.3 * n * n:
        return _transposed(A), no_data, no_idx, np.full(n + 1, DENSE, np.int64)
    data = np.empty(nnz)
    idx = np.empty(nnz, dtype=np.int64)
    ptr = np.empty(n + 1, dtype=np.int64)
    k = 0
    for i in range(n):
        ptr[i] = k
        for j in range(n):
            if A[i, j] != 0.0:
                data[k] = A[i, j]
                idx[k] = j
                k += 1
    ptr[n] = k
    return np.empty((0, 0)), data, idx, ptr


@njit
def _transposed(A):
    """Return a C-ordered copy of A^T (rows of A^T are A's columns: :func:`_dense_matvec`)."""
    AT = np.empty((A.shape[1], A.shape[0]))
    for i in range(A.shape[0]):
        for j in range(A.shape[1]):
            AT[j, i] = A[i, j]
    return AT


@njit
def _dense_matvec(AT, x, out, sign):
    """Set out = sign A x from AT = A^T (C order), four columns at a time.

    The inner loop runs over independent out[i] on contiguous memory, which the compiler
    vectorises (a dot product's single accumulator it may not reorder); taking four of A's
    columns a pass loads and stores ``out`` a quarter as often.
    """
    n_out = AT.shape[1]
    n = AT.shape[0]
    for i in range(n_out):
        out[i] = 0.0
    j = 0
    while j + 4 <= n:
        x0, x1, x2, x3 = sign * x[j], sign * x[j + 1], sign * x[j + 2], sign * x[j + 3]
        for i in range(n_out):
            out[i] += (AT[j, i] * x0 + AT[j + 1, i] * x1) + (AT[j + 2, i] * x2 + AT[j + 3, i] * x3)
        j += 4
    while j < n:
        xj = sign * x[j]
        for i in range(n_out):
            out[i] += AT[j, i] * xj
        j += 1


@njit
def _csr_dot_row(data, idx, ptr, i, x):
    s = 0.0
    for k in range(ptr[i], ptr[i + 1]):
        s += data[k] * x[idx[k]]
    return s


@njit
def _matvec(AT, data, idx, ptr, x, out):
    """Set out = A x, by the copy ``(AT, data, idx, ptr)`` of A that :func:`_csr` made."""
    n = out.shape[0]
    if ptr[0] == DENSE:
        _dense_matvec(AT, x, out, 1.0)
    elif ptr[0] == ZERO:
        for i in range(n):
            out[i] = 0.0
    else:
        for i in range(n):
            out[i] = _csr_dot_row(data, idx, ptr, i, x)


@njit
def _row_sum_norm(A):
    """Return the infinity norm of A (the largest row sum of |A|)."""
    best = 0.0
    for i in range(A.shape[0]):
        s = 0.0
        for j in range(A.shape[1]):
            s += abs(A[i, j])
        best = max(best, s)
    return best


@njit
def run_steps(
    n_steps,
    rotor,
    op,
    held,
    tables,
    cfg,
):
    """Advance ``rotor`` by ``n_steps`` steps (module docstring); return 0 or the failed step.

    The inputs come in named groups (:class:`Rotor`, :class:`Operators`, :class:`Held`,
    :class:`~rotor_vib_node.solver.kernel.SupportTables`, :class:`Settings`). ``Ainv`` is the
    inverse of the Jacobian's linear part at ``speed_ref`` (a dense product is
    cheaper than triangular solves at these sizes; A is dominated by M / (beta h^2), well
    conditioned). ``ang`` = [spin angle, cage angles...] (updated); ``out`` (n_steps, n_out +
    n_acc + 2) receives ``out_rows @ q``, ``acc_rows @ a`` (the accelerations: Newmark's own), the
    speed and the spin angle after each step; ``stats`` =
    [iterations total, max iterations of a step].
    """
    q, v, a, ang, speed0, speed1, unb_a, unb_b, Ainv, speed_ref, Z, ZP, out, stats = rotor
    M, K, C, G, Kst, cage_ratios, nl, out_rows, acc_rows = op
    D_B, K_B, F0, F1 = held
    ek, ed, ep, ea, en, cd, cs, cp = tables
    h, gamma, beta, rtol, qtol, qref, max_iter = cfg
    # phase: call set-up
    n = q.shape[0]
    m = nl.shape[0]
    # the elements' compact positions come first (RotorSystem.nl_dofs): Newton runs on those mN
    mN = 0
    for e in range(ed.shape[0]):
        for k in range(4):
            mN = max(mN, ed[e, k] + 1)
    nc = cd.shape[0]
    p = 2 * nc
    nb = cage_ratios.shape[0]
    q_pred = np.empty(n)
    v_pred = np.empty(n)
    dk = np.empty(n)
    R = np.empty(n)
    y = np.empty(n)
    F = np.empty(n)
    qn = np.empty(m)
    dn = np.empty(m)
    vn = np.empty(m)
    fn = np.empty(m)
    ne = ek.shape[0]
    te = np.zeros((ne, 2, 2))  # the elements' tangents (kernel.element_forces)
    tf = np.zeros((ne, 2, 2))  # those the iteration matrix was factored with
    woodbury = 2 * ne < mN
    U = np.empty((mN, 2 * ne))
    Mr = np.empty((2 * ne, 2 * ne))
    S = np.empty((mN, mN))
    piv = np.empty(max(mN, 2 * ne), dtype=np.int64)
    g = np.empty(2 * ne)
    z = np.empty(2 * ne)
    rhs = np.empty(mN)
    corr = np.empty(mN)
    dc = np.empty(m)
    yc = np.empty(m)
    # the cracks: factor, Woodbury terms, and the condensed operator the Newton iterates with
    Bc = np.zeros((nc, 8, 2))
    H = np.empty((m, p))
    X = np.empty((m, p))
    Cm = np.empty((p, p))
    Cinv = np.empty((p, p))
    cpiv = np.empty(p, dtype=np.int64)
    col = np.empty(p)
    unit = np.empty(p)
    BZ = np.empty((p, mN))
    bq = np.empty(p)
    ZPn = np.empty((m, mN))
    for r in range(m):
        for c in range(mN):
            ZPn[r, c] = ZP[r, c]
    Wc = np.zeros((nc, 2))
    ZUx = np.zeros((m, p))
    ZUy = np.zeros((m, p))
    UZx = np.zeros((p, mN))
    UZy = np.zeros((p, mN))
    UU = np.zeros((4, p, p))
    _crack_projections(ZP, cd, cs, mN, ZUx, ZUy, UZx, UZy, UU)
    cages = np.empty(nb)
    trig = trig_table(en)
    eph = phase_table(en)
    c_a = 1.0 / (beta * h * h)
    c_v = gamma / (beta * h)
    accel = (speed1 - speed0) / (n_steps * h)
    # The unknown of a step is the increment over the predictor, d = q - q_pred (so a = c_a d,
    # v = v_pred + c_v d), not q itself: in q the residual holds c_a M q and -c_a M q_pred, two
    # terms of size M q / (beta h^2) that cancel to the physical M a, and their rounding error
    # (eps M |q| / (beta h^2)) grows as 1 / h^2 until, below a microsecond, it exceeds any
    # tolerance relative to the physical forces. In d nothing cancels:
    #   R(d) = A0 d + speed c_v G d + r0 + f(q_pred + d),
    #   r0 = (D0 + speed G) v_pred + K0 q_pred - F    (the residual of the predictor, physical)
    # with the frame constants D0 = C + D_B, K0 = K + accel Kst + K_B, A0 = c_a M + c_v D0 + K0.
    D0 = np.empty((n, n))
    K0 = np.empty((n, n))
    E1 = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            D0[i, j] = C[i, j] + D_B[i, j]
            K0[i, j] = K[i, j] + accel * Kst[i, j] + K_B[i, j]
            # E = A_ex - A = E1 + (speed - speed_ref) c_v G: the parts of the exact linear
            # operator the prepared Jacobian lacks (maneuver, Omega' and the speed's offset
            # from the grid speed)
            E1[i, j] = c_v * D_B[i, j] + accel * Kst[i, j] + K_B[i, j]
    a_prev = a.copy()
    AinvT = _transposed(Ainv)  # the dense products column by column (_dense_matvec)
    ZT = _transposed(Z)
    out_rowsT = _transposed(out_rows)
    acc_rowsT = _transposed(acc_rows)
    DT, Dd, Di, Dp = _csr(D0)
    KT, Kd, Ki, Kp = _csr(K0)
    GT, Gd, Gi, Gp = _csr(G)
    MT, Md, Mi, Mp = _csr(M)
    ET, Ed, Ei, Ep = _csr(E1)
    norm_E1 = _row_sum_norm(E1)
    norm_G = _row_sum_norm(G)
    t_d = np.empty(n)
    t_k = np.empty(n)
    t_g = np.empty(n)
    t_e = np.empty(n)
    t_z = np.empty(n)
    w = np.empty(n)
    b = np.empty(n)
    dk_g = np.empty(n)
    diff = np.empty(n)
    Pf = np.empty(n)
    # exact residuals at every step, not only the first of the call: set if the first step finds
    # the prepared inverse inconsistent with the operators (see the residual check below)
    exact_mode = False
    speed_prev = speed0
    zpn_cracked = False
    for step in range(n_steps):
        # phase: predictor
        speed = speed0 + (speed1 - speed0) * (step + 1) / n_steps
        ds = speed - speed_ref
        psi, dpsi = step_angles(ang, speed_prev, speed, h, cage_ratios, cages, ea, en, trig, eph)
        cracked = nc > 0 and crack_factor(psi, cs, cp, Bc, Wc) > 0
        cps, sps = math.cos(psi), math.sin(psi)
        for i in range(n):
            F[i] = (
                speed * speed * (unb_a[i] * cps + unb_b[i] * sps)
                + accel * (unb_a[i] * sps - unb_b[i] * cps)
                + F0[i]
                + speed * F1[i]
            )
            q_pred[i] = q[i] + h * v[i] + h * h * (0.5 - beta) * a[i]
            v_pred[i] = v[i] + h * (1.0 - gamma) * a[i]
            # first guess: Taylor to the third order, the jerk from the last two accelerations
            # (q + h v + h^2 (a / 2 + (a - a_prev) / 6), as an increment over the predictor)
            dk[i] = h * h * (beta * a[i] + (a[i] - a_prev[i]) / 6.0)
            dk_g[i] = dk[i]
            w[i] = speed * v_pred[i] + ds * c_v * dk[i]
        # b = r0 + E d_guess with r0 = (D0 + speed G) v_pred + K0 q_pred - F, the residual of
        # the predictor, in four products (G once, on speed v_pred + (speed - speed_ref) c_v
        # d_guess); and the scale of the residual's physical terms for the convergence test
        # (relative to the largest of M a, D v, K q, F, f as in the reference solver)
        # phase: predictor residual
        _matvec(DT, Dd, Di, Dp, v_pred, t_d)
        _matvec(GT, Gd, Gi, Gp, w, t_g)
        _matvec(KT, Kd, Ki, Kp, q_pred, t_k)
        _matvec(ET, Ed, Ei, Ep, dk, t_e)
        s_d = s_k = s_f = 1e-12  # three running maxima, not one chain three times as long
        for i in range(n):
            td = t_d[i] + t_g[i]
            tk = t_k[i] + t_e[i]
            b[i] = td + tk - F[i]
            s_d = max(s_d, abs(td))
            s_k = max(s_k, abs(tk))
            s_f = max(s_f, abs(F[i]))
        scale = max(s_d, s_k, s_f)
        exact = exact_mode or step == 0
        # Condensed Newton. The step's equations are A_ex d + r0 + P f(P^T (q_pred + d)) = 0
        # with the exact linear operator A_ex = A + E (A: the prepared Jacobian at the grid speed;
        # E: the speed offset from the grid, maneuver and Omega' terms, tiny). For a given d_guess
        # in E d, the linear DOFs follow from the nonlinear ones: d = y - Z f,
        # y = -A^-1 (r0 + E d_guess); so Newton runs on the compact nonlinear DOFs only,
        # d_c = y_c - ZP f(q_pred_c + d_c). The exact full residual is then checked; if E's lag
        # matters, d_guess is updated and the condensed solve repeated (a contraction of order
        # |A^-1 E|, about 1e-5).
        # Cracks: f = f_el(d_N) - B B^T (q_pred_c + d_c) with B known (crack_factor), so
        # (I - H B^T) d_c = y_c + H B^T q_pred_c - ZP f_el,  H = ZP B, and by Woodbury
        # (I - H B^T)^-1 = I + X B^T,  X = H (I - B^T H)^-1  (p x p, p = 2 per crack):
        # d_c = y'_c - ZPn f_el(d_N),  y'_c = (I + X B^T)(y_c + H B^T q_pred_c),
        # ZPn = (I + X B^T) ZP[:, N]; Newton on the mN element DOFs with ZPn, exact in the crack.
        # phase: crack operator
        if cracked:
            # B = W_x U_x + W_y U_y per crack (crack_weights), so H, B^T ZP and B^T H follow from
            # the call's projections of U_x and U_y (_crack_projections) by the weights
            for j in range(p):
                c = j // 2
                wx, wy = Wc[c, 0], Wc[c, 1]
                for r in range(m):
                    H[r, j] = wx * ZUx[r, j] + wy * ZUy[r, j]
                for c2 in range(mN):
                    BZ[j, c2] = wx * UZx[j, c2] + wy * UZy[j, c2]
                acc = 0.0
                for i in range(8):
                    acc += Bc[c, i, j % 2] * q_pred[nl[cd[c, i]]]
                bq[j] = acc
                for j2 in range(p):
                    c2 = j2 // 2
                    acc = 0.0
                    for a_ in range(2):
                        for b_ in range(2):
                            acc += Wc[c, a_] * Wc[c2, b_] * UU[2 * a_ + b_, j, j2]
                    Cm[j, j2] = (1.0 if j == j2 else 0.0) - acc
            _lu_factor(Cm, cpiv)
            for j2 in range(p):  # Cinv column by column
                for j in range(p):
                    unit[j] = 1.0 if j == j2 else 0.0
                _lu_solve(Cm, cpiv, unit, col)
                for j in range(p):
                    Cinv[j, j2] = col[j]
            for r in range(m):
                for j in range(p):
                    acc = 0.0
                    for k2 in range(p):
                        acc += H[r, k2] * Cinv[k2, j]
                    X[r, j] = acc
            for r in range(m):  # ZPn = ZP + X BZ, row by row (the inner loop vectorises)
                for c2 in range(mN):
                    ZPn[r, c2] = ZP[r, c2]
                for j in range(p):
                    x = X[r, j]
                    for c2 in range(mN):
                        ZPn[r, c2] += x * BZ[j, c2]
            zpn_cracked = True
        elif zpn_cracked:
            for r in range(m):
                for c2 in range(mN):
                    ZPn[r, c2] = ZP[r, c2]
            zpn_cracked = False
        converged = False
        it = 0
        it_factored = 0
        outer = 0
        for j in range(mN):
            dn[j] = dk[nl[j]]
        while outer < 3 and not converged:
            outer += 1
            # phase: A^-1 product
            _dense_matvec(AinvT, b, y, -1.0)
            for r in range(m):
                yc[r] = y[nl[r]]
            if cracked:  # y'_c = (I + X B^T)(y_c + H B^T q_pred_c)
                for r in range(m):
                    acc = 0.0
                    for j in range(p):
                        acc += H[r, j] * bq[j]
                    yc[r] += acc
                for j in range(p):
                    c, k = j // 2, j % 2
                    acc = 0.0
                    for i in range(8):
                        acc += Bc[c, i, k] * yc[cd[c, i]]
                    col[j] = acc
                for r in range(m):
                    acc = 0.0
                    for j in range(p):
                        acc += X[r, j] * col[j]
                    dc[r] = acc
                for r in range(m):
                    yc[r] += dc[r]
            inner_ok = False
            while it < max_iter:
                it += 1
                for j in range(mN):
                    qn[j] = q_pred[nl[j]] + dn[j]
                    vn[j] = v_pred[nl[j]] + c_v * dn[j]
                # phase: forces
                element_forces(qn, vn, trig, eph, ek, ed, ep, c_v, fn, te)
                # phase: condensed solve
                # g = dn - y'_N + ZPn f;  (I + ZPn Tn) ddn = -g: the iteration matrix built and
                # factored at a step's first iteration, then kept (chord iterations: the residual
                # g is exact; refactored if the chord is slow to converge)
                for r in range(mN):
                    acc = dn[r] - yc[r]
                    for c in range(mN):
                        acc += ZPn[r, c] * fn[c]
                    rhs[r] = -acc
                if it == 1 or it - it_factored >= CHORD_ITERATIONS:
                    it_factored = it
                    _factor_iteration(ZPn, ed, te, mN, woodbury, U, Mr, S, piv)
                    tf[:] = te
                _solve_iteration(ed, tf, mN, woodbury, U, Mr, S, piv, rhs, corr, g, z)
                dqmax = 0.0
                qmax = 0.0
                for r in range(mN):
                    dn[r] += corr[r]
                    dqmax = max(dqmax, abs(corr[r]))
                    qmax = max(qmax, abs(q_pred[nl[r]] + dn[r]))
                if not (dqmax == dqmax):
                    break
                if dqmax <= qtol * max(qmax, qref):
                    inner_ok = True
                    break
            if not inner_ok:
                break
            # phase: linear DOFs
            # forces at the converged nonlinear DOFs by the tangent (the last increment is below
            # qtol, so the linearisation error is of its square), the cracks' at the compact d
            # that follows, the full d, and the full residual
            _add_element_tangent(ed, te, corr, fn)
            for r in range(mN, m):
                fn[r] = 0.0
            if cracked:
                for r in range(m):
                    acc = yc[r]
                    for c in range(mN):
                        acc -= ZPn[r, c] * fn[c]
                    dc[r] = q_pred[nl[r]] + acc
                add_crack_force(Bc, cd, dc, fn)
            for r in range(m):
                scale = max(scale, abs(fn[r]))
            _dense_matvec(ZT, fn, t_z, -1.0)  # d = y - Z f
            for i in range(n):
                dk[i] = y[i] + t_z[i]
            # The step's residual R = r0 + A_ex d + P f. As d = -A^-1 b - Z f (Z = A^-1 P) and
            # b = r0 + E d_guess: R = E (d - d_guess), up to the rounding of A^-1 (1e-13 of the
            # terms). So it is bounded by |E| |d - d_guess| (norms: O(n)), and computed (E: two
            # sparse or small products) only where that bound is not below the tolerance. The
            # first step of each call computes the full residual too: where the two disagree,
            # the prepared inverse does not match the operators (a caller's mistake) and every
            # step of the call checks the full residual (slower, still exact). The magnitude
            # of M a for the scale: A d = -(b + P f).
            for i in range(n):
                Pf[i] = 0.0
            for j in range(m):
                Pf[nl[j]] = fn[j]
            dmax = 0.0
            for i in range(n):
                scale = max(scale, abs(b[i] + Pf[i]))
                diff[i] = dk[i] - dk_g[i]
                dmax = max(dmax, abs(diff[i]))
            if not exact and (norm_E1 + abs(ds) * c_v * norm_G) * dmax <= rtol * scale:
                converged = True
                break
            # phase: residual check
            _matvec(ET, Ed, Ei, Ep, diff, t_e)
            _matvec(GT, Gd, Gi, Gp, diff, t_g)
            for i in range(n):
                R[i] = t_e[i] + ds * c_v * t_g[i]
            if exact:
                # r0 + (c_a M + c_v (D0 + speed G) + K0) d + P f, from the operators themselves
                _matvec(GT, Gd, Gi, Gp, v_pred, t_g)
                _matvec(MT, Md, Mi, Mp, dk, w)
                _matvec(GT, Gd, Gi, Gp, dk, diff)
                _matvec(DT, Dd, Di, Dp, dk, t_e)
                for i in range(n):
                    w[i] = c_a * w[i] + c_v * (t_e[i] + speed * diff[i])
                _matvec(KT, Kd, Ki, Kp, dk, t_e)
                gap = 0.0
                for i in range(n):
                    full = t_d[i] + speed * t_g[i] + t_k[i] - F[i] + w[i] + t_e[i] + Pf[i]
                    gap = max(gap, abs(full - R[i]))
                    R[i] = full
                if step == 0 and gap > 0.01 * rtol * scale:
                    exact_mode = True
            rmax = 0.0
            for i in range(n):
                rmax = max(rmax, abs(R[i]))
            if not (rmax == rmax):
                break
            if rmax <= rtol * scale:
                converged = True
            else:
                # the next pass: b = r0 + E d (iterative refinement where R is the full one)
                for i in range(n):
                    b[i] += R[i]
                    dk_g[i] = dk[i]
                for j in range(mN):
                    dn[j] = dk[nl[j]]
        # phase: update
        if not converged:
            return step + 1
        for i in range(n):
            a_prev[i] = a[i]
            a[i] = dk[i] * c_a
            v[i] = v_pred[i] + gamma * h * a[i]
            q[i] = q_pred[i] + dk[i]
        ang[0] = psi % TWO_PI
        for k in range(nb):
            ang[1 + k] = cages[k] % TWO_PI
        speed_prev = speed
        stats[0] += it
        if it > stats[1]:
            stats[1] = it
        # phase: outputs
        n_out = out_rows.shape[0]
        n_acc = acc_rows.shape[0]
        _dense_matvec(out_rowsT, q, out[step, :n_out], 1.0)
        _dense_matvec(acc_rowsT, a, out[step, n_out: n_out + n_acc], 1.0)
        out[step, n_out + n_acc] = speed
        out[step, n_out + n_acc + 1] = ang[0]
    return 0


@parallel_njit
def run_batch(n_steps, R, op, held, tables, cfg, CODES):
    """Run :func:`run_steps` for many independent rotors of one model in parallel threads.

    The rotors differ in speed and unbalance: ``R`` is a :class:`Rotor` whose fields carry a
    leading rotor axis (row r is rotor r's), the other groups are shared.
    """
    Q, V, A, ANG, S0, S1, UA, UB, AINV, SREF, Z, ZP, OUT, STATS = R
    for r in prange(Q.shape[0]):
        CODES[r] = run_steps(
            n_steps,
            (Q[r], V[r], A[r], ANG[r], S0[r], S1[r], UA[r], UB[r], AINV[r], SREF[r], Z[r], ZP[r],
             OUT[r], STATS[r]),
            op,
            held,
            tables,
            cfg,
        )
