"""Linear rotordynamics validated against independent references.

Closed-form beam and Jeffcott results, a published benchmark rotor, mesh convergence, and the
damping and gyroscopic conventions.
"""

import math

import numpy as np
import pytest
from rotor_vib_node.analysis import linear
from rotor_vib_node.model.assembly import (
    assemble,
    rayleigh_coefficients,
    undamped_frequencies_rad_s,
)
from rotor_vib_node.model.definition import parse_rotor
from rotors import friswell_5_9_1, rigid_supports, STEEL_FRISWELL, uniform_shaft

RPM = 2 * math.pi / 60


def distinct_hz(model, speed_rpm=0.0, n=6):
    f = [m.frequency_hz for m in linear.modes(model, speed_rpm * RPM, n_modes=2 * n)]
    return np.array(f[::2][:n])  # isotropic rotor: each frequency twice at standstill


def simply_supported(length_mm, d_mm, n_el, shear=True, rotary=True):
    data = uniform_shaft(
        length_mm,
        d_mm,
        n_el,
        linear_bearings=rigid_supports('n0', f'n{n_el}'),
        element_options={'shear': shear, 'rotary_inertia': rotary},
    )
    return assemble(parse_rotor(data, 'ss'))


def timoshenko_ss_exact_rad_s(mode, length, d, E, G, rho, nu):
    """Exact Timoshenko simply-supported frequency.

    With w = W sin kz, phi = P cos kz, k = n pi / L, det [[kGA k^2 - rho A w^2, -kGA k], [-kGA k,
    EI k^2 + kGA - rho I w^2]] = 0 (lower root).
    """
    from rotor_vib_node.model.elements import section

    sec = section(d, 0.0, nu)
    A, I, kGA = sec.area_m2, sec.inertia_m4, sec.shear_coefficient * G * sec.area_m2
    k = mode * math.pi / length
    a = rho * A * rho * I
    b = -(rho * A * (E * I * k**2 + kGA) + rho * I * kGA * k**2)
    c = kGA * k**2 * E * I * k**2
    w2 = (-b - math.sqrt(b * b - 4 * a * c)) / (2 * a)
    return math.sqrt(w2)


def test_euler_bernoulli_simply_supported_beam():
    length, d = 1.0, 0.05
    model = simply_supported(length * 1e3, d * 1e3, 40, shear=False, rotary=False)
    E, rho = STEEL_FRISWELL['E_Pa'], STEEL_FRISWELL['rho_kg_m3']
    EI, rhoA = E * math.pi * d**4 / 64, rho * math.pi * d**2 / 4
    exact = [(n * math.pi / length) ** 2 * math.sqrt(EI / rhoA) / (2 * math.pi) for n in (1, 2, 3)]
    np.testing.assert_allclose(distinct_hz(model, n=3), exact, rtol=1e-3)


def test_timoshenko_thick_simply_supported_beam():
    length, d = 0.3, 0.06  # L/d = 5: shear and rotary inertia lower the frequencies by several %
    model = simply_supported(length * 1e3, d * 1e3, 60)
    E, G, rho = STEEL_FRISWELL['E_Pa'], STEEL_FRISWELL['G_Pa'], STEEL_FRISWELL['rho_kg_m3']
    nu = E / (2 * G) - 1
    exact = [
        timoshenko_ss_exact_rad_s(n, length, d, E, G, rho, nu) / (2 * math.pi) for n in (1, 2, 3)
    ]
    got = distinct_hz(model, n=3)
    np.testing.assert_allclose(got, exact, rtol=1e-3)
    eb = (math.pi / length) ** 2 * math.sqrt(E * d**2 / 16 / rho) / (2 * math.pi)
    assert got[0] < 0.97 * eb  # the Timoshenko effects are really there


def test_mesh_convergence_is_monotonic_from_above():
    errors = []
    E, G, rho = STEEL_FRISWELL['E_Pa'], STEEL_FRISWELL['G_Pa'], STEEL_FRISWELL['rho_kg_m3']
    exact = timoshenko_ss_exact_rad_s(2, 0.3, 0.06, E, G, rho, E / (2 * G) - 1) / (2 * math.pi)
    for n_el in (4, 8, 16, 32):
        errors.append(distinct_hz(simply_supported(300, 60, n_el), n=2)[1] / exact - 1)
    assert all(e > 0 for e in errors)  # consistent mass: upper bound
    assert all(b < a / 3 for a, b in zip(errors, errors[1:]))  # at least 3x smaller per halving


def jeffcott(damping=0.0, shear=False):
    """Return a disk of 10 kg at mid-span of a 0.6 m, 20 mm shaft of negligible mass.

    Pinned ends.
    """
    data = uniform_shaft(
        600.0,
        20.0,
        2,
        material={'E_Pa': 2.0e11, 'nu': 0.3, 'rho_kg_m3': 1e-3},
        linear_bearings=rigid_supports('n0', 'n2')
        + [
            {
                'name': 'c',
                'at': 'n1',
                'kxx_N_m': 0.0,
                'kyy_N_m': 0.0,
                'cxx_N_s_m': damping,
                'cyy_N_s_m': damping,
            }
        ],
        disks=[{'name': 'disk', 'at': 'n1', 'mass_kg': 10.0, 'Jp_kg_m2': 0.0, 'Jd_kg_m2': 0.0}],
        unbalance=[{'at': 'n1', 'magnitude_kg_m': 1e-4, 'phase_deg': 30.0}],
        element_options={'shear': shear},
    )
    return assemble(parse_rotor(data, 'jeffcott'))


