"""The bridge builder: masses, a closed-form beam, load and section-force operators, reactions."""

import copy

import numpy as np
import pytest
from scipy.integrate import quad

from bridgedyn.bridge.frame import static
from bridgedyn.inputs.base import validate
from bridgedyn.inputs.bridge import BridgeInput
from bridgedyn.units import G as GRAVITY

L = 30.0
SECTION = {"area": 5.0, "inertia_vertical": 2.0, "inertia_lateral": 20.0,
           "torsion_constant": 5.0, "centroid_height": 0.6, "depth": 1.6}
SIMPLE = {
    "element_length": 1.5,
    "material": {"E": 3.5e7, "poisson": 0.2, "density": 2.5},
    "sections": {"deck": SECTION},
    "spans": [{"length": L, "section": "deck"}],
    "supports": [{"name": "E1", "kind": "abutment", "bearing_depth": 0.0},
                 {"name": "E2", "kind": "abutment", "bearing_depth": 0.0}],
    "bearings": [{"support": "E1", "type": "fixed", "rotation_x": "fixed"},
                 {"support": "E2", "type": "guided", "rotation_x": "fixed"}],
}


def build(data):
    return validate(BridgeInput, data, "bridge").build()


@pytest.fixture(scope="module")
def beam():
    return build(SIMPLE)


def two_span_curved():
    """Two haunched curved spans on a pier with an eccentric deck, and an SDL."""
    d = copy.deepcopy(SIMPLE)
    d["sections"]["pier"] = dict(SECTION, area=8.0, inertia_vertical=10.0, depth=3.0,
                                 centroid_height=1.2)
    d["superimposed_dead_load"] = 30.0
    d["superelevation"] = 0.06
    d["element_length"] = 2.5
    law = {"start": "deck", "middle": "deck", "end": "pier", "variation": "parabolic"}
    d["spans"] = [{"length": 40.0, "radius": 120.0, "turn": "right", "section": law},
                  {"length": 40.0, "radius": 120.0, "turn": "right",
                   "section": dict(law, start="pier", end="deck")}]
    d["supports"] = [{"name": "E1", "kind": "abutment"},
                     {"name": "P1", "kind": "pier", "eccentricity": 0.9,
                      "pier": {"height": 10.0, "section": {"diameter": 2.0},
                               "material": {"fck_mpa": 40}}},
                     {"name": "E2", "kind": "abutment"}]
    d["bearings"] = [{"support": "E1", "type": "guided", "offset": 1.5},
                     {"support": "E1", "type": "guided", "offset": -1.5},
                     {"support": "P1", "type": "fixed", "offset": 1.5},
                     {"support": "P1", "type": "fixed", "offset": -1.5},
                     {"support": "E2", "type": "guided", "offset": 1.5},
                     {"support": "E2", "type": "guided", "offset": -1.5}]
    return d


def test_total_mass_is_the_integral_of_the_mass_per_length_plus_piers():
    """Deck: integral of rho A(s) + SDL/g along the haunched spans (quad of the section law);
    pier: rho pi d^2/4 H. Tolerance 0.1 %: midpoint rule of 2.5 m elements on a smooth law."""
    d = two_span_curved()
    bm = build(d)
    rho = 2.5
    deck = sum(quad(lambda x, k=k: rho * bm.span_sections[k].at(x / 40.0).area, 0.0, 40.0)[0]
               for k in range(2)) + 80.0 * 30.0 / GRAVITY
    pier = 2.5 * np.pi * 1.0**2 * 10.0
    for axis in ("X", "Y", "Z"):
        assert bm.assembly.total_mass(axis) == pytest.approx(deck + pier, rel=1e-3)


def test_simply_supported_first_frequency(beam):
    """omega_1 = (pi / L)^2 sqrt(E I / m) (Euler-Bernoulli; Clough & Penzien eq. 18-38);
    20 cubic elements with consistent mass converge to well within 0.5 %."""
    f = beam.modes(3).frequencies_hz
    m = 2.5 * SECTION["area"]
    w1 = (np.pi / L) ** 2 * np.sqrt(3.5e7 * SECTION["inertia_vertical"] / m)
    assert f[0] == pytest.approx(w1 / (2 * np.pi), rel=5e-3)
    assert beam.modes(1).types[0] == "vertical bending"


