"""The node executable, started the way `ros2 run` starts it (from the ament prefix's lib/<pkg>/)."""
import os
import signal
import subprocess

import pytest
from ament_index_python.packages import get_package_prefix

from conftest import REPO
from rosutil import check_node_runs


@pytest.fixture
def node_exe():
    return os.path.join(get_package_prefix("rotor_vib_node"), "lib", "rotor_vib_node", "rotor_vib_node")


def write_params(tmp_path, **params):
    lines = ["rotor_vib_node:", "  ros__parameters:"] + [f"    {k}: {v!r}" if isinstance(v, str) else
                                                           f"    {k}: {v}" for k, v in params.items()]
    path = tmp_path / "params.yaml"
    path.write_text("\n".join(lines) + "\n")
    return str(path)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_node_reads_params_file_and_stops_cleanly(ros_context, node_exe, tmp_path, sig):
    params = write_params(tmp_path, output_sample_rate_hz=30000.0, status_rate_hz=10.0, spool_speed_unit="percent")
    cmd = [node_exe, "--ros-args", "--params-file", str(REPO / "config" / "rotor_vib_node.yaml"),
           "--params-file", params]
    log = check_node_runs(ros_context, cmd, {"output_sample_rate_hz": 30000.0, "status_rate_hz": 10.0,
                                             "spool_speed_unit": "percent", "twist_topic": "aircraft/twist"},
                          sig=sig)
    assert "started:" in log


def test_bad_parameter_exits_nonzero_naming_it(node_exe, tmp_path):
    params = write_params(tmp_path, spool_speed_unit="furlongs")
    result = subprocess.run([node_exe, "--ros-args", "--params-file", params], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 2
    assert "spool_speed_unit" in result.stderr and "furlongs" in result.stderr
    assert "Traceback" not in result.stderr
