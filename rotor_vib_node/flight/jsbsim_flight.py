"""A JSBSim aircraft flying a :class:`~rotor_vib_node.flight.script.FlightScript` (no ROS).

:class:`Flight` loads the aircraft, sets the initial condition, starts the engines, trims for
straight and level flight, flies ``settle_s`` and then the script: direct controls or simple
autopilot holds (roll rate, bank angle, load factor, pitch attitude: PI loops on the aircraft's own
stick inputs, which for the F-16 are already rate / g commands of its flight-control system), and
returns :class:`FlightSample` s converted to REP-103 and SI (:mod:`rotor_vib_node.flight.frames`).

Everything JSBSim rejects becomes a :class:`FlightError` with one clear line: an unknown aircraft
(with the list of those installed), an initial condition it cannot trim, an unknown property, a
state that stops being finite, an aircraft that hits the ground. JSBSim's own console chatter is
captured and quoted in the error instead of going to stdout.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass
import math
import os
import tempfile

import numpy as np

from . import frames
from .script import DIRECT_CONTROLS, FlightScript
from ..errors import RotorVibError

MIN_JSBSIM_RATE_HZ = 200.0  # JSBSim's integration rate is at least this (its default is 120 Hz)
MIN_ALTITUDE_AGL_M = 15.0


class FlightError(RotorVibError):
    """JSBSim rejected the aircraft, the initial condition or the script, or the flight failed."""


@dataclass
class FlightSample:
    """One flight sample in REP-103 body axes, SI, with the engine's N2 and the label."""

    t_s: float  # script time (0 at the end of the settle)
    rates_flu_rad_s: np.ndarray  # REP-103 body angular velocity (p, q, r) in FLU
    velocity_flu_m_s: np.ndarray  # REP-103 body velocity
    load_factor_flu_g: (
        np.ndarray
    )  # specific force at the centre of gravity, g, FLU (level flight: (0, 0, 1))
    angular_accel_flu_rad_s2: np.ndarray  # body angular acceleration (p', q', r') in FLU
    quaternion_enu_flu: tuple  # (x, y, z, w)
    euler_jsbsim_rad: tuple  # (phi, theta, psi), JSBSim NED/FRD
    n2_percent: float
    altitude_m: float
    airspeed_m_s: float  # calibrated
    label: str


def installed_aircraft(root: str | None = None) -> list[str]:
    """Names of the aircraft JSBSim can load from ``root`` (default: the jsbsim package's data)."""
    import jsbsim

    root = root or jsbsim.get_default_root_dir()
    folder = os.path.join(root, 'aircraft')
    return sorted(
        n for n in os.listdir(folder) if os.path.isfile(os.path.join(folder, n, n + '.xml'))
    )


def check_aircraft(name: str, root: str | None, where: str) -> None:
    """Return None if JSBSim has the aircraft ``name``, else a FlightError.

    The error names ``where`` (the field that chose the aircraft).
    """
    installed = installed_aircraft(root)
    if name not in installed:
        raise FlightError(
            f'{where}: JSBSim has no aircraft {name!r} (installed: {", ".join(installed)})'
        )


@contextlib.contextmanager
def captured_output(lines: list):
    """Capture what C++ code writes to file descriptors 1 and 2 into ``lines``.

    JSBSim prints to cout/cerr; this keeps it off the console.
    """
    import sys

    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    with tempfile.TemporaryFile(mode='w+b') as tmp:
        try:
            os.dup2(tmp.fileno(), 1)
            os.dup2(tmp.fileno(), 2)
            yield
        finally:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)
            tmp.seek(0)
            lines.extend(
                s.strip() for s in tmp.read().decode(errors='replace').splitlines() if s.strip()
            )


class _PI:
    """A PI loop with feed-forward, output clipped to [-1, 1].

    Integrator frozen while saturated.
    """

    def __init__(self, kp: float, ki: float):
        self.kp, self.ki, self.integral = kp, ki, 0.0

    def __call__(self, error: float, feed_forward: float, dt: float) -> float:
        raw = feed_forward + self.kp * error + self.ki * self.integral
        if -1.0 < raw < 1.0:
            self.integral += error * dt
        return float(np.clip(raw, -1.0, 1.0))


# The loops act on stick inputs whose static gains were measured on JSBSim's F-16 at 350 kts:
# aileron 0.5 -> 1.37 rad/s roll rate; elevator -1 -> 5 g. Other aircraft get the same loops; the
# integrators remove the error, more slowly where the gains differ.
ROLL_RATE_PER_AILERON = 2.7  # rad/s per unit aileron
G_PER_ELEVATOR = 4.0  # g per unit (nose-up) elevator
MAX_ROLL_RATE_FROM_BANK = 1.5  # rad/s commanded by the bank hold
MAX_LOAD_FROM_PITCH = 6.0  # g commanded by the pitch hold
PITCH_HOLD_G_PER_RAD = 8.0  # load factor commanded per radian of pitch error


