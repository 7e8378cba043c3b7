"""Benchmark: a Monte Carlo of the paper's bridge on 1 and on 2 Dask workers (issue 14 item 4).

The study: ``--runs`` runs of the paper's bridge (``anhanguera-900``, the iterative method
with modal superposition), each with its own road (seed) and a speed drawn uniformly
from 20, 30, ..., 100 km/h (``--continuous-speed``: from U(20, 100) km/h). Each worker is
a single-threaded process with one BLAS thread that prepares the bridge once and keeps it
for its next runs (bridgedyn.study.bridge_cache).

Measured, for each number of workers:

- the steady throughput [runs/s], after every worker has done its first runs (its first
  run includes its imports, the bridge's preparation and numba's compilation), and the
  worker's own time per run (median) and first run;
- the scaling, throughput on 2 workers / on 1 (target >= 1.8 on a 2-core machine);
- the 1,000-run time, extrapolated as the time to the first results + 1000 / throughput
  + the consolidation (labelled as extrapolated unless ``--runs 1000``);
- the driver's resident memory (psutil) after 10 % of the runs, after 100 runs, and at
  the end, and its slope over the second half: it must not grow with the runs (each run
  is reduced on its worker and written to its own file as it arrives). The cluster runs
  in its own process, so the memory is the driver's alone;
- the CPU time per run of the driver, of the cluster's process (scheduler and nannies) and
  of the worker processes over the steady window (psutil), against the CPU time of the
  run's own thread (``time.thread_time`` around the run function): the share of the
  study's CPU that is the runs, the rest being Dask and the driver. CPU times, unlike the
  throughput, hardly depend on what else the machine runs;
- ``--check N``: N stored runs against ``run_scenario`` of the same scenario made alone,
  each in a fresh Python process (as a worker prepares its bridge: the first eigensolve of
  a process; ARPACK's start vector depends on the eigensolves before it), relative
  difference of every per-span value (target 1e-12).

Usage::

    pip install -e ".[bench]"                         # psutil
    python benchmarks/bench_study.py                   # 40 runs, 1 and 2 workers, 3 checked
    python benchmarks/bench_study.py --runs 1000 --workers 2     # the issue's criterion
    python benchmarks/bench_study.py --synthetic --runs 1000 --steps 50 --workers 2 --check 0
        # driver memory after 100 and 1000 runs with a run of a few milliseconds
    python benchmarks/bench_study.py --synthetic --steps 3000 --check 0
        # the engine's scaling at a run cost of ~0.1-0.2 s
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from functools import partial

import numpy as np
import psutil


def synthetic_run(scenario_dict: dict, speed_kmh: float, seed: int, *, n_t: int = 1500) -> dict:
    """A run-sized computation without the end-to-end run: Newmark on a 200-DOF chain."""
    from bridgedyn.solvers.newmark import Newmark

    n = 200
    rng = np.random.default_rng(seed)
    k = 1.0e4 * (2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1))
    m = np.eye(n)
    f = rng.standard_normal((n, n_t)) * (speed_kmh / 50.0)
    u = Newmark(m, 0.01 * k, k, 0.005).run(f).u
    peak = np.abs(u).max(axis=1)
    spans = np.array([peak[: n // 2].max(), peak[n // 2:].max()])
    return {"span_max_displacement": spans, "span_max_positive_moment": 1e3 * spans,
            "daf_displacement": spans / spans.mean(), "daf_moment": spans / spans.mean(),
            "converged": True, "n_iterations": 1, "deviation_percent": None, "warnings": []}


def timed_run(run_function, *args, **kwargs) -> dict:
    """``run_function`` that also notes, on its worker, when it ended [s, epoch] and the CPU
    time of its own thread [s] (``time.thread_time``: the run's computation alone, whatever
    else the machine runs), for :func:`_run_cpu_s`."""
    from distributed import get_worker

    t0 = time.thread_time()
    try:
        return run_function(*args, **kwargs)
    finally:
        worker = get_worker()
        if not hasattr(worker, "bench_run_cpu"):
            worker.bench_run_cpu = []
        worker.bench_run_cpu.append((time.time(), time.thread_time() - t0))


def _run_cpu_s(dask_worker) -> list:
    return getattr(dask_worker, "bench_run_cpu", [])


def _study(base: str, runs: int, continuous: bool) -> dict:
    study = {"name": "bench", "base": base, "seed": 1, "combine": "sample", "sample": runs,
             "overrides": {"analysis.method": "iterative", "analysis.integrator": "modal"}}
    if continuous:
        study["random"] = {"analysis.speeds_kmh": {"kind": "uniform", "low": 20, "high": 100}}
    else:
        study["grid"] = {"analysis.speeds_kmh": {"start": 20, "stop": 100, "step": 10}}
    return study


_CLUSTER = """
import sys
from bridgedyn.study.execute import local_cluster
with local_cluster(int(sys.argv[1])) as cluster:
    print(cluster.scheduler_address, flush=True)
    sys.stdin.read()
