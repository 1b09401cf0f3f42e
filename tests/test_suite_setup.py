"""The suite's own set-up (``tests/conftest.py``) under ``make test``'s two pytest-xdist workers.

Run on a few probe tests with the real conftest: the tests that start processes (``dds``,
``packaging``, ``cluster``) all on one worker, one at a time; each worker in a DDS domain of its
own.
"""

import json
import shutil
import subprocess
import sys

from conftest import REPO
import pytest

PROBES = """
import json, os, time
import pytest

def record(kind, tmp_path_factory):
    out = tmp_path_factory.getbasetemp().parent.parent / 'probes.jsonl'
    t0 = time.monotonic()
    time.sleep(0.2)  # long enough for the other worker to start one in the meantime
    with open(out, 'a') as f:
        f.write(json.dumps([kind, os.environ['PYTEST_XDIST_WORKER'], os.environ['ROS_DOMAIN_ID'],
                            t0, time.monotonic()]) + chr(10))

@pytest.mark.dds
@pytest.mark.parametrize('i', range(4))
def test_ros_processes(i, tmp_path_factory):
    record('apart', tmp_path_factory)

@pytest.mark.packaging
def test_packaging(tmp_path_factory):
    record('apart', tmp_path_factory)

@pytest.mark.cluster
def test_cluster(tmp_path_factory):
    record('apart', tmp_path_factory)

@pytest.mark.parametrize('i', range(6))
def test_offline(i, tmp_path_factory):
    record('offline', tmp_path_factory)
"""


def test_the_tests_that_start_processes_share_one_worker_and_each_worker_has_its_domain(tmp_path):
    pytest.importorskip('xdist')
    suite = tmp_path / 'suite'
    suite.mkdir()
    shutil.copy(REPO / 'tests' / 'conftest.py', suite / 'conftest.py')
    (suite / 'test_probes.py').write_text(PROBES)
    base = tmp_path / 'base'
    base.mkdir()
    r = subprocess.run(
        [sys.executable, '-m', 'pytest', '-q', '-n', '2', '--dist', 'loadgroup', '-p',
         'no:cacheprovider', '-c', str(REPO / 'setup.cfg'), '--rootdir', str(suite),
         f'--basetemp={base / "t"}', str(suite)],
        capture_output=True, text=True, timeout=300, cwd=suite,
    )
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    rows = [json.loads(line) for line in (base / 'probes.jsonl').read_text().splitlines()]
    assert len(rows) == 12
    apart = [row for row in rows if row[0] == 'apart']
    assert len({row[1] for row in apart}) == 1, apart  # one worker ...
    spans = sorted((row[3], row[4]) for row in apart)
    assert all(a[1] <= b[0] for a, b in zip(spans, spans[1:]))  # ... one at a time
    domains = {row[1]: row[2] for row in rows}
    assert len(domains) == 2 and len(set(domains.values())) == 2, domains
