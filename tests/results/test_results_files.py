"""netCDF and summary.json of a run, written from SpeedRun records built from arrays."""

import json

import numpy as np
import pytest
from speedrun_arrays import speed_run

from bridgedyn import __version__
from bridgedyn.inputs.scenario import load_scenario
from bridgedyn.results import store
from bridgedyn.results.dataset import (
    bitround,
    load_root,
    load_speed,
    to_datasets,
    write_netcdf,
)
from bridgedyn.results.summary import deviation_between, summary
from bridgedyn.run import RunResult

SCENARIO = {
    "name": "arrays",
    "seed": 7,
    "vehicle": {"preset": "3C"},
    "road": {"psd": "smooth"},
}


@pytest.fixture
def result():
    sc = load_scenario(SCENARIO).with_speeds([40.0, 80.0])
    runs = (speed_run(40.0, 301), speed_run(80.0, 151, scales=(1.0, 0.97), converged=False,
                                            warnings=("did not converge in 2 iterations",)))
    return RunResult(scenario=sc, runs=runs, bridge_modes=None, vehicle_modes=None,
                     version=__version__, seed=sc.seed)


def test_summary_has_every_contract_key(result):
    s = summary(result)
    json.dumps(s, allow_nan=False)
    assert s["trusted"] is False
    assert s["warnings"] == ["80 km/h: did not converge in 2 iterations"]
    r0, r1 = s["runs"]
    assert (r0["speed_kmh"], r0["converged"], r1["converged"]) == (40.0, True, False)
    assert r0["iterations"][0]["deviation_percent"] is None
    assert r0["iterations"][1]["deviation_percent"] == pytest.approx(5.0, rel=1e-12)
    span = r0["iterations"][2]["spans"][1]
    assert span["max_displacement_m"] == pytest.approx(0.02 * 1.0505, rel=1e-12)
    assert span["max_positive_moment_kNm"] == pytest.approx(4000 * 1.0505, rel=1e-12)
    assert r0["spans"][0]["daf_displacement"] == pytest.approx(1.1, rel=1e-12)
    assert r0["spans"][0]["daf_moment"] is None  # NaN is written as null
    assert s["scenario"]["seed"] == 7
    assert r0["acceleration_m_s2"] == 0.0       # constant speed: the scenario's default


def test_summary_gives_each_run_the_vehicles_acceleration(result):
    """A braking scenario (analysis.acceleration_m_s2 = -2.5) says so in every run of
    summary.json, as the report's scenario section does."""
    braking = result.scenario.with_analysis(acceleration_m_s2=-2.5)
    s = summary(RunResult(scenario=braking, runs=result.runs, bridge_modes=None,
                          vehicle_modes=None, version=__version__, seed=braking.seed))
    assert [r["acceleration_m_s2"] for r in s["runs"]] == [-2.5, -2.5]


def test_first_to_last_deviation_from_the_spectra(result):
    """Eq. 10 is a ratio of SRSS norms, so 1->3 is the product of the steps: 1.05 * 1.0505/1.05."""
    run = result.runs[0]
    assert deviation_between(run, 1, 3) == pytest.approx(5.05, rel=1e-9)
    assert deviation_between(run, 1, 2) == pytest.approx(5.0, rel=1e-12)


def test_netcdf_round_trip_one_group_per_speed_with_its_own_time(result, tmp_path):
    """The file holds a root dataset and one group per speed with a real time coordinate."""
    path = tmp_path / "r.nc"
    write_netcdf(to_datasets(result), path)
    root = load_root(path)
    assert root.attrs["schema"] == "bridgedyn.results/2"
    assert root["speed"].values.tolist() == [40.0, 80.0]
    assert root["group"].values.tolist() == ["speed_40kmh", "speed_80kmh"]
    assert root.attrs["seed"] == 7 and 'name = "arrays"' in root.attrs["scenario_toml"]
    assert bool(root["converged"].sel(speed=80.0)) is False
    slow, fast = load_speed(path, 40.0), load_speed(path, 80.0)
    # No padding: each speed has its own length, time step and number of iterations.
    assert slow.sizes["time"] == 301 and fast.sizes["time"] == 151
    assert fast.sizes["iteration"] == 2 and np.isfinite(fast["contact_force"]).all()
    np.testing.assert_allclose(np.diff(slow["time"].values), 0.01, rtol=1e-12)
    assert slow["time"].attrs["units"] == "s" and slow["station"].attrs["units"] == "m"
    assert np.isnan(slow["deviation_percent"].sel(iteration=1))
    with pytest.raises(KeyError, match="groups: speed_40kmh, speed_80kmh"):
        load_speed(path, 60.0)


