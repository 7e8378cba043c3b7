"""Wheel-deck contact operators for the fully coupled solver.

The vertical deck displacement under wheel i, at deck station s_i(t) and
lateral offset y_i(t) (deck frame, left positive), is

.. math:: w_i = b_i^T L(s_i)^T u,\\qquad b_i = [0, 0, 1, y_i, 0, 0]^T

with ``L(s) = bridge.load_operator(s, mode=...)`` the (n_free, 6) map of a
deck-frame generalised force [Fx, Fy, Fz, Mx, My, Mz] to the free-DOF load
vector (so ``L^T u`` is the deck motion [ux, uy, uz, rx, ry, rz] at s). The
column ``g_i = L(s_i) b_i`` both reads the deck displacement under the wheel and
spreads a unit upward force there. The tyre force is taken vertical (the
superelevation decomposition of the contact force is not applied).

Wheels off the deck have a zero column: they ride on the rigid road.

The operator of a step is stored sparsely as ``(rows, block)``: the free DOFs
each wheel touches, concatenated, and the (n_rows, n_wheels) values, so that
``w = block.T @ u[rows]``. Its time derivative (the convective term v ∂w/∂s of
the contact-point velocity) is the central difference of the operators of the
neighbouring steps, second-order accurate like the Newmark rule.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from bridgedyn.errors import InputError


@dataclass(frozen=True)
class WheelKinematics:
    """Where every wheel is at every time step.

    Attributes
    ----------
    t : ndarray, shape (n_t,)
        Time [s], uniform steps.
    station : ndarray, shape (n_wheels, n_t)
        Deck station under each wheel [m] (may lie outside the deck).
    lateral : ndarray, shape (n_wheels, n_t)
        Lateral offset of each wheel from the deck axis [m], deck frame, left +.
    on_deck : ndarray of bool, shape (n_wheels, n_t)
        Whether the wheel is on the deck (else on the rigid approach road).
    road : ndarray, shape (n_wheels, n_t)
        Road elevation r under each wheel [m], positive up.
    road_rate : ndarray, shape (n_wheels, n_t)
        Its time derivative dr/dt = v dr/dx [m/s].
    """

    t: np.ndarray
    station: np.ndarray
    lateral: np.ndarray
    on_deck: np.ndarray
    road: np.ndarray
    road_rate: np.ndarray

    @property
    def n_wheels(self) -> int:
        """Number of wheels of all vehicles together."""
        return self.station.shape[0]

    @property
    def dt(self) -> float:
        """Time step [s]."""
        return float(self.t[1] - self.t[0]) if self.t.size > 1 else 0.0


class DeckContact:
    """Contact operators of all wheels at every step, precomputed per wheel.

    Parameters
    ----------
    bridge : object
        A :class:`bridgedyn.bridge.model.BridgeModel` (its operators are built
        for all steps at once by :class:`bridgedyn.coupling.deck_operators.DeckOperators`),
        or anything with ``load_operator(station, mode=...) -> sparse (n_free, 6)``
        (called once per distinct wheel station and step).
    kinematics : WheelKinematics
    mode : {"consistent", "node"}
        Shape functions of the element under the wheel (default) or the deck
        node nearest to it.

    Notes
    -----
    Step n's operator is returned as ``(rows, block)`` with the rows of all
    wheels concatenated (a DOF may appear more than once; ``block`` is
    block-diagonal by wheel), so ``w = block.T @ u[rows]`` and a load is
    scattered with ``numpy.add.at``.
    """

    def __init__(self, bridge, kinematics: WheelKinematics, mode: str = "consistent") -> None:
        if mode not in ("consistent", "node"):
            raise InputError("analysis.load_mode", mode,
                             "the coupled solver takes 'consistent' or 'node' "
                             "(each wheel is always loaded at its own position)")
        self.kin = kinematics
        self.mode = mode
        if hasattr(bridge, "deck_element_stations") and hasattr(bridge, "alignment"):
            self._rows, self._w = self._vectorised(bridge)
        else:
            self._rows, self._w = self._by_station(bridge)
        n_w, _, k = self._rows.shape
        self._k = k
        self._cols = np.repeat(np.arange(n_w), k)

    def _vectorised(self, bridge) -> tuple[np.ndarray, np.ndarray]:
        from bridgedyn.coupling.deck_operators import DeckOperators

        ops = DeckOperators(bridge)
        kin = self.kin
        rows, ws = [], []
        for i in range(kin.n_wheels):
            st = np.where(kin.on_deck[i], kin.station[i], -1.0)
            op = ops.at(st, self.mode)
            g = np.zeros((6, kin.t.size))
            g[2], g[3] = 1.0, kin.lateral[i]
            op1 = op.combine(g)
            rows.append(op1.rows)
            ws.append(op1.weights[:, :, 0] * kin.on_deck[i][:, None])
        k = max(r.shape[1] for r in rows)
        pad = lambda a: np.pad(a, ((0, 0), (0, k - a.shape[1])))  # noqa: E731
        return np.stack([pad(r) for r in rows]), np.stack([pad(w) for w in ws])

    def _by_station(self, bridge) -> tuple[np.ndarray, np.ndarray]:
        kin = self.kin
        n_w, n_t = kin.station.shape
        found: list[list[tuple[np.ndarray, np.ndarray]]] = [[] for _ in range(n_w)]
        for n in range(n_t):
            on = np.flatnonzero(kin.on_deck[:, n])
            stations = kin.station[on, n]
            for s in np.unique(stations):
                L = sp.csc_matrix(bridge.load_operator(float(s), mode=self.mode))
                vz, vx = L[:, 2].toarray().ravel(), L[:, 3].toarray().ravel()
                r = np.flatnonzero((vz != 0.0) | (vx != 0.0))
                for i in on[stations == s]:
                    found[i].append((n, r, vz[r] + vx[r] * kin.lateral[i, n]))
        k = max([r.size for f in found for _, r, _ in f] + [1])
        rows = np.zeros((n_w, n_t, k), dtype=int)
        w = np.zeros((n_w, n_t, k))
        for i, f in enumerate(found):
            for n, r, v in f:
                rows[i, n, :r.size], w[i, n, :r.size] = r, v
        return rows, w

    def operator(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """Contact operator of step n: ``(rows, block)``, ``w = block.T @ u[rows]`` [m/m]."""
        n = int(np.clip(n, 0, self.kin.t.size - 1))
        rows = self._rows[:, n].ravel()
        block = np.zeros((rows.size, self.kin.n_wheels))
        block[np.arange(rows.size), self._cols] = self._w[:, n].ravel()
        return rows, block

    def rate(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """Time derivative of the operator at step n (central difference) [1/s]."""
        n_t = self.kin.t.size
        lo, hi = max(n - 1, 0), min(n + 1, n_t - 1)
        if hi == lo:
            return np.zeros(0, dtype=int), np.zeros((0, self.kin.n_wheels))
        h = (hi - lo) * self.kin.dt
        r1, b1 = self.operator(hi)
        r0, b0 = self.operator(lo)
        return np.concatenate([r1, r0]), np.vstack([b1, -b0]) / h
