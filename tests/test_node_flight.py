"""The node executable follows a scripted flight over DDS.

Spool-up, steady, a pull-up, a roll (off real time); and it keeps real time.
"""

import math
import os
import time

from conftest import REPO
import numpy as np
import pytest
from rosutil import cpu_seconds, package_executable, start_process, stop_process
from rotor_vib_node.ros.scripted_flight import Phase, play, stitched

pytestmark = pytest.mark.dds

RPM = 2 * math.pi / 60


def start_node(*extra):
    exe = package_executable('rotor_vib_node')
    return start_process(
        [
            exe,
            '--ros-args',
            '--params-file',
            str(REPO / 'config' / 'rotor_vib_node.yaml'),
            '-p',
            'status_rate_hz:=5.0',
            *extra,
        ]
    )


@pytest.fixture
def node_process():
    proc = start_node()
    yield proc
    code, _, err = stop_process(proc)
    assert code == 0 and 'Traceback' not in err, err


@pytest.fixture
def node_on_clock():
    proc = start_node('-p', 'use_sim_time:=true')
    yield proc
    code, _, err = stop_process(proc)
    assert code == 0 and 'Traceback' not in err, err


def test_scripted_flight(ros_context, node_on_clock):
    """What the node computes from its inputs, off real time (a /clock at half speed).

    Continuity, units, the physics of the maneuvers. Real-time pacing is the next test's.
    """
    phases = [
        Phase('spool-up', 1.0, 20000.0),
        Phase('steady', 1.5, 20000.0),
        Phase('pull-up', 1.5, 20000.0, rates_body=(0.0, -3.0, 0.0)),
        Phase('roll', 1.0, 27000.0, rates_body=(3.0, 0.0, 0.0)),
    ]
    rec = play(ros_context, phases, real_time_factor=0.5)
    assert rec.bearings and rec.disks and rec.statuses
    batches = [b for _, b in rec.bearings]
    # continuity: no index gaps in normal operation, units and timing consistent
    for a, b in zip(batches, batches[1:]):
        assert b.first_sample_index == a.first_sample_index + a.n_samples
        assert b.start_time_s == pytest.approx(
            a.start_time_s + a.n_samples * a.sample_period_s, abs=1e-6
        )
    assert batches[0].sample_period_s == pytest.approx(1 / 25000.0)
    (idx, journal, speed), (d_idx, disk) = stitched(rec)
    assert np.all(np.isfinite(journal)) and np.all(np.isfinite(disk))
    assert np.abs(journal).max() < 1e-3  # metres: sub-millimetre orbits
    marks = dict(rec.phase_marks)
    # steady: the once-per-revolution frequency follows the spool speed (333.3 Hz at 20000 rpm)
    s0, s1 = marks['steady'] + 12500, marks['pull-up']
    sel = (idx >= s0) & (idx < s1)
    x = journal[sel, 0, 0] - journal[sel, 0, 0].mean()
    f = np.fft.rfftfreq(len(x), 1 / 25000.0)[
        np.argmax(np.abs(np.fft.rfft(x * np.hanning(len(x))))[1:]) + 1
    ]
    assert f == pytest.approx(20000 / 60, abs=3.0)
    assert np.median(speed[sel]) == pytest.approx(20000 * RPM, rel=1e-6)
    # pull-up (q < 0 at 50 m/s, 150 m/s^2 upward): the disk orbit moves down (-y, rotor frame) vs
    # steady
    steady_y = disk[(d_idx >= s0) & (d_idx < s1), 0, 1].mean()
    p0 = marks['pull-up'] + 12500
    pull_y = disk[(d_idx >= p0) & (d_idx < marks['roll']), 0, 1].mean()
    assert pull_y < steady_y - 5e-6
    # roll phase at 27000 rpm: the 1x frequency moved
    r_sel = idx >= marks['roll'] + 12500
    xr = journal[r_sel, 0, 0] - journal[r_sel, 0, 0].mean()
    fr = np.fft.rfftfreq(len(xr), 1 / 25000.0)[
        np.argmax(np.abs(np.fft.rfft(xr * np.hanning(len(xr))))[1:]) + 1
    ]
    assert fr == pytest.approx(27000 / 60, abs=6.0)
    assert rec.statuses[-1].dropped_steps == 0
    assert not rec.statuses[-1].inputs_stale


