r"""The exponential engine: the reduced model's linear part integrated exactly, Newton on contacts.

Why (issue 31): Newmark's average-acceleration rule is the trapezoidal rule, whose discrete
frequency obeys ``tan(Omega_d h / 2) = omega h / 2``: at the 9.77 us step of the 51.2 kHz sensors a
10 kHz mode runs 3 % slow and a 20 kHz one 10 %, inside the band the sensors and the envelope
analyses look at. Here the linear part is not discretised at all.

**The split.** The reduced equations (:mod:`rotor_vib_node.solver.engine`)

.. math::  M \ddot q + D \dot q + K q = F(t) - P f(P^T q, P^T \dot q, t)

(``D = C + Omega_ref G``, ``f``: the support elements' internal force on the compact DOFs) are
written with a linear reference spring ``k_s`` per element (its ``linear_stiffness_N_m``, the ball
bearings' linearised stiffness; zero for a damper or a rub) moved from ``f`` into ``K``:
``K' = K + sum_e k_s Q_e Q_e^T``, ``f' = f - sum_e k_s Q_e Q_e^T u``. The split is exact (the same
equation); it makes ``K'`` non-singular (the shaft's rigid-body modes are carried by the nonlinear
bearings alone, so ``K`` is singular and the state matrix below would have Jordan blocks) and
leaves in ``f'`` only what is nonlinear.

**The modes.** With ``x = [q; v]``: ``x' = A x + B (F - P f')``, ``A = [[0, I], [-M^-1 K',
-M^-1 D]]``, ``B = [0; M^-1]``. ``A = V Lambda V^-1`` (a gyroscopic, damped system: complex,
in conjugate pairs; a real state keeps the pairs conjugate, so one of each pair is stepped and
counted twice, ``x = Re(sum_k w_k V_k z_k)``, ``w = 2`` for a pair and 1 for a real eigenvalue).
Each modal coordinate obeys ``z' = lambda z + b^T (F - P f')``.

**The step.** Over ``[t_n, t_n + h]`` a load known at the step's two ends and linear between
them would give exactly

.. math::  z_{n+1} = e^{\lambda h} z_n + \int_0^h e^{\lambda (h - s)}
           \left(p_n + (p_{n+1} - p_n) \tfrac{s}{h}\right) ds
           = e^{\lambda h} z_n + h(\varphi_1 - \varphi_2) p_n + h \varphi_2 p_{n+1}

(``phi_k(x) = sum_i x^i / (i + k)!`` at ``x = lambda h``; ``int_0^1 e^(x (1 - t)) t^j dt = j!
phi_(j+1)(x)``). The loads are held one order higher, as the quadratic through their values at
``t_(n-1), t_n, t_(n+1)``: ``p(s) = p_n + (s / h)(p_(n+1) - p_(n-1)) / 2 + (s / h)^2 (p_(n+1) -
2 p_n + p_(n-1)) / 2``, whose integral against the mode gives the weights of
:func:`load_weights`, ``h (phi_3 - phi_2 / 2)``, ``h (phi_1 - 2 phi_3)``, ``h (phi_2 / 2 +
phi_3)`` (an exponential Adams-Moulton rule; at ``lambda h -> 0`` the classical ``h (-1, 8, 5) /
12``). The structure's response is exact at any step: no frequency warping, no numerical damping;
the only approximation is the loads' hold, third order in ``h``, on the contact forces, which
vary at the ball passes and the defects' impacts, not at the structure's resonances. (The linear
hold, first tried, left the envelope lines of a spall 1.5-3.5 % low at 9.77 us: a linear
interpolation of samples attenuates their content as ``sinc^2``; the quadratic, 0.5-1.1 %.)

**The part of the contact forces inside the step.** A ball crossing a spall loses its load for
a few microseconds, less than a step: no sample of a smooth function. Its force's excess over
the defect-free ball's (``ball_bearing.kernel_force_ex``, at the deflection of each instant,
``d(s) = d_(n+1) - (1 - s/h) (d_(n+1) - d_n)``) is not held through the samples but taken by its
mean ``m0`` and first moment about the step's middle ``m1 = mean((s/h - 1/2) x)`` and integrated
as the linear load with both, ``x(s) = m0 + 12 m1 (s/h - 1/2)``: weights ``wa = h phi_1``,
``wb = 12 h (phi_2 - phi_1 / 2)`` (:func:`moment_weights`; the samples carry the defect-free
force). Why (measured, ``rotor_vib_node.accuracy`` at 19.5 us, one step a 51.2 kHz sample): the
crossing's average as a sample at the step's end, as first built, band-limits it as a box of the
step's width does, ``sinc(f h)``: -6 % at 10 kHz, the casing's envelope line at 3 x BPFO 5 % low;
its mean alone, placed in the step, +2-3 % at every frequency with the deflection held at the
step's end (the loss acts earlier than the displacement it is evaluated with, an error of first
order in h), -1.3 to -6 % with the deflection of its instant; with the moment too, +1.4 to +2.9 %
(and +0.3 to +0.9 % at 9.77 us). A mode's response to a pulse of width ``w`` inside the step is
then right to second order in ``w`` and the step (a single-mode model of 15 us pulses: 0.75 % at
10 kHz, against -7 % as a sample).

**The contacts.** ``p_(n+1)`` holds ``-P f'_(n+1)``, unknown (weight ``c1 = h (phi_2 / 2 +
phi_3)``). The contact DOFs' displacement and velocity at the step's end are affine in it:
``u = u_hat - Hu f``, ``v = v_hat - Hv f`` with ``Hu = Re(sum w V_u c1 b_P^T)``, so Newton runs
on the support elements' forces only (:mod:`rotor_vib_node.solver.modalkernel`), with the
elements' position and velocity tangents (the part inside the step adds ``- Ga m0 - Gb m1``
to ``u``, ``Ga = Re(sum w V_u (wa - c1) b_P^T)``, ``Gb`` with ``wb``, taken at the last iterate:
a fixed point inside the Newton, its influence a ball's stiffness against the bearing's); a
breathing crack, linear in the displacement, is condensed into it exactly (the part inside the
step's influence on the crack's DOFs is left out of the condensation: a ball's loss acts on the
bearing's DOFs); the modes then take the converged forces. Per step: the modal update (``r``
complex multiplications), one ``2m x r`` projection, one ``r x m``, the outputs' rows.

**Hard contacts.** A damper ring on its housing is a penalty spring of
``k_c = 5e10 N/m^1.5`` (``squeeze_film_damper``): a contact whose dynamics take a few
microseconds (about 7 kHz against the ring's mass at the demo's 20-30 um penetration). The held
loads' quadratic is third order in ``h`` only while the force is smooth on the step's scale; at
19.53 us through such a contact the Newton needs 7-8 iterations a step and, measured on a
run-up from 30000 to 45000 rpm on the flexible casings, the engine drifts off the converged
solution from 35000 rpm and stays on the housings at 45000 rpm (236 um) where the Newmark
reference at 9.77, 4.88 and 2.44 us and this engine at 9.77 and 4.88 us all jump down to 164
um at about 43000 rpm: a wrong branch of the damper's bistable response, not a few per cent. At
h / 2 it follows the reference (the jump within 0.1 um, 1.2-1.7 iterations a step, faster than
at h there). So a frame that starts with any element's relative displacement beyond
``SUBSTEP_NEAR`` (0.9) of the clearance its kind reports (``ElementKind.contact_clearance``) runs
at h / 2, and so does every frame for ``SUBSTEP_HOLD_S`` (20 ms) after: an orbit off the centre
shows its far side at some frame start within a few frames (a 1 ms frame is 0.75 of a
revolution at 45000 rpm), and the hold keeps the frames between (``Engine.advance``: ``2 n``
steps of h / 2, every second row returned: the same instants). The modes at h / 2 are those at
h with the step's weights and influence matrices (:func:`modes_at_step`), prepared with them. A
:class:`ModalBatch` steps at h throughout.

**On the speed grid.** The modes depend on the spin speed (``Omega G``): they are prepared on a
geometric grid of 1 % steps (``ModalEngine.grid_step_rel``; at a steady speed at exactly it), and
what the prepared modes lack (the speed's offset from the grid point times ``G``, at most 0.5 % of
the gyroscopic term, ``Omega' Kst``, the maneuver's damping and stiffness, a fault stiffness that
moved) enters as a load on the modes below ``E_CUTOFF_HZ`` (:func:`missing_terms`), evaluated at
the step's start and held over it; tested against the converged Newmark solution through a pitch
maneuver and a run-down.
"""

