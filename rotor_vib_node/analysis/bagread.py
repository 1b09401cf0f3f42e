"""Read a rotor_vib bag back into continuous signals, checking for gaps.

The bag comes from ``rotor-vib simulate`` or a recording of the node; gaps are jumps in
``first_sample_index``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from pathlib import Path

import numpy as np
import yaml

from ..errors import RotorVibError
from ..formats.mcapread import raw_messages

BEARING_TOPIC = '/rotor/bearing_displacement'
DISK_TOPIC = '/rotor/disk_orbit'
TWIST_TOPIC = '/aircraft/twist'
SPEED_TOPIC = '/engine/spool_speed'
LOAD_TOPIC = '/aircraft/load_factor'
MANEUVER_TOPIC = '/aircraft/maneuver'
FAULT_TOPIC = '/rotor/fault_state'
SENSOR_TOPIC = '/rotor/sensors'
SENSOR_CONFIG_TOPIC = '/rotor/sensor_config'  # the node's sensor set (a bag it recorded)
STREAM_TOPICS = {BEARING_TOPIC, DISK_TOPIC}
FLIGHT_TOPICS = {TWIST_TOPIC, SPEED_TOPIC, LOAD_TOPIC, MANEUVER_TOPIC}


@dataclass
class Streams:
    """Samples in index order.

    ``gaps``: (first missing index, count) for every jump in the index.
    """

    index: np.ndarray
    t: np.ndarray  # s (header stamps)
    sample_period_s: float
    speed_rad_s: np.ndarray
    shaft_angle_rad: np.ndarray
    bearing_names: list[str]
    journal_xy_m: np.ndarray  # (n, nb, 2)
    ring_xy_m: np.ndarray
    disk_names: list[str]
    disk_xy_m: np.ndarray  # (n, nd, 2), aligned with index (NaN where a disk sample is missing)
    gaps: list = field(default_factory=list)
    custom_data: dict = field(default_factory=dict)
    truncated: bool = (
        False  # the bag is damaged: a file cut short (recorder killed), no footer, a bad chunk
    )
    damage: list = field(default_factory=list)  # what was lost, one sentence each (mcap_records)
    # ground truth (rotor/fault_state): (stamp s, speed rad/s, [one dict per fault]) in time order
    faults: list = field(default_factory=list)
    sensors: 'SensorStreams | None' = None  # rotor/sensors, if recorded

    def fault_onsets(self) -> dict[str, dict]:
        """Return each fault seen in the ground truth: its last record, by name."""
        out = {}
        for _, _, faults in self.faults:
            for f in faults:
                out[f['name']] = f
        return out

    @property
    def fs_hz(self) -> float:
        """Return the sample rate (Hz)."""
        return 1.0 / self.sample_period_s

    def longest_segment(self) -> slice:
        """Return the longest run of samples without a gap."""
        return longest_run(self.index)


@dataclass
class SensorStreams:
    """The sensor channels (rotor/sensors) in index order, with their configuration."""

    index: np.ndarray
    t: np.ndarray  # s
    sample_period_s: float
    names: list[str]
    units: list[str]
    kinds: list[str]
    samples: np.ndarray  # (n, channels)
    gaps: list = field(default_factory=list)
    config: dict = field(default_factory=dict)  # the sensors mapping (custom_data sensors_yaml)

    @property
    def fs_hz(self) -> float:
        """Return the sensor rate (Hz)."""
        return 1.0 / self.sample_period_s

    def channel_config(self, name: str) -> dict:
        """Return the YAML entry of channel ``name`` ({} if the bag has none)."""
        for c in self.config.get('channels') or []:
            if isinstance(c, dict) and c.get('name') == name:
                return c
        return {}

    def longest_segment(self) -> slice:
        """Return the longest run of samples without a gap."""
        return longest_run(self.index)


def longest_run(index: np.ndarray) -> slice:
    """Return the longest run of consecutive sample indices."""
    breaks = np.nonzero(np.diff(index) != 1)[0]
    edges = np.concatenate([[0], breaks + 1, [len(index)]])
    k = int(np.argmax(np.diff(edges)))
    return slice(int(edges[k]), int(edges[k + 1]))


def in_order(msgs: list) -> tuple[list, list]:
    """Return batch messages by first sample index, and the gaps between them.

    A duplicate or overlapping batch is dropped (the first kept); gaps are (first missing index,
    count).
    """
    kept, gaps = [], []
    expected = None
    for m in sorted(msgs, key=lambda m: m.first_sample_index):
        if expected is not None and m.first_sample_index != expected:
            if m.first_sample_index < expected:
                continue
            gaps.append((int(expected), int(m.first_sample_index - expected)))
        kept.append(m)
        expected = m.first_sample_index + int(m.n_samples)
    return kept, gaps


def _sensor_streams(msgs: list, custom: dict, latched: str = '') -> 'SensorStreams | None':
    """Return the sensor messages as one stream (None without any).

    Their configuration: ``sensors_yaml`` of custom_data (``rotor-vib simulate``), else the
    node's latched rotor/sensor_config (a recorded run).
    """
    if not msgs:
        return None
    msgs, gaps = in_order(msgs)
    names = list(msgs[0].channel_names)
    idx, t, rows = [], [], []
    for m in msgs:
        n = int(m.n_samples)
        idx.append(m.first_sample_index + np.arange(n))
        t.append(_stamp(m.header) + np.arange(n) * m.sample_period)
        rows.append(np.asarray(m.samples).reshape(n, len(names)))
    text = custom.get('sensors_yaml') or latched
    config = (yaml.safe_load(text) or {}) if text else {}
    return SensorStreams(
        np.concatenate(idx),
        np.concatenate(t),
        float(msgs[0].sample_period),
        names,
        list(msgs[0].units),
        list(msgs[0].kinds),
        np.concatenate(rows),
        gaps,
        config,
    )


def read_streams(bag: str | Path) -> Streams:
    """Return the rotor's output streams of ``bag``.

    See :func:`read_bag` for the flight inputs too.
    """
    bag = _bag_folder(bag)
    topics = STREAM_TOPICS | {FAULT_TOPIC, SENSOR_TOPIC, SENSOR_CONFIG_TOPIC}
    raw, damage = raw_messages(bag, topics)
    return _streams(bag, raw, damage)


def read_flight_inputs(bag: str | Path) -> FlightInputs:
    """Return the node's inputs (and the bridge's extra topics) recorded in ``bag``.

    Time-ordered.
    """
    raw, _ = raw_messages(_bag_folder(bag), FLIGHT_TOPICS)
    return _flight_inputs(raw)


def read_bag(bag: str | Path) -> tuple[Streams, FlightInputs]:
    """Streams and flight inputs of ``bag`` from one pass over its files."""
    bag = _bag_folder(bag)
    ours = STREAM_TOPICS | {FAULT_TOPIC, SENSOR_TOPIC, SENSOR_CONFIG_TOPIC}
    raw, damage = raw_messages(bag, ours | FLIGHT_TOPICS)
    return (
        _streams(bag, [r for r in raw if r[0] in ours], damage),
        _flight_inputs([r for r in raw if r[0] in FLIGHT_TOPICS]),
    )


def _bag_folder(bag: str | Path) -> Path:
    bag = Path(bag)
    if not bag.exists():
        raise RotorVibError(f'{bag}: no such file or folder')
    if not bag.is_dir():
        raise RotorVibError(f'{bag}: a file, not a bag folder (rosbag2 writes a folder with '
                            'metadata.yaml and its .mcap files)')
    if not (bag / 'metadata.yaml').is_file():
        raise RotorVibError(f'{bag}: not a rosbag2 bag folder (no metadata.yaml)')
    return bag


def _streams(bag: Path, raw: list, damage: list[str]) -> Streams:
    """Return the streams of a bag's decoded records (``raw``), ``damage`` what was unreadable."""
    by_topic = _decode(raw)
    if not by_topic[BEARING_TOPIC]:
        raise RotorVibError(f'{bag}: no {BEARING_TOPIC} messages')
    bearings, gaps = in_order(by_topic[BEARING_TOPIC])
    index, t, speed, psi, journal, ring = _bearing_arrays(bearings)
    disks = sorted(by_topic[DISK_TOPIC], key=lambda m: m.first_sample_index)
    disk_names = list(disks[0].disk_names) if disks else []
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())
    custom = (meta.get('rosbag2_bagfile_information', {}) or {}).get('custom_data') or {}
    sensor_config = by_topic[SENSOR_CONFIG_TOPIC]
    return Streams(
        index,
        t,
        float(bearings[0].sample_period),
        speed,
        psi,
        list(bearings[0].bearing_names),
        journal,
        ring,
        disk_names,
        _disk_array(disks, index, len(disk_names)),
        gaps,
        custom,
        bool(damage),
        list(damage),
        sorted(by_topic[FAULT_TOPIC], key=lambda r: r[0]),
        _sensor_streams(by_topic[SENSOR_TOPIC], custom,
                        sensor_config[-1] if sensor_config else ''),
    )


