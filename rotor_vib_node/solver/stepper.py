"""The stepping interface the simulation, the node and the benchmarks use; its engines.

A :class:`Stepper` owns the operators of one rotor and advances a :class:`RotorState` in place:

* ``initial_state(inputs, t0)``: at rest, with the acceleration the equation of motion gives at t0;
* ``advance(state, n_steps, inputs)``: ``n_steps`` internal steps of ``h``; returns an array
  (n_steps, n_out + 2): the output channels (``output_index`` into the full-order ``[q; a]``:
  indices ``n_dof + i`` are the acceleration of DOF i, after the displacements; each engine's own
  acceleration, Newmark's), the speed (rad/s) and the spin angle (rad) after each step; raises
  ``SolverFailure`` if a step does not converge even with halved steps;
* ``outputs(state)``: the output channels of a state (the sample at a stream's start);
* ``prepare(max_speed_rad_s)``: do now what would otherwise be done when a speed is first reached
  (the compiled engines factorise their Jacobian speed grid); returns how many are prepared;
* ``warm_up(inputs)``: load or compile what the first real frame would otherwise pay for;
* counters ``iterations`` and ``halvings`` (the most iterations of a step in the last call:
  ``state.iterations_last``); ``n`` (DOF stepped) and ``system``.

Engines (:func:`make_stepper`): "reduced" and "full" are
:class:`~rotor_vib_node.solver.engine.Engine` (compiled kernel, Craig-Bampton model or full order);
"reference" is :class:`ReferenceEngine` (:class:`~rotor_vib_node.solver.newmark.NewmarkSolver` step
by step, inputs evaluated at every step: the validated reference the others are tested against).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from .newmark import InputFn, Inputs, NewmarkSolver, RotorState, SolverSettings
from .system import RotorSystem
from ..model.assembly import RotorModel

ENGINES = ('reduced', 'full', 'reference', 'modal')


@dataclass(frozen=True)
class EngineOptions:
    """How an engine is built from a model: the one list of the engines' options.

    :class:`~rotor_vib_node.solver.engine.Engine`, :class:`ReferenceEngine`, :func:`make_stepper`
    and :class:`~rotor_vib_node.solver.simulation.Simulation` take one of these (or its fields as
    keywords, :func:`engine_options`).
    """

    maneuver_model: str = 'consistent'  # how the aircraft's motion enters (model.maneuver)
    origin_offset_m: Any = (0.0, 0.0, 0.0)  # rotor origin from the aircraft's centre of gravity
    settings: SolverSettings | None = None  # Newmark/Newton settings (None: the engine's own)
    unbalance_scale: float = 1.0  # factor on every disk's unbalance
    output_index: np.ndarray | None = None  # output channels in [q; a] (module doc; None: all q)
    fault_elements: tuple = ()  # nonlinear elements the faults add (RotorSystem)
    fault_cracks: tuple = ()  # breathing cracks the faults add (RotorSystem)
    cutoff_hz: float | None = None  # the reduced model's cut-off (None: its default)

    def system(self, model: RotorModel) -> RotorSystem:
        """Return the :class:`RotorSystem` of ``model`` with these options' maneuver and faults."""
        return RotorSystem(model, self.maneuver_model, self.origin_offset_m,
                           self.fault_elements, self.fault_cracks)


def engine_options(options: EngineOptions | None = None, **fields_) -> EngineOptions:
    """Return ``options`` (default: the defaults) with the fields named in ``fields_`` replaced.

    Raises TypeError naming an unknown field.
    """
    return replace(options or EngineOptions(), **fields_)


def split_output_index(index: np.ndarray, n_dof: int) -> tuple[np.ndarray, np.ndarray]:
    """Return the displacement DOFs and the acceleration DOFs of an output index (module doc)."""
    index = np.asarray(index, dtype=int)
    is_acc = index >= n_dof
    if np.any(np.diff(is_acc.astype(int)) < 0) or np.any(index < 0) or np.any(index >= 2 * n_dof):
        raise ValueError('output_index: DOFs of [q; a] (0 <= i < 2 n_dof), accelerations last')
    return index[~is_acc], index[is_acc] - n_dof


