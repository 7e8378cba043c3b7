"""Reduced vehicle models for verification: sprung mass, quarter car, half car.

Each has the interface of :class:`bridgedyn.vehicle.model.RoadVehicle`, so the
rigid-deck response, the iterative and the fully coupled solvers take them as
they take the full :class:`~bridgedyn.vehicle.model.Vehicle`. Units: t, t·m²,
m, kN/m, kN·s/m. z is up; the wheels lie on the vehicle's centre line
(``wheel_y`` = 0).

- :class:`SprungMass`: 1 DOF, a mass on one spring and damper that is the
  contact with the road (the classic moving sprung mass of VBI benchmarks).
- :class:`QuarterCar`: 2 DOFs, sprung mass on a suspension over an unsprung
  mass on a tyre. DOFs: sprung z, unsprung z.
- :class:`HalfCar`: 4 DOFs, bounce and pitch of the body and one wheel line
  (front and rear wheel). DOFs: bounce z, pitch θy, front unsprung z, rear
  unsprung z; a body point at x moves by z − x·θy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bridgedyn.errors import InputError, require_positive
from bridgedyn.vehicle.model import (
    VehicleMechanics,
    require_finite,
    require_non_negative,
    sprung_body_matrices,
)


def _check(prefix: str, obj, positive: tuple[str, ...], non_negative: tuple[str, ...]) -> None:
    for name in positive:
        require_positive(f"{prefix}.{name}", getattr(obj, name))
    for name in non_negative:
        require_non_negative(f"{prefix}.{name}", getattr(obj, name))


def _one(value: float) -> np.ndarray:
    return np.array([float(value)])


def _fixed(*values: float) -> np.ndarray:
    """A read-only array for the layout attributes shared by every instance."""
    out = np.array(values)
    out.setflags(write=False)
    return out


class _OneWheel(VehicleMechanics):
    """Layout of a model with one body DOF (bounce) and one wheel under the CM."""

    body_motion = ("bounce",)
    wheel_axle = _fixed(0)
    wheel_x = _fixed(0.0)
    wheel_y = _fixed(0.0)


@dataclass(frozen=True, kw_only=True)
class SprungMass(_OneWheel):
    """A mass on one spring and damper in contact with the road (1 DOF).

    Attributes
    ----------
    mass : float
        [t], > 0.
    stiffness : float
        Contact spring [kN/m], > 0.
    damping : float
        Contact damper [kN·s/m], >= 0.
    name, source : str
    cm_height : float
        Not used by the vertical model [m]; 0 by default.
    """

    mass: float
    stiffness: float
    damping: float
    name: str = "sprung mass"
    source: str = "classical 1-DOF moving sprung mass"
    cm_height: float = 0.0

    n_dof = 1
    wheel_dof = _fixed(0)

    def __post_init__(self) -> None:
        _check("vehicle", self, ("mass", "stiffness"), ("damping", "cm_height"))

    @property
    def tyre_stiffness(self) -> np.ndarray:
        """Contact stiffness [kN/m], shape (1,)."""
        return _one(self.stiffness)

    @property
    def tyre_damping(self) -> np.ndarray:
        """Contact damping [kN·s/m], shape (1,)."""
        return _one(self.damping)

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """M [t], C [kN·s/m], K [kN/m], each shape (1, 1), on a rigid road."""
        return (np.array([[self.mass]]), np.array([[self.damping]]),
                np.array([[self.stiffness]]))


@dataclass(frozen=True, kw_only=True)
class QuarterCar(_OneWheel):
    """Sprung mass on a suspension over an unsprung mass on a tyre (2 DOFs: sprung z, unsprung z).

    Attributes
    ----------
    sprung_mass, unsprung_mass : float
        [t], > 0.
    suspension_stiffness : float
        [kN/m], > 0.
    suspension_damping : float
        [kN·s/m], >= 0.
    tyre_stiffness : float given, ndarray of shape (1,) held
        [kN/m], > 0. Held as a one-wheel array, the per-wheel interface of
        :class:`~bridgedyn.vehicle.model.RoadVehicle`.
    tyre_damping : float given, ndarray of shape (1,) held
        [kN·s/m], >= 0, likewise.
    name, source : str
    cm_height : float
        Not used by the vertical model [m]; 0 by default.
    """

    sprung_mass: float
    unsprung_mass: float
    suspension_stiffness: float
    suspension_damping: float
    tyre_stiffness: np.ndarray
    tyre_damping: np.ndarray
    name: str = "quarter car"
    source: str = "classical 2-DOF quarter car"
    cm_height: float = 0.0

    n_dof = 2
    wheel_dof = _fixed(1)

    def __post_init__(self) -> None:
        _check("vehicle", self, ("sprung_mass", "unsprung_mass", "suspension_stiffness"),
               ("suspension_damping", "cm_height"))
        for name, check in (("tyre_stiffness", require_positive),
                            ("tyre_damping", require_non_negative)):
            value = np.asarray(getattr(self, name), dtype=float).reshape(-1)
            if value.size != 1:
                error = InputError(f"vehicle.{name}", getattr(self, name), "must be one number")
                raise error
            check(f"vehicle.{name}", float(value[0]))
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    def __hash__(self) -> int:
        return hash((self.sprung_mass, self.unsprung_mass, self.suspension_stiffness,
                     self.suspension_damping, float(self.tyre_stiffness[0]),
                     float(self.tyre_damping[0]), self.name, self.source, self.cm_height))

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """M [t], C [kN·s/m], K [kN/m], each shape (2, 2), on a rigid road."""
        return sprung_body_matrices(
            _one(self.sprung_mass), np.ones((1, 1)), _one(self.unsprung_mass),
            _one(self.suspension_stiffness), _one(self.suspension_damping),
            self.tyre_stiffness, self.tyre_damping)


_HALF_CAR_POSITIVE = (
    "body_mass", "pitch_inertia", "front_unsprung_mass", "rear_unsprung_mass",
    "front_suspension_stiffness", "rear_suspension_stiffness",
    "front_tyre_stiffness", "rear_tyre_stiffness",
)
_HALF_CAR_NON_NEGATIVE = (
    "front_suspension_damping", "rear_suspension_damping",
    "front_tyre_damping", "rear_tyre_damping", "cm_height",
)


@dataclass(frozen=True, kw_only=True)
class HalfCar(VehicleMechanics):
    """Bounce and pitch of a body on one front and one rear wheel (4 DOFs).

    DOFs: bounce z [m], pitch θy [rad], front unsprung z, rear unsprung z [m].
    A body point at x moves by z − x·θy (x forward from the CM).

    Attributes
    ----------
    body_mass : float
        [t], > 0.
    pitch_inertia : float
        About the transverse axis through the CM [t·m²], > 0.
    front_position, rear_position : float
        Wheel positions from the CM [m], front > rear.
    front_unsprung_mass, rear_unsprung_mass : float
        [t], > 0.
    front_suspension_stiffness, rear_suspension_stiffness : float
        [kN/m], > 0.
    front_tyre_stiffness, rear_tyre_stiffness : float
        [kN/m], > 0.
    front_suspension_damping, rear_suspension_damping : float
        [kN·s/m], >= 0.
    front_tyre_damping, rear_tyre_damping : float
        [kN·s/m], >= 0.
    name, source : str
    cm_height : float
        Height of the CM above the road [m]; 0 by default.
    """

    body_mass: float
    pitch_inertia: float
    front_position: float
    rear_position: float
    front_unsprung_mass: float
    rear_unsprung_mass: float
    front_suspension_stiffness: float
    rear_suspension_stiffness: float
    front_suspension_damping: float
    rear_suspension_damping: float
    front_tyre_stiffness: float
    rear_tyre_stiffness: float
    front_tyre_damping: float
    rear_tyre_damping: float
    name: str = "half car"
    source: str = "classical 4-DOF half car"
    cm_height: float = 0.0

    body_motion = ("bounce", "pitch")
    n_dof = 4
    wheel_dof = _fixed(2, 3)
    wheel_axle = _fixed(0, 1)
    wheel_y = _fixed(0.0, 0.0)

    def __post_init__(self) -> None:
        _check("vehicle", self, _HALF_CAR_POSITIVE, _HALF_CAR_NON_NEGATIVE)
        require_finite("vehicle.front_position", self.front_position)
        require_finite("vehicle.rear_position", self.rear_position)
        if not self.front_position > self.rear_position:
            error = InputError("vehicle.rear_position", self.rear_position,
                               f"must be behind the front wheel (< {self.front_position})")
            raise error

    def _pair(self, name: str) -> np.ndarray:
        return np.array([getattr(self, f"front_{name}"), getattr(self, f"rear_{name}")], float)

    @property
    def wheel_x(self) -> np.ndarray:
        """Wheel positions from the CM [m], front then rear, shape (2,)."""
        return self._pair("position")

    @property
    def tyre_stiffness(self) -> np.ndarray:
        """Tyre stiffness [kN/m], front then rear, shape (2,)."""
        return self._pair("tyre_stiffness")

    @property
    def tyre_damping(self) -> np.ndarray:
        """Tyre damping [kN·s/m], front then rear, shape (2,)."""
        return self._pair("tyre_damping")

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """M [t, t·m²], C [kN·s/m], K [kN/m], each shape (4, 4), on a rigid road."""
        x = self.wheel_x
        return sprung_body_matrices(
            np.array([self.body_mass, self.pitch_inertia]),
            np.column_stack([np.ones(2), -x]),
            self._pair("unsprung_mass"),
            self._pair("suspension_stiffness"),
            self._pair("suspension_damping"),
            self.tyre_stiffness,
            self.tyre_damping,
        )