FAULT_FIELDS = ('name', 'type', 'location', 'severity', 'size', 'size_unit', 'onset_time',
                'active', 'bpfo', 'bpfi', 'bsf', 'ftf')


def _decode(raw: list) -> dict[str, list]:
    """Return the decoded messages of the stream topics (and those beside them) by topic.

    The sensor configuration as its text, the ground truth as (time, speed, faults' fields).
    """
    from ..formats.bag import typestore

    store = typestore()
    by_topic: dict[str, list] = {k: [] for k in (
        BEARING_TOPIC, DISK_TOPIC, FAULT_TOPIC, SENSOR_TOPIC, SENSOR_CONFIG_TOPIC)}
    for topic, schema, data, _ in raw:
        msg = store.deserialize_cdr(data, schema)
        if topic == SENSOR_CONFIG_TOPIC:
            msg = msg.data
        elif topic == FAULT_TOPIC:
            msg = (_stamp(msg.header), float(msg.spool_speed),
                   [{k: getattr(f, k) for k in FAULT_FIELDS} for f in msg.faults])
        by_topic[topic].append(msg)
    return by_topic


def _bearing_arrays(bearings: list) -> tuple:
    """Return the bearing stream's sample index, time, speed, angle, journals and rings."""
    nb = len(bearings[0].bearing_names)
    idx, t, speed, psi, journal, ring = [], [], [], [], [], []
    for m in bearings:
        n = int(m.n_samples)
        t0 = _stamp(m.header)
        idx.append(m.first_sample_index + np.arange(n))
        t.append(t0 + np.arange(n) * m.sample_period)
        speed.append(np.asarray(m.spool_speed))
        psi.append(np.asarray(m.shaft_angle))
        journal.append(
            np.stack(
                [np.asarray(m.journal_x).reshape(n, nb), np.asarray(m.journal_y).reshape(n, nb)],
                -1,
            )
        )
        ring.append(
            np.stack(
                [np.asarray(m.ring_x).reshape(n, nb), np.asarray(m.ring_y).reshape(n, nb)], -1
            )
        )
    return tuple(np.concatenate(a) for a in (idx, t, speed, psi, journal, ring))


