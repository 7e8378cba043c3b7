r"""Independent reference for vehicle-bridge interaction on a simply supported beam.

A second method, not the package's finite-element path: the Galerkin (modal)
equations of an Euler-Bernoulli simply supported beam, with the exact modes
:math:`\phi_n(x) = \sin(n\pi x/L)`, coupled to a planar vehicle whose tyres
(or contact springs) touch the beam at ``x_j(t) = x_0 + v t + a t²/2 + a_j`` (a the
vehicle's constant acceleration, 0 by default; the speed ``v + a t`` enters the
convective term), integrated by
``scipy.integrate.solve_ivp`` (DOP853) at a tight tolerance. This is the
formulation of Yang & Yau (1997, eqs. 1-4) and of Biggs (1964, §8.5) for a
sprung mass, written for any number of contact points:

.. math::
    \ddot q_n + 2\zeta\omega_n\dot q_n + \omega_n^2 q_n
        = -\frac{2}{\bar m L}\sum_j \phi_n(x_j) F_j,\qquad
    M_v\ddot z + C_v^0\dot z + K_v^0 z = D^T (F - P),

.. math::
    F_j = P_j + k_j(w_j + r_j - z_{d(j)}) + c_j(\dot w_j + \dot r_j - \dot z_{d(j)}),\quad
    w_j = \sum_n \phi_n(x_j) q_n,\quad
    \dot w_j = \sum_n \big(\phi_n(x_j)\dot q_n + v\,\phi_n'(x_j) q_n\big),

with contact only while ``0 <= x_j <= L`` (off the beam the wheel is on a
rigid road). Units: kN, m, s, t.

References
----------
Yang, Y. B., Yau, J. D. (1997). Vehicle-bridge interaction element for
dynamic analysis. J. Struct. Eng. ASCE 123(11), 1512-1518.
Biggs, J. M. (1964). Introduction to Structural Dynamics. McGraw-Hill, ch. 8.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from itertools import pairwise

import numpy as np
from scipy.integrate import solve_ivp

from bridgedyn.units import G


@dataclass(frozen=True)
class ModalBeam:
    """Simply supported Euler-Bernoulli beam: span [m], EI [kN·m²], mass [t/m], damping ratio."""

    span: float
    EI: float
    mass_per_length: float
    damping_ratio: float = 0.0

    def omega(self, n_modes: int) -> np.ndarray:
        """Circular frequencies [rad/s] of modes 1..n_modes."""
        k = np.arange(1, n_modes + 1) * np.pi / self.span
        return k**2 * np.sqrt(self.EI / self.mass_per_length)


@dataclass(frozen=True)
class ReferenceHistory:
    """Reference response: time [s], midspan deflection [m, up +], contact forces [kN]."""

    t: np.ndarray
    midspan: np.ndarray
    contact_forces: np.ndarray
    vehicle: np.ndarray
    peak_time: float
    peak_value: float


def sprung_vehicle_on_beam(
    beam: ModalBeam,
    M_v: np.ndarray,
    C_v: np.ndarray,
    K_v: np.ndarray,
    wheel_dof: np.ndarray,
    wheel_x: np.ndarray,
    k_t: np.ndarray,
    c_t: np.ndarray,
    speed: float,
    *,
    road: Callable[[np.ndarray], np.ndarray] | None = None,
    road_slope: Callable[[np.ndarray], np.ndarray] | None = None,
    road_breaks: tuple[float, ...] = (),
    x_start: float = 0.0,
    t_end: float | None = None,
    n_modes: int = 12,
    n_out: int = 4001,
    rtol: float = 1e-10,
    acceleration: float = 0.0,
) -> ReferenceHistory:
    """Modal reference for a planar vehicle crossing the beam (constant speed or acceleration).

    Parameters
    ----------
    beam : ModalBeam
    M_v, C_v, K_v : ndarray (n_v, n_v)
        Vehicle matrices WITH the tyres to a fixed ground, as in
        ``RoadVehicle.matrices()``.
    wheel_dof : ndarray of int (n_w,)
        DOF each tyre acts on.
    wheel_x : ndarray (n_w,)
        Wheel positions from the CM [m], forward positive.
    k_t, c_t : ndarray (n_w,)
        Tyre (contact) stiffness [kN/m] and damping [kN·s/m].
    speed : float
        [m/s] at t = 0.
    road, road_slope : callable(x) -> r [m], dr/dx, optional
        Road elevation under a wheel at beam coordinate x (same for all
        wheels); smooth (zero) by default.
    road_breaks : tuple of float
        Coordinates [m] where the road slope jumps (the integration restarts
        there).
    x_start : float
        Beam coordinate of the CM at t = 0 [m] (the leading wheel should
        not be on the beam yet).
    t_end : float, optional
        Default: until the last wheel leaves the beam.
    n_modes : int
    n_out : int
        Number of output times.
    rtol : float
    acceleration : float
        Constant acceleration [m/s²] from t = 0 (braking, a < 0, only while the vehicle
        does not stop before ``t_end``).

    Returns
    -------
    ReferenceHistory
    """
    L, mb = beam.span, beam.mass_per_length
    om = beam.omega(n_modes)
    nvec = np.arange(1, n_modes + 1)
    n_v, n_w = M_v.shape[0], wheel_dof.size
    D = np.zeros((n_w, n_v))
    D[np.arange(n_w), wheel_dof] = 1.0
    Kv0 = K_v - D.T @ (k_t[:, None] * D)
    Cv0 = C_v - D.T @ (c_t[:, None] * D)
    Minv = np.linalg.inv(M_v)
    # static wheel loads on a flat rigid road, as the package defines them
    e = _rigid_lift(n_v, wheel_dof)
    z_s = np.linalg.solve(K_v, -G * (M_v @ e))
    P = -k_t * z_s[wheel_dof]
    r_fn = road if road is not None else (lambda x: np.zeros_like(x))
    rs_fn = road_slope if road_slope is not None else (lambda x: np.zeros_like(x))
    acc = float(acceleration)

    def covered(t):
        return speed * t + 0.5 * acc * t * t

    def time_to(d):
        d = np.asarray(d, dtype=float)
        if acc == 0.0:
            return d / speed
        return 2.0 * d / (speed + np.sqrt(np.maximum(speed * speed + 2.0 * acc * d, 0.0)))

    if t_end is None:
        t_end = float(time_to(L - x_start - wheel_x.min()))
    # The reference integrates a moving vehicle: a stop before t_end (also one before the
    # last wheel leaves the beam, where time_to's clamped root gives a t_end past the stop)
    # is outside it.
    if acc < 0.0 and speed + acc * t_end < 0.0:
        msg = (f"the vehicle braking at {acc} m/s² from {speed} m/s stops at "
               f"t = {-speed / acc:.4f} s, before t_end = {t_end} s: the reference covers a "
               f"moving vehicle only")
        raise ValueError(msg)
    c_modal = 2.0 * beam.damping_ratio * om
    scale = 2.0 / (mb * L)

    def split(y):
        return (y[:n_modes], y[n_modes:2 * n_modes], y[2 * n_modes:2 * n_modes + n_v],
                y[2 * n_modes + n_v:])

    def contact(t, y):
        q, qd, z, zd = split(y)
        xw = x_start + covered(t) + wheel_x
        v_t = speed + acc * t
        on = (xw >= 0.0) & (xw <= L)
        arg = np.outer(xw, nvec) * np.pi / L
        phi = np.sin(arg) * on[:, None]
        dphi = (np.pi / L) * nvec * np.cos(arg) * on[:, None]
        w = phi @ q
        wd = phi @ qd + v_t * (dphi @ q)
        F = P + k_t * (w + r_fn(xw) - D @ z) + c_t * (wd + v_t * rs_fn(xw) - D @ zd)
        return F, phi

    def rhs(t, y):
        q, qd, z, zd = split(y)
        F, phi = contact(t, y)
        qdd = -c_modal * qd - om**2 * q - scale * (phi.T @ F)
        zdd = Minv @ (D.T @ (F - P) - Cv0 @ zd - Kv0 @ z)
        return np.concatenate([qd, qdd, zd, zdd])

    # break the integration where a wheel enters or leaves the beam (force jumps)
    marks = np.concatenate([[0.0, L], np.asarray(road_breaks, dtype=float)])
    gaps = (marks[:, None] - x_start - wheel_x[None, :]).ravel()
    crossings = time_to(gaps[gaps > 0.0])
    events = sorted({0.0, t_end, *[float(t) for t in crossings if 0.0 < t < t_end]})
    t_out = np.linspace(0.0, t_end, n_out)
    y = np.zeros(2 * n_modes + 2 * n_v)
    sols = []
    for a, b in pairwise(events):
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=rtol, atol=1e-14,
                        dense_output=True)
        sols.append(sol)
        y = sol.y[:, -1]

    def state(t):
        for (a, b), s in zip(pairwise(events), sols, strict=True):
            if a <= t <= b:
                return s.sol(t)
        return sols[-1].sol(t)

    Y = np.column_stack([state(t) for t in t_out])
    mid = np.sin(nvec * np.pi / 2.0) @ Y[:n_modes]
    Fh = np.column_stack([contact(t, Y[:, i])[0] for i, t in enumerate(t_out)])
    k = int(np.argmin(mid))
    t_pk, v_pk = _refine_min(lambda t: float(np.sin(nvec * np.pi / 2.0) @ state(t)[:n_modes]),
                             t_out, k)
    return ReferenceHistory(t=t_out, midspan=mid, contact_forces=Fh,
                            vehicle=Y[2 * n_modes:2 * n_modes + n_v], peak_time=t_pk,
                            peak_value=v_pk)


def _rigid_lift(n_v: int, wheel_dof: np.ndarray) -> np.ndarray:
    """Unit rigid upward translation: bounce DOF(s) and unsprung masses 1, rotations 0.

    The planar models here order DOFs as [bounce, (pitch), unsprung...]; a
    1-DOF sprung mass is just [bounce].
    """
    e = np.zeros(n_v)
    e[0] = 1.0
    e[wheel_dof] = 1.0
    return e


def _refine_min(f: Callable[[float], float], t: np.ndarray, k: int) -> tuple[float, float]:
    """Time and value of the minimum of f near t[k] (bounded scalar minimisation)."""
    from scipy.optimize import minimize_scalar

    lo, hi = t[max(k - 1, 0)], t[min(k + 1, t.size - 1)]
    res = minimize_scalar(f, bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-9 * max(1.0, hi)})
    return float(res.x), float(res.fun)
