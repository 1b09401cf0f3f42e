"""Newmark-beta time stepping with Newton-Raphson on the nonlinear support forces.

Per step t_n -> t_n + h, with the speed, angular acceleration and maneuver state at t_n + h:

    predictor   q~ = q_n + h v_n + h^2 (1/2 - beta) a_n,     v~ = v_n + h (1 - gamma) a_n
    unknown     d = q_{n+1} - q~ (not q: see _try_step);  a = d / (beta h^2);  v = v~ + gamma h a
    residual    R(q) = M a + D v + Kt q + f_nl(q, v) - F
    Newton      J dq = -R,  J = M / (beta h^2) + gamma / (beta h) (D + df/dv) + Kt + df/dq

Average acceleration (gamma = 1/2, beta = 1/4) by default: unconditionally stable, no numerical
damping, energy-conserving for the undamped linear part (tested). The linear part of J is
factorised (LU) and reused while the speed changes by less than ``refactor_speed_tol`` (relative)
and the maneuver state by less than ``refactor_maneuver_tol``; the nonlinear tangent, nonzero only
on the bearing and damper DOFs, enters through the push-through (Woodbury) identity ``(A + P N
P^T)^-1 = A^-1 - Z (I + N P^T Z)^-1 N P^T A^-1`` with ``Z = A^-1 P`` (a small solve per iteration).
The residual is always exact, so a stale factorisation costs iterations, not accuracy.

Convergence needs both ``|R|_inf <= rtol * scale`` (scale: the largest of the terms of R) and
``|dq|_inf <= qtol * max(|q|_inf, q_ref)``. A step that does not converge in ``max_iterations`` is
halved (up to ``max_halvings`` times, taken as 2^k sub-steps); a step that still fails raises
:class:`SolverFailure` and leaves the state as it was. No NaN is ever stored in the state.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
import math
from typing import Callable

import numpy as np
import scipy.linalg

from .system import RotorSystem
from ..errors import RotorVibError
from ..model.maneuver import ManeuverState

TWO_PI = 2.0 * math.pi


class SolverFailure(RotorVibError):
    """A step did not converge even after halving; the state is unchanged."""


@dataclass
class SolverSettings:
    """Newmark parameters, Newton tolerances and the step-halving limit."""

    gamma: float = 0.5
    beta: float = 0.25
    rtol: float = 1e-8
    qtol: float = 1e-9
    q_ref_m: float = 1e-6
    max_iterations: int = 12
    max_halvings: int = 4
    refactor_speed_tol: float = 2e-3
    refactor_maneuver_tol: float = 1e-2

    def validate(self) -> None:
        """Raise ValueError unless gamma and beta are unconditionally stable."""
        if not (
            0.0 < self.beta <= 0.5
            and self.gamma >= 0.5
            and self.beta >= 0.25 * (self.gamma + 0.5) ** 2 - 1e-12
        ):
            raise ValueError(
                f'Newmark gamma={self.gamma}, beta={self.beta} is not unconditionally stable '
                '(need gamma >= 1/2, beta >= (gamma + 1/2)^2 / 4)'
            )


@dataclass
class Inputs:
    """Speed and maneuver at one instant (what the solver needs from the outside world)."""

    speed_rad_s: float
    accel_rad_s2: float = 0.0
    maneuver: ManeuverState = field(default_factory=ManeuverState)


InputFn = Callable[[float], Inputs]


@dataclass
class RotorState:
    """Everything needed to continue a simulation: can be copied, saved and restored."""

    t: float
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    spin_angle_rad: float  # integral of Omega dt, wrapped to [0, 2 pi)
    cage_angles_rad: np.ndarray  # per bearing, wrapped to [0, 2 pi)
    speed_rad_s: float
    steps: int = 0
    failures: int = 0
    iterations_last: int = 0  # most Newton iterations of a step in the last step or advance call
    # an engine's own step history (the modal engine: the last two steps' contact forces and
    # their spacing, for its third-order load interpolation); None: none yet (not saved)
    history: np.ndarray | None = None

    def copy(self) -> 'RotorState':
        """Return a deep copy."""
        return copy.deepcopy(self)

    def save(self, path) -> None:
        """Write the state to an ``.npz`` file (restore it with :meth:`load`)."""
        np.savez(
            path,
            t=self.t,
            q=self.q,
            v=self.v,
            a=self.a,
            spin_angle_rad=self.spin_angle_rad,
            cage_angles_rad=self.cage_angles_rad,
            speed_rad_s=self.speed_rad_s,
            counters=np.array([self.steps, self.failures, self.iterations_last]),
        )

    @staticmethod
    def load(path) -> 'RotorState':
        """Read a state written by :meth:`save`."""
        with np.load(path) as d:
            steps, failures, its = (int(x) for x in d['counters'])
            return RotorState(
                float(d['t']),
                d['q'].copy(),
                d['v'].copy(),
                d['a'].copy(),
                float(d['spin_angle_rad']),
                d['cage_angles_rad'].copy(),
                float(d['speed_rad_s']),
                steps,
                failures,
                its,
            )


@dataclass
class StepStats:
    """Counters of the reference solver: Newton iterations and step halvings."""

    iterations: int = 0
    halvings: int = 0


class NewmarkSolver:
    """Steps a :class:`RotorSystem` with Newmark-beta + Newton-Raphson (module docstring)."""

    def __init__(self, system: RotorSystem, settings: SolverSettings | None = None):
        self.system = system
        self.settings = settings or SolverSettings()
        self.settings.validate()
        self._factor_key = None
        self._lu = None
        self._Z = None
        self._ops_key = None
        self._ops = None
        self._cage_ratios = system.angle_ratios()
        self.stats = StepStats()

    # ------------------------------------------------------------------ state
    def initial_state(self, inputs: Inputs, t0: float = 0.0) -> RotorState:
        """Return the state at rest (q = v = 0), with the acceleration the equations give at t0."""
        n = self.system.n_dof
        q = np.zeros(n)
        v = np.zeros(n)
        cages = np.zeros(len(self._cage_ratios))
        D, Kt = self.system.linear_operators(
            inputs.speed_rad_s, inputs.accel_rad_s2, inputs.maneuver
        )
        F = self.system.external_force(
            inputs.speed_rad_s, inputs.accel_rad_s2, 0.0, inputs.maneuver
        )
        f, _ = self.system.nonlinear(q, v, cages, 0.0)
        a = scipy.linalg.solve(self.system.M, F - D @ v - Kt @ q - f, assume_a='pos')
        return RotorState(t0, q, v, a, 0.0, cages, inputs.speed_rad_s)

    # ------------------------------------------------------------------ factorisation
    def _operators(self, h: float, inputs: Inputs):
        s = self.settings
        m = inputs.maneuver
        key_speed = inputs.speed_rad_s
        mvec = np.concatenate([m.omega_rad_s, m.omega_dot_rad_s2, [inputs.accel_rad_s2 * 1e-3]])
        if self._factor_key is not None:
            h0, sp0, mv0 = self._factor_key
            same_h = h == h0
            same_speed = abs(key_speed - sp0) <= s.refactor_speed_tol * max(abs(sp0), 1.0)
            same_man = np.max(np.abs(mvec - mv0)) <= s.refactor_maneuver_tol * max(
                1.0, np.max(np.abs(mv0))
            )
            if same_h and same_speed and same_man:
                return
        D, Kt = self.system.linear_operators(inputs.speed_rad_s, inputs.accel_rad_s2, m)
        A = self.system.M / (s.beta * h * h) + (s.gamma / (s.beta * h)) * D + Kt
        self._lu = scipy.linalg.lu_factor(A, check_finite=False)
        P = np.zeros((self.system.n_dof, len(self.system.nl_dofs)))
        P[self.system.nl_dofs, np.arange(len(self.system.nl_dofs))] = 1.0
        self._Z = scipy.linalg.lu_solve(self._lu, P, check_finite=False)
        self._ZP = self._Z[self.system.nl_dofs, :]
        self._factor_key = (h, key_speed, mvec)

    def _linear(self, inp: Inputs):
        """(D, Kt) at the inputs, reused while the inputs are the same (steady operation)."""
        m = inp.maneuver
        key = (inp.speed_rad_s, inp.accel_rad_s2, *m.omega_rad_s, *m.omega_dot_rad_s2)
        if key != self._ops_key:
            self._ops = self.system.linear_operators(inp.speed_rad_s, inp.accel_rad_s2, m)
            self._ops_key = key
        return self._ops

    # ------------------------------------------------------------------ one step
    def _try_step(self, st: RotorState, h: float, inp: Inputs):
        """One Newmark step of length h.

        Returns the new state or None if Newton did not converge.
        """
        s = self.settings
        sys_ = self.system
        self._operators(h, inp)
        D, Kt = self._linear(inp)
        # the spin angle advances by the integral of a linearly varying speed over the step
        dpsi = 0.5 * (st.speed_rad_s + inp.speed_rad_s) * h
        psi = st.spin_angle_rad + dpsi
        cages = st.cage_angles_rad + self._cage_ratios * dpsi
        F = sys_.external_force(inp.speed_rad_s, inp.accel_rad_s2, psi, inp.maneuver)
        q_pred = st.q + h * st.v + h * h * (0.5 - s.beta) * st.a
        v_pred = st.v + h * (1.0 - s.gamma) * st.a
        c_a = 1.0 / (s.beta * h * h)
        c_v = s.gamma / (s.beta * h)
        # the unknown is the increment over the predictor, d = q - q_pred (a = c_a d): with q
        # itself, a = (q - q_pred) c_a would carry the rounding of q times 1 / (beta h^2), which
        # below a microsecond exceeds the tolerance (see fastkernel)
        d = s.beta * h * h * st.a  # explicit guess q_n + h v_n + h^2 a_n / 2
        nl = sys_.nl_dofs
        eye = np.eye(len(nl))
        f = np.zeros(sys_.n_dof)
        for it in range(1, s.max_iterations + 1):
            q = q_pred + d
            a = d * c_a
            v = v_pred + s.gamma * h * a
            fn, T = sys_.nonlinear_compact(q[nl], v[nl], cages, c_v, psi, dpsi)
            f[nl] = fn
            Ma, Dv, Kq = sys_.M @ a, D @ v, Kt @ q
            R = Ma + Dv + Kq + f - F
            if not np.all(np.isfinite(R)):
                return None, it
            scale = max(
                np.max(np.abs(Ma)),
                np.max(np.abs(Dv)),
                np.max(np.abs(Kq)),
                np.max(np.abs(f)),
                np.max(np.abs(F)),
                1e-12,
            )
            y = scipy.linalg.lu_solve(self._lu, R, check_finite=False)
            if np.any(T):
                corr = np.linalg.solve(eye + T @ self._ZP, T @ y[nl])
                dq = -(y - self._Z @ corr)
            else:
                dq = -y
            d = d + dq
            q = q_pred + d
            r_ok = np.max(np.abs(R)) <= s.rtol * scale
            q_ok = np.max(np.abs(dq)) <= s.qtol * max(np.max(np.abs(q)), s.q_ref_m)
            if r_ok and q_ok:
                a = d * c_a
                v = v_pred + s.gamma * h * a
                if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
                    return None, it
                new = RotorState(
                    st.t + h,
                    q,
                    v,
                    a,
                    psi % TWO_PI,
                    cages % TWO_PI,
                    inp.speed_rad_s,
                    st.steps + 1,
                    st.failures,
                    it,
                )
                return new, it
        return None, s.max_iterations

    def step(self, st: RotorState, h: float, inputs: InputFn) -> RotorState:
        """Advance ``st`` by ``h`` (halving on non-convergence).

        Raises SolverFailure, leaving ``st`` unchanged.
        """
        for k in range(self.settings.max_halvings + 1):
            n_sub = 2**k
            # a sub-divided step re-evaluates the inputs at each sub-step's end
            sub = h / n_sub
            cur = st
            ok = True
            for j in range(n_sub):
                t_end = st.t + (j + 1) * sub
                new, its = self._try_step(cur, sub, inputs(t_end))
                self.stats.iterations += its
                if new is None:
                    ok = False
                    break
                cur = new
            if ok:
                if k:
                    self.stats.halvings += k
                    cur.steps = st.steps + 1
                return cur
        st.failures += 1
        raise SolverFailure(
            f'Newton-Raphson did not converge at t = {st.t + h:.6f} s even with the step '
            f'halved {self.settings.max_halvings} times (h = '
            f'{h / 2**self.settings.max_halvings:.3g} s)'
        )
