"""The figures of a run are drawn and saved as PNG (on SpeedRun records built from arrays)."""

import pytest
from speedrun_arrays import speed_run

from bridgedyn import __version__
from bridgedyn.inputs.scenario import load_scenario
from bridgedyn.results import figures, store
from bridgedyn.run import RunResult, road_extent


@pytest.fixture(scope="module")
def result():
    sc = load_scenario("straight-beam").with_speeds([60.0])
    bridge, vehicle = sc.bridge.build(), sc.vehicle.build()
    lo, hi = road_extent(sc, bridge.deck_length, vehicle.length)
    profile = sc.road.build_profile(length=hi - lo, x_start=lo, rng=sc.rng("road"))
    return RunResult(scenario=sc, runs=(speed_run(60.0, 200, n_spans=1, n_stations=1),),
                     bridge_modes=None, vehicle_modes=None, version=__version__, seed=sc.seed,
                     bridge=bridge, profile=profile)


def test_every_figure_is_written_as_png(result, tmp_path):
    store.write_run(result, tmp_path, command=["test"])
    pngs = sorted(p.name for p in (tmp_path / "figures").iterdir())
    assert pngs == sorted(["deck_plan.png", "roughness.png", "contact_forces_60kmh.png",
                           "applied_forces_60kmh.png", "spectrum_60kmh.png",
                           "displacement_60kmh.png", "moment_60kmh.png"])
    for name in pngs:
        assert (tmp_path / "figures" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_support_labels_run_from_e1_to_e2():
    assert figures.support_labels(3) == ["E1", "P1", "P2", "E2"]


def test_station_titles_name_the_span(result):
    fig = figures.station_histories(result.runs[0], "moment", result.bridge)
    assert fig.axes[0].get_title(loc="left") == "span 1, s = 10.0 m"


def test_rerun_at_other_speeds_removes_the_old_speed_figures(result, tmp_path):
    old = tmp_path / "figures" / "spectrum_40kmh.png"
    old.parent.mkdir()
    old.write_bytes(b"old")
    mine = tmp_path / "figures" / "my_notes.png"
    mine.write_bytes(b"user file")
    store.write_run(result, tmp_path, command=["test"])
    assert not old.exists() and mine.exists()
