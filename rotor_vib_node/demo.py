"""``make demo``: the main job.

A JSBSim flight through the node and the recorder, and its analysis.

1. Linear rotordynamics of the paper's rotor (``config/gas_generator.yaml``): Campbell diagram with
   the forward critical speeds, mode shapes and the linear unbalance response (PNG and JSON), the
   map for reading the flight's response.
2. The default maneuver script (``config/flights/default.yaml``: an F-16 in JSBSim, trimmed at 3048
   m and 180 m/s, a full aileron roll, a 4 g pull-up, a throttle chop to idle through the rotor's
   second critical speed and back to full throttle) flown by ``flight_sim_bridge`` into
   ``rotor_vib_node`` over DDS in real time (the wall clock), everything recorded by
   ``rotor_vib_recorder`` to an MCAP bag: the three executables as ``ros2 run`` starts them
   (:mod:`rotor_vib_node.ros.flight_session`).
   After the pull-up the script injects an outer-race spall into the left bearing through the
   node's ``~/set_faults`` service; the node records its ground truth (``rotor/fault_state``).
   The node runs on the flexible casings with the packaged health-monitoring sensor set
   (``config/scenarios/sensors/casing_51k2.yaml``: casing accelerometers, x/y probes, keyphasor,
   speed at 51.2 kHz), recorded on ``rotor/sensors``.
3. The bag analysed (``rotor-vib analyze``): ``report/report.html`` with the flight's body rates,
   load factor and spool speed next to the rotor response, per maneuver, the spectra, orbit,
   waterfall, bifurcation and order-tracking figures, and the bearing diagnostics (kurtogram,
   envelope spectrum before and after the spall's onset with the defect lines, condition
   indicators with the ground truth shaded), and the sensors' figures (accelerometer spectra and
   envelopes, probe orbits, the keyphasor's order spectrum).

Results go to ``--out`` (``summary.json``, ``flight_bag/``, ``report/``, the figures). Everything
printed is computed in this run.
"""

from __future__ import annotations

import argparse
import json
import math
import os
from pathlib import Path
import shutil
import sys


def linear_analyses(out: Path) -> dict:
    """Campbell diagram, critical speeds.

    Mode shapes and unbalance response of the packaged rotor.
    """
    import numpy as np

    from .analysis import linear
    from .analysis.plots import plot_campbell, plot_mode_shapes, plot_unbalance_response
    from .model.assembly import load_model
    from .scenario import default_rotor_path

    config = default_rotor_path()
    model = load_model(config)
    speeds = np.linspace(0.0, 50000.0, 41)
    cb = linear.campbell(model, speeds)
    critical = linear.critical_speeds(model, 3000.0, 45000.0)
    plot_campbell(
        cb,
        list(critical),
        str(out / 'campbell.png'),
        f'{model.definition.name}: Campbell diagram',
    )
    plot_mode_shapes(model, linear.modes(model, 0.0, n_modes=6), 0.0, str(out / 'mode_shapes.png'))
    nodes = [model.resolve(loc) for loc in model.definition.response]
    labels = [loc.station for loc in model.definition.response]
    resp = linear.unbalance_response(model, np.linspace(1000.0, 50000.0, 491), nodes)
    plot_unbalance_response(resp, labels, str(out / 'unbalance_response.png'))
    (out / 'campbell.json').write_text(
        json.dumps({**cb.as_dict(), 'critical_speeds_rpm': critical})
    )
    return {
        'rotor': config,
        'nodes': model.n_nodes,
        'dof': model.n_dof,
        'mass_kg': model.mass_kg,
        'critical_speeds_rpm': critical,
        'modes_at_0_rpm_hz': [m.frequency_hz for m in linear.modes(model, 0.0, n_modes=6)],
    }


SENSORS = 'scenarios/sensors/casing_51k2.yaml'  # its sensors: mapping (config/)
REAL_TIME_FACTOR = 1.0  # the flight's pace (simulated s per wall s; 1: on the wall clock)


def main(argv: list[str] | None = None) -> int:
    """Run the demo (``make demo``); returns the exit code."""
    from .analysis.report import analyze
    from .errors import RotorVibError
    from .flight.script import packaged_flight

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--out', default='demo_output', help='output folder')
    parser.add_argument(
        '--script', default=None, help='flight script (default: config/flights/default.yaml)'
    )
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    script = args.script or packaged_flight('default')

    print("[1/3] linear rotordynamics of the paper's rotor ...", flush=True)
    lin = linear_analyses(out)
    _print_linear(lin, out)
    pace = ('in real time' if REAL_TIME_FACTOR == 1.0
            else f'at {REAL_TIME_FACTOR:g}x real time on /clock')
    print(
        f'[2/3] flight {script}: JSBSim -> flight_sim_bridge -> rotor_vib_node -> '
        f'rotor_vib_recorder, {pace} ...',
        flush=True,
    )
    bag = out / 'flight_bag'
    shutil.rmtree(bag, ignore_errors=True)
    try:
        flight = fly(script, bag)
    except RotorVibError as err:
        print(f'demo: error: {err}', file=sys.stderr)
        return 1
    print(f'      {flight["recorder_log"]}')
    print(f'[3/3] analysis of the recorded bag -> {out / "report"} ...', flush=True)
    try:
        report = analyze(bag, out / 'report', progress=lambda m: print('      ' + m, flush=True))
    except RotorVibError as err:  # e.g. a bag without rotor data: a node that never stepped
        print(f'demo: error: {err}', file=sys.stderr)
        return 1
    _print_report(report)
    summary = {'linear': lin, 'flight': flight, 'report': report}
    (out / 'summary.json').write_text(json.dumps(summary, indent=2))
    print(f'summary written to {out / "summary.json"}; open {out / "report" / "report.html"}')
    problems = demo_problems(lin, report)
    for text in problems:
        print(f'demo: failed: {text}', file=sys.stderr)
    return 1 if problems else 0


