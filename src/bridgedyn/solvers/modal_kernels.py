"""Compiled per-step loops of the modal transient (numba): recurrence, lag, read-outs.

Plain float64 / int64 arrays in, no Python objects. Time-major layout: row i of a
chunk is step ``t0 + i``, columns are modes (or loaded DOFs), so the per-step work is a
contiguous loop over modes that the compiler vectorises.

* :func:`modal_recurrence` — ``x_{t+1} = P x_t + G0 p_t + G1 p_{t+1}`` per mode
  (x = (q, q')), and ``q'' = p − 2ζω q' − ω² q`` at each step, the modal load
  ``p(t) = Φᵀ f(t)`` from the few loaded DOFs of each step (rows of Φ gathered from a
  CSC load);
* :func:`second_difference` — the central second difference of q over a chunk (the
  accelerations as direct Newmark records them);
* :func:`lag_blocks` — the first-order lag ``z_t = E z_{t−1} + b0 f_t + b1 f_{t−1}`` of the
  static correction on the loaded DOFs (exact decay of the DOFs no longer loaded,
  folded into one output vector per block);
* :func:`readouts` — step read-outs ``W_tᵀ (Φ_D[rows_t] q_t + R[rows_t, S_t] f_t)``.

``cache=True`` writes the compiled code beside this file (``__pycache__``): the first call
of a fresh install compiles (a few seconds), later processes load it.

Units: those of the caller (t, kN, m, s).
"""

from __future__ import annotations

import numba as nb
import numpy as np

#: Re-association and contraction only (no NaN / inf assumptions: NaN outputs must stay NaN).
FAST = {"reassoc", "contract"}


#: Modes (or steps) a thread's block starts on a multiple of: 8 float64 = one 64-byte cache
#: line, so that two threads never write the same line of a row (mode blocks).
ALIGN = 8


