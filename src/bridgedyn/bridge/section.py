"""Cross-section properties of decks and piers, constant or varying along a span.

Axes are named by what they do, never by x/y letters: ``inertia_vertical`` is
the second moment for *vertical* bending (about the section's horizontal
axis: the one that governs deflection under traffic), ``inertia_lateral`` for
*lateral* (horizontal) bending. For a box deck the lateral inertia is the
larger one (the deck is much wider than deep).

A varying span takes a start, a middle and an end section. With
``variation = "parabolic"`` the *depth* follows a parabola with its vertex
(horizontal tangent) at midspan on each half of the span,
``h(ξ) = h_mid + (h_end − h_mid) (2ξ − 1)²`` on the end's half (ξ = s / L), the
usual law of a haunched girder; ``"linear"`` uses ``|2ξ − 1|``. Each property
then follows the power law of the depth that passes through both sections
(:func:`haunch`), so that the inertia of a haunch grows like h^n and not
linearly; without depths the properties themselves are interpolated.
Units: m, m², m⁴, t/m, t·m.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Literal

import numpy as np

from bridgedyn.errors import InputError

Variation = Literal["constant", "linear", "parabolic"]


@dataclass(frozen=True)
class Section:
    """Properties of one cross-section (deck or pier).

    Attributes
    ----------
    area : float
        A [m²].
    inertia_vertical, inertia_lateral : float
        Second moments for vertical and lateral bending [m⁴].
    torsion_constant : float
        St Venant torsion constant J [m⁴].
    shear_area_vertical, shear_area_lateral : float
        Shear areas for vertical and lateral shear [m²]; 0 = no shear deformation.
    centroid_height : float
        y_s: height of the centroid below the deck surface at the axis [m]
        (the lever arm of eq. 4 of the paper); 0 for piers.
    depth : float
        Overall depth [m]; places the bearings (depth − y_s below the axis)
        and drives the variation of a haunched span.
    mass_per_length, rotational_mass_per_length : float
        Structural mass [t/m] and polar mass inertia [t·m] per length (0 when
        not set; the builder fills them from the density).
    """

    area: float
    inertia_vertical: float
    inertia_lateral: float
    torsion_constant: float
    shear_area_vertical: float = 0.0
    shear_area_lateral: float = 0.0
    centroid_height: float = 0.0
    depth: float = 0.0
    mass_per_length: float = 0.0
    rotational_mass_per_length: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            strict = f.name in ("area", "inertia_vertical", "inertia_lateral", "torsion_constant")
            if not (np.isfinite(v) and (v > 0 if strict else v >= 0)):
                raise InputError(f"section.{f.name}", v,
                                 f"must be a finite number {'>' if strict else '>='} 0")

    @property
    def polar_inertia(self) -> float:
        """I_v + I_l [m⁴]: the polar second moment about the centroid."""
        return self.inertia_vertical + self.inertia_lateral


def variation_weight(xi, variation: Variation) -> np.ndarray:
    """Weight of the end section against the middle one, 0 at midspan and 1 at the ends.

    Parameters
    ----------
    xi : array_like
        Relative position s / L in the span, 0..1.
    variation : {"constant", "linear", "parabolic"}
    """
    d = np.abs(2.0 * np.asarray(xi, dtype=float) - 1.0)
    if variation == "parabolic":
        return d**2
    if variation == "linear":
        return d
    if variation == "constant":
        return np.zeros_like(d)
    raise InputError("variation", variation, "must be 'constant', 'linear' or 'parabolic'")


def blend(a: Section, b: Section, w: float) -> Section:
    """Section with every property ``a + w (b − a)``."""
    return replace(a, **{f.name: getattr(a, f.name) + w * (getattr(b, f.name) - getattr(a, f.name))
                         for f in fields(a)})


def haunch(mid: Section, end: Section, w: float) -> Section:
    """Section of a haunch whose *depth* is ``h_mid + w (h_end − h_mid)``.

    Each positive property follows the power law of the depth through both
    sections, ``p = p_mid (p_end / p_mid)^r`` with ``r = ln(h / h_mid) / ln(h_end /
    h_mid)`` (e.g. I ∝ h^n with n fitted to the two sections); depth and
    centroid height vary linearly with the depth. Without two different
    depths the properties are blended linearly with ``w``.
    """
    hm, he = mid.depth, end.depth
    if not (hm > 0 and he > 0 and abs(he - hm) > 1e-9 * hm):
        return blend(mid, end, w)
    r = np.log((hm + w * (he - hm)) / hm) / np.log(he / hm)
    lin = ("depth", "centroid_height")
    out = {}
    for f in fields(mid):
        a, b = getattr(mid, f.name), getattr(end, f.name)
        out[f.name] = a + w * (b - a) if (f.name in lin or a <= 0 or b <= 0) \
            else a * (b / a) ** r
    return replace(mid, **out)


@dataclass(frozen=True)
class SpanSections:
    """Section law of one span: start, middle and end sections and the variation."""

    start: Section
    middle: Section
    end: Section
    variation: Variation = "constant"

    @classmethod
    def constant(cls, section: Section) -> SpanSections:
        """The same section along the whole span."""
        return cls(section, section, section, "constant")

    def at(self, xi: float) -> Section:
        """Section at relative position ``xi`` = s / L (0 at the span start)."""
        if self.variation == "constant":
            return self.middle
        end = self.start if xi < 0.5 else self.end
        return haunch(self.middle, end, float(variation_weight(xi, self.variation)))


def rectangle(width_longitudinal: float, width_transverse: float) -> Section:
    """Solid rectangular column: inertias named for pier sway (see :class:`PierSection`).

    ``inertia_vertical`` holds the bending stiffness for sway along the deck
    (b_t b_l³ / 12), ``inertia_lateral`` for transverse sway (b_l b_t³ / 12);
    the torsion constant is Roark's ``a b³ [1/3 − 0.21 (b/a)(1 − (b/a)⁴/12)]``.
    """
    bl, bt = float(width_longitudinal), float(width_transverse)
    a, b = max(bl, bt), min(bl, bt)
    j = a * b**3 * (1.0 / 3.0 - 0.21 * (b / a) * (1.0 - (b / a) ** 4 / 12.0))
    return Section(area=bl * bt, inertia_vertical=bt * bl**3 / 12.0,
                   inertia_lateral=bl * bt**3 / 12.0, torsion_constant=j,
                   shear_area_vertical=5.0 / 6.0 * bl * bt, shear_area_lateral=5.0 / 6.0 * bl * bt)


def circle(diameter: float) -> Section:
    """Solid circular column: A = π d²/4, I = π d⁴/64, J = π d⁴/32, shear area 0.9 A."""
    d = float(diameter)
    a, i = np.pi * d**2 / 4.0, np.pi * d**4 / 64.0
    return Section(area=a, inertia_vertical=i, inertia_lateral=i, torsion_constant=2.0 * i,
                   shear_area_vertical=0.9 * a, shear_area_lateral=0.9 * a)
