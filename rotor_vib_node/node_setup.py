"""What the node simulates, from its parameters, without ROS: the rotor, sensors and faults.

The node's constructor (:mod:`rotor_vib_node.ros.node`) only wires publishers, subscriptions,
services and timers around what these plain functions build, so that they are tested without
rclpy (as ros2/examples keep their nodes): :func:`node_setup` reads the rotor, the sensor set and
the start-up faults (``faults_file`` / ``faults_yaml``, with the rub and crack stations kept for
faults injected later), :func:`node_simulation` builds the
:class:`~rotor_vib_node.solver.simulation.Simulation` the node steps (a rebuild at run time too).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .errors import ConfigError
from .model.assembly import load_model, RotorModel
from .model.faults import fault_cracks, fault_elements, fault_list_from_yaml
from .model.maneuver import body_to_rotor
from .params import NodeParams, SOURCE
from .scenario import default_rotor_path
from .sensors import sensors_from_yaml
from .validation import read_text


@dataclass
class NodeSetup:
    """The rotor, its sensor set (or None) and the start-up faults with what they add."""

    model: RotorModel
    sensors: Any  # sensors.SensorSet or None
    fault_items: list  # the start-up fault mappings
    fault_source: str  # where they came from (for error messages)
    fault_elements: tuple  # rub elements (the faults' and the kept rub stations')
    fault_cracks: tuple  # cracked shaft elements (likewise)


def node_setup(p: NodeParams) -> NodeSetup:
    """Return what the node simulates for the validated parameters ``p`` (module docstring)."""
    model = load_model(p.rotor_config or default_rotor_path(), p.casing_model)
    if p.sensors_file:
        sensors = sensors_from_yaml(read_text(p.sensors_file), p.sensors_file, model)
    else:
        sensors = sensors_from_yaml(p.sensors_yaml, 'parameter sensors_yaml', model)
    items = []
    if p.faults_file:
        items += fault_list_from_yaml(read_text(p.faults_file), p.faults_file)
    items += fault_list_from_yaml(p.faults_yaml, 'parameter faults_yaml')
    source = p.faults_file or 'parameter faults_yaml'
    rubs = [s.strip() for s in p.rub_stations.split(',') if s.strip()]
    cracks = [s.strip() for s in p.crack_stations.split(',') if s.strip()]
    return NodeSetup(model, sensors, items, source,
                     fault_elements(items, source, model, rubs),
                     fault_cracks(items, source, model, cracks))


def node_simulation(setup: NodeSetup, p: NodeParams, inputs):
    """Return the reduced-engine simulation the node steps, ``inputs(t)`` its input function.

    An output rate that the sensors' internal step does not divide is refused naming
    ``output_sample_rate_hz``.
    """
    from .solver.simulation import Simulation
    from .solver.stepper import EngineOptions

    try:
        return Simulation(
            setup.model,
            inputs,
            p.output_sample_rate_hz,
            p.internal_step_s,
            EngineOptions(
                maneuver_model=p.maneuver_model,
                origin_offset_m=body_to_rotor(p.engine_position_m),
                fault_elements=setup.fault_elements,
                fault_cracks=setup.fault_cracks,
            ),
            engine=p.engine,
            sensors=setup.sensors,
        )
    except ValueError as err:  # the output rate does not fit the sensors' internal step
        raise ConfigError(SOURCE, 'output_sample_rate_hz', str(err)) from None
