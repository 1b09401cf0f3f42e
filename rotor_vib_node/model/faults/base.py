"""What every fault type provides, and the parts all faults share (schema, growth, frames).

A fault (YAML, in a scenario's or the node's ``faults:`` list)::

    - type: outer_race_spall        # a key of FAULT_TYPES
      name: left_spall              # optional; default "<type>@<location>"
      location: left                # a support, station, disk or element, by the type
      severity: 1.0                 # dimensionless size factor (the type says what it scales)
      onset_s: 2.0                  # simulation time it appears
      growth: {law: linear, rate_per_s: 0.1, max_factor: 3.0}   # default {law: constant}
      seed: 7                       # where the type draws random numbers (slip)
      ...                           # the type's own fields

The growth law gives the factor ``g(tau)`` on the severity at ``tau = t - onset`` (0 before the
onset): ``constant`` 1; ``linear`` ``1 + rate tau``; ``exponential`` ``exp(rate tau)``; ``ramp``
``min(1, tau / duration_s)`` (a drift from nothing); all capped at ``max_factor``. The current
severity is ``severity g(tau)``.

A type (:class:`FaultType`) owns its ``parse`` (the type's fields, validated against the rotor),
and ``apply(fault, severity, t_s, system, frame)``: what the fault does at a severity and time
``t_s`` on the ``system`` (:class:`~rotor_vib_node.solver.system.RotorSystem`), written into a
:class:`FaultFrame` (changed element parameters, extra stiffness, extra unbalance, cage-speed
factors) that :class:`~rotor_vib_node.model.faults.fault_set.FaultSet` builds for each frame and
the engines apply (``Stepper.apply_faults``, :mod:`rotor_vib_node.solver.stepper`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import Any, ClassVar

import numpy as np

from ...errors import ConfigError
from ...validation import Fields

GROWTH_LAWS = ('constant', 'linear', 'exponential', 'ramp')


_MASK64 = (1 << 64) - 1


def seeded_uniform(seed: int, index: int) -> float:
    """Return a uniform number in [-1, 1) that depends only on (seed, index): reproducible draws.

    SplitMix64 (Steele, Lea & Flood, OOPSLA 2014) of the pair, a counter-based generator: the draw
    for frame ``index`` needs no state and no generator object. About 1 us (a
    ``numpy.random.default_rng`` per draw costs 24 us, 2.4 % of a 1 ms real-time frame).
    """
    z = (int(seed) * 0x9E3779B97F4A7C15 + int(index) * 0xD1B54A32D192ED03 + 0x9E3779B97F4A7C15)
    z &= _MASK64
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK64
    z ^= z >> 31
    return (z >> 11) * (2.0 / (1 << 53)) - 1.0


@dataclass(frozen=True)
class Growth:
    """A growth law (module docstring)."""

    law: str = 'constant'
    rate_per_s: float = 0.0
    duration_s: float = 0.0
    max_factor: float = math.inf

    def factor(self, tau_s: float) -> float:
        """Return g(tau): the severity factor ``tau`` seconds after the onset (0 before)."""
        if tau_s < 0.0:
            return 0.0
        if self.law == 'linear':
            g = 1.0 + self.rate_per_s * tau_s
        elif self.law == 'exponential':
            g = math.exp(min(700.0, self.rate_per_s * tau_s))
        elif self.law == 'ramp':
            g = min(1.0, tau_s / self.duration_s)
        else:
            g = 1.0
        return max(0.0, min(g, self.max_factor))


def parse_growth(f: Fields) -> Growth:
    """Return the validated growth law of a fault's ``growth`` mapping."""
    law = f.text('law', 'constant', choices=GROWTH_LAWS)
    rate = f.number('rate_per_s', 0.0) if law in ('linear', 'exponential') else 0.0
    if law in ('linear', 'exponential') and not f.has('rate_per_s'):
        raise ConfigError(f.source, f.field('rate_per_s'), f'missing (the {law} law needs it)')
    duration = f.number('duration_s', positive=True) if law == 'ramp' else 0.0
    cap = f.number('max_factor', math.inf, positive=True) if f.has('max_factor') else math.inf
    f.done()
    return Growth(law, rate, duration, cap)


