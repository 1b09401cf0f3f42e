"""What `ros2 run rotor_vib_node rotor_vib_node` and `ros2 launch` rely on.

From a real `colcon build`.

ros2cli is not installable here, so this builds the repository and msg_defs with colcon (from the
registry, against the venv's ROS, which plays the role of /opt/ros/jazzy) into a temporary
workspace, and checks the install tree and the executable the way `ros2 run` finds and starts it:
``<prefix of the package>/lib/rotor_vib_node/rotor_vib_node``, after sourcing install/setup.bash.
"""

import os
import shutil
import subprocess
import sys

from conftest import REPO, VENV
import pytest
from rosutil import check_node_runs, share_files_as_ros2_launch_walks

pytestmark = [pytest.mark.packaging, pytest.mark.dds]

COLCON = str(VENV / 'bin' / 'colcon')


@pytest.fixture(scope='module')
def workspace(tmp_path_factory):
    ws = tmp_path_factory.mktemp('colcon_ws')
    src = ws / 'src' / 'rotor_vib'
    shutil.copytree(
        REPO,
        src,
        ignore=shutil.ignore_patterns(
            '.venv', 'build', 'install', 'log', '.git', 'demo_output', '__pycache__', '*.egg-info'
        ),
    )
    env = {**os.environ, 'CMAKE_PREFIX_PATH': str(VENV), 'AMENT_PREFIX_PATH': str(VENV)}
    # On a stock install this is: source /opt/ros/jazzy/setup.bash; colcon build --base-paths .
    # msg_defs
    result = subprocess.run(
        [
            COLCON,
            '--log-base',
            'log',
            'build',
            '--base-paths',
            str(src),
            str(src / 'msg_defs'),
            '--cmake-args',
            '-DBUILD_TESTING=OFF',
            f'-DPython3_EXECUTABLE={sys.executable}',
        ],
        cwd=ws,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert '2 packages finished' in result.stdout
    return ws


def sourced(ws, command):
    """``bash -c`` running ``command`` after sourcing the workspace, as a user's shell would."""
    return ['bash', '-c', f'source {ws}/install/setup.bash && {command}']


def underlay_env():
    return {**os.environ, 'AMENT_PREFIX_PATH': str(VENV)}


def test_install_layout(workspace):
    node = workspace / 'install' / 'rotor_vib_node'
    exe = node / 'lib' / 'rotor_vib_node' / 'rotor_vib_node'
    assert exe.is_file() and os.access(exe, os.X_OK)
    assert os.access(node / 'lib' / 'rotor_vib_node' / 'rotor-vib', os.X_OK)
    assert os.access(node / 'lib' / 'rotor_vib_node' / 'rotor_vib_recorder', os.X_OK)
    assert os.access(node / 'lib' / 'rotor_vib_node' / 'flight_sim_bridge', os.X_OK)
    assert (node / 'share' / 'rotor_vib_node' / 'config' / 'flights' / 'default.yaml').is_file()
    assert (
        node / 'share' / 'ament_index' / 'resource_index' / 'packages' / 'rotor_vib_node'
    ).is_file()
    share = node / 'share' / 'rotor_vib_node'
    assert (share / 'package.xml').is_file()
    assert (share / 'config' / 'rotor_vib_node.yaml').is_file()
    assert (share / 'launch' / 'rotor_vib.launch.py').is_file()
    # as ros2 launch finds it by package name (the venv's share must match this: test_packaging.py)
    assert share_files_as_ros2_launch_walks(share)['rotor_vib.launch.py'] == [
        str(share / 'launch' / 'rotor_vib.launch.py')
    ]
    msgs = workspace / 'install' / 'rotor_vib_msgs'
    assert (
        msgs / 'share' / 'ament_index' / 'resource_index' / 'rosidl_interfaces' / 'rotor_vib_msgs'
    ).is_file()
    assert (msgs / 'share' / 'rotor_vib_msgs' / 'msg' / 'BearingDisplacement.msg').is_file()


def test_ament_index_resolves_the_workspace(workspace):
    probe = (
        'import ament_index_python.packages as p, rotor_vib_msgs.msg, rotor_vib_node; '
        "print(p.get_package_prefix('rotor_vib_node')); "
        "print(p.get_package_share_directory('rotor_vib_msgs')); "
        'print(rotor_vib_msgs.msg.__file__); print(rotor_vib_node.__file__)'
    )
    result = subprocess.run(
        sourced(workspace, f'{sys.executable} -c "{probe}"'),
        env=underlay_env(),
        cwd=workspace,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == 0, result.stderr
    install = str(workspace / 'install')
    lines = result.stdout.split()
    assert lines[0] == os.path.join(install, 'rotor_vib_node')
    assert lines[1] == os.path.join(install, 'rotor_vib_msgs', 'share', 'rotor_vib_msgs')
    # the workspace's builds are imported, not the venv's
    assert all(line.startswith(install) for line in lines[2:]), lines


def test_ros2_run_contract(workspace, ros_context):
    prefix = workspace / 'install' / 'rotor_vib_node'
    exe = prefix / 'lib' / 'rotor_vib_node' / 'rotor_vib_node'
    params = prefix / 'share' / 'rotor_vib_node' / 'config' / 'rotor_vib_node.yaml'
    cmd = sourced(
        workspace, f'exec {exe} --ros-args --params-file {params} -p status_rate_hz:=5.0'
    )
    check_node_runs(
        ros_context,
        cmd,
        {'status_rate_hz': 5.0, 'output_sample_rate_hz': 25000.0, 'rotor_frame_id': 'rotor'},
        env=underlay_env(),
    )
