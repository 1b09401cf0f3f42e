"""A dataset spec (``rotor-vib dataset SPEC.yaml``): validated, and expanded into runs.

See :mod:`rotor_vib_node.dataset` for the file's fields. Everything a worker needs goes into
plain dicts (sent to Dask workers); a run's identity (its id, name, seed and split) follows from
the spec alone, so a rerun of the same spec finds the same runs.
"""

from __future__ import annotations

import itertools
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ConfigError
from ..validation import Fields, load_yaml

# fault type -> the code in run names (CWRU and Paderborn style: OR, IR, B; N for normal)
CODES = {
    'healthy': 'N',
    'outer_race_spall': 'OR',
    'inner_race_spall': 'IR',
    'ball_spall': 'B',
    'rub': 'RUB',
    'crack': 'CRK',
    'unbalance_change': 'UNB',
    'oil_loss': 'OIL',
    'damper_wear': 'SFD',
    'spring_crack': 'SPR',
}
SPLITS = ('train', 'validation', 'test')


def _path(spec_path: str, value: str) -> str:
    return os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(spec_path)), value))


def _file(f: Fields, key: str, spec_path: str, folder: bool = False) -> str:
    path = _path(spec_path, f.text(key))
    if not (os.path.isdir(path) if folder else os.path.isfile(path)):
        raise ConfigError(f.source, f.field(key), f'no such {"folder" if folder else "file"}: '
                          f'{path}')
    return path


def _choices(f: Fields, key: str, default, bounds: dict) -> Any:
    """Return a list of numbers (grid or random pick) or {min, max} (random draws)."""
    raw = f.raw(key, default)
    if isinstance(raw, dict):
        r = f.sub(key)
        out = {'min': r.number('min', **bounds), 'max': r.number('max', **bounds)}
        r.done()
        if out['max'] < out['min']:
            raise ConfigError(f.source, f.field(key), 'max is below min')
        return out
    if not isinstance(raw, list):
        raw = [raw]
        f.data = {**f.data, key: raw}
    values = f.numbers(key, default=default, **bounds)
    if not values:
        raise ConfigError(f.source, f.field(key), 'must not be empty')
    return values


def _maneuver(f: Fields, spec_path: str) -> dict:
    """Return a steady maneuver (body rates, velocity), a scenario's profiles or a flight's."""
    if f.has('bag'):
        m = {'kind': 'bag', 'bag': _file(f, 'bag', spec_path, folder=True),
             'start_s': f.number('start_s', 0.0, nonnegative=True)}
    elif f.has('scenario'):
        m = {'kind': 'scenario', 'scenario': _file(f, 'scenario', spec_path),
             'start_s': f.number('start_s', 0.0, nonnegative=True)}
    else:
        m = {
            'kind': 'steady',
            'angular_velocity_rad_s': f.numbers('angular_velocity_rad_s', 3, [0.0, 0.0, 0.0],
                                                minimum=-20.0, maximum=20.0),
            'velocity_m_s': f.numbers('velocity_m_s', 3, [0.0, 0.0, 0.0], minimum=-1000.0,
                                      maximum=1000.0),
        }
    f.done()
    return m


# split_by's words -> the run fields whose values make a group that goes to one split whole
SPLIT_BY = {
    'seed': (),
    'condition': ('speed_rpm', 'maneuver', 'sensor_set', 'noise_scale'),
    'speed': ('speed_rpm',),
    'maneuver': ('maneuver',),
    'sensor_set': ('sensor_set',),
    'noise': ('noise_scale',),
    'severity': ('severity_level',),
}


def parse_split_by(f: Fields, path: str) -> tuple[str, ...]:
    """Return ``split_by`` (a word or a list of them, :data:`SPLIT_BY`) as the run fields."""
    raw = f.raw('split_by', 'seed')
    words = [raw] if isinstance(raw, str) else raw
    if not isinstance(words, list) or not words:
        raise ConfigError(path, 'split_by', f'expected one of {", ".join(SPLIT_BY)} or a list '
                          f'of them, got {raw!r}')
    return split_fields(words, path)


