"""Matrices, static wheel loads and input checks of the vehicle models."""

import numpy as np
import pytest

from bridgedyn.errors import InputError
from bridgedyn.units import G
from bridgedyn.vehicle import (
    Axle,
    HalfCar,
    QuarterCar,
    RoadVehicle,
    SprungMass,
    Vehicle,
    library,
)

AXLE = dict(position=1.0, half_track=1.0, unsprung_mass=0.5, suspension_stiffness=300.0,
            suspension_damping=5.0, tyre_stiffness=1500.0, tyre_damping=1.0)


def _models():
    return [
        library.get("3C"),
        SprungMass(mass=2.0, stiffness=200.0, damping=4.0),
        QuarterCar(sprung_mass=4.5, unsprung_mass=0.5, suspension_stiffness=600.0,
                   suspension_damping=20.0, tyre_stiffness=2000.0, tyre_damping=1.0),
        HalfCar(body_mass=10.0, pitch_inertia=30.0, front_position=2.0, rear_position=-3.0,
                front_unsprung_mass=0.4, rear_unsprung_mass=0.6,
                front_suspension_stiffness=400.0, rear_suspension_stiffness=500.0,
                front_suspension_damping=4.0, rear_suspension_damping=6.0,
                front_tyre_stiffness=1500.0, rear_tyre_stiffness=2500.0,
                front_tyre_damping=1.0, rear_tyre_damping=2.0),
    ]