def test_the_node_keeps_real_time(ros_context, node_process):
    """In real time the node keeps pace (status real-time factor 1) and drops nothing.

    With a core busy elsewhere: it needs about half a core. If it does fall behind, the failure
    says how much CPU it got.
    """
    cpu0, wall0 = cpu_seconds(node_process.pid), time.monotonic()
    rec = play(
        ros_context,
        [
            Phase('steady', 2.0, 20000.0),
            Phase('pull-up', 2.0, 27000.0, rates_body=(0.0, -3.0, 0.0)),
        ],
    )
    cpu_share = (cpu_seconds(node_process.pid) - cpu0) / (time.monotonic() - wall0)
    contention = (
        f'the node got {cpu_share:.2f} of a core; load average {os.getloadavg()[0]:.1f} on '
        f'{os.cpu_count()} cores'
    )
    batches = [b for _, b in rec.bearings]
    gaps = sum(
        b.first_sample_index != a.first_sample_index + a.n_samples
        for a, b in zip(batches, batches[1:])
    )
    late = [s for s in rec.statuses if s.simulated_time > 1.0]
    assert late and np.median([s.real_time_factor for s in late]) == pytest.approx(
        1.0, abs=0.15
    ), contention
    assert rec.statuses[-1].dropped_steps == 0 and gaps == 0, f'{gaps} gaps; {contention}'
    assert not rec.statuses[-1].inputs_stale


def test_flight_loads_from_the_measured_specific_force(ros_context, node_on_clock):
    """aircraft/accel drives the maneuver loads while it is published.

    Level flight measured (+1 g at the CG) sags the disk by the gravity sag, a 4 g pull-up by four
    times as much, as the same rotor simulated offline with those loads; without the topic (twist
    only, no gravity) there is no sag.
    """
    import math

    from rotor_vib_node.model.assembly import load_model
    from rotor_vib_node.model.maneuver import GRAVITY_M_S2, ManeuverState
    from rotor_vib_node.solver.newmark import Inputs
    from rotor_vib_node.solver.simulation import Simulation

    g = GRAVITY_M_S2
    phases = [
        Phase('twist only', 1.5, 20000.0),
        Phase('level, measured', 1.5, 20000.0, specific_force_body=(0, 0, g)),
        Phase('4 g, measured', 1.5, 20000.0, specific_force_body=(0, 0, 4 * g)),
    ]
    rec = play(ros_context, phases, real_time_factor=0.5)
    _, (d_idx, disk) = stitched(rec)
    marks = [m for _, m in rec.phase_marks] + [int(d_idx[-1]) + 1]
    live = [
        disk[(d_idx >= a + (b - a) // 2) & (d_idx < b), 0, 1].mean()
        for a, b in zip(marks, marks[1:])
    ]

    def offline(n_g):
        model = load_model(REPO / 'config' / 'gas_generator.yaml')
        m = (
            ManeuverState.from_specific_force([0, 0, 0], [0, 0, 0], [0, 0, n_g * g])
            if n_g
            else ManeuverState()
        )
        sim = Simulation(
            model, lambda t: Inputs(20000 * RPM, 0.0, m), 25000.0, 2e-5, engine='reduced'
        )
        y = np.concatenate([d.xy_m[:, 0, 1] for _, d in sim.run(0.6)])
        return y[len(y) // 2:].mean()

    expected = [offline(n) for n in (0, 1, 4)]
    assert abs(live[0]) < 0.5e-6 and expected[1] < -3e-6  # no sag without the topic
    assert live[1] == pytest.approx(expected[1], rel=0.1), (live, expected)
    assert live[2] == pytest.approx(expected[2], rel=0.1), (live, expected)
    assert math.isclose(live[2] / live[1], 4.0, rel_tol=0.1)
