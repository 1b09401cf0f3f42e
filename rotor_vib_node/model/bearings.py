"""Ball bearings: Hertz contact with radial clearance and cage-driven ball positions (eq. 15).

The bearing acts between the shaft journal (node) and the damper ring (the bearing's outer race).
With the relative displacement ``(dx, dy) = journal - ring`` and ball ``i`` at angle
``theta_i = theta_cage + 2 pi i / N_b``, its contact deflection is
``delta_i = dx cos theta_i + dy sin theta_i - gamma_0`` (gamma_0: radial clearance) and

    F_journal = - C_b sum_i max(delta_i, 0)^(3/2) (cos theta_i, sin theta_i),   F_ring = - F_journal.

The paper writes eq. (15) without the minus sign, as the restoring force's magnitude; the sign here
makes it oppose the deflection. The cage turns at ``r_i / (r_i + r_o)`` of the shaft speed (outer race
fixed, pure rolling), so ``theta_cage = r_i / (r_i + r_o) * integral(Omega dt)`` and the stiffness
varies at the ball-pass (varying-compliance) frequency ``N_b f_cage``.

The contact stiffness ``C_b`` of one ball between both races (N/m^1.5) follows from Hertz theory in
the simplified Hamrock-Brewe form (Hamrock & Brewe 1983, J. Lubr. Technol. 105, 171-177; Harris,
Rolling Bearing Analysis, ch. 6): for each contact with curvature radii R_x (rolling direction) and
R_y (across the groove), ``1/R = 1/R_x + 1/R_y``, ``alpha = R_y / R_x``, ellipticity
``k = alpha^(2/pi)``, elliptic integrals ``E = 1 + (pi/2 - 1)/alpha``, ``F = pi/2 + (pi/2 - 1) ln alpha``,
and ``W = K delta^(3/2)`` with ``K = pi k E' sqrt(2 E R / (9 F^3))``, ``E' = E / (1 - nu^2)``. The two
contacts act in series: ``C_b = (K_i^(-2/3) + K_o^(-2/3))^(-3/2)``. For a sphere on a flat this is
Hertz's ``W = 4/3 E* sqrt(R) delta^(3/2)`` exactly (tested).
"""
from __future__ import annotations

import math

import numpy as np

DEFAULT_GROOVE_CONFORMITY = 0.52   # groove radius / ball diameter, typical of deep-groove bearings


def contact_stiffness(rx_m: float, ry_m: float, E_Pa: float, nu: float) -> float:
    """Hertz point-contact load-deflection constant K (N/m^1.5) of one contact, W = K delta^1.5."""
    R = 1.0 / (1.0 / rx_m + 1.0 / ry_m)
    alpha = ry_m / rx_m
    k = alpha ** (2.0 / math.pi)
    q = math.pi / 2.0 - 1.0
    ell_E = 1.0 + q / alpha
    ell_F = math.pi / 2.0 + q * math.log(alpha)
    E_prime = E_Pa / (1.0 - nu * nu)
    return math.pi * k * E_prime * math.sqrt(2.0 * ell_E * R / (9.0 * ell_F ** 3))


def ball_bearing_stiffness(inner_race_diameter_m: float, outer_race_diameter_m: float, E_Pa: float = 2.06e11,
                           nu: float = 0.3, conformity: float = DEFAULT_GROOVE_CONFORMITY) -> float:
    """C_b (N/m^1.5) of one ball between the races of a deep-groove bearing (module docstring).

    Ball diameter ``D = (d_o - d_i) / 2`` from the race (groove-bottom) diameters; groove radius ``f D``.
    """
    D = (outer_race_diameter_m - inner_race_diameter_m) / 2.0
    if D <= 0:
        raise ValueError("outer race diameter must exceed the inner race diameter")
    groove = conformity * D
    # inner contact: ball and inner race both convex along the rolling direction
    rx_i = 1.0 / (2.0 / D + 2.0 / inner_race_diameter_m)
    # outer contact: outer race concave along the rolling direction
    rx_o = 1.0 / (2.0 / D - 2.0 / outer_race_diameter_m)
    ry = 1.0 / (2.0 / D - 1.0 / groove)   # both grooves concave across: same for inner and outer
    k_i = contact_stiffness(rx_i, ry, E_Pa, nu)
    k_o = contact_stiffness(rx_o, ry, E_Pa, nu)
    return (k_i ** (-2.0 / 3.0) + k_o ** (-2.0 / 3.0)) ** (-1.5)


def cage_ratio(inner_race_diameter_m: float, outer_race_diameter_m: float) -> float:
    """Cage speed / shaft speed, ``r_i / (r_i + r_o)`` (outer race fixed)."""
    return inner_race_diameter_m / (inner_race_diameter_m + outer_race_diameter_m)


def hertz_force(dx: float, dy: float, cage_angle_rad: float, n_balls: int, clearance_m: float,
                contact_stiffness_N_m1_5: float):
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
    tangent = -np.array([[np.sum(kd * c * c), np.sum(kd * c * s)],
                         [np.sum(kd * c * s), np.sum(kd * s * s)]])
    return fx, fy, tangent


def linearised_radial_stiffness(load_N: float, n_balls: int, clearance_m: float, contact_stiffness_N_m1_5: float,
                                cage_angle_rad: float = 0.0) -> float:
    """Radial stiffness dF/dx (N/m) of the bearing carrying ``load_N`` along x (solved by Newton).

    A reference for ``linearised_stiffness_N_m`` of the linear analyses.
    """
    x = clearance_m + (load_N / (contact_stiffness_N_m1_5 * max(1, n_balls // 4))) ** (2.0 / 3.0)
    for _ in range(100):
        fx, _, t = hertz_force(x, 0.0, cage_angle_rad, n_balls, clearance_m, contact_stiffness_N_m1_5)
        r = -fx - load_N
        step = r / -t[0, 0]
        x -= step
        if abs(step) < 1e-15:
            break
    return float(-hertz_force(x, 0.0, cage_angle_rad, n_balls, clearance_m, contact_stiffness_N_m1_5)[2][0, 0])
