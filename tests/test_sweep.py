"""Sweeps on a Dask LocalCluster.

The same results as running the cases one by one, resumption, a failing case reported without
stopping the others, and a worker killed mid-sweep.
"""

import json

from conftest import REPO
import pytest
from rotor_vib_node.errors import ConfigError
from rotor_vib_node.sweep import load_sweep, read_manifest, run_case, run_sweep
from workers import killer_at_first_finish

SMOKE = REPO / 'config' / 'sweeps' / 'smoke.yaml'


def quiet(*_args):
    pass


@pytest.mark.cluster
def test_sweep_equals_cases_run_one_by_one_and_resumes(tmp_path):
    sweep = load_sweep(SMOKE)
    assert len(sweep['cases']) == 6
    result = run_sweep(sweep, tmp_path / 'a', n_workers=2, progress=quiet)
    assert result['all_done'] and result['done'] == 6
    manifest = read_manifest(tmp_path / 'a')
    for i in (0, 5):
        alone = run_case(i, sweep['cases'][i], sweep, str(tmp_path))
        assert alone['status'] == 'done'
        assert manifest[i]['result'] == alone['result']  # identical numbers
        assert manifest[i]['params'] == sweep['cases'][i] and manifest[i]['version']
    # a rerun skips everything that is done
    again = run_sweep(sweep, tmp_path / 'a', n_workers=1, progress=quiet)
    assert again['ran'] == 0 and again['all_done']
    lines = (tmp_path / 'a' / 'manifest.jsonl').read_text().splitlines()
    assert len(lines) == 6


@pytest.mark.cluster
def test_a_failing_case_is_reported_and_retried_on_rerun(tmp_path):
    sweep = load_sweep(SMOKE)
    good_base = sweep['base_scenario']
    sweep['cases'] = sweep['cases'][:3]
    sweep['cases'][1] = dict(sweep['cases'][1], speed_rpm=-5.0)  # the scenario rejects it
    result = run_sweep(sweep, tmp_path / 'b', n_workers=2, progress=quiet)
    assert result['done'] == 2 and result['failed'] == 1 and not result['all_done']
    failed = read_manifest(tmp_path / 'b')[1]
    assert failed['status'] == 'failed' and 'speed' in failed['error']
    sweep['cases'][1]['speed_rpm'] = 20000.0  # fixed: the rerun runs only that case
    sweep['base_scenario'] = good_base
    again = run_sweep(sweep, tmp_path / 'b', n_workers=1, progress=quiet)
    assert again['ran'] == 1 and again['all_done']


@pytest.mark.cluster
def test_a_worker_killed_mid_sweep_does_not_lose_or_repeat_cases(tmp_path):
    """A worker killed with SIGKILL while it holds cases: every case is run exactly once.

    The kill is decided on an event (the first finished case), not after a sleep that a fast or a
    loaded machine can outrun; Dask reruns its cases elsewhere and the manifest has every case
    exactly once.
    """
    from distributed import Client, LocalCluster

    sweep = load_sweep(SMOKE)
    sweep['cases'] = [
        dict(c, speed_rpm=c['speed_rpm'] + k) for k in (0, 1) for c in sweep['cases']
    ]  # 12 cases
    cluster = LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
    )
    killed = []
    try:
        with Client(cluster) as client:
            # at the first finished case 11 are still to run and each worker holds some
            kill_a_busy_worker = killer_at_first_finish(client, killed)
            result = run_sweep(
                sweep,
                tmp_path / 'c',
                scheduler=cluster.scheduler_address,
                progress=kill_a_busy_worker,
            )
    finally:
        cluster.close()
    assert killed, 'no worker held a case after the first one finished'
    lines = [json.loads(t) for t in (tmp_path / 'c' / 'manifest.jsonl').read_text().splitlines()]
    assert sorted(line['case'] for line in lines) == list(range(12))  # every case exactly once
    assert all(line['status'] == 'done' for line in lines) and result['all_done']


@pytest.mark.parametrize(
    'text,phrase',
    [
        ('name: x\nbase_scenario: nowhere.yaml\naxes: {speed_rpm: [1000]}\n', 'no such file'),
        (
            'name: x\nbase_scenario: ../scenarios/smoke.yaml\naxes: {spin: [1]}\n',
            'axes.spin: unknown axis',
        ),
        ('name: x\nbase_scenario: ../scenarios/smoke.yaml\naxes: {}\n', 'no axis to vary'),
        (
            'name: x\nbase_scenario: ../scenarios/smoke.yaml\nsampling: grid\naxes: {speed_rpm: '
            '{min: 1, max: 2}}\n',
            'a grid needs a list of values',
        ),
    ],
)
def test_bad_sweep_files_name_the_field(tmp_path, text, phrase):
    d = tmp_path / 'sweeps'
    d.mkdir()
    (tmp_path / 'scenarios').symlink_to(REPO / 'config' / 'scenarios')
    (d / 's.yaml').write_text(text)
    with pytest.raises(ConfigError) as info:
        load_sweep(d / 's.yaml')
    assert phrase in str(info.value)


def test_random_sampling_is_seeded(tmp_path):
    d = tmp_path / 'sweeps'
    d.mkdir()
    (tmp_path / 'scenarios').symlink_to(REPO / 'config' / 'scenarios')
    (d / 'r.yaml').write_text(
        'name: r\nbase_scenario: ../scenarios/smoke.yaml\nsampling: random\nseed: 7\n'
        'n_cases: 5\naxes: {speed_rpm: {min: 10000, max: 45000}, maneuver_model: [paper, '
        'consistent]}\n'
    )
    a, b = load_sweep(d / 'r.yaml')['cases'], load_sweep(d / 'r.yaml')['cases']
    assert a == b and len(a) == 5 and all(10000 <= c['speed_rpm'] <= 45000 for c in a)


def test_batched_bifurcation_matches_the_case_by_case_runs(tmp_path):
    """All speeds stepped together give the once-per-revolution samples of the Dask sweep.

    The same as its per-case runs (periodic motion: one point per speed, to 1 % of the orbit).
    """
    import numpy as np
    from rotor_vib_node.sweep import poincare_batched

    speeds = [20000.0, 27000.0]
    batched = poincare_batched(speeds, 'roll', 3.0, 0.2, 0.15, threads=2)
    sweep = load_sweep(SMOKE)
    sweep['duration_s'], sweep['transient_s'] = 0.2, 0.15
    for (bx, by), speed in zip(batched, speeds):
        line = run_case(0, {'speed_rpm': speed, 'roll_rate_rad_s': 3.0}, sweep, str(tmp_path))
        assert line['status'] == 'done'
        with np.load(tmp_path / 'case_0000.npz') as d:
            cx, cy = d['poincare_x_m'], d['poincare_y_m']
        orbit = line['result']['pp_x_um'] * 1e-6
        assert len(bx) > 10 and len(cx) > 10
        assert abs(np.median(bx) - np.median(cx)) < 0.01 * orbit
        assert abs(np.median(by) - np.median(cy)) < 0.01 * orbit
