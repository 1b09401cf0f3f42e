"""Ball bearings: Hertz contact with radial clearance and cage-driven ball positions (eq. 15).

The bearing acts between the shaft journal (node) and the damper ring (the bearing's outer race).
With the relative displacement ``(dx, dy) = journal - ring`` and ball ``i`` at angle
``theta_i = theta_cage + 2 pi i / N_b``, its contact deflection is
``delta_i = dx cos theta_i + dy sin theta_i - gamma_0`` (gamma_0: radial clearance) and

    F_journal = - C_b sum_i max(delta_i, 0)^(3/2) (cos theta_i, sin theta_i),
    F_ring = - F_journal.

The paper writes eq. (15) without the minus sign, as the restoring force's magnitude; the sign here
makes it oppose the deflection. The cage turns at ``r_i / (r_i + r_o)`` of the shaft speed (outer
race fixed, pure rolling), so ``theta_cage = r_i / (r_i + r_o) * integral(Omega dt)`` and the
stiffness varies at the ball-pass (varying-compliance) frequency ``N_b f_cage``.

The contact stiffness ``C_b`` of one ball between both races (N/m^1.5) follows from Hertz theory in
the simplified Hamrock-Brewe form (Hamrock & Brewe 1983, J. Lubr. Technol. 105, 171-177; Harris,
Rolling Bearing Analysis, ch. 6): for each contact with curvature radii R_x (rolling direction) and
R_y (across the groove), ``1/R = 1/R_x + 1/R_y``, ``alpha = R_y / R_x``, ellipticity ``k =
alpha^(2/pi)``, elliptic integrals ``E = 1 + (pi/2 - 1)/alpha``, ``F = pi/2 + (pi/2 - 1) ln
alpha``, and ``W = K delta^(3/2)`` with ``K = pi k E' sqrt(2 E R / (9 F^3))``, ``E' = E / (1 -
nu^2)``. The two contacts act in series: ``C_b = (K_i^(-2/3) + K_o^(-2/3))^(-3/2)``. For a sphere
on a flat this is Hertz's ``W = 4/3 E* sqrt(R) delta^(3/2)`` exactly (tested).

As a support element (:mod:`.base`) the bearing acts between ``journal`` and ``ring``; the linear
analyses use ``linearised_stiffness_N_m`` in its place. YAML (under a support)::

    ball_bearing: {n_balls: 17, radial_clearance_mm: 0.005, inner_race_diameter_mm: 46.0,
                   outer_race_diameter_mm: 73.7, linearised_stiffness_N_m: 1.0e8,
                   contact_stiffness_N_m1_5: 1.1e10}    # optional: computed from the races
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from .base import ElementKind, JOURNAL, RING
from ...errors import ConfigError
from ...jit import njit
from ...units import MM
from ...validation import Fields

DEFAULT_GROOVE_CONFORMITY = 0.52  # groove radius / ball diameter, typical of deep-groove bearings


def contact_stiffness(rx_m: float, ry_m: float, E_Pa: float, nu: float) -> float:
    """Hertz point-contact load-deflection constant K (N/m^1.5) of one contact, W = K delta^1.5."""
    R = 1.0 / (1.0 / rx_m + 1.0 / ry_m)
    alpha = ry_m / rx_m
    k = alpha ** (2.0 / math.pi)
    q = math.pi / 2.0 - 1.0
    ell_E = 1.0 + q / alpha
    ell_F = math.pi / 2.0 + q * math.log(alpha)
    E_prime = E_Pa / (1.0 - nu * nu)
    return math.pi * k * E_prime * math.sqrt(2.0 * ell_E * R / (9.0 * ell_F**3))


def ball_bearing_stiffness(
    inner_race_diameter_m: float,
    outer_race_diameter_m: float,
    E_Pa: float = 2.06e11,
    nu: float = 0.3,
    conformity: float = DEFAULT_GROOVE_CONFORMITY,
) -> float:
    """C_b (N/m^1.5) of one ball between the races of a deep-groove bearing (module docstring).

    Ball diameter ``D = (d_o - d_i) / 2`` from the race (groove-bottom) diameters; groove radius
    ``f D``.
    """
    D = (outer_race_diameter_m - inner_race_diameter_m) / 2.0
    if D <= 0:
        raise ValueError('outer race diameter must exceed the inner race diameter')
    groove = conformity * D
    # inner contact: ball and inner race both convex along the rolling direction
    rx_i = 1.0 / (2.0 / D + 2.0 / inner_race_diameter_m)
    # outer contact: outer race concave along the rolling direction
    rx_o = 1.0 / (2.0 / D - 2.0 / outer_race_diameter_m)
    ry = 1.0 / (2.0 / D - 1.0 / groove)  # both grooves concave across: same for inner and outer
    k_i = contact_stiffness(rx_i, ry, E_Pa, nu)
    k_o = contact_stiffness(rx_o, ry, E_Pa, nu)
    return (k_i ** (-2.0 / 3.0) + k_o ** (-2.0 / 3.0)) ** (-1.5)


def cage_ratio(inner_race_diameter_m: float, outer_race_diameter_m: float) -> float:
    """Cage speed / shaft speed, ``r_i / (r_i + r_o)`` (outer race fixed)."""
    return inner_race_diameter_m / (inner_race_diameter_m + outer_race_diameter_m)


def hertz_force(
    dx: float,
    dy: float,
    cage_angle_rad: float,
    n_balls: int,
    clearance_m: float,
    contact_stiffness_N_m1_5: float,
):
    """Force on the journal (Fx, Fy) and its tangent d(F)/d(dx, dy) (2x2), eq. (15).

    ``dx, dy``: journal minus ring displacement (m). The ring receives ``-F`` and the tangent's
    negative. Vectorised over the balls; the tangent ``-1.5 C_b sum sqrt(delta) n n^T`` is exact.
    """
    theta = cage_angle_rad + 2.0 * math.pi * np.arange(n_balls) / n_balls
    c, s = np.cos(theta), np.sin(theta)
    delta = dx * c + dy * s - clearance_m
    active = delta > 0.0
    d = np.where(active, delta, 0.0)
    mag = contact_stiffness_N_m1_5 * d * np.sqrt(d)
    fx = -float(np.sum(mag * c))
    fy = -float(np.sum(mag * s))
    kd = 1.5 * contact_stiffness_N_m1_5 * np.sqrt(d)
    tangent = -np.array(
        [[np.sum(kd * c * c), np.sum(kd * c * s)], [np.sum(kd * c * s), np.sum(kd * s * s)]]
    )
    return fx, fy, tangent


def linearised_radial_stiffness(
    load_N: float,
    n_balls: int,
    clearance_m: float,
    contact_stiffness_N_m1_5: float,
    cage_angle_rad: float = 0.0,
) -> float:
    """Radial stiffness dF/dx (N/m) of the bearing carrying ``load_N`` along x (solved by Newton).

    A reference for ``linearised_stiffness_N_m`` of the linear analyses.
    """
    x = clearance_m + (load_N / (contact_stiffness_N_m1_5 * max(1, n_balls // 4))) ** (2.0 / 3.0)
    for _ in range(100):
        fx, _, t = hertz_force(
            x, 0.0, cage_angle_rad, n_balls, clearance_m, contact_stiffness_N_m1_5
        )
        r = -fx - load_N
        step = r / -t[0, 0]
        x -= step
        if abs(step) < 1e-15:
            break
    return float(
        -hertz_force(x, 0.0, cage_angle_rad, n_balls, clearance_m, contact_stiffness_N_m1_5)[2][
            0, 0
        ]
    )


@dataclass(frozen=True)
class BallBearing:
    """Ball bearing between journal and damper ring (eq. 15; forces in the transient model)."""

    n_balls: int
    radial_clearance_m: float
    inner_race_diameter_m: float
    outer_race_diameter_m: float
    linearised_stiffness_N_m: float  # used by the linear analyses and Rayleigh damping
    contact_stiffness_N_m1_5: float | None  # Hertz C_b; None: computed from the race geometry

    @property
    def contact_stiffness(self) -> float:
        """C_b (N/m^1.5): the given value, else Hamrock-Brewe from the races (module docstring)."""
        return self.contact_stiffness_N_m1_5 or ball_bearing_stiffness(
            self.inner_race_diameter_m, self.outer_race_diameter_m
        )


# kernel parameter columns
CLEARANCE, CONTACT_STIFFNESS, N_BALLS = range(3)
CODE = 0


@njit(inline=True)
def kernel_force(par, trig, e, dx, dy, vx, vy):
    """Eq. (15) in scalar form over the tabulated ball angles.

    Exact tangent, no velocity dependence.
    """
    gap, cb, nballs = par[e, CLEARANCE], par[e, CONTACT_STIFFNESS], int(par[e, N_BALLS])
    fx = fy = 0.0
    kxx = kxy = kyy = 0.0
    for i in range(nballs):
        c = trig[e, 0, i]
        s = trig[e, 1, i]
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
    return fx, fy, -kxx, -kxy, -kxy, -kyy, 0.0, 0.0, 0.0, 0.0


class BallBearingKind(ElementKind):
    """The ball bearing as a support element, journal to ring (eq. 15)."""

    key = 'ball_bearing'
    code = CODE
    between = (JOURNAL, RING)
    required = True
    n_columns = 3

    def parse(self, f: Fields) -> BallBearing:
        """Return the validated bearing (``base.ElementKind.parse``)."""
        out = BallBearing(
            n_balls=f.integer('n_balls', minimum=3, maximum=200),
            radial_clearance_m=f.number('radial_clearance_mm', nonnegative=True) * MM,
            inner_race_diameter_m=f.number('inner_race_diameter_mm', positive=True) * MM,
            outer_race_diameter_m=f.number('outer_race_diameter_mm', positive=True) * MM,
            linearised_stiffness_N_m=f.number('linearised_stiffness_N_m', positive=True),
            contact_stiffness_N_m1_5=(
                f.number('contact_stiffness_N_m1_5', positive=True)
                if f.has('contact_stiffness_N_m1_5')
                else None
            ),
        )
        if out.outer_race_diameter_m <= out.inner_race_diameter_m:
            raise ConfigError(
                f.source,
                f.field('outer_race_diameter_mm'),
                'must be larger than inner_race_diameter_mm',
            )
        f.raw('contact_stiffness_N_m1_5', None)
        f.done()
        return out

    def linear_stiffness_N_m(self, params: BallBearing) -> float:
        """Return ``linearised_stiffness_N_m``."""
        return params.linearised_stiffness_N_m

    def angle_ratio(self, params: BallBearing) -> float:
        """Return the cage speed / shaft speed."""
        return cage_ratio(params.inner_race_diameter_m, params.outer_race_diameter_m)

    def rolling_elements(self, params: BallBearing) -> int:
        """Return the number of balls."""
        return params.n_balls

    def reference_force(
        self, params: BallBearing, d, d_dot, angle_rad, velocity_weight, position_tangent=True
    ):
        """Return :func:`hertz_force` and its exact tangent (no velocity dependence)."""
        fx, fy, tangent = hertz_force(
            float(d[0]),
            float(d[1]),
            angle_rad,
            params.n_balls,
            params.radial_clearance_m,
            params.contact_stiffness,
        )
        return np.array([fx, fy]), tangent

    def pack(self, params: BallBearing) -> list[float]:
        """Return the kernel row (columns CLEARANCE, CONTACT_STIFFNESS, N_BALLS)."""
        row = [0.0] * self.n_columns
        row[CLEARANCE] = params.radial_clearance_m
        row[CONTACT_STIFFNESS] = params.contact_stiffness
        row[N_BALLS] = params.n_balls
        return row

    kernel_force = staticmethod(kernel_force)
