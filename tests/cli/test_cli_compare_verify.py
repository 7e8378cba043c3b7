"""``bridgedyn compare`` and ``bridgedyn verify`` in-process, on small cases."""

import json

from bridgedyn.cli import main


def test_compare_straight_beam_writes_tables_and_figures(tmp_path, capsys):
    """The three methods on the straight-beam example at one speed: the table lists every
    method, the differences to the coupled one and the code factors; files are written."""
    out = tmp_path / "cmp"
    status = main(["compare", "straight-beam", "--speeds", "60", "--out", str(out)])
    text = capsys.readouterr().out
    assert status == 0
    assert "moving force" in text and "iterative" in text and "coupled" in text
    assert "NBR 7188 CIV" in text and "AASHTO" in text
    data = json.loads((out / "comparison.json").read_text())
    rows = [r for r in data["rows"] if r["quantity"] == "max_displacement_mm"]
    assert len(rows) == 1 and rows[0]["coupled"] > 0.0
    assert rows[0]["diff_iterative"] is not None and abs(rows[0]["diff_iterative"]) < 0.5
    assert (out / "comparison.md").is_file()
    assert any(p.suffix == ".png" for p in (out / "figures").iterdir())


def test_compare_bad_scenario_is_one_error_line(tmp_path, capsys):
    """A missing scenario file: exit status 2 and one line naming the key."""
    status = main(["compare", str(tmp_path / "nope.toml"), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert status == 2
    assert err.startswith("error: scenario") and err.count("\n") == 1


def test_verify_fast_one_case_writes_report(tmp_path, capsys):
    """``verify --fast --case fryba`` passes and writes the report with its figure."""
    out = tmp_path / "ver"
    status = main(["verify", "--fast", "--case", "fryba", "--out", str(out)])
    assert status == 0
    text = (out / "verification-report.md").read_text()
    assert "| [fryba](#fryba) |" in text and "pass" in text
    assert (out / "figures" / "fryba.png").stat().st_size > 1000
    assert "pass  fryba" in capsys.readouterr().out


def test_verify_unknown_case_is_an_input_error(tmp_path, capsys):
    """A misspelled case: exit status 2, no report written."""
    status = main(["verify", "--fast", "--case", "fryber", "--out", str(tmp_path / "v")])
    assert status == 2
    assert "case" in capsys.readouterr().err
    assert not (tmp_path / "v" / "verification-report.md").exists()
