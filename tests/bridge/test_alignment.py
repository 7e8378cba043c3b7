"""Plan alignment: circles, chain continuity, station round trip, straights, superelevation."""

import numpy as np
import pytest

from bridgedyn.bridge.alignment import Alignment, Segment
from bridgedyn.errors import InputError

R = 234.5


def test_circle_positions_lie_on_the_radius_and_tangents_are_perpendicular():
    """A left-hand arc from the origin heading +X has its centre at (0, R)."""
    al = Alignment((Segment(300.0, R),))
    s = np.linspace(0.0, 300.0, 31)
    x = al.position(s)
    centre = np.array([0.0, R, 0.0])
    assert np.allclose(np.linalg.norm(x - centre, axis=1), R, rtol=1e-12)
    t = al.tangent(s)
    assert np.allclose(np.einsum("ij,ij->i", t, x - centre), 0.0, atol=1e-9)
    # Heading grows by s / R; the radius reads back signed (+ = left).
    assert np.allclose(al.plan_heading(s), s / R)
    assert np.allclose(al.radius(s), R)


def test_right_turn_has_negative_radius_and_centre_on_the_right():
    al = Alignment((Segment(100.0, -R),))
    x = al.position(100.0)[0]
    assert np.isclose(np.linalg.norm(x - np.array([0.0, -R, 0.0])), R)
    assert al.radius(50.0)[0] == pytest.approx(-R)
    assert al.frame(0.0)[0][1] == pytest.approx([0.0, 1.0, 0.0])   # e_y to the left


def test_chain_is_continuous_in_position_and_tangent():
    """Straight - left arc - right arc - straight: no jump at the three joints."""
    al = Alignment((Segment(40.0), Segment(100.0, R), Segment(125.0, -R), Segment(40.0)))
    eps = 1e-7
    for sb in (40.0, 140.0, 265.0):
        a, b = al.position([sb - eps, sb + eps])
        assert np.linalg.norm(a - b) < 1e-6
        ta, tb = al.tangent([sb - eps, sb + eps])
        assert np.linalg.norm(ta - tb) < 1e-6
    # Finite-difference derivative of the position is the unit tangent everywhere.
    s = np.linspace(1.0, 300.0, 50)
    d = (al.position(s + 1e-5) - al.position(s - 1e-5)) / 2e-5
    assert np.allclose(d, al.tangent(s), atol=1e-6)


def test_station_round_trip_with_offsets():
    al = Alignment((Segment(100.0, -R), Segment(125.0, -R), Segment(40.0)), heading=0.3)
    for s, off in [(0.0, 0.0), (37.2, 3.15), (150.0, -2.0), (240.0, 1.0), (265.0, 0.0)]:
        p = al.position(s)[0] + off * al.frame(s)[0][1]
        s2, off2 = al.project(p)
        assert s2 == pytest.approx(s, abs=1e-8)
        assert off2 == pytest.approx(off, abs=1e-8)


def test_straight_segment_and_grade():
    al = Alignment((Segment(50.0),), heading=np.pi / 2, grade=0.05, start=(1.0, 2.0, 3.0))
    x = al.position([0.0, 50.0])
    assert np.allclose(x, [[1.0, 2.0, 3.0], [1.0, 52.0, 5.5]])
    F = al.frame(10.0)[0]
    assert np.allclose(F @ F.T, np.eye(3), atol=1e-12)
    assert F[1][2] == pytest.approx(0.0)          # e_y stays horizontal
    assert np.isinf(al.radius(10.0)[0])


def test_superelevation_constant_and_table():
    """Cross slope tan(alpha): 6 % gives alpha = atan(0.06); a table is linear between stations."""
    al = Alignment((Segment(100.0),), superelevation=0.06)
    assert al.superelevation_angle(30.0)[0] == pytest.approx(np.arctan(0.06))
    al = Alignment((Segment(100.0),), superelevation=((0.0, 0.02), (100.0, 0.06)))
    assert np.tan(al.superelevation_angle(50.0)[0]) == pytest.approx(0.04)


def test_station_outside_the_alignment_is_an_error():
    al = Alignment((Segment(10.0),))
    with pytest.raises(InputError, match="station"):
        al.position(10.5)


def test_a_semicircle_ends_opposite_its_start_heading_back():
    """Opening angle pi (the largest span accepted, R = L / pi): a left arc from the origin
    heading +X ends at (0, 2R) heading -X (closed form of a half circle), to 1e-9 m."""
    length = np.pi * R
    al = Alignment((Segment(length, R),))
    assert np.allclose(al.position(length)[0], [0.0, 2.0 * R, 0.0], atol=1e-9)
    assert np.allclose(al.tangent(length)[0], [-1.0, 0.0, 0.0], atol=1e-12)
    s, off = al.project(np.array([0.0, 2.0 * R + 3.0]))
    assert s == pytest.approx(length, abs=1e-6) and off == pytest.approx(-3.0, abs=1e-6)
