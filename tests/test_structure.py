"""One meaning in one place.

The RotorStatus builder both the node and ``simulate`` use, one build per ``simulate``, one
definition of the unit factors, no long orchestration function.
"""

import ast
import re

from conftest import REPO
import numpy as np
import pytest
from rotor_vib_node.model.assembly import load_model
from rotor_vib_node.solver.newmark import Inputs
from rotor_vib_node.solver.simulation import Simulation
from rotor_vib_node.status import bearing_summary, StatusPeriod


@pytest.mark.parametrize('engine', ['reduced', 'reference'])
def test_status_period_summarises_exactly_its_period(engine):
    model = load_model(REPO / 'config' / 'gas_generator.yaml')
    sim = Simulation(
        model, lambda t: Inputs(2000.0 + 1000.0 * t, 1000.0), 10000.0, 2e-5, engine=engine
    )
    sim.run_steps(50)  # before the period: not counted
    seen = []
    advance = sim.engine.advance

    def spy(st, n, inputs):
        out = advance(st, n, inputs)
        seen.append(st.iterations_last)
        return out

    sim.engine.advance = spy
    period = StatusPeriod(sim, wall_s=100.0)
    it0, steps0, t0 = sim.iterations, sim.state.steps, sim.state.t
    batches = [sim.run_steps(100)[0] for _ in range(3)]
    for b in batches:
        period.add(b)
    s = period.close(sim, wall_s=102.0, counters={'late_steps': 4, 'solver_failures': 0})
    assert s.steps_total == sim.state.steps == steps0 + 300
    assert s.newton_iterations_max == max(seen) >= 1
    assert s.newton_iterations_mean == pytest.approx((sim.iterations - it0) / 300)
    assert s.real_time_factor == pytest.approx((sim.state.t - t0) / 2.0)
    assert s.simulated_time_s == sim.state.t and s.spool_speed_rad_s == sim.state.speed_rad_s
    assert (s.late_steps, s.dropped_steps, s.solver_failures) == (4, 0, 0)
    rms, amp, _ = bearing_summary(batches)
    np.testing.assert_array_equal(s.bearing_rms_m, rms)
    np.testing.assert_array_equal(s.once_per_rev_amplitude_m, amp)
    # the next period starts empty: no steps, no batches
    s2 = period.close(sim, wall_s=103.0)
    assert (
        s2.newton_iterations_max == 0
        and s2.newton_iterations_mean == 0.0
        and len(s2.bearing_rms_m) == 0
    )


def test_simulate_builds_one_simulation_and_reads_the_rotor_once(tmp_path, monkeypatch):
    from rotor_vib_node import cli, validation
    from rotor_vib_node.solver import simulation

    builds, reads = [], []
    init, read_text = simulation.Simulation.__init__, validation.read_text

    def counting_init(self, *args, **kwargs):
        builds.append(1)
        init(self, *args, **kwargs)

    def counting_read(path):
        reads.append(str(path))
        return read_text(path)

    monkeypatch.setattr(simulation.Simulation, '__init__', counting_init)
    monkeypatch.setattr(validation, 'read_text', counting_read)
    monkeypatch.setattr('rotor_vib_node.model.definition.read_text', counting_read)
    assert (
        cli.main(
            [
                'simulate',
                str(REPO / 'config' / 'scenarios' / 'smoke.yaml'),
                '--out',
                str(tmp_path / 'b'),
                '--duration',
                '0.01',
            ]
        )
        == 0
    )
    assert builds == [1]
    assert sum(r.endswith('gas_generator.yaml') for r in reads) == 1, reads


def test_unit_factors_are_defined_once():
    pattern = re.compile(r'pi\s*/\s*60|60(\.0)?\s*/\s*\(\s*2(\.0)?\s*\*\s*(math\.|np\.)?pi')
    hits = [
        str(p.relative_to(REPO))
        for p in sorted((REPO / 'rotor_vib_node').rglob('*.py'))
        if p.name != 'units.py' and pattern.search(p.read_text())
    ]
    assert hits == []


MAX_FUNCTION_LINES = 80  # issue 30: orchestration split into named parts


def _is_kernel(node) -> bool:
    """Return whether a function is compiled by numba (its inner loop is kept whole)."""
    return any('njit' in ast.unparse(d) for d in node.decorator_list)


def test_no_function_outside_the_compiled_kernels_is_over_80_lines():
    long = []
    for p in sorted((REPO / 'rotor_vib_node').rglob('*.py')):
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and not _is_kernel(node):
                n_lines = node.end_lineno - node.lineno + 1
                if n_lines > MAX_FUNCTION_LINES:
                    long.append(f'{p.relative_to(REPO)}:{node.lineno} {node.name} {n_lines}')
    assert long == []
