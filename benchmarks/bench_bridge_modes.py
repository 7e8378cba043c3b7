"""Benchmark: build and assemble the Anhanguera model and solve its first 30 modes.

Run with ``python benchmarks/bench_bridge_modes.py [--repeat 7] [--element-length 2.5]
[--blas-threads 1]``. Target: median < 1 s on a 2-core machine (issue 3). Prints the
median and the range of the repeats, split into build + assembly and the modal
solution, and the first six frequencies beside Table 3 of the paper.

On a shared, loaded machine the multithreaded OpenBLAS inside the eigensolver
can cost ten times its work (measured: 0.64 s against 0.05 s for the modes at a
load average of 7 on 2 cores); ``--blas-threads 1`` sets ``OPENBLAS_NUM_THREADS``
and ``OMP_NUM_THREADS`` before NumPy is imported.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

TABLE3_HZ = (0.47, 0.59, 0.62, 0.69, 0.89, 0.92)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="number of timed repeats")
    parser.add_argument("--element-length", type=float, default=2.5, help="deck element [m]")
    parser.add_argument("--modes", type=int, default=30, help="number of modes")
    parser.add_argument("--blas-threads", type=int, default=None,
                        help="BLAS/OpenMP threads (default: the library's own choice)")
    args = parser.parse_args()
    if args.blas_threads is not None:
        os.environ["OPENBLAS_NUM_THREADS"] = os.environ["OMP_NUM_THREADS"] = \
            str(args.blas_threads)
    import tomllib

    from bridgedyn.inputs import examples
    from bridgedyn.inputs.base import validate
    from bridgedyn.inputs.bridge import BridgeInput

    data = tomllib.loads(examples.text("anhanguera-900"))["bridge"]
    data["element_length"] = args.element_length
    inp = validate(BridgeInput, data, "bridge")
    inp.build().modes(args.modes)          # warm-up: imports, caches
    build, solve, total = [], [], []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        bridge = inp.build()
        t1 = time.perf_counter()
        modes = bridge.modes(args.modes)
        t2 = time.perf_counter()
        build.append(t1 - t0)
        solve.append(t2 - t1)
        total.append(t2 - t0)
    print(f"Anhanguera 900, {args.element_length} m elements: {bridge.assembly.n_free} free DOFs, "
          f"{bridge.frame.elements.shape[0]} elements, {args.modes} modes, "
          f"BLAS threads: {args.blas_threads or 'default'}, load average "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    for name, times in (("build + assemble", build), ("modes", solve), ("total", total)):
        print(f"  {name:<17s} median {statistics.median(times):.3f} s "
              f"(min {min(times):.3f}, max {max(times):.3f}, {args.repeat} repeats)")
    print("  target total < 1 s:", "met" if statistics.median(total) < 1.0 else "NOT met")
    print("  mode  f [Hz]  paper  type")
    for k, paper in enumerate(TABLE3_HZ):
        print(f"  {k + 1:>4}  {modes.frequencies_hz[k]:.3f}   {paper:.2f}  {modes.types[k]}")


if __name__ == "__main__":
    main()
