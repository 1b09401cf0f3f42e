"""The viewer topics of the batches as they arrive over DDS (:mod:`rotor_vib_node.analysis.views`).

Shared by ``rotor_vib_foxglove`` (served live) and ``rotor_vib_recorder`` (written beside the
batches): a raw ``rotor/sensors`` or ``rotor/disk_orbit`` message in, the viewer messages
(topic, type, CDR) out.
"""

from __future__ import annotations

from rclpy.serialization import deserialize_message, serialize_message
from rotor_vib_msgs.msg import DiskOrbit, SensorBatch

from ..analysis import views
from ..formats import conversions as conv

VIEW_SOURCES = ('/rotor/sensors', '/rotor/disk_orbit')  # the topics viewer topics come from


class ViewDeriver:
    """The viewer topics of the batches that arrive (analysis/views.py), serialized."""

    def __init__(self, frame_id: str):
        self.frame_id = frame_id
        self.spectra = views.SpectrumView(frame_id)

    def derive(self, topic: str, data: bytes) -> list[tuple[str, str, bytes]]:
        """Return (topic, type, CDR) of the viewer messages of one raw message on ``topic``."""
        if topic == '/rotor/sensors':
            batch = conv.sensor_batch(deserialize_message(bytes(data), SensorBatch))
            out = views.sensor_channel_msgs(batch, self.frame_id) + self.spectra.push(batch)
        elif topic == '/rotor/disk_orbit':
            out = views.orbit_msgs(conv.disk_batch(deserialize_message(bytes(data), DiskOrbit)),
                                   self.frame_id)
        else:
            return []
        return [(t, _type_name(m), serialize_message(m)) for t, m in out]


def _type_name(msg) -> str:
    """Return ``pkg/msg/Type`` of a message object."""
    module = type(msg).__module__.split('.')[0]
    return f'{module}/msg/{type(msg).__name__}'
