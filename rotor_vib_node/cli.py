"""``rotor-vib``: the one entry point for offline work.

Each sub-command is a function ``(args) -> int`` registered in :data:`COMMANDS` with its argument
set-up. Errors meant for the user (:class:`~rotor_vib_node.errors.RotorVibError`, a missing file)
are printed as one line on stderr with exit code 2, never as a traceback.
"""

from __future__ import annotations

import argparse
import sys
from typing import Callable

from . import __version__
from .errors import RotorVibError
from .units import RAD_S_PER_RPM

# name -> (help, add_arguments(parser), run(args) -> exit code)
COMMANDS: dict[
    str, tuple[str, Callable[[argparse.ArgumentParser], None], Callable[[argparse.Namespace], int]]
] = {}


def command(name: str, help_text: str, add_arguments: Callable[[argparse.ArgumentParser], None]):
    """Register ``run`` as the sub-command ``name``."""

    def register(run: Callable[[argparse.Namespace], int]):
        COMMANDS[name] = (help_text, add_arguments, run)
        return run

    return register


def _speed_list(text: str) -> list[float]:
    try:
        values = [float(v) for v in text.split(',') if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f'expected comma-separated speeds in rpm, got {text!r}'
        ) from None
    if not values or any(v < 0 or v != v for v in values):
        raise argparse.ArgumentTypeError(f'speeds must be numbers >= 0, got {text!r}')
    return values


def _nonnegative(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'expected a number, got {text!r}') from None
    if not value >= 0:
        raise argparse.ArgumentTypeError(f'expected a number >= 0, got {text!r}')
    return value


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'expected a whole number, got {text!r}') from None
    if value < 1:
        raise argparse.ArgumentTypeError(f'expected a whole number >= 1, got {text!r}')
    return value


def _common(p: argparse.ArgumentParser, plot_default: str | None) -> None:
    p.add_argument('config', help='rotor YAML (e.g. config/gas_generator.yaml)')
    p.add_argument('--json', action='store_true', help='print machine-readable JSON on stdout')
    if plot_default:
        p.add_argument(
            '--plot', default=plot_default, help=f'PNG to write (default: {plot_default})'
        )
        p.add_argument('--no-plot', action='store_true', help='write no figure')


def _load(args):
    from .model.assembly import load_model

    return load_model(args.config)


def _emit(args, payload: dict, lines: list[str]) -> None:
    import json

    if args.json:
        print(json.dumps(payload, indent=2))
    else:
        print('\n'.join(lines))


def _note(args, text: str) -> None:
    """Human-readable side information.

    On stdout normally, on stderr under --json (stdout stays pure JSON).
    """
    print(text, file=sys.stderr if args.json else sys.stdout)


def _speed_range(p: argparse.ArgumentParser, low: float, high: float) -> None:
    p.add_argument(
        '--min-rpm', type=_nonnegative, default=low, help=f'lowest speed (default {low:g})'
    )
    p.add_argument(
        '--max-rpm', type=_nonnegative, default=high, help=f'highest speed (default {high:g})'
    )


def _check_range(args) -> None:
    if args.max_rpm <= args.min_rpm:
        raise RotorVibError(
            f'--max-rpm ({args.max_rpm:g}) must exceed --min-rpm ({args.min_rpm:g})'
        )


def _plot_path(args) -> str | None:
    return None if getattr(args, 'no_plot', True) else args.plot


def _resolve_nodes(model, text: str | None) -> tuple[list[int], list[str]]:
    from .model.definition import Location

    if text:
        locs = [
            Location(node=int(t))
            if t.strip().isdigit()
            else Location(station=t.strip(), field='--nodes')
            for t in text.split(',')
            if t.strip()
        ]
    else:
        locs = (
            list(model.definition.response) or [model.definition.disks[0].at]
            if model.definition.disks
            else []
        )
    if not locs:
        raise RotorVibError('no nodes given (--nodes) and the rotor defines no response nodes')
    nodes = [model.resolve(loc) for loc in locs]
    labels = [
        (loc.station or f'node {n}') + f' (node {n}, z = {model.z_nodes_m[n] * 1e3:.2f} mm)'
        for loc, n in zip(locs, nodes)
    ]
    return nodes, labels


