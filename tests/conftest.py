"""Shared test set-up: an isolated DDS domain on loopback, and helpers for ROS graph tests."""

import os
from pathlib import Path
import random
import sys

import pytest

REPO = Path(__file__).resolve().parents[1]
VENV = Path(sys.prefix)

# Each test session gets its own DDS domain, and discovery stays on this machine's loopback, so
# concurrent runs (a developer's and CI's) and other ROS graphs never see each other. Subprocesses
# (the node executable) inherit these.
os.environ.setdefault('ROS_DOMAIN_ID', str(random.Random(os.getpid()).randint(1, 100)))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.pop('ROS_LOCALHOST_ONLY', None)


@pytest.fixture
def ros_context():
    """Return a fresh rclpy context, shut down after the test."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context)
    yield context
    context.try_shutdown()