def _resultant(full, nodes, point):
    """Force and moment about ``point`` of a full load vector (6 n,)."""
    f = full.reshape(-1, 6)
    F = f[:, :3].sum(axis=0)
    M = f[:, 3:].sum(axis=0) + np.cross(nodes - point, f[:, :3]).sum(axis=0)
    return F, M


@pytest.mark.parametrize("station", [13.3, 40.0, 61.7])
def test_node_and_consistent_loads_are_statically_equivalent(station):
    """Both load modes carry the same resultant; the consistent one also the same moment
    about the load point, the nodal one about the node it moved the load to (exact)."""
    bm = build(two_span_curved())
    q = np.array([3.0, -7.0, -100.0, 25.0, -40.0, 8.0])      # deck frame
    R = bm.alignment.frame(station)[0]
    F0 = R.T @ q[:3]
    x0 = bm.alignment.position(station)[0]
    nodes = bm.frame.nodes
    Fc, Mc = _resultant(bm._load_full(station, "consistent") @ q, nodes, x0)
    Fn, _ = _resultant(bm._load_full(station, "node") @ q, nodes, x0)
    assert np.allclose(Fc, F0, atol=1e-9) and np.allclose(Fn, F0, atol=1e-9)
    # The chord lies up to L_e^2 / 8R = 6.5 mm off the arc: compare moments with that slack.
    assert np.allclose(Mc, R.T @ q[3:], atol=0.01 * np.abs(q[:3]).max())
    node = bm.deck_nodes[np.argmin(np.abs(bm.deck_stations - station))]
    _, Mn = _resultant(bm._load_full(station, "node") @ q, nodes, nodes[node])
    assert np.allclose(Mn, R.T @ q[3:], atol=1e-9)


def test_load_operator_transpose_reads_the_deck_displacement():
    bm = build(two_span_curved())
    rng = np.random.default_rng(1)
    u = rng.standard_normal(bm.assembly.n_free)
    for i in (3, 17, 20):
        s, node = bm.deck_stations[i], bm.deck_nodes[i]
        got = bm.load_operator(s, mode="node").T @ u
        ug = bm.assembly.full(u)[node]
        R = bm.alignment.frame(s)[0]
        assert np.allclose(got, np.r_[R @ ug[:3], R @ ug[3:]], rtol=0, atol=1e-12)
        # The consistent operator interpolates: at a node it reads the same.
        assert np.allclose(bm.load_operator(s, mode="consistent").T @ u, got, atol=1e-12)


def test_midspan_moment_under_a_central_point_load(beam):
    """M = P L / 4, sagging positive; exact for nodal loads on cubic beam elements."""
    P = 100.0
    u = static(beam.assembly, beam.load_operator(L / 2) @ np.array([0, 0, -P, 0, 0, 0.0]))
    S = beam.section_forces(L / 2, u)
    assert S[4] == pytest.approx(P * L / 4, rel=1e-6)
    # Between nodes the moment is linear: at L/4 it is P L / 8.
    assert beam.section_forces(L / 4 + 0.3, u)[4] == pytest.approx(P * (L / 4 + 0.3) / 2,
                                                                  rel=1e-6)
    R = beam.support_reactions(u)
    assert R[:, 2] == pytest.approx([P / 2, P / 2], rel=1e-6)


def test_midspan_moment_under_self_weight(beam):
    """M = w L^2 / 8 at midspan and w x (L - x) / 2 elsewhere with the element loads
    accounted (self_weight=True); reactions w L / 2 each."""
    u = static(beam.assembly, beam.self_weight())
    w = 2.5 * SECTION["area"] * GRAVITY
    assert beam.section_forces(L / 2, u, self_weight=True)[4] == pytest.approx(w * L**2 / 8,
                                                                               rel=1e-6)
    x = 7.3
    assert beam.section_forces(x, u, self_weight=True)[4] == pytest.approx(w * x * (L - x) / 2,
                                                                           rel=1e-6)
    assert beam.support_reactions(u)[:, 2] == pytest.approx([w * L / 2] * 2, rel=1e-6)


