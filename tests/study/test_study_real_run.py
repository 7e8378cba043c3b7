"""The default run function: reduction of a SpeedRun, and the end-to-end run on examples."""

import os

import numpy as np
import pytest

from bridgedyn.coupling.results import IterationRecord, SpeedRun, StationHistories
from bridgedyn.study.execute import _histories, _speed_run_values


def _speed_run(n_t=101):
    t = np.linspace(0.0, 2.0, n_t)
    hist = StationHistories(stations=np.array([15.0, 45.0]),
                            vertical_displacement=np.vstack([np.sin(t), np.cos(t)]),
                            lateral_displacement=np.zeros((2, n_t)),
                            moment_vertical=np.vstack([10 * t, 20 * t]),
                            moment_lateral=np.zeros((2, n_t)), torsion=np.zeros((2, n_t)))
    it = [IterationRecord(index=i, deviation_percent=None if i == 1 else 5.0 / i,
                          road_under_wheels=np.zeros((6, n_t)), contact_forces=np.zeros((6, n_t)),
                          condensed=None, deck_forces=np.zeros((6, n_t)),
                          spectrum_frequency_hz=np.zeros(3), spectrum_amplitude=np.zeros(3),
                          histories=hist, span_max_displacement=np.array([0.01, 0.02]) * i,
                          span_max_positive_moment=np.array([100.0, 200.0]) * i,
                          span_min_moment=np.zeros(2), span_max_torsion=np.zeros(2))
          for i in (1, 2)]
    return SpeedRun(speed_kmh=60.0, speed=60 / 3.6, dt=0.02, t=t, cm_station=t,
                    wheel_stations=np.zeros((6, n_t)), iterations=tuple(it), converged=False,
                    warnings=("did not converge in 2 iterations",),
                    crawl_span_max_displacement=np.array([0.015, 0.03]),
                    crawl_span_max_positive_moment=np.array([150.0, 300.0]),
                    daf_displacement=np.array([1.33, 1.33]), daf_moment=np.array([1.2, 1.3]),
                    method="iterative")


def test_record_keeps_the_last_iteration_and_the_dafs():
    rec = _speed_run_values(_speed_run())
    np.testing.assert_array_equal(rec["span_max_displacement"], [0.02, 0.04])
    np.testing.assert_array_equal(rec["span_max_positive_moment"], [200.0, 400.0])
    np.testing.assert_array_equal(rec["daf_moment"], [1.2, 1.3])
    assert rec["converged"] is False and rec["n_iterations"] == 2
    assert rec["deviation_percent"] == pytest.approx(2.5)
    assert rec["warnings"] == ["did not converge in 2 iterations"]


def test_decimated_histories_are_true_samples_including_both_ends():
    run = _speed_run()
    h = _histories(run, 11)
    assert h["history_displacement"].shape == (2, 11)
    np.testing.assert_array_equal(h["history_time"], run.t[::10])
    np.testing.assert_array_equal(h["history_moment"][1], 20 * run.t[::10])


def test_run_one_on_straight_beam_is_repeatable_and_seed_dependent():
    """The same (scenario, speed, seed) gives the same numbers; another seed another road."""
    from bridgedyn.study import plan_study, run_alone

    plan = plan_study({"base": "straight-beam", "seed": 1, "replicates": 2,
                       "overrides": {"analysis.integrator": "modal"},
                       "grid": {"analysis.speeds_kmh": [60]}})
    a, b = run_alone(plan, 0), run_alone(plan, 0)
    other = run_alone(plan, 1)
    assert a["status"] == "ok", a.get("reason")
    np.testing.assert_array_equal(a["daf_moment"], b["daf_moment"])
    assert not np.allclose(a["daf_moment"], other["daf_moment"], rtol=1e-9)
    # One span; a DAF of a 30 m span under a 3C truck on an IRI 4.1 road is near 1.
    assert a["daf_moment"].shape == (1,) and 0.8 < a["daf_moment"][0] < 2.0


def test_study_of_straight_beam_on_two_workers_equals_runs_alone(tmp_path):
    """The default run function on a local two-process cluster, stored runs == runs alone."""
    from bridgedyn.study import plan_study, read_run, run_alone, run_study
    from bridgedyn.study.store import run_file

    plan = plan_study({"base": "straight-beam", "seed": 4,
                       "overrides": {"analysis.integrator": "modal"},
                       "grid": {"analysis.speeds_kmh": [50, 90]}})
    outcome = run_study(plan, tmp_path, n_workers=2)
    assert outcome.complete and outcome.failed == 0
    for spec in plan.runs:
        stored, alone = read_run(run_file(tmp_path, spec.index)), run_alone(plan, spec.index)
        for k in ("daf_moment", "daf_displacement", "span_max_positive_moment"):
            # Same code, same inputs, same machine: the same floating-point numbers.
            np.testing.assert_allclose(stored[k], alone[k], rtol=1e-12)


