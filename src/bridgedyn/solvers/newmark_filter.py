r"""Newmark's average-acceleration rule for a small linear system, run as one compiled loop.

Stepping Newmark's rule in Python costs ~25 µs a step; for a small linear
system (a vehicle, 9 DOFs) the same recurrence can be evaluated at once: with
the equation of motion imposed at every step (``a = M⁻¹(f − C v − K u)``) the
average-acceleration step is the linear map

.. math:: z_{k+1} = A z_k + B_0 f_k + B_1 f_{k+1}, \qquad z = (u, v),

run step by step in a compiled loop (numba), the load terms ``B f`` in one product.
The result equals :class:`Newmark` to round-off (the tests compare them). The map
is stable whenever Newmark's rule is (average acceleration: unconditionally), so
:attr:`NewmarkFilter.usable` is always True (kept for the callers that fall back to
stepping :class:`Newmark`).

Units: t, kN·s/m, kN/m, kN; m, s.
"""

from __future__ import annotations

import numba
import numpy as np

from bridgedyn.solvers.newmark import newmark_coefficients


class NewmarkFilter:
    """Newmark (average acceleration) of ``M a + C v + K u = f`` as a linear filter.

    Parameters
    ----------
    M, C, K : ndarray (n, n)
        Small dense matrices [t, kN·s/m, kN/m].
    dt : float
        Time step [s].
    """

    def __init__(self, M, C, K, dt: float) -> None:
        M, C, K = (np.asarray(X, dtype=float) for X in (M, C, K))
        self.dt = float(dt)
        self.M, self.C, self.K = M, C, K
        n = M.shape[0]
        g, h = 0.5, self.dt
        c0, c1, c2, c3, c4, c5 = newmark_coefficients(h, 0.25, g)
        Minv = np.linalg.inv(M)
        Keff_inv = np.linalg.inv(M * c0 + C * c3 + K)
        # a_k = Minv (f_k - C v_k - K u_k); substitute into the Newmark step.
        Au = -Minv @ K
        Av = -Minv @ C
        I = np.eye(n)
        # u1 = Keff^-1 (f1 + M(c0 u + c1 v + c2 a) + C(c3 u + c4 v + c5 a))
        Pu = Keff_inv @ (M @ (c0 * I + c2 * Au) + C @ (c3 * I + c5 * Au))
        Pv = Keff_inv @ (M @ (c1 * I + c2 * Av) + C @ (c4 * I + c5 * Av))
        Pf0 = Keff_inv @ (M @ (c2 * Minv) + C @ (c5 * Minv))
        Pf1 = Keff_inv
        # a1 = c0 (u1 - u) - c1 v - c2 a ; v1 = v + h ((1 - g) a + g a1)
        Vu = h * ((1 - g) * Au + g * (c0 * (Pu - I) - c2 * Au))
        Vv = I + h * ((1 - g) * Av + g * (c0 * Pv - c1 * I - c2 * Av))
        Vf0 = h * ((1 - g) * Minv + g * (c0 * Pf0 - c2 * Minv))
        Vf1 = h * g * c0 * Pf1
        self.A = np.block([[Pu, Pv], [Vu, Vv]])
        self.B0 = np.vstack([Pf0, Vf0])
        self.B1 = np.vstack([Pf1, Vf1])
        self._Minv = Minv
        self.usable = True
        self.n = n

    def run(self, f: np.ndarray, u0: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """u, v, a (n, n_t) under the load f (n, n_t), from u0 at rest (v0 = 0).

        The sums of the load terms and of the equation of motion's residual are formed in
        place (the same numbers as the expressions, one temporary array fewer each)."""
        f = np.asarray(f, dtype=float)
        n = self.n
        z0 = np.concatenate([np.asarray(u0, dtype=float), np.zeros(n)])
        w = self.B0 @ f[:, :-1]                                        # (2n, n_t - 1)
        w += self.B1 @ f[:, 1:]
        Z = _recurrence(self.A, w, z0)
        u, v = Z[:n], Z[n:]
        r = self.C @ v                                                 # f - C v - K u
        np.subtract(f, r, out=r)
        r -= self.K @ u
        a = self._Minv @ r
        return u, v, a


@numba.njit(cache=True)
def _recurrence(A: np.ndarray, w: np.ndarray, z0: np.ndarray) -> np.ndarray:
    """``z_{k+1} = A z_k + w_k`` from z0; w (2n, n_t - 1), returns z (2n, n_t), the rows
    ready to use (no transposed copy).

    Each entry is summed as ``w_ik + A_i0 z_0 + A_i1 z_1 + ...`` in that order (the bits of
    the plain row-by-row loop); the loop over the rows i is innermost, along a row of Aᵀ,
    so that it runs on vector registers."""
    m, n_t = A.shape[0], w.shape[1] + 1
    AT = np.ascontiguousarray(A.T)
    Z = np.empty((m, n_t))
    z = z0.copy()
    nxt = np.empty(m)
    for i in range(m):
        Z[i, 0] = z[i]
    for k in range(n_t - 1):
        for i in range(m):
            nxt[i] = w[i, k]
        for j in range(m):
            zj = z[j]
            for i in range(m):
                nxt[i] += AT[j, i] * zj
        for i in range(m):
            z[i] = nxt[i]
            Z[i, k + 1] = nxt[i]
    return Z
