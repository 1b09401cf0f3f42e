"""ament_python package ``rotor_vib_node``.

``colcon build`` installs the executables below into ``lib/rotor_vib_node/`` (see setup.cfg),
which is where ``ros2 run rotor_vib_node <executable>`` looks for them, and the data files into
``share/``. ``pip install -e .`` (what ``make setup`` does in the venv) puts the same entry points
into ``.venv/bin``.
"""

from glob import glob
import os

from setuptools import find_packages, setup

PACKAGE = 'rotor_vib_node'


def share_tree(folder, pattern):
    """data_files entries installing ``folder/**/pattern`` under share/<pkg>/.

    Keeping sub-folders.
    """
    entries = {}
    for path in sorted(glob(os.path.join(folder, '**', pattern), recursive=True)):
        if os.path.isfile(path):
            dest = os.path.join('share', PACKAGE, os.path.dirname(path))
            entries.setdefault(dest, []).append(path)
    return list(entries.items())


setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(include=[PACKAGE, PACKAGE + '.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
    ]
    + share_tree('config', '*.yaml')
    + share_tree('config', '*.json')
    + share_tree('launch', '*.launch.py'),
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='rotor_vib developers',
    maintainer_email='rotor-vib@example.com',
    description='Real-time nonlinear FE vibration of an aero-engine rotor in maneuvering flight',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            # ros/entry.py: a Ctrl-C during start-up ends the process cleanly; no hang on exit
            'rotor_vib_node = rotor_vib_node.ros.entry:rotor_vib_node',
            'rotor_vib_recorder = rotor_vib_node.ros.entry:rotor_vib_recorder',
            'flight_sim_bridge = rotor_vib_node.ros.entry:flight_sim_bridge',
            'rotor_vib_foxglove = rotor_vib_node.ros.entry:rotor_vib_foxglove',
            'rotor-vib = rotor_vib_node.cli:main',
        ],
    },
)
