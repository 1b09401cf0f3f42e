"""Faults in the running node over DDS: start-up parameters, ~/set_faults, rotor/fault_state."""

import subprocess

import pytest
from rosutil import (
    node_command,
    package_executable,
    spin_until,
    start_process,
    stop_process,
    wait_for_node,
    write_params,
)

pytestmark = pytest.mark.dds

FAULT_QOS_DEPTH = 10


@pytest.fixture
def node_with_faults(ros_context, tmp_path, request):
    """Start the node with one fault waiting for its onset; yield a probe's latched listener."""
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from rotor_vib_msgs.msg import FaultState
    from rotor_vib_msgs.srv import SetFaults

    params = write_params(
        tmp_path,
        faults_yaml='[{type: oil_loss, location: left, onset_s: 1000.0}]',
        initial_speed_rpm=20000.0,
        rub_stations=getattr(request, 'param', ''),
        crack_stations=getattr(request, 'param', ''),
    )
    proc = start_process(node_command(params))
    probe = Node('fault_probe', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(probe)
    states = []
    qos = QoSProfile(
        depth=FAULT_QOS_DEPTH,
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL,
    )
    probe.create_subscription(FaultState, 'rotor/fault_state', states.append, qos)
    client = probe.create_client(SetFaults, 'rotor_vib_node/set_faults')
    try:
        assert wait_for_node(probe, 'rotor_vib_node', executor, 30.0), proc.poll()
        assert spin_until(executor, client.service_is_ready, 30.0), 'no ~/set_faults service'

        def call(**fields):
            request = SetFaults.Request(**fields)
            future = client.call_async(request)
            assert spin_until(executor, future.done, 30.0), 'set_faults timed out'
            return future.result()

        yield states, call, executor
    finally:
        executor.shutdown()
        probe.destroy_node()
        code, _, err = stop_process(proc)
        assert code == 0 and 'Traceback' not in err, err


def latest(states):
    return {f.name: f for f in states[-1].faults}


def test_faults_from_parameters_and_the_service_reach_the_ground_truth(node_with_faults):
    states, call, executor = node_with_faults
    # the start-up fault, latched: a late subscriber gets it, waiting for its onset
    assert spin_until(executor, lambda: bool(states), 30.0), 'no rotor/fault_state'
    first = latest(states)
    assert list(first) == ['oil_loss@left'] and not first['oil_loss@left'].active
    assert first['oil_loss@left'].onset_time == 1000.0
    # at a support: its bearing's frequencies at the speed (20000 rpm, no input yet): BPFO =
    # n f_r (1 - d / D) / 2 of the left bearing (17 balls, d = 13.85 mm, D = 59.85 mm)
    assert first['oil_loss@left'].bpfo == pytest.approx(17 * 20000 / 120 * (1 - 13.85 / 59.85))

    # a blade loss now, added to it
    n = len(states)
    r = call(
        mode='add',
        faults_yaml='[{type: unbalance_change, name: blade, location: disk1, '
        'magnitude_kg_m: 3.0e-5}]',
    )
    assert r.success, r.message
    assert sorted(r.faults) == ['blade', 'oil_loss@left']
    assert spin_until(executor, lambda: len(states) > n and 'blade' in latest(states), 30.0)
    blade = latest(states)['blade']
    assert blade.active and blade.type == 'unbalance_change' and blade.size_unit == 'kg m'
    assert blade.size == pytest.approx(3e-5)

    # a bad request changes nothing and names the field
    r = call(mode='add', faults_yaml='[{type: outer_race_spall, location: centre, width_mm: 1}]')
    assert not r.success and 'faults[0].location' in r.message, r.message
    assert sorted(r.faults) == ['blade', 'oil_loss@left']
    r = call(mode='remove', names=['nothing'])
    assert not r.success and 'no fault nothing' in r.message, r.message
    r = call(mode='sideways')
    assert not r.success and 'mode' in r.message

    # a spall on a bearing carries the bearing's kinematic frequencies
    r = call(
        mode='replace',
        faults_yaml='[{type: outer_race_spall, location: left, width_mm: 1.0, depth_mm: 0.02}]',
    )
    assert r.success and r.faults == ['outer_race_spall@left'], r.message
    assert spin_until(executor, lambda: list(latest(states)) == ['outer_race_spall@left'], 30.0)
    spall = latest(states)['outer_race_spall@left']
    assert spall.bpfo > 0 and spall.bpfi > spall.bpfo and spall.ftf > 0 and spall.bsf > 0

    r = call(mode='clear')
    assert r.success and list(r.faults) == []
    assert spin_until(executor, lambda: latest(states) == {}, 30.0)


@pytest.mark.parametrize('node_with_faults', ['disk1'], indirect=True)
def test_rub_and_crack_can_be_injected_live_where_the_node_prepared_them(node_with_faults):
    """rub_ and crack_stations keep disk1 in the reduced model: faults there go, elsewhere not."""
    states, call, executor = node_with_faults
    rub = '{type: rub, location: %s, radial_clearance_mm: 0.06, contact_stiffness_N_m: 2.0e7}'
    r = call(mode='add', faults_yaml=f'[{rub % "disk1"}]')
    assert r.success and 'rub@disk1' in r.faults, r.message
    assert spin_until(executor, lambda: 'rub@disk1' in latest(states), 30.0)
    r = call(mode='add', faults_yaml=f'[{rub % "disk2"}]')
    assert not r.success and 'built without a rub element' in r.message, r.message
    assert 'rub@disk1' in r.faults
    # and a crack where crack_stations prepared it
    r = call(mode='add', faults_yaml='[{type: crack, location: disk1, depth_ratio: 0.3}]')
    assert r.success and 'crack@disk1' in r.faults, r.message
    r = call(mode='add', faults_yaml='[{type: crack, location: disk2, depth_ratio: 0.3}]')
    assert not r.success and 'without a crack' in r.message, r.message


def test_a_bad_fault_parameter_stops_the_node_naming_the_field(tmp_path):
    params = write_params(tmp_path, faults_yaml='[{type: oil_loss, location: nowhere}]')
    result = subprocess.run(
        [package_executable('rotor_vib_node'), '--ros-args', '--params-file', params],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 2, result.stderr
    assert 'faults[0].location' in result.stderr and 'Traceback' not in result.stderr
