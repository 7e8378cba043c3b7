"""Run a study on Dask: independent tasks, reduced on the worker, stored as they arrive.

Each Dask task runs a few runs (:func:`choose_runs_per_task`: enough that a task lasts about
:data:`TASK_TARGET_S`, so that the scheduler's and the client's cost per task is a small
part of it). The worker computes each run and reduces it to a small record (per-span
maxima, DAFs, convergence, optional decimated histories), so the client holds only
records in flight and its memory does not grow with the number of runs. The client
writes each record to its own file as it arrives (:mod:`bridgedyn.study.store`) and
keeps a bounded number of tasks in flight. Starting the same study again on the same
folder runs only the runs not yet stored.

A run function has the signature ``run_function(scenario_dict, speed_kmh,
seed) -> dict`` (and accepts ``history_points=N`` when the study keeps
histories). The dict it returns holds, per span, ``span_max_displacement``
[m, downward positive], ``span_max_positive_moment`` [kN·m],
``daf_displacement`` and ``daf_moment``; ``converged`` (bool),
``n_iterations``, ``deviation_percent`` and ``warnings``; optionally
``history_time`` [s], ``history_stations`` [m], ``history_displacement`` [m]
and ``history_moment`` [kN·m] of shape (n_stations, n_points). An exception
raised by the run function makes the run *failed*, recorded with its reason;
it does not stop the study, nor lose the other runs of its task.
"""

from __future__ import annotations

import operator
import os
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bridgedyn.errors import InputError
from bridgedyn.study.plan import RunSpec, StudyPlan, plan_study
from bridgedyn.study.store import SPAN_VALUES, consolidate, open_store, stored_indices, write_run
from bridgedyn.threads import SINGLE_THREAD_ENV, THREADS_ENV

RunFunction = Callable[..., dict[str, Any]]

#: Environment of the local workers' allocator: Dask's nanny sets
#: ``MALLOC_TRIM_THRESHOLD_=65536`` by default, which also freezes glibc's mmap threshold at
#: 128 KiB, so every array of a run above it is a fresh mmap, zero-filled page by page, and
#: unmapped when freed: a paper-case run took 0.93-1.09 s with it against 0.64-0.65 s
#: without (the same process, 30 runs, median). None unsets it (Dask's convention); a value
#: the user sets in the environment is kept.
WORKER_MALLOC_ENV: dict[str, str | None] = {"MALLOC_TRIM_THRESHOLD_": None}

#: Dask settings of the local cluster: its servers' periodic book-keeping, which a study
#: does not use, less often. Each setting is monitoring only: the event-loop blockage check
#: (default every 20 ms in the scheduler, each nanny and each worker), the dashboard's
#: statistical profiler (a thread sampling the worker's stack every 10 ms), the memory
#: monitor (every 100 ms in a worker and its nanny; it still pauses, spills or restarts a
#: worker, within 1 s) and the host monitor (every 500 ms). Measured: an idle cluster of
#: 2 workers used 9 % of a core with Dask's defaults, 1.3 % with these; a study of the
#: paper's bridge on 2 workers (benchmarks/bench_study.py, CPU times, other sessions
#: running) spent 84-94 % of its CPU in the runs with the defaults, 97.3-97.7 % with these
#: (docs/studies.md, Benchmark).
LOCAL_CLUSTER_CONFIG: dict[str, Any] = {
    "distributed.admin.tick.interval": "1s",
    "distributed.worker.profile.enabled": False,
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.admin.system-monitor.interval": "2s",
}

#: What :func:`run_one` records of a run: the last iteration's span outputs and station
#: histories only (its record is the same as with everything recorded, to round-off).
STUDY_RECORDING = {"recorded_iterations": "last", "outputs": "spans"}

#: Threads of one study run (:func:`bridgedyn.run.run_scenario`'s ``threads``): one per worker
#: thread, whatever ``BRIDGEDYN_THREADS`` says for single runs.
STUDY_THREADS = 1


@dataclass(frozen=True)
class StudyProgress:
    """Where a study stands: counts of runs (this session and before)."""

    total: int          #: runs in the plan
    done: int           #: runs stored (ok, not converged or failed), resumed ones included
    failed: int         #: runs stored as failed or not converged in this session
    left: int           #: runs not stored yet
    lost: int           #: runs whose worker died repeatedly; left for the next resume


