"""``bridgedyn profile`` and ``bridgedyn iri`` in-process."""

import json

import numpy as np
import pytest

from bridgedyn.cli import main
from bridgedyn.road import iri, read_profile_csv


def test_profile_writes_csv_and_png_and_prints_iri(tmp_path, capsys):
    """Calibrated to 4.10 m/km: the printed IRI and the IRI of the written file agree with the
    target within 2 % (issue 2) and with each other to the 3 decimals printed."""
    out, png = tmp_path / "road.csv", tmp_path / "road.png"
    status = main(["profile", "--iri", "4.10", "--length", "400", "--seed", "2",
                   "--out", str(out), "--plot", str(png)])
    assert status == 0
    text = capsys.readouterr().out
    printed = float(text.split("IRI = ")[1].split()[0])
    assert printed == pytest.approx(4.10, rel=0.02)
    prof = read_profile_csv(out)
    assert iri(prof.x, prof.elevation[0]) == pytest.approx(printed, abs=5e-4)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_iri_json(tmp_path, capsys):
    x = np.arange(0.0, 200.0, 0.05)
    path = tmp_path / "sine.csv"
    np.savetxt(path, np.column_stack([x, 0.002 * np.sin(2 * np.pi * x / 5.3)]), delimiter=",",
               header="station,elevation", comments="")
    assert main(["iri", str(path), "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert got["iri_m_per_km"] == pytest.approx(iri(x, 0.002 * np.sin(2 * np.pi * x / 5.3)),
                                                rel=1e-12)


def test_profile_iso_class_coherent_tracks(tmp_path, capsys):
    out = tmp_path / "two.csv"
    assert main(["profile", "--psd", "iso8608", "--iso-class", "B", "--length", "100",
                 "--tracks", "coherent", "--track-spacing", "2.2", "--out", str(out)]) == 0
    assert "IRI =" in capsys.readouterr().out
    assert read_profile_csv(out).n_tracks == 2


@pytest.mark.parametrize(("args", "words"), [
    (["profile", "--wavelength-min", "50", "--wavelength-max", "0.5"], "wavelength_min"),
    (["profile", "--length", "-5"], "--length"),
    (["profile", "--psd", "fractal"], "--psd"),
    (["profile", "--psd", "iso8608"], "road_class"),
    (["profile", "--alpha", "-1"], "alpha"),
    (["profile", "--tracks", "coherent"], "track_spacing"),
])
def test_bad_profile_options_give_one_error_line(args, words, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1
    assert words in err


def test_malformed_csv_gives_one_error_line(tmp_path, capsys):
    path = tmp_path / "bad.csv"
    path.write_text("station,elevation\n0,0\n0.05,x\n")
    assert main(["iri", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "bad.csv, line 3" in err
