"""Section variation laws and NBR 6118:2014 concrete moduli."""

import numpy as np
import pytest

from bridgedyn.bridge.material import Material, concrete, nbr6118_moduli
from bridgedyn.bridge.section import (
    Section,
    SpanSections,
    circle,
    haunch,
    rectangle,
    variation_weight,
)
from bridgedyn.errors import InputError

SUPPORT = Section(13.53, 63.12, 83.24, 81.94, centroid_height=2.6, depth=5.5)
MIDSPAN = Section(7.578, 8.93, 63.91, 18.48, centroid_height=1.05, depth=2.8)


@pytest.mark.parametrize("variation", ["linear", "parabolic"])
def test_variation_hits_both_end_values(variation):
    law = SpanSections(SUPPORT, MIDSPAN, SUPPORT, variation)
    for xi in (0.0, 1.0):
        s = law.at(xi)
        for name in ("area", "inertia_vertical", "inertia_lateral", "torsion_constant", "depth"):
            assert getattr(s, name) == pytest.approx(getattr(SUPPORT, name), rel=1e-12)
    m = law.at(0.5)
    assert m.inertia_vertical == pytest.approx(MIDSPAN.inertia_vertical, rel=1e-12)


def test_parabolic_depth_and_power_law_properties():
    """Depth parabolic with vertex at midspan; I follows I_mid (h/h_mid)^n through both sections."""
    law = SpanSections(MIDSPAN, MIDSPAN, SUPPORT, "parabolic")
    xi = 0.8                                   # w = (2 xi - 1)^2 = 0.36
    s = law.at(xi)
    h = 2.8 + 0.36 * (5.5 - 2.8)
    assert s.depth == pytest.approx(h)
    n = np.log(63.12 / 8.93) / np.log(5.5 / 2.8)
    assert s.inertia_vertical == pytest.approx(8.93 * (h / 2.8) ** n, rel=1e-12)
    assert law.at(0.3).inertia_vertical == pytest.approx(8.93)  # start = middle: constant half
    assert variation_weight([0.0, 0.25, 0.5], "linear") == pytest.approx([1.0, 0.5, 0.0])


def test_without_depths_properties_are_interpolated_directly():
    a, b = Section(1.0, 1.0, 1.0, 1.0), Section(3.0, 5.0, 1.0, 1.0)
    s = haunch(a, b, 0.25)
    assert s.area == pytest.approx(1.5)
    assert s.inertia_vertical == pytest.approx(2.0)


@pytest.mark.parametrize(("fck", "alpha_i"), [(50.0, 0.925), (40.0, 0.9), (25.0, 0.8625)])
def test_nbr6118_moduli(fck, alpha_i):
    """NBR 6118:2014 8.2.8: Eci = alpha_E 5600 sqrt(fck) (alpha_E = 1.0, granite and gneiss),
    Ecs = alpha_i Eci with alpha_i = 0.8 + 0.2 fck / 80; kPa inside."""
    eci, ecs = nbr6118_moduli(fck)
    assert eci == pytest.approx(5600.0 * np.sqrt(fck) * 1e3, rel=1e-12)
    assert ecs / eci == pytest.approx(alpha_i, rel=1e-12)
    mat = concrete(fck)
    young, shear = mat.E, mat.G
    assert young == pytest.approx(eci)                 # Eci for dynamic analysis
    assert shear == pytest.approx(eci / 2.4)           # 8.2.9: G = E / 2.4
    assert mat.density == pytest.approx(2.5)


def test_nbr6118_high_strength_and_limits():
    """Above 50 MPa: Eci = 21.5e3 alpha_E (fck/10 + 1.25)^(1/3) MPa; alpha_i capped at 1."""
    eci, ecs = nbr6118_moduli(90.0, alpha_e=1.2)
    assert eci == pytest.approx(21.5e3 * 1.2 * (9.0 + 1.25) ** (1 / 3) * 1e3)
    assert ecs == pytest.approx(eci)
    secant = concrete(30.0, modulus="Ecs").E
    assert secant == pytest.approx(nbr6118_moduli(30.0)[1])
    with pytest.raises(InputError, match="fck_mpa"):
        nbr6118_moduli(15.0)


def test_direct_material_and_column_sections():
    m = Material.from_poisson(2.0e8, 0.3, 7.85)
    shear = m.G
    assert shear == pytest.approx(2.0e8 / 2.6)
    r = rectangle(2.0, 4.0)
    assert r.inertia_vertical == pytest.approx(4.0 * 8.0 / 12.0)   # sway along the deck
    assert r.inertia_lateral == pytest.approx(2.0 * 64.0 / 12.0)
    # Roark: J of a 2:1 rectangle = 0.229 a b^3 (Timoshenko & Goodier table).
    assert r.torsion_constant == pytest.approx(0.229 * 4.0 * 8.0, rel=0.01)
    c = circle(1.0)
    assert c.torsion_constant == pytest.approx(np.pi / 32)
    with pytest.raises(InputError, match="inertia_vertical"):
        Section(1.0, -1.0, 1.0, 1.0)
