"""Finite elements of an axisymmetric rotor: Timoshenko shaft elements and rigid disks.

Degrees of freedom and sign convention
--------------------------------------
Rotor frame o-xyz (the paper's): z along the spin axis, x and y lateral, right-handed. Each node
has 4 DOF ``(x, y, theta_x, theta_y)``: displacements and small rotations about x and y. A point
of the axis at z rotated by ``theta_y`` about +y moves by ``+z theta_y`` in x, and by ``theta_x``
about +x moves by ``-z theta_x`` in y, so for bending

    slope in the x-z plane   dx/dz = +theta_y
    slope in the y-z plane   dy/dz = -theta_x

The element matrices are written once for a plane in the coordinates ``(w, w')`` (displacement,
slope) and mapped to the two planes with these signs (:data:`PLANE_X`, :data:`PLANE_Y`).

Equation of motion (linear part)::

    M q'' + (C + Omega G) q' + K q = F          (Omega: spin speed, rad/s, positive about +z)

Gyroscopic matrix, derived (the paper's eq. 3 is dimensionally garbled: it multiplies Omega by two
rates). For small tilts, with the rotation sequence theta_x about x, theta_y about the new y, then
spin phi about the new z, the angular velocity in the tilted, non-spinning frame is
``(theta_x' cos theta_y, theta_y', phi' + theta_x' sin theta_y)``; so, to second order,

    T_rot = 1/2 Jd (theta_x'^2 + theta_y'^2) + 1/2 Jp (Omega^2 + 2 Omega theta_x' theta_y).

Lagrange's equations give ``Jd theta_x'' + Jp Omega theta_y' + Jp Omega' theta_y`` and
``Jd theta_y'' - Jp Omega theta_x'``: the skew-symmetric gyroscopic matrix on (theta_x, theta_y)
is ``Jp [[0, 1], [-1, 0]]``, and an angular acceleration Omega' adds the stiffness-like term
``Omega' Kst`` with ``Kst = Jp [[0, 1], [0, 0]]`` (:func:`disk_matrices`). A forward whirl (from x
toward y, the sense of spin) is stiffened by this G: its frequency rises with speed (tested).
For a shaft element the same energy, with polar inertia ``2 rho I`` per unit length and the
rotation shape functions of the element, gives ``G = 2 (coupling of the two planes through the
rotary-inertia matrix)`` (:func:`timoshenko_shaft_element`).
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

# element DOF order: (x1, y1, tx1, ty1, x2, y2, tx2, ty2)
# planar DOF order: (w1, w1', w2, w2')
PLANE_X = (np.array([0, 3, 4, 7]), np.array([1.0, 1.0, 1.0, 1.0]))  # w = x,  w' = +theta_y
PLANE_Y = (np.array([1, 2, 5, 6]), np.array([1.0, -1.0, 1.0, -1.0]))  # w = y,  w' = -theta_x


def cowper_shear_coefficient(outer_diameter_m: float, inner_diameter_m: float, nu: float) -> float:
    """Shear coefficient of a hollow circular section (Cowper 1966, J. Appl. Mech. 33, 335-340):.

        kappa = 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu) (1 + m^2)^2 + (20 + 12 nu) m^2),  m = d_in /
        d_out

    (6 (1 + nu) / (7 + 6 nu) for a solid section).
    """
    m2 = (inner_diameter_m / outer_diameter_m) ** 2
    a = (1.0 + m2) ** 2
    return 6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m2)


@dataclass(frozen=True)
class Section:
    """Properties of a hollow circular section (SI)."""

    area_m2: float
    inertia_m4: float  # second moment of area about a diameter
    shear_coefficient: float


def section(outer_diameter_m: float, inner_diameter_m: float, nu: float) -> Section:
    """Return the area, second moment and shear coefficient of a hollow circular section."""
    do, di = outer_diameter_m, inner_diameter_m
    return Section(
        area_m2=math.pi / 4.0 * (do**2 - di**2),
        inertia_m4=math.pi / 64.0 * (do**4 - di**4),
        shear_coefficient=cowper_shear_coefficient(do, di, nu),
    )


def planar_timoshenko(
    length_m: float,
    E: float,
    G_shear: float,
    rho: float,
    sec: Section,
    shear: bool = True,
    rotary_inertia: bool = True,
):
    """Planar Timoshenko beam matrices in ``(w1, w1', w2, w2')``.

    Stiffness, translational and rotary mass.

    Przemieniecki, Theory of Matrix Structural Analysis (1968), secs. 5.6 and 11.4, with the shear
    parameter ``Phi = 12 E I / (kappa G A L^2)`` (``Phi = 0``: Euler-Bernoulli). The stiffness
    gives the exact tip deflection ``P L^3 / (3 E I) + P L / (kappa G A)`` of a cantilever.
    """
    L, A, Ia = length_m, sec.area_m2, sec.inertia_m4
    phi = 12.0 * E * Ia / (sec.shear_coefficient * G_shear * A * L * L) if shear else 0.0
    k = E * Ia / ((1.0 + phi) * L**3)
    K = k * np.array(
        [
            [12.0, 6.0 * L, -12.0, 6.0 * L],
            [6.0 * L, (4.0 + phi) * L * L, -6.0 * L, (2.0 - phi) * L * L],
            [-12.0, -6.0 * L, 12.0, -6.0 * L],
            [6.0 * L, (2.0 - phi) * L * L, -6.0 * L, (4.0 + phi) * L * L],
        ]
    )
    p2 = phi * phi
    m11 = 13.0 / 35.0 + 7.0 / 10.0 * phi + p2 / 3.0
    m12 = (11.0 / 210.0 + 11.0 / 120.0 * phi + p2 / 24.0) * L
    m13 = 9.0 / 70.0 + 3.0 / 10.0 * phi + p2 / 6.0
    m14 = -(13.0 / 420.0 + 3.0 / 40.0 * phi + p2 / 24.0) * L
    m22 = (1.0 / 105.0 + phi / 60.0 + p2 / 120.0) * L * L
    m24 = -(1.0 / 140.0 + phi / 60.0 + p2 / 120.0) * L * L
    Mt = (
        rho
        * A
        * L
        / (1.0 + phi) ** 2
        * np.array(
            [
                [m11, m12, m13, m14],
                [m12, m22, -m14, m24],
                [m13, -m14, m11, -m12],
                [m14, m24, -m12, m22],
            ]
        )
    )
    if rotary_inertia:
        r11 = 6.0 / 5.0
        r12 = (1.0 / 10.0 - phi / 2.0) * L
        r22 = (2.0 / 15.0 + phi / 6.0 + p2 / 3.0) * L * L
        r24 = (-1.0 / 30.0 - phi / 6.0 + p2 / 6.0) * L * L
        Mr = (
            rho
            * Ia
            / ((1.0 + phi) ** 2 * L)
            * np.array(
                [
                    [r11, r12, -r11, r12],
                    [r12, r22, -r12, r24],
                    [-r11, -r12, r11, -r12],
                    [r12, r24, -r12, r22],
                ]
            )
        )
    else:
        Mr = np.zeros((4, 4))
    return K, Mt, Mr


def _to_element(planar: np.ndarray, plane) -> np.ndarray:
    idx, sign = plane
    out = np.zeros((8, 8))
    out[np.ix_(idx, idx)] = planar * np.outer(sign, sign)
    return out


def _couple(planar: np.ndarray, row_plane, col_plane) -> np.ndarray:
    ri, rs = row_plane
    ci, cs = col_plane
    out = np.zeros((8, 8))
    out[np.ix_(ri, ci)] = planar * np.outer(rs, cs)
    return out


def timoshenko_shaft_element(
    length_m: float,
    outer_diameter_m: float,
    inner_diameter_m: float,
    E: float,
    nu: float,
    rho: float,
    G_shear: float | None = None,
    shear: bool = True,
    rotary_inertia: bool = True,
):
    """8x8 mass, stiffness and gyroscopic matrices of a hollow Timoshenko shaft element.

    DOF order ``(x1, y1, theta_x1, theta_y1, x2, y2, theta_x2, theta_y2)``. The gyroscopic matrix
    follows from the shaft's spin kinetic energy ``int rho Ip Omega theta_x' theta_y dz`` with
    ``Ip = 2 I``: in plane coordinates ``theta_y = w_x'``, ``theta_x = -w_y'`` it is
    ``-2 Omega qy'^T Mr qx`` (``Mr`` the planar rotary-inertia matrix), so the x-plane rows get
    ``+2 Mr`` on ``qy'`` and the y-plane rows ``-2 Mr`` on ``qx'``.
    """
    G_shear = E / (2.0 * (1.0 + nu)) if G_shear is None else G_shear
    sec = section(outer_diameter_m, inner_diameter_m, nu)
    Kp, Mtp, Mrp = planar_timoshenko(length_m, E, G_shear, rho, sec, shear, rotary_inertia)
    K = _to_element(Kp, PLANE_X) + _to_element(Kp, PLANE_Y)
    M = _to_element(Mtp + Mrp, PLANE_X) + _to_element(Mtp + Mrp, PLANE_Y)
    Mr_polar = 2.0 * Mrp
    G = _couple(Mr_polar, PLANE_X, PLANE_Y) - _couple(Mr_polar, PLANE_Y, PLANE_X)
    return M, K, G


def disk_matrices(mass_kg: float, Jd_kg_m2: float, Jp_kg_m2: float):
    """Return the 4x4 mass, gyroscopic and angular-acceleration matrices of a rigid disk.

    DOFs ``(x, y, theta_x, theta_y)``.

    ``M = diag(m, m, Jd, Jd)``; ``G`` couples ``theta_x`` and ``theta_y`` with ``Jp [[0, 1], [-1,
    0]]``; ``Kst = Jp [[0, 1], [0, 0]]`` multiplies the angular acceleration Omega' (module
    docstring).
    """
    M = np.diag([mass_kg, mass_kg, Jd_kg_m2, Jd_kg_m2])
    G = np.zeros((4, 4))
    G[2, 3], G[3, 2] = Jp_kg_m2, -Jp_kg_m2
    Kst = np.zeros((4, 4))
    Kst[2, 3] = Jp_kg_m2
    return M, G, Kst


def disk_from_geometry(
    inner_diameter_m: float, outer_diameter_m: float, width_m: float, rho: float
):
    """Mass, diametral and polar inertia of a uniform annular disk.

    ``m = rho pi (Do^2 - Di^2) w / 4``, ``Jp = m (Do^2 + Di^2) / 8``, ``Jd = Jp / 2 + m w^2 / 12``.
    """
    m = rho * math.pi / 4.0 * (outer_diameter_m**2 - inner_diameter_m**2) * width_m
    jp = m * (outer_diameter_m**2 + inner_diameter_m**2) / 8.0
    jd = jp / 2.0 + m * width_m**2 / 12.0
    return m, jd, jp
