"""Where the stepping kernel's time goes, phase by phase (``rotor-vib bench --profile``).

Both compiled kernels: the Newmark one (``newmark``) and the exponential one (``modal``,
:mod:`rotor_vib_node.solver.modalkernel`), each by the same means.

The kernel's source (:mod:`rotor_vib_node.solver.fastkernel`) marks its phases with comment lines
``# phase: NAME``. This module compiles an instrumented copy of it: each marker becomes a read of
the CPU's cycle counter (``llvm.readcyclecounter``, ~20 cycles) that charges the cycles since the
last marker to the phase that was running, so the shipped kernel carries no instrumentation at
all. An engine run on the copy then reports cycles per step per phase; they are scaled to
microseconds by the run's wall time (the kernel's share, the rest being Python between frames),
so the figures hold whatever the clock's frequency.

What it reports is what it measured: the markers cost a little themselves (the instrumented
kernel's wall time is printed beside the plain one's).
"""

from __future__ import annotations

import importlib.util
import inspect
from pathlib import Path
import re
import sys
import tempfile
import time

import numpy as np

from . import engine as engine_module
from . import fastkernel
from . import modal as modal_module
from . import modalkernel
from .. import jit
from ..errors import RotorVibError

if jit.HAVE_NUMBA:
    from llvmlite import ir
    from numba.core import cgutils, types
    from numba.extending import intrinsic

    @intrinsic
    def _cycles(typingctx):
        """Read the CPU's cycle counter (``llvm.readcyclecounter``)."""

        def codegen(context, builder, signature, args):
            fnty = ir.FunctionType(ir.IntType(64), [])
            fn = cgutils.get_or_insert_function(builder.module, fnty, 'llvm.readcyclecounter')
            return builder.call(fn, [])

        return types.int64(), codegen

    @jit.njit(inline=True)
    def _mark(prof, k):
        """Charge the cycles since the last mark to the running phase; phase k runs now."""
        t = float(_cycles())
        prof[int(prof[-1])] += t - prof[-2]
        prof[-2] = t
        prof[-1] = k

    @jit.njit(inline=True)
    def _start(prof, k):
        """Start counting (a call's first marker): phase k runs now."""
        prof[-2] = float(_cycles())
        prof[-1] = k


MARKER = re.compile(r'^(?P<indent>\s*)# phase: (?P<name>.+?)\s*$')
OUTSIDE = 'outside the kernel (Python)'
# kind -> (the kernel's module, its stepping function, the module that calls it by that name)
KERNELS = {
    'newmark': (fastkernel, 'run_steps', engine_module),
    'modal': (modalkernel, 'run_modal_steps', modal_module),
}


def phases(kind: str = 'newmark') -> list[str]:
    """Return a kernel's phase names in the order of their markers (each once)."""
    names: list[str] = []
    for line in inspect.getsource(KERNELS[kind][0]).splitlines():
        m = MARKER.match(line)
        if m and m['name'] not in names:
            names.append(m['name'])
    return names


def instrumented_source(kind: str = 'newmark') -> tuple[str, list[str]]:
    """Return the source of the instrumented kernel module and its phase names.

    Every marker becomes ``_mark(prof, k)``; the stepping function gains a last argument
    ``prof`` (after ``cfg``; a float array: per phase the cycles, then the running phase and the
    last counter reading) and closes the running phase before it returns.
    """
    module, func, _ = KERNELS[kind]
    names = phases(kind)
    out = []
    in_run = started = False
    for line in inspect.getsource(module).splitlines():
        m = MARKER.match(line)
        if line.startswith(f'def {func}('):
            in_run = True
            if line.endswith('cfg):'):  # the signature on one line
                line = line[:-len('cfg):')] + 'cfg, prof):'
        elif line.startswith('def ') or line.startswith('@'):
            in_run = False
        if m:
            k = names.index(m['name'])
            call = '_start' if in_run and not started else '_mark'
            started = started or in_run
            out.append(f'{m["indent"]}{call}(prof, {k})')
            continue
        if in_run and line == '    cfg,':
            out.append(line)
            out.append('    prof,')
            continue
        r = re.match(r'^(\s*)return (.+)$', line)
        if in_run and r:
            out.append(f'{r[1]}_mark(prof, {len(names)})')
        out.append(line)
    text = '\n'.join(out) + '\n'
    header = 'from .kernel_profile import _mark, _start\n'
    # after the module's imports (the first definition)
    first = text.index('\n@njit\n')
    return text[:first] + '\n' + header + text[first:], names


