"""The viewer topics (analysis/views.py), the late-step count, and what a simulate bag carries.

A channel's waveform and a disk's orbit repeat the batch's values; the spectra come every period
from the latest window; late steps count only what is more than a period past its tick; a
``simulate`` bag has its configuration latched and in MCAP metadata records, and the viewer
topics beside the batches.
"""

from bags import simulate_bag
import numpy as np
import pytest
from rotor_vib_node.analysis import views
from rotor_vib_node.analysis.signals import amplitude_spectrum
from rotor_vib_node.batches import DiskBatch, SensorBatch
from rotor_vib_node.status import late_step_count

FS = 25600.0


def _sensor_batch(t0_s, first, n, fs=FS, f_hz=1000.0, amp=3.0):
    t = t0_s + np.arange(n) / fs
    samples = np.column_stack([amp * np.sin(2 * np.pi * f_hz * t),
                               0.5 * np.cos(2 * np.pi * 50 * t), np.full(n, 7.0)])
    return SensorBatch(t0_s, 1.0 / fs, first, ['acc', 'prox', 'speed'], ['m/s^2', 'm', 'rad/s'],
                       ['accelerometer', 'probe', 'tach'], samples)


def test_channel_and_orbit_messages_repeat_the_batch():
    sb = _sensor_batch(1.5, 300, 64)
    out = views.sensor_channel_msgs(sb, 'rotor')
    assert [t for t, _ in out] == ['/rotor/view/sensor/acc', '/rotor/view/sensor/prox',
                                   '/rotor/view/sensor/speed']
    for c, (_, msg) in enumerate(out):
        np.testing.assert_array_equal(np.asarray(msg.samples), sb.samples[:, c])
        assert (msg.first_sample_index, msg.sample_period) == (300, 1.0 / FS)
        assert msg.header.stamp.sec == 1 and msg.header.stamp.nanosec == 500_000_000
    xy = np.random.default_rng(1).normal(size=(20, 2, 2))
    db = DiskBatch(0.25, 1e-4, 10, ['d1', 'd2'], [3, 7], xy)
    orbits = views.orbit_msgs(db, 'rotor')
    assert [t for t, _ in orbits] == ['/rotor/view/orbit/d1', '/rotor/view/orbit/d2']
    for d, (_, msg) in enumerate(orbits):
        np.testing.assert_array_equal(np.asarray(msg.x), xy[:, d, 0])
        np.testing.assert_array_equal(np.asarray(msg.y), xy[:, d, 1])


def test_spectra_come_every_period_from_the_latest_window():
    view = views.SpectrumView('rotor')
    n_win = views.spectrum_window(1.0 / FS)
    assert n_win == 2048  # 0.1 s at 25.6 kHz: 2560 samples, nearest power of two
    batch_n = 256
    signal = []
    got = []
    for k in range(int(1.3 * FS / batch_n)):
        sb = _sensor_batch(k * batch_n / FS, k * batch_n, batch_n)
        signal.append(sb.samples)
        got += view.push(sb)
    signal = np.concatenate(signal)
    acc = [m for t, m in got if t == '/rotor/view/spectrum/acc']
    assert {t for t, _ in got} == {'/rotor/view/spectrum/acc', '/rotor/view/spectrum/prox'}
    period = int(round(views.SPECTRUM_PERIOD_S * FS))
    due = [n_win + j * period for j in range(len(acc))]
    assert due[-1] <= len(signal) < due[-1] + period  # every one that became due
    for msg, d in zip(acc, due):
        stamp = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
        assert stamp == pytest.approx((d - 1) / FS, abs=1e-9)
        _, expected = amplitude_spectrum(signal[d - n_win: d, 0], FS)
        np.testing.assert_allclose(np.asarray(msg.amplitude), expected, rtol=1e-12, atol=1e-15)
    # a gap starts the window afresh: the next spectrum a whole window after it
    after_gap = 10 * len(signal)
    assert view.push(_sensor_batch(after_gap / FS, after_gap, n_win - 1)) == []
    last = after_gap + n_win - 1
    assert len(view.push(_sensor_batch(last / FS, last, 1))) == 2