from __future__ import annotations

import contextlib
import math

import numpy as np
import scipy.linalg

try:  # scikit-learn's dependency; where it is missing the modes are prepared on BLAS's threads
    from threadpoolctl import threadpool_limits
except ImportError:  # pragma: no cover
    threadpool_limits = None

from .engine import Batch, Engine, kernel_settings
from .modalkernel import (HISTORY_MATRIX, history_size, ModalHeld, ModalRotor, Modes,
                          run_modal_batch, run_modal_steps)
from .newmark import RotorState, SolverSettings

# the longest internal step with sensors: one sample at 51.2 kHz, two at 25.6 kHz; measured
# (rotor_vib_node.accuracy, tests/test_modal.py), the envelope lines at 1-3 x BPFO within 2.2 %
# (casing accelerometer) and 2.9 % (journal) of the converged reference at 19.53 us, with the
# contact forces' part inside the step carried by its mean and first moment (module docstring;
# held as a sample at the step's end, as first built, the casing's 3 x BPFO was 5 % low there)
MODAL_SENSOR_STEP_S = 19.6e-6
# the contacts' Newton stops when its error estimate (CVODE's) is below this, relative to the
# contact DOFs' displacement (Engine's default 1e-7): measured, it moves the envelope lines at
# 3 x BPFO by 0.2 % (51.2 kHz: -1.1 -> -1.3 %, 25.6 kHz: -2.6 -> -2.8 %), the orbit metrics by
# less than 0.01 %, and takes 1.0 iterations a step at 20 us instead of 2.1 (1.2 at 3e-7)
MODAL_QTOL = 1e-6
# a frame that starts with a hard contact (a damper ring on its housing) beyond this part
# of its clearance runs at h / 2, and so does every frame for SUBSTEP_HOLD_S after (module
# docstring, "Hard contacts")
SUBSTEP_NEAR = 0.9
SUBSTEP_HOLD_S = 0.02
E_CUTOFF_HZ = 8000.0  # the missing linear terms act on the modes up to here (missing_terms)
PHI_SERIES = 0.5  # |lambda h| below which the phi functions are summed as series
MAX_CONDITION = 1e10  # of the eigenvector matrix: above, the modes are refused


