"""The kernel's per-phase profile (``rotor-vib bench --profile``, ``solver/profile.py``).

The instrumented copy must step exactly as the shipped kernel does (its markers only read the
cycle counter) and charge the cycles to the phase that spends them.
"""

from pathlib import Path

import numpy as np
import pytest
from rotor_vib_node import jit
from rotor_vib_node.model.assembly import assemble
from rotor_vib_node.model.definition import load_rotor
from rotor_vib_node.model.faults import fault_cracks, parse_faults
from rotor_vib_node.solver import kernel_profile as profile
from rotor_vib_node.solver.newmark import Inputs
from rotor_vib_node.solver.simulation import Simulation
from rotor_vib_node.units import RAD_S_PER_RPM

pytestmark = pytest.mark.skipif(not jit.HAVE_NUMBA, reason='the profile needs numba')

PAPER = Path(__file__).resolve().parents[1] / 'config' / 'gas_generator.yaml'
CRACK = [{'type': 'crack', 'location': 'disk2', 'depth_ratio': 0.3}]


def test_the_phases_are_the_kernels_markers_in_order():
    names = profile.phases()
    assert len(names) == len(set(names)) >= 8
    for name in ('call set-up', 'predictor', 'forces', 'condensed solve', 'crack operator'):
        assert name in names
    assert names.index('predictor') < names.index('forces') < names.index('outputs')
    source, _ = profile.instrumented_source()
    assert '# phase:' not in source and source.count('_mark(prof, ') >= len(names)


def _simulation(faults=(), engine='reduced'):
    model = assemble(load_rotor(PAPER))
    w = 30000 * RAD_S_PER_RPM
    sim = Simulation(model, lambda t: Inputs(w), 5000.0, 2e-5, engine=engine,
                     fault_cracks=fault_cracks(list(faults), 'test', model))
    sim.faults = parse_faults(list(faults), 'test', sim.system)
    return sim


def _share(probe, sim, name, blocks=12, steps=250):
    """Return the phase's share of a step's cycles, from each phase's least count over blocks.

    The counter runs on while the process is preempted, which charges a busy machine's time to
    whatever phase was running: it only ever adds. Each phase's minimum over short blocks is what
    that phase costs undisturbed (every block would have to be preempted in that same phase to
    move it), so the shares do not depend on a free core.
    """
    per_block = []
    for _ in range(blocks):
        probe.reset()
        sim.run_steps(steps)
        per_block.append(probe.cycles)
    least = np.min(per_block, axis=0)
    return least[probe.names.index(name)] / least.sum()


def test_the_instrumented_kernel_steps_exactly_as_the_plain_one():
    plain, timed = _simulation(CRACK), _simulation(CRACK)
    plain.run_steps(1200)
    with profile.Instrumented() as probe:
        timed.run_steps(1200)
        assert probe.cycles.sum() > 0 and probe.kernel_wall_s > 0
    np.testing.assert_array_equal(timed.state.q, plain.state.q)
    np.testing.assert_array_equal(timed.state.a, plain.state.a)


def test_the_cycles_go_to_the_phase_that_spends_them():
    # a crack's Woodbury update is the 'crack operator' phase: a few per cent of the healthy
    # rotor's step (a branch), far more with the crack open half of each turn (shares from the
    # phases' least counts over blocks: _share)
    healthy, cracked = _simulation(), _simulation(CRACK)
    with profile.Instrumented() as probe:
        healthy.run_steps(500)
        cracked.run_steps(500)
        low = _share(probe, healthy, 'crack operator')
        high = _share(probe, cracked, 'crack operator')
        forces = _share(probe, healthy, 'forces')
    # measured: about 0.009 healthy, 0.08 cracked (the update made once a call where it can be)
    assert low < 0.025 and high > 0.04 and high > 4 * low
    assert forces > 0.08  # the support forces: a large part of every step


def test_the_modal_kernel_is_profiled_by_its_own_markers():
    names = profile.phases('modal')
    assert len(names) == len(set(names)) >= 8
    for name in ('free response', 'cracks', 'forces', 'condensed solve', 'outputs'):
        assert name in names
    source, _ = profile.instrumented_source('modal')
    assert '# phase:' not in source and 'cfg, prof):' in source
    plain, timed = _simulation(CRACK, 'modal'), _simulation(CRACK, 'modal')
    plain.run_steps(1200)
    with profile.Instrumented('modal') as probe:
        timed.run_steps(600)
        cracks = _share(probe, timed, 'cracks', blocks=4, steps=150)
        assert probe.cycles.sum() > 0
    np.testing.assert_array_equal(timed.state.q, plain.state.q)
    assert cracks > 0.02  # the breathing crack's condensation, half of each turn
