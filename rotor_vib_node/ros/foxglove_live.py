"""The ``rotor_vib_foxglove`` executable: the node's topics live in Foxglove (doc/foxglove.md).

``ros2 run rotor_vib_node rotor_vib_foxglove`` (or ``ros2 launch rotor_vib_node
rotor_vib.launch.py foxglove:=true``) serves the Foxglove WebSocket protocol with the Foxglove SDK
(``foxglove-sdk``) on ``ws://127.0.0.1:8765``: every topic of the node, its inputs and
``/diagnostics`` as it arrives (the serialized ROS 2 message, encoding ``cdr``, schema
``ros2msg``: what Foxglove decodes natively), and the viewer topics of
:mod:`rotor_vib_node.analysis.views` derived here from the batches (a channel's waveform, a disk's
orbit, the spectra), so that the shipped layout (``config/foxglove/rotor_vib.json``) plots the
orbit, the sensors, the speed and the diagnostics live.

Who may do what: bound to 127.0.0.1 unless ``host`` names another address (the log then says who
can connect); read-only unless ``allow_writes`` is true: then (and only then) the server also
advertises the node's ``set_faults`` service (JSON request ``{mode, faults_yaml, names}``, the
``rotor_vib_msgs/srv/SetFaults`` fields) and its parameters (get and set, through the node's
parameter services, so the node's own checks apply). Publishing from the client is never
offered. Parameters: ``host``, ``port`` (0: any free port, logged), ``allow_writes``,
``node_name`` (the node whose service and parameters are offered), ``frame_id`` of the viewer
topics.
"""

from __future__ import annotations

import json
import sys
import threading

from foxglove import ServerListener

from .runner import run
from .view_topics import ViewDeriver
from ..formats.bag import LATCHED, SENSOR_INPUTS, TOPICS

NODE_NAME = 'rotor_vib_foxglove'
LOCAL_HOSTS = ('127.0.0.1', 'localhost', '::1')
SERVED = {**TOPICS, '/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray'}
CALL_TIMEOUT_S = 5.0  # a forwarded service or parameter call answers within this
SET_FAULTS_REQUEST_SCHEMA = {
    'type': 'object',
    'properties': {
        'mode': {'type': 'string', 'enum': ['replace', 'add', 'remove', 'clear']},
        'faults_yaml': {'type': 'string'},
        'names': {'type': 'array', 'items': {'type': 'string'}},
    },
}
SET_FAULTS_RESPONSE_SCHEMA = {
    'type': 'object',
    'properties': {
        'success': {'type': 'boolean'},
        'message': {'type': 'string'},
        'faults': {'type': 'array', 'items': {'type': 'string'}},
    },
}


def ros2msg_schema(msgtype: str) -> str:
    """Return the ``ros2msg`` schema text of ``pkg/msg/Type`` (the type and its dependencies).

    The same text the bags' MCAP schemas have (:func:`rotor_vib_node.formats.typestore.typestore`).
    """
    from ..formats.typestore import typestore

    text, _ = typestore().generate_msgdef(msgtype, ros_version=2)
    return text


def check_host(host: str) -> str | None:
    """Return a warning for a server bound beyond this machine (None for a local address)."""
    if host in LOCAL_HOSTS:
        return None
    return (f'serving on {host}: every machine that reaches this address can connect and read '
            'the streams (no authentication; the Foxglove protocol has none)')


class _Forwarder:
    """Calls into the node's ROS services from the server's threads, answered within a bound."""

    def __init__(self, node, node_name: str):
        from rcl_interfaces.srv import GetParameters, ListParameters, SetParameters
        from rotor_vib_msgs.srv import SetFaults

        self.node = node
        prefix = f'/{node_name.strip("/")}'
        self.set_faults = node.create_client(SetFaults, f'{prefix}/set_faults')
        self.get_params = node.create_client(GetParameters, f'{prefix}/get_parameters')
        self.set_params = node.create_client(SetParameters, f'{prefix}/set_parameters')
        self.list_params = node.create_client(ListParameters, f'{prefix}/list_parameters')

    def call(self, client, request):
        """Call ``client`` with ``request``; return the response (RuntimeError when none comes)."""
        if not client.wait_for_service(timeout_sec=CALL_TIMEOUT_S):
            raise RuntimeError(f'{client.srv_name} is not available')
        done = threading.Event()
        future = client.call_async(request)
        future.add_done_callback(lambda _: done.set())
        if not done.wait(CALL_TIMEOUT_S):
            future.cancel()
            raise RuntimeError(f'{client.srv_name} did not answer within {CALL_TIMEOUT_S:g} s')
        return future.result()


