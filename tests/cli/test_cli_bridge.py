"""``bridgedyn plot-model`` and the bridge payload of ``modes --json``."""

from bridgedyn.cli import main
from bridgedyn.cli.bridge import bridge_modes_payload
from bridgedyn.inputs import examples
from bridgedyn.inputs.bridge import load_bridge


def test_plot_model_writes_pngs(tmp_path, capsys):
    out = tmp_path / "pics"
    assert main(["plot-model", "straight-beam", "--out", str(out), "--modes", "2"]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert names == ["mode-01.png", "mode-02.png", "model-plan.png"]
    assert all((out / n).stat().st_size > 1000 for n in names)
    assert "model-plan.png" in capsys.readouterr().out


def test_plot_model_bad_input_is_one_line(tmp_path, capsys):
    text = examples.text("straight-beam").replace("length = 30.0", "length = 0.0")
    f = tmp_path / "bad.toml"
    f.write_text(text)
    assert main(["plot-model", str(f), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: bridge.spans[0].length")


def test_bridge_modes_payload():
    bridge = load_bridge("straight-beam")
    p = bridge_modes_payload(bridge, 3)
    assert len(p["frequencies_hz"]) == len(p["mode_types"]) == 3
    assert p["mode_types"][0] == "vertical bending"
    assert p["frequencies_hz"] == sorted(p["frequencies_hz"])
    assert len(p["effective_mass_ratios"][0]) == 6
    # The first vertical mode of a simply supported beam carries 8/pi^2 = 0.81 of the
    # distributed mass; the ratio here is to all mass on free DOFs, including the end nodes
    # held by the stiff bearings, so it is a little lower (0.79).
    assert 0.75 < p["effective_mass_ratios"][0][2] < 8 / 3.14159265**2