class Flight:
    """One scripted JSBSim flight.

    ``start()``, then ``advance(dt)`` and ``sample()`` alternately.
    """

    def __init__(
        self, script: FlightScript, sample_period_s: float = 0.01, root_dir: str | None = None
    ):
        self.script = script
        self.sample_period_s = float(sample_period_s)
        self.substeps = max(1, math.ceil(self.sample_period_s * MIN_JSBSIM_RATE_HZ - 1e-9))
        self.dt = self.sample_period_s / self.substeps
        self.root_dir = root_dir
        self.fdm = None
        self._steps = 0  # JSBSim steps since t = 0 (t_s = steps x dt, no accumulated rounding)
        self._next_command = 0
        self._modes: dict[str, tuple[str, float]] = {}
        self._pi = {'roll': _PI(0.3, 1.0), 'pitch': _PI(0.05, 0.5)}

    # ---------------------------------------------------------------- start-up
    def start(self) -> None:
        """Load the aircraft, trim it at the initial condition and engage the holds."""
        import jsbsim

        s = self.script
        log: list[str] = []
        check_aircraft(s.aircraft, self.root_dir, f'{s.source}: aircraft')
        with captured_output(log):
            fdm = jsbsim.FGFDMExec(self.root_dir)
            fdm.set_debug_level(0)
            loaded = fdm.load_model(s.aircraft)
        if not loaded:
            raise FlightError(
                f'{s.source}: aircraft: JSBSim could not load {s.aircraft!r}: {_tail(log)}'
            )
        fdm.set_dt(self.dt)
        fdm['ic/h-sl-ft'] = s.altitude_m / frames.FT_TO_M
        fdm['ic/vc-kts'] = s.airspeed_m_s / frames.KTS_TO_M_S
        fdm['ic/psi-true-deg'] = s.heading_deg
        fdm['ic/gamma-deg'] = 0.0
        with captured_output(log):
            ok = fdm.run_ic()
        if not ok:
            raise FlightError(
                f'{s.source}: initial: JSBSim rejected the initial condition: {_tail(log)}'
            )
        if fdm.get_propulsion().get_num_engines() == 0:
            raise FlightError(
                f'{s.source}: aircraft: {s.aircraft} has no engine, so no N2 for the spool speed'
            )
        fdm['propulsion/set-running'] = -1
        try:
            with captured_output(log):
                fdm.do_trim(1)  # 1 = full longitudinal trim, straight and level
        except RuntimeError as err:
            raise FlightError(
                f'{s.source}: initial: JSBSim cannot trim {s.aircraft} for level flight at '
                f'{s.altitude_m:g} m and {s.airspeed_m_s:g} m/s ({err}; {_tail(log)}): try '
                f'another speed or altitude'
            ) from None
        manager = fdm.get_property_manager()
        for cmd in s.commands:
            for prop in cmd.properties:
                if not manager.hasNode(prop):
                    raise FlightError(
                        f'{s.source}: {cmd.source_field}.properties: aircraft {s.aircraft} has '
                        f'no JSBSim property {prop!r}'
                    )
        self.fdm = fdm
        for _ in range(int(round(s.settle_s / self.dt))):
            self._step_fdm()
        self._steps = 0
        self._apply_commands()
        self._check()

    # ---------------------------------------------------------------- stepping
    def advance(self, duration_s: float | None = None) -> None:
        """Fly ``duration_s`` (default one sample period).

        Applying commands and the holds on the way.
        """
        n = self.substeps if duration_s is None else max(1, int(round(duration_s / self.dt)))
        for _ in range(n):
            self._autopilot()
            self._step_fdm()
            self._steps += 1
            self._apply_commands()
        self._check()

    @property
    def t_s(self) -> float:
        """Return the flight time (s)."""
        return self._steps * self.dt

    @property
    def finished(self) -> bool:
        """Return True once the script's duration has been flown."""
        return self.t_s >= self.script.duration_s - 1e-9

    def _step_fdm(self) -> None:
        if not self.fdm.run():
            raise FlightError(f'JSBSim stopped the simulation at t = {self.t_s:.2f} s')

    def _apply_commands(self) -> None:
        cmds = self.script.commands
        while (
            self._next_command < len(cmds)
            and cmds[self._next_command].t_s <= self.t_s + 0.5 * self.dt
        ):
            cmd = cmds[self._next_command]
            self._next_command += 1
            for axis, (mode, value) in cmd.settings.items():
                if axis in self._pi and self._modes.get(axis, ('',))[0] != mode:
                    self._pi[axis].integral = 0.0
                self._modes[axis] = (mode, value)
                if mode in DIRECT_CONTROLS:
                    self.fdm[f'fcs/{mode}-cmd-norm'] = value
            for prop, value in cmd.properties.items():
                self.fdm[prop] = value

    def _autopilot(self) -> None:
        f, dt = self.fdm, self.dt
        mode, value = self._modes.get('roll', ('', 0.0))
        if mode in ('roll_rate_rad_s', 'bank_deg'):
            p_cmd = (
                value
                if mode == 'roll_rate_rad_s'
                else float(
                    np.clip(
                        2.0 * _wrap(math.radians(value) - f['attitude/phi-rad']),
                        -MAX_ROLL_RATE_FROM_BANK,
                        MAX_ROLL_RATE_FROM_BANK,
                    )
                )
            )
            error = p_cmd - f['velocities/p-rad_sec']
            f['fcs/aileron-cmd-norm'] = self._pi['roll'](error, p_cmd / ROLL_RATE_PER_AILERON, dt)
        mode, value = self._modes.get('pitch', ('', 0.0))
        if mode in ('load_factor_g', 'pitch_deg'):
            n_cmd = (
                value
                if mode == 'load_factor_g'
                else float(
                    np.clip(
                        math.cos(f['attitude/theta-rad']) * math.cos(f['attitude/phi-rad'])
                        + PITCH_HOLD_G_PER_RAD * (math.radians(value) - f['attitude/theta-rad']),
                        -1.0,
                        MAX_LOAD_FROM_PITCH,
                    )
                )
            )
            error = n_cmd - self.load_factor_g()
            # nose-up elevator is negative: the loop works on -elevator
            f['fcs/elevator-cmd-norm'] = -self._pi['pitch'](
                error, (n_cmd - 1.0) / G_PER_ELEVATOR, dt
            )

    def _check(self) -> None:
        f = self.fdm
        values = [
            f[p]
            for p in (
                'velocities/p-rad_sec',
                'velocities/q-rad_sec',
                'velocities/r-rad_sec',
                'velocities/u-fps',
                'attitude/theta-rad',
                'propulsion/engine/n2',
            )
        ]
        if not all(math.isfinite(v) for v in values):
            raise FlightError(f'the JSBSim state became non-finite at t = {self.t_s:.2f} s')
        if f['position/h-agl-ft'] * frames.FT_TO_M < MIN_ALTITUDE_AGL_M:
            raise FlightError(
                f'the aircraft reached the ground at t = {self.t_s:.2f} s: start higher or '
                f'change the script'
            )

    # ---------------------------------------------------------------- outputs
    def load_factor_g(self) -> float:
        """Return the normal load factor at the centre of gravity (1 in level flight).

        JSBSim's ``accelerations/Nz``, the specific force along body -z (FRD), in g.
        """
        return self.fdm['accelerations/Nz']

    def sample(self) -> FlightSample:
        """Return the current state as a :class:`FlightSample`."""
        f = self.fdm
        phi, theta, psi = f['attitude/phi-rad'], f['attitude/theta-rad'], f['attitude/psi-rad']
        return FlightSample(
            t_s=self.t_s,
            rates_flu_rad_s=frames.body_vector_flu(
                (f['velocities/p-rad_sec'], f['velocities/q-rad_sec'], f['velocities/r-rad_sec'])
            ),
            velocity_flu_m_s=frames.velocity_flu_m_s(
                f['velocities/u-fps'], f['velocities/v-fps'], f['velocities/w-fps']
            ),
            # JSBSim's centre-of-gravity load factors: Nx and Ny along FRD x and y, Nz negated (up)
            load_factor_flu_g=np.array(
                [f['accelerations/Nx'], -f['accelerations/Ny'], f['accelerations/Nz']]
            ),
            angular_accel_flu_rad_s2=frames.body_vector_flu(
                (
                    f['accelerations/pdot-rad_sec2'],
                    f['accelerations/qdot-rad_sec2'],
                    f['accelerations/rdot-rad_sec2'],
                )
            ),
            quaternion_enu_flu=frames.quaternion_enu_flu(phi, theta, psi),
            euler_jsbsim_rad=(phi, theta, psi),
            n2_percent=float(f['propulsion/engine/n2']),
            altitude_m=float(f['position/h-sl-ft'] * frames.FT_TO_M),
            airspeed_m_s=float(f['velocities/vc-kts'] * frames.KTS_TO_M_S),
            label=self.script.label_at(self.t_s),
        )


def fly(
    script: FlightScript, sample_period_s: float = 0.01, root_dir: str | None = None
) -> list[FlightSample]:
    """Return the whole script flown as fast as JSBSim goes.

    A sample every ``sample_period_s`` from t = 0.
    """
    flight = Flight(script, sample_period_s, root_dir)
    flight.start()
    samples = [flight.sample()]
    while not flight.finished:
        flight.advance()
        samples.append(flight.sample())
    return samples


def _wrap(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


def _tail(lines: list[str], n: int = 3) -> str:
    return ' / '.join(lines[-n:]) if lines else 'no message from JSBSim'
