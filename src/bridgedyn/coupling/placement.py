"""Where the moving load goes on the deck, and where deck motion is read back (eq. 9).

The one home of load placement for every method (iterative, moving force,
crawl, coupled contact) and every mode:

* ``"node"``: the whole load at the CM station on the deck node nearest it
  (the paper's scheme, section 2.4);
* ``"consistent"``: the element under the CM station, by its shape functions;
* ``"wheels"``: each tyre force at its own station and lateral offset
  (consistent loads there).

The reverse read-out (eq. 9: the deck's vertical motion under each wheel,
added to the road for the next iteration) uses the same operators, so load and
read-out are transposes of one another. The operators themselves come from a
*deck*: anything with ``at(stations, mode) -> StepOperator`` and
``geometry(stations) -> (phi, radius, y_s)``; :class:`DeckOperators` is the
finite-element deck of a :class:`~bridgedyn.bridge.model.BridgeModel` (a deck
given only by its modes would implement the same two methods).
:meth:`BridgeModel.load_operator` stays the single-station reference the tests
compare against. Units: kN, kN·m, m, rad.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np
import scipy.sparse as sp

from bridgedyn.coupling.deck_operators import DeckOperators, StepOperator
from bridgedyn.coupling.moving_load import (
    CondensedLoad,
    condensed_deck_forces,
    wheel_deck_forces,
)
from bridgedyn.coupling.options import LoadOptions
from bridgedyn.coupling.path import VehiclePath
from bridgedyn.errors import InputError

LOAD_MODES = ("node", "consistent", "wheels")


class Deck(Protocol):
    """What placement needs of a deck (implemented by :class:`DeckOperators`)."""

    n_free: int

    def at(self, stations, mode: Literal["node", "consistent"] = "node") -> StepOperator:
        """Load / read-out operators at each station (deck-frame [F, M] -> free DOFs)."""

    def geometry(self, stations) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Superelevation [rad], signed radius [m] and centroid depth [m] at stations."""


def sum_wheel_loads(wheel_operators, forces: np.ndarray) -> sp.csc_matrix:
    """Sum of every wheel's load history: ``Σ_w L_w(t) g_w(t)``, sparse (n_free, n_t).

    ``wheel_operators[w]`` is the step operator of wheel w and ``forces[w]`` its
    deck-frame forces (6, n_t).
    """
    total = None
    for op, g in zip(wheel_operators, forces, strict=True):
        Fw = op.load(g)
        total = Fw if total is None else total + Fw
    return total.tocsc()


def wheel_operators(deck: Deck, stations: np.ndarray) -> list[StepOperator]:
    """The consistent operator of each wheel along its stations (n_wheels, n_t)."""
    return [deck.at(stations[w], "consistent") for w in range(stations.shape[0])]


def place(deck: Deck, path: VehiclePath, forces: np.ndarray,
          mode: Literal["node", "consistent", "wheels"] = "node") -> sp.csc_matrix:
    """Free-DOF load history (n_free, n_t) of deck forces placed in ``mode``.

    ``forces`` is (6, n_t) at the CM station for "node" / "consistent"
    (:func:`condensed_deck_forces`), (n_wheels, 6, n_t) for "wheels"
    (:func:`wheel_deck_forces`).
    """
    g = np.asarray(forces, dtype=float)
    if mode in ("node", "consistent"):
        if g.shape != (6, path.n_t):
            raise InputError("forces", g.shape, f"(6, {path.n_t}) deck forces at the CM")
        return deck.at(path.cm_station, mode).load(g)
    if mode == "wheels":
        n_w = path.wheel_x.size
        if g.shape != (n_w, 6, path.n_t):
            raise InputError("forces", g.shape, f"({n_w}, 6, {path.n_t}) per-wheel deck forces")
        return sum_wheel_loads(wheel_operators(deck, path.wheel_stations), g)
    raise InputError("load_mode", mode, f"one of {LOAD_MODES}")


def deck_load_history(bridge, path: VehiclePath, forces: np.ndarray,
                      mode: Literal["node", "consistent", "wheels"] = "node", *,
                      operators: DeckOperators | None = None) -> sp.csc_matrix:
    """:func:`place` on a bridge model's deck (its operators built unless given)."""
    return place(operators if operators is not None else DeckOperators(bridge), path,
                 forces, mode)


