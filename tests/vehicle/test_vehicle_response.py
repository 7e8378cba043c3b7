"""Verification of the rigid-deck response against closed-form solutions."""

import numpy as np
import pytest

from bridgedyn.errors import InputError
from bridgedyn.units import G
from bridgedyn.vehicle import QuarterCar, SprungMass, library, rigid_deck_response

QUARTER = dict(sprung_mass=4.5, unsprung_mass=0.5, suspension_stiffness=600.0,
               suspension_damping=20.0, tyre_stiffness=2000.0, tyre_damping=1.0)


def test_smooth_road_gives_the_static_wheel_loads():
    """On a smooth road nothing moves: contact forces = static loads, sum = weight (rtol 1e-10)."""
    truck = library.get("3C")
    res = rigid_deck_response(truck, np.zeros((6, 200)), 0.005)
    P = truck.static_wheel_loads()
    np.testing.assert_allclose(res.contact_forces, np.repeat(P[:, None], 200, axis=1),
                               rtol=1e-10)
    np.testing.assert_allclose(res.contact_forces.sum(axis=0), truck.weight, rtol=1e-10)
    assert res.warnings == () and not res.lift_off.any
    assert res.t.shape == (200,) and res.u.shape == (9, 200)


def test_uniformly_raised_road_is_static_too():
    """Start in equilibrium on the road as it is at t = 0: a constant 0.1 m road moves nothing."""
    car = QuarterCar(**QUARTER)
    res = rigid_deck_response(car, np.full((1, 50), 0.1), 0.01)
    np.testing.assert_allclose(res.u, 0.1, rtol=1e-12)
    np.testing.assert_allclose(res.contact_forces, car.weight, rtol=1e-10)


def _quarter_car_transfer(omega: float) -> tuple[complex, complex, complex]:
    """Steady state of the quarter car under r = Re(e^{iωt}), derived by hand.

    With S = k_s + iωc_s, T = k_t + iωc_t, a = S − ω² m_s, b = S + T − ω² m_u,
    the equations a Z_s − S Z_u = 0 and −S Z_s + b Z_u = T give
    Z_u = a T / (a b − S²), Z_s = S T / (a b − S²), and the dynamic contact
    force T (1 − Z_u).
    """
    q = QUARTER
    S = q["suspension_stiffness"] + 1j * omega * q["suspension_damping"]
    T = q["tyre_stiffness"] + 1j * omega * q["tyre_damping"]
    a = S - omega**2 * q["sprung_mass"]
    b = S + T - omega**2 * q["unsprung_mass"]
    det = a * b - S * S
    zu = a * T / det
    return S * T / det, zu, T * (1.0 - zu)


def _complex_amplitude(t, y, omega):
    """Least-squares fit y ≈ Re(Z e^{iωt}) = Re Z cos ωt − Im Z sin ωt."""
    A = np.column_stack([np.cos(omega * t), -np.sin(omega * t)])
    re, im = np.linalg.lstsq(A, y, rcond=None)[0]
    return re + 1j * im


@pytest.mark.parametrize("freq_hz", [1.5, 9.0])
def test_quarter_car_sine_road_matches_closed_form_steady_state(freq_hz):
    """Quarter car on r = A cos ωt: sprung, unsprung and contact-force amplitude and phase.

    Reference: the 2x2 complex frequency response solved by hand
    (_quarter_car_transfer), independent of the code's matrices. The complex
    amplitude is compared, |Z_sim − Z| <= 0.5 % |Z|, which bounds the amplitude
    error by 0.5 % and the phase error by 0.005 rad (issue 2). The transients
    (damping ratios ~0.2 and ~0.3) have decayed by e^-20 after 10 s; Newmark's
    error at dt = 1 ms is ~(ω dt)²/12 < 3e-4.
    """
    car = QuarterCar(**QUARTER)
    amplitude, omega, dt = 0.01, 2 * np.pi * freq_hz, 1.0e-3
    t = np.arange(int(14.0 / dt) + 1) * dt
    road = amplitude * np.cos(omega * t)[None, :]
    rate = -amplitude * omega * np.sin(omega * t)[None, :]
    res = rigid_deck_response(car, road, dt, road_rate=rate)
    tail = t > 10.0
    zs, zu, fc = (amplitude * z for z in _quarter_car_transfer(omega))
    simulated = (res.u[0], res.u[1], res.contact_forces[0] - res.static_wheel_loads[0])
    for z_exact, y in zip((zs, zu, fc), simulated, strict=True):
        z_sim = _complex_amplitude(t[tail], y[tail], omega)
        assert abs(z_sim - z_exact) <= 0.005 * abs(z_exact)


def test_sprung_mass_ramp_road_matches_closed_form():
    """1-DOF sprung mass over a ramp that rises by h in t_r, then stays level.

    The base-excited oscillator m x'' + c(x' − r') + k(x − r) = 0 under the
    ramp r = s t, at rest at t = 0, has x = s t − (s/ω_d) e^{−ζωt} sin ω_d t
    (the particular solution s t is exact because k s t + c s balances it);
    the ramp-then-level road is that response minus the same one delayed by
    t_r (superposition). Tolerance 0.1 % of h on x and 0.1 % of k h on the
    contact force: Newmark at ω dt = 0.01 is accurate to ~1e-5, and the road
    rate from np.gradient is off only at the kink (skipped for the force).
    """
    m, k, c = 2.0, 200.0, 4.0
    car = SprungMass(mass=m, stiffness=k, damping=c)
    omega = np.sqrt(k / m)
    zeta = c / (2 * np.sqrt(k * m))
    wd = omega * np.sqrt(1 - zeta**2)
    s, t_r, dt = 0.05, 0.5, 1.0e-3
    t = np.arange(3001) * dt
    h = s * t_r

    def ramp(tt):
        tt = np.clip(tt, 0.0, None)
        return s * tt - s / wd * np.exp(-zeta * omega * tt) * np.sin(wd * tt)

    def ramp_rate(tt):
        tt = np.clip(tt, 0.0, None)
        e = np.exp(-zeta * omega * tt)
        return s - s / wd * e * (wd * np.cos(wd * tt) - zeta * omega * np.sin(wd * tt))

    x = ramp(t) - ramp(t - t_r)
    xdot = ramp_rate(t) - np.where(t > t_r, ramp_rate(t - t_r), 0.0)
    road = np.minimum(s * t, h)
    res = rigid_deck_response(car, road, dt)
    np.testing.assert_allclose(res.u[0], x, atol=1e-3 * h)
    rdot = np.where(t < t_r, s, 0.0)
    force = m * G + k * (road - x) + c * (rdot - xdot)
    away = np.abs(t - t_r) > 1.5 * dt
    np.testing.assert_allclose(res.contact_forces[0, away], force[away], atol=1e-3 * k * h)


