"""A simulation prepared off the caller's thread, so that a live node answers while it compiles.

:meth:`Simulation.prepare <rotor_vib_node.solver.simulation.Simulation.prepare>` factorises the
speed grid and loads the compiled stepping kernel. From numba's on-disk cache that takes about a
second; on the first start after an install it compiles: about 25 s on this project's 2-core
machine, longer on a busy one. numba keys its cache on the path of the compiled source files, so a
``colcon build`` (files copied to ``install/``) does not reuse what the venv compiled, and neither
does a new clone.

:class:`Preparation` runs ``prepare`` in a daemon thread and says how far it is (for RotorStatus
and ``/diagnostics``). Compilation is Python (numba's typing and lowering) and LLVM (which releases
the GIL), so the caller's thread keeps being scheduled: the node spins, answers its parameter
services and publishes its status throughout, and a stop request is honoured at once (the process
does not wait for the thread: ``ros/entry.py``).

How long it will take is read from the last preparation of the same installed files (a small file
in the kernel cache directory, :func:`rotor_vib_node.jit.cache_dir`); with none, compilation is
expected (:data:`COMPILE_ESTIMATE_S`).
"""

from __future__ import annotations

import hashlib
from pathlib import Path
import threading
import time
from typing import Callable

from .. import jit

COMPILE_ESTIMATE_S = 30.0  # a first start's compilation, measured 24 s here with one core busy


def _record_path() -> Path | None:
    """Return the file that keeps how long the last preparation of these files took."""
    if not jit.HAVE_NUMBA:
        return None
    try:
        where = hashlib.sha1(str(Path(jit.__file__).resolve().parent).encode()).hexdigest()[:12]
        return jit.cache_dir() / f'prepare-seconds-{where}.txt'
    except OSError:
        return None


def expected_seconds() -> tuple[float, bool]:
    """Return (seconds the next preparation is expected to take, whether it compiles)."""
    path = _record_path()
    if path is None:
        return 1.0, False
    try:
        return float(path.read_text()), False
    except (OSError, ValueError):
        return COMPILE_ESTIMATE_S, True


def _record(seconds: float) -> None:
    path = _record_path()
    if path is not None:
        try:
            path.write_text(f'{seconds:.2f}\n')
        except OSError:
            pass


class Preparation:
    """``sim.prepare(max_speed_rad_s)`` running in a daemon thread (module docstring)."""

    def __init__(
        self, sim, max_speed_rad_s: float, clock: Callable[[], float] = time.monotonic
    ) -> None:
        self._clock = clock
        self.expected_s, self.compiles = expected_seconds()
        self.started_s = clock()
        self.finished_s: float | None = None
        self.error: BaseException | None = None
        self._thread = threading.Thread(
            target=self._run, args=(sim, max_speed_rad_s), name='rotor_vib prepare', daemon=True
        )
        self._thread.start()

    def _run(self, sim, max_speed_rad_s: float) -> None:
        try:
            sim.prepare(max_speed_rad_s)
        except BaseException as err:  # noqa: B902 - handed to the caller's thread, which raises
            self.error = err
        finally:
            self.finished_s = self._clock()
        if self.error is None:
            _record(self.finished_s - self.started_s)

    @property
    def done(self) -> bool:
        """Return True once ``prepare`` has returned or raised."""
        return self.finished_s is not None

    @property
    def elapsed_s(self) -> float:
        """Return the seconds since the start (until the end, once done)."""
        return (self.finished_s if self.done else self._clock()) - self.started_s

    def describe(self) -> str:
        """One line for a status message: what is being done and about how long is left."""
        if self.done:
            return f'prepared in {self.elapsed_s:.1f} s'
        what = (
            'compiling the stepping kernel (first start of this install)'
            if self.compiles
            else 'loading the compiled stepping kernel'
        )
        left = self.expected_s - self.elapsed_s
        when = (
            f'~{left:.0f} s left'
            if left >= 1.0
            else f'longer than the {self.expected_s:.1f} s expected (a busy machine?)'
        )
        return f'preparing: {what}, {self.elapsed_s:.0f} s so far, {when}'
