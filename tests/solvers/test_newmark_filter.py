"""The vehicle's Newmark filter: its compiled recurrence and its in-place sums."""

import numpy as np

from bridgedyn.solvers.newmark_filter import NewmarkFilter, _recurrence


def test_recurrence_equals_row_by_row_sums():
    """The recurrence (rows innermost, on vector registers) gives the bits of the plain
    loop it replaced: each ``w_ik + A_i0 z_0 + A_i1 z_1 + ...`` summed left to right
    (reference: that loop in Python floats, tolerance 0)."""
    rng = np.random.default_rng(7)
    m, n_t = 18, 40
    A = 0.3 * rng.standard_normal((m, m))
    w = rng.standard_normal((m, n_t - 1))
    z0 = rng.standard_normal(m)
    ref = np.empty((m, n_t))
    ref[:, 0] = z = z0.copy()
    for k in range(n_t - 1):
        nxt = np.empty(m)
        for i in range(m):
            acc = float(w[i, k])
            for j in range(m):
                acc += float(A[i, j]) * float(z[j])
            nxt[i] = acc
        ref[:, k + 1] = z = nxt
    assert np.array_equal(_recurrence(A, w, z0), ref)


def test_run_is_the_plain_expressions():
    """The run's in-place sums give the numbers of the plain expressions
    ``w = B0 f_k + B1 f_k+1`` and ``a = M⁻¹ (f − C v − K u)`` (tolerance 0), and a run
    does not change the arrays an earlier run returned."""
    from bridgedyn.vehicle import library

    M, C, K = library.get("3C").matrices()
    rng = np.random.default_rng(3)
    n = M.shape[0]
    f1, f2 = rng.standard_normal((n, 500)), rng.standard_normal((n, 500))
    u0 = np.linalg.solve(K, f1[:, 0])
    nf = NewmarkFilter(M, C, K, 2e-3)
    u, v, a = nf.run(f1, u0)
    kept = [x.copy() for x in (u, v, a)]
    w = nf.B0 @ f1[:, :-1] + nf.B1 @ f1[:, 1:]
    Z = _recurrence(nf.A, w, np.concatenate([u0, np.zeros(n)]))
    assert np.array_equal(u, Z[:n]) and np.array_equal(v, Z[n:])
    assert np.array_equal(a, nf._Minv @ (f1 - nf.C @ Z[n:] - nf.K @ Z[:n]))
    nf.run(f2, u0)
    assert all(np.array_equal(x, y) for x, y in zip((u, v, a), kept, strict=True))
