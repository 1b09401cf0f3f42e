"""Maneuver loads: frame mapping, signs, derived terms against point-mass physics."""

from conftest import REPO
import numpy as np
import pytest
from rotor_vib_node.model.assembly import load_model
from rotor_vib_node.model.maneuver import (
    body_to_rotor,
    ManeuverLoads,
    ManeuverState,
    rigid_field,
    rotor_to_body,
)


@pytest.fixture(scope='module')
def paper():
    return load_model(REPO / 'config' / 'gas_generator.yaml')


def total_force(model, F):
    fx = F[0: 4 * model.n_nodes: 4].sum() + sum(F[model.ring_dof(k, 0)] for k in range(2))
    fy = F[1: 4 * model.n_nodes: 4].sum() + sum(F[model.ring_dof(k, 1)] for k in range(2))
    return fx, fy


def test_frame_mapping_rep103_to_rotor():
    # body x (forward) is the spin axis z; body y (left) is rotor x; body z (up) is rotor y
    assert list(body_to_rotor([1, 0, 0])) == [0, 0, 1]
    assert list(body_to_rotor([0, 1, 0])) == [1, 0, 0]
    assert list(body_to_rotor([0, 0, 1])) == [0, 1, 0]
    # right-handed: rotor x cross y = z
    assert list(np.cross(body_to_rotor([0, 1, 0]), body_to_rotor([0, 0, 1]))) == list(
        body_to_rotor([1, 0, 0])
    )
    v = np.array([3.0, -2.0, 5.0])
    assert list(rotor_to_body(body_to_rotor(v))) == list(v)


def test_pull_up_loads_the_rotor_toward_the_floor(paper):
    """REP-103 pull-up: q < 0 (nose up) at 50 m/s.

    The body accelerates up at |q| V, the rotor is pushed down (-y in the rotor frame) with its
    whole mass times that acceleration.
    """
    loads = ManeuverLoads(paper)
    q, V = -1.0, 50.0
    state = ManeuverState.from_body(omega_body=[0, q, 0], velocity_body=[V, 0, 0])
    fx, fy = total_force(paper, loads.force(state, 0.0))
    assert fy == pytest.approx(-paper.mass_kg * abs(q) * V, rel=1e-9)
    assert fx == pytest.approx(0.0, abs=1e-9)


def test_yaw_right_loads_the_rotor_to_the_left(paper):
    """Yaw to the right (r < 0 about z up) at V.

    The body accelerates to the right (-y_body); the rotor is pushed left, +x in the rotor frame.
    """
    loads = ManeuverLoads(paper)
    state = ManeuverState.from_body(omega_body=[0, 0, -2.0], velocity_body=[50.0, 0, 0])
    fx, fy = total_force(paper, loads.force(state, 0.0))
    assert fx == pytest.approx(paper.mass_kg * 2.0 * 50.0, rel=1e-9) and fy == pytest.approx(
        0.0, abs=1e-9
    )


def test_roll_about_the_spin_axis_gives_no_translational_load(paper):
    loads = ManeuverLoads(paper)
    state = ManeuverState.from_body(omega_body=[3.0, 0, 0], velocity_body=[50.0, 0, 0])
    fx, fy = total_force(paper, loads.force(state, 4000.0))
    assert (fx, fy) == pytest.approx((0.0, 0.0), abs=1e-9)
    C_B, K_B = loads.matrices(state)
    assert np.abs(C_B).max() > 0  # Coriolis and centripetal terms remain
    qd = np.random.default_rng(0).normal(size=paper.n_dof)
    assert qd @ C_B @ qd == pytest.approx(
        0.0, abs=1e-9 * np.abs(C_B).max()
    )  # Coriolis does no work


def test_centripetal_load_of_an_offset_engine(paper):
    """Engine 2 m above the centre of a steady yaw rotation.

    The load is m w^2 r outward (up), no Coriolis force at rest.
    """
    w = 1.5
    loads = ManeuverLoads(paper, origin_offset_m=body_to_rotor([0, 0, 2.0]))
    state = ManeuverState.from_body(
        omega_body=[3.0 * 0, w, 0], velocity_body=[0, 0, 0]
    )  # pitch axis
    fx, fy = total_force(paper, loads.force(state, 0.0))
    assert fy == pytest.approx(paper.mass_kg * w**2 * 2.0, rel=1e-9)


def test_coriolis_matrix_matches_eq_5_for_a_lumped_mass(paper):
    loads = ManeuverLoads(paper)
    wz = 2.0
    C_B, _ = loads.matrices(ManeuverState(omega_rad_s=np.array([0, 0, wz])))
    # a uniform lateral velocity field (all nodes and rings move at vx): force per unit = 2 m wz in
    # y
    v = rigid_field(paper, np.array([1.0, 0.0]), np.zeros(2))
    _, fy = total_force(paper, C_B @ v)
    assert fy == pytest.approx(2 * paper.mass_kg * wz, rel=1e-9)
    paper_loads = ManeuverLoads(paper, 'paper')
    C_paper, _ = paper_loads.matrices(ManeuverState(omega_rad_s=np.array([0, 0, wz])))
    assert total_force(paper, C_paper @ v)[1] == pytest.approx(fy, rel=1e-9)


