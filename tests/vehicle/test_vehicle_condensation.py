"""Static condensation of the tyre forces to the centre of mass (section 2.4, eq. 8)."""

import numpy as np
import pytest

from bridgedyn.errors import InputError
from bridgedyn.vehicle import (
    condense_to_centre,
    library,
    rigid_deck_response,
    split_static_dynamic,
    static_condensed,
)


def test_static_condensed_moments_agree_with_eq8():
    """Schmidt & Mazzilli (2017) eq. 8: static pitch moment (P1+P4)d1 − (P2+P5)d2 − (P3+P6)d3.

    The smooth-road contact forces condensed at each time point give f_w = W,
    that m_y and m_x = 0 (symmetric truck) to round-off (rtol 1e-10, and
    atol 1e-9 W·d4 for the zero moment).
    """
    truck = library.get("3C")
    d1, d2, d3 = 4.0, 0.8, 2.0
    P1, P2, P3, P4, P5, P6 = truck.static_wheel_loads()
    eq8 = (P1 + P4) * d1 - (P2 + P5) * d2 - (P3 + P6) * d3
    res = rigid_deck_response(truck, np.zeros((6, 50)), 0.01)
    cond = condense_to_centre(truck, res.contact_forces)
    assert cond.f_w.shape == cond.m_x.shape == cond.m_y.shape == (50,)
    np.testing.assert_allclose(cond.f_w, truck.weight, rtol=1e-10)
    np.testing.assert_allclose(cond.m_y, eq8, rtol=1e-10)
    np.testing.assert_allclose(cond.m_x, 0.0, atol=1e-9 * truck.weight * 1.1)
    static = static_condensed(truck)
    assert float(static.m_y) == pytest.approx(eq8, rel=1e-12)
    assert float(static.f_w) == pytest.approx(truck.weight, rel=1e-12)


def test_condensation_of_arbitrary_forces_by_hand():
    """f_w = Σ F, m_x = Σ F y, m_y = Σ F x, written out wheel by wheel (round-off)."""
    truck = library.get("3C")
    rng = np.random.default_rng(7)
    F = rng.uniform(-10.0, 60.0, size=(6, 4))
    cond = condense_to_centre(truck, F)
    x = [4.0, -0.8, -2.0, 4.0, -0.8, -2.0]
    y = [1.1, 1.1, 1.1, -1.1, -1.1, -1.1]
    for j in range(4):
        assert cond.f_w[j] == pytest.approx(sum(F[i, j] for i in range(6)), rel=1e-12)
        assert cond.m_x[j] == pytest.approx(sum(F[i, j] * y[i] for i in range(6)), rel=1e-12)
        assert cond.m_y[j] == pytest.approx(sum(F[i, j] * x[i] for i in range(6)), rel=1e-12)


def test_split_static_dynamic_adds_up():
    """Static plus dynamic parts give the total; a left-only bump gives a roll moment."""
    truck = library.get("3C")
    dt = 1.0e-3
    t = np.arange(800) * dt
    road = np.zeros((6, t.size))
    road[0] = 0.01 * np.sin(2 * np.pi * 3.0 * t)
    res = rigid_deck_response(truck, road, dt)
    static, dynamic = split_static_dynamic(truck, res.contact_forces)
    total = condense_to_centre(truck, res.contact_forces)
    np.testing.assert_allclose(static.f_w + dynamic.f_w, total.f_w, rtol=1e-12)
    np.testing.assert_allclose(static.m_y + dynamic.m_y, total.m_y, rtol=1e-12, atol=1e-9)
    assert np.max(np.abs(dynamic.m_x)) > 1.0


def test_condensation_needs_one_row_per_wheel():
    """A force array with the wrong number of rows is an InputError."""
    with pytest.raises(InputError, match="contact_forces"):
        condense_to_centre(library.get("3C"), np.zeros((4, 10)))
