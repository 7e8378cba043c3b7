r"""Fully coupled vehicle-bridge interaction: one Newmark step for all DOFs at once.

Vehicle and bridge DOFs are integrated together with Newmark's rule (average
acceleration by default). Each tyre acts at its own wheel's station and lateral
offset through the contact operator ``g_i(t)`` of :mod:`bridgedyn.coupling.contact`,
so the coupling changes with time. With ``y = [u; x]`` (bridge, vehicles), the
tyre compression (dynamic part, from static equilibrium on a flat road)

.. math:: \delta_i = w_i + r_i - z_i,\qquad w_i = g_i^T u,\quad z_i = x_{d(i)},

and the contact force (compression positive, kN)
:math:`F_i = P_i + k_i \delta_i + c_i \dot\delta_i` with
:math:`\dot\delta_i = g_i^T\dot u + \dot g_i^T u + \dot r_i - \dot z_i` — the
convective term :math:`\dot g_i^T u = v\,\partial w/\partial s` is included
(``convective=True``) — the equations of motion are

.. math::
    M_b \ddot u + C_b \dot u + K_b u = -G F,\qquad
    M_v \ddot x + C_v^0 \dot x + K_v^0 x = D^T (F - P),

with ``K_v^0, C_v^0`` the vehicle matrices without the tyres. At each step the
effective matrix is ``P0 + B R^T``: ``P0 = blockdiag(A, V0)`` is constant
(``A = c0 M_b + c3 C_b + K_b`` is factorised ONCE; ``V0`` is the small vehicle
block) and ``B R^T`` has rank n_wheels (``B = [G; -D^T]``,
``R = B (K_t + c3 C_t) + [\dot G; 0] C_t``). The step is solved by the
Sherman-Morrison-Woodbury formula with an n_wheels × n_wheels system; the
columns ``A^{-1} e_j`` of the deck DOFs are computed once, when a wheel first
reaches them, and cached (least recently used first out).

The bridge is either the full model (``M, C, K``: direct Newmark) or its
retained modes (``modal``: the modal equations, diagonal, no static correction
— the truncated modes are left out of the coupled response).

The tyre force acts vertically (deck e_z) at the wheel; the loads the vertical
contact does not carry — the centrifugal force with its moment and the
superelevation and centroid-depth terms of the static wheel loads — are applied
as an uncoupled moving load, exactly as the iterative method's ``"wheels"``
mode applies them (:func:`bridgedyn.coupling.moving_load.wheel_deck_forces`).
A negative contact force (lift-off) is not modelled: the run warns.
:func:`run_coupled` is the speed run (same inputs and :class:`SpeedRun` as
:func:`bridgedyn.coupling.iteration.run_iterative`); :func:`method_runner` maps
``analysis.method`` to the run function of each method.

Units: kN, m, s, t throughout.

References
----------
Yang, Y. B., Yau, J. D. (1997). Vehicle-bridge interaction element for dynamic
analysis. J. Struct. Eng. 123(11), 1512-1518.
Newmark, N. M. (1959). J. Eng. Mech. Div. ASCE 85(3), 67-94.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from bridgedyn.coupling.contact import (
    DeckContact,
    Traffic,
    VehicleEntry,
    WheelKinematics,
    build_traffic,
)
from bridgedyn.coupling.results import IterationRecord, SpeedRun
from bridgedyn.errors import InputError


class DirectBridge:
    """The full bridge model for the coupled step: ``A = c0 M + c3 C + K`` factorised once.

    Parameters
    ----------
    M, C, K : sparse (n_free, n_free)
        Mass [t], damping [kN·s/m] (None = undamped), stiffness [kN/m].
    cache_mb : float
        Memory for cached columns of ``A^{-1}`` [MB].
    """

    def __init__(self, M, C, K, *, cache_mb: float = 256.0) -> None:
        self.M = sp.csr_matrix(M)
        self.K = sp.csr_matrix(K)
        self.C = sp.csr_matrix(M.shape) if C is None else sp.csr_matrix(C)
        self.n = self.M.shape[0]
        self._cap = max(64, int(cache_mb * 2**20 / (8 * self.n)))
        self._lu = None
        self._Z = np.empty((self.n, 0))
        self._slot: OrderedDict[int, int] = OrderedDict()   # DOF -> column of _Z, LRU order
        self.n_solves = 0

    def factorise(self, c0: float, c3: float) -> None:
        """Factorise the effective matrix for the Newmark coefficients c0, c3 (once)."""
        self._lu = spla.splu(sp.csc_matrix(c0 * self.M + c3 * self.C + self.K))
        self._slot.clear()

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``A^{-1} b``."""
        self.n_solves += 1
        return self._lu.solve(b)

    def _columns(self, rows: np.ndarray) -> np.ndarray:
        """Slots in ``_Z`` holding ``A^{-1} e_r`` for each row (solved once, cached)."""
        slot = self._slot
        missing = [r for r in rows.tolist() if r not in slot]
        if missing:
            need = len(slot) + len(missing)
            if need > self._Z.shape[1]:
                if need > self._cap:
                    # forget the least recently used columns (the wheels have moved on)
                    keep = set(rows.tolist())
                    while len(slot) + len(missing) > max(self._cap, len(keep)):
                        r, _ = next(iter(slot.items()))
                        if r in keep:
                            slot.move_to_end(r)
                            continue
                        slot.popitem(last=False)
                    self._compact()
                grow = min(max(need, 2 * self._Z.shape[1], 64), max(self._cap, need))
                Z = np.empty((self.n, grow))
                Z[:, :self._Z.shape[1]] = self._Z
                self._Z = Z
            E = np.zeros((self.n, len(missing)))
            E[missing, np.arange(len(missing))] = 1.0
            self.n_solves += 1
            base = len(slot)
            self._Z[:, base:base + len(missing)] = self._lu.solve(E)
            for j, r in enumerate(missing):
                slot[r] = base + j
        for r in rows.tolist():
            slot.move_to_end(r)
        return np.fromiter((slot[r] for r in rows.tolist()), dtype=int, count=rows.size)

    def _compact(self) -> None:
        """Pack the kept columns at the front of ``_Z``."""
        old = np.array(list(self._slot.values()), dtype=int)
        self._Z[:, :old.size] = self._Z[:, old]
        for j, r in enumerate(list(self._slot)):
            self._slot[r] = j

    def solve_block(self, rows: np.ndarray, block: np.ndarray) -> np.ndarray:
        """``A^{-1} G`` for ``G`` given as ``(rows, block)`` (distinct rows), shape (n, n_w)."""
        if rows.size == 0:
            return np.zeros((self.n, block.shape[1]))
        slots = self._columns(rows)          # may reallocate _Z
        return self._Z[:, slots] @ block

    def reduce(self, rows: np.ndarray, block: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The contact operator in this representation's coordinates (free DOFs: unchanged)."""
        return rows, block

    def initial_solve(self, b: np.ndarray) -> np.ndarray:
        """``M^{-1} b`` (initial acceleration); zero right-hand side needs no factor."""
        if not np.any(b):
            return np.zeros_like(b)
        return spla.spsolve(sp.csc_matrix(self.M), b)

    def outputs(self, O) -> sp.csr_matrix:
        """Output operator on this representation's coordinates."""
        return sp.csr_matrix(O)


class ModalBridge:
    """The bridge's retained modes: ``u = Φ q``, diagonal modal equations.

    Parameters
    ----------
    phi : ndarray, shape (n_free, n_modes)
        Mass-normalised mode shapes.
    omega : ndarray, shape (n_modes,)
        Circular frequencies [rad/s].
    zeta : ndarray, shape (n_modes,), optional
        Modal damping ratios; or give ``rayleigh = (a0, a1)``
        (``ζ_n = a0 / (2ω_n) + a1 ω_n / 2``, exact for ``C = a0 M + a1 K``).
    """

    def __init__(self, phi, omega, *, zeta=None, rayleigh: tuple[float, float] | None = None):
        self.phi = np.asarray(phi, dtype=float)
        om = np.asarray(omega, dtype=float)
        if rayleigh is not None:
            a0, a1 = rayleigh
            c = a0 + a1 * om**2
        else:
            z = np.zeros_like(om) if zeta is None else np.broadcast_to(zeta, om.shape)
            c = 2.0 * z * om
        self.n = om.size
        self.M = sp.identity(self.n, format="csr")
        self.C = sp.diags(c, format="csr")
        self.K = sp.diags(om**2, format="csr")
        self._diag = None
        self.n_solves = 0

    def factorise(self, c0: float, c3: float) -> None:
        """Diagonal effective matrix for the Newmark coefficients."""
        self._diag = c0 + c3 * self.C.diagonal() + self.K.diagonal()

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``A^{-1} b`` (diagonal)."""
        return b / self._diag

    def solve_block(self, rows: np.ndarray, block: np.ndarray) -> np.ndarray:
        """``A^{-1} G`` (modal coordinates: ``rows`` are all the modes)."""
        out = np.zeros((self.n, block.shape[1]))
        out[rows] = block / self._diag[rows, None]
        return out

    def reduce(self, rows: np.ndarray, block: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Project the contact operator on the modes: ``Φ^T G``."""
        return np.arange(self.n), self.phi[rows].T @ block

    def initial_solve(self, b: np.ndarray) -> np.ndarray:
        """``M^{-1} b`` = b (mass-normalised modes)."""
        return np.array(b, dtype=float)

    def outputs(self, O) -> np.ndarray:
        """Output operator on the modal coordinates, ``O Φ``."""
        return np.asarray(O @ self.phi)


@dataclass(frozen=True)
class VehicleBlock:
    """All vehicles of a run stacked block-diagonally (DOFs vehicle after vehicle).

    Attributes
    ----------
    M, C, K : ndarray, shape (n_v, n_v)
        With the tyres to a fixed ground (``vehicle.matrices()``).
    D : ndarray, shape (n_wheels, n_v)
        Selects the DOF each tyre acts on.
    k_t, c_t, P : ndarray, shape (n_wheels,)
        Tyre stiffness [kN/m], damping [kN·s/m], static wheel load [kN].
    offsets : tuple of int
        First DOF of each vehicle; the wheels follow the same order.
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    D: np.ndarray
    k_t: np.ndarray
    c_t: np.ndarray
    P: np.ndarray
    offsets: tuple[int, ...]

    @classmethod
    def of(cls, vehicles: Sequence) -> VehicleBlock:
        """Stack ``RoadVehicle`` models (any model of :mod:`bridgedyn.vehicle`)."""
        mats = [v.matrices() for v in vehicles]
        M = sla.block_diag(*[m[0] for m in mats])
        C = sla.block_diag(*[m[1] for m in mats])
        K = sla.block_diag(*[m[2] for m in mats])
        offsets = np.cumsum([0] + [v.n_dof for v in vehicles])
        dofs = np.concatenate([np.asarray(v.wheel_dof) + o for v, o in zip(vehicles, offsets,
                                                                             strict=False)])
        D = np.zeros((dofs.size, M.shape[0]))
        D[np.arange(dofs.size), dofs] = 1.0
        cat = lambda name: np.concatenate([np.asarray(getattr(v, name), float) for v in vehicles])  # noqa: E731
        P = np.concatenate([np.asarray(v.static_wheel_loads(), float) for v in vehicles])
        return cls(M, C, K, D, cat("tyre_stiffness"), cat("tyre_damping"), P,
                   tuple(int(o) for o in offsets[:-1]))


@dataclass(frozen=True)
class CoupledHistory:
    """Raw result of a coupled integration (rows = outputs/DOFs/wheels, columns = time).

    Attributes
    ----------
    t : ndarray (n_t,)
        Time [s].
    outputs : ndarray (n_hist, n_t)
        ``(O @ u)[history_rows]`` at each step.
    vehicle : ndarray (n_v, n_t)
        Vehicle DOFs from static equilibrium [m, rad].
    contact_forces : ndarray (n_wheels, n_t)
        Total tyre forces (static + dynamic), compression positive [kN].
    deck_under_wheels : ndarray (n_wheels, n_t)
        Deck vertical displacement under each wheel [m] (0 off the deck).
    energy, work : ndarray (n_t,) or None
        Total mechanical energy (kinetic + strain + gravity, from the start
        state) and the accumulated work of the road input ``∫ F·(ṙ + ġᵀu) dt``
        [kN·m], when requested.
    n_solves : int
        Number of solves with the factorised bridge matrix (cost indicator).
    maximum, minimum : ndarray (n_out,)
        Envelopes over time of every output ``O @ u``.
    """

    t: np.ndarray
    outputs: np.ndarray
    vehicle: np.ndarray
    contact_forces: np.ndarray
    deck_under_wheels: np.ndarray
    energy: np.ndarray | None
    work: np.ndarray | None
    n_solves: int
    maximum: np.ndarray
    minimum: np.ndarray


def _coefficients(dt: float, beta: float, gamma: float) -> tuple[float, ...]:
    b, g, h = beta, gamma, dt
    # Displacement form of Newmark's rule (Chopra, Dynamics of Structures, table 5.4.2).
    return (1.0 / (b * h * h), 1.0 / (b * h), 1.0 / (2.0 * b) - 1.0,
            g / (b * h), g / b - 1.0, h * (g / (2.0 * b) - 1.0))


def integrate_coupled(
    bridge: DirectBridge | ModalBridge,
    vehicles: VehicleBlock,
    contact: DeckContact,
    *,
    output_operator=None,
    history_rows: np.ndarray | None = None,
    beta: float = 0.25,
    gamma: float = 0.5,
    convective: bool = True,
    energy: bool = False,
    external: Callable[[int], np.ndarray] | None = None,
    observer: Callable[[int, np.ndarray], None] | None = None,
) -> CoupledHistory:
    """Integrate the coupled vehicle-bridge equations from rest (static equilibrium).

    Parameters
    ----------
    bridge : DirectBridge or ModalBridge
    vehicles : VehicleBlock
    contact : DeckContact
        Wheel kinematics, road under the wheels and the contact operators.
    output_operator : sparse or ndarray (n_out, n_free), optional
        Bridge quantities ``O @ u`` evaluated at each step: their envelopes
        (max, min over time) are kept; none by default.
    history_rows : ndarray of int, optional
        Rows of ``output_operator`` whose whole histories are kept (default all).
    beta, gamma : float
        Newmark parameters (average acceleration by default).
    convective : bool
        Include ``v ∂w/∂s`` in the tyre-damper velocity.
    energy : bool
        Also return the energy and the work of the road input (for checks).
    external : callable(i) -> (n_free,), optional
        Extra bridge load at step i [kN] not coupled to the vehicles (e.g. the
        centrifugal force), in free DOFs.
    observer : callable(i, u), optional
        Called with the bridge coordinates at each step.

    Returns
    -------
    CoupledHistory
    """
    kin = contact.kin
    dt, n_t, n_w = kin.dt, kin.t.size, kin.n_wheels
    if n_w != vehicles.P.size:
        raise InputError("vehicles", n_w, f"the kinematics has {n_w} wheels, the vehicles "
                         f"{vehicles.P.size}")
    if not dt > 0.0:
        raise InputError("dt", dt, "must be > 0")
    c = _coefficients(dt, beta, gamma)
    c0, c1, c2, c3, c4, c5 = c
    bridge.factorise(c0, c3)
    vb = vehicles
    D, kt, ct, P = vb.D, vb.k_t, vb.c_t, vb.P
    Kv0 = vb.K - D.T @ (kt[:, None] * D)
    Cv0 = vb.C - D.T @ (ct[:, None] * D)
    V0 = c0 * vb.M + c3 * Cv0 + Kv0
    V0_inv = np.linalg.inv(V0)               # small and constant
    Yv = -V0_inv @ D.T                       # V0^{-1} (-D^T)
    H = kt + c3 * ct
    O = None if output_operator is None else bridge.outputs(output_operator)
    n_out = 0 if O is None else O.shape[0]
    nb, nv = bridge.n, vb.M.shape[0]
    cv = ct if convective else np.zeros_like(ct)

    def geometry(i):
        rows, block = bridge.reduce(*contact.operator(i))
        if convective:
            rr, rb = bridge.reduce(*contact.rate(i))
        else:
            rr, rb = np.zeros(0, int), np.zeros((0, n_w))
        return rows, block, rr, rb

    def contact_force(geo, i, u, x, ud, xd):
        rows, block, rr, rb = geo
        w = block.T @ u[rows]
        delta = w + kin.road[:, i] - D @ x
        ddot = block.T @ ud[rows] + rb.T @ u[rr] + kin.road_rate[:, i] - D @ xd
        return P + kt * delta + ct * ddot, w, delta

    def bridge_load(i, rows, block, f):
        out = np.zeros(nb)
        out[rows] -= block @ f
        if external is not None:
            out += _reduce_load(bridge, external(i))
        return out

    # start: static equilibrium (bridge at rest; vehicle at rest on its static tyre loads)
    u, ud = np.zeros(nb), np.zeros(nb)
    x, xd = np.zeros(nv), np.zeros(nv)
    geo = geometry(0)
    F, w, delta = contact_force(geo, 0, u, x, ud, xd)
    udd = bridge.initial_solve(bridge_load(0, geo[0], geo[1], F))
    xdd = sla.lu_solve(sla.lu_factor(vb.M), D.T @ (F - P))
    keep = np.arange(n_out) if history_rows is None else np.asarray(history_rows, dtype=int)
    out = np.empty((keep.size, n_t))
    o_max, o_min = np.full(n_out, -np.inf), np.full(n_out, np.inf)
    X = np.empty((nv, n_t))
    Fh = np.empty((n_w, n_t))
    Wh = np.empty((n_w, n_t))
    E = np.zeros(n_t) if energy else None
    Wk = np.zeros(n_t) if energy else None

    def record(i, u, x, F, w, delta, ud, xd):
        if n_out:
            y = O @ u
            out[:, i] = y[keep]
            np.maximum(o_max, y, out=o_max)
            np.minimum(o_min, y, out=o_min)
        X[:, i], Fh[:, i], Wh[:, i] = x, F, w
        if energy:
            E[i] = _energy(bridge, vb, Kv0, u, ud, x, xd, delta, kin.road[:, i], w)
        if observer is not None:
            observer(i, u)

    record(0, u, x, F, w, delta, ud, xd)
    for i in range(1, n_t):
        geo_new = geometry(i)
        rows, block, rr, rb = geo_new
        r, rdot = kin.road[:, i], kin.road_rate[:, i]
        # known parts of ÿ = c0 y − ā and ẏ = c3 y − v̄ at the new step
        ab, av = c0 * u + c1 * ud + c2 * udd, c0 * x + c1 * xd + c2 * xdd
        vbb, vbv = c3 * u + c4 * ud + c5 * udd, c3 * x + c4 * xd + c5 * xdd
        BTv = block.T @ vbb[rows] - D @ vbv
        g_known = kt * r + ct * (rdot - BTv)
        rhs_b = bridge.M @ ab + bridge.C @ vbb
        rhs_b[rows] -= block @ (P + g_known)
        if external is not None:
            rhs_b += _reduce_load(bridge, external(i))
        rhs_v = vb.M @ av + Cv0 @ vbv + D.T @ g_known
        zb = bridge.solve(rhs_b)
        zv = V0_inv @ rhs_v
        Yb = bridge.solve_block(rows, block)
        # R^T y = H (G^T y_b - D y_v) + c_t (Ġ^T y_b)
        RtZ = H * (block.T @ zb[rows] - D @ zv)
        S = np.diag(np.ones(n_w)) + H[:, None] * (block.T @ Yb[rows] - D @ Yv)
        if rr.size:
            RtZ += cv * (rb.T @ zb[rr])
            S += cv[:, None] * (rb.T @ Yb[rr])
        coef = np.linalg.solve(S, RtZ)
        u1 = zb - Yb @ coef
        x1 = zv - Yv @ coef
        udd1 = c0 * (u1 - u) - c1 * ud - c2 * udd
        xdd1 = c0 * (x1 - x) - c1 * xd - c2 * xdd
        ud1 = ud + dt * ((1.0 - gamma) * udd + gamma * udd1)
        xd1 = xd + dt * ((1.0 - gamma) * xdd + gamma * xdd1)
        F1, w1, delta1 = contact_force(geo_new, i, u1, x1, ud1, xd1)
        if energy:
            # trapezoidal work of the contact forces on the road input and on the
            # moving contact point: F·(Δr + Δgᵀ u_mid)
            um = 0.5 * (u + u1)
            dmove = block.T @ um[rows] - geo[1].T @ um[geo[0]]
            Wk[i] = Wk[i - 1] + 0.5 * (F + F1) @ (r - kin.road[:, i - 1] + dmove)
        u, ud, udd, x, xd, xdd = u1, ud1, udd1, x1, xd1, xdd1
        F, w, delta, geo = F1, w1, delta1, geo_new
        record(i, u, x, F, w, delta, ud, xd)
    return CoupledHistory(t=kin.t, outputs=out, vehicle=X, contact_forces=Fh,
                          deck_under_wheels=Wh, energy=E, work=Wk, n_solves=bridge.n_solves,
                          maximum=o_max, minimum=o_min)


def _reduce_load(bridge, f_free: np.ndarray) -> np.ndarray:
    if isinstance(bridge, ModalBridge):
        return bridge.phi.T @ f_free
    return np.asarray(f_free, dtype=float)


def _energy(bridge, vb: VehicleBlock, Kv0, u, ud, x, xd, delta, r, w) -> float:
    """Kinetic + strain + gravity energy from the static state [kN·m].

    With displacements from static equilibrium the weight and the tyre preload
    give the linear term ``P·(w + r)`` (the wheel loads' potential on the deck
    and the road), see docs/verification.md.
    """
    kin_e = 0.5 * (ud @ (bridge.M @ ud) + xd @ (vb.M @ xd))
    strain = 0.5 * (u @ (bridge.K @ u) + x @ (Kv0 @ x) + (vb.k_t * delta) @ delta)
    return float(kin_e + strain + vb.P @ (w + r))




# ------------------------------------------------------------------ the speed run
def _road(profile, traffic: Traffic, approach: str) -> tuple[np.ndarray, np.ndarray]:
    """Road elevation r and its rate ṙ = ± v dr/ds under every wheel (n_wheels, n_t)."""
    r = np.zeros(traffic.station.shape)
    rd = np.zeros(traffic.station.shape)
    for p, sl in zip(traffic.paths, traffic.wheel_slices, strict=True):
        for w, row in enumerate(range(sl.start, sl.stop)):
            track = 0 if (p.wheel_y[w] >= 0.0 or profile.n_tracks == 1) else 1
            s = traffic.station[row]
            r[row] = profile.elevation_at(s, track, outside=0.0)
            rd[row] = p.sign * p.speed * profile.slope_at(s, track, outside=0.0)
    if approach == "smooth":
        r[~traffic.on_deck] = 0.0
        rd[~traffic.on_deck] = 0.0
    return r, rd


def _entries(vehicles, lane_offset: float, direction: str) -> tuple[VehicleEntry, ...]:
    if isinstance(vehicles, VehicleEntry):
        return (vehicles,)
    if hasattr(vehicles, "matrices"):
        return (VehicleEntry(vehicles, lane_offset=lane_offset, direction=direction),)
    out = tuple(v if isinstance(v, VehicleEntry) else
                VehicleEntry(v, lane_offset=lane_offset, direction=direction) for v in vehicles)
    if not out:
        raise InputError("traffic", vehicles, "at least one vehicle")
    return out


def _external_loads(bridge, ops, traffic: Traffic, opt) -> sp.csc_matrix | None:
    """The loads the vertical contact does not carry: centrifugal force, transport to the centroid.

    :func:`bridgedyn.coupling.moving_load.wheel_deck_forces` of the static
    wheel loads, minus the vertical force and its lateral-offset moment that
    the contact applies, i.e. the centrifugal force with its moment and the
    superelevation terms of the static loads (zero on a straight flat deck).
    """
    from bridgedyn.coupling.moving_load import wheel_deck_forces

    total = None
    for e, p, sl in zip(traffic.entries, traffic.paths, traffic.wheel_slices, strict=True):
        veh = e.vehicle
        st = traffic.station[sl]
        path = _ShiftedPath(p, st, traffic.on_deck[sl])
        P = np.repeat(np.asarray(veh.static_wheel_loads(), float)[:, None], st.shape[1], axis=1)
        g = wheel_deck_forces(veh, P, path, ops.geometry(st), centrifugal=opt.centrifugal_mass)
        g[:, 2] += P * path.wheels_on_deck
        g[:, 3] += P * p.wheel_lateral[:, None] * path.wheels_on_deck
        if not np.any(np.abs(g) > 1e-9 * max(1.0, float(P.max()))):
            continue
        for w in range(st.shape[0]):
            Fw = ops.at(st[w], "consistent").load(g[w])
            total = Fw if total is None else total + Fw
    return None if total is None else total.tocsc()


class _ShiftedPath:
    """A VehiclePath seen on the common time grid of the traffic (the time-dependent
    attributes are replaced; everything else is the path's own)."""

    def __init__(self, path, stations, on_deck, cm_station=None, deck_length=None) -> None:
        self._path = path
        self.wheel_stations, self.wheels_on_deck = stations, on_deck
        if cm_station is not None:
            self.cm_station = cm_station
            self.cm_on_deck = (cm_station >= 0.0) & (cm_station <= deck_length)
            self.n_t = cm_station.size

    def __getattr__(self, name):
        return getattr(self._path, name)


def run_coupled(bridge, vehicles, profile, *, speed: float, lane_offset: float = 0.0,
                direction: str = "forward", entry_station: float | None = None,
                approach_length: float = 0.0, approach: str = "smooth", options=None,
                progress: Callable[..., None] | None = None, convective: bool = True,
                deck_width: float | None = None) -> SpeedRun:
    """The fully coupled vehicle-bridge run at one speed, as a :class:`SpeedRun`.

    Same inputs and result type as :func:`bridgedyn.coupling.iteration.run_iterative`
    (``method="coupled"``, one record: ``iterations[0]``), so the three
    methods tabulate alike.

    Parameters
    ----------
    bridge : BridgeModel
    vehicles : RoadVehicle, VehicleEntry or sequence of them
        One vehicle (on the path given by ``lane_offset`` and ``direction``)
        or several, each with its own lane, direction, delay and speed.
    profile : RoadProfile
        Road elevation along the stations (track 0 under left wheels, 1 right).
    speed : float
        [m/s] (of every vehicle that does not give its own).
    lane_offset, direction, entry_station, approach_length, approach :
        The path, as for ``run_iterative``.
    options : IterationOptions, optional
        Used fields: ``integrator`` ("newmark" or "modal": the retained
        ``n_modes``, no static correction), ``n_modes``, ``beta``/``gamma``
        (``alpha`` must be 0), ``dt``, ``load_mode`` ("node" = the deck node
        nearest each wheel, otherwise the element's shape functions),
        ``start_from``, ``history_stations``, ``centrifugal_mass``,
        ``points_per_period``.
    progress : callable, optional
        Called as ``progress(1, None)`` when done.
    convective : bool
        Include v ∂w/∂s in the tyre-damper velocity.
    deck_width : float, optional
        Deck width [m] for the lane check; default ``bridge.deck_width`` if
        the model has one, else no check.

    Returns
    -------
    SpeedRun
        ``iterations[0].contact_forces`` has the wheels of all vehicles
        (vehicle after vehicle); ``condensed`` and ``deck_forces`` are those
        of the first vehicle; the crawl (for the DAF) is that of the first
        vehicle, with the wheels at their own positions.
    """
    from bridgedyn.coupling.crawl import run_crawl
    from bridgedyn.coupling.deviation import force_spectrum
    from bridgedyn.coupling.iteration import IterationOptions
    from bridgedyn.coupling.moving_load import condensed_deck_forces
    from bridgedyn.coupling.setup import bridge_cache
    from bridgedyn.coupling.time_step import profile_wavelength_min, run_time_step
    from bridgedyn.units import ms_to_kmh
    from bridgedyn.vehicle import condense_to_centre, vehicle_modes

    opt = options if options is not None else IterationOptions()
    if not (speed > 0.0 and np.isfinite(speed)):
        raise InputError("analysis.speed", speed, "a finite speed > 0 m/s")
    if approach not in ("smooth", "rough"):
        raise InputError("analysis.approach", approach, "'smooth' or 'rough'")
    if opt.alpha != 0.0:
        raise InputError("analysis.newmark.alpha", opt.alpha,
                         "the coupled solver uses Newmark's rule: alpha must be 0")
    entries = _entries(vehicles, lane_offset, direction)
    cache = bridge_cache(bridge)
    ops = cache.operators
    modes = cache.modes(opt.n_modes)
    warn: list[str] = []
    lam_min = profile_wavelength_min(profile)
    f_veh = max(float(np.max(vehicle_modes(e.vehicle).frequencies_hz)) for e in entries)
    f_br = float(np.max(modes.frequencies_hz))
    v_max = max(speed if e.speed is None else e.speed for e in entries)
    dt, notes = run_time_step(f_veh, f_br, v_max, lam_min, dt=opt.dt,
                              points_per_period=opt.points_per_period)
    warn += notes
    width = deck_width if deck_width is not None else getattr(bridge, "deck_width", None)
    traffic = build_traffic(entries, dt=dt, deck_length=bridge.deck_length,
                            entry_station=entry_station, approach_length=approach_length,
                            deck_width=width, default_speed=speed)
    r, rd = _road(profile, traffic, approach)
    kin = WheelKinematics(t=traffic.t, station=traffic.station, lateral=traffic.lateral,
                          on_deck=traffic.on_deck, road=r, road_rate=rd)
    contact = DeckContact(bridge, kin, "node" if opt.load_mode == "node" else "consistent")
    hist = opt.history_stations if opt.history_stations is not None \
        else tuple(0.5 * (a + b) for a, b in bridge.spans)
    outputs = cache.outputs(tuple(hist))
    C, a0, a1 = bridge.rayleigh(cache.modes(max(bridge.damping_modes)))
    asm = bridge.assembly
    if opt.integrator == "modal":
        rep = ModalBridge(modes.phi, modes.omega, rayleigh=(a0, a1))
    elif opt.integrator == "newmark":
        rep = DirectBridge(asm.M, C, asm.K)
    else:
        raise InputError("analysis.integrator", opt.integrator, "'newmark' or 'modal'")
    ext = _external_loads(bridge, ops, traffic, opt)
    external = None
    if ext is not None:
        ptr, idx, val = ext.indptr, ext.indices, ext.data

        def external(i: int) -> np.ndarray:
            f = np.zeros(asm.n_free)
            f[idx[ptr[i]:ptr[i + 1]]] = val[ptr[i]:ptr[i + 1]]
            return f

    beta = 0.25 if opt.beta is None else opt.beta
    gamma = 0.5 if opt.gamma is None else opt.gamma
    h = integrate_coupled(rep, VehicleBlock.of([e.vehicle for e in entries]), contact,
                          output_operator=outputs.operator, history_rows=outputs.history_rows,
                          beta=beta, gamma=gamma, convective=convective, external=external)
    maximum, minimum, history = h.maximum, h.minimum, h.outputs
    if opt.start_from == "self-weight":
        sw = outputs.operator @ cache.self_weight_state() + outputs.self_weight_correction
        maximum, minimum = maximum + sw, minimum + sw
        history = history + sw[outputs.history_rows][:, None]
    env = outputs.envelopes(maximum, minimum, len(bridge.spans))
    if np.any(h.contact_forces < 0.0):
        w = np.flatnonzero((h.contact_forces < 0.0).any(axis=1))
        warn.append(f"wheel lift-off (negative contact force) at wheel(s) {(w + 1).tolist()}: "
                    "the linear contact model pulls the wheel down; results are not reliable")
    first, p0, sl0 = entries[0].vehicle, traffic.paths[0], traffic.wheel_slices[0]
    forces0 = h.contact_forces[sl0]
    view = _ShiftedPath(p0, traffic.station[sl0], traffic.on_deck[sl0], traffic.cm_station[0],
                        bridge.deck_length)
    geo = ops.geometry(traffic.cm_station[0])
    deck_forces = condensed_deck_forces(first, forces0, view, geo,
                                        centrifugal=opt.centrifugal_mass)
    on = view.cm_on_deck
    fr, amp = force_spectrum(deck_forces[2, on] if on.sum() > 1 else deck_forces[2], dt)
    record = IterationRecord(
        index=1, deviation_percent=None, road_under_wheels=r + h.deck_under_wheels,
        contact_forces=h.contact_forces, condensed=condense_to_centre(first, forces0),
        deck_forces=deck_forces, spectrum_frequency_hz=fr, spectrum_amplitude=amp,
        histories=outputs.histories(history), span_max_displacement=env[0],
        span_max_positive_moment=env[1], span_min_moment=env[2], span_max_torsion=env[3])
    crawl = run_crawl(bridge, first, lane_offset=entries[0].lane_offset,
                      direction=entries[0].direction, entry_station=entry_station,
                      load_mode="wheels", history_stations=hist)
    with np.errstate(divide="ignore", invalid="ignore"):
        daf_d = np.where(crawl.span_max_displacement > 0,
                         env[0] / crawl.span_max_displacement, np.nan)
        daf_m = np.where(crawl.span_max_positive_moment > 0,
                         env[1] / crawl.span_max_positive_moment, np.nan)
    if len(entries) > 1:
        warn.append("several vehicles: the DAF divides by the crawl of the first vehicle alone")
    if progress is not None:
        progress(1, None)
    return SpeedRun(
        speed_kmh=ms_to_kmh(speed), speed=float(speed), dt=float(dt), t=traffic.t,
        cm_station=traffic.cm_station[0], wheel_stations=traffic.station, iterations=(record,),
        converged=True, warnings=tuple(warn),
        crawl_span_max_displacement=crawl.span_max_displacement,
        crawl_span_max_positive_moment=crawl.span_max_positive_moment,
        daf_displacement=daf_d, daf_moment=daf_m, method="coupled",
        lane_offset=float(entries[0].lane_offset),
        load_mode="node" if opt.load_mode == "node" else "wheels", integrator=opt.integrator)


#: The analysis methods by their scenario name (``analysis.method``).
METHOD_NAMES = ("moving-force", "iterative", "coupled")


def method_runner(method: str) -> Callable[..., SpeedRun]:
    """The run function of an analysis method: ``f(bridge, vehicle, profile, *, speed, ...)``.

    Raises
    ------
    InputError
        ``analysis.method`` not one of :data:`METHOD_NAMES` (with the closest name).
    """
    import difflib

    from bridgedyn.coupling import iteration

    runners = {"moving-force": iteration.run_moving_force, "iterative": iteration.run_iterative,
               "coupled": run_coupled}
    if method not in runners:
        close = difflib.get_close_matches(str(method), METHOD_NAMES, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise InputError("analysis.method", method, f"one of {', '.join(METHOD_NAMES)}{hint}")
    return runners[method]


__all__ = ["METHOD_NAMES", "CoupledHistory", "DirectBridge", "ModalBridge", "VehicleBlock",
           "VehicleEntry", "integrate_coupled", "method_runner", "run_coupled"]
