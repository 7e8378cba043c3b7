"""The vehicle's Newmark filter: its compiled recurrence and its kept work arrays."""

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


def test_kept_work_arrays_leave_runs_independent():
    """A run of the filter gives the same arrays whether it is the first or follows others
    of the same or another length (its work arrays are kept between runs), and the arrays
    it returns are not overwritten by the next run (tolerance 0)."""
    from bridgedyn.vehicle import library

    M, C, K = library.get("3C").matrices()
    rng = np.random.default_rng(3)
    n = M.shape[0]
    f1, f2 = rng.standard_normal((n, 500)), rng.standard_normal((n, 500))
    u0 = np.linalg.solve(K, f1[:, 0])
    fresh = NewmarkFilter(M, C, K, 2e-3).run(f1, u0)
    nf = NewmarkFilter(M, C, K, 2e-3)
    first = nf.run(f1, u0)
    kept = [x.copy() for x in first]
    nf.run(f2, u0)
    nf.run(f2[:, :300], u0)
    again = nf.run(f1, u0)
    for a, b, c, d in zip(fresh, first, kept, again, strict=True):
        assert np.array_equal(a, b) and np.array_equal(b, c) and np.array_equal(a, d)
