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
from functools import cached_property
from typing import Literal

import numpy as np
import scipy.sparse as sp

from bridgedyn.bridge.element import SHAPE_ENTRIES, shape_nonzeros, transformation
from bridgedyn.bridge.frame import gravity_end_loads
from bridgedyn.coupling.deck_kernels import consistent_weights, node_weights, step_products
from bridgedyn.errors import InputError
from bridgedyn.units import G as GRAVITY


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
        vals = step_products(self.weights, np.ascontiguousarray(g, dtype=float))
        # Column t holds step t's k entries: CSC directly (duplicates, i.e. the padding on
        # DOF 0, summed and the rows sorted: the canonical matrix a COO build gives).
        k = self.rows.shape[1]
        F = sp.csc_matrix((vals.ravel(), self.rows.ravel(), np.arange(0, self.n_t * k + 1, k)),
                          shape=(self.n_free, self.n_t))
        F.sum_duplicates()
        return F

    def combine(self, g: np.ndarray) -> StepOperator:
        """The scalar read-out operator ``weights @ g`` (q=1) for fixed g (q,) or (q, n_t)."""
        g = np.asarray(g, dtype=float)
        w = self.weights @ g if g.ndim == 1 else np.einsum("tkq,qt->tk", self.weights, g)
        return StepOperator(self.rows, w[:, :, None], self.n_free, self.active)

    def read(self, U_rows: np.ndarray, t_index: np.ndarray | None = None) -> np.ndarray:
        """Read-out (q, n) from displacements gathered at ``rows`` (n, k)."""
        w = self.weights if t_index is None else self.weights[t_index]
        return np.einsum("tkq,tk->qt", w, U_rows)


