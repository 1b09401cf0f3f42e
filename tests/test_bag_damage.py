"""Bags that always tell the truth.

A bag with a corrupt chunk or cut short (a recorder killed) is read up to and past the damage by
`rotor-vib analyze`, which names what was lost; `rotor-vib bag-repair` rewrites footer, summary and
metadata.yaml from what is readable, after which rosbags, the indexed MCAP reader (Foxglove's kind)
and analyze all read it. The SIGKILLed recorder's bag: tests/test_recorder.py.
"""

import shutil
import subprocess

from bags import analyze_json, assert_repaired_and_readable, CLI, indexed_counts, simulate_bag
import pytest


@pytest.fixture(scope='module')
def long_bag(tmp_path_factory):
    """0.8 s simulated: several zstd chunks of 1 MiB."""
    out = tmp_path_factory.mktemp('dmg') / 'whole'
    simulate_bag('steady_20000_pitch_3.yaml', out, 0.8)
    return out


def chunk_offsets(mcap_file):
    from mcap.reader import make_reader

    with open(mcap_file, 'rb') as handle:
        return [
            (c.chunk_start_offset, c.chunk_length)
            for c in make_reader(handle).get_summary().chunk_indexes
        ]


def copy_of(bag, dest):
    shutil.copytree(bag, dest)
    return dest, next(dest.glob('*.mcap'))


def test_a_corrupt_chunk_is_skipped_named_and_repaired(long_bag, tmp_path):
    whole = indexed_counts(long_bag)
    bag, mcap_file = copy_of(long_bag, tmp_path / 'corrupt')
    chunks = chunk_offsets(mcap_file)
    assert len(chunks) >= 3
    offset, length = chunks[1]
    data = bytearray(mcap_file.read_bytes())
    # inside the compressed records of the second chunk (past its 53-byte header)
    data[offset + 200: offset + 400] = bytes(200)
    mcap_file.write_bytes(bytes(data))
    summary, stderr = analyze_json(bag, tmp_path / 'rep')
    assert len(summary['damage']) == 1 and 'corrupt chunk' in summary['damage'][0]
    assert 'warning:' in stderr and 'its messages are lost' in stderr
    assert summary['gaps'], "the lost chunk's samples are a gap in the streams"
    assert (
        summary['samples'] < 20001 and summary['samples'] > 5000
    )  # the chunks before and after it
    html = (tmp_path / 'rep' / 'report.html').read_text()
    assert 'The bag is damaged' in html
    repaired = assert_repaired_and_readable(bag, tmp_path)
    lost = sum(whole.values()) - sum(repaired.values())
    assert 0 < lost < sum(whole.values()) // 2


def test_a_bag_cut_short_is_read_to_its_last_chunk_and_repaired(long_bag, tmp_path):
    from rosbags.highlevel import AnyReader

    bag, mcap_file = copy_of(long_bag, tmp_path / 'cut')
    offset, length = chunk_offsets(mcap_file)[-1]
    mcap_file.write_bytes(mcap_file.read_bytes()[: offset + length // 2])  # inside the last chunk
    with pytest.raises(Exception):  # what the recorder killed with SIGKILL leaves
        with AnyReader([bag]) as reader:
            list(reader.messages())
    summary, stderr = analyze_json(bag, tmp_path / 'rep')
    assert summary['truncated_bag'] and any(
        'the rest of the file is lost' in d for d in summary['damage']
    )
    assert any('no footer' in d for d in summary['damage'])
    assert summary['gaps'] == [] and summary['samples'] > 5000
    assert_repaired_and_readable(bag, tmp_path)


def test_a_whole_bag_needs_no_repair(long_bag, tmp_path):
    bag, _ = copy_of(long_bag, tmp_path / 'fine')
    r = subprocess.run(CLI + ['bag-repair', str(bag)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and 'nothing to repair' in r.stdout, r.stderr
    assert not (bag / 'damaged').exists()
    r = subprocess.run(
        CLI + ['bag-repair', str(tmp_path / 'nowhere')], capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 2 and 'no such bag folder' in r.stderr and 'Traceback' not in r.stderr
