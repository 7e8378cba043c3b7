"""The five reduced forces (eqs. 4-8) and the three ways to put them on the deck."""

import numpy as np
import pytest
from coupling_beams import beam

from bridgedyn.coupling.deck_operators import DeckOperators
from bridgedyn.coupling.moving_load import condensed_deck_forces, wheel_deck_forces
from bridgedyn.coupling.path import VehiclePath
from bridgedyn.coupling.placement import deck_load_history
from bridgedyn.errors import InputError
from bridgedyn.vehicle import condense_to_centre, library


def _forces(vehicle, n_t, seed=0):
    rng = np.random.default_rng(seed)
    return vehicle.static_wheel_loads()[:, None] * (1.0 + 0.2 * rng.normal(size=(6, n_t)))


def test_condensed_forces_are_eqs_4_to_6():
    """Eqs. 4, 5, 6 of the paper term by term, with its angle α = −φ (deck rising to the
    outside of a left curve), its upward-positive interaction forces f_wk = −f_d,
    m_xk = −m_x,d, and Fc = m v²/(R − l) (total mass; the truck's lane, l = 3.15 m to the
    left, is on the inside of the curve, radius R − l), h = 2.16 m: to round-off."""
    v = library.get("3C")
    n_t = 7
    path = VehiclePath(speed=80 / 3.6, dt=0.01, deck_length=100.0, wheel_x=v.wheel_x,
                       wheel_y=v.wheel_y, lane_offset=3.15, approach_length=0.0,
                       entry_station=40.0)
    F = _forces(v, path.n_t)
    alpha, R, ys = 0.06, 234.5, 1.2
    geo = (np.full(path.n_t, -alpha), np.full(path.n_t, R), np.full(path.n_t, ys))
    out = condensed_deck_forces(v, F, path, geo)[:, :n_t]
    c = condense_to_centre(v, F[:, :n_t])
    P = v.static_wheel_loads().sum()
    f_wk, m_xk = -(c.f_w - P), -c.m_x          # static m_x = 0 (symmetric truck)
    H, l = 2.16 + ys, 3.15
    Fc = v.total_mass * path.speed ** 2 / (R - l)
    ca, sa = np.cos(alpha), np.sin(alpha)
    Mx = Fc * (H * ca - l * sa) - P * (l * ca + H * sa) + f_wk * l + m_xk      # eq. 4
    assert np.allclose(out[2], f_wk * ca - P, rtol=1e-13, atol=1e-10)         # eq. 5
    assert np.allclose(out[1], f_wk * sa - Fc, rtol=1e-13, atol=1e-10)        # eq. 6
    assert np.allclose(out[3], Mx, rtol=1e-13, atol=1e-9)
    assert np.all(out[0] == 0.0)


def test_wheel_forces_sum_to_the_condensed_resultant():
    """On a straight banked deck, Σ over wheels of the per-wheel forces and of their
    moments about the CM station equals the condensed force (Σ P_i y_i = 0): 1e-12."""
    v = library.get("3C")
    path = VehiclePath(speed=15.0, dt=0.01, deck_length=60.0, wheel_x=v.wheel_x,
                       wheel_y=v.wheel_y, lane_offset=-1.5, direction="reverse")
    F = _forces(v, path.n_t, seed=2)
    phi = 0.05
    geo_c = (np.full(path.n_t, phi), np.full(path.n_t, np.inf), np.full(path.n_t, 0.8))
    geo_w = tuple(np.broadcast_to(g, path.wheel_stations.shape) for g in geo_c)
    cond = condensed_deck_forces(v, F, path, geo_c)
    wh = wheel_deck_forces(v, F, path, geo_w)
    on = path.cm_on_deck & path.wheels_on_deck.all(axis=0)
    assert on.sum() > 10
    dx = (path.wheel_stations - path.cm_station)[:, on]              # along e_x
    total = wh[:, :, on].sum(axis=0)
    my = np.sum(-dx * wh[:, 2, on], axis=0)
    mz = np.sum(dx * wh[:, 1, on], axis=0)
    for k in range(4):
        assert np.allclose(total[k], cond[k, on], rtol=1e-12, atol=1e-9)
    assert np.allclose(my, cond[4, on], rtol=1e-12, atol=1e-9)
    assert np.allclose(mz, cond[5, on], rtol=1e-12, atol=1e-9)


def test_load_history_sums_the_deck_forces():
    """The node load history carries the whole vertical force each step (1e-12)."""
    b = beam(30.0)
    v = library.get("3C")
    path = VehiclePath(speed=20.0, dt=0.05, deck_length=30.0, wheel_x=v.wheel_x,
                       wheel_y=v.wheel_y)
    ops = DeckOperators(b)
    g = condensed_deck_forces(v, _forces(v, path.n_t), path, ops.geometry(path.cm_station))
    Fh = deck_load_history(b, path, g, "node", operators=ops)
    uz = np.array([b.assembly.dof(int(n), "uz") for n in b.deck_nodes])
    uz = uz[uz >= 0]
    vertical = np.asarray(Fh[uz].sum(axis=0)).ravel()
    interior = path.cm_on_deck & (path.cm_station > 0.5) & (path.cm_station < 29.5)
    assert np.allclose(vertical[interior], g[2, interior], rtol=1e-12)
    assert np.all(vertical[~path.cm_on_deck] == 0.0)


