"""numpy batches <-> messages: layout, round trip, size checks, and the fast array path."""

import array

import numpy as np
import pytest
from rotor_vib_node.batches import BearingBatch, DiskBatch
from rotor_vib_node.formats import conversions as conv


def make_bearing_batch(n=7, first=42, start=12.25):
    rng = np.random.default_rng(1)
    return BearingBatch(
        start_time_s=start,
        sample_period_s=4e-5,
        first_sample_index=first,
        bearing_names=['left', 'right'],
        spool_speed_rad_s=rng.uniform(300, 4700, n),
        shaft_angle_rad=rng.uniform(0, 6.28, n),
        journal_xy_m=rng.normal(0, 1e-5, (n, 2, 2)),
        ring_xy_m=rng.normal(0, 1e-5, (n, 2, 2)),
    )


def test_bearing_round_trip_and_row_major_layout():
    batch = make_bearing_batch()
    msg = conv.bearing_msg(batch, 'rotor')
    assert isinstance(msg.journal_x, array.array) and msg.journal_x.typecode == 'd'
    assert msg.n_samples == 7 and msg.first_sample_index == 42 and msg.header.frame_id == 'rotor'
    # element k * n_bearings + b is bearing b at sample k
    assert msg.journal_x[3 * 2 + 1] == batch.journal_xy_m[3, 1, 0]
    assert msg.ring_y[5 * 2 + 0] == batch.ring_xy_m[5, 0, 1]
    back = conv.bearing_batch(msg)
    assert back.start_time_s == pytest.approx(12.25, abs=1e-9)
    assert back.bearing_names == ['left', 'right']
    np.testing.assert_array_equal(back.journal_xy_m, batch.journal_xy_m)
    np.testing.assert_array_equal(back.ring_xy_m, batch.ring_xy_m)
    np.testing.assert_array_equal(back.spool_speed_rad_s, batch.spool_speed_rad_s)
    np.testing.assert_array_equal(back.shaft_angle_rad, batch.shaft_angle_rad)


def test_disk_round_trip():
    xy = np.arange(5 * 3 * 2, dtype=float).reshape(5, 3, 2) * 1e-6
    batch = DiskBatch(
        start_time_s=1.0,
        sample_period_s=1e-4,
        first_sample_index=0,
        disk_names=['d1', 'd2', 'd3'],
        node_indices=[5, 9, 14],
        xy_m=xy,
    )
    msg = conv.disk_msg(batch, 'rotor')
    assert list(msg.node_indices) == [5, 9, 14]
    assert msg.y[4 * 3 + 2] == xy[4, 2, 1]
    back = conv.disk_batch(msg)
    np.testing.assert_array_equal(back.xy_m, xy)
    assert back.node_indices == [5, 9, 14]


def test_inconsistent_message_is_rejected():
    msg = conv.bearing_msg(make_bearing_batch(), 'rotor')
    msg.n_samples = 8
    with pytest.raises(ValueError, match='journal_x'):
        conv.bearing_batch(msg)


def test_batch_shapes_are_checked():
    with pytest.raises(ValueError, match='journal_xy_m'):
        BearingBatch(
            0.0,
            1e-4,
            0,
            ['left'],
            np.zeros(3),
            np.zeros(3),
            np.zeros((3, 2, 2)),
            np.zeros((3, 1, 2)),
        )
    with pytest.raises(ValueError, match='sample_period_s'):
        DiskBatch(0.0, 0.0, 0, ['d'], [1], np.zeros((2, 1, 2)))


def test_time_msg_carries_nanoseconds():
    stamp = conv.time_msg(3.999999999)
    assert (stamp.sec, stamp.nanosec) == (3, 999999999)
    stamp = conv.time_msg(1.9999999999)
    assert (stamp.sec, stamp.nanosec) == (2, 0)
    assert conv.time_from_msg(conv.time_msg(123.456789)) == pytest.approx(123.456789, abs=1e-9)


def test_spool_speed_units():
    from rotor_vib_node.ros.node import spool_speed_rad_s

    assert spool_speed_rad_s(60.0, 'rpm', 1.0) == pytest.approx(2 * np.pi)
    assert spool_speed_rad_s(5.0, 'rad_s', 1.0) == 5.0
    assert spool_speed_rad_s(50.0, 'percent', 4000.0) == pytest.approx(2000.0)
    with pytest.raises(ValueError):
        spool_speed_rad_s(1.0, 'rps', 1.0)