def set_faults_handler(forwarder: _Forwarder):
    """Return the WebSocket service handler that forwards a JSON request to ``~/set_faults``."""

    def handle(request) -> bytes:
        from rotor_vib_msgs.srv import SetFaults

        try:
            fields = json.loads(bytes(request.payload) or b'{}')
        except ValueError as err:
            raise ValueError(f'the request is not JSON: {err}') from None
        if not isinstance(fields, dict):
            raise ValueError('the request must be a JSON object {mode, faults_yaml, names}')
        req = SetFaults.Request(
            mode=str(fields.get('mode', 'replace')),
            faults_yaml=str(fields.get('faults_yaml', '')),
            names=[str(n) for n in fields.get('names', [])],
        )
        res = forwarder.call(forwarder.set_faults, req)
        return json.dumps(
            {'success': res.success, 'message': res.message, 'faults': list(res.faults)}
        ).encode()

    return handle


def parameter_value(value):
    """Return a ``rcl_interfaces/ParameterValue`` as a Python value (None if not set)."""
    kinds = {1: 'bool_value', 2: 'integer_value', 3: 'double_value', 4: 'string_value',
             5: 'byte_array_value', 6: 'bool_array_value', 7: 'integer_array_value',
             8: 'double_array_value', 9: 'string_array_value'}
    field = kinds.get(value.type)
    if field is None:
        return None
    v = getattr(value, field)
    return list(v) if value.type >= 5 else v


def ros_parameter(name: str, value):
    """Return a ``rcl_interfaces/Parameter`` of a Python value (bool, int, float, str, lists)."""
    from rclpy.parameter import Parameter

    return Parameter(name, value=value).to_parameter_msg()


class _Listener(ServerListener):
    """The server's callbacks: latched topics replayed, parameters through the node's services.

    The server calls every callback of ``foxglove.ServerListener`` (a listener without
    ``on_unsubscribe`` fails each unsubscription), so this one inherits the SDK's defaults.

    A client that subscribes to a latched topic (the ground truth, the sensor set) gets its last
    message at once, as a ROS subscriber with transient-local durability would. The parameter
    callbacks are reached only with ``allow_writes`` (the server advertises the capability then,
    and refuses parameter requests otherwise); ``forwarder`` None refuses them here too.
    """

    def __init__(self, latched: dict, lock: threading.Lock, forwarder: _Forwarder | None):
        self.latched = latched  # topic -> (channel, last message)
        self.lock = lock
        self.forwarder = forwarder

    def on_subscribe(self, client, channel) -> None:
        # the SDK has registered the client's subscription when it calls this
        with self.lock:
            last = self.latched.get(channel.topic)
            if last is not None:
                last[0].log(last[1])

    def on_get_parameters(self, client, param_names, request_id=None):
        import foxglove
        from rcl_interfaces.srv import GetParameters, ListParameters

        f = self.forwarder
        if f is None:
            raise RuntimeError('read-only: parameters are not served (allow_writes is false)')
        names = list(param_names)
        if not names:
            names = list(f.call(f.list_params, ListParameters.Request()).result.names)
        values = f.call(f.get_params, GetParameters.Request(names=names)).values
        out = []
        for name, value in zip(names, values):
            v = parameter_value(value)
            if v is not None and not isinstance(v, (bytes, list)):
                out.append(foxglove.Parameter(name, value=v))
        return out

    def on_set_parameters(self, client, parameters, request_id=None):
        from rcl_interfaces.srv import SetParameters

        f = self.forwarder
        if f is None:
            raise RuntimeError('read-only: parameters cannot be set (allow_writes is false)')
        request = SetParameters.Request(
            parameters=[ros_parameter(p.name, p.get_value()) for p in parameters]
        )
        results = f.call(f.set_params, request).results
        refused = [f'{p.name}: {r.reason}'
                   for p, r in zip(parameters, results) if not r.successful]
        if refused:
            f.node.get_logger().warning('parameters refused: ' + '; '.join(refused))
        return self.on_get_parameters(client, [p.name for p in parameters], request_id)


