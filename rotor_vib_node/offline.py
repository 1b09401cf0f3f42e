"""``rotor-vib simulate``: run a scenario as fast as the machine allows and write it to a bag.

The bag has the node's topics and message types (see :data:`rotor_vib_node.formats.bag.TOPICS`):
the output batches as the node publishes them, a RotorStatus every ``STATUS_PERIOD_S`` of simulated
time, and the inputs (``/aircraft/twist``, ``/engine/spool_speed`` in rpm) at 100 Hz. Stamps are
simulated time from 0 (as with ``use_sim_time``). The scenario and rotor files and the software
version are in the bag's ``custom_data``, so the bag explains itself.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
import time

import numpy as np

from . import __version__
from .errors import RotorVibError
from .scenario import Profiles, Scenario
from .solver.newmark import SolverFailure
from .solver.simulation import Simulation
from .solver.stepper import EngineOptions
from .units import RPM_PER_RAD_S

STATUS_PERIOD_S = 0.25
INPUT_PERIOD_S = 0.01


def build_simulation(sc: Scenario, profiles: Profiles | None = None, model=None) -> Simulation:
    """Return the scenario's simulation.

    Its rotor read once (or ``model``: the scenario's rotor already assembled, which nothing
    modifies), its profiles built once unless given.
    """
    from .model.maneuver import body_to_rotor

    from .model.faults import fault_cracks, fault_elements, parse_faults

    from .errors import ConfigError
    from .model.assembly import load_model
    from .sensors import parse_sensors

    if model is None:
        model = load_model(sc.rotor_path, sc.casing_model)
    sensors = parse_sensors(sc.sensors, sc.source, model)
    try:
        sim = Simulation(
            model,
            sc.inputs(profiles),
            sc.output_sample_rate_hz,
            sc.time_step_s,
            EngineOptions(
                maneuver_model=sc.maneuver_model,
                origin_offset_m=body_to_rotor(sc.origin_offset_body_m),
                settings=sc.solver,
                unbalance_scale=sc.unbalance_scale,
                fault_elements=fault_elements(sc.faults, sc.source, model),
                fault_cracks=fault_cracks(sc.faults, sc.source, model),
            ),
            engine=sc.engine,
            sensors=sensors,
        )
    except ValueError as err:  # the rates do not fit one internal step
        raise ConfigError(sc.source, 'output_sample_rate_hz', str(err)) from None
    sim.faults = parse_faults(sc.faults, sc.source, sim.system)
    return sim


def simulate_to_bag(
    sc: Scenario,
    out: str | Path,
    duration_s: float | None = None,
    progress=None,
    frame_id: str = 'rotor',
    on_start=None,
    profiles=None,
) -> dict:
    """Simulate ``sc`` (``duration_s`` overrides its length) into the bag folder ``out``.

    Returns a summary. ``profiles``: the inputs to fly instead of the scenario's own (a
    dataset's flown run: a scenario's or a recorded flight's profiles, shifted to its start).

    ``on_start(total_steps)`` is called once the simulation is built (a progress display's total);
    ``progress(n)`` as steps are done.
    """
    from geometry_msgs.msg import TwistStamped
    from std_msgs.msg import Float64

    from .formats import conversions as conv
    from .formats.bag import BagWriter
    from .status import StatusPeriod

    duration = sc.duration_s if duration_s is None else duration_s
    if not duration > 0:
        raise RotorVibError(f'duration must be > 0 s, got {duration}')
    prof = profiles or sc.profiles()
    sim = build_simulation(sc, prof)
    if on_start is not None:
        on_start(sim.steps_for(duration))
    custom = {
        'rotor_vib_version': __version__,
        'scenario_file': str(Path(sc.source).resolve()),
        'scenario_yaml': Path(sc.source).read_text() if Path(sc.source).is_file() else '',
        'rotor_file': sc.rotor_path,
        'rotor_yaml': sim.model.definition.text,
        'internal_step_s': repr(sim.h),
        'output_sample_rate_hz': repr(sc.output_sample_rate_hz),
    }
    if sim.sensors is not None:
        import yaml

        custom['sensors_yaml'] = yaml.safe_dump(sim.sensors.config, sort_keys=False)
        custom['sensor_rate_hz'] = repr(sim.sensors.rate_hz)
        custom['casing_model'] = sim.model.definition.casing_model
    faults = sim.faults
    if faults:
        import yaml

        custom['faults_yaml'] = yaml.safe_dump(sc.faults, sort_keys=False)
        custom['faults'] = ', '.join(
            f'{f.name} ({f.kind.key}, {f.location})' for f in faults.faults
        )
    speed, omega, vel = prof.speed_rad_s, prof.angular_velocity_body, prof.velocity_body
    wall0 = time.monotonic()
    next_input = 0.0
    next_status = STATUS_PERIOD_S
    period = StatusPeriod(sim, wall0)
    failure = None
    n_out = 0

    def write_faults(t: float) -> None:
        # ground truth: at the start, at each onset, and at the status rate
        w = float(speed(t)[0])
        msg = conv.fault_state_msg(faults.truth(t, w, sim.system), w, t, frame_id)
        bag.write('/rotor/fault_state', msg, int(round(t * 1e9)))

    with BagWriter(out, custom_data=custom) as bag:
        try:
            if faults:
                write_faults(0.0)
            for bb, db in sim.run(duration, progress=progress):
                t_end = bb.start_time_s + bb.n_samples * bb.sample_period_s
                if faults:
                    # a fault's onset inside this batch: its state at the onset itself
                    for f in faults.faults:
                        if bb.start_time_s < f.onset_s <= t_end:
                            write_faults(f.onset_s)
                while next_input <= min(t_end, duration) + 1e-12:
                    ns = int(round(next_input * 1e9))
                    tw = TwistStamped()
                    tw.header.stamp = conv.time_msg(next_input)
                    tw.header.frame_id = 'base_link'
                    if omega is not None:
                        w, v = omega(next_input), vel(next_input)
                        tw.twist.angular.x, tw.twist.angular.y, tw.twist.angular.z = map(float, w)
                        tw.twist.linear.x, tw.twist.linear.y, tw.twist.linear.z = map(float, v)
                    bag.write('/aircraft/twist', tw, ns)
                    bag.write(
                        '/engine/spool_speed',
                        Float64(data=float(speed(next_input)[0]) * RPM_PER_RAD_S),
                        ns,
                    )
                    next_input += INPUT_PERIOD_S
                ns = int(round(bb.start_time_s * 1e9))
                bag.write('/rotor/bearing_displacement', conv.bearing_msg(bb, frame_id), ns)
                bag.write('/rotor/disk_orbit', conv.disk_msg(db, frame_id), ns)
                for sb in sim.take_sensor_batches():
                    sns = int(round(sb.start_time_s * 1e9))
                    bag.write('/rotor/sensors', conv.sensor_msg(sb, frame_id), sns)
                n_out += bb.n_samples
                period.add(bb)
                if t_end >= next_status - 1e-12:
                    status = conv.status_msg(period.close(sim, time.monotonic()), t_end, frame_id)
                    bag.write('/rotor/status', status, int(round(t_end * 1e9)))
                    if faults:
                        write_faults(t_end)
                    next_status += STATUS_PERIOD_S
            for sb in sim.take_sensor_batches():  # the run's last ones (after the flush)
                bag.write('/rotor/sensors', conv.sensor_msg(sb, frame_id),
                          int(round(sb.start_time_s * 1e9)))
            if period.batches:
                status = conv.status_msg(period.close(sim, time.monotonic()), t_end, frame_id)
                bag.write('/rotor/status', status, int(round(t_end * 1e9)))
        except SolverFailure as err:
            failure = str(err)
    wall = time.monotonic() - wall0
    summary = {
        'bag': str(out),
        'scenario': sc.name,
        'simulated_s': min(sim.state.t, duration),
        'wall_s': wall,
        'real_time_factor': sim.state.t / wall if wall > 0 else math.inf,
        'internal_step_s': sim.h,
        'steps': sim.state.steps,
        'output_samples': n_out,
        'messages': bag.counts,
        'newton_iterations': sim.iterations,
        'halvings': sim.halvings,
        'engine': sim.engine_kind,
        'solver_failure': failure,
    }
    if failure:
        raise RotorVibError(
            f'{failure}; the bag {out} holds everything up to t = {sim.state.t:.6f} s'
        )
    return summary


def summary_text(summary: dict) -> str:
    """Return a run summary as indented JSON."""
    return json.dumps(
        summary, indent=2, default=lambda o: o.tolist() if isinstance(o, np.ndarray) else str(o)
    )
