"""The sensors in the running node over DDS: rotor/sensors from parameters; bad ones stop it."""

import subprocess

from conftest import REPO
import pytest
from rosutil import package_executable, spin_until, start_process, stop_process, write_params

pytestmark = pytest.mark.dds

SCENARIO = REPO / 'config' / 'scenarios' / 'sensors' / 'casing_25k6.yaml'


def node_cmd(params):
    return [
        package_executable('rotor_vib_node'),
        '--ros-args',
        '--params-file',
        str(REPO / 'config' / 'rotor_vib_node.yaml'),
        '--params-file',
        params,
    ]


def test_the_node_publishes_the_sensor_set_of_its_parameters(ros_context, tmp_path):
    """The packaged sensor set (sensors_file) on the flexible casings, 25.6 kHz, reliable."""
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rotor_vib_msgs.msg import SensorBatch

    params = write_params(tmp_path, sensors_file=str(SCENARIO), casing_model='flexible',
                          output_sample_rate_hz=5120.0, initial_speed_rpm=20000.0)
    proc = start_process(node_cmd(params))
    probe = Node('sensor_probe', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(probe)
    got = []
    qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    probe.create_subscription(SensorBatch, 'rotor/sensors', got.append, qos)
    try:
        assert spin_until(executor, lambda: len(got) >= 5, 60.0), (len(got), proc.poll())
    finally:
        executor.shutdown()
        probe.destroy_node()
        code, _, err = stop_process(proc)
    assert code == 0 and 'Traceback' not in err, err
    names = list(got[0].channel_names)
    assert names == ['acc_left_y', 'acc_right_y', 'prox_left_x', 'prox_left_y', 'prox_right_x',
                     'prox_right_y', 'keyphasor', 'speed']
    assert list(got[0].units)[:3] == ['m/s^2', 'm/s^2', 'm']
    for m in got:
        assert m.sample_period == pytest.approx(1 / 25600)
        assert len(m.samples) == m.n_samples * len(names) and m.n_samples > 0
        assert m.header.frame_id == 'rotor'
    starts = [m.first_sample_index for m in got]
    assert starts[0] == 0 and all(a < b for a, b in zip(starts, starts[1:]))


@pytest.mark.parametrize(
    'params, field',
    [
        ({'sensors_file': str(SCENARIO), 'output_sample_rate_hz': 5000.0,
          'casing_model': 'flexible'}, 'output_sample_rate_hz'),
        ({'sensors_file': str(SCENARIO), 'output_sample_rate_hz': 5120.0}, 'casing_model'),
        ({'sensors_yaml': '{rate_hz: 25600, channels: [{type: gyro, name: g}]}'},
         'channels[0].type'),
    ],
)
def test_a_bad_sensor_parameter_stops_the_node_naming_the_field(tmp_path, params, field):
    """Exit code 2 and the field in the message, no traceback (as for the other parameters)."""
    r = subprocess.run(node_cmd(write_params(tmp_path, **params)), capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 2, (r.returncode, r.stderr[-2000:])
    assert field in r.stderr and 'Traceback' not in r.stderr, r.stderr[-2000:]
