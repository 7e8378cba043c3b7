"""The bridge's transient response to a moving load, recorded without storing u(t).

A run needs few things from the displacement history: envelopes (max/min
over time) and a few full histories of fixed linear outputs ``O u`` (section
forces and deck motions at chosen stations), and the deck motion under the
moving vehicle, read by operators that change with the step
(:class:`~bridgedyn.coupling.deck_operators.StepOperator`). Storing u for
every step (n_free x n_t) is avoided: the displacements of the DOFs the
outputs need (the set D, the deck) are produced in chunks of time steps and
reduced at once.

Two integrators share the recording:

* ``"newmark"``: :class:`bridgedyn.solvers.newmark.Newmark` on the full
  model (its effective stiffness factorised once, in the constructor),
  stepped here;
* ``"modal"``: :class:`bridgedyn.solvers.modal_superposition.ModalSuperposition`,
  all modal equations integrated at once, then
  ``u_D = Φ_D q + R_DS f_S`` per chunk (R the residual flexibility, S the
  loaded DOFs).

A :class:`BridgeSolver` is built once per speed run (one dt) and reused by
every iteration. Units: kN, m, s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.signal as sig
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg.blas import dsbmv
from scipy.linalg.lapack import dpbtrs

from bridgedyn.coupling.deck_operators import StepOperator
from bridgedyn.errors import InputError
from bridgedyn.solvers.banded_newmark import banded_or_none
from bridgedyn.solvers.modal_superposition import ModalSuperposition, residual_lag_filter
from bridgedyn.solvers.newmark import Newmark

#: Time steps per recording chunk.
CHUNK = 1024


@dataclass(frozen=True)
class Recorded:
    """What a bridge run keeps.

    Attributes
    ----------
    maximum, minimum : ndarray (n_out,)
        Envelopes over time of every fixed output.
    history : ndarray (n_hist, n_t)
        Full histories of the fixed outputs ``history_rows``.
    readouts : tuple of ndarray (q, n_t)
        Each step operator's read-out of the displacements.
    """

    maximum: np.ndarray
    minimum: np.ndarray
    history: np.ndarray
    readouts: tuple[np.ndarray, ...]


class BridgeSolver:
    """Integrate ``M a + C v + K u = F(t)`` for one dt and record outputs.

    Parameters
    ----------
    K, M : sparse (n, n)
        Stiffness and mass of the free DOFs.
    C : sparse (n, n)
        Rayleigh damping ``a0 M + a1 K`` (direct integration).
    rayleigh : (a0, a1)
        Its coefficients (modal integration).
    modes : ModalResult-like
        Mass-normalised modes (``omega``, ``phi``) for the modal integrator.
    dt : float
        Time step [s].
    integrator : {"newmark", "modal"}
    beta, gamma, alpha : float or None
        Newmark / HHT parameters.
    static_correction : bool
        Residual-flexibility correction of the modal integrator.
    """

    def __init__(self, K, M, C, rayleigh, modes, dt: float, *, integrator: str = "newmark",
                 beta=None, gamma=None, alpha: float = 0.0, static_correction: bool = True,
                 k_inverse_columns=None) -> None:
        self.n = K.shape[0]
        self.dt = float(dt)
        self.integrator = integrator
        # K^-1[:, S] provider (a bridge cache's, shared by the speeds), else our own.
        self._k_inverse_columns = k_inverse_columns
        if integrator == "newmark":
            self._banded = banded_or_none(M, C, K, dt, beta=beta, gamma=gamma, alpha=alpha)
            self._nm = None if self._banded is not None else \
                Newmark(M, C, K, dt, beta=beta, gamma=gamma, alpha=alpha)
        elif integrator == "modal":
            self._ms = ModalSuperposition(K, M, modes, tuple(rayleigh), dt,
                                          static_correction=False)
            self._static_correction = bool(static_correction)
            self._phi = np.asarray(modes.phi)
            self._omega = np.asarray(modes.omega)
            self._out_cache: dict = {}
            self._K = K
            self._lag = float(rayleigh[1])   # see ModalSuperposition: static_lag
        else:
            raise InputError("analysis.integrator", integrator, "'newmark' or 'modal'")

    # ------------------------------------------------------------------ helpers
    def _residual(self, D: np.ndarray, S: np.ndarray) -> np.ndarray:
        """R[D, S] = K^-1[D, S] − Φ_D Ω^-2 Φ_Sᵀ."""
        if self._k_inverse_columns is None:
            lu = spla.splu(sp.csc_matrix(self._K))
            E = np.zeros((self.n, S.size))
            E[S, np.arange(S.size)] = 1.0
            X = np.hstack([lu.solve(E[:, j:j + 64]) for j in range(0, S.size, 64)])
        else:
            X = self._k_inverse_columns(S)
        return X[D] - (self._phi[D] / self._omega ** 2) @ self._phi[S].T

    # ---------------------------------------------------------------------- run
    def run(self, F: sp.csc_matrix, fixed: sp.csr_matrix, history_rows: np.ndarray,
            readouts: tuple[StepOperator, ...] = ()) -> Recorded:
        """Integrate from rest under the load history F (n, n_t) and record.

        Parameters
        ----------
        F : sparse (n, n_t)
            Free-DOF loads [kN, kN·m].
        fixed : sparse (n_out, n)
            Fixed linear outputs whose envelopes are kept.
        history_rows : ndarray of int (n_hist,)
            Rows of ``fixed`` whose full histories are kept.
        readouts : tuple of StepOperator
            Time-varying read-outs (q, n_t) each.
        """
        F = sp.csc_matrix(F)
        F.sum_duplicates()
        n_t = F.shape[1]
        fixed_in = fixed
        fixed = sp.csr_matrix(fixed)
        D = np.unique(np.concatenate([fixed.indices] + [r.rows.ravel() for r in readouts]
                                     + [np.zeros(0, dtype=int)])).astype(int)
        pos = np.full(self.n, -1)
        pos[D] = np.arange(D.size)
        fixed_D = fixed[:, D].tocsr()
        read_pos = [pos[r.rows] for r in readouts]
        n_out = fixed.shape[0]
        rec = _Recorder(fixed_D, np.asarray(history_rows, dtype=int), read_pos, readouts,
                        n_out, n_t)
        rec.fixed = fixed_in
        if self.integrator == "newmark":
            self._run_newmark(F, D, rec)
        else:
            self._run_modal(F, D, rec)
        return rec.result()

    def _run_newmark(self, F: sp.csc_matrix, D: np.ndarray, rec: _Recorder) -> None:
        nm = self._nm
        n, n_t = self.n, F.shape[1]
        if self._banded is not None:
            # Work in the banded solver's renumbering: row i of the state is DOF perm[i].
            nm = self._banded
            inv = np.empty(n, dtype=int)
            inv[nm.perm] = np.arange(n)
            F = sp.csc_matrix(F[nm.perm])
            D = inv[D]
        def column(i: int, P=F) -> np.ndarray:
            f = np.zeros(n)
            p0, p1 = P.indptr[i], P.indptr[i + 1]
            f[P.indices[p0:p1]] = P.data[p0:p1]
            return f

        u = np.zeros(n)
        v = np.zeros(n)
        f = column(0)
        a = nm.initial_acceleration(u, v, f) if f.any() else np.zeros(n)
        buf = np.empty((D.size, min(CHUNK, n_t)))
        buf[:, 0] = 0.0
        two = self._banded.two_step() if self._banded is not None else None
        if two is None or n_t < 3:
            start = 0
            for i in range(n_t):
                if i > 0:
                    f_next = column(i)
                    u, v, a = nm.step(u, v, a, f, f_next)
                    f = f_next
                j = i - start
                buf[:, j] = u[D]
                if j == buf.shape[1] - 1 or i == n_t - 1:
                    rec.consume(start, buf[:, :j + 1])
                    start = i + 1
            return
        # Step 1 by the three-vector form, then the displacement-only recurrence.
        u_prev = u
        u, _, _ = nm.step(u, v, a, f, column(1))
        buf[:, 1] = u[D]
        chol, B1, B2, (w1, w0, wm) = two
        bw = nm.bandwidth
        # G[:, i] = h² (β f_i + c1 f_{i-1} + c2 f_{i-2}), the load term of step i.
        G = sp.csc_matrix(F * w1 + F @ (sp.diags(np.ones(n_t - 1), 1, shape=(n_t, n_t)) * w0)
                          + F @ (sp.diags(np.ones(n_t - 2), 2, shape=(n_t, n_t)) * wm))
        start = 0
        for i in range(2, n_t):
            rhs = dsbmv(bw, 1.0, B1, u)
            rhs = dsbmv(bw, 1.0, B2, u_prev, beta=1.0, y=rhs, overwrite_y=1)
            p0, p1 = G.indptr[i], G.indptr[i + 1]
            rhs[G.indices[p0:p1]] += G.data[p0:p1]
            u_prev = u
            u, _ = dpbtrs(chol, rhs, overwrite_b=1)
            j = i - start
            buf[:, j] = u[D]
            if j == buf.shape[1] - 1 or i == n_t - 1:
                rec.consume(start, buf[:, :j + 1])
                start = i + 1

    def _run_modal(self, F: sp.csc_matrix, D: np.ndarray, rec: _Recorder) -> None:
        """Outputs straight from the modal coordinates, chunk by chunk.

        Fixed outputs: ``Y = (O Φ) q + (O R_S) f_S``; read-outs: the rows they need,
        ``Φ[rows] q + R[rows, S] f_S`` with the few loaded DOFs of each step.
        """
        ms = self._ms
        n_t = F.shape[1]
        Q = ms.modal_response(ms.modal_load(F))[0]
        S = np.flatnonzero(np.diff(sp.csr_matrix(F).indptr))
        correct = self._static_correction and S.size > 0
        # The same output operator object in every iteration: compare it by identity
        # (kept referenced in the cache, so its id cannot be reused).
        key = (D.tobytes(), S.tobytes(), correct)
        if self._out_cache.get("key") != key or self._out_cache.get("fixed") is not rec.fixed:
            A = np.asarray(rec.fixed_D @ self._phi[D]) if rec.fixed_D.shape[0] else None
            R_DS = self._residual(D, S) if correct else None
            B = np.asarray(rec.fixed_D @ R_DS) if (correct and A is not None) else None
            self._out_cache = {"key": key, "fixed": rec.fixed, "A": A, "B": B, "R_DS": R_DS}
        A, B, R_DS = (self._out_cache[k] for k in ("A", "B", "R_DS"))
        phi_D = self._phi[D]
        # Loaded DOFs of each step as positions in S, padded (value 0).
        posS = np.full(self.n, 0)
        posS[S] = np.arange(S.size)
        counts = np.diff(F.indptr)
        kL = int(counts.max()) if counts.size else 0
        Lpos = np.zeros((n_t, kL), dtype=int)
        Lval = np.zeros((n_t, kL))
        if kL:
            col = np.repeat(np.arange(n_t), counts)
            slot = np.arange(F.indices.size) - np.repeat(F.indptr[:-1], counts)
            Lpos[col, slot] = posS[F.indices]
            Lval[col, slot] = F.data
        F_S = sp.csr_matrix(F)[S].tocsc() if correct else None
        lag = residual_lag_filter(self._lag, self.dt) if correct else None
        zi = None
        for start in range(0, n_t, CHUNK):
            stop = min(start + CHUNK, n_t)
            sl = slice(start, stop)
            Y = None
            if A is not None:
                Y = A @ Q[:, sl]
                if B is not None:
                    Yr = np.asarray((F_S[:, sl].T @ B.T).T)
                    if zi is None:
                        zi = Yr[:, :1] * lag[2]
                    Yr, zi = sig.lfilter(lag[0], lag[1], Yr, axis=1, zi=zi)
                    Y += Yr
            reads = []
            for r, pos in zip(rec.readouts, rec.read_pos, strict=True):
                rows = pos[sl]                                          # (c, k) into D
                u = np.einsum("tkm,mt->tk", phi_D[rows], Q[:, sl])
                if R_DS is not None and kL:
                    Rb = R_DS[rows[:, :, None], Lpos[sl][:, None, :]]   # (c, k, kL)
                    u += np.einsum("tkj,tj->tk", Rb, Lval[sl])
                reads.append(np.einsum("tkq,tk->qt", r.weights[sl], u))
            rec.consume_outputs(start, Y, reads)


class _Recorder:
    """Reduce chunks of u_D into envelopes, histories and read-outs."""

    def __init__(self, fixed_D, history_rows, read_pos, readouts, n_out, n_t) -> None:
        self.fixed_D = fixed_D
        self.history_rows = history_rows
        self.read_pos = read_pos
        self.readouts = readouts
        self.maximum = np.full(n_out, -np.inf)
        self.minimum = np.full(n_out, np.inf)
        self.history = np.empty((history_rows.size, n_t))
        self.reads = [np.empty((r.weights.shape[2], n_t)) for r in readouts]
        self.fixed = None

    def consume(self, start: int, U: np.ndarray) -> None:
        """Reduce a chunk of displacements u_D (|D|, c) starting at step ``start``."""
        c = U.shape[1]
        sl = slice(start, start + c)
        Y = self.fixed_D @ U if self.fixed_D.shape[0] else None
        cols = np.arange(c)[:, None]
        reads = [np.einsum("tkq,tk->qt", r.weights[sl], U[pos[sl], cols])
                 for r, pos in zip(self.readouts, self.read_pos, strict=True)]
        self.consume_outputs(start, Y, reads)

    def consume_outputs(self, start: int, Y, reads) -> None:
        """Store a chunk of fixed outputs Y (n_out, c) and read-outs [(q, c)]."""
        if Y is not None:
            sl = slice(start, start + Y.shape[1])
            np.maximum(self.maximum, Y.max(axis=1), out=self.maximum)
            np.minimum(self.minimum, Y.min(axis=1), out=self.minimum)
            self.history[:, sl] = Y[self.history_rows]
        for out, r in zip(self.reads, reads, strict=True):
            out[:, start:start + r.shape[1]] = r

    def result(self) -> Recorded:
        return Recorded(maximum=self.maximum, minimum=self.minimum, history=self.history,
                        readouts=tuple(self.reads))
