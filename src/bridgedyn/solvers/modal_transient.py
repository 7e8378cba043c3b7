"""The recorded modal transient: a long run kept as envelopes, histories and read-outs.

:meth:`ModalSuperposition.run_recorded` hands its run here. The work follows what is
asked, not the n_outputs × n_steps product:

1. the modal recurrence of every mode, in time chunks (:mod:`~bridgedyn.solvers.modal_kernels`),
   the modal load from the few loaded DOFs of each step;
2. the static correction's lag on the loaded DOFs only (the DOFs the load has left only
   decay: one output vector per block carries them exactly);
3. the full histories (and the envelopes) of the few rows kept as histories, by one dense
   product per chunk; the step read-outs from the rows they need;
4. the envelopes of every other output, exactly, by branch and bound on blocks of steps
   (:mod:`~bridgedyn.solvers.envelope`): a first pass evaluates every output at the block
   ends and bounds it in between (the products of many chunks' blocks gathered into one,
   the bounds in single precision, widened); one more pass refines, in time order, the
   blocks that can beat the largest value at the block ends. With few modes the states of
   the first pass are kept; with many (memory above :data:`KEEP_BYTES`) the recurrence
   runs again (the same numbers) from the state kept at each chunk's start, only over the
   chunks with blocks to refine, except for the chunks the first pass held
   (:data:`HOLD_BYTES`).

Units: those of the integrator (t, kN, m, s).
"""

from __future__ import annotations

import itertools
import os
import threading

import numpy as np

from bridgedyn.solvers import envelope as env
from bridgedyn.solvers.modal_kernels import (
    lag_blocks,
    lag_level1,
    lag_level1_parallel,
    lag_outputs,
    live_sets,
    modal_recurrence,
    modal_recurrence_parallel,
    readouts,
    readouts_parallel,
    second_difference,
    second_difference_parallel,
    thread_blocks,
)
from bridgedyn.solvers.recorder import Extremes, OutputRecorder, Recorded, _RunningExtremes
from bridgedyn.threads import blas_threads, kernel_threads

#: Steps per time chunk at most, and memory [bytes] of one chunk's array of states at most
#: (chunks are whole multiples of every first-level block length, :data:`CHUNK_ALIGN`).
CHUNK_STEPS = 4096
CHUNK_BYTES = 8 * 2 ** 20
CHUNK_ALIGN = 256

#: Block lengths of the envelope search [steps] for the fixed outputs and for the
#: accelerations (rougher in time: shorter blocks), each dividing the one before, at most
#: :data:`envelope.MAX_CHILDREN` times; the last level is searched step by step. A cost
#: choice measured on the paper case at 80 km/h (15 Dec 2026, one BLAS thread, the machine
#: shared): short first-level blocks prune more in the dense products of the first pass
#: (every mode, search of the fixed outputs: blocks 256, 64, 16, 4: 1.13 s; 64, 16, 4:
#: 0.85-0.98 s; 32, 8: 0.67-0.73 s; 60 modes: within the noise), acceleration blocks of
#: 16, 4, 1 rather than 32, 8, 2 (every mode: 0.50 -> 0.25 s).
OUTPUT_LEVELS = (32, 8)
RATE_LEVELS = (16, 4, 1)

#: Largest memory [bytes] of the kept states (q and q'' of every step) before the
#: refinement pass recomputes them instead (from each chunk's starting state).
KEEP_BYTES = 256 * 2 ** 20

#: Memory [bytes] of the chunks the first pass holds for the refinement pass when the states are
#: not kept (whole chunks, the first computed). Measured on the paper case (every mode,
#: 80 km/h, 60 chunks; 15 Dec 2026, one BLAS thread, the machine shared): 256 MiB (22
#: chunks) 1.84 -> 1.71 s a transient, 128 MiB 1.80 s; the direct case's peak resident
#: memory 670 MB without, 930 MB with 256 MiB held: 128 MiB keeps it well below 1 GB.
HOLD_BYTES = 128 * 2 ** 20

#: Blocks whose end values and chord bounds are computed in one product (the first pass
#: gathers them from its chunks: a chunk of every mode has 16 blocks).
STAGE_BLOCKS = 128

