"""Reading rosbag2 MCAP files as far as they are intact.

The records, and the raw messages of chosen topics.

Shared by the analysis (:mod:`rotor_vib_node.analysis.bagread`) and ``rotor-vib bag-repair``
(:mod:`rotor_vib_node.formats.repair`): a damaged bag is read the same way by both.
"""

from __future__ import annotations

from pathlib import Path

import yaml


def mcap_records(path: Path, damage: list[str]):
    """Yield the Schema, Channel, Metadata and Message records of one MCAP file in file order.

    Read as far as the file is intact, with a streaming reader (no summary needed). Each chunk is
    decompressed and CRC-checked on its own: a corrupt one is skipped and the reading goes on with
    the next; a file cut short (a recorder killed) or garbled framing ends the reading there. What
    was lost is appended to ``damage`` as a sentence naming the file, the place and the log-time
    range where it is known.
    """
    from mcap.records import Chunk, Footer
    from mcap.stream_reader import breakup_chunk, StreamReader

    size = path.stat().st_size
    n_messages, footer = 0, False
    with open(path, 'rb') as handle:
        records = StreamReader(handle, skip_magic=False, emit_chunks=True).records
        while True:
            try:
                record = next(records)
            except StopIteration:
                break
            # noqa: BLE001 - damaged bytes raise anything (EOF, struct, magic)
            except Exception as err:
                damage.append(
                    f'{path.name}: unreadable from about byte {handle.tell()} of {size} '
                    f'({type(err).__name__}: {err}) after {n_messages} messages; the rest of the '
                    f'file is lost (the recorder was killed, or the file was cut)'
                )
                break
            if isinstance(record, Chunk):
                try:
                    inner = breakup_chunk(record, validate_crc=True)
                except Exception as err:  # noqa: BLE001 - zstd, CRC or framing errors of one chunk
                    damage.append(
                        f'{path.name}: a corrupt chunk of log time '
                        f'{record.message_start_time * 1e-9:.3f}'
                        f'-{record.message_end_time * 1e-9:.3f} s was skipped '
                        f'({type(err).__name__}: {err}); its messages are lost'
                    )
                    continue
                for r in inner:
                    n_messages += type(r).__name__ == 'Message'
                    yield r
            else:
                footer = footer or isinstance(record, Footer)
                yield record
    if not footer:
        damage.append(
            f'{path.name}: no footer (the recorder did not close it): indexed readers (rosbags, '
            f'Foxglove) refuse the file; `rotor-vib bag-repair` rewrites it from what is readable'
        )


def file_messages(path: Path, damage: list[str]):
    """(topic, schema name, CDR bytes, log time ns) of every readable message of one MCAP file.

    In file order (:func:`mcap_records`; what was lost is appended to ``damage``).
    """
    from mcap.records import Channel, Message, Schema

    schemas, channels = {}, {}
    for record in mcap_records(path, damage):
        if isinstance(record, Schema):
            schemas[record.id] = record.name
        elif isinstance(record, Channel):
            channels[record.id] = (record.topic, schemas.get(record.schema_id, ''))
        elif isinstance(record, Message) and record.channel_id in channels:
            topic, schema = channels[record.channel_id]
            yield topic, schema, record.data, record.log_time


def bag_files(bag: Path, info: dict) -> list[str]:
    """Return the bag's MCAP file names.

    As ``metadata.yaml`` lists them (``info``: its ``rosbag2_bagfile_information``), else every
    ``*.mcap`` of the folder.
    """
    return list(info.get('relative_file_paths') or []) or sorted(
        p.name for p in bag.glob('*.mcap')
    )


def raw_messages(bag: Path, topics: set[str]):
    """Return every readable message of ``topics`` in the bag's MCAP files, and what was lost.

    Messages are (topic, schema name, CDR bytes, log time ns), in file order
    (:func:`mcap_records`: a bag whose recorder was killed, or with a corrupt chunk, is read up to
    and past the damage).
    """
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text()).get(
        'rosbag2_bagfile_information', {}
    )
    out, damage = [], []
    for name in bag_files(bag, meta):
        if not (bag / name).is_file():
            damage.append(f'{name}: listed in metadata.yaml but missing')
            continue
        out.extend(m for m in file_messages(bag / name, damage) if m[0] in topics)
    return out, damage
