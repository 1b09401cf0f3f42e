"""The stepping kernel's own linear algebra against numpy.

The condensed Newton matrix ``I + ZP T`` (``T``: the support elements' tangent, ``-Q t Q^T``)
is factored directly or in its Woodbury form; both must solve what numpy solves, for elements
between two points and to ground, and the tangent product must be the one of the written-out
tangent (``kernel.support_forces_core``'s layout). The dense products column by column must
equal numpy's.
"""

import numpy as np
import pytest
from rotor_vib_node.solver import fastkernel as fk


def _written_out(ed, te, m):
    """Return the compact tangent as kernel.support_forces_core writes it (-t on (a, a), ...)."""
    T = np.zeros((m, m))
    for e in range(ed.shape[0]):
        a, b = ed[e, :2], ed[e, 2:]
        T[np.ix_(a, a)] -= te[e]
        if b[0] >= 0:
            T[np.ix_(b, b)] -= te[e]
            T[np.ix_(a, b)] += te[e]
            T[np.ix_(b, a)] += te[e]
    return T


# (element table, compact size): the paper's rotor on rigid casings (bearing journal-ring,
# damper ring-ground), on flexible casings (damper ring-casing), and with a rub to ground
LAYOUTS = [
    (np.array([[0, 1, 4, 5], [2, 3, 6, 7], [4, 5, -1, -1], [6, 7, -1, -1]]), 8),
    (np.array([[0, 1, 4, 5], [2, 3, 6, 7], [4, 5, 8, 9], [6, 7, 10, 11]]), 12),
    (np.array([[0, 1, 4, 5], [2, 3, 6, 7], [4, 5, 8, 9], [6, 7, 10, 11], [12, 13, -1, -1]]), 14),
    (np.array([[0, 1, 4, 5], [2, 3, 6, 7], [4, 5, -1, -1], [6, 7, -1, -1], [8, 9, -1, -1]]), 10),
]


@pytest.mark.parametrize('layout', range(len(LAYOUTS)))
def test_both_forms_of_the_newton_matrix_solve_what_numpy_solves(layout):
    ed, mN = LAYOUTS[layout]
    ne = ed.shape[0]
    rng = np.random.default_rng(layout)
    for trial in range(5):
        ZPn = rng.normal(size=(mN + 3, mN)) * 1e-9  # rows past mN: the cracks' (unused here)
        te = rng.normal(size=(ne, 2, 2)) * 1e8
        if trial == 0:
            te[0] = 0.0  # a bearing with no ball in contact
        S_ref = np.eye(mN) + ZPn[:mN] @ _written_out(ed, te, mN)
        rhs = rng.normal(size=mN)
        want = np.linalg.solve(S_ref, rhs)
        for woodbury in (False, True):
            U = np.empty((mN, 2 * ne))
            Mr = np.empty((2 * ne, 2 * ne))
            S = np.empty((mN, mN))
            piv = np.empty(max(mN, 2 * ne), dtype=np.int64)
            fk._factor_iteration(ZPn, ed, te, mN, woodbury, U, Mr, S, piv)
            corr = np.empty(mN)
            fk._solve_iteration(ed, te.copy(), mN, woodbury, U, Mr, S, piv, rhs, corr,
                                np.empty(2 * ne), np.empty(2 * ne))
            np.testing.assert_allclose(corr, want, rtol=1e-10, atol=1e-12 * np.abs(want).max())


@pytest.mark.parametrize('layout', range(len(LAYOUTS)))
def test_the_element_tangent_product_is_the_written_out_tangents(layout):
    ed, mN = LAYOUTS[layout]
    rng = np.random.default_rng(10 + layout)
    te = rng.normal(size=(ed.shape[0], 2, 2))
    dq = rng.normal(size=mN)
    f0 = rng.normal(size=mN + 2)
    f = f0.copy()
    fk._add_element_tangent(ed, te, dq, f)
    np.testing.assert_allclose(f[:mN], f0[:mN] + _written_out(ed, te, mN) @ dq, rtol=1e-13,
                               atol=1e-14)
    assert np.array_equal(f[mN:], f0[mN:])


def test_dense_products_column_by_column_equal_numpys():
    rng = np.random.default_rng(5)
    for n_out, n in ((26, 26), (30, 30), (7, 30)):
        A = rng.normal(size=(n_out, n))
        x = rng.normal(size=n)
        out = np.empty(n_out)
        fk._dense_matvec(fk._transposed(A), x, out, -1.0)
        np.testing.assert_allclose(out, -A @ x, rtol=1e-12, atol=1e-13)
    # and the sparse, dense or zero copy the kernel makes of an operator
    for density, kind in ((0.05, 'sparse'), (0.9, fk.DENSE), (0.0, fk.ZERO)):
        A = rng.normal(size=(20, 20)) * (rng.random((20, 20)) < density)
        AT, data, idx, ptr = fk._csr(A)
        assert ptr[0] == kind if kind != 'sparse' else ptr[0] == 0
        out = np.full(20, np.nan)
        fk._matvec(AT, data, idx, ptr, x[:20], out)
        np.testing.assert_allclose(out, A @ x[:20], rtol=1e-12, atol=1e-13)