def vehicle_deck_forces(vehicle, contact_forces: np.ndarray, path: VehiclePath, deck: Deck,
                        loads: LoadOptions, centrifugal=None) -> np.ndarray:
    """Eqs. 4-8 for ``loads.load_mode``: (6, n_t) at the CM, or (n_wheels, 6, n_t)."""
    fc = loads.centrifugal_mass if centrifugal is None else centrifugal
    if loads.load_mode == "wheels":
        return wheel_deck_forces(vehicle, contact_forces, path,
                                 deck.geometry(path.wheel_stations), centrifugal=fc)
    return condensed_deck_forces(vehicle, contact_forces, path, deck.geometry(path.cm_station),
                                 centrifugal=fc)


@dataclass(frozen=True, eq=False)
class LoadPlacement:
    """The load and read-out operators of one vehicle path, built once per speed.

    Attributes
    ----------
    vehicle, path :
        The vehicle and its path over the deck.
    loads : LoadOptions
    cm : StepOperator
        At the CM station ("node" or "consistent"; "consistent" for "wheels").
    wheels : tuple of StepOperator
        Each wheel's consistent operator (for "wheels" loads or read-outs).
    readouts : tuple of StepOperator
        Eq. 9's read-outs: the CM's six motions (interpolated by the shape functions of
        the element under the CM, whatever the load mode), or each wheel's vertical motion.
    irregularity_from : {"centre", "wheels"}
    condensed : CondensedLoad
        The force-independent terms of eqs. 4-8 along the path (:meth:`deck_forces`).
    """

    vehicle: object
    path: VehiclePath
    loads: LoadOptions
    cm: StepOperator
    geometry_wheels: tuple | None
    wheels: tuple
    readouts: tuple
    irregularity_from: str
    condensed: CondensedLoad

    @classmethod
    def build(cls, deck: Deck, vehicle, path: VehiclePath, loads: LoadOptions,
              irregularity_from: Literal["centre", "wheels"] = "wheels") -> LoadPlacement:
        """Operators along ``path`` for the load mode and the eq. 9 read-out."""
        per_wheel = loads.load_mode == "wheels"
        cm = deck.at(path.cm_station, "consistent" if per_wheel else loads.load_mode)
        wheels = tuple(wheel_operators(deck, path.wheel_stations)) \
            if (per_wheel or irregularity_from == "wheels") else ()
        if irregularity_from == "centre":
            # Interpolated in every load mode: the nearest node would put steps into the road.
            readouts = (cm if per_wheel or loads.load_mode == "consistent"
                        else deck.at(path.cm_station, "consistent"),)
        else:
            readouts = tuple(op.combine(np.array([0.0, 0.0, 1.0, e, 0.0, 0.0]))
                             for op, e in zip(wheels, path.wheel_lateral, strict=True))
        return cls(vehicle, path, loads, cm,
                   deck.geometry(path.wheel_stations) if per_wheel else None, wheels,
                   readouts, irregularity_from,
                   CondensedLoad.of(vehicle, path, deck.geometry(path.cm_station),
                                    loads.centrifugal_mass))

    def deck_forces(self, forces: np.ndarray) -> np.ndarray:
        """Eqs. 4-8: the condensed deck forces (6, n_t) at the CM (what eq. 10 compares),
        their force-independent terms built once (:class:`CondensedLoad`)."""
        return self.condensed.forces(forces)

    def load(self, forces: np.ndarray, deck_forces: np.ndarray) -> sp.csc_matrix:
        """The free-DOF load history of the tyre forces (n_free, n_t) in the load mode."""
        if self.loads.load_mode == "wheels":
            g = wheel_deck_forces(self.vehicle, forces, self.path, self.geometry_wheels,
                                  centrifugal=self.loads.centrifugal_mass)
            return sum_wheel_loads(self.wheels, g)
        return self.cm.load(deck_forces)

    def deck_under_wheels(self, readouts: tuple[np.ndarray, ...]) -> np.ndarray:
        """Eq. 9: w_i(t), the deck's vertical motion under each wheel (n_wheels, n_t), Z up.

        ``readouts`` are the recorded read-outs of :attr:`readouts`: from the CM's
        motion (uz + e_i rx − x_i ry, the paper) or each wheel's own.
        """
        path = self.path
        if self.irregularity_from == "centre":
            m = readouts[0]                          # (6, n_t) at the CM station
            dx = path.sign * path.wheel_x
            e = path.wheel_lateral
            w = m[2][None, :] + e[:, None] * m[3][None, :] - dx[:, None] * m[4][None, :]
            return w * (path.wheels_on_deck & path.cm_on_deck[None, :])
        return np.vstack([r[0] for r in readouts]) * path.wheels_on_deck


