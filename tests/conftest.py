"""Shared test set-up: an isolated DDS domain on loopback, and helpers for ROS graph tests."""

import os
from pathlib import Path
import random
import sys

import pytest
from rotor_vib_node.ros.entry import one_blas_thread

REPO = Path(__file__).resolve().parents[1]
VENV = Path(sys.prefix)

# Each test session gets its own DDS domain, and discovery stays on this machine's loopback, so
# concurrent runs (a developer's and CI's) and other ROS graphs never see each other. Subprocesses
# (the node executable) inherit these. Under pytest-xdist (make test: two workers) each worker
# gets a domain of its own too: the session's (ROS_DOMAIN_ID, or one drawn for it, set in the
# controller before its workers start) plus the worker's number.
_WORKER = os.environ.get('PYTEST_XDIST_WORKER')  # 'gw0', 'gw1', ... in an xdist worker
if 'ROTOR_VIB_TEST_DOMAIN' not in os.environ:
    _seed = os.getppid() if _WORKER else os.getpid()  # (a worker's parent: the controller)
    os.environ['ROTOR_VIB_TEST_DOMAIN'] = os.environ.get(
        'ROS_DOMAIN_ID', str(random.Random(_seed).randint(1, 90)))
_domain = int(os.environ['ROTOR_VIB_TEST_DOMAIN']) + (int(_WORKER[2:]) if _WORKER else 0)
# (past 100, back to 1: never the default domain 0, never past what Fast DDS's ports allow)
os.environ['ROS_DOMAIN_ID'] = str(_domain - 100 if _domain > 100 else _domain)
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.pop('ROS_LOCALHOST_ONLY', None)

# numpy's BLAS on one thread, here and in the processes the tests start, as the executables run
# (ros/entry.py): OpenBLAS's worker otherwise spins after every product, on the core the node,
# the recorder and the flight under test need. This process loaded numpy before this file (a
# plugin imports it), so its BLAS is limited through threadpoolctl; children read the variables.
one_blas_thread()
try:
    from threadpoolctl import threadpool_limits

    threadpool_limits(1, user_api='blas')
except ImportError:  # pragma: no cover - scikit-learn's dependency, in requirements.txt
    pass


@pytest.fixture
def ros_context():
    """Return a fresh rclpy context, shut down after the test."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context)
    yield context
    context.try_shutdown()


APART_MARKERS = ('dds', 'packaging', 'cluster')  # the tests that start processes (setup.cfg)


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    """Under pytest-xdist's ``--dist loadgroup``: the tests that start processes on one worker.

    Those that start ROS processes (``dds``, ``packaging``) or a Dask cluster (``cluster``) one
    at a time, as in a sequential run, so that a node on the wall clock shares the machine with
    at most one offline test, a single process, on the other worker (what ``make test-stress
    BUSY=1`` checks); the other tests go to a worker by module, so a module's fixtures are built
    once.

    A test's group is the ``@group`` suffix of its node id, which the controller schedules by.
    pytest-xdist 3.8 appends it to ``item._nodeid`` (from ``xdist_group`` marks), which pytest 9
    no longer reads (the id is ``item._id``): every test was scheduled on its own, the ROS tests
    on both workers at once. So the suffix is set here.
    """
    if not getattr(config.option, 'loadgroup', False):  # (set in xdist's workers only)
        return
    from _pytest.nodeid import coerce_node_id

    for item in items:
        apart = any(item.get_closest_marker(m) for m in APART_MARKERS)
        group = 'apart' if apart else item.module.__name__
        item._id = coerce_node_id(f'{item.nodeid}@{group}')
