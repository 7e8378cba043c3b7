"""What an integrator keeps of a long run: envelopes, a few histories, step-varying read-outs.

A long transient run needs few things from the displacement history ``u(t)``:
the envelopes (max/min over time) of fixed linear outputs ``O u``, the full
histories of some of them (with the step of each extreme and the value of a
companion output there, e.g. the moment at the time of the largest shear), the
envelopes and some histories of the accelerations of chosen outputs, and read-outs
by operators that change with the step (the deck motion under a moving point:
rows ``rows[i]`` and weights ``weights[i]`` at step i, ``y_i = weights[i].T @ u[rows[i]]``).
Storing u for every step (n x n_t) is avoided: an integrator hands the displacements of the
DOFs the outputs need (the set D, :attr:`OutputRecorder.dofs`) to
:meth:`OutputRecorder.consume` in chunks of steps, or the outputs themselves
to :meth:`OutputRecorder.consume_outputs` (modal superposition computes them
from the modal coordinates).

Accelerations of the outputs ``rate_rows`` come from the integrator: the exact
modal accelerations ``O Φ q̈`` (modal superposition), or, for every Newmark path
(direct, banded, the coupled step), the central second difference of the output
displacements (:class:`SecondDifference`: for the average-acceleration rule exactly
the [1, 2, 1] / 4 mean of the scheme's own accelerations, without their undamped
step-to-step oscillation of the unresolved modes).

New output sets are new rows of ``O`` (or new read-outs); nothing here knows
what the rows mean. Units: those of u and O (accelerations: per s²).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np
import scipy.sparse as sp

#: Time steps per recording chunk.
CHUNK = 1024


@dataclass(frozen=True)
class Recorded:
    """What a recorded run kept.

    Attributes
    ----------
    maximum, minimum : ndarray (n_out,)
        Envelopes over time of every fixed output.
    history : ndarray (n_hist, n_t)
        Full histories of the fixed outputs ``history_rows``.
    readouts : tuple of ndarray (q, n_t)
        Each step read-out of the displacements.
    extremes : Extremes or None
        The same envelopes with the step of each extreme and the companion values.
    rates : Extremes or None
        Envelopes of the accelerations of the outputs ``rate_rows``.
    rate_history : ndarray (n_rate_hist, n_t)
        Full acceleration histories of the rate rows ``rate_history``.
    """

    maximum: np.ndarray
    minimum: np.ndarray
    history: np.ndarray
    readouts: tuple[np.ndarray, ...]
    extremes: Extremes | None = None
    rates: Extremes | None = None
    rate_history: np.ndarray | None = None


@dataclass(frozen=True)
class Extremes:
    """Envelopes over time of some outputs, with when they occur.

    Attributes
    ----------
    maximum, minimum : ndarray (n,)
    step_of_maximum, step_of_minimum : ndarray of int (n,)
        Time step of the first occurrence of each extreme.
    companion_at_maximum, companion_at_minimum : ndarray (n,)
        Value of each row's companion output at that step (the row itself if none).
    """

    maximum: np.ndarray
    minimum: np.ndarray
    step_of_maximum: np.ndarray
    step_of_minimum: np.ndarray
    companion_at_maximum: np.ndarray
    companion_at_minimum: np.ndarray


class _RunningExtremes:
    """Envelopes of rows of chunks, with the step of each extreme and a companion's value."""

    def __init__(self, n: int, companions: np.ndarray | None = None) -> None:
        self.max, self.min = np.full(n, -np.inf), np.full(n, np.inf)
        self.imax, self.imin = np.zeros(n, dtype=int), np.zeros(n, dtype=int)
        self.at_max, self.at_min = np.full(n, np.nan), np.full(n, np.nan)
        self.companions = np.arange(n) if companions is None else np.asarray(companions, int)

    def update(self, start: int, Y: np.ndarray) -> None:
        """Fold the chunk Y (n, c) of steps ``start ..`` in (first occurrence kept)."""
        if Y.shape[0] == 0 or Y.shape[1] == 0:
            return
        r = np.arange(Y.shape[0])
        for j, best, step, comp, better in (
                (Y.argmax(axis=1), self.max, self.imax, self.at_max, np.greater),
                (Y.argmin(axis=1), self.min, self.imin, self.at_min, np.less)):
            v = Y[r, j]
            b = better(v, best)
            best[b], step[b] = v[b], start + j[b]
            comp[b] = Y[self.companions[b], j[b]]

    def update_steps(self, start: int, Yt: np.ndarray) -> None:
        """:meth:`update` with the chunk time-major, Yt (c, n) (the same result)."""
        if Yt.shape[0] and Yt.shape[1]:
            _fold_steps(Yt, start, self.companions, self.max, self.imax, self.at_max,
                        self.min, self.imin, self.at_min)

    def result(self) -> Extremes:
        """The envelopes so far."""
        return Extremes(self.max, self.min, self.imax, self.imin, self.at_max, self.at_min)


