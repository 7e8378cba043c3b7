"""Compiled per-step loops of the deck operators (:mod:`bridgedyn.coupling.deck_operators`).

A run asks for the load / read-out weights of the deck at every time step (tens of
thousands of stations per path): small products of 3x3, 6x12 and k x 12 matrices per
step, which NumPy can only do through slow batched einsums. These kernels do them in
one pass (plain float64 / int64 arrays in, no Python objects), ``cache=True`` so that
the compilation (about a second) happens once per installation.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def node_weights(on: np.ndarray, idx: np.ndarray, Tb: np.ndarray, R: np.ndarray,
                 W: np.ndarray) -> None:
    """Weights of a "node" load, ``Tbᵀ diag(Rᵀ, Rᵀ)``, into the steps ``on`` of W.

    Parameters
    ----------
    on : int64 (m,)
        The steps computed (the others of W are left as they are: zero).
    idx : int64 (m,)
        Deck node (row of ``Tb``) carrying each of those steps' load.
    Tb : float64 (n_nodes, 6, k_all)
        T's block from each node's six global DOFs to its free DOFs.
    R : float64 (m, 3, 3)
        Deck frame of each of those steps (rows e_x, e_y, e_z).
    W : float64 (n, k, 6)
        The weights, k <= k_all free DOFs kept per step.
    """
    k = W.shape[1]
    for s in range(on.size):
        t, nd = on[s], idx[s]
        Wt, Tn, Rs = W[t], Tb[nd], R[s]       # views, h a range: as consistent_weights
        for c in range(k):
            for h in range(0, 6, 3):
                for d in range(3):
                    acc = 0.0
                    for i in range(3):
                        acc += Tn[h + i, c] * Rs[d, i]
                    Wt[c, h + d] = acc


@numba.njit(cache=True)
def consistent_weights(on: np.ndarray, j: np.ndarray, V: np.ndarray, L: np.ndarray,
                       nz_r: np.ndarray, nz_i: np.ndarray, E: np.ndarray, lam: np.ndarray,
                       R: np.ndarray, W: np.ndarray) -> None:
    """Weights of a "consistent" load, ``E Nᵀ diag(λ Rᵀ, λ Rᵀ)``, into the steps ``on`` of W.

    Parameters
    ----------
    on : int64 (m,)
        The steps computed (the others of W are left as they are: zero).
    j : int64 (m,)
        Deck element (row of ``E`` and ``lam``) under each of those steps.
    V : float64 (n_nz, m)
        The entries of the shape matrix N that can be non-zero, of a unit-length element
        at each step's ``a / L`` (:func:`bridgedyn.bridge.element.shape_nonzeros`).
    L : float64 (m,)
        Length of the element under each step [m]: N's entries where a rotation drives a
        translation are scaled by L, where a translation drives a rotation by 1 / L.
    nz_r, nz_i : int64 (n_nz,)
        Row and column in N of each entry of V.
    E : float64 (n_el, 12, k_all)
        ``(Tbᵀ Λᵀ)ᵀ`` of each element: local consistent loads -> free DOFs (free DOFs last:
        the inner loops run along contiguous memory).
    lam : float64 (n_el, 3, 3)
        Element direction cosines (rows = local axes).
    R : float64 (m, 3, 3)
        Deck frame of each step.
    W : float64 (n, k, 6)
        The weights, k <= k_all free DOFs kept per step.
    """
    k = W.shape[1]
    EN = np.zeros((6, k))
    H = np.zeros((3, 3))
    n_nz = nz_r.size
    # How each non-zero of N scales with L (0: not, 1: times L, 2: over L), once.
    kind = np.zeros(n_nz, dtype=np.int64)
    for m in range(n_nz):
        if nz_r[m] < 3 and nz_i[m] % 6 >= 3:
            kind[m] = 1
        elif nz_r[m] >= 3 and nz_i[m] % 6 < 3:
            kind[m] = 2
    # Rows of E, EN and W taken as views and h as a range (not a tuple): the same sums in
    # the same order, ~40 % faster than indexing the 3-D arrays inside the loops.
    for s in range(on.size):
        t, e = on[s], j[s]
        Ls = L[s]
        for a in range(3):
            for b in range(3):
                acc = 0.0
                for c in range(3):
                    acc += lam[e, a, c] * R[s, b, c]
                H[a, b] = acc
        EN[:, :] = 0.0
        for m in range(n_nz):
            v = V[m, s]
            if kind[m] == 1:
                v = v * Ls
            elif kind[m] == 2:
                v = v / Ls
            Ei = E[e, nz_i[m]]
            ENr = EN[nz_r[m]]
            for c in range(k):
                ENr[c] += Ei[c] * v
        Wt = W[t]
        for c in range(k):
            for h in range(0, 6, 3):
                for d in range(3):
                    acc = 0.0
                    for a in range(3):
                        acc += EN[h + a, c] * H[a, d]
                    Wt[c, h + d] = acc


@numba.njit(cache=True)
def step_products(W: np.ndarray, g: np.ndarray) -> np.ndarray:
    """``out[t, c] = Σ_q W[t, c, q] g[q, t]`` (n, k): each step's weights times its
    generalised force (what ``einsum("tkq,qt->tk")`` gives, summed in the same order)."""
    n, k, q = W.shape
    out = np.empty((n, k))
    for t in range(n):
        for c in range(k):
            acc = 0.0
            for j in range(q):
                acc += W[t, c, j] * g[j, t]
            out[t, c] = acc
    return out
