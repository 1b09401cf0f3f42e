"""Point the ROS wheels' exported CMake files at this interpreter's include paths.

Some ``<venv>/share/*/cmake/export_*__rosidl_generator_pyExport.cmake`` files shipped in the
ros-jazzy wheels name the wheel build host's Python and numpy include folders
(``/opt/python/cp311-cp311/...``). CMake refuses to generate a project that links those targets
("includes non-existent path"), so an interface package cannot be built against the venv until
the two paths are rewritten. Idempotent: files already fixed are left alone.

Usage: python tools/fix_cmake_exports.py [PREFIX]   (PREFIX defaults to sys.prefix)
"""

import glob
import os
import sys
import sysconfig

import numpy

BUILD_HOST_PYTHON_INCLUDE = '/opt/python/cp311-cp311/include/python3.11'
BUILD_HOST_NUMPY_INCLUDE = (
    '/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include'
)


def fix(prefix: str) -> int:
    """Rewrite the build-host paths in every exported CMake file under ``prefix``.

    Return files changed.
    """
    replacements = {
        BUILD_HOST_PYTHON_INCLUDE: sysconfig.get_paths()['include'],
        BUILD_HOST_NUMPY_INCLUDE: numpy.get_include(),
    }
    changed = 0
    for path in glob.glob(os.path.join(prefix, 'share', '*', 'cmake', '*.cmake')):
        with open(path, encoding='utf-8') as handle:
            text = handle.read()
        new = text
        for old, repl in replacements.items():
            new = new.replace(old, repl)
        if new != text:
            with open(path, 'w', encoding='utf-8') as handle:
                handle.write(new)
            changed += 1
    return changed


if __name__ == '__main__':
    target = sys.argv[1] if len(sys.argv) > 1 else sys.prefix
    print(
        f'fix_cmake_exports: rewrote build-host include paths in {fix(target)} file(s) under '
        f'{target}'
    )