def contact_columns(deck: Deck, station: np.ndarray, lateral: np.ndarray,
                    on_deck: np.ndarray, mode: str) -> tuple[np.ndarray, np.ndarray]:
    """Vertical contact columns ``g_i = L(s_i) [0, 0, 1, y_i, 0, 0]`` of every wheel.

    Returns rows (n_wheels, n_t, k) and weights (n_wheels, n_t, k), zero off the deck.
    """
    rows, ws = [], []
    for i in range(station.shape[0]):
        op = deck.at(np.where(on_deck[i], station[i], -1.0), mode)
        g = np.zeros((6, station.shape[1]))
        g[2], g[3] = 1.0, lateral[i]
        op1 = op.combine(g)
        rows.append(op1.rows)
        ws.append(op1.weights[:, :, 0] * on_deck[i][:, None])
    k = max(r.shape[1] for r in rows)
    pad = lambda a: np.pad(a, ((0, 0), (0, k - a.shape[1])))  # noqa: E731
    return np.stack([pad(r) for r in rows]), np.stack([pad(w) for w in ws])


def contact_columns_by_station(bridge, station: np.ndarray, lateral: np.ndarray,
                               on_deck: np.ndarray, mode: str) -> tuple[np.ndarray, np.ndarray]:
    """:func:`contact_columns` for any model with ``load_operator(s, mode) -> (n_free, 6)``
    (one call per distinct wheel station and step)."""
    n_w, n_t = station.shape
    found: list[list] = [[] for _ in range(n_w)]
    for n in range(n_t):
        on = np.flatnonzero(on_deck[:, n])
        stations = station[on, n]
        for s in np.unique(stations):
            L = sp.csc_matrix(bridge.load_operator(float(s), mode=mode))
            vz, vx = L[:, 2].toarray().ravel(), L[:, 3].toarray().ravel()
            r = np.flatnonzero((vz != 0.0) | (vx != 0.0))
            for i in on[stations == s]:
                found[i].append((n, r, vz[r] + vx[r] * lateral[i, n]))
    k = max([r.size for f in found for _, r, _ in f] + [1])
    rows = np.zeros((n_w, n_t, k), dtype=int)
    w = np.zeros((n_w, n_t, k))
    for i, f in enumerate(found):
        for n, r, v in f:
            rows[i, n, :r.size], w[i, n, :r.size] = r, v
    return rows, w


def uncoupled_wheel_loads(deck: Deck, traffic, loads: LoadOptions) -> sp.csc_matrix | None:
    """The loads a vertical contact does not carry: centrifugal force, transport to the centroid.

    :func:`wheel_deck_forces` of the static wheel loads of every vehicle, minus
    the vertical force and its lateral-offset moment that the contact applies,
    i.e. the centrifugal force with its moment and the superelevation terms of
    the static loads (None on a straight flat deck).
    """
    total = None
    for e, p, sl in zip(traffic.entries, traffic.paths, traffic.wheel_slices, strict=True):
        veh = e.vehicle
        st = traffic.station[sl]
        view = p.on_grid(st, traffic.on_deck[sl])
        P = np.repeat(np.asarray(veh.static_wheel_loads(), float)[:, None], st.shape[1], axis=1)
        g = wheel_deck_forces(veh, P, view, deck.geometry(st), centrifugal=loads.centrifugal_mass)
        g[:, 2] += P * view.wheels_on_deck
        g[:, 3] += P * p.wheel_lateral[:, None] * view.wheels_on_deck
        if not np.any(np.abs(g) > 1e-9 * max(1.0, float(P.max()))):
            continue
        Fv = sum_wheel_loads(wheel_operators(deck, st), g)
        total = Fv if total is None else total + Fv
    return None if total is None else total.tocsc()
