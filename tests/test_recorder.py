"""The recorder: a recorded flight opens in rosbags, mcap and rotor-vib analyze.

A SIGINT stop loses nothing; a SIGKILL leaves everything up to the last completed chunk readable;
errors are clear.
"""

import os
import re
import signal
import subprocess
import time

from bags import analyze_json, metadata_counts, simulate_bag
from conftest import REPO
import pytest
from rosutil import package_executable as exe
from rosutil import start_process, stop_process
from rotor_vib_node.ros.scripted_flight import Phase, play

# What these tests check (completeness, crash safety) is not about wall time: node and recorder
# follow the /clock of the scripted flight at half real time, so a busy machine does not make the
# node fall behind and leave gaps that the analysis would rightly report.
SIM_TIME = ['-p', 'use_sim_time:=true']
HALF_REAL_TIME = 0.5


@pytest.fixture
def node():
    proc = start_process(
        [
            exe('rotor_vib_node'),
            '--ros-args',
            '--params-file',
            str(REPO / 'config' / 'rotor_vib_node.yaml'),
            '-p',
            'status_rate_hz:=5.0',
            *SIM_TIME,
        ]
    )
    yield proc
    stop_process(proc)


def recorder(bag, *extra):
    return start_process(
        [
            exe('rotor_vib_recorder'),
            '--ros-args',
            '-p',
            f'bag_path:={bag}',
            '-p',
            'metadata_period_s:=0.3',
            *SIM_TIME,
            *extra,
        ]
    )


def fly(context, rec, phases):
    """Return the scripted flight.

    Started once the recorder listens too (2 subscribers to aircraft/twist).
    """
    try:
        return play(context, phases, real_time_factor=HALF_REAL_TIME, subscribers=2)
    except RuntimeError as err:
        if rec.poll() is not None:
            raise AssertionError(f'the recorder exited: {rec.stderr.read()}') from err
        raise


def received_and_written(log):
    pairs = re.findall(r'(/[\w/]+): received (\d+), written (\d+)', log)
    return {t: (int(r), int(w)) for t, r, w in pairs}


@pytest.mark.dds
def test_recorded_flight_is_complete_and_analysable(ros_context, node, tmp_path):
    bag = tmp_path / 'flight'
    rec = recorder(bag)
    flight = fly(
        ros_context,
        rec,
        [Phase('steady 20000 rpm, pull-up 3 rad/s', 3.0, 20000.0, rates_body=(0, -3.0, 0))],
    )
    # the node computes up to the flight's last /clock; on a busy machine it may still be a
    # second behind when the script ends, so stop the recorder once it has written what the
    # test asks (its metadata.yaml every 0.3 s), with a deadline, not at once
    deadline = time.monotonic() + 60.0
    while (
        metadata_counts(bag).get('/rotor/bearing_displacement', 0) <= 100
        and time.monotonic() < deadline
        and rec.poll() is None
    ):
        time.sleep(0.1)
    code, _, err = stop_process(rec, signal.SIGINT)
    assert code == 0 and 'Traceback' not in err, err
    counts = received_and_written(err)
    assert counts['/rotor/bearing_displacement'][0] > 100
    assert all(r == w for r, w in counts.values()), counts  # nothing lost on SIGINT
    # rosbags reads it, with the counts the recorder wrote, and the messages are the ones published
    from rosbags.rosbag2 import Reader

    with Reader(bag) as reader:
        in_bag = {c.topic: c.msgcount for c in reader.connections}
    assert in_bag['/rotor/bearing_displacement'] == counts['/rotor/bearing_displacement'][1]
    # the mcap library reads it (profile ros2, ros2msg schemas)
    from mcap.reader import make_reader

    with open(next(bag.glob('*.mcap')), 'rb') as handle:
        reader = make_reader(handle)
        assert reader.get_header().profile == 'ros2'
        assert {s.encoding for s in reader.get_summary().schemas.values()} == {'ros2msg'}
    # rotor-vib analyze: no gaps, the 1x line at the spool speed
    summary, _ = analyze_json(bag, tmp_path / 'rep')
    assert summary['gaps'] == [] and not summary['truncated_bag']
    one_x = [p for p in summary['peaks'] if p['label'] == '1x']
    assert one_x and one_x[0]['frequency_hz'] == pytest.approx(20000 / 60, abs=2.0)
    assert len(flight.bearings) > 100
    # the same flight condition simulated offline (steady 20000 rpm, pull-up q = -3 rad/s at 50
    # m/s) gives the same analysis: the 1x line at the same frequency and amplitude
    sim_bag = tmp_path / 'simulated'
    simulate_bag('steady_20000_pitch_3.yaml', sim_bag, 0.5)
    simulated, _ = analyze_json(sim_bag, tmp_path / 'rep_sim')
    one_x_sim = [p for p in simulated['peaks'] if p['label'] == '1x'][0]
    assert one_x_sim['amplitude_um'] == pytest.approx(one_x[0]['amplitude_um'], rel=0.03)


