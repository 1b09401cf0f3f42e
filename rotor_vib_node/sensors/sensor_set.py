"""A sensor set (the package docstring): its kinds and parsing.

And the stream that runs it beside a simulation.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .accelerometer import Accelerometer
from .base import Channel, SensorKind
from .keyphasor import Keyphasor, Tach
from .probe import Probe
from ..batches import SensorBatch
from ..errors import ConfigError
from ..sampling import Decimator, internal_step
from ..validation import Fields

KINDS: tuple[SensorKind, ...] = (Accelerometer(), Probe(), Keyphasor(), Tach())
BY_KEY = {k.key: k for k in KINDS}


@dataclass
class SensorSet:
    """The sensors of one run, validated against its model."""

    rate_hz: float
    seed: int
    sensors: list[tuple[SensorKind, Any, str]]  # (kind, params, YAML path)
    config: dict = field(default_factory=dict)  # as given (for a bag's custom_data)
    steps_per_sample: int | None = None  # at least; None: the engine's own (internal_step)
    noise_scale: float = 1.0

    def internal_step(self, requested_step_s: float, engine_steps: int = 2) -> tuple[float, int]:
        """Return the internal step (s) and the steps a sensor sample (module docstring).

        At least ``steps_per_sample`` steps a sample if given, else ``engine_steps`` (the Newmark
        engines' 2; the exponential engine's 1, ``simulation.sensor_steps``).
        """
        least = engine_steps if self.steps_per_sample is None else self.steps_per_sample
        return internal_step(self.rate_hz, requested_step_s, least)

    @property
    def channels(self) -> list[Channel]:
        """Return every channel, in the order of the sensors."""
        return [c for kind, p, _ in self.sensors for c in kind.channels(p)]

    def displacement_dofs(self, model) -> list[int]:
        """Return the full-order DOFs whose displacements the sensors read (each once)."""
        out: list[int] = []
        for kind, p, _ in self.sensors:
            out += [d for d in kind.displacement_dofs(p, model) if d not in out]
        return out

    def acceleration_dofs(self, model) -> list[int]:
        """Return the full-order DOFs whose accelerations the sensors read (each once)."""
        out: list[int] = []
        for kind, p, _ in self.sensors:
            out += [d for d in kind.acceleration_dofs(p, model) if d not in out]
        return out

    def check_step(self, h: float, source: str) -> None:
        """Refuse sensors the internal step cannot carry (an accelerometer's resonance)."""
        for kind, p, path in self.sensors:
            check = getattr(kind, 'check_step', None)
            if check is not None:
                check(f'{path}.resonance_hz', source, p, h)


def parse_sensors(data: Any, source: str, model) -> SensorSet | None:
    """Return the validated ``sensors`` mapping (module docstring), or None if there is none."""
    if data is None:
        return None
    top = Fields(data, source, 'sensors')
    rate = top.number('rate_hz', 25600.0, positive=True, maximum=1e6)
    seed = top.integer('seed', 1, minimum=0)
    steps = (top.integer('steps_per_sample', minimum=1, maximum=64)
             if 'steps_per_sample' in data else None)
    noise_scale = top.number('noise_scale', 1.0, nonnegative=True, maximum=1e6)
    sensors = []
    names: set[str] = set()
    for f in top.subs('channels', allow_empty=False):
        key = f.text('type', choices=tuple(BY_KEY))
        name = f.text('name')
        if name in names:
            raise ConfigError(source, f.field('name'), f'a second channel named {name!r}')
        names.add(name)
        kind = BY_KEY[key]
        sensors.append((kind, kind.parse(f, model, name), f.path))
        f.done()
    top.done()
    return SensorSet(rate, seed, sensors, dict(data), steps, noise_scale)


def sensors_from_yaml(text: str, source: str, model) -> SensorSet | None:
    """Return the sensor set of a YAML text: a file with a ``sensors:`` mapping, or the mapping.

    None for empty text (the node's ``sensors_file`` / ``sensors_yaml``).
    """
    from ..validation import parse_yaml

    if not text.strip():
        return None
    data = parse_yaml(text, source)
    if isinstance(data, dict) and 'sensors' in data:
        data = data['sensors']
    return parse_sensors(data, source, model)


class ScaledNoise:
    """A random generator whose normal draws are scaled (``noise_scale``: every noise density)."""

    def __init__(self, rng: np.random.Generator, scale: float):
        self.rng, self.scale = rng, scale

    def standard_normal(self, n: int) -> np.ndarray:
        """Return n standard normal draws times the scale."""
        return self.rng.standard_normal(n) * self.scale


class SensorStream:
    """A sensor set run beside a simulation (module docstring); restart it after a state reset.

    ``push(disp, acc, speed, angle)`` takes internal-step samples (columns of ``disp`` and ``acc``
    in the order of :meth:`SensorSet.displacement_dofs` and :meth:`SensorSet.acceleration_dofs`,
    the first sample being the stream's sample 0) and returns the completed sensor samples.
    """

    def __init__(self, sensors: SensorSet, model, h: float, factor: int, t0: float):
        self.set, self.h, self.factor = sensors, h, factor
        self.period = h * factor
        self.t0 = t0
        self.index_offset = 0
        disp, acc = sensors.displacement_dofs(model), sensors.acceleration_dofs(model)
        self._cols = []
        for kind, p, _ in sensors.sensors:
            self._cols.append(
                (
                    [disp.index(d) for d in kind.displacement_dofs(p, model)],
                    [acc.index(d) for d in kind.acceleration_dofs(p, model)],
                )
            )
        self._filtered = [kind.filtered(p) for kind, p, _ in sensors.sensors]
        self._channels = sensors.channels
        self._rng = ScaledNoise(np.random.default_rng(sensors.seed), sensors.noise_scale)
        self.restart(t0, 0)

    def restart(self, t0: float, index_offset: int) -> None:
        """Start a new stream at ``t0`` whose first sample has index ``index_offset``."""
        self.t0, self.index_offset = t0, index_offset
        self._stages = [kind.stage(p, self.h, self.set.rate_hz) for kind, p, _ in self.set.sensors]
        n_f = sum(self._filtered) + 1  # + speed
        self.decimator = Decimator(self.factor, n_f, 1)

    def push(self, disp: np.ndarray, acc: np.ndarray, speed: np.ndarray, angle: np.ndarray):
        """Return the SensorBatch of the samples completed by these internal steps (or None)."""
        cols = []
        for (dc, ac), stage, filt in zip(self._cols, self._stages, self._filtered):
            if filt:
                cols.append(stage.internal(disp[:, dc], acc[:, ac], speed, angle))
        cols.append(np.asarray(speed, dtype=float))
        out_f, out_r, first = self.decimator.push(np.column_stack(cols), angle[:, None])
        n = len(out_f)
        if n == 0:
            return None
        speed_out, angle_out = out_f[:, -1], out_r[:, 0]
        channels = []
        k = 0
        for stage, filt in zip(self._stages, self._filtered):
            analog = None
            if filt:
                analog = out_f[:, k]
                k += 1
            channels.append(stage.output(analog, speed_out, angle_out, self._rng))
        ch = self._channels
        return SensorBatch(
            self.t0 + first * self.period,
            self.period,
            self.index_offset + first,
            [c.name for c in ch],
            [c.unit for c in ch],
            [c.kind for c in ch],
            np.column_stack(channels),
        )
