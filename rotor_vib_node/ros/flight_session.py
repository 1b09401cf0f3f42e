"""Fly a maneuver script through JSBSim, the node and the recorder.

As ``ros2 launch rotor_vib_node rotor_vib.launch.py flight:=true record:=true`` does, from Python:
``make demo``, ``rotor-vib fly`` and ``scripts/paper_flights.py`` use it.

The three executables are started the way ``ros2 run`` starts them
(``<prefix>/lib/rotor_vib_node/``) with the packaged parameters (the node starting at the spool
speed of the script's trim point); the bridge holds the flight until the node and the recorder
subscribe (``wait_for_subscribers: 2``), so the bag has the whole flight. The bridge starts once
the node has said that it steps (``STARTED_LOG``): a first start after an install compiles the
kernels for a minute or more (``prepare_timeout_s``, progress every ``PREPARE_PROGRESS_S``), longer
than the bridge would wait; its flight then ran past a node that was not there yet, and the bag had
no rotor data (``make demo`` on a fresh machine, 2026-12-25). The bridge's maneuver log
is relayed as progress. When the script ends the bridge exits; the node is stopped with SIGINT (it
waits until the recorder has acknowledged its last batches), then the recorder (it writes what has
arrived and closes the bag, losing nothing). Off real time (``real_time_factor`` other than 1) node
and recorder follow the bridge's ``/clock``.
"""

from __future__ import annotations

from pathlib import Path
import signal
import subprocess
import threading
import time

from . import STARTED_LOG
from ..errors import RotorVibError
from ..packaged import config_path, executable

PREPARE_PROGRESS_S = 15.0  # how often the wait for a node that prepares says so


class _Process:
    """A child process whose stderr is collected in a thread.

    Optionally relayed line by line.
    """

    def __init__(self, cmd: list[str], relay=None):
        self.cmd = cmd
        self.proc = subprocess.Popen(
            cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
        )
        self.lines: list[str] = []
        self._relay = relay
        self._thread = threading.Thread(target=self._read, daemon=True)
        self._thread.start()

    def _read(self) -> None:
        for line in self.proc.stderr:
            self.lines.append(line.rstrip())
            if self._relay:
                self._relay(line.rstrip())

    def stop(self, timeout_s: float = 30.0) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
        try:
            self.proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self._thread.join(timeout=5.0)
        return self.proc.returncode

    def log_tail(self, n: int = 3) -> str:
        if self.proc.poll() is not None:  # exited: its last lines, which say why, read first
            self._thread.join(timeout=5.0)
        return ' / '.join(self.lines[-n:])


def record_flight(
    script: str | Path,
    bag: str | Path,
    real_time_factor: float = 1.0,
    node_args=(),
    progress=print,
    start_timeout_s: float = 60.0,
    prepare_timeout_s: float = 1800.0,
) -> dict:
    """Fly ``script`` into the node and record everything to ``bag``.

    Returns exit codes and log tails.

    Raises :class:`RotorVibError` (with the failing process's last log lines) if a process fails to
    start or exits with an error, after stopping the others; whatever was recorded stays in the
    bag.
    """
    from ..flight.script import load_flight_script

    flight = load_flight_script(script)  # a bad script is a clear error before anything starts
    trim_rpm = trim_spool_speed_rpm(flight)
    bag = Path(bag)
    if bag.exists():
        raise RotorVibError(f'{bag} exists: choose a new bag folder')
    sim_time = ['-p', 'use_sim_time:=true'] if real_time_factor != 1.0 else []
    node = _Process(
        [
            executable('rotor_vib_node'),
            '--ros-args',
            '--params-file',
            config_path('rotor_vib_node.yaml'),
            '-p',
            f'initial_speed_rpm:={trim_rpm:.1f}',
            *sim_time,
            *node_args,
        ]
    )
    recorder = _Process(
        [executable('rotor_vib_recorder'), '--ros-args', '-p', f'bag_path:={bag}', *sim_time]
    )
    procs = {'rotor_vib_node': node, 'rotor_vib_recorder': recorder}
    try:
        _wait_until_stepping(node, recorder, prepare_timeout_s, progress)
        procs['flight_sim_bridge'] = _start_bridge(script, real_time_factor, start_timeout_s,
                                                   progress)
        deadline = time.monotonic() + start_timeout_s + flight.duration_s / real_time_factor + 60.0
        _watch(procs, deadline)
    finally:
        codes = _stop_all(procs)
    failed = {k: v for k, v in codes.items() if v != 0}
    if failed:
        name = next(iter(failed))
        raise RotorVibError(f'{name} exited with code {failed[name]}: {procs[name].log_tail()}')
    return {
        'bag': str(bag),
        'script': str(script),
        'aircraft': flight.aircraft,
        'duration_s': flight.duration_s,
        'real_time_factor': real_time_factor,
        'exit_codes': codes,
        'trim_spool_speed_rpm': trim_rpm,
        'recorder_log': recorder.log_tail(1),
        'node_log': node.log_tail(2),
    }


