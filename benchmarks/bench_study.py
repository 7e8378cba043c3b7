"""Benchmark: a 200-run study of the paper's bridge on 1 and on 2 Dask workers.

Measures, for each number of workers, the throughput in runs per second (in
the steady state, after every worker has done its first run, which includes
its imports and model set-up) and the scaling ratio 2 workers / 1 worker
(target >= 1.7 on a 2-core machine), and the resident memory of the client
process against the number of runs stored (it must not grow: each run is
reduced on its worker and written to its own file as it arrives).

Usage::

    pip install -e ".[bench]"                        # psutil (and OpenSeesPy) for benchmarks
    python benchmarks/bench_study.py                  # the paper's bridge, 200 runs
    python benchmarks/bench_study.py --runs 60 --base straight-beam
    python benchmarks/bench_study.py --synthetic      # engine only: a Newmark run of ~0.1 s
    python benchmarks/bench_study.py --synthetic --runs 2000 --steps 50 --workers 2  # memory

The study is a Monte Carlo of ``--runs`` runs: speed drawn from 20-100 km/h
in steps of 10, a new road for each run, the iterative method with modal
superposition. Workers are single-threaded processes with one BLAS thread.
"""

from __future__ import annotations

import argparse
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


def _study(base: str, runs: int) -> dict:
    return {"name": "bench", "base": base, "seed": 1, "combine": "sample", "sample": runs,
            "overrides": {"analysis.method": "iterative", "analysis.integrator": "modal"},
            "grid": {"analysis.speeds_kmh": {"start": 20, "stop": 100, "step": 10}}}


_CLUSTER = """
import sys
from bridgedyn.study.execute import local_cluster
with local_cluster(int(sys.argv[1])) as cluster:
    print(cluster.scheduler_address, flush=True)
    sys.stdin.read()
"""


@contextmanager
def _cluster(n_workers: int):
    """A local cluster in its own process, so that the client's memory is the client's alone."""
    proc = subprocess.Popen([sys.executable, "-c", _CLUSTER, str(n_workers)],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        yield proc.stdout.readline().strip()
    finally:
        proc.stdin.close()
        proc.wait(timeout=60)


def _measure(plan, n_workers: int, run_function) -> dict:
    from bridgedyn.study import run_study

    client_proc = psutil.Process()
    stamps, rss = [], []

    def progress(p) -> None:
        stamps.append(time.perf_counter())
        rss.append(client_proc.memory_info().rss / 2**20)

    with tempfile.TemporaryDirectory() as out, _cluster(n_workers) as address:
        outcome = run_study(plan, out, scheduler=address, progress=progress,
                            run_function=run_function)
    t = np.array(stamps[1:])  # the first call is the start, before any run
    warm = min(2 * n_workers, len(t) - 2)
    steady = (len(t) - 1 - warm) / (t[-1] - t[warm])
    mem = np.array(rss[1:])
    half = len(mem) // 2
    slope = np.polyfit(np.arange(half, len(mem)), mem[half:], 1)[0] * 100 if half > 2 else 0.0
    return {"workers": n_workers, "runs": outcome.ran, "failed": outcome.failed,
            "not_converged": outcome.not_converged, "wall_s": outcome.elapsed_s,
            "runs_per_s": steady, "rss_mb": mem, "rss_slope_mb_per_100": slope}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=200, help="runs in the study")
    ap.add_argument("--base", default="anhanguera-900", help="base scenario (example or path)")
    ap.add_argument("--synthetic", action="store_true",
                    help="a synthetic Newmark run instead of the end-to-end run")
    ap.add_argument("--steps", type=int, default=1500,
                    help="time steps of the synthetic run (its cost)")
    ap.add_argument("--workers", default="1,2", help="worker counts to compare")
    args = ap.parse_args(argv)

    from bridgedyn.study import plan_study
    from bridgedyn.study.execute import run_one

    plan = plan_study(_study("straight-beam" if args.synthetic else args.base, args.runs))
    run_function = partial(synthetic_run, n_t=args.steps) if args.synthetic else run_one
    print(f"study: {len(plan.runs)} runs, base {plan.study.base}, "
          f"{'synthetic run' if args.synthetic else 'end-to-end run (iterative, modal)'}; "
          f"{os.cpu_count()} cores")
    results = []
    for n in (int(w) for w in args.workers.split(",")):
        r = _measure(plan, n, run_function)
        results.append(r)
        mem = r["rss_mb"]
        print(f"{n} worker(s): {r['runs']} runs ({r['failed']} failed, {r['not_converged']} not "
              f"converged) in {r['wall_s']:.1f} s; steady {r['runs_per_s']:.3f} runs/s; client "
              f"RSS after 10 %/50 %/100 % of the runs: {mem[len(mem) // 10]:.0f} / "
              f"{mem[len(mem) // 2]:.0f} / {mem[-1]:.0f} MB; slope over the second half "
              f"{r['rss_slope_mb_per_100']:+.2f} MB per 100 runs")
    if len(results) >= 2:
        ratio = results[1]["runs_per_s"] / results[0]["runs_per_s"]
        print(f"scaling {results[1]['workers']} / {results[0]['workers']} workers: {ratio:.2f} "
              f"(target >= 1.7) -> {'OK' if ratio >= 1.7 else 'BELOW TARGET'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
