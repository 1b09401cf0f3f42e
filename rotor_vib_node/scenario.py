"""Scenarios: what to simulate (YAML), validated, with the time profiles the solver evaluates.

Schema (times in s, speeds in rpm at this edge; body-frame vectors in REP-103 axes, SI)::

    name: rundown_1s
    rotor: ../gas_generator.yaml          # relative to this file; default: the packaged rotor
    duration_s: 2.0
    time_step_s: 1.0e-5                   # Newmark step (rounded: the output period is a multiple)
    output_sample_rate_hz: 10000          # anti-aliased decimation of the internal steps
    speed_profile_rpm: [[0.0, 45000], [0.5, 45000], [1.5, 3000], [2.0, 3000]]   # piecewise linear
    maneuver:                             # optional
      model: consistent                   # or: paper (eqs. 5-9 as printed)
      profile:                            # piecewise linear in time, REP-103 body frame
        - {t_s: 0.0, angular_velocity_rad_s: [1.0, 0, 0], velocity_m_s: [50, 0, 0]}
      gravity: false                      # true: gravity along -z of the body (level attitude)
      origin_offset_m: [0, 0, 0]          # rotor origin from the centre of rotation, body frame
    solver: {gamma: 0.5, beta: 0.25, max_iterations: 12, max_halvings: 4, engine: reduced}
                                          # and cutoff_hz: the reduced model's (default 10 kHz)
    unbalance_scale: 1.0                  # multiplies the rotor's unbalance (0: a balanced rotor)
    faults:                               # optional: model/faults (types, fields, growth laws)
      - {type: outer_race_spall, location: left, width_mm: 1.0, depth_mm: 0.02, onset_s: 0.5}

The fault list is checked against the rotor when the simulation is built (a bad location names
the field and lists what exists).

Rates (the angular acceleration of the spool and of the aircraft, dv/dt) are the slopes of the
piecewise-linear profiles.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import os
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ConfigError
from .model.maneuver import GRAVITY_M_S2, ManeuverState
from .solver.newmark import Inputs, SolverSettings
from .solver.stepper import ENGINES
from .units import RAD_S_PER_RPM
from .validation import check_number, Fields, load_yaml


class PiecewiseLinear:
    """y(t) through (t_i, y_i), held constant outside.

    ``slope()`` is the derivative (right-continuous).
    """

    def __init__(self, times, values):
        self.t = np.asarray(times, dtype=float)
        self.y = np.asarray(values, dtype=float)
        if self.y.ndim == 1:
            self.y = self.y[:, None]

    def __call__(self, t: float) -> np.ndarray:
        """Return the values at ``t`` (held beyond the ends)."""
        return np.array([np.interp(t, self.t, self.y[:, k]) for k in range(self.y.shape[1])])

    def slope(self, t: float) -> np.ndarray:
        """Return the slope at ``t`` (0 beyond the ends)."""
        if len(self.t) < 2 or t < self.t[0] or t >= self.t[-1]:
            return np.zeros(self.y.shape[1])
        i = int(np.searchsorted(self.t, t, side='right')) - 1
        i = min(max(i, 0), len(self.t) - 2)
        dt = self.t[i + 1] - self.t[i]
        return (self.y[i + 1] - self.y[i]) / dt if dt > 0 else np.zeros(self.y.shape[1])


@dataclass
class Scenario:
    """A validated scenario (module docstring): rotor, duration, steps, profiles, solver."""

    name: str
    source: str
    rotor_path: str
    duration_s: float
    time_step_s: float
    output_sample_rate_hz: float
    speed_times_s: list[float]
    speeds_rpm: list[float]
    maneuver_model: str = 'consistent'
    maneuver_times_s: list[float] = field(default_factory=list)
    angular_velocity_body: list[list[float]] = field(default_factory=list)
    velocity_body: list[list[float]] = field(default_factory=list)
    gravity: bool = False
    origin_offset_body_m: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    solver: SolverSettings = field(default_factory=SolverSettings)
    unbalance_scale: float = 1.0
    engine: str = 'reduced'  # reduced | full | reference | modal | auto (solver/engines.py)
    cutoff_hz: float | None = None  # the reduced model's cut-off (None: solver/reduced.py's)
    faults: Any = None  # the scenario's ``faults`` list as parsed YAML (model.faults.parse_faults)
    sensors: Any = None  # its ``sensors`` mapping as parsed YAML (rotor_vib_node.sensors)
    casing_model: str | None = None  # overrides the rotor's (rigid | flexible)

    def profiles(self) -> 'Profiles':
        """Return the scenario's time profiles, built once.

        What the solver evaluates (:meth:`inputs`) and what ``simulate`` records as the node's
        inputs.
        """
        speed = PiecewiseLinear(self.speed_times_s, np.asarray(self.speeds_rpm) * RAD_S_PER_RPM)
        if self.maneuver_times_s:
            return Profiles(
                speed,
                PiecewiseLinear(self.maneuver_times_s, self.angular_velocity_body),
                PiecewiseLinear(self.maneuver_times_s, self.velocity_body),
            )
        return Profiles(speed)

    def inputs(self, profiles: 'Profiles | None' = None):
        """Return a function t -> :class:`Inputs`.

        Speed, its rate, maneuver state in the rotor frame.
        """
        prof = profiles or self.profiles()
        speed, omega, vel = prof.speed_rad_s, prof.angular_velocity_body, prof.velocity_body
        gravity = np.array([0.0, 0.0, -GRAVITY_M_S2]) if self.gravity else np.zeros(3)

        def at(t: float) -> Inputs:
            w = float(speed(t)[0])
            wd = float(speed.slope(t)[0])
            if omega is None and not self.gravity:
                return Inputs(w, wd)
            if omega is None:
                m = ManeuverState.from_body(np.zeros(3), np.zeros(3), gravity_body=gravity)
            else:
                m = ManeuverState.from_body(
                    omega(t), vel(t), omega.slope(t), vel.slope(t), gravity
                )
            return Inputs(w, wd, m)

        return at


@dataclass(frozen=True)
class Profiles:
    """Piecewise-linear profiles of a scenario.

    Spool speed (rad/s); body angular velocity (rad/s) and velocity (m/s), REP-103 body frame, or
    None without a maneuver profile.
    """

    speed_rad_s: PiecewiseLinear
    angular_velocity_body: PiecewiseLinear | None = None
    velocity_body: PiecewiseLinear | None = None


def _rows(f: Fields, key: str, width: int) -> list[list[float]]:
    rows = []
    for path, row in f.items(key, allow_empty=False):
        if not isinstance(row, (list, tuple)) or len(row) != width:
            raise ConfigError(
                f.source, path, f'expected [{", ".join(["value"] * width)}], got {row!r}'
            )
        rows.append([check_number(f.source, f'{path}[{i}]', v) for i, v in enumerate(row)])
    return rows


def _increasing(source: str, field_name: str, times: list[float]) -> None:
    if any(b <= a for a, b in zip(times, times[1:])):
        raise ConfigError(source, field_name, 'times must increase strictly')


def default_rotor_path() -> str:
    """Return the packaged paper rotor, ``config/gas_generator.yaml``."""
    from .packaged import config_path

    return config_path('gas_generator.yaml')


def parse_scenario(data: Any, source: str = '<scenario>') -> Scenario:
    """Validate a scenario (parsed YAML); errors name ``source`` and the field."""
    top = Fields(data, source)
    base = os.path.dirname(os.path.abspath(source)) if os.path.exists(source) else os.getcwd()
    rotor = top.text('rotor', '', empty_ok=True)
    rotor_path = os.path.normpath(os.path.join(base, rotor)) if rotor else default_rotor_path()
    if not os.path.isfile(rotor_path):
        raise ConfigError(source, 'rotor', f'no such file: {rotor_path}')
    duration = top.number('duration_s', positive=True, maximum=3600.0)
    dt = top.number('time_step_s', 1e-5, positive=True, maximum=1e-3)
    rate = top.number('output_sample_rate_hz', 10000.0, minimum=10.0)
    if 1.0 / rate < dt * (1 - 1e-9):
        raise ConfigError(
            source,
            'output_sample_rate_hz',
            f'output period {1 / rate:g} s is shorter than time_step_s {dt:g} s',
        )
    speed = _rows(top, 'speed_profile_rpm', 2)
    times = [r[0] for r in speed]
    _increasing(source, 'speed_profile_rpm', times)
    if any(r[1] < 0 for r in speed) or any(r[1] > 2e5 for r in speed):
        raise ConfigError(source, 'speed_profile_rpm', 'speeds must be between 0 and 200000 rpm')
    sc = Scenario(
        top.text('name'),
        source,
        rotor_path,
        duration,
        dt,
        rate,
        times,
        [r[1] for r in speed],
        unbalance_scale=top.number('unbalance_scale', 1.0, nonnegative=True),
    )
    if top.has('maneuver'):
        m = top.sub('maneuver')
        sc.maneuver_model = m.text('model', 'consistent', choices=('consistent', 'paper'))
        sc.gravity = m.boolean('gravity', False)
        sc.origin_offset_body_m = m.numbers('origin_offset_m', 3, [0.0, 0.0, 0.0])
        if m.has('profile'):
            for p in m.subs('profile', allow_empty=False):
                sc.maneuver_times_s.append(p.number('t_s'))
                sc.angular_velocity_body.append(
                    p.numbers(
                        'angular_velocity_rad_s', 3, [0.0, 0.0, 0.0], minimum=-20.0, maximum=20.0
                    )
                )
                sc.velocity_body.append(
                    p.numbers('velocity_m_s', 3, [0.0, 0.0, 0.0], minimum=-1000.0, maximum=1000.0)
                )
                p.done()
            _increasing(source, 'maneuver.profile', sc.maneuver_times_s)
        m.raw('profile', None)
        m.done()
    top.raw('maneuver', None)
    if top.has('solver'):
        s = top.sub('solver')
        sc.solver = SolverSettings(
            gamma=s.number('gamma', 0.5, minimum=0.5, maximum=1.0),
            beta=s.number('beta', 0.25, minimum=0.0, maximum=0.5),
            max_iterations=s.integer('max_iterations', 12, minimum=2, maximum=100),
            max_halvings=s.integer('max_halvings', 4, minimum=0, maximum=10),
        )
        sc.engine = s.text('engine', 'reduced', choices=ENGINES + ('auto',))
        if s.has('cutoff_hz'):
            sc.cutoff_hz = s.number('cutoff_hz', positive=True, maximum=1e6)
        s.done()
        try:
            sc.solver.validate()
        except ValueError as err:
            raise ConfigError(source, 'solver', str(err)) from None
    top.raw('solver', None)
    sc.faults = top.raw('faults', None)
    if sc.faults is not None and not isinstance(sc.faults, list):
        raise ConfigError(source, 'faults', f'expected a list of faults, got {sc.faults!r}')
    sc.sensors = top.raw('sensors', None)
    if top.has('casing_model'):
        sc.casing_model = top.text('casing_model', choices=('rigid', 'flexible'))
    top.done()
    return sc


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario YAML file."""
    return parse_scenario(load_yaml(str(path)), str(path))
