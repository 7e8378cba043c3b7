"""report.html of a run, rendered by a real headless browser (Debian's Chromium).

CI installs Chromium (.ci/run); where it is missing these tests FAIL with the reason.
"""

import json
import shutil
import subprocess
import time
from pathlib import Path

import pytest
from speedrun_arrays import speed_run

from bridgedyn import __version__
from bridgedyn.cli import main
from bridgedyn.inputs.scenario import load_scenario
from bridgedyn.results import store
from bridgedyn.results.report import ReportInputs, dict_table, read_folder, render
from bridgedyn.run import RunResult, road_extent
from bridgedyn.vehicle import vehicle_modes

CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--hide-scrollbars",
                  "--enable-logging=stderr", "--v=0")


def chromium() -> str:
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        pytest.fail("Chromium is not installed: the report test needs a real headless browser "
                    "(apt-get install -y chromium; .ci/run installs it)", pytrace=False)
    return path


def browse(page: Path, profile: Path, *extra: str) -> tuple[str, str, float]:
    """Run headless Chromium on ``page``: (stdout, browser log, wall time [s])."""
    t0 = time.perf_counter()
    proc = subprocess.run([chromium(), *CHROMIUM_FLAGS, f"--user-data-dir={profile}", *extra,
                           page.resolve().as_uri()], capture_output=True, text=True,
                          timeout=120, check=False)
    elapsed = time.perf_counter() - t0
    assert proc.returncode == 0, proc.stderr[-2000:]
    return proc.stdout, proc.stderr, elapsed


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    """The straight beam's model, modes and road with arrays for one 60 km/h crossing."""
    sc = load_scenario("straight-beam").with_speeds([60.0])
    bridge, vehicle = sc.bridge.build(), sc.vehicle.build()
    lo, hi = road_extent(sc, bridge.deck_length, vehicle.length)
    profile = sc.road.build_profile(length=hi - lo, x_start=lo, rng=sc.rng("road"))
    result = RunResult(scenario=sc, runs=(speed_run(60.0, 200, n_spans=1, n_stations=1),),
                       bridge_modes=bridge.modes(6), vehicle_modes=vehicle_modes(vehicle),
                       version=__version__, seed=sc.seed, bridge=bridge, profile=profile)
    out = tmp_path_factory.mktemp("report") / "out"
    store.write_run(result, out, command=["test"])
    return out


def test_report_renders_in_headless_chromium_with_the_key_numbers(folder, tmp_path):
    """No JavaScript error, the load marker set, and the numbers of summary.json in the DOM:
    the first bridge frequency, the span maximum of Table 5, the DAF and the code factor."""
    dom, log, elapsed = browse(folder / "report.html", tmp_path / "profile", "--dump-dom")
    console = [ln for ln in log.splitlines() if ":CONSOLE" in ln or "Uncaught" in ln]
    assert console == []
    assert 'data-rendered="yes"' in dom
    summary = json.loads((folder / "summary.json").read_text())
    f1 = summary["bridge_modes"][0]["frequency_hz"]
    m_last = summary["runs"][0]["iterations"][-1]["spans"][0]["max_positive_moment_kNm"]
    for text in (f"{f1:.2f}", f"{m_last:.0f}", "1.100", "1.265", "Trusted", "IRI 4.10 m/km",
                 "Iteration record", "data:image/png;base64,", "Provenance"):
        assert text in dom, text
    assert elapsed < 60


def test_report_screenshot_on_a_laptop_and_a_phone(folder, tmp_path):
    for name, size in (("laptop.png", "1280,2000"), ("phone.png", "390,1600")):
        shot = tmp_path / name
        browse(folder / "report.html", tmp_path / f"profile-{name}", f"--window-size={size}",
               f"--screenshot={shot}")
        assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 10_000


