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
    info = {}
    if meta_path.is_file():
        try:
            info = (yaml.safe_load(meta_path.read_text()) or {}).get(
                'rosbag2_bagfile_information'
            ) or {}
        except yaml.YAMLError:
            info = {}  # unreadable metadata: rebuilt from the files
    names = [n for n in bag_files(path, info) if (path / n).is_file()] or bag_files(path, {})
    if not names:
        raise RotorVibError(f'{path}: no MCAP files to repair')
    types, reliable, listed = {}, {}, {}
    for t in info.get('topics_with_message_count') or []:
        tm = t['topic_metadata']
        types[tm['name']] = tm['type']
        listed[tm['name']] = int(t.get('message_count', 0))
        qos = tm.get('offered_qos_profiles') or [{}]
        reliable[tm['name']] = (qos[0] or {}).get('reliability', 'reliable') == 'reliable'
    damage: list[str] = []
    messages = []
    for name in names:
        for topic, schema, data, log_ns in file_messages(path / name, damage):
            types.setdefault(topic, schema)
            messages.append((topic, data, log_ns))
    counts = dict.fromkeys(types, 0)
    for topic, _, _ in messages:
        counts[topic] += 1
    if not damage and {t: n for t, n in counts.items() if n} == {
        t: n for t, n in listed.items() if n
    }:
        progress(
            f'{path}: whole ({len(messages)} messages in {len(names)} file(s)) and metadata.yaml '
            f'matches; nothing to repair'
        )
        return {
            'bag': str(path),
            'repaired': False,
            'damage': [],
            'messages': len(messages),
            'counts': counts,
        }
    for line in damage:
        progress(f'  damage: {line}')
    store = typestore()
    unknown = sorted(f'{t} ({m or "no type"})' for t, m in types.items() if m not in store.types)
    if unknown:
        raise RotorVibError(
            f'{path}: cannot rewrite topics of unknown message types: {", ".join(unknown)}'
        )
    work = path / '.repair'
    if work.exists():
        import shutil

        shutil.rmtree(work)
    work.mkdir()
    with BagWriter(
        work / path.name,
        types,
        info.get('custom_data') or None,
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
    progress(
        f'{path}: rewritten with {len(messages)} readable messages '
        f'({", ".join(f"{t} {n}" for t, n in counts.items() if n)}); metadata.yaml counts them; '
        f'the damaged originals are in {kept}'
    )
    return {
        'bag': str(path),
        'repaired': True,
        'damage': damage,
        'messages': len(messages),
        'counts': counts,
        'originals': str(kept),
    }