@dataclass(frozen=True)
class Fault:
    """One validated fault: the shared fields and the type's parameters."""

    kind: 'FaultType'
    name: str
    location: str
    severity: float
    onset_s: float
    growth: Growth
    seed: int
    params: Any

    def severity_at(self, t_s: float) -> float:
        """Return the current severity, ``severity g(t - onset)`` (0 before the onset)."""
        return self.severity * self.growth.factor(t_s - self.onset_s)


@dataclass
class FaultFrame:
    """What the active faults do during one frame, relative to the healthy rotor.

    ``element_params``: element index (``RotorSystem.elements``) -> its parameters now;
    ``stiffness_N_m``: full-order stiffness added to K (n_dof square) or None; ``unbalance``:
    extra unbalance shape vectors (a, b) per unit Omega^2 (``RotorModel.unbalance_vector``) or
    None; ``angle_ratio_factors``: factor on each rotating angle's speed (slot order), 1 healthy.
    """

    element_params: dict[int, Any] = field(default_factory=dict)
    speed_rad_s: float = 0.0  # the shaft speed of the frame (a rub's friction needs the slip)
    # crack index (RotorSystem.cracks) -> (stiffness loss r, breathing code, crack angle, load
    # angle); absent: the crack is closed (healthy)
    crack_params: dict[int, tuple] = field(default_factory=dict)
    stiffness_N_m: np.ndarray | None = None
    unbalance: tuple[np.ndarray, np.ndarray] | None = None
    angle_ratio_factors: np.ndarray | None = None

    def add_stiffness(self, n_dof: int, dofs, k: np.ndarray, to=None) -> None:
        """Add the 2 x 2 stiffness ``k`` between (x, y) DOFs ``dofs`` and ``to`` (or ground)."""
        if self.stiffness_N_m is None:
            self.stiffness_N_m = np.zeros((n_dof, n_dof))
        self.stiffness_N_m[np.ix_(dofs, dofs)] += k
        if to is not None:
            to = list(to)
            self.stiffness_N_m[np.ix_(to, to)] += k
            self.stiffness_N_m[np.ix_(dofs, to)] -= k
            self.stiffness_N_m[np.ix_(to, dofs)] -= k

    def add_unbalance(self, a: np.ndarray, b: np.ndarray) -> None:
        """Add unbalance shape vectors."""
        if self.unbalance is None:
            self.unbalance = (a.copy(), b.copy())
        else:
            self.unbalance = (self.unbalance[0] + a, self.unbalance[1] + b)


class FaultType:
    """Base of the fault types (module docstring); subclasses set ``key`` and implement both."""

    key: ClassVar[str]
    locates: ClassVar[str]  # 'support', 'disk', 'station' (documentation and error messages)

    def parse(self, f: Fields, system) -> Any:
        """Return the type's validated parameters (``system``: the RotorSystem it acts on)."""
        raise NotImplementedError

    def apply(self, fault: Fault, severity: float, t_s: float, system, frame: FaultFrame) -> None:
        """Write what ``fault`` does at ``severity`` (> 0) into ``frame``."""
        raise NotImplementedError

    def per_frame(self, fault: Fault, severity: float, t_s: float, system, frame) -> None:
        """Write what changes every frame at a constant severity (slip) into ``frame``.

        ``apply`` is only called when a severity changed; this, every frame.
        """

    def size(self, fault: Fault, severity: float) -> tuple[float, str]:
        """Return the fault's current physical size and its unit (for the ground truth)."""
        return severity, ''


def support_index(f: Fields, system, key: str = 'location') -> int:
    """Return the index of the support named by field ``key``; else a ConfigError listing them."""
    name = f.text(key)
    names = [s.name for s in system.model.definition.supports]
    if name not in names:
        raise ConfigError(
            f.source, f.field(key), f'no support {name!r} (supports: {", ".join(names)})'
        )
    return names.index(name)


def station_node(f: Fields, model) -> int:
    """Return the node of the station named by ``location``; else a ConfigError listing them."""
    from ..definition import Location

    name = f.text('location')
    stations = model.definition.stations
    if name not in stations:
        raise ConfigError(
            f.source, f.field('location'), f'no station {name!r} (stations: {", ".join(stations)})'
        )
    return model.resolve(Location(station=name))


def element_index(system, support: int, kind_key: str) -> int | None:
    """Return the index in ``system.elements`` of a support's element of a kind, or None."""
    for i, e in enumerate(system.elements):
        if e.support == support and e.kind.key == kind_key:
            return i
    return None
