"""Deck load and read-out operators at many stations at once (vectorised).

:meth:`BridgeModel.load_operator` answers for one station; a run needs it at
every time step (thousands). :class:`DeckOperators` builds the same
operators for a whole array of stations in a few vectorised operations and
stores them as a :class:`StepOperator`: for step i a short list of free DOFs
``rows[i]`` (padded) and the weights ``weights[i]`` (k, q), so that

* the load vector of a generalised force g_i (q,) is ``Σ_k e_rows[i,k] (weights[i,k] @ g_i)``,
* the read-out of the displacements is ``weights[i].T @ u[rows[i]]``.

The construction reproduces :meth:`BridgeModel.load_operator` (the tests
compare them): "node" puts the force on the deck node nearest the station
in the same span with the deck frame *at the station*; "consistent" uses the
shape functions of the deck element under the station. Units: kN, kN·m, m, rad.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.sparse as sp

from bridgedyn.bridge.element import shape_matrix
from bridgedyn.errors import InputError


@dataclass(frozen=True)
class StepOperator:
    """A sparse (n_free, q) operator that changes with the time step.

    Attributes
    ----------
    rows : ndarray of int (n_t, k)
        Free DOFs touched at each step (padded with DOF 0 and zero weights).
    weights : ndarray (n_t, k, q)
    n_free : int
    active : ndarray of bool (n_t,)
        False where the operator is zero (the point is off the deck).
    """

    rows: np.ndarray
    weights: np.ndarray
    n_free: int
    active: np.ndarray

    @property
    def n_t(self) -> int:
        """Number of steps."""
        return self.rows.shape[0]

    def load(self, g: np.ndarray) -> sp.csc_matrix:
        """Load history (n_free, n_t) of the generalised forces g (q, n_t), sparse."""
        vals = np.einsum("tkq,qt->tk", self.weights, g)
        cols = np.broadcast_to(np.arange(self.n_t)[:, None], self.rows.shape)
        return sp.csc_matrix((vals.ravel(), (self.rows.ravel(), cols.ravel())),
                             shape=(self.n_free, self.n_t))

    def combine(self, g: np.ndarray) -> StepOperator:
        """The scalar read-out operator ``weights @ g`` (q=1) for fixed g (q,) or (q, n_t)."""
        g = np.asarray(g, dtype=float)
        w = self.weights @ g if g.ndim == 1 else np.einsum("tkq,qt->tk", self.weights, g)
        return StepOperator(self.rows, w[:, :, None], self.n_free, self.active)

    def read(self, U_rows: np.ndarray, t_index: np.ndarray | None = None) -> np.ndarray:
        """Read-out (q, n) from displacements gathered at ``rows`` (n, k)."""
        w = self.weights if t_index is None else self.weights[t_index]
        return np.einsum("tkq,tk->qt", w, U_rows)


def _blockdiag_rt(R: np.ndarray) -> np.ndarray:
    """(n, 6, 6) block-diag(Rᵀ, Rᵀ): deck-frame [F, M] -> global [F, M]."""
    out = np.zeros((R.shape[0], 6, 6))
    Rt = np.transpose(R, (0, 2, 1))
    out[:, :3, :3] = Rt
    out[:, 3:, 3:] = Rt
    return out


class DeckOperators:
    """Load / read-out operators of a :class:`BridgeModel` deck at arrays of stations.

    Build once per bridge (it caches the per-node and per-element pieces and
    the section-force operators at the deck nodes).
    """

    def __init__(self, bridge) -> None:
        self.bridge = bridge
        asm = bridge.assembly
        self.n_free = asm.n_free
        T = sp.csr_matrix(asm.T)
        self._T = T
        self._starts = np.array([a for a, _ in bridge.spans])
        self._node_cache: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._ys: tuple[np.ndarray, np.ndarray] | None = None

    # -------------------------------------------------------------- helpers
    def _span_of(self, s: np.ndarray) -> np.ndarray:
        return np.clip(np.searchsorted(self._starts, s, side="right") - 1, 0,
                       len(self._starts) - 1)

    def _free_rows(self, full_dofs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Free DOFs reached from full DOFs and the dense block T[full_dofs][:, free]."""
        sub = self._T[full_dofs]
        cols = np.unique(sub.indices)
        return cols, sub[:, cols].toarray()

    def _node_pieces(self, node: int) -> tuple[np.ndarray, np.ndarray]:
        if node not in self._node_cache:
            self._node_cache[node] = self._free_rows(6 * node + np.arange(6))
        return self._node_cache[node]

    def nearest_node(self, s: np.ndarray) -> np.ndarray:
        """Index into ``deck_nodes`` of the node carrying a "node" load at each station."""
        b = self.bridge
        span = self._span_of(s)
        out = np.empty(s.size, dtype=int)
        tol = 1e-9 * b.deck_length
        for k in np.unique(span):
            cand = np.flatnonzero(b.deck_node_span == k)
            end = np.flatnonzero(np.isclose(b.deck_stations, b.spans[k][1], atol=tol))[:1]
            cand = np.union1d(cand, end)
            sel = span == k
            d = np.abs(b.deck_stations[cand][None, :] - s[sel][:, None])
            out[sel] = cand[np.argmin(d, axis=1)]
        return out

    def element_under(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Position in ``deck_elements`` of the element under each station, distance from node i."""
        b = self.bridge
        st = b.deck_element_stations
        el_span = self._span_of(st.mean(axis=1))
        span = self._span_of(s)
        j = np.empty(s.size, dtype=int)
        for k in np.unique(span):
            in_span = np.flatnonzero(el_span == k)
            sel = span == k
            j[sel] = in_span[np.clip(np.searchsorted(st[in_span, 0], s[sel], side="right") - 1,
                                     0, in_span.size - 1)]
        frac = np.clip((s - st[j, 0]) / (st[j, 1] - st[j, 0]), 0.0, 1.0)
        return j, frac * b.frame.lengths[b.deck_elements[j]]

    # ------------------------------------------------------------ operators
    def at(self, stations, mode: Literal["node", "consistent"] = "node") -> StepOperator:
        """Operators at each station (n,); stations off the deck give zero operators.

        Column order of the generalised force: [Fx, Fy, Fz, Mx, My, Mz] in the
        deck frame at the station [kN, kN·m].
        """
        b = self.bridge
        s_all = np.asarray(stations, dtype=float).ravel()
        active = (s_all >= 0.0) & (s_all <= b.deck_length)
        s = np.clip(s_all, 0.0, b.deck_length)
        R = b.alignment.frame(s)                                # (n, 3, 3)
        P = _blockdiag_rt(R)                                    # deck -> global
        n = s.size
        if mode == "node":
            idx = self.nearest_node(s)
            nodes = b.deck_nodes[idx]
            pieces = {int(nd): self._node_pieces(int(nd)) for nd in np.unique(nodes)}
            k = max(p[0].size for p in pieces.values())
            rows = np.zeros((n, k), dtype=int)
            W = np.zeros((n, k, 6))
            for nd, (cols, Tb) in pieces.items():
                sel = np.flatnonzero(nodes == nd)
                rows[sel, :cols.size] = cols
                # free load = Tbᵀ (global [F, M] at the node) = Tbᵀ P g
                W[sel, :cols.size, :] = np.einsum("ic,nij->ncj", Tb, P[sel])
        elif mode == "consistent":
            j, a = self.element_under(s)
            els = b.deck_elements[j]
            asm = b.assembly
            per = {}
            for e in np.unique(els):
                per[int(e)] = self._free_rows(asm.element_dofs[e])
            k = max(p[0].size for p in per.values())
            rows = np.zeros((n, k), dtype=int)
            W = np.zeros((n, k, 6))
            for e, (cols, Tb) in per.items():
                sel = np.flatnonzero(els == e)
                lam = asm.rotations[e]
                N = shape_matrix(a[sel], float(b.frame.lengths[e]))          # (m, 6, 12)
                if N.ndim == 2:
                    N = N[None]
                L6 = np.zeros((6, 6))
                L6[:3, :3] = L6[3:, 3:] = lam                  # global -> local
                L12 = np.kron(np.eye(4), lam)                  # its transpose: local -> global
                # free = Tbᵀ L12ᵀ Nᵀ L6 P g
                chain = np.einsum("ij,mjk->mik", L6, P[sel])   # (m, 6, 6)
                f_loc = np.einsum("mri,mrq->miq", N, chain)    # (m, 12, 6)
                f_glob = np.einsum("ij,miq->mjq", L12, f_loc)  # (m, 12, 6)
                rows[sel, :cols.size] = cols
                W[sel, :cols.size, :] = np.einsum("ic,miq->mcq", Tb, f_glob)
        else:
            raise InputError("load_mode", mode, "'node' or 'consistent' (or 'wheels' for a run)")
        W[~active] = 0.0
        return StepOperator(rows=rows, weights=W, n_free=self.n_free, active=active)

    def geometry(self, stations) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Superelevation φ [rad], signed radius [m] and centroid depth y_s [m] at stations.

        Stations off the deck take the values at the nearer deck end; y_s is
        interpolated linearly between the deck nodes (it varies slowly).
        """
        b = self.bridge
        s = np.clip(np.asarray(stations, dtype=float), 0.0, b.deck_length)
        flat = s.ravel()
        if self._ys is None:
            st = np.asarray(b.deck_stations, dtype=float)
            ys = np.array([b.deck_point(float(x)).centroid_height for x in st])
            order = np.argsort(st, kind="stable")
            self._ys = (st[order], ys[order])
        phi = b.alignment.superelevation_angle(flat).reshape(s.shape)
        radius = b.alignment.radius(flat).reshape(s.shape)
        ys = np.interp(flat, *self._ys).reshape(s.shape)
        return phi, radius, ys

    # ------------------------------------------------------- section forces
    def section_forces(self, stations) -> sp.csr_matrix:
        """Stacked section-force operators, sparse (6 n_s, n_free): rows 6 i .. 6 i + 5."""
        ops = [self.bridge.section_force_operator(float(s)) for s in np.atleast_1d(stations)]
        return sp.vstack(ops).tocsr()

    def node_motion(self) -> sp.csr_matrix:
        """Motion of every deck node, (6 n_deck, n_free): [ux, uy, uz, rx, ry, rz] in the
        deck frame at the node's station (rows 6 i .. 6 i + 5 for ``deck_nodes[i]``)."""
        b = self.bridge
        R = b.alignment.frame(np.asarray(b.deck_stations, dtype=float))
        P = _blockdiag_rt(R)
        rr, cc, vv = [], [], []
        for i, nd in enumerate(b.deck_nodes):
            cols, Tb = self._node_pieces(int(nd))
            W = Tb.T @ P[i]                                   # (k, 6)
            rr.append(np.repeat(6 * i + np.arange(6)[None, :], cols.size, axis=0).ravel())
            cc.append(np.repeat(cols, 6))
            vv.append(W.ravel())
        return sp.csr_matrix((np.concatenate(vv), (np.concatenate(rr), np.concatenate(cc))),
                             shape=(6 * len(b.deck_nodes), self.n_free))

    def deck_motion(self, stations, mode: Literal["node", "consistent"] = "consistent"
                    ) -> sp.csr_matrix:
        """Stacked read-out operators (6 n_s, n_free): [ux, uy, uz, rx, ry, rz] (deck frame)."""
        op = self.at(np.atleast_1d(stations), mode)
        n_s, k = op.rows.shape
        rr = np.repeat(np.arange(n_s)[:, None, None] * 6 + np.arange(6)[None, None, :], k, axis=1)
        cc = np.broadcast_to(op.rows[:, :, None], rr.shape)
        return sp.csr_matrix((op.weights.ravel(), (rr.ravel(), cc.ravel())),
                             shape=(6 * n_s, self.n_free))
