"""The rigid-deck vehicle response of every iteration (steps 1 and 6 of the paper's method).

The vehicle is driven by the (equivalent) road under its wheels, ``K_r r + C_r ṙ``,
and integrated by :class:`bridgedyn.solvers.newmark_filter.NewmarkFilter` (Newmark's
average-acceleration rule as one linear recurrence in a compiled loop): the same result
as :func:`bridgedyn.vehicle.rigid_deck_response` to round-off (the tests compare them,
1e-9), with the same starting state (static equilibrium on the road at t = 0),
contact forces (:func:`bridgedyn.vehicle.contact_forces`) and lift-off report. If the
filter reports itself unusable the step-by-step function is used.

Units: t, kN, m, s.
"""

from __future__ import annotations

import numpy as np

from bridgedyn.solvers.newmark_filter import NewmarkFilter
from bridgedyn.vehicle import (
    VehicleResponse,
    contact_forces,
    detect_lift_off,
    rigid_deck_response,
)


class VehicleFilter:
    """The vehicle's rigid-deck response for one dt (its filter built once per speed)."""

    def __init__(self, vehicle, dt: float, path=None) -> None:
        from bridgedyn.coupling.braking import braking_body_load

        self.vehicle = vehicle
        self.dt = float(dt)
        # The braking pitch moment along ``path`` (None: at constant speed, no load).
        self.body_load = None if path is None else braking_body_load(vehicle, path)
        self.K_r, self.C_r = vehicle.road_input_matrices()
        self._filter = NewmarkFilter(*vehicle.matrices(), self.dt)
        #: The static wheel loads [kN], solved once for every iteration's response.
        self.static_loads = vehicle.static_wheel_loads()
        self.usable = self._filter.usable
        self._last: tuple | None = None

    def response(self, road: np.ndarray, *, wheel_positions=None) -> VehicleResponse:
        """Same as ``rigid_deck_response(vehicle, road, dt, wheel_positions=...)``.

        The last response is kept: asked again for the same ``road`` object (the
        iteration's record asks for the accelerations of the run it just made) it is
        returned without integrating again.
        """
        if self._last is not None and self._last[0] is road and self._last[1] is wheel_positions:
            return self._last[2]
        out = self._response(road, wheel_positions)
        self._last = (road, wheel_positions, out)
        return out

    def _response(self, road, wheel_positions) -> VehicleResponse:
        fb = self.body_load
        if not self.usable:
            return rigid_deck_response(self.vehicle, road, self.dt,
                                       wheel_positions=wheel_positions, body_load=fb)
        road = np.asarray(road, dtype=float)
        rate = np.gradient(road, self.dt, axis=1)
        f = self.K_r @ road + self.C_r @ rate                     # (n, n_t)
        f0 = self.K_r @ road[:, 0]
        if fb is not None:
            f, f0 = f + fb, f0 + fb[:, 0]
        u0 = np.linalg.solve(self._filter.K, f0)
        u, v, a = self._filter.run(f, u0)
        forces = contact_forces(self.vehicle, u, v, road, rate, self.static_loads)
        t = np.arange(f.shape[1]) * self.dt
        lift = detect_lift_off(forces, t, wheel_positions)
        return VehicleResponse(t=t, u=u, v=v, a=a, contact_forces=forces,
                               static_wheel_loads=self.static_loads.copy(),
                               lift_off=lift, warnings=lift.warnings())
