"""The node's input policy (rotor_vib_node.live_inputs), without ROS.

Staleness and message order.
"""

import math

import numpy as np
from rotor_vib_node.live_inputs import LiveInputs


def fresh(timeout=0.5):
    return LiveInputs(rated_speed_rad_s=4712.0, stale_timeout_s=timeout)


def test_out_of_order_is_rejected_while_live_and_accepted_after_a_stale_gap():
    li = fresh()
    assert li.set_twist((1.0, 0, 0), (50, 0, 0), now_s=10.0, stamp_s=100.0) is None
    # live: an older stamp is out of order and ignored
    assert 'out of order' in li.set_twist((2.0, 0, 0), (50, 0, 0), now_s=10.1, stamp_s=50.0)
    assert li.omega_body[0] == 1.0 and li.events.out_of_order == 1
    # the simulator was restarted (stamps from zero) after a gap longer than the timeout: followed
    # again
    assert li.set_twist((3.0, 0, 0), (50, 0, 0), now_s=11.0, stamp_s=0.5) is None
    assert li.omega_body[0] == 3.0
    assert li.set_speed(1000.0, now_s=11.0, stamp_s=0.5) is None
    assert 'out of order' in li.set_speed(900.0, now_s=11.1, stamp_s=0.4)
    assert li.set_speed(800.0, now_s=12.0, stamp_s=0.1) is None and li.speed_rad_s == 800.0


def test_stale_twist_zeroes_the_rates_and_holds_the_speed():
    li = fresh()
    li.set_twist((1.0, -2.0, 0.5), (60, 0, 0), now_s=1.0)
    li.set_speed(2000.0, now_s=1.0)
    live = li.at(1.3)
    assert not li.twist_stale(1.3) and live.speed_rad_s == 2000.0
    stale = li.at(1.6)
    assert li.twist_stale(1.6) and li.speed_stale(1.6)
    assert stale.speed_rad_s == 2000.0
    assert math.isclose(float(abs(stale.maneuver.omega_rad_s).max()), 0.0)
    assert not math.isclose(float(abs(live.maneuver.omega_rad_s).max()), 0.0)


def test_a_clock_that_jumped_back_makes_the_inputs_stale_and_forget_times_restarts_them():
    li = fresh()
    li.set_twist((1.0, 0, 0), (50, 0, 0), now_s=20.0, stamp_s=20.0)
    assert not li.twist_stale(20.2)
    assert li.twist_stale(3.0)  # the clock went back to 3 s: the old message is not current
    li.forget_times()
    assert li.twist_stale(3.0) and li.speed_stale(3.0)
    assert li.set_twist((0.5, 0, 0), (50, 0, 0), now_s=3.0, stamp_s=3.0) is None
    assert not li.twist_stale(3.1)


def test_inputs_silent_in_wall_time_are_reported_even_when_the_node_clock_stopped():
    li = fresh(timeout=0.5)
    assert li.silent(100.0) == ['twist', 'speed']  # nothing arrived yet
    li.set_twist((0.1, 0, 0), (50, 0, 0), now_s=7.0, wall_s=100.0)
    li.set_speed(1000.0, now_s=7.0, wall_s=100.0)
    assert li.silent(100.9) == []
    # the node clock (/clock) stopped at 7.0: by it the inputs look fresh, by wall time they are
    # silent
    assert not li.twist_stale(7.0) and li.silent(101.1) == ['twist', 'speed']
    # a rejected message still shows the stream is alive (it is reported as rejected, not as
    # silent)
    li.set_speed(float('nan'), now_s=7.0, wall_s=101.5)
    assert li.silent(102.0) == ['twist']
    li.stale_timeout_s = 3.0
    assert li.silent_limit_s() == 3.0 and li.silent(103.0) == []


def test_measured_flight_loads_replace_the_twist_derived_ones_while_fresh():
    """Measured loads (aircraft/accel) drive the maneuver state while fresh.

    The specific force and angular acceleration at the CG; stale, absent, rejected or disabled
    (paper model), the twist-derived loads apply.
    """
    from rotor_vib_node.model.maneuver import GRAVITY_M_S2, ManeuverState

    li = fresh(timeout=0.5)
    li.set_twist((0.0, -0.3, 0.0), (200.0, 0, 0), now_s=1.0)
    assert (
        li.loads_source(1.0) == 'twist' and li.at(1.0).maneuver.velocity_m_s[2] == 200.0
    )  # never received
    assert li.set_accel((0, 0, 4 * GRAVITY_M_S2), (0.5, 0, 0), now_s=1.0, stamp_s=1.0) is None
    m = li.at(1.2).maneuver
    expected = ManeuverState.from_specific_force(
        (0.0, -0.3, 0.0), (0.5, 0, 0), (0, 0, 4 * GRAVITY_M_S2)
    )
    assert li.loads_source(1.2) == 'accel'
    for name in ('omega_rad_s', 'omega_dot_rad_s2', 'velocity_m_s', 'accel_m_s2', 'gravity_m_s2'):
        assert list(getattr(m, name)) == list(getattr(expected, name)), name
    assert li.loads_source(1.6) == 'twist'  # stale: back to the twist
    for bad, phrase in [((np.nan, 0, 0), 'non-finite'), ((0, 0, 1e4), 'out of range')]:
        assert phrase in li.set_accel(bad, (0, 0, 0), now_s=2.0)
    assert (
        li.loads_source(2.0) == 'twist' and li.events.rejected == 2
    )  # the rejected ones kept nothing
    assert li.set_accel((0, 0, 9.8), (0, 0, 0), now_s=2.0, stamp_s=3.0) is None
    assert 'out of order' in li.set_accel((0, 0, 9.8), (0, 0, 0), now_s=2.05, stamp_s=2.5)
    li.accel_enabled = False
    assert li.loads_source(2.0) == 'twist'
