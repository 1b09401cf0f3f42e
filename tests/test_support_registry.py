"""The registry of support element kinds.

Every kind's compiled force against its documented reference, one dispatch branch per kind, the
kernel table, and the compiled-code cache keyed on the sources.
"""

import numpy as np
import pytest
from rotor_vib_node import jit
from rotor_vib_node.model.assembly import assemble
from rotor_vib_node.model.definition import Location, parse_rotor
from rotor_vib_node.model.supports import BY_KEY, GROUND, KINDS
from rotor_vib_node.solver import kernel
from rotor_vib_node.solver.system import RotorSystem
from rotors import small_nonlinear


def small_with_a_rub():
    """Return the small rotor with an active rub at its middle station (every kind of element)."""
    from rotor_vib_node.model.supports.rub import Rub, RubKind

    model = assemble(parse_rotor(small_nonlinear(), 'small'))
    node = model.resolve(Location(station='n2'))
    rub = Rub(1e-5, 1e7, 50.0, 0.3, (2e-6, -1e-6), 1.0)
    dofs = (model.node_dof(node, 0), model.node_dof(node, 1))
    return RotorSystem(model, fault_elements=[(RubKind(), rub, dofs)])


def test_every_kind_is_dispatched_and_its_kernel_matches_its_reference():
    system = small_with_a_rub()
    assert {e.kind.key for e in system.elements} == set(BY_KEY)  # the test rotor uses every kind
    kernel.check_dispatch()
    ek, ed, ep, ea, en = system.kernel_args[:5]
    trig = kernel.trig_table(en)
    eph = kernel.phase_table(en)
    ratios = system.angle_ratios()
    rng = np.random.default_rng(7)
    for _ in range(10):
        angles = rng.uniform(0, 6.3, len(ratios))
        psi, dpsi = rng.uniform(0, 6.3), rng.uniform(0, 0.1)
        kernel.element_trig(psi, dpsi, angles, ratios, ea, en, trig, eph)
        for i, e in enumerate(system.elements):
            d = rng.normal(size=2) * 2.5e-5
            d_dot = rng.normal(size=2) * 0.05
            out = kernel.element_force(ek[i], ep, trig, eph, i, d[0], d[1], d_dot[0], d_dot[1])
            phase = system.phase_row(e, angles, psi, dpsi)
            np.testing.assert_allclose(eph[i], phase, rtol=1e-15)
            F, t_pos = e.kind.reference_force(e.params, d, d_dot, phase, 0.0)
            _, t_vel = e.kind.reference_force(e.params, d, d_dot, phase, 1.0)
            np.testing.assert_allclose(out[:2], F, rtol=1e-12, atol=1e-12 * np.abs(F).max())
            K = np.array(out[2:6]).reshape(2, 2)
            C = np.array(out[6:]).reshape(2, 2)
            scale = max(np.abs(K).max(), 1.0)
            np.testing.assert_allclose(K, t_pos, rtol=1e-5, atol=1e-5 * scale)
            np.testing.assert_allclose(
                C, t_vel - t_pos, rtol=1e-5, atol=1e-5 * max(np.abs(C).max(), 1e-12)
            )


def test_the_kernel_table_follows_the_elements():
    system = small_with_a_rub()
    ek, ed, ep, ea, en = system.kernel_args[:5]
    pos = {int(d): i for i, d in enumerate(system.nl_dofs)}
    for i, e in enumerate(system.elements):
        assert ek[i] == e.kind.code and list(ed[i, :2]) == [pos[d] for d in e.a]
        assert (list(ed[i, 2:]) == [-1, -1]) == (e.b is None) == (e.kind.between[1] == GROUND)
        assert list(ep[i, : e.kind.n_columns]) == pytest.approx(e.kind.pack(e.params))
        n_angles = len(e.kind.angle_ratios(e.params))
        assert list(ea[i]) == ([e.angle_slot + k for k in range(n_angles)] + [-1] * (2 - n_angles))
        assert en[i] == (e.kind.rolling_elements(e.params) if n_angles else 0)


def test_a_kind_without_a_kernel_branch_is_refused():
    class Unknown(type(KINDS[0])):
        key = 'unknown'
        code = 99

    system = RotorSystem(assemble(parse_rotor(small_nonlinear(), 'small')))
    e = system.elements[0]
    bad = type(e)(Unknown(), e.params, e.support, e.a, e.b, e.angle_slot)
    with pytest.raises(RuntimeError, match='no branch'):
        kernel.pack([bad], system.nl_dofs)


def test_compiled_code_cache_is_keyed_on_every_compiled_source(tmp_path, monkeypatch):
    import shutil

    pkg = tmp_path / 'rotor_vib_node'
    shutil.copytree(jit._PACKAGE, pkg, ignore=shutil.ignore_patterns('__pycache__'))
    monkeypatch.setattr(jit, '_PACKAGE', pkg)
    before = jit.source_hash()
    assert before == jit.source_hash()
    sfd = pkg / 'model' / 'supports' / 'squeeze_film_damper.py'  # called from the stepping kernel
    sfd.write_text(sfd.read_text() + '\n# changed\n')
    assert jit.source_hash() != before
    other = pkg / 'cli.py'  # no compiled code
    changed = jit.source_hash()
    other.write_text(other.read_text() + '\n# changed\n')
    assert jit.source_hash() == changed
    assert (
        jit.cache_dir({'NUMBA_CACHE_DIR': str(tmp_path / 'nb')})
        == tmp_path / 'nb' / f'rotor_vib-{changed}'
    )
    assert (
        jit.cache_dir({'XDG_CACHE_HOME': str(tmp_path / 'xdg')})
        == tmp_path / 'xdg' / 'rotor_vib' / f'numba-{changed}'
    )


def test_no_writable_cache_directory_is_an_oserror_not_a_crash_at_import(tmp_path, monkeypatch):
    """cache_dir() raises when nothing is writable; jit.py then compiles without a cache."""
    blocked = tmp_path / 'file'
    blocked.write_text('')  # a file: no folder can be made below it
    monkeypatch.setattr(jit.tempfile, 'gettempdir', lambda: str(blocked))
    with pytest.raises(OSError, match='no writable numba cache directory'):
        jit.cache_dir({'NUMBA_CACHE_DIR': str(blocked)})
