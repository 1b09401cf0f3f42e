"""What every kind of nonlinear support element provides, and the kernel's layout.

An element acts between two points of a support (see
:class:`~rotor_vib_node.model.definition.Support`): the shaft ``journal``, the damper ``ring``, or
the ``ground`` (the housing, fixed). Its force ``F`` on the first point is a function of the
relative displacement ``d = q_a - q_b`` and velocity ``d'`` (x, y, m and m/s) and, for elements
with rolling parts, of a rotating angle (a cage); the second point receives ``-F``. In eq. (12) the
element appears as the internal force ``f_nl = -F`` on ``a`` and ``+F`` on ``b``.

A kind is one module in this package that defines a subclass of :class:`ElementKind` and lists it
in ``KINDS`` of ``__init__.py``. The subclass owns:

* ``key``: its YAML key inside a support, and ``parse(fields) -> params`` (a frozen dataclass, SI
  units);
* the linearisation the linear analyses use: ``linear_stiffness_N_m(params)``, and whether the
  element takes over the support's linear ring damping in the transient model
  (``replaces_support_damping``);
* ``contact_clearance(params)``: the hard one-sided contact it closes, if any (where the
  exponential engine steps at half its step);
* ``reference_force(params, d, d_dot, phase, velocity_weight)``: the documented force and its
  tangent, the reference the compiled kernel is tested against (``phase``: the element's row of
  the phase table below);
* ``pack(params)``: its row of the kernel's parameter table, the columns named by module constants;
* ``kernel_force``: the same force in compiled scalar form (a :func:`rotor_vib_node.jit.njit`
  function with the signature of :func:`kernel_force_signature`); ``code`` selects it in
  :func:`rotor_vib_node.solver.kernel.element_force`, the one place the kernel dispatches on kinds.

Kernel layout (one row per element, in the order of ``RotorSystem.elements``; float64 unless
stated): ``ek`` (ne,) int kind code; ``ed`` (ne, 4) int positions of (a_x, a_y, b_x, b_y) in the
compact vector of nonlinear DOFs, ``-1`` for ground; ``ep`` (ne, N_PARAMETERS_MAX) parameters;
``ea`` (ne, 2) int indices of the element's rotating angles in the angle array (``-1``: none;
a kind has as many as ``angle_ratios`` returns, at most two); ``en`` (ne,) int number of equally
spaced rolling elements whose cos/sin the kernel tabulates once per step from the first angle
(``0``: none).

Per step the kernel fills, beside the cos/sin table ``trig``, a phase table ``eph`` (ne,
N_PHASE): for each element with rotating angles, its first and second angle and the shaft's spin
angle at the step's end and their increments over the step (columns ``CAGE``, ``CAGE_STEP``,
``SPIN``, ``SPIN_STEP``, ``SHAFT``, ``SHAFT_STEP``; for a ball bearing: the cage, a ball's spin
about its own axis, the shaft). A force that changes within a step faster than the step resolves
(a ball crossing a spall) integrates over the step with them.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from ...validation import Fields

JOURNAL, RING, GROUND = 'journal', 'ring', 'ground'
# the widest parameter row of any kind; a kind with more columns raises this (checked by the
# registry)
N_PARAMETERS_MAX = 16
# columns of the phase table (module docstring)
CAGE, CAGE_STEP, SPIN, SPIN_STEP, SHAFT, SHAFT_STEP = range(6)
N_PHASE = 6


class ElementKind:
    """Base of the support element kinds (module docstring).

    Subclasses set the class attributes and implement the methods marked 'required'.
    """

    key: ClassVar[str]  # YAML key inside a support
    code: ClassVar[int]  # kernel dispatch code, unique
    between: ClassVar[tuple[str, str]]  # (a, b): JOURNAL/RING/GROUND
    required: ClassVar[bool] = False  # every support must have one
    placed_by_faults: ClassVar[bool] = False  # not in a support's YAML: a fault places it
    replaces_support_damping: ClassVar[bool] = False
    n_columns: ClassVar[int]  # length of the packed parameter row

    def parse(self, f: Fields) -> Any:
        """Return the validated parameters (SI units) from the element's YAML (required)."""
        raise NotImplementedError

    def linear_stiffness_N_m(self, params) -> float:
        """Isotropic stiffness between a and b for the linear analyses.

        Used by the eigenvalues, the Campbell diagram and Rayleigh damping.
        """
        return 0.0

    def angle_ratios(self, params) -> tuple[float, ...]:
        """Speeds of the element's rotating angles / shaft speed (at most two; none: empty).

        The first is the one the rolling elements are tabulated from (a cage).
        """
        return ()

    def rolling_elements(self, params) -> int:
        """How many equally spaced rolling elements share the rotating angle (0: none)."""
        return 0

    def contact_clearance(self, params) -> tuple[float, float, float] | None:
        """Return the hard one-sided contact the element closes, or None (the default: none).

        ``(clearance_m, offset_x_m, offset_y_m)``: the contact closes where the relative
        displacement's distance from the offset reaches the clearance. Hard: its force rises over
        a few microseconds, faster than the exponential engine's step resolves (a damper ring on
        its housing: ``5e10 N/m^1.5`` against 0.2 kg, about 7 kHz), so that engine steps frames
        near it at half its step (:meth:`rotor_vib_node.solver.modal.ModalEngine.frame_level`).
        Not a rub: its ``5e7 N/m`` against a shaft station's kilograms rings at well under
        1 kHz, resolved at the step (the rub's fault case against the Newmark reference,
        ``tests/test_modal.py``).
        """
        return None

    def reference_force(
        self,
        params,
        d: np.ndarray,
        d_dot: np.ndarray,
        phase: np.ndarray,
        velocity_weight: float,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Return the force on a, ``F`` (2,), and its tangent (required).

        The tangent is ``dF/dd + velocity_weight dF/dd'`` (2, 2); ``phase`` is the element's row
        of the phase table (module docstring).
        """
        raise NotImplementedError

    def pack(self, params) -> list[float]:
        """Return the element's kernel parameter row (required).

        ``n_columns`` numbers, the module's column constants.
        """
        raise NotImplementedError

    @staticmethod
    def kernel_force(par, trig, eph, e, dx, dy, vx, vy):
        """Compute the force in compiled form (required): see :func:`kernel_force_signature`."""
        raise NotImplementedError


def kernel_force_signature(par, trig, eph, e, dx, dy, vx, vy):
    """Return the contract of every kind's compiled ``kernel_force``.

    This function only documents it.

    ``par`` (ne, N_PARAMETERS_MAX): the kernel's parameter table, ``trig`` (ne, 2, n): cos and sin
    of the rolling elements' angles (tabulated once per step), ``eph`` (ne, N_PHASE): the phase
    table (module docstring), ``e``: the element's row in all three
    (whole tables and a row index, not row views: a view costs reference counting in every Newton
    iteration); ``dx, dy, vx, vy``: relative displacement and velocity ``a - b``. Returns ten
    floats: ``Fx, Fy`` on a, ``dF/dd`` as ``kxx, kxy, kyx, kyy`` (kxy = dFx/ddy) and ``dF/dd'`` as
    ``cxx, cxy, cyx, cyy``.
    """
    raise NotImplementedError
