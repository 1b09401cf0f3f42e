"""Rotor YAML: the paper's rotor loads as documented.

Bad YAML gets an error naming file and field.
"""

import copy

from conftest import REPO
import numpy as np
import pytest
from rotor_vib_node.analysis import linear
from rotor_vib_node.errors import ConfigError
from rotor_vib_node.model.assembly import assemble, load_model
from rotor_vib_node.model.definition import load_rotor, parse_rotor
from rotor_vib_node.validation import load_yaml
from rotors import friswell_5_9_1
import yaml

PAPER = REPO / 'config' / 'gas_generator.yaml'


@pytest.fixture(scope='module')
def paper():
    return load_model(PAPER)


def test_paper_rotor_geometry(paper):
    d = paper.definition
    layers = {s.layer for s in d.sections}
    assert layers == {'disc_drum', 'tie_rod'}
    drum = [s for s in d.sections if s.layer == 'disc_drum']
    rod = [s for s in d.sections if s.layer == 'tie_rod']
    assert len(drum) == 21 and len(rod) == 15
    assert sum(s.z_end_m - s.z_start_m for s in drum) == pytest.approx(0.54294)
    # the tie rod spans disc sections 5-19, ending with section 19, its last three sections on
    # 17-19
    assert drum[4].z_start_m < rod[0].z_start_m < drum[4].z_end_m
    assert rod[-1].z_end_m == pytest.approx(drum[18].z_end_m)
    for r, s in zip(rod[-3:], drum[16:19]):
        assert (r.z_start_m, r.z_end_m) == pytest.approx((s.z_start_m, s.z_end_m))
    # diameters: journals fit the bearing races
    left, right = d.supports
    assert abs(drum[1].outer_diameter_m - left.ball_bearing.inner_race_diameter_m) < 1e-3
    assert abs(drum[19].outer_diameter_m - right.ball_bearing.inner_race_diameter_m) < 1e-3
    # every tie-rod section lies inside the bore of the disc-drum around it (0.25 mm table
    # rounding)
    for r in rod:
        for s in drum:
            if min(r.z_end_m, s.z_end_m) - max(r.z_start_m, s.z_start_m) > 0.25e-3:
                assert r.outer_diameter_m <= s.inner_diameter_m, (r, s)


def test_paper_rotor_mass_supports_and_unbalance(paper):
    d = paper.definition
    sections_kg = (
        paper.mass_kg - sum(x.mass_kg for x in d.disks) - sum(s.ring_mass_kg for s in d.supports)
    )
    assert 9.0 < sections_kg < 11.0  # "about 10 kg in steel"
    assert [s.ball_bearing.n_balls for s in d.supports] == [17, 18]
    assert [s.centering_stiffness_N_m for s in d.supports] == [(1.7e7, 1.7e7), (2.55e7, 2.55e7)]
    # paper node 6 (1-based along the disc-drum: z = 109.31 mm) is node 6 of our union grid
    assert paper.resolve(d.unbalance[0].at) == 6 == paper.disk_nodes[0]
    assert paper.z_nodes_m[6] == pytest.approx(0.10931)
    assert d.unbalance[0].magnitude_kg_m == 2e-4
    assert paper.n_dof == 4 * paper.n_nodes + 4
    assert len(paper.nonlinear_dofs) == 8


def test_paper_rotor_has_two_forward_critical_speeds_in_the_run_down_range(paper):
    speeds = linear.critical_speeds(paper, 3000.0, 45000.0)
    assert len(speeds) == 2, speeds
    assert 3000 < speeds[0] < speeds[1] < 45000


def test_finer_mesh_changes_the_paper_rotor_little(paper):
    data = load_yaml(str(PAPER))
    data['element_options'] = {'max_element_length_mm': 5.0}
    fine = assemble(parse_rotor(data, 'fine'))
    assert fine.n_nodes > 2 * paper.n_nodes
    coarse_f = [
        m.frequency_hz for m in linear.modes(paper, 20000 * linear.RAD_S_PER_RPM, n_modes=6)
    ]
    fine_f = [m.frequency_hz for m in linear.modes(fine, 20000 * linear.RAD_S_PER_RPM, n_modes=6)]
    np.testing.assert_allclose(fine_f, coarse_f, rtol=5e-3)


