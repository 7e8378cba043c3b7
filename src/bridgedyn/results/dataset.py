"""A run as one :class:`xarray.Dataset` and its netCDF file (h5netcdf engine).

Dimensions: ``speed``, ``iteration``, ``wheel``, ``time``, ``station``,
``span``, ``frequency``, ``component`` (the six deck-frame force components),
``bridge_mode`` and ``vehicle_mode``. Speeds differ in duration, time step
and number of iterations, so ``time``, ``frequency`` and ``iteration`` are
indices padded with NaN: the time of sample ``k`` at speed ``s`` is
``t[s, k]``, valid for ``k < n_time[s]``; the spectrum frequencies are
``spectrum_frequency[s, k]``; iterations beyond ``n_iterations[s]`` are NaN.
Every variable carries ``units`` and ``long_name`` attributes; the scenario
TOML text, seed and package version are global attributes.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr

COMPONENTS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")

#: (name, dims, units, long name, getter) of the per-iteration variables.
_ITERATION_VARS = (
    ("road_under_wheels", ("wheel", "time"), "m",
     "road elevation (equivalent irregularity, eq. 9) under each wheel, positive up",
     lambda it: it.road_under_wheels),
    ("contact_force", ("wheel", "time"), "kN",
     "tyre contact force, compression positive, static + dynamic", lambda it: it.contact_forces),
    ("condensed_f_w", ("time",), "kN", "sum of the contact forces f_w (section 2.4)",
     lambda it: it.condensed.f_w),
    ("condensed_m_x", ("time",), "kN*m", "roll moment of the contact forces m_x = sum F_i y_i",
     lambda it: it.condensed.m_x),
    ("condensed_m_y", ("time",), "kN*m", "pitch moment of the contact forces m_y = sum F_i x_i",
     lambda it: it.condensed.m_y),
    ("deck_force", ("component", "time"), "kN (Fx, Fy, Fz); kN*m (Mx, My, Mz)",
     "generalised force at the centre-of-mass station, deck frame (eqs. 4-8)",
     lambda it: it.deck_forces),
    ("spectrum_amplitude", ("frequency",), "kN", "|FFT| amplitude of F_z (eq. 10)",
     lambda it: it.spectrum_amplitude),
    ("vertical_displacement", ("station", "time"), "m", "deck vertical displacement, up positive",
     lambda it: it.histories.vertical_displacement),
    ("lateral_displacement", ("station", "time"), "m", "deck lateral displacement, left positive",
     lambda it: it.histories.lateral_displacement),
    ("moment_vertical", ("station", "time"), "kN*m", "vertical bending moment, sagging positive",
     lambda it: it.histories.moment_vertical),
    ("moment_lateral", ("station", "time"), "kN*m", "lateral bending moment",
     lambda it: it.histories.moment_lateral),
    ("torsion", ("station", "time"), "kN*m", "torsional moment", lambda it: it.histories.torsion),
    ("span_max_displacement", ("span",), "m", "maximum downward displacement in each span",
     lambda it: it.span_max_displacement),
    ("span_max_positive_moment", ("span",), "kN*m", "maximum positive (sagging) moment per span",
     lambda it: it.span_max_positive_moment),
    ("span_min_moment", ("span",), "kN*m", "minimum (most hogging) vertical moment per span",
     lambda it: it.span_min_moment),
    ("span_max_torsion", ("span",), "kN*m", "maximum absolute torsion per span",
     lambda it: it.span_max_torsion),
)

#: (name, units, long name, getter) of the per-speed span variables.
_SPAN_VARS = (
    ("crawl_span_max_displacement", "m", "quasi-static (crawl) maximum displacement per span",
     lambda r: r.crawl_span_max_displacement),
    ("crawl_span_max_positive_moment", "kN*m", "quasi-static (crawl) maximum positive moment",
     lambda r: r.crawl_span_max_positive_moment),
    ("daf_displacement", "1", "dynamic amplification of the span displacement (last iteration)",
     lambda r: r.daf_displacement),
    ("daf_moment", "1", "dynamic amplification of the span positive moment (last iteration)",
     lambda r: r.daf_moment),
    ("daf_negative_moment", "1",
     "dynamic amplification of the span negative (hogging) moment (last iteration)",
     lambda r: r.daf_negative_moment),
    ("daf_torsion", "1", "dynamic amplification of the span torsion magnitude (last iteration)",
     lambda r: r.daf_torsion),
)


def _fill(shape: tuple[int, ...]) -> np.ndarray:
    return np.full(shape, np.nan)


def _var(dims, data, units: str, long_name: str) -> xr.Variable:
    return xr.Variable(dims, data, attrs={"units": units, "long_name": long_name})


def _sizes(runs) -> dict[str, int]:
    first = runs[0].iterations[0]
    return {
        "time": max(r.t.size for r in runs),
        "iteration": max(len(r.iterations) for r in runs),
        "frequency": max(it.spectrum_frequency_hz.size for r in runs for it in r.iterations),
        "wheel": first.contact_forces.shape[0],
        "station": first.histories.stations.size,
        "span": first.span_max_displacement.size,
        "component": len(COMPONENTS),
    }


def to_dataset(result) -> xr.Dataset:
    """The run as an :class:`xarray.Dataset` (see the module docstring for the layout)."""
    runs = tuple(result.runs)
    if not runs:
        msg = "a run result without any speed cannot be written"
        raise ValueError(msg)
    n = _sizes(runs)
    n_s = len(runs)
    stations = runs[0].iterations[0].histories.stations
    for r in runs:
        if not np.array_equal(r.iterations[0].histories.stations, stations):
            msg = "all speeds of a run must record the same stations"
            raise ValueError(msg)

    per_speed = {name: _fill((n_s,)) for name in ("speed_ms", "dt")}
    t = _fill((n_s, n["time"]))
    cm = _fill((n_s, n["time"]))
    ws = _fill((n_s, n["wheel"], n["time"]))
    freq = _fill((n_s, n["frequency"]))
    dev = _fill((n_s, n["iteration"]))
    it_data = {name: _fill((n_s, n["iteration"], *(n[d] for d in dims)))
               for name, dims, *_ in _ITERATION_VARS}
    span_data = {name: _fill((n_s, n["span"])) for name, *_ in _SPAN_VARS}
    for s, r in enumerate(runs):
        nt = r.t.size
        per_speed["speed_ms"][s], per_speed["dt"][s] = r.speed, r.dt
        t[s, :nt], cm[s, :nt], ws[s, :, :nt] = r.t, r.cm_station, r.wheel_stations
        f0 = r.iterations[0].spectrum_frequency_hz
        freq[s, : f0.size] = f0
        for i, it in enumerate(r.iterations):
            dev[s, i] = np.nan if it.deviation_percent is None else it.deviation_percent
            for name, _dims, _u, _ln, get in _ITERATION_VARS:
                a = np.asarray(get(it), dtype=float)
                it_data[name][(s, i, *(slice(0, k) for k in a.shape))] = a
        for name, _u, _ln, get in _SPAN_VARS:
            value = get(r)
            if value is not None:
                span_data[name][s] = np.asarray(value, dtype=float)

    S, I = "speed", "iteration"
    data_vars = {
        "speed_ms": _var((S,), per_speed["speed_ms"], "m/s", "vehicle speed"),
        "dt": _var((S,), per_speed["dt"], "s", "time step"),
        "converged": _var((S,), np.array([bool(r.converged) for r in runs]), "1",
                          "eq. 10 deviation below the tolerance"),
        "n_iterations": _var((S,), np.array([len(r.iterations) for r in runs]), "1",
                             "number of iterations, the rigid-deck one included"),
        "n_time": _var((S,), np.array([r.t.size for r in runs]), "1", "valid time samples"),
        "method": _var((S,), np.array([str(r.method) for r in runs], dtype=object), "",
                       "analysis method"),
        "warnings": _var((S,), np.array(["\n".join(r.warnings) for r in runs], dtype=object),
                         "", "trust warnings of the run, one per line"),
        "t": _var((S, "time"), t, "s", "time since the vehicle entered the path"),
        "cm_station": _var((S, "time"), cm, "m", "deck station of the vehicle centre of mass"),
        "wheel_station": _var((S, "wheel", "time"), ws, "m", "deck station of each wheel"),
        "spectrum_frequency": _var((S, "frequency"), freq, "Hz", "frequencies of the F_z spectrum"),
        "deviation_percent": _var((S, I), dev, "%",
                                  "eq. 10 deviation against the previous iteration"),
    }
    for name, dims, units, long_name, _get in _ITERATION_VARS:
        data_vars[name] = _var((S, I, *dims), it_data[name], units, long_name)
    for name, units, long_name, _get in _SPAN_VARS:
        data_vars[name] = _var((S, "span"), span_data[name], units, long_name)
    data_vars.update(_modes_vars(result))

    coords = {
        S: _var((S,), np.array([r.speed_kmh for r in runs], dtype=float), "km/h", "vehicle speed"),
        I: _var((I,), np.arange(1, n[I] + 1), "1", "iteration number (1 = rigid deck)"),
        "wheel": _var(("wheel",), np.arange(1, n["wheel"] + 1), "1",
                      "wheel number: left wheels front to back, then right wheels"),
        "station": _var(("station",), np.asarray(stations, dtype=float), "m",
                        "deck station of the recorded section"),
        "span": _var(("span",), np.arange(1, n["span"] + 1), "1", "span number from abutment E1"),
        "component": xr.Variable(("component",), np.array(COMPONENTS, dtype=object),
                                 attrs={"long_name": "deck-frame component"}),
    }
    return xr.Dataset(data_vars, coords=coords, attrs=_global_attrs(result, runs))


def _modes_vars(result) -> dict[str, xr.Variable]:
    out: dict[str, xr.Variable] = {}
    bm, vm = result.bridge_modes, result.vehicle_modes
    if bm is not None:
        out["bridge_frequency"] = _var(("bridge_mode",), np.asarray(bm.frequencies_hz, float),
                                       "Hz", "bridge natural frequency")
        out["bridge_mode_type"] = _var(("bridge_mode",), np.array(list(bm.types), dtype=object),
                                       "", "bridge mode type")
    if vm is not None:
        out["vehicle_frequency"] = _var(("vehicle_mode",), np.asarray(vm.frequencies_hz, float),
                                        "Hz", "vehicle natural frequency")
        out["vehicle_mode_label"] = _var(("vehicle_mode",), np.array(list(vm.labels), dtype=object),
                                         "", "vehicle mode")
    return out


def _global_attrs(result, runs) -> dict[str, object]:
    from bridgedyn.inputs.scenario import scenario_hash

    sc = result.scenario
    return {
        "title": f"bridgedyn run: {sc.name}",
        "scenario_name": sc.name,
        "scenario_toml": sc.toml(),
        "scenario_hash": scenario_hash(sc),
        "seed": int(result.seed),
        "bridgedyn_version": str(result.version),
        "warnings": json.dumps([f"{r.speed_kmh:g} km/h: {w}" for r in runs for w in r.warnings]),
        "conventions": ("units kN, m, s, t, kN*m, rad; Z up; deck frame e_x tangent, e_z up, "
                        "e_y to the left; contact force compression positive; sagging moment "
                        "positive"),
        "source": "bridgedyn; the iterative method of Schmidt & Mazzilli (2017)",
    }


def write_netcdf(ds: xr.Dataset, path: str | Path) -> None:
    """Write ``ds`` to ``path`` as netCDF-4 (h5netcdf engine), large float arrays compressed.

    The caller writes to a temporary name and renames (see :mod:`bridgedyn.results.store`).
    """
    encoding = {name: {"zlib": True, "complevel": 4}
                for name, v in ds.data_vars.items() if v.dtype.kind == "f" and v.size > 1000}
    ds.to_netcdf(path, engine="h5netcdf", encoding=encoding)