class FoxgloveLive:
    """The rotor_vib_foxglove node (module docstring): ROS topics in, a WebSocket server out."""

    def __init__(self):
        import foxglove
        from rclpy.node import Node

        node = self.node = Node(NODE_NAME)
        host = node.declare_parameter('host', '127.0.0.1').value
        port = int(node.declare_parameter('port', 8765).value)
        allow_writes = bool(node.declare_parameter('allow_writes', False).value)
        node_name = node.declare_parameter('node_name', 'rotor_vib_node').value
        self.frame_id = node.declare_parameter('frame_id', 'rotor').value
        self.done = False
        warning = check_host(host)
        if warning:
            node.get_logger().warning(warning)
        self.channels: dict[str, object] = {}
        self.latched: dict[str, tuple] = {}
        self.latched_lock = threading.Lock()
        forwarder = _Forwarder(node, node_name) if allow_writes else None
        options = {'server_listener': _Listener(self.latched, self.latched_lock, forwarder)}
        if allow_writes:
            options.update(
                capabilities=[foxglove.Capability.Services, foxglove.Capability.Parameters],
                supported_encodings=['json'],
                services=[_set_faults_service(forwarder, node_name)],
            )
        self.server = foxglove.start_server(name=NODE_NAME, host=host, port=port, **options)
        for topic, msgtype in SERVED.items():  # a channel is advertised with its first message
            node.create_subscription(_message_class(msgtype), topic, self._relay(topic),
                                     _qos(topic), raw=True)
        self._views = ViewDeriver(self.frame_id)
        access = 'read and write (set_faults, parameters)' if allow_writes else 'read-only'
        node.get_logger().info(
            f'Foxglove WebSocket on ws://{host}:{self.server.port} ({access}); '
            f'{len(SERVED)} topics and their viewer topics'
        )

    def _channel(self, topic: str, msgtype: str):
        import foxglove

        ch = self.channels.get(topic)
        if ch is None:
            schema = foxglove.Schema(name=msgtype, encoding='ros2msg',
                                     data=ros2msg_schema(msgtype).encode())
            ch = self.channels[topic] = foxglove.Channel(topic, schema=schema,
                                                         message_encoding='cdr')
        return ch

    def _relay(self, topic: str):
        def on_message(data: bytes) -> None:
            now_ns = self.node.get_clock().now().nanoseconds
            channel = self._channel(topic, SERVED[topic])
            if topic in LATCHED:
                # kept before it is logged, under the lock the replay takes: a client whose
                # subscription came before this log gets it from the log, one whose came after
                # from the replay (never from neither; at worst twice)
                with self.latched_lock:
                    self.latched[topic] = (channel, bytes(data))
                    channel.log(bytes(data), log_time=now_ns)
            else:
                channel.log(bytes(data), log_time=now_ns)
            for view_topic, msgtype, payload in self._views.derive(topic, data):
                self._channel(view_topic, msgtype).log(payload, log_time=now_ns)

        return on_message

    def finish(self) -> None:
        """Stop the server."""
        self.server.stop()


def _set_faults_service(forwarder: _Forwarder, node_name: str):
    import foxglove

    def schema(name, fields):
        return foxglove.MessageSchema(
            encoding='json',
            schema=foxglove.Schema(name=name, encoding='jsonschema',
                                   data=json.dumps(fields).encode()),
        )

    return foxglove.Service(
        name=f'/{node_name.strip("/")}/set_faults',
        schema=foxglove.ServiceSchema(
            name='rotor_vib_msgs/srv/SetFaults',
            request=schema('rotor_vib_msgs/srv/SetFaults_Request', SET_FAULTS_REQUEST_SCHEMA),
            response=schema('rotor_vib_msgs/srv/SetFaults_Response', SET_FAULTS_RESPONSE_SCHEMA),
        ),
        handler=set_faults_handler(forwarder),
    )


def _message_class(msgtype: str):
    from .recorder import message_class

    return message_class(msgtype)


def _qos(topic: str):
    from rclpy.qos import (DurabilityPolicy, qos_profile_sensor_data, QoSProfile,
                           ReliabilityPolicy)

    if topic in SENSOR_INPUTS:
        return qos_profile_sensor_data
    return QoSProfile(
        depth=50,
        reliability=ReliabilityPolicy.RELIABLE if topic != '/diagnostics'
        else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if topic in LATCHED
        else DurabilityPolicy.VOLATILE,
    )


def _make():
    live = FoxgloveLive()
    live.node.live = live
    live.node.done = False
    return live.node


def _finish(node, code: int) -> int:
    node.live.finish()
    return code


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run rotor_vib_node rotor_vib_foxglove``; returns the exit code."""
    return run(NODE_NAME, _make, _finish, args)


if __name__ == '__main__':
    sys.exit(main())