@pytest.mark.dds
def test_sigkill_leaves_every_completed_chunk_readable(ros_context, node, tmp_path):
    bag = tmp_path / 'killed'
    rec = recorder(bag)
    fly(ros_context, rec, [Phase('steady', 3.0, 20000.0)])
    os.kill(rec.pid, signal.SIGKILL)
    rec.communicate(timeout=10)
    from rotor_vib_node.analysis.bagread import raw_messages, read_streams
    from rotor_vib_node.formats.bag import typestore

    raw, truncated = raw_messages(bag, {'/rotor/bearing_displacement', '/rotor/status'})
    assert truncated  # it was killed mid-file: no summary, a cut chunk
    store = typestore()
    decoded = [store.deserialize_cdr(data, schema) for _, schema, data, _ in raw]
    assert len(decoded) > 20  # seconds of streams survive, all decodable
    import yaml

    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    recorded = {
        t['topic_metadata']['name']: t['message_count'] for t in meta['topics_with_message_count']
    }
    # metadata is rewritten every 0.3 s: what it counts was written; chunks hold at least part of
    # it
    assert recorded['/rotor/bearing_displacement'] > 0
    streams = read_streams(bag)
    assert streams.truncated and len(streams.index) > 20000
    assert (
        streams.index[1:] > streams.index[:-1]
    ).all()  # reassembled in order (gaps would be listed)
    assert any('no footer' in d for d in streams.damage), streams.damage
    # as measured with the real tools: rosbags' reader and the indexed MCAP reader refuse such a
    # bag ...
    from rosbags.highlevel import AnyReader

    with pytest.raises(Exception):
        with AnyReader([bag]) as reader:
            list(reader.messages())
    from bags import assert_repaired_and_readable

    # ... and after `rotor-vib bag-repair` both read it, its metadata counts the files, analyze
    # reads it whole
    repaired = assert_repaired_and_readable(bag, tmp_path)
    for topic in ('/rotor/bearing_displacement', '/rotor/status'):  # everything readable kept
        assert repaired[topic] == sum(1 for r in raw if r[0] == topic)


@pytest.mark.dds
def test_unwritable_destination_is_a_clear_error(tmp_path):
    locked = tmp_path / 'locked'
    locked.mkdir()
    locked.chmod(0o500)
    try:
        if os.access(locked, os.W_OK):
            pytest.skip('running as a user who can write anywhere (root ignores permissions)')
        r = subprocess.run(
            [exe('rotor_vib_recorder'), '--ros-args', '-p', f'bag_path:={locked / "bag"}'],
            capture_output=True,
            text=True,
            timeout=60,
        )
        assert r.returncode == 2 and 'not writable' in r.stderr and 'Traceback' not in r.stderr
    finally:
        locked.chmod(0o700)


@pytest.mark.dds
def test_missing_destination_folder_and_unknown_topic_are_clear_errors(tmp_path):
    r = subprocess.run(
        [exe('rotor_vib_recorder'), '--ros-args', '-p', f'bag_path:={tmp_path / "no" / "bag"}'],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 2 and 'no such folder' in r.stderr and 'Traceback' not in r.stderr
    r = subprocess.run(
        [
            exe('rotor_vib_recorder'),
            '--ros-args',
            '-p',
            f'bag_path:={tmp_path / "b"}',
            '-p',
            'topics:=[chatter]',
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 2 and 'no known message type for /chatter' in r.stderr


def test_split_by_size_writes_several_readable_files(tmp_path):
    from rosbags.rosbag2 import Reader
    from rotor_vib_node.formats.bag import BagWriter

    with BagWriter(
        tmp_path / 'bag',
        {'/rotor/status': 'rotor_vib_msgs/msg/RotorStatus'},
        split_size_bytes=20_000,
    ) as bag:
        from rotor_vib_msgs.msg import RotorStatus

        for k in range(300):
            bag.write(
                '/rotor/status', RotorStatus(message='x' * 200, steps_total=k), k * 1_000_000
            )
    files = sorted((tmp_path / 'bag').glob('*.mcap'))
    assert len(files) >= 3
    with Reader(tmp_path / 'bag') as reader:
        assert sum(c.msgcount for c in reader.connections) == 300
        assert len(list(reader.messages())) == 300


def test_a_full_disk_is_reported_not_swallowed(tmp_path):
    """ENOSPC from the file system while writing.

    A RotorVibError naming the bag, not a silent stop.
    """
    import errno

    from rotor_vib_node.errors import RotorVibError
    from rotor_vib_node.formats.bag import BagWriter

    with BagWriter(tmp_path / 'bag', {'/rotor/status': 'rotor_vib_msgs/msg/RotorStatus'}) as bag:

        def full(_data):
            raise OSError(errno.ENOSPC, 'No space left on device')

        bag._writer.add_message = lambda *a, **k: full(None)
        with pytest.raises(RotorVibError, match='writing failed \\(No space left on device\\)'):
            bag.write_raw('/rotor/status', b'\x00\x01', 1)
        bag._writer.add_message = lambda *a, **k: None
