"""Pieces of the bag report's bearing diagnostics (issue 27): the before-onset comparison."""

from rotor_vib_node.analysis.fault_report import before_onset_samples, MIN_COMPARE_SAMPLES


def test_a_short_run_compares_what_it_has_before_the_onset_or_says_why_not():
    fs = 5120.0
    # a full window before the onset: as long as the one after, no note
    assert before_onset_samples(10000, 2048, fs) == (2048, '')
    # an onset less than a window after the start (every short run): what there is, said so
    n, note = before_onset_samples(600, 2048, fs)
    assert n == 600 and 'the 0.117 s there are' in note
    # too little to compare: none, and why
    n, note = before_onset_samples(MIN_COMPARE_SAMPLES - 1, 2048, fs)
    assert n == 0 and 'no before-onset comparison' in note and 'ms needed' in note
    n, note = before_onset_samples(None, 2048, fs)
    assert n == 0 and 'no onset' in note


def test_lines_that_are_no_order_are_named_by_the_rotor_model():
    """Issue 27: the peak table called 7 of 8 lines '0.29x (not an order)'.

    The rotor's damped natural frequencies at the speed, from the rotor YAML a bag carries, name
    them: the same frequencies the linear analysis gives, ascending per whirl direction.
    """
    import math
    from pathlib import Path

    from rotor_vib_node.analysis.bagread import mode_lines_hz
    from rotor_vib_node.analysis.linear import modes
    from rotor_vib_node.analysis.signals import label_line
    from rotor_vib_node.model.assembly import load_model

    rotor = Path(__file__).resolve().parents[1] / 'config' / 'gas_generator.yaml'
    w = 20000 * 2 * math.pi / 60
    named = mode_lines_hz({'rotor_yaml': rotor.read_text()}, w, 3000.0)
    expected = [m.frequency_hz for m in modes(load_model(str(rotor)), w, max_frequency_hz=3000.0)]
    assert sorted(named.values()) == sorted(expected) and len(named) >= 4
    forward = [f for k, f in named.items() if 'forward' in k]
    assert forward == sorted(forward) and '1st forward whirl mode' in named
    f1 = named['1st forward whirl mode']
    assert label_line(f1 * 1.005, w / (2 * math.pi), named, 0.02) in (
        '1st forward whirl mode', '1st backward whirl mode')
    assert mode_lines_hz({}, w, 3000.0) == {}
