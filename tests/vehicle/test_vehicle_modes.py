"""Natural frequencies and mode labels of the vehicle models."""

from dataclasses import replace

import numpy as np
import pytest

from bridgedyn.vehicle import HalfCar, QuarterCar, library, vehicle_modes

#: Schmidt & Mazzilli (2017), Table 3, vehicle column [Hz].
TABLE3_HZ = [1.68, 2.15, 2.23, 10.06, 10.14, 10.40]


def test_table3_vehicle_frequencies():
    """Schmidt & Mazzilli (2017), Table 3: 1.68, 2.15, 2.23, 10.06, 10.14, 10.40 Hz.

    Reading of Table 1 (see bridgedyn.vehicle.library): values per wheel,
    axles at +d1, −d2, −d3, half track d4. Measured: 1.6734, 2.1513, 2.2384,
    10.0608, 10.1452, 10.4044 Hz. Roll and two axle modes agree within the
    table's rounding (0.005 Hz); body bounce (−0.0066 Hz), body pitch
    (+0.0084 Hz) and front-axle hop (+0.0052 Hz) are off by up to 0.4 %, slightly
    more than rounding. No other reading of Table 1 comes closer (per-axle
    values, other axle signs, swapped front/rear data, full track, CM of the
    whole vehicle, damped eigenvalues: all tried, all worse or no better), so
    the remaining gap is taken to be in the paper's (ADINA) model, which is not
    published in more detail. Tolerance: one unit of the table's last digit,
    0.01 Hz.
    """
    f = vehicle_modes(library.get("3C")).frequencies_hz
    np.testing.assert_allclose(f[:6], TABLE3_HZ, atol=0.01)
    # Roll and the front tramp / rear tramp agree within the table's rounding.
    np.testing.assert_allclose(f[[1, 3, 5]], np.array(TABLE3_HZ)[[1, 3, 5]], atol=0.005)


def test_table1_per_axle_reading_does_not_reproduce_table3():
    """Reading Table 1's masses and springs as per axle (halved per wheel) misses Table 3.

    The hop modes keep sqrt(k/m), but the body then rests on half the stiffness
    and its modes drop by 1 − 1/sqrt(2) ≈ 29 % (bounce 1.19 Hz instead of 1.68,
    far beyond rounding): the per-wheel reading is the one the paper used.
    """
    truck = library.get("3C")
    per_axle = replace(truck, axles=tuple(
        replace(a, unsprung_mass=a.unsprung_mass / 2,
                suspension_stiffness=a.suspension_stiffness / 2,
                tyre_stiffness=a.tyre_stiffness / 2) for a in truck.axles))
    f = vehicle_modes(per_axle).frequencies_hz
    assert np.all(np.abs(f[:3] - TABLE3_HZ[:3]) > 0.4)


def test_3c_mode_labels_are_those_of_table3():
    """Table 3's car modes: bounce, roll, pitch of the suspended mass, then roll (tramp),
    pitch (hop) of the front non-suspended masses and roll (tramp) of the rear ones."""
    modes = vehicle_modes(library.get("3C"))
    assert modes.labels[:3] == ("body bounce", "body roll", "body pitch")
    assert modes.labels[3] == "axle tramp (axle 1)"
    assert modes.labels[4] == "axle hop (axle 1)"
    assert modes.labels[5].startswith("axle tramp (axles 2, 3")
    assert all(lab.startswith("axle") for lab in modes.labels[3:])
    assert np.all(np.diff(modes.frequencies_hz) > 0)
    M = library.get("3C").matrices()[0]
    np.testing.assert_allclose(modes.shapes.T @ M @ modes.shapes, np.eye(9), atol=1e-12)


def test_quarter_car_frequencies_match_the_characteristic_equation():
    """Undamped quarter car: m_s m_u ω⁴ − (m_s (k_s + k_t) + m_u k_s) ω² + k_s k_t = 0
    (e.g. Gillespie, Fundamentals of Vehicle Dynamics, ch. 5); round-off tolerance."""
    ms, mu, ks, kt = 4.5, 0.5, 600.0, 2000.0
    car = QuarterCar(sprung_mass=ms, unsprung_mass=mu, suspension_stiffness=ks,
                     suspension_damping=20.0, tyre_stiffness=kt, tyre_damping=1.0)
    w2 = np.sort(np.roots([ms * mu, -(ms * (ks + kt) + mu * ks), ks * kt]))
    modes = vehicle_modes(car)
    np.testing.assert_allclose(modes.frequencies_hz, np.sqrt(w2) / (2 * np.pi), rtol=1e-12)
    assert modes.labels == ("body bounce", "axle hop (axle 1)")


def test_half_car_labels():
    """A half car has body bounce and pitch and one hop mode per axle."""
    car = HalfCar(body_mass=10.0, pitch_inertia=30.0, front_position=2.0, rear_position=-3.0,
                  front_unsprung_mass=0.4, rear_unsprung_mass=0.6,
                  front_suspension_stiffness=400.0, rear_suspension_stiffness=500.0,
                  front_suspension_damping=4.0, rear_suspension_damping=6.0,
                  front_tyre_stiffness=1500.0, rear_tyre_stiffness=2500.0,
                  front_tyre_damping=1.0, rear_tyre_damping=2.0)
    labels = vehicle_modes(car).labels
    assert sorted(labels[:2]) == ["body bounce", "body pitch"]
    assert sorted(labels[2:]) == ["axle hop (axle 1)", "axle hop (axle 2)"]


@pytest.mark.parametrize("name", library.names())
def test_library_vehicles_cite_a_source(name):
    """Every built-in vehicle names where its data come from."""
    assert len(library.get(name).source) > 20
