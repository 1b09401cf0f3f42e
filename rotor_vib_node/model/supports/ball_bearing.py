"""Ball bearings: Hertz contact with radial clearance and cage-driven ball positions (eq. 15).

The bearing acts between the shaft journal (node) and the damper ring (the bearing's outer race).
With the relative displacement ``(dx, dy) = journal - ring`` and ball ``i`` at angle
``theta_i = theta_cage + 2 pi i / N_b``, its contact deflection is
``delta_i = dx cos theta_i + dy sin theta_i - gamma_0`` (gamma_0: radial clearance) and

    F_journal = - C_b sum_i max(delta_i, 0)^(3/2) (cos theta_i, sin theta_i),
    F_ring = - F_journal.

A negative clearance is an interference: the bearing is preloaded (by its fits, or an axial
wave spring seen radially) and every ball carries load at rest, so the load zone goes all round
(CWRU's faults at 3 and 12 o'clock, outside a gravity load zone, ring as clearly as those at 6).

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

As a support element (:mod:`~rotor_vib_node.model.supports.base`) the bearing acts between
``journal`` and ``ring``; the linear
analyses use ``linearised_stiffness_N_m`` in its place. YAML (under a support)::

    ball_bearing: {n_balls: 17, radial_clearance_mm: 0.005, inner_race_diameter_mm: 46.0,
                   outer_race_diameter_mm: 73.7, linearised_stiffness_N_m: 1.0e8,
                   contact_stiffness_N_m1_5: 1.1e10}    # optional: computed from the races
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from .base import (
    CAGE,
    CAGE_STEP,
    ElementKind,
    JOURNAL,
    RING,
    SHAFT,
    SHAFT_STEP,
    SPIN,
    SPIN_STEP,
)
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


def kinematic_ratios(
    n_balls: int, ball_diameter_m: float, pitch_diameter_m: float, contact_angle_rad: float = 0.0
) -> dict[str, float]:
    """Return FTF, BPFO, BPFI, BSF as multiples of the shaft frequency (outer race fixed).

    The kinematic frequencies of pure rolling (e.g. Randall & Antoni, MSSP 25 (2011) 485,
    eqs. 1-4), with ``g = d cos(alpha) / D``: ``FTF = (1 - g) / 2``, ``BPFO = n (1 - g) / 2``,
    ``BPFI = n (1 + g) / 2``, ``BSF = D / (2 d) (1 - g^2)`` (the ball's spin; a ball defect
    strikes the races at 2 BSF).
    """
    g = ball_diameter_m * math.cos(contact_angle_rad) / pitch_diameter_m
    return {
        'ftf': 0.5 * (1.0 - g),
        'bpfo': 0.5 * n_balls * (1.0 - g),
        'bpfi': 0.5 * n_balls * (1.0 + g),
        'bsf': pitch_diameter_m / (2.0 * ball_diameter_m) * (1.0 - g * g),
    }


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
class RaceDefect:
    """A localized spall on a race or a ball (a fault, not YAML of the bearing).

    ``where``: ``outer`` (fixed), ``inner`` (turns with the shaft) or ``ball`` (on ball
    ``ball_index``, turning with its spin); ``depth_m``: the extra clearance a ball meets fully
    inside; ``half_width_rad``: half the spall's angular width on its race (or on the ball);
    ``center_rad``: its angular position (outer race: clock position in the x-y plane, from +x
    towards +y; inner race: from the shaft's reference angle; ball: spin phase at t = 0);
    ``edge``: 0 for sharp entry and exit, up to 1 for raised-cosine edges over that fraction of
    the half-width (:func:`defect_profile`).
    """

    where: str
    depth_m: float
    half_width_rad: float
    center_rad: float = 0.0
    edge: float = 0.0
    ball_index: int = 0


@dataclass(frozen=True)
class BallBearing:
    """Ball bearing between journal and damper ring (eq. 15; forces in the transient model).

    The pitch geometry for the characteristic frequencies: ball diameter ``d = (d_o - d_i) / 2``
    and pitch diameter ``D = (d_o + d_i) / 2`` from the race (groove-bottom) diameters unless
    given; contact angle 0 (a radial deep-groove bearing without axial load) unless given.
    """

    n_balls: int
    radial_clearance_m: float
    inner_race_diameter_m: float
    outer_race_diameter_m: float
    linearised_stiffness_N_m: float  # used by the linear analyses and Rayleigh damping
    contact_stiffness_N_m1_5: float | None  # Hertz C_b; None: computed from the race geometry
    contact_angle_rad: float = 0.0
    defects: tuple[RaceDefect, ...] = ()

    @property
    def contact_stiffness(self) -> float:
        """C_b (N/m^1.5): the given value, else Hamrock-Brewe from the races (module docstring)."""
        return self.contact_stiffness_N_m1_5 or ball_bearing_stiffness(
            self.inner_race_diameter_m, self.outer_race_diameter_m
        )

    @property
    def ball_diameter_m(self) -> float:
        """Return ``d = (d_o - d_i) / 2``."""
        return 0.5 * (self.outer_race_diameter_m - self.inner_race_diameter_m)

    @property
    def pitch_diameter_m(self) -> float:
        """Return ``D = (d_o + d_i) / 2``."""
        return 0.5 * (self.outer_race_diameter_m + self.inner_race_diameter_m)

    def frequency_ratios(self) -> dict[str, float]:
        """Return FTF, BPFO, BPFI, BSF in shaft orders (:func:`kinematic_ratios`)."""
        return kinematic_ratios(
            self.n_balls, self.ball_diameter_m, self.pitch_diameter_m, self.contact_angle_rad
        )

    def frequencies_hz(self, speed_rad_s: float) -> dict[str, float]:
        """Return FTF, BPFO, BPFI, BSF in Hz at a shaft speed (:meth:`frequency_ratios`)."""
        shaft_hz = speed_rad_s / (2.0 * math.pi)
        return {k: r * shaft_hz for k, r in self.frequency_ratios().items()}

    def race_radius_m(self, where: str) -> float:
        """Radius of the surface a defect at ``where`` lies on (to turn a width into an angle)."""
        return {
            'outer': self.outer_race_diameter_m,
            'inner': self.inner_race_diameter_m,
            'ball': self.ball_diameter_m,
        }[where] / 2.0

    def reachable_depth_m(self, where: str, half_width_rad: float) -> float:
        """Deepest a ball's centre can drop into a spall of this width (ball on its edges).

        A ball of radius r spanning a flat-bottomed spall of chord ``w`` sinks ``r - sqrt(r^2 -
        (w/2)^2)`` at most (Sawalhi & Randall's effective depth); a deeper spall acts with this
        depth.
        """
        r = self.ball_diameter_m / 2.0
        half_chord = min(r, self.race_radius_m(where) * math.sin(half_width_rad))
        return r - math.sqrt(r * r - half_chord * half_chord)


@njit(inline=True)
def defect_profile(x, edge):
    """Fraction of a spall's depth a ball meets at ``x`` = angle from its centre / half-width.

    Sharp (``edge`` 0): 1 inside, 0 outside. Smoothed (Razpotnik, Cepon & Boltezar, MSSP 2021,
    a smooth transition so the solver need not resolve a jump): 1 up to ``1 - edge``, then a
    raised cosine to 0 at 1; the spall's area shrinks by ``edge / 2`` of its width.
    """
    ax = abs(x)
    if ax >= 1.0:
        return 0.0
    inner = 1.0 - edge
    if ax <= inner:
        return 1.0
    return 0.5 * (1.0 + math.cos(math.pi * (ax - inner) / edge))


# kernel parameter columns: the healthy bearing, then one defect of each kind (depth 0: none);
# each defect: depth, centre, half-width, edge
CLEARANCE, CONTACT_STIFFNESS, N_BALLS, BALL_INDEX = range(4)
OUTER, INNER, BALL = 4, 8, 12  # first column of each defect's four
DEFECT_BASE = {'outer': OUTER, 'inner': INNER, 'ball': BALL}
DEPTH, CENTER, HALF_WIDTH, EDGE = range(4)
N_COLUMNS = 16
CODE = 0
# sub-samples of a spall's half-width when a ball crosses one within a step (see kernel_force)
SUBSAMPLES_PER_HALF_WIDTH = 16
MAX_SUBSAMPLES = 256


@njit(inline=True)
def _wrap(a):
    """Return the angle a in [-pi, pi)."""
    return a - 2.0 * math.pi * math.floor((a + math.pi) / (2.0 * math.pi))


@njit(inline=True)
def _inside(r_end, sweep, hw):
    """Fraction of a step an angle spent in [-hw, hw] (mod 2 pi), and its first moment.

    The angle ends at ``r_end`` (wrapped) after moving by ``sweep`` (|sweep| < pi) at a constant
    rate; returns (fraction, ``int (s - 1/2) ds`` over the step's times ``s`` in [0, 1] spent
    inside), the fraction -1 if it never got there; with no sweep, (1, 0) inside.
    """
    lo = min(r_end - sweep, r_end)
    hi = max(r_end - sweep, r_end)
    span = hi - lo
    total = 0.0
    moment = 0.0
    met = False
    for k in (-1, 0, 1):
        c = 2.0 * math.pi * k
        a = max(lo, c - hw)
        b = min(hi, c + hw)
        if b >= a:
            met = True
            total += b - a
            if span > 0.0:  # the angle at time s is r_end - (1 - s) sweep
                ua = (a - r_end) / sweep + 0.5  # the centred times s - 1/2 at a and b
                ub = (b - r_end) / sweep + 0.5
                u1, u2 = min(ua, ub), max(ua, ub)
                moment += 0.5 * (u2 * u2 - u1 * u1)
    if not met:
        return -1.0, 0.0
    if span <= 0.0:
        return 1.0, 0.0
    return min(1.0, total / span), moment


@njit(inline=True)
def _loss(par, e, col, r_end, sweep, s):
    """Depth lost to one defect at sub-time s of the step (s = 1: the step's end)."""
    depth = par[e, col + DEPTH]
    if depth <= 0.0:
        return 0.0
    x = _wrap(r_end - (1.0 - s) * sweep) / par[e, col + HALF_WIDTH]
    return depth * defect_profile(x, par[e, col + EDGE])


@njit(inline=True)
def _nearest_ball(angle, pitch, n):
    """Return the index of the ball whose angle ``angle + i pitch`` is nearest 0 (mod 2 pi)."""
    k = int(round(-angle / pitch)) % n
    return k


@njit(inline=True)
def _ring_distance(i, j, n):
    """Return how many places apart balls i and j are around the cage."""
    d = abs(i - j) % n
    return min(d, n - d)


@njit(inline=True)
def _hertz(cb, d):
    """Return a ball's contact force and its stiffness at deflection d (0, 0 out of contact)."""
    if d <= 0.0:
        return 0.0, 0.0
    sd = math.sqrt(d)
    return cb * d * sd, 1.5 * cb * sd


@njit(inline=True)
def kernel_force(par, trig, eph, e, dx, dy, vx, vy):
    """Eq. (15) in scalar form with localized defects: :func:`kernel_force_ex` less its moments.

    The contract of ``base.kernel_force_signature``.
    """
    fx, fy, kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy, _, _, _, _ = kernel_force_ex(
        par, trig, eph, e, dx, dy, vx, vy, 0.0, 0.0)
    return fx, fy, kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy


@njit(inline=True)
def kernel_force_ex(par, trig, eph, e, dx, dy, vx, vy, ddx, ddy):
    """Eq. (15) in scalar form over the tabulated ball angles, with localized defects.

    Exact tangent, no velocity dependence. A spall (Sawalhi & Randall, MSSP 22 (2008) 1924) is a
    loss of contact deflection ``beta(angle) depth`` for the ball over it: ``delta_i = dx cos +
    dy sin - gap - sum beta``. Ball angles relative to each defect: outer race ``theta_i -
    centre``, inner race ``theta_i - psi - centre`` (the race turns with the shaft), ball
    ``spin - centre`` and ``spin - centre - pi`` (the defect meets the outer and the inner race
    once each per spin turn).

    At 45000 rpm a ball crosses a 1 mm inner-race spall in about 15 us, less than a 20 us step:
    sampled at step ends the loss would be missed or aliased. So a ball whose relative angle met a
    defect's window during the step gets its force averaged over the step, with the displacement
    held at the step's end (the angles move at a constant rate within the step): each step then
    carries the impulse the crossing delivers, ``integral F dt = h F_avg`` (the tangent is the
    average's, exact). For one sharp-edged defect the average is exact, from the fraction of the
    step spent over it; otherwise the angle is sub-sampled at midpoints (16 samples per
    half-width swept, at most 256). Balls away from any defect cost one evaluation as before.

    Returns ``kernel_force_signature``'s ten values, then the defects' part of the force as the
    time-varying load it is within the step: the step's mean of its excess over the balls' force
    without the defects, each instant at its own deflection ``d(s) = d - (1 - s) dd`` (``ddx,
    ddy``: the relative displacement's change over the step; 0 holds the end's; x, y; N), and its
    first moment about the step's middle, ``mean over the step of (s - 1/2) x excess(s)`` (s in
    [0, 1]; x, y; N); the ten values hold that mean too (the force's step average). They place
    the crossings' impulses inside the step (the exponential engine integrates a load of that
    mean and moment exactly, :mod:`rotor_vib_node.solver.modal`; the Newmark kernels use the
    average alone).
    """
    gap, cb, nballs = par[e, CLEARANCE], par[e, CONTACT_STIFFNESS], int(par[e, N_BALLS])
    has_race = par[e, OUTER + DEPTH] > 0.0 or par[e, INNER + DEPTH] > 0.0
    has_ball = par[e, BALL + DEPTH] > 0.0
    fx = fy = 0.0
    kxx = kxy = kyy = 0.0
    ex = ey = mx = my = 0.0  # the defects' excess force and its first moment
    cage, dcage = eph[e, CAGE], eph[e, CAGE_STEP]
    shaft, dshaft = eph[e, SHAFT], eph[e, SHAFT_STEP]
    pitch = 2.0 * math.pi / nballs
    bidx = int(par[e, BALL_INDEX])
    sw_i = dcage - dshaft
    sw_b = eph[e, SPIN_STEP]
    r_b = _wrap(eph[e, SPIN] - par[e, BALL + CENTER])
    r_b2 = _wrap(r_b - math.pi)
    # which balls can meet a race defect in this step: a window narrower than the ball pitch
    # (with the step's sweep) holds at most the two balls nearest its centre; wider, any ball
    near_o = _nearest_ball(cage - par[e, OUTER + CENTER], pitch, nballs)
    near_i = _nearest_ball(cage - shaft - par[e, INNER + CENTER], pitch, nballs)
    every = (
        par[e, OUTER + HALF_WIDTH] + abs(dcage) > 0.45 * pitch
        or par[e, INNER + HALF_WIDTH] + abs(sw_i) > 0.45 * pitch
    )
    for i in range(nballs):
        c = trig[e, 0, i]
        s = trig[e, 1, i]
        d0 = dx * c + dy * s - gap
        if d0 <= 0.0:
            continue  # out of contact, with or without a defect (a spall only takes depth away)
        sd = math.sqrt(d0)
        mag = cb * d0 * sd
        kd = 1.5 * cb * sd
        candidate = has_ball and i == bidx
        if has_race and not candidate:
            candidate = (
                every
                or _ring_distance(i, near_o, nballs) <= 1
                or _ring_distance(i, near_i, nballs) <= 1
            )
        if candidate:
            th = cage + pitch * i
            r_o = _wrap(th - par[e, OUTER + CENTER])
            r_i = _wrap(th - shaft - par[e, INNER + CENTER])
            n_met = 0
            frac = -1.0
            fmom = 0.0
            col = 0
            rate = 0.0  # most half-widths swept in the step by a met defect
            if par[e, OUTER + DEPTH] > 0.0:
                f, fm = _inside(r_o, dcage, par[e, OUTER + HALF_WIDTH])
                if f >= 0.0:
                    n_met += 1
                    frac, fmom, col = f, fm, OUTER
                    rate = max(rate, abs(dcage) / par[e, OUTER + HALF_WIDTH])
            if par[e, INNER + DEPTH] > 0.0:
                f, fm = _inside(r_i, sw_i, par[e, INNER + HALF_WIDTH])
                if f >= 0.0:
                    n_met += 1
                    frac, fmom, col = f, fm, INNER
                    rate = max(rate, abs(sw_i) / par[e, INNER + HALF_WIDTH])
            if has_ball and i == bidx:
                hw = par[e, BALL + HALF_WIDTH]
                for r in (r_b, r_b2):
                    f, fm = _inside(r, sw_b, hw)
                    if f >= 0.0:
                        n_met += 1
                        frac, fmom, col = f, fm, BALL
                        rate = max(rate, abs(sw_b) / hw)
            # the defects' excess over the ball's force without them, taken at the deflection of
            # its time in the step: d(s) = d0 - (1 - s) dd (dd: its change over the step, 0 for
            # the Newmark kernels, which hold the end's)
            dd = ddx * c + ddy * s
            excess = 0.0
            moment = 0.0
            if n_met == 1 and par[e, col + EDGE] == 0.0:
                # inside for a fraction of the step, at its centred mean time fmom / frac; the
                # excess linear in the deflection about it (tangent k_in - k_h), whose moment
                # over an interval of length frac adds (k_in - k_h) dd frac^3 / 12
                d_in = d0 - (0.5 - fmom / frac) * dd if frac > 0.0 else d0
                m_in, k_in = _hertz(cb, d_in - par[e, col + DEPTH])
                m_h, k_h = _hertz(cb, d_in)
                excess = frac * (m_in - m_h)
                moment = fmom * (m_in - m_h) + (k_in - k_h) * dd * frac * frac * frac / 12.0
                kd += frac * (k_in - k_h)
            elif n_met > 0:
                n_sub = int(math.ceil(rate * SUBSAMPLES_PER_HALF_WIDTH))
                n_sub = min(MAX_SUBSAMPLES, max(1, n_sub))
                for k in range(n_sub):
                    sk = (k + 0.5) / n_sub
                    loss = _loss(par, e, OUTER, r_o, dcage, sk)
                    loss += _loss(par, e, INNER, r_i, sw_i, sk)
                    if i == bidx:
                        loss += _loss(par, e, BALL, r_b, sw_b, sk)
                        loss += _loss(par, e, BALL, r_b2, sw_b, sk)
                    if loss == 0.0:
                        continue
                    d_k = d0 - (1.0 - sk) * dd
                    m_k, k_k = _hertz(cb, d_k - loss)
                    m_h, k_h = _hertz(cb, d_k)
                    excess += (m_k - m_h) / n_sub
                    moment += (sk - 0.5) * (m_k - m_h) / n_sub
                    kd += (k_k - k_h) / n_sub
            mag += excess
            ex -= excess * c
            ey -= excess * s
            mx -= moment * c
            my -= moment * s
        fx -= mag * c
        fy -= mag * s
        kxx += kd * c * c
        kxy += kd * c * s
        kyy += kd * s * s
    return fx, fy, -kxx, -kxy, -kxy, -kyy, 0.0, 0.0, 0.0, 0.0, ex, ey, mx, my


def defect_force(params: 'BallBearing', d, phase) -> tuple[np.ndarray, np.ndarray]:
    """Force on the journal and its tangent with the bearing's defects (the kernel's reference).

    The same model as :func:`kernel_force`, written independently over arrays: the step average
    of each ball's Hertz force over the defect losses, as the exact inside fraction for one sharp
    defect and by midpoint sub-sampling otherwise.
    """
    n = params.n_balls
    pitch = 2.0 * math.pi / n
    theta = phase[CAGE] + pitch * np.arange(n)
    c, s = np.cos(theta), np.sin(theta)
    d0 = d[0] * c + d[1] * s - params.radial_clearance_m
    cb = params.contact_stiffness

    def wrap(a):
        return (np.asarray(a) + math.pi) % (2.0 * math.pi) - math.pi

    def hertz(x):
        x = np.maximum(x, 0.0)
        return cb * x * np.sqrt(x), 1.5 * cb * np.sqrt(x)

    def inside(r, sweep, hw):
        """Fraction of the step inside the window, -1 where never (vectorised _inside)."""
        lo, hi = np.minimum(r - sweep, r), np.maximum(r - sweep, r)
        total = np.zeros_like(r)
        met = np.zeros(r.shape, bool)
        for k in (-1, 0, 1):
            a = np.maximum(lo, 2 * math.pi * k - hw)
            b = np.minimum(hi, 2 * math.pi * k + hw)
            met |= b >= a
            total += np.where(b >= a, b - a, 0.0)
        span = hi - lo
        frac = np.where(span > 0, np.minimum(1.0, total / np.where(span > 0, span, 1.0)), 1.0)
        return np.where(met, frac, -1.0)

    terms = []  # (relative angle at the step's end, its sweep, defect) per ball
    for dft in params.defects:
        if dft.where == 'outer':
            terms.append((wrap(theta - dft.center_rad), phase[CAGE_STEP], dft, None))
        elif dft.where == 'inner':
            r = wrap(theta - phase[SHAFT] - dft.center_rad)
            terms.append((r, phase[CAGE_STEP] - phase[SHAFT_STEP], dft, None))
        else:
            for offset in (0.0, math.pi):
                r = np.full(n, wrap(phase[SPIN] - dft.center_rad - offset))
                terms.append((r, phase[SPIN_STEP], dft, dft.ball_index))
    mag, kd = hertz(d0)
    for i in range(n):
        met = []
        for r, sweep, dft, only in terms:
            if only is not None and only != i:
                continue
            f = inside(np.array([r[i]]), sweep, dft.half_width_rad)[0]
            if f >= 0:
                met.append((f, r[i], sweep, dft))
        if len(met) == 1 and met[0][3].edge == 0.0:
            f, _, _, dft = met[0]
            m_in, k_in = hertz(d0[i] - dft.depth_m)
            mag[i], kd[i] = f * m_in + (1 - f) * mag[i], f * k_in + (1 - f) * kd[i]
        elif met:
            rate = max(abs(sw) / dft.half_width_rad for _, _, sw, dft in met)
            m = int(min(MAX_SUBSAMPLES, max(1, math.ceil(rate * SUBSAMPLES_PER_HALF_WIDTH))))
            sk = (np.arange(m) + 0.5) / m
            loss = np.zeros(m)
            for r, sweep, dft, only in terms:
                if only is None or only == i:
                    x = wrap(r[i] - (1.0 - sk) * sweep) / dft.half_width_rad
                    loss += dft.depth_m * np.array([defect_profile(v, dft.edge) for v in x])
            mk, kk = hertz(d0[i] - loss)
            mag[i], kd[i] = mk.mean(), kk.mean()
    F = -np.array([np.sum(mag * c), np.sum(mag * s)])
    T = -np.array(
        [[np.sum(kd * c * c), np.sum(kd * c * s)], [np.sum(kd * c * s), np.sum(kd * s * s)]]
    )
    return F, T


class BallBearingKind(ElementKind):
    """The ball bearing as a support element, journal to ring (eq. 15)."""

    key = 'ball_bearing'
    code = CODE
    between = (JOURNAL, RING)
    required = True
    n_columns = N_COLUMNS

    def parse(self, f: Fields) -> BallBearing:
        """Return the validated bearing (``base.ElementKind.parse``)."""
        out = BallBearing(
            n_balls=f.integer('n_balls', minimum=3, maximum=200),
            # negative: an interference (a preload: every ball in contact, the load zone all round)
            radial_clearance_m=f.number('radial_clearance_mm', minimum=-0.05) * MM,
            inner_race_diameter_m=f.number('inner_race_diameter_mm', positive=True) * MM,
            outer_race_diameter_m=f.number('outer_race_diameter_mm', positive=True) * MM,
            linearised_stiffness_N_m=f.number('linearised_stiffness_N_m', positive=True),
            contact_stiffness_N_m1_5=(
                f.number('contact_stiffness_N_m1_5', positive=True)
                if f.has('contact_stiffness_N_m1_5')
                else None
            ),
            contact_angle_rad=math.radians(
                f.number('contact_angle_deg', 0.0, minimum=0.0, maximum=60.0)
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

    def angle_ratios(self, params: BallBearing) -> tuple[float, float]:
        """Return the cage's and a ball's spin speed / shaft speed (FTF and BSF ratios)."""
        r = params.frequency_ratios()
        return (cage_ratio(params.inner_race_diameter_m, params.outer_race_diameter_m), r['bsf'])

    def rolling_elements(self, params: BallBearing) -> int:
        """Return the number of balls."""
        return params.n_balls

    def reference_force(self, params: BallBearing, d, d_dot, phase, velocity_weight):
        """Return :func:`hertz_force` (:func:`defect_force` with defects) and its exact tangent."""
        if params.defects:
            return defect_force(params, d, phase)
        fx, fy, tangent = hertz_force(
            float(d[0]),
            float(d[1]),
            float(phase[CAGE]),
            params.n_balls,
            params.radial_clearance_m,
            params.contact_stiffness,
        )
        return np.array([fx, fy]), tangent

    def pack(self, params: BallBearing) -> list[float]:
        """Return the kernel row (the module's column constants)."""
        row = [0.0] * self.n_columns
        row[CLEARANCE] = params.radial_clearance_m
        row[CONTACT_STIFFNESS] = params.contact_stiffness
        row[N_BALLS] = params.n_balls
        for dft in params.defects:
            base = DEFECT_BASE[dft.where]
            row[base + DEPTH] = dft.depth_m
            row[base + CENTER] = dft.center_rad
            row[base + HALF_WIDTH] = dft.half_width_rad
            row[base + EDGE] = dft.edge
            if dft.where == 'ball':
                row[BALL_INDEX] = dft.ball_index
        return row

    kernel_force = staticmethod(kernel_force)
