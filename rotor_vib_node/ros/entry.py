"""The ROS executables' entry points (setup.py ``console_scripts``): start and end cleanly.

A console script imports its module before it calls anything. The executables' modules import
rclpy, numpy, scipy and the rotor model: about 1.3 s here, several seconds on a busy machine. A
Ctrl-C in that time raised ``KeyboardInterrupt`` somewhere inside an import (a traceback and exit
code 1 under ``ros2 launch``). So each entry point here first makes SIGINT and SIGTERM end the
process at once, quietly and with exit code 0 (nothing exists yet that needs closing: no DDS
participant, no bag), then imports its executable and runs it; ``ros/runner.py`` takes the signals
over (a stop request, an orderly shutdown) before ``rclpy.init``.

On the way out, when the executable has shut rclpy down, the process leaves with ``os._exit``:
stdout and stderr flushed, the interpreter's finalization skipped. Everything that must be closed
(the bag, the nodes, the DDS context) has been, in order, by then; what finalization would still do
(collect the rest, join daemon threads such as a kernel compilation still under way, run C++
static destructors) is where an exit could hang after its work was done, and there is nothing left
for it to do. ``runner.EXIT_WATCHDOG_S`` bounds the orderly part.

BLAS on one thread (:func:`one_blas_thread`, before numpy is imported). The executables share the
machine's cores with each other and with the simulator; their numpy products are small (the
node's per-frame modal terms, tens of DOF), and OpenBLAS, by default one thread per core, woke its
worker for them, which then spun waiting for the next: 0.65 of a core of the two here, taken from
the recorder, JSBSim and the node's own stepping. ``make demo`` had 33-93 gaps in its flight
with it, none without (2026-12-25, the same hour). A value already in the environment is kept.
"""

from __future__ import annotations

import importlib
import os
import signal
import sys


def _stop_during_start_up(signum, frame) -> None:
    os.write(2, f'{os.path.basename(sys.argv[0])}: stopped during start-up '
                f'(signal {signum})\n'.encode())
    os._exit(0)


# OpenBLAS (numpy's wheels; Ubuntu's libopenblas, whose OpenMP build reads it before
# OMP_NUM_THREADS) and MKL; OMP_NUM_THREADS itself is left alone (numba's threading layer)
BLAS_THREAD_VARIABLES = ('OPENBLAS_NUM_THREADS', 'MKL_NUM_THREADS')


def one_blas_thread(environ=os.environ) -> None:
    """Keep numpy's BLAS on one thread unless ``environ`` already says otherwise (docstring).

    Read when the BLAS library loads (numpy's first import): call it before that.
    """
    for name in BLAS_THREAD_VARIABLES:
        environ.setdefault(name, '1')


def _run(module: str) -> None:
    one_blas_thread()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _stop_during_start_up)
    code = importlib.import_module(module).main()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code or 0)


def rotor_vib_node() -> None:
    """``ros2 run rotor_vib_node rotor_vib_node`` (:mod:`rotor_vib_node.ros.node`)."""
    _run('rotor_vib_node.ros.node')


def rotor_vib_recorder() -> None:
    """``ros2 run rotor_vib_node rotor_vib_recorder`` (:mod:`rotor_vib_node.ros.recorder`)."""
    _run('rotor_vib_node.ros.recorder')


def flight_sim_bridge() -> None:
    """``ros2 run rotor_vib_node flight_sim_bridge`` (:mod:`rotor_vib_node.ros.bridge`)."""
    _run('rotor_vib_node.ros.bridge')


def rotor_vib_foxglove() -> None:
    """``ros2 run rotor_vib_node rotor_vib_foxglove`` (:mod:`rotor_vib_node.ros.foxglove_live`)."""
    _run('rotor_vib_node.ros.foxglove_live')