def test_reactions_balance_the_weight_of_a_curved_eccentric_deck():
    """Sum of the bearing reactions on the deck = deck weight (the piers carry their own)."""
    bm = build(two_span_curved())
    u = static(bm.assembly, bm.self_weight())
    R = bm.support_reactions(u)
    deck_weight = GRAVITY * float(bm.frame.mass_per_length[bm.deck_elements]
                                  @ bm.frame.lengths[bm.deck_elements])
    assert R[:, 2].sum() == pytest.approx(deck_weight, rel=1e-6)


def test_joint_makes_the_deck_discontinuous():
    d = two_span_curved()
    d["supports"][1]["joint"] = True
    bm = build(d)
    at = np.flatnonzero(np.isclose(bm.deck_stations, 40.0))
    assert at.size == 2 and bm.joints == (40.0,)
    a, b = bm.deck_nodes[at]
    assert a != b and np.allclose(bm.frame.nodes[a], bm.frame.nodes[b])
    el = bm.frame.elements
    assert not np.any(((el[:, 0] == a) & (el[:, 1] == b)) | ((el[:, 0] == b) & (el[:, 1] == a)))
    assert len(bm.supports[1].bearings) == 4          # two per deck end
    # A load just behind the joint goes to the end node of span 0, just ahead to span 1.
    assert bm.span_of(40.0) == 1 and bm.span_of(39.99) == 0


def test_eccentric_bearings_and_pier_geometry():
    """Pier axis 0.9 m to the left of the deck axis; bearings at depth - y_s below it."""
    bm = build(two_span_curved())
    sup = bm.supports[1]
    deck = bm.frame.nodes[sup.deck_nodes[0]]
    top = bm.frame.nodes[sup.pier_nodes[0]]
    ey, ez = sup.frame[1], sup.frame[2]
    assert (top - deck) @ ey == pytest.approx(0.9)
    assert (top - deck) @ ez == pytest.approx(-(3.0 - 1.2))
    assert bm.frame.nodes[sup.pier_nodes[-1]][2] == pytest.approx(top[2] - 10.0)


def test_foundation_springs_soften_and_converge_to_the_fixed_base():
    """Very stiff base springs reproduce the fixed base (1e-4); soft rotational springs
    lower the longitudinal sway mode of the deck on its fixed-bearing pier."""
    def longitudinal(base):
        d = two_span_curved()
        d["supports"][1]["pier"]["base"] = base
        modes = build(d).modes(8)
        k = next(i for i, t in enumerate(modes.types) if t.startswith("longitudinal"))
        return modes.frequencies_hz[k]

    fixed = longitudinal("fixed")
    stiff = longitudinal({"rotation_x": 1e13, "rotation_y": 1e13})
    soft = longitudinal({"rotation_x": 1e5, "rotation_y": 1e5})
    assert stiff == pytest.approx(fixed, rel=1e-4)
    assert soft < 0.9 * fixed


def test_superelevation_rolls_the_deck_and_the_section_axes():
    """6 % cross slope: elements rolled by atan(0.06); a vertical midspan load P on the
    (statically determinate) fork-supported span gives the moment P L / 4 about the
    horizontal axis, i.e. M_vertical = cos(a) P L / 4 and M_lateral = sin(a) P L / 4 in
    the rolled section axes."""
    d = copy.deepcopy(SIMPLE)
    d["superelevation"] = 0.06
    bm = build(d)
    a = np.arctan(0.06)
    assert np.allclose(bm.frame.roll[bm.deck_elements], a)
    P = 100.0
    u = static(bm.assembly, bm.load_operator(L / 2) @ np.array([0, 0, -P, 0, 0, 0.0]))
    S = bm.section_forces(L / 2, u)
    assert S[4] == pytest.approx(np.cos(a) * P * L / 4, rel=1e-6)
    assert S[5] == pytest.approx(np.sin(a) * P * L / 4, rel=1e-6)
