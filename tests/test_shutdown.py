"""Ctrl-C as a terminal under ``ros2 launch`` delivers it.

Every process of the group gets SIGINT from the terminal and again from launch, the second while it
is already shutting down. Node, recorder and bridge must end with exit code 0 and no traceback, and
the bag must be closed whole: an MCAP footer that an indexed reader (Foxglove's kind) accepts, and
a metadata.yaml that matches the file.
"""

import os
import signal
import subprocess
import time

from bags import indexed_counts, metadata_counts
from conftest import REPO
import pytest
from rosutil import package_executable as exe
from rosutil import spin_until, stop_process
import yaml

pytest.importorskip('jsbsim')


def start_in_group(cmd, pgid=None):
    """Start ``cmd``; the first process leads a new process group, the others join it.

    As a terminal's foreground job; the others join ``pgid``.
    """
    return subprocess.Popen(
        cmd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=os.environ.copy(),
        process_group=0 if pgid is None else pgid,
    )


@pytest.mark.dds
def communicate_or_dump(proc, name: str, timeout_s: float = 30.0):
    """Return (out, err, exit code); one that does not exit in time: its threads' stacks, failed.

    The executables print their stacks on SIGUSR1 (``ros/runner.py``): a hang says where it is.
    """
    try:
        return proc.communicate(timeout=timeout_s) + (proc.returncode,)
    except subprocess.TimeoutExpired:
        proc.send_signal(signal.SIGUSR1)
        time.sleep(1.0)
        proc.kill()
        out, err = proc.communicate(timeout=10)
        raise AssertionError(f'{name} did not exit {timeout_s:g} s after the signals; its '
                             f'stacks and log:\n{err[-6000:]}') from None


def test_two_sigints_to_the_process_group_end_everything_cleanly(ros_context, tmp_path):
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rosbags.highlevel import AnyReader
    from rotor_vib_msgs.msg import RotorStatus

    probe = Node('shutdown_probe', context=ros_context)
    ex = SingleThreadedExecutor(context=ros_context)
    ex.add_node(probe)
    statuses = []
    probe.create_subscription(RotorStatus, 'rotor/status', statuses.append, 10)
    try:
        # ROTOR_VIB_SIGINT_TRIALS=10 (or more) makes this the stress check of the issue; 3 in the
        # suite
        for trial in range(int(os.environ.get('ROTOR_VIB_SIGINT_TRIALS', '3'))):
            bag = tmp_path / f'bag{trial}'
            node = start_in_group(
                [
                    exe('rotor_vib_node'),
                    '--ros-args',
                    '--params-file',
                    str(REPO / 'config' / 'rotor_vib_node.yaml'),
                    '-p',
                    'status_rate_hz:=10.0',
                ]
            )
            group = node.pid
            recorder = start_in_group(
                [exe('rotor_vib_recorder'), '--ros-args', '-p', f'bag_path:={bag}'], group
            )
            bridge = start_in_group(
                [
                    exe('flight_sim_bridge'),
                    '--ros-args',
                    '-p',
                    'at_end:=hold',
                    '-p',
                    'wait_for_subscribers:=2',
                ],
                group,
            )
            procs = {
                'rotor_vib_node': node,
                'rotor_vib_recorder': recorder,
                'flight_sim_bridge': bridge,
            }
            try:
                statuses.clear()
                # running: the node steps with the bridge's inputs, and the recorder has written
                # streams
                assert spin_until(
                    ex,
                    lambda: (
                        any(s.steps_total > 0 and not s.inputs_stale for s in statuses)
                        and metadata_counts(bag).get('/rotor/bearing_displacement', 0) > 0
                    ),
                    60.0,
                ), {n: p.poll() for n, p in procs.items()}
                # trial 0: the two signals almost at once; then 20 ms and 200 ms apart
                # (mid-shutdown)
                os.killpg(group, signal.SIGINT)
                time.sleep(
                    (0.0, 0.02, 0.2)[trial % 3]
                )  # the second signal's spacing is the stimulus
                os.killpg(group, signal.SIGINT)
                results = {n: communicate_or_dump(p, n) for n, p in procs.items()}
            finally:
                for p in procs.values():
                    if p.poll() is None:
                        stop_process(p, signal.SIGKILL)
            for name, (out, err, code) in results.items():
                assert code == 0, f'trial {trial}: {name} exit code {code}\n{err}'
                assert 'Traceback' not in err + out, f'trial {trial}: {name}\n{err}'
            rec_err = results['rotor_vib_recorder'][1]
            assert 'closed' in rec_err, rec_err
            meta = yaml.safe_load((bag / 'metadata.yaml').read_text())[
                'rosbag2_bagfile_information'
            ]
            in_metadata = metadata_counts(bag)
            in_file = indexed_counts(bag)
            assert {t: n for t, n in in_metadata.items() if n} == in_file, (in_metadata, in_file)
            assert (
                meta['message_count'] == sum(in_file.values())
                and in_file['/rotor/bearing_displacement'] > 0
            )
            with AnyReader([bag]) as reader:  # rosbags opens it (it refuses a bag with no footer)
                assert sum(c.msgcount for c in reader.connections) == meta['message_count']
    finally:
        ex.shutdown()
        probe.destroy_node()