def test_lift_off_is_reported_not_hidden():
    """An undamped sprung mass dropping off a 0.2 m step would leave the road.

    Closed form after the drop at t0: F = m G − k h cos ω(t − t0), negative
    while cos ω(t − t0) > m G / (k h). The count of negative samples is checked
    against that to within 3 samples per crossing (sampling, Newmark's period
    error); the first time is the first sample after the drop; forces are not
    clipped (the minimum is m G − k h within 1 %).
    """
    m, k, h, dt, speed = 1.0, 100.0, 0.2, 1.0e-3, 10.0
    car = SprungMass(mass=m, stiffness=k, damping=0.0)
    t = np.arange(1001) * dt
    t0 = 0.1005
    road = np.where(t > t0, -h, 0.0)
    positions = speed * t
    res = rigid_deck_response(car, road, dt, wheel_positions=positions[None, :])
    omega = np.sqrt(k / m)
    expected = np.sum((t > t0) & (np.cos(omega * (t - t0)) > m * G / (k * h)))
    lift = res.lift_off
    assert lift.any
    assert abs(int(lift.count[0]) - int(expected)) <= 9
    assert lift.first_time[0] == pytest.approx(0.101, abs=1e-12)
    assert lift.first_position[0] == pytest.approx(speed * 0.101, abs=1e-9)
    assert res.contact_forces.min() == pytest.approx(m * G - k * h, rel=0.01)
    assert len(res.warnings) == 1
    assert res.warnings[0].startswith(f"wheel 1 would leave the road at {lift.count[0]} time")
    assert "x = 1.01 m" in res.warnings[0] and "not valid" in res.warnings[0]


def test_lift_off_of_one_3c_wheel_names_that_wheel():
    """A 0.15 m bump under the left front wheel only lifts wheel 1, and says so."""
    truck = library.get("3C")
    dt = 1.0e-3
    t = np.arange(1500) * dt
    road = np.zeros((6, t.size))
    road[0] = np.where((t > 0.25) & (t < 0.27), 0.15, 0.0)
    res = rigid_deck_response(truck, road, dt)
    assert res.lift_off.count[0] > 0 and np.all(res.lift_off.count[1:] == 0)
    assert np.isnan(res.lift_off.first_position[0])  # no positions given
    assert res.warnings[0].startswith("wheel 1 ")


def test_bad_road_shape_is_an_input_error():
    """The road needs one row per wheel and at least two time points."""
    truck = library.get("3C")
    with pytest.raises(InputError, match="road"):
        rigid_deck_response(truck, np.zeros((5, 100)), 0.01)
    with pytest.raises(InputError, match="dt"):
        rigid_deck_response(truck, np.zeros((6, 100)), 0.0)
    with pytest.raises(InputError, match="wheel_positions"):
        rigid_deck_response(truck, np.zeros((6, 100)), 0.01, wheel_positions=np.zeros(100))


def test_contact_forces_with_the_static_loads_given_are_the_same():
    """contact_forces with the static wheel loads passed in (a run solves them once) is
    contact_forces solving them itself, and its in-place sums the NumPy expression of the
    module docstring, bit for bit; at rest on a flat road they are the static loads, which
    sum to the weight (1e-12)."""
    from bridgedyn.vehicle import contact_forces, library

    v = library.get("3C")
    rng = np.random.default_rng(2)
    n_w, n_t = v.n_wheels, 50
    u, vel = rng.standard_normal((v.n_dof, n_t)) * 1e-3, rng.standard_normal((v.n_dof, n_t))
    road, rate = rng.standard_normal((n_w, n_t)) * 1e-3, rng.standard_normal((n_w, n_t))
    static = v.static_wheel_loads()
    assert np.array_equal(contact_forces(v, u, vel, road, rate, static),
                          contact_forces(v, u, vel, road, rate))
    # The in-place sums are the NumPy expression P + (k (r − u_w) + c (ṙ − u̇_w)), bit for bit
    # (and a non-contiguous input gives the same).
    k, c, w = v.tyre_stiffness[:, None], v.tyre_damping[:, None], v.wheel_dof
    ref = static[:, None] + (k * (road - u[w]) + c * (rate - vel[w]))
    assert np.array_equal(contact_forces(v, u, vel, road, rate), ref)
    assert np.array_equal(contact_forces(v, np.asfortranarray(u), vel, np.asfortranarray(road),
                                         rate), ref)
    z = np.zeros((n_w, n_t))
    rest = contact_forces(v, np.zeros((v.n_dof, n_t)), np.zeros((v.n_dof, n_t)), z, z, static)
    assert abs(rest[:, 0].sum() - v.weight) < 1e-12 * v.weight
