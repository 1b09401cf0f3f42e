"""Virtual sensors: casing accelerometers, proximity probes, keyphasor, tach (``sensors:``).

A scenario's (or the node's) ``sensors`` mapping::

    sensors:
      rate_hz: 25600          # the sensor rate: 12000, 25600, 48000, 51200 ... (datasets' rates)
      seed: 1                 # the noise's (reproducible)
      noise_scale: 1.0        # a factor on every channel's noise density (datasets' noise axis)
      steps_per_sample: 2     # internal steps a sample, at least (default: the engine's own)
      channels:
        - {type: accelerometer, name: acc_left_y, support: left, angle_deg: y}
        - {type: probe, name: prox_left_x, station: bearing_left, mount: left, angle_deg: 45}
        - {type: keyphasor, name: keyphasor}
        - {type: tach, name: speed}

The kinds (one module each, :mod:`~rotor_vib_node.sensors.base`): :mod:`.accelerometer`,
:mod:`.probe`, :mod:`.keyphasor` (keyphasor and tach). :class:`SensorStream` runs a set beside a
simulation: the sensors' internal stages at the internal step, the anti-alias decimation of
:mod:`rotor_vib_node.sampling` to the sensor rate, the electronics there; out come
:class:`~rotor_vib_node.batches.SensorBatch` es.

Rates and steps. The internal step divides the sensor period in ``steps_per_sample`` or more, at
most the requested step. Its default is the engine's: with the Newmark engines 2, so 25.6 kHz
runs at 1 / 51200 s (19.5 us) and 51.2 kHz at 1 / 102400 s (9.8 us); the anti-alias filter passes
0.4 x the sensor rate (10.2 and 20.5 kHz), so the band that reaches the output is at most a fifth
of the internal rate, where Newmark's period error is under 7 % (tested: the accelerometer's
spectrum converges with the step). The exponential engine does not warp the band at any step and
takes one step a sample, at most ``solver.modal.MODAL_SENSOR_STEP_S`` (19.6 us: one step a sample
at 51.2 kHz, two at 25.6 kHz).
The other streams' rate must then be a whole number of internal steps (5120 Hz with 25.6 kHz, not
5000).
"""

from .sensor_set import (
    BY_KEY,
    KINDS,
    parse_sensors,
    ScaledNoise,
    sensors_from_yaml,
    SensorSet,
    SensorStream,
)

__all__ = [
    'BY_KEY',
    'KINDS',
    'parse_sensors',
    'ScaledNoise',
    'sensors_from_yaml',
    'SensorSet',
    'SensorStream',
]
