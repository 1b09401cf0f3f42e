"""launch/rotor_vib.launch.py parses and starts what exists.

`launch` and `launch_ros` are not installable here, so the file is executed against minimal
stand-ins that record what it asks for; the test then checks that contract against the package: the
package and executable names resolve to a console script of setup.py, and the default parameter
file is the packaged one.
"""

import ast
import importlib.util
import os
import sys
import types

from conftest import REPO
import pytest

pytestmark = pytest.mark.packaging

LAUNCH_FILE = REPO / 'launch' / 'rotor_vib.launch.py'


class Recorded:
    """Stands in for a launch action class and records what it was given."""

    def __init__(self, *args, **kwargs):
        self.args, self.kwargs = args, kwargs


def stand_in_modules():
    launch = types.ModuleType('launch')
    launch.LaunchDescription = type('LaunchDescription', (Recorded,), {})
    actions = types.ModuleType('launch.actions')
    actions.DeclareLaunchArgument = type('DeclareLaunchArgument', (Recorded,), {})
    substitutions = types.ModuleType('launch.substitutions')
    substitutions.LaunchConfiguration = type('LaunchConfiguration', (Recorded,), {})
    substitutions.PythonExpression = type('PythonExpression', (Recorded,), {})
    conditions = types.ModuleType('launch.conditions')
    conditions.IfCondition = type('IfCondition', (Recorded,), {})
    launch_ros = types.ModuleType('launch_ros')
    ros_actions = types.ModuleType('launch_ros.actions')
    ros_actions.Node = type('Node', (Recorded,), {})
    return {
        'launch': launch,
        'launch.actions': actions,
        'launch.substitutions': substitutions,
        'launch.conditions': conditions,
        'launch_ros': launch_ros,
        'launch_ros.actions': ros_actions,
    }


@pytest.fixture
def description(monkeypatch):
    for name, module in stand_in_modules().items():
        monkeypatch.setitem(sys.modules, name, module)
    spec = importlib.util.spec_from_file_location('rotor_vib_launch', LAUNCH_FILE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.generate_launch_description()


def console_scripts():
    tree = ast.parse((REPO / 'setup.py').read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and ' = ' in node.value:
            yield node.value.split(' = ')[0].strip()


def test_launch_file_starts_the_packaged_node(description):
    entities = description.args[0]
    nodes = [e for e in entities if type(e).__name__ == 'Node']
    assert [n.kwargs['executable'] for n in nodes] == [
        'rotor_vib_node',
        'rotor_vib_recorder',
        'flight_sim_bridge',
        'rotor_vib_foxglove',
    ]
    for n in nodes:
        assert n.kwargs['package'] == 'rotor_vib_node'
        assert n.kwargs['executable'] in set(console_scripts())
    assert 'condition' not in nodes[0].kwargs
    assert [type(n.kwargs['condition']).__name__ for n in nodes[1:]] == ['IfCondition'] * 3
    assert [n.kwargs['condition'].args[0].args[0] for n in nodes[1:]] == [
        'record', 'flight', 'foxglove']
    arguments = {
        e.args[0]: e.kwargs for e in entities if type(e).__name__ == 'DeclareLaunchArgument'
    }
    default_params = arguments['params_file']['default_value']
    assert os.path.isfile(default_params) and default_params.endswith('config/rotor_vib_node.yaml')
    assert arguments['use_sim_time']['default_value'] in ('true', 'false')
    assert arguments['record']['default_value'] == 'false'
    assert arguments['flight']['default_value'] == 'false'
    # the live view is off, local and read-only unless asked for
    assert arguments['foxglove']['default_value'] == 'false'
    assert arguments['foxglove_host']['default_value'] == '127.0.0.1'
    assert arguments['foxglove_allow_writes']['default_value'] == 'false'
    fox = nodes[3].kwargs['parameters'][0]
    assert set(fox) == {'host', 'port', 'allow_writes', 'use_sim_time'}
    script = arguments['flight_script']['default_value']
    assert os.path.isfile(script) and script.endswith('config/flights/default.yaml')
    from rotor_vib_node.flight.script import load_flight_script

    load_flight_script(script)  # the default the launch file passes is a valid flight script
    # the bridge's launch parameters are parameters it declares
    from rotor_vib_node.ros.bridge import BRIDGE_DEFAULTS

    assert set(nodes[2].kwargs['parameters'][0]) <= set(BRIDGE_DEFAULTS)
    # it waits for a node that compiles its kernels on its first start (140 s here), as the
    # demo's flight_session does (its bridge's own default, 10 s, flew past such a node)
    assert nodes[2].kwargs['parameters'][0]['wait_timeout_s'] >= 600.0
    float(arguments['real_time_factor']['default_value'])
    # the bridge waits for the node, and for the recorder too when recording: evaluate the
    # expression the way launch does, with the record argument substituted
    expr = nodes[2].kwargs['parameters'][0]['wait_for_subscribers'].args[0]
    for record, wanted in (('true', 2), ('false', 1), ('True', 2)):
        text = ''.join(
            record if type(part).__name__ == 'LaunchConfiguration' else part for part in expr
        )
        assert eval(text) == wanted  # noqa: S307 - PythonExpression evaluates exactly this