def _disk_array(disks: list, index: np.ndarray, nd: int) -> np.ndarray:
    """Return the disks' (x, y) on the bearing stream's samples (NaN where none was recorded)."""
    disk_xy = np.full((len(index), nd, 2), np.nan)
    pos = {int(i): k for k, i in enumerate(index)}
    for m in disks:
        n = int(m.n_samples)
        xy = np.stack([np.asarray(m.x).reshape(n, nd), np.asarray(m.y).reshape(n, nd)], -1)
        rows = [pos.get(int(m.first_sample_index + k)) for k in range(n)]
        for k, r in enumerate(rows):
            if r is not None:
                disk_xy[r] = xy[k]
    return disk_xy


@dataclass
class FlightInputs:
    """What a flight simulator published during the recording.

    Empty arrays where a topic is absent. Times in s: header stamps for twist, load factor and the
    maneuver labels (the receive time for labels of older bags, std_msgs/String), the recorder's
    receive time for the spool speed (std_msgs/Float64 has no header); the same clock as
    :attr:`Streams.t`.
    """

    twist_t: np.ndarray
    rates_rad_s: np.ndarray  # (n, 3) REP-103 body angular velocity
    velocity_m_s: np.ndarray  # (n, 3)
    speed_t: np.ndarray
    speed_rpm: np.ndarray
    load_t: np.ndarray
    load_factor_g: np.ndarray  # (n, 3) REP-103 body axes
    maneuvers: list  # (t, label)

    @property
    def empty(self) -> bool:
        """Return True if the bag recorded no flight inputs."""
        return len(self.twist_t) == 0 and len(self.speed_t) == 0

    @property
    def start_s(self) -> float:
        """Time of the first stamped input or spool speed.

        The labels are left out: in older bags they carry receive times, and a recorder on /clock
        stamps a latched label it got before its first clock message with 0.
        """
        firsts = [float(a[0]) for a in (self.twist_t, self.speed_t, self.load_t) if len(a)]
        return min(firsts) if firsts else math.inf