def _add_modal(p):
    _common(p, 'modes.png')
    p.add_argument(
        '--speeds-rpm',
        type=_speed_list,
        default=[0.0, 10000.0, 20000.0, 30000.0, 45000.0],
        help='comma-separated speeds (rpm), default 0,10000,20000,30000,45000',
    )
    p.add_argument('--n-modes', type=_count, default=8, help='modes per speed (default 8)')


@command(
    'modal',
    'damped natural frequencies, damping ratios and whirl per speed; mode shapes (plot)',
    _add_modal,
)
def _modal(args) -> int:
    from .analysis import linear

    model = _load(args)
    per_speed = [
        linear.modes(model, s * RAD_S_PER_RPM, n_modes=args.n_modes) for s in args.speeds_rpm
    ]
    lines = [
        f'{model.definition.name}: {model.n_nodes} nodes, {model.n_dof} DOF, {model.mass_kg:.2f} '
        'kg'
    ]
    for s, ms in zip(args.speeds_rpm, per_speed):
        lines.append(
            f'  {s:8.0f} rpm: '
            + ', '.join(
                f'{m.frequency_hz:.1f} Hz {m.whirl[0].upper()} (zeta {m.damping_ratio:.3f})'
                for m in ms
            )
        )
    _emit(
        args,
        {'speeds_rpm': args.speeds_rpm, 'modes': [[m.as_dict() for m in ms] for ms in per_speed]},
        lines,
    )
    path = _plot_path(args)
    if path:
        from .analysis.plots import plot_mode_shapes

        _note(
            args,
            f'mode shapes at {args.speeds_rpm[0]:.0f} rpm: '
            f'{plot_mode_shapes(model, per_speed[0], args.speeds_rpm[0], path)}',
        )
    return 0


def _add_campbell(p):
    _common(p, 'campbell.png')
    _speed_range(p, 0.0, 50000.0)
    p.add_argument('--n-speeds', type=_count, default=41, help='speeds on the grid (default 41)')
    p.add_argument('--n-modes', type=_count, default=8, help='modes per speed (default 8)')


@command(
    'campbell',
    'Campbell diagram with the 1x line and the critical speeds at its crossings',
    _add_campbell,
)
def _campbell(args) -> int:
    import numpy as np

    from .analysis import linear
    from .progress import Progress

    _check_range(args)
    model = _load(args)
    speeds = np.linspace(args.min_rpm, args.max_rpm, args.n_speeds)
    with Progress('campbell', len(speeds)) as progress:
        cb = linear.campbell(model, speeds, n_modes=args.n_modes, progress=progress)
    critical = linear.critical_speeds(model, args.min_rpm, args.max_rpm, n_modes=args.n_modes)
    payload = cb.as_dict()
    payload['critical_speeds_rpm'] = critical
    lines = [
        f'{model.definition.name}: Campbell diagram {args.min_rpm:.0f}-{args.max_rpm:.0f} rpm',
        'forward critical speeds (1x crossings): '
        + (', '.join(f'{c:.0f} rpm' for c in critical) or 'none'),
    ]
    _emit(args, payload, lines)
    path = _plot_path(args)
    if path:
        from .analysis.plots import plot_campbell

        _note(
            args,
            'Campbell diagram: '
            f'{plot_campbell(cb, critical, path, f"{model.definition.name}: Campbell diagram")}',
        )
    return 0


def _add_critical(p):
    _common(p, None)
    _speed_range(p, 3000.0, 45000.0)


@command('critical-speeds', 'forward critical speeds (rpm) in a speed range', _add_critical)
def _critical(args) -> int:
    from .analysis import linear

    _check_range(args)
    model = _load(args)
    critical = linear.critical_speeds(model, args.min_rpm, args.max_rpm)
    lines = [
        f'{model.definition.name}: forward critical speeds in '
        f'{args.min_rpm:.0f}-{args.max_rpm:.0f} rpm:'
    ]
    lines += [f'  {i + 1}: {c:8.0f} rpm ({c / 60:.1f} Hz)' for i, c in enumerate(critical)] or [
        '  none'
    ]
    _emit(args, {'critical_speeds_rpm': critical}, lines)
    return 0


def _add_unbalance(p):
    _common(p, 'unbalance_response.png')
    _speed_range(p, 1000.0, 50000.0)
    p.add_argument('--n-speeds', type=_count, default=400, help='speeds (default 400)')
    p.add_argument(
        '--nodes',
        default=None,
        help="comma-separated stations or node indices (default: the rotor's response nodes)",
    )


