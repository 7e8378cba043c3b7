"""``[road]`` input: defaults, validation with key paths, and building profiles."""

import numpy as np
import pytest

from bridgedyn.errors import InputError
from bridgedyn.inputs.base import validate
from bridgedyn.inputs.road import PAPER_ALPHA_READING, RoadInput
from bridgedyn.road import ISO8608PSD, HondaPSD, TablePSD, iri_of_profile


def test_paper_road_defaults_and_calibration():
    """Paper section 2.3 / Fig. 5: Honda alpha 1.5e-6, beta 1.85, 0.5-50 m, IRI 4.10 m/km;
    the built profile has that IRI within 2 % (issue 2), two identical tracks."""
    road = RoadInput.paper()
    assert (road.psd, road.alpha, road.beta) == ("honda", 1.5e-6, 1.85)
    assert (road.wavelength_min, road.wavelength_max, road.iri_m_per_km) == (0.5, 50.0, 4.10)
    assert road.alpha_reading == PAPER_ALPHA_READING == "two-sided-radians"
    prof = road.build_profile(length=300.0, rng=np.random.default_rng(5), x_start=-20.0)
    assert prof.x[0] == -20.0 and prof.x[-1] >= 280.0
    assert prof.n_tracks == 2
    np.testing.assert_array_equal(prof.elevation[0], prof.elevation[1])
    assert iri_of_profile(prof) == pytest.approx(4.10, rel=1e-9)  # calibration is exact


def test_build_psd_for_each_model():
    assert isinstance(RoadInput().build_psd(), HondaPSD)
    assert isinstance(RoadInput(psd="iso8608", road_class="C").build_psd(), ISO8608PSD)
    table = RoadInput(psd="table", n=(0.01, 3.0), G=(1e-4, 1e-8)).build_psd()
    assert isinstance(table, TablePSD)
    assert RoadInput(psd="smooth").build_psd() is None


def test_smooth_road_is_zeros():
    prof = RoadInput(psd="smooth").build_profile(length=10.0, rng=0)
    assert prof.elevation.shape == (2, 201)
    assert not prof.elevation.any()


def test_coherent_tracks_differ_and_same_seed_repeats():
    road = RoadInput(psd="iso8608", road_class="B", tracks="coherent", track_spacing=2.2)
    a = road.build_profile(length=100.0, rng=3)
    b = road.build_profile(length=100.0, rng=3)
    np.testing.assert_array_equal(a.elevation, b.elevation)
    assert np.abs(a.elevation[0] - a.elevation[1]).max() > 1e-4


def test_measured_profile_csv(tmp_path):
    path = tmp_path / "m.csv"
    x = np.arange(0.0, 30.01, 0.1)
    np.savetxt(path, np.column_stack([x, 0.001 * np.sin(x)]), delimiter=",")
    road = RoadInput(profile_csv=str(path), dx=0.05)
    prof = road.build_profile(length=20.0, rng=0, x_start=5.0)
    assert prof.n_tracks == 2
    assert prof.dx == pytest.approx(0.05)
    with pytest.raises(InputError, match="is needed"):
        road.build_profile(length=40.0, rng=0)


@pytest.mark.parametrize(("data", "path", "words"), [
    ({"wavelength_min": 50.0, "wavelength_max": 0.5}, "road.wavelength_max", "wavelength_min"),
    ({"psd": "iso8608"}, "road.gd0", "road_class"),
    ({"psd": "iso8608", "road_class": "C", "gd0": 1e-4}, "road.gd0", "not both"),
    ({"psd": "iso8608", "road_class": "Q"}, "road.road_class", "'A'"),
    ({"psd": "table"}, "road.G", "needs the lists"),
    ({"psd": "table", "n": [0.1, 0.05], "G": [1, 1]}, "road.G", "strictly increasing"),
    ({"psd": "table", "n": [0.1, 1.0], "G": [1e-5, 1e-6]}, "road.wavelength_max", "within"),
    ({"alpha": 0.0}, "road.alpha", "greater than 0"),
    ({"alpha_reading": "radians"}, "road.alpha_reading", "two-sided"),
    ({"tracks": "coherent"}, "road.track_spacing", "track_spacing"),
    ({"psd": "smooth", "iri_m_per_km": 2.0}, "road.iri_m_per_km", "PSD road only"),
    ({"dx": 0.3}, "road.dx", "wavelength_min / 2"),
    ({"n_terms": 3}, "road.n_terms", "10"),
    ({"psd": "iso8608", "profile_csv": "a.csv", "road_class": "A"}, "road.profile_csv", "not both"),
    ({"roughness": 1}, "road.roughness", "unknown key"),
    ({"road_class": "C"}, "road.road_class", "psd = 'iso8608' only"),
    ({"psd": "iso8608", "road_class": "C", "n": [0.1, 1.0]}, "road.n", "psd = 'table' only"),
])
def test_bad_road_input_names_the_key_path(data, path, words):
    with pytest.raises(InputError) as err:
        validate(RoadInput, data, "road")
    assert err.value.field == path
    assert words in str(err.value)


def test_negative_length_is_refused():
    with pytest.raises(InputError) as err:
        RoadInput().build_profile(length=-1.0, rng=0)
    assert err.value.field == "length"