def split_fields(words: list[str], source: str = 'split_by') -> tuple[str, ...]:
    """Return the run fields that ``split_by`` words group by (:data:`SPLIT_BY`), each once."""
    fields: list[str] = []
    for w in words:
        if w not in SPLIT_BY:
            raise ConfigError(source, 'split_by', f'unknown {w!r}: expected one of '
                              f'{", ".join(SPLIT_BY)}')
        fields += [k for k in SPLIT_BY[w] if k not in fields]
    return tuple(fields)


def _condition(c: Fields, spec: dict) -> dict:
    """Return a progression's operating condition (its defaults: the spec's first values).

    ``speed_rpm``: a number, or a list that the speed follows over the life (linearly in
    operating time, from the first snapshot to the failure).
    """
    speeds = spec['speed_rpm']
    first_speed = (speeds['min'] if isinstance(speeds, dict) else speeds[0])
    raw = c.raw('speed_rpm', first_speed)
    speed = c.numbers('speed_rpm', default=[first_speed], minimum=0.0, maximum=2e5) \
        if isinstance(raw, list) else [c.number('speed_rpm', first_speed, minimum=0.0,
                                                maximum=2e5)]
    out = {
        'speed_rpm': speed,
        'maneuver': c.text('maneuver', next(iter(spec['maneuvers']))),
        'sensor_set': c.text('sensor_set', next(iter(spec['sensor_sets']))),
        'noise_scale': c.number('noise_scale', spec['noise_scale'][0]
                                if isinstance(spec['noise_scale'], list) else 1.0, minimum=0.0),
    }
    for key, known in (('maneuver', spec['maneuvers']), ('sensor_set', spec['sensor_sets'])):
        if out[key] not in known:
            raise ConfigError(c.source, c.field(key), f'unknown {out[key]!r}: the spec has '
                              f'{", ".join(known)}')
    if not speed:
        raise ConfigError(c.source, c.field('speed_rpm'), 'must not be empty')
    c.done()
    return out


def load_spec(path: str | Path) -> dict:
    """Validate a dataset spec (module docstring); returns a plain dict with its ``runs``."""
    from ..model.assembly import load_model
    from ..scenario import load_scenario

    path = str(path)
    f = Fields(load_yaml(path), path)
    base_path = _file(f, 'base_scenario', path)
    base = load_scenario(base_path)
    spec: dict[str, Any] = {
        'name': f.text('name'),
        'source': path,
        'base_scenario': base_path,
        'settle_s': f.number('settle_s', 0.05, nonnegative=True, maximum=60.0),
        'snapshot_s': f.number('snapshot_s', 0.5, positive=True, maximum=600.0),
        'seed': f.integer('seed', 0, minimum=0),
        'sampling': f.text('sampling', 'grid', choices=('grid', 'random')),
        'n_runs': f.integer('n_runs', 100, minimum=1, maximum=10**6),
        'repeats': f.integer('repeats', 1, minimum=1, maximum=10**5),
        'bags': f.boolean('bags', False),
        'batched': f.boolean('batched', True),
        'expected_accuracy': f.number('expected_accuracy', 0.0, minimum=0.0, maximum=1.0),
    }
    spec['splits'] = _read_splits(f)
    spec['split_by'] = parse_split_by(f, path)
    spec['speed_rpm'] = _choices(f, 'speed_rpm', base.speeds_rpm[-1:],
                                 {'minimum': 0.0, 'maximum': 2e5})
    spec['noise_scale'] = _choices(f, 'noise_scale', [1.0], {'minimum': 0.0, 'maximum': 1e6})
    mf = f.sub('maneuvers', {'level': {}})
    spec['maneuvers'] = {str(k): _maneuver(mf.sub(k), path) for k in list(mf.data)}
    mf.done()
    if not spec['maneuvers']:
        raise ConfigError(path, 'maneuvers', 'must not be empty')
    model = load_model(base.rotor_path, base.casing_model)
    spec['sensor_sets'] = _read_sensor_sets(f, base, model)
    spec['classes'] = _read_classes(f)
    spec['progressions'] = [_read_progression(p, spec) for p in f.subs('progressions', [])]
    f.done()
    _check_faults(spec, model)
    spec['runs'] = make_runs(spec)
    return spec


