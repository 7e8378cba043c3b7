"""The modal transient's compiled recurrence (solvers/modal_kernels.py).

References: a step-by-step NumPy evaluation of ``x_{t+1} = P x_t + G0 p_t + G1 p_{t+1}``
with ``p = Φᵀ f`` (dense, NumPy's own summation, no FMA: round-off only, 1e-13 of each mode's
largest value over 700 steps of a stable P; measured 5e-15), and the kernel advancing one
step per call (no two steps at a time: the same operations, tolerance 0, exact equality).
"""

import numpy as np
import pytest
import scipy.sparse as sp

from bridgedyn.solvers import modal_kernels as mk


def _problem(m, n=30, n_t=700, per_step=6, seed=0, run=1):
    """Coefficients of stable, lightly damped modes (a rotation by ω h, scaled by 0.999),
    mode shapes, and a load of ``per_step`` DOFs a step (0 at the steps t % 17 == 5), the
    same DOFs over runs of ``run`` steps (as a vehicle's between nodes)."""
    rng = np.random.default_rng(seed)
    wh = rng.uniform(0.01, 2.0, m)
    c, s = 0.999 * np.cos(wh), 0.999 * np.sin(wh)
    coef = np.vstack([c, s, -s, c, rng.standard_normal((4, m)) * 0.1,
                      rng.uniform(0.1, 1.0, m), rng.uniform(1.0, 10.0, m)])
    phi = rng.standard_normal((n, m))
    cols = []
    drawn = rng.choice(n, size=per_step, replace=False)
    for t in range(n_t):
        k = 0 if t % 17 == 5 else per_step
        if t % run == 0:
            drawn = rng.choice(n, size=per_step, replace=False)
        rows = drawn[:k]
        cols.append(sp.csc_matrix((rng.standard_normal(k), (rows, np.zeros(k, int))),
                                  shape=(n, 1)))
    F = sp.hstack(cols, format="csc")
    return coef, phi, F


def _csc(F):
    return F.indptr.astype(np.int64), F.indices.astype(np.int64), F.data.astype(float)


def _numpy_recurrence(coef, phi, F, q0, v0, n_t):
    """q of every step by NumPy, one step after the other (the kernel's equations)."""
    P = coef[:4].reshape(2, 2, -1)
    G0, G1 = coef[4:6], coef[6:8]
    p = np.asarray(F.T @ phi)                                   # (n_t, m): Φᵀ f
    x = np.vstack([q0, v0])
    Q = np.empty((n_t, coef.shape[1]))
    Q[0] = x[0]
    for t in range(1, n_t):
        x = np.einsum("abm,bm->am", P, x) + G0 * p[t - 1] + G1 * p[t]
        Q[t] = x[0]
    return Q, p


@pytest.mark.parametrize("m", [5, 256, 300, 613])
@pytest.mark.parametrize("per_step", [0, 3, 6, 9, 14])
@pytest.mark.parametrize("run", [1, 7])
def test_recurrence_is_the_numpy_recurrence(m, per_step, run):
    """Mode counts below, at and above a block (REC_BLOCK) and loads of fewer, as many and
    more DOFs a step than the loop gathers (FUSED_TERMS), new DOFs every step or the same
    over runs of steps (two steps at a time where q' and q'' are not kept), in chunks (state
    carried): q equals the NumPy evaluation to 1e-13 of each mode's largest |q| (measured
    5e-15), and q'' is ``p − 2ζω q' − ω² q`` of the same step (1e-13)."""
    coef, phi, F = _problem(m, per_step=per_step, seed=m + per_step, run=run)
    n_t = F.shape[1]
    rng = np.random.default_rng(1)
    q0, v0 = rng.standard_normal(m), rng.standard_normal(m)
    state = np.vstack([q0, v0, np.zeros(m)])
    Q, Qd, A = (np.empty((n_t, m)) for _ in range(3))
    none = np.zeros((0, m))
    for t0, t1 in ((0, 250), (250, 251), (251, n_t)):
        mk.modal_recurrence(coef, none, phi, *_csc(F), state, t0, Q[t0:t1], Qd[t0:t1],
                            A[t0:t1])
    ref, p = _numpy_recurrence(coef, phi, F, q0, v0, n_t)
    scale = np.abs(ref).max(axis=0) + 1e-300
    assert np.max(np.abs(Q - ref) / scale) <= 1e-13
    rates = p - coef[8] * Qd - coef[9] * Q
    assert np.max(np.abs(A - rates) / (np.abs(rates).max(axis=0) + 1e-300)) <= 1e-13
    np.testing.assert_array_equal(state[0], Q[-1])
    np.testing.assert_array_equal(state[1], Qd[-1])
    # Without q' and q'' kept, steps that load the same DOFs go two at a time: the same q.
    state = np.vstack([q0, v0, np.zeros(m)])
    Qp = np.empty((n_t, m))
    for t0, t1 in ((0, 250), (250, 251), (251, n_t)):
        mk.modal_recurrence(coef, none, phi, *_csc(F), state, t0, Qp[t0:t1], none, none)
    assert np.max(np.abs(Qp - ref) / scale) <= 1e-13


@pytest.mark.parametrize("m", [8, 300])
@pytest.mark.parametrize("per_step", [4, 6, 9])
def test_two_steps_at_a_time_are_two_single_steps_bit_for_bit(m, per_step):
    """Steps that load the same DOFs advance two at a time (their rows of phi read once):
    q and the final state equal those of the same run advanced one step per call (no
    pairs), exactly, with the load of 6 DOFs of the paper case's node load and others."""
    coef, phi, F = _problem(m, per_step=per_step, seed=5, run=9)
    n_t = F.shape[1]
    none = np.zeros((0, m))
    whole, single = np.zeros((3, m)), np.zeros((3, m))
    Q1, Q2 = np.empty((n_t, m)), np.empty((n_t, m))
    mk.modal_recurrence(coef, none, phi, *_csc(F), whole, 0, Q1, none, none)
    for t in range(n_t):
        mk.modal_recurrence(coef, none, phi, *_csc(F), single, t, Q2[t:t + 1], none, none)
    np.testing.assert_array_equal(Q1, Q2)
    np.testing.assert_array_equal(whole, single)
