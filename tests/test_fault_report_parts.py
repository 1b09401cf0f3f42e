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
