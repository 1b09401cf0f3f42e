"""Localized bearing defects in the Hertz ball-bearing model (kernel, reference, impulses)."""

from dataclasses import replace
import math

import numpy as np
import pytest
from rotor_vib_node.model.supports import ball_bearing as bb
from rotor_vib_node.model.supports.base import CAGE, CAGE_STEP, N_PHASE, SHAFT, SHAFT_STEP
from rotor_vib_node.model.supports.base import SPIN, SPIN_STEP
from rotor_vib_node.solver import kernel

PAPER_LEFT = bb.BallBearing(
    n_balls=17,
    radial_clearance_m=20e-6,
    inner_race_diameter_m=46e-3,
    outer_race_diameter_m=73.7e-3,
    linearised_stiffness_N_m=1e8,
    contact_stiffness_N_m1_5=None,
)


def spall(where, width_mm=1.0, depth_um=10.0, **kw):
    r = PAPER_LEFT.race_radius_m(where)
    return bb.RaceDefect(where, depth_um * 1e-6, 0.5 * width_mm * 1e-3 / r, **kw)


def one_row_tables(params, phase):
    """Return the kernel's parameter, cos/sin and phase tables of one bearing (ep, trig, eph)."""
    row = bb.BallBearingKind().pack(params)
    ep = np.zeros((1, 16))
    ep[0, : len(row)] = row
    trig = np.empty((1, 2, params.n_balls))
    th = phase[CAGE] + 2 * math.pi * np.arange(params.n_balls) / params.n_balls
    trig[0, 0], trig[0, 1] = np.cos(th), np.sin(th)
    eph = np.asarray(phase, dtype=float).reshape(1, N_PHASE)
    return ep, trig, eph


def kernel_call(params, d, phase):
    """Evaluate the compiled force of one bearing on its own one-row tables."""
    ep, trig, eph = one_row_tables(params, phase)
    return kernel.element_force(bb.CODE, ep, trig, eph, 0, d[0], d[1], 0.0, 0.0)


def test_characteristic_frequencies_of_the_paper_bearing():
    """17 balls, races 46 / 73.7 mm: BPFI about 7.9 kHz at 45000 rpm (the issue's figure)."""
    r = PAPER_LEFT.frequency_ratios()
    g = 13.85 / 59.85
    assert r['bpfi'] * 750.0 == pytest.approx(17 * 375 * (1 + g), rel=1e-12)
    assert 7.8e3 < r['bpfi'] * 750.0 < 7.9e3
    assert r['bpfo'] + r['bpfi'] == pytest.approx(17)  # n (1 - g)/2 + n (1 + g)/2
    assert r['ftf'] * 17 == pytest.approx(r['bpfo'])
    # the cage ratio used since eq. (15) is the FTF ratio (same kinematics)
    kind = bb.BallBearingKind()
    assert kind.angle_ratios(PAPER_LEFT)[0] == pytest.approx(r['ftf'], rel=1e-12)
    assert r['bsf'] == pytest.approx(59.85 / (2 * 13.85) * (1 - g * g))


@pytest.mark.parametrize(
    'defects',
    [
        [spall('outer', center_rad=0.3)],
        [spall('inner', edge=0.5, center_rad=1.0)],
        [spall('ball', width_mm=0.8, ball_index=3, center_rad=0.2)],
        [spall('outer', edge=1.0), spall('inner', width_mm=2.0), spall('ball', ball_index=0)],
    ],
)
def test_kernel_matches_the_reference_with_defects(defects):
    params = replace(PAPER_LEFT, defects=tuple(defects))
    rng = np.random.default_rng(3)
    met = 0
    for _ in range(1500):
        d = rng.normal(size=2) * 30e-6
        phase = np.zeros(N_PHASE)
        phase[SHAFT] = rng.uniform(-math.pi, math.pi)
        phase[SHAFT_STEP] = rng.uniform(0, 0.1)
        phase[CAGE] = rng.uniform(-math.pi, math.pi)
        phase[CAGE_STEP] = 0.39 * phase[SHAFT_STEP]
        phase[SPIN] = rng.uniform(-math.pi, math.pi)
        phase[SPIN_STEP] = 2.1 * phase[SHAFT_STEP]
        out = kernel_call(params, d, phase)
        F, T = bb.BallBearingKind().reference_force(params, d, d * 0, phase, 0.0)
        plain = bb.hertz_force(d[0], d[1], phase[CAGE], 17, 20e-6, params.contact_stiffness)
        met += not np.allclose(F, plain[:2], rtol=1e-12, atol=0)
        np.testing.assert_allclose(out[:2], F, rtol=1e-10, atol=1e-10 * (abs(F).max() + 1))
        np.testing.assert_allclose(np.reshape(out[2:6], (2, 2)), T, rtol=1e-10, atol=1e-3)
    assert met > 10  # the draws met the defects


def test_a_ball_inside_a_sharp_outer_spall_loses_its_depth():
    """Ball 0 at the spall's centre (no sweep): its deflection is reduced by the depth."""
    depth = 5e-6
    params = replace(PAPER_LEFT, defects=(replace(spall('outer'), depth_m=depth),))
    d = np.array([40e-6, 0.0])
    phase = np.zeros(N_PHASE)
    out = kernel_call(params, d, phase)
    healthy = kernel_call(PAPER_LEFT, d, phase)
    cb = PAPER_LEFT.contact_stiffness
    lost = cb * ((40e-6 - 20e-6) ** 1.5 - (40e-6 - 20e-6 - depth) ** 1.5)
    assert out[0] - healthy[0] == pytest.approx(lost, rel=1e-9)  # less push back along -x