def _read_splits(f: Fields) -> dict[str, float]:
    """Return the split fractions (train, validation, test), which add up to 1."""
    sp = f.sub('splits', {'train': 0.6, 'validation': 0.2, 'test': 0.2})
    splits = {k: sp.number(k, 0.0, minimum=0.0, maximum=1.0) for k in SPLITS}
    sp.done()
    if not math.isclose(sum(splits.values()), 1.0, abs_tol=1e-9):
        raise ConfigError(f.source, 'splits', f'the fractions add up to {sum(splits.values()):g}, '
                          'not 1')
    return splits


def _read_sensor_sets(f: Fields, base, model) -> dict[str, Any]:
    """Return the sensor sets by name: files with a sensors mapping (default: the base's)."""
    from ..sensors import parse_sensors

    path = f.source
    sets_f = f.sub('sensor_sets', {})
    sets = {}
    for key in list(sets_f.data):
        file = _file(sets_f, key, path)
        data = load_yaml(file)
        data = data.get('sensors') if isinstance(data, dict) and 'sensors' in data else data
        parse_sensors(data, file, model)  # refused here, naming the file's field
        sets[str(key)] = data
    sets_f.done()
    if not sets:
        if base.sensors is None:
            raise ConfigError(path, 'sensor_sets', 'the base scenario has no sensors: name a '
                              'sensor set')
        sets = {'base': base.sensors}
    return sets


def _read_classes(f: Fields) -> list[dict]:
    """Return the classes: a unique label, a fault (none: healthy) and its severities."""
    classes = []
    for c in f.subs('classes', allow_empty=False):
        fault = c.raw('fault', None)
        entry = {'label': c.text('label'), 'fault': fault,
                 'severities': c.numbers('severities', default=[1.0], positive=True)}
        c.done()
        classes.append(entry)
    labels = [c['label'] for c in classes]
    if len(set(labels)) != len(labels):
        raise ConfigError(f.source, 'classes', 'labels must be unique')
    return classes


def _read_progression(p: Fields, spec: dict) -> dict:
    """Return one progression: a growing fault, its snapshots, runs and operating conditions."""
    entry = {
        'label': p.text('label'),
        'fault': p.raw('fault'),
        'severity': p.number('severity', 1.0, positive=True),
        'failure_severity': p.number('failure_severity', positive=True),
        'snapshot_every_s': p.number('snapshot_every_s', positive=True),
        'snapshots': p.integer('snapshots', minimum=1, maximum=10**4),
        'runs': p.integer('runs', 1, minimum=1, maximum=10**4),
        'conditions': [_condition(c, spec) for c in p.subs('conditions', [{}])],
    }
    p.done()
    return entry


def _check_faults(spec: dict, model) -> None:
    """Check every class's and progression's fault against the model (errors name the field)."""
    from ..model.faults import fault_cracks, fault_elements, parse_fault
    from ..solver.system import RotorSystem

    path, classes, progressions = spec['source'], spec['classes'], spec['progressions']
    system = None
    for where, items in [(f'classes[{i}].fault', c['fault']) for i, c in enumerate(classes)
                         if c['fault'] is not None] + [
            (f'progressions[{i}].fault', p['fault']) for i, p in enumerate(progressions)]:
        fault = _fault_dict(items, 1.0)
        if not isinstance(fault, dict):
            raise ConfigError(path, where, f'expected a fault mapping, got {fault!r}')
        if system is None or fault.get('type') in ('rub', 'crack'):
            system = RotorSystem(
                model,
                fault_elements=fault_elements([fault], path, model, path=where),
                fault_cracks=fault_cracks([fault], path, model, path=where),
            )
        parse_fault(Fields(fault, path, where), system)
        if isinstance(items, dict) and 'growth' in items and where.startswith('classes'):
            raise ConfigError(path, f'{where}.growth', 'a class is a snapshot at one severity; '
                              'growth belongs to a progression')
    for i, p in enumerate(progressions):
        if not isinstance(p['fault'], dict) or 'growth' not in p['fault']:
            raise ConfigError(path, f'progressions[{i}].fault.growth', 'missing (a progression '
                              'grows its fault with operating time)')
        if p['failure_severity'] <= p['severity']:
            raise ConfigError(path, f'progressions[{i}].failure_severity', 'must exceed severity')


def _fault_dict(fault: Any, severity: float, growth: bool = False) -> dict:
    """Return a class's or progression's fault mapping at ``severity``, onset 0."""
    if not isinstance(fault, dict):
        return fault  # parse_faults names the problem
    out = {k: v for k, v in fault.items() if growth or k != 'growth'}
    out['severity'] = float(severity)
    out['onset_s'] = 0.0
    return out


