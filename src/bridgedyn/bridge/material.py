"""Linear elastic materials: given directly or as concrete from fck by NBR 6118:2014.

NBR 6118:2014, 8.2.8 (modulus of elasticity), for fck in MPa:

* initial tangent modulus ``Eci = alpha_E · 5600 · sqrt(fck)`` for 20 <= fck <= 50,
  ``Eci = 21.5e3 · alpha_E · (fck/10 + 1.25)^(1/3)`` for 50 < fck <= 90 [MPa];
  ``alpha_E`` = 1.2 basalt and diabase, 1.0 granite and gneiss (the default),
  0.9 limestone, 0.7 sandstone aggregate;
* secant modulus ``Ecs = alpha_i · Eci`` with ``alpha_i = 0.8 + 0.2 fck/80 <= 1``;
* 8.2.9: Poisson's ratio 0.2 and ``Gc = Ecs / 2.4``;
* 8.2.2: density of reinforced concrete 2.5 t/m³.

**Which modulus for dynamics**: bridgedyn uses ``Eci`` for a dynamic analysis
(the default ``modulus = "Eci"``). Traffic vibrations are small, fast strain
cycles about the permanent state; the stiffness concrete shows to them is the
initial tangent (the dynamic modulus of concrete is at or above Eci), while
the secant Ecs of 8.2.8 is calibrated for service-load static deflections of a
loaded, partly non-linear material. ``modulus = "Ecs"`` is available for
comparison; G follows the same modulus (E / 2.4, i.e. nu = 0.2).
Internal units: kPa (kN/m²) and t/m³.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from bridgedyn.errors import InputError
from bridgedyn.units import MPA

#: Aggregate factor alpha_E of NBR 6118:2014 8.2.8.
ALPHA_E = {"basalt": 1.2, "diabase": 1.2, "granite": 1.0, "gneiss": 1.0, "limestone": 0.9,
           "sandstone": 0.7}
#: Density of reinforced concrete [t/m³] (NBR 6118:2014 8.2.2).
CONCRETE_DENSITY = 2.5


@dataclass(frozen=True)
class Material:
    """Isotropic linear elastic material.

    Attributes
    ----------
    E, G : float
        Young's and shear moduli [kPa].
    density : float
        Mass density [t/m³].
    name : str
        Description, e.g. ``"concrete C50 (NBR 6118 Eci)"``.
    """

    E: float
    G: float
    density: float
    name: str = ""

    def __post_init__(self) -> None:
        for key in ("E", "G"):
            v = getattr(self, key)
            if not (np.isfinite(v) and v > 0):
                raise InputError(f"material.{key}", v, "must be a finite number > 0 [kPa]")
        if not (np.isfinite(self.density) and self.density >= 0):
            raise InputError("material.density", self.density, "must be >= 0 [t/m³]")

    @classmethod
    def from_poisson(cls, E: float, poisson: float, density: float, name: str = "") -> Material:
        """Material from E [kPa] and Poisson's ratio: G = E / (2 (1 + nu))."""
        if not -1.0 < poisson < 0.5:
            raise InputError("material.poisson", poisson, "must lie in (-1, 0.5)")
        return cls(E=E, G=E / (2.0 * (1.0 + poisson)), density=density, name=name)


def nbr6118_moduli(fck_mpa: float, alpha_e: float = 1.0) -> tuple[float, float]:
    """Initial tangent and secant moduli of concrete, NBR 6118:2014 8.2.8.

    Parameters
    ----------
    fck_mpa : float
        Characteristic compressive strength [MPa], 20..90.
    alpha_e : float
        Aggregate factor (1.0 granite and gneiss).

    Returns
    -------
    Eci, Ecs : float
        [kPa].
    """
    if not 20.0 <= fck_mpa <= 90.0:
        raise InputError("fck_mpa", fck_mpa, "NBR 6118 covers 20 <= fck <= 90 MPa")
    if not 0.5 <= alpha_e <= 1.5:
        raise InputError("alpha_e", alpha_e, "must lie in [0.5, 1.5] (NBR 6118: 0.7 to 1.2)")
    if fck_mpa <= 50.0:
        eci = alpha_e * 5600.0 * np.sqrt(fck_mpa)
    else:
        eci = 21.5e3 * alpha_e * (fck_mpa / 10.0 + 1.25) ** (1.0 / 3.0)
    alpha_i = min(0.8 + 0.2 * fck_mpa / 80.0, 1.0)
    return eci * MPA, alpha_i * eci * MPA


def concrete(fck_mpa: float, *, alpha_e: float = 1.0, modulus: Literal["Eci", "Ecs"] = "Eci",
             density: float = CONCRETE_DENSITY) -> Material:
    """Concrete from its fck by NBR 6118:2014 (see the module docstring).

    Parameters
    ----------
    fck_mpa : float
        [MPa].
    alpha_e : float
        Aggregate factor.
    modulus : {"Eci", "Ecs"}
        Modulus used as E ("Eci" for dynamic analysis).
    density : float
        [t/m³], default 2.5 (reinforced concrete).
    """
    eci, ecs = nbr6118_moduli(fck_mpa, alpha_e)
    if modulus not in ("Eci", "Ecs"):
        raise InputError("modulus", modulus, "must be 'Eci' or 'Ecs'")
    e = eci if modulus == "Eci" else ecs
    return Material(E=e, G=e / 2.4, density=density,
                    name=f"concrete fck {fck_mpa:g} MPa (NBR 6118 {modulus})")
