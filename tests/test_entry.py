"""The executables' entry points (``ros/entry.py``): what they set before the executable loads."""

import os
import subprocess
import sys
import textwrap

from rotor_vib_node.ros.entry import BLAS_THREAD_VARIABLES

PROBE = textwrap.dedent("""
    def main():
        import numpy  # noqa: F401 - loads OpenBLAS, which reads its thread count now
        import threadpoolctl
        blas = [i for i in threadpoolctl.threadpool_info() if i['user_api'] == 'blas']
        print(' '.join(str(i['num_threads']) for i in blas))
        return 0
""")


def blas_threads_in_an_executable(tmp_path, **env) -> list[int]:
    """Return the BLAS thread counts a module run as an executable (``entry._run``) sees."""
    (tmp_path / 'blas_probe.py').write_text(PROBE)
    environ = {k: v for k, v in os.environ.items() if k not in BLAS_THREAD_VARIABLES}
    environ.update(env, PYTHONPATH=os.pathsep.join([str(tmp_path), *sys.path]))
    r = subprocess.run(
        [sys.executable, '-c', 'from rotor_vib_node.ros.entry import _run; _run("blas_probe")'],
        capture_output=True, text=True, env=environ, timeout=120,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    return [int(n) for n in r.stdout.split()]


def test_the_executables_keep_blas_on_one_thread_unless_told(tmp_path):
    assert blas_threads_in_an_executable(tmp_path) == [1]
    # a count the user set is kept (and is what OpenBLAS then runs: the probe can see a change)
    assert blas_threads_in_an_executable(tmp_path, OPENBLAS_NUM_THREADS='2') == [2]