def _cut_matrices(a: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """(m, 6, 12): local end forces -> the local section resultant at ``a`` from node i
    (model._cut of the end-i forces inside the element, the end-j forces at a >= L)."""
    C = np.zeros((a.size, 6, 12))
    inside = a < lengths
    C[inside, :, :6] = -np.eye(6)
    C[inside, 4, 2] = -a[inside]            # e_x × F = [0, −F_z, F_y], times a
    C[inside, 5, 1] = a[inside]
    C[~inside, :, 6:] = np.eye(6)
    return C


def _blockdiag_rt(R: np.ndarray) -> np.ndarray:
    """(n, 6, 6) block-diag(Rᵀ, Rᵀ): deck-frame [F, M] -> global [F, M]."""
    out = np.zeros((R.shape[0], 6, 6))
    Rt = np.transpose(R, (0, 2, 1))
    out[:, :3, :3] = Rt
    out[:, 3:, 3:] = Rt
    return out


def _present(span: np.ndarray) -> np.ndarray:
    """The spans (small non-negative ints) present in ``span``, ascending: ``np.unique``'s
    answer by counting instead of sorting tens of thousands of stations."""
    return np.flatnonzero(np.bincount(span)) if span.size else span


@dataclass(frozen=True)
class _Blocks:
    """Free DOFs reached from rows of full DOFs: ``cols`` (m, k) padded with DOF 0,
    ``dense`` (m, r, k) the blocks of T there (zero in the padding), ``n_cols`` (m,)."""

    cols: np.ndarray
    dense: np.ndarray
    n_cols: np.ndarray


#: Rows and columns of the entries of the shape matrix that can be non-zero.
_SHAPE_NONZERO = tuple(np.array([e[k] for e in SHAPE_ENTRIES], dtype=np.int64) for k in (0, 1))


class DeckOperators:
    """Load / read-out operators of a :class:`BridgeModel` deck at arrays of stations.

    Build once per bridge: it keeps the per-node and per-element pieces (the free DOFs
    each deck node and deck element reaches through the constraints, with the dense
    blocks of T) and the elements' gravity end loads, and builds the operators of any
    array of stations from them in a few vectorised operations.
    """

    def __init__(self, bridge) -> None:
        self.bridge = bridge
        asm = bridge.assembly
        self.n_free = asm.n_free
        T = sp.csr_matrix(asm.T)
        self._T = T
        self._starts = np.array([a for a, _ in bridge.spans])
        self._ys: tuple[np.ndarray, np.ndarray] | None = None

    # -------------------------------------------------------------- helpers
    def _span_of(self, s: np.ndarray) -> np.ndarray:
        return np.clip(np.searchsorted(self._starts, s, side="right") - 1, 0,
                       len(self._starts) - 1)

    def span_of(self, stations) -> np.ndarray:
        """0-based span of each station on the deck (:meth:`BridgeModel.span_of`, all at
        once: a support station belongs to the span ahead)."""
        b = self.bridge
        s = np.atleast_1d(np.asarray(stations, dtype=float))
        tol = 1e-9 * b.deck_length
        bad = (s < -tol) | (s > b.deck_length + tol)
        if np.any(bad):
            raise InputError("station", float(s[bad][0]),
                             f"must lie on the deck, 0..{b.deck_length:g} m")
        return self._span_of(np.clip(s, 0.0, b.deck_length))

    def _blocks(self, full_dofs: np.ndarray) -> _Blocks:
        """The free DOFs reached from each row of full DOFs (m, r) and the dense blocks
        T[full_dofs[b]][:, cols[b]] (m, r, k), all blocks at once."""
        m, r = full_dofs.shape
        sub = self._T[full_dofs.ravel()]
        counts = np.diff(sub.indptr)
        row = np.repeat(np.arange(m * r), counts)
        block = row // r
        key = block * self.n_free + sub.indices
        uk, pos = np.unique(key, return_inverse=True)
        ub = uk // self.n_free
        first = np.searchsorted(ub, np.arange(m))
        rank = np.arange(uk.size) - first[ub]
        n_cols = np.bincount(ub, minlength=m)
        k = max(int(n_cols.max()) if m else 0, 1)
        cols = np.zeros((m, k), dtype=int)
        cols[ub, rank] = uk % self.n_free
        dense = np.zeros((m, r, k))
        np.add.at(dense, (block, row % r, rank[pos]), sub.data)
        return _Blocks(cols, dense, n_cols)

    @cached_property
    def _node_blocks(self) -> _Blocks:
        """:meth:`_blocks` of every deck node's six DOFs (``deck_nodes`` order)."""
        nodes = np.asarray(self.bridge.deck_nodes, dtype=int)
        return self._blocks(6 * nodes[:, None] + np.arange(6)[None, :])

    @cached_property
    def _element_blocks(self) -> _Blocks:
        """:meth:`_blocks` of every deck element's twelve DOFs (``deck_elements`` order)."""
        b = self.bridge
        return self._blocks(b.assembly.element_dofs[np.asarray(b.deck_elements, dtype=int)])

    @cached_property
    def _element_rotations(self) -> np.ndarray:
        """Direction cosines of every deck element (n_deck_el, 3, 3)."""
        b = self.bridge
        return np.ascontiguousarray(b.assembly.rotations[np.asarray(b.deck_elements, dtype=int)])

    @cached_property
    def _element_loads(self) -> np.ndarray:
        """Per deck element: free loads of its local end forces, (n_deck_el, 12, k):
        (Tbᵀ Λᵀ)ᵀ (consistent loads in local axes -> free DOFs), stored with the free DOFs
        last so that the compiled kernel runs along them."""
        b = self.bridge
        lam = b.assembly.rotations[np.asarray(b.deck_elements, dtype=int)]     # (m, 3, 3)
        blk = self._element_blocks
        # Tbᵀ Λᵀ: (k, 12) with Λ = diag(λ, λ, λ, λ), one node-triple at a time.
        Tb = blk.dense.reshape(lam.shape[0], 4, 3, -1)
        E = np.einsum("mgic,mji->mcgj", Tb, lam).reshape(lam.shape[0], -1, 12)
        return np.ascontiguousarray(np.transpose(E, (0, 2, 1)))

    def nearest_node(self, s: np.ndarray) -> np.ndarray:
        """Index into ``deck_nodes`` of the node carrying a "node" load at each station."""
        b = self.bridge
        span = self._span_of(s)
        out = np.empty(s.size, dtype=int)
        tol = 1e-9 * b.deck_length
        for k in _present(span):
            cand = np.flatnonzero(b.deck_node_span == k)
            end = np.flatnonzero(np.isclose(b.deck_stations, b.spans[k][1], atol=tol))[:1]
            cand = np.union1d(cand, end)
            sel = span == k
            st = b.deck_stations[cand]
            # Nearest of the sorted candidates: the one below or above each station.
            order = np.argsort(st, kind="stable")
            st, cand = st[order], cand[order]
            hi = np.clip(np.searchsorted(st, s[sel], side="left"), 0, st.size - 1)
            lo = np.clip(hi - 1, 0, st.size - 1)
            d_lo, d_hi = np.abs(st[lo] - s[sel]), np.abs(st[hi] - s[sel])
            # argmin's first-index rule on a tie: the lower candidate in the original order.
            pick = np.where(d_lo < d_hi, lo, np.where(d_hi < d_lo, hi, np.minimum(lo, hi)))
            out[sel] = cand[pick]
        return out

    def element_under(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Position in ``deck_elements`` of the element under each station, distance from node i."""
        b = self.bridge
        st = b.deck_element_stations
        el_span = self._span_of(st.mean(axis=1))
        span = self._span_of(s)
        j = np.empty(s.size, dtype=int)
        for k in _present(span):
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
        # The rows of every step (those off the deck: of the nearer deck end, zero weights,
        # so that the loaded DOFs are the same whatever the run-up), the weights only of
        # the steps on the deck (a quarter of a run's steps are on the approach or after).
        on = np.flatnonzero(active)
        R = b.alignment.frame(s[on])                           # (n_on, 3, 3), deck frame rows
        if mode == "node":
            idx = self.nearest_node(s)
            blk = self._node_blocks
            k = int(blk.n_cols[idx].max())
            rows = blk.cols[idx, :k]
            # free load = Tbᵀ (global [F, M] at the node) = Tbᵀ diag(Rᵀ, Rᵀ) g
            W = np.zeros((s.size, k, 6))
            node_weights(on, idx[on], blk.dense, R, W)
        elif mode == "consistent":
            j, a = self.element_under(s)
            blk = self._element_blocks
            k = int(blk.n_cols[j].max())
            rows = blk.cols[j, :k]
            j, a = j[on], a[on]
            # free = Tbᵀ Λᵀ Nᵀ diag(λ Rᵀ, λ Rᵀ) g   (N: the element's shape functions)
            L = b.frame.lengths[b.deck_elements[j]]
            W = np.zeros((s.size, k, 6))
            consistent_weights(on, j, shape_nonzeros(a / L, 1.0), L, *_SHAPE_NONZERO,
                               self._element_loads, self._element_rotations, R, W)
        else:
            raise InputError("load_mode", mode, "'node' or 'consistent' (or 'wheels' for a run)")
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
            ys = np.array([b.centroid_height(float(x)) for x in st])
            order = np.argsort(st, kind="stable")
            self._ys = (st[order], ys[order])
        phi = b.alignment.superelevation_angle(flat).reshape(s.shape)
        radius = b.alignment.radius(flat).reshape(s.shape)
        ys = np.interp(flat, *self._ys).reshape(s.shape)
        return phi, radius, ys

    # ------------------------------------------------------- section forces
    def _section_pieces(self, stations) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`BridgeModel._section_pieces` at every station at once: the element
        (position in ``deck_elements``) and distance from its node i of up to two pieces
        (n, 2), and the weight of each (1, or ½ ½ at an interior node of a continuous deck)."""
        b = self.bridge
        self.span_of(stations)                          # refuses a station off the deck
        s = np.clip(np.atleast_1d(np.asarray(stations, dtype=float)), 0.0, b.deck_length)
        j, a = self.element_under(s)
        de, st, el = b.deck_elements, b.deck_element_stations, b.frame.elements
        L = b.frame.lengths
        n_el = len(de)
        tol = 1e-9 * max(b.deck_length, 1.0)
        jm, jp = np.maximum(j - 1, 0), np.minimum(j + 1, n_el - 1)
        behind = ((np.abs(s - st[j, 0]) <= tol) & (j > 0) & (st[jm, 1] >= st[j, 0] - tol)
                  & (el[de[jm], 1] == el[de[j], 0]))
        ahead = (~behind & (np.abs(s - st[j, 1]) <= tol) & (j + 1 < n_el)
                 & (el[de[jp], 0] == el[de[j], 1]))
        pos = np.stack([j, j], axis=1)
        dist = np.stack([a, np.zeros_like(a)], axis=1)
        pos[behind] = np.stack([jm[behind], j[behind]], axis=1)
        dist[behind, 0] = L[de[jm[behind]]]
        pos[ahead, 1] = jp[ahead]
        dist[ahead, 0] = L[de[j[ahead]]]
        w = np.where((behind | ahead)[:, None], 0.5, np.array([1.0, 0.0]))
        return pos, dist, w

    def _section_axes(self, stations) -> np.ndarray:
        """(n, 6, 6): global [F, M] -> section axes, sagging positive (model._to_output)."""
        b = self.bridge
        s = np.clip(np.atleast_1d(np.asarray(stations, dtype=float)), 0.0, b.deck_length)
        R = b.alignment.frame(s)
        al = b.alignment.superelevation_angle(s)
        c, sn = np.cos(al)[:, None], np.sin(al)[:, None]
        Rs = np.stack([R[:, 0], c * R[:, 1] + sn * R[:, 2], -sn * R[:, 1] + c * R[:, 2]], axis=1)
        A = np.zeros((s.size, 6, 6))
        A[:, :3, :3] = A[:, 3:, 3:] = Rs
        A[:, 4] *= -1.0            # sagging positive: M_vertical = −M_y'
        return A

    def _piece_maps(self, pos, w, A) -> np.ndarray:
        """(n, 6, 6) per piece: its local resultant -> the section forces (weight, λᵀ, axes)."""
        lam = self.bridge.assembly.rotations[self.bridge.deck_elements[pos]]   # (n, 3, 3)
        G = np.zeros((pos.size, 6, 6))
        for h in (0, 3):
            G[:, :, h:h + 3] = np.einsum("nij,nkj->nik", A[:, :, h:h + 3], lam)
        return G * w[:, None, None]

    def section_forces(self, stations) -> sp.csr_matrix:
        """Stacked section-force operators, sparse (6 n_s, n_free): rows 6 i .. 6 i + 5
        (:meth:`BridgeModel.section_force_operator` at every station at once)."""
        b = self.bridge
        pos, dist, w = self._section_pieces(stations)
        n = pos.shape[0]
        A = self._section_axes(stations)
        ops, blk = self._element_force_operators, self._element_blocks
        rr, cc, vv = [], [], []
        for p in range(2):
            use = np.flatnonzero(w[:, p] > 0.0)
            jj, a = pos[use, p], dist[use, p]
            G = self._piece_maps(jj, w[use, p], A[use])
            cut = _cut_matrices(a, b.frame.lengths[b.deck_elements[jj]])   # (m, 6, 12)
            V = np.matmul(np.matmul(G, cut), ops[jj])                      # (m, 6, k)
            k = V.shape[2]
            rr.append(np.broadcast_to((6 * use)[:, None, None] + np.arange(6)[None, :, None],
                                      V.shape).ravel())
            cc.append(np.broadcast_to(blk.cols[jj][:, None, :k], V.shape).ravel())
            vv.append(V.ravel())
        out = sp.csr_matrix((np.concatenate(vv), (np.concatenate(rr), np.concatenate(cc))),
                            shape=(6 * n, self.n_free))
        out.eliminate_zeros()
        return out

    def self_weight_section_forces(self, stations) -> np.ndarray:
        """(n_s, 6): the element-load terms of the section forces under self-weight
        (:meth:`BridgeModel.section_forces` with ``self_weight=True`` at u = 0)."""
        b = self.bridge
        pos, dist, w = self._section_pieces(stations)
        A = self._section_axes(stations)
        out = np.zeros((pos.shape[0], 6))
        g_end, q = self._gravity
        for p in range(2):
            use = np.flatnonzero(w[:, p] > 0.0)
            jj, a = pos[use, p], dist[use, p]
            G = self._piece_maps(jj, w[use, p], A[use])
            L = b.frame.lengths[b.deck_elements[jj]]
            at_end = a >= L
            S = -np.einsum("mij,mj->mi", _cut_matrices(a, L), g_end[jj])
            qa = q[jj] * a[:, None]
            S[:, 0:3] -= np.where(at_end[:, None], 0.0, qa)
            lever = 0.5 * a[:, None] * np.stack([np.zeros_like(a), -qa[:, 2], qa[:, 1]], axis=1)
            S[:, 3:6] += np.where(at_end[:, None], 0.0, lever)
            out[use] += np.einsum("mij,mj->mi", G, S)
        return out

    @cached_property
    def _element_force_operators(self) -> np.ndarray:
        """Per deck element: ``K_local Λ Tb`` (n_deck_el, 12, k), its end forces from the
        free DOFs :attr:`_element_blocks` ``cols`` (Assembly.element_force_operator)."""
        b = self.bridge
        e = np.asarray(b.deck_elements, dtype=int)
        lam = transformation(b.assembly.rotations[e])
        return np.matmul(np.matmul(b.assembly.k_local[e], lam), self._element_blocks.dense)

    @cached_property
    def _gravity(self) -> tuple[np.ndarray, np.ndarray]:
        """Per deck element: consistent gravity end loads (local, 12) and the distributed
        weight q (local, 3) [kN/m] (model._gravity_correction)."""
        b = self.bridge
        e = np.asarray(b.deck_elements, dtype=int)
        q = np.einsum("mij,j->mi", b.assembly.rotations[e], np.array([0.0, 0.0, -GRAVITY])) \
            * b.frame.mass_per_length[e][:, None]
        return gravity_end_loads(b.assembly)[e], q

    def node_motion(self) -> sp.csr_matrix:
        """Motion of every deck node, (6 n_deck, n_free): [ux, uy, uz, rx, ry, rz] in the
        deck frame at the node's station (rows 6 i .. 6 i + 5 for ``deck_nodes[i]``)."""
        b = self.bridge
        R = b.alignment.frame(np.asarray(b.deck_stations, dtype=float))
        blk = self._node_blocks
        n, k = blk.cols.shape
        W = np.empty((n, k, 6))                # Tbᵀ diag(Rᵀ, Rᵀ), as in :meth:`at`
        for h in (0, 3):
            W[:, :, h:h + 3] = np.einsum("nic,nji->ncj", blk.dense[:, h:h + 3], R)
        keep = np.arange(k)[None, :] < blk.n_cols[:, None]                 # (n, k)
        rows = np.broadcast_to(6 * np.arange(n)[:, None, None] + np.arange(6), W.shape)
        cols = np.broadcast_to(blk.cols[:, :, None], W.shape)
        return sp.csr_matrix((W[keep].ravel(), (rows[keep].ravel(), cols[keep].ravel())),
                             shape=(6 * n, self.n_free))

    def deck_motion(self, stations, mode: Literal["node", "consistent"] = "consistent"
                    ) -> sp.csr_matrix:
        """Stacked read-out operators (6 n_s, n_free): [ux, uy, uz, rx, ry, rz] (deck frame)."""
        op = self.at(np.atleast_1d(stations), mode)
        n_s, k = op.rows.shape
        rr = np.repeat(np.arange(n_s)[:, None, None] * 6 + np.arange(6)[None, None, :], k, axis=1)
        cc = np.broadcast_to(op.rows[:, :, None], rr.shape)
        return sp.csr_matrix((op.weights.ravel(), (rr.ravel(), cc.ravel())),
                             shape=(6 * n_s, self.n_free))