def error_of(data):
    with pytest.raises(ConfigError) as info:
        assemble(parse_rotor(data, 'bad.yaml'))
    return str(info.value)


@pytest.mark.parametrize(
    'edit,expected',
    [
        (
            lambda d: d['layers'][0]['sections'][3].update(outer_diameter_mm=-1),
            'layers[0].sections[3].outer_diameter_mm',
        ),
        (
            lambda d: d['layers'][0]['sections'][2].update(inner_diameter_mm=60.0),
            'must be smaller than',
        ),
        (
            lambda d: d['layers'][0]['sections'][1].update(lenght_mm=3.0),
            'layers[0].sections[1].lenght_mm: unknown entry',
        ),
        (lambda d: d['disks'][0].update(at='nowhere'), "disks[0].at: unknown station 'nowhere'"),
        (lambda d: d['disks'][0].update(at=99), 'disks[0].at: node 99 does not exist'),
        (lambda d: d['disks'][0].update(at={'z_mm': 5000.0}), 'is not on any shaft section'),
        (
            lambda d: d['linear_bearings'][0].update(kxx_N_m='stiff'),
            'linear_bearings[0].kxx_N_m: expected a number',
        ),
        (lambda d: d.pop('name'), 'name: missing (required)'),
        (
            lambda d: d['layers'][0].update(material='unobtainium'),
            "unknown material 'unobtainium'",
        ),
        (lambda d: d.update(layers=[]), 'layers: must not be empty'),
        (lambda d: d.update(linear_bearings=[]), 'at least one support or linear bearing'),
        (
            lambda d: d.update(damping={'rayleigh': {'modes': [1, 1], 'ratios': [0.02, 0.02]}}),
            'the two modes must differ',
        ),
        (
            lambda d: d.update(damping={'rayleigh': {'modes': [1, 99], 'ratios': [0.02, 0.02]}}),
            'distinct non-zero modes',
        ),
        (lambda d: d['disks'][1].update(name='d1'), "duplicate name 'd1'"),
    ],
)
def test_bad_rotor_yaml_names_file_and_field(edit, expected):
    data = copy.deepcopy(friswell_5_9_1())
    edit(data)
    message = error_of(data)
    assert message.startswith('bad.yaml: ')
    assert expected in message


def test_file_errors(tmp_path):
    with pytest.raises(ConfigError, match='no such file'):
        load_rotor(tmp_path / 'missing.yaml')
    bad = tmp_path / 'broken.yaml'
    bad.write_text('name: x\nlayers: [\n')
    with pytest.raises(ConfigError, match=r'broken.yaml: not valid YAML at line'):
        load_rotor(bad)
    bad.write_text('- just\n- a list\n')
    with pytest.raises(ConfigError, match='expected a mapping'):
        load_rotor(bad)


def test_yaml_exponents_without_dot_are_numbers(tmp_path):
    path = tmp_path / 'r.yaml'
    data = friswell_5_9_1()
    text = yaml.safe_dump(data).replace('1000000.0', '1e6')
    assert '1e6' in text
    path.write_text(text)
    assert load_rotor(path).linear_bearings[0].kxx_N_m == 1e6


def test_grid_merge_keeps_stations_and_removes_slivers(paper):
    lengths = np.diff(paper.z_nodes_m)
    assert lengths.min() > 1e-3  # no 0.2 mm slivers from the tables' rounding
    for z in paper.definition.stations.values():
        assert np.min(np.abs(paper.z_nodes_m - z)) < 1e-12  # stations are kept exactly
    data = load_yaml(str(PAPER))
    data['element_options'] = {}
    exact = assemble(parse_rotor(data, 'unmerged'))
    assert exact.n_nodes == paper.n_nodes + 7
    assert exact.mass_kg == pytest.approx(paper.mass_kg, rel=1e-3)
