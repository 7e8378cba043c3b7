"""``bridgedyn modes``: vehicle frequencies as a table or one JSON object."""

import json

import pytest

from bridgedyn.cli import main
from bridgedyn.cli.modes import vehicle_modes_payload
from bridgedyn.vehicle import library, vehicle_modes


def test_modes_json_for_3c(capsys):
    """--json prints one object; its vehicle part lists ascending frequencies and labels."""
    assert main(["modes", "--vehicle", "3C", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"vehicle"}
    f = out["vehicle"]["frequencies_hz"]
    assert out["vehicle"]["name"] == "3C" and len(f) == 9 == len(out["vehicle"]["modes"])
    assert f == sorted(f)
    assert f[0] == pytest.approx(1.68, abs=0.01)  # Table 3
    assert out["vehicle"]["modes"][:3] == ["body bounce", "body roll", "body pitch"]


def test_modes_table_defaults_to_the_paper_case(capsys):
    """Without arguments the paper's case is analysed: the bridge's Table 3 beside ours, then 3C."""
    assert main(["modes"]) == 0
    out = capsys.readouterr().out
    assert "3C" in out and "body roll" in out
    assert "2.151" in out
    assert "Table 3: bridge natural frequencies" in out and "0.47" in out


def test_modes_json_of_the_paper_case_has_bridge_and_vehicle(capsys):
    """--json without a scenario: bridge.frequencies_hz / bridge.mode_types join vehicle.*."""
    assert main(["modes", "--json", "--n-modes", "6"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"vehicle", "bridge"}
    f = out["bridge"]["frequencies_hz"]
    assert len(f) == 6 == len(out["bridge"]["mode_types"]) and f == sorted(f)
    # Table 3 of the paper: first vertical bending at 0.47 Hz; the issue asks within 10 %.
    assert out["bridge"]["mode_types"][0] == "vertical bending"
    assert f[0] == pytest.approx(0.47, rel=0.10)


def test_modes_from_a_scenario_vehicle_table(tmp_path, capsys):
    """With a vehicle-only scenario (no [bridge]), only the vehicle's modes are printed."""
    scenario = tmp_path / "quarter.toml"
    scenario.write_text(
        'name = "quarter"\nseed = 1\n'
        '[vehicle]\nkind = "quarter-car"\nname = "test car"\nsprung_mass = 4.5\n'
        "unsprung_mass = 0.5\nsuspension_stiffness = 600.0\nsuspension_damping = 20.0\n"
        "tyre_stiffness = 2000.0\ntyre_damping = 1.0\n\n[road]\npsd = \"smooth\"\n",
        encoding="utf-8")
    assert main(["modes", str(scenario), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["vehicle"]["name"] == "test car"
    assert out["vehicle"]["modes"] == ["body bounce", "axle hop (axle 1)"]


def test_payload_matches_the_library_function():
    """The payload is the modal analysis, unchanged."""
    truck = library.get("3C")
    payload = vehicle_modes_payload(truck)
    assert payload["frequencies_hz"] == list(vehicle_modes(truck).frequencies_hz)


def test_unknown_vehicle_is_one_error_line(capsys):
    """--vehicle NOPE: exit status 2 and one line naming the vehicle and the known ones."""
    assert main(["modes", "--vehicle", "NOPE"]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and "NOPE" in lines[0] and "3C" in lines[0]
    assert captured.out == ""


def test_bad_scenario_vehicle_is_one_error_line_with_the_key_path(tmp_path, capsys):
    """A negative suspension stiffness in the scenario: exit 2, the key path in one line."""
    scenario = tmp_path / "bad.toml"
    scenario.write_text(
        'name = "bad"\nseed = 1\n[road]\npsd = "smooth"\n'
        '[vehicle]\nkind = "rigid-body"\nbody_mass = 10.0\nroll_inertia = 5.0\n'
        "pitch_inertia = 20.0\ncm_height = 1.5\n"
        "[[vehicle.axles]]\nposition = 1.0\nhalf_track = 1.0\nunsprung_mass = 0.5\n"
        "suspension_stiffness = 300.0\nsuspension_damping = 1.0\ntyre_stiffness = 1000.0\n"
        "tyre_damping = 0.0\n"
        "[[vehicle.axles]]\nposition = -2.0\nhalf_track = 1.0\nunsprung_mass = 0.5\n"
        "suspension_stiffness = -300.0\nsuspension_damping = 1.0\ntyre_stiffness = 1000.0\n"
        "tyre_damping = 0.0\n",
        encoding="utf-8")
    assert main(["modes", str(scenario)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "vehicle.axles[1].suspension_stiffness" in lines[0]


def test_scenario_without_vehicle_table(tmp_path, capsys):
    """A scenario without [vehicle] is an error naming it."""
    scenario = tmp_path / "empty.toml"
    scenario.write_text('name = "empty"\nseed = 1\n[road]\npsd = "smooth"\n', encoding="utf-8")
    assert main(["modes", str(scenario)]) == 2
    assert "vehicle" in capsys.readouterr().err
