"""Ctrl-C trials under the real ``ros2 launch`` (issue 26): every process exits, every time.

Needs the real ros2cli / launch / launch_ros on PATH (a stock ROS 2 Jazzy install, or the overlay
built from their jazzy sources: ``../shared/notes/real-ros-tools.md``); the test suite does not use
it. Each trial:

1. starts ``ros2 launch rotor_vib_node rotor_vib.launch.py flight:=true record:=true`` in a process
   group of its own (as a terminal's foreground job), with a bag in a temporary folder;
2. waits a random time (``--min-wait`` .. ``--max-wait`` s: start-up, compilation and flight all
   get hit), then sends SIGINT to the whole group twice, 10-200 ms apart (what a terminal's Ctrl-C
   does; launch then forwards another SIGINT to each child);
3. watches the children: one still alive ``--watchdog`` s after the first SIGINT gets SIGUSR1,
   which makes the executables print every thread's stack (``faulthandler``, registered in
   ``ros/runner.py``), so that a hang says where it hangs; when every child has gone and
   ``ros2 launch`` itself is still there, its own stacks are taken with ``py-spy dump`` if
   py-spy is on PATH (launch registers no faulthandler);
4. classifies the trial: clean (launch exits, every process "finished cleanly", nothing escalated
   to SIGTERM or SIGKILL) or not, and checks that the bag opens with ``rosbags``.

Prints a line per trial and the counts; the logs of unclean trials are kept in ``--keep DIR``.
Exit code 0 when every trial was clean.

    python3 tools/launch_sigint_trials.py --trials 50
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ESCALATED = ('failed to terminate', "sending signal 'SIGTERM'", "sending signal 'SIGKILL'",
             'exit code -9', 'exit code -15')


def children(pid: int) -> list[int]:
    """Return the pids of the direct children of ``pid`` (from /proc)."""
    out = []
    for entry in Path('/proc').iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / 'stat').read_text().rsplit(')', 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                out.append(int(entry.name))
    return out


def bag_opens(path: Path) -> str:
    """Return '' if the bag at ``path`` opens and reads with rosbags, else why not."""
    try:
        from rosbags.rosbag2 import Reader

        with Reader(path) as reader:
            for _ in reader.messages():
                pass
        return ''  # a Ctrl-C before the flight began leaves an empty bag: readable is enough
    except Exception as err:  # noqa: B902 - any failure to read is the finding
        return f'bag unreadable: {err}'


def _terminal_signals() -> None:
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, signal.SIG_DFL)


def trial(k: int, args, rng: random.Random, workdir: Path) -> tuple[bool, str, str]:
    """Run one trial; return (clean, summary, log)."""
    bag = workdir / f'bag{k}'
    wait_s = rng.uniform(args.min_wait, args.max_wait)
    gap_s = rng.uniform(0.01, 0.2)
    proc = subprocess.Popen(
        ['ros2', 'launch', 'rotor_vib_node', 'rotor_vib.launch.py', 'flight:=true',
         'record:=true', f'bag_path:={bag}'],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True,
        # as from a terminal: SIGINT and SIGTERM at their defaults (a shell's background job, such
        # as this script started with '&', would hand down SIGINT ignored, and every child would
        # then lose a Ctrl-C that comes before it installs its own handler)
        preexec_fn=_terminal_signals,
    )
    time.sleep(wait_s)
    kids = children(proc.pid)
    t_int = time.monotonic()
    os.killpg(proc.pid, signal.SIGINT)
    time.sleep(gap_s)
    os.killpg(proc.pid, signal.SIGINT)
    dumped = []
    deadline = t_int + args.timeout
    while proc.poll() is None and time.monotonic() < deadline:
        if time.monotonic() - t_int > args.watchdog:
            for pid in kids:
                if pid not in dumped and Path(f'/proc/{pid}').exists():
                    try:
                        os.kill(pid, signal.SIGUSR1)
                        dumped.append(pid)
                    except OSError:
                        pass
        time.sleep(0.05)
    exit_s = time.monotonic() - t_int
    launch_stacks = ''
    if proc.poll() is None:
        if not any(Path(f'/proc/{pid}').exists() for pid in kids) and shutil.which('py-spy'):
            launch_stacks = subprocess.run(['py-spy', 'dump', '--pid', str(proc.pid)],
                                           capture_output=True, text=True).stdout
        os.killpg(proc.pid, signal.SIGKILL)
    log = proc.communicate()[0]
    if launch_stacks:
        log += '\n--- ros2 launch itself, after every child had exited (py-spy dump) ---\n'
        log += launch_stacks
    problems = [w for w in ESCALATED if w in log]
    if dumped:
        problems.append(f'still alive {args.watchdog:g} s after SIGINT: pids {dumped}')
    elif proc.returncode == -signal.SIGKILL:
        problems.append('ros2 launch did not exit after every child had (launch itself hung)')
    if proc.returncode not in (0, -signal.SIGINT, 130):
        problems.append(f'launch exit code {proc.returncode}')
    if bag.exists():
        why = bag_opens(bag)
        if why:
            problems.append(why)
    clean = not problems
    summary = (f'trial {k:3d}: SIGINT at {wait_s:5.2f} s (+{gap_s * 1e3:3.0f} ms), exited in '
               f'{exit_s:5.2f} s: ' + ('clean' if clean else '; '.join(problems)))
    shutil.rmtree(bag, ignore_errors=True)
    return clean, summary, log


def main(argv=None) -> int:
    """Run the trials (module docstring); return 0 if all were clean."""
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--trials', type=int, default=50, help='number of trials (default 50)')
    ap.add_argument('--min-wait', type=float, default=0.3,
                    help='earliest Ctrl-C after the start, s (default 0.3)')
    ap.add_argument('--max-wait', type=float, default=12.0,
                    help='latest Ctrl-C after the start, s (default 12)')
    ap.add_argument('--watchdog', type=float, default=4.0,
                    help='a child alive this long after SIGINT gets SIGUSR1 (default 4 s)')
    ap.add_argument('--timeout', type=float, default=20.0,
                    help='give up on a trial after this long, s (default 20)')
    ap.add_argument('--seed', type=int, default=1, help='random seed of the waits (default 1)')
    ap.add_argument('--keep', default='sigint_trials',
                    help='folder for the logs of unclean trials (default sigint_trials)')
    args = ap.parse_args(argv)
    if shutil.which('ros2') is None:
        print('launch_sigint_trials: no ros2 on PATH (source a ROS 2 install first)',
              file=sys.stderr)
        return 2
    rng = random.Random(args.seed)
    keep = Path(args.keep)
    clean = 0
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.trials):
            ok, summary, log = trial(k, args, rng, Path(tmp))
            print(summary, flush=True)
            clean += ok
            if not ok:
                keep.mkdir(parents=True, exist_ok=True)
                (keep / f'trial{k:03d}.log').write_text(log)
    print(f'{clean} of {args.trials} trials clean, {args.trials - clean} not'
          + (f' (logs in {keep})' if clean < args.trials else ''))
    return 0 if clean == args.trials else 1


if __name__ == '__main__':
    sys.exit(main())