def phi_functions(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return ``phi_1, phi_2, phi_3`` at complex x: ``phi_k(x) = sum_i x^i / (i + k)!``.

    ``phi_1 = (e^x - 1) / x``, ``phi_2 = (e^x - 1 - x) / x^2``, ``phi_3 = (e^x - 1 - x - x^2 / 2)
    / x^3``; summed as series below ``|x| = PHI_SERIES`` (the closed forms cancel there: phi_3
    loses ``eps / |x|^3`` of itself), 24 terms (below 1e-24 of the sum at ``|x| < 1``).
    """
    x = np.asarray(x, dtype=complex)
    small = np.abs(x) < PHI_SERIES
    xs = np.where(small, 1.0, x)
    e = np.exp(xs)
    closed = ((e - 1) / xs, (e - 1 - xs) / xs**2, (e - 1 - xs - xs**2 / 2) / xs**3)
    out = []
    for k, c in zip((1, 2, 3), closed):
        series = sum(x**i / math.factorial(i + k) for i in range(24))
        out.append(np.where(small, series, c))
    return tuple(out)


def load_weights(lam: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return the weights (cm, c0, c1) of the loads at t_(n-1), t_n, t_(n+1) in a step (s).

    The load's quadratic through its three values (module docstring): ``h (phi_3 - phi_2 / 2)``,
    ``h (phi_1 - 2 phi_3)``, ``h (phi_2 / 2 + phi_3)``; at ``lambda h -> 0`` Adams-Moulton's
    third-order weights ``h (-1, 8, 5) / 12``.
    """
    p1, p2, p3 = phi_functions(lam * h)
    return h * (p3 - p2 / 2), h * (p1 - 2 * p3), h * (p2 / 2 + p3)


def moment_weights(lam: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Return the weights (wa, wb) of a load's mean and first moment over a step (s).

    A load inside the step given by its mean ``m0`` and its first moment about the step's
    middle ``m1 = mean((s / h - 1/2) p)``, held as the linear function with both, ``p(s) = m0 +
    12 m1 (s / h - 1/2)``: ``int_0^h e^(lambda (h - s)) p(s) ds = wa m0 + wb m1`` with ``wa = h
    phi_1``, ``wb = 12 h (phi_2 - phi_1 / 2)`` (``int_0^1 e^(x (1 - t)) t dt = phi_2(x)``).
    """
    p1, p2, _ = phi_functions(lam * h)
    return h * p1, 12.0 * h * (p2 - p1 / 2)


def split_stiffness(n: int, nl: np.ndarray, ed: np.ndarray, ks: np.ndarray) -> np.ndarray:
    """Return ``sum_e ks_e Q_e Q_e^T`` on ``n`` stepped DOFs (compact positions ``nl``)."""
    Ks = np.zeros((n, n))
    for e in range(len(ks)):
        a = [nl[ed[e, 0]], nl[ed[e, 1]]]
        b = [nl[ed[e, 2]], nl[ed[e, 3]]] if ed[e, 2] >= 0 else None
        for i in range(2):
            Ks[a[i], a[i]] += ks[e]
            if b is not None:
                Ks[b[i], b[i]] += ks[e]
                Ks[a[i], b[i]] -= ks[e]
                Ks[b[i], a[i]] -= ks[e]
    return Ks


def modal_basis(M, D, K) -> tuple:
    """Return the modes of ``M q'' + D q' + K q``: ``(lam, V, W, keep, w, Minv)`` (module doc).

    ``lam, V`` the state matrix's eigenvalues and eigenvectors, ``W = V^-1``, ``keep`` one of
    each conjugate pair (slowest first), ``w`` their weights (2 for a pair, 1 for a real one).
    What :func:`prepare_modes` needs at any step. Raises ValueError if the eigenvectors are too
    ill-conditioned to carry the state (a near-defective system).
    """
    n = M.shape[0]
    Minv = scipy.linalg.inv(M)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -Minv @ K
    A[n:, n:] = -Minv @ D
    lam, V = scipy.linalg.eig(A, check_finite=False)
    W = scipy.linalg.inv(V, check_finite=False)
    cond = np.linalg.norm(V, 1) * np.linalg.norm(W, 1)  # (the SVD's would cost as much as eig)
    if not np.isfinite(cond) or cond > MAX_CONDITION:
        raise ValueError(f'the modes are ill-conditioned (cond_1(V) = {cond:.3g}): '
                         'use the Newmark engine')
    keep = np.flatnonzero(lam.imag >= 0.0)
    keep = keep[np.argsort(lam[keep].imag, kind='stable')]  # slowest first (missing_terms)
    w = np.where(lam[keep].imag > 0.0, 2.0, 1.0)
    if int(round(w.sum())) != 2 * n:
        raise ValueError('the modes do not come in conjugate pairs')
    return lam[keep], V, W, keep, w, Minv


def prepare_modes(M, D, K, h, nl, out_rows, acc_rows, ks, m_newton=0) -> Modes:
    """Return the :class:`~.modalkernel.Modes` of ``M q'' + D q' + K q`` at step ``h``.

    ``K`` includes the split springs (module docstring); a displacement output that reads one of
    the first ``m_newton`` compact DOFs (``nl``: the Newton's) is taken from the Newton, the others
    are projected from the modes (the step enters only :func:`_step_fields`: the same modes at
    another step, :func:`modes_at_step`). Raises ValueError if the eigenvectors are too
    ill-conditioned to carry the state.
    """
    n = M.shape[0]
    lam, V, W, keep, w, Minv = modal_basis(M, D, K)
    Bm = W[keep, n:] @ Minv
    Vq = V[:n, keep] * w  # (n, r): q = Re(Vq z)
    Vv = V[n:, keep] * w
    BmP = Bm[:, nl]
    Vb = np.vstack([Vq[nl], Vv[nl]])
    oj = np.full(len(out_rows), -1, dtype=np.int64)
    for i, row in enumerate(out_rows):
        hit = np.flatnonzero(row)
        if len(hit) == 1 and row[hit[0]] == 1.0:
            where = np.flatnonzero(nl[:m_newton] == hit[0])
            oj[i] = where[0] if len(where) else -1
    op = np.flatnonzero(oj < 0).astype(np.int64)
    fields = {'lr': _c(lam.real), 'li': _c(lam.imag), 'Wq': _c(W[keep, :n]),
              'Wv': _c(W[keep, n:]), 'Bm': _c(Bm), 'op': op, 'oj': oj,
              'ks': _c(np.asarray(ks, dtype=float))}
    for name, X in (('BP', BmP), ('Vb', Vb), ('Vq', Vq), ('Vv', Vv), ('Vo', out_rows[op] @ Vq),
                    ('Va', acc_rows @ Vv)):
        fields[name + 'r'], fields[name + 'i'] = _split(X)
    return Modes(**fields, **_step_fields(lam, BmP, Vq[nl], Vv[nl], h))


def _c(x: np.ndarray) -> np.ndarray:
    """Return ``x`` C-contiguous (the kernel's layout)."""
    return np.ascontiguousarray(x)


def _split(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return the real and imaginary parts of ``X.T``: (rows, r) -> (r, rows), mode by mode."""
    return _c(X.T.real), _c(X.T.imag)


def _step_fields(lam, BmP, VqP, VvP, h: float) -> dict:
    """Return the fields of :class:`~.modalkernel.Modes` that depend on the step ``h``.

    ``lam`` (r,) the kept eigenvalues, ``BmP`` (r, m) their loads per unit force on the compact
    DOFs, ``VqP``, ``VvP`` (m, r) the compact DOFs' displacement and velocity per mode: the
    propagator ``exp(lambda h)``, the load weights (:func:`load_weights`,
    :func:`moment_weights`) and the contact DOFs' influence matrices (module docstring).
    """
    cm, c0, c1 = load_weights(lam, h)
    wa, wb = moment_weights(lam, h)
    e = np.exp(lam * h)

    def influence(V, weight):  # (m, m), transposed
        return _c(np.real(V @ (weight[:, None] * BmP)).T)

    out = {}
    for name, x in (('e', e), ('cm', cm), ('c0', c0), ('c1', c1), ('wa', wa), ('wb', wb)):
        out[name + 'r'], out[name + 'i'] = _c(x.real), _c(x.imag)
    out.update(HuT=influence(VqP, c1), HvT=influence(VvP, c1),
               # a load's mean, less the end load's Hu
               GaT=influence(VqP, wa - c1), GvaT=influence(VvP, wa - c1),
               GbT=influence(VqP, wb), GvbT=influence(VvP, wb))
    return out


def modes_at_step(modes: Modes, h: float) -> Modes:
    """Return ``modes`` (of any step) at the step ``h``: the same modes, their step's fields."""
    m = modes.BPr.shape[0]
    Vb = (modes.Vbr + 1j * modes.Vbi).T  # (2 m, r)
    steps = _step_fields(modes.lr + 1j * modes.li, (modes.BPr + 1j * modes.BPi).T, Vb[:m],
                         Vb[m:], h)
    return modes._replace(**steps)


def missing_terms(modes: Modes, D_E: np.ndarray, K_E: np.ndarray, r_E: int) -> np.ndarray:
    """Return the kernel's ``E4`` (4, r_E, r_E): the terms the modes lack, on the slowest r_E.

    ``f_E = -D_E v - K_E q`` (``D_E``: the maneuver's damping and the speed's offset from the
    prepared one times G; ``K_E``: the maneuver's stiffness, ``Omega' Kst``, a fault's stiffness
    not in the modes) is a load on the modes: ``p_E = Bm f_E``, with ``q = Re(Vq z)``,
    ``v = Re(Vv z)``; so ``p_E = A zr + B zi`` with ``X = -(D_E Vv + K_E Vq)``, ``A = Bm Re X``,
    ``B = -Bm Im X``. On the modes below ``E_CUTOFF_HZ`` only: these terms act through the
    shaft's motion (the disks' tilt for G; the maneuver's are ten orders of magnitude below
    the mass term), which the casing's and the high modes hardly carry; tested against the
    Newmark reference through a maneuver and a run-down.
    """
    s = slice(0, r_E)
    Vq = (modes.Vqr[s] + 1j * modes.Vqi[s]).T
    Vv = (modes.Vvr[s] + 1j * modes.Vvi[s]).T
    X = -(D_E @ Vv + K_E @ Vq)
    Bm = modes.Bm[s]
    A = Bm @ X.real
    B = -(Bm @ X.imag)
    return np.ascontiguousarray(np.stack([A.real.T, A.imag.T, B.real.T, B.imag.T]))


NO_TERMS = np.zeros((4, 0, 0))


def _one_thread():
    """Return a context that keeps BLAS on one thread.

    The eigensolver at these sizes: 4.7 ms a speed on one, 22 ms on this machine's two, which
    contend.
    """
    return threadpool_limits(1) if threadpool_limits is not None else contextlib.nullcontext()


class ModalEngine(Engine):
    """The exponential engine on the Craig-Bampton model (module docstring).

    The :class:`~rotor_vib_node.solver.engine.Engine`'s model, speed grid, faults, maneuver
    terms and frame logic; its prepared "factors" are :class:`~.modalkernel.Modes`, its kernel
    :func:`~.modalkernel.run_modal_steps`.
    """

    grid_step_rel = 0.01  # the modes' speed grid: the offset (0.5 % at most) is a missing term
    substep_near = SUBSTEP_NEAR  # frame_level's threshold (math.inf: never sub-step)
    e_cutoff_hz = E_CUTOFF_HZ  # the modes the missing terms act on (missing_terms)

    def __init__(self, model, h, options=None, max_speed_rad_s=None, **fields_):
        """Build the engine (``Engine``'s arguments; always reduced)."""
        super().__init__(model, h, options, reduced=True, **fields_)
        if self.options.settings is None:
            self.settings = SolverSettings(rtol=1e-6, qtol=MODAL_QTOL)
        ed = self.kargs.ed
        self._m_newton = int(ed.max()) + 1  # the elements' compact DOFs (the Newton's)
        self._newton_modes = None  # the modes whose Newton matrix the last call left
        self._history_size = history_size(len(self.nl), self._m_newton)
        self._settings = {}  # the kernel's settings tuple by step
        self.ks = np.array([el.kind.linear_stiffness_N_m(el.params)
                            for el in self.system.elements], dtype=float)
        self.K_split = split_stiffness(self.n, self.nl, ed, self.ks)
        self._contact_table = None  # (element revision, _contacts())
        self._near_t = -math.inf  # when a frame last started near a hard contact (frame_level)
        if max_speed_rad_s:
            self.prepare(max_speed_rad_s)

    def factors_at(self, speed_rad_s: float, level: int = 0):
        """Return the :class:`~.modalkernel.Modes` at exactly ``speed_rad_s``, step h / 2^level."""
        with _one_thread():
            return tuple(prepare_modes(self.M, self.C + speed_rad_s * self.G,
                                       self._K_jac + self.K_split, self.h / 2**level, self.nl,
                                       self.out_rows, self.acc_rows, self.ks,
                                       self._m_newton))

    def factors(self, speed_rad_s: float, level: int = 0):
        """Return the modes at the grid speed nearest ``speed_rad_s``, step h / 2^level (cached).

        ``Engine.factors``; where the rotor has a hard contact the modes at ``h / 2``
        (:meth:`frame_level`) are prepared with those at ``h``: the same modes, the step's
        weights and influence matrices (:func:`modes_at_step`: 1 ms against 12 for the modes at
        50 DOF, 2026-12-25).
        """
        index = self.grid_index(speed_rad_s)
        f = self._factors.get((index, level))
        if f is None:
            base = self._factors.get((index, 0))
            if base is None:
                base = self._factors[index, 0] = self.factors_at(self.grid_speed(index))
            for k in {level} | ({1} if self._contacts() else set()):
                if (index, k) not in self._factors:
                    self._factors[index, k] = tuple(modes_at_step(Modes(*base), self.h / 2**k))
            f = self._factors[index, level]
        return f

    def _contacts(self) -> list:
        """Return the hard contacts: ``(ax, ay, bx, by, offset_x_m, offset_y_m, 1 / clearance)``.

        ``ax .. by``: indices in the stepped ``q`` of the element's two points (``b``: ``-1`` for
        ground), of every element whose kind reports a ``contact_clearance`` (``ElementKind``);
        rebuilt when a fault changed an element's parameters. Plain Python numbers: read once a
        frame for two dampers, a loop over them costs 2 us where numpy's fancy indexing cost 17.
        """
        revision = self.system.element_revision
        if self._contact_table is None or self._contact_table[0] != revision:
            ed, nl = self.kargs.ed, self.nl
            rows = []
            for e, el in enumerate(self.system.elements):
                c = el.kind.contact_clearance(el.params)
                if c is not None:
                    b = (int(nl[ed[e, 2]]), int(nl[ed[e, 3]])) if ed[e, 2] >= 0 else (-1, -1)
                    rows.append((int(nl[ed[e, 0]]), int(nl[ed[e, 1]])) + b
                                + (float(c[1]), float(c[2]), 1.0 / c[0]))
            self._contact_table = (revision, rows)
        return self._contact_table[1]

    def frame_level(self, st: RotorState) -> int:
        """Return 1 (the frame at ``h / 2``) near a hard contact, else 0 (``Engine``'s).

        Near: a frame that starts with a contact's relative displacement beyond
        ``substep_near`` (``SUBSTEP_NEAR``) of its clearance, and every frame for
        ``SUBSTEP_HOLD_S`` after (module docstring, "Hard contacts").
        """
        q = st.q
        for ax, ay, bx, by, ox, oy, inv in self._contacts():
            dx, dy = q.item(ax) - ox, q.item(ay) - oy
            if bx >= 0:
                dx, dy = dx - q.item(bx), dy - q.item(by)
            if math.hypot(dx, dy) * inv > self.substep_near:
                self._near_t = st.t
        # (a state that went back in time, a reset, does not inherit the hold)
        return 1 if 0.0 <= st.t - self._near_t <= SUBSTEP_HOLD_S else 0

    def prepare(self, max_speed_rad_s: float) -> int:
        """Prepare the modes of the speed grid up to ``max_speed_rad_s`` (``Engine.prepare``)."""
        with _one_thread():
            return super().prepare(max_speed_rad_s)

    def _kernel(self, st: RotorState, n_steps, h, level, speed0, speed1, out, stats) -> int:
        modes, speed_ref = self._reference(speed0, speed1, level)
        ang = np.concatenate([[st.spin_angle_rad], st.cage_angles_rad])
        E4 = self._missing(modes, speed0, speed1, speed_ref, n_steps * h)
        if st.history is None or len(st.history) != self._history_size:
            st.history = np.zeros(self._history_size)
        elif modes is not self._newton_modes:  # its Newton matrix is of other modes
            st.history[2 * len(self.nl) + HISTORY_MATRIX] = 0.0
        self._newton_modes = modes
        cfg = self._settings.get(h)
        if cfg is None:
            cfg = self._settings[h] = tuple(kernel_settings(self.settings, h))
        code = run_modal_steps(
            n_steps,
            tuple(ModalRotor(st.q, st.v, st.a, ang, speed0, speed1, self.unb_a, self.unb_b,
                             speed_ref, st.history, out, stats)),
            modes,
            tuple(ModalHeld(E4, self._F0, self._F1, self.cage_ratios, self.nl)),
            tuple(self.kargs),
            cfg,
        )
        return self._after_call(st, ang, code, n_steps, h, speed0, speed1)

    def _missing(self, modes: tuple, speed0, speed1, speed_ref, duration_s) -> np.ndarray:
        """Return the call's ``E4`` (:func:`missing_terms`; NO_TERMS where they are all zero).

        The speed's offset at the call's middle (a frame's speed change is a small part of it).
        """
        accel = (speed1 - speed0) / duration_s
        ds = 0.5 * (speed0 + speed1) - speed_ref
        if ds == 0.0 and accel == 0.0 and self._dKF is None and self._maneuver_zero:
            return NO_TERMS
        K_E = self._KB if self._dKF is None else self._KB + self._dKF
        modes = Modes(*modes)
        r_E = int(np.sum(np.abs(modes.li) <= 2 * np.pi * self.e_cutoff_hz))
        return missing_terms(modes, self._DB + ds * self.G, K_E + accel * self.Kst, r_E)


# the axis of each field of Modes along which it runs over the modes (None: not per mode)
MODE_AXIS = {name: (1 if name in ('BPr', 'BPi') else None
                    if name in ('HuT', 'HvT', 'GaT', 'GvaT', 'GbT', 'GvbT', 'op', 'oj', 'ks')
                    else 0) for name in Modes._fields}


def stack_modes(modes: list[Modes]) -> tuple:
    """Return the fields of ``modes`` stacked along a leading rotor axis, as a plain tuple.

    Each padded with zero modes to the most any has (a zero mode: no eigenvalue, propagator,
    weight, load or projection; its coordinate stays zero and adds nothing).
    """
    r = max(len(x.lr) for x in modes)
    out = []
    for name in Modes._fields:
        axis = MODE_AXIS[name]
        fields = [getattr(x, name) for x in modes]
        if axis is not None:
            fields = [np.pad(f, [(0, r - f.shape[axis]) if k == axis else (0, 0)
                                 for k in range(f.ndim)]) for f in fields]
        out.append(np.ascontiguousarray(np.stack(fields)))
    return tuple(out)


class ModalBatch(Batch):
    """Many independent rotors of a :class:`ModalEngine` at steady speeds, stepped together.

    :func:`~.modalkernel.run_modal_batch` (numba threads): as :class:`~.engine.Batch`, with each
    rotor's modes prepared at exactly its speed (so only a maneuver leaves terms they lack), its
    contact forces' and Newton's history; at h throughout (no sub-stepping near a hard contact,
    module docstring).
    """

    def __init__(self, engine: ModalEngine, speeds_rad_s, maneuver=None):
        modes = [Modes(*f) for f in self._start(engine, speeds_rad_s, maneuver)]
        n = len(self.speeds)
        self.SPEED_REF = self.speeds.copy()
        self.MODES = stack_modes(modes)
        terms = [engine._missing(x, s, s, s, 1.0) for x, s in zip(modes, self.speeds)]
        r_E = max(t.shape[1] for t in terms)
        self.E4 = np.zeros((n, 4, r_E, r_E))
        for k, t in enumerate(terms):
            self.E4[k, :, :t.shape[1], :t.shape[1]] = t
        self.HIST = np.zeros((n, engine._history_size))
        self.STATS = np.zeros((n, 3), dtype=np.int64)

    def _run(self, n_steps: int, out: np.ndarray) -> None:
        """Call :func:`~.modalkernel.run_modal_batch` (``Batch._run``)."""
        e = self.engine
        run_modal_batch(
            n_steps,
            tuple(ModalRotor(self.Q, self.V, self.A, self.ANG, self.speeds, self.speeds, self.UA,
                             self.UB, self.SPEED_REF, self.HIST, out, self.STATS)),
            self.MODES,
            tuple(ModalHeld(self.E4, e._F0, e._F1, e.cage_ratios, e.nl)),
            tuple(e.kargs),
            tuple(kernel_settings(e.settings, e.h)),
            self.CODES,
        )


ModalEngine.batch_class = ModalBatch
