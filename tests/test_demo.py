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


def test_a_bag_without_rotor_data_is_a_clear_error_not_a_traceback(monkeypatch, tmp_path, capsys):
    import rotor_vib_node.analysis.report as report
    import rotor_vib_node.ros.flight_session as session

    def analyze(bag, out, progress):
        raise RotorVibError(f'{bag}: no /rotor/bearing_displacement messages')

    monkeypatch.setattr(session, 'record_flight', lambda *a, **k: {'recorder_log': 'closed'})
    monkeypatch.setattr(report, 'analyze', analyze)
    monkeypatch.setattr(demo, 'linear_analyses', lambda out: {})
    monkeypatch.setattr(demo, '_print_linear', lambda lin, out: None)
    assert demo.main(['--out', str(tmp_path)]) == 1
    assert 'demo: error: ' in capsys.readouterr().err


def test_the_flight_waits_until_the_node_steps(monkeypatch):
    """A first start compiles for minutes: the bridge must not fly past a node not there yet."""
    import sys
    import time

    import pytest
    import rotor_vib_node.ros.flight_session as session

    monkeypatch.setattr(session, 'PREPARE_PROGRESS_S', 0.2)

    def process(code: str):
        return session._Process([sys.executable, '-c', 'import sys, time\n' + code])

    node = process("print('[INFO] preparing', file=sys.stderr, flush=True); time.sleep(1.0)\n"
                   f"print('[INFO] [rotor_vib_node]: {session.STARTED_LOG}x', file=sys.stderr,"
                   ' flush=True); time.sleep(60)')
    recorder = process('time.sleep(60)')
    slow = process('time.sleep(60)')
    said = []
    try:
        t0 = time.monotonic()
        waited = session._wait_until_stepping(node, recorder, 60.0, said.append)
        assert 1.0 <= waited <= time.monotonic() - t0
        assert any('preparing its simulation' in s for s in said) and 'stepping after' in said[-1]
        gone = process("print('boom', file=sys.stderr, flush=True); sys.exit(3)")
        with pytest.raises(RotorVibError, match='rotor_vib_node exited with code 3 .*boom'):
            session._wait_until_stepping(gone, recorder, 60.0, said.append)
        with pytest.raises(RotorVibError, match='did not start stepping in 0.5 s'):
            session._wait_until_stepping(slow, recorder, 0.5, said.append)
    finally:
        for p in (node, recorder, slow):
            p.stop(timeout_s=5.0)
