"""Running an rclpy node as an executable: one place for start-up errors, spinning, and a clean exit.

SIGINT and SIGTERM (rclpy's signal handlers shut the context down) end the spin without a traceback,
also when the signal lands while a callback is publishing;
a :class:`~rotor_vib_node.errors.RotorVibError` (bad parameters, an unwritable bag) is one line on
stderr and exit code 2.
"""
from __future__ import annotations

import sys
from typing import Callable

import rclpy
from rclpy.executors import ExternalShutdownException

from ..errors import RotorVibError


def run(name: str, make_node: Callable, finish: Callable | None = None, args: list[str] | None = None) -> int:
    """Create the node with ``make_node()``, spin it, and on the way out call ``finish(node, code)``
    (which returns the exit code) before destroying it. Returns the process exit code."""
    rclpy.init(args=sys.argv if args is None else args)
    node = None
    code = 0
    try:
        node = make_node()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RotorVibError as err:
        print(f"{name}: error: {err}", file=sys.stderr)
        code = 2
    except Exception:
        # a signal shut the context down while a callback was publishing ("context is invalid"): that is
        # the shutdown, not an error; anything else is a bug and propagates
        if rclpy.ok():
            raise
    finally:
        if node is not None:
            if finish is not None:
                code = finish(node, code)
            node.destroy_node()
        rclpy.try_shutdown()
    return code