def _flight_inputs(raw: list) -> FlightInputs:
    from ..formats.bag import typestore

    store = typestore()
    tw, sp, lf, mv = [], [], [], []
    for topic, schema, data, log_ns in raw:
        msg = store.deserialize_cdr(data, schema)
        if topic == TWIST_TOPIC:
            a, v = msg.twist.angular, msg.twist.linear
            tw.append((_stamp(msg.header), a.x, a.y, a.z, v.x, v.y, v.z))
        elif topic == SPEED_TOPIC:
            sp.append((log_ns * 1e-9, msg.data))
        elif topic == LOAD_TOPIC:
            lf.append((_stamp(msg.header), msg.vector.x, msg.vector.y, msg.vector.z))
        elif hasattr(msg, 'header'):  # rotor_vib_msgs/ManeuverLabel: stamped when it began
            mv.append((_stamp(msg.header), msg.label))
        else:  # std_msgs/String of bags before it: the recorder's receive time
            mv.append((log_ns * 1e-9, msg.data))
    tw = np.array(sorted(tw)).reshape(-1, 7)
    sp = np.array(sorted(sp)).reshape(-1, 2)
    lf = np.array(sorted(lf)).reshape(-1, 4)
    return FlightInputs(
        tw[:, 0], tw[:, 1:4], tw[:, 4:7], sp[:, 0], sp[:, 1], lf[:, 0], lf[:, 1:4], sorted(mv)
    )


def _stamp(header) -> float:
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


def bearing_lines_hz(custom: dict, speed_rad_s: float) -> dict[str, float]:
    """Cage and varying-compliance (ball-pass) frequencies of each bearing at a speed.

    From the rotor YAML recorded in the bag (empty if the bag has none).
    """
    text = custom.get('rotor_yaml')
    if not text:
        return {}
    from ..model.definition import parse_rotor
    from ..model.supports.ball_bearing import cage_ratio
    from ..validation import parse_yaml

    defn = parse_rotor(parse_yaml(text, 'bag rotor'), 'bag rotor')
    f_rot = speed_rad_s / (2 * math.pi)
    lines = {}
    for s in defn.supports:
        bb = s.ball_bearing
        f_cage = cage_ratio(bb.inner_race_diameter_m, bb.outer_race_diameter_m) * f_rot
        lines[f'cage {s.name}'] = f_cage
        lines[f'VC {s.name}'] = bb.n_balls * f_cage
    return lines


def mode_lines_hz(custom: dict, speed_rad_s: float, max_hz: float) -> dict[str, float]:
    """Return the rotor's damped natural frequencies at a speed, named by whirl direction.

    From the rotor YAML recorded in the bag, linearised (:func:`rotor_vib_node.analysis.linear.
    modes`), up to ``max_hz``; empty without a rotor YAML. A spectral line that is no order of the
    shaft is often one of these, excited by the bearings' forces: the report names it so.
    """
    text = custom.get('rotor_yaml')
    if not text:
        return {}
    from .linear import modes
    from ..model.assembly import assemble
    from ..model.definition import parse_rotor
    from ..validation import parse_yaml

    model = assemble(parse_rotor(parse_yaml(text, 'bag rotor'), 'bag rotor'))
    out, count = {}, {}
    for m in modes(model, speed_rad_s, max_frequency_hz=max_hz):
        count[m.whirl] = count.get(m.whirl, 0) + 1
        k = count[m.whirl]
        nth = {1: '1st', 2: '2nd', 3: '3rd'}.get(k, f'{k}th')
        out[f'{nth} {m.whirl} whirl mode'] = float(m.frequency_hz)
    return out