@command(
    'unbalance-response',
    'steady linear unbalance response (amplitude and phase vs speed)',
    _add_unbalance,
)
def _unbalance(args) -> int:
    import numpy as np

    from .analysis import linear
    from .progress import Progress

    _check_range(args)
    model = _load(args)
    nodes, labels = _resolve_nodes(model, args.nodes)
    speeds = np.linspace(args.min_rpm, args.max_rpm, args.n_speeds)
    try:
        with Progress('unbalance response', len(speeds)) as progress:
            resp = linear.unbalance_response(model, speeds, nodes, progress=progress)
    except ValueError as err:
        raise RotorVibError(f'{args.config}: {err}') from None
    amp = resp.amplitude_m()
    payload = resp.as_dict()
    payload['labels'] = labels
    lines = [
        f'{model.definition.name}: unbalance response {args.min_rpm:.0f}-{args.max_rpm:.0f} rpm'
    ]
    for j, label in enumerate(labels):
        k = int(np.argmax(amp[:, j]))
        lines.append(f'  {label}: peak {amp[k, j] * 1e6:.2f} um at {speeds[k]:.0f} rpm')
    _emit(args, payload, lines)
    path = _plot_path(args)
    if path:
        from .analysis.plots import plot_unbalance_response

        total = sum(u.magnitude_kg_m for u in model.definition.unbalance)
        title = f'{model.definition.name}: linear unbalance response ({total:g} kg m)'
        _note(args, f'unbalance response: {plot_unbalance_response(resp, labels, path, title)}')
    return 0


def _add_simulate(p):
    p.add_argument('scenario', help='scenario YAML (e.g. config/scenarios/rundown_dt1.0.yaml)')
    p.add_argument('--out', required=True, help='bag folder to create (rosbag2, MCAP storage)')
    p.add_argument(
        '--duration',
        type=_nonnegative,
        default=None,
        help="simulated seconds (default: the scenario's)",
    )
    p.add_argument('--json', action='store_true', help='print the run summary as JSON')


@command(
    'simulate',
    "run a scenario offline and write a rosbag2 MCAP bag of the node's topics",
    _add_simulate,
)
def _simulate(args) -> int:
    from .offline import simulate_to_bag, summary_text
    from .progress import Progress
    from .scenario import load_scenario

    sc = load_scenario(args.scenario)
    duration = sc.duration_s if args.duration is None else args.duration
    if duration <= 0:
        raise RotorVibError('--duration must be > 0')
    with Progress(f'simulate {sc.name}', 1) as progress:
        summary = simulate_to_bag(
            sc, args.out, duration, progress=progress.advance, on_start=progress.start
        )
    if args.json:
        print(summary_text(summary))
    else:
        print(
            f'{sc.name}: {summary["simulated_s"]:.4f} s simulated in {summary["wall_s"]:.1f} s '
            f'(real-time factor {summary["real_time_factor"]:.3f}), {summary["steps"]} steps of '
            f'{summary["internal_step_s"] * 1e6:.2f} us, {summary["output_samples"]} output '
            'samples'
        )
        print(
            f'bag: {summary["bag"]} '
            f'({", ".join(f"{t} {n}" for t, n in summary["messages"].items())})'
        )
    return 0


def _add_analyze(p):
    p.add_argument(
        'bag', help='bag folder (rosbag2, from rotor-vib simulate or a recording of the node)'
    )
    p.add_argument(
        '--out', required=True, help='folder for the figures, summary.json and report.html'
    )
    p.add_argument(
        '--channel', default=None, help='disk or bearing name (default: the first disk)'
    )
    p.add_argument('--json', action='store_true', help='print the summary as JSON')


@command(
    'analyze', 'spectra, orbits, waterfall, bifurcation and order tracking of a bag', _add_analyze
)
def _analyze(args) -> int:
    import json

    from .analysis.report import analyze

    summary = analyze(
        args.bag,
        args.out,
        args.channel,
        progress=(lambda m: print(m, file=sys.stderr)) if args.json else print,
    )
    if args.json:
        print(json.dumps(summary, indent=2))
    return 0


