"""``make demo``'s driver: its pace, what it prints before the flight, how it fails.

The flight itself (node, bridge, recorder in real time) is ``make demo``; the end-to-end flights
of tests/test_flight_bridge.py fly the same executables. Here the driver around it: the pace is
the wall clock (issue 31: the node keeps up with the sensors at 51.2 kHz), the node is asked for
those sensors and the flexible casings, and a flight that cannot be flown exits 1 with its reason.
"""

from rotor_vib_node import demo
from rotor_vib_node.errors import RotorVibError


def test_the_demo_flies_in_real_time_with_the_health_monitoring_sensors(monkeypatch, tmp_path):
    seen = {}

    def record_flight(script, bag, real_time_factor, progress, node_args):
        seen.update(rtf=real_time_factor, args=node_args)
        raise RotorVibError('no JSBSim here')

    import rotor_vib_node.ros.flight_session as session

    monkeypatch.setattr(session, 'record_flight', record_flight)
    monkeypatch.setattr(demo, 'linear_analyses', lambda out: {})
    monkeypatch.setattr(demo, '_print_linear', lambda lin, out: None)
    code = demo.main(['--out', str(tmp_path)])
    assert code == 1
    assert seen['rtf'] == demo.REAL_TIME_FACTOR == 1.0
    args = ' '.join(seen['args'])
    assert 'output_sample_rate_hz:=51200.0' in args and 'casing_model:=flexible' in args
    assert 'casing_51k2.yaml' in args