def _pick(rng: np.random.Generator, values):
    if isinstance(values, dict):
        return float(rng.uniform(values['min'], values['max']))
    return values[int(rng.integers(len(values)))]


def run_seed(spec_seed: int, run_id: int) -> int:
    """Return the seed of run ``run_id`` (noise, slip): distinct per run, from the spec's seed."""
    return int(np.random.SeedSequence([spec_seed, run_id]).generate_state(1)[0])


def make_runs(spec: dict) -> list[dict]:
    """Return the runs of a validated spec: grid or seeded random, then the progressions.

    Each: id, name, class label, fault mapping (None healthy), severity and its level, speed,
    maneuver, sensor set, noise scale, seed, split, and its snapshots (operating time, severity,
    remaining useful life; one for a class run).
    """
    runs = [_class_run(*combo) for combo in _class_combinations(spec)]
    runs += _progression_runs(spec)
    rows: dict[str, int] = {}  # per sensor set: its array's rows so far
    for i, r in enumerate(runs):
        _name_run(r, i, spec)
        r['first_row'] = rows.get(r['sensor_set'], 0)
        rows[r['sensor_set']] = r['first_row'] + len(r['snapshots'])
    splits, warnings = assign_splits(runs, spec.get('split_by', ()), spec['splits'],
                                     spec['seed'], spec['source'])
    for r in runs:
        r['split'] = splits[r['id']]
    spec['warnings'] = warnings + [
        f'progression {r["name"]}: stops at its {len(r["snapshots"])} snapshots, '
        f'{r["snapshots"][-1]["rul_s"]:.4g} s before failure (raise snapshots to reach RUL 0)'
        for r in runs if r.get('progression') and r['snapshots'][-1]['rul_s'] > 0]
    return runs


def _class_combinations(spec: dict) -> list[tuple]:
    """Return the class runs' (class, severity index, speed, maneuver, sensor set, noise, repeat).

    The full grid, or ``n_runs`` drawn with the spec's seed (classes equally often).
    """
    combos = []
    classes = spec['classes']
    class_levels = [(c, k) for c in classes for k in range(len(c['severities']))]
    axes = (spec['speed_rpm'], list(spec['maneuvers']), list(spec['sensor_sets']),
            spec['noise_scale'])
    if spec['sampling'] == 'grid':
        for name, v in (('speed_rpm', axes[0]), ('noise_scale', axes[3])):
            if isinstance(v, dict):
                raise ConfigError(spec['source'], name, 'a grid needs a list of values')
        for (c, k), speed, man, sset, noise in itertools.product(class_levels, *axes):
            for rep in range(spec['repeats']):
                combos.append((c, k, speed, man, sset, noise, rep))
    else:
        rng = np.random.default_rng(spec['seed'])
        for rep in range(spec['n_runs']):
            c = classes[int(rng.integers(len(classes)))]  # classes equally often
            k = int(rng.integers(len(c['severities'])))
            combos.append((c, k, _pick(rng, axes[0]), _pick(rng, axes[1]), _pick(rng, axes[2]),
                           _pick(rng, axes[3]), rep))
    return combos


def _class_run(c: dict, k: int, speed, man: str, sset: str, noise, rep: int) -> dict:
    """Return one class run: class ``c`` at its severity ``k``, one snapshot."""
    sev = c['severities'][k] if c['fault'] is not None else 0.0
    return {
        'label': c['label'],
        'fault': None if c['fault'] is None else _fault_dict(c['fault'], sev),
        'severity': sev,
        'severity_level': k + 1 if c['fault'] is not None else 0,
        'speed_rpm': float(speed),
        'maneuver': man,
        'sensor_set': sset,
        'noise_scale': float(noise),
        'repeat': rep,
        'snapshots': [{'operating_time_s': 0.0, 'severity': sev, 'rul_s': math.nan}],
    }