def test_late_steps_count_only_what_is_more_than_a_period_past_its_tick():
    h, period = 1e-5, 0.01
    per = int(round(period / h))
    # ordinary jitter: a tick up to a period late computes its steps on time
    for late_by in (0.0, 0.3 * period, 0.99 * period):
        backlog = period + late_by
        assert late_step_count(backlog, int(backlog / h + 1e-9), h, period) == 0
    # a stall: 5 periods behind, caught up three periods a tick. Tick 1 computes the oldest 3
    # periods (all older than two periods: late); tick 2, a period later, is 3 periods behind and
    # computes them: the oldest one late; tick 3 is a period behind: on time. Each step counted
    # once, by the tick that computes it (the tick-by-tick backlog, counted again, would give 6)
    backlog, late = 5 * period, []
    for _ in range(3):
        n = min(int(round(backlog / h)), 3 * per)
        late.append(late_step_count(backlog, n, h, period))
        backlog = backlog - n * h + period
    assert late == [3 * per - 1, per - 1, 0]  # the step exactly two periods old is not late
    assert late_step_count(2.5 * period, 3 * per, h, period) == pytest.approx(per // 2, abs=1)


@pytest.fixture(scope='module')
def sensor_bag(tmp_path_factory):
    out = tmp_path_factory.mktemp('views') / 'bag'
    r = simulate_bag('sensors/casing_25k6.yaml', out, 0.65)
    assert r.returncode == 0, r.stderr[-2000:]
    return out


def test_a_simulate_bag_holds_its_configuration_and_the_viewer_topics(sensor_bag):
    from mcap.reader import make_reader
    from rotor_vib_node.formats.typestore import typestore
    import yaml

    (path,) = sorted(sensor_bag.glob('*.mcap'))
    store = typestore()
    with open(path, 'rb') as handle:
        reader = make_reader(handle)
        records = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        per_topic = {}
        for schema, channel, message in reader.iter_messages():
            per_topic.setdefault(channel.topic, []).append(
                store.deserialize_cdr(message.data, schema.name))
    assert set(records) == {'rotor_vib', 'rotor', 'sensors'}
    assert 'stations' in yaml.safe_load(records['rotor']['yaml']) or 'layers' in yaml.safe_load(
        records['rotor']['yaml'])
    sensors = yaml.safe_load(records['sensors']['yaml'])
    names = [c['name'] for c in sensors['channels']]
    assert float(records['sensors']['rate_hz']) == 25600.0
    # latched configuration: the sensor set and the (empty) ground truth at t = 0
    (config,) = per_topic['/rotor/sensor_config']
    assert yaml.safe_load(config.data) == sensors
    assert len(per_topic['/rotor/fault_state'][0].faults) == 0
    # the viewer topics: each channel's waveform is its column of the batches
    batches = per_topic['/rotor/sensors']
    for c, name in enumerate(names):
        waves = per_topic[f'/rotor/view/sensor/{name}']
        assert len(waves) == len(batches)
        for wave, batch in zip(waves, batches):
            n = len(batch.channel_names)
            np.testing.assert_array_equal(wave.samples, np.asarray(batch.samples)[c::n])
    kinds = dict(zip(batches[0].channel_names, batches[0].kinds))
    spectra = {n for n in names if f'/rotor/view/spectrum/{n}' in per_topic}
    assert spectra == {n for n, k in kinds.items() if k in views.SPECTRUM_KINDS}
    orbit = per_topic['/rotor/view/orbit/disk1']
    disks = per_topic['/rotor/disk_orbit']
    nd = len(disks[0].disk_names)
    np.testing.assert_array_equal(orbit[3].x, np.asarray(disks[3].x)[0::nd])


def _mosaic_panels(node) -> list[str]:
    """Return the panel ids of a Foxglove layout's mosaic tree."""
    if isinstance(node, str):
        return [node]
    return _mosaic_panels(node['first']) + _mosaic_panels(node['second'])


def test_the_shipped_foxglove_layout_opens_a_simulate_bag_with_every_panel_filled(sensor_bag):
    """Read as Foxglove reads it: @mcap/core, @mcap/support, rosmsg2-serialization (Node.js)."""
    import json
    import shutil
    import subprocess

    from conftest import REPO

    client = REPO / 'tools' / 'foxglove_client'
    layout_file = REPO / 'config' / 'foxglove' / 'rotor_vib.json'
    layout = json.loads(layout_file.read_text())
    assert sorted(_mosaic_panels(layout['layout'])) == sorted(layout['configById'])
    node = shutil.which('node')
    assert node, 'Node.js is needed (make setup says how)'
    r = subprocess.run([node, str(client / 'check_bag.js'), str(layout_file),
                        *map(str, sorted(sensor_bag.glob('*.mcap')))],
                       capture_output=True, text=True, timeout=300, cwd=client)
    assert r.returncode == 0, r.stderr[-3000:]
    seen = json.loads(r.stdout)
    assert {'rotor', 'sensors', 'rotor_vib'} <= set(seen['metadata'])
    assert 'layers' in seen['metadata']['rotor']['yaml']
    assert seen['schemas']['/rotor/view/orbit/disk1'] == 'rotor_vib_msgs/msg/Orbit'
    for panel, paths in seen['panels'].items():
        assert paths, panel
        for p in paths:
            assert p['messages'] > 0 and p['values'] > 0, (panel, p)
            if panel.startswith('Plot!'):
                assert p['numeric'], (panel, p)
        if layout['configById'][panel].get('xAxisVal') == 'custom':  # y against x: same length
            assert paths[0]['values'] == paths[-1]['values'], (panel, paths)


def test_metadata_records_group_the_custom_data():
    from rotor_vib_node.formats.bag import metadata_records

    custom = {'rotor_vib_version': '0.1.0', 'rotor_file': 'r.yaml', 'rotor_yaml': 'name: r',
              'sensors_yaml': 'rate_hz: 25600', 'sensor_rate_hz': '25600.0',
              'faults_yaml': '- {type: rub}', 'faults': 'rub@disk1 (rub, disk1)',
              'internal_step_s': '2e-05'}
    assert metadata_records(custom) == {
        'rotor_vib': {'rotor_vib_version': '0.1.0', 'internal_step_s': '2e-05'},
        'rotor': {'file': 'r.yaml', 'yaml': 'name: r'},
        'sensors': {'yaml': 'rate_hz: 25600', 'rate_hz': '25600.0'},
        'faults': {'yaml': '- {type: rub}', 'faults': 'rub@disk1 (rub, disk1)'},
    }