def test_every_variable_has_units_and_a_long_name(result, tmp_path):
    path = tmp_path / "r.nc"
    write_netcdf(to_datasets(result), path)
    for ds in (load_root(path), load_speed(path, 40.0)):
        for name, v in ds.variables.items():
            assert "units" in v.attrs and v.attrs.get("long_name"), name


def test_histories_keep_their_stated_significant_bits(result, tmp_path):
    """Forces are stored to 16 significant bits (relative error <= 2**-16), displacements to
    float32's 24 (<= 2**-24): the bound of round-to-nearest at that many bits."""
    path = tmp_path / "r.nc"
    write_netcdf(to_datasets(result), path)
    ds = load_speed(path, 40.0)
    it = result.runs[0].iterations[1]
    for name, exact, bits in (("contact_force", it.contact_forces, 16),
                              ("vertical_displacement", it.histories.vertical_displacement, 24)):
        stored = ds[name].sel(iteration=2).values.astype(float)
        assert ds[name].attrs["significant_bits"] == bits
        nz = exact != 0
        assert np.max(np.abs(stored[nz] / exact[nz] - 1.0)) <= 2.0 ** -bits
    np.testing.assert_array_equal(ds["wheel_station"].values, result.runs[0].wheel_stations)


def test_bitround_rounds_half_to_even_and_keeps_nan():
    """Round to nearest at 16 significant bits (ulp 2**-15 at 1): ties go to the even mantissa."""
    ulp = 2.0 ** -15
    a = np.array([1.0 + 0.5 * ulp, 1.0 + 1.5 * ulp, 1.0 + 0.4 * ulp, np.nan, -np.inf])
    out = bitround(a, 16)
    assert out[:3].tolist() == [1.0, 1.0 + 2 * ulp, 1.0]
    assert np.isnan(out[3]) and out[4] == -np.inf


def test_write_run_writes_all_files_or_none(result, tmp_path, monkeypatch):
    written = store.write_run(result, tmp_path / "out", figures=False, command=["test"])
    names = sorted(p.name for p in written)
    assert names == ["provenance.json", "report.html", "results.nc", "scenario.toml",
                     "summary.json"]
    prov = json.loads((tmp_path / "out" / "provenance.json").read_text())
    assert (prov["seed"], prov["bridgedyn_version"], prov["command"]) == (7, __version__, ["test"])

    # A failure while writing the netCDF file leaves nothing behind in a fresh folder.
    def broken(ds, path):
        path.write_bytes(b"partial")
        raise KeyboardInterrupt

    monkeypatch.setattr("bridgedyn.results.dataset.write_netcdf", broken)
    (tmp_path / "fresh").mkdir()  # an existing folder stays as it was (a new one is removed)
    with pytest.raises(KeyboardInterrupt):
        store.write_run(result, tmp_path / "fresh", figures=False)
    assert list((tmp_path / "fresh").iterdir()) == []


def test_docs_results_recipe_runs_on_a_written_file(result, tmp_path):
    """The xarray recipe of docs/results.md, run as written on a file of this writer."""
    import re
    from pathlib import Path

    store.write_run(result, tmp_path, figures=False, command=["test"])
    doc = (Path(__file__).parents[2] / "docs" / "results.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", doc, flags=re.S)
    assert len(blocks) == 1
    scope = {"folder": tmp_path}
    exec(compile(blocks[0], "docs/results.md", "exec"), scope)
    assert scope["groups"] == ["speed_40kmh", "speed_80kmh"]
    exact = result.runs[0].iterations[-1].histories.moment_vertical[0].max()
    assert float(scope["m"].max()) == pytest.approx(exact, rel=2.0 ** -16)  # 16 bits kept
