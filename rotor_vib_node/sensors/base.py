"""What every kind of sensor provides, and the electronics they share.

A sensor turns the model's physical signals at the internal step into what a data-acquisition
system records at the sensor rate, in two stages (:class:`~rotor_vib_node.sensors.SensorSet` runs
them and the anti-aliasing between):

1. ``internal(raw)``, at the internal step: the sensor's own dynamics and geometry on the engine's
   outputs (an accelerometer's mounted resonance on the casing's acceleration along its axis; a
   probe's shaft-to-casing gap with its runout). Returns the analog signal in SI units. Channels
   that must not be low-pass filtered (a keyphasor's pulses) are made at the sensor rate instead.
2. ``output(analog, raw_at_output, rng)``, at the sensor rate after the anti-alias filter: the
   electronics: noise (seeded), sensitivity to volts, the range (clipping) and the ADC
   (quantisation), back to the channel's unit.

A kind is one module of this package with a subclass of :class:`SensorKind` listed in ``KINDS``
(``__init__.py``); it owns its YAML schema (``parse``), what it needs from the engine
(``displacement_dofs``, ``acceleration_dofs``) and its stages. Units on the channels: ``m/s^2``
(accelerometers), ``m`` (probes: the gap's change toward the probe, from the ADC's volts), ``V``
(keyphasor), ``rad/s`` (tach).
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any, ClassVar

import numpy as np

from ..errors import ConfigError
from ..validation import Fields

STANDARD_GRAVITY = 9.80665  # m/s^2 per g


@dataclass(frozen=True)
class Channel:
    """One recorded channel: its name, unit and the kind of sensor that makes it."""

    name: str
    unit: str
    kind: str


@dataclass(frozen=True)
class Adc:
    """A converter: full-scale range +-range_V, ``bits`` (0: ideal, no quantisation)."""

    range_V: float
    bits: int

    def convert(self, volts: np.ndarray) -> np.ndarray:
        """Return the volts clipped to the range and quantised to the converter's step."""
        v = np.clip(volts, -self.range_V, self.range_V)
        if self.bits:
            step = 2.0 * self.range_V / 2**self.bits
            v = np.clip(np.round(v / step) * step, -self.range_V, self.range_V - step)
        return v


def parse_adc(f: Fields, range_V: float) -> Adc:
    """Return the ADC of a sensor's fields (``adc_bits``, default 24; 0 for an ideal one)."""
    return Adc(range_V, f.integer('adc_bits', 24, minimum=0, maximum=32))


def white_noise(rng: np.random.Generator, n: int, density: float, rate_hz: float) -> np.ndarray:
    """Return n samples of white noise of one-sided density ``density`` (unit / sqrt(Hz)).

    Band-limited to the sample rate's Nyquist: RMS ``density sqrt(rate / 2)``.
    """
    if density == 0.0:
        return np.zeros(n)
    return rng.standard_normal(n) * density * math.sqrt(0.5 * rate_hz)


def support_of(f: Fields, model, key: str = 'support') -> int:
    """Return the index of the support named by ``key``; else a ConfigError listing them."""
    names = [s.name for s in model.definition.supports]
    name = f.text(key)
    if name not in names:
        raise ConfigError(
            f.source, f.field(key), f'no support {name!r} (supports: {", ".join(names)})'
        )
    return names.index(name)


def direction(f: Fields, key: str = 'angle_deg') -> float:
    """Return a sensor's direction in the rotor's x-y plane (rad; ``x``, ``y`` or degrees)."""
    value = f.raw(key, 0.0)
    if value in ('x', 'y'):
        return 0.0 if value == 'x' else 0.5 * math.pi
    return math.radians(f.number(key, 0.0))


class SensorKind:
    """Base of the sensor kinds (module docstring)."""

    key: ClassVar[str]

    def parse(self, f: Fields, model, name: str) -> Any:
        """Return the validated parameters of one ``sensors`` entry."""
        raise NotImplementedError

    def channels(self, p) -> list[Channel]:
        """Return the channels this sensor records."""
        return [Channel(p.name, self.unit, self.key)]

    unit: ClassVar[str] = ''

    def displacement_dofs(self, p, model) -> list[int]:
        """Return the full-order DOFs whose displacement the internal stage reads."""
        return []

    def acceleration_dofs(self, p, model) -> list[int]:
        """Return the full-order DOFs whose acceleration the internal stage reads."""
        return []

    def filtered(self, p) -> bool:
        """Return whether the channel goes through the anti-alias filter (False: pulses)."""
        return True

    def stage(self, p, h: float, rate_hz: float):
        """Return a fresh (stateful) stage object: ``internal`` and ``output`` (module doc)."""
        raise NotImplementedError
