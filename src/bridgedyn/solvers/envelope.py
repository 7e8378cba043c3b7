"""Exact envelopes of linear outputs of a state history without evaluating every step.

The outputs are ``y_r(t) = c_r · x(t)`` for a state history x (steps × columns; for the
modal transient x = (q, the lagged loads, a decay) and c_r a row of the output maps).
Their discrete maximum and minimum over the steps, the first step of each and a
companion's value there are found by branch and bound on blocks of steps:

* over a block ``[a, b]`` the state departs from its chord ``x(a) + (t − a)/(b − a)
  (x(b) − x(a))`` by at most ``ρ_j`` per column (the chord residual), so
  ``y_r(t) ≤ max(y_r(a), y_r(b)) + |c_r| · ρ`` there (``y_r`` along the chord is linear);
* the block end points are evaluated for every output (one dense product), which gives a
  lower bound of each maximum; only the blocks whose bound reaches it are refined, each
  into sub-blocks with their own residuals (block lengths per level, each dividing the one before:
  :data:`bridgedyn.solvers.modal_transient.OUTPUT_LEVELS`, ``RATE_LEVELS``), depth first, the most
  promising first, down to the single steps.

A block is discarded only if its bound is strictly below a value that is attained, or
equal to it and the block starts after the first step known to attain it (it can at best
tie later, and a tie goes to the first step), so the result is the discrete extreme itself
(ties: the first step), as a full evaluation gives, to the round-off of the dot products
(the bound is widened by :data:`TOLERANCE` times the output's scale to cover it).

On several threads (:func:`bridgedyn.threads.kernel_threads` of the caller: numba's count,
1 in a process forked after numba's threads started; one thread runs the serial kernels)
:func:`refine_chunk` shares a chunk's (row, sense) pairs out by row, contiguous
runs of rows of about equal pair counts (:func:`row_split`), and each thread walks the
chunk's blocks in time order for its rows only: a pair meets the same blocks, thresholds
and best values as on one thread, so every envelope, step and companion is the same to the
last bit. What the pairs of a block share (its state with the lag columns, its sub-blocks'
chord residuals) each thread builds for its own rows: built once per chunk before, in a
parallel region of its own, it was 2-5 % faster on the paper's bridge with every mode (the
residuals both threads need: 0.03-0.05 s CPU of a 0.46 s refinement) and 5 % slower with the
modal path's 60 modes and lag columns (measured piece by piece on one thread, 15 Dec 2026,
the machine shared), for a second wait on the other thread every chunk.
:func:`chord_residuals` shares the blocks out, each thread with its own largest values,
merged after (a maximum is exact). Chunks with less work than
:data:`PARALLEL_MIN_PAIR_COLUMNS` / :data:`PARALLEL_MIN_ELEMENTS` stay on the caller.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from bridgedyn.solvers.modal_kernels import FAST
from bridgedyn.threads import kernel_threads

#: Most sub-blocks of one block (the size of :func:`refine_block`'s child buffers): each
#: level's block length over the next one's.
MAX_CHILDREN = 64

#: Least work for the threads (below it a chunk stays on the calling thread: a parallel
#: region costs ~2-5 µs idle, a scheduler's time slice when the cores are busy): pairs ×
#: state columns for :func:`refine_chunk` (~1.6 ns each on one thread, the paper's bridge,
#: every mode: 2¹⁶ is ~0.1 ms), rows × columns for :func:`chord_residuals` (~0.7 ns each).
PARALLEL_MIN_PAIR_COLUMNS = 2 ** 16
PARALLEL_MIN_ELEMENTS = 2 ** 17

#: Relative widening of every bound (of the output's scale |c_r| · max|x|): covers the
#: round-off of dot products of up to ~10⁴ terms.
TOLERANCE = 1e-11


def block_ends(n_t: int, length: int) -> np.ndarray:
    """First steps of the blocks of ``length`` steps and the last step (n_b + 1 values)."""
    ends = np.arange(0, max(n_t - 1, 1), length)
    return np.append(ends, max(n_t - 1, 0)).astype(np.int64)


def chord_residuals(X, bounds, out, xmax):
    """``out[k, j] = max_t |X[t, j] − chord_j(t)|`` over ``bounds[k] ≤ t ≤ bounds[k+1]``,
    and ``xmax[j] = max(xmax[j], max_t |X[t, j]|)`` over every row of X, in one sweep of X
    (the rows outside the blocks, none when the chunks are aligned, apart).

    X (rows, nc) is a chunk of states, bounds (n_b + 1,) the blocks' first steps and the
    last one (rows of X), out (n_b, nc) and xmax (nc,) in X's units. Runs on the threads
    numba may use (:func:`~bridgedyn.threads.kernel_threads`): with more than one, the
    blocks are shared out and each thread's largest values merged after (a maximum is
    exact: the same bits as one thread)."""
    threads = kernel_threads()
    if threads > 1 and bounds.size > 2 and X.size >= PARALLEL_MIN_ELEMENTS:
        _chord_residuals_parallel(X, bounds, out, xmax, threads)
    else:
        _chord_residuals_serial(X, bounds, out, xmax)


@nb.njit(cache=True, fastmath=FAST)
def _chord_block(X, a, b, first, o, xmax):
    """One block of :func:`chord_residuals`: o (nc,) its residuals over the steps a .. b,
    xmax updated with its rows (from a if ``first``, else from a + 1)."""
    nc = X.shape[1]
    for j in range(nc):
        o[j] = 0.0
    inv = 1.0 / (b - a) if b > a else 0.0
    for t in range(a if first else a + 1, b + 1):
        w = (t - a) * inv
        inner = a < t < b
        for j in range(nc):
            x = X[t, j]
            v = abs(x)
            if v > xmax[j]:
                xmax[j] = v
            if inner:
                d = abs(x - (X[a, j] + w * (X[b, j] - X[a, j])))
                if d > o[j]:
                    o[j] = d


@nb.njit(cache=True)
def _chord_outside(X, bounds, xmax):
    """xmax updated with the rows of X outside the blocks."""
    nc = X.shape[1]
    lo, hi = (bounds[0], bounds[bounds.size - 1] + 1) if bounds.size > 1 else (0, 0)
    for t in range(X.shape[0]):
        if t < lo or t >= hi:
            for j in range(nc):
                v = abs(X[t, j])
                if v > xmax[j]:
                    xmax[j] = v


@nb.njit(cache=True)
def _chord_residuals_serial(X, bounds, out, xmax):
    """:func:`chord_residuals` on the calling thread."""
    for k in range(bounds.size - 1):
        _chord_block(X, bounds[k], bounds[k + 1], k == 0, out[k], xmax)
    _chord_outside(X, bounds, xmax)


@nb.njit(cache=True, parallel=True)
def _chord_residuals_parallel(X, bounds, out, xmax, threads):
    """:func:`chord_residuals` on numba's threads: contiguous runs of blocks, one per
    thread (``threads``: numba's thread count, passed in: a compiled call of
    ``get_num_threads`` would keep the function out of the cache), each with its own
    largest values, merged after."""
    n_b = bounds.size - 1
    n_g = min(threads, n_b)
    nc = X.shape[1]
    xm = np.zeros((n_g, nc))
    for g in nb.prange(n_g):
        for k in range(g * n_b // n_g, (g + 1) * n_b // n_g):
            _chord_block(X, bounds[k], bounds[k + 1], k == 0, out[k], xm[g])
    for g in range(n_g):
        for j in range(nc):
            if xm[g, j] > xmax[j]:
                xmax[j] = xm[g, j]
    _chord_outside(X, bounds, xmax)


@nb.njit(cache=True)
def block_end_extremes(E1, ends):
    """The largest value at the block ends of every row, sense-signed (n_rows, 2: the
    maximum, the minimum negated), and the first step that attains each, from the values
    E1 (n_b + 1, n_rows) at the steps ``ends``, in one sweep of E1."""
    n_e, n_rows = E1.shape
    top = np.empty((n_rows, 2))
    at = np.zeros((n_rows, 2), dtype=np.int64)
    for r in range(n_rows):
        top[r, 0] = E1[0, r]
        top[r, 1] = -E1[0, r]
    for i in range(1, n_e):
        for r in range(n_rows):
            v = E1[i, r]
            if v > top[r, 0]:
                top[r, 0] = v
                at[r, 0] = i
            if -v > top[r, 1]:
                top[r, 1] = -v
                at[r, 1] = i
    steps = np.empty((n_rows, 2), dtype=np.int64)
    for r in range(n_rows):
        steps[r, 0] = ends[at[r, 0]]
        steps[r, 1] = ends[at[r, 1]]
    return top, steps


@nb.njit(cache=True, inline="always")
def _may_win(E1, D1, tol, b, r, s, thr, start, tie_step):
    """Whether block b of row r can beat ``thr`` in the sense s (0: maximum, 1: minimum;
    its bound ``max(E1[b], E1[b + 1]) + D1[b] + tol`` above, ``min(..) − D1[b] − tol``
    below), or tie it at a step no later than ``tie_step``, the first known to attain it (a
    tie goes to the first step)."""
    e0, e1 = E1[b, r], E1[b + 1, r]
    ub = max(e0, e1) + D1[b, r] + tol[r] if s == 0 else -(min(e0, e1) - D1[b, r] - tol[r])
    return ub > thr or (ub == thr and start <= tie_step)


@nb.njit(cache=True)
def select_pairs(E1, D1, tol, dense, thr, tie_step, ends):
    """The (row, sense) pairs to refine in each block, in block order, then row, sense:
    every block whose bound (from the values at the block ends E1 (n_b + 1, n_rows), the
    chord bounds D1 (n_b, n_rows) and the tolerances tol (n_rows,): :func:`_may_win`)
    exceeds ``thr`` (n_rows, 2, sense-signed: a value attained), or equals it and starts
    (``ends``) no later than ``tie_step`` (n_rows, 2): a block after it can at best tie at a
    later step (a row that is zero throughout refines one block, not all of them). The
    ``dense`` rows (evaluated at every step) have none. Returns (pairs (p, 2), ptr
    (n_b + 1)): one sweep of the bounds marks the pairs, a second lists them."""
    n_b, n_rows = D1.shape
    mark = np.zeros((n_b, n_rows), dtype=np.uint8)
    ptr = np.zeros(n_b + 1, dtype=np.int64)
    for b in range(n_b):
        n = 0
        for r in range(n_rows):
            if not dense[r]:
                m0 = _may_win(E1, D1, tol, b, r, 0, thr[r, 0], ends[b], tie_step[r, 0])
                m1 = _may_win(E1, D1, tol, b, r, 1, thr[r, 1], ends[b], tie_step[r, 1])
                mark[b, r] = m0 + 2 * m1
                n += m0 + m1
        ptr[b + 1] = ptr[b] + n
    pairs = np.empty((ptr[n_b], 2), dtype=np.int64)
    p = 0
    for b in range(n_b):
        if ptr[b + 1] > ptr[b]:
            for r in range(n_rows):
                k = mark[b, r]
                if k & 1:
                    pairs[p, 0], pairs[p, 1] = r, 0
                    p += 1
                if k & 2:
                    pairs[p, 0], pairs[p, 1] = r, 1
                    p += 1
    return pairs, ptr


@nb.njit(cache=True, fastmath=FAST)
def _dot(c, X, t):
    s = 0.0
    for j in range(c.size):
        s += c[j] * X[t, j]
    return s


@nb.njit(cache=True, fastmath=FAST)
def _coefficients(r, sense, A, B, live, tail, c):
    """c = sense · [A[r], B[r, live], tail[r]] (B of shape (0, 0): no lag columns)."""
    m = A.shape[1]
    for j in range(m):
        c[j] = sense * A[r, j]
    nl = live.size
    for i in range(nl):
        c[m + i] = sense * B[r, live[i]]
    if c.size > m + nl:
        c[m + nl] = sense * tail[r]


@nb.njit(cache=True, fastmath=FAST)
def _residual(X, a, b, out):
    """Chord residual of every column of X over the steps a .. b (out (nc,))."""
    nc = X.shape[1]
    for j in range(nc):
        out[j] = 0.0
    if b - a < 2:
        return
    inv = 1.0 / (b - a)
    for t in range(a + 1, b):
        w = (t - a) * inv
        for j in range(nc):
            d = abs(X[t, j] - (X[a, j] + w * (X[b, j] - X[a, j])))
            if d > out[j]:
                out[j] = d


@nb.njit(cache=True, fastmath=FAST)
def refine_block(X, t0, owned, levels, pairs, A, absA, B, live, tail, y0, y1, bound, tol,
                 best, step, comp, comp_val):
    """Branch and bound over one block X (n + 1, nc) of steps ``t0 ..`` (module notes).

    pairs (p, 2): (row, sense 0 = max / 1 = min) to refine; y0, y1: every row's value at
    the block's first and last step; bound (n_rows, 2): a value each extreme reaches
    (sense-signed, the minimum negated); best, step, comp_val (n_rows, 2): the extremes
    found so far (sense-signed), updated when this block beats them (ties: the earlier
    step); comp: the companion row of each row. ``owned``: the steps 0 .. owned − 1 of
    the block are its own (its last step is the next block's first). The sub-blocks'
    chord residuals are computed when first needed and shared by every pair; a row's
    values and sub-block bounds are shared by its two senses (consecutive pairs).
    """
    n = X.shape[0] - 1
    nc = X.shape[1]
    n_lev = levels.size
    # Sub-block residuals of levels 1 .., computed on demand.
    res_off = np.zeros(n_lev + 1, dtype=np.int64)
    for lev in range(1, n_lev):
        res_off[lev + 1] = res_off[lev] + (n + levels[lev] - 1) // levels[lev]
    res = np.empty((max(res_off[n_lev], 1), nc))
    have = np.zeros(max(res_off[n_lev], 1), dtype=np.bool_)
    rho_of = np.empty(max(res_off[n_lev], 1))            # |c| · residual, of the row
    rho_gen = np.zeros(max(res_off[n_lev], 1), dtype=np.int64)
    plain = nc == A.shape[1]
    cbuf = np.empty(0 if plain else nc)
    acbuf = np.empty(0 if plain else nc)
    cc = np.empty(0 if plain else nc)
    c, ac = A[0], absA[0]
    yv = np.empty(n + 1)
    seen = np.zeros(n + 1, dtype=np.int64)
    cap = 8 * n_lev * MAX_CHILDREN
    st_lev = np.empty(cap, dtype=np.int64)
    st_a = np.empty(cap, dtype=np.int64)
    st_b = np.empty(cap, dtype=np.int64)
    st_ub = np.empty(cap)
    kid_a = np.empty(MAX_CHILDREN, dtype=np.int64)
    kid_b = np.empty(MAX_CHILDREN, dtype=np.int64)
    kid_ub = np.empty(MAX_CHILDREN)
    gen = 0
    r_prev = -1
    for p in range(pairs.shape[0]):
        r, s = pairs[p, 0], pairs[p, 1]
        sense = 1.0 if s == 0 else -1.0
        if r != r_prev:             # yv: the row's values (unsigned), kept for its other sense
            if plain:
                c, ac = A[r], absA[r]
            else:
                _coefficients(r, 1.0, A, B, live, tail, cbuf)
                for j in range(nc):
                    acbuf[j] = abs(cbuf[j])
                c, ac = cbuf, acbuf
            gen += 1
            yv[0] = y0[r]
            seen[0] = gen
            yv[n] = y1[r]
            seen[n] = gen
            r_prev = r
        thr = bound[r, s]
        if step[r, s] >= 0 and best[r, s] > thr:
            thr = best[r, s]
        bb_v, bb_t = sense * yv[0], 0
        if owned > n and n > 0 and sense * yv[n] > bb_v:
            bb_v, bb_t = sense * yv[n], n
        st_lev[0], st_a[0], st_b[0], st_ub[0] = 0, 0, n, np.inf
        top = 1
        while top > 0:
            top -= 1
            lev, a, b, ub = st_lev[top], st_a[top], st_b[top], st_ub[top]
            cut = thr if thr > bb_v else bb_v
            if ub < cut:
                continue
            if lev == n_lev - 1:                  # the finest level: every step
                for t in range(a + 1, b):
                    if seen[t] != gen:
                        yv[t] = _dot(c, X, t)
                        seen[t] = gen
                    v = sense * yv[t]
                    if v > bb_v or (v == bb_v and t < bb_t):
                        bb_v, bb_t = v, t
                continue
            size = levels[lev + 1]
            nk = 0
            for k in range(a // size, (b + size - 1) // size):
                ka = k * size
                kb = min(ka + size, n)
                for t in (ka, kb):
                    if seen[t] != gen:
                        yv[t] = _dot(c, X, t)
                        seen[t] = gen
                    v = sense * yv[t]
                    if t < owned and (v > bb_v or (v == bb_v and t < bb_t)):
                        bb_v, bb_t = v, t
                kid_a[nk], kid_b[nk] = ka, kb
                if kb - ka > 1:
                    row = res_off[lev + 1] + k
                    if rho_gen[row] != gen:
                        if not have[row]:
                            _residual(X, ka, kb, res[row])
                            have[row] = True
                        rho = 0.0
                        for j in range(nc):
                            rho += ac[j] * res[row, j]
                        rho_of[row] = rho
                        rho_gen[row] = gen
                    kid_ub[nk] = max(sense * yv[ka], sense * yv[kb]) + rho_of[row] + tol[r]
                else:
                    kid_ub[nk] = -np.inf
                nk += 1
            # Push in increasing bound so that the most promising child is popped first.
            cut = thr if thr > bb_v else bb_v
            for _ in range(nk):
                lo = -1
                for q in range(nk):
                    if kid_ub[q] > -np.inf and (lo < 0 or kid_ub[q] < kid_ub[lo]):
                        lo = q
                if lo < 0:
                    break
                if kid_ub[lo] >= cut:
                    st_lev[top], st_a[top], st_b[top], st_ub[top] = \
                        lev + 1, kid_a[lo], kid_b[lo], kid_ub[lo]
                    top += 1
                kid_ub[lo] = -np.inf
        t_best = t0 + bb_t
        if step[r, s] < 0 or bb_v > best[r, s] or (bb_v == best[r, s] and t_best < step[r, s]):
            best[r, s] = bb_v
            step[r, s] = t_best
            cr = comp[r]
            if cr == r:
                comp_val[r, s] = sense * bb_v
            elif plain:
                comp_val[r, s] = _dot(A[cr], X, bb_t)
            else:
                _coefficients(cr, 1.0, A, B, live, tail, cc)
                comp_val[r, s] = _dot(cc, X, bb_t)


def refine_chunk(X, t_start, ends, b_first, b_stop, pair_ptr, pairs, levels, A, absA, B, lag,
                 live_ptr, live, z_ptr, Z, E, tail, E1, bound, tol, best, step, comp,
                 comp_val):
    """:func:`refine_block` on every block b_first .. b_stop − 1 of the chunk X (rows from
    step t_start) that has pairs. With ``lag``, a block's state is its rows of X, then its
    live loads' lag (Z from ``z_ptr[b]``, (n + 1, n_live)) and the decay E^τ of the others
    (their output vector ``tail[b]``).

    Runs on the threads numba may use (:func:`~bridgedyn.threads.kernel_threads`). With more
    than one, the rows are shared out (contiguous runs of rows of about equal pair counts), each
    thread walking the blocks in time order for its rows only: each (row, sense) meets the
    same blocks, thresholds and best values as on one thread, so the result is the same to
    the last bit."""
    threads = kernel_threads()
    n_pairs = pair_ptr[b_stop] - pair_ptr[b_first]
    if threads > 1 and n_pairs > 1 and n_pairs * X.shape[1] >= PARALLEL_MIN_PAIR_COLUMNS:
        _refine_chunk_parallel(X, t_start, ends, b_first, b_stop, pair_ptr, pairs, levels, A,
                               absA, B, lag, live_ptr, live, z_ptr, Z, E, tail, E1, bound, tol,
                               best, step, comp, comp_val, threads)
    else:
        _refine_chunk_serial(X, t_start, ends, b_first, b_stop, pair_ptr, pairs, levels, A,
                             absA, B, lag, live_ptr, live, z_ptr, Z, E, tail, E1, bound, tol,
                             best, step, comp, comp_val)


@nb.njit(cache=True)
def _lag_state(X, a, n, Z, base, nl, E, Xb):
    """Xb (n + 1, m + nl + 1): the block's rows a .. a + n of X, its live loads' lag (Z
    from ``base``) and the decay E^τ (module notes)."""
    m = X.shape[1]
    for t in range(n + 1):
        for j in range(m):
            Xb[t, j] = X[a + t, j]
        for i in range(nl):
            Xb[t, m + i] = Z[base + t * nl + i]
        Xb[t, m + nl] = E ** t


@nb.njit(cache=True, inline="always")
def _refine_one(X, t_start, ends, b, q0, q1, pairs, levels, A, absA, B, lag, live_ptr, live,
                z_ptr, Z, E, tail, E1, bound, tol, best, step, comp, comp_val):
    """:func:`refine_block` on block b of the chunk for the pairs q0 .. q1 − 1 (its state
    built here: the chunk's rows, with the lag columns if ``lag``)."""
    m = X.shape[1]
    a, n = ends[b] - t_start, ends[b + 1] - ends[b]
    owned = n + 1 if b == ends.size - 2 else n
    if lag:
        lo, hi = live_ptr[b], live_ptr[b + 1]
        Xb = np.empty((n + 1, m + hi - lo + 1))
        _lag_state(X, a, n, Z, z_ptr[b], hi - lo, E, Xb)
        refine_block(Xb, ends[b], owned, levels, pairs[q0:q1], A, absA, B, live[lo:hi],
                     tail[b], E1[b], E1[b + 1], bound, tol, best, step, comp, comp_val)
    else:
        refine_block(X[a:a + n + 1], ends[b], owned, levels, pairs[q0:q1], A, absA, B,
                     np.zeros(0, dtype=np.int64), np.zeros(0), E1[b], E1[b + 1], bound, tol,
                     best, step, comp, comp_val)


@nb.njit(cache=True)
def _refine_chunk_serial(X, t_start, ends, b_first, b_stop, pair_ptr, pairs, levels, A, absA,
                         B, lag, live_ptr, live, z_ptr, Z, E, tail, E1, bound, tol, best, step,
                         comp, comp_val):
    """:func:`refine_chunk` on the calling thread."""
    for b in range(b_first, b_stop):
        if pair_ptr[b + 1] > pair_ptr[b]:
            _refine_one(X, t_start, ends, b, pair_ptr[b], pair_ptr[b + 1], pairs, levels, A,
                        absA, B, lag, live_ptr, live, z_ptr, Z, E, tail, E1, bound, tol, best,
                        step, comp, comp_val)


@nb.njit(cache=True)
def row_split(pairs, p0, p1, n_rows, n_parts):
    """Boundaries (n_parts + 1,) of contiguous runs of rows with about equal numbers of the
    pairs p0 .. p1 − 1: part k takes the rows split[k] ≤ r < split[k + 1]."""
    cum = np.zeros(n_rows + 1, dtype=np.int64)
    for p in range(p0, p1):
        cum[pairs[p, 0] + 1] += 1
    for r in range(n_rows):
        cum[r + 1] += cum[r]
    split = np.empty(n_parts + 1, dtype=np.int64)
    split[0], split[n_parts] = 0, n_rows
    r = 0
    for k in range(1, n_parts):
        goal = (cum[n_rows] * k + n_parts - 1) // n_parts     # pairs before part k
        while r < n_rows and cum[r] < goal:
            r += 1
        split[k] = r
    return split


@nb.njit(cache=True)
def _first_row_at(pairs, p0, p1, row):
    """The first of the pairs p0 .. p1 − 1 (sorted by row) whose row is ≥ ``row``."""
    while p0 < p1:
        mid = (p0 + p1) // 2
        if pairs[mid, 0] < row:
            p0 = mid + 1
        else:
            p1 = mid
    return p0


@nb.njit(cache=True, parallel=True)
def _refine_chunk_parallel(X, t_start, ends, b_first, b_stop, pair_ptr, pairs, levels, A,
                           absA, B, lag, live_ptr, live, z_ptr, Z, E, tail, E1, bound, tol,
                           best, step, comp, comp_val, threads):
    """:func:`refine_chunk` on ``threads`` threads (numba's count, passed in as in
    :func:`_chord_residuals_parallel`), the rows shared out (:func:`row_split`). Each
    thread builds the lag states and sub-block residuals of its own blocks (one parallel
    region a chunk: module notes)."""
    split = row_split(pairs, pair_ptr[b_first], pair_ptr[b_stop], best.shape[0], threads)
    for k in nb.prange(threads):
        for b in range(b_first, b_stop):
            q0 = _first_row_at(pairs, pair_ptr[b], pair_ptr[b + 1], split[k])
            q1 = _first_row_at(pairs, q0, pair_ptr[b + 1], split[k + 1])
            if q1 > q0:
                _refine_one(X, t_start, ends, b, q0, q1, pairs, levels, A, absA, B, lag,
                            live_ptr, live, z_ptr, Z, E, tail, E1, bound, tol, best, step, comp,
                            comp_val)
