"""The ``rotor_vib_recorder`` executable: record the rotor's streams to a rosbag2 MCAP bag.

``ros2 run rotor_vib_node rotor_vib_recorder --ros-args -p bag_path:=flight1`` subscribes to the
chosen topics (default: the node's outputs and inputs) and writes the raw serialized messages from
the subscriptions, without decoding, to a bag (:class:`rotor_vib_node.formats.bag.BagWriter`:
crash-safe, split by size or duration on request). The rotor YAML and the software version go into
the bag's ``custom_data`` and MCAP metadata records (``rotor``, ``rotor_vib``), the sensor set and
the faults as they arrive into records ``sensors`` and ``faults``; the viewer topics of the batches
(:mod:`rotor_vib_node.analysis.views`) are written beside them unless ``viewer_topics`` is false.
SIGINT and SIGTERM close the bag losing nothing; the log reports messages received and written per
topic. An unwritable or full destination is an error with exit code 2, not a silent stop.
"""

from __future__ import annotations

import os
from pathlib import Path
import sys
import time

import rclpy
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from .diagnostics import DiagnosticsPublisher, recorder_health
from .runner import hold_start_up_interrupts, run
from .view_topics import VIEW_SOURCES, ViewDeriver
from .. import __version__
from ..errors import ConfigError, RotorVibError
from ..formats.bag import BagWriter, LATCHED, metadata_records, SENSOR_INPUTS, TOPICS

NODE_NAME = 'rotor_vib_recorder'
# latched topics whose content also goes into MCAP metadata records
RECORDED_CONFIGURATION = ('/rotor/sensor_config', '/rotor/fault_state')
SENSOR_QOS = QoSProfile(
    depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE
)


def message_class(msgtype: str):
    """Return the Python class of ``pkg/msg/Type``."""
    import importlib

    pkg, kind, name = msgtype.split('/')
    return getattr(importlib.import_module(f'{pkg}.{kind}'), name)


