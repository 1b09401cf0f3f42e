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
import time
from pathlib import Path


def node_executable() -> str:
    from ament_index_python.packages import get_package_prefix

    return os.path.join(get_package_prefix("rotor_vib_node"), "lib", "rotor_vib_node", "rotor_vib_node")


def params_file() -> str:
    from ament_index_python.packages import get_package_share_directory

    return os.path.join(get_package_share_directory("rotor_vib_node"), "config", "rotor_vib_node.yaml")


def dds_round_trip(duration_s: float = 4.0) -> dict:
    """Play a spool-up into the running node over DDS and collect its status stream."""
    import rclpy
    from geometry_msgs.msg import TwistStamped
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import qos_profile_sensor_data
    from rotor_vib_msgs.msg import RotorStatus
    from std_msgs.msg import Float64

    proc = subprocess.Popen([node_executable(), "--ros-args", "--params-file", params_file(),
                             "-p", "status_rate_hz:=5.0"], stderr=subprocess.PIPE, text=True)
    rclpy.init()
    node = rclpy.create_node("rotor_vib_demo_flight")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    speed_pub = node.create_publisher(Float64, "engine/spool_speed", qos_profile_sensor_data)
    twist_pub = node.create_publisher(TwistStamped, "aircraft/twist", qos_profile_sensor_data)
    statuses: list[RotorStatus] = []
    node.create_subscription(RotorStatus, "rotor/status", statuses.append, 10)
    try:
        deadline = time.monotonic() + 30.0
        while "rotor_vib_node" not in node.get_node_names() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.1)
        if "rotor_vib_node" not in node.get_node_names():
            raise RuntimeError("the node did not join the ROS graph within 30 s")
        t0 = time.monotonic()
        while (t := time.monotonic() - t0) < duration_s:
            rpm = 45000.0 * min(1.0, t / (0.75 * duration_s))  # spool-up, then hold
            speed_pub.publish(Float64(data=rpm))
            twist = TwistStamped()
            twist.header.stamp = node.get_clock().now().to_msg()
            twist.header.frame_id = "base_link"
            twist.twist.linear.x = 50.0
            twist_pub.publish(twist)
            executor.spin_once(timeout_sec=0.01)
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=20)
    fresh = [s for s in statuses if not s.inputs_stale]
    return {
        "node_exit_code": proc.returncode,
        "node_log_tail": err.strip().splitlines()[-3:],
        "status_messages": len(statuses),
        "status_with_fresh_inputs": len(fresh),
        "speeds_rpm_reported": [round(s.spool_speed_rpm, 1) for s in statuses],
    }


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
    print("[3/3] node over DDS: spool-up 0 -> 45000 rpm played into rotor_vib_node ...", flush=True)
    summary = {"linear": lin, "transient": tr, "dds": dds_round_trip()}
    dds = summary["dds"]
    print(f"      {dds['status_messages']} rotor/status messages received "
          f"({dds['status_with_fresh_inputs']} with fresh inputs); speeds reported (rpm): "
          f"{dds['speeds_rpm_reported']}")
    print(f"      node stopped with SIGINT, exit code {dds['node_exit_code']}")
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    print(f"summary written to {out / 'summary.json'}")
    ok = (dds["node_exit_code"] == 0 and dds["status_with_fresh_inputs"] > 0 and len(lin["critical_speeds_rpm"]) == 2
          and tr["output_samples"] > 0)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
