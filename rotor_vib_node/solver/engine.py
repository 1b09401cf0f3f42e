"""The real-time engine: the compiled stepping kernel on a full-order or reduced-order model.

:class:`Engine` owns the operators (projected by Craig-Bampton when ``reduced``), the Jacobian
factorisations on a speed grid (prepared ahead of need, so a speed change never stalls a frame) and
the state, and advances in frames: ``advance(n_steps, inputs)`` evaluates the inputs at the frame's
start and end (speed linear in between, maneuver held at the frame's end value) and runs the
kernel. A step the kernel cannot converge is retried with halved steps (2, 4, ... sub-steps, their
own factorisations); a step that still fails raises :class:`SolverFailure` with the state
unchanged.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg

from .fastkernel import Held, Operators, Rotor, run_steps, Settings
from .newmark import InputFn, Inputs, RotorState, SolverFailure, SolverSettings
from .reduced import craig_bampton, DEFAULT_CUTOFF_HZ
from .stepper import (
    engine_options, EngineOptions, split_output_index, Stepper,
)
from ..model.assembly import RotorModel
from ..units import RPM_PER_RAD_S

REFACTOR_FAULT_TOL = 0.02  # a fault's stiffness moved by 2 % of itself: new Jacobians
SPEED_GRID_STEP_REL = (
    0.005  # Jacobian speed grid: 0.5 % steps (refactor tolerance of the reference solver: 0.2 %)
)


class Engine(Stepper):
    """The compiled engine (module docstring), behind the stepping interface of :mod:`.stepper`."""

    grid_step_rel = SPEED_GRID_STEP_REL  # the prepared speed grid's relative step

    def __init__(
        self,
        model: RotorModel,
        h: float,
        options: EngineOptions | None = None,
        reduced: bool = True,
        max_speed_rad_s: float | None = None,
        **fields_,
    ):
        """Build the engine of ``model`` at step ``h``.

        ``options``: :class:`~rotor_vib_node.solver.stepper.EngineOptions`, or its fields as
        keywords; ``reduced``: the Craig-Bampton model (else full order); ``max_speed_rad_s``:
        :meth:`prepare` up to it now.
        """
        o = self.options = engine_options(options, **fields_)
        settings, unbalance_scale, output_index = o.settings, o.unbalance_scale, o.output_index
        cutoff_hz = DEFAULT_CUTOFF_HZ if o.cutoff_hz is None else o.cutoff_hz
        self.model = model
        self.h = float(h)
        # the engine's default tolerances: 1e-6 on the residual, 1e-7 on the increment (the
        # reference solver uses 1e-8 / 1e-9); the reduced model's agreement with the full-order one
        # (1 %) is tested with them
        self.settings = settings or SolverSettings(rtol=1e-6, qtol=1e-7)
        self.settings.validate()
        sys_ = self.system = o.system(model)
        unb_a, unb_b = sys_.unb_a * unbalance_scale, sys_.unb_b * unbalance_scale
        self.reduced = reduced
        T, nl_pos = self._set_operators(model, unb_a, unb_b, cutoff_hz)
        self.T = T
        self.n = T.shape[1]
        self._healthy = (self.unb_a.copy(), self.unb_b.copy())
        self._applied = None  # the fault frame last applied
        # a fault's stiffness (projected): the part the prepared Jacobians hold (K_jac = K + it,
        # refactored when the fault's stiffness moves by REFACTOR_FAULT_TOL), and the rest, which
        # the kernel treats as it treats the maneuver stiffness (exact in the residual)
        self._K_jac = self.K
        self._KF_jac = None
        self._dKF = None
        self.nl = np.ascontiguousarray(nl_pos, dtype=np.int64)
        # kernel parameter arrays address the compact nonlinear vector, in the order of
        # sys_.nl_dofs
        self.kargs = sys_.kernel_args
        self.cage_ratios = sys_.angle_ratios()
        self._healthy_ratios = self.cage_ratios.copy()
        idx = (
            np.arange(model.n_dof) if output_index is None else np.asarray(output_index, dtype=int)
        )
        q_idx, a_idx = split_output_index(idx, model.n_dof)
        self.out_rows = np.ascontiguousarray(T[q_idx, :])
        self.acc_rows = np.ascontiguousarray(T[a_idx, :])
        self.P = np.zeros((self.n, len(self.nl)))
        self.P[self.nl, np.arange(len(self.nl))] = 1.0
        self._factors: dict[tuple[int, int], tuple] = {}
        self._exact: tuple | None = None  # (speed, factors) at a steady speed (_reference)
        self._last_steady: float | None = None  # the last call's speed, if it was steady
        self._maneuver_key = None
        self._maneuver_zero = True  # the last maneuver was none: _DB and _KB are zero
        self._DB = np.zeros((self.n, self.n))
        self._KB = np.zeros((self.n, self.n))
        # the constant loads (static loads, a ground-fixed machine's weight) ride in F0, with the
        # maneuver's speed-independent part
        self._F_static = T.T @ sys_.F_static
        self._F0 = self._F_static.copy()
        self._F1 = np.zeros(self.n)
        self.iterations = 0
        self.halvings = 0
        self.substepped_frames = 0  # frames stepped at h / 2 (frame_level)
        self.factorings = 0  # the modal kernel's iteration matrices (the Newmark one: not counted)
        if max_speed_rad_s:
            self.prepare(max_speed_rad_s)

    def _set_operators(self, model: RotorModel, unb_a, unb_b, cutoff_hz: float):
        """Set M, K, C, G, Kst and the unbalance in the stepped coordinates; return (T, nl_pos).

        Reduced: the Craig-Bampton model with the nonlinear DOFs (first, in their order) and the
        kept ones as its boundary; else the full order (T = I). ``nl_pos``: where the nonlinear
        DOFs are among the stepped ones.
        """
        sys_ = self.system
        if self.reduced:
            boundary = np.concatenate([sys_.nl_dofs, sys_.kept_dofs])
            rm = craig_bampton(model, boundary, sys_.C, unb_a, unb_b, cutoff_hz)
            self.rom = rm
            self.M, self.K, self.C, self.G, self.Kst = rm.M, rm.K, rm.C, rm.G, rm.Kst
            self.unb_a, self.unb_b = rm.unb_a, rm.unb_b
            return rm.T, rm.n_modes + np.arange(len(sys_.nl_dofs))
        self.rom = None
        self.M, self.K, self.C, self.G, self.Kst = sys_.M, sys_.K, sys_.C, sys_.G, sys_.Kst
        self.unb_a, self.unb_b = unb_a, unb_b
        return np.eye(model.n_dof), sys_.nl_dofs.copy()

    # ---------------------------------------------------------------- Jacobians on a speed grid
    def grid_index(self, speed_rad_s: float) -> int:
        """Grid point of a speed: 0 below 10 rad/s, then geometric steps of ``grid_step_rel``."""
        if speed_rad_s < 10.0:
            return 0
        return 1 + int(round(math.log(speed_rad_s / 10.0) / math.log1p(self.grid_step_rel)))

    def grid_speed(self, index: int) -> float:
        """Return the speed (rad/s) of grid point ``index``."""
        return 0.0 if index == 0 else 10.0 * (1.0 + self.grid_step_rel) ** (index - 1)

    def factors(self, speed_rad_s: float, level: int = 0):
        """(A^-1, Z, ZP) of the Jacobian for the grid speed nearest ``speed_rad_s``.

        Step h / 2^level.
        """
        key = (self.grid_index(speed_rad_s), level)
        f = self._factors.get(key)
        if f is None:
            f = self._factors[key] = self.factors_at(self.grid_speed(key[0]), level)
        return f

    def factors_at(self, speed_rad_s: float, level: int = 0):
        """(A^-1, Z, ZP) at exactly ``speed_rad_s``, step h / 2^level (not cached)."""
        s = self.settings
        h = self.h / 2**level
        A = (
            self.M / (s.beta * h * h)
            + (s.gamma / (s.beta * h)) * (self.C + speed_rad_s * self.G)
            + self._K_jac
        )
        Ainv = scipy.linalg.inv(A, check_finite=False)
        Z = Ainv @ self.P
        return (
            np.ascontiguousarray(Ainv),
            np.ascontiguousarray(Z),
            np.ascontiguousarray(Z[self.nl, :]),
        )

    def _clear_factors(self) -> None:
        """Forget every prepared Jacobian (their linear part changed)."""
        self._factors.clear()
        self._exact = None

    def operators(self, K: np.ndarray) -> tuple:
        """Return the kernel's :class:`~rotor_vib_node.solver.fastkernel.Operators` with ``K``.

        As the plain tuple the kernel takes (built by name each call: a fault or a rebuild may
        replace any of them).
        """
        return tuple(Operators(self.M, K, self.C, self.G, self.Kst, self.cage_ratios, self.nl,
                               self.out_rows, self.acc_rows))

    def _reference(self, speed0: float, speed1: float, level: int):
        """Return the prepared (A^-1, Z, ZP) for a call from speed0 to speed1, and their speed.

        The grid speed nearest the call's mid speed; the kernel's residual carries the offset from
        it exactly, and its check costs a product a step wherever the offset's bound does not
        settle it. At a steady speed (this call's and the last one's the same: sweeps, datasets,
        steady scenarios, a flight holding its spool speed) the Jacobian at exactly that speed
        instead, factored once on the second call (a few tens of us at the reduced model's size):
        the offset is then zero and, without a maneuver, the check is never needed.
        """
        steady = speed0 == speed1 and level == 0
        if steady and speed0 == self._last_steady:
            if self._exact is None or self._exact[0] != speed0:
                self._exact = (speed0, self.factors_at(speed0))
            return self._exact[1], speed0
        self._last_steady = speed0 if steady else None
        mid = 0.5 * (speed0 + speed1)
        return self.factors(mid, level), self.grid_speed(self.grid_index(mid))

    def prepare(self, max_speed_rad_s: float) -> int:
        """Factorise the whole speed grid up to ``max_speed_rad_s`` now.

        Off the real-time path.
        """
        for i in range(self.grid_index(max_speed_rad_s) + 2):
            self.factors(self.grid_speed(i))
        return len(self._factors)

    # ---------------------------------------------------------------- maneuver operators
    def _maneuver(self, inp: Inputs) -> None:
        m = inp.maneuver
        # its values as bytes (a tuple of numpy scalars cost 4 us a frame)
        key = b''.join(np.asarray(x, dtype=float).tobytes() for x in (
            m.omega_rad_s, m.omega_dot_rad_s2, m.velocity_m_s, m.accel_m_s2, m.gravity_m_s2))
        if key == self._maneuver_key:
            return
        self._maneuver_key = key
        self._maneuver_zero = m.is_zero
        if self._maneuver_zero:
            self._DB[:] = 0.0
            self._KB[:] = 0.0
            self._F0[:] = self._F_static
            self._F1[:] = 0.0
            return
        loads = self.system.maneuver
        C_B, K_B = loads.matrices(m)
        f0 = loads.force(m, 0.0)
        f1 = loads.force(m, 1.0) - f0
        T = self.T
        self._DB = T.T @ C_B @ T
        self._KB = T.T @ K_B @ T
        self._F0 = T.T @ f0 + self._F_static
        self._F1 = T.T @ f1

    # ---------------------------------------------------------------- faults
    def apply_faults(self, frame) -> None:
        """Apply a fault frame (``Stepper.apply_faults``).

        The rotating angles' speeds every frame (slip); the rest only when the frame's parts are
        new objects (``FaultSet.frame`` keeps them while the severities hold). A fault's stiffness
        goes into the Jacobians (refactored when it moves by ``REFACTOR_FAULT_TOL``); what it has
        moved since joins the maneuver stiffness K_B, exact in the residual.
        """
        factors = frame.angle_ratio_factors
        self.cage_ratios = (
            self._healthy_ratios if factors is None else self._healthy_ratios * factors
        )
        same = self._applied is not None and all(
            getattr(frame, k) is getattr(self._applied, k)
            for k in ('element_params', 'stiffness_N_m', 'unbalance')
        )
        self._applied = frame
        if same:  # the severities did not change (FaultSet.frame kept their part)
            return
        self.system.apply_element_faults(frame)
        T = self.T
        KF = None if frame.stiffness_N_m is None else T.T @ frame.stiffness_N_m @ T
        jac = self._KF_jac
        if KF is None:
            if jac is not None:  # the fault went: the healthy Jacobians again
                self._KF_jac, self._K_jac, self._dKF = None, self.K, None
                self._clear_factors()
        else:
            moved = jac is None or np.abs(KF - jac).max() > REFACTOR_FAULT_TOL * np.abs(KF).max()
            if moved:
                # a fault stiffness in the Jacobians (a cracked spring: half the ring's
                # stiffness) saves the kernel's outer iterations; refactored lazily, per grid
                # speed, only when it moves
                self._KF_jac, self._K_jac = KF, self.K + KF
                self._clear_factors()
            dKF = KF - self._KF_jac
            self._dKF = dKF if dKF.any() else None  # None: nothing moved (no term to carry)
        a, b = self._healthy
        if frame.unbalance is not None:
            a, b = a + T.T @ frame.unbalance[0], b + T.T @ frame.unbalance[1]
        self.unb_a, self.unb_b = a, b

    # ---------------------------------------------------------------- state and stepping
    def initial_state(self, inputs: Inputs, t0: float = 0.0) -> RotorState:
        """Return the state at rest at ``t0`` (``Stepper.initial_state``)."""
        n = self.n
        st = RotorState(
            t0,
            np.zeros(n),
            np.zeros(n),
            np.zeros(n),
            0.0,
            np.zeros(len(self.cage_ratios)),
            inputs.speed_rad_s,
        )
        self._maneuver(inputs)
        F = (
            inputs.speed_rad_s**2 * self.unb_a
            - inputs.accel_rad_s2 * self.unb_b
            + self._F0
            + inputs.speed_rad_s * self._F1
        )
        st.a = scipy.linalg.solve(self.M, F, assume_a='pos')
        return st

    @property
    def n_outputs(self) -> int:
        """Return the number of output channels (displacements, then accelerations)."""
        return self.out_rows.shape[0] + self.acc_rows.shape[0]

    def outputs(self, st: RotorState) -> np.ndarray:
        """Return the output channels of ``st`` (``Stepper.outputs``)."""
        return np.concatenate([self.out_rows @ st.q, self.acc_rows @ st.a])

    def _kernel(
        self,
        st: RotorState,
        n_steps: int,
        h: float,
        level: int,
        speed0: float,
        speed1: float,
        out: np.ndarray,
        stats: np.ndarray,
    ) -> int:
        s = self.settings
        (Ainv, Z, ZP), speed_ref = self._reference(speed0, speed1, level)
        ang = np.concatenate([[st.spin_angle_rad], st.cage_angles_rad])
        # the groups built by name, handed over as plain tuples (numba types an exact tuple in
        # its C dispatcher; a named tuple costs a Python type check a call: 3-9 % at 1 ms frames)
        code = run_steps(
            n_steps,
            tuple(Rotor(st.q, st.v, st.a, ang, speed0, speed1, self.unb_a, self.unb_b, Ainv,
                        speed_ref, Z, ZP, out, stats)),
            self.operators(self._K_jac),
            tuple(Held(self._DB, self._KB if self._dKF is None else self._KB + self._dKF,
                       self._F0, self._F1)),
            tuple(self.kargs),
            tuple(kernel_settings(s, h)),
        )
        return self._after_call(st, ang, code, n_steps, h, speed0, speed1)

    @staticmethod
    def _after_call(st: RotorState, ang, code: int, n_steps: int, h: float, speed0: float,
                    speed1: float) -> int:
        """Move ``st``'s time, angles and speed on by the steps a kernel call did; return code."""
        done = n_steps if code == 0 else code - 1
        st.spin_angle_rad = float(ang[0])
        st.cage_angles_rad = ang[1:].copy()
        st.t += done * h
        st.speed_rad_s = speed0 + (speed1 - speed0) * done / n_steps
        return code

    def frame_level(self, st: RotorState) -> int:
        """Return the level a frame starting at ``st`` is stepped at: ``h / 2^level`` (0: ``h``).

        The Newmark engines step every frame at ``h``; the exponential engine sub-steps frames
        near a hard contact (:meth:`~rotor_vib_node.solver.modal.ModalEngine.frame_level`).
        """
        return 0

    def advance(self, st: RotorState, n_steps: int, inputs: InputFn) -> np.ndarray:
        """Advance ``st`` (in place) by ``n_steps`` steps; returns (n_steps, n_out + 2).

        Columns: the outputs, the speed, the spin angle. A frame :meth:`frame_level` puts at
        level ``L`` runs ``2^L n_steps`` steps of ``h / 2^L`` and returns every ``2^L``-th row
        (the same instants); a step that fails is retried halved further, up to
        ``max_halvings`` more levels.
        """
        t_end = st.t + n_steps * self.h
        end = inputs(t_end)
        self._maneuver(end)
        base = self.frame_level(st)
        per = 2**base  # kernel steps per output row
        n_kernel, h = n_steps * per, self.h / per
        out = np.empty((n_steps, self.n_outputs + 2))
        rows = out if base == 0 else np.empty((n_kernel, out.shape[1]))
        stats = np.zeros(3, dtype=np.int64)  # iterations, most in a step, factorings
        speed_start = st.speed_rad_s
        done = 0
        while done < n_kernel:
            s0 = speed_start + (end.speed_rad_s - speed_start) * done / n_kernel
            s1 = end.speed_rad_s
            backup = (
                st.q.copy(),
                st.v.copy(),
                st.a.copy(),
                st.spin_angle_rad,
                st.cage_angles_rad.copy(),
                st.t,
                st.speed_rad_s,
                None if st.history is None else st.history.copy(),
            )
            code = self._kernel(st, n_kernel - done, h, base, s0, s1, rows[done:], stats)
            if code == 0:
                break
            done += code - 1
            # retry the failed step with halved steps
            s_a = speed_start + (end.speed_rad_s - speed_start) * done / n_kernel
            s_b = speed_start + (end.speed_rad_s - speed_start) * (done + 1) / n_kernel
            ok = False
            for level in range(base + 1, base + self.settings.max_halvings + 1):
                trial = st.copy()
                k = 2**(level - base)
                sub = np.empty((k, out.shape[1]))
                if self._kernel(trial, k, self.h / 2**level, level, s_a, s_b, sub, stats) == 0:
                    st.q, st.v, st.a, st.history = trial.q, trial.v, trial.a, trial.history
                    st.spin_angle_rad, st.cage_angles_rad, st.t, st.speed_rad_s = (
                        trial.spin_angle_rad,
                        trial.cage_angles_rad,
                        trial.t,
                        trial.speed_rad_s,
                    )
                    rows[done] = sub[-1]
                    self.halvings += level - base
                    done += 1
                    ok = True
                    break
            if not ok:
                (st.q, st.v, st.a, st.spin_angle_rad, st.cage_angles_rad, st.t, st.speed_rad_s,
                 st.history) = backup
                st.failures += 1
                raise SolverFailure(
                    f'the compiled step did not converge at t = {st.t:.6f} s even with the step '
                    f'halved {self.settings.max_halvings} times'
                )
        if base:
            out[:] = rows[per - 1::per]
            self.substepped_frames += 1
        st.steps += n_steps
        st.iterations_last = int(stats[1])
        self.iterations += int(stats[0])
        self.factorings += int(stats[2])
        return out


class Batch:
    """Many independent rotors of one engine's model.

    Stepped together at steady speeds (:func:`rotor_vib_node.solver.fastkernel.run_batch`, numba
    threads): same operators and maneuver, a state, an unbalance and a Jacobian per rotor, factored
    at exactly its speed (``Engine.factors_at``: no speed offset for the kernel to check). An
    engine with a ``batch_class`` gets that instead (the modal engine's
    :class:`~rotor_vib_node.solver.modal.ModalBatch`).
    """

    def __new__(cls, engine, *args, **kwargs):
        """Return a batch of ``engine``'s own kind (its ``batch_class``, else this class)."""
        own = getattr(engine, 'batch_class', None)
        return super().__new__(own if cls is Batch and own is not None else cls)

    def __init__(self, engine: Engine, speeds_rad_s, maneuver=None):
        if type(engine).factors_at is not Engine.factors_at:
            raise ValueError('batched stepping runs the Newmark kernel; a '
                             f'{type(engine).__name__} has none (solver.engine: reduced)')
        facs = self._start(engine, speeds_rad_s, maneuver)
        self.AINV = np.array([f[0] for f in facs])
        self.SPEED_REF = self.speeds.copy()
        self.Z = np.array([f[1] for f in facs])
        self.ZP = np.array([f[2] for f in facs])
        self.STATS = np.zeros((len(self.speeds), 2), dtype=np.int64)

    def _start(self, engine: Engine, speeds_rad_s, maneuver) -> list:
        """Set the rotors' states at rest, unbalances and codes; return each one's factors.

        The factors (``engine.factors_at``) at exactly each rotor's speed: they are steady.
        """
        from ..model.maneuver import ManeuverState

        e = self.engine = engine
        self.speeds = np.asarray(speeds_rad_s, dtype=float)
        m = maneuver or ManeuverState()
        states = [
            e.initial_state(Inputs(s, 0.0, m)) for s in self.speeds
        ]  # also sets the maneuver terms
        n = len(self.speeds)
        self.Q = np.array([s.q for s in states])
        self.V = np.array([s.v for s in states])
        self.A = np.array([s.a for s in states])
        self.ANG = np.zeros((n, 1 + len(e.cage_ratios)))
        self.UA = np.tile(e.unb_a, (n, 1))
        self.UB = np.tile(e.unb_b, (n, 1))
        self.CODES = np.zeros(n, dtype=np.int64)
        return [e.factors_at(s) for s in self.speeds]

    def advance(self, n_steps: int, threads: int | None = None) -> np.ndarray:
        """Advance every rotor ``n_steps``.

        Returns (n_rotors, n_steps, n_out + 2) outputs, speed, angle. Raises SolverFailure naming
        the speeds that did not converge.
        """
        import numba

        out = np.empty((len(self.speeds), n_steps, self.engine.n_outputs + 2))
        old = numba.get_num_threads()
        if threads:
            numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
        try:
            self._run(n_steps, out)
        finally:
            numba.set_num_threads(old)
        if np.any(self.CODES):
            bad = ', '.join(f'{x * RPM_PER_RAD_S:.0f}' for x in self.speeds[self.CODES != 0])
            raise SolverFailure(f'batched stepping did not converge for speeds {bad} rpm')
        return out

    def _run(self, n_steps: int, out: np.ndarray) -> None:
        """Call the batched kernel for ``n_steps``, into ``out``; codes in ``CODES``."""
        from .fastkernel import run_batch

        e = self.engine
        run_batch(
            n_steps,
            tuple(Rotor(self.Q, self.V, self.A, self.ANG, self.speeds, self.speeds, self.UA,
                        self.UB, self.AINV, self.SPEED_REF, self.Z, self.ZP, out,
                        self.STATS)),
            e.operators(e.K),
            tuple(Held(e._DB, e._KB, e._F0, e._F1)),
            tuple(e.kargs),
            tuple(kernel_settings(e.settings, e.h)),
            self.CODES,
        )


def kernel_settings(s: SolverSettings, h: float) -> Settings:
    """Return the kernel's :class:`~rotor_vib_node.solver.fastkernel.Settings` for step ``h``."""
    return Settings(float(h), float(s.gamma), float(s.beta), float(s.rtol), float(s.qtol),
                    float(s.q_ref_m), int(s.max_iterations))
