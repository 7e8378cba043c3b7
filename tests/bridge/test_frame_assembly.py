"""Assembly checks: rigid-body modes, mass, invariance, constraints and bad input."""

import itertools

import numpy as np
import pytest
import scipy.linalg as sla

from bridgedyn.bridge import FrameModel, assemble, bridge_modes, gravity_load, static
from bridgedyn.bridge.analysis import support_reactions
from bridgedyn.bridge.frame import gravity_end_loads
from bridgedyn.errors import InputError
from bridgedyn.units import G as GRAV

SECTION = dict(E=3.0e7, G=1.25e7, area=1.2, inertia_vertical=0.3, inertia_lateral=0.9,
               torsion_constant=0.5, mass_per_length=3.0, rotational_mass_per_length=0.8)


def polyline(points, n_per_segment=1):
    """Nodes along a polyline and the element connectivity."""
    pts = np.asarray(points, dtype=float)
    nodes = [pts[0]]
    for a, b in itertools.pairwise(pts):
        for t in np.linspace(0, 1, n_per_segment + 1)[1:]:
            nodes.append(a + t * (b - a))
    nodes = np.array(nodes)
    els = np.c_[np.arange(len(nodes) - 1), np.arange(1, len(nodes))]
    return nodes, els


def arc_nodes(R, angle, n):
    th = np.linspace(0, angle, n + 1)
    return np.c_[R * np.cos(th), R * np.sin(th), 0.5 * th]


def zero_modes(assembly):
    """Number of eigenvalues of (K, M) below 1e-8 of the largest (dense, small models)."""
    lam = sla.eigh(assembly.K.toarray(), assembly.M.toarray(), eigvals_only=True)
    return int(np.sum(np.abs(lam) < 1e-8 * lam.max())), lam


def test_free_straight_and_curved_structures_have_six_rigid_body_modes():
    """A free structure has exactly six zero eigenvalues (rigid-body motions); K is symmetric
    and positive semi-definite, consistent M positive definite. Round-off threshold 1e-8 of the
    largest eigenvalue (the non-zero ones are > 1e-6 of it for these meshes)."""
    straight = polyline([[0, 0, 0], [12, 0, 0]], 8)
    curved_nodes = arc_nodes(15.0, 2.0, 10)
    curved = (curved_nodes, np.c_[np.arange(10), np.arange(1, 11)])
    for nodes, els in (straight, curved):
        a = assemble(FrameModel.create(nodes, els, roll=0.06, **SECTION))
        assert abs(a.K - a.K.T).max() <= 1e-12 * abs(a.K).max()
        n0, lam = zero_modes(a)
        assert n0 == 6
        assert lam.min() > -1e-8 * lam.max()
        assert np.linalg.eigvalsh(a.M.toarray()).min() > 0


@pytest.mark.parametrize(("rx_stiffness", "expected"), [(3e5, 6), (0.0, 7)])
def test_links_and_connectors_keep_six_rigid_body_modes(rx_stiffness, expected):
    """Rigid links (eccentric) and connectors with rigid and elastic DOFs between non-coincident
    nodes are exact rigid kinematics: still six rigid-body modes. A free connector DOF (0) on the
    pier's only connection adds exactly one mechanism. Threshold as above."""
    deck, els = polyline([[0, 0, 0], [10, 0, 0], [20, 2, 0]], 3)
    n = len(deck)
    bearing = deck[3] + np.array([0.0, 0.9, -1.5])
    pier_top = bearing + np.array([0.0, 0.0, -0.3])
    nodes = np.vstack([deck, bearing, pier_top, pier_top + np.array([0.0, 0.0, -6.0])])
    els = np.vstack([els, [[n + 1, n + 2]]])
    orient = np.tile([0.0, 0.0, 1.0], (len(els), 1))
    orient[-1] = [1.0, 0.0, 0.0]
    frame = np.array([[0.6, 0.8, 0.0], [-0.8, 0.6, 0.0], [0.0, 0.0, 1.0]])
    stiffness = [[np.inf, 2e5, np.inf, rx_stiffness, 1e6, np.inf]]
    model = FrameModel.create(nodes, els, orientation=orient, rigid_links=[[3, n]],
                              connectors=[[n + 1, n]], connector_stiffness=stiffness,
                              connector_frames=[frame], **SECTION)
    a = assemble(model)
    assert a.n_free == 6 * len(nodes) - 6 - 3
    n0, _ = zero_modes(a)
    assert n0 == expected
    # The link slave follows the master rigidly: u_s = u_m + θ × r for a rotation about Z.
    u_full = np.zeros(6 * len(nodes))
    u_full[6 * 3 + 5] = 1e-3
    u_free = u_full[a.masters]
    r = bearing - deck[3]
    np.testing.assert_allclose(a.full(u_free)[n, :3], np.cross([0, 0, 1e-3], r), atol=1e-15)


def test_total_mass_is_integral_of_mass_per_length():
    """Σ m_e L_e plus node masses, for a curved, rolled model (exact up to round-off)."""
    nodes = arc_nodes(20.0, 1.2, 12)
    els = np.c_[np.arange(12), np.arange(1, 13)]
    m = np.linspace(2.0, 5.0, 12)
    node_masses = np.zeros((13, 6))
    node_masses[4, :3] = 7.0
    model = FrameModel.create(nodes, els, roll=0.06, node_masses=node_masses,
                              **{**SECTION, "mass_per_length": m})
    expected = np.sum(m * model.lengths) + 7.0
    for lumped in (False, True):
        a = assemble(FrameModel(**{**model.__dict__, "lumped_mass": lumped}))
        for d in "XYZ":
            assert a.total_mass(d) == pytest.approx(expected, rel=1e-12)


