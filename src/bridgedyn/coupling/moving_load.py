"""The moving vehicle load on the deck (section 2.4, eqs. 4-8 of the paper).

The tyre forces of the vehicle are reduced to five forces on the deck axis
at the station of the vehicle's centre of mass (CM), about the section
centroid, in the deck frame (e_x tangent, e_y left, e_z up):
``[Fx, Fy, Fz, Mx, My, Mz]`` (Fx, and its moments, only while the vehicle accelerates
or brakes: :mod:`bridgedyn.coupling.braking`). The sign conventions and the
derivation are in ``docs/moving-load.md``; in short, with φ the
superelevation (roll of the deck surface about +e_x, positive = surface
falls to the right, as :class:`bridgedyn.bridge.model.DeckPoint`), the
surface's in-plane lateral t = cos φ e_y + sin φ e_z and normal
n = −sin φ e_y + cos φ e_z:

* the static weight P = Σ P_i acts vertically at the vehicle CM, which is at
  ``l t + (h + y_s) n`` from the centroid (l the lane offset, h the CM
  height above the road, y_s the centroid depth below the deck surface);
  the static wheel-load distribution adds its pitch moment m_y0 (eq. 8);
* the centrifugal force Fc = m v(t)² / R_lane (v(t) the speed at each step:
  :func:`~bridgedyn.coupling.path.travel_state`) acts horizontally outwards at the CM,
  with R_lane = R − l the radius of the vehicle's lane (R the signed axis radius,
  + turning left; l + left), on which v is measured
  (:func:`bridgedyn.coupling.path.lane_curvature`).
  **m is the total vehicle mass** by default: the deck must supply the
  centripetal force of every mass that goes round the curve, the axles
  included, so the total is the force the tyres transmit; the paper applies
  Fc "at the centre of mass of the suspended mass", and using the total mass
  there overstates the roll moment of the axles' share (12 % of the mass of
  the 3C truck, carried at axle height, not at h) by a few kN·m only.
  ``centrifugal_mass="sprung"`` gives the paper's literal reading;
* the dynamic (interaction) forces f_d = f_w − P, m_x,d, m_y,d, perpendicular
  to the deck surface, push the deck along −n at the vehicle's axis (the
  physical sign: a tyre pressing harder pushes the deck down).

.. math::

    F_y &= -m v^2/R_l + f_d \\sin φ \\\\
    F_z &= -P - f_d \\cos φ \\\\
    M_x &= -P (l \\cos φ - H \\sin φ) + (m v^2 / R_l)(l \\sin φ + H \\cos φ)
           - m_{x0} \\cos φ - f_d\\, l - m_{x,d} \\\\
    M_y &= m_{y0} + m_{y,d} \\cos φ, \\qquad M_z = m_{y,d} \\sin φ

with H = h + y_s and R_l = R − l. With the paper's angle α = −φ (its curve turns left and
its deck rises to the outside) and its upward-positive interaction forces
(f_wk = −f_d, m_xk = −m_x,d) these are eqs. 4, 5 and 6 term by term.

:mod:`bridgedyn.coupling.placement` puts them on the deck;
its ``"wheels"`` mode instead loads each tyre at its own station and lateral offset
with the same decomposition (its static share at the CM height above the
wheel, its dynamic part at the road surface), so that the sum over the
wheels equals the condensed resultant whenever the static wheel loads are
symmetric (Σ P_i y_i = 0). Units: kN, kN·m, m, s, t, rad.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from bridgedyn.coupling.braking import arm_height, braking_deck_terms, longitudinal_force
from bridgedyn.coupling.path import VehiclePath, lane_curvature, travel_state
from bridgedyn.errors import InputError
from bridgedyn.vehicle import condense_to_centre


def centrifugal_mass(vehicle, which: Literal["total", "sprung", "none"] = "total") -> float:
    """Mass [t] whose centrifugal force is applied: total, sprung (body) mass, or none (0)."""
    if which == "none":
        return 0.0
    if which == "total":
        return float(vehicle.total_mass)
    if which == "sprung":
        # Every vehicle model puts the body's bounce first (RoadVehicle.body_motion), so
        # the sprung mass is M[0, 0]: body_mass, sprung_mass or the 1-DOF mass alike.
        return float(vehicle.matrices()[0][0, 0])
    raise InputError("centrifugal_mass", which, "'total', 'sprung' or 'none'")


def condensed_deck_forces(vehicle, contact_forces: np.ndarray, path: VehiclePath,
                          geometry: tuple[np.ndarray, np.ndarray, np.ndarray], *,
                          centrifugal: Literal["total", "sprung"] = "total") -> np.ndarray:
    """Eqs. 4-8: the five reduced forces at the CM station, deck frame, shape (6, n_t).

    Parameters
    ----------
    vehicle : RoadVehicle
    contact_forces : ndarray (n_wheels, n_t)
        Static + dynamic tyre forces [kN], compression positive.
    path : VehiclePath
        Speed, lane offset (Fc at the lane radius R − l) and direction.
    geometry : (phi, radius, y_s), each ndarray (n_t,)
        Superelevation [rad], signed plan radius [m] and centroid depth [m]
        at the CM station (see :meth:`DeckOperators.geometry`).
    centrifugal : {"total", "sprung"}
        Mass of the centrifugal force (module docstring).

    Returns
    -------
    ndarray (6, n_t)
        [Fx, Fy, Fz, Mx, My, Mz] [kN, kN·m], about the section centroid;
        zero while the CM is off the deck.
    """
    return CondensedLoad.of(vehicle, path, geometry, centrifugal).forces(contact_forces)


@dataclass(frozen=True, eq=False)
class CondensedLoad:
    """The terms of eqs. 4-8 that do not depend on the tyre forces, for one path: what
    :func:`condensed_deck_forces` combines with each iteration's forces (built once per
    speed by :class:`~bridgedyn.coupling.placement.LoadPlacement`; the same operations in
    the same order, so the same numbers to the last bit)."""

    vehicle: object
    static: object              # the static wheel loads condensed to the centre
    sign: float
    P: float
    l: float
    c: np.ndarray               # cos φ, sin φ at the CM (n_t,)
    s: np.ndarray
    fc: np.ndarray              # centrifugal force [kN] (n_t,)
    mx_static: np.ndarray       # the Mx of the static weight and Fc [kN·m] (n_t,)
    my0: float
    Fx: np.ndarray | None       # the longitudinal force and its moments (None at constant v)
    my_braking: np.ndarray | None
    mz_braking: np.ndarray | None
    off: np.ndarray             # (n_t,) bool: the CM off the deck

    @classmethod
    def of(cls, vehicle, path: VehiclePath, geometry, centrifugal="total") -> CondensedLoad:
        """The force-independent terms along ``path`` (arguments of
        :func:`condensed_deck_forces`)."""
        phi, radius, ys = (np.asarray(g, dtype=float) for g in geometry)
        static = condense_to_centre(vehicle, vehicle.static_wheel_loads())
        sgn = path.sign                       # vehicle x, y -> deck ±x, ±y
        P = float(static.f_w)
        mx0, my0 = sgn * float(static.m_x), sgn * float(static.m_y)
        l = path.lane_offset
        H = vehicle.cm_height + ys
        v = travel_state(path)[0]
        fc = centrifugal_mass(vehicle, centrifugal) * v ** 2 * lane_curvature(radius, l)
        c, s = np.cos(phi), np.sin(phi)
        Fx = longitudinal_force(vehicle, path)
        my = mz = None
        if Fx is not None:
            my, mz = braking_deck_terms(Fx, l, phi, arm_height(vehicle, path) + ys)
        return cls(vehicle, static, sgn, P, l, c, s, fc,
                   -P * (l * c - H * s) + fc * (l * s + H * c) - mx0 * c, my0, Fx, my, mz,
                   ~path.cm_on_deck)

    def forces(self, contact_forces: np.ndarray) -> np.ndarray:
        """[Fx, Fy, Fz, Mx, My, Mz] (6, n_t) of the tyre forces (n_wheels, n_t) [kN]."""
        F = np.asarray(contact_forces, dtype=float)
        total = condense_to_centre(self.vehicle, F)
        sgn, static, c, s = self.sign, self.static, self.c, self.s
        f_d = total.f_w - self.P
        mxd, myd = sgn * (total.m_x - static.m_x), sgn * (total.m_y - static.m_y)
        out = np.zeros((6, F.shape[1]))
        out[1] = -self.fc + f_d * s
        out[2] = -self.P - f_d * c
        out[3] = self.mx_static - f_d * self.l - mxd
        out[4] = self.my0 + myd * c
        out[5] = myd * s
        if self.Fx is not None:
            out[0] = self.Fx
            out[4] += self.my_braking
            out[5] += self.mz_braking
        out[:, self.off] = 0.0
        return out


def wheel_deck_forces(vehicle, contact_forces: np.ndarray, path: VehiclePath,
                      geometry: tuple[np.ndarray, np.ndarray, np.ndarray], *,
                      centrifugal: Literal["total", "sprung"] = "total") -> np.ndarray:
    """Each tyre's force on the deck at its own station, deck frame, (n_wheels, 6, n_t).

    ``geometry`` arrays have shape (n_wheels, n_t) (at the wheel stations).
    Wheel w carries its static load P_w vertically and the share P_w / P of
    the centrifugal force, both at the CM height above the wheel, and its
    dynamic force F_w − P_w along −n at the road surface, lateral offset
    ``path.wheel_lateral[w]``; moments about the centroid at its station;
    accelerating, the share P_w / P of the longitudinal force
    (:mod:`bridgedyn.coupling.braking`). Zero for a wheel off the deck.
    """
    phi, radius, ys = (np.asarray(g, dtype=float) for g in geometry)
    F = np.asarray(contact_forces, dtype=float)
    P_i = vehicle.static_wheel_loads()[:, None]
    d = F - P_i
    e = path.wheel_lateral[:, None]
    H = vehicle.cm_height + ys
    share = P_i / P_i.sum()
    # The whole mass goes round on the CM's lane (radius R − l), not on each wheel's line.
    fc = (share * centrifugal_mass(vehicle, centrifugal) * travel_state(path)[0] ** 2
          * lane_curvature(radius, path.lane_offset))
    c, s = np.cos(phi), np.sin(phi)
    out = np.zeros((F.shape[0], 6, F.shape[1]))
    out[:, 1] = -fc + d * s
    out[:, 2] = -P_i - d * c
    out[:, 3] = -P_i * (e * c - H * s) + fc * (e * s + H * c) - d * e
    Fx = longitudinal_force(vehicle, path)
    if Fx is not None:
        out[:, 0] = share * Fx[None, :]
        out[:, 4], out[:, 5] = braking_deck_terms(out[:, 0], e, phi, arm_height(vehicle, path) + ys)
    out *= path.wheels_on_deck[:, None, :]
    return out