@nb.njit(cache=True)
def _fold_steps(Yt, start, companions, mx, imx, at_mx, mn, imn, at_mn):
    """:meth:`_RunningExtremes.update` on a time-major chunk, in memory order: each row's
    first maximum and minimum of the chunk (NaN as numpy's argmax / argmin: the first NaN)
    replace the running ones if strictly beyond them, with the companion's value there."""
    c, n = Yt.shape
    hi, lo = Yt[0].copy(), Yt[0].copy()
    jh, jl = np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64)
    nan = np.isnan(hi)
    for t in range(1, c):
        for r in range(n):
            if nan[r]:
                continue
            y = Yt[t, r]
            if np.isnan(y):
                nan[r] = True
                hi[r], lo[r], jh[r], jl[r] = y, y, t, t
            elif y > hi[r]:
                hi[r], jh[r] = y, t
            elif y < lo[r]:
                lo[r], jl[r] = y, t
    for r in range(n):
        if hi[r] > mx[r]:
            mx[r], imx[r], at_mx[r] = hi[r], start + jh[r], Yt[jh[r], companions[r]]
        if lo[r] < mn[r]:
            mn[r], imn[r], at_mn[r] = lo[r], start + jl[r], Yt[jl[r], companions[r]]


class SecondDifference:
    """Accelerations of linear outputs ``y = O u`` as the central second difference of their
    displacement history, ``(y_{n+1} − 2 y_n + y_{n−1}) / h²``.

    For Newmark's average-acceleration rule this is exactly ``(a_{n+1} + 2 a_n + a_{n−1}) / 4``
    of the scheme's own accelerations (eliminate v from its two update relations; Zienkiewicz
    & Taylor, The Finite Element Method, vol. 1, §18.3): second-order accurate, and free of
    the step-to-step (Nyquist) oscillation that the rule leaves undamped in the acceleration
    of modes the step does not resolve (a wheel entering over a stiff bearing gave 53 m/s²
    at the support of the straight beam in Newmark's raw a, against 0.2 m/s² at midspan).
    Step 0 uses the rest before the start (y_{−1} = y_0: the run starts from rest), so a
    load present at t = 0 does not inject the raw a₀ = M⁻¹ f₀ of a sudden application;
    the last step takes the backward difference. Chunks of consecutive steps go to
    :meth:`push`; each answer is delayed by one step (step n needs n + 1); :meth:`finish`
    gives the last step.
    """

    def __init__(self, dt: float) -> None:
        self.h2 = float(dt) ** 2
        self.tail = None                    # the last (up to three) displacements
        self.next = 0                       # the next step to answer
        self.seen = 0                       # steps pushed so far

    def push(self, start: int, Y: np.ndarray) -> tuple[int, np.ndarray]:
        """Accelerations ``(first_step, A (r, k))`` of the steps answerable after the chunk
        Y (r, c) of steps ``start ..``."""
        Y = np.asarray(Y, dtype=float)
        first, out = self.next, []
        if self.tail is None:               # at rest before the start: y_{-1} = y_0
            self.tail = Y[:, :1]
        ext = np.concatenate([self.tail, Y], axis=1)
        g0 = start - self.tail.shape[1]             # step of ext[:, 0]
        lo, hi = self.next - g0, ext.shape[1] - 1
        if hi > lo:
            out.append((ext[:, lo + 1:hi + 1] - 2.0 * ext[:, lo:hi] + ext[:, lo - 1:hi - 1])
                       / self.h2)
            self.next = g0 + hi
        self.tail = ext[:, -3:]
        self.seen = start + Y.shape[1]
        return first, (np.concatenate(out, axis=1) if out else np.zeros((Y.shape[0], 0)))

    def finish(self) -> tuple[int, np.ndarray]:
        """The last step's acceleration (backward difference), ``(step, A (r, 0 or 1))``."""
        y = self.tail
        if y is None or self.next >= self.seen:
            return self.next, np.zeros((0 if y is None else y.shape[0], 0))
        if y.shape[1] < 3:                  # a single step: at rest
            return self.next, np.zeros((y.shape[0], 1))
        return self.next, ((y[:, 2] - 2.0 * y[:, 1] + y[:, 0]) / self.h2)[:, None]


