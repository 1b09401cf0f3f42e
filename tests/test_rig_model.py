"""What a ground-fixed machine needs (issue 28): housed bearings, static loads, gravity.

A housed bearing is the support's ring slot holding the housing (its mass, mount, damping); a
casing accelerometer's sibling sits on it. Static loads and a machine's weight are a constant load
vector; against the static solution ``K q = F`` (linear bearings: exact) every engine settles to
it, and the compiled engines agree with the reference solver on a housed rig under gravity.
"""

import math
import sys

from conftest import REPO
import numpy as np
import pytest
from rotor_vib_node.errors import ConfigError
from rotor_vib_node.model.assembly import assemble
from rotor_vib_node.model.definition import parse_rotor
from rotor_vib_node.sensors import parse_sensors
from rotor_vib_node.sensors.accelerometer import housing_dofs
from rotor_vib_node.solver.engines import make_stepper
from rotor_vib_node.solver.newmark import Inputs, SolverSettings

sys.path.insert(0, str(REPO / 'tests'))
from rotors import friswell_5_9_1, small_nonlinear  # noqa: E402

RPM = math.pi / 30
HOUSING = {'mass_kg': 0.8, 'stiffness_N_m': [4e8, 5e8], 'damping_N_s_m': 900.0}


def housed_rig() -> dict:
    """Return the small rotor on two deep-groove bearings in housings (no damper ring, no SFD)."""
    data = small_nonlinear()
    for s in data['supports']:
        for key in ('ring_mass_kg', 'centering_stiffness_N_m', 'damping_N_s_m',
                    'squeeze_film_damper'):
            s.pop(key)
        s['housing'] = dict(HOUSING)
    return data


def test_a_housed_bearing_is_the_ring_slot_holding_the_housing():
    housed = parse_rotor(housed_rig(), 'housed')
    ring = small_nonlinear()
    for s in ring['supports']:
        s.pop('squeeze_film_damper')
        s.update(ring_mass_kg=0.8, centering_stiffness_N_m=[4e8, 5e8], damping_N_s_m=900.0)
    ringed = parse_rotor(ring, 'ring')
    assert all(s.housed for s in housed.supports) and not any(s.housed for s in ringed.supports)
    a, b = assemble(housed), assemble(ringed)
    for name in ('M', 'K', 'C_support', 'K_bearing', 'C_rayleigh'):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    # an accelerometer sits on the housing; without housing or flexible casing it has nothing
    assert housing_dofs(a, 0) == (a.ring_dof(0, 0), a.ring_dof(0, 1))
    assert housing_dofs(b, 0) is None
    acc = {'type': 'accelerometer', 'name': 'acc', 'support': 'left', 'angle_deg': 90}
    s = parse_sensors({'rate_hz': 25600.0, 'channels': [acc]}, 's', a)
    assert s.acceleration_dofs(a) == [a.ring_dof(0, 0), a.ring_dof(0, 1)]
    with pytest.raises(ConfigError, match='no housing'):
        parse_sensors({'rate_hz': 25600.0, 'channels': [acc]}, 's', b)


@pytest.mark.parametrize('change,message', [
    (lambda s: s.update(ring_mass_kg=0.1), 'ring_mass_kg: a housed support has no damper ring'),
    (lambda s: s.update(squeeze_film_damper=small_nonlinear()['supports'][0][
        'squeeze_film_damper']), 'squeeze_film_damper: a squeeze-film damper needs a damper ring'),
    (lambda s: s['housing'].pop('mass_kg'), 'housing.mass_kg: missing'),
    (lambda s: s['housing'].update(colour='red'), 'colour'),
])
def test_a_bad_housing_is_refused_naming_the_field(change, message):
    data = housed_rig()
    change(data['supports'][0])
    with pytest.raises(ConfigError, match=message):
        parse_rotor(data, 'rig')


@pytest.mark.parametrize('extra,message', [
    ({'static_loads': [{'at': 'n2', 'force_N': [1.0]}]}, 'static_loads'),
    ({'static_loads': [{'at': 'nowhere', 'force_N': [1.0, 0.0]}]}, 'nowhere'),
    ({'gravity_m_s2': 9.81}, 'gravity_m_s2'),
])
def test_bad_static_loads_and_gravity_are_refused(extra, message):
    data = housed_rig()
    data.update(extra)
    with pytest.raises(ConfigError, match=message):
        assemble(parse_rotor(data, 'rig')).static_force()