def test_gyroscopic_moment_of_a_pitching_spinning_disk(paper):
    """Pitch rate omega_x turns the spin vector Jp Omega e_z.

    The bearings must supply omega x H; the load on the rotor is -omega x H = +Jp Omega omega_x
    about y (summed over the whole rotor: disks and shaft).
    """
    loads = ManeuverLoads(paper)
    omega, wx = 4000.0, 0.5
    state = ManeuverState(omega_rad_s=np.array([wx, 0, 0]))
    F = loads.force(state, omega) + paper.M @ rigid_field(paper, *loads_accel(state))
    # the moment about y of the load (moments of nodal forces about z = 0 plus nodal couples)
    z = paper.z_nodes_m
    my = (
        F[3: 4 * paper.n_nodes: 4].sum()
        + (z * F[0: 4 * paper.n_nodes: 4]).sum()
        + sum(z[paper.support_nodes[k]] * F[paper.ring_dof(k, 0)] for k in range(2))
    )
    u = rigid_field(paper, np.zeros(2), np.array([1.0, 0.0]))  # unit theta_y tilt
    jp_total = -(rigid_field(paper, np.zeros(2), np.array([0.0, -1.0])) @ paper.G @ u) * -1
    assert my == pytest.approx(jp_total * omega * wx, rel=1e-9)
    # independent: polar inertia of the disks plus that of every shaft section, rho pi (Do^4 -
    # Di^4) L / 32
    sections = sum(
        s.material.rho_kg_m3
        * np.pi
        * (s.outer_diameter_m**4 - s.inner_diameter_m**4)
        * (s.z_end_m - s.z_start_m)
        / 32
        for s in paper.definition.sections
    )
    assert jp_total == pytest.approx(
        sum(d.Jp_kg_m2 for d in paper.definition.disks) + sections, rel=2e-3
    )


def loads_accel(state):
    """Return the translational part that force() includes for a pure rotation.

    To isolate the gyroscopic moment.
    """
    w = state.omega_rad_s
    ez = np.array([0.0, 0.0, 1.0])
    slope = np.cross(w, np.cross(w, ez))
    return np.zeros(2), slope[:2]


G0 = 9.80665


def test_level_flight_specific_force_is_the_static_sag_of_1g(paper):
    """An accelerometer at the CG reads +1 g up in straight and level flight.

    The load is exactly the gravity load (the whole mass times g, downward), as with the
    twist-derived model's gravity term.
    """
    loads = ManeuverLoads(paper)
    measured = loads.force(
        ManeuverState.from_specific_force([0, 0, 0], [0, 0, 0], [0, 0, G0]), 30000.0
    )
    gravity = loads.force(
        ManeuverState.from_body([0, 0, 0], [200.0, 0, 0], gravity_body=[0, 0, -G0]), 30000.0
    )
    np.testing.assert_allclose(measured, gravity, rtol=1e-12, atol=1e-12)
    fx, fy = total_force(paper, measured)
    assert fy == pytest.approx(-paper.mass_kg * G0, rel=1e-12) and fx == pytest.approx(
        0.0, abs=1e-9
    )


def test_steady_4g_pull_up_is_4g_of_sag_plus_the_gyroscopic_moment(paper):
    """A steady pull-up at the bottom of a loop: n = 1 + q V / g = 4.

    The measured specific force (4 g up) and body rate give 4 g of sag plus the gyroscopic moment
    of the spinning rotor, the same load as the twist-derived model with V, q and gravity, and the
    same as 4 g uniform plus -Omega G u_tilt.
    """
    loads = ManeuverLoads(paper)
    V = 200.0
    q = -3.0 * G0 / V  # REP-103: nose up is q < 0
    speed = 4000.0
    measured = loads.force(
        ManeuverState.from_specific_force([0, q, 0], [0, 0, 0], [0, 0, 4 * G0]), speed
    )
    derived = loads.force(
        ManeuverState.from_body([0, q, 0], [V, 0, 0], gravity_body=[0, 0, -G0]), speed
    )
    np.testing.assert_allclose(measured, derived, rtol=1e-9, atol=1e-9 * np.abs(derived).max())
    uniform = -(paper.M @ rigid_field(paper, np.array([0.0, 4 * G0]), np.zeros(2)))
    gyro = -speed * body_to_rotor([0, q, 0])[0] * loads.G_tilt_x  # omega_x (rotor) = body q
    np.testing.assert_allclose(
        measured, uniform + gyro, rtol=1e-9, atol=1e-9 * np.abs(measured).max()
    )
    fx, fy = total_force(paper, measured)  # G carries no net force
    assert fy == pytest.approx(-4 * G0 * paper.mass_kg, rel=1e-9)


def test_angular_acceleration_of_an_offset_engine_against_a_point_mass(paper):
    """An engine 3 m behind and 0.4 m above the CG, the aircraft starting a roll.

    Pitch and yaw (omega = 0, omega' != 0): the resultant load on the rotor is that of its whole
    mass at its centre of mass, -m (omega' x r_cm), with r_cm the centre of mass in the CG frame
    (an independent calculation: Newton's law for a point mass, with the centre of mass from the
    mass matrix).
    """
    r0_body = np.array([-3.0, 0.0, 0.4])
    loads = ManeuverLoads(paper, origin_offset_m=body_to_rotor(r0_body))
    alpha_body = np.array([2.0, -0.7, 0.5])
    F = loads.force(ManeuverState.from_specific_force([0, 0, 0], alpha_body, [0, 0, 0]), 0.0)
    ux = rigid_field(paper, np.array([1.0, 0.0]), np.zeros(2))
    zx = rigid_field(paper, np.zeros(2), np.array([1.0, 0.0]))  # x = z: the first moment along z
    m = paper.mass_kg
    z_cm = float(ux @ paper.M @ zx) / m
    r_cm = body_to_rotor(r0_body) + np.array([0.0, 0.0, z_cm])
    expected = -m * np.cross(body_to_rotor(alpha_body), r_cm)
    fx, fy = total_force(paper, F)
    assert fx == pytest.approx(expected[0], rel=1e-9) and fy == pytest.approx(
        expected[1], rel=1e-9
    )
    assert abs(expected[0]) > 10 and abs(expected[1]) > 10  # the case is not trivial