def _progression_runs(spec: dict) -> list[dict]:
    """Return the progressions' runs: per condition and repeat, their snapshots over the life."""
    runs = []
    levels = {c['label']: sorted(c['severities'])
              for c in spec['classes'] if c['fault'] is not None}
    for p in spec['progressions']:
        for cond in p['conditions']:
            for rep in range(p['runs']):
                snaps = _progression(p, cond['speed_rpm'])
                for snap in snaps:  # the class's level the snapshot's severity has reached
                    snap['severity_level'] = severity_level(levels.get(p['label']),
                                                            snap['severity'])
                runs.append({
                    'label': p['label'],
                    'fault': _fault_dict(p['fault'], p['severity']),
                    'severity': p['severity'],
                    'severity_level': snaps[0]['severity_level'],
                    'speed_rpm': snaps[0]['speed_rpm'],
                    'maneuver': cond['maneuver'],
                    'sensor_set': cond['sensor_set'],
                    'noise_scale': cond['noise_scale'],
                    'repeat': rep,
                    'snapshots': snaps,
                    'progression': True,
                })
    return runs


def _name_run(r: dict, i: int, spec: dict) -> None:
    """Give run ``r`` its id ``i``, seed, fault type and name (code, level, location, speed)."""
    r['id'] = i
    r['seed'] = run_seed(spec['seed'], i)
    fault_type = 'healthy' if r['fault'] is None else r['fault'].get('type', '?')
    location = '' if r['fault'] is None else f'_{r["fault"].get("location", "")}'
    level = r['severity_level'] if not r.get('progression') else 'P'
    steady = spec['maneuvers'][r['maneuver']]['kind'] == 'steady'
    speed = f'{r["speed_rpm"]:.0f}rpm' if steady else 'flown'  # a profile brings its speed
    if steady and len({sn.get('speed_rpm') for sn in r['snapshots']}) > 1:
        speed = f'{r["speed_rpm"]:.0f}rpm-varying'  # a progression's speed over its life
    code = CODES.get(fault_type, 'F')
    r['name'] = f'{code}{level}{location}_{speed}_{r["maneuver"]}_{i:05d}'
    if not steady:
        r['speed_rpm'] = math.nan
    r['fault_type'] = fault_type


def severity_level(severities: list[float] | None, severity: float) -> int:
    """Return the level (1-based) of a class's sorted ``severities`` that ``severity`` reached.

    1 below the first (or without a class of the label): a progression's snapshots read on the
    same scale as the class runs, 0 being healthy only.
    """
    if not severities:
        return 1
    return max(1, sum(1 for v in severities if v <= severity * (1 + 1e-12)))


def _progression(p: dict, speeds_rpm: list[float]) -> list[dict]:
    """Return a progression's snapshots: operating time, severity, speed, remaining useful life.

    The severity grows by the fault's law with operating time (``growth.factor``: the faults'
    own law); the run fails where it reaches ``failure_severity`` (found by bisection on the
    law, which grows monotonically), so the remaining useful life of snapshot k is that time
    minus its own. The last snapshot is the one at failure (RUL 0) unless ``snapshots`` runs out
    first (``make_runs`` warns). The speed follows ``speeds_rpm`` linearly from the first
    snapshot to the failure (one value: constant).
    """
    from ..model.faults.base import parse_growth

    growth = parse_growth(Fields(dict(p['fault']['growth']), 'progression'))

    def severity(t: float) -> float:
        return p['severity'] * growth.factor(t)

    lo, hi = 0.0, p['snapshot_every_s']
    while severity(hi) < p['failure_severity'] and hi < 1e12:
        lo, hi = hi, 2.0 * hi
    if severity(hi) < p['failure_severity']:
        t_fail = math.inf  # capped below the failure severity: it never fails
    else:
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if severity(mid) < p['failure_severity'] else (lo, mid)
        t_fail = hi
    times = [k * p['snapshot_every_s'] for k in range(p['snapshots'])]
    times = [t for t in times if t < t_fail]
    if len(times) < p['snapshots'] and math.isfinite(t_fail):
        times.append(t_fail)  # the snapshot at failure
    life = t_fail if math.isfinite(t_fail) else max(times[-1], 1.0)
    snaps = []
    for t in times:
        speed = float(np.interp(t / life, np.linspace(0.0, 1.0, len(speeds_rpm)), speeds_rpm))
        snaps.append({'operating_time_s': t, 'severity': severity(t), 'speed_rpm': speed,
                      'rul_s': max(t_fail - t, 0.0)})
    return snaps


