"""`rotor-vib analyze` on a bag written by `rotor-vib simulate`."""
import json
import subprocess
import sys

import pytest

from conftest import REPO


@pytest.fixture(scope="module")
def steady_bag(tmp_path_factory):
    out = tmp_path_factory.mktemp("an") / "bag"
    r = subprocess.run([sys.executable, "-m", "rotor_vib_node.cli", "simulate",
                        str(REPO / "config" / "scenarios" / "steady_20000_pitch_3.yaml"), "--out", str(out),
                        "--duration", "0.2"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return out


def test_analyze_writes_the_report_and_finds_1x(steady_bag, tmp_path):
    r = subprocess.run([sys.executable, "-m", "rotor_vib_node.cli", "analyze", str(steady_bag), "--out",
                        str(tmp_path / "rep"), "--json"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["gaps"] == [] and s["samples"] == 5001
    one_x = [p for p in s["peaks"] if p["label"] == "1x"]
    assert one_x and one_x[0]["frequency_hz"] == pytest.approx(20000 / 60, abs=2.5)
    assert max(s["peaks"], key=lambda p: p["amplitude_um"])["label"] == "1x"
    assert s["bearing_lines_hz"]["VC left"] == pytest.approx(17 * 20000 / 60 * 46 / 119.7, rel=1e-6)
    for name in ("time_history", "orbit", "spectrum", "bifurcation"):
        assert (tmp_path / "rep" / s["figures"][name]).stat().st_size > 5000
    html = (tmp_path / "rep" / "report.html").read_text()
    assert "<img" in html and "1x" in html


def test_analyze_rejects_a_folder_that_is_not_a_bag(tmp_path):
    r = subprocess.run([sys.executable, "-m", "rotor_vib_node.cli", "analyze", str(tmp_path), "--out",
                        str(tmp_path / "rep")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "not a rosbag2 bag folder" in r.stderr and "Traceback" not in r.stderr
