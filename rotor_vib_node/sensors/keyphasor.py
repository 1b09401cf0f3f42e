"""Once-per-revolution reference (keyphasor) and the speed (tach) channel.

Keyphasor: a probe at ``angle_deg`` over a notch at ``notch_deg`` on the shaft; its conditioned
output is ``pulse_V`` while the notch is under it, 0 V otherwise: high at the sensor's sample
``t`` when ``(psi(t) + notch - angle) mod 2 pi < width`` (``psi``: the engine's spin angle, the
integral of the speed). The pulses are not low-pass filtered (the anti-alias filter would smear
the edge): they are made from the exact angle at each sample, so a rising edge is at most one
sample late.

Tach: the spool speed (rad/s), through the anti-alias filter like the analog channels.

YAML::

    - {type: keyphasor, name: keyphasor, angle_deg: 0, notch_deg: 0, width_deg: 10, pulse_V: 5}
    - {type: tach, name: speed}
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from .base import direction, SensorKind
from ..validation import Fields

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class KeyphasorParams:
    """Validated fields (rad, V)."""

    name: str
    angle_rad: float
    notch_rad: float
    width_rad: float
    pulse_V: float


def pulses(p: KeyphasorParams, shaft_angle_rad: np.ndarray) -> np.ndarray:
    """Return the keyphasor's volts at these shaft angles (module docstring)."""
    rel = np.mod(np.asarray(shaft_angle_rad) + p.notch_rad - p.angle_rad, TWO_PI)
    return np.where(rel < p.width_rad, p.pulse_V, 0.0)


class KeyphasorStage:
    """Stateless: pulses from the angle at the sensor rate."""

    def __init__(self, p: KeyphasorParams):
        self.p = p

    def output(self, analog, speed, angle: np.ndarray, rng) -> np.ndarray:
        """Return the pulse train (V) at the samples' shaft angles."""
        return pulses(self.p, angle)


class Keyphasor(SensorKind):
    """A once-per-revolution reference (module docstring)."""

    key = 'keyphasor'
    unit = 'V'

    def parse(self, f: Fields, model, name: str) -> KeyphasorParams:
        """Return the validated keyphasor."""
        return KeyphasorParams(
            name=name,
            angle_rad=direction(f),
            notch_rad=math.radians(f.number('notch_deg', 0.0)),
            width_rad=math.radians(f.number('width_deg', 10.0, positive=True, maximum=180.0)),
            pulse_V=f.number('pulse_V', 5.0),
        )

    def filtered(self, p) -> bool:
        """Return False: pulses are made at the sensor rate from the exact angle."""
        return False

    def stage(self, p: KeyphasorParams, h: float, rate_hz: float) -> KeyphasorStage:
        """Return the stage."""
        return KeyphasorStage(p)


@dataclass(frozen=True)
class TachParams:
    """A speed channel: only its name."""

    name: str


class TachStage:
    """The filtered speed as it is."""

    def internal(self, disp, acc, speed: np.ndarray, angle) -> np.ndarray:
        """Return the speed (rad/s) at the internal step."""
        return np.asarray(speed, dtype=float)

    def output(self, analog: np.ndarray, speed, angle, rng) -> np.ndarray:
        """Return the speed (rad/s) at the sensor rate."""
        return analog


class Tach(SensorKind):
    """The spool speed channel (module docstring)."""

    key = 'tach'
    unit = 'rad/s'

    def parse(self, f: Fields, model, name: str) -> TachParams:
        """Return the tach."""
        return TachParams(name)

    def stage(self, p: TachParams, h: float, rate_hz: float) -> TachStage:
        """Return the stage."""
        return TachStage()
