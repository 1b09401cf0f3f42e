"""The live view: rotor_vib_foxglove against Foxglove's own client library, over real DDS.

A running node (flexible casings, the packaged 25.6 kHz sensor set) and ``rotor_vib_foxglove``;
the client is ``tools/foxglove_client/probe.js`` on ``@foxglove/ws-protocol`` (offering both
subprotocols, as the known mismatch of SDK 0.30 and ws-protocol 0.8 needs), decoding every message
with ``@foxglove/rosmsg2-serialization`` from the advertised schema, as the app does. Read-only by
default (no service, parameters refused: the node's faults unchanged), writes only with
``allow_writes`` (set_faults and parameters through the node's own checks); bound to 127.0.0.1
unless told otherwise, and then it says so.
"""

import json
import re
import shutil
import subprocess
import time

from conftest import REPO
import pytest
from rosutil import node_command, spin_until, start_process, stop_process, write_params
from rotor_vib_node.ros.foxglove_live import check_host

pytestmark = pytest.mark.dds

CLIENT = REPO / 'tools' / 'foxglove_client'
SENSORS = REPO / 'config' / 'scenarios' / 'sensors' / 'casing_25k6.yaml'
NODE_TOPICS = ['/rotor/bearing_displacement', '/rotor/disk_orbit', '/rotor/status',
               '/rotor/fault_state', '/rotor/sensors', '/rotor/sensor_config', '/diagnostics']
CHANNELS = {'acc_left_y': True, 'acc_right_y': True, 'prox_left_x': True, 'prox_left_y': True,
            'prox_right_x': True, 'prox_right_y': True, 'keyphasor': False, 'speed': False}
DISKS = ['disk1', 'disk2', 'impeller_front', 'impeller_rear', 'turbine1', 'turbine2']
EXPECTED = NODE_TOPICS + [f'/rotor/view/sensor/{c}' for c in CHANNELS] + [
    f'/rotor/view/spectrum/{c}' for c, spectrum in CHANNELS.items() if spectrum] + [
    f'/rotor/view/orbit/{d}' for d in DISKS]
SPALL = '[{type: outer_race_spall, location: left, width_mm: 1.0, depth_mm: 0.02}]'


def test_a_server_beyond_this_machine_is_said_so():
    assert check_host('127.0.0.1') is None and check_host('localhost') is None
    assert 'every machine that reaches this address can connect' in check_host('0.0.0.0')


@pytest.fixture(scope='module')
def node(tmp_path_factory):
    if not (CLIENT / 'node_modules' / '@foxglove' / 'ws-protocol').is_dir():
        pytest.fail('Foxglove client libraries missing: run make setup (npm ci in '
                    f'{CLIENT.relative_to(REPO)})')
    params = write_params(tmp_path_factory.mktemp('fox'), sensors_file=str(SENSORS),
                          casing_model='flexible', output_sample_rate_hz=5120.0,
                          initial_speed_rpm=20000.0)
    proc = start_process(node_command(params))
    yield proc
    code, _, err = stop_process(proc)
    assert code == 0 and 'Traceback' not in err, err[-3000:]


def start_foxglove(tmp_path, *params):
    """Start rotor_vib_foxglove on a free port; return (process, log file, ws URL)."""
    from rotor_vib_node.packaged import executable

    log = tmp_path / 'foxglove.log'
    cmd = [executable('rotor_vib_foxglove'), '--ros-args', '-p', 'port:=0']
    for p in params:
        cmd += ['-p', p]
    with open(log, 'w') as handle:
        proc = subprocess.Popen(cmd, stdout=handle, stderr=subprocess.STDOUT, text=True,
                                start_new_session=True)
    deadline = time.monotonic() + 60.0
    while time.monotonic() < deadline and proc.poll() is None:
        m = re.search(r'ws://([\w.:]+):(\d+) ', log.read_text())
        if m:
            return proc, log, f'ws://127.0.0.1:{m.group(2)}'
        time.sleep(0.1)
    raise AssertionError(f'rotor_vib_foxglove did not say where it serves: {log.read_text()}')


