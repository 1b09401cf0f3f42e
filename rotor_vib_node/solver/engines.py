"""The engines by name: :func:`make_stepper` (a scenario's ``solver.engine``, a node's ``engine``).

"reduced" and "full": :class:`~rotor_vib_node.solver.engine.Engine` (Newmark-NR, compiled; the
Craig-Bampton model or full order); "reference": :class:`~rotor_vib_node.solver.stepper.
ReferenceEngine` (the validated reference, step by step); "modal": :class:`~rotor_vib_node.solver.
modal.ModalEngine` (the exponential integrator on the Craig-Bampton model).
"""

from __future__ import annotations

from .engine import Engine
from .modal import ModalEngine
from .stepper import engine_options, EngineOptions, ENGINES, ReferenceEngine, Stepper
from ..model.assembly import RotorModel


def make_stepper(
    engine: str, model: RotorModel, h: float, options: EngineOptions | None = None, **fields_
) -> Stepper:
    """Return the engine named ``engine`` (one of ENGINES; module docstring).

    ``options``: :class:`~rotor_vib_node.solver.stepper.EngineOptions`, or its fields as keywords
    (``cutoff_hz`` is the reduced model's; the full-order engines have none).
    """
    if engine not in ENGINES:
        raise ValueError(f'engine must be one of {", ".join(ENGINES)}, got {engine!r}')
    o = engine_options(options, **fields_)
    if engine == 'reference':
        return ReferenceEngine(model, h, o)
    if engine == 'modal':
        return ModalEngine(model, h, o)
    return Engine(model, h, o, reduced=engine == 'reduced')


def resolve_engine(engine: str, sensors=None) -> str:
    """Return the engine ``engine`` names: ``auto`` is ``modal`` with sensors, else ``reduced``.

    The exponential engine does not warp the sensors' band (doc/realtime.md); without sensors the
    Newmark engine (the paper's method, validated against it) stays the default.
    """
    if engine == 'auto':
        return 'modal' if sensors is not None else 'reduced'
    return engine
