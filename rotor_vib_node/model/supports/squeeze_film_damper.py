"""Squeeze-film dampers: short-bearing, cavitated (pi-film) forces in closed form (eqs. 16-17).

Derivation (short-bearing Reynolds equation, no journal spin in a damper). With the ring at
eccentricity ``e`` (``epsilon = e / C``) in direction ``phi`` and film thickness ``h = C (1 +
epsilon cos theta)`` (theta measured from the maximum film, opposite the eccentricity), ``dh/dt = C
(epsilon' cos theta + epsilon phi' sin theta)`` at a fixed point of the housing, and ``d/dz (h^3
dp/dz) = 12 mu dh/dt`` with ``p = 0`` at the ends ``z = +-L/2`` gives the axially integrated
pressure ``mu L^3 (-epsilon' cos theta - epsilon phi' sin theta) / (C^2 (1 + epsilon cos
theta)^3)``. Integrating ``-p R (cos, sin)`` over the positive-pressure arc gives, in the frame
along the eccentricity (radial r, tangential t), eq. (16):

    F_r = -(mu R L^3 / C^2) (I1 epsilon' + I2 epsilon phi')
    F_t = -(mu R L^3 / C^2) (I2 epsilon' + I3 epsilon phi')

with ``I1, I2, I3 = int (cos^2, sin cos, sin^2) / (1 + epsilon cos theta)^3 dtheta`` over the arc
where ``epsilon' cos theta + epsilon phi' sin theta < 0``: ``theta_1 = atan2(epsilon phi',
epsilon') + pi/2`` to ``theta_1 + pi`` (pi-film). Eq. (17)'s ``theta_1 = arctan(-epsilon' /
(epsilon phi'))`` is the same angle only up to pi: the principal arctan puts the film on the wrong
half for forward whirl (epsilon' = 0, phi' > 0 gives 0 instead of pi), so the quadrant-correct
atan2 is used. In velocities, ``epsilon' = v_r / C`` and ``epsilon phi' = v_t / C``, so the forces
are ``-(mu R L^3 / C^3) [[I1, I2], [I2, I3]] (v_r, v_t)``: no division by e, finite at the centre.

Closed form: with Sommerfeld's substitution ``1 + epsilon cos theta = (1 - epsilon^2) / (1 -
epsilon cos psi)``,

    I1 = (1 - e^2)^(-5/2) [psi/2 + sin(2 psi)/4 - 2 e sin psi + e^2 psi]
    I2 = (1 - e^2)^(-2)   [sin^2(psi)/2 + e cos psi]
    I3 = (1 - e^2)^(-3/2) [psi/2 - sin(2 psi)/4]

between the psi of the arc ends (e = epsilon; ``tan(psi/2) = sqrt((1-e)/(1+e)) tan(theta/2)``,
unwrapped). At ``epsilon -> 0``, ``I1 = I3 = pi/2``, ``I2 = 0``: a linear damper ``c = pi mu R L^3
/ (2 C^3)``. For a circular centred whirl, ``I3 = pi / (2 (1 - e^2)^1.5)`` and ``I2 = 2 e / (1 -
e^2)^2`` (tested).

Near ``epsilon = 1`` the film forces grow without bound; they are evaluated at an eccentricity
that follows epsilon up to ``EPS_KNEE`` and then saturates smoothly (C1) towards ``EPS_CAP``, and a
contact penalty ``k_c (e - C)^1.5`` (C1 at e = C) pushes the ring back once it reaches the housing.

As a support element (:mod:`~rotor_vib_node.model.supports.base`) the damper acts between ``ring``
and ``ground`` and takes over
the support's linear ring damping (``damping_N_s_m``, which the linear analyses keep). YAML (under
a support)::

    squeeze_film_damper: {radial_clearance_mm: 0.1, diameter_mm: 80.0, length_mm: 20.0,
                          viscosity_Pa_s: 0.01, cavitation: pi}     # or full
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from .base import ElementKind, GROUND, RING
from ...jit import njit
from ...units import MM
from ...validation import Fields

EPS_KNEE = 0.85
EPS_CAP = 0.95
DEFAULT_CONTACT_STIFFNESS = 5.0e10  # N/m^1.5, ring-to-housing steel contact penalty
FD_EPS = 1e-7  # the step in epsilon of the integrals' derivative (kernel_force): ~1e-7 relative


def _psi(theta: float, eps: float) -> float:
    """Sommerfeld angle, continuous in theta: tan(psi/2) = sqrt((1-e)/(1+e)) tan(theta/2)."""
    k = round(theta / (2.0 * math.pi))
    tr = theta - 2.0 * math.pi * k
    a = math.sqrt((1.0 - eps) / (1.0 + eps))
    return 2.0 * math.atan2(a * math.sin(0.5 * tr), math.cos(0.5 * tr)) + 2.0 * math.pi * k


def sommerfeld_integrals(eps: float, theta1: float, theta2: float) -> tuple[float, float, float]:
    """I1, I2, I3 of eq. (17) over [theta1, theta2], closed form (module docstring).

    0 <= eps < 1.
    """
    p1, p2 = _psi(theta1, eps), _psi(theta2, eps)
    w = 1.0 - eps * eps

    def f1(p):
        return p / 2.0 + math.sin(2.0 * p) / 4.0 - 2.0 * eps * math.sin(p) + eps * eps * p

    def f2(p):
        return math.sin(p) ** 2 / 2.0 + eps * math.cos(p)

    def f3(p):
        return p / 2.0 - math.sin(2.0 * p) / 4.0

    return ((f1(p2) - f1(p1)) / w**2.5, (f2(p2) - f2(p1)) / w**2, (f3(p2) - f3(p1)) / w**1.5)


def effective_eccentricity(eps: float) -> float:
    """Return epsilon up to EPS_KNEE, then a smooth (C1) saturation towards EPS_CAP."""
    if eps <= EPS_KNEE:
        return eps
    span = EPS_CAP - EPS_KNEE
    return EPS_KNEE + span * math.tanh((eps - EPS_KNEE) / span)


def sfd_force(
    x: float,
    y: float,
    vx: float,
    vy: float,
    radius_m: float,
    length_m: float,
    clearance_m: float,
    viscosity_Pa_s: float,
    cavitation: str = 'pi',
    contact_stiffness_N_m1_5: float = DEFAULT_CONTACT_STIFFNESS,
) -> tuple[float, float]:
    """Force (Fx, Fy) on the damper ring at (x, y) (m) moving at (vx, vy) (m/s), housing fixed.

    ``cavitation``: "pi" (half film, eq. 17) or "full" (2 pi film, no cavitation).
    """
    e = math.hypot(x, y)
    if e > 1e-15 * clearance_m:
        ur = (x / e, y / e)
    else:
        ur = (1.0, 0.0)  # at the centre the film is isotropic; any direction gives the same force
    ut = (-ur[1], ur[0])
    vr = vx * ur[0] + vy * ur[1]
    vt = vx * ut[0] + vy * ut[1]
    eps = effective_eccentricity(e / clearance_m)
    if cavitation == 'full':
        theta1 = 0.0
        theta2 = 2.0 * math.pi
    else:
        theta1 = math.atan2(vt, vr) + 0.5 * math.pi
        theta2 = theta1 + math.pi
    i1, i2, i3 = sommerfeld_integrals(eps, theta1, theta2)
    scale = viscosity_Pa_s * radius_m * length_m**3 / clearance_m**3
    fr = -scale * (i1 * vr + i2 * vt)
    ft = -scale * (i2 * vr + i3 * vt)
    if e > clearance_m:
        fr -= contact_stiffness_N_m1_5 * (e - clearance_m) ** 1.5
    return fr * ur[0] + ft * ut[0], fr * ur[1] + ft * ut[1]


def linear_damping(
    radius_m: float,
    length_m: float,
    clearance_m: float,
    viscosity_Pa_s: float,
    cavitation: str = 'pi',
) -> float:
    """Damping coefficient (N s/m) of the centred damper.

    It is ``pi mu R L^3 / (2 C^3)`` for the pi-film, twice that for the full film.
    """
    c = math.pi * viscosity_Pa_s * radius_m * length_m**3 / (2.0 * clearance_m**3)
    return 2.0 * c if cavitation == 'full' else c


@dataclass(frozen=True)
class SqueezeFilmDamper:
    """Short-bearing squeeze-film damper around the damper ring (eqs. 16-17)."""

    radial_clearance_m: float
    diameter_m: float
    length_m: float
    viscosity_Pa_s: float
    cavitation: str  # "pi" (half film) or "full" (2 pi film)
    contact_stiffness_N_m1_5: float = DEFAULT_CONTACT_STIFFNESS  # ring-to-housing penalty


# kernel parameter columns
RADIUS, LENGTH, CLEARANCE, VISCOSITY, FULL_FILM, CONTACT_STIFFNESS = range(6)
CODE = 1
TWO_PI = 2.0 * math.pi


@njit(inline=True)
def _psi_half(s, c, a):
    """Return (sin psi, cos psi) from s, c = sin and cos of the half-angle tau in [-pi/2, pi/2].

    :func:`_psi` without calls: with ``psi/2 = atan2(a sin tau, cos tau)`` (cos tau >= 0),
    ``sin psi = 2 a s c / r2`` and ``cos psi = (c^2 - a^2 s^2) / r2``, ``r2 = c^2 + a^2 s^2``.
    """
    as_ = a * s
    r = 1.0 / (c * c + as_ * as_)
    return 2.0 * as_ * c * r, (c * c - as_ * as_) * r


@njit(inline=True)
def _film_integrals(vr, vt, eps, full):
    """Return (I1 w^2.5, I2 w^2, I3 w^1.5) of :func:`sommerfeld_integrals` (w = 1 - eps^2).

    The kernel's form, with one call of a trigonometric function instead of fifteen. Only
    differences of the antiderivatives between the film's ends enter, so the Sommerfeld angles
    psi are needed only as their difference and their sines and cosines: with tau the ends'
    half-angles (wrapped as in :func:`_psi`), ``sin psi`` and ``cos psi`` follow algebraically from
    tau's (:func:`_psi_half`); the pi-film's second end is the first plus pi, so its tau is the
    first's plus pi/2 minus the wrap (its sine and cosine the first's cosine and minus sine,
    signed by the wrap's parity); and ``psi2 - psi1 = 2 (atan2(a s2, c2) - atan2(a s1, c1)) + 2 pi
    (k2 - k1)``, the difference of two angles in [-pi/2, pi/2] taken as one atan2 of their
    vectors' cross and dot products (never +-pi: the two half-angles differ by pi/2 modulo pi).
    The full film's ends, 0 and 2 pi, give ``psi2 - psi1 = 2 pi`` and equal sines and cosines.

    The first end and its half-angle without trigonometry: the film starts at ``t1 = phi +
    pi/2`` (``phi = atan2(v_t, v_r)``), so ``cos t1 = -v_t / |v|`` and ``sin t1 = v_r / |v|``.
    Its wraps ``k = floor(t / 2 pi + 1/2)`` (t1 and t1 + pi, t1 in (-pi/2, 3pi/2]) depend only on
    phi's quadrant off the axes: ``k1 = 1`` for phi in (pi/2, pi) (v_r < 0 < v_t), else 0; ``k2 =
    0`` for phi in (-pi, -pi/2) (v_r < 0, v_t < 0), else 1. The wrapped angle ``t1 - 2 pi k1``
    lies in [-pi, pi), so its half tau1 has ``cos tau1 = sqrt((1 + cos t1) / 2)`` (>= 0) and
    ``sin tau1 = sin t1 / (2 cos tau1)`` where cos t1 >= 0, and where it is negative (the first
    would cancel) ``|sin tau1| = sqrt((1 - cos t1) / 2)``, negative for k1 = 1, and ``cos tau1 =
    sin t1 / (2 sin tau1)``. On an axis (a zero component) atan2's signed zeros decide, so it is
    called there. Tested
    against :func:`sommerfeld_integrals` all round and at the wraps.
    """
    if full > 0.5:
        dp = TWO_PI
        return dp * (0.5 + eps * eps), 0.0, 0.5 * dp
    a = math.sqrt((1.0 - eps) / (1.0 + eps))
    if vr != 0.0 and vt != 0.0:
        r = 1.0 / math.sqrt(vr * vr + vt * vt)
        cos_t1, sin_t1 = -vt * r, vr * r
        k1 = 1 if (vr < 0.0 and vt > 0.0) else 0
        k2 = 0 if (vr < 0.0 and vt < 0.0) else 1
        # each half-angle formula where it does not cancel: |tau1| <= pi/4 or >= pi/4
        if cos_t1 >= 0.0:
            c1 = math.sqrt(0.5 * (1.0 + cos_t1))
            s1 = sin_t1 / (2.0 * c1)
        else:
            s1 = math.sqrt(0.5 * (1.0 - cos_t1))
            if k1 == 1:
                s1 = -s1
            c1 = sin_t1 / (2.0 * s1)
    else:  # on an axis: atan2's signed zeros decide the quadrant, so its own way
        t1 = math.atan2(vt, vr) + 0.5 * math.pi
        k1 = math.floor(t1 / TWO_PI + 0.5)
        k2 = math.floor((t1 + math.pi) / TWO_PI + 0.5)
        tau1 = 0.5 * (t1 - TWO_PI * k1)
        s1, c1 = math.sin(tau1), math.cos(tau1)
    if (k2 - k1) % 2 == 0:
        s2, c2 = c1, -s1
    else:
        s2, c2 = -c1, s1
    sp1, cp1 = _psi_half(s1, c1, a)
    sp2, cp2 = _psi_half(s2, c2, a)
    dp = 2.0 * math.atan2(a * (c1 * s2 - s1 * c2), c1 * c2 + a * a * s1 * s2) + TWO_PI * (k2 - k1)
    d2 = 0.5 * (sp2 * cp2 - sp1 * cp1)  # difference of sin(2 psi) / 4
    return (
        dp * (0.5 + eps * eps) + d2 - 2.0 * eps * (sp2 - sp1),
        0.5 * (sp2 * sp2 - sp1 * sp1) + eps * (cp2 - cp1),
        0.5 * dp - d2,
    )


@njit(inline=True)
def _film_i(vr, vt, eps, full):
    """Return the integrals I1, I2, I3 of eq. (16): :func:`_film_integrals` with their w powers."""
    j1, j2, j3 = _film_integrals(vr, vt, eps, full)
    inv_sw = 1.0 / math.sqrt(1.0 - eps * eps)  # one division for w^-1.5, w^-2 and w^-2.5
    inv_w = inv_sw * inv_sw
    return j1 * inv_w * inv_w * inv_sw, j2 * inv_w * inv_w, j3 * inv_w * inv_sw


@njit(inline=True)
def kernel_force(par, trig, eph, e, x, y, vx, vy):
    """:func:`sfd_force` in scalar form with its derivatives.

    The contract of ``base.kernel_force_signature``. Both derivatives exact (to the rounding of
    one finite difference in epsilon):

    Velocity: in the frame along the eccentricity ``F = -s [[I1, I2], [I2, I3]] (v_r, v_t)``
    (``s = mu R L^3 / C^3``), and the film's ends move with v but the pressure vanishes there (the
    integrand carries the factor ``v_r cos + v_t sin``, zero at the ends), so by Leibniz' rule
    ``dF/dv = -s U [[I1, I2], [I2, I3]] U^T`` (``U = [u_r u_t]``).

    Position, in polar coordinates: ``F = f_r u_r + f_t u_t`` with ``f_r, f_t`` functions of
    ``e`` and of ``v_r = v.u_r``, ``v_t = v.u_t``, so with ``dx = u_r de + u_t e dphi``,
    ``dF/dx = (dF/de) u_r^T + (dF/dphi) u_t^T / e``:

    * ``dF/de = (df_r/de) u_r + (df_t/de) u_t``: the integrals' epsilon derivative at fixed film
      ends (the ends are set by the velocity's direction in the eccentricity's frame, not by
      epsilon), by a forward difference of :func:`_film_integrals` (with the knee's slope
      ``d eps~/d eps = sech^2``), and the contact penalty's ``-1.5 k_c sqrt(e - C)`` on ``f_r``;
    * ``dF/dphi`` at fixed Cartesian v: ``u_r' = u_t``, ``u_t' = -u_r``, ``v_r' = v_t``, ``v_t' =
      -v_r``; the ends move with the frame, but (as above) the integrand vanishes there, so
      ``dF/dphi = (-s (I1 v_t - I2 v_r) - f_t) u_r + (f_r - s (I2 v_t - I3 v_r)) u_t`` (``f_r``
      with the penalty: it turns with the frame too). It vanishes at the centre (a centred
      film's force does not depend on the direction of a zero eccentricity), so ``/ e`` is finite;
      below ``1e-9 C`` it is left out.

    The tangent used to leave the film's position derivative out (estimated at 1e-3 of the mass
    term of a Newmark Newton matrix); on the large-orbit branch where the ring reaches the
    housing (``e > C``: the demo's spool at 45000 rpm after the slam to full throttle) the
    exponential engine's force Newton then converged linearly at a rate of 0.1-0.2, 7.5
    iterations a step instead of 1-2, and the node fell behind real time.
    """
    R, L, C, mu, full, kc = (
        par[e, RADIUS],
        par[e, LENGTH],
        par[e, CLEARANCE],
        par[e, VISCOSITY],
        par[e, FULL_FILM],
        par[e, CONTACT_STIFFNESS],
    )
    e = math.sqrt(x * x + y * y)
    if e > 1e-15 * C:
        r = 1.0 / e
        urx, ury = x * r, y * r
    else:
        urx, ury = 1.0, 0.0
    utx, uty = -ury, urx
    vr = vx * urx + vy * ury
    vt = vx * utx + vy * uty
    inv_c = 1.0 / C
    eps = e * inv_c
    slope = 1.0  # d eps~ / d eps (the knee)
    if eps > EPS_KNEE:
        span = EPS_CAP - EPS_KNEE
        th = math.tanh((eps - EPS_KNEE) / span)
        eps = EPS_KNEE + span * th
        slope = 1.0 - th * th
    i1, i2, i3 = _film_i(vr, vt, eps, full)
    deps = FD_EPS
    j1, j2, j3 = _film_i(vr, vt, eps + deps, full)
    ds = slope * inv_c / deps  # d/de of the integrals, per their difference
    lc = L * inv_c
    scale = mu * R * lc * lc * lc
    fr = -scale * (i1 * vr + i2 * vt)
    ft = -scale * (i2 * vr + i3 * vt)
    dfr = -scale * ((j1 - i1) * vr + (j2 - i2) * vt) * ds  # d f_r / de
    dft = -scale * ((j2 - i2) * vr + (j3 - i3) * vt) * ds
    if e > C:
        d = e - C
        sd = math.sqrt(d)
        fr -= kc * d * sd
        dfr -= 1.5 * kc * sd
    # dF/dphi / e (module doc); zero at the centre
    gr = gt = 0.0
    if e > 1e-9 * C:
        r = 1.0 / e
        gr = (-scale * (i1 * vt - i2 * vr) - ft) * r
        gt = (fr - scale * (i2 * vt - i3 * vr)) * r
    # dF/dx = (dfr u_r + dft u_t) u_r^T + (gr u_r + gt u_t) u_t^T
    ax, ay = dfr * urx + dft * utx, dfr * ury + dft * uty
    bx, by = gr * urx + gt * utx, gr * ury + gt * uty
    # dF/dv = -scale U I U^T, U = [[urx, utx], [ury, uty]]
    m11 = i1 * urx + i2 * utx
    m12 = i1 * ury + i2 * uty
    m21 = i2 * urx + i3 * utx
    m22 = i2 * ury + i3 * uty
    cxx = -scale * (urx * m11 + utx * m21)
    cxy = -scale * (urx * m12 + utx * m22)
    cyx = -scale * (ury * m11 + uty * m21)
    cyy = -scale * (ury * m12 + uty * m22)
    return (
        fr * urx + ft * utx,
        fr * ury + ft * uty,
        ax * urx + bx * utx,
        ax * ury + bx * uty,
        ay * urx + by * utx,
        ay * ury + by * uty,
        cxx,
        cxy,
        cyx,
        cyy,
    )


class SqueezeFilmDamperKind(ElementKind):
    """The squeeze-film damper as a support element, ring to housing (eqs. 16-17)."""

    key = 'squeeze_film_damper'
    code = CODE
    between = (RING, GROUND)
    replaces_support_damping = True
    n_columns = 6

    def parse(self, f: Fields) -> SqueezeFilmDamper:
        """Return the validated damper (``base.ElementKind.parse``)."""
        out = SqueezeFilmDamper(
            radial_clearance_m=f.number('radial_clearance_mm', positive=True) * MM,
            diameter_m=f.number('diameter_mm', positive=True) * MM,
            length_m=f.number('length_mm', positive=True) * MM,
            viscosity_Pa_s=f.number('viscosity_Pa_s', positive=True),
            cavitation=f.text('cavitation', 'pi', choices=('pi', 'full')),
        )
        f.done()
        return out

    def contact_clearance(self, params: SqueezeFilmDamper) -> tuple[float, float, float]:
        """Return the ring's housing: the film's radial clearance about the centre."""
        return params.radial_clearance_m, 0.0, 0.0

    def reference_force(
        self,
        params: SqueezeFilmDamper,
        d,
        d_dot,
        phase,
        velocity_weight,
    ):
        """:func:`sfd_force`; tangent by central differences.

        Position and velocity steps scaled to the clearance and to the velocity of a whirl at 1000
        rad/s.
        """
        args = (
            params.diameter_m / 2.0,
            params.length_m,
            params.radial_clearance_m,
            params.viscosity_Pa_s,
            params.cavitation,
            params.contact_stiffness_N_m1_5,
        )
        x, y, vx, vy = float(d[0]), float(d[1]), float(d_dot[0]), float(d_dot[1])
        F = np.array(sfd_force(x, y, vx, vy, *args))
        hq = 1e-7 * params.radial_clearance_m
        hv = max(1e-7 * params.radial_clearance_m * 1000.0, 1e-7 * (abs(vx) + abs(vy)))
        T = np.zeros((2, 2))
        for col, h, w, velocity in [
            (0, hq, 1.0, False),
            (1, hq, 1.0, False),
            (0, hv, velocity_weight, True),
            (1, hv, velocity_weight, True),
        ]:
            dq = np.zeros(4)
            dq[col + (2 if velocity else 0)] = h
            plus = sfd_force(x + dq[0], y + dq[1], vx + dq[2], vy + dq[3], *args)
            minus = sfd_force(x - dq[0], y - dq[1], vx - dq[2], vy - dq[3], *args)
            T[:, col] += w * (np.array(plus) - np.array(minus)) / (2 * h)
        return F, T

    def pack(self, params: SqueezeFilmDamper) -> list[float]:
        """Return the kernel row (columns RADIUS ... CONTACT_STIFFNESS)."""
        row = [0.0] * self.n_columns
        row[RADIUS] = params.diameter_m / 2.0
        row[LENGTH] = params.length_m
        row[CLEARANCE] = params.radial_clearance_m
        row[VISCOSITY] = params.viscosity_Pa_s
        row[FULL_FILM] = 1.0 if params.cavitation == 'full' else 0.0
        row[CONTACT_STIFFNESS] = params.contact_stiffness_N_m1_5
        return row

    kernel_force = staticmethod(kernel_force)