#: Widening of the single-precision chord bounds (:meth:`_Search._chord_bounds`). Its factors
#: rounded up to single precision, a sum of n products of terms >= 0 computed in any order
#: is at least (1 − (n + 1) 2⁻²⁴) of the exact sum less n times the smallest subnormal
#: (underflow; added back); 1 + 2⁻⁸ covers the relative part for n up to
#: :data:`CHORD_SINGLE_MAX` columns, beyond which the product is in double precision.
CHORD_WIDEN = 1.0 + 2.0 ** -8
CHORD_SINGLE_MAX = 2 ** 15

#: Least work [modes × steps] of a kernel call worth numba's threads (below it, one thread:
#: a parallel launch costs ~10-50 µs).
PARALLEL_WORK = 2 ** 15

#: Least work [multiply-adds] of a dense product split between threads, and the alignment
#: [columns] of the pieces.
SPLIT_WORK = 2 ** 21
SPLIT_ALIGN = 64

_pool: dict = {}
_pool_lock = threading.Lock()


def _forked() -> None:
    """A child has none of the pools' threads, and its copy of the lock may be held."""
    global _pool_lock
    _pool.clear()
    _pool_lock = threading.Lock()


os.register_at_fork(after_in_child=_forked)


def dense_product(X, AT, out, threads: int) -> None:
    """``out = X @ AT``, on ``threads`` threads: the larger side of ``out`` split into pieces,
    one BLAS call (one BLAS thread) each, the calling thread taking the first.

    Python threads that wait without spinning, not BLAS's own (OpenBLAS's workers spin
    after each call: under load, next to numba's threads, the 80 km/h complete-modal
    transient took 5.5-7.7 s against 1.4-1.8 s on one thread, 15 Dec 2026). Each element's
    sum is one BLAS kernel's, but OpenBLAS blocks a product by its shape: the pieces'
    round-off can differ from the whole's (~1e-16 of the product's size; on the paper case
    the pieces, split at multiples of :data:`SPLIT_ALIGN`, gave the same bits).
    """
    work = out.size * X.shape[1]
    if threads < 2 or work < SPLIT_WORK:
        np.matmul(X, AT, out=out)
        return
    rows = out.shape[0] >= out.shape[1]
    bounds = thread_blocks(out.shape[0 if rows else 1], threads, SPLIT_ALIGN)
    pieces = [(X[a:b], AT, out[a:b]) if rows else (X, AT[:, a:b], out[:, a:b])
              for a, b in itertools.pairwise(bounds) if b > a]
    if len(pieces) < 2:
        np.matmul(X, AT, out=out)
        return
    with _pool_lock:
        pool = _pool.get(threads)
        if pool is None:
            from concurrent.futures import ThreadPoolExecutor

            pool = _pool[threads] = ThreadPoolExecutor(threads - 1, "bridgedyn-product")
    done = [pool.submit(np.matmul, x, a, out=o) for x, a, o in pieces[1:]]
    try:
        np.matmul(*pieces[0][:2], out=pieces[0][2])
    finally:            # no piece left writing into ``out`` after this returns or raises
        for f in done:
            f.result()


def single_up(x: np.ndarray) -> np.ndarray:
    """x (>= 0) in single precision, each value rounded up (never below x)."""
    with np.errstate(over="ignore"):              # beyond its range: inf, an upper bound
        y = x.astype(np.float32)
    low = y < x
    y[low] = np.nextafter(y[low], np.float32(np.inf))
    return y


class OutputMaps:
    """The dt-independent maps of one output set: ``A = O_D Φ_D``, ``B = O_D R_DS`` and
    ``R_DS`` (None without correction), dense, with what the envelope search needs."""

    def __init__(self, A, B, R_DS) -> None:
        self.A = np.ascontiguousarray(A)
        self.R_DS = None if R_DS is None else np.ascontiguousarray(R_DS)
        n_out = self.A.shape[0]
        self.B = np.ascontiguousarray(B) if B is not None else np.zeros((n_out, 0))
        self.BT = np.ascontiguousarray(self.B.T)
        self.absA = np.abs(self.A)
        # The chord bounds' product in single precision (half the time of double's): the
        # terms are >= 0, so widening covers its round-off (CHORD_WIDEN).
        self.absA32 = single_up(self.absA)
        self.floor = float(np.finfo(np.float32).smallest_subnormal) * \
            np.where(self.absA.any(axis=1), self.absA.sum(axis=1) + self.A.shape[1], 0.0)
        self.absBT = np.abs(self.BT)
        self.finite = np.isfinite(self.A).all(axis=1) & np.isfinite(self.B).all(axis=1)


