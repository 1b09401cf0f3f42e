"""Generate a labelled dataset from a spec (the package docstring).

The store, the runs as tasks, the labels.
"""

from __future__ import annotations

import math
from pathlib import Path
import shutil
import subprocess
import time

import numpy as np

from .datasheet import channel_positions, write_datasheet
from ..errors import RotorVibError


def source_commit() -> str:
    """Return the package's git commit (short), or '' outside a checkout."""
    try:
        r = subprocess.run(
            ['git', '-C', str(Path(__file__).resolve().parent), 'rev-parse', '--short', 'HEAD'],
            capture_output=True, text=True, timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return ''
    return r.stdout.strip() if r.returncode == 0 else ''


def _create_store(spec: dict, out: Path) -> dict:
    """Create (or check) the Zarr group: one array per sensor set. Returns {set: shape}."""
    import zarr

    from ..model.assembly import load_model
    from ..scenario import load_scenario
    from ..sensors import parse_sensors

    base = load_scenario(spec['base_scenario'])
    model = load_model(base.rotor_path, base.casing_model)
    rows: dict[str, int] = {}
    for r in spec['runs']:
        rows[r['sensor_set']] = max(rows.get(r['sensor_set'], 0),
                                    r['first_row'] + len(r['snapshots']))
    group = zarr.open_group(str(out / 'waveforms.zarr'), mode='a')
    shapes = {}
    for name, data in spec['sensor_sets'].items():
        if name not in rows:
            continue
        sensors = parse_sensors(data, name, model)
        channels = sensors.channels
        shape = (rows[name], len(channels), int(round(spec['snapshot_s'] * sensors.rate_hz)))
        if name in group:
            if tuple(group[name].shape) != shape:
                raise RotorVibError(
                    f'{out}: waveforms.zarr/{name} holds {tuple(group[name].shape)}, this spec '
                    f'makes {shape}: a different spec; use another --out'
                )
        else:
            dims = dimension_names(name, len(rows))
            arr = group.create_array(
                name,
                shape=shape,
                chunks=(1, shape[1], shape[2]),
                dtype='float32',
                fill_value=math.nan,
                compressors=zarr.codecs.BloscCodec(cname='zstd', clevel=5, shuffle='shuffle'),
                dimension_names=dims,
            )
            arr.attrs.update(
                channels=[c.name for c in channels],
                units=[c.unit for c in channels],
                kinds=[c.kind for c in channels],
                sample_rate_hz=sensors.rate_hz,
                dims=list(dims),
                long_name=f'sensor set {name}: the channels of each snapshot',
            )
            # the coordinates xarray reads: the row (snapshot) index, the channel names with
            # their units and kinds, the time of each sample within the snapshot
            _coordinate(group, dims[0], np.arange(shape[0], dtype='int64'), dims[0:1])
            _coordinate(group, dims[1], np.array([c.name for c in channels]), dims[1:2])
            _coordinate(group, f'{dims[1]}_unit', np.array([c.unit for c in channels]),
                        dims[1:2])
            _coordinate(group, f'{dims[1]}_kind', np.array([c.kind for c in channels]),
                        dims[1:2])
            where = channel_positions(data, len(channels))
            _coordinate(group, f'{dims[1]}_location', np.array([w[0] for w in where]),
                        dims[1:2])
            a = _coordinate(group, f'{dims[1]}_angle_deg',
                            np.array([w[1] for w in where], dtype=float), dims[1:2])
            a.attrs.update(units='deg', long_name='direction measured, from the rotor frame x '
                           'axis toward y (REP-103 body frame: 90 = up)')
            t = _coordinate(group, dims[2], np.arange(shape[2]) / sensors.rate_hz, dims[2:3])
            t.attrs.update(units='s', long_name='time within the snapshot')
        shapes[name] = shape
    return shapes


def dimension_names(sensor_set: str, n_sets: int) -> tuple[str, str, str]:
    """Return the (snapshot, channel, time) dimension names of a sensor set's array.

    Plain with one sensor set; prefixed with the set's name with more (their channels and row
    counts differ, and one xarray Dataset holds them all).
    """
    if n_sets == 1:
        return ('snapshot', 'channel', 'time')
    return (f'{sensor_set}_snapshot', f'{sensor_set}_channel', f'{sensor_set}_time')


def _coordinate(group, name: str, values: np.ndarray, dims):
    """Write a 1-D coordinate array (overwritten if there) named ``name`` along ``dims``."""
    text = values.dtype.kind in 'UO'
    values = values.astype(str) if text else values
    arr = group.create_array(name, shape=values.shape, dtype=str if text else values.dtype,
                             dimension_names=dims, overwrite=True)
    arr[...] = values
    return arr


def label_coordinates(out: Path, labels) -> None:
    """Give each sensor set's rows their labels as coordinates, then consolidate the metadata.

    Along the snapshot dimension: ``run_id``, ``label``, ``split``, ``severity``,
    ``severity_level``, ``speed_rpm``, ``rul_s``, ``detectability`` (what a researcher selects
    rows by); rows not written yet get -1 / NaN / ''.
    """
    import warnings

    import zarr

    group = zarr.open_group(str(out / 'waveforms.zarr'), mode='a')
    sets = [k for k in group.array_keys() if 'dims' in group[k].attrs]
    for name in sets:
        dims = tuple(group[name].attrs['dims'])
        n = group[name].shape[0]
        rows = labels[labels.sensor_set == name] if len(labels) else labels
        prefix = '' if dims[0] == 'snapshot' else f'{name}_'
        names = []
        for column, fill in (('run_id', -1), ('label', ''), ('split', ''), ('severity', math.nan),
                             ('severity_level', -1), ('speed_rpm', math.nan),
                             ('rul_s', math.nan), ('detectability', '')):
            values = np.full(n, fill, dtype=object if isinstance(fill, str) else type(fill))
            if len(rows) and column in rows:
                values[rows.offset.to_numpy()] = rows[column].to_numpy()
            _coordinate(group, f'{prefix}{column}', values, dims[0:1])
            names.append(f'{prefix}{column}')
        # CF's "coordinates": xarray makes these coordinates of the array, not variables beside it
        group[name].attrs['coordinates'] = ' '.join(
            names + [f'{dims[1]}_{c}' for c in ('unit', 'kind', 'location', 'angle_deg')])
    with warnings.catch_warnings():  # "not part of the Zarr v3 specification" (yet): xarray
        warnings.simplefilter('ignore')  # and zarr-python read it, and ask for it
        zarr.consolidate_metadata(str(out / 'waveforms.zarr'))


def generate(
    spec: dict,
    out: str | Path,
    scheduler: str | None = None,
    n_workers: int | None = None,
    progress=print,
    limit: int | None = None,
) -> dict:
    """Generate the runs not yet done (module docstring); returns counts and throughput.

    ``limit``: only the runs with ids below it this time (a sample to measure the per-run cost
    on, or a share of the work; a later call without it completes the dataset).
    """
    from ..sweep import read_manifest, run_tasks

    from ..jit import cache_is_warm

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    signature = runs_signature(spec['runs'])
    mark = out / 'runs.sha256'
    if mark.exists() and mark.read_text().strip() != signature and read_manifest(out, 'run'):
        raise RotorVibError(f'{out} holds a dataset of another spec (its runs differ from '
                            f'{spec["source"]}\'s); use another --out')
    write_self_contained_spec(spec, out)
    mark.write_text(signature + '\n')
    _create_store(spec, out)
    commit = source_commit()
    done = {i for i, rec in read_manifest(out, 'run').items() if rec.get('status') == 'done'}
    runs = spec['runs']
    pending = [r for r in runs if r['id'] not in done and (limit is None or r['id'] < limit)]
    snaps = sum(len(r['snapshots']) for r in pending)
    progress(f'dataset {spec["name"]}: {len(runs)} runs, {len(done)} already done, '
             f'{len(pending)} to run ({snaps} snapshots)')
    for warning in spec.get('warnings', []):
        progress(f'warning: {warning}')
    if pending and not cache_is_warm():
        progress('  the first run of each worker compiles the kernels (about 30-60 s on a first '
                 'install, then cached); the time left is estimated from the runs after it')
    t0 = time.time()
    simulated = [0.0]

    def describe(line):
        simulated[0] += line.get('simulated_s', 0.0)
        return f' ({line["name"]}, {simulated[0] / max(time.time() - t0, 1e-9):.2f} sim s/s)'

    counts = run_tasks(
        tasks(pending, spec, str(out), commit),
        _run,
        out / 'manifest.jsonl',
        f'{spec["name"]}-run',
        'run',
        scheduler,
        n_workers,
        progress,
        describe,
        total=len(pending),
    )
    wall = time.time() - t0
    final = read_manifest(out, 'run')
    labels = write_labels(out, runs, final)
    label_coordinates(out, labels)
    write_datasheet(out, spec, labels, final, commit)
    all_done = all(final.get(r['id'], {}).get('status') == 'done' for r in runs)
    sim_total = sum(rec.get('simulated_s', 0.0) for rec in final.values()
                    if rec.get('status') == 'done')
    wall_total = sum(rec.get('wall_s', 0.0) for rec in final.values() if rec.get('status') ==
                     'done')
    return {
        'runs': len(runs),
        'ran': len(pending),
        'done': counts['done'],
        'failed': counts['failed'],
        'all_done': all_done,
        'rows': len(labels),
        'wall_s': wall,
        'simulated_s_per_core_s': sim_total / wall_total if wall_total > 0 else 0.0,
    }


def runs_signature(runs: list[dict]) -> str:
    """Return a hash of what makes the runs (ids, names, seeds, splits, faults, snapshots).

    Two specs that expand to the same runs write the same dataset: a rerun from the dataset's
    own ``spec.yaml`` resumes it; another spec into the same folder is refused.
    """
    import hashlib
    import json

    keys = ('id', 'name', 'seed', 'split', 'label', 'fault', 'sensor_set', 'noise_scale',
            'snapshots')
    text = json.dumps([{k: r.get(k) for k in keys} for r in runs], sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def write_self_contained_spec(spec: dict, out: Path) -> None:
    """Write ``out/spec.yaml``: the spec with every file it names copied into ``out/inputs``.

    The base scenario and its rotor, each sensor set (as a file of its ``sensors:`` mapping) and
    each maneuver's scenario are copied and the spec's paths pointed at the copies, so that
    ``rotor-vib dataset DIR/spec.yaml`` reproduces the dataset anywhere; a recorded flight
    (``bag``) is too large to copy and keeps its absolute path. Rerun from ``DIR/spec.yaml``
    itself, it writes the same files.
    """
    import os

    import yaml

    from ..validation import load_yaml

    target = out / 'spec.yaml'
    if target.exists() and os.path.samefile(spec['source'], target):
        return  # rerun from the copy: it and inputs/ are what they were
    inputs = out / 'inputs'
    inputs.mkdir(exist_ok=True)
    shutil.copyfile(spec['source'], inputs / 'spec.original.yaml')  # as written, comments too
    raw = load_yaml(spec['source'])

    def scenario_copy(path: str, name: str) -> str:
        data = load_yaml(path)
        rotor = data.get('rotor') or ''
        rotor_path = (os.path.normpath(os.path.join(os.path.dirname(path), rotor)) if rotor
                      else None)
        if rotor_path:
            copy = inputs / os.path.basename(rotor_path)
            if not copy.exists() or not os.path.samefile(rotor_path, copy):
                shutil.copyfile(rotor_path, copy)
            data['rotor'] = copy.name
        _write_if_changed(inputs / name, yaml.safe_dump(data, sort_keys=False))
        return f'inputs/{name}'

    raw['base_scenario'] = scenario_copy(spec['base_scenario'], 'base_scenario.yaml')
    if raw.get('sensor_sets'):
        raw['sensor_sets'] = {}
        for key, data in spec['sensor_sets'].items():
            _write_if_changed(inputs / f'sensors_{key}.yaml',
                              yaml.safe_dump({'sensors': data}, sort_keys=False))
            raw['sensor_sets'][key] = f'inputs/sensors_{key}.yaml'
    for key, m in spec['maneuvers'].items():
        if m['kind'] == 'scenario':
            raw['maneuvers'][key]['scenario'] = scenario_copy(m['scenario'],
                                                              f'maneuver_{key}.yaml')
        elif m['kind'] == 'bag':
            raw['maneuvers'][key]['bag'] = m['bag']
    _write_if_changed(target, "# This dataset's spec, self-contained: the files it names are "
                      f'copies in inputs/ (from {spec["source"]}).\n'
                      + yaml.safe_dump(raw, sort_keys=False))


def _write_if_changed(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` unless it already holds exactly that (a rerun rewrites none)."""
    if not (path.exists() and path.read_text() == text):
        path.write_text(text)


BATCH_SIZE = 16  # rotors a batched task steps together


def tasks(pending: list[dict], spec: dict, out: str, commit: str) -> list:
    """Return the Dask tasks of the pending runs: batches where runs share a rotor, else one each.

    Runs the batched engine can step together (:func:`.runs.batchable`: healthy and blade-loss
    runs of one steady snapshot) go in groups of up to :data:`BATCH_SIZE` with the same maneuver
    and sensor set (``batched: false`` in the spec, or ``bags: true``, runs every run alone).
    """
    from .runs import batchable

    groups: dict[tuple, list] = {}
    single = []
    for r in pending:
        if spec['batched'] and not spec['bags'] and batchable(spec, r):
            groups.setdefault((r['maneuver'], r['sensor_set']), []).append(r)
        else:
            single.append(r)
    out_tasks = [(r['id'], (r, spec, out, commit)) for r in single]
    for group in groups.values():
        for i in range(0, len(group), BATCH_SIZE):
            chunk = group[i:i + BATCH_SIZE]
            out_tasks.append((-1 - chunk[0]['id'], (chunk, spec, out, commit)))
    return sorted(out_tasks, key=lambda t: t[1][0][0]['id'] if isinstance(t[1][0], list)
                  else t[1][0]['id'])


def _run(task_id, what, spec, out, commit):
    from .runs import run_dataset_batch, run_dataset_run

    if isinstance(what, list):
        return run_dataset_batch(-1 - task_id, what, spec, out, commit)
    return run_dataset_run(task_id, what, spec, out, commit)


def write_labels(out: Path, runs: list[dict], manifest: dict):
    """Write labels.parquet and labels.csv from the finished runs; returns the table."""
    import pandas as pd

    rows = []
    for r in runs:
        rec = manifest.get(r['id'])
        if rec and rec.get('status') == 'done':
            rows += rec['rows']
    table = pd.DataFrame(rows)
    if len(table):
        table = table.sort_values(['run_id', 'snapshot']).reset_index(drop=True)
    table.to_parquet(out / 'labels.parquet', index=False)
    table.to_csv(out / 'labels.csv', index=False)
    return table
