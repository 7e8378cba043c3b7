"""The scenario file: key-path errors, the seed's random streams, TOML copy and hash."""

import tomllib

import numpy as np
import pytest

from bridgedyn.errors import InputError
from bridgedyn.inputs.scenario import Scenario, load_scenario, scenario_hash

BASE = {"name": "t", "seed": 3, "vehicle": {"preset": "3C"}, "road": {"psd": "smooth"}}

AXLE = {"position": 1.0, "half_track": 1.1, "unsprung_mass": 0.3, "suspension_stiffness": 400.0,
        "suspension_damping": 3.0, "tyre_stiffness": 800.0, "tyre_damping": 1.0}


def _with(**changes):
    data = {**BASE, **changes}
    return {k: v for k, v in data.items() if v is not None}


@pytest.mark.parametrize(
    ("data", "path"),
    [
        (_with(analysis={"speeds_kmh": [40, -60]}), "analysis.speeds_kmh[1]"),
        (_with(vehicle={"kind": "rigid-body", "body_mass": 20.0, "roll_inertia": 15.0,
                        "pitch_inertia": 65.0, "cm_height": 2.16,
                        "axles": [{**AXLE, "tyre_stiffness": -1.0}, {**AXLE, "position": -2.0}]}),
         "vehicle.axles[0].tyre_stiffness"),
        (_with(colour="red"), "colour"),
        (_with(seed=-1), "seed"),
        (_with(seed=None), "seed"),
        (_with(road={"psd": "gravel"}), "road.psd"),
    ],
)
def test_errors_name_the_key_path(data, path):
    with pytest.raises(InputError) as err:
        load_scenario(data)
    assert err.value.field == path


def test_unknown_top_level_key_says_so():
    with pytest.raises(InputError, match=r"^colour = 'red': unknown key"):
        load_scenario(_with(colour="red"))


def test_missing_file_and_bad_toml(tmp_path):
    with pytest.raises(InputError, match="must be an existing TOML file"):
        load_scenario(tmp_path / "none.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("name = \n")
    with pytest.raises(InputError, match="not valid TOML"):
        load_scenario(bad)


def test_seed_streams_repeat_and_differ_by_seed():
    a, b = load_scenario(BASE), load_scenario(BASE)
    np.testing.assert_array_equal(a.rng("road").random(4), b.rng("road").random(4))
    other = load_scenario(_with(seed=4))
    assert not np.array_equal(a.rng("road").random(4), other.rng("road").random(4))
    # The road stream is the first SeedSequence child of the seed.
    child = np.random.SeedSequence(3).spawn(1)[0]
    np.testing.assert_array_equal(a.rng("road").random(3), np.random.default_rng(child).random(3))
    with pytest.raises(InputError):
        a.rng("traffic")


def test_file_text_is_kept_and_dict_input_is_written_back(tmp_path):
    path = tmp_path / "s.toml"
    text = '# my comment\nname = "t"\nseed = 3\n[vehicle]\npreset = "3C"\n[road]\npsd = "smooth"\n'
    path.write_text(text)
    sc = load_scenario(path)
    assert sc.toml() == text
    faster = sc.with_speeds([100.0])
    again = load_scenario(tomllib.loads(faster.toml()))
    assert again == faster
    assert scenario_hash(again) == scenario_hash(faster) != scenario_hash(sc)


def test_scenario_model_is_frozen():
    sc = load_scenario(BASE)
    with pytest.raises(Exception, match="frozen"):
        sc.seed = 5
    assert isinstance(sc, Scenario)


def test_relative_profile_csv_is_found_beside_the_scenario(tmp_path):
    (tmp_path / "sub").mkdir()
    path = tmp_path / "sub" / "s.toml"
    path.write_text('name = "t"\nseed = 3\n[vehicle]\npreset = "3C"\n'
                    '[road]\nprofile_csv = "road.csv"\n')
    sc = load_scenario(path)
    assert sc.road.profile_csv == str(tmp_path / "sub" / "road.csv")


def test_with_analysis_validates_and_forgets_the_file_text():
    sc = load_scenario("straight-beam")
    faster = sc.with_speeds([50.0]).with_analysis(integrator="modal")
    assert (faster.analysis.speeds_kmh, faster.analysis.integrator) == ([50.0], "modal")
    assert "integrator = \"modal\"" in faster.toml()
    with pytest.raises(InputError) as err:
        sc.with_speeds([50.0, 0.0])
    assert err.value.field == "analysis.speeds_kmh[1]"
    with pytest.raises(InputError) as err:
        sc.with_analysis(load_mode="everywhere")
    assert err.value.field == "analysis.load_mode"