def _add_diagnose(p):
    p.add_argument('recording', help='measured recording: .mat (CWRU layout), .wav, .csv, '
                   '.parquet, .npy or .npz')
    p.add_argument('--out', default=None,
                   help='folder for diagnosis.png and summary.json (default: <name>_diagnosis)')
    p.add_argument('--spec', default=None,
                   help='YAML with any of the options below (channel, fs_hz, rpm, speed_channel, '
                   'tach_channel, pulses_per_rev, bearing: a name or balls / ball_diameter_mm / '
                   'pitch_diameter_mm / contact_angle_deg); options given win')
    p.add_argument('--channel', default=None,
                   help='variable, column or index of the accelerometer (CWRU: DE, FE or BA; '
                   'default: the drive end, else the first signal)')
    p.add_argument('--fs', type=float, default=None,
                   help='sample rate in Hz (default: from the file: WAV header, a time column, an '
                   'fs variable, a CWRU name)')
    p.add_argument('--rpm', type=float, default=None, help='shaft speed in rpm')
    p.add_argument('--speed-channel', default=None,
                   help='channel holding the shaft speed in rpm (CWRU: its *RPM variable, the '
                   'default)')
    p.add_argument('--tach-channel', default=None,
                   help='tachometer or keyphasor channel (pulses) to measure the speed from')
    p.add_argument('--pulses-per-rev', type=_count, default=1,
                   help='tachometer pulses per shaft turn (default 1)')
    p.add_argument('--keep-speed', action='store_true',
                   help="use the stated speed as it is (default: refined from the signal's "
                   'shaft harmonics within 4 %%, with a warning when they disagree)')
    p.add_argument('--bearing', default=None,
                   help='catalogue name (config/bearings.yaml, e.g. SKF-6205), or give the '
                   'geometry with the next four')
    p.add_argument('--balls', type=_count, default=None, help='number of rolling elements')
    p.add_argument('--ball-mm', type=float, default=None, help='ball diameter in mm')
    p.add_argument('--pitch-mm', type=float, default=None, help='pitch diameter in mm')
    p.add_argument('--contact-deg', type=float, default=0.0,
                   help='contact angle in degrees (default 0)')
    p.add_argument('--no-plot', action='store_true', help='write summary.json only')
    p.add_argument('--json', action='store_true', help='print the summary as JSON')


def _diagnose_options(args) -> dict:
    """Return the recording and bearing options: the --spec YAML's, then the command line's."""
    from .validation import Fields, load_yaml

    opts = {}
    if args.spec:
        spec = Fields(load_yaml(args.spec), args.spec)
        for key in ('channel', 'speed_channel', 'tach_channel'):
            if spec.has(key):
                opts[key] = str(spec.raw(key))
        for key in ('fs_hz', 'rpm'):
            if spec.has(key):
                opts[key] = spec.number(key, positive=True)
        if spec.has('pulses_per_rev'):
            opts['pulses_per_rev'] = spec.integer('pulses_per_rev', minimum=1)
        if spec.has('bearing'):
            value = spec.raw('bearing')
            opts['bearing'] = value if isinstance(value, str) else spec.sub('bearing').data
        spec.done()
    given = {'channel': args.channel, 'fs_hz': args.fs, 'rpm': args.rpm,
             'speed_channel': args.speed_channel, 'tach_channel': args.tach_channel}
    opts.update({k: v for k, v in given.items() if v is not None})
    if args.pulses_per_rev != 1:
        opts['pulses_per_rev'] = args.pulses_per_rev
    if args.bearing:
        opts['bearing'] = args.bearing
    if args.balls is not None or args.ball_mm is not None or args.pitch_mm is not None:
        opts['bearing'] = {'balls': args.balls, 'ball_diameter_mm': args.ball_mm,
                           'pitch_diameter_mm': args.pitch_mm,
                           'contact_angle_deg': args.contact_deg}
    return opts


@command('diagnose', 'bearing diagnosis of a measured recording (MAT, WAV, CSV, Parquet, NumPy)',
         _add_diagnose)