def trim_spool_speed_rpm(flight) -> float:
    """Return the spool speed at the flight's trim point (rpm).

    JSBSim trims in milliseconds: the node starts spinning at it instead of spinning up from rest
    when the first message arrives.
    """
    from .bridge import BRIDGE_DEFAULTS
    from ..flight import frames
    from ..flight.jsbsim_flight import Flight

    trim = Flight(flight)
    trim.start()
    return frames.spool_speed_rpm(trim.sample().n2_percent, BRIDGE_DEFAULTS['rated_speed_rpm'])


def _wait_until_stepping(node: _Process, recorder: _Process, timeout_s: float, progress) -> float:
    """Wait until ``node`` logs ``STARTED_LOG``; return the seconds it took.

    Says every ``PREPARE_PROGRESS_S`` that it is still waiting; raises :class:`RotorVibError` if
    the node or the recorder exits first, or at ``timeout_s``.
    """
    t0 = time.monotonic()
    said = t0
    while not any(STARTED_LOG in line for line in node.lines):
        _raise_if_exited({'rotor_vib_node': node, 'rotor_vib_recorder': recorder},
                         'while the node was preparing')
        now = time.monotonic()
        if now - t0 > timeout_s:
            raise RotorVibError(f'rotor_vib_node did not start stepping in {timeout_s:g} s: '
                                f'{node.log_tail()}')
        if now - said >= PREPARE_PROGRESS_S:
            said = now
            progress(f'      rotor_vib_node: preparing its simulation ({now - t0:.0f} s; the '
                     'first start after an install compiles its kernels, a few minutes)')
        time.sleep(0.1)
    waited = time.monotonic() - t0
    progress(f'      rotor_vib_node: stepping after {waited:.1f} s of preparation')
    return waited


def _start_bridge(script, real_time_factor: float, start_timeout_s: float, progress) -> _Process:
    """Start the flight bridge, relaying its progress lines to ``progress``."""

    def relay(line: str) -> None:
        if ': t = ' in line or 'error' in line or 'finished' in line:
            progress('      bridge ' + line.split('] ', 2)[-1])

    return _Process(
        [
            executable('flight_sim_bridge'),
            '--ros-args',
            '-p',
            f'script:={script}',
            '-p',
            f'real_time_factor:={real_time_factor}',
            '-p',
            'wait_for_subscribers:=2',
            '-p',
            f'wait_timeout_s:={start_timeout_s}',
        ],
        relay,
    )


def _watch(procs: dict, deadline: float) -> None:
    """Wait for the bridge to finish; raise if another process exits first, or at the deadline."""
    bridge = procs['flight_sim_bridge']
    while bridge.proc.poll() is None and time.monotonic() < deadline:
        _raise_if_exited({k: procs[k] for k in ('rotor_vib_node', 'rotor_vib_recorder')},
                         'during the flight')
        time.sleep(0.1)
    if bridge.proc.poll() is None:
        raise RotorVibError(f'the flight did not finish in time: {bridge.log_tail()}')


def _raise_if_exited(procs: dict, when: str) -> None:
    """Raise :class:`RotorVibError` naming the first of ``procs`` that has exited, and why."""
    for name, p in procs.items():
        if p.proc.poll() is not None:
            raise RotorVibError(f'{name} exited with code {p.proc.returncode} {when}: '
                                f'{p.log_tail()}')


def _stop_all(procs: dict) -> dict:
    """Stop the processes; return their exit codes (the failure reported first comes first).

    The bridge, then the node: on SIGINT it waits until the recorder has acknowledged its last
    batches; the recorder then writes everything that has arrived before it closes the bag.
    """
    codes = {}
    for name in ('flight_sim_bridge', 'rotor_vib_node', 'rotor_vib_recorder'):
        if name in procs:
            codes[name] = procs[name].stop()
    return codes