@pytest.mark.parametrize('where', ['outer', 'inner'])
@pytest.mark.parametrize('edge', [0.0, 0.6])
def test_each_step_carries_the_crossing_impulse_whatever_the_step(where, edge):
    """The force deficit's time integral over one crossing is the same at 20, 5 and 0.1 us.

    At 45000 rpm, the journal held 40 um off centre towards the spall: the deficit impulse of the
    step-averaged force (what the real-time engine integrates) against a 0.1 us sampling of the
    continuous model, within 1 %. Without the sub-sampling a 20 us step samples the crossing at
    most once or not at all.
    """
    params = replace(PAPER_LEFT, defects=(spall(where, edge=edge),))
    omega = 45000 * 2 * math.pi / 60
    ratio = bb.BallBearingKind().angle_ratios(PAPER_LEFT)[0]
    d = np.array([40e-6, 0.0])
    impulses = {}
    duration = 2.2e-4  # one ball crossing the spall at 0 (both kinds: relative rate ~ 0.4-0.6 w)
    for h in (20e-6, 5e-6, 1e-7):
        n = int(round(duration / h))
        total = 0.0
        for k in range(1, n + 1):
            t = -duration / 2 + k * h
            phase = np.zeros(N_PHASE)
            phase[SHAFT], phase[SHAFT_STEP] = omega * t, omega * h
            # ball 0 of the cage relative to the defect passes 0 at t = 0
            rel_rate = ratio if where == 'outer' else ratio - 1.0
            phase[CAGE], phase[CAGE_STEP] = (
                rel_rate * omega * t + (omega * t if where == 'inner' else 0.0),
                ratio * omega * h,
            )
            out = kernel_call(params, d, phase)
            healthy = kernel_call(PAPER_LEFT, d, phase)
            total += h * (out[0] - healthy[0])
        impulses[h] = total
    ref = impulses[1e-7]
    assert ref > 0
    assert impulses[20e-6] == pytest.approx(ref, rel=0.01)
    assert impulses[5e-6] == pytest.approx(ref, rel=0.01)


def test_reachable_depth_of_a_narrow_spall():
    """A 13.85 mm ball over a 1 mm spall sinks r - sqrt(r^2 - 0.5^2) mm, about 18 um."""
    hw = 0.5e-3 / PAPER_LEFT.race_radius_m('outer')
    r = 13.85e-3 / 2
    half_chord = PAPER_LEFT.race_radius_m('outer') * math.sin(hw)
    assert PAPER_LEFT.reachable_depth_m('outer', hw) == pytest.approx(
        r - math.sqrt(r * r - half_chord**2)
    )
    assert 17e-6 < PAPER_LEFT.reachable_depth_m('outer', hw) < 19e-6


def kernel_call_ex(params, d, phase, dd=(0.0, 0.0)):
    """``kernel.element_force_ex`` on one bearing's tables (the displacement's change ``dd``)."""
    ep, trig, eph = one_row_tables(params, phase)
    return kernel.element_force_ex(bb.CODE, ep, trig, eph, 0, d[0], d[1], 0.0, 0.0, dd[0], dd[1])


@pytest.mark.parametrize('edge', [0.0, 0.5])
@pytest.mark.parametrize('dd', [(0.0, 0.0), (-3e-6, 1e-6)])
def test_the_crossing_force_s_mean_and_first_moment_inside_the_step(edge, dd):
    """The excess over the ball's defect-free force and its first moment, by brute force.

    Ball 0 crosses an outer-race spall (sharp: the exact fraction and its moment; smoothed:
    sub-sampled) at seven positions of the step, the journal still or moving by ``dd`` over the
    step (its deflection at time s: ``d_end - (1 - s) dd``); 20000 sub-times integrate the ball's
    Hertz force with and without the loss. The first ten values are ``element_force``'s.
    """
    params = replace(PAPER_LEFT, defects=(spall('outer', center_rad=0.0, edge=edge),))
    hw, depth = params.defects[0].half_width_rad, params.defects[0].depth_m
    d = np.array([40e-6, 0.0])
    cb = PAPER_LEFT.contact_stiffness
    s = (np.arange(20000) + 0.5) / 20000
    for end in np.linspace(-1.5, 1.5, 7) * hw:
        phase = np.zeros(N_PHASE)
        phase[CAGE], phase[CAGE_STEP] = end, 1.2 * hw
        out = kernel_call_ex(params, d, phase, dd)
        if dd == (0.0, 0.0):  # held at the end's displacement: element_force's values
            assert out[:10] == pytest.approx(kernel_call(params, d, phase), rel=1e-13, abs=1e-9)
        rel = end - (1 - s) * phase[CAGE_STEP]  # ball 0's angle from the spall's centre
        prof = np.array([bb.defect_profile(x / hw, edge) for x in rel])
        n = np.array([math.cos(end), math.sin(end)])  # ball 0's direction (held at the end's)
        d_s = d @ n - 20e-6 - (1 - s) * (np.asarray(dd) @ n)
        excess = cb * np.maximum(d_s - prof * depth, 0) ** 1.5 - cb * np.maximum(d_s, 0) ** 1.5
        want_mean = -excess.mean() * n  # the force on the journal: minus along the ball
        want_moment = -np.mean((s - 0.5) * excess) * n
        scale = cb * (20e-6) ** 1.5
        np.testing.assert_allclose(out[10:12], want_mean, rtol=0, atol=2e-3 * scale)
        np.testing.assert_allclose(out[12:14], want_moment, rtol=0, atol=1e-3 * scale)
        # the total force is the defect-free one at the end plus the excess
        free = kernel_call(PAPER_LEFT, d, phase)
        np.testing.assert_allclose(np.array(out[:2]) - free[:2], out[10:12], rtol=1e-12,
                                   atol=1e-9)
