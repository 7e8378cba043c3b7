"""Recording only what is asked (issue 14 item 1): ``analysis.recorded_iterations`` and
``analysis.outputs``.

Reference for every equality: the same run with everything recorded
(``recorded_iterations = "all"``, ``outputs = "all"``) on the same prepared bridge. The
iteration loop is the same either way (an iteration decides before its transient whether
it is the last); the read-outs that drive eq. 9 come from the same modal recurrence, so
the contact forces of every iteration are equal bit for bit, and so are the recorded
outputs of the first and the last iteration.
"""

import dataclasses
import json
import re

import numpy as np
import pytest

from bridgedyn.errors import InputError
from bridgedyn.inputs.scenario import load_scenario
from bridgedyn.run import prepare_bridge, run_scenario

SPANS = ("span_max_displacement", "span_max_positive_moment", "span_min_moment",
         "span_max_torsion")


def arrays(obj, prefix="", out=None):
    """Every array (and number) of a record, by dotted path (as compare_paper_case walks)."""
    out = {} if out is None else out
    if obj is None:
        return out
    if isinstance(obj, np.ndarray):
        out[prefix] = obj
    elif isinstance(obj, (bool, int, float, str)):
        out[prefix] = np.asarray(obj)
    elif isinstance(obj, (tuple, list)):
        for i, x in enumerate(obj):
            arrays(x, f"{prefix}[{i}]", out)
    elif dataclasses.is_dataclass(obj):
        for f in dataclasses.fields(obj):
            arrays(getattr(obj, f.name), f"{prefix}.{f.name}", out)
    return out


@pytest.fixture(scope="module")
def beam_runs():
    """The straight-beam example at 80 km/h (3 iterations, modal integrator), recorded
    three ways on one prepared bridge: everything, the default, the study's choice."""
    sc = load_scenario("straight-beam").with_speeds([80.0]).with_analysis(integrator="modal")
    bridge = prepare_bridge(sc)
    return {name: run_scenario(sc.with_analysis(**kw), bridge=bridge).runs[0]
            for name, kw in (("all", {"recorded_iterations": "all"}), ("default", {}),
                             ("study", {"recorded_iterations": "last", "outputs": "spans"}))}


@pytest.mark.parametrize(("key", "value", "allowed"), [
    ("recorded_iterations", "middle", "'first and last', 'all' or 'last'"),
    ("outputs", "none", "'all' or 'spans'")])
def test_a_bad_recording_option_names_the_key_the_value_and_what_is_allowed(key, value,
                                                                             allowed):
    sc = load_scenario("straight-beam")
    with pytest.raises(InputError) as err:
        sc.with_analysis(**{key: value})
    assert str(err.value) == f"analysis.{key} = {value!r}: Input should be {allowed}"


def test_the_defaults_record_the_first_and_the_last_iteration_and_all_outputs():
    from bridgedyn.coupling import AnalysisOptions

    rec = AnalysisOptions().recording
    assert (rec.iterations, rec.outputs) == ("first and last", "all")
    assert [rec.records(j, j == 4) for j in (1, 2, 3, 4)] == [True, False, False, True]
    assert load_scenario("straight-beam").analysis.to_options().recording == rec


def test_intermediate_iterations_are_read_out_only_first_and_last_equal_all(beam_runs):
    """Default vs "all": iterations 1 and 3 equal bit for bit in every array; iteration 2
    has NaN span maxima and no histories or envelopes, and the same contact forces."""
    full, run = beam_runs["all"], beam_runs["default"]
    assert len(run.iterations) == len(full.iterations) == 3
    assert [it.outputs for it in run.iterations] == ["all", "none", "all"]
    for j in (0, 2):
        a, b = arrays(full.iterations[j]), arrays(run.iterations[j])
        assert a.keys() == b.keys()
        for k in a:
            np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    mid, ref = run.iterations[1], full.iterations[1]
    assert not mid.recorded
    assert all(np.isnan(getattr(mid, f)).all() for f in SPANS)
    assert mid.histories is None and mid.deck_envelopes is None
    assert mid.support_reactions is None and mid.pier_responses is None
    for f in ("contact_forces", "road_under_wheels", "deck_forces", "spectrum_amplitude"):
        np.testing.assert_array_equal(getattr(mid, f), getattr(ref, f))
    for f in ("daf_displacement", "daf_moment", "daf_negative_moment", "daf_torsion"):
        np.testing.assert_array_equal(getattr(run, f), getattr(full, f))


