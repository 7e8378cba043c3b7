"""The sum of cosines by the chirp-z transform (road/chirp.py) and the one-draw IRI calibration."""

import numpy as np
import pytest

from bridgedyn.road import HondaPSD, calibrate_to_iri, iri_of_profile, synthesize
from bridgedyn.road.chirp import cycles, uniform_sum
from bridgedyn.road.iri import calibrated_profile
from bridgedyn.road.profile import _sum_of_cosines, frequency_grid

EXTENDED = np.finfo(np.longdouble).eps < 1e-18


def _terms(n_terms: int, seed: int = 3):
    n_k, dn = frequency_grid(0.5, 50.0, n_terms)
    rng = np.random.default_rng(seed)
    coef = rng.standard_normal((2, n_terms)) * np.exp(1j * rng.uniform(0, 2 * np.pi,
                                                                       (2, n_terms)))
    return n_k, dn, coef / (1.0 + 10.0 * n_k)


def _long_double_sum(coef, n_k0, dn, x0, dx, j):
    """Σ_k Re c_k e^{i2π n_k x_j} with the phases in extended precision (64-bit mantissa)
    reduced modulo one cycle before the cosine: the reference, ~1e-18 per term."""
    ld = np.longdouble
    x = ld(x0) + ld(dx) * j.astype(ld)
    f = ld(n_k0) + ld(dn) * np.arange(coef.size).astype(ld)
    cyc = np.outer(x, f)
    ang = 2 * ld(np.pi) * (cyc - np.round(cyc))
    return (np.cos(ang) * coef.real.astype(ld) - np.sin(ang) * coef.imag.astype(ld)).sum(axis=1)


@pytest.mark.skipif(not EXTENDED, reason="needs an extended-precision long double")
@pytest.mark.parametrize(("n_terms", "n_x"), [(2000, 14000), (2000, 1001), (7, 3)])
def test_uniform_sum_against_extended_precision_sum(n_terms, n_x):
    """Reference: the same sum term by term in long double at 60 stations. The chirp-z sum
    agrees to 1e-14 of the largest value (measured 4e-16 on the paper's road: 2000 terms,
    14 000 stations from -312 m); the blocked complex products it replaces: 6e-14."""
    n_k, dn, coef = _terms(n_terms)
    x0, dx = -312.37, 0.05
    y = uniform_sum(coef, n_k[0], dn, x0, dx, n_x)
    j = np.unique(np.linspace(0, n_x - 1, 60).astype(int))
    scale = np.abs(y).max()
    for t in range(2):
        ref = _long_double_sum(coef[t], n_k[0], dn, x0, dx, j)
        assert float(np.abs(y[t, j] - ref).max()) <= 1e-14 * scale


def test_uniform_sum_equals_blocked_products():
    """The two evaluations of the synthesis sum agree to 1e-12 of the largest value (the
    blocked products' own round-off is ~1e-13 here)."""
    n_k, dn, coef = _terms(1500, seed=5)
    ref = _sum_of_cosines(coef, n_k, -80.0, 0.05, 9000)
    y = uniform_sum(coef, n_k[0], dn, -80.0, 0.05, 9000)
    assert np.abs(y - ref).max() <= 1e-12 * np.abs(ref).max()


def test_cycles_of_large_products():
    """Fractional cycles of m·a·b exact to 1e-15 where the plain double product has lost
    ~1e-9 cycles: m·a·b with a = b = 1 + 2⁻³⁰ and m = 2⁴⁰ is 2⁴⁰ + 2¹¹ + 2⁻²⁰ exactly,
    whose fractional part is 2⁻²⁰."""
    a = 1.0 + 2.0 ** -30
    m = np.array([2.0 ** 40, 3.0])
    out = cycles(m, a, a)
    assert out[0] == pytest.approx(2.0 ** -20, abs=1e-15)
    # 3 a² = 3 + 6·2⁻³⁰ + 3·2⁻⁶⁰
    assert out[1] == pytest.approx(6 * 2.0 ** -30 + 3 * 2.0 ** -60, abs=1e-16)


def test_calibrated_profile_is_the_synthesis_of_the_scaled_psd():
    """One draw scaled by sqrt(f) equals synthesising psd.scaled(f) with the same random
    numbers (linearity of eq. 2 in the amplitudes): to 1e-12 of the largest elevation, the
    same source line, the target IRI (paper section 2.3: 4.10 m/km) to 1e-12."""
    psd = HondaPSD(1.5e-6, 1.85, "two-sided-radians")
    scaled, prof, achieved = calibrated_profile(psd, 4.10, length=700.0, x_start=-120.0,
                                                rng=11)
    again = synthesize(scaled, length=700.0, x_start=-120.0, rng=11)
    assert np.abs(prof.elevation - again.elevation).max() <= 1e-12 * np.abs(again.elevation).max()
    assert prof.source == again.source
    # The IRI reported is the profile's own (Golden Car on the returned profile), the target.
    assert achieved == pytest.approx(iri_of_profile(prof), rel=1e-12)
    assert iri_of_profile(again) == pytest.approx(4.10, rel=1e-12)
    # calibrate_to_iri: the same scaled PSD, a Generator left where it was.
    gen = np.random.default_rng(11)
    state = gen.bit_generator.state
    scaled2, achieved2 = calibrate_to_iri(psd, 4.10, length=700.0, x_start=-120.0, rng=gen)
    assert gen.bit_generator.state == state
    assert scaled2 == scaled
    assert achieved2 == achieved


def test_blocks_of_stations_join_exactly(monkeypatch):
    """A long road is summed in blocks of stations (bounded memory); each block carries the
    exact phase of its offset, so the blocked sum equals the one-block sum to 1e-14 of the
    largest value (here 2000 terms, 9000 stations in blocks of 2000)."""
    import bridgedyn.road.chirp as chirp

    n_k, dn, coef = _terms(2000, seed=9)
    whole = uniform_sum(coef, n_k[0], dn, -250.0, 0.05, 9000)
    monkeypatch.setattr(chirp, "_BLOCK_BYTES", 16 * 6 * 2 * 4000)
    blocked = uniform_sum(coef, n_k[0], dn, -250.0, 0.05, 9000)
    assert np.abs(blocked - whole).max() <= 1e-14 * np.abs(whole).max()
