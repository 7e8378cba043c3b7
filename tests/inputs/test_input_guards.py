"""Bad files and values are one InputError naming the key, the value and what is allowed."""

import copy
import re

import pytest
from test_bridge_input import BASE, build

from bridgedyn.bridge.analysis import check_mechanisms
from bridgedyn.errors import InputError
from bridgedyn.inputs import examples
from bridgedyn.inputs.base import validate
from bridgedyn.inputs.bridge import BridgeInput
from bridgedyn.inputs.scenario import load_scenario

TEXT = examples.text("straight-beam")


def _write(tmp_path, data: bytes, name="s.toml"):
    p = tmp_path / name
    p.write_bytes(data)
    return p


def test_a_byte_order_mark_is_accepted(tmp_path):
    sc = load_scenario(_write(tmp_path, b"\xef\xbb\xbf" + TEXT.encode()))
    assert sc.name == "straight-beam"


@pytest.mark.parametrize(("data", "words"), [
    (b"\x00\x01\x02binary", "binary file"),
    (TEXT.encode("utf-16"), "binary file"),        # UTF-16 has NUL bytes
    ("name = 'é'".encode("latin-1"), "not UTF-8"),
    (TEXT.encode()[:300], "not valid TOML"),        # truncated inside a table header
])
def test_bad_files_are_one_line(tmp_path, data, words):
    with pytest.raises(InputError) as err:
        load_scenario(_write(tmp_path, data))
    assert err.value.field == "scenario" and words in str(err.value)
    assert "\n" not in str(err.value)


def test_a_misspelled_key_is_named_with_a_suggestion(tmp_path):
    bad = TEXT.replace("inertia_vertical = 2.0", "inertia_vertcal = 2.0")
    with pytest.raises(InputError) as err:
        load_scenario(_write(tmp_path, bad.encode()))
    assert err.value.field == "bridge.sections.deck.inertia_vertcal"
    assert "did you mean 'inertia_vertical'" in str(err.value)


@pytest.mark.parametrize(("old", "new", "key"), [
    ("inertia_vertical = 2.0", "inertia_vertical = 1e308", "bridge.sections.deck.inertia_vertical"),
    ("inertia_vertical = 2.0", "inertia_vertical = 1e-300",
     "bridge.sections.deck.inertia_vertical"),
    ("length = 30.0", "length = 1e308", "bridge.spans[0].length"),
    ("element_length = 1.5", "element_length = 1e-6", "bridge.element_length"),
    ("element_length = 1.5", "element_length = nan", "bridge.element_length"),
    ('preset = "3C"', 'preset = "3C"\nbody_mass = 1e-9', "vehicle.body_mass"),
    ('preset = "3C"', 'preset = "3C"\nbody_mass = 1e6', "vehicle.body_mass"),
    ("lane_offset = 3.15", "lane_offset = inf", "analysis.lane_offset"),
])
def test_absurd_values_name_their_own_key(tmp_path, old, new, key):
    with pytest.raises(InputError) as err:
        load_scenario(_write(tmp_path, TEXT.replace(old, new).encode()))
    assert err.value.field == key


def test_half_track_is_blamed_on_itself():
    axle = {"position": 1.0, "half_track": 100.0, "unsprung_mass": 0.5,
            "suspension_stiffness": 500.0, "suspension_damping": 5.0, "tyre_stiffness": 2000.0,
            "tyre_damping": 1.0}
    from bridgedyn.inputs.vehicle import VehicleInput

    with pytest.raises(InputError) as err:
        validate(VehicleInput, {"preset": "3C", "axles": [axle]}, "vehicle")
    assert err.value.field == "vehicle.axles[0].half_track"
    assert "0.2-3" in str(err.value)            # the range and its reason from the schema


