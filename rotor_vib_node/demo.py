"""``make demo``: the main job, as far as the product goes today.

1. Linear rotordynamics of the paper's rotor (``config/gas_generator.yaml``): Campbell diagram with the
   forward critical speeds, mode shapes, and the linear unbalance response, as PNG and JSON.
2. A short nonlinear transient (the packaged ``smoke`` scenario: 20000 rpm under a 1 rad/s roll at
   50 m/s, both Hertz bearings and squeeze-film dampers) simulated offline into a rosbag2 MCAP bag,
   which is read back with rosbags and summarised.
3. The node executable is started as ``ros2 run`` starts it (from ``<prefix>/lib/rotor_vib_node/``)
   with the packaged parameter file, and a flight-simulator stand-in publishes a spool-speed ramp and
   body rates to it over real DDS; the node's ``rotor/status`` stream is received and summarised,
   then the node is stopped with SIGINT.

Results go to ``--out`` (``summary.json`` and the figures). Everything printed is computed in this run.
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
from pathlib import Path


def node_executable() -> str:
    from ament_index_python.packages import get_package_prefix

    return os.path.join(get_package_prefix("rotor_vib_node"), "lib", "rotor_vib_node", "rotor_vib_node")


def params_file() -> str:
    from ament_index_python.packages import get_package_share_directory

    return os.path.join(get_package_share_directory("rotor_vib_node"), "config", "rotor_vib_node.yaml")


def scripted_flight() -> dict:
    """Start the node as ``ros2 run`` does, fly a scripted flight into it over DDS, summarise its streams."""
    import numpy as np
    import rclpy

    from .ros.scripted_flight import Phase, play, stitched

    proc = subprocess.Popen([node_executable(), "--ros-args", "--params-file", params_file(),
                             "-p", "status_rate_hz:=4.0"], stderr=subprocess.PIPE, text=True)
    phases = [Phase("start at 20000 rpm", 1.0, 20000.0), Phase("steady", 1.5, 20000.0),
              Phase("pull-up, q = -3 rad/s", 1.5, 20000.0, rates_body=(0.0, -3.0, 0.0)),
              Phase("roll, p = 3 rad/s, 27000 rpm", 1.5, 27000.0, rates_body=(3.0, 0.0, 0.0))]
    rclpy.init()
    try:
        rec = play(rclpy.get_default_context(), phases)
    finally:
        rclpy.try_shutdown()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
    (idx, journal, speed), (d_idx, disk) = stitched(rec)
    batches = [b for _, b in rec.bearings]
    gaps = sum(1 for a, b in zip(batches, batches[1:]) if b.first_sample_index != a.first_sample_index + a.n_samples)
    marks = [m[1] for m in rec.phase_marks] + [int(idx.max()) + 1]
    per_phase = []
    for (name, start), end in zip(rec.phase_marks, marks[1:]):
        sel = (d_idx >= start + (end - start) // 2) & (d_idx < end)   # the settled second half
        jsel = (idx >= start + (end - start) // 2) & (idx < end)
        per_phase.append({"phase": name, "disk1_mean_xy_um": (disk[sel, 0, :].mean(axis=0) * 1e6).round(1).tolist(),
                          "disk1_pp_x_um": float(np.ptp(disk[sel, 0, 0]) * 1e6),
                          "speed_rpm": float(np.median(speed[jsel]) * 60 / (2 * np.pi))})
    rtf = [s.real_time_factor for s in rec.statuses if s.simulated_time > 1.0]
    return {"node_exit_code": proc.returncode, "node_log_tail": err.strip().splitlines()[-2:],
            "batches": len(batches), "samples": int(len(idx)), "gaps": gaps,
            "sample_rate_hz": 1.0 / batches[0].sample_period_s if batches else None,
            "median_real_time_factor": float(np.median(rtf)) if rtf else None,
            "dropped_steps": int(rec.statuses[-1].dropped_steps) if rec.statuses else None,
            "phases": per_phase}


def linear_analyses(out: Path) -> dict:
    """Campbell diagram, critical speeds, mode shapes and unbalance response of the packaged rotor."""
    import numpy as np
    from ament_index_python.packages import get_package_share_directory

    from .analysis import linear
    from .analysis.plots import plot_campbell, plot_mode_shapes, plot_unbalance_response
    from .model.assembly import load_model

    config = os.path.join(get_package_share_directory("rotor_vib_node"), "config", "gas_generator.yaml")
    model = load_model(config)
    speeds = np.linspace(0.0, 50000.0, 41)
    cb = linear.campbell(model, speeds)
    critical = linear.critical_speeds(model, 3000.0, 45000.0)
    plot_campbell(cb, [c for c in critical], str(out / "campbell.png"), f"{model.definition.name}: Campbell diagram")
    plot_mode_shapes(model, linear.modes(model, 0.0, n_modes=6), 0.0, str(out / "mode_shapes.png"))
    nodes = [model.resolve(loc) for loc in model.definition.response]
    labels = [loc.station for loc in model.definition.response]
    resp = linear.unbalance_response(model, np.linspace(1000.0, 50000.0, 491), nodes)
    plot_unbalance_response(resp, labels, str(out / "unbalance_response.png"))
    (out / "campbell.json").write_text(json.dumps({**cb.as_dict(), "critical_speeds_rpm": critical}))
    return {"rotor": config, "nodes": model.n_nodes, "dof": model.n_dof, "mass_kg": model.mass_kg,
            "critical_speeds_rpm": critical,
            "modes_at_0_rpm_hz": [m.frequency_hz for m in linear.modes(model, 0.0, n_modes=6)]}


def transient(out: Path) -> dict:
    """Simulate the packaged smoke scenario into ``out/smoke_bag`` and read the bag back."""
    import shutil

    import numpy as np
    from ament_index_python.packages import get_package_share_directory
    from rosbags.rosbag2 import Reader

    from .offline import simulate_to_bag
    from .ros.bag import typestore
    from .scenario import load_scenario

    scenario = os.path.join(get_package_share_directory("rotor_vib_node"), "config", "scenarios", "smoke.yaml")
    bag = out / "smoke_bag"
    shutil.rmtree(bag, ignore_errors=True)
    summary = simulate_to_bag(load_scenario(scenario), bag)
    store = typestore()
    journal = []
    with Reader(bag) as reader:
        conns = [c for c in reader.connections if c.topic == "/rotor/bearing_displacement"]
        for conn, _, raw in reader.messages(connections=conns):
            msg = store.deserialize_cdr(raw, conn.msgtype)
            journal.append(np.asarray(msg.journal_x).reshape(msg.n_samples, -1))
    jx = np.concatenate(journal)
    tail = jx[len(jx) // 2:]
    summary["journal_x_peak_to_peak_um_last_half"] = dict(zip(["left", "right"], (np.ptp(tail, axis=0) * 1e6).tolist()))
    return summary


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="demo_output", help="output folder")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")

    print("[1/3] linear rotordynamics of the paper's rotor ...", flush=True)
    lin = linear_analyses(out)
    print(f"      {lin['nodes']} nodes, {lin['dof']} DOF, {lin['mass_kg']:.2f} kg; forward critical speeds in "
          f"3000-45000 rpm: " + ", ".join(f"{c:.0f} rpm" for c in lin["critical_speeds_rpm"]))
    print(f"      figures: {out / 'campbell.png'}, {out / 'mode_shapes.png'}, {out / 'unbalance_response.png'}")
    print("[2/3] nonlinear transient: 20 ms at 20000 rpm under a 1 rad/s roll -> MCAP bag ...", flush=True)
    tr = transient(out)
    print(f"      {tr['steps']} Newmark-NR steps of {tr['internal_step_s'] * 1e6:.0f} us in {tr['wall_s']:.1f} s; "
          f"{tr['output_samples']} samples at 25 kHz in {tr['bag']}; journal x peak-to-peak (um): "
          + ", ".join(f"{k} {v:.1f}" for k, v in tr["journal_x_peak_to_peak_um_last_half"].items()))
    print("[3/3] a scripted flight played into rotor_vib_node over DDS (5.5 s, real time) ...", flush=True)
    summary = {"linear": lin, "transient": tr, "flight": scripted_flight()}
    fl = summary["flight"]
    print(f"      {fl['batches']} batches, {fl['samples']} samples at {fl['sample_rate_hz']:.0f} Hz, {fl['gaps']} gaps, "
          f"median real-time factor {fl['median_real_time_factor']:.3f}, dropped steps {fl['dropped_steps']}")
    for ph in fl["phases"]:
        print(f"      {ph['phase']:<30} {ph['speed_rpm']:8.0f} rpm  disk 1 orbit centre (x, y) "
              f"{ph['disk1_mean_xy_um']} um, peak-to-peak x {ph['disk1_pp_x_um']:.1f} um")
    print(f"      node stopped with SIGINT, exit code {fl['node_exit_code']}")
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    print(f"summary written to {out / 'summary.json'}")
    ok = (fl["node_exit_code"] == 0 and fl["samples"] > 0 and len(lin["critical_speeds_rpm"]) == 2
          and tr["output_samples"] > 0)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