def _diagnose(args) -> int:
    import json
    from pathlib import Path

    from .analysis.bearings import bearing, geometry
    from .analysis.recording import read_recording
    from .analysis.recording_report import diagnose_recording

    opts = _diagnose_options(args)
    which = opts.pop('bearing', None)
    if which is None:
        raise RotorVibError('no bearing: give --bearing NAME (e.g. SKF-6205) or its geometry '
                            '(--balls, --ball-mm, --pitch-mm)')
    if isinstance(which, str):
        geom = bearing(which)
    else:
        missing = [k for k in ('balls', 'ball_diameter_mm', 'pitch_diameter_mm')
                   if which.get(k) is None]
        if missing:
            raise RotorVibError(f'bearing geometry: missing {", ".join(missing)}')
        geom = geometry('given', **{k: v for k, v in which.items() if v is not None},
                        source='bearing geometry')
    rec = read_recording(args.recording, refine_speed=not args.keep_speed, **opts)
    if rec.speed_warning:
        print(f'warning: {rec.speed_warning}', file=sys.stderr)
    out = args.out or f'{Path(args.recording).stem}_diagnosis'
    summary = diagnose_recording(rec, geom, out, plot=not args.no_plot)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        r = summary['recording']
        print(f'{r["source"]} [{r["channel"]}]: {r["samples"]} samples at {r["fs_hz"]:g} Hz '
              f'({r["duration_s"]:.2f} s), {r["speed_rpm"]:.0f} rpm from {r["speed_from"]}')
        print(f'diagnosis: {summary["diagnosis"]["summary"]}')
        print(f'fixed-band rule: {summary["fixed_band_rule"]["summary"]}')
        print(f'wrote {out}/summary.json' + ('' if args.no_plot else ' and diagnosis.png'))
    return 0


def _add_bag_repair(p):
    p.add_argument('bag', help='bag folder whose recorder was killed, or with a corrupt chunk')
    p.add_argument('--json', action='store_true', help='print what was found and done as JSON')


@command(
    'bag-repair',
    "rewrite a damaged bag's MCAP footers and metadata.yaml from what is readable",
    _add_bag_repair,
)
def _bag_repair(args) -> int:
    import json

    from .formats.repair import repair_bag

    result = repair_bag(
        args.bag, progress=(lambda m: print(m, file=sys.stderr)) if args.json else print
    )
    if args.json:
        print(json.dumps(result, indent=2))
    return 0


def _add_fly(p):
    p.add_argument(
        'script',
        nargs='?',
        default=None,
        help='flight script YAML (default: the packaged config/flights/default.yaml)',
    )
    p.add_argument(
        '--out', required=True, help='folder for the bag (OUT/bag) and its report (OUT/report)'
    )
    p.add_argument(
        '--real-time-factor',
        type=float,
        default=1.0,
        help='simulated seconds per wall second (default 1; other values run on /clock)',
    )
    p.add_argument(
        '--channel', default=None, help='disk or bearing to analyse (default: the first disk)'
    )


@command(
    'fly',
    'fly a JSBSim maneuver script through the node and the recorder, then analyse the bag',
    _add_fly,
)
def _fly(args) -> int:
    from .analysis.report import analyze, maneuver_lines
    from .flight.script import packaged_flight
    from .ros.flight_session import record_flight

    if not 0.01 <= args.real_time_factor <= 100:
        raise RotorVibError('--real-time-factor must be between 0.01 and 100')
    from pathlib import Path

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    script = args.script or packaged_flight('default')
    print(
        f'flying {script} through flight_sim_bridge -> rotor_vib_node -> rotor_vib_recorder ...',
        flush=True,
    )
    run = record_flight(script, out / 'bag', args.real_time_factor)
    print(f'bag: {run["bag"]}; {run["recorder_log"]}')
    summary = analyze(out / 'bag', out / 'report', args.channel)
    print('\n'.join(maneuver_lines(summary)))
    return 0


def _add_cluster(p):
    p.add_argument(
        '--scheduler',
        default=None,
        help='address of a running Dask scheduler (default: a LocalCluster)',
    )
    p.add_argument(
        '--workers', type=_count, default=None, help='LocalCluster workers (default: all cores)'
    )


def _add_sweep(p):
    p.add_argument('sweep', help='sweep YAML (e.g. config/sweeps/smoke.yaml)')
    p.add_argument('--out', required=True, help="folder for the cases' outputs and manifest.jsonl")
    _add_cluster(p)


@command(
    'sweep', 'run a parameter sweep on Dask (resumable; a rerun skips finished cases)', _add_sweep
)
def _sweep(args) -> int:
    from .sweep import load_sweep, run_sweep

    result = run_sweep(load_sweep(args.sweep), args.out, args.scheduler, args.workers)
    print(
        f'{result["done"]} done, {result["failed"]} failed of {result["ran"]} run '
        f'({result["cases"]} in the sweep) '
        f'in {result["wall_s"]:.1f} s; manifest: {args.out}/manifest.jsonl'
    )
    return 0 if result['all_done'] else 1