def _group_key(r: dict, fields: tuple[str, ...]) -> tuple:
    """Return the values of ``fields`` that make run ``r``'s group (NaN as text: flown speeds).

    A healthy run and a progression have no severity level of their own (a progression spans
    them): for them ``severity_level`` is left out.
    """
    out = []
    for k in fields:
        if k == 'severity_level' and (r['fault_type'] == 'healthy' or r.get('progression')):
            continue
        v = r[k]
        out.append('nan' if isinstance(v, float) and math.isnan(v) else v)
    return tuple(out)


def assign_splits(runs: list[dict], fields: tuple[str, ...], fractions: dict, seed: int,
                  source: str = 'spec') -> tuple[dict, list[str]]:
    """Return ({run id: split}, warnings) for ``runs`` (id, label, fault_type, the ``fields``).

    ``fields`` empty (``split_by: seed``): by run, stratified by label (a progression's runs a
    stratum of their own, so that RUL data reaches every split). Otherwise by group: the runs
    that share the values of ``fields`` go to one split whole (a held-out speed, maneuver,
    severity level), the groups in an order drawn from the seed and cut by the fractions of the
    groups; the runs without a group of their own (healthy and progressions under ``severity``)
    by run within their group. Warns where a split lacks a class the training split has, or
    progressions (RUL data); refuses fewer groups than train and test need.
    """
    rng = np.random.default_rng([seed, 1])
    out: dict[int, str] = {}
    strata: dict[tuple, list[dict]] = {}
    groups: dict[tuple, list[dict]] = {}
    for r in runs:
        key = _group_key(r, fields)
        if key:
            groups.setdefault(key, []).append(r)
        else:  # by run, stratified by label and by whether it is a progression
            strata.setdefault((r['label'], bool(r.get('progression'))), []).append(r)
    if groups:
        keys = sorted(groups, key=repr)
        order = [keys[i] for i in rng.permutation(len(keys))]
        names = _cut(len(order), fractions)
        wanted = [k for k in SPLITS if fractions[k] > 0]
        if 'train' in wanted and 'test' in wanted and len(order) < 2:
            raise ConfigError(source, 'split_by', f'{", ".join(fields)} makes {len(order)} '
                              'group: train and test need two (vary it, or split by seed)')
        for key, name in zip(order, names):
            for r in groups[key]:
                out[r['id']] = name
    for group in strata.values():
        names = _cut(len(group), fractions)
        for pos, j in enumerate(rng.permutation(len(group))):
            out[group[j]['id']] = names[pos]
    warnings = []
    by_split: dict[str, set] = {k: set() for k in SPLITS}
    for r in runs:
        by_split[out[r['id']]].add(r['label'])
    for k in SPLITS:
        if fractions[k] > 0 and not any(v == k for v in out.values()):
            warnings.append(f'split {k}: no run (split_by {", ".join(fields) or "seed"} '
                            'leaves too few groups)')
        elif k != 'train' and fractions[k] > 0:
            missing = sorted(by_split['train'] - by_split[k])
            if missing:
                warnings.append(f'split {k}: no {", ".join(missing)} run (the training split '
                                'has them)')
    prog = [r for r in runs if r.get('progression')]
    if prog:
        for k in ('validation', 'test'):
            if fractions[k] > 0 and not any(out[r['id']] == k for r in prog):
                warnings.append(f'split {k}: no progression (no RUL data to test a prognosis '
                                'on)')
    return out, warnings


def _cut(n: int, fractions: dict) -> list[str]:
    """Return ``n`` split names in the fractions, rounded, train taking the rest.

    Every split with a share gets at least one where there are enough: train first, then test,
    then validation (two groups make a train and a test split).
    """
    counts = {k: int(round(fractions[k] * n)) for k in SPLITS}
    spare = n - (1 if fractions['train'] > 0 else 0)  # train first, then test, validation
    for k in ('test', 'validation'):
        if fractions[k] > 0 and counts[k] == 0 and spare > 0:
            counts[k] = 1
        spare -= counts[k]
    while sum(counts.values()) > n:
        biggest = max(SPLITS, key=lambda s: counts[s])
        counts[biggest] -= 1
    counts['train'] += n - sum(counts.values())
    return [s for s in SPLITS for _ in range(counts[s])]
