"""Make the venv an ament prefix that needs nothing sourced.

The ROS wheels find their shared libraries by themselves, but ``ament_index_python`` (package share
folders, interface lists: what ``ros2 run`` and our config lookup use) reads ``AMENT_PREFIX_PATH``,
which on a stock install comes from sourcing ``setup.bash``. A ``.pth`` file, run by every
interpreter of the venv at start-up, sets it to the venv when it is unset, the way sourcing the
venv's own prefix would. An already set value (a sourced workspace) is left alone.
"""

import os
import sys
import sysconfig

PTH_NAME = '00_rotor_vib_ament_prefix.pth'
LINE = "import os, sys; os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)\n"

if __name__ == '__main__':
    path = os.path.join(sysconfig.get_paths()['purelib'], PTH_NAME)
    with open(path, 'w', encoding='utf-8') as handle:
        handle.write(LINE)
    print(f'venv_ament_prefix: wrote {path} (AMENT_PREFIX_PATH defaults to {sys.prefix})')
