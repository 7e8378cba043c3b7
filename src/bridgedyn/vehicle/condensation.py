"""Static condensation of the tyre forces to the vehicle's centre of mass (section 2.4).

The paper reduces the loading of the bridge to three resultants at the CM: the
vertical force f_w (bounce), the longitudinal moment m_x (roll) and the
transverse moment m_y (pitch). With F_i the contact force of wheel i
(compression positive, kN) at (x_i, y_i) from the CM [m]:

.. math::

    f_w = \\sum_i F_i, \\qquad m_x = \\sum_i F_i\\, y_i, \\qquad m_y = \\sum_i F_i\\, x_i

each moment being "force times its positive offset" (CONTRIBUTING.md). For
the static loads P_i of the 3C truck (wheel i at x = +d1, −d2, −d3 for
i = 1, 2, 3 and 4, 5, 6) the pitch moment is eq. 8's
(P1 + P4) d1 − (P2 + P5) d2 − (P3 + P6) d3, and m_x is 0 by symmetry.
The decomposition by the superelevation and the transport to the section
(eqs. 4-8) are done by the moving-load code, not here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bridgedyn.errors import InputError
from bridgedyn.vehicle.model import RoadVehicle


@dataclass(frozen=True)
class CondensedForces:
    """Tyre forces reduced to the centre of mass.

    Attributes
    ----------
    f_w : ndarray, shape (n_t,) or ()
        Vertical force [kN], the sum of the contact forces (downward on the deck).
    m_x : ndarray, shape (n_t,) or ()
        Roll moment Σ F_i y_i [kN·m].
    m_y : ndarray, shape (n_t,) or ()
        Pitch moment Σ F_i x_i [kN·m].
    """

    f_w: np.ndarray
    m_x: np.ndarray
    m_y: np.ndarray


def condense_to_centre(vehicle: RoadVehicle, contact_forces: np.ndarray) -> CondensedForces:
    """Reduce the contact forces of the wheels to f_w, m_x, m_y at the CM.

    Parameters
    ----------
    vehicle : RoadVehicle
        Gives the wheel positions ``wheel_x``, ``wheel_y`` [m].
    contact_forces : ndarray, shape (n_wheels, n_t) or (n_wheels,)
        Contact forces [kN], compression positive (static, dynamic or both:
        the condensation is linear).

    Returns
    -------
    CondensedForces
        Each field of shape (n_t,), or () for a 1-D input.
    """
    F = np.asarray(contact_forces, dtype=float)
    if F.ndim not in (1, 2) or F.shape[0] != vehicle.n_wheels:
        error = InputError("contact_forces", f"array of shape {F.shape}",
                           f"must have {vehicle.n_wheels} rows, one per wheel")
        raise error
    x, y = vehicle.wheel_x, vehicle.wheel_y
    return CondensedForces(f_w=np.asarray(F.sum(axis=0)), m_x=np.tensordot(y, F, axes=1),
                           m_y=np.tensordot(x, F, axes=1))


def static_condensed(vehicle: RoadVehicle) -> CondensedForces:
    """The static wheel loads condensed to the CM (scalars, kN and kN·m).

    ``f_w`` is the vehicle's weight; ``m_y`` is eq. 8's sum for the 3C truck.
    """
    return condense_to_centre(vehicle, vehicle.static_wheel_loads())


def split_static_dynamic(vehicle: RoadVehicle,
                         contact_forces: np.ndarray) -> tuple[CondensedForces, CondensedForces]:
    """Condense contact forces and split them into the static and the dynamic part.

    Parameters
    ----------
    vehicle : RoadVehicle
    contact_forces : ndarray, shape (n_wheels, n_t)
        Static plus dynamic contact forces [kN].

    Returns
    -------
    static : CondensedForces
        Scalars, from :meth:`static_wheel_loads`.
    dynamic : CondensedForces
        Shape (n_t,): the condensed forces minus the static part (the
        paper's interaction forces f_wk, m_xk, m_yk).
    """
    static = static_condensed(vehicle)
    total = condense_to_centre(vehicle, contact_forces)
    dynamic = CondensedForces(f_w=total.f_w - static.f_w, m_x=total.m_x - static.m_x,
                              m_y=total.m_y - static.m_y)
    return static, dynamic
