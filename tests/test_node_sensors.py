"""The sensors in the running node over DDS: rotor/sensors from parameters; bad ones stop it."""

import subprocess

from conftest import REPO
import pytest
from rosutil import node_command, spin_until, start_process, stop_process, write_params

pytestmark = pytest.mark.dds

SCENARIO = REPO / 'config' / 'scenarios' / 'sensors' / 'casing_25k6.yaml'


def test_the_node_publishes_the_sensor_set_of_its_parameters(ros_context, tmp_path):
    """The packaged sensor set (sensors_file) on the flexible casings, 25.6 kHz, reliable.

    And the recorder records it with the set's configuration (rotor/sensor_config, latched), which
    the bag reader puts beside the channels.
    """
    import re

    from bags import metadata_counts
    from rotor_vib_node.analysis.bagread import read_streams
    from rotor_vib_node.packaged import executable
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rotor_vib_msgs.msg import SensorBatch

    params = write_params(tmp_path, sensors_file=str(SCENARIO), casing_model='flexible',
                          output_sample_rate_hz=5120.0, initial_speed_rpm=20000.0)
    bag = tmp_path / 'bag'
    rec = start_process([executable('rotor_vib_recorder'), '--ros-args', '-p', f'bag_path:={bag}',
                         '-p', 'metadata_period_s:=0.3'])
    proc = start_process(node_command(params))
    probe = Node('sensor_probe', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(probe)
    got = []
    qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    probe.create_subscription(SensorBatch, 'rotor/sensors', got.append, qos)
    try:
        assert spin_until(executor, lambda: len(got) >= 5, 60.0), (len(got), proc.poll())
        # an output rate the sensors' internal step does not fit is refused at run time too
        from rclpy.parameter import Parameter
        from rclpy.parameter_client import AsyncParameterClient

        client = AsyncParameterClient(probe, 'rotor_vib_node')
        assert spin_until(executor, client.services_are_ready, 30.0)
        future = client.set_parameters([Parameter('output_sample_rate_hz', value=5000.0)])
        assert spin_until(executor, future.done, 30.0)
        result = future.result().results[0]
        assert not result.successful and '5120' in result.reason, result.reason
        # and the recorder has written the configuration and some batches (its metadata.yaml says
        # so every 0.3 s): it started first, but discovery takes its time on a busy machine
        assert spin_until(
            executor,
            lambda: metadata_counts(bag).get('/rotor/sensors', 0) >= 3
            and '/rotor/sensor_config' in metadata_counts(bag),
            60.0,
        ), (metadata_counts(bag), rec.poll())
    finally:
        executor.shutdown()
        probe.destroy_node()
        code, _, err = stop_process(proc)
        rec_code, _, rec_log = stop_process(rec)
    assert code == 0 and 'Traceback' not in err, err
    assert rec_code == 0, rec_log
    counts = {t: (int(r), int(w)) for t, r, w in
              re.findall(r'(/[\w/]+): received (\d+), written (\d+)', rec_log)}
    assert counts['/rotor/sensor_config'] == (1, 1), counts
    assert counts['/rotor/sensors'][0] == counts['/rotor/sensors'][1] > 0, counts
    recorded = read_streams(bag).sensors
    # what Foxglove shows of the bag: MCAP metadata records of the rotor and the sensor set
    from mcap.reader import make_reader
    import yaml

    records = {}
    for path in sorted(bag.glob('*.mcap')):
        with open(path, 'rb') as handle:
            records.update({m.name: dict(m.metadata) for m in make_reader(handle).iter_metadata()})
    assert {'rotor', 'rotor_vib', 'sensors', 'faults'} <= set(records), sorted(records)
    assert yaml.safe_load(records['sensors']['yaml'])['channels'][0]['name'] == 'acc_left_y'
    assert records['faults']['faults'] == 'none'
    # and the viewer topics beside the batches: each channel's column of each batch
    import numpy as np
    from rotor_vib_node.formats.typestore import typestore

    store, per_topic = typestore(), {}
    for path in sorted(bag.glob('*.mcap')):
        with open(path, 'rb') as handle:
            for schema, channel, message in make_reader(handle).iter_messages():
                if channel.topic in ('/rotor/sensors', '/rotor/view/sensor/prox_left_y'):
                    per_topic.setdefault(channel.topic, []).append(
                        store.deserialize_cdr(message.data, schema.name))
    batches, waves = per_topic['/rotor/sensors'], per_topic['/rotor/view/sensor/prox_left_y']
    assert len(waves) == len(batches) > 0
    n = len(batches[0].channel_names)
    np.testing.assert_array_equal(waves[-1].samples, np.asarray(batches[-1].samples)[3::n])
    assert recorded.names == list(got[0].channel_names)
    assert recorded.channel_config('prox_left_y')['angle_deg'] == 135
    names = list(got[0].channel_names)
    assert names == ['acc_left_y', 'acc_right_y', 'prox_left_x', 'prox_left_y', 'prox_right_x',
                     'prox_right_y', 'keyphasor', 'speed']
    assert list(got[0].units)[:3] == ['m/s^2', 'm/s^2', 'm']
    for m in got:
        assert m.sample_period == pytest.approx(1 / 25600)
        assert len(m.samples) == m.n_samples * len(names) and m.n_samples > 0
        assert m.header.frame_id == 'rotor'
    # in order (where this subscriber joined the stream is a race; the node is paced by the wall
    # clock here, so a starved machine may skip: gaps are allowed, disorder is not)
    starts = [m.first_sample_index for m in got]
    assert all(a < b for a, b in zip(starts, starts[1:]))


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
    r = subprocess.run(node_command(write_params(tmp_path, **params)), capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 2, (r.returncode, r.stderr[-2000:])
    assert field in r.stderr and 'Traceback' not in r.stderr, r.stderr[-2000:]
