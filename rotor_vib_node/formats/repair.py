"""``rotor-vib bag-repair``: a damaged bag rewritten from what is readable."""

from __future__ import annotations

import os
from pathlib import Path

import yaml

from .bag import BagWriter, typestore
from .mcapread import bag_files, file_messages
from ..errors import RotorVibError


def repair_bag(path: str | os.PathLike, progress=print) -> dict:
    """``rotor-vib bag-repair BAG``: rewrite a damaged bag from what is readable.

    Every readable message of the bag's MCAP files
    (:func:`rotor_vib_node.formats.mcapread.mcap_records`: up to a cut end, past a corrupt chunk)
    is written again with :class:`BagWriter`, which gives each file its footer and summary, and
    ``metadata.yaml`` is rewritten to count what the files hold (topic types, QoS and
    ``custom_data`` are kept from the old metadata). The damaged originals are kept in
    ``BAG/damaged/``. A bag that is whole and whose metadata matches is left as it is. Returns what
    it found and did.
    """
    path = Path(path)
    if not path.is_dir():
        raise RotorVibError(f'{path}: no such bag folder')
    meta_path = path / 'metadata.yaml'
    info = _old_metadata(meta_path)
    names = [n for n in bag_files(path, info) if (path / n).is_file()] or bag_files(path, {})
    if not names:
        raise RotorVibError(f'{path}: no MCAP files to repair')
    types, reliable, listed = _listed_topics(info)
    damage: list[str] = []
    messages = []
    for name in names:
        for topic, schema, data, log_ns in file_messages(path / name, damage):
            types.setdefault(topic, schema)
            messages.append((topic, data, log_ns))
    counts = dict.fromkeys(types, 0)
    for topic, _, _ in messages:
        counts[topic] += 1
    result = {'bag': str(path), 'repaired': False, 'damage': damage, 'messages': len(messages),
              'counts': counts}
    if not damage and {t: n for t, n in counts.items() if n} == {
        t: n for t, n in listed.items() if n
    }:
        progress(
            f'{path}: whole ({len(messages)} messages in {len(names)} file(s)) and metadata.yaml '
            f'matches; nothing to repair'
        )
        return result
    for line in damage:
        progress(f'  damage: {line}')
    store = typestore()
    unknown = sorted(f'{t} ({m or "no type"})' for t, m in types.items() if m not in store.types)
    if unknown:
        raise RotorVibError(
            f'{path}: cannot rewrite topics of unknown message types: {", ".join(unknown)}'
        )
    kept = _rewrite(path, names, messages, types, reliable, info.get('custom_data') or None)
    progress(
        f'{path}: rewritten with {len(messages)} readable messages '
        f'({", ".join(f"{t} {n}" for t, n in counts.items() if n)}); metadata.yaml counts them; '
        f'the damaged originals are in {kept}'
    )
    return {**result, 'repaired': True, 'originals': str(kept)}


def _old_metadata(meta_path: Path) -> dict:
    """Return the bag's ``rosbag2_bagfile_information`` ({} if missing or unreadable)."""
    if not meta_path.is_file():
        return {}
    try:
        return (yaml.safe_load(meta_path.read_text()) or {}).get(
            'rosbag2_bagfile_information'
        ) or {}
    except yaml.YAMLError:
        return {}  # unreadable metadata: rebuilt from the files


def _listed_topics(info: dict) -> tuple[dict, dict, dict]:
    """Return the metadata's topics: type, reliable QoS and message count, each by topic name."""
    types, reliable, listed = {}, {}, {}
    for t in info.get('topics_with_message_count') or []:
        tm = t['topic_metadata']
        types[tm['name']] = tm['type']
        listed[tm['name']] = int(t.get('message_count', 0))
        qos = tm.get('offered_qos_profiles') or [{}]
        reliable[tm['name']] = (qos[0] or {}).get('reliability', 'reliable') == 'reliable'
    return types, reliable, listed


def _rewrite(path: Path, names: list[str], messages: list, types: dict, reliable: dict,
             custom_data) -> Path:
    """Write ``messages`` as a new bag in place of the old files; return where the old are kept.

    Written beside the bag first (``.repair/``), then moved in: an interrupted repair leaves the
    damaged bag as it was.
    """
    meta_path = path / 'metadata.yaml'
    work = path / '.repair'
    if work.exists():
        import shutil

        shutil.rmtree(work)
    work.mkdir()
    with BagWriter(
        work / path.name,
        types,
        custom_data,
        metadata_period_s=3600.0,
        reliable=reliable,
    ) as out:
        for topic, data, log_ns in messages:
            out.write_raw(topic, data, log_ns)
    kept = path / 'damaged'
    kept.mkdir(exist_ok=True)
    for name in names:
        os.replace(path / name, kept / name)
    if meta_path.is_file():
        os.replace(meta_path, kept / 'metadata.yaml')
    for item in sorted((work / path.name).iterdir()):
        os.replace(item, path / item.name)
    (work / path.name).rmdir()
    work.rmdir()
    return kept