def probe(url: str, seconds: float, **actions) -> dict:
    """Run the Foxglove client for at most ``seconds``; return what it saw."""
    node_bin = shutil.which('node')
    assert node_bin, 'Node.js is needed (make setup says how)'
    r = subprocess.run([node_bin, str(CLIENT / 'probe.js'), url, str(seconds),
                        json.dumps({'expect': EXPECTED, **actions})],
                       capture_output=True, text=True, timeout=seconds + 30, cwd=CLIENT)
    assert r.returncode == 0, r.stderr[-3000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


def stop(proc, log) -> str:
    code, _, _ = stop_process(proc)
    text = log.read_text()
    assert code == 0 and 'Traceback' not in text, text[-3000:]
    assert 'Callback failed' not in text, text[-3000:]  # the SDK's report of a listener error
    return text


def check_every_channel(seen: dict) -> None:
    channels = seen['channels']
    missing = [t for t in EXPECTED if t not in channels]
    assert not missing, (missing, sorted(channels))
    assert seen['closed'] is None, seen['closed']  # the server did not drop the client
    silent = {t: ch for t, ch in channels.items() if ch['error'] is not None or ch['count'] == 0}
    report = {t: {k: ch[k] for k in ('count', 'received', 'error', 'advertised', 'channelId')}
              for t, ch in silent.items()}
    assert not silent, (report, seen.get('unadvertised'), seen['errors'], seen['status'])
    for topic, ch in channels.items():
        assert (ch['encoding'], ch['schemaEncoding']) == ('cdr', 'ros2msg'), (topic, ch)
    assert channels['/rotor/view/spectrum/acc_left_y']['fields'] == [
        'header', 'name', 'unit', 'window_s', 'frequency', 'amplitude']
    assert channels['/rotor/view/orbit/disk1']['fields'] == ['header', 'name', 'sample_period',
                                                             'x', 'y']
    assert channels['/rotor/status']['spool_speed_rpm'] == pytest.approx(20000.0, rel=0.01)


def faults_of_the_node(ros_context) -> list[str]:
    """Return the fault names in the node's latched ground truth (rotor/fault_state)."""
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from rotor_vib_msgs.msg import FaultState

    node = Node('fault_probe', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    got = []
    qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
    node.create_subscription(FaultState, 'rotor/fault_state', got.append, qos)
    try:
        assert spin_until(executor, lambda: bool(got), 30.0)
        return [f.name for f in got[-1].faults]
    finally:
        executor.shutdown()
        node.destroy_node()


def test_read_only_by_default_and_every_channel_live(node, tmp_path, ros_context):
    proc, log, url = start_foxglove(tmp_path)
    try:
        seen = probe(url, 90.0, get_parameters=['stale_timeout_s'],
                     set_parameters=[{'name': 'stale_timeout_s', 'value': 2.0}])
    finally:
        text = stop(proc, log)
    assert 'read-only' in text and 'every machine' not in text
    assert seen['subprotocol'] == 'foxglove.sdk.v1'
    check_every_channel(seen)
    caps = seen['serverInfo']['capabilities']
    assert 'services' not in caps and 'parameters' not in caps and 'clientPublish' not in caps
    assert seen['services'] == [] and seen['call'] is None
    assert seen['parameters'] == {} and seen['setParameters'] is None
    assert any('parameters' in s for s in seen['status']), seen['status']
    assert faults_of_the_node(ros_context) == []


def test_writes_only_when_allowed_and_through_the_nodes_checks(node, tmp_path, ros_context):
    proc, log, url = start_foxglove(tmp_path, 'allow_writes:=true', 'host:=0.0.0.0')
    try:
        seen = probe(url, 90.0, call={'service': '/rotor_vib_node/set_faults',
                                      'request': {'mode': 'replace', 'faults_yaml': SPALL}},
                     get_parameters=['stale_timeout_s'],
                     set_parameters=[{'name': 'stale_timeout_s', 'value': -1.0}])
        faults = faults_of_the_node(ros_context)
        cleared = probe(url, 60.0, call={'service': '/rotor_vib_node/set_faults',
                                         'request': {'mode': 'clear'}})
    finally:
        text = stop(proc, log)
    assert 'every machine that reaches this address can connect' in text
    check_every_channel(seen)
    assert {'services', 'parameters'} <= set(seen['serverInfo']['capabilities'])
    assert seen['services'] == ['/rotor_vib_node/set_faults']
    assert seen['call'] == {'ok': True, 'response': {'success': True,
                                                     'message': 'replace: 1 fault(s) set',
                                                     'faults': ['outer_race_spall@left']}}
    assert faults == ['outer_race_spall@left']
    assert cleared['call']['response']['success'] and cleared['call']['response']['faults'] == []
    # a value the node refuses is not set: the answer is the node's value
    value = seen['parameters']['stale_timeout_s']
    assert value > 0
    assert seen['setParameters'] == [{'name': 'stale_timeout_s', 'type': 'float64',
                                      'value': value}]
    assert 'stale_timeout_s' in text  # the refusal logged with the node's reason