@dataclass(frozen=True)
class StudyOutcome:
    """What :func:`run_study` did.

    Attributes
    ----------
    out_dir : Path
    total : int
        Runs in the plan.
    resumed : int
        Runs found already stored at the start (not run again).
    ran : int
        Runs stored in this session.
    failed : int
        Of those, runs that failed (exception or bad sample).
    not_converged : int
        Of those, runs that did not converge (stored, flagged).
    lost : int
        Runs not stored because their worker died repeatedly (run the same
        command again to do them).
    elapsed_s : float
        Wall time of this session [s].
    """

    out_dir: Path
    total: int
    resumed: int
    ran: int
    failed: int
    not_converged: int
    lost: int
    elapsed_s: float

    @property
    def complete(self) -> bool:
        """Every planned run is stored."""
        return self.resumed + self.ran == self.total


def _speed_run_values(run: Any) -> dict[str, Any]:
    last = run.iterations[-1]
    return {
        "span_max_displacement": np.asarray(last.span_max_displacement, float),
        "span_max_positive_moment": np.asarray(last.span_max_positive_moment, float),
        "daf_displacement": np.asarray(run.daf_displacement, float),
        "daf_moment": np.asarray(run.daf_moment, float),
        "converged": bool(run.converged),
        "n_iterations": len(run.iterations),
        "deviation_percent": last.deviation_percent,
        "warnings": [str(w) for w in run.warnings],
    }


def _histories(run: Any, n_points: int) -> dict[str, np.ndarray]:
    h = run.iterations[-1].histories
    # Sampled, not averaged: a point kept is a true value of the history.
    pick = np.unique(np.linspace(0, len(run.t) - 1, n_points).round().astype(int))
    return {"history_time": np.asarray(run.t)[pick],
            "history_stations": np.asarray(h.stations, float),
            "history_displacement": np.asarray(h.vertical_displacement)[:, pick],
            "history_moment": np.asarray(h.moment_vertical)[:, pick]}


def run_one(scenario_dict: dict[str, Any], speed_kmh: float, seed: int, *,
            history_points: int = 0) -> dict[str, Any]:
    """Run one scenario at one speed with one seed and reduce it to the study's record.

    The bridge is prepared once per process and kept for the next runs on it
    (:func:`bridgedyn.study.bridge_cache.cached_bridge`): a worker builds nothing for
    them but the run's own road, vehicle and transient. The run records only what the
    record holds (:data:`STUDY_RECORDING`: the last iteration's span outputs and station
    histories; the other iterations give the eq. 9 read-outs only).

    Parameters
    ----------
    scenario_dict : dict
        The scenario table (as read from TOML).
    speed_kmh : float
        Vehicle speed [km/h].
    seed : int
        Scenario seed (the road profile derives from it).
    history_points : int, optional
        Points of the decimated histories to keep (0: none).

    Returns
    -------
    dict
        The run record described in this module's docstring.
    """
    from bridgedyn.inputs.scenario import load_scenario
    from bridgedyn.run import run_scenario
    from bridgedyn.study.bridge_cache import cached_bridge

    data = dict(scenario_dict)
    data["seed"] = int(seed)
    scenario = load_scenario(data).with_speeds([float(speed_kmh)])
    # The record needs the last iteration's span maxima (and histories), not every
    # iteration's envelopes of every output: the same numbers, fewer recorded.
    scenario = scenario.with_analysis(**STUDY_RECORDING)
    # One thread: a study's parallelism is its workers' (each a core); threads inside a run
    # would compete with the other workers for the same cores.
    result = run_scenario(scenario, bridge=cached_bridge(scenario), threads=STUDY_THREADS)
    run = result.runs[0]
    rec = _speed_run_values(run)
    if history_points > 0:
        rec.update(_histories(run, history_points))
    return rec


def _run_task(payload: dict[str, Any], run_function: RunFunction) -> dict[str, Any]:
    """The worker's side of one run: compute, reduce, and catch any failure."""
    rec = {k: payload[k] for k in ("index", "speed_kmh", "seed", "replicate", "values")}
    t0 = time.perf_counter()
    if payload["bad_sample"]:
        rec.update(status="failed", reason=payload["bad_sample"], elapsed_s=0.0)
        return rec
    kwargs = {"history_points": payload["history_points"]} if payload["history_points"] else {}
    try:
        out = run_function(payload["scenario"], payload["speed_kmh"], payload["seed"], **kwargs)
        missing = [k for k in SPAN_VALUES if k not in out]
        if missing:
            msg = f"the run function returned no {', '.join(missing)}"
            raise KeyError(msg)
        rec.update(out)
        # A run function that does not say it converged is not trusted.
        rec["converged"] = bool(out.get("converged", False))
        warnings = "; ".join(map(str, out.get("warnings", ())))
        if not rec["converged"]:
            rec["status"], rec["reason"] = "not-converged", "did not converge: " + warnings
        elif warnings:
            # converged but not trusted (lift-off, coarse time step...): kept, not counted
            rec["status"], rec["reason"] = "warned", warnings
        else:
            rec["status"], rec["reason"] = "ok", ""
    except Exception as exc:  # a failed run is a result of the study, not its end
        rec.update(status="failed", reason=f"{type(exc).__name__}: {exc}"[:2000])
    rec["elapsed_s"] = time.perf_counter() - t0
    return rec


