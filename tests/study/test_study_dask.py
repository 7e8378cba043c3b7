"""Studies on a two-worker local Dask cluster of processes: stop, kill a worker, resume.

Done-when of issue 6: every run is present exactly once after a resume and
equals the same run done alone. The toy run (study_toy) is a real, seeded
Newmark computation, deterministic in (scenario, speed, seed); the same code on
the same machine gives the same floating-point numbers, so the comparison is
to 1e-12 relative.
"""

import os
import signal
import time

import numpy as np
import pytest
from study_toy import TOY_BASE, toy_load, toy_run

from bridgedyn.study import (
    consolidate,
    plan_study,
    read_run,
    run_alone,
    run_study,
    stored_indices,
)
from bridgedyn.study.store import SPAN_VALUES, run_file

distributed = pytest.importorskip("distributed")


class _Stop(Exception):
    pass


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as c:
        yield c


def _plan(n_speeds=4, replicates=3, **extra):
    study = {"base": TOY_BASE, "seed": 5, "replicates": replicates,
             "grid": {"analysis.speeds_kmh": list(np.linspace(30, 90, n_speeds))},
             "random": {"road.iri_m_per_km": {"kind": "uniform", "low": 1.0, "high": 4.0}},
             **extra}
    return plan_study(study, load=toy_load)


def _assert_complete_and_equal_to_alone(plan, out):
    assert stored_indices(out) == set(range(len(plan.runs)))
    ds = consolidate(out)
    assert list(ds["run"].values) == list(range(len(plan.runs)))  # each exactly once
    for spec in plan.runs:
        stored = read_run(run_file(out, spec.index))
        alone = run_alone(plan, spec.index, toy_run)
        assert stored["status"] == alone["status"] and stored["seed"] == spec.seed
        for k in SPAN_VALUES:
            np.testing.assert_allclose(stored[k], alone[k], rtol=1e-12)
            np.testing.assert_allclose(ds[k].sel(run=spec.index), alone[k], rtol=1e-12)


def _stopped_after(n_stored, plan, out, cluster, **kwargs):
    """Run the toy study and stop it (its progress callback raises) once ``n_stored`` runs
    are stored; the indices stored."""
    def stop(p):
        if p.done >= n_stored:
            raise _Stop

    with pytest.raises(_Stop):
        run_study(plan, out, scheduler=cluster.scheduler_address, progress=stop,
                  run_function=toy_run, **kwargs)
    return stored_indices(out)


def test_stop_part_way_then_resume_runs_each_run_exactly_once(cluster, tmp_path):
    plan = _plan()
    n = len(plan.runs)

    first = _stopped_after(5, plan, tmp_path, cluster)
    assert len(first) == 5
    assert not list((tmp_path / "runs").glob(".*"))  # no half-written file
    seen = []
    outcome = run_study(plan, tmp_path, scheduler=cluster.scheduler_address,
                        progress=seen.append, run_function=toy_run)
    assert (outcome.resumed, outcome.ran, outcome.lost) == (5, n - 5, 0)
    assert outcome.complete and seen[0].done == 5 and seen[-1].left == 0
    _assert_complete_and_equal_to_alone(plan, tmp_path)
    again = run_study(plan, tmp_path, scheduler=cluster.scheduler_address, run_function=toy_run)
    assert (again.resumed, again.ran) == (n, 0)


def test_failed_runs_are_recorded_with_reason_and_do_not_stop_the_study(cluster, tmp_path):
    base = {**TOY_BASE, "analysis": {"speeds_kmh": [40.0], "fail_above_kmh": 70.0}}
    plan = plan_study({"base": base, "seed": 1, "grid": {
        "analysis.speeds_kmh": [50, 80], "road.iri_m_per_km": [2.0, 9.0]}}, load=toy_load)
    outcome = run_study(plan, tmp_path, scheduler=cluster.scheduler_address,
                        run_function=toy_run)
    assert (outcome.ran, outcome.failed, outcome.not_converged) == (4, 2, 1)
    ds = consolidate(tmp_path)
    status = dict(zip(ds["run"].values.tolist(), ds["status"].values.tolist(), strict=True))
    assert status == {0: "ok", 1: "not-converged", 2: "failed", 3: "failed"}
    assert "toy failure above 70" in str(ds["reason"].sel(run=2).values)
    assert np.isnan(ds["daf_moment"].sel(run=2).values).all()