def test_report_is_self_contained_and_rebuilt_by_the_cli(folder, capsys):
    page = (folder / "report.html").read_text()
    for external in ("http://", "https://", "<link", "src=\"figures/"):
        assert external not in page
    assert page.count("<figure") == len(list((folder / "figures").glob("*.png")))
    (folder / "report.html").unlink()
    assert main(["report", str(folder)]) == 0
    assert (folder / "report.html").read_text() == page  # the same page from the files
    assert capsys.readouterr().out.strip().endswith("report.html")


def test_report_cli_rejects_a_folder_without_a_summary(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    assert capsys.readouterr().err.startswith("error: folder = ")


def test_optional_sections_appear_with_their_data(folder):
    """Envelopes, reactions, comfort and fatigue sections appear only when the summary has them."""
    base = read_folder(folder)
    page = render(base)
    for ident in ("envelopes", "reactions", "comfort", "fatigue"):
        assert f'id="{ident}"' not in page and f'href="#{ident}"' not in page
    summary = json.loads(json.dumps(base.summary))
    run = summary["runs"][0]
    run["spans"][0].update(max_acceleration_m_s2=0.42, max_shear_kN=321.0)
    run["supports"] = [{"name": "E1", "max_reaction_kN": 250.0, "min_reaction_kN": 12.0}]
    run["vehicle"] = {"weighted_rms_acceleration_m_s2": 0.55}
    run["fatigue"] = [{"station": 15.0, "m": 5.0, "factor": 1.07}]
    page = render(ReportInputs(summary, base.provenance, base.scenario_toml, {}))
    for ident in ("envelopes", "reactions", "comfort", "fatigue"):
        assert f'id="{ident}"' in page
        assert f'href="#{ident}"' in page          # and the navigation links to it
    assert "a little uncomfortable to fairly uncomfortable" in page and "321" in page


def test_dict_table_columns_in_first_seen_order():
    t = dict_table("t", [{"a": 1, "b": 0.5}, {"b": None, "c": "x"}])
    assert t.columns == ("a", "b", "c") and t.rows == (("1", "0.5", "—"), ("—", "—", "x"))


def test_scenario_section_says_how_the_bridge_was_integrated_and_the_acceleration(folder):
    """The scenario section carries each run's bridge-integration line (summary.json
    runs[].bridge_integration) and the variable speed (analysis.acceleration_m_s2)."""
    base = read_folder(folder)
    summary = json.loads(json.dumps(base.summary))
    summary["runs"][0]["bridge_integration"] = ("bridge integration: complete modal Newmark "
                                                "(120 modes, exact for Rayleigh damping)")
    toml = base.scenario_toml.replace("acceleration_m_s2 = 0.0", "acceleration_m_s2 = -2.5")
    assert toml != base.scenario_toml            # the stored scenario has every key
    page = render(ReportInputs(summary, base.provenance, toml, {}))
    assert "<dt>bridge integration</dt><dd>complete modal Newmark (120 modes" in page
    assert "<dt>acceleration [m/s²]</dt><dd>-2.5 (braking from the deck entry)</dd>" in page
    page = render(ReportInputs(base.summary, base.provenance, base.scenario_toml, {}))
    assert "<dd>0 (constant speed)</dd>" in page


def test_a_report_of_span_outputs_says_the_envelopes_and_reactions_were_not_recorded():
    """With ``analysis.outputs = 'spans'`` the summary has no deck envelopes or supports: the
    report says so under the envelopes' heading instead of leaving the section out; with
    them recorded it shows the tables, without that note."""
    from bridgedyn.results.report import _optional_sections

    def summary(outputs, supports):
        return {"runs": [{"speed_kmh": 60.0, "spans": [{"span": 1}], "supports": supports,
                          "iterations": [{"outputs": "none"}, {"outputs": outputs}]}]}

    html = "".join(_optional_sections(summary("spans", [])))
    assert 'id="envelopes"' in html and "Not recorded at 60 km/h" in html
    assert "analysis.outputs = 'spans'" in html
    full = "".join(_optional_sections(summary("all", [{"name": "E1", "max_vertical_kN": 1.0}])))
    assert "Not recorded" not in full and 'id="reactions"' in full
