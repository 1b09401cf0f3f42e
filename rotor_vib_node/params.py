"""Parameters of the ROS node, as plain validated data (no rclpy here).

The node declares every entry of :data:`DEFAULTS` as a ROS parameter, reads them (from ``--ros-args
--params-file config/rotor_vib_node.yaml`` or the command line) and passes the dict to
:func:`validate_node_params`, which raises :class:`~rotor_vib_node.errors.ConfigError` naming the
bad parameter. Units are in the names: ``_hz``, ``_s``, ``_rpm``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, MISSING
import os
from typing import Any, Mapping

from .errors import ConfigError
from .units import RAD_S_PER_RPM
from .validation import check_number, check_text

SPOOL_SPEED_UNITS = ('rpm', 'rad_s', 'percent')
SPOOL_SPEED_SOURCES = ('float64', 'joint_state')
MANEUVER_MODELS = ('consistent', 'paper')
ENGINE_CHOICES = ('auto', 'reduced', 'modal', 'full')  # solver/engines.py (not the reference)


@dataclass(frozen=True)
class NodeParams:
    """Validated node parameters (SI inside; rpm only where the name says so)."""

    rotor_config: str = ''  # path of the rotor YAML; "" = the packaged paper rotor
    output_sample_rate_hz: float = 25000.0  # rate of the published (anti-aliased) samples
    # the real-time engine's Newmark step (at most; it divides the output period): 20 us passes
    # the time-step convergence test; bearing-defect envelope amplitudes to 5 % need 2.5-5 us
    # (doc/faults.md "Faults": what the 20 us step resolves), at a few times the cost
    internal_step_s: float = 2e-5
    # the stepping engine (solver/engines.py): auto = the exponential engine with sensors (one step
    # a sample, at most 19.6 us: their band within 3-5 %, doc/realtime.md), the reduced Newmark
    # one without
    engine: str = 'auto'
    publish_period_s: float = 0.02  # one batch message per topic per period
    status_rate_hz: float = 2.0  # RotorStatus rate
    twist_topic: str = 'aircraft/twist'
    spool_speed_topic: str = 'engine/spool_speed'
    spool_speed_source: str = 'float64'  # "float64" (std_msgs/Float64) or "joint_state"
    spool_speed_unit: str = 'rpm'  # unit of the Float64 input: rpm, rad_s or percent
    spool_joint_name: str = (
        'gas_generator'  # JointState joint whose velocity (rad/s) is the spool speed
    )
    rated_speed_rpm: float = 45000.0  # 100 % spool speed
    initial_speed_rpm: float = 0.0  # speed used until the first spool-speed message
    stale_timeout_s: float = 0.5  # inputs older than this are stale
    maneuver_model: str = 'consistent'  # "consistent" (derived) or "paper" (eqs. 5-9 as printed)
    rotor_frame_id: str = 'rotor'
    body_frame_id: str = 'base_link'
    accel_topic: str = (
        'aircraft/accel'  # geometry_msgs/AccelStamped at the CG; "" = not subscribed
    )
    # the rotor frame's origin (the rotor's z = 0 station) relative to the aircraft's CG, REP-103
    # body frame, m: the maneuver loads are transported from the CG to it
    engine_position_m: tuple = field(default_factory=lambda: (0.0, 0.0, 0.0))
    # faults set at start-up (doc/faults.md): a YAML file with a ``faults:`` list, and/or the
    # list inline as YAML text; onset_s is simulated time since the node started
    faults_file: str = ''
    faults_yaml: str = ''
    # stations where a rub may be injected at run time (comma-separated): their DOFs are kept in
    # the reduced model (the start-up faults' rub stations are kept anyway)
    rub_stations: str = ''
    crack_stations: str = ''  # likewise for a crack (the shaft element starting at the station)
    # virtual sensors (doc/sensors.md): a YAML file with a ``sensors:`` mapping, or the mapping
    # inline as YAML text; published on rotor/sensors. The sensor rate sets the internal step:
    # output_sample_rate_hz must then be a whole number of steps (5120 Hz with 25.6 kHz)
    sensors_file: str = ''
    sensors_yaml: str = ''
    casing_model: str = ''  # "" (the rotor file's), "rigid" or "flexible" (accelerometers need it)

    @property
    def rated_speed_rad_s(self) -> float:
        """Return the rated spool speed in rad/s."""
        return self.rated_speed_rpm * RAD_S_PER_RPM


DEFAULTS: dict[str, Any] = {
    f.name: (list(f.default_factory()) if f.default is MISSING else f.default)
    for f in fields(NodeParams)
}

SOURCE = 'node parameters'


def validate_node_params(raw: Mapping[str, Any]) -> NodeParams:
    """Check every node parameter and return them as :class:`NodeParams`.

    Unknown keys are rejected (a typo in a params file would otherwise be silently ignored).
    """
    unknown = sorted(set(raw) - set(DEFAULTS))
    if unknown:
        raise ConfigError(
            SOURCE, unknown[0], f'unknown parameter (known: {", ".join(sorted(DEFAULTS))})'
        )
    p = {**DEFAULTS, **raw}

    def _num(name, value, **bounds):
        return check_number(SOURCE, name, value, **bounds)

    def _txt(name, value, **options):
        return check_text(SOURCE, name, value, **options)

    def _position(name, value):
        if isinstance(value, (str, bytes)) or not hasattr(value, '__len__') or len(value) != 3:
            raise ConfigError(SOURCE, name, f'expected [x, y, z] in metres, got {value!r}')
        return tuple(
            _num(f'{name}[{i}]', v, minimum=-100.0, maximum=100.0) for i, v in enumerate(value)
        )

    out = NodeParams(
        rotor_config=_txt('rotor_config', p['rotor_config'], empty_ok=True),
        output_sample_rate_hz=_num(
            'output_sample_rate_hz', p['output_sample_rate_hz'], minimum=100.0, maximum=1.0e6
        ),
        internal_step_s=_num('internal_step_s', p['internal_step_s'], minimum=1e-7, maximum=1e-3),
        engine=_txt('engine', p['engine'], choices=ENGINE_CHOICES),
        publish_period_s=_num(
            'publish_period_s', p['publish_period_s'], minimum=1e-3, maximum=1.0
        ),
        status_rate_hz=_num('status_rate_hz', p['status_rate_hz'], minimum=0.1, maximum=100.0),
        twist_topic=_txt('twist_topic', p['twist_topic']),
        spool_speed_topic=_txt('spool_speed_topic', p['spool_speed_topic']),
        spool_speed_source=_txt(
            'spool_speed_source', p['spool_speed_source'], choices=SPOOL_SPEED_SOURCES
        ),
        spool_speed_unit=_txt(
            'spool_speed_unit', p['spool_speed_unit'], choices=SPOOL_SPEED_UNITS
        ),
        spool_joint_name=_txt('spool_joint_name', p['spool_joint_name']),
        rated_speed_rpm=_num(
            'rated_speed_rpm', p['rated_speed_rpm'], positive=True, maximum=2.0e5
        ),
        initial_speed_rpm=_num(
            'initial_speed_rpm', p['initial_speed_rpm'], minimum=0.0, maximum=2.0e5
        ),
        stale_timeout_s=_num('stale_timeout_s', p['stale_timeout_s'], positive=True),
        maneuver_model=_txt('maneuver_model', p['maneuver_model'], choices=MANEUVER_MODELS),
        rotor_frame_id=_txt('rotor_frame_id', p['rotor_frame_id']),
        body_frame_id=_txt('body_frame_id', p['body_frame_id']),
        accel_topic=_txt('accel_topic', p['accel_topic'], empty_ok=True),
        engine_position_m=_position('engine_position_m', p['engine_position_m']),
        faults_file=_txt('faults_file', p['faults_file'], empty_ok=True),
        faults_yaml=_txt('faults_yaml', p['faults_yaml'], empty_ok=True),
        rub_stations=_txt('rub_stations', p['rub_stations'], empty_ok=True),
        crack_stations=_txt('crack_stations', p['crack_stations'], empty_ok=True),
        sensors_file=_txt('sensors_file', p['sensors_file'], empty_ok=True),
        sensors_yaml=_txt('sensors_yaml', p['sensors_yaml'], empty_ok=True),
        casing_model=_txt(
            'casing_model', p['casing_model'], empty_ok=True, choices=('', 'rigid', 'flexible')
        ),
    )
    _check_together(out)
    return out


def _check_together(out: NodeParams) -> None:
    """Refuse parameters that are valid alone but not together: missing files, empty batches."""
    for name in ('sensors_file', 'faults_file', 'rotor_config'):
        file = getattr(out, name)
        if file and not os.path.isfile(file):
            raise ConfigError(SOURCE, name, f'no such file: {file}')
    samples_per_batch = out.output_sample_rate_hz * out.publish_period_s
    if samples_per_batch < 1.0:
        raise ConfigError(
            SOURCE,
            'publish_period_s',
            f'a batch must hold at least one sample (output_sample_rate_hz * publish_period_s '
            f'= {samples_per_batch:g})',
        )
