"""The registry of fault types and the set of faults a simulation carries.

The package docstring says what each family is.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import math
from typing import Any

from .base import Fault, FaultFrame, FaultType, parse_growth
from .bearing import BallSpall, InnerRaceSpall, OuterRaceSpall
from .crack import BreathingCrack, crack_placement
from .damper import DamperWear, OilLoss, SpringCrack
from .rub import RubFault, station_dofs
from .unbalance import UnbalanceChange
from ...errors import ConfigError
from ...validation import Fields

FAULT_TYPES: dict[str, FaultType] = {
    t.key: t
    for t in (
        OuterRaceSpall(),
        InnerRaceSpall(),
        BallSpall(),
        UnbalanceChange(),
        OilLoss(),
        DamperWear(),
        SpringCrack(),
        RubFault(),
        BreathingCrack(),
    )
}
SHARED_FIELDS = ('type', 'name', 'location', 'severity', 'onset_s', 'growth', 'seed')


def parse_fault(f: Fields, system) -> Fault:
    """Return one validated fault (``f``: its mapping; ``system``: the RotorSystem)."""
    key = f.text('type', choices=tuple(FAULT_TYPES))
    ftype = FAULT_TYPES[key]
    location = f.text('location')
    name = f.text('name', f'{key}@{location}')
    severity = f.number('severity', 1.0, positive=True)
    onset = f.number('onset_s', 0.0, nonnegative=True)
    growth = parse_growth(f.sub('growth') if f.has('growth') else Fields({}, f.source))
    f.raw('growth', None)
    seed = f.integer('seed', 0, minimum=0)
    params = ftype.parse(f, system)
    f.done()
    return Fault(ftype, name, location, severity, onset, growth, seed, params)


@dataclass(frozen=True)
class FaultTruth:
    """The ground truth of one fault at a time: what it is and how big, where, since when."""

    name: str
    fault_type: str
    location: str
    severity: float
    size: float
    size_unit: str
    onset_s: float
    active: bool
    frequencies_hz: dict[str, float]  # BPFO, BPFI, BSF, FTF of the bearing at location ({})


class FaultSet:
    """The faults of one simulation, evaluated per frame (:meth:`frame`) and as ground truth."""

    def __init__(self, faults: list[Fault]):
        names = [f.name for f in faults]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise ValueError(f'fault names must be unique: {", ".join(sorted(dup))}')
        self.faults = list(faults)
        self._key = None  # the last frame's severities (frame)
        self._base = None

    def __bool__(self) -> bool:
        """Return whether there is any fault."""
        return bool(self.faults)

    def frame(self, t_s: float, system, speed_rad_s: float = 0.0) -> FaultFrame:
        """Return what the faults do at time ``t_s`` and shaft speed (inactive ones: nothing).

        The part that depends on the severities (and on the spin, to 3 digits of tanh(speed) for a
        rub's slip) is kept from the last frame while they are unchanged: the same objects, which
        the engines recognise and do not apply again; what changes every frame (slip) is drawn
        anew.
        """
        severities = [f.severity_at(t_s) for f in self.faults]
        key = (tuple(severities), round(math.tanh(speed_rad_s), 3))
        if key != self._key:
            base = FaultFrame(speed_rad_s=speed_rad_s)
            for f, s in zip(self.faults, severities):
                if s > 0.0:
                    f.kind.apply(f, s, t_s, system, base)
            self._key, self._base = key, base
        frame = replace(self._base, angle_ratio_factors=None)
        for f, s in zip(self.faults, severities):
            if s > 0.0:
                f.kind.per_frame(f, s, t_s, system, frame)
        return frame

    def names(self) -> list[str]:
        """Return the faults' names."""
        return [f.name for f in self.faults]

    def merged(self, other: 'FaultSet') -> 'FaultSet':
        """Return these faults and ``other``'s; a name in both takes ``other``'s fault."""
        theirs = set(other.names())
        return FaultSet([f for f in self.faults if f.name not in theirs] + other.faults)

    def without(self, names) -> 'FaultSet':
        """Return the set less the named faults."""
        return FaultSet([f for f in self.faults if f.name not in set(names)])

    def rebased(self, t0_s: float) -> 'FaultSet':
        """Return the set with simulated time ``t0_s`` as the new zero (a state reset).

        Onsets move by ``-t0_s``: an active fault stays active at the same growth.
        """
        return FaultSet([replace(f, onset_s=f.onset_s - t0_s) for f in self.faults])

    def active_names(self, t_s: float) -> frozenset[str]:
        """Return the names of the faults active at ``t_s``."""
        return frozenset(f.name for f in self.faults if f.severity_at(t_s) > 0.0)

    def truth(self, t_s: float, speed_rad_s: float, system) -> list[FaultTruth]:
        """Return every fault's ground truth at ``t_s`` and the shaft speed."""
        out = []
        for f in self.faults:
            s = f.severity_at(t_s)
            size, unit = f.kind.size(f, s)
            freqs = {}
            support = getattr(f.params, 'support', None)
            if support is not None:
                bearing = system.model.definition.supports[support].ball_bearing
                freqs = bearing.frequencies_hz(speed_rad_s)
            truth = FaultTruth(
                f.name, f.kind.key, f.location, s, size, unit, f.onset_s, s > 0.0, freqs
            )
            out.append(truth)
        return out


def fault_list_from_yaml(text: str, source: str) -> list:
    """Return the fault list of a YAML text: a list, or a mapping with a ``faults:`` list."""
    from ...validation import parse_yaml

    data = parse_yaml(text, source) if text.strip() else []
    if isinstance(data, dict):
        data = data.get('faults') or []
    if data is None:
        data = []
    if not isinstance(data, list):
        raise ConfigError(source, 'faults', f'expected a list of faults, got {data!r}')
    return data


def fault_elements(items: Any, source: str, model, stations=(), path: str = 'faults') -> list:
    """Return the elements a simulation must be built with for these faults (and ``stations``).

    A rub at every station a ``rub`` fault names (and every station of ``stations``, the node's
    ``rub_stations``), inactive: ``(kind, params, (x, y) DOFs)`` for ``RotorSystem``. Errors name
    the field; the faults' other fields are checked by :func:`parse_faults`.
    """
    from ..supports.rub import Rub, RubKind

    dofs = []
    holder = Fields({path: items or []}, source)
    for f in holder.subs(path):
        if isinstance(f.data, dict) and f.data.get('type') == 'rub':
            dofs.append(station_dofs(f, model))
    for k, name in enumerate(stations):
        dofs.append(station_dofs(Fields({'location': name}, source, f'rub_stations[{k}]'), model))
    kind = RubKind()
    unique = list(dict.fromkeys(dofs))
    return [(kind, Rub(clearance_m=1.0), d) for d in unique]


def fault_cracks(items: Any, source: str, model, stations=(), path: str = 'faults') -> list:
    """Return the crack placements a simulation must be built with (one per cracked element).

    For every ``crack`` fault of ``items`` and every station of ``stations`` (the node's
    ``crack_stations``, where a crack may be injected later).
    """
    out = {}
    holder = Fields({path: items or []}, source)
    for f in holder.subs(path):
        if isinstance(f.data, dict) and f.data.get('type') == 'crack':
            placement = crack_placement(f, model)
            out.setdefault(placement.node, placement)
    for k, name in enumerate(stations):
        f = Fields({'location': name}, source, f'crack_stations[{k}]')
        placement = crack_placement(f, model)
        out.setdefault(placement.node, placement)
    return list(out.values())


def parse_faults(items: Any, source: str, system, path: str = 'faults') -> FaultSet:
    """Return the validated fault list (parsed YAML list); errors name the field."""
    if items is None:
        return FaultSet([])
    holder = Fields({path: items}, source)
    faults = [parse_fault(f, system) for f in holder.subs(path)]
    try:
        return FaultSet(faults)
    except ValueError as err:
        raise ConfigError(source, path, str(err)) from None


__all__ = [
    'FAULT_TYPES',
    'Fault',
    'FaultFrame',
    'FaultSet',
    'FaultTruth',
    'fault_cracks',
    'fault_elements',
    'fault_list_from_yaml',
    'parse_faults',
]