class OutputRecorder:
    """Reduce chunks of u_D into envelopes, histories and step read-outs.

    Parameters
    ----------
    fixed : sparse (n_out, n)
        Fixed linear outputs whose envelopes are kept.
    history_rows : ndarray of int (n_hist,)
        Rows of ``fixed`` whose full histories are kept.
    readouts : sequence of objects with ``rows`` (n_t, k) and ``weights`` (n_t, k, q)
        Step read-outs.
    n_t : int
        Number of time points.
    rate_rows : ndarray of int (n_rate,), optional
        Rows of ``fixed`` whose accelerations are enveloped.
    rate_history : ndarray of int, optional
        Positions in ``rate_rows`` whose acceleration histories are kept.
    companions : ndarray of int (n_out,), optional
        Row whose value is kept at the step of each row's extremes (default itself).
    """

    def __init__(self, fixed, history_rows, readouts, n_t: int, *, rate_rows=(),
                 rate_history=(), companions=None) -> None:
        self.fixed = fixed
        fixed = sp.csr_matrix(fixed)
        self.readouts = tuple(readouts)
        used = np.zeros(fixed.shape[1], dtype=bool)
        for rows in [fixed.indices] + [np.asarray(r.rows).ravel() for r in self.readouts]:
            used[rows] = True
        D = np.flatnonzero(used)
        pos = np.full(fixed.shape[1], -1)
        pos[D] = np.arange(D.size)
        self.dofs = D
        self.fixed_D = fixed[:, D].tocsr()
        self.read_pos = [pos[r.rows] for r in self.readouts]
        self.history_rows = np.asarray(history_rows, dtype=int)
        self.rate_rows = np.asarray(rate_rows, dtype=int)
        self.rate_history = np.asarray(rate_history, dtype=int)
        self.rate_D = self.fixed_D[self.rate_rows]
        self._pending: SecondDifference | None = None
        n_out = fixed.shape[0]
        self.n_t = int(n_t)
        self.maximum = np.full(n_out, -np.inf)
        self.minimum = np.full(n_out, np.inf)
        self._extremes = _RunningExtremes(n_out, companions)
        #: Row whose value is kept at each row's extremes (n_out,).
        self.companions = self._extremes.companions
        self._rates = _RunningExtremes(self.rate_rows.size)
        self.history = np.empty((self.history_rows.size, n_t))
        self.rate_hist = np.empty((self.rate_history.size, n_t))
        self.reads = [np.empty((r.weights.shape[2], n_t)) for r in self.readouts]

    @property
    def wants_rates(self) -> bool:
        """True if accelerations are recorded."""
        return self.rate_rows.size > 0

    def consume(self, start: int, U: np.ndarray, A: np.ndarray | None = None,
                rates: SecondDifference | None = None) -> None:
        """Reduce a chunk of displacements u_D (|D|, c) starting at step ``start``.

        Accelerations of the rate rows: from the accelerations ``A`` (|D|, c) of the same
        DOFs, or from the output displacements by ``rates``.
        """
        c = U.shape[1]
        sl = slice(start, start + c)
        Y = self.fixed_D @ U if self.fixed_D.shape[0] else None
        cols = np.arange(c)[:, None]
        reads = [np.einsum("tkq,tk->qt", r.weights[sl], U[pos[sl], cols])
                 for r, pos in zip(self.readouts, self.read_pos, strict=True)]
        Ya = None
        if self.wants_rates:
            if A is not None:
                Ya = self.rate_D @ A
            elif rates is not None:
                first, Yd = rates.push(start, Y[self.rate_rows])
                self._pending = rates
                self._rate_chunk(first, Yd)
        self.consume_outputs(start, Y, reads, Ya)

    def consume_outputs(self, start: int, Y, reads, Ya=None) -> None:
        """Store a chunk of fixed outputs Y (n_out, c), read-outs [(q, c)] and accelerations
        of the rate rows Ya (n_rate, c)."""
        if Y is not None:
            sl = slice(start, start + Y.shape[1])
            np.maximum(self.maximum, Y.max(axis=1), out=self.maximum)
            np.minimum(self.minimum, Y.min(axis=1), out=self.minimum)
            self._extremes.update(start, Y)
            self.history[:, sl] = Y[self.history_rows]
        if Ya is not None:
            self._rate_chunk(start, Ya)
        for out, r in zip(self.reads, reads, strict=True):
            out[:, start:start + r.shape[1]] = r

    def _rate_chunk(self, start: int, Ya: np.ndarray) -> None:
        self._rates.update(start, Ya)
        self.rate_hist[:, start:start + Ya.shape[1]] = Ya[self.rate_history]

    def result(self) -> Recorded:
        """The record of the run."""
        if self._pending is not None:
            last, Ya = self._pending.finish()
            if Ya.shape[1] and last < self.n_t:
                self._rate_chunk(last, Ya)
            self._pending = None
        return Recorded(maximum=self.maximum, minimum=self.minimum, history=self.history,
                        readouts=tuple(self.reads), extremes=self._extremes.result(),
                        rates=self._rates.result() if self.wants_rates else None,
                        rate_history=self.rate_hist if self.wants_rates else None)


