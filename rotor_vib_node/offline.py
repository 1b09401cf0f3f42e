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
                cutoff_hz=sc.cutoff_hz,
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
    from .formats.bag import BagWriter, metadata_records, TOPICS
    from .analysis.views import view_topics

    duration = sc.duration_s if duration_s is None else duration_s
    if not duration > 0:
        raise RotorVibError(f'duration must be > 0 s, got {duration}')
    prof = profiles or sc.profiles()
    sim = build_simulation(sc, prof)
    if on_start is not None:
        on_start(sim.steps_for(duration))
    wall0 = time.monotonic()
    failure = None
    custom = bag_custom_data(sc, sim)
    channels = [] if sim.sensors is None else [(c.name, c.kind) for c in sim.sensors.channels]
    topics = {**TOPICS, **view_topics(channels, sim.layout.disk_names)}
    with BagWriter(out, topics, custom, metadata_records=metadata_records(custom)) as bag:
        rec = _BagRecording(bag, sim, prof, frame_id, wall0)
        try:
            rec.run(duration, progress)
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
        'output_samples': rec.n_out,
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


def bag_custom_data(sc: Scenario, sim: Simulation) -> dict[str, str]:
    """Return what a ``simulate`` bag's ``metadata.yaml`` says of its making (custom data)."""
    import yaml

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
        custom['sensors_yaml'] = yaml.safe_dump(sim.sensors.config, sort_keys=False)
        custom['sensor_rate_hz'] = repr(sim.sensors.rate_hz)
        custom['casing_model'] = sim.model.definition.casing_model
    if sim.faults:
        custom['faults_yaml'] = yaml.safe_dump(sc.faults, sort_keys=False)
        custom['faults'] = ', '.join(
            f'{f.name} ({f.kind.key}, {f.location})' for f in sim.faults.faults
        )
    return custom


class _BagRecording:
    """What ``simulate`` writes into its bag as the simulation runs: topic by topic."""

    def __init__(self, bag, sim: Simulation, prof: Profiles, frame_id: str, wall0: float):
        from .analysis.views import SpectrumView
        from .status import StatusPeriod

        self.bag, self.sim, self.prof, self.frame_id = bag, sim, prof, frame_id
        self.faults = sim.faults
        self.spectra = SpectrumView(frame_id)
        self.next_input = 0.0
        self.next_status = STATUS_PERIOD_S
        self.period = StatusPeriod(sim, wall0)
        self.n_out = 0

    def run(self, duration: float, progress) -> None:
        """Run the simulation for ``duration`` s, writing every topic as its time comes."""
        faults = self.faults
        self.write_faults(0.0)  # latched by the node: "no fault" is ground truth too
        if self.sim.sensors is not None:  # what the channels are, as the node latches it
            import yaml
            from std_msgs.msg import String

            config = yaml.safe_dump(self.sim.sensors.config, sort_keys=False)
            self.bag.write('/rotor/sensor_config', String(data=config), 0)
        t_end = 0.0
        for bb, db in self.sim.run(duration, progress=progress):
            t_end = bb.start_time_s + bb.n_samples * bb.sample_period_s
            if faults:
                # a fault's onset inside this batch: its state at the onset itself
                for f in faults.faults:
                    if bb.start_time_s < f.onset_s <= t_end:
                        self.write_faults(f.onset_s)
            self.write_inputs(min(t_end, duration))
            self.write_batch(bb, db)
            if t_end >= self.next_status - 1e-12:
                self.write_status(t_end)
                if faults:
                    self.write_faults(t_end)
                self.next_status += STATUS_PERIOD_S
        self.write_sensors()  # the run's last ones (after the flush)
        if self.period.batches:
            self.write_status(t_end)

    def write_faults(self, t: float) -> None:
        """Write the ground truth at ``t`` (at the start, at each onset, at the status rate)."""
        from .formats import conversions as conv

        w = float(self.prof.speed_rad_s(t)[0])
        truth = self.faults.truth(t, w, self.sim.system) if self.faults else []
        msg = conv.fault_state_msg(truth, w, t, self.frame_id)
        self.bag.write('/rotor/fault_state', msg, _ns(t))

    def write_inputs(self, t_until: float) -> None:
        """Write the flight's inputs (twist, spool speed) at INPUT_PERIOD_S up to ``t_until``."""
        from geometry_msgs.msg import TwistStamped
        from std_msgs.msg import Float64

        from .formats import conversions as conv

        omega, vel = self.prof.angular_velocity_body, self.prof.velocity_body
        while self.next_input <= t_until + 1e-12:
            t = self.next_input
            tw = TwistStamped()
            tw.header.stamp = conv.time_msg(t)
            tw.header.frame_id = 'base_link'
            if omega is not None:
                w, v = omega(t), vel(t)
                tw.twist.angular.x, tw.twist.angular.y, tw.twist.angular.z = map(float, w)
                tw.twist.linear.x, tw.twist.linear.y, tw.twist.linear.z = map(float, v)
            self.bag.write('/aircraft/twist', tw, _ns(t))
            rpm = float(self.prof.speed_rad_s(t)[0]) * RPM_PER_RAD_S
            self.bag.write('/engine/spool_speed', Float64(data=rpm), _ns(t))
            self.next_input += INPUT_PERIOD_S

    def write_batch(self, bb, db) -> None:
        """Write one output batch (bearings, disks) and the sensor batches completed with it."""
        from .formats import conversions as conv

        from .analysis.views import orbit_msgs

        ns = _ns(bb.start_time_s)
        self.bag.write('/rotor/bearing_displacement', conv.bearing_msg(bb, self.frame_id), ns)
        self.bag.write('/rotor/disk_orbit', conv.disk_msg(db, self.frame_id), ns)
        for topic, msg in orbit_msgs(db, self.frame_id):
            self.bag.write(topic, msg, ns)
        self.write_sensors()
        self.n_out += bb.n_samples
        self.period.add(bb)

    def write_sensors(self) -> None:
        """Write the sensor batches completed so far."""
        from .formats import conversions as conv

        from .analysis.views import sensor_channel_msgs

        for sb in self.sim.take_sensor_batches():
            ns = _ns(sb.start_time_s)
            self.bag.write('/rotor/sensors', conv.sensor_msg(sb, self.frame_id), ns)
            for topic, msg in sensor_channel_msgs(sb, self.frame_id):
                self.bag.write(topic, msg, ns)
            for topic, msg in self.spectra.push(sb):
                self.bag.write(topic, msg, _ns(conv.time_from_msg(msg.header.stamp)))

    def write_status(self, t_end: float) -> None:
        """Write the status of the period that ends at ``t_end``."""
        from .formats import conversions as conv

        status = conv.status_msg(self.period.close(self.sim, time.monotonic()), t_end,
                                 self.frame_id)
        self.bag.write('/rotor/status', status, _ns(t_end))


def _ns(t_s: float) -> int:
    """Return a bag timestamp (ns) of a simulation time (s)."""
    return int(round(t_s * 1e9))


def summary_text(summary: dict) -> str:
    """Return a run summary as indented JSON."""
    return json.dumps(
        summary, indent=2, default=lambda o: o.tolist() if isinstance(o, np.ndarray) else str(o)
    )