def test_a_semicircular_span_is_accepted_and_a_tighter_one_refused():
    """Opening angle L/R = pi (a semicircle) builds; R 1 % smaller is refused."""
    import math

    d = copy.deepcopy(BASE)
    d["spans"] = [{"length": 60.0, "radius": 60.0 / math.pi, "section": "deck"}]
    d["supports"] = [BASE["supports"][0], BASE["supports"][2]]
    d["bearings"] = [BASE["bearings"][0], BASE["bearings"][2]]
    d["bearings"][1] = {**d["bearings"][1], "type": "fixed"}
    # The chord of a semicircle lies along e_y at its ends: with rotation_y free at both
    # bearings the arc rotates about it, a mechanism the check finds ...
    with pytest.raises(InputError, match=r"rotation_y free"):
        check_mechanisms(build(d))
    d["bearings"][0] = {**d["bearings"][0], "rotation_y": "fixed"}
    bridge = build(d)
    check_mechanisms(bridge)                    # ... and, restrained, it is a structure
    assert bridge.modes(2).frequencies_hz[0] > 0.1
    d["spans"][0]["radius"] = 0.99 * 60.0 / math.pi
    with pytest.raises(InputError, match=r"length / pi"):
        build(d)


def test_a_twist_free_span_is_refused_naming_its_bearings():
    """Each support one bearing on the axis with rotation_x free: the deck twists freely."""
    d = copy.deepcopy(BASE)
    for b in d["bearings"]:
        b.pop("rotation_x")
    bridge = validate(BridgeInput, d, "bridge").build()
    with pytest.raises(InputError) as err:
        check_mechanisms(bridge)
    msg = str(err.value)
    assert err.value.field == "bridge.bearings"
    assert all(f"{s} (rotation_x free)" in msg for s in ("E1", "P1", "E2"))
    assert "twist about the deck axis e_x" in msg


def test_a_longitudinally_free_deck_is_refused():
    d = copy.deepcopy(BASE)
    d["bearings"][0]["type"] = "guided"
    with pytest.raises(InputError, match="translation along the deck axis e_x"):
        check_mechanisms(validate(BridgeInput, d, "bridge").build())


@pytest.mark.parametrize("name", ["anhanguera-900", "straight-beam"])
def test_the_shipped_examples_have_no_mechanism(name):
    check_mechanisms(load_scenario(name).bridge.build())


def _mechanism(case: str) -> dict:
    d = copy.deepcopy(BASE)
    if case == "twist":
        for b in d["bearings"]:
            b.pop("rotation_x")
    else:
        d["bearings"][0]["type"] = "guided"
    return d


def test_mechanism_found_on_the_runs_own_modes():
    """prepare_bridge checks mechanisms on the run's eigensolution (``modes=``, 12 modes
    here) instead of a separate 3-mode solve: the same refusal, field and message (the
    motion, its bearings) word for word but for the free motion's frequency, which is
    round-off of the shift (e.g. 0.002 against 0.00074 Hz; both below MECHANISM_HZ)."""
    bridge = validate(BridgeInput, _mechanism("twist"), "bridge").build()
    with pytest.raises(InputError) as own:
        check_mechanisms(bridge)
    with pytest.raises(InputError) as run:
        check_mechanisms(bridge, modes=bridge.modes(12))
    assert (run.value.field, _no_hz(run.value)) == (own.value.field, _no_hz(own.value))


@pytest.mark.parametrize("case", ["twist", "longitudinal"])
def test_prepare_bridge_refuses_a_mechanism(case):
    """A run's preparation refuses a mechanism with the mechanism check's error (but for the
    round-off frequency of the free motion), also where the run's eigensolution itself
    fails on it (the longitudinally free deck: a round-off negative eigenvalue)."""
    from bridgedyn.run import prepare_bridge

    data = load_scenario("straight-beam").model_dump(mode="json", exclude_none=True)
    data["bridge"] = _mechanism(case)
    bad = load_scenario(data)
    with pytest.raises(InputError) as err:
        prepare_bridge(bad)
    with pytest.raises(InputError) as ref:
        check_mechanisms(bad.bridge.build())
    assert (err.value.field, _no_hz(err.value)) == (ref.value.field, _no_hz(ref.value))


def _no_hz(err) -> str:
    """The message with the free motion's (round-off) frequency blanked."""
    return re.sub(r"lowest mode \S+ Hz", "lowest mode ? Hz", str(err))
