"""PSD models: conventions, conversions and bad input."""

import numpy as np
import pytest
from scipy.integrate import quad

from bridgedyn.errors import InputError
from bridgedyn.road import ISO8608PSD, ISO_CLASSES, HondaPSD, TablePSD, band_variance


@pytest.mark.parametrize("beta", [1.85, 2.03])
def test_honda_reading_two_sided_cycles_conserves_variance(beta):
    """Reading 1: S two-sided in n [cycle/m]; the variance over a band is ∫_{-b}^{-a} + ∫_a^b S dn.

    Integrated independently with quad; 1e-8 is quad's accuracy.
    """
    alpha, a, b = 1.5e-6, 0.02, 2.0
    psd = HondaPSD(alpha, beta, "two-sided-cycles")
    two_sided = 2 * quad(lambda n: alpha * n**-beta, a, b, epsrel=1e-12)[0]
    one_sided = quad(lambda n: float(psd.one_sided(n)), a, b, epsrel=1e-12)[0]
    assert one_sided == pytest.approx(two_sided, rel=1e-8)


@pytest.mark.parametrize("beta", [1.85, 2.03])
def test_honda_reading_two_sided_radians_conserves_variance(beta):
    """Reading 2: S(Ω) two-sided in Ω = 2πn [rad/m]; the variance over the band of Ω is
    2 ∫ S dΩ from 2πa to 2πb, which must equal ∫ G dn from a to b (quad, 1e-8)."""
    alpha, a, b = 1.5e-6, 0.02, 2.0
    psd = HondaPSD(alpha, beta, "two-sided-radians")
    in_radians = 2 * quad(lambda w: alpha * w**-beta, 2 * np.pi * a, 2 * np.pi * b, epsrel=1e-12)[0]
    one_sided = quad(lambda n: float(psd.one_sided(n)), a, b, epsrel=1e-12)[0]
    assert one_sided == pytest.approx(in_radians, rel=1e-8)


def test_iso8608_class_values_are_geometric_means():
    """ISO 8608 Table 1: class limits 8e-6·4^k .. 32e-6·4^k m³; the class value is their
    geometric mean (16e-6 for A, x4 per class); exact up to round-off."""
    lower = 8e-6 * 4.0 ** np.arange(8)
    upper = 32e-6 * 4.0 ** np.arange(8)
    np.testing.assert_allclose(list(ISO_CLASSES.values()), np.sqrt(lower * upper), rtol=1e-14)
    psd = ISO8608PSD(road_class="C")
    assert float(psd.one_sided(0.1)) == pytest.approx(256e-6, rel=1e-14)
    assert float(psd.one_sided(1.0)) == pytest.approx(256e-6 / 100, rel=1e-14)


def test_table_psd_interpolates_power_law_exactly_and_refuses_extrapolation():
    """Log-log interpolation reproduces a power law exactly (round-off, 1e-12)."""
    n = np.array([0.01, 0.1, 1.0, 10.0])
    ref = ISO8608PSD(gd0=1e-4, waviness=2.0)
    table = TablePSD(n, ref.one_sided(n))
    q = np.geomspace(0.01, 10.0, 37)
    np.testing.assert_allclose(table.one_sided(q), ref.one_sided(q), rtol=1e-12)
    assert table.waviness == pytest.approx(2.0, rel=1e-12)
    with pytest.raises(InputError, match="covers only"):
        table.one_sided(20.0)


def test_scaled_multiplies_the_psd():
    """scaled(f) multiplies G by f for every model (round-off, 1e-14)."""
    n = np.geomspace(0.02, 2.0, 11)
    for psd in (HondaPSD(1e-6, 2.03), HondaPSD(1e-6, 1.85, "two-sided-radians"),
                ISO8608PSD(road_class="B"), TablePSD(n, 1e-6 * n**-2.0)):
        np.testing.assert_allclose(psd.scaled(2.5).one_sided(n), 2.5 * psd.one_sided(n),
                                   rtol=1e-14)


def test_band_variance_of_power_law():
    """∫ C n^-w dn has a closed form; the log-grid trapezoid agrees within 1e-6."""
    psd = ISO8608PSD(gd0=1e-4, waviness=2.0)
    exact = 1e-4 * 0.01 * (1 / 0.02 - 1 / 2.0)
    assert band_variance(psd, 0.02, 2.0) == pytest.approx(exact, rel=1e-6)


@pytest.mark.parametrize(("make", "field"), [
    (lambda: HondaPSD(-1e-6, 2.0), "alpha"),
    (lambda: HondaPSD(1e-6, 0.0), "beta"),
    (lambda: HondaPSD(1e-6, 2.0, "one-sided"), "alpha_reading"),
    (lambda: ISO8608PSD(), "road_class"),
    (lambda: ISO8608PSD(road_class="Z"), "road_class"),
    (lambda: ISO8608PSD(road_class="A", gd0=1e-5), "road_class"),
    (lambda: TablePSD([0.1], [1e-6]), "n"),
    (lambda: TablePSD([0.1, 0.05], [1e-6, 1e-6]), "n"),
    (lambda: TablePSD([0.1, 0.2], [1e-6, -1.0]), "G"),
])
def test_bad_psd_input_names_the_field(make, field):
    with pytest.raises(InputError) as err:
        make()
    assert err.value.field == field