def _run_tasks(payloads: list[dict[str, Any]], run_function: RunFunction
               ) -> list[dict[str, Any]]:
    """The worker's side of one task: its runs in turn, one record each (a run that fails
    is recorded as failed by :func:`_run_task`; the others of the task are unaffected)."""
    return [_run_task(payload, run_function) for payload in payloads]


def _payload(plan: StudyPlan, spec: RunSpec) -> dict[str, Any]:
    return {"index": spec.index, "speed_kmh": spec.speed_kmh, "seed": spec.seed,
            "replicate": spec.replicate, "values": dict(spec.values),
            "bad_sample": spec.bad_sample, "scenario": plan.scenario(spec),
            "history_points": plan.study.keep.history_points}


def run_alone(plan: StudyPlan, index: int, run_function: RunFunction | None = None
              ) -> dict[str, Any]:
    """Run ``index`` of ``plan`` in this process, as the study would (to repeat one run)."""
    return _run_task(_payload(plan, plan.runs[index]), run_function or run_one)


@contextmanager
def local_cluster(n_workers: int | None = None) -> Iterator[Any]:
    """A local Dask cluster of single-threaded worker processes (one per core by default).

    BLAS is limited to one thread per worker (:data:`SINGLE_THREAD_ENV`, set
    before each worker process starts), so that n workers use n cores, the
    workers keep glibc's own allocator thresholds (:data:`WORKER_MALLOC_ENV`), a run in
    a worker takes one thread (``BRIDGEDYN_THREADS=1`` unless the user set it: whatever the
    run function) and the scheduler, nannies and workers do their periodic book-keeping
    less often (:data:`LOCAL_CLUSTER_CONFIG`).
    """
    import dask
    from distributed import LocalCluster

    n = n_workers or os.cpu_count() or 1
    environ = {**dask.config.get("distributed.nanny.pre-spawn-environ", {}), **SINGLE_THREAD_ENV,
               **WORKER_MALLOC_ENV}
    # A run's threads (any run_function's run_scenario): one per worker, unless the user chose.
    environ.setdefault(THREADS_ENV, os.environ.get(THREADS_ENV, "1"))
    # A nanny hands the configuration it was built with to its worker process.
    with dask.config.set({**LOCAL_CLUSTER_CONFIG,
                          "distributed.nanny.pre-spawn-environ": environ}), \
            LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                         dashboard_address=":0") as cluster:
        yield cluster


def check_cluster_choice(scheduler: Any, scheduler_file: Any, n_workers: int | None, *,
                         keys: tuple[str, str] = ("n_workers", "scheduler_file")) -> None:
    """Refuse a number of local workers with a scheduler, a scheduler given twice, or a
    scheduler file that does not exist.

    ``keys`` names the worker count and the scheduler file in the error (the command
    line's option names there).
    """
    if n_workers is not None and (scheduler is not None or scheduler_file is not None):
        raise InputError(keys[0], n_workers, "applies to the local cluster only (the "
                         "scheduler's own workers run the study)")
    if scheduler is not None and scheduler_file is not None:
        raise InputError(keys[1], str(scheduler_file), "give a scheduler or a scheduler "
                         "file, not both")
    if scheduler_file is not None and not Path(scheduler_file).is_file():
        # A client given a missing file waits for it to appear: refuse it before the study.
        raise InputError(keys[1], str(scheduler_file), "no such file: the file that `dask "
                         "scheduler --scheduler-file F` writes (docs/studies.md)")


@contextmanager
def _dask_client(scheduler: Any, scheduler_file: str | Path | None,
                 n_workers: int | None) -> Iterator[Any]:
    """A client of the cluster asked for: an existing client (used as it is), a cluster
    object or a scheduler's address, a scheduler file, or else a new local cluster."""
    from distributed import Client

    if isinstance(scheduler, Client):
        yield scheduler
        return
    if scheduler is None and scheduler_file is None:
        with local_cluster(n_workers) as cluster, Client(cluster) as client:
            yield client
        return
    try:
        client = Client(scheduler_file=str(scheduler_file)) if scheduler_file is not None \
            else Client(scheduler)
    except (OSError, ValueError) as exc:   # no scheduler there (TimeoutError is an OSError)
        key, value = ("scheduler_file", str(scheduler_file)) if scheduler_file is not None \
            else ("scheduler", str(scheduler))
        raise InputError(key, value, f"no Dask scheduler answers there ({exc}); start one "
                         "with `dask scheduler` (docs/studies.md)") from None
    with client:
        yield client


