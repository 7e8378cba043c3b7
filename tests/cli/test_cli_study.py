"""``bridgedyn study`` and ``bridgedyn study-report`` in-process."""

import sys
from pathlib import Path

import pytest

from bridgedyn.cli import main

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "study"))

STUDY = """
base = "straight-beam"
seed = 3
replicates = 2
[grid]
"analysis.speeds_kmh" = [40, 80]
"""


def _write(tmp_path, text):
    p = tmp_path / "study.toml"
    p.write_text(text)
    return p


@pytest.mark.parametrize(("extra", "key"), [
    ('[grid]\n"road.iri_m_per_km" = []\n', "grid.road.iri_m_per_km"),
    ('[random]\n"road.iri_m_per_km" = {kind = "normal", mean = 4, std = -1}\n',
     "random.road.iri_m_per_km.std"),
    ('[random]\n"road.iri_m_per_kmh" = {kind = "normal", mean = 4, std = 1}\n',
     "random.road.iri_m_per_kmh"),
])
def test_bad_study_exits_2_with_one_line(tmp_path, capsys, extra, key):
    text = 'base = "straight-beam"\n' + extra
    status = main(["study", str(_write(tmp_path, text)), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert status == 2
    assert len(err.splitlines()) == 1 and err.startswith("error: ") and key in err


def test_missing_study_file_and_results_folder(tmp_path, capsys):
    assert main(["study", str(tmp_path / "nope.toml"), "--out", str(tmp_path)]) == 2
    assert main(["study-report", str(tmp_path / "nope")]) == 2
    assert capsys.readouterr().err.count("error: ") == 2


def test_study_then_report_with_a_custom_run_function(tmp_path, capsys):
    """Runs on a local one-worker cluster, then resumes with nothing left to do."""
    args = ["study", str(_write(tmp_path, STUDY)), "--out", str(tmp_path / "out"),
            "--workers", "1", "--run-function", "study_toy:toy_run_real_scenario"]
    assert main(args) == 0
    assert "4 runs planned: 0 already stored, 4 run now" in capsys.readouterr().out
    assert main(args) == 0
    assert "4 already stored, 0 run now" in capsys.readouterr().out
    assert main(["study-report", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / "report" / "daf-speed-moment.png").is_file()


def test_unimportable_run_function_is_bad_input(tmp_path, capsys):
    args = ["study", str(_write(tmp_path, STUDY)), "--out", str(tmp_path / "out"),
            "--run-function", "no_such_module:f"]
    assert main(args) == 2
    assert "--run-function" in capsys.readouterr().err
