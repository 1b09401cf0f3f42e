"""The nonlinear rotor system of eq. (12), ready to be stepped:

    M q'' + [C + Omega G + C_B] q' + [K + Omega' Kst + K_B] q + f_nl(q, q', cage) = F_e(psi, Omega, Omega') + F_B

``f_nl`` is the internal force of the ball bearings (eq. 15, journal <-> ring) and the squeeze-film
dampers (eqs. 16-17, ring -> housing); the paper's ``F_b + F_s`` on the right is ``-f_nl``. Supports
without a damper keep their linear damping in C. The unbalance force with variable speed is
``F_e = Omega^2 (a cos psi + b sin psi) + Omega' (a sin psi - b cos psi)`` with ``psi = integral(Omega dt)``
(not Omega t), including the angular-acceleration term (:meth:`RotorModel.unbalance_vector`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.assembly import RotorModel
from ..model.bearings import ball_bearing_stiffness, cage_ratio, hertz_force
from ..model.maneuver import ManeuverLoads, ManeuverState
from ..model.sfd import DEFAULT_CONTACT_STIFFNESS, sfd_force
from . import kernel


@dataclass(frozen=True)
class BearingData:
    journal: tuple[int, int]
    ring: tuple[int, int]
    n_balls: int
    clearance_m: float
    contact_stiffness_N_m1_5: float
    cage_ratio: float


@dataclass(frozen=True)
class DamperData:
    ring: tuple[int, int]
    radius_m: float
    length_m: float
    clearance_m: float
    viscosity_Pa_s: float
    cavitation: str
    contact_stiffness_N_m1_5: float


class RotorSystem:
    """Matrices and force evaluations of one rotor for the transient solver."""

    def __init__(self, model: RotorModel, maneuver_model: str = "consistent", origin_offset_m=(0.0, 0.0, 0.0)):
        self.model = model
        self.M = model.M
        self.K = model.K
        self.G = model.G
        self.Kst = model.Kst
        self.maneuver = ManeuverLoads(model, maneuver_model, origin_offset_m)
        self.bearings: list[BearingData] = []
        self.dampers: list[DamperData] = []
        C_lin_support = np.zeros_like(model.M)
        for k, sup in enumerate(model.definition.supports):
            jd = tuple(int(i) for i in model.journal_dofs[k])
            rd = tuple(int(i) for i in model.ring_dofs[k])
            bb = sup.ball_bearing
            cb = bb.contact_stiffness_N_m1_5 or ball_bearing_stiffness(bb.inner_race_diameter_m,
                                                                         bb.outer_race_diameter_m)
            self.bearings.append(BearingData(jd, rd, bb.n_balls, bb.radial_clearance_m, cb,
                                             cage_ratio(bb.inner_race_diameter_m, bb.outer_race_diameter_m)))
            d = sup.squeeze_film_damper
            if d is None:
                for axis in (0, 1):
                    C_lin_support[rd[axis], rd[axis]] += sup.damping_N_s_m[axis]
            else:
                self.dampers.append(DamperData(rd, d.diameter_m / 2.0, d.length_m, d.radial_clearance_m,
                                               d.viscosity_Pa_s, d.cavitation, DEFAULT_CONTACT_STIFFNESS))
        # linear damping of the transient model: Rayleigh + linear bearings + supports without a damper
        self.C = model.C_rayleigh + model.C_bearing + C_lin_support
        self.unb_a, self.unb_b = model.unbalance_vector()
        self.nl_dofs = np.array(sorted({i for b in self.bearings for i in (*b.journal, *b.ring)}
                                       | {i for d in self.dampers for i in d.ring}), dtype=int)
        self._nl_pos = {int(d): i for i, d in enumerate(self.nl_dofs)}
        self._kernel_args = kernel.pack(self.bearings, self.dampers, self.nl_dofs)
        m = len(self.nl_dofs)
        self._fn = np.zeros(m)
        self._Tn = np.zeros((m, m))

    @property
    def n_dof(self) -> int:
        return self.M.shape[0]

    def cage_ratios(self) -> np.ndarray:
        return np.array([b.cage_ratio for b in self.bearings])

    def linear_operators(self, speed_rad_s: float, accel_rad_s2: float, maneuver: ManeuverState):
        """(D, Kt): damping and stiffness of the linear part at this speed, angular acceleration and maneuver."""
        D = self.C + speed_rad_s * self.G
        Kt = self.K + accel_rad_s2 * self.Kst
        if not maneuver.is_zero:
            C_B, K_B = self.maneuver.matrices(maneuver)
            D = D + C_B
            Kt = Kt + K_B
        return D, Kt

    def external_force(self, speed_rad_s: float, accel_rad_s2: float, psi_rad: float,
                       maneuver: ManeuverState) -> np.ndarray:
        c, s = np.cos(psi_rad), np.sin(psi_rad)
        F = speed_rad_s ** 2 * (self.unb_a * c + self.unb_b * s) + accel_rad_s2 * (self.unb_a * s - self.unb_b * c)
        if not maneuver.is_zero:
            F = F + self.maneuver.force(maneuver, speed_rad_s)
        return F

    def nonlinear_compact(self, qn: np.ndarray, vn: np.ndarray, cage_angles: np.ndarray, velocity_weight: float):
        """Internal nonlinear force and tangent on the compact nonlinear DOF vector (compiled kernel).

        Returns views of arrays reused by every call (copy them to keep them)."""
        kernel.support_forces(qn, vn, np.asarray(cage_angles, dtype=float), *self._kernel_args, velocity_weight,
                              self._fn, self._Tn)
        return self._fn, self._Tn

    def nonlinear(self, q: np.ndarray, v: np.ndarray, cage_angles: np.ndarray, velocity_weight: float):
        """Internal nonlinear force f_nl (n_dof) and its tangent on the nonlinear DOFs,
        ``d f/dq + velocity_weight * d f/dv`` (len(nl_dofs) square), in the order of ``nl_dofs``."""
        fn, Tn = self.nonlinear_compact(q[self.nl_dofs], v[self.nl_dofs], cage_angles, velocity_weight)
        f = np.zeros(self.n_dof)
        f[self.nl_dofs] = fn
        return f, Tn.copy()

    def nonlinear_reference(self, q: np.ndarray, v: np.ndarray, cage_angles: np.ndarray, velocity_weight: float,
                            damper_position_tangent: bool = True):
        """The same as :meth:`nonlinear`, from the documented model functions (bearings.py, sfd.py):
        the reference the compiled kernel is tested against."""
        f = np.zeros(self.n_dof)
        m = len(self.nl_dofs)
        T = np.zeros((m, m))
        pos = self._nl_pos
        for b, cage in zip(self.bearings, cage_angles):
            jx, jy = b.journal
            rx, ry = b.ring
            fx, fy, t = hertz_force(q[jx] - q[rx], q[jy] - q[ry], cage, b.n_balls, b.clearance_m,
                                    b.contact_stiffness_N_m1_5)
            f[jx] -= fx
            f[jy] -= fy
            f[rx] += fx
            f[ry] += fy
            ij = [pos[jx], pos[jy]]
            ir = [pos[rx], pos[ry]]
            T[np.ix_(ij, ij)] -= t
            T[np.ix_(ij, ir)] += t
            T[np.ix_(ir, ij)] += t
            T[np.ix_(ir, ir)] -= t
        for d in self.dampers:
            rx, ry = d.ring
            args = (d.radius_m, d.length_m, d.clearance_m, d.viscosity_Pa_s, d.cavitation, d.contact_stiffness_N_m1_5)
            x, y, vx, vy = q[rx], q[ry], v[rx], v[ry]
            fx, fy = sfd_force(x, y, vx, vy, *args)
            f[rx] -= fx
            f[ry] -= fy
            # tangent by central differences: position and velocity steps scaled to the clearance and to
            # the velocity of a whirl at 1000 rad/s
            hq = 1e-7 * d.clearance_m
            hv = max(1e-7 * d.clearance_m * 1000.0, 1e-7 * (abs(vx) + abs(vy)))
            ir = [pos[rx], pos[ry]]
            steps = [(hq, 0, 0, 0, 1.0), (0, hq, 0, 0, 1.0)] if damper_position_tangent else []
            for col, (dx, dy, dvx, dvy, w) in enumerate(steps + [(0, 0, hv, 0, velocity_weight),
                                                                 (0, 0, 0, hv, velocity_weight)],
                                                        start=0 if damper_position_tangent else 2):
                gx, gy = sfd_force(x + dx, y + dy, vx + dvx, vy + dvy, *args)
                mx, my = sfd_force(x - dx, y - dy, vx - dvx, vy - dvy, *args)
                h = hq if col < 2 else hv
                T[ir[0], ir[col % 2]] -= w * (gx - mx) / (2 * h)
                T[ir[1], ir[col % 2]] -= w * (gy - my) / (2 * h)
        return f, T
