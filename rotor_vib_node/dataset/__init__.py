"""Labelled datasets: ``rotor-vib dataset SPEC.yaml --out DIR [--workers N | --scheduler ADDR]``.

A spec crosses fault classes (each a fault and its severities) with speeds, maneuvers (steady
body rates, a scenario's profiles, or a recorded flight's inputs from a bag), sensor sets and a
noise scale, as a grid (``repeats`` seeds each) or ``n_runs`` seeded random draws; and adds
run-to-failure progressions::

    name: smoke
    base_scenario: ../scenarios/sensors/casing_25k6.yaml  # rotor, casings, step, sensor set
    settle_s: 0.05            # simulated and dropped before each snapshot (start from rest)
    snapshot_s: 0.2           # signal kept per snapshot
    seed: 7
    sampling: grid            # or random (n_runs draws)
    repeats: 5
    splits: {train: 0.6, validation: 0.2, test: 0.2}     # by run, stratified by class
    expected_accuracy: 0.9    # what scripts/baseline_detector.py must reach (the datasheet)
    classes:
      - {label: healthy}
      - {label: outer_race, severities: [0.5, 1.0, 1.5],
         fault: {type: outer_race_spall, location: left, width_mm: 1.0, depth_mm: 0.02}}
    speed_rpm: [18000, 22000]                 # a list, or {min, max} for random draws
    maneuvers:
      level: {}
      pull_up: {angular_velocity_rad_s: [0, -0.5, 0], velocity_m_s: [150, 0, 0]}
      flight: {bag: ../../demo_output/flight_bag, start_s: 20}   # its speed and twist
    sensor_sets: {casing: ../scenarios/sensors/casing_25k6.yaml}  # default: the base's
    noise_scale: [1.0]
    progressions:             # run to failure: snapshots of a growing defect, with its RUL
      - {label: outer_race, severity: 0.5, failure_severity: 3.0, snapshot_every_s: 600,
         snapshots: 10, runs: 2, fault: {type: outer_race_spall, location: left,
         width_mm: 1.0, depth_mm: 0.02, growth: {law: exponential, rate_per_s: 3.0e-4}}}

DIR then holds ``waveforms.zarr`` (a Zarr group: one float32 array per sensor set, shape
(snapshots, channels, samples), one chunk per snapshot, zstd-compressed), ``labels.parquet`` and
``labels.csv`` (a row per snapshot; ``file`` and ``offset`` locate its samples), ``README.md``
(the datasheet), ``spec.yaml`` and ``inputs/`` (the spec, self-contained: what it names copied),
``manifest.jsonl`` (a line per finished run)
and, with ``bags: true``, an MCAP bag per run's first snapshot (steady or flown) in ``bags/``.
Load::

    import pandas as pd, zarr
    labels, waves = pd.read_parquet('DIR/labels.parquet'), zarr.open_group('DIR/waveforms.zarr')
    x = waves[labels.sensor_set[0]][labels.offset[0]]   # (channels, samples) of the first row

Why Zarr and not HDF5: workers write their own chunks of one array concurrently (HDF5 needs one
writer or MPI), so a dataset grows run by run on many machines, a killed run only leaves chunks
that its rerun overwrites, and Dask and object stores read it chunk by chunk.

Resumable and fault tolerant as sweeps are (:func:`rotor_vib_node.sweep.run_tasks`): a rerun
skips the runs in the manifest and retries the failed; Dask reruns a dead worker's runs.
"""

from .build import (
    dimension_names,
    generate,
    label_coordinates,
    runs_signature,
    source_commit,
    tasks,
    write_labels,
    write_self_contained_spec,
)
from .spec import CODES, load_spec, make_runs, run_seed, SPLITS

__all__ = [
    'CODES',
    'SPLITS',
    'dimension_names',
    'generate',
    'load_spec',
    'make_runs',
    'run_seed',
    'label_coordinates',
    'runs_signature',
    'source_commit',
    'tasks',
    'write_labels',
    'write_self_contained_spec',
]
