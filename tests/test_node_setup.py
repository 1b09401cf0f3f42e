"""What the node simulates, built from its parameters without ROS (``node_setup.py``).

The node's constructor only wires ROS around these: the rotor, the sensor set, the start-up faults
and the simulation come from plain functions, tested here with no rclpy loaded.
"""

import subprocess
import sys

from conftest import REPO
import numpy as np
import pytest
from rotor_vib_node.errors import ConfigError
from rotor_vib_node.node_setup import node_setup, node_simulation
from rotor_vib_node.params import DEFAULTS, validate_node_params
from rotor_vib_node.solver.newmark import Inputs

SENSORS = REPO / 'config' / 'scenarios' / 'sensors' / 'casing_25k6.yaml'


def params(**changes):
    return validate_node_params({**DEFAULTS, **changes})


def test_the_default_node_simulates_the_paper_s_rotor_without_sensors_or_faults():
    setup = node_setup(params())
    assert [s.name for s in setup.model.definition.supports] == ['left', 'right']
    assert setup.sensors is None and setup.fault_items == []
    sim = node_simulation(setup, params(), lambda t: Inputs(2000.0))
    assert sim.output_rate_hz == 25000.0 and sim.engine_kind == 'reduced'
    batches = list(sim.run(0.002))  # it steps (and the decimator's delay on top)
    assert batches and sim.state.t >= 0.002


def test_sensors_faults_and_kept_rub_stations_come_from_the_parameters():
    p = params(sensors_file=str(SENSORS), casing_model='flexible', output_sample_rate_hz=5120.0,
               faults_yaml='[{type: outer_race_spall, location: left, width_mm: 1.0, '
                           'depth_mm: 0.02}]', rub_stations='disk1')
    setup = node_setup(p)
    assert setup.sensors is not None and setup.sensors.rate_hz == 25600.0
    assert [f['type'] for f in setup.fault_items] == ['outer_race_spall']
    assert setup.fault_source == 'parameter faults_yaml'
    assert len(setup.fault_elements) == 1  # the rub station kept for a later injection
    sim = node_simulation(setup, p, lambda t: Inputs(2000.0))
    assert sim.sensors is setup.sensors
    bad = params(sensors_file=str(SENSORS), casing_model='flexible', output_sample_rate_hz=5000.0)
    with pytest.raises(ConfigError, match='output_sample_rate_hz'):
        node_simulation(node_setup(bad), bad, lambda t: Inputs(0.0))


def test_building_what_the_node_simulates_loads_no_rclpy():
    code = ('import sys\nfrom rotor_vib_node.node_setup import node_setup, node_simulation\n'
            'from rotor_vib_node.params import DEFAULTS, validate_node_params\n'
            'from rotor_vib_node.solver.newmark import Inputs\n'
            'p = validate_node_params(dict(DEFAULTS))\n'
            'node_simulation(node_setup(p), p, lambda t: Inputs(0.0))\n'
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'rclpy'))\n")
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == '[]'


def test_a_new_speed_is_spread_over_the_tick_not_stepped_in_its_first_frame():
    """``live_inputs.TickRamp`` with the node's simulation: the spool speed across one tick.

    The node steps a publish period (20 ms) at a time with the latest speed; the engine ramps the
    speed across each 1 ms frame towards what its input function returns at the frame's end.
    Through the tick's ramp the output speed rises evenly across the tick (the whole step in its
    first frame, as before, would be 20x steeper there) and ends on the new value.
    """
    from rotor_vib_node.live_inputs import TickRamp

    rpm = 2 * 3.141592653589793 / 60
    p = params()
    ramp = TickRamp()
    latest = [Inputs(12000 * rpm)]
    sim = node_simulation(node_setup(p), p, lambda t: ramp.inputs(latest[0], t))
    n = int(round(p.publish_period_s / sim.h))
    speeds = [sim.run_steps(n)[0].spool_speed_rad_s]  # a first tick at 12000 rpm
    latest[0] = Inputs(13000 * rpm)  # then a new speed arrives
    t0 = sim.state.t
    ramp.begin(sim.state.speed_rad_s, t0, t0 + n * sim.h)
    speeds.append(sim.run_steps(n)[0].spool_speed_rad_s)
    assert sim.state.speed_rad_s == pytest.approx(13000 * rpm, rel=1e-12)
    ramp.begin(sim.state.speed_rad_s, sim.state.t, sim.state.t + n * sim.h)
    speeds.append(sim.run_steps(n)[0].spool_speed_rad_s)  # held (and the filter's delay out)
    rise = np.diff(np.concatenate(speeds)) / rpm  # rpm per output sample (filtered: delayed)
    even = 1000.0 / (p.publish_period_s * sim.output_rate_hz)  # the tick's slope
    assert rise.min() > -0.1 * even and rise.sum() == pytest.approx(1000.0, rel=1e-6)
    assert rise.max() < 1.25 * even  # the filter's ripple at the corners on top at most
    assert np.sum(rise > 0.5 * even) > 0.8 * p.publish_period_s * sim.output_rate_hz
