"""Running an rclpy node as an executable.

One place for start-up errors, spinning, and a clean exit.

Signals. rclpy's own SIGINT/SIGTERM handlers are not installed (``SignalHandlerOptions.NO``): they
shut the context down from inside the signal, so a second signal (a terminal's Ctrl-C reaches every
process of the group, and ``ros2 launch`` forwards another SIGINT to each child) landed in the
middle of the shutdown as a ``KeyboardInterrupt`` or worse. Here SIGINT and SIGTERM only *ask* for
a stop (a flag); the spin loop sees it within ``POLL_S``, and the shutdown then runs once, in
order, with the context still valid: take what has already arrived (``drain``), ``finish`` (last
status, close the bag), destroy the node, shut rclpy down. Further signals while that runs are
counted and otherwise ignored, so any number of them ends the process with exit code 0.

Exit. Once ``finish`` has run (the bag is closed, the last status sent), a watchdog is armed
(:data:`EXIT_WATCHDOG_S`, ``faulthandler.dump_traceback_later``, a C thread that needs no GIL): if
destroying the node, shutting rclpy down and destroying the DDS context take longer, every
thread's stack goes to stderr and the process exits with code 1, well before ``ros2 launch``
escalates to SIGTERM and SIGKILL (5 s after its SIGINT), and a hang says where it hangs. The
executables then leave without the interpreter's finalization (``ros/entry.py``). SIGUSR1 prints
every thread's stack at any time.

A :class:`~rotor_vib_node.errors.RotorVibError` (bad parameters, an unwritable bag) is one line on
stderr and exit code 2. A node ends itself by setting its ``done`` attribute (the bridge at the end
of its script): the same orderly shutdown follows.
"""

from __future__ import annotations

import faulthandler
import signal
import sys
import time
from typing import Callable

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions
from rclpy.utilities import get_default_context

from ..errors import RotorVibError

EXIT_WATCHDOG_S = 2.0  # after finish: destroy, rclpy shutdown and context destruction take less
POLL_S = 0.05  # how long a spin waits for work before it looks at the stop flag again
DRAIN_LIMIT_S = 2.0  # at most this long taking messages that had arrived when the stop came


class StartUpInterrupted(BaseException):
    """A stop request that came while the node was being constructed (see :class:`StopRequest`)."""


class StopRequest:
    """SIGINT and SIGTERM set a flag (and count); installed for the life of the ``with`` block.

    While :attr:`interrupting` is set (the node's constructor: reading the model, a second or
    more), the first signal also raises :class:`StartUpInterrupted`, so that a Ctrl-C then ends the
    process at once instead of when the constructor is done.
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM)
    active: StopRequest | None = None  # the one installed now (for hold_start_up_interrupts)

    def __init__(self) -> None:
        self.count = 0
        self.interrupting = False

    @property
    def requested(self) -> bool:
        """Return True once SIGINT or SIGTERM arrived."""
        return self.count > 0

    def _handle(self, signum, frame) -> None:
        self.count += 1
        if self.interrupting:
            self.interrupting = False
            raise StartUpInterrupted

    def __enter__(self) -> StopRequest:
        for sig in self.SIGNALS:
            signal.signal(sig, self._handle)
        StopRequest.active = self
        return self

    def __exit__(self, *exc) -> None:
        # the process is about to exit: further signals stay harmless (no KeyboardInterrupt at
        # exit)
        for sig in self.SIGNALS:
            signal.signal(sig, signal.SIG_IGN)


def hold_start_up_interrupts() -> None:
    """From here to its end, a node's constructor is not interrupted by a stop request.

    For a constructor that opens what its ``finish`` must close (the recorder's bag): a signal
    after this call only sets the flag, so the node is built whole, and the orderly shutdown that
    follows at once closes it.
    """
    if StopRequest.active is not None:
        StopRequest.active.interrupting = False


def drain(
    executor: SingleThreadedExecutor, taken: Callable[[], int], limit_s: float = DRAIN_LIMIT_S
) -> None:
    """Spin until a wait of ``POLL_S`` brings nothing new, at most ``limit_s``.

    Nothing new: ``taken()``, a count of handled messages, stops growing. What had arrived before
    the stop is handled, not dropped.
    """
    deadline = time.monotonic() + limit_s
    before = taken()
    while time.monotonic() < deadline:
        executor.spin_once(timeout_sec=POLL_S)
        now = taken()
        if now == before:
            return
        before = now


ACK_LIMIT_S = (
    1.0  # at most this long, in all, for reliable subscribers to acknowledge on the way out
)
# ros2 launch sends SIGKILL 5 s after SIGINT/SIGTERM (sigterm_timeout): the drain and the
# acknowledgements together stay well inside that


def wait_for_all_acked(publishers, limit_s: float = ACK_LIMIT_S) -> bool:
    """Wait until every reliable subscriber has acknowledged what each publisher sent.

    ``limit_s`` in all, so that the last messages are not lost when the process exits right after;
    True if they all did.
    """
    from rclpy.duration import Duration

    deadline = time.monotonic() + limit_s
    ok = True
    for pub in publishers:
        left = max(0.0, deadline - time.monotonic())
        ok = pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9))) and ok
    return ok


def run(
    name: str,
    make_node: Callable,
    finish: Callable | None = None,
    args: list[str] | None = None,
    drained: Callable | None = None,
) -> int:
    """Create the node with ``make_node()``.

    Spin it until a signal asks for a stop (or the node sets its ``done``), and on the way out call
    ``finish(node, code)`` (which returns the exit code) before destroying it. ``drained(node)``: a
    count of the messages the node has handled; if given, what has arrived when the stop comes is
    handled first (:func:`drain`). Returns the exit code.
    """
    # a process that hangs can be asked where: SIGUSR1 prints every thread's stack to stderr (the
    # tests do so before they kill one that did not exit)
    faulthandler.register(signal.SIGUSR1, all_threads=True)
    with StopRequest() as stop:
        rclpy.init(
            args=sys.argv if args is None else args, signal_handler_options=SignalHandlerOptions.NO
        )
        node = None
        code = 0
        executor = SingleThreadedExecutor()
        try:
            if stop.requested:  # during rclpy.init
                raise StartUpInterrupted
            stop.interrupting = True
            try:
                node = make_node()
            finally:
                stop.interrupting = False
            executor.add_node(node)
            while not stop.requested and not getattr(node, 'done', False) and rclpy.ok():
                executor.spin_once(timeout_sec=POLL_S)
            if stop.requested and drained is not None and rclpy.ok():
                drain(executor, lambda: drained(node))
        except (ExternalShutdownException, StartUpInterrupted):
            pass
        except RotorVibError as err:
            print(f'{name}: error: {err}', file=sys.stderr)
            code = 2
        finally:
            try:
                if node is not None and finish is not None:
                    code = finish(node, code)
            finally:
                faulthandler.dump_traceback_later(EXIT_WATCHDOG_S, exit=True)
                try:
                    if node is not None:
                        executor.remove_node(node)
                        node.destroy_node()
                finally:
                    executor.shutdown()
                    rclpy.try_shutdown()
                    # the DDS participant goes now, under the watchdog, not at interpreter exit
                    get_default_context().destroy()
                    faulthandler.cancel_dump_traceback_later()
    return code
