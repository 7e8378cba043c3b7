"""The rigid-deck vehicle response of every iteration, integrated as a linear filter.

:func:`bridgedyn.vehicle.rigid_deck_response` steps Newmark's rule in Python,
~25 µs per step: for the paper's runs (~21 000 steps, ~3 iterations, 3
speeds) that is most of a modal-superposition analysis. The vehicle is small
(9 DOFs) and linear, so the same Newmark recurrence is evaluated here at
once: with the equation of motion imposed at every step
(``a = M⁻¹(f − C v − K u)``) the average-acceleration step is the linear map

.. math:: z_{k+1} = A z_k + B_0 f_k + B_1 f_{k+1}, \\qquad z = (u, v),

which, diagonalised (``A = V Λ V⁻¹``, 2n first-order complex recurrences),
is run by ``scipy.signal.lfilter``. The result is the same as
:func:`rigid_deck_response` to round-off (the tests compare them, 1e-9), with
the same starting state (static equilibrium on the road at t = 0), contact
forces (:func:`bridgedyn.vehicle.contact_forces`) and lift-off report. If A
is badly conditioned for diagonalisation the step-by-step function is used.

Units: t, kN, m, s.
"""

from __future__ import annotations

import numpy as np
import scipy.signal as sig

from bridgedyn.vehicle import (
    VehicleResponse,
    contact_forces,
    detect_lift_off,
    rigid_deck_response,
)

#: Largest condition number of the eigenvector matrix accepted for the filter form.
_MAX_COND = 1e8


class VehicleFilter:
    """Newmark (average acceleration) of one vehicle as a linear filter, for one dt."""

    def __init__(self, vehicle, dt: float) -> None:
        self.vehicle = vehicle
        self.dt = float(dt)
        M, C, K = (np.asarray(X, dtype=float) for X in vehicle.matrices())
        self.K_r, self.C_r = vehicle.road_input_matrices()
        self._K = K
        n = M.shape[0]
        b, g, h = 0.25, 0.5, self.dt
        c0, c1, c2 = 1 / (b * h * h), 1 / (b * h), 1 / (2 * b) - 1
        c3, c4, c5 = g / (b * h), g / b - 1, h * (g / (2 * b) - 1)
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
        self._C = C
        lam, V = np.linalg.eig(self.A)
        self.usable = bool(np.isfinite(np.linalg.cond(V)) and np.linalg.cond(V) < _MAX_COND)
        self._lam, self._V = lam, V
        self._Vinv = np.linalg.inv(V) if self.usable else None
        self.n = n

    def response(self, road: np.ndarray, *, wheel_positions=None) -> VehicleResponse:
        """Same as ``rigid_deck_response(vehicle, road, dt, wheel_positions=...)``."""
        if not self.usable:
            return rigid_deck_response(self.vehicle, road, self.dt,
                                       wheel_positions=wheel_positions)
        road = np.asarray(road, dtype=float)
        rate = np.gradient(road, self.dt, axis=1)
        f = self.K_r @ road + self.C_r @ rate                     # (n, n_t)
        u0 = np.linalg.solve(self._K, self.K_r @ road[:, 0])
        z0 = np.concatenate([u0, np.zeros(self.n)])
        w = self.B0 @ f[:, :-1] + self.B1 @ f[:, 1:]             # (2n, n_t - 1)
        y_in = self._Vinv @ w
        y0 = self._Vinv @ z0
        Y = np.empty((2 * self.n, f.shape[1]), dtype=complex)
        Y[:, 0] = y0
        for j, lam in enumerate(self._lam):
            # y_{k+1} = lam y_k + w_k, started from y_0.
            Y[j, 1:] = sig.lfilter([1.0], [1.0, -lam], y_in[j], zi=[lam * y0[j]])[0]
        Z = (self._V @ Y).real
        u, v = Z[:self.n], Z[self.n:]
        a = self._Minv @ (f - self._C @ v - self._K @ u)
        forces = contact_forces(self.vehicle, u, v, road, rate)
        t = np.arange(f.shape[1]) * self.dt
        lift = detect_lift_off(forces, t, wheel_positions)
        return VehicleResponse(t=t, u=u, v=v, a=a, contact_forces=forces,
                               static_wheel_loads=self.vehicle.static_wheel_loads(),
                               lift_off=lift, warnings=lift.warnings())