class Stepper:
    """Base of the engines (module docstring)."""

    system: RotorSystem
    h: float
    n: int
    iterations: int
    halvings: int

    def initial_state(self, inputs: Inputs, t0: float = 0.0) -> RotorState:
        """Return the state at rest at ``t0`` with the acceleration the equations give."""
        raise NotImplementedError

    def advance(self, st: RotorState, n_steps: int, inputs: InputFn) -> np.ndarray:
        """Advance ``st`` in place; return (n_steps, n_out + 2) outputs, speed, angle."""
        raise NotImplementedError

    def outputs(self, st: RotorState) -> np.ndarray:
        """Return the output channels of ``st``."""
        raise NotImplementedError

    def prepare(self, max_speed_rad_s: float) -> int:
        """Prepare up to ``max_speed_rad_s`` now; return how many Jacobians are prepared."""
        return 0

    def warm_up(self, st: RotorState, inputs: InputFn) -> None:
        """Run a few steps on a copy of ``st`` (the state is not changed)."""
        self.advance(st.copy(), 10, inputs)

    def apply_faults(self, frame) -> None:
        """Make the next frames step the rotor as a fault frame says (``model.faults.base``).

        Element parameters change in the system's kernel table; the linear parts (stiffness,
        unbalance, rotating-angle speeds) in each engine's own operators.
        """
        raise NotImplementedError


class ReferenceEngine(Stepper):
    """:class:`NewmarkSolver` behind the stepping interface.

    Full order, inputs evaluated at every step, Jacobians factorised when the speed moves (nothing
    to prepare). ``options``: :class:`EngineOptions` (``cutoff_hz`` unused), or its fields.
    """

    def __init__(
        self, model: RotorModel, h: float, options: EngineOptions | None = None, **fields_
    ):
        o = self.options = engine_options(options, **fields_)
        unbalance_scale, settings, output_index = o.unbalance_scale, o.settings, o.output_index
        self.system = o.system(model)
        self.system.unb_a = self.system.unb_a * unbalance_scale
        self.system.unb_b = self.system.unb_b * unbalance_scale
        self.solver = NewmarkSolver(self.system, settings)
        self._healthy = (
            self.system.unb_a.copy(),
            self.system.unb_b.copy(),
            self.solver._cage_ratios.copy(),
        )
        self.h = float(h)
        self.n = model.n_dof
        self.index = (
            np.arange(model.n_dof) if output_index is None else np.asarray(output_index, dtype=int)
        )
        self.q_index, self.a_index = split_output_index(self.index, model.n_dof)

    @property
    def iterations(self) -> int:
        """Return the Newton iterations so far."""
        return self.solver.stats.iterations

    @property
    def halvings(self) -> int:
        """Return the step halvings so far."""
        return self.solver.stats.halvings

    def initial_state(self, inputs: Inputs, t0: float = 0.0) -> RotorState:
        """Return :meth:`NewmarkSolver.initial_state`."""
        return self.solver.initial_state(inputs, t0)

    def outputs(self, st: RotorState) -> np.ndarray:
        """Return the output channels of ``st``."""
        return np.concatenate([st.q[self.q_index], st.a[self.a_index]])

    def advance(self, st: RotorState, n_steps: int, inputs: InputFn) -> np.ndarray:
        """Advance ``st`` in place by ``n_steps`` solver steps (``Stepper.advance``)."""
        out = np.empty((n_steps, len(self.index) + 2))
        most = 0
        for k in range(n_steps):
            new = self.solver.step(st, self.h, inputs)
            for f in fields(st):
                setattr(st, f.name, getattr(new, f.name))
            most = max(most, st.iterations_last)
            out[k, :-2] = self.outputs(st)
            out[k, -2] = st.speed_rad_s
            out[k, -1] = st.spin_angle_rad
        st.iterations_last = most  # as the compiled engines: the most of any step of the call
        return out

    def warm_up(self, st: RotorState, inputs: InputFn) -> None:
        """Nothing compiled beyond the force kernel, which the first step loads."""

    def apply_faults(self, frame) -> None:
        """Apply a fault frame (``Stepper.apply_faults``)."""
        sys_ = self.system
        sys_.apply_element_faults(frame)
        sys_.K_fault = frame.stiffness_N_m
        a, b, ratios = self._healthy
        if frame.unbalance is not None:
            a, b = a + frame.unbalance[0], b + frame.unbalance[1]
        sys_.unb_a, sys_.unb_b = a, b
        factors = frame.angle_ratio_factors
        self.solver._cage_ratios = ratios if factors is None else ratios * factors
        self.solver._ops_key = None  # the linear operators may have changed
