"""Killing a Dask worker at a known moment, for the sweep and dataset fault-tolerance tests."""

import os
import signal


def killer_at_first_finish(client, killed: list):
    """Return a progress callback that SIGKILLs a worker holding tasks at the first finished one.

    Decided on an event (the runner's first ``[1/`` progress line), not after a sleep that a
    fast or a loaded machine can outrun. ``killed`` receives (pid, tasks it held).
    """
    pids = client.run(os.getpid)  # worker address -> pid, before any restart

    def progress(message):
        if killed or '[1/' not in message:
            return
        for address, keys in client.processing().items():
            if keys and address in pids:
                try:
                    os.kill(pids[address], signal.SIGKILL)
                except ProcessLookupError:  # that worker is gone already: try the other
                    continue
                killed.append((pids[address], len(keys)))
                return

    return progress