def test_span_outputs_equal_the_complete_record_and_leave_the_rest_absent(beam_runs):
    """outputs = "spans", last iteration only: its span maxima and station histories equal
    those of the complete record (1e-12 relative: the same modal states, fewer output
    rows); deck envelopes, reactions, piers and accelerations are None, not zero."""
    full, run = beam_runs["all"].final, beam_runs["study"].final
    assert [it.outputs for it in beam_runs["study"].iterations] == ["none", "none", "spans"]
    for f in SPANS:
        np.testing.assert_allclose(getattr(run, f), getattr(full, f), rtol=1e-12, atol=0)
    for f in ("vertical_displacement", "lateral_displacement", "moment_vertical",
              "moment_lateral", "torsion", "shear_vertical"):
        a, b = getattr(full.histories, f), getattr(run.histories, f)
        assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(a)), f
    assert run.histories.vertical_acceleration is None
    assert run.deck_envelopes is None and run.support_reactions is None
    assert run.pier_responses is None


@pytest.mark.parametrize("integrator", ["modal", "newmark"])
def test_the_coupled_method_records_its_one_iteration(integrator):
    """The coupled run has one iteration, always recorded (the last), with the outputs
    asked: "spans" gives the same span maxima as "all" (1e-12) and no deck envelopes, on
    the modal bridge (recorded after the loop) and on the full model (in the loop)."""
    sc = load_scenario("straight-beam").with_speeds([80.0]).with_analysis(
        method="coupled", integrator=integrator, recorded_iterations="last")
    bridge = prepare_bridge(sc)
    full = run_scenario(sc, bridge=bridge).runs[0].final
    spans = run_scenario(sc.with_analysis(outputs="spans"), bridge=bridge).runs[0].final
    assert (full.outputs, spans.outputs) == ("all", "spans")
    assert full.deck_envelopes is not None and spans.deck_envelopes is None
    for f in SPANS:
        np.testing.assert_allclose(getattr(spans, f), getattr(full, f), rtol=1e-12, atol=0)


def test_results_file_and_report_of_a_run_with_unrecorded_iterations(beam_runs, tmp_path):
    """results.nc: the intermediate iteration's rows NaN, each such variable and the group
    say which iterations were recorded; summary.json and report.html say "not recorded"
    (no NaN in the HTML)."""
    import dataclasses as dc

    from bridgedyn.results import store
    from bridgedyn.results.dataset import speed_dataset

    run = beam_runs["default"]
    ds = speed_dataset(run)
    assert json.loads(ds.attrs["recorded_iterations"]) == [1, 3]
    assert json.loads(ds.attrs["recorded_outputs"]) == {"1": "all", "2": "none", "3": "all"}
    v = ds["vertical_displacement"]
    assert json.loads(v.attrs["recorded_iterations"]) == [1, 3]
    assert np.isnan(v.values[1]).all() and np.isfinite(v.values[[0, 2]]).all()
    assert np.isnan(ds["span_max_displacement"].values[1]).all()
    assert "recorded_iterations" not in ds["contact_force"].attrs
    np.testing.assert_array_equal(ds["span_max_displacement"].values[2],
                                  run.final.span_max_displacement)

    sc = load_scenario("straight-beam").with_speeds([80.0]).with_analysis(integrator="modal")
    result = run_scenario(sc)
    result = dc.replace(result, runs=(run,))
    out = tmp_path / "out"
    store.write_run(result, out, figures=False, command=["test"])
    summary = json.loads((out / store.SUMMARY_FILE).read_text())
    assert [it["outputs"] for it in summary["runs"][0]["iterations"]] == ["all", "none", "all"]
    html = (out / store.REPORT_FILE).read_text()
    assert "not recorded (eq. 9 read-outs only)" in html
    assert re.search(r"\bnan\b", html, flags=re.IGNORECASE) is None