def test_other_study_in_same_folder_is_refused(cluster, tmp_path):
    from bridgedyn.errors import InputError

    run_study(_plan(n_speeds=1, replicates=1), tmp_path, scheduler=cluster.scheduler_address,
              run_function=toy_run)
    with pytest.raises(InputError, match="another study"):
        run_study(_plan(n_speeds=2, replicates=1), tmp_path,
                  scheduler=cluster.scheduler_address, run_function=toy_run)


def test_killed_worker_loses_no_run(tmp_path):
    """SIGKILL one of two worker processes mid-study: Dask reruns its tasks elsewhere.

    The toy tasks wait at a gate (files, see study_toy.wait_at_gate): the worker is killed
    once tasks have started on both workers and before any finishes, so the test does not
    depend on how long a task takes."""
    import threading

    gate = tmp_path / "gate"
    gate.mkdir()
    base = {**TOY_BASE, "analysis": {"speeds_kmh": [40.0], "gate_dir": str(gate)}}
    plan = plan_study({"base": base, "seed": 9, "replicates": 10}, load=toy_load)
    out = tmp_path / "study"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as c, distributed.Client(c) as client:
        pids = list(client.run(os.getpid).values())
        killed = []

        def kill_when_both_run():
            started = lambda pid: any(gate.glob(f"started-{pid}-*"))  # noqa: E731
            while not all(started(p) for p in pids):
                time.sleep(0.01)
            os.kill(pids[0], signal.SIGKILL)
            killed.append(pids[0])
            (gate / "open").touch()

        watcher = threading.Thread(target=kill_when_both_run, daemon=True)
        watcher.start()
        outcome = run_study(plan, out, scheduler=c.scheduler_address, run_function=toy_run)
        watcher.join(timeout=60)
    assert killed
    # A run lost for good (KilledWorker) is left for the resume; then all are there.
    if not outcome.complete:
        run_study(plan, out, run_function=toy_run, n_workers=1)
    _assert_complete_and_equal_to_alone(plan, out)


def test_stop_in_the_middle_of_a_task_then_resume_runs_the_rest_once(cluster, tmp_path):
    """Several runs per task (4): the study stops after 6 stored runs, so one task had
    stored part of its runs; the resume (with other task boundaries, 5 runs a task) runs
    only the runs not stored, each once, and every run equals the run made alone."""
    plan = _plan(n_speeds=4, replicates=4)
    n = len(plan.runs)

    # 6 is not a whole number of tasks: one task had stored part of its runs
    assert len(_stopped_after(6, plan, tmp_path, cluster, runs_per_task=4)) == 6
    outcome = run_study(plan, tmp_path, scheduler=cluster.scheduler_address,
                        run_function=toy_run, runs_per_task=5)
    assert (outcome.resumed, outcome.ran, outcome.lost) == (6, n - 6, 0) and outcome.complete
    _assert_complete_and_equal_to_alone(plan, tmp_path)


def test_a_failing_run_loses_none_of_the_other_runs_of_its_task(cluster, tmp_path):
    """Every run in one task; the runs above 70 km/h raise: each is stored as failed with
    its reason, the others of the same task are stored as computed (equal to alone)."""
    base = {**TOY_BASE, "analysis": {"speeds_kmh": [40.0], "fail_above_kmh": 70.0}}
    plan = plan_study({"base": base, "seed": 2, "replicates": 2,
                       "grid": {"analysis.speeds_kmh": [50, 80, 60, 90]}}, load=toy_load)
    outcome = run_study(plan, tmp_path, scheduler=cluster.scheduler_address,
                        run_function=toy_run, runs_per_task=len(plan.runs))
    assert (outcome.ran, outcome.failed, outcome.lost) == (8, 4, 0)
    for spec in plan.runs:
        stored = read_run(run_file(tmp_path, spec.index))
        if spec.speed_kmh > 70:
            assert stored["status"] == "failed" and "toy failure above 70" in stored["reason"]
        else:
            assert stored["status"] == "ok"
            alone = run_alone(plan, spec.index, toy_run)
            for k in SPAN_VALUES:
                np.testing.assert_allclose(stored[k], alone[k], rtol=1e-12)


