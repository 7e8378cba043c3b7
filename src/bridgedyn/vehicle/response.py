"""Response of a vehicle to the road under its wheels on a rigid deck (step 1 of the method).

The vehicle is integrated with Newmark's average-acceleration rule
(:class:`bridgedyn.solvers.newmark.Newmark`) under the road input

.. math:: M \\ddot u + C \\dot u + K u = K_r r(t) + C_r \\dot r(t),

``u`` measured from static equilibrium on a flat road. The contact force of
wheel i (compression positive, static plus dynamic) is

.. math:: F_i = P_i + k_i (r_i - u_{w,i}) + c_i (\\dot r_i - \\dot u_{w,i}).

A negative F_i means the wheel would leave the road: the linear model does not
allow it, so the result reports it (count, first time, first position) and
carries a warning; forces are never clipped.

Units: m, s, kN.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bridgedyn.errors import InputError, require_positive
from bridgedyn.solvers.newmark import Newmark
from bridgedyn.vehicle.model import RoadVehicle


@dataclass(frozen=True)
class LiftOff:
    """Where the contact force of each wheel would be negative (tension).

    Attributes
    ----------
    count : ndarray of int, shape (n_wheels,)
        Number of time points with a negative contact force.
    first_time : ndarray, shape (n_wheels,)
        First such time [s]; NaN for a wheel that stays on the road.
    first_position : ndarray, shape (n_wheels,)
        Position of the wheel at that time [m] (from ``wheel_positions``);
        NaN where unknown or for a wheel that stays on the road.
    """

    count: np.ndarray
    first_time: np.ndarray
    first_position: np.ndarray

    @property
    def any(self) -> bool:
        """True if any wheel would leave the road."""
        return bool(np.any(self.count > 0))

    def warnings(self) -> tuple[str, ...]:
        """One sentence per wheel that would leave the road (wheels numbered from 1)."""
        out = []
        for i in np.flatnonzero(self.count > 0):
            where = f"t = {self.first_time[i]:.4g} s"
            if np.isfinite(self.first_position[i]):
                where += f", x = {self.first_position[i]:.4g} m"
            out.append(f"wheel {i + 1} would leave the road at {self.count[i]} time points, "
                       f"first at {where}: the linear model is not valid there")
        return tuple(out)


def detect_lift_off(contact_forces: np.ndarray, t: np.ndarray,
                    wheel_positions: np.ndarray | None = None) -> LiftOff:
    """Find the time points where a contact force is negative.

    Parameters
    ----------
    contact_forces : ndarray, shape (n_wheels, n_t)
        Contact forces [kN], compression positive.
    t : ndarray, shape (n_t,)
        Time [s].
    wheel_positions : ndarray, shape (n_wheels, n_t), optional
        Position of each wheel along the road [m].

    Returns
    -------
    LiftOff
    """
    negative = contact_forces < 0.0
    count = negative.sum(axis=1)
    first = np.argmax(negative, axis=1)
    lifted = count > 0
    rows = np.arange(contact_forces.shape[0])
    first_time = np.where(lifted, t[first], np.nan)
    first_position = np.full(contact_forces.shape[0], np.nan)
    if wheel_positions is not None:
        first_position = np.where(lifted, wheel_positions[rows, first], np.nan)
    return LiftOff(count=count, first_time=first_time, first_position=first_position)


@dataclass(frozen=True)
class VehicleResponse:
    """Motion and contact forces of a vehicle on a rigid deck.

    Attributes
    ----------
    t : ndarray, shape (n_t,)
        Time [s].
    u, v, a : ndarray, shape (n_dof, n_t)
        Displacement [m, rad] from static equilibrium, velocity and acceleration,
        in the vehicle's DOF order.
    contact_forces : ndarray, shape (n_wheels, n_t)
        Static plus dynamic contact force of each wheel [kN], compression positive.
    static_wheel_loads : ndarray, shape (n_wheels,)
        The static part [kN].
    lift_off : LiftOff
        Where a contact force would be negative.
    warnings : tuple of str
        Reasons not to trust parts of the result (e.g. a wheel leaving the road).
    """

    t: np.ndarray
    u: np.ndarray
    v: np.ndarray
    a: np.ndarray
    contact_forces: np.ndarray
    static_wheel_loads: np.ndarray
    lift_off: LiftOff
    warnings: tuple[str, ...]

    @property
    def dynamic_forces(self) -> np.ndarray:
        """Dynamic part of the contact forces [kN], shape (n_wheels, n_t)."""
        return self.contact_forces - self.static_wheel_loads[:, None]


def contact_forces(vehicle: RoadVehicle, u: np.ndarray, v: np.ndarray, road: np.ndarray,
                   road_rate: np.ndarray, static_loads: np.ndarray | None = None
                   ) -> np.ndarray:
    """Static plus dynamic contact forces [kN], compression positive, shape (n_wheels, n_t).

    Parameters
    ----------
    vehicle : RoadVehicle
    u, v : ndarray, shape (n_dof, n_t)
        Displacement [m] from static equilibrium and velocity [m/s].
    road, road_rate : ndarray, shape (n_wheels, n_t)
        Road elevation under each wheel [m] and its rate [m/s].
    static_loads : ndarray, shape (n_wheels,), optional
        ``vehicle.static_wheel_loads()`` when the caller has them [kN] (a run's every
        iteration: solved once).
    """
    static = vehicle.static_wheel_loads() if static_loads is None else static_loads
    dofs = vehicle.wheel_dof
    k = np.asarray(vehicle.tyre_stiffness, dtype=float)[:, None]
    c = np.asarray(vehicle.tyre_damping, dtype=float)[:, None]
    # P + (k (r − u) + c (ṙ − u̇)) with two temporaries instead of six (the same operations).
    forces = np.subtract(road, u[dofs])
    forces *= k
    rate = np.subtract(road_rate, v[dofs])
    rate *= c
    forces += rate
    forces += np.asarray(static, dtype=float)[:, None]
    return forces


def _wheel_array(name: str, value, shape: tuple[int, int]) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 1 and shape[0] == 1:
        arr = arr[None, :]
    if arr.shape != shape:
        error = InputError(name, f"array of shape {arr.shape}",
                           f"must have shape {shape}: one row per wheel, one column per time point")
        raise error
    if not np.all(np.isfinite(arr)):
        error = InputError(name, "array with NaN or inf", "must hold finite numbers")
        raise error
    return arr


def rigid_deck_response(
    vehicle: RoadVehicle,
    road: np.ndarray,
    dt: float,
    *,
    road_rate: np.ndarray | None = None,
    wheel_positions: np.ndarray | None = None,
    body_load: np.ndarray | None = None,
) -> VehicleResponse:
    """Integrate the vehicle over the road under its wheels on a rigid deck.

    The vehicle starts at rest (v = 0) in static equilibrium on the road as it
    is under the wheels at t = 0 (``u0 = K⁻¹ (K_r r(0) + f_b(0))``), so a road that starts
    at 0, as a wheel before the start of a profile does, starts at u = 0.

    Parameters
    ----------
    vehicle : RoadVehicle
        Any vehicle model (:class:`~bridgedyn.vehicle.model.Vehicle`,
        :class:`~bridgedyn.vehicle.reduced.QuarterCar`, ...).
    road : ndarray, shape (n_wheels, n_t)
        Road elevation under each wheel at each time point [m], positive up;
        the caller builds it from the profile, the speed and ``wheel_x`` (a
        wheel off the profile sees 0). A 1-D array is accepted for a one-wheel model.
    dt : float
        Time step [s], > 0.
    road_rate : ndarray, shape (n_wheels, n_t), optional
        dr/dt [m/s]; by default ``np.gradient(road, dt, axis=1)``.
    wheel_positions : ndarray, shape (n_wheels, n_t), optional
        Position of each wheel along the road [m], to locate a lift-off.
    body_load : ndarray, shape (n_dof, n_t), optional
        Further generalised forces f_b on the vehicle DOFs [kN, kN·m], e.g. the braking
        pitch moment (:func:`bridgedyn.vehicle.model.pitch_load` times the acceleration).

    Returns
    -------
    VehicleResponse
    """
    require_positive("dt", dt)
    road = np.asarray(road, dtype=float)
    if road.ndim == 1:
        road = road[None, :]
    if road.ndim != 2 or road.shape[1] < 2:
        error = InputError("road", f"array of shape {road.shape}",
                           "must be 2-D (n_wheels, n_t) with at least two time points")
        raise error
    shape = (vehicle.n_wheels, road.shape[1])
    road = _wheel_array("road", road, shape)
    if road_rate is None:
        road_rate = np.gradient(road, dt, axis=1)
    road_rate = _wheel_array("road_rate", road_rate, shape)
    if wheel_positions is not None:
        wheel_positions = _wheel_array("wheel_positions", wheel_positions, shape)
    M, C, K = vehicle.matrices()
    K_r, C_r = vehicle.road_input_matrices()
    f = K_r @ road + C_r @ road_rate
    f0 = K_r @ road[:, 0]
    if body_load is not None:
        fb = _wheel_array("body_load", body_load, (vehicle.n_dof, road.shape[1]))
        f, f0 = f + fb, f0 + fb[:, 0]
    u0 = np.linalg.solve(K, f0)
    history = Newmark(M, C, K, dt).run(f, u0=u0)
    forces = contact_forces(vehicle, history.u, history.v, road, road_rate)
    lift_off = detect_lift_off(forces, history.t, wheel_positions)
    return VehicleResponse(
        t=history.t, u=history.u, v=history.v, a=history.a, contact_forces=forces,
        static_wheel_loads=vehicle.static_wheel_loads(), lift_off=lift_off,
        warnings=lift_off.warnings(),
    )