class RecordedTransient:
    """One recorded run of a :class:`ModalSuperposition` under the sparse load F."""

    def __init__(self, ms, F, S, recorder: OutputRecorder, maps: OutputMaps | None) -> None:
        self.ms, self.F, self.rec, self.maps = ms, F, recorder, maps
        self.n_t = F.shape[1]
        self.m = ms.omega.size
        self.ends = env.block_ends(self.n_t, OUTPUT_LEVELS[0])
        self.n_b = self.ends.size - 1
        self.indptr = F.indptr.astype(np.int64)
        self.indices = F.indices.astype(np.int64)
        self.data = F.data.astype(float)
        self.phi = np.ascontiguousarray(ms.phi)
        self.correct = maps is not None and maps.R_DS is not None and S.size > 0
        posS = np.zeros(ms.n, dtype=np.int64)
        posS[S] = np.arange(S.size)
        self.spos = posS[self.indices]
        self.S = S
        # Only an envelope search reads the states again: a run of read-outs alone keeps,
        # holds and marks none.
        self.searching = recorder.fixed_D.shape[0] > 0
        self.keep = self.searching and 2 * self.m * self.n_t * 8 <= KEEP_BYTES
        self._kept: list = []
        self._marks: list = []           # each chunk's starting state (first pass)
        self._held: dict = {}            # chunks computed once, for the refinement pass
        self._held_bytes = 0
        self._buffers = None
        # numba's threads of the calling thread (bridgedyn.run.run_scenario sets them): the
        # kernels' and the dense products' (bridgedyn.threads).
        self.threads = kernel_threads()
        b, a, _ = ms._lag
        self.E, self.b0, self.b1 = -float(a[1]), float(b[0]), float(b[1])
        self._lag()

    # ---------------------------------------------------------------- the lag
    def _lag(self) -> None:
        n_b = self.n_b
        # Only the envelope searches read the lag: a run of read-outs alone needs none.
        if not self.correct or self.rec.fixed_D.shape[0] == 0:
            self.tail = None
            return
        self.live_ptr, self.live = live_sets(self.indptr, self.spos, self.ends, self.S.size)
        nl = np.diff(self.live_ptr)
        n = np.diff(self.ends)
        self.z_ptr = np.concatenate([[0], np.cumsum((n + 1) * nl)]).astype(np.int64)
        self.Z = np.empty(int(self.z_ptr[-1]))
        self.tail = np.empty((n_b, self.maps.A.shape[0]))
        lag_blocks(self.indptr, self.spos, self.data, self.ends, self.live_ptr, self.live,
                   self.E, self.b0, self.b1, self.maps.BT, self.z_ptr, self.Z, self.tail)

    # --------------------------------------------------------------- states
    def _plan(self) -> list[tuple[int, int, int]]:
        """(t_start, t_stop, t_end) of each time chunk: its own steps t_start .. t_stop − 1
        (the run's last chunk: .. t_stop), its array of q the steps t_start .. t_end."""
        m, n_t = self.m, self.n_t
        second = self.ms.rates == "second difference"
        steps = min(CHUNK_STEPS, CHUNK_BYTES // (8 * m) // CHUNK_ALIGN * CHUNK_ALIGN)
        steps = max(steps, CHUNK_ALIGN)
        plan = []
        for t_start in range(0, max(n_t - 1, 1), steps):
            t_stop = min(t_start + steps, n_t - 1)
            t_end = min(t_stop + 1, n_t - 1) if second else t_stop   # the last step needed
            plan.append((t_start, t_stop, t_end))
        return plan

    def chunks(self, wanted=None, rates=None):
        """(first step, Q, R) of each time chunk; Q (rows, m) holds q at the steps
        ``first .. first + rows − 1`` (the last row is the next chunk's first), R the rates
        of the rate rows' states there: q'' of the modal equations, or (``rates="second
        difference"``) the central second difference of q (as :class:`SecondDifference`
        takes it of Newmark's displacements). Kept chunks are replayed; otherwise the
        recurrence runs again (the same numbers) from the state kept at each chunk's start
        by the first pass, and only for the chunks ``wanted`` (bool per chunk; None:
        every chunk); ``rates`` (bool per chunk; None: every chunk): the chunks whose second
        difference is needed (R is None in the others; the first pass computes every
        chunk's). The first pass holds the chunks it computes first (within
        :data:`HOLD_BYTES`, each in arrays of its own); the refinement pass takes them
        instead of computing them again, and lets them go. Without kept states, Q and R are
        views of buffers that the next chunk overwrites."""
        plan = self._plan()
        if self._kept:
            yield from (item for i, item in enumerate(self._kept)
                        if wanted is None or wanted[i])
            return
        m, n_t = self.m, self.n_t
        coef = self.ms.recurrence_coefficients
        second = self.ms.rates == "second difference"
        # q'' of the modal equations only for a rates search (its rows of the chunk).
        modal_rates = not second and getattr(self, "rates", None) is not None
        h2 = self.ms.dt ** 2
        first = not self._marks
        if first:
            state = np.zeros((3, m))
            carry_q = carry_a = None
            before = None
        rows_max = max(t_end - t_start + 1 for t_start, _, t_end in plan)
        if not self.keep:
            if self._buffers is None:
                self._buffers = (np.empty((rows_max, m)), np.empty((rows_max, m)))
            Qbuf, Abuf = self._buffers
        for i, (t_start, t_stop, t_end) in enumerate(plan):
            if first:
                # The recurrence's state, the rows carried over and q before the chunk:
                # enough to compute the chunk again alone.
                if self.searching:
                    self._marks.append((state.copy(), carry_q, carry_a, before))
            elif wanted is not None and not wanted[i]:
                continue
            elif i in self._held:
                rows = t_stop - t_start + 1
                Q, R = self._held.pop(i)
                yield t_start, Q[:rows], R
                continue
            else:
                state0, carry_q, carry_a, before = self._marks[i]
                state = state0.copy()
            n_rows = t_end - t_start + 1
            # Held chunks are computed into arrays of their own (no copy of the buffers).
            held = first and self.searching and not self.keep and \
                self._held_bytes + 2 * n_rows * m * 8 <= HOLD_BYTES
            a_rows = n_rows if modal_rates else 0
            if self.keep or held:
                Q, A = np.empty((n_rows, m)), np.empty((a_rows, m))
            else:
                Q, A = Qbuf[:n_rows], Abuf[:a_rows]
            k = 0
            if carry_q is not None:
                k = carry_q.shape[0]
                Q[:k] = carry_q
                if modal_rates:
                    A[:k] = carry_a
            if n_rows > k:
                self._recurrence(coef, state, t_start + k, Q[k:], A[k:])
            carry_q = Q[t_stop - t_start:].copy()
            carry_a = A[t_stop - t_start:].copy() if modal_rates else None
            rows = t_stop - t_start + 1
            if second and rates is not None and not rates[i]:
                R = None
                before = Q[rows - 2].copy()
            elif second:
                R = np.empty((rows, m)) if self.keep or held else Abuf[:rows]
                args = (Q, Q[0] if before is None else before, t_start, rows, n_t, h2, R)
                if self._parallel(rows):
                    second_difference_parallel(*args, self.threads)
                else:
                    second_difference(*args)
                before = Q[rows - 2].copy()
            else:
                R = A[:rows] if modal_rates else None
            item = (t_start, Q[:rows], R)
            if self.keep:
                self._kept.append(item)
            elif held:
                self._held[i] = (Q, R)
                self._held_bytes += 2 * Q.nbytes
            yield item

    def _parallel(self, steps: int) -> bool:
        """Whether a kernel call over ``steps`` steps of every mode takes numba's threads."""
        return self.threads > 1 and steps * self.m >= PARALLEL_WORK

    def _recurrence(self, coef, state, t0, Q, A) -> None:
        """The recurrence over Q's steps from t0 (the load from F; q' not kept)."""
        none = np.zeros((0, self.m))
        args = (coef, none, self.phi, self.indptr, self.indices, self.data, state, t0, Q, none,
                A)
        if self._parallel(Q.shape[0]):
            modal_recurrence_parallel(*args, self.threads)
        else:
            modal_recurrence(*args)

    # ---------------------------------------------------------------- run
    def run(self) -> Recorded:
        """The record of the run: its kernels and dense products on :attr:`threads` threads
        (:func:`dense_product`), each BLAS call on one."""
        with blas_threads(1):
            return self._run()

    def _run(self) -> Recorded:
        rec, n_t = self.rec, self.n_t
        maps = self.maps
        n_out = rec.fixed_D.shape[0]
        self.out = _Search(self, maps, rec.companions, rec.history_rows, OUTPUT_LEVELS) \
            if n_out else None
        self.rates = None
        if n_out and rec.wants_rates:
            Ar = OutputMaps(maps.A[rec.rate_rows], None, None)
            self.rates = _Search(self, Ar, None, rec.rate_history, RATE_LEVELS, lag=False)
        history = np.empty((rec.history_rows.size, n_t))
        rate_hist = np.empty((rec.rate_history.size, n_t))
        reads = [np.empty((r.weights.shape[2], n_t)) for r in rec.readouts]
        read_args = self._readout_args()
        plan = self._plan()
        for t_start, Q, Qdd in self.chunks(rates=[self.rates is not None] * len(plan)):
            own = Q.shape[0] - (0 if t_start + Q.shape[0] >= n_t else 1)
            for out, args in zip(reads, read_args, strict=True):
                if self._parallel(own):
                    readouts_parallel(Q[:own], t_start, self.phi_D, *args, out, self.threads)
                else:
                    readouts(Q[:own], t_start, self.phi_D, *args, out)
            if self.out is not None:
                Yd = self.out.first_pass(t_start, Q, own)
                history[:, t_start:t_start + own] = \
                    Yd[:, self.out.dense_pos_of(rec.history_rows)].T
            if self.rates is not None:
                Ya = self.rates.first_pass(t_start, Qdd, own)
                rate_hist[:, t_start:t_start + own] = \
                    Ya[:, self.rates.dense_pos_of(rec.rate_history)].T
        searches = [s for s in (self.out, self.rates) if s is not None]
        # The blocks that can beat (or tie at an earlier step) the largest value found at the
        # block ends, refined in one replay of the chunks that have any (kept, held, or
        # computed again from their starting states), in time order: each block's search
        # starts from the best value of those before it.
        for srch in searches:
            srch.select()
        has = [[srch.has_pairs(t_start, t_stop - t_start + 1) for t_start, t_stop, _ in plan]
               for srch in searches]
        wanted = [any(h) for h in zip(*has, strict=True)]
        rates = has[-1] if self.rates is not None else [False] * len(plan)
        if any(wanted):
            for t_start, Q, Qdd in self.chunks(wanted, rates):
                if self.out is not None:
                    self.out.second_pass(t_start, Q)
                if Qdd is not None and self.rates is not None:
                    self.rates.second_pass(t_start, Qdd)
        self._kept, self._marks, self._buffers = [], [], None   # not needed any more
        self._held, self._held_bytes = {}, 0
        if self.out is None:
            e = np.zeros(0)
            return Recorded(maximum=e, minimum=e, history=history, readouts=tuple(reads),
                            extremes=Extremes(e, e, e.astype(int), e.astype(int), e, e))
        maximum, minimum, ext = self.out.result()
        rates = self.rates.result()[2] if self.rates is not None else None
        self.out = self.rates = None     # no cycle left holding the searches' arrays
        return Recorded(maximum=maximum, minimum=minimum, history=history,
                        readouts=tuple(reads), extremes=ext, rates=rates,
                        rate_history=rate_hist if rates is not None else None)

    def _readout_args(self) -> list:
        rec = self.rec
        self.phi_D = np.ascontiguousarray(self.phi[rec.dofs])
        R = self.maps.R_DS if self.correct else np.zeros((0, 0))
        return [(np.ascontiguousarray(pos, dtype=np.int64),
                 np.ascontiguousarray(r.weights, dtype=float), R, self.indptr, self.spos,
                 self.data) for r, pos in zip(rec.readouts, rec.read_pos, strict=True)]


class _Search:
    """The envelopes of one set of output rows (the fixed outputs, or the accelerations of
    the rate rows) over the states of a :class:`RecordedTransient`."""

    def __init__(self, run: RecordedTransient, maps: OutputMaps, companions, dense_rows,
                 levels, *, lag: bool = True) -> None:
        self.run, self.maps = run, maps
        self.lag = lag and run.correct
        self.levels = np.asarray(levels, dtype=np.int64)
        ratios = self.levels[:-1] // self.levels[1:]
        if (self.levels[:-1] % self.levels[1:]).any() or (ratios > env.MAX_CHILDREN).any():
            msg = (f"envelope block lengths {tuple(levels)}: each must divide the one before, "
                   f"at most {env.MAX_CHILDREN} times")
            raise ValueError(msg)
        self.ends = run.ends if self.lag else env.block_ends(run.n_t, int(levels[0]))
        self.n_b = self.ends.size - 1
        n_out = maps.A.shape[0]
        self.n_out = n_out
        comp = np.arange(n_out) if companions is None else np.asarray(companions, dtype=int)
        self.comp = comp.astype(np.int64)
        # Rows computed at every step: those kept as histories and any row with a
        # non-finite coefficient (NaN outputs), closed under the companion relation.
        dense = np.zeros(n_out, dtype=bool)
        dense[np.asarray(dense_rows, dtype=int)] = True
        dense |= ~maps.finite
        while True:
            grown = dense | dense[comp]
            grown[comp[dense]] = True
            if (grown == dense).all():
                break
            dense = grown
        self.dense = np.flatnonzero(dense)
        self.sparse = np.flatnonzero(~dense)
        pos = np.full(n_out, -1)
        pos[self.dense] = np.arange(self.dense.size)
        self._dense_pos = pos
        self.A_dense = np.ascontiguousarray(maps.A[self.dense])
        self.BT_dense = np.ascontiguousarray(maps.BT[:, self.dense])
        self.lag_state = np.zeros((2, self.dense.size))
        self.dense_ext = _RunningExtremes(self.dense.size, pos[comp[self.dense]])
        self.dense_max = np.full(self.dense.size, -np.inf)
        self.dense_min = np.full(self.dense.size, np.inf)
        self._staged, self._stage_b0, self._stage_e, self._stage_r = 0, 0, None, None
        self.E1 = np.zeros((self.n_b + 1, n_out))
        self.D1 = np.zeros((self.n_b, n_out))
        self.xmax = np.zeros(run.m)
        self.best = np.full((n_out, 2), -np.inf)
        self.step = np.full((n_out, 2), -1, dtype=np.int64)
        self.comp_val = np.full((n_out, 2), np.nan)

    def dense_pos_of(self, rows) -> np.ndarray:
        """Positions of ``rows`` among the dense rows."""
        return self._dense_pos[np.asarray(rows, dtype=int)]

    def _blocks_in(self, t_start: int, rows: int) -> tuple[int, int]:
        """The blocks whose steps lie in the chunk of ``rows`` steps from t_start."""
        ends = self.ends                 # (a one-step run has one block of length 0)
        return (int(np.searchsorted(ends[:-1], t_start)),
                int(np.searchsorted(ends[1:], t_start + rows - 1, side="right")))

    def has_pairs(self, t_start: int, rows: int) -> bool:
        """Whether the chunk of ``rows`` steps from t_start has a block to refine."""
        bi0, bi1 = self._blocks_in(t_start, rows)
        return bool(self.pair_ptr[bi1] > self.pair_ptr[bi0])

    def first_pass(self, t_start, X, own) -> np.ndarray:
        """Block end values and bounds of every row (computed as the blocks gather:
        :meth:`_stage`; all of them once the last chunk has passed); every step of the dense
        rows (returned, time-major (own, n_dense))."""
        run = self.run
        bi0, bi1 = self._blocks_in(t_start, X.shape[0])
        last = bi1 == self.n_b
        e_rows = self.ends[bi0:bi1 + (1 if last else 0)] - t_start
        bounds = (self.ends[bi0:bi1 + 1] - t_start).astype(np.int64)
        res = np.empty((bi1 - bi0, X.shape[1]))
        env.chord_residuals(X, bounds, res, self.xmax)
        self._stage(bi0, X[e_rows], res, last)
        Yd = np.empty((own, self.dense.size))      # time-major
        dense_product(X[:own], self.A_dense.T, Yd, run.threads)
        if self.lag:
            lag_outputs(self.BT_dense, run.indptr, run.spos, run.data, run.E, run.b0, run.b1,
                        self.lag_state, t_start, Yd)
        if Yd.shape[1]:
            np.maximum(self.dense_max, Yd.max(axis=0), out=self.dense_max)
            np.minimum(self.dense_min, Yd.min(axis=0), out=self.dense_min)
            self.dense_ext.update_steps(t_start, Yd)
        return Yd

    def _stage(self, bi0, Xe, res, last) -> None:
        """Gather the blocks' end states Xe and chord residuals res of a chunk (blocks bi0 ..)
        until :data:`STAGE_BLOCKS` blocks wait, then their end values and bounds in one
        product each (:meth:`_block_products`): a chunk of many modes has few blocks, and a
        product of few rows runs at half BLAS's speed (it streams the output maps)."""
        n = res.shape[0]
        if self._staged and self._staged + n > STAGE_BLOCKS:
            self._flush()
        if n >= STAGE_BLOCKS:
            self._block_products(bi0, Xe, res, last)
            return
        if self._stage_e is None:
            m = res.shape[1]
            self._stage_e = np.empty((STAGE_BLOCKS + 1, m))
            self._stage_r = np.empty((STAGE_BLOCKS, m))
        k = self._staged
        if k == 0:
            self._stage_b0 = bi0
        self._stage_e[k:k + Xe.shape[0]] = Xe
        self._stage_r[k:k + n] = res
        self._staged = k + n
        if last:
            self._flush(last=True)
            self._stage_e = self._stage_r = None

    def _flush(self, last: bool = False) -> None:
        k = self._staged
        self._block_products(self._stage_b0, self._stage_e[:k + (1 if last else 0)],
                             self._stage_r[:k], last)
        self._staged = 0

    def _block_products(self, b0, Xe, res, last) -> None:
        """E1 and D1 of the blocks b0 .. b0 + n − 1 (n = res's rows; and E1 of the run's last
        step if ``last``) from their end states Xe and chord residuals res, with the lag's
        part of both."""
        run, maps = self.run, self.maps
        b1 = b0 + res.shape[0]
        dense_product(Xe, maps.A.T, self.E1[b0:b0 + Xe.shape[0]], run.threads)
        self._chord_bounds(res, self.D1[b0:b1], run.threads)
        if self.lag:
            # Blocks × loaded DOFs × outputs of work: on the threads when there is enough.
            steps = int(self.ends[b1] - self.ends[b0]) + 1
            level1 = lag_level1_parallel if run._parallel(steps) else lag_level1
            level1(b0, b1, self.ends, run.live_ptr, run.live, run.z_ptr, run.Z, run.E,
                   run.tail, maps.BT, maps.absBT, self.E1, self.D1)

    def _chord_bounds(self, res, out, threads) -> None:
        """``out ≥ res @ |A|ᵀ``: each block's bound of every row's departure from its chord,
        from the columns' chord residuals res (n_blocks, m). With up to
        :data:`CHORD_SINGLE_MAX` columns, a single-precision product of the factors rounded
        up, widened to cover its round-off (:data:`CHORD_WIDEN`) and underflow (a row with a
        non-zero coefficient gets (m + Σ|A_r|) smallest subnormals more, which assumes
        gradual underflow, NumPy's default; a zero row stays zero: its bound is exact); a
        product beyond single precision's range is done again in double. A bound only
        prunes: the envelopes are the same numbers as with the double-precision product."""
        maps = self.maps
        if res.shape[1] > CHORD_SINGLE_MAX:
            dense_product(res, maps.absA.T, out, threads)
            return
        low = np.empty(out.shape, dtype=np.float32)
        with np.errstate(over="ignore", invalid="ignore"):     # checked below
            # Widened before rounding: at least res, but for what a subnormal loses.
            res32 = (res * (1.0 + 2.0 ** -22)).astype(np.float32)
            dense_product(res32, maps.absA32.T, low, threads)
        ok = np.isfinite(low if maps.finite.all() else low[:, maps.finite]).all()
        if not ok:
            # Beyond single precision's range (inf, and inf × 0 = NaN, would drop blocks; the
            # rows with non-finite coefficients are evaluated at every step).
            dense_product(res, maps.absA.T, out, threads)
            return
        np.multiply(low, CHORD_WIDEN, out=out)
        out += maps.floor

    def _prepare(self) -> None:
        """Tolerances and the largest values at the block ends, once after the first pass."""
        run, maps = self.run, self.maps
        scale = maps.absA @ self.xmax
        if self.lag:
            # |z_k| <= max |f| (the lag averages its input with weights >= 0) and the
            # decaying part is at most its largest value.
            f_max = float(np.abs(run.data).max()) if run.data.size else 0.0
            scale = scale + maps.absBT.sum(axis=0) * f_max + np.abs(run.tail).max(axis=0)
        self.tol = env.TOLERANCE * scale
        # The largest value at the block ends, and its first step.
        self.bound, self.bound_step = env.block_end_extremes(self.E1, self.ends)

    def select(self) -> None:
        """The (block, row, sense) to refine: every block whose bound reaches the largest
        value at the block ends, but a block that can only tie it at a later step."""
        self._prepare()
        dense = np.zeros(self.n_out, dtype=np.bool_)
        dense[self.dense] = True
        self.pairs, self.pair_ptr = env.select_pairs(self.E1, self.D1, self.tol, dense,
                                                     self.bound, self.bound_step, self.ends)

    def second_pass(self, t_start, X) -> None:
        """Refine the chosen blocks of this chunk (blocks in time order)."""
        run, maps = self.run, self.maps
        bi0, bi1 = self._blocks_in(t_start, X.shape[0])
        if self.pair_ptr[bi1] == self.pair_ptr[bi0]:
            return
        if self.lag:
            lag = (run.live_ptr, run.live, run.z_ptr, run.Z, run.E, run.tail)
            B = maps.B
        else:
            i0, f0 = np.zeros(1, dtype=np.int64), np.zeros(0)
            lag = (i0, i0, i0, f0, 0.0, np.zeros((1, 0)))
            B = np.zeros((0, 0))
        env.refine_chunk(np.ascontiguousarray(X), t_start, self.ends, bi0, bi1, self.pair_ptr,
                         self.pairs, self.levels, maps.A, maps.absA, B, self.lag, *lag, self.E1,
                         self.bound, self.tol, self.best, self.step, self.comp, self.comp_val)

    def result(self) -> tuple[np.ndarray, np.ndarray, Extremes]:
        """(maximum, minimum, extremes) of every row."""
        n = self.n_out
        mx, mn = np.empty(n), np.empty(n)
        smax, smin = np.zeros(n, dtype=int), np.zeros(n, dtype=int)
        cmax, cmin = np.empty(n), np.empty(n)
        s = self.sparse
        if s.size:
            mx[s], mn[s] = self.best[s, 0], -self.best[s, 1]
            smax[s], smin[s] = self.step[s, 0], self.step[s, 1]
            cmax[s], cmin[s] = self.comp_val[s, 0], self.comp_val[s, 1]
        maximum, minimum = mx.copy(), mn.copy()
        d = self.dense
        if d.size:
            e = self.dense_ext.result()
            mx[d], mn[d], smax[d], smin[d] = e.maximum, e.minimum, e.step_of_maximum, \
                e.step_of_minimum
            cmax[d], cmin[d] = e.companion_at_maximum, e.companion_at_minimum
            maximum[d], minimum[d] = self.dense_max, self.dense_min
        return maximum, minimum, Extremes(mx, mn, smax, smin, cmax, cmin)