def test_static_loads_and_gravity_settle_to_the_static_solution():
    """Friswell 5.9.1 on its linear bearings, heavily damped: q -> K^-1 F in every engine.

    F: the machine's weight (its sum is -m g, m the model's mass) and 100 N at the middle.
    """
    data = friswell_5_9_1()
    data.update(gravity_m_s2=[0.0, -9.81], static_loads=[{'at': 'n3', 'force_N': [100.0, 0.0]}],
                damping={'rayleigh': {'modes': [1, 2], 'ratios': [0.3, 0.3]}})
    model = assemble(parse_rotor(data, 'static'))
    F = model.static_force()
    n = model.n_dof
    assert F[1:4 * model.n_nodes:4].sum() == pytest.approx(-9.81 * model.mass_kg, rel=1e-12)
    assert F[0:4 * model.n_nodes:4].sum() == pytest.approx(100.0, rel=1e-12)
    q_static = np.linalg.solve(model.K_linear, F)
    for engine in ('reference', 'full', 'reduced'):
        e = make_stepper(engine, model, 2e-4, output_index=np.arange(n))
        st = e.initial_state(Inputs(10.0))
        for _ in range(10):
            out = e.advance(st, 500, lambda t: Inputs(10.0))
        np.testing.assert_allclose(out[-1][:n], q_static, rtol=0,
                                   atol=1e-6 * np.abs(q_static).max(), err_msg=engine)
    # without gravity_m_s2 and static loads (the aero rotor): nothing
    assert not assemble(parse_rotor(friswell_5_9_1(), 'plain')).static_force().any()


def test_the_compiled_engines_agree_with_the_reference_on_a_housed_rig_under_gravity():
    data = housed_rig()
    data.update(gravity_m_s2=[0.0, -9.81], static_loads=[{'at': 'n2', 'force_N': [0.0, -50.0]}])
    model = assemble(parse_rotor(data, 'rig'))
    w, h = 1797 * RPM, 1e-5
    idx = np.r_[model.node_dof(0, 1), model.ring_dof(0, 1), model.n_dof + model.ring_dof(0, 1)]
    runs = {}
    for engine in ('reference', 'full'):
        e = make_stepper(engine, model, h, output_index=idx,
                         settings=SolverSettings(rtol=1e-10, qtol=1e-10))
        st = e.initial_state(Inputs(w))
        runs[engine] = np.concatenate([e.advance(st, 200, lambda t: Inputs(w)) for _ in range(10)])
    ref, fast = runs['reference'], runs['full']
    assert ref[-1, 0] < -1e-6  # the journal sits below its centre: weight and load, clearance
    for k in range(ref.shape[1]):  # journal y, housing y, housing y acceleration
        np.testing.assert_allclose(fast[:, k], ref[:, k], rtol=0,
                                   atol=1e-6 * np.abs(ref[:, k]).max())


def test_a_negative_clearance_is_a_preload_with_every_ball_in_contact():
    """At the centre a preloaded bearing is stiff in every direction; one with clearance is not."""
    from rotor_vib_node.model.supports.ball_bearing import hertz_force

    cb = 8e9  # N/m^1.5
    fx, fy, k = hertz_force(0.0, 0.0, 0.1, 9, -5e-6, cb)
    assert abs(fx) < 1e-9 * cb * 5e-6 ** 1.5 and abs(fy) < 1e-9 * cb * 5e-6 ** 1.5
    # isotropic: 9 balls at 5 um each, 1.5 Cb sqrt(5e-6) sum cos^2 = 1.5 Cb sqrt(5e-6) 9 / 2
    expected = 1.5 * cb * math.sqrt(5e-6) * 4.5
    np.testing.assert_allclose(-k, np.eye(2) * expected, rtol=0, atol=1e-9 * expected)
    assert not hertz_force(0.0, 0.0, 0.1, 9, 5e-6, cb)[2].any()
    data = housed_rig()
    data['supports'][0]['ball_bearing']['radial_clearance_mm'] = -0.005
    assert parse_rotor(data, 'rig').supports[0].ball_bearing.radial_clearance_m == -5e-6
    data['supports'][0]['ball_bearing']['radial_clearance_mm'] = -1.0
    with pytest.raises(ConfigError, match='radial_clearance_mm'):
        parse_rotor(data, 'rig')


def test_a_housing_mount_s_principal_axes_set_its_modes_directions():
    """Rotated by 30 deg: K's ring block is R diag(kx, ky) R^T; at 0 it is the plain one."""
    data = housed_rig()
    data['supports'][0]['housing'].update(principal_axis_deg=30.0, damping_N_s_m=900.0)
    model = assemble(parse_rotor(data, 'rig'))
    plain = assemble(parse_rotor(housed_rig(), 'rig'))
    r = [model.ring_dof(0, 0), model.ring_dof(0, 1)]
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    rot = np.array([[c, -s], [s, c]])
    mount = rot @ np.diag([4e8, 5e8]) @ rot.T
    np.testing.assert_allclose(model.K[np.ix_(r, r)] - plain.K[np.ix_(r, r)],
                               mount - np.diag([4e8, 5e8]), rtol=0, atol=1e-6)
    # the other support, without the angle, is unchanged
    r1 = [model.ring_dof(1, 0), model.ring_dof(1, 1)]
    np.testing.assert_array_equal(model.K[np.ix_(r1, r1)], plain.K[np.ix_(r1, r1)])
    data['supports'][0]['housing']['damping_N_s_m'] = [900.0, 1000.0]
    with pytest.raises(ConfigError, match='damping_N_s_m: with principal_axis_deg'):
        parse_rotor(data, 'rig')