def fly(script: str | Path, bag: Path) -> dict:
    """Fly ``script`` through the node and the recorder into ``bag``; return the flight summary.

    On the flexible casings with the packaged sensor set at the health-monitoring rate (casing
    accelerometers, probes, keyphasor at 51.2 kHz: an internal step of 1 / 102400 s), the journals
    at 51.2 kHz: room above the defect frequencies for the envelope analysis of the spall the
    script injects (BPFO 4.3 kHz at 39600 rpm; at 25.6 kHz a casing accelerometer cannot show it,
    issue 27). In real time on the wall clock (REAL_TIME_FACTOR 1): the node's engine is the
    exponential one (``engine: auto`` with sensors: doc/realtime.md), which keeps up here beside
    JSBSim, the bridge and the recorder; a node that falls behind skips, the bag has gaps and the
    demo says so and exits 1.
    """
    from .packaged import config_path
    from .ros.flight_session import record_flight

    return record_flight(
        script,
        bag,
        real_time_factor=REAL_TIME_FACTOR,
        progress=print,
        node_args=(
            '-p',
            'output_sample_rate_hz:=51200.0',
            '-p',
            f'sensors_file:={config_path(SENSORS)}',
            '-p',
            'casing_model:=flexible',
        ),
    )


def _print_linear(lin: dict, out: Path) -> None:
    """Print the linear analyses' figures (step 1)."""
    print(
        f'      {lin["nodes"]} nodes, {lin["dof"]} DOF, {lin["mass_kg"]:.2f} kg; forward critical '
        'speeds in '
        f'3000-45000 rpm: ' + ', '.join(f'{c:.0f} rpm' for c in lin['critical_speeds_rpm'])
    )
    print(
        f'      figures: {out / "campbell.png"}, {out / "mode_shapes.png"}, '
        f'{out / "unbalance_response.png"}'
    )


def _print_report(report: dict) -> None:
    """Print what the analysis found (step 3): maneuvers, sweeps, sensors, the injected fault."""
    from .analysis.report import maneuver_lines

    for line in maneuver_lines(report):
        print('      ' + line)
    sweeps = (
        ', '.join(
            f'{m["sweep"]} {m["amplitude_um"]:.0f} um at {m["speed_rpm"]:.0f} rpm'
            for m in report['critical_speed_peaks']
        )
        or 'none'
    )
    print(
        f'      {report["analysed_samples"]} samples at {report["sample_rate_hz"]:.0f} Hz, gaps: '
        f'{len(report["gaps"])}; 1x maxima of the speed sweeps (order tracking): {sweeps}'
    )
    for name, a in _accelerometers(report).items():
        at = a['envelope']['at_lines']
        print(
            f"      {name}: RMS {a['rms_g']:.3f} g, kurtosis {a['kurtosis']:.1f}; "
            + (
                a['note']
                if a.get('note')
                else f"squared envelope at BPFO {at.get('1xBPFO', float('nan')):.3g} after the "
                f"onset, {a['envelope']['before'].get('1xBPFO', float('nan')):.3g} before"
            )
        )
    diag = report['bearing_diagnostics']
    for f in _injected(report):
        print(
            f"      fault {f['name']} ({f['type']}, {f['location']}) active from "
            f"{f['active_spans_s'][0][0]:.2f} s (ground truth)"
        )
    before = diag.get('envelope_amplitudes_before_onset', {})
    after = diag.get('envelope_amplitudes_at_lines', {})
    if '1xBPFO' in after:
        print(
            f"      squared envelope at BPFO ({diag['defect_lines_hz']['BPFO']:.0f} Hz, band "
            f"{diag['kurtogram_band_hz'][0]:.0f}-{diag['kurtogram_band_hz'][1]:.0f} Hz): "
            f"{before.get('1xBPFO', float('nan')):.3g} before the onset, {after['1xBPFO']:.3g} "
            'after'
        )


def _accelerometers(report: dict) -> dict:
    """Return the report's accelerometer summaries by channel."""
    sensors = report.get('sensors') or {}
    return {a['channel']: a for a in sensors.get('accelerometers', [])}


def _injected(report: dict) -> list[dict]:
    """Return the ground truth's faults that were active."""
    return [f for f in report['bearing_diagnostics']['ground_truth'] if f['active_spans_s']]


def demo_problems(lin: dict, report: dict) -> list[str]:
    """Return what makes the demo fail: each a sentence (none: it passed)."""
    diag = report['bearing_diagnostics']
    before = diag.get('envelope_amplitudes_before_onset', {})
    after = diag.get('envelope_amplitudes_at_lines', {})
    return [
        text
        for bad, text in (
            (len(lin['critical_speeds_rpm']) != 2, 'expected two forward critical speeds'),
            (report['analysed_samples'] == 0, 'no samples analysed'),
            (len(report['maneuvers']) <= 1, 'the report found no maneuvers'),
            (not _injected(report), 'the fault the script injects is not in the ground truth'),
            (
                after.get('1xBPFO', 0.0) <= 2.0 * before.get('1xBPFO', math.inf),
                'the spall does not show at BPFO in the envelope spectrum',
            ),
            (not _accelerometers(report), 'no casing accelerometer recorded'),
            (
                bool(report['gaps']),
                f'{len(report["gaps"])} gaps in the recorded streams: the node fell behind real '
                f'time (a busy machine?) and skipped simulation',
            ),
        )
        if bad
    ]


if __name__ == '__main__':
    sys.exit(main())
