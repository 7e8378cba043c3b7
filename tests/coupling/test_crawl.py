"""The quasi-static crawl: influence lines, and wheels against the condensed load."""

import numpy as np
import pytest
from coupling_beams import beam

from bridgedyn.coupling import run_crawl
from bridgedyn.vehicle import SprungMass, library


def test_crawl_reproduces_the_static_influence_line():
    """A single force P crawling a simply supported beam (node loads): the midspan
    moment is the influence line P a / 2 (a <= L/2), exact at the nodes to round-off
    (statically determinate), and the FE deflection at midspan under nodal loads is the
    Euler-Bernoulli formula P a (3L² − 4a²) / (48 EI) (exact at nodes) up to the
    bearings' compression (stiff springs, ~1e-10 m here): 1e-6 of the peak."""
    L, EI = 20.0, 3.0e7 * 2.0
    b = beam(L, element=1.0)
    car = SprungMass(mass=10.0, stiffness=1.0e4, damping=0.0)
    P = float(car.static_wheel_loads()[0])
    r = run_crawl(b, car, load_mode="node", history_stations=(L / 2,))
    a = r.cm_station
    at_node = np.isclose(a, np.round(a), atol=1e-9) & (a >= 0) & (a <= L / 2)
    assert at_node.sum() == 11
    a = a[at_node]
    M = r.histories.moment_vertical[0, at_node]
    w = r.histories.vertical_displacement[0, at_node]
    assert np.allclose(M, P * a / 2, rtol=1e-9, atol=1e-9 * P * L)
    exact = -P * a * (3 * L ** 2 - 4 * a ** 2) / (48 * EI)
    assert np.abs(w - exact).max() < 1e-6 * np.abs(exact).max()
    assert r.span_max_positive_moment[0] == pytest.approx(P * L / 4, rel=1e-9)


def test_wheels_and_condensed_consistent_agree_in_the_static_case():
    """Issue 4: with all wheels (and the CM) on one side of midspan, the midspan moment
    of the 3C truck loaded wheel by wheel equals that of the condensed force and couple
    at the CM (both consistent): the midspan moment influence line is linear there and
    consistent Hermite loads give exact nodal solutions. To round-off (1e-9)."""
    L = 40.0
    b = beam(L, element=1.0)
    v = library.get("3C")
    kw = dict(history_stations=(L / 2,), lane_offset=0.0)
    w = run_crawl(b, v, load_mode="wheels", **kw)
    c = run_crawl(b, v, load_mode="consistent", **kw)
    s = w.cm_station
    behind = (s - 2.0 >= 0.0) & (s + 4.0 <= L / 2 - 1.0)
    ahead = (s - 2.0 >= L / 2 + 1.0) & (s + 4.0 <= L)
    for side in (behind, ahead):
        assert side.sum() > 20
        mw = w.histories.moment_vertical[0, side]
        mc = c.histories.moment_vertical[0, side]
        assert np.allclose(mw, mc, rtol=1e-9, atol=1e-9 * np.abs(mc).max())
    # Where the wheels straddle midspan the wheel loads give the smaller peak.
    assert w.span_max_positive_moment[0] < c.span_max_positive_moment[0]