@nb.njit(cache=True)
def thread_blocks(n, n_threads, align):
    """Bounds (n_blocks + 1,) of at most ``n_threads`` blocks of ``0 .. n``, as equal as the
    alignment allows, each starting on a multiple of ``align`` (one block when n is small)."""
    per = -(-n // max(n_threads, 1))
    per = max(-(-per // align) * align, align)
    n_b = max(-(-n // per), 1)
    bounds = np.empty(n_b + 1, dtype=np.int64)
    for b in range(n_b):
        bounds[b] = b * per
    bounds[n_b] = n
    return bounds


#: Contraction only (a * b + c as one FMA): the recurrence has no reduction to reorder, and
#: without re-association each mode's expression compiles to the same operations whatever
#: the loops around it (the same bits as the fastmath build of the same source, checked).
CONTRACT = {"contract"}

#: Modes the recurrence advances together over a run of steps: their coefficients, states
#: and pieces of the loaded rows of phi (~20 rows of 2 KB) stay in L1 (48 KB) from step to
#: step. A multiple of :data:`ALIGN`.
REC_BLOCK = 256

#: Loaded DOFs a step whose load is gathered in the loop that advances the modes (in
#: registers): a step with fewer adds zero loads, one with more adds the others first, in
#: order, into a row of its own. Six: a node load (one node's six DOFs).
FUSED_TERMS = 6


# Rows of a block's work array (flat, rows of REC_BLOCK: one base address and constant
# offsets for all of them, in a loop that has few registers to spare): the ten rows of coef,
# then q, q', p (state), the load being gathered.
_Q, _QD, _PP, _PI, _WS_ROWS = 10, 11, 12, 13, 14


@nb.njit(cache=True, fastmath=CONTRACT, inline="always")
def _next(j, q, qd, pp, x, ws):
    """Mode j's (q, q') one step on from (q, q', p) with the next load x:
    ``x_{t+1} = P x_t + G0 p_t + G1 p_{t+1}`` (ws: the block's work array)."""
    b = REC_BLOCK
    qn = ws[j] * q + ws[b + j] * qd + ws[4 * b + j] * pp + ws[6 * b + j] * x
    vn = ws[2 * b + j] * q + ws[3 * b + j] * qd + ws[5 * b + j] * pp + ws[7 * b + j] * x
    return qn, vn


@nb.njit(cache=True, fastmath=CONTRACT, inline="always")
def _advance(j, x, ws, Qi):
    """Mode j one step on with the load x, its state in ws updated, q into Qi."""
    b = REC_BLOCK
    qn, vn = _next(j, ws[_Q * b + j], ws[_QD * b + j], ws[_PP * b + j], x, ws)
    ws[_Q * b + j] = qn
    ws[_QD * b + j] = vn
    ws[_PP * b + j] = x
    Qi[j] = qn


@nb.njit(cache=True, fastmath=CONTRACT, inline="always")
def _advance2(j, x1, x2, ws, Q1, Q2):
    """Mode j two steps on with the loads x1, x2 (each step's operations as in
    :func:`_advance`; the coefficients and state loaded once), q into Q1 and Q2."""
    b = REC_BLOCK
    q1, v1 = _next(j, ws[_Q * b + j], ws[_QD * b + j], ws[_PP * b + j], x1, ws)
    q2, v2 = _next(j, q1, v1, x1, x2, ws)
    ws[_Q * b + j] = q2
    ws[_QD * b + j] = v2
    ws[_PP * b + j] = x2
    Q1[j] = q1
    Q2[j] = q2


@nb.njit(cache=True, fastmath=CONTRACT, inline="always")
def _terms(j, x, f0, r0, f1, r1, f2, r2, f3, r3, f4, r4, f5, r5):
    """``x + f0 r0[j] + … + f5 r5[j]``, one term after the other (as pi += f row)."""
    x += f0 * r0[j]
    x += f1 * r1[j]
    x += f2 * r2[j]
    x += f3 * r3[j]
    x += f4 * r4[j]
    x += f5 * r5[j]
    return x


@nb.njit(cache=True)
def _same_rows(indptr, indices, t):
    """Whether steps t and t + 1 load the same DOFs, in the same order, FUSED_TERMS at most
    (their modal loads then come from the same rows of phi, read once for both)."""
    lo, hi, lo2 = indptr[t], indptr[t + 1], indptr[t + 1]
    if hi - lo > FUSED_TERMS or indptr[t + 2] - lo2 != hi - lo:
        return False
    same = True
    for a in range(hi - lo):
        same = same and indices[lo + a] == indices[lo2 + a]
    return same


@nb.njit(cache=True)
def _padded_terms(indptr, indices, data, t, split, rk, fk):
    """Rows (rk) and loads (fk) of the last FUSED_TERMS terms of step t's modal load (from
    ``split``); past the step's last, zero loads on its last row (adding ±0 to a sum that
    is never −0, as it starts from +0: the same bits; phi finite)."""
    lo, hi = indptr[t], indptr[t + 1]
    for a in range(FUSED_TERMS):
        k = min(split + a, hi - 1)
        rk[a] = indices[k] if k >= lo else 0
        fk[a] = data[k] if split + a < hi else 0.0


@nb.njit(cache=True, fastmath=CONTRACT)
def _recurrence_block(j0, j1, coef, p, phi, indptr, indices, data, state, t0, Q, Qd, Qdd):
    """:func:`modal_recurrence` of the modes ``j0 .. j1 − 1`` (one block, at most
    :data:`REC_BLOCK`), steps inside: two at a time where they load the same DOFs."""
    m = j1 - j0
    b = REC_BLOCK
    if m > b:                         # the work array's rows hold REC_BLOCK modes
        raise ValueError("a block of the recurrence has more than REC_BLOCK modes")
    ws = np.zeros(_WS_ROWS * b)
    for r in range(10):
        ws[r * b:r * b + m] = coef[r, j0:j1]
    for r in range(3):
        ws[(_Q + r) * b:(_Q + r) * b + m] = state[r, j0:j1]
    q, qd, pp = ws[_Q * b:_Q * b + m], ws[_QD * b:_QD * b + m], ws[_PP * b:_PP * b + m]
    pi = ws[_PI * b:_PI * b + m]      # zero but while a step's load is gathered into it
    given = p.shape[0] > 0
    keep_v = Qd.shape[0] > 0
    keep_a = Qdd.shape[0] > 0
    rk = np.zeros(FUSED_TERMS, dtype=np.int64)
    fk = np.zeros(FUSED_TERMS)
    fk2 = np.zeros(FUSED_TERMS)
    c = Q.shape[0]
    i = 0
    while i < c:
        t = t0 + i
        Qi = Q[i, j0:j1]
        pair = not (given or keep_a or keep_v) and t > 0 and i + 1 < c and \
            _same_rows(indptr, indices, t)
        if pair:
            _padded_terms(indptr, indices, data, t, indptr[t], rk, fk)
            _padded_terms(indptr, indices, data, t + 1, indptr[t + 1], rk, fk2)
            # Views taken whatever the condition (an array chosen by one costs reference
            # counting at every step), indexed with j from 0 (no wraparound: unit stride).
            r0, r1, r2 = phi[rk[0], j0:j1], phi[rk[1], j0:j1], phi[rk[2], j0:j1]
            r3, r4, r5 = phi[rk[3], j0:j1], phi[rk[4], j0:j1], phi[rk[5], j0:j1]
            f0, f1, f2, f3, f4, f5 = fk[0], fk[1], fk[2], fk[3], fk[4], fk[5]
            g0, g1, g2, g3, g4, g5 = fk2[0], fk2[1], fk2[2], fk2[3], fk2[4], fk2[5]
            Q2 = Q[i + 1, j0:j1]
            for j in range(m):
                x1 = _terms(j, 0.0, f0, r0, f1, r1, f2, r2, f3, r3, f4, r4, f5, r5)
                x2 = _terms(j, 0.0, g0, r0, g1, r1, g2, r2, g3, r3, g4, r4, g5, r5)
                _advance2(j, x1, x2, ws, Qi, Q2)
            i += 2
            continue
        # The modal load's terms in the order of the loaded DOFs: those before ``split``
        # into pi, the others (FUSED_TERMS at most) added in the loop that advances the modes.
        lo, hi = (0, 0) if given else (indptr[t], indptr[t + 1])
        split = hi if t == 0 else max(lo, hi - FUSED_TERMS)
        if given:
            pi[:] = p[i, j0:j1]
        for k in range(lo, split):
            f = data[k]
            row = phi[indices[k], j0:j1]
            for j in range(m):
                pi[j] += f * row[j]
        if t == 0:                    # the initial state: no step, its load kept
            Qi[:] = q
            pp[:] = pi
        elif given:
            for j in range(m):
                _advance(j, pi[j], ws, Qi)
        else:
            _padded_terms(indptr, indices, data, t, split, rk, fk)
            r0, r1, r2 = phi[rk[0], j0:j1], phi[rk[1], j0:j1], phi[rk[2], j0:j1]
            r3, r4, r5 = phi[rk[3], j0:j1], phi[rk[4], j0:j1], phi[rk[5], j0:j1]
            f0, f1, f2, f3, f4, f5 = fk[0], fk[1], fk[2], fk[3], fk[4], fk[5]
            # pi holds the first terms (+0 where there are none: the pair's start).
            for j in range(m):
                _advance(j, _terms(j, pi[j], f0, r0, f1, r1, f2, r2, f3, r3, f4, r4, f5, r5),
                         ws, Qi)
        if given or split > lo:
            pi[:] = 0.0
        if keep_a:
            Ai = Qdd[i, j0:j1]
            for j in range(m):
                Ai[j] = pp[j] - ws[8 * b + j] * qd[j] - ws[9 * b + j] * q[j]
        if keep_v:
            Qd[i, j0:j1] = qd
        i += 1
    for r in range(3):
        state[r, j0:j1] = ws[(_Q + r) * b:(_Q + r) * b + m]


@nb.njit(cache=True)
def _recurrence_modes(j0, j1, coef, p, phi, indptr, indices, data, state, t0, Q, Qd, Qdd):
    """:func:`modal_recurrence` of the modes ``j0 .. j1 − 1`` alone (the others untouched),
    in blocks of :data:`REC_BLOCK` modes (each mode's operations as on its own)."""
    for b in range(j0, j1, REC_BLOCK):
        _recurrence_block(b, min(b + REC_BLOCK, j1), coef, p, phi, indptr, indices, data,
                          state, t0, Q, Qd, Qdd)


@nb.njit(cache=True, fastmath=FAST)
def modal_recurrence(coef, p, phi, indptr, indices, data, state, t0, Q, Qd, Qdd):
    """Advance every mode over the chunk of steps ``t0 .. t0 + c − 1`` (c = Q.shape[0]).

    coef (10, m): P00, P01, P10, P11, G0q, G0v, G1q, G1v, 2ζω, ω². The modal load of the
    steps: p (c, m), or, with p of shape (0, m), ``Σ_k f_k(t) φ_k`` from the CSC columns of
    F (indptr, indices, data) and the mode shapes phi (n, m). state (3, m): q, q', p at step
    t0 − 1 (at t0 = 0: q0, q'0, unused), updated in place. Q, Qd, Qdd (c, m): q, q', q''
    at the steps (Qd or Qdd of shape (0, m): not kept).
    """
    _recurrence_modes(0, coef.shape[1], coef, p, phi, indptr, indices, data, state, t0, Q, Qd,
                      Qdd)


@nb.njit(cache=True, fastmath=FAST, parallel=True)
def modal_recurrence_parallel(coef, p, phi, indptr, indices, data, state, t0, Q, Qd, Qdd,
                              n_threads):
    """:func:`modal_recurrence` on ``n_threads`` of numba's threads (numba's current number,
    ``numba.get_num_threads()``, passed in: the function is then cacheable), one block of
    modes each (the modes are independent: the same numbers as one thread, bit for bit)."""
    bounds = thread_blocks(coef.shape[1], n_threads, ALIGN)
    for b in nb.prange(bounds.size - 1):
        _recurrence_modes(bounds[b], bounds[b + 1], coef, p, phi, indptr, indices, data, state,
                          t0, Q, Qd, Qdd)


@nb.njit(cache=True)
def _second_difference_steps(i0, i1, Q, before, n_c, h2, R):
    m = Q.shape[1]
    for i in range(i0, min(i1, n_c)):
        prev = before if i == 0 else Q[i - 1]
        for j in range(m):
            R[i, j] = (Q[i + 1, j] - 2.0 * Q[i, j] + prev[j]) / h2


@nb.njit(cache=True)
def _last_difference(Q, before, rows, h2, R):
    """The run's last step: the backward difference."""
    i = rows - 1
    prev = before if i < 2 else Q[i - 2]
    for j in range(Q.shape[1]):
        R[i, j] = (Q[i, j] - 2.0 * Q[i - 1, j] + prev[j]) / h2


@nb.njit(cache=True)
def second_difference(Q, before, t_start, rows, n_t, h2, R):
    """``R[i] = (q_{t+1} − 2 q_t + q_{t−1}) / h²`` at the steps ``t = t_start + i``,
    i < rows, from Q (c, m) (q at the steps ``t_start ..``, one more than ``rows`` where the
    run goes on) and ``before`` (m,) (q at t_start − 1; at the start, q_0: the run starts
    from rest); the run's last step (n_t − 1) takes the backward difference. The operations
    in the order of the vectorised expression (no fastmath: the same bits)."""
    if n_t < 2:
        R[:rows] = 0.0
        return
    n_c = min(rows, n_t - 1 - t_start)               # steps with a next one
    _second_difference_steps(0, n_c, Q, before, n_c, h2, R)
    if n_c < rows:
        _last_difference(Q, before, rows, h2, R)


@nb.njit(cache=True, parallel=True)
def second_difference_parallel(Q, before, t_start, rows, n_t, h2, R, n_threads):
    """:func:`second_difference` on ``n_threads`` threads, one block of steps each (the steps
    are independent: bit for bit)."""
    if n_t < 2:
        R[:rows] = 0.0
        return
    n_c = min(rows, n_t - 1 - t_start)
    bounds = thread_blocks(n_c, n_threads, 1)
    for b in nb.prange(bounds.size - 1):
        _second_difference_steps(bounds[b], bounds[b + 1], Q, before, n_c, h2, R)
    if n_c < rows:
        _last_difference(Q, before, rows, h2, R)


@nb.njit(cache=True)
def live_sets(indptr, spos, ends, n_s):
    """Loaded DOFs (positions in S) of each block ``[ends[b], ends[b+1]]`` and of the step
    before it: (live_ptr (n_b + 1), live (…)) — the DOFs whose lag must be stepped there."""
    n_b = ends.size - 1
    mark = np.full(n_s, -1)
    ptr = np.zeros(n_b + 1, dtype=np.int64)
    out = np.empty(indptr[-1] * 2 + n_b, dtype=np.int64)
    n = 0
    for b in range(n_b):
        lo = max(ends[b] - 1, 0)
        for k in range(indptr[lo], indptr[ends[b + 1] + 1]):
            s = spos[k]
            if mark[s] != b:
                mark[s] = b
                if n == out.size:
                    out = np.concatenate((out, np.empty(out.size, dtype=np.int64)))
                out[n] = s
                n += 1
        ptr[b + 1] = n
        out[ptr[b]:n].sort()
    return ptr, out[:n].copy()


@nb.njit(cache=True)
def lag_blocks(indptr, spos, vals, ends, live_ptr, live, E, b0, b1, BT, z_ptr, Z, tail):
    """The lag of every loaded DOF, block by block.

    For block b (steps ``ends[b] .. ends[b+1]``): ``Z`` (flat, from ``z_ptr[b]``, shape
    (n + 1, n_live)) holds z of its live DOFs at each of its steps; ``tail[b]`` (n_out) is
    ``Σ BT[k] z_k(ends[b])`` over the other DOFs, which only decay (z_k(t) = E^τ z_k(t0)).
    z starts in steady state (z_0 = f_0) as the filter of the static correction does.
    """
    n_s, n_out = BT.shape
    n_b = ends.size - 1
    z_at = np.zeros(n_s)
    z_step = np.full(n_s, -1)
    slot = np.full(n_s, -1)
    prev_slot = np.full(n_s, -1)
    run_tail = np.zeros(n_out)
    prev_t0 = 0
    prev_lo, prev_hi, prev_z, prev_n = 0, 0, 0, 0
    for b in range(n_b):
        t0, t1 = ends[b], ends[b + 1]
        n = t1 - t0
        lo, hi = live_ptr[b], live_ptr[b + 1]
        nl = hi - lo
        for i in range(lo, hi):
            slot[live[i]] = i - lo
        if b > 0:
            decay = E ** (t0 - prev_t0)
            for r in range(n_out):
                run_tail[r] *= decay
            for i in range(prev_lo, prev_hi):     # leaving: fold their value at t0 in
                k = live[i]
                if slot[k] < 0:
                    zk = Z[prev_z + prev_n * (prev_hi - prev_lo) + (i - prev_lo)]
                    if zk != 0.0:
                        for r in range(n_out):
                            run_tail[r] += BT[k, r] * zk
            for i in range(lo, hi):               # entering: take their decayed value out
                k = live[i]
                if prev_slot[k] < 0 and z_step[k] >= 0:
                    zk = z_at[k] * E ** (t0 - z_step[k])
                    if zk != 0.0:
                        for r in range(n_out):
                            run_tail[r] -= BT[k, r] * zk
        for r in range(n_out):
            tail[b, r] = run_tail[r]
        # The loads of the live DOFs at steps t0 - 1 .. t1 (row 0: t0 - 1).
        x = np.zeros((n + 2, nl))
        for t in range(max(t0 - 1, 0), t1 + 1):
            for k in range(indptr[t], indptr[t + 1]):
                x[t - t0 + 1, slot[spos[k]]] += vals[k]
        base = z_ptr[b]
        for i in range(nl):
            k = live[lo + i]
            z = 0.0
            if t0 > 0 and z_step[k] >= 0:
                z = z_at[k] * E ** (t0 - 1 - z_step[k])
            for t in range(t0, t1 + 1):
                xi = x[t - t0 + 1, i]
                z = xi if t == 0 else E * z + b0 * xi + b1 * x[t - t0, i]
                Z[base + (t - t0) * nl + i] = z
            if n > 0:
                z_at[k] = Z[base + (n - 1) * nl + i]
                z_step[k] = t1 - 1
            else:
                z_at[k] = Z[base + i]
                z_step[k] = t0
        for i in range(prev_lo, prev_hi):
            prev_slot[live[i]] = -1
        for i in range(lo, hi):
            prev_slot[live[i]] = slot[live[i]]
            slot[live[i]] = -1
        prev_t0, prev_lo, prev_hi, prev_z, prev_n = t0, lo, hi, base, n


@nb.njit(cache=True, fastmath=FAST)
def _readout_steps(i0, i1, Q, t0, phi_D, pos, weights, R, indptr, spos, vals, out):
    m = Q.shape[1]
    k_rows = pos.shape[1]
    nq = weights.shape[2]
    correct = R.shape[0] > 0
    u = np.empty(k_rows)
    for i in range(i0, i1):
        t = t0 + i
        qi = Q[i]
        for a in range(k_rows):
            row = pos[t, a]
            ph = phi_D[row]
            s = 0.0
            for j in range(m):
                s += ph[j] * qi[j]
            if correct:
                for k in range(indptr[t], indptr[t + 1]):
                    s += R[row, spos[k]] * vals[k]
            u[a] = s
        for qq in range(nq):
            s = 0.0
            for a in range(k_rows):
                s += weights[t, a, qq] * u[a]
            out[qq, t] = s


@nb.njit(cache=True, fastmath=FAST)
def readouts(Q, t0, phi_D, pos, weights, R, indptr, spos, vals, out):
    """Step read-outs of the chunk Q (c, m) of steps t0 ..: ``out[:, t] = W_tᵀ u_t`` with
    ``u_t = Φ_D[pos_t] q_t + R[pos_t, S_t] f_t`` over the loads of step t (CSC ``indptr``,
    their positions ``spos`` in S and values; R of shape (0, 0): no correction)."""
    _readout_steps(0, Q.shape[0], Q, t0, phi_D, pos, weights, R, indptr, spos, vals, out)


@nb.njit(cache=True, fastmath=FAST, parallel=True)
def readouts_parallel(Q, t0, phi_D, pos, weights, R, indptr, spos, vals, out, n_threads):
    """:func:`readouts` on ``n_threads`` threads, one block of steps each (the steps are
    independent: bit for bit)."""
    bounds = thread_blocks(Q.shape[0], n_threads, ALIGN)
    for b in nb.prange(bounds.size - 1):
        _readout_steps(bounds[b], bounds[b + 1], Q, t0, phi_D, pos, weights, R, indptr, spos,
                       vals, out)


@nb.njit(cache=True, fastmath=FAST)
def lag_level1(b_first, b_stop, ends, live_ptr, live, z_ptr, Z, E, tail, BT, absBT, E1, D1):
    """Add the lagged loads of blocks b_first .. b_stop − 1 to every output's value at each
    block's first step ``E1[b]`` (and at the last step of the run, ``E1[n_b]``) and to the
    block's chord bound ``D1[b]`` (the chord residual of each live lag and of the decay E^τ
    of the others)."""
    for b in range(b_first, b_stop):
        _lag_level1(b, ends, live_ptr, live, z_ptr, Z, E, tail, BT, absBT,
                    b == ends.size - 2, E1, D1)


@nb.njit(cache=True, fastmath=FAST, parallel=True)
def lag_level1_parallel(b_first, b_stop, ends, live_ptr, live, z_ptr, Z, E, tail, BT, absBT,
                        E1, D1):
    """:func:`lag_level1` on numba's threads, the blocks shared among them (each writes its
    own rows of E1 and D1: bit for bit)."""
    for b in nb.prange(b_first, b_stop):
        _lag_level1(b, ends, live_ptr, live, z_ptr, Z, E, tail, BT, absBT,
                    b == ends.size - 2, E1, D1)


@nb.njit(cache=True, fastmath=FAST)
def _lag_level1(b, ends, live_ptr, live, z_ptr, Z, E, tail, BT, absBT, last, E1, D1):
    t0, t1 = ends[b], ends[b + 1]
    n = t1 - t0
    lo, hi = live_ptr[b], live_ptr[b + 1]
    nl = hi - lo
    base = z_ptr[b]
    n_out = BT.shape[1]
    for i in range(nl):
        k = live[lo + i]
        za, zb = Z[base + i], Z[base + n * nl + i]
        rho = 0.0
        for t in range(1, n):
            d = abs(Z[base + t * nl + i] - (za + (t / n) * (zb - za)))
            if d > rho:
                rho = d
        for r in range(n_out):
            E1[b, r] += za * BT[k, r]
            D1[b, r] += rho * absBT[k, r]
        if last:
            for r in range(n_out):
                E1[b + 1, r] += zb * BT[k, r]
    en = E ** n
    rho = 0.0
    for t in range(1, n):
        d = abs(E ** t - (1.0 + (t / n) * (en - 1.0)))
        if d > rho:
            rho = d
    for r in range(n_out):
        E1[b, r] += tail[b, r]
        D1[b, r] += rho * abs(tail[b, r])
        if last:
            E1[b + 1, r] += en * tail[b, r]


@nb.njit(cache=True, fastmath=FAST)
def lag_outputs(BT, indptr, spos, vals, E, b0, b1, state, t0, Y):
    """Add the lagged static correction of a few output rows over the chunk of steps
    ``t0 ..`` to Y (c, rows), time-major: ``w_t = B[:, S_t] f_t`` (BT = Bᵀ, (n_S, rows)),
    ``y_t = E y_{t−1} + b0 w_t + b1 w_{t−1}`` (``y_0 = w_0``: steady state); state (2, rows)
    = y, w of step t0 − 1, updated."""
    nr = BT.shape[1]
    w = np.empty(nr)
    y_prev = state[0].copy()
    w_prev = state[1].copy()
    for i in range(Y.shape[0]):
        t = t0 + i
        w[:] = 0.0
        for k in range(indptr[t], indptr[t + 1]):
            col = spos[k]
            f = vals[k]
            for r in range(nr):
                w[r] += BT[col, r] * f
        Yi = Y[i]
        for r in range(nr):
            y = w[r] if t == 0 else E * y_prev[r] + b0 * w[r] + b1 * w_prev[r]
            y_prev[r] = y
            w_prev[r] = w[r]
            Yi[r] += y
    state[0, :] = y_prev
    state[1, :] = w_prev