"""


@contextmanager
def _cluster(n_workers: int):
    """A local cluster in its own process, so that the driver's memory is the driver's alone.

    Yields the scheduler's address and the cluster's process (the scheduler and the
    nannies; the worker processes are its children)."""
    proc = subprocess.Popen([sys.executable, "-c", _CLUSTER, str(n_workers)],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        yield proc.stdout.readline().strip(), psutil.Process(proc.pid)
    finally:
        proc.stdin.close()
        proc.wait(timeout=120)


def _cpu_s(proc: psutil.Process) -> float:
    t = proc.cpu_times()
    return t.user + t.system


def _cpu_by_role(cluster: psutil.Process) -> dict[str, float]:
    """CPU time [s] so far of the driver (this process), the cluster's process (scheduler
    and nannies) and its children (the worker processes)."""
    return {"driver": _cpu_s(psutil.Process()), "scheduler": _cpu_s(cluster),
            "workers": sum(_cpu_s(c) for c in cluster.children(recursive=True))}


def _measure(plan, n_workers: int, run_function, out: str, runs_per_task: int | None) -> dict:
    from bridgedyn.study import run_study
    from bridgedyn.study.store import read_run, run_file

    driver = psutil.Process()
    stamps, rss, cpu = [], [], []
    total = len(plan.runs)
    warm = min(2 * n_workers, total - 3)   # records before the steady window

    with _cluster(n_workers) as (address, cluster):
        def progress(p) -> None:
            stamps.append(time.perf_counter())
            rss.append(driver.memory_info().rss / 2**20)
            if p.done in (warm + 1, total):    # the steady window's ends
                cpu.append({**_cpu_by_role(cluster), "at": time.time()})

        outcome = run_study(plan, out, scheduler=address, progress=progress,
                            run_function=partial(timed_run, run_function),
                            runs_per_task=runs_per_task)
        from distributed import Client

        with Client(address) as client:
            ends = [e for v in client.run(_run_cpu_s).values() for e in v]
    t_end = time.perf_counter()
    in_window = [c for at, c in ends if cpu[0]["at"] < at <= cpu[-1]["at"]]
    t = np.array(stamps[1:])            # the first call is the start, before any run
    steady = (total - 1 - warm) / (t[-1] - t[warm])
    cpu_per_run = {k: (cpu[-1][k] - cpu[0][k]) / (total - 1 - warm)
                   for k in ("driver", "scheduler", "workers")}
    mem = np.array(rss[1:])
    half = len(mem) // 2
    slope = np.polyfit(np.arange(half, len(mem)), mem[half:], 1)[0] * 100 if half > 2 else 0.0
    elapsed = np.array([read_run(run_file(out, r.index))["elapsed_s"] for r in plan.runs])
    first = t[warm] - stamps[0]         # connect, first runs on every worker
    consolidate_s = t_end - t[-1]
    return {"workers": n_workers, "runs": outcome.ran, "failed": outcome.failed,
            "not_converged": outcome.not_converged, "wall_s": outcome.elapsed_s,
            "runs_per_s": steady, "rss_mb": mem, "rss_slope_mb_per_100": slope,
            "worker_s_median": float(np.median(np.sort(elapsed)[:-n_workers])),
            "worker_s_first": float(np.max(elapsed)), "first_s": first,
            "consolidate_s": consolidate_s, "cpu_per_run_s": cpu_per_run,
            "run_thread_cpu_s": float(np.mean(in_window)) if in_window else np.nan,
            "extrapolated_1000_s": first + (1000 - warm) / steady + consolidate_s}


_ALONE = """
import json, sys
from bridgedyn.inputs.scenario import load_scenario
from bridgedyn.run import run_scenario
from bridgedyn.study.execute import _speed_run_values
from bridgedyn.study.store import SPAN_VALUES
rec = _speed_run_values(run_scenario(load_scenario(json.load(sys.stdin))).runs[0])
print(json.dumps({k: [float(x) for x in rec[k]] for k in SPAN_VALUES}))
"""


def _check_alone(plan, out: str, n: int) -> float:
    """Largest relative difference of the first ``n`` stored runs from ``run_scenario``
    alone in a fresh process (per-span maxima and DAFs)."""
    from bridgedyn.study.store import SPAN_VALUES, read_run, run_file

    worst = 0.0
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
           "MKL_NUM_THREADS": "1"}
    for spec in plan.runs[:n]:
        stored = read_run(run_file(out, spec.index))
        done = subprocess.run([sys.executable, "-c", _ALONE], input=json.dumps(
            plan.scenario(spec)), capture_output=True, text=True, check=True, env=env)
        alone = json.loads(done.stdout)
        for k in SPAN_VALUES:
            a, b = np.asarray(alone[k]), np.asarray(stored[k])
            worst = max(worst, float(np.max(np.abs(a - b) / np.abs(a))))
    return worst


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=40, help="runs in the study")
    ap.add_argument("--base", default="anhanguera-900", help="base scenario (example or path)")
    ap.add_argument("--continuous-speed", action="store_true",
                    help="speeds from U(20, 100) km/h instead of the 9 values 20..100")
    ap.add_argument("--synthetic", action="store_true",
                    help="a synthetic Newmark run instead of the end-to-end run")
    ap.add_argument("--steps", type=int, default=1500,
                    help="time steps of the synthetic run (its cost)")
    ap.add_argument("--workers", default="1,2", help="worker counts to compare")
    ap.add_argument("--runs-per-task", type=int, default=None,
                    help="runs per Dask task (default: chosen by run_study; 1: one per task)")
    ap.add_argument("--check", type=int, default=3,
                    help="stored runs compared with run_scenario alone (0: none)")
    args = ap.parse_args(argv)

    from bridgedyn.study import plan_study
    from bridgedyn.study.execute import run_one

    plan = plan_study(_study("straight-beam" if args.synthetic else args.base, args.runs,
                             args.continuous_speed))
    run_function = partial(synthetic_run, n_t=args.steps) if args.synthetic else run_one
    load = os.getloadavg()[0]
    print(f"study: {len(plan.runs)} runs, base {plan.study.base}, "
          f"{'synthetic run' if args.synthetic else 'end-to-end run (iterative, modal)'}, "
          f"speeds {'U(20, 100)' if args.continuous_speed else '20..100 step 10'} km/h; "
          f"runs per task {args.runs_per_task or 'chosen by run_study'}; "
          f"{os.cpu_count()} cores, load average {load:.1f} at the start")
    results = []
    for n in (int(w) for w in args.workers.split(",")):
        with tempfile.TemporaryDirectory() as out:
            r = _measure(plan, n, run_function, out, args.runs_per_task)
            if args.check and not args.synthetic:
                r["alone_rel"] = _check_alone(plan, out, args.check)
        results.append(r)
        mem = r["rss_mb"]
        at100 = f"{mem[99]:.0f}" if len(mem) >= 100 else "-"
        label = "" if args.runs == 1000 else " (extrapolated)"
        print(f"{n} worker(s): {r['runs']} runs ({r['failed']} failed, {r['not_converged']} not "
              f"converged) in {r['wall_s']:.1f} s; steady {r['runs_per_s']:.3f} runs/s; worker "
              f"time per run {r['worker_s_median']:.3f} s (median), first run "
              f"{r['worker_s_first']:.2f} s; to the first results {r['first_s']:.1f} s, "
              f"consolidation {r['consolidate_s']:.2f} s; 1000 runs{label}: "
              f"{r['extrapolated_1000_s']:.0f} s")
        print(f"    driver RSS after 10 % / 100 runs / all {len(mem)} runs: "
              f"{mem[len(mem) // 10]:.0f} / {at100} / {mem[-1]:.0f} MB; slope over the second "
              f"half {r['rss_slope_mb_per_100']:+.2f} MB per 100 runs")
        cpu = {k: 1e3 * v for k, v in r["cpu_per_run_s"].items()}
        run_cpu = 1e3 * r["run_thread_cpu_s"]
        print(f"    steady window, CPU per run [ms]: driver {cpu['driver']:.1f}, scheduler and "
              f"nannies {cpu['scheduler']:.1f}, worker processes {cpu['workers']:.1f}, of which "
              f"the run's own thread {run_cpu:.1f}: the runs are "
              f"{100 * run_cpu / sum(cpu.values()):.1f} % of the study's CPU")
        if "alone_rel" in r:
            print(f"    {args.check} runs against run_scenario alone (fresh process): largest "
                  f"relative difference {r['alone_rel']:.2e} (target 1e-12) -> "
                  f"{'OK' if r['alone_rel'] <= 1e-12 else 'ABOVE TARGET'}")
    if len(results) >= 2:
        ratio = results[1]["runs_per_s"] / results[0]["runs_per_s"]
        print(f"scaling {results[1]['workers']} / {results[0]['workers']} workers: {ratio:.2f} "
              f"(target >= 1.8) -> {'OK' if ratio >= 1.8 else 'BELOW TARGET'}")
    print(f"load average {os.getloadavg()[0]:.1f} at the end")
    return 0


if __name__ == "__main__":
    sys.exit(main())
