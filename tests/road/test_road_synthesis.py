"""Profile synthesis (paper eqs. 2-3): spectrum, variance, coherence, seeds, interpolation."""

import numpy as np
import pytest
import scipy.signal as sig
from scipy.stats import binom, chi2, norm

from bridgedyn.errors import InputError
from bridgedyn.road import (
    ISO8608PSD,
    Coherence,
    HondaPSD,
    RoadProfile,
    TablePSD,
    estimate_psd,
    frequency_grid,
    synthesize,
)

DX, NPERSEG, LENGTH, N_TERMS = 0.05, 4096, 4000.0, 8000  # 1/Δn = 4040 m > LENGTH: no repeat
CONFIDENCE = 0.99


def welch_edof(nperseg: int, n_samples: int) -> float:
    """Equivalent degrees of freedom of a Hann, 50 %-overlap Welch estimate (Welch 1967):
    ν = 2K / (1 + 2 Σ_j (1 - j/K) ρ_j), ρ_j the squared normalised window overlap."""
    w = sig.get_window("hann", nperseg)
    step = nperseg // 2
    k = (n_samples - nperseg) // step + 1
    rho = [(np.dot(w[j * step:], w[: nperseg - j * step]) / np.dot(w, w)) ** 2
           for j in range(1, min(k, 3))]
    return 2 * k / (1 + 2 * sum((1 - (j + 1) / k) * r for j, r in enumerate(rho)))


def allowed_outside(n_bins: int, p: float) -> int:
    """Bins allowed outside a per-bin band of level 1 - p: the binomial 99.9 % quantile."""
    return int(binom.ppf(0.999, n_bins, p))


