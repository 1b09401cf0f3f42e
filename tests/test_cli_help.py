"""``rotor-vib`` help a newcomer can follow: every option explained, every example runs.

The examples of every command's help (``cli.EXAMPLES``) run in order in one folder that holds the
repository's ``config`` and ``tests`` (they are written for a source checkout), as a newcomer
would paste them: exit 0, no traceback. Every option of every command has a help text; no help
shows raw reStructuredText markup; a typo in a required key is named as one.
"""

import argparse
import os
import shlex
import subprocess
import sys

from conftest import REPO
import pytest
from rotor_vib_node.cli import build_parser, COMMANDS, EXAMPLES

CLI = [sys.executable, '-m', 'rotor_vib_node.cli']


def subparsers(parser):
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return action.choices


def test_every_command_has_examples_and_every_option_a_help():
    parser = build_parser()
    commands = subparsers(parser)
    assert set(EXAMPLES) == set(COMMANDS) == set(commands)
    for name, sub in commands.items():
        for action in sub._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            assert action.help, f'rotor-vib {name} {action.dest}: no help'
        text = sub.format_help()
        assert 'examples:' in text and '``' not in text, name
        for line in EXAMPLES[name]:
            assert f'rotor-vib {line}' in text
            sub.parse_args(shlex.split(line)[1:])  # the example parses
    top = parser.format_help()
    assert '``' not in top and 'examples:' in top


ROS_COMMANDS = {'fly'}  # their examples start the node, the bridge and the recorder


def run_examples(tmp_path, commands) -> int:
    """Run the examples of ``commands`` in order, in one folder with ``config`` and ``tests``.

    Returns how many ran.
    """
    for name in ('config', 'tests'):
        os.symlink(REPO / name, tmp_path / name)
    ran = 0
    for name, lines in EXAMPLES.items():
        for line in lines if name in commands else ():
            r = subprocess.run(CLI + shlex.split(line), cwd=tmp_path, capture_output=True,
                               text=True, timeout=600)
            assert r.returncode == 0 and 'Traceback' not in r.stderr, (
                f'rotor-vib {line}: exit {r.returncode}\n{r.stderr[-2000:]}')
            ran += 1
    return ran


def test_every_offline_example_in_the_help_runs(tmp_path):
    """In order, in one folder: analyze and bag-repair read the bag simulate wrote."""
    offline = set(EXAMPLES) - ROS_COMMANDS
    assert run_examples(tmp_path, offline) == sum(len(EXAMPLES[c]) for c in offline)


@pytest.mark.dds
def test_every_ros_example_in_the_help_runs(tmp_path):
    assert run_examples(tmp_path, ROS_COMMANDS) == sum(len(EXAMPLES[c]) for c in ROS_COMMANDS) > 0


def test_a_typo_of_a_required_key_is_named(tmp_path):
    from rotor_vib_node.errors import ConfigError
    from rotor_vib_node.validation import Fields

    f = Fields({'n_bals': 9, 'depth_mm': 0.02}, 'b.yaml')
    with pytest.raises(ConfigError, match="n_balls: missing .*'n_bals' here a typo"):
        f.integer('n_balls')
    g = Fields({'depth_mm': 0.02}, 'b.yaml')  # a valid entry read later is not blamed
    with pytest.raises(ConfigError) as err:
        g.number('width_mm')
    assert 'typo' not in str(err.value)
    r = subprocess.run(CLI + ['analyze', str(tmp_path / 'nowhere'), '--out', str(tmp_path / 'r')],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and 'no such file or folder' in r.stderr
