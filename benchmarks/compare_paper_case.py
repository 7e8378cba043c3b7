"""Every array of the paper case's run, dumped before a change and compared after it.

``python benchmarks/compare_paper_case.py dump modal`` (or ``newmark``) writes every array
of every iteration of every speed (the SpeedRun records, the modes; every iteration
recorded, ``recorded_iterations = "all"``) to
``$TMPDIR/paper_case_<integrator>.npz``; ``... cmp modal`` runs the case again and reports
every array whose largest difference exceeds 1e-9 of the array's largest value (arrays of
pure round-off, below 1e-9 in their units, compare absolutely).
A run repeats to the last bit: ARPACK starts from the package's seeded vector
(:func:`bridgedyn.solvers.modal.arpack_start`).
"""
import dataclasses
import os
import sys
import tempfile
import time

import numpy as np

from bridgedyn.inputs.scenario import load_scenario
from bridgedyn.run import run_scenario


def walk(obj, prefix, out, seen):
    if obj is None:
        return
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind in "fcib":
            out[prefix] = obj
        else:
            out[prefix] = np.asarray([str(x) for x in obj.ravel()])
        return
    if isinstance(obj, (bool, int, float, np.floating, np.integer)):
        out[prefix] = np.asarray(obj)
        return
    if isinstance(obj, str):
        out[prefix] = np.asarray(obj)
        return
    if isinstance(obj, (tuple, list)):
        for i, x in enumerate(obj):
            walk(x, f"{prefix}[{i}]", out, seen)
        return
    if isinstance(obj, dict):
        for k, x in obj.items():
            walk(x, f"{prefix}.{k}", out, seen)
        return
    if dataclasses.is_dataclass(obj):
        for f in dataclasses.fields(obj):
            walk(getattr(obj, f.name), f"{prefix}.{f.name}", out, seen)
        return


def collect(res):
    out = {}
    walk(res.runs, "runs", out, set())
    walk(res.bridge_modes, "bridge_modes", out, set())
    walk(res.vehicle_modes, "vehicle_modes", out, set())
    return out


def main():
    what, integ = sys.argv[1], sys.argv[2]
    # Every iteration recorded: the comparison covers every iteration's arrays.
    sc = load_scenario("anhanguera-900").with_analysis(integrator=integ,
                                                       recorded_iterations="all")
    t0 = time.perf_counter()
    res = run_scenario(sc)
    print(f"run {integ}: {time.perf_counter() - t0:.2f} s")
    arrays = collect(res)
    path = os.path.join(tempfile.gettempdir(), f"paper_case_{integ}.npz")
    if what == "dump":
        np.savez(path, **arrays)
        print(len(arrays), "arrays written to", path)
        return
    ref = np.load(path)
    bad = 0
    missing = set(ref.files) ^ set(arrays)
    for k in sorted(missing):
        print("key mismatch:", k, k in ref.files)
        bad += 1
    worst = (0.0, None)
    for k in ref.files:
        if k not in arrays:
            continue
        a, b = ref[k], np.asarray(arrays[k])
        if a.shape != b.shape:
            print("shape", k, a.shape, b.shape)
            bad += 1
            continue
        if a.dtype.kind in "US" or b.dtype.kind in "US":
            if not np.array_equal(a, b):
                print("text differs", k)
                bad += 1
            continue
        a, b = a.astype(float), b.astype(float)
        if not np.array_equal(np.isnan(a), np.isnan(b)):
            print("nan pattern", k)
            bad += 1
            continue
        m = ~np.isnan(a)
        if not m.any():
            continue
        # Relative to the array's largest value; an array of pure round-off (below 1e-9
        # of its units) compares absolutely.
        ref_max = float(np.max(np.abs(a[m])))
        scale = ref_max if ref_max > 1e-9 else 1.0
        err = float(np.max(np.abs(a[m] - b[m]))) / scale
        if err > worst[0]:
            worst = (err, k)
        if err > 1e-9:
            print(f"DIFF {k}: {err:.3e}")
            bad += 1
    print(f"{len(ref.files)} arrays, worst rel (to array max) {worst[0]:.3e} at {worst[1]}; "
          f"{bad} failures")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