def test_bad_mode_and_shape():
    """An unknown load mode and a wrong force shape are InputErrors."""
    b = beam(10.0)
    v = library.get("3C")
    path = VehiclePath(speed=10.0, dt=0.1, deck_length=10.0, wheel_x=v.wheel_x,
                       wheel_y=v.wheel_y)
    with pytest.raises(InputError, match="load_mode"):
        deck_load_history(b, path, np.zeros((6, path.n_t)), "everywhere")
    with pytest.raises(InputError, match="forces"):
        deck_load_history(b, path, np.zeros((5, path.n_t)), "node")


def test_centrifugal_sprung_mass_of_every_vehicle_model():
    """'sprung' is the body's mass for every model (audit: a quarter car of 10 t sprung
    on 1 t unsprung gave 11 t); 'total' adds the unsprung masses."""
    from bridgedyn.coupling.moving_load import centrifugal_mass
    from bridgedyn.vehicle import library
    from bridgedyn.vehicle.reduced import QuarterCar, SprungMass

    qc = QuarterCar(sprung_mass=10.0, unsprung_mass=1.0, suspension_stiffness=500.0,
                    suspension_damping=5.0, tyre_stiffness=2000.0, tyre_damping=1.0)
    assert centrifugal_mass(qc, "sprung") == 10.0
    assert centrifugal_mass(qc, "total") == 11.0
    assert centrifugal_mass(SprungMass(mass=5.0, stiffness=100.0, damping=0.0), "sprung") == 5.0
    truck = library.get("3C")
    assert centrifugal_mass(truck, "sprung") == 20.6  # Table 1, m_v
    assert centrifugal_mass(truck, "total") == pytest.approx(20.6 + 2 * (0.32 + 2 * 0.53))


@pytest.mark.parametrize(("R", "l", "R_lane"), [(234.5, 3.15, 231.35), (-234.5, 3.15, 237.65),
                                               (234.5, -3.15, 237.65), (-80.0, -2.0, 78.0)])
def test_centrifugal_force_at_the_lane_radius(R, l, R_lane):
    """Fc = m v² / R_lane with the lane's own radius (hand values: R_lane = |R| − l on the
    inside of the curve, |R| + l on the outside; R signed + left, l + left): the condensed
    F_y (flat deck, static forces) is −sign(R) m v² / R_lane, and the per-wheel shares sum
    to it, both to 1e-12."""
    v = library.get("3C")
    path = VehiclePath(speed=80 / 3.6, dt=0.01, deck_length=100.0, wheel_x=v.wheel_x,
                       wheel_y=v.wheel_y, lane_offset=l)
    P = np.repeat(v.static_wheel_loads()[:, None], path.n_t, axis=1)
    geo = (np.zeros(path.n_t), np.full(path.n_t, R), np.zeros(path.n_t))
    hand = -np.sign(R) * v.total_mass * path.speed ** 2 / R_lane
    on = path.cm_on_deck
    Fy = condensed_deck_forces(v, P, path, geo)[1]
    assert np.allclose(Fy[on], hand, rtol=1e-12, atol=0.0)
    geo_w = tuple(np.broadcast_to(g, path.wheel_stations.shape) for g in geo)
    both = path.wheels_on_deck.all(axis=0)
    Fy_w = wheel_deck_forces(v, P, path, geo_w)[:, 1, both].sum(axis=0)
    assert np.allclose(Fy_w, hand, rtol=1e-12, atol=0.0)


def test_straight_deck_centrifugal_force_is_zero_at_any_lane():
    """A straight deck (R = inf) has no centrifugal force whatever the lane offset: exactly 0."""
    v = library.get("3C")
    path = VehiclePath(speed=25.0, dt=0.01, deck_length=60.0, wheel_x=v.wheel_x,
                       wheel_y=v.wheel_y, lane_offset=2.5)
    P = np.repeat(v.static_wheel_loads()[:, None], path.n_t, axis=1)
    geo = (np.zeros(path.n_t), np.full(path.n_t, np.inf), np.zeros(path.n_t))
    assert np.all(condensed_deck_forces(v, P, path, geo)[1] == 0.0)


def test_condensed_load_kept_for_a_path_gives_eqs_4_to_6_for_every_force():
    """The force-independent terms of eqs. 4-8 are built once per path
    (:class:`CondensedLoad`) and combined with each iteration's forces: for two different
    force histories on one kept CondensedLoad, on a braking path (Fx and its moments), the
    result is condensed_deck_forces of each, bit for bit, and eq. 5 (F_z = f_wk cos α − P)
    holds to round-off."""
    from bridgedyn.coupling.moving_load import CondensedLoad

    v = library.get("3C")
    path = VehiclePath(speed=80 / 3.6, dt=0.01, deck_length=100.0, wheel_x=v.wheel_x,
                       wheel_y=v.wheel_y, lane_offset=1.5, approach_length=10.0,
                       acceleration=-2.0)
    n = path.n_t
    geo = (np.full(n, -0.04), np.linspace(300.0, 500.0, n), np.full(n, 1.1))
    kept = CondensedLoad.of(v, path, geo)
    for seed in (1, 2):
        F = _forces(v, n, seed)
        out = kept.forces(F)
        assert np.array_equal(out, condensed_deck_forces(v, F, path, geo))
        on = path.cm_on_deck
        f_wk = -(condense_to_centre(v, F).f_w - v.static_wheel_loads().sum())
        assert np.allclose(out[2, on], (f_wk * np.cos(0.04) - v.static_wheel_loads().sum())[on],
                           rtol=1e-13, atol=1e-10)
        assert np.any(out[0, on] != 0.0) and np.all(out[:, ~on] == 0.0)