def _add_dataset(p):
    p.add_argument('spec', help='dataset spec YAML (e.g. config/datasets/smoke.yaml)')
    p.add_argument(
        '--out', required=True, help='folder for waveforms.zarr, labels and the datasheet'
    )
    _add_cluster(p)
    p.add_argument(
        '--limit',
        type=_count,
        default=None,
        help='only the runs with ids below this, now (a sample to time; rerun to complete)',
    )


@command(
    'dataset',
    'generate a labelled dataset of faulty runs as sensors see them (resumable, on Dask)',
    _add_dataset,
)
def _dataset(args) -> int:
    from .dataset import generate, load_spec

    result = generate(
        load_spec(args.spec), args.out, args.scheduler, args.workers, limit=args.limit
    )
    print(
        f'{result["done"]} done, {result["failed"]} failed of {result["ran"]} run '
        f'({result["runs"]} in the spec, {result["rows"]} labelled snapshots) in '
        f'{result["wall_s"]:.1f} s, {result["simulated_s_per_core_s"]:.2f} simulated s per '
        f'core-second; datasheet: {args.out}/README.md'
        + ('' if result['all_done'] or result['failed'] else
           f'; --limit {args.limit}: rerun without it to complete the dataset')
    )
    # a failed run fails the command; runs left out by --limit were asked to be
    return 1 if result['failed'] or (not result['all_done'] and args.limit is None) else 0


def _add_bifurcation(p):
    p.add_argument('--maneuver', choices=('roll', 'pitch', 'yaw'), default='roll',
                   help='the steady maneuver whose rate is varied')
    p.add_argument(
        '--rates', type=_speed_list, default=[1.0, 5.0], help='maneuver rates, rad/s (default 1,5)'
    )
    p.add_argument('--min-rpm', type=_nonnegative, default=10000.0, help='lowest spool speed, rpm')
    p.add_argument('--max-rpm', type=_nonnegative, default=45000.0,
                   help='highest spool speed, rpm')
    p.add_argument('--step-rpm', type=_nonnegative, default=500.0, help='speed step, rpm')
    p.add_argument(
        '--duration', type=_nonnegative, default=0.6, help='seconds per speed (default 0.6)'
    )
    p.add_argument(
        '--transient', type=_nonnegative, default=0.4, help='seconds discarded (default 0.4)'
    )
    p.add_argument('--out', required=True, help='folder for the samples, figure and manifest')
    p.add_argument('--scheduler', default=None,
                   help='address of a running Dask scheduler (default: a local cluster)')
    p.add_argument(
        '--workers', type=_count, default=None,
        help='Dask workers, or threads with --batched (default: all cores)'
    )
    p.add_argument(
        '--batched',
        action='store_true',
        help='step all speeds of a rate together in one process (numba threads), not Dask tasks',
    )


@command(
    'bifurcation',
    'bifurcation diagrams (Figs. 9, 15, 21): Poincare samples vs speed per maneuver rate',
    _add_bifurcation,
)
def _bifurcation(args) -> int:
    import numpy as np

    from .sweep import bifurcation

    _check_range(args)
    if not args.step_rpm > 0 or args.transient >= args.duration:
        raise RotorVibError('need --step-rpm > 0 and --transient < --duration')
    speeds = np.arange(args.min_rpm, args.max_rpm + 0.5 * args.step_rpm, args.step_rpm)
    r = bifurcation(
        args.maneuver,
        args.rates,
        speeds,
        args.out,
        args.duration,
        args.transient,
        scheduler=args.scheduler,
        n_workers=args.workers,
        batched=args.batched,
    )
    print(f'bifurcation diagram: {r["figure"]} ({r["speeds"]} speeds x {len(r["rates"])} rates)')
    return 0


def _add_bench(p):
    p.add_argument(
        'config', nargs='?', default=None, help='rotor YAML (default: the packaged paper rotor)'
    )
    p.add_argument(
        '--speed-rpm', type=_nonnegative, default=45000.0, help='spin speed (default 45000)'
    )
    p.add_argument(
        '--dt',
        type=_nonnegative,
        default=2e-5,
        help='internal step, s (default 2e-5: passes the time-step convergence test at 45000 rpm)',
    )
    p.add_argument(
        '--steps', type=_count, default=20000, help='steps per compiled variant (default 20000)'
    )
    p.add_argument('--quick', action='store_true', help='a short run (numbers noisier)')
    p.add_argument(
        '--profile',
        action='store_true',
        help="also the kernel's cost per phase (an instrumented copy of the kernel; needs numba)",
    )
    p.add_argument('--json', action='store_true', help='print machine-readable JSON')