class ChunkBuffer:
    """Collect u[D] (and a[D] when given) step by step and pass full chunks to a recorder.

    ``rates``: accelerations from the displacements (:class:`SecondDifference`, then ``a``
    is not read); without it the stepper must give ``a`` at every step.
    """

    def __init__(self, recorder: OutputRecorder, dofs: np.ndarray, n_t: int,
                 chunk: int = CHUNK, rates: SecondDifference | None = None) -> None:
        self.recorder, self.dofs, self.n_t = recorder, dofs, n_t
        self.buf = np.empty((dofs.size, min(chunk, n_t)))
        self.abuf = None
        self.rates = rates
        self.start = 0

    def put(self, i: int, u: np.ndarray, a: np.ndarray | None = None) -> None:
        """Store step i's displacements (and accelerations); steps must come in order."""
        j = i - self.start
        self.buf[:, j] = u[self.dofs]
        if self.recorder.wants_rates and a is not None and self.rates is None:
            if self.abuf is None:
                self.abuf = np.empty_like(self.buf)
            self.abuf[:, j] = a[self.dofs]
        if j == self.buf.shape[1] - 1 or i == self.n_t - 1:
            A = None if self.abuf is None else self.abuf[:, :j + 1]
            self.recorder.consume(self.start, self.buf[:, :j + 1], A, self.rates)
            self.start = i + 1


def sparse_column(F: sp.csc_matrix, i: int, n: int) -> np.ndarray:
    """Column i of a CSC matrix as a dense (n,) vector (faster than slicing)."""
    f = np.zeros(n)
    p0, p1 = F.indptr[i], F.indptr[i + 1]
    f[F.indices[p0:p1]] = F.data[p0:p1]
    return f