def test_figures_and_tables_of_a_run_recording_the_last_iteration_only(beam_runs):
    """With the first iteration not recorded, the station histories draw the last one (the
    first is in the legend as not recorded) and Table 5 says "not recorded" for it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from bridgedyn.results import figures, tables

    run = beam_runs["study"]
    fig = figures.station_histories(run, "moment")
    labels = [t.get_text() for t in fig.axes[-1].get_legend().get_texts()]
    assert "1st iteration: not recorded" in labels and "3rd iteration" in labels
    plt.close(fig)
    row = tables.table5([run], reference=False).rows[0]
    assert row[2:4] == (tables.NOT_RECORDED, tables.NOT_RECORDED)
    assert row[4] != tables.NOT_RECORDED


def test_the_console_says_which_iterations_recorded_the_bridge_outputs(beam_runs):
    """bridgedyn run's line: nothing when everything is recorded, else the iterations
    recorded per speed and the keys that chose them."""
    from types import SimpleNamespace

    from bridgedyn.cli.run import recording_lines

    sc = load_scenario("straight-beam")
    assert recording_lines(SimpleNamespace(runs=[beam_runs["all"]], scenario=sc)) == []
    study = sc.with_analysis(recorded_iterations="last", outputs="spans")
    (line,) = recording_lines(SimpleNamespace(runs=[beam_runs["study"]], scenario=study))
    assert line == ("bridge outputs recorded (span outputs only) in iteration(s) 3 of 3 at "
                    "80 km/h; the others ran for the eq. 9 read-outs only "
                    "(analysis.recorded_iterations = 'last', analysis.outputs = 'spans')")


def test_span_outputs_started_from_self_weight_equal_the_complete_record():
    """start_from = "self-weight" adds the self-weight outputs of the rows recorded: with
    outputs = "spans" the span maxima and histories equal those of "all" (1e-12)."""
    sc = load_scenario("straight-beam").with_speeds([60.0]).with_analysis(
        integrator="modal", start_from="self-weight", recorded_iterations="last")
    bridge = prepare_bridge(sc)
    full = run_scenario(sc, bridge=bridge).runs[0].final
    spans = run_scenario(sc.with_analysis(outputs="spans"), bridge=bridge).runs[0].final
    for f in SPANS:
        np.testing.assert_allclose(getattr(spans, f), getattr(full, f), rtol=1e-12, atol=0)
    a, b = full.histories.moment_vertical, spans.histories.moment_vertical
    assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(a))


def test_read_out_only_and_span_transients_keep_their_output_maps(monkeypatch):
    """The span outputs and the read-outs need the same DOFs (every deck DOF): their modal
    output maps (the residual flexibility, a K solve per loaded DOF) are solved once per
    bridge, not again at every switch between a read-out-only and a recorded transient."""
    from bridgedyn.solvers.modal_superposition import ModalSuperposition

    calls = []
    original = ModalSuperposition.residual_flexibility

    def counted(self, D, S):
        calls.append(D.size)
        return original(self, D, S)

    monkeypatch.setattr(ModalSuperposition, "residual_flexibility", counted)
    sc = load_scenario("straight-beam").with_speeds([80.0]).with_analysis(
        integrator="modal", recorded_iterations="last", outputs="spans")
    bridge = prepare_bridge(sc)
    first = run_scenario(sc, bridge=bridge).runs[0]
    n_first = len(calls)
    again = run_scenario(sc, bridge=bridge).runs[0]
    assert len(first.iterations) == 3 and 1 <= n_first <= 2
    assert len(calls) == n_first
    np.testing.assert_array_equal(again.final.span_max_displacement,
                                  first.final.span_max_displacement)