@command(
    'bench',
    'steps per second and real-time factor of the naive, full, reduced and modal engines',
    _add_bench,
)
def _bench(args) -> int:
    import json

    from .scenario import default_rotor_path
    from .bench import run_bench, table

    if not args.dt > 0:
        raise RotorVibError('--dt must be > 0')
    result = run_bench(
        args.config or default_rotor_path(),
        args.speed_rpm,
        args.dt,
        args.steps,
        quick=args.quick,
        profile=args.profile,
    )
    print(json.dumps(result, indent=2) if args.json else table(result))
    return 0


# Each command's examples, run from a source checkout (the paths are the repository's); a test
# runs every one in order in one folder (analyze and bag-repair read simulate's bag).
EXAMPLES = {
    'modal': ['modal config/gas_generator.yaml --speeds-rpm 0,20000 --no-plot'],
    'campbell': ['campbell config/gas_generator.yaml --n-speeds 5 --plot campbell.png'],
    'critical-speeds': ['critical-speeds config/gas_generator.yaml --max-rpm 30000'],
    'unbalance-response': ['unbalance-response config/gas_generator.yaml --n-speeds 40 '
                           '--plot unbalance.png'],
    'simulate': ['simulate config/scenarios/smoke.yaml --out bag --duration 0.1'],
    'analyze': ['analyze bag --out report'],
    'diagnose': ['diagnose tests/data/cwru_excerpts.npz --channel X105_DE_time --fs 12000 '
                 '--rpm 1797 --bearing SKF-6205 --out diagnosis'],
    'bag-repair': ['bag-repair bag'],
    # off real time, on the bridge's /clock: a busy machine cannot make the node fall behind
    'fly': ['fly config/flights/quick_look.yaml --out flight --real-time-factor 0.5'],
    'sweep': ['sweep config/sweeps/smoke.yaml --out sweep --workers 1'],
    'dataset': ['dataset config/datasets/smoke.yaml --out dataset --workers 1 --limit 2'],
    'bifurcation': ['bifurcation --maneuver roll --rates 1 --min-rpm 20000 --max-rpm 21000 '
                    '--step-rpm 500 --duration 0.2 --transient 0.1 --out bifurcation --batched'],
    'bench': ['bench --quick --steps 2000'],
}
DESCRIPTION = ('rotor-vib: the offline work of rotor_vib: linear rotordynamics, simulation into '
               'bags, their analysis, measured recordings, sweeps, datasets, benchmarks.')


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Examples as written; every option's default said, unless its help already says it."""

    def _get_help_string(self, action):
        text = action.help or ''
        if ('default' not in text and action.default not in (None, False, argparse.SUPPRESS)
                and action.option_strings):
            text += ' (default: %(default)s)'
        return text


def _examples(lines: list[str]) -> str:
    return 'examples:\n' + '\n'.join(f'  rotor-vib {line}' for line in lines)


def build_parser() -> argparse.ArgumentParser:
    """Return the ``rotor-vib`` argument parser with every subcommand."""
    parser = argparse.ArgumentParser(
        prog='rotor-vib', description=DESCRIPTION, formatter_class=HelpFormatter,
        epilog=_examples([EXAMPLES[k][0] for k in ('campbell', 'simulate', 'analyze')])
        + '\n\nrotor-vib COMMAND --help: its options and examples. Reference: doc/ (make docs).')
    parser.add_argument('--version', action='version', version=f'rotor-vib {__version__}')
    sub = parser.add_subparsers(dest='command', metavar='COMMAND')
    for name, (help_text, add_arguments, run) in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text,
                           formatter_class=HelpFormatter,
                           epilog=_examples(EXAMPLES[name]) if name in EXAMPLES else None)
        add_arguments(p)
        p.set_defaults(run=run)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run ``rotor-vib``; returns the exit code (2 for bad input, with a one-line message)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, 'run', None):
        parser.print_help()
        return 1
    try:
        return int(args.run(args) or 0)
    except (RotorVibError, OSError) as err:
        print(f'rotor-vib {args.command}: error: {err}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f'rotor-vib {args.command}: interrupted', file=sys.stderr)
        return 130


if __name__ == '__main__':
    sys.exit(main())
