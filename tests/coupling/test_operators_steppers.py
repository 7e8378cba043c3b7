"""Vectorised deck operators against BridgeModel.load_operator, and the vehicle filter."""

import numpy as np
import pytest
from coupling_beams import beam

from bridgedyn.coupling.deck_operators import DeckOperators


@pytest.mark.parametrize("mode", ["node", "consistent"])
def test_operators_reproduce_load_operator(mode):
    """On a two-span curved, banked deck the vectorised operators equal H4's
    load_operator at every station, off-node, on nodes and at the span ends (1e-12);
    their transpose is the deck-motion read-out."""
    b = beam(15.0, n_spans=2, radius=60.0, superelevation=-0.06)
    ops = DeckOperators(b)
    s = np.array([0.0, 0.3, 5.55, 7.5, 14.9, 15.0, 15.2, 29.99, 30.0])
    op = ops.at(s, mode)
    D = ops.deck_motion(s, mode).toarray()
    for i, x in enumerate(s):
        L = b.load_operator(float(x), mode=mode).toarray()
        mine = np.zeros_like(L)
        np.add.at(mine, op.rows[i], op.weights[i])
        assert np.abs(mine - L).max() < 1e-12 * max(1.0, np.abs(L).max())
        assert np.abs(D[6 * i:6 * i + 6].T - L).max() < 1e-12 * max(1.0, np.abs(L).max())


def test_off_deck_stations_give_no_load():
    """A station before or after the deck carries nothing."""
    b = beam(10.0)
    op = DeckOperators(b).at(np.array([-1.0, 5.0, 10.5]), "consistent")
    F = op.load(np.ones((6, 3))).toarray()
    assert np.all(F[:, 0] == 0.0) and np.all(F[:, 2] == 0.0) and np.any(F[:, 1] != 0.0)
    assert op.active.tolist() == [False, True, False]


@pytest.mark.parametrize("mode", ["node", "consistent"])
def test_off_deck_steps_keep_the_deck_end_rows(mode):
    """Steps off the deck get zero weights but the rows of the nearer deck end, exactly
    those a station at the end has (so a run's loaded DOFs do not depend on its run-up);
    the steps on the deck are the operators at those stations alone (to the last bit), and
    a path entirely off the deck gives an all-zero operator."""
    b = beam(10.0)
    ops = DeckOperators(b)
    s = np.array([-3.0, -0.5, 0.0, 2.5, 10.0, 10.5, 12.0])
    op = ops.at(s, mode)
    ends = ops.at(np.array([0.0, 0.0, 10.0, 10.0]), mode)
    assert np.array_equal(op.rows[[0, 1, 5, 6]], ends.rows)
    assert np.all(op.weights[[0, 1, 5, 6]] == 0.0)
    alone = ops.at(s[2:5], mode)
    assert np.array_equal(op.weights[2:5], alone.weights)
    off = ops.at(np.array([-2.0, 11.0]), mode)
    assert off.weights.shape[0] == 2 and np.all(off.weights == 0.0)
    assert not off.active.any()


def test_vehicle_filter_equals_rigid_deck_response():
    """The filter form of the vehicle's Newmark run is rigid_deck_response to round-off
    (1e-9 of the dynamic contact force), from the same static start on a rough road."""
    from bridgedyn.coupling.vehicle_run import VehicleFilter
    from bridgedyn.vehicle import library, rigid_deck_response

    v = library.get("3C")
    rng = np.random.default_rng(4)
    road = np.cumsum(rng.normal(size=(6, 3000)) * 1e-5, axis=1) + 2e-3
    ref = rigid_deck_response(v, road, 2e-3)
    out = VehicleFilter(v, 2e-3).response(road)
    dyn = np.abs(ref.contact_forces - ref.static_wheel_loads[:, None]).max()
    assert np.abs(out.contact_forces - ref.contact_forces).max() < 1e-9 * dyn
    assert np.abs(out.u - ref.u).max() < 1e-9 * np.abs(ref.u).max()


@pytest.mark.parametrize("shape", [(1000, 6, 6), (500, 12, 6), (300, 12, 1)])
def test_step_products_equal_einsum(shape):
    """The compiled per-step product of StepOperator.load is NumPy's
    einsum("tkq,qt->tk") (the reference it replaces), bit for bit."""
    from bridgedyn.coupling.deck_kernels import step_products

    rng = np.random.default_rng(shape[1])
    W, g = rng.standard_normal(shape), rng.standard_normal((shape[2], shape[0]))
    assert np.array_equal(step_products(W, g), np.einsum("tkq,qt->tk", W, g))