def bins_in_band(n: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Bins inside the band, three bins (the Hann main lobe and a margin) off each edge."""
    df = n[1] - n[0]
    return (n > lo + 3 * df) & (n < hi - 3 * df)


PSDS = {
    "honda-cycles": HondaPSD(1.5e-6, 1.85, "two-sided-cycles"),
    "honda-radians": HondaPSD(1.5e-6, 2.03, "two-sided-radians"),
    "iso8608-C": ISO8608PSD(road_class="C"),
    "table": TablePSD([0.01, 0.1, 0.5, 3.0], [3e-4, 1e-5, 1e-6, 2e-8]),
}


@pytest.mark.parametrize("name", list(PSDS))
def test_welch_estimate_within_chi_square_band(name):
    """For each PSD model the Welch estimate of a 4 km profile lies in its chi-square band.

    Reference: the estimate ν Ĝ/G is χ²_ν (Bendat & Piersol, Random Data, §8.5) with ν the
    equivalent degrees of freedom of the Hann 50 %-overlap average; a 99 % band per bin,
    and at most the binomial 99.9 % quantile of bins outside it. Band 0.5-50 m.
    """
    psd = PSDS[name]
    prof = synthesize(psd, length=LENGTH, dx=DX, n_terms=N_TERMS, rng=11)
    n, g = estimate_psd(prof, 0, nperseg=NPERSEG, detrend=False)
    nu = welch_edof(NPERSEG, prof.x.size)
    lo, hi = chi2.ppf([(1 - CONFIDENCE) / 2, (1 + CONFIDENCE) / 2], nu) / nu
    m = bins_in_band(n, 0.02, 2.0)
    ratio = g[m] / psd.one_sided(n[m])
    outside = np.count_nonzero((ratio < lo) | (ratio > hi))
    assert outside <= allowed_outside(m.sum(), 1 - CONFIDENCE), (outside, m.sum(), lo, hi)
    # and no systematic bias: the mean ratio within 3 standard errors of 1
    assert abs(ratio.mean() - 1) < 3 * np.sqrt(2 / nu) / np.sqrt(m.sum() / 2)


def test_variance_of_cosine_sum_equals_integral_of_psd():
    """Deterministic check of eq. 3 with the one-sided amplitude a_k = sqrt(2 G Δn).

    Over L = 1/Δn (an integer number of samples) the difference-frequency terms of the
    mean square vanish exactly, so mean(z²) = Σ a_k²/2 + T, where T (sum-frequency terms)
    has zero mean over the random phases and standard deviation
    sqrt(Σ_{j<=k} c_jk² |D_jk|² / 2), D the discrete mean of exp(i2π(n_j+n_k)x): assert
    within 4 of those. Then Σ a_k²/2 is the midpoint rule of ∫ G dn, whose error for the
    convex power law lies in [0, Δn²/24 (G'(n_max) - G'(n_min))] (Davis & Rabinowitz).
    """
    psd = ISO8608PSD(gd0=1e-4, waviness=2.0)
    n_terms = 1980  # Δn = 1.98/1980 = 1e-3 cycle/m, 1/Δn = 1000 m = 20000 samples
    n_k, dn = frequency_grid(0.5, 50.0, n_terms)
    prof = synthesize(psd, length=1000.0 - DX, dx=DX, n_terms=n_terms, rng=5)
    z = prof.elevation[0]
    assert z.size == 20000
    a = np.sqrt(2 * psd.one_sided(n_k) * dn)
    f = n_k[:, None] + n_k[None, :]
    d = np.abs(np.sin(np.pi * f * DX * z.size) / (z.size * np.sin(np.pi * f * DX)))
    c = np.triu(np.outer(a, a)) - np.diag(a**2 / 2)
    sd_t = np.sqrt(np.sum(c**2 * d**2) / 2)
    assert abs(np.mean(z**2) - np.sum(a**2) / 2) < 4 * sd_t
    exact = 1e-4 * 0.01 * (1 / 0.02 - 1 / 2.0)
    g_prime = lambda n: -2 * 1e-4 * 0.01 * n**-3.0  # noqa: E731
    midpoint_error = dn**2 / 24 * (g_prime(2.0) - g_prime(0.02))
    assert 0 <= exact - np.sum(a**2) / 2 <= midpoint_error


def test_synthesis_matches_direct_cosine_sum():
    """The blocked matrix-product evaluation equals Σ a_k cos(2π n_k x + φ_k) computed
    directly with the same phases (round-off, 1e-10 of the rms)."""
    psd = HondaPSD(1e-6, 2.03)
    prof = synthesize(psd, length=123.4, x_start=-17.3, dx=0.05, n_terms=300, rng=3)
    n_k, dn = frequency_grid(0.5, 50.0, 300)
    phase = np.random.default_rng(3).uniform(0, 2 * np.pi, 300)
    a = np.sqrt(2 * psd.one_sided(n_k) * dn)
    direct = (a * np.cos(2 * np.pi * np.outer(prof.x, n_k) + phase)).sum(axis=1)
    np.testing.assert_allclose(prof.elevation[0], direct, atol=1e-10 * direct.std())
    np.testing.assert_array_equal(prof.elevation[0], prof.elevation[1])


def test_coherent_tracks_match_isotropic_coherence():
    """Estimated magnitude-squared coherence of the two tracks against ρ² of the isotropic
    model (Kamash & Robson 1978) for B = 2.2 m (the 3C truck's track, 2 d4).

    Band per bin (Bendat & Piersol, Random Data, eqs. 9.73-9.74): bias (1-γ²)²/n_d and
    standard deviation sqrt(2)|γ|(1-γ²)/sqrt(n_d), n_d = ν/2 averages; 99 % normal band on
    the bins where 0.05 < γ² < 0.95, binomial 99.9 % allowance for bins outside.
    """
    coh = Coherence(track_spacing=2.2)
    psd = ISO8608PSD(road_class="C")
    prof = synthesize(psd, length=LENGTH, dx=DX, n_terms=N_TERMS, rng=2, tracks=coh)
    n, c_hat = sig.coherence(prof.elevation[0], prof.elevation[1], fs=1 / DX, nperseg=NPERSEG,
                             detrend=False)
    g2 = coh.coherency(n, 2.0) ** 2
    n_d = welch_edof(NPERSEG, prof.x.size) / 2
    m = (g2 > 0.05) & (g2 < 0.95) & bins_in_band(n, 0.02, 2.0)
    assert m.sum() > 20
    expect = g2[m] + (1 - g2[m]) ** 2 / n_d
    sd = np.sqrt(2 * g2[m]) * (1 - g2[m]) / np.sqrt(n_d)
    z = norm.ppf((1 + CONFIDENCE) / 2)
    outside = np.count_nonzero(np.abs(c_hat[m] - expect) > z * sd)
    assert outside <= allowed_outside(m.sum(), 1 - CONFIDENCE), (outside, m.sum())
    # the isotropic limit: long waves fully coherent, short waves not
    assert coh.coherency(np.array([1e-4]), 2.0)[0] == pytest.approx(1.0, abs=1e-4)
    assert coh.coherency(np.array([2.0]), 2.0)[0] < 1e-8


def test_isotropic_coherence_closed_form_for_waviness_two():
    """For w = 2 the general formula reduces to ρ = z K1(z), z = 2πnB (Dodds & Robson 1973)."""
    from scipy.special import k1

    n = np.geomspace(0.01, 1.0, 25)
    z = 2 * np.pi * n * 1.8
    np.testing.assert_allclose(Coherence(1.8).coherency(n, 2.0), z * k1(z), rtol=1e-12)


def test_same_seed_same_profile_different_seed_different():
    psd = ISO8608PSD(road_class="B")
    p1 = synthesize(psd, length=200, rng=42, tracks=Coherence(2.0))
    p2 = synthesize(psd, length=200, rng=np.random.default_rng(42), tracks=Coherence(2.0))
    p3 = synthesize(psd, length=200, rng=43, tracks=Coherence(2.0))
    np.testing.assert_array_equal(p1.elevation, p2.elevation)
    assert np.max(np.abs(p1.elevation - p3.elevation)) > 0.1 * p1.elevation.std()
    # the left track does not depend on how the right one is made
    p4 = synthesize(psd, length=200, rng=42)
    np.testing.assert_array_equal(p1.elevation[0], p4.elevation[0])


def test_jitter_keeps_the_variance():
    """Jittered frequencies: the mean square of a long profile stays Σ a²/2 = ∫ G dn within
    the random cross-term scatter (a 4 km profile; 3 % is several of its standard deviations)."""
    psd = ISO8608PSD(road_class="A")
    prof = synthesize(psd, length=4000, n_terms=8000, rng=9, jitter=True)
    exact = 16e-6 * 0.01 * (1 / 0.02 - 1 / 2.0)
    assert np.mean(prof.elevation[0] ** 2) == pytest.approx(exact, rel=0.03)


def test_elevation_and_slope_interpolation():
    """Linear interpolation is exact on a linear profile; the slope of a sine is second-order
    accurate: error ≈ k³ dx²/6 · A (central difference), checked with 1.2x margin."""
    x = np.linspace(0.0, 10.0, 201)
    prof = RoadProfile(x, np.vstack([0.01 * x, np.sin(2 * np.pi * x / 5.0)]))
    assert prof.n_tracks == 2
    assert prof.length == pytest.approx(10.0)
    q = np.array([0.0, 0.123, 5.5, 10.0])
    np.testing.assert_allclose(prof.elevation_at(q, 0), 0.01 * q, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(prof.slope_at(q, 0), 0.01, rtol=1e-10)
    k, dx = 2 * np.pi / 5.0, 0.05
    xs = x[10:-10]
    err = np.abs(prof.slope_at(xs, 1) - k * np.cos(k * xs)).max()
    assert err < 1.2 * k**3 * dx**2 / 6
    assert prof.elevation_at(np.array([-1.0, 11.0]), 0, outside=0.0).tolist() == [0.0, 0.0]
    with pytest.raises(InputError, match="covers only"):
        prof.elevation_at(10.5, 0)
    with pytest.raises(InputError) as err_track:
        prof.elevation_at(1.0, 2)
    assert err_track.value.field == "track"


@pytest.mark.parametrize(("kwargs", "field"), [
    ({"length": -5.0}, "length"),
    ({"wavelength_min": 60.0}, "wavelength_min"),
    ({"dx": 0.3}, "dx"),
    ({"n_terms": 0}, "n_terms"),
    ({"rng": None}, "rng"),
    ({"rng": -1}, "rng"),
    ({"tracks": "coherent"}, "tracks"),
])
def test_bad_synthesis_input_names_the_field(kwargs, field):
    args = {"length": 100.0, "rng": 1} | kwargs
    with pytest.raises(InputError) as err:
        synthesize(HondaPSD(1e-6, 2.0), **args)
    assert err.value.field == field
