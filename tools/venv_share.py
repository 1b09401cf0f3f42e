"""Lay out ``<venv>/share/rotor_vib_node`` as ``colcon build`` installs it, with the files linked.

The files are exactly setup.py's ``data_files`` (read by running setup.py with ``setuptools.setup``
captured, so there is one list). Folders are real folders and each file is a symbolic link to the
working tree, so an edited rotor YAML or launch file is live in the venv (as with the editable
install of the Python package) while the tree looks like an install: ``ros2 launch PKG FILE`` finds
the file with ``os.walk``, which does not descend into symbolic links to folders (a linked
``launch/`` folder made ``ros2 launch rotor_vib_node rotor_vib.launch.py`` fail with "file not
found").

Usage: ``python tools/venv_share.py VENV`` (from ``make setup``); what was there before is
replaced.
"""

from __future__ import annotations

import os
from pathlib import Path
import runpy
import shutil
import sys

REPO = Path(__file__).resolve().parents[1]
PACKAGE = 'rotor_vib_node'


def data_files(repo: Path = REPO) -> list[tuple[str, list[str]]]:
    """Return setup.py's data_files.

    Pairs of (destination folder under the prefix, [source paths relative to repo]).
    """
    import setuptools

    captured: dict = {}
    real_setup = setuptools.setup
    setuptools.setup = lambda **kwargs: captured.update(kwargs)
    cwd = os.getcwd()
    try:
        os.chdir(repo)
        runpy.run_path(str(repo / 'setup.py'), run_name='__main__')
    finally:
        setuptools.setup = real_setup
        os.chdir(cwd)
    return [(dest, list(files)) for dest, files in captured['data_files']]


def lay_out(prefix: Path, repo: Path = REPO) -> int:
    """Replace ``prefix/share/<package>`` with links to the data files.

    The ament index marker too. Returns the number of files.
    """
    share = prefix / 'share' / PACKAGE
    if share.is_symlink() or share.is_file():
        share.unlink()
    elif share.exists():
        shutil.rmtree(share)  # unlinks links, never follows them into the working tree
    n = 0
    for dest, files in data_files(repo):
        folder = prefix / dest
        folder.mkdir(parents=True, exist_ok=True)
        for src in files:
            link = folder / os.path.basename(src)
            if link.is_symlink() or link.exists():
                link.unlink()
            if dest.startswith('share/ament_index'):
                shutil.copyfile(repo / src, link)  # the index marker: a plain (empty) file
            else:
                link.symlink_to(repo / src)
            n += 1
    return n


if __name__ == '__main__':
    venv = Path(sys.argv[1] if len(sys.argv) > 1 else '.venv').resolve()
    count = lay_out(venv)
    print(f"venv_share: {count} files of setup.py's data_files laid out under {venv / 'share'}")
