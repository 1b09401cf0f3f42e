"""The package layout that colcon, ament and `ros2 run` rely on.

As installed into the venv by `make setup`.
"""

import os
import subprocess

from ament_index_python.packages import get_package_prefix, get_package_share_directory
from ament_index_python.resources import get_resource
from catkin_pkg.package import parse_package
from conftest import REPO
import pytest
from rosutil import share_files_as_ros2_launch_walks

pytestmark = pytest.mark.packaging


def test_package_xml_parses_and_names_ament_python():
    pkg = parse_package(str(REPO / 'package.xml'))
    pkg.validate()
    assert pkg.name == 'rotor_vib_node'
    assert pkg.package_format == 3
    assert [e.content for e in pkg.exports if e.tagname == 'build_type'] == ['ament_python']
    assert 'rotor_vib_msgs' in {d.name for d in pkg.exec_depends}


def test_interface_package_xml_parses_and_is_rosidl_member():
    pkg = parse_package(str(REPO / 'msg_defs' / 'package.xml'))
    pkg.validate()
    assert pkg.name == 'rotor_vib_msgs'
    assert [g.name for g in pkg.member_of_groups] == ['rosidl_interface_packages']
    assert [e.content for e in pkg.exports if e.tagname == 'build_type'] == ['ament_cmake']


def test_versions_agree():
    from rotor_vib_node import __version__

    assert parse_package(str(REPO / 'package.xml')).version == __version__
    assert parse_package(str(REPO / 'msg_defs' / 'package.xml')).version == __version__


def test_ament_index_finds_node_package_and_its_share_files():
    prefix = get_package_prefix('rotor_vib_node')
    share = get_package_share_directory('rotor_vib_node')
    assert os.path.isfile(os.path.join(share, 'package.xml'))
    assert os.path.isfile(os.path.join(share, 'config', 'rotor_vib_node.yaml'))
    assert os.path.isfile(os.path.join(share, 'launch', 'rotor_vib.launch.py'))
    exe = os.path.join(prefix, 'lib', 'rotor_vib_node', 'rotor_vib_node')
    assert os.access(exe, os.X_OK), exe


def test_ros2_launch_finds_every_launch_file_by_package_name():
    """The venv's share directory is walkable as a colcon install's is, each launch file once.

    `ros2 launch rotor_vib_node rotor_vib.launch.py` looks the file up by walking the share
    directory (no linked folders).
    """
    share = get_package_share_directory('rotor_vib_node')
    found = share_files_as_ros2_launch_walks(share)
    for launch_file in sorted(p.name for p in (REPO / 'launch').glob('*.launch.py')):
        assert len(found.get(launch_file, [])) == 1, (launch_file, found.get(launch_file))
        assert os.path.samefile(found[launch_file][0], REPO / 'launch' / launch_file)
    # and the packaged configuration the launch file and the node load by path
    for config in (REPO / 'config').rglob('*.yaml'):
        installed = os.path.join(share, config.relative_to(REPO))
        assert installed in found.get(config.name, []), installed


def test_ament_index_finds_interfaces():
    content, _ = get_resource('rosidl_interfaces', 'rotor_vib_msgs')
    entries = set(content.split())
    for name in ('BearingDisplacement', 'DiskOrbit', 'RotorStatus'):
        assert f'msg/{name}.msg' in entries
    from rotor_vib_msgs.msg import BearingDisplacement, DiskOrbit, RotorStatus  # noqa: F401


def test_every_message_field_has_a_comment_with_a_unit_or_meaning():
    for path in sorted((REPO / 'msg_defs' / 'msg').glob('*.msg')):
        for number, line in enumerate(path.read_text().splitlines(), 1):
            stripped = line.strip()
            if not stripped or stripped.startswith('#'):
                continue
            assert '#' in stripped, f'{path.name}:{number}: field without a comment: {stripped}'


def test_make_setup_is_up_to_date_after_setup():
    # `make -q` exits 0 only if nothing would be rebuilt: a second `make setup` does nothing slow.
    result = subprocess.run(['make', '-q', 'setup'], cwd=REPO, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