@pytest.mark.slow
def test_paper_bridge_speed_study_one_command(tmp_path, capsys):
    """Issue 6 done-when: the paper's bridge, 20-100 km/h x 20 roads, one command, then the
    DAF-speed figure with bands. 180 runs of the iterative method (modal superposition)."""
    from bridgedyn.cli import main

    status = main(["study", "anhanguera-speeds", "--out", str(tmp_path / "out")])
    assert status in (0, 1), capsys.readouterr().err
    assert "180 runs planned" in capsys.readouterr().out
    assert main(["study-report", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / "report" / "daf-speed-moment.png").stat().st_size > 10_000


def test_run_one_records_what_run_scenario_records():
    """run_one records the last iteration's span outputs only (STUDY_RECORDING); reference:
    the record reduced from run_scenario of the same scenario with everything recorded
    (the defaults), fresh bridge. Every value equal to 1e-12 relative (span maxima, DAFs,
    the decimated histories), the counts and the warnings equal."""
    from bridgedyn.inputs.scenario import load_scenario
    from bridgedyn.run import run_scenario
    from bridgedyn.study import plan_study
    from bridgedyn.study.execute import run_one

    plan = plan_study({"base": "straight-beam", "seed": 3,
                       "overrides": {"analysis.integrator": "modal"},
                       "grid": {"analysis.speeds_kmh": [70]}})
    spec = plan.runs[0]
    data = {**plan.scenario(spec), "seed": spec.seed}
    rec = run_one(plan.scenario(spec), spec.speed_kmh, spec.seed, history_points=64)
    run = run_scenario(load_scenario(data).with_speeds([spec.speed_kmh])).runs[0]
    ref = {**_speed_run_values(run), **_histories(run, 64)}
    assert run.final.outputs == "all" and len(run.iterations) >= 2
    assert rec.keys() == ref.keys()
    for k, a in ref.items():
        b = rec[k]
        if isinstance(a, np.ndarray):
            assert a.shape == b.shape, k
            assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(a)), k
        elif isinstance(a, float):
            assert b == pytest.approx(a, rel=1e-12), k
        else:
            assert a == b, k


def test_local_workers_keep_glibc_allocator_thresholds(monkeypatch):
    """Dask's nanny default MALLOC_TRIM_THRESHOLD_=65536 makes every array above 128 KiB a
    fresh mmap (measured: a paper-case run 0.93-1.09 s instead of 0.64-0.65 s); the local
    cluster's workers start without it, with one BLAS thread."""
    from distributed import Client

    from bridgedyn.study.execute import local_cluster

    # Another cluster of this process may have set it in os.environ (the nanny exports its
    # pre-spawn environment to its own process), which a new worker would inherit.
    monkeypatch.delenv("MALLOC_TRIM_THRESHOLD_", raising=False)
    # A run function of the user's (run_scenario's default threads) takes one thread too.
    monkeypatch.delenv("BRIDGEDYN_THREADS", raising=False)
    with local_cluster(1) as cluster, Client(cluster) as client:
        env = client.run(lambda: {k: os.environ.get(k) for k in
                                  ("MALLOC_TRIM_THRESHOLD_", "OPENBLAS_NUM_THREADS",
                                   "BRIDGEDYN_THREADS")})
    (worker_env,) = env.values()
    assert worker_env == {"MALLOC_TRIM_THRESHOLD_": None, "OPENBLAS_NUM_THREADS": "1",
                          "BRIDGEDYN_THREADS": "1"}


def test_local_cluster_does_its_book_keeping_less_often():
    """LOCAL_CLUSTER_CONFIG reaches the scheduler and the worker processes (through their
    nanny): the event-loop check every 1 s instead of 20 ms, no statistical profiler."""
    import dask
    from distributed import Client

    from bridgedyn.study.execute import local_cluster

    with local_cluster(1) as cluster, Client(cluster) as client:
        worker = client.run(lambda dask_worker: (
            dask_worker._tick_interval,
            dask.config.get("distributed.worker.profile.enabled"),
            dask.config.get("distributed.worker.memory.monitor-interval")))
        scheduler_tick = client.run_on_scheduler(lambda dask_scheduler:
                                                 dask_scheduler._tick_interval)
    assert list(worker.values()) == [(1.0, False, "1s")]
    assert scheduler_tick == 1.0


def test_a_study_run_takes_one_thread_whatever_bridgedyn_threads_says(monkeypatch):
    """A study's parallelism is its workers': run_one runs run_scenario's kernels on
    STUDY_THREADS (1) threads even where BRIDGEDYN_THREADS asks for 2 (what run_scenario
    itself would take: checked first), and restores the caller's count after."""
    import importlib

    from bridgedyn import threads as th
    from bridgedyn.study import plan_study
    from bridgedyn.study.execute import STUDY_THREADS, run_one

    if th.max_threads() < 2:
        pytest.skip("numba has one thread here")
    # The module, not bridgedyn.run (the package's name for run_scenario).
    run_module = importlib.import_module("bridgedyn.run")
    seen = []
    original = run_module._run_speeds

    def spy(*args, **kwargs):
        seen.append(th.kernel_threads())
        return original(*args, **kwargs)

    monkeypatch.setenv("BRIDGEDYN_THREADS", "2")
    monkeypatch.setattr(run_module, "_run_speeds", spy)
    plan = plan_study({"base": "straight-beam", "seed": 3,
                       "overrides": {"analysis.integrator": "modal"},
                       "grid": {"analysis.speeds_kmh": [70]}})
    spec = plan.runs[0]
    with th.numba_threads(2):          # the caller's own count
        run_module.run_scenario(load_scenario_for(plan, spec), threads=None)
        assert seen == [2]             # the variable's, without the study
        run_one(plan.scenario(spec), spec.speed_kmh, spec.seed)
        assert seen == [2, STUDY_THREADS] == [2, 1]
        assert th.kernel_threads() == 2


def load_scenario_for(plan, spec):
    """The scenario of one planned run, as run_one builds it."""
    from bridgedyn.inputs.scenario import load_scenario

    return load_scenario({**plan.scenario(spec), "seed": spec.seed}).with_speeds(
        [spec.speed_kmh])
