"""Where the package's own files are.

Its installed ``share/`` and ``lib/`` (found through the ament index, as ``ros2 run`` and ``ros2
launch`` find them), with the source tree's ``config/`` as the fallback when the package is not
installed.
"""

from __future__ import annotations

import os
from pathlib import Path

PACKAGE = 'rotor_vib_node'


def config_path(*parts: str) -> str:
    """Return ``<share>/rotor_vib_node/config/<parts>``.

    For example ``config_path("flights", "default.yaml")``.
    """
    from ament_index_python.packages import get_package_share_directory

    try:
        return os.path.join(get_package_share_directory(PACKAGE), 'config', *parts)
    except (LookupError, OSError, KeyError):
        return str(Path(__file__).resolve().parents[1].joinpath('config', *parts))


def executable(name: str) -> str:
    """Where ``ros2 run rotor_vib_node <name>`` finds the executable.

    ``<prefix>/lib/rotor_vib_node/<name>``.
    """
    from ament_index_python.packages import get_package_prefix

    return os.path.join(get_package_prefix(PACKAGE), 'lib', PACKAGE, name)
