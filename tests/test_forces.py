"""Nonlinear support forces against independent references.

Quadrature, Hertz's closed form, classic short-bearing damper results, and finite-difference
tangents.
"""

import math

import numpy as np
import pytest
from rotor_vib_node.model.supports import ball_bearing as bearings
from rotor_vib_node.model.supports import squeeze_film_damper as sfd
from scipy.integrate import quad


@pytest.mark.parametrize('eps', [0.0, 1e-6, 0.1, 0.5, 0.9, 0.97])
@pytest.mark.parametrize('theta1', [-2.9, -0.4, 0.0, 1.3, math.pi, 4.4, 7.0])
def test_closed_form_sommerfeld_integrals_match_quadrature(eps, theta1):
    theta2 = theta1 + math.pi
    got = sfd.sommerfeld_integrals(eps, theta1, theta2)
    for g, num in zip(
        got,
        (
            lambda t: math.cos(t) ** 2,
            lambda t: math.sin(t) * math.cos(t),
            lambda t: math.sin(t) ** 2,
        ),
    ):
        ref = quad(lambda t: num(t) / (1 + eps * math.cos(t)) ** 3, theta1, theta2, limit=200)[0]
        assert g == pytest.approx(ref, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize('cavitation', ['pi', 'full'])
def test_the_kernels_film_integrals_match_the_closed_form_at_every_film_angle(cavitation):
    """The kernel's form (``_film_integrals``, almost no trigonometry) against the closed form.

    Velocity directions all round, with many on and next to the wraps of the ends' half-angles
    (the film's start at multiples of pi/2), eccentricities up to the cap.
    """
    rng = np.random.default_rng(3)
    angles = np.concatenate(
        [
            rng.uniform(-3 * math.pi, 3 * math.pi, 3000),
            np.repeat(np.arange(-6, 7) * math.pi / 2, 40)
            + rng.choice([0.0, 1e-15, -1e-15, 1e-9, -1e-9], 13 * 40),
        ]
    )
    full = 1.0 if cavitation == 'full' else 0.0
    # and on the axes exactly, with both signs of zero (atan2 tells them apart), and scaled
    axes = [(x, y) for x in (1.0, -1.0, 0.0, -0.0) for y in (1.0, -1.0, 0.0, -0.0)
            if (x == 0.0) != (y == 0.0)]
    cases = [(math.cos(ang), math.sin(ang)) for ang in angles] + axes
    cases += [(3e-4 * x, 3e-4 * y) for x, y in cases[:200]]
    for vr, vt in cases:
        eps = rng.uniform(0.0, sfd.EPS_CAP)
        if cavitation == 'full':
            t1, t2 = 0.0, 2 * math.pi
        else:
            t1 = math.atan2(vt, vr) + 0.5 * math.pi
            t2 = t1 + math.pi
        w = 1.0 - eps * eps
        ref = np.array(sfd.sommerfeld_integrals(eps, t1, t2)) * [w**2.5, w**2, w**1.5]
        got = sfd._film_integrals(vr, vt, eps, full)
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize('eps', [0.05, 0.3, 0.6, 0.8])
def test_circular_centred_orbit_pi_film_classics(eps):
    """Circular centred whirl: epsilon' = 0, phi' > 0.

    I3 = pi / (2 (1 - e^2)^1.5), I2 = 2 e / (1 - e^2)^2 (Vance, Rotordynamics of Turbomachinery,
    1988, ch. 6; San Andres, short-length open-end SFD).
    """
    theta1 = math.atan2(1.0, 0.0) + math.pi / 2  # = pi: the quadrant-correct start of the film
    i1, i2, i3 = sfd.sommerfeld_integrals(eps, theta1, theta1 + math.pi)
    assert i3 == pytest.approx(math.pi / (2 * (1 - eps**2) ** 1.5), rel=1e-12)
    assert i2 == pytest.approx(2 * eps / (1 - eps**2) ** 2, rel=1e-12)


def test_printed_arctan_of_eq_17_picks_the_wrong_film_for_forward_whirl():
    eps, e_dot, phi_dot = 0.5, 0.0, 100.0
    printed = math.atan(-e_dot / (eps * phi_dot))  # eq. (17) as printed: 0
    i_printed = sfd.sommerfeld_integrals(eps, printed, printed + math.pi)
    # the film on the printed half would push the whirl forward (negative damping): I3 * phi' term
    # is the same but I2 flips sign, giving a destabilising radial force
    correct = math.atan2(eps * phi_dot, e_dot) + math.pi / 2
    i_correct = sfd.sommerfeld_integrals(eps, correct, correct + math.pi)
    assert i_printed[1] == pytest.approx(-i_correct[1])
    # pressure on the printed arc is negative: -(e' cos + e phi' sin) < 0 at its middle
    mid = printed + math.pi / 2
    assert -(e_dot * math.cos(mid) + eps * phi_dot * math.sin(mid)) < 0
    mid = correct + math.pi / 2
    assert -(e_dot * math.cos(mid) + eps * phi_dot * math.sin(mid)) > 0


R, L, C, MU = 0.03985, 0.011, 2e-4, 0.015


def test_sfd_at_the_centre_is_the_linear_damper():
    c = sfd.linear_damping(R, L, C, MU)
    assert c == pytest.approx(math.pi * MU * R * L**3 / (2 * C**3))
    assert c == pytest.approx(156.2, rel=1e-3)  # the value stated in config/gas_generator.yaml
    for v in [(0.01, 0.0), (0.0, -0.02), (0.003, 0.004)]:
        fx, fy = sfd.sfd_force(0.0, 0.0, *v, R, L, C, MU)
        assert (fx, fy) == pytest.approx((-c * v[0], -c * v[1]), rel=1e-9)
        fx2, fy2 = sfd.sfd_force(1e-12, -1e-12, *v, R, L, C, MU)  # continuous off the centre
        assert (fx2, fy2) == pytest.approx((fx, fy), abs=1e-6 * math.hypot(fx, fy))


def test_sfd_circular_whirl_damps_and_is_rotation_invariant():
    eps, w = 0.4, 2000.0
    for phi in np.linspace(0, 2 * math.pi, 7):
        x, y = eps * C * math.cos(phi), eps * C * math.sin(phi)
        vx, vy = -w * y, w * x
        fx, fy = sfd.sfd_force(x, y, vx, vy, R, L, C, MU)
        ft = -fx * math.sin(phi) + fy * math.cos(phi)
        fr = fx * math.cos(phi) + fy * math.sin(phi)
        scale = MU * R * L**3 / C**2
        assert ft == pytest.approx(
            -scale * math.pi / (2 * (1 - eps**2) ** 1.5) * eps * w, rel=1e-9
        )
        assert fr == pytest.approx(-scale * 2 * eps / (1 - eps**2) ** 2 * eps * w, rel=1e-9)


def test_sfd_is_finite_and_smooth_up_to_and_beyond_the_clearance():
    es = np.linspace(0.0, 1.3, 2601) * C
    f = np.array([sfd.sfd_force(e, 0.0, 0.0, 1.0, R, L, C, MU) for e in es])
    assert np.all(np.isfinite(f))
    # no jumps: successive differences stay small relative to the local level (C0 + C1 at
    # knee/contact)
    df = np.abs(np.diff(f[:, 1]))
    assert df.max() < 0.02 * np.abs(f[:, 1]).max()
    radial = np.array([sfd.sfd_force(e, 0.0, 0.0, 0.0, R, L, C, MU)[0] for e in es])
    assert np.all(radial[es <= C] == 0.0) and np.all(radial[es > C] < 0.0)  # contact pushes back


@pytest.mark.parametrize('cavitation', ['pi', 'full'])
def test_the_kernels_damper_tangent_is_the_forces_derivative_at_any_eccentricity(cavitation):
    """``kernel_force``'s position and velocity derivatives against central differences.

    Of the documented :func:`sfd.sfd_force`, from near the centre through the knee (0.85) to the
    ring in contact with the housing (``e > C``), at every direction of the eccentricity and of
    the velocity. The position derivative used to be only the contact penalty's: on the
    large-orbit branch the exponential engine's Newton then converged linearly.
    """
    params = sfd.SqueezeFilmDamper(C, 2 * R, L, MU, cavitation)
    par = np.array([sfd.SqueezeFilmDamperKind().pack(params)])
    none = np.zeros((1, 1))
    k_c = params.contact_stiffness_N_m1_5
    rng = np.random.default_rng(11)
    for eps in [0.01, 0.3, 0.7, 0.84, 0.9, 0.99, 1.02, 1.1]:
        for _ in range(6):
            phi, chi = rng.uniform(0, 2 * math.pi, 2)
            x, y = eps * C * math.cos(phi), eps * C * math.sin(phi)
            speed = rng.uniform(0.02, 0.5)  # m/s: whirl of 100-2500 rad/s at C
            vx, vy = speed * math.cos(chi), speed * math.sin(chi)
            out = sfd.kernel_force(par, none, none, 0, x, y, vx, vy)
            args = (R, L, C, MU, cavitation, k_c)
            assert out[:2] == pytest.approx(sfd.sfd_force(x, y, vx, vy, *args), rel=1e-12)
            K = np.array(out[2:6]).reshape(2, 2)
            Cv = np.array(out[6:]).reshape(2, 2)
            K_fd, C_fd = np.zeros((2, 2)), np.zeros((2, 2))
            hq, hv = 1e-7 * C, 1e-7 * speed
            for col in range(2):
                dq = np.eye(2)[col]
                plus = sfd.sfd_force(x + hq * dq[0], y + hq * dq[1], vx, vy, *args)
                minus = sfd.sfd_force(x - hq * dq[0], y - hq * dq[1], vx, vy, *args)
                K_fd[:, col] = (np.array(plus) - np.array(minus)) / (2 * hq)
                plus = sfd.sfd_force(x, y, vx + hv * dq[0], vy + hv * dq[1], *args)
                minus = sfd.sfd_force(x, y, vx - hv * dq[0], vy - hv * dq[1], *args)
                C_fd[:, col] = (np.array(plus) - np.array(minus)) / (2 * hv)
            where = f'eps {eps}, phi {phi:.2f}, velocity at {chi:.2f}'
            np.testing.assert_allclose(K, K_fd, rtol=1e-5, atol=1e-5 * np.abs(K_fd).max(),
                                       err_msg=where)
            np.testing.assert_allclose(Cv, C_fd, rtol=1e-5, atol=1e-5 * np.abs(C_fd).max(),
                                       err_msg=where)


def test_hertz_sphere_on_flat_limit():
    """R_y -> R_x (alpha = 1): W = 4/3 E* sqrt(R_eq) delta^1.5 with 1/E* = 2 (1 - nu^2) / E."""
    E, nu, r = 2.06e11, 0.3, 0.005
    K = bearings.contact_stiffness(r, r, E, nu)  # sphere of radius r on a flat: R_x = R_y = r
    e_star = E / (2 * (1 - nu**2))
    assert K == pytest.approx(4.0 / 3.0 * e_star * math.sqrt(r), rel=1e-12)


def test_paper_bearing_contact_stiffness_is_of_the_usual_order():
    cb_left = bearings.ball_bearing_stiffness(0.046, 0.0737)
    cb_right = bearings.ball_bearing_stiffness(0.050, 0.0734)
    # published values for deep-groove bearings of 8-14 mm balls are 7e9 to 2e10 N/m^1.5
    assert 5e9 < cb_left < 3e10 and 5e9 < cb_right < 3e10
    # and the linearised stiffness at the rotor's weight share is of order 1e8 N/m, as stated in
    # the config
    k = bearings.linearised_radial_stiffness(80.0, 17, 2e-5, cb_left)
    assert 2e7 < k < 3e8


def test_hertz_force_tangent_matches_finite_differences_and_clearance():
    cb, n, gap = 1.2e10, 17, 2e-5
    assert bearings.hertz_force(1.5e-5, 0.0, 0.3, n, gap, cb)[:2] == (
        0.0,
        0.0,
    )  # inside the clearance
    x, y, cage = 3.1e-5, -1.2e-5, 0.37
    fx, fy, t = bearings.hertz_force(x, y, cage, n, gap, cb)
    assert fx < 0 and fy > 0  # restoring
    h = 1e-11
    for j, (dx, dy) in enumerate([(h, 0.0), (0.0, h)]):
        fp = bearings.hertz_force(x + dx, y + dy, cage, n, gap, cb)
        fm = bearings.hertz_force(x - dx, y - dy, cage, n, gap, cb)
        col = [(fp[0] - fm[0]) / (2 * h), (fp[1] - fm[1]) / (2 * h)]
        assert col == pytest.approx(list(t[:, j]), rel=1e-5)


def test_cage_ratio_and_varying_compliance_frequency():
    ratio = bearings.cage_ratio(0.046, 0.0737)
    assert ratio == pytest.approx(46 / 119.7)
    # the force pattern repeats when the cage advances one ball pitch: period 2 pi / N_b of the
    # cage angle
    args = (3e-5, 1e-5)
    f0 = bearings.hertz_force(*args, 0.1, 17, 2e-5, 1e10)[:2]
    f1 = bearings.hertz_force(*args, 0.1 + 2 * math.pi / 17, 17, 2e-5, 1e10)[:2]
    assert f0 == pytest.approx(f1, rel=1e-12)