def _infrastructure_errors() -> tuple[type[BaseException], ...]:
    from concurrent.futures import CancelledError

    from distributed import KilledWorker
    from distributed.comm import CommClosedError

    return (KilledWorker, CancelledError, CommClosedError, TimeoutError)


def run_study(study: Any, out_dir: str | Path, *, scheduler: Any = None,
              scheduler_file: str | Path | None = None, n_workers: int | None = None,
              progress: Callable[[StudyProgress], None] | None = None,
              run_function: RunFunction | None = None,
              max_in_flight: int | None = None,
              runs_per_task: int | None = None) -> StudyOutcome:
    """Run (or resume) a study on Dask, storing every run as it arrives.

    Parameters
    ----------
    study : StudyPlan, StudyInput, dict or path
        The study; a plan is used as it is, anything else is planned with
        :func:`bridgedyn.study.plan.plan_study`.
    out_dir : str or Path
        Results folder. Runs already stored there are not run again.
    scheduler : str, Cluster or Client, optional
        Where to run: the address of a running Dask scheduler (``tcp://host:8786``),
        a cluster object (``dask_jobqueue.SLURMCluster(...)``, ``LocalCluster``) or a
        ``distributed.Client`` (used as it is, not closed). By default a local
        cluster of ``n_workers`` processes is started (docs/studies.md).
    scheduler_file : str or Path, optional
        The JSON file a scheduler wrote (``dask scheduler --scheduler-file F``),
        instead of ``scheduler``.
    n_workers : int, optional
        Worker processes of the local cluster (default: one per core), each
        single-threaded, BLAS included; not with ``scheduler`` or ``scheduler_file``.
    progress : callable, optional
        Called with a :class:`StudyProgress` at the start and after each
        stored run. An exception it raises stops the study cleanly (runs
        stored so far are kept).
    run_function : callable, optional
        Default :func:`run_one` (the end-to-end run). Must be importable on
        the workers (a module-level function).
    max_in_flight : int, optional
        Tasks submitted but not yet stored; default :data:`IN_FLIGHT_PER_THREAD` times
        the worker threads (asked again as workers join or leave), at least that many.
    runs_per_task : int, optional
        Runs computed by one Dask task (>= 1; the last task may have fewer). Default:
        chosen as the study runs (:func:`choose_runs_per_task`): one run per task until the
        first records say how long a run takes, then enough runs that a task lasts
        about :data:`TASK_TARGET_S`, fewer towards the end so that every worker has
        work until the last runs. The records are the same whatever the choice.

    Returns
    -------
    StudyOutcome
        Counts; ``out_dir/study.nc`` holds every stored run
        (:func:`bridgedyn.study.store.consolidate`).
    """
    check_cluster_choice(scheduler, scheduler_file, n_workers)
    if runs_per_task is not None:
        try:
            ok = not isinstance(runs_per_task, bool) and operator.index(runs_per_task) >= 1
        except TypeError:
            ok = False
        if not ok:
            raise InputError("runs_per_task", runs_per_task, "must be a whole number >= 1, or "
                             "None (chosen from the runs' duration)")
        runs_per_task = operator.index(runs_per_task)
    t0 = time.perf_counter()
    plan = study if isinstance(study, StudyPlan) else plan_study(study)
    out = open_store(out_dir, plan)
    have = stored_indices(out)
    todo = [r for r in plan.runs if r.index not in have]
    counts = {"ran": 0, "failed": 0, "not_converged": 0, "lost": 0}

    def report() -> None:
        if progress is not None:
            done = len(have) + counts["ran"]
            progress(StudyProgress(len(plan.runs), done, counts["failed"] + counts["not_converged"],
                                   len(plan.runs) - done, counts["lost"]))

    report()
    if todo:
        with _dask_client(scheduler, scheduler_file, n_workers) as client:
            _drive(client, plan, todo, out, run_function or run_one, max_in_flight,
                   runs_per_task, counts, report)
    consolidate(out)
    return StudyOutcome(out, len(plan.runs), len(have), counts["ran"], counts["failed"],
                        counts["not_converged"], counts["lost"], time.perf_counter() - t0)


