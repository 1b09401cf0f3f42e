"""The ROS 2 type store of the bags: Jazzy's definitions and rotor_vib_msgs' own (no rclpy).

What :mod:`rotor_vib_node.formats.bag` writes its schemas from and
:mod:`rotor_vib_node.formats.cdr` serialises with, below both (each imports it, neither the other).
"""

from __future__ import annotations

import functools
from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from rosbags.typesys import get_types_from_msg, get_typestore, Stores

OUR_TYPES = (
    'BearingDisplacement',
    'DiskOrbit',
    'RotorStatus',
    'Fault',
    'FaultState',
    'SensorBatch',
    'SensorChannel',
    'Spectrum',
    'Orbit',
    'ManeuverLabel',
)


@functools.lru_cache(maxsize=1)
def typestore():
    """Return the Jazzy type store with rotor_vib_msgs registered from its installed .msg files.

    Built once.
    """
    store = get_typestore(Stores.ROS2_JAZZY)
    share = get_package_share_directory('rotor_vib_msgs')
    types = {}
    for name in OUR_TYPES:
        text = Path(share, 'msg', f'{name}.msg').read_text()
        types.update(get_types_from_msg(text, f'rotor_vib_msgs/msg/{name}'))
    store.register(types)
    return store
