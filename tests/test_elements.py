"""Element-level identities of the Timoshenko shaft element and the disk, against closed forms."""

import math

import numpy as np
import pytest
from rotor_vib_node.model.elements import (
    cowper_shear_coefficient,
    disk_from_geometry,
    disk_matrices,
    section,
    timoshenko_shaft_element,
)

E, NU, RHO = 2.06e11, 0.3, 7850.0
L, DO, DI = 0.12, 0.05, 0.03


def test_cowper_solid_and_thin_wall_limits():
    assert cowper_shear_coefficient(1.0, 0.0, 0.3) == pytest.approx(6 * 1.3 / (7 + 1.8))
    # thin-walled tube limit (m -> 1): kappa -> 2 (1 + nu) / (4 + 3 nu)   (Cowper 1966, table 1)
    assert cowper_shear_coefficient(1.0, 0.9999, 0.3) == pytest.approx(
        2 * 1.3 / (4 + 0.9), rel=1e-3
    )


@pytest.mark.parametrize('shear', [True, False])
def test_mass_sums_to_rho_A_L(shear):
    M, _, _ = timoshenko_shaft_element(L, DO, DI, E, NU, RHO, shear=shear)
    A = math.pi / 4 * (DO**2 - DI**2)
    for axis in (0, 1):
        u = np.zeros(8)
        u[[axis, axis + 4]] = 1.0
        assert u @ M @ u == pytest.approx(RHO * A * L, rel=1e-12)


def test_rigid_body_motions_are_in_the_null_space_of_K():
    _, K, _ = timoshenko_shaft_element(L, DO, DI, E, NU, RHO)
    z = np.array([0.0, L])
    translations = [np.tile([1, 0, 0, 0], 2), np.tile([0, 1, 0, 0], 2)]
    # rotation about +y: x = z * theta_y; about +x: y = -z * theta_x (elements.py sign convention)
    rot_y = np.array([z[0], 0, 0, 1, z[1], 0, 0, 1], dtype=float)
    rot_x = np.array([0, -z[0], 1, 0, 0, -z[1], 1, 0], dtype=float)
    scale = np.abs(K).max()
    for u in translations + [rot_y, rot_x]:
        assert np.abs(K @ u).max() < 1e-9 * scale
    # and a bending mode is not
    assert np.abs(K @ np.array([0, 0, 0, 1, 0, 0, 0, 0.0])).max() > 1e-3 * scale


@pytest.mark.parametrize('n_elements', [1, 4])
def test_cantilever_tip_deflection_includes_shear(n_elements):
    """Clamped at z=0, force P at the tip: w = P L^3 / (3 E I) + P L / (kappa G A), exactly."""
    length, P = 0.3, 1000.0
    n = 4 * (n_elements + 1)
    K = np.zeros((n, n))
    for e in range(n_elements):
        _, Ke, _ = timoshenko_shaft_element(length / n_elements, DO, DI, E, NU, RHO)
        K[4 * e: 4 * e + 8, 4 * e: 4 * e + 8] += Ke
    free = np.arange(4, n)
    F = np.zeros(n)
    F[n - 4] = P  # x at the tip
    u = np.zeros(n)
    u[free] = np.linalg.solve(K[np.ix_(free, free)], F[free])
    sec = section(DO, DI, NU)
    G = E / (2 * (1 + NU))
    expected = P * length**3 / (3 * E * sec.inertia_m4) + P * length / (
        sec.shear_coefficient * G * sec.area_m2
    )
    assert u[n - 4] == pytest.approx(expected, rel=1e-10)
    # slope dx/dz = theta_y = P L^2 / (2 E I) (shear adds no rotation of the section at a free end)
    assert u[n - 1] == pytest.approx(P * length**2 / (2 * E * sec.inertia_m4), rel=1e-10)
    # y-plane: the same force along y gives y = w and theta_x = -slope
    F = np.zeros(n)
    F[n - 3] = P
    u[free] = np.linalg.solve(K[np.ix_(free, free)], F[free])
    assert u[n - 3] == pytest.approx(expected, rel=1e-10)
    assert u[n - 2] == pytest.approx(-P * length**2 / (2 * E * sec.inertia_m4), rel=1e-10)


def test_matrices_are_symmetric_and_G_skew():
    M, K, G = timoshenko_shaft_element(L, DO, DI, E, NU, RHO)
    np.testing.assert_allclose(M, M.T, atol=1e-15)
    np.testing.assert_allclose(K, K.T, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(G, -G.T, atol=1e-18)
    assert np.all(np.linalg.eigvalsh(M) > 0)


def test_shaft_gyroscopic_matrix_reproduces_the_spin_energy_of_rigid_tilts():
    """T_g = int rho Ip Omega theta_x' theta_y dz with Ip = 2 I.

    For rigid tilts theta_x = a(t), theta_y = b(t) of one element this is Jp Omega a' b (Jp = 2 rho
    I L), and with G = H - H^T from T_g = Omega q'^T H q, the bilinear form u_a^T G u_b must equal
    Jp (u_a, u_b: unit rigid tilts).
    """
    _, _, G = timoshenko_shaft_element(L, DO, DI, E, NU, RHO)
    Ia = math.pi / 64 * (DO**4 - DI**4)  # area moment of inertia
    z = [0.0, L]
    u_a = np.array([0, -z[0], 1, 0, 0, -z[1], 1, 0], dtype=float)  # theta_x = 1 (y = -z theta_x)
    u_b = np.array([z[0], 0, 0, 1, z[1], 0, 0, 1], dtype=float)  # theta_y = 1 (x = z theta_y)
    assert u_a @ G @ u_b == pytest.approx(2 * RHO * Ia * L, rel=1e-12)
    assert u_b @ G @ u_a == pytest.approx(-2 * RHO * Ia * L, rel=1e-12)
    # translations carry no spin energy
    assert np.abs(G @ np.tile([1.0, 0, 0, 0], 2)).max() == pytest.approx(0.0, abs=1e-18)


def test_disk_geometry_and_matrices():
    m, jd, jp = disk_from_geometry(0.05, 0.35, 0.07, 7810.0)
    assert m == pytest.approx(7810 * math.pi / 4 * (0.35**2 - 0.05**2) * 0.07)
    assert jp == pytest.approx(m * (0.35**2 + 0.05**2) / 8)
    assert jd == pytest.approx(jp / 2 + m * 0.07**2 / 12)
    M, G, Kst = disk_matrices(m, jd, jp)
    assert np.allclose(np.diag(M), [m, m, jd, jd])
    assert G[2, 3] == jp and G[3, 2] == -jp and Kst[2, 3] == jp and np.count_nonzero(Kst) == 1