def load_instrumented(kind: str = 'newmark'):
    """Compile the instrumented kernel of ``kind``; return (module, phase names).

    Its source goes beside the numba cache (:func:`rotor_vib_node.jit.cache_dir`, named by the
    sources' hash), rewritten only when it changes, so the compiled copy is cached too.
    """
    if not jit.HAVE_NUMBA:
        raise RotorVibError('the kernel profile needs numba (its cycle counter is LLVM code)')
    source, names = instrumented_source(kind)
    try:
        folder = jit.cache_dir() / 'profile'
        folder.mkdir(exist_ok=True)
    except OSError:
        folder = Path(tempfile.mkdtemp(prefix='rotor_vib_profile_'))
    base = KERNELS[kind][0].__name__.rsplit('.', 1)[-1]
    path = folder / f'{base}_profiled.py'
    if not path.exists() or path.read_text() != source:
        path.write_text(source)
    name = f'rotor_vib_node.solver._{base}_profiled'
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    module.__package__ = 'rotor_vib_node.solver'
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module, names


class Instrumented:
    """While entered, engines step with the instrumented kernel, charging ``prof``'s phases.

    ``cycles``: per phase, the cycles counted since the last :meth:`reset`; ``kernel_wall_s``:
    the wall time spent in the kernel meanwhile.
    """

    def __init__(self, kind: str = 'newmark'):
        self.kind = kind
        self.module, self.names = load_instrumented(kind)
        self.prof = np.zeros(len(self.names) + 3)
        self.kernel_wall_s = 0.0

    def reset(self) -> None:
        """Forget what was counted."""
        self.prof[:] = 0.0
        self.kernel_wall_s = 0.0

    @property
    def cycles(self) -> np.ndarray:
        """Return the cycles per phase (in the order of :attr:`names`)."""
        return self.prof[: len(self.names)].copy()

    def _run_steps(self, *args):
        t0 = time.perf_counter()
        try:
            return getattr(self.module, KERNELS[self.kind][1])(*args, self.prof)
        finally:
            self.kernel_wall_s += time.perf_counter() - t0

    def __enter__(self):
        module, func, caller = KERNELS[self.kind]
        setattr(caller, func, self._run_steps)
        return self

    def __exit__(self, *exc):
        module, func, caller = KERNELS[self.kind]
        setattr(caller, func, getattr(module, func))
        return False


def profile_simulation(make_sim, seconds: float = 0.05) -> dict:
    """Return the per-phase cost (us a step) of a simulation's kernel, and the Python's.

    ``make_sim()`` returns a fresh :class:`~rotor_vib_node.solver.simulation.Simulation`; it is
    run for ``seconds`` to warm up, then timed plain (three times, the median) and instrumented for
    ``seconds`` each; its engine says which kernel (``kind``).
    """
    sim = make_sim()
    probe = Instrumented('modal' if isinstance(sim.engine, modal_module.ModalEngine)
                         else 'newmark')
    n = int(round(seconds / sim.h))
    sim.run_steps(n)  # warm-up: compile, caches
    sim.take_sensor_batches()
    walls = []
    for _ in range(3):  # the plain kernel: median of three (the machine's speed varies)
        t0 = time.perf_counter()
        sim.run_steps(n)
        walls.append(time.perf_counter() - t0)
        sim.take_sensor_batches()
    plain = float(np.median(walls))
    with probe:
        sim.run_steps(max(1, n // 10))  # compiles the instrumented kernel
        sim.take_sensor_batches()
        probe.reset()
        t0 = time.perf_counter()
        sim.run_steps(n)
        wall = time.perf_counter() - t0
    sim.take_sensor_batches()
    cycles = probe.cycles
    # cycles to seconds by the kernel's own wall time; the rest of the run's wall time is Python
    per_cycle = probe.kernel_wall_s / max(float(np.sum(cycles)), 1.0)
    us = {name: cycles[k] * per_cycle / n * 1e6 for k, name in enumerate(probe.names)}
    us[OUTSIDE] = max(0.0, wall - probe.kernel_wall_s) / n * 1e6
    return {
        'kernel': probe.kind,
        'steps': n,
        'internal_step_s': sim.h,
        'dof': sim.engine.n,
        'us_per_step_plain': plain / n * 1e6,
        'us_per_step_instrumented': wall / n * 1e6,
        'phases_us': us,
    }