#: Tasks in flight per worker thread: one running, the next waiting on the worker, and
#: as many again on their way, so that a worker never waits for the client's round trip.
IN_FLIGHT_PER_THREAD = 4
#: How often [s] the client asks the scheduler how many worker threads there are (a
#: cluster on a job queue grows and shrinks while the study runs).
_THREADS_EVERY_S = 2.0
#: Duration [s] of a task that :func:`choose_runs_per_task` aims at: the client, the scheduler
#: and the worker spend a few milliseconds of CPU on each task (submit, schedule, send the
#: payload and the records back; measured: benchmarks/bench_study.py), under 1 % of this.
#: Longer tasks would gain little and lose more when a worker dies (its task is run again).
TASK_TARGET_S = 1.0
#: Tasks per worker thread that the runs not yet submitted are at least cut into
#: (guided self-scheduling): the last tasks are short, so no worker idles at the end
#: while another finishes a long task.
TAIL_TASKS_PER_THREAD = 2
#: Records whose run durations :func:`_drive` keeps for :func:`choose_runs_per_task`.
_DURATIONS_KEPT = 64


def choose_runs_per_task(run_s: float | None, left: int, threads: int) -> int:
    """Runs for the next task of a study.

    Parameters
    ----------
    run_s : float or None
        Typical duration of one run on a worker [s] (the median of the records received;
        None before any: then 1, as a worker's first run also prepares its bridge).
    left : int
        Runs not yet submitted.
    threads : int
        Worker threads of the cluster.

    Returns
    -------
    int
        ``TASK_TARGET_S / run_s`` runs (at least 1), at most ``left`` shared into
        :data:`TAIL_TASKS_PER_THREAD` tasks per thread.
    """
    if run_s is None:
        return 1
    by_time = int(TASK_TARGET_S / max(run_s, 1e-3))
    by_tail = left // (TAIL_TASKS_PER_THREAD * max(threads, 1))
    return max(1, min(by_time, by_tail))


def _drive(client: Any, plan: StudyPlan, todo: list[RunSpec], out: Path,
           run_function: RunFunction, max_in_flight: int | None, fixed_runs: int | None,
           counts: dict[str, int], report: Callable[[], None]) -> None:
    from collections import deque
    from uuid import uuid4

    from distributed import as_completed

    lost_errors = _infrastructure_errors()
    pending = deque(todo)
    running = as_completed()
    in_flight: dict[Any, list[RunSpec]] = {}     # task -> its runs
    alone: set[int] = set()      # runs of a lost task: each runs again in a task of its own
    asked = {"threads": 1, "at": -np.inf}
    durations: deque[float] = deque(maxlen=_DURATIONS_KEPT)
    # Keys unique to this session: a task of an earlier session (another set of runs under
    # the same first index) can never be taken for one of this session.
    session = uuid4().hex[:8]

    def threads() -> int:
        if time.monotonic() - asked["at"] > _THREADS_EVERY_S:
            asked.update(threads=sum(client.nthreads().values()), at=time.monotonic())
        return asked["threads"]

    def limit() -> int:
        if max_in_flight is not None:
            return max_in_flight
        return max(IN_FLIGHT_PER_THREAD, IN_FLIGHT_PER_THREAD * threads())

    def submit() -> None:
        while pending and len(in_flight) < limit():
            if pending[0].index in alone:
                n = 1
            else:
                n = fixed_runs or choose_runs_per_task(
                    float(np.median(durations)) if durations else None, len(pending), threads())
            specs = []
            while pending and len(specs) < n and (not specs or pending[0].index not in alone):
                specs.append(pending.popleft())
            fut = client.submit(_run_tasks, [_payload(plan, spec) for spec in specs],
                                run_function, key=f"bridgedyn-runs-{plan.digest[:16]}-"
                                f"{session}-{specs[0].index:06d}-{len(specs)}")
            in_flight[fut] = specs
            running.add(fut)

    submit()
    try:
        for fut in running:
            specs = in_flight.pop(fut)
            try:
                records = fut.result()
            except lost_errors:
                records = []
                if len(specs) > 1:
                    # The task's worker died (a crash, the memory limit): which run killed it
                    # is unknown, so each runs again alone and only that one is lost.
                    alone.update(spec.index for spec in specs)
                    pending.extendleft(reversed(specs))
                else:
                    counts["lost"] += 1
            fut.release()
            for rec in records:
                write_run(out, rec)
                counts["ran"] += 1
                if rec["status"] == "failed":
                    counts["failed"] += 1
                elif rec["status"] in ("not-converged", "warned"):
                    counts["not_converged"] += 1
                if rec["status"] != "failed":    # a bad sample or a quick failure: no measure
                    durations.append(rec["elapsed_s"])
                report()
            if not records:
                report()
            submit()
    finally:
        if in_flight:
            client.cancel(list(in_flight))
