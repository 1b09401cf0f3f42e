"""Style as ROS 2 checks it, and docstrings on every public function and class.

``ament_flake8`` with its own configuration is what ``colcon test`` runs for the test_flake8.py of
the ``ros2 pkg create`` template; ament leaves docstrings optional, this package does not.
"""

import subprocess
import sys

from conftest import REPO
import pytest

PATHS = ['rotor_vib_node', 'tests', 'tools', 'scripts', 'launch', 'setup.py']


@pytest.mark.linter
def test_ament_flake8():
    from ament_flake8.main import main_with_errors

    rc, errors = main_with_errors(argv=[str(REPO / p) for p in PATHS])
    assert rc == 0, f'{len(errors)} flake8 error(s):\n' + '\n'.join(errors[:40])


@pytest.mark.linter
def test_public_functions_and_classes_have_docstrings():
    out = subprocess.run(
        [sys.executable, '-m', 'flake8', '--select=D101,D102,D103', str(REPO / 'rotor_vib_node')],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0 and not out.stdout, out.stdout + out.stderr