def jeffcott_stiffness(shear):
    from rotor_vib_node.model.elements import section

    E, nu, L, d = 2.0e11, 0.3, 0.6, 0.02
    sec = section(d, 0.0, nu)
    flex = L**3 / (48 * E * sec.inertia_m4)
    if shear:
        flex += L / (4 * sec.shear_coefficient * E / (2 * (1 + nu)) * sec.area_m2)
    return 1.0 / flex


@pytest.mark.parametrize('shear', [False, True])
def test_jeffcott_natural_frequency(shear):
    model = jeffcott(shear=shear)
    expected = math.sqrt(jeffcott_stiffness(shear) / 10.0) / (2 * math.pi)
    assert distinct_hz(model, n=1)[0] == pytest.approx(expected, rel=1e-6)


def test_jeffcott_unbalance_response_amplitude_phase_and_forward_orbit():
    c = 50.0
    model = jeffcott(damping=c)
    k, m = jeffcott_stiffness(False), 10.0
    speeds = np.array([500.0, 3000.0, 60 * math.sqrt(k / m) / (2 * math.pi), 9000.0])
    resp = linear.unbalance_response(model, speeds, [1])
    for i, s in enumerate(speeds):
        w = s * RPM
        X = 1e-4 * w**2 * np.exp(1j * math.radians(30.0)) / (k - m * w**2 + 1j * c * w)
        assert resp.x[i, 0] == pytest.approx(X, rel=1e-6)
        assert resp.y[i, 0] == pytest.approx(-1j * X, rel=1e-6)  # circular forward orbit
        assert resp.amplitude_m()[i, 0] == pytest.approx(abs(X), rel=1e-6)


def test_friswell_example_5_9_1_benchmark():
    """Friswell et al., Dynamics of Rotating Machines (CUP 2010), Example 5.9.1.

    6 Timoshenko elements.

    Reference frequencies (rad/s) at 0 and 4000 rev/min as printed in the ROSS documentation's
    reproduction of this example (petrobras/ross, docs/examples/example_05_09_01), an independent
    implementation of the book's model.
    """
    model = assemble(parse_rotor(friswell_5_9_1(), 'friswell'))
    ref_0 = np.array([86.65811435, 274.31285391, 716.78631221])
    ref_4000 = np.array(
        [85.389467, 87.7958637, 251.78460413, 294.71333087, 600.17936195, 827.07536193]
    )
    got_0 = 2 * math.pi * distinct_hz(model, 0.0, n=3)
    got_4000 = (
        2
        * math.pi
        * np.array([m.frequency_hz for m in linear.modes(model, 4000 * RPM, n_modes=6)])
    )
    np.testing.assert_allclose(got_0, ref_0, rtol=1e-3)
    np.testing.assert_allclose(got_4000, ref_4000, rtol=1e-3)
    whirls = [m.whirl for m in linear.modes(model, 4000 * RPM, n_modes=6)]
    assert whirls == ['backward', 'forward'] * 3


def test_forward_branch_rises_and_backward_falls_with_speed():
    """Overhung disk (Friswell Example 5.9.9 geometry): gyroscopic stiffening of forward whirl."""
    data = uniform_shaft(1500.0, 50.0, 6)
    data['disks'] = [
        {
            'name': 'd',
            'at': 'n6',
            'geometry': {
                'inner_diameter_mm': 50.0,
                'outer_diameter_mm': 350.0,
                'width_mm': 70.0,
                'material': 'm',
            },
        }
    ]
    data['linear_bearings'] = [
        {'name': 'b0', 'at': 'n0', 'kxx_N_m': 1e7, 'kyy_N_m': 1e7},
        {'name': 'b4', 'at': 'n4', 'kxx_N_m': 1e7, 'kyy_N_m': 1e7},
    ]
    model = assemble(parse_rotor(data, 'overhung'))
    cb = linear.campbell(model, [0.0, 2000.0, 4000.0], n_modes=4)
    fwd, bwd = cb.branch('forward', 0), cb.branch('backward', 0)
    assert fwd[0] < fwd[1] < fwd[2]
    assert bwd[0] > bwd[1] > bwd[2]
    assert fwd[2] > 1.1 * fwd[0] and bwd[2] < 0.9 * bwd[0]


def test_rayleigh_formula_of_eq_14_gives_the_two_ratios():
    w1, w2, x1, x2 = 300.0, 1200.0, 0.01, 0.05
    alpha, beta = rayleigh_coefficients(w1, w2, x1, x2)
    assert alpha / (2 * w1) + beta * w1 / 2 == pytest.approx(x1)
    assert alpha / (2 * w2) + beta * w2 / 2 == pytest.approx(x2)


def test_rayleigh_damping_of_the_assembled_rotor_hits_the_stated_ratios():
    data = friswell_5_9_1()
    data['damping'] = {'rayleigh': {'modes': [1, 3], 'ratios': [0.01, 0.03]}}
    model = assemble(parse_rotor(data, 'friswell+rayleigh'))
    w = np.unique(np.round(undamped_frequencies_rad_s(model.M, model.K_linear), 6))
    assert model.rayleigh_frequencies_rad_s == pytest.approx((w[0], w[2]))
    ratios = [m.damping_ratio for m in linear.modes(model, 0.0, n_modes=6)]
    assert ratios[0] == pytest.approx(0.01, rel=1e-4) and ratios[1] == pytest.approx(
        0.01, rel=1e-4
    )
    assert ratios[4] == pytest.approx(0.03, rel=1e-4)
