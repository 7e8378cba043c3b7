"""IRI by the Golden Car against closed-form and published references; calibration."""

import numpy as np
import pytest

from bridgedyn.errors import InputError
from bridgedyn.road import (
    ISO8608PSD,
    HondaPSD,
    calibrate_to_iri,
    expected_iri,
    golden_car_gain,
    iri,
    iri_of_profile,
    rectified_slope,
    sine_iri,
    synthesize,
)


@pytest.mark.parametrize(("wavelength", "dx"), [
    (0.53, 0.0125), (1.07, 0.05), (2.23, 0.05), (5.3, 0.05), (10.7, 0.05), (23.3, 0.05)])
def test_sine_profile_iri_matches_closed_form_response(wavelength, dx):
    """Steady-state IRI of A sin(2πx/λ) against the Golden Car's closed-form frequency
    response (derived in ``golden_car_gain``): 1000 (2/π) A g(1/λ).

    Averaged from 100 m on (the lead-in transient has decayed: the body mode's time constant
    is ~0.3 s, 7 m at 80 km/h) over whole wavelengths. Tolerance: the input slope is held
    constant over a step (ASTM E1926's exact discretisation), which scales the response by
    sinc(k dx/2) ≈ 1 - (π dx/λ)²/6, plus 1e-4 for the finite average; wavelengths are not
    commensurate with dx so the rectified samples spread over the period.
    """
    amp = 0.005
    x = np.arange(0.0, 1000.0 + dx / 2, dx)
    stations, rs = rectified_slope(x, amp * np.sin(2 * np.pi * x / wavelength))
    n_waves = int((stations[-1] - 100.0) // wavelength)
    m = (stations >= 100.0) & (stations < 100.0 + n_waves * wavelength)
    measured = 1000.0 * rs[m].mean()
    tol = (np.pi * dx / wavelength) ** 2 / 6 + 1e-4
    assert measured == pytest.approx(sine_iri(amp, wavelength), rel=tol)


def test_golden_car_gain_limits():
    """Long waves: the car follows the road, g → 0 like n³ (two integrations of k1 s²);
    at the 250 mm base wavelength the moving average removes the wave exactly (sinc zero)."""
    g = golden_car_gain(np.array([1e-4, 2e-4]))
    assert g[1] / g[0] == pytest.approx(8.0, rel=1e-3)
    assert golden_car_gain(np.array([4.0]))[0] < 1e-12


def test_iso8608_iri_coefficient_expected_value():
    """Múčka (2017), 'Simulated road profiles according to ISO 8608 in vibration analysis',
    J. Testing and Evaluation (as quoted in issue 2): IRI = 0.5431 sqrt(Gd(n0)/1e-6 m³) m/km
    for waviness 2 over 0.01-10 cycle/m. The expected IRI integral must agree to the 4 digits
    quoted (1e-4)."""
    for road_class in "ACE":
        psd = ISO8608PSD(road_class=road_class)
        ref = 0.5431 * np.sqrt(psd.gd_n0 / 1e-6)
        assert expected_iri(psd, 0.01, 10.0) == pytest.approx(ref, rel=1e-4)


def _gaussian_iri_scatter(psd, n_min, n_max, length):
    """Relative standard deviation of the IRI of a Gaussian profile of this length.

    u = rectified-slope signal, Gaussian with correlation r(τ); for jointly Gaussian
    variables E|u(0)u(τ)| = (2σ²/π)(sqrt(1-r²) + r arcsin r), so
    Var(mean|u|) = (2/L) ∫_0^L (1 - τ/L) Cov(|u(0)|, |u(τ)|) dτ. A sum of cosines with fixed
    amplitudes scatters less (its variance is not random), so this bound is conservative.
    """
    dn = 2.5e-4
    n = np.arange(1, int(n_max / dn) + 1) * dn
    s = np.where(n >= n_min, psd.one_sided(n) * golden_car_gain(n) ** 2, 0.0)
    r = np.fft.rfft(np.concatenate([s, np.zeros(3 * s.size)])).real  # τ step 1/(4 n_max)
    r = r / r[0]
    tau = np.arange(r.size) / (4 * s.size * dn)
    keep = tau < min(length, 300.0)
    r, tau = np.clip(r[keep], -1, 1), tau[keep]
    cov = (2 / np.pi) * (np.sqrt(1 - r**2) + r * np.arcsin(r) - 1)
    var = 2 / length * np.trapezoid(cov * (1 - tau / length), tau)
    return np.sqrt(var) / np.sqrt(2 / np.pi)


def test_iso8608_profiles_iri_matches_mucka_relation():
    """Generated ISO 8608 class C profiles (w = 2, 0.01-10 cycle/m, 2 km, 4 seeds) have a
    mean IRI of 0.5431 sqrt(Gd(n0)/1e-6) m/km (Múčka 2017), within 3 standard errors of the
    mean from the Gaussian scatter derived in _gaussian_iri_scatter (about 2.2 %)."""
    psd = ISO8608PSD(road_class="C")
    length, seeds = 2000.0, range(4)
    # jittered frequencies: 1/Δn = 1 km < 2 km, and the jitter removes the repetition
    values = [iri_of_profile(synthesize(psd, length=length, dx=0.025, n_terms=10000,
                                        wavelength_min=0.1, wavelength_max=100.0, rng=s,
                                        jitter=True))
              for s in seeds]
    ref = 0.5431 * np.sqrt(psd.gd_n0 / 1e-6)
    rel_sd = _gaussian_iri_scatter(psd, 0.01, 10.0, length)
    assert 0.005 < rel_sd < 0.03  # the derived scatter is of the expected size
    assert np.mean(values) == pytest.approx(ref, rel=3 * rel_sd / np.sqrt(len(seeds)))


@pytest.mark.parametrize("reading", ["two-sided-cycles", "two-sided-radians"])
def test_calibration_hits_target_iri(reading):
    """Paper section 2.3: IRI 4.10 m/km for alpha = 1.5e-6, beta = 1.85, 0.5-50 m. The IRI is
    proportional to sqrt(PSD scale), so the scaled PSD gives the target (issue 2 asks 2 %)
    to round-off with the same random numbers (asserted to 1e-9)."""
    psd = HondaPSD(1.5e-6, 1.85, reading)
    scaled, achieved = calibrate_to_iri(psd, 4.10, length=1000.0, rng=7)
    assert achieved == pytest.approx(4.10, rel=1e-9)
    again = iri_of_profile(synthesize(scaled, length=1000.0, rng=7))
    assert again == pytest.approx(4.10, rel=1e-9)
    assert again == pytest.approx(achieved, rel=1e-12)


def test_calibration_with_generator_does_not_advance_it():
    """With a Generator the calibration uses copies of its state: synthesising afterwards
    with the same generator gives the calibrated IRI (to round-off, asserted to 1e-9)."""
    gen = np.random.default_rng(123)
    state = gen.bit_generator.state
    scaled, _ = calibrate_to_iri(ISO8608PSD(road_class="B"), 3.0, length=500.0, rng=gen)
    assert gen.bit_generator.state == state
    assert iri_of_profile(synthesize(scaled, length=500.0, rng=gen)) == pytest.approx(3.0, rel=1e-9)


def test_iri_of_flat_and_inclined_roads_is_zero():
    """A constant grade is the model's equilibrium from the 11 m lead-in: IRI 0 (round-off)."""
    x = np.arange(0.0, 200.0, 0.05)
    assert iri(x, np.zeros_like(x)) == 0.0
    assert iri(x, 0.03 * x + 1.0) < 1e-10


@pytest.mark.parametrize(("x", "z", "field"), [
    (np.arange(0, 10, 0.05), np.zeros(200), "profile length"),
    (np.r_[0.0, 0.1, 0.3, 0.4, np.arange(0.5, 20, 0.1)], None, "x"),
    (np.arange(0, 20, 0.05), np.zeros(10), "z"),
])
def test_bad_iri_input_names_the_field(x, z, field):
    if z is None:
        z = np.zeros_like(x)
    with pytest.raises(InputError) as err:
        iri(x, z)
    assert err.value.field == field