@pytest.mark.parametrize("vehicle", _models(), ids=lambda v: v.name)
def test_every_model_has_the_solver_interface(vehicle):
    """Each model satisfies RoadVehicle with consistent shapes, symmetric M, C, K, K > 0."""
    assert isinstance(vehicle, RoadVehicle)
    M, C, K = vehicle.matrices()
    n, w = vehicle.n_dof, vehicle.n_wheels
    assert M.shape == C.shape == K.shape == (n, n)
    for A in (M, C, K):
        np.testing.assert_array_equal(A, A.T)
    assert np.all(np.linalg.eigvalsh(K) > 0)
    K_r, C_r = vehicle.road_input_matrices()
    assert K_r.shape == C_r.shape == (n, w)
    for arr in (vehicle.wheel_x, vehicle.wheel_y, vehicle.wheel_dof, vehicle.tyre_stiffness,
                vehicle.tyre_damping):
        assert arr.shape == (w,)
    # A rigid lift of vehicle and road together strains nothing: K e = K_r 1.
    e = vehicle.rigid_lift()
    np.testing.assert_allclose(K @ e, K_r @ np.ones(w), rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(C @ e, C_r @ np.ones(w), rtol=1e-12, atol=1e-9)


def test_3c_layout_follows_eq8_wheel_numbering():
    """Wheels 1-3 left (y = +d4) at x = +d1, -d2, -d3; wheels 4-6 right (Table 1, eq. 8)."""
    truck = library.get("3C")
    np.testing.assert_array_equal(truck.wheel_x, [4.0, -0.8, -2.0, 4.0, -0.8, -2.0])
    np.testing.assert_array_equal(truck.wheel_y, [1.1, 1.1, 1.1, -1.1, -1.1, -1.1])
    np.testing.assert_array_equal(truck.wheel_dof, np.arange(3, 9))
    assert truck.n_dof == 9 and truck.length == pytest.approx(6.0)
    assert truck.total_mass == pytest.approx(20.60 + 2 * (0.32 + 2 * 0.53), rel=1e-12)
    assert truck.weight == pytest.approx(truck.total_mass * G, rel=1e-12)
    assert "Table 1" in truck.source and truck.cm_height == 2.16


def _static_loads_by_hand(truck: Vehicle) -> np.ndarray:
    """Statics of a rigid body on series springs, derived independently of the code.

    The suspension force on the body at wheel i is S_i = −k_e,i (z − x_i θ) − k_e,i m_u,i G / k_t,i
    with k_e the series stiffness (the unsprung weight pre-compresses the tyre only);
    Σ S_i = W_sprung and Σ S_i x_i = 0 give z and θ; the contact load is S_i + m_u,i G.
    """
    x = truck.wheel_x
    ks = np.array([a.suspension_stiffness for a in truck.axles] * 2)
    kt = truck.tyre_stiffness
    mu = np.array([a.unsprung_mass for a in truck.axles] * 2)
    ke = ks * kt / (ks + kt)
    s0 = -ke * mu * G / kt
    A = np.array([[-ke.sum(), (ke * x).sum()], [-(ke * x).sum(), (ke * x * x).sum()]])
    b = np.array([truck.body_mass * G - s0.sum(), -(s0 * x).sum()])
    z, theta = np.linalg.solve(A, b)
    S = -ke * (z - x * theta) + s0
    return S + mu * G


def test_3c_static_loads_from_the_springs_not_the_lever_rule():
    """Three axles are statically indeterminate: the springs share the load.

    Checked against an independent hand derivation (round-off, rtol 1e-10) and
    against equilibrium: Σ P = W and Σ P x = G Σ m_u x_u (the sprung mass is at
    the CM), Σ P y = 0. The lever rule (sprung weight to the front axle and the
    tandem centre, the tandem split equally) gives other loads: the two tandem
    axles carry different loads with springs.
    """
    truck = library.get("3C")
    P = truck.static_wheel_loads()
    np.testing.assert_allclose(P, _static_loads_by_hand(truck), rtol=1e-10)
    mu = np.array([a.unsprung_mass for a in truck.axles] * 2)
    assert P.sum() == pytest.approx(truck.weight, rel=1e-12)
    assert (P * truck.wheel_x).sum() == pytest.approx(G * (mu * truck.wheel_x).sum(), rel=1e-9)
    assert abs((P * truck.wheel_y).sum()) < 1e-9 * truck.weight

    w_sprung = truck.body_mass * G
    tandem = 0.5 * (-0.8 - 2.0)
    front_axle = w_sprung * (0.0 - tandem) / (4.0 - tandem)
    lever = np.array([front_axle / 2, (w_sprung - front_axle) / 4, (w_sprung - front_axle) / 4])
    lever = np.tile(lever, 2) + mu * G
    assert lever.sum() == pytest.approx(truck.weight, rel=1e-12)
    # Springs: front 29.27, tandem 42.94 / 42.37 kN per wheel; lever rule 29.33, 42.62, 42.62 kN.
    assert abs(P[1] - P[2]) > 0.5
    assert np.max(np.abs(P - lever)) > 0.25


def test_reduced_models_static_loads_carry_their_weight():
    """Static loads sum to the weight; the half car's share follows its lever (two supports)."""
    for vehicle in _models()[1:]:
        assert vehicle.static_wheel_loads().sum() == pytest.approx(vehicle.weight, rel=1e-12)
    half = _models()[3]
    P = half.static_wheel_loads()
    # Two supports are statically determinate: the lever rule holds for the sprung weight.
    front = half.body_mass * G * 3.0 / 5.0 + 0.4 * G
    assert P[0] == pytest.approx(front, rel=1e-12)


@pytest.mark.parametrize(("field", "value"), [
    ("unsprung_mass", 0.0), ("suspension_stiffness", -300.0), ("tyre_stiffness", 0.0),
    ("half_track", -1.0), ("suspension_damping", -1.0), ("tyre_damping", float("nan")),
])
def test_bad_axle_values_name_the_field(field, value):
    """Masses and stiffnesses must be > 0, dampings >= 0: the error names the field."""
    with pytest.raises(InputError, match=f"axle.{field}"):
        Axle(**{**AXLE, field: value})


@pytest.mark.parametrize("field", ["body_mass", "roll_inertia", "pitch_inertia", "cm_height"])
def test_bad_vehicle_values_name_the_field(field):
    """A zero or negative body property is an InputError naming vehicle.<field>."""
    good = dict(name="v", body_mass=10.0, roll_inertia=5.0, pitch_inertia=20.0, cm_height=1.5,
                axles=(Axle(**AXLE),))
    with pytest.raises(InputError, match=f"vehicle.{field}"):
        Vehicle(**{**good, field: 0.0})


def test_axles_must_run_front_to_back():
    """Axle order defines wheel order, so it must be front to back."""
    with pytest.raises(InputError, match=r"vehicle.axles\[1\].position"):
        Vehicle(name="v", body_mass=10.0, roll_inertia=5.0, pitch_inertia=20.0, cm_height=1.5,
                axles=(Axle(**AXLE), Axle(**{**AXLE, "position": 2.0})))


def test_bad_reduced_model_values_name_the_field():
    """Zero stiffness or mass of a reduced model names the field; a half car needs front > rear."""
    with pytest.raises(InputError, match=r"vehicle\.stiffness"):
        SprungMass(mass=1.0, stiffness=0.0, damping=0.0)
    with pytest.raises(InputError, match=r"vehicle\.mass"):
        SprungMass(mass=-1.0, stiffness=10.0, damping=0.0)
    with pytest.raises(InputError, match=r"vehicle\.tyre_stiffness"):
        QuarterCar(sprung_mass=1.0, unsprung_mass=0.1, suspension_stiffness=10.0,
                   suspension_damping=0.0, tyre_stiffness=0.0, tyre_damping=0.0)
    half = _models()[3]
    with pytest.raises(InputError, match=r"vehicle\.rear_position"):
        HalfCar(**{**half.__dict__, "rear_position": 2.5})


def test_unknown_library_vehicle_lists_the_known_ones():
    """library.get names the vehicle asked for and lists the built-in ones."""
    with pytest.raises(InputError, match=r"'NOPE'.*3C"):
        library.get("NOPE")
    assert library.get("3c").name == "3C" and "3C" in library.names()