def test_runs_per_task_chosen_from_the_runs_duration(cluster, tmp_path):
    """Default: one run a task until records arrive, then up to TASK_TARGET_S of runs a
    task, shared into at least TAIL_TASKS_PER_THREAD tasks per thread at the end (the
    toy run takes milliseconds, so the tail rule decides); every run submitted once."""
    from bridgedyn.study.execute import IN_FLIGHT_PER_THREAD

    plan = _plan(n_speeds=8, replicates=5)
    sizes = []
    with distributed.Client(cluster) as client:
        submit = client.submit

        def spy(fn, payloads, *args, **kwargs):
            sizes.append(len(payloads))
            return submit(fn, payloads, *args, **kwargs)

        client.submit = spy
        outcome = run_study(plan, tmp_path, scheduler=client, run_function=toy_run)
    assert outcome.complete and sum(sizes) == len(plan.runs) == 40
    first = 2 * IN_FLIGHT_PER_THREAD                   # the tasks submitted before any record
    assert sizes[:first] == [1] * first
    assert max(sizes) > 1 and len(sizes) < len(plan.runs)
    assert sizes[-1] == 1                              # the last tasks are short
    assert stored_indices(tmp_path) == set(range(len(plan.runs)))


def test_choose_runs_per_task():
    """Hand-checked values of the rule (TASK_TARGET_S = 1 s, TAIL_TASKS_PER_THREAD = 2)."""
    from bridgedyn.study.execute import choose_runs_per_task

    assert choose_runs_per_task(None, 1000, 2) == 1        # no record yet
    assert choose_runs_per_task(0.25, 1000, 2) == 4        # 1 s / 0.25 s
    assert choose_runs_per_task(3.0, 1000, 2) == 1         # a run longer than the target
    assert choose_runs_per_task(0.25, 12, 2) == 3          # 12 runs into 2 x 2 tasks
    assert choose_runs_per_task(0.25, 3, 2) == 1
    assert choose_runs_per_task(0.0, 10_000, 1) == 1000    # the 1 ms floor (the driver
    # measures only runs that did not fail: a bad sample or a quick failure is no measure)


def test_runs_per_task_must_be_a_positive_integer(tmp_path):
    from bridgedyn.errors import InputError

    with pytest.raises(InputError, match="runs_per_task"):
        run_study(_plan(n_speeds=1, replicates=1), tmp_path, run_function=toy_run,
                  runs_per_task=0)


def test_a_run_that_kills_its_worker_loses_only_itself_not_its_task(tmp_path):
    """One task of 6 runs, one of which kills its worker process (SIGKILL, as a crash or
    the memory limit would). The task is lost (KilledWorker: no retry allowed here); its
    runs are then submitted again one a task, so the 5 others are stored (equal to alone)
    and only the killer is lost, left for the next resume. One task in flight: a task
    waiting on the dying worker would be lost with it (Dask's allowed failures, which
    would retry it, are 0 here)."""
    import dask

    base = {**TOY_BASE, "analysis": {"speeds_kmh": [40.0], "crash_at_kmh": 70.0}}
    plan = plan_study({"base": base, "seed": 4, "replicates": 1,
                       "grid": {"analysis.speeds_kmh": [40, 50, 60, 70, 80, 90]}},
                      load=toy_load)
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}), \
            distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                     dashboard_address=":0") as c:
        outcome = run_study(plan, tmp_path, scheduler=c.scheduler_address,
                            run_function=toy_run, runs_per_task=len(plan.runs), max_in_flight=1)
    assert (outcome.ran, outcome.failed, outcome.lost) == (5, 0, 1)
    killer = [spec.index for spec in plan.runs if spec.speed_kmh == 70.0]
    assert stored_indices(tmp_path) == set(range(len(plan.runs))) - set(killer)
    for spec in plan.runs:
        if spec.index not in killer:
            alone = run_alone(plan, spec.index, toy_run)
            stored = read_run(run_file(tmp_path, spec.index))
            for k in SPAN_VALUES:
                np.testing.assert_allclose(stored[k], alone[k], rtol=1e-12)
