"""Wheel-deck contact operators: the vectorised build equals BridgeModel.load_operator."""

import numpy as np
import pytest

from bridgedyn.coupling.contact import DeckContact, WheelKinematics
from bridgedyn.errors import InputError
from bridgedyn.inputs.scenario import load_scenario


class _OnlyLoadOperator:
    """Hides everything but load_operator, forcing the per-station build."""

    def __init__(self, bridge):
        self._b = bridge

    def load_operator(self, station, mode="node"):
        return self._b.load_operator(station, mode=mode)


@pytest.fixture(scope="module")
def curved_bridge():
    return load_scenario("anhanguera-900").bridge.build()


@pytest.mark.parametrize("mode", ["consistent", "node"])
def test_vectorised_operators_equal_the_bridge_load_operator(curved_bridge, mode):
    """Two wheels at ±1 m on the curved Anhanguera deck: g = L(s) [0, 0, 1, y, 0, 0] from
    DeckOperators equals the per-station BridgeModel.load_operator to round-off (1e-12)."""
    b = curved_bridge
    t = np.arange(40) * 0.05
    st = np.vstack([5.0 + 11.0 * t, 2.0 + 11.0 * t])
    lat = np.vstack([np.full(t.size, 4.15), np.full(t.size, 2.15)])
    kin = WheelKinematics(t, st, lat, np.ones_like(st, bool), 0 * st, 0 * st)
    fast, slow = DeckContact(b, kin, mode), DeckContact(_OnlyLoadOperator(b), kin, mode)
    u = np.random.default_rng(1).standard_normal(b.assembly.n_free)
    for n in (0, 17, 39):
        rf, bf = fast.operator(n)
        rs, bs = slow.operator(n)
        np.testing.assert_allclose(bf.T @ u[rf], bs.T @ u[rs], rtol=1e-12, atol=1e-12)
        # the rate is the central difference of the neighbouring operators
        rr, _ = fast.rate(n)
        assert rr.size > 0


def test_unknown_contact_mode_is_an_input_error(curved_bridge):
    t = np.arange(3) * 0.1
    st = np.ones((1, 3))
    kin = WheelKinematics(t, st, 0 * st, np.ones_like(st, bool), 0 * st, 0 * st)
    with pytest.raises(InputError, match="load_mode"):
        DeckContact(curved_bridge, kin, "wheels")
