"""Writing rosbag2 bags with MCAP storage (``metadata.yaml`` + ``.mcap``) from rclpy messages.

Messages are serialized by rclpy (CDR, exactly what goes over DDS) and written with the ``rosbags``
library, which adds the ``ros2msg`` schemas (with their dependencies) and the type hashes that
rosbag2 Jazzy expects; ``ros2 bag info``, ``rosbags`` and the ``mcap`` library read the result.
Our own message definitions are taken from the installed ``rotor_vib_msgs`` share folder.
"""
from __future__ import annotations

import os
from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from rclpy.serialization import serialize_message
from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore, get_types_from_msg

from ..errors import RotorVibError

OUR_TYPES = ("BearingDisplacement", "DiskOrbit", "RotorStatus")

# topic -> message type of what the node publishes (outputs) and subscribes (inputs)
TOPICS = {
    "/rotor/bearing_displacement": "rotor_vib_msgs/msg/BearingDisplacement",
    "/rotor/disk_orbit": "rotor_vib_msgs/msg/DiskOrbit",
    "/rotor/status": "rotor_vib_msgs/msg/RotorStatus",
    "/aircraft/twist": "geometry_msgs/msg/TwistStamped",
    "/engine/spool_speed": "std_msgs/msg/Float64",
}
SENSOR_INPUTS = {"/aircraft/twist", "/engine/spool_speed"}


def typestore():
    """The Jazzy type store with rotor_vib_msgs registered from its installed .msg files."""
    store = get_typestore(Stores.ROS2_JAZZY)
    share = get_package_share_directory("rotor_vib_msgs")
    types = {}
    for name in OUR_TYPES:
        text = Path(share, "msg", f"{name}.msg").read_text()
        types.update(get_types_from_msg(text, f"rotor_vib_msgs/msg/{name}"))
    store.register(types)
    return store


def _qos(reliable: bool) -> Qos:
    zero = QosTime(sec=0, nsec=0)
    return Qos(history=QosHistory.KEEP_LAST, depth=10 if not reliable else 100,
               reliability=QosReliability.RELIABLE if reliable else QosReliability.BEST_EFFORT,
               durability=QosDurability.VOLATILE, deadline=zero, lifespan=zero,
               liveliness=QosLiveliness.AUTOMATIC, liveliness_lease_duration=zero,
               avoid_ros_namespace_conventions=False)


class BagWriter:
    """``with BagWriter(path) as bag: bag.write(topic, msg, stamp_ns)``; topics from :data:`TOPICS`."""

    def __init__(self, path: str | os.PathLike, topics: dict[str, str] | None = None,
                 custom_data: dict[str, str] | None = None):
        self.path = Path(path)
        if self.path.exists():
            raise RotorVibError(f"{self.path}: already exists (a bag is a new folder; choose another --out)")
        parent = self.path.parent if str(self.path.parent) else Path(".")
        if not parent.exists():
            raise RotorVibError(f"{parent}: no such folder")
        if not os.access(parent, os.W_OK):
            raise RotorVibError(f"{parent}: not writable")
        self.topics = dict(topics or TOPICS)
        self.store = typestore()
        self.writer = Writer(self.path, version=9, storage_plugin=StoragePlugin.MCAP)
        for key, value in (custom_data or {}).items():
            self.writer.set_custom_data(key, value)
        self.connections = {}
        self.counts = {t: 0 for t in self.topics}

    def __enter__(self):
        self.writer.open()
        for topic, msgtype in self.topics.items():
            self.connections[topic] = self.writer.add_connection(
                topic, msgtype, typestore=self.store,
                offered_qos_profiles=[_qos(reliable=topic not in SENSOR_INPUTS)])
        return self

    def write(self, topic: str, msg, stamp_ns: int) -> None:
        self.writer.write(self.connections[topic], int(stamp_ns), serialize_message(msg))
        self.counts[topic] += 1

    def __exit__(self, *exc):
        self.writer.close()
        return False