def pinned_beam_frequencies(angle, roll, n_modes=10):
    """Straight beam at plan angle ``angle``, pinned at both ends through connectors to ground
    (all translations and the twist rigid in the beam's own frame, bending rotations free)."""
    c, s = np.cos(angle), np.sin(angle)
    ex, ey, ez = np.array([c, s, 0.0]), np.array([-s, c, 0.0]), np.array([0.0, 0.0, 1.0])
    beam = np.linspace(0.0, 18.0, 10)[:, None] * ex
    nodes = np.vstack([beam, beam[[0, -1]]])
    els = np.c_[np.arange(9), np.arange(1, 10)]
    rest = np.zeros((12, 6), bool)
    rest[10:] = True
    frame = np.array([ex, ey, ez])
    model = FrameModel.create(nodes, els, roll=roll, restraints=rest,
                              connectors=[[10, 0], [11, 9]],
                              connector_stiffness=[[np.inf] * 4 + [0, 0]] * 2,
                              connector_frames=[frame, frame], **SECTION)
    return bridge_modes(assemble(model), n_modes).omega


def test_rotating_a_straight_model_in_plan_and_rolling_leaves_frequencies_unchanged():
    """Frequencies are invariant under a rigid rotation of the model: plan rotation by 37° and a
    roll of 0.3 rad, with supports that turn with the beam (connectors in the beam frame) and are
    isotropic about its axis. Tolerance 1e-9: only round-off differs."""
    ref = pinned_beam_frequencies(0.0, 0.0)
    np.testing.assert_allclose(pinned_beam_frequencies(np.deg2rad(37.0), 0.0), ref, rtol=1e-9)
    np.testing.assert_allclose(pinned_beam_frequencies(np.deg2rad(37.0), 0.3), ref, rtol=1e-9)
    assert ref[0] > 0


def test_gravity_reactions_balance_the_weight():
    """Σ vertical reactions = total weight; springs to ground count as supports (equilibrium,
    round-off 1e-10)."""
    nodes, els = polyline([[0, 0, 0], [10, 0, 0], [20, 0, 0]], 4)
    rest = np.zeros((len(nodes), 6), bool)
    rest[0, :4] = True
    rest[-1, 1:3] = True
    springs = np.zeros((len(nodes), 6))
    springs[4, 2] = 5e4
    a = assemble(FrameModel.create(nodes, els, restraints=rest, node_springs=springs, **SECTION))
    u = static(a, gravity_load(a))
    react = support_reactions(a, u, gravity_load(a, full=True))
    weight = SECTION["mass_per_length"] * 20.0 * GRAV
    assert react[:, 2].sum() == pytest.approx(weight, rel=1e-10)
    assert react[4, 2] == pytest.approx(-5e4 * a.full(u)[4, 2], rel=1e-12)
    # End forces minus the element's own consistent load are in equilibrium with the reaction.
    f0 = a.element_end_forces(u, 0) - gravity_end_loads(a)[0]
    assert -f0[2] == pytest.approx(-react[0, 2], rel=1e-9)
    op = a.element_force_operator(0)
    np.testing.assert_allclose(op @ u, a.element_end_forces(u, 0), rtol=1e-12)
    all_forces = a.end_forces(u)
    for e in (0, 3, 7):
        np.testing.assert_allclose(all_forces[e], a.element_end_forces(u, e), rtol=1e-12,
                                   atol=1e-9 * np.abs(all_forces).max())
    np.testing.assert_allclose(a.end_forces(np.c_[u, 2 * u])[:, :, 1], 2 * all_forces,
                               rtol=1e-12, atol=1e-9 * np.abs(all_forces).max())


def test_mechanism_is_an_input_error():
    nodes, els = polyline([[0, 0, 0], [10, 0, 0]], 2)
    a = assemble(FrameModel.create(nodes, els, **SECTION))
    with pytest.raises(InputError, match="mechanism"):
        static(a, np.ones(a.n_free))


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"inertia_vertical": [0.3, -0.1, 0.3]}, r"inertia_vertical\[1\]"),
        ({"torsion_constant": [0.5, 0.5, 0.0]}, r"torsion_constant\[2\]"),
        ({"elements": [[0, 1], [1, 2], [2, 7]]}, r"elements\[2\]"),
        ({"elements": [[0, 1], [1, 1], [2, 3]]}, r"elements\[1\]"),
        ({"orientation": [[0, 0, 1], [1, 0, 0], [0, 0, 1]]}, r"orientation\[1\]"),
        ({"rigid_links": [[0, 9]]}, r"rigid_links\[0\]"),
        ({"connectors": [[0, 1]], "connector_stiffness": [[1, 1, -1, 0, 0, 0]]},
         r"connector_stiffness\[0, 2\]"),
        ({"mass_per_length": np.nan}, r"mass_per_length\[0\]"),
    ],
)
def test_bad_input_names_field_and_index(change, field):
    nodes, els = polyline([[0, 0, 0], [9, 0, 0]], 3)
    kwargs = {**SECTION, "nodes": nodes, "elements": els, **change}
    with pytest.raises(InputError, match=field):
        FrameModel.create(**kwargs)


def test_zero_length_element_is_rejected():
    nodes = np.array([[0, 0, 0], [5, 0, 0], [5, 0, 0]])
    with pytest.raises(InputError, match=r"elements\[1\].*length"):
        FrameModel.create(nodes, [[0, 1], [1, 2]], **SECTION)
