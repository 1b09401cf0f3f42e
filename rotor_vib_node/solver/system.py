"""The nonlinear rotor system of eq. (12), ready to be stepped.

    M q'' + [C + Omega G + C_B] q' + [K + Omega' Kst + K_B] q + f_nl(q, q', cage) = F_e(psi, Omega,
    Omega') + F_B

``f_nl`` is the internal force of the supports' nonlinear elements
(:mod:`rotor_vib_node.model.supports`: the ball bearings, eq. 15, journal <-> ring, and the
squeeze-film dampers, eqs. 16-17, ring -> housing); the paper's ``F_b + F_s`` on the right is
``-f_nl``. Supports without a damper keep their linear damping in C. The unbalance force with
variable speed is ``F_e = Omega^2 (a cos psi + b sin psi) + Omega' (a sin psi - b cos psi)`` with
``psi = integral(Omega dt)`` (not Omega t), including the angular-acceleration term
(:meth:`RotorModel.unbalance_vector`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import math
from typing import Any

import numpy as np

from . import kernel
from ..model.assembly import RotorModel
from ..model.maneuver import ManeuverLoads, ManeuverState
from ..model.supports import ElementKind, GROUND, JOURNAL, KINDS, RING
from ..model.supports.base import CAGE, CAGE_STEP, N_PHASE, SHAFT, SHAFT_STEP, SPIN, SPIN_STEP


@dataclass(frozen=True)
class PlacedElement:
    """A support element placed in the global DOF vector.

    ``a`` and ``b`` are the (x, y) DOFs of its two points (``b`` None: ground), ``angle_slot`` the
    index of its first rotating angle (None: none; a kind's ``angle_ratios`` say how many).
    """

    kind: ElementKind
    params: Any
    support: int
    a: tuple[int, int]
    b: tuple[int, int] | None
    angle_slot: int | None


class RotorSystem:
    """Matrices and force evaluations of one rotor for the transient solver."""

    def __init__(
        self,
        model: RotorModel,
        maneuver_model: str = 'consistent',
        origin_offset_m=(0.0, 0.0, 0.0),
        fault_elements=(),
        fault_cracks=(),
    ):
        self.model = model
        self.M = model.M
        self.K = model.K
        self.G = model.G
        self.Kst = model.Kst
        self.maneuver = ManeuverLoads(model, maneuver_model, origin_offset_m)
        # elements the faults place (a rub at a station: its DOFs join the nonlinear ones, so the
        # reduced model keeps them in its boundary), after the supports'
        self.elements = place_elements(model) + [
            PlacedElement(kind, params, -1, tuple(int(i) for i in dofs), None, None)
            for kind, params, dofs in fault_elements
        ]
        self.element_revision = 0  # counts set_element_params (an engine's tables of elements)
        C_lin_support = np.zeros_like(model.M)
        for k, sup in enumerate(model.definition.supports):
            if not any(e.kind.replaces_support_damping for e in sup.elements):
                rd = model.ring_dofs[k]
                gd = model.ground_dofs(k)
                for axis in (0, 1):
                    c, r = sup.damping_N_s_m[axis], rd[axis]
                    C_lin_support[r, r] += c
                    if gd is not None:  # ring to casing
                        g = gd[axis]
                        C_lin_support[g, g] += c
                        C_lin_support[r, g] -= c
                        C_lin_support[g, r] -= c
        # linear damping of the transient model: Rayleigh + linear bearings + supports without a
        # damper + the casings' mounts
        self.C = model.C_rayleigh + model.C_bearing + C_lin_support
        if model.C_casing is not None:
            self.C = self.C + model.C_casing
        self.unb_a, self.unb_b = model.unbalance_vector()
        self.F_static = model.static_force()  # static loads, a ground-fixed machine's weight
        # breathing cracks (model/faults/crack.py): their elements' 8 DOFs are nonlinear DOFs too,
        # after the elements' (the compiled kernel iterates on the elements' DOFs, the first
        # n_element_dofs; a crack's force is linear within a step and solved for exactly)
        self.cracks = list(fault_cracks)
        element_dofs = sorted({i for e in self.elements for i in (*e.a, *(e.b or ()))})
        crack_dofs = sorted({int(d) for c in self.cracks for d in c.dofs} - set(element_dofs))
        self.nl_dofs = np.array(element_dofs + crack_dofs, dtype=int)
        self.n_element_dofs = len(element_dofs)
        # DOFs a reduced model keeps physical besides the nonlinear ones: the casings' (sensors
        # sit on them)
        self.kept_dofs = np.array(
            sorted({int(d) for d in model.casing_dofs.ravel()} - set(self.nl_dofs.tolist())),
            dtype=int,
        )
        self._nl_pos = {int(d): i for i, d in enumerate(self.nl_dofs)}
        self.kernel_args = kernel.pack(self.elements, self.nl_dofs, self.cracks)
        self.base_params = [e.params for e in self.elements]  # healthy (faults change a copy)
        self.K_fault: np.ndarray | None = None  # stiffness a fault adds (full order), or None
        self._ratios = self.angle_ratios().astype(float).reshape(-1)
        m = len(self.nl_dofs)
        self._fn = np.zeros(m)
        self._Tn = np.zeros((m, m))

    @property
    def n_dof(self) -> int:
        """Return the number of DOFs."""
        return self.M.shape[0]

    @property
    def n_angles(self) -> int:
        """Return the number of rotating angles (slots of :meth:`angle_ratios`)."""
        return len(self._ratios)

    def angle_ratios(self) -> np.ndarray:
        """Speed / shaft speed of each rotating angle (cages, ball spins), in slot order."""
        return np.array(
            [r for e in self.elements for r in e.kind.angle_ratios(e.params)], dtype=float
        )

    def phase_row(self, e: PlacedElement, angles, psi: float, dpsi: float) -> np.ndarray:
        """Return an element's row of the kernel's phase table (``model/supports/base.py``)."""
        row = np.zeros(N_PHASE)
        if e.angle_slot is not None:
            ratios = e.kind.angle_ratios(e.params)
            row[SHAFT], row[SHAFT_STEP] = psi, dpsi
            row[CAGE], row[CAGE_STEP] = angles[e.angle_slot], ratios[0] * dpsi
            if len(ratios) > 1:
                row[SPIN], row[SPIN_STEP] = angles[e.angle_slot + 1], ratios[1] * dpsi
        return row

    def apply_element_faults(self, frame) -> None:
        """Give every element the parameters a fault frame says (healthy where it says none).

        And every crack its row (closed where the frame has none).
        """
        for i, e in enumerate(self.elements):
            params = frame.element_params.get(i, self.base_params[i])
            if params != e.params:
                self.set_element_params(i, params)
        cp = self.kernel_args.cp
        for c in range(len(self.cracks)):
            cp[c, :] = frame.crack_params.get(c, (0.0, 0.0, 0.0, 0.0))

    def set_element_params(self, index: int, params) -> None:
        """Replace element ``index``'s parameters (a fault changed them) and its kernel row.

        In place: an engine holding ``kernel_args`` sees the change at its next step. The
        structure (kind, points, angles) stays.
        """
        e = self.elements[index]
        self.elements[index] = replace(e, params=params)
        self.element_revision += 1
        ep = self.kernel_args.ep
        row = e.kind.pack(params)
        ep[index, :] = 0.0
        ep[index, : len(row)] = row

    def linear_operators(self, speed_rad_s: float, accel_rad_s2: float, maneuver: ManeuverState):
        """Return (D, Kt): linear damping and stiffness at this speed, acceleration, maneuver."""
        D = self.C + speed_rad_s * self.G
        Kt = self.K + accel_rad_s2 * self.Kst
        if self.K_fault is not None:
            Kt = Kt + self.K_fault
        if not maneuver.is_zero:
            C_B, K_B = self.maneuver.matrices(maneuver)
            D = D + C_B
            Kt = Kt + K_B
        return D, Kt

    def external_force(
        self, speed_rad_s: float, accel_rad_s2: float, psi_rad: float, maneuver: ManeuverState
    ) -> np.ndarray:
        """Return F_e: unbalance at this speed, acceleration, angle; maneuver and static loads."""
        c, s = np.cos(psi_rad), np.sin(psi_rad)
        F = speed_rad_s**2 * (self.unb_a * c + self.unb_b * s) + accel_rad_s2 * (
            self.unb_a * s - self.unb_b * c
        ) + self.F_static
        if not maneuver.is_zero:
            F = F + self.maneuver.force(maneuver, speed_rad_s)
        return F

    def nonlinear_compact(
        self,
        qn: np.ndarray,
        vn: np.ndarray,
        cage_angles: np.ndarray,
        velocity_weight: float,
        psi: float = 0.0,
        dpsi: float = 0.0,
    ):
        """Return the internal nonlinear force and tangent on the compact nonlinear DOFs.

        Evaluated by the compiled kernel. ``cage_angles``: the rotating angles at the step's end
        (slot order), ``psi`` and ``dpsi`` the shaft's angle there and its increment over the step.

        Returns views of arrays reused by every call (copy them to keep them).
        """
        kernel.support_forces(
            qn,
            vn,
            float(psi),
            float(dpsi),
            np.asarray(cage_angles, dtype=float),
            self._ratios,
            self.kernel_args,
            velocity_weight,
            self._fn,
            self._Tn,
        )
        return self._fn, self._Tn

    def nonlinear(
        self,
        q: np.ndarray,
        v: np.ndarray,
        cage_angles: np.ndarray,
        velocity_weight: float,
        psi: float = 0.0,
        dpsi: float = 0.0,
    ):
        """Return the internal nonlinear force f_nl (n_dof) and its tangent on the nonlinear DOFs.

        ``d f/dq + velocity_weight * d f/dv`` (len(nl_dofs) square), in the order of ``nl_dofs``.
        Angles as :meth:`nonlinear_compact`.
        """
        fn, Tn = self.nonlinear_compact(
            q[self.nl_dofs], v[self.nl_dofs], cage_angles, velocity_weight, psi, dpsi
        )
        f = np.zeros(self.n_dof)
        f[self.nl_dofs] = fn
        return f, Tn.copy()

    def nonlinear_reference(
        self,
        q: np.ndarray,
        v: np.ndarray,
        cage_angles: np.ndarray,
        velocity_weight: float,
        psi: float = 0.0,
        dpsi: float = 0.0,
    ):
        """Return the same as :meth:`nonlinear`, from each kind's documented ``reference_force``.

        The reference the compiled kernel is tested against.
        """
        f = np.zeros(self.n_dof)
        T = np.zeros((len(self.nl_dofs),) * 2)
        pos = self._nl_pos
        for e in self.elements:
            a = list(e.a)
            d, d_dot = q[a].copy(), v[a].copy()
            if e.b is not None:
                d -= q[list(e.b)]
                d_dot -= v[list(e.b)]
            phase = self.phase_row(e, cage_angles, psi, dpsi)
            F, t = e.kind.reference_force(e.params, d, d_dot, phase, velocity_weight)
            ia = [pos[i] for i in e.a]
            f[a] -= F
            T[np.ix_(ia, ia)] -= t
            if e.b is not None:
                ib = [pos[i] for i in e.b]
                f[list(e.b)] += F
                T[np.ix_(ia, ib)] += t
                T[np.ix_(ib, ia)] += t
                T[np.ix_(ib, ib)] -= t
        self._crack_reference(q, psi, f, T)
        return f, T

    def _crack_reference(self, q, psi: float, f, T) -> None:
        """Add the cracks' forces: the stiffness in direction n built from its own definition.

        ``K^(n) = B^T K_p B`` with ``B = cos(theta) B_x + sin(theta) B_y`` (the planar stiffness on
        the n-plane's displacement and slope), independent of the kernel's S0, S1, S2 split.
        """
        from ..model.elements import PLANE_X, PLANE_Y
        from ..model.faults.crack import breathing_factor

        cp = self.kernel_args.cp
        pos = self._nl_pos
        for c, crack in enumerate(self.cracks):
            r, model, phi, beta = cp[c]
            if r == 0.0 or model == 0.0:
                continue
            theta = psi + phi
            Kx = crack.S[0] + crack.S[1]  # 2 K_x
            Kp = 0.5 * Kx[np.ix_(PLANE_X[0], PLANE_X[0])] * np.outer(PLANE_X[1], PLANE_X[1])
            B = np.zeros((4, 8))
            for plane, w in ((PLANE_X, math.cos(theta)), (PLANE_Y, math.sin(theta))):
                B[np.arange(4), plane[0]] += w * plane[1]
            k = r * breathing_factor(theta, beta, model) * (B.T @ Kp @ B)
            dofs = list(crack.dofs)
            f[dofs] -= k @ q[dofs]
            idx = [pos[d] for d in dofs]
            T[np.ix_(idx, idx)] -= k


def place_elements(model: RotorModel) -> list[PlacedElement]:
    """Place every support's elements on their global DOFs, ordered by kind, then support.

    Kinds in registry order; rotating angles are numbered in the same order.
    """
    placed = []
    for kind in KINDS:
        for k, sup in enumerate(model.definition.supports):
            points = {
                JOURNAL: tuple(int(i) for i in model.journal_dofs[k]),
                RING: tuple(int(i) for i in model.ring_dofs[k]),
                GROUND: model.ground_dofs(k),
            }
            for el in sup.elements:
                if el.kind is kind and not kind.placed_by_faults:
                    slot = None
                    if kind.angle_ratios(el.params):
                        slot = sum(len(p.kind.angle_ratios(p.params)) for p in placed)
                    placed.append(
                        PlacedElement(
                            kind,
                            el.params,
                            k,
                            points[kind.between[0]],
                            points[kind.between[1]],
                            slot,
                        )
                    )
    return placed