class Recorder(Node):
    """The rotor_vib_recorder node: every topic of TOPICS written to a bag as it arrives."""

    def __init__(self):
        super().__init__(NODE_NAME)
        default_topics = [t.lstrip('/') for t in TOPICS]
        self.declare_parameter('topics', default_topics)
        self.declare_parameter('bag_path', '')
        self.declare_parameter('split_size_mb', 0.0)
        self.declare_parameter('split_duration_s', 0.0)
        self.declare_parameter('metadata_period_s', 1.0)
        self.declare_parameter('rotor_config', '')
        # the viewer topics (a channel's waveform, a disk's orbit, spectra) beside the batches
        self.declare_parameter('viewer_topics', True)
        topics = [self._resolve(t) for t in self.get_parameter('topics').value]
        unknown = [t for t in topics if t not in TOPICS]
        if unknown:
            raise ConfigError(
                'recorder parameters',
                'topics',
                f'no known message type for {", ".join(unknown)} (known: {", ".join(TOPICS)})',
            )
        path = self.get_parameter('bag_path').value or time.strftime('rotor_vib_%Y%m%d_%H%M%S')
        split_mb = float(self.get_parameter('split_size_mb').value)
        split_s = float(self.get_parameter('split_duration_s').value)
        if split_mb < 0 or split_s < 0:
            raise ConfigError(
                'recorder parameters', 'split_size_mb / split_duration_s', 'must be >= 0'
            )
        rotor = self.get_parameter('rotor_config').value
        if not rotor:
            from ..scenario import default_rotor_path

            rotor = default_rotor_path()
        if not os.path.isfile(rotor):
            raise ConfigError('recorder parameters', 'rotor_config', f'no such file: {rotor}')
        custom = {
            'rotor_vib_version': __version__,
            'recorder': NODE_NAME,
            'rotor_file': rotor,
            'rotor_yaml': Path(rotor).read_text(),
        }
        # a Ctrl-C from here on closes the bag (finish) instead of leaving it half-written
        hold_start_up_interrupts()
        self.bag = BagWriter(
            path,
            {t: TOPICS[t] for t in topics},
            custom,
            split_size_bytes=int(split_mb * 2**20),
            split_duration_s=split_s,
            metadata_period_s=float(self.get_parameter('metadata_period_s').value),
            metadata_records=metadata_records(custom),
        )
        self.bag.__enter__()
        self.received = dict.fromkeys(topics, 0)
        self._faults_recorded = None  # the faults of the last 'faults' metadata record
        self.views = ViewDeriver('rotor') if self.get_parameter('viewer_topics').value else None
        self.failed: str | None = None
        for topic in topics:
            # sensor inputs are best effort (what their publishers offer) with a deep queue, so
            # that a burst of 100 Hz inputs while the recorder is busy writing is not dropped
            qos = (
                SENSOR_QOS
                if topic in SENSOR_INPUTS
                else QoSProfile(
                    depth=200,
                    reliability=ReliabilityPolicy.RELIABLE,
                    durability=DurabilityPolicy.TRANSIENT_LOCAL
                    if topic in LATCHED
                    else DurabilityPolicy.VOLATILE,
                )
            )
            self.create_subscription(
                message_class(TOPICS[topic]), topic, self._callback(topic), qos, raw=True
            )
        self.diagnostics = DiagnosticsPublisher(self, self._health)
        self.get_logger().info(f'recording {", ".join(topics)} to {self.bag.path}')

    def _health(self) -> dict:
        """/diagnostics: received against written per topic, bytes, free disk at the bag."""
        import shutil

        try:
            free = shutil.disk_usage(self.bag.path).free
        except OSError:
            free = None
        written = sum(f['bytes'] for f in self.bag.files)
        return {
            f'{NODE_NAME}: bag': recorder_health(
                self.received, self.bag.counts, written, free, self.failed
            )
        }

    def _resolve(self, topic: str) -> str:
        return topic if topic.startswith('/') else '/' + topic

    def _callback(self, topic: str):
        def on_message(data: bytes) -> None:
            self.received[topic] += 1
            if self.failed:
                return
            try:
                stamp_ns = self.get_clock().now().nanoseconds
                self.bag.write_raw(topic, data, stamp_ns)
                if topic in RECORDED_CONFIGURATION:
                    self._record_configuration(topic, data)
                if self.views is not None and topic in VIEW_SOURCES:
                    for view_topic, msgtype, payload in self.views.derive(topic, data):
                        self.bag.add_topics({view_topic: msgtype})
                        self.bag.write_raw(view_topic, payload, stamp_ns)
            except RotorVibError as err:
                self.failed = str(err)
                raise

        return on_message

    def _record_configuration(self, topic: str, data: bytes) -> None:
        """Put a latched configuration into an MCAP metadata record (what Foxglove shows).

        The sensor set's YAML (``sensors``), and the faults set whenever they change
        (``faults``: names, types, locations, and the simulated time of the change).
        """
        from rclpy.serialization import deserialize_message
        from rotor_vib_msgs.msg import FaultState
        from std_msgs.msg import String

        if topic == '/rotor/sensor_config':
            self.bag.add_metadata('sensors', {'yaml': deserialize_message(data, String).data})
            return
        msg = deserialize_message(data, FaultState)
        faults = ', '.join(f'{f.name} ({f.type}, {f.location})' for f in msg.faults) or 'none'
        if faults != self._faults_recorded:
            self._faults_recorded = faults
            stamp = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
            self.bag.add_metadata('faults', {'faults': faults, 'since_s': f'{stamp:.6f}'})

    def finish(self) -> str:
        """Close the bag; return the line that reports received and written counts."""
        self.bag.close()
        lines = [
            f'{t}: received {self.received[t]}, written {self.bag.counts[t]}'
            for t in self.received
        ]
        return f'bag {self.bag.path} closed; ' + '; '.join(lines)


def _finish(node: Recorder, code: int) -> int:
    try:
        print(f'{NODE_NAME}: {node.finish()}', file=sys.stderr)
    except RotorVibError as err:
        print(f'{NODE_NAME}: error: {err}', file=sys.stderr)
        return 2
    if rclpy.ok():
        node.diagnostics.final()  # the final counts, delivered before the process exits
    return code


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run rotor_vib_node rotor_vib_recorder``.

    Returns the process exit code.
    """
    # on SIGINT/SIGTERM the messages that have arrived are written before the bag is closed
    return run(
        NODE_NAME, Recorder, _finish, args, drained=lambda node: sum(node.received.values())
    )


if __name__ == '__main__':
    sys.exit(main())
