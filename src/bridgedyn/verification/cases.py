"""The verification cases of the fully coupled solver (``bridgedyn verify``).

Each case runs the package's own path (bridge builder, finite elements,
coupled Newmark solver) and an independent reference, and returns a
:class:`CaseResult`: the reference value, ours, the relative error and the
tolerance with its reason, and the series to plot. ``fast=True`` gives the
coarse versions used by the test suite; ``fast=False`` the full resolution
of the report.

Cases
-----
- ``fryba``: Frýba (1999, ch. 1) constant force on a simply supported beam,
  DAF over speed parameters α (the force is a very soft-sprung mass).
- ``sprung-mass``, ``sprung-mass-ramp``: Yang & Yau (1997) sprung mass on a
  simply supported beam, undamped, then with a damped suspension and a
  ramp on the road, against the modal (Galerkin) reference of
  :mod:`bridgedyn.verification.modal_vbi`.
- ``half-car``: a 4-DOF half car on the same kind of beam, same reference.
- ``modal-bridge``: the sprung-mass case with the bridge in modal coordinates.
- ``energy``: energy balance of the undamped coupled system on a rough road.
- ``iterative``: the paper's iteration converging to the coupled answer
  when condensation is exact (1-DOF sprung mass).
- ``vehicle-modes``: the 3C truck's frequencies against the paper's Table 3.

Units: kN, m, s, t.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from bridgedyn.coupling.contact import DeckContact, WheelKinematics
from bridgedyn.coupling.coupled import DirectBridge, ModalBridge, VehicleBlock, integrate_coupled
from bridgedyn.units import G
from bridgedyn.verification.modal_vbi import ModalBeam, sprung_vehicle_on_beam

#: Yang & Yau (1997), section "Numerical examples", sprung mass on a simple beam:
#: L = 25 m, E = 2.87 GPa, I = 2.90 m⁴, m = 2303 kg/m; m_v = 5750 kg, k_v = 1595 kN/m,
#: v = 100 km/h. In package units.
YANG_YAU = {"span": 25.0, "E": 2.87e6, "I": 2.90, "mass_per_length": 2.303,
            "mass": 5.75, "stiffness": 1595.0, "speed": 27.78}


@dataclass(frozen=True)
class Check:
    """One compared number: reference, ours, relative error and its tolerance."""

    quantity: str
    reference: float
    value: float
    tolerance: float
    unit: str = ""

    @property
    def error(self) -> float:
        """|ours − reference| / |reference| (absolute when the reference is 0)."""
        scale = abs(self.reference) if self.reference != 0.0 else 1.0
        return abs(self.value - self.reference) / scale

    @property
    def passed(self) -> bool:
        """Error within the tolerance."""
        return bool(self.error <= self.tolerance)


@dataclass(frozen=True)
class Series:
    """A curve of a case's figure."""

    label: str
    x: np.ndarray
    y: np.ndarray
    style: str = "-"


@dataclass(frozen=True)
class CaseResult:
    """Outcome of one verification case.

    Attributes
    ----------
    key, title : str
    reference : str
        The source of the reference solution (citation and method).
    tolerance_reason : str
        Why the tolerance is what it is.
    checks : tuple of Check
    series : tuple of Series
        Curves for the figure; ``xlabel``, ``ylabel`` label its axes.
    seconds : float
        Wall time of the case.
    notes : str
    """

    key: str
    title: str
    reference: str
    tolerance_reason: str
    checks: tuple[Check, ...]
    series: tuple[Series, ...] = ()
    xlabel: str = "t [s]"
    ylabel: str = ""
    seconds: float = 0.0
    notes: str = ""

    @property
    def passed(self) -> bool:
        """All checks within tolerance."""
        return all(c.passed for c in self.checks)


# ----------------------------------------------------------------- set-up
def simple_beam(span: float, EI: float, mass_per_length: float, *, element_length: float,
                E: float = 2.87e6):
    """A straight simply supported beam (fork supports) built by the package's bridge builder.

    The section is given by its properties: area from the mass (density
    2.5 t/m³), ``I = EI / E``; lateral bending and torsion stiff. No damping.
    """
    from bridgedyn.inputs.base import validate
    from bridgedyn.inputs.bridge import BridgeInput

    density = 2.5
    data = {
        "element_length": element_length,
        "material": {"E": E, "poisson": 0.2, "density": density},
        "damping": {"ratio": 0.0, "modes": [1, 2]},
        "sections": {"beam": {"area": mass_per_length / density, "inertia_vertical": EI / E,
                              "inertia_lateral": 50.0 * EI / E, "torsion_constant": EI / E}},
        "spans": [{"length": span, "section": "beam"}],
        "supports": [{"name": "E1", "kind": "abutment"}, {"name": "E2", "kind": "abutment"}],
        "bearings": [{"support": "E1", "type": "fixed", "rotation_x": "fixed"},
                     {"support": "E2", "type": "guided", "rotation_x": "fixed"}],
    }
    return validate(BridgeInput, data, "bridge").build()


def straight_kinematics(vehicles_x: list[np.ndarray], speed: float, dt: float, t_end: float,
                        span: float, *, x_start: float = 0.0,
                        road: Callable[[np.ndarray], np.ndarray] | None = None,
                        slope: Callable[[np.ndarray], np.ndarray] | None = None,
                        lateral: float = 0.0) -> WheelKinematics:
    """Wheels of planar vehicles moving forward at ``speed`` from CM station ``x_start``."""
    t = np.arange(int(round(t_end / dt)) + 1) * dt
    wx = np.concatenate(vehicles_x)
    st = x_start + speed * t[None, :] + wx[:, None]
    r = np.zeros_like(st) if road is None else road(st)
    rd = np.zeros_like(st) if slope is None else speed * slope(st)
    return WheelKinematics(t=t, station=st, lateral=np.full_like(st, lateral),
                           on_deck=(st >= 0.0) & (st <= span), road=r, road_rate=rd)


def _peak(t: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Time and value of the minimum of a sampled curve, refined by a parabola."""
    k = int(np.argmin(y))
    if 0 < k < y.size - 1:
        y0, y1, y2 = y[k - 1], y[k], y[k + 1]
        den = y0 - 2.0 * y1 + y2
        if den > 0.0:
            d = 0.5 * (y0 - y2) / den
            return float(t[k] + d * (t[1] - t[0])), float(y1 - 0.25 * (y0 - y2) * d)
    return float(t[k]), float(y[k])


def _run_beam_case(bridge, vehicle, kin, *, modal_modes: int | None = None, energy=False):
    L = bridge.deck_length
    O = bridge.load_operator(L / 2.0, mode="consistent").T[[2]]
    if modal_modes is None:
        rep = DirectBridge(bridge.assembly.M, None, bridge.assembly.K)
    else:
        m = bridge.modes(modal_modes)
        rep = ModalBridge(m.phi, m.omega)
    contact = DeckContact(bridge, kin, "consistent")
    return integrate_coupled(rep, VehicleBlock.of([vehicle]), contact, output_operator=O,
                             energy=energy)


@dataclass(frozen=True)
class _Resolution:
    element_length: float
    steps_per_period: int
    n_modes_ref: int
    n_out: int
    extras: dict = field(default_factory=dict)


def _resolution(fast: bool) -> _Resolution:
    if fast:
        return _Resolution(element_length=1.25, steps_per_period=200, n_modes_ref=8, n_out=801)
    return _Resolution(element_length=0.625, steps_per_period=800, n_modes_ref=16, n_out=4001)
