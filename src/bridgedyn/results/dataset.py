"""A run as netCDF-4: one root dataset for the run and one group per speed (h5netcdf engine).

Layout of ``results.nc`` (schema :data:`SCHEMA`; docs/results.md shows how to open it)::

    /                      the run: dims speed, span, bridge_mode, vehicle_mode
      speed (km/h), span   coordinates
      speed_ms, dt, converged, n_iterations, n_time, method, warnings, group  per speed
      crawl_*, daf_*       per speed and span
      span_start, span_end per span (deck stations, m)
      bridge_frequency, bridge_mode_type, vehicle_frequency, vehicle_mode_label
      attributes           scenario (TOML text, name, hash, seed), road IRI and ISO 8608
                           class, version, warnings, conventions, the list of groups
    /speed_<v>kmh          one speed (``<v>`` as in the figure names: 62.5 -> 62p5)
      time (s)             a real time coordinate, this speed's own time step
      iteration, wheel, station (m, arc length along the deck), span, frequency (Hz),
      component            coordinates
      cm_station, wheel_station, deviation_percent, and every iteration's variables
      (road_under_wheels, contact_force, deck_force, the station histories, the span
      maxima); of the last iteration: vertical_acceleration (station, time),
      vehicle_acceleration (vehicle_dof, time), support_vertical_reaction (support, time);
      the shear histories stay on the record (the file keeps the shear envelopes)
      deck_station (m)     every deck node: deck_<quantity>_max / _min with _time and
                           _cm_station of each (displacement, acceleration, moment, shear,
                           torsion), deck_moment_at_max_shear, deck_shear_at_max_moment, ...
      support, bearing, pier   support_reaction_*, bearing_reaction_*, pier_top_displacement_*,
                           pier_base_force_* (same suffixes), support_vertical_reaction(time)

Every variable carries ``units`` and ``long_name``. Time histories are stored as
32-bit floats rounded to the ``significant_bits`` of their attribute (:func:`bitround`):
16 for forces, moments and road elevations (relative rounding at most 1.5e-5), all 24
of a float32 for displacements (at most 6e-8); everything is compressed (zlib level 4
with the shuffle filter); coordinates, scalars and span values keep 64 bits.

A quantity is written when its record carries it: a getter returning None (an
attribute the run does not record) leaves the variable out, so new recorded
quantities slot into :data:`ITERATION_VARS` and :data:`SPEED_VARS`.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

SCHEMA = "bridgedyn.results/2"
COMPONENTS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
ROOT = "/"
#: Time-dependent variables kept at 64 bits: positions along the deck [m].
_FULL_PRECISION = frozenset({"cm_station", "wheel_station"})
#: Significant bits of a 32-bit float (23 stored + the implicit one).
FLOAT32_BITS = 24
#: Significant bits kept of the time histories of forces, moments and road elevations: a
#: relative rounding of at most 2**-16 = 1.5e-5 (e.g. 0.07 kN*m on 4600 kN*m), below
#: the 3-4 significant digits of any input of the model.
HISTORY_BITS = 16
#: Significant bits of the acceleration histories: a relative rounding of at most
#: 2**-12 = 2.4e-4, far below their accuracy (the time step's (ω h)² / 12, ~1e-3).
ACCELERATION_BITS = 12
#: Significant bits of the support reaction histories: 2.4e-4 relative (0.06 kN on 250 kN),
#: below the reactions' own accuracy (the bearings' stiffness is an idealisation).
REACTION_BITS = 12


@dataclass(frozen=True)
class Quantity:
    """One variable of the netCDF file: where it comes from and what it is.

    Attributes
    ----------
    name : str
        Variable name.
    dims : tuple of str
        Dimensions after ``iteration`` (for :data:`ITERATION_VARS`) or of the speed group.
    units, long_name : str
        CF attributes.
    get : callable
        ``get(record) -> array or None``; None leaves the variable out.
    significant_bits : int
        Significant bits a time history keeps in the file (see :func:`bitround`):
        :data:`HISTORY_BITS` by default, :data:`FLOAT32_BITS` for displacements, which
        one may want to differentiate twice in time.
    """

    name: str
    dims: tuple[str, ...]
    units: str
    long_name: str
    get: Callable[[object], object]
    significant_bits: int | None = None


def _attr(*path: str) -> Callable[[object], object]:
    """Getter of a dotted attribute path, None where any step is missing."""
    def get(obj):
        for p in path:
            obj = getattr(obj, p, None)
            if obj is None:
                return None
        return obj
    return get


def _histories(name: str) -> Callable[[object], object]:
    return _attr("histories", name)


#: Variables of every iteration of a speed: dims ("iteration", *dims).
ITERATION_VARS: tuple[Quantity, ...] = (
    Quantity("road_under_wheels", ("wheel", "time"), "m",
             "road elevation (equivalent irregularity, eq. 9) under each wheel, positive up",
             _attr("road_under_wheels")),
    Quantity("contact_force", ("wheel", "time"), "kN",
             "tyre contact force, compression positive, static + dynamic",
             _attr("contact_forces")),
    Quantity("condensed_f_w", ("time",), "kN", "sum of the contact forces f_w (section 2.4)",
             _attr("condensed", "f_w")),
    Quantity("condensed_m_x", ("time",), "kN*m",
             "roll moment of the contact forces m_x = sum F_i y_i", _attr("condensed", "m_x")),
    Quantity("condensed_m_y", ("time",), "kN*m",
             "pitch moment of the contact forces m_y = sum F_i x_i", _attr("condensed", "m_y")),
    Quantity("deck_force", ("component", "time"), "kN (Fx, Fy, Fz); kN*m (Mx, My, Mz)",
             "generalised force at the centre-of-mass station, deck frame (eqs. 4-8)",
             _attr("deck_forces")),
    Quantity("spectrum_amplitude", ("frequency",), "kN", "|FFT| amplitude of F_z (eq. 10)",
             _attr("spectrum_amplitude")),
    Quantity("vertical_displacement", ("station", "time"), "m",
             "deck vertical displacement, up positive", _histories("vertical_displacement"),
             FLOAT32_BITS),
    Quantity("lateral_displacement", ("station", "time"), "m",
             "deck lateral displacement, left positive", _histories("lateral_displacement"),
             FLOAT32_BITS),
    Quantity("moment_vertical", ("station", "time"), "kN*m",
             "vertical bending moment, sagging positive", _histories("moment_vertical")),
    Quantity("moment_lateral", ("station", "time"), "kN*m", "lateral bending moment",
             _histories("moment_lateral")),
    Quantity("torsion", ("station", "time"), "kN*m", "torsional moment", _histories("torsion")),
    Quantity("span_max_displacement", ("span",), "m",
             "maximum downward displacement in each span", _attr("span_max_displacement")),
    Quantity("span_max_positive_moment", ("span",), "kN*m",
             "maximum positive (sagging) moment per span", _attr("span_max_positive_moment")),
    Quantity("span_min_moment", ("span",), "kN*m",
             "minimum (most hogging) vertical moment per span", _attr("span_min_moment")),
    Quantity("span_max_torsion", ("span",), "kN*m", "maximum absolute torsion per span",
             _attr("span_max_torsion")),
)

def _envelope_quantities(name, dims, units, what, path) -> tuple[Quantity, ...]:
    """The max / min of an envelope record with the time and the CM station of each."""
    out = []
    for ext in ("maximum", "minimum"):
        out += [Quantity(f"{name}_{ext[:3]}", dims, units,
                         f"{ext} over time of the {what} (last iteration)",
                         _attr(*path, ext)),
                Quantity(f"{name}_{ext[:3]}_time", dims, "s", f"time of the {ext} of {name}",
                         _attr(*path, f"time_of_{ext}")),
                Quantity(f"{name}_{ext[:3]}_cm_station", dims, "m",
                         f"vehicle centre-of-mass station at the {ext} of {name}",
                         _attr(*path, f"cm_station_at_{ext}"))]
    return tuple(out)


#: Variables of a speed as a whole (no iteration dimension).
SPEED_VARS: tuple[Quantity, ...] = (
    Quantity("cm_station", ("time",), "m", "deck station of the vehicle centre of mass",
             _attr("cm_station")),
    Quantity("wheel_station", ("wheel", "time"), "m", "deck station of each wheel",
             _attr("wheel_stations")),
    Quantity("vertical_acceleration", ("station", "time"), "m/s2",
             "deck vertical acceleration, up positive, last iteration",
             _attr("final", "histories", "vertical_acceleration"), ACCELERATION_BITS),
    Quantity("vehicle_acceleration", ("vehicle_dof", "time"), "m/s2 (rotations: rad/s2)",
             "acceleration of every vehicle DOF (body, then wheels), last iteration",
             _attr("final", "vehicle_acceleration"), ACCELERATION_BITS),
    *(q for name, dims, units, what, path in (
        ("deck_vertical_displacement", ("deck_station",), "m", "deck vertical displacement, up "
         "positive,", ("deck_envelopes", "vertical_displacement")),
        ("deck_vertical_acceleration", ("deck_station",), "m/s2", "deck vertical acceleration",
         ("deck_envelopes", "vertical_acceleration")),
        ("deck_moment", ("deck_station",), "kN*m", "vertical bending moment, sagging positive,",
         ("deck_envelopes", "moment")),
        ("deck_shear", ("deck_station",), "kN", "vertical shear (dM/ds = -V)",
         ("deck_envelopes", "shear")),
        ("deck_torsion", ("deck_station",), "kN*m", "torsion", ("deck_envelopes", "torsion")),
        ("support_reaction", ("support", "reaction_component"), "kN",
         "force of each support on the deck, support deck frame,",
         ("support_reactions", "force")),
        ("bearing_reaction", ("bearing", "reaction_component"), "kN",
         "force of each bearing on the deck, support deck frame,",
         ("support_reactions", "bearing_force")),
        ("pier_top_displacement", ("pier", "reaction_component"), "m",
         "pier top displacement, support deck frame,", ("pier_responses", "top_displacement")),
        ("pier_base_force", ("pier", "pier_force_component"), "kN (forces); kN*m (moments)",
         "force of the foundation on the pier base, support deck frame,",
         ("pier_responses", "base_force")))
      for q in _envelope_quantities(name, dims, units, what, path)),
    *(Quantity(f"deck_{a}_at_{ext}_{b}", ("deck_station",), units,
               f"{a} at the time of the {ext}imum {b} (last iteration)",
               _attr("deck_envelopes", f"{a}_at_{ext}_{b}"))
      for a, b, units in (("moment", "shear", "kN*m"), ("shear", "moment", "kN"))
      for ext in ("max", "min")),
    Quantity("support_vertical_reaction", ("support", "time"), "kN",
             "vertical reaction of each support on the deck, up positive (last iteration)",
             _attr("support_reactions", "vertical_history"), REACTION_BITS),
)

#: Per speed and span, in the root dataset.
SPAN_VARS: tuple[Quantity, ...] = (
    Quantity("crawl_span_max_displacement", ("span",), "m",
             "quasi-static (crawl) maximum displacement per span",
             _attr("crawl_span_max_displacement")),
    Quantity("crawl_span_max_positive_moment", ("span",), "kN*m",
             "quasi-static (crawl) maximum positive moment",
             _attr("crawl_span_max_positive_moment")),
    Quantity("daf_displacement", ("span",), "1",
             "dynamic amplification of the span displacement (last iteration)",
             _attr("daf_displacement")),
    Quantity("daf_moment", ("span",), "1",
             "dynamic amplification of the span positive moment (last iteration)",
             _attr("daf_moment")),
    Quantity("daf_negative_moment", ("span",), "1",
             "dynamic amplification of the span negative (hogging) moment (last iteration)",
             _attr("daf_negative_moment")),
    Quantity("daf_torsion", ("span",), "1",
             "dynamic amplification of the span torsion magnitude (last iteration)",
             _attr("daf_torsion")),
)


def speed_group(speed_kmh: float) -> str:
    """Name of the group of one speed: ``speed_60kmh``, ``speed_62p5kmh``."""
    from bridgedyn.results.figures import speed_tag

    return "speed_" + speed_tag(speed_kmh)


def _var(dims, data, units: str, long_name: str) -> xr.Variable:
    return xr.Variable(dims, data, attrs={"units": units, "long_name": long_name})


def _text(dims, values, long_name: str) -> xr.Variable:
    return xr.Variable(dims, np.array(list(values), dtype=object),
                       attrs={"units": "1", "long_name": long_name})


def speed_dataset(run) -> xr.Dataset:
    """One speed as a dataset with its own ``time`` coordinate (the group ``speed_<v>kmh``)."""
    its = tuple(run.iterations)
    first = its[0]
    n_wheels = np.asarray(first.contact_forces).shape[0]
    data: dict[str, xr.Variable] = {}
    for q in SPEED_VARS:
        value = q.get(run)
        if value is not None:
            data[q.name] = _var(q.dims, np.asarray(value, dtype=float), q.units, q.long_name)
            if "time" in q.dims and q.name not in _FULL_PRECISION:
                data[q.name].attrs["significant_bits"] = q.significant_bits or HISTORY_BITS
    data["deviation_percent"] = _var(
        ("iteration",), np.array([np.nan if it.deviation_percent is None
                                  else it.deviation_percent for it in its]), "%",
        "eq. 10 deviation against the previous iteration (NaN for the first)")
    recorded = [int(it.index) for it in its if getattr(it, "outputs", "all") != "none"]
    for q in ITERATION_VARS:
        values = [q.get(it) for it in its]
        given = [v for v in values if v is not None]
        if len(given) < len(recorded) or not given:
            continue
        # An iteration whose outputs were not recorded: NaN rows, and the variable says
        # which iterations hold values.
        shape = np.shape(given[0])
        data[q.name] = _var(("iteration", *q.dims),
                            np.stack([np.full(shape, np.nan) if v is None
                                      else np.asarray(v, float) for v in values]),
                            q.units, q.long_name)
        if len(given) < len(values):
            data[q.name].attrs["recorded_iterations"] = json.dumps(
                [int(it.index) for it, v in zip(its, values, strict=True) if v is not None])
        if "time" in q.dims or "frequency" in q.dims:
            data[q.name].attrs["significant_bits"] = q.significant_bits or HISTORY_BITS
    coords = {
        "time": _var(("time",), np.asarray(run.t, dtype=float), "s",
                     "time since the vehicle entered the path"),
        "iteration": _var(("iteration",), np.array([int(it.index) for it in its]), "1",
                          "iteration number (1 = rigid deck)"),
        "wheel": _var(("wheel",), np.arange(1, n_wheels + 1), "1",
                      "wheel number: left wheels front to back, then right wheels"),
        "station": _var(("station",), np.asarray(_stations(its), dtype=float), "m",
                        "deck station (arc length along the deck axis) of the recorded section"),
        "span": _var(("span",), np.arange(1, len(first.span_max_displacement) + 1), "1",
                     "span number from abutment E1"),
        "frequency": _var(("frequency",), np.asarray(first.spectrum_frequency_hz, float), "Hz",
                          "frequencies of the F_z spectrum"),
        "component": xr.Variable(("component",), np.array(COMPONENTS, dtype=object),
                                 attrs={"units": "1", "long_name": "deck-frame component"}),
    }
    coords.update(_record_coords(run))
    attrs = {"speed_kmh": float(run.speed_kmh), "speed_ms": float(run.speed),
             "dt_s": float(run.dt), "method": str(run.method),
             "bridge_integration": str(getattr(run, "bridge_integration", "")),
             "converged": int(bool(run.converged)), "n_iterations": len(its),
             "recorded_iterations": json.dumps(recorded),
             "recorded_outputs": json.dumps({str(int(it.index)): str(getattr(it, "outputs",
                                                                              "all"))
                                             for it in its}),
             "warnings": json.dumps(list(run.warnings))}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _stations(its) -> np.ndarray:
    """The history stations [m] (of an iteration that recorded them)."""
    for it in its:
        if it.histories is not None:
            return it.histories.stations
    return np.zeros(0)


def _record_coords(run) -> dict[str, xr.Variable]:
    """Coordinates of the deck, support, pier and vehicle-DOF axes when recorded."""
    out: dict[str, xr.Variable] = {}
    deck, rea, pier = (getattr(run, k, None) for k in
                       ("deck_envelopes", "support_reactions", "pier_responses"))
    if deck is not None:
        out["deck_station"] = _var(("deck_station",), np.asarray(deck.station, float), "m",
                                   "deck node station (arc length along the deck axis)")
        out["deck_span"] = _var(("deck_station",), np.asarray(deck.span) + 1, "1",
                                "span of the deck node")
    if rea is not None:
        out["support"] = _text(("support",), rea.names, "support name")
        out["bearing_support"] = _text(("bearing",), (rea.names[k] for k in
                                                      rea.bearing_support), "bearing's support")
        out["reaction_component"] = _text(("reaction_component",), ("long", "lat", "vert"),
                                          "component in the support's deck frame")
    if pier is not None and pier.names:
        out["pier"] = _text(("pier",), pier.names, "pier (support) name")
        out["pier_force_component"] = _text(
            ("pier_force_component",), ("F_long", "F_lat", "F_vert", "M_long", "M_lat",
                                        "M_vert"), "component in the support's deck frame")
    dofs = getattr(run.iterations[-1], "vehicle_dofs", ())
    if dofs:
        out["vehicle_dof"] = _text(("vehicle_dof",), dofs, "vehicle degree of freedom")
    return out


def root_dataset(result, roughness=None) -> xr.Dataset:
    """The run's root dataset: per-speed scalars and span values, modes, scenario attributes."""
    runs = tuple(result.runs)
    n_span = len(runs[0].iterations[0].span_max_displacement)
    data: dict[str, xr.Variable] = {
        "speed_ms": _var(("speed",), np.array([r.speed for r in runs], float), "m/s",
                         "vehicle speed"),
        "dt": _var(("speed",), np.array([r.dt for r in runs], float), "s", "time step"),
        "converged": _var(("speed",), np.array([bool(r.converged) for r in runs]), "1",
                          "eq. 10 deviation below the tolerance"),
        "n_iterations": _var(("speed",), np.array([len(r.iterations) for r in runs]), "1",
                             "number of iterations, the rigid-deck one included"),
        "n_time": _var(("speed",), np.array([r.t.size for r in runs]), "1",
                       "time samples of the speed's group"),
        "method": _text(("speed",), (str(r.method) for r in runs), "analysis method"),
        "warnings": _text(("speed",), ("\n".join(r.warnings) for r in runs),
                          "trust warnings of the run, one per line"),
        "group": _text(("speed",), (speed_group(r.speed_kmh) for r in runs),
                       "netCDF group holding the speed's time histories"),
    }
    for q in SPAN_VARS:
        values = [q.get(r) for r in runs]
        rows = [np.full(n_span, np.nan) if v is None else np.asarray(v, float) for v in values]
        data[q.name] = _var(("speed", *q.dims), np.stack(rows), q.units, q.long_name)
    bridge = getattr(result, "bridge", None)
    if bridge is not None and len(bridge.spans) == n_span:
        data["span_start"] = _var(("span",), np.array([a for a, _ in bridge.spans], float), "m",
                                  "deck station of the span's start")
        data["span_end"] = _var(("span",), np.array([b for _, b in bridge.spans], float), "m",
                                "deck station of the span's end")
    data.update(_modes_vars(result))
    coords = {
        "speed": _var(("speed",), np.array([r.speed_kmh for r in runs], float), "km/h",
                      "vehicle speed"),
        "span": _var(("span",), np.arange(1, n_span + 1), "1", "span number from abutment E1"),
    }
    return xr.Dataset(data, coords=coords, attrs=_global_attrs(result, runs, roughness))


def to_datasets(result, roughness=None) -> dict[str, xr.Dataset]:
    """The run as ``{"/": root, "speed_<v>kmh": group, ...}`` (see the module docstring).

    ``roughness`` (a :class:`bridgedyn.results.road.RoadRoughness`) is computed when not given.
    """
    runs = tuple(result.runs)
    if not runs:
        msg = "a run result without any speed cannot be written"
        raise ValueError(msg)
    if roughness is None:
        from bridgedyn.results.road import road_roughness

        roughness = road_roughness(result)
    out = {ROOT: root_dataset(result, roughness)}
    for r in runs:
        out[speed_group(r.speed_kmh)] = speed_dataset(r)
    return out


def _modes_vars(result) -> dict[str, xr.Variable]:
    out: dict[str, xr.Variable] = {}
    bm, vm = result.bridge_modes, result.vehicle_modes
    if bm is not None:
        out["bridge_frequency"] = _var(("bridge_mode",), np.asarray(bm.frequencies_hz, float),
                                       "Hz", "bridge natural frequency")
        out["bridge_mode_type"] = _text(("bridge_mode",), bm.types, "bridge mode type")
    if vm is not None:
        out["vehicle_frequency"] = _var(("vehicle_mode",), np.asarray(vm.frequencies_hz, float),
                                        "Hz", "vehicle natural frequency")
        out["vehicle_mode_label"] = _text(("vehicle_mode",), vm.labels, "vehicle mode")
    return out


def _global_attrs(result, runs, roughness) -> dict[str, object]:
    from bridgedyn.inputs.scenario import scenario_hash

    sc = result.scenario
    attrs: dict[str, object] = {
        "title": f"bridgedyn run: {sc.name}",
        "schema": SCHEMA,
        "scenario_name": sc.name,
        "scenario_toml": sc.toml(),
        "scenario_hash": scenario_hash(sc),
        "seed": int(result.seed),
        "bridgedyn_version": str(result.version),
        "speed_groups": json.dumps([speed_group(r.speed_kmh) for r in runs]),
        "warnings": json.dumps([f"{r.speed_kmh:g} km/h: {w}" for r in runs for w in r.warnings]),
        "road": roughness.description if roughness is not None else "",
        "conventions": ("units kN, m, s, t, kN*m, rad; Z up; deck frame e_x tangent, e_z up, "
                        "e_y to the left; contact force compression positive; sagging moment "
                        "positive"),
        "source": "bridgedyn; the iterative method of Schmidt & Mazzilli (2017)",
    }
    # netCDF attributes cannot be None: a road without an IRI or a class leaves them out.
    if roughness is not None and roughness.iri_m_per_km is not None:
        attrs["road_iri_m_per_km"] = float(roughness.iri_m_per_km)
    if roughness is not None and roughness.iso8608_class is not None:
        attrs["road_class"] = roughness.iso8608_class
        attrs["road_gd_n0_m3"] = float(roughness.gd_n0_m3)
    return attrs


def bitround(values: np.ndarray, bits: int) -> np.ndarray:
    """``values`` as 32-bit floats rounded to ``bits`` significant bits (round half to even).

    The BitRound of Klöwer et al. (2021, Nat. Comput. Sci. 1, 713-724), as netCDF-C
    4.9 applies it: the dropped mantissa bits become zeros, which zlib then stores
    in almost nothing. The relative error is at most 2**-bits; NaN and infinities
    pass unchanged.
    """
    a = np.asarray(values, dtype=np.float32).copy()
    drop = FLOAT32_BITS - int(bits)
    if drop <= 0:
        return a
    b = a.view(np.uint32)
    finite = np.isfinite(a)
    half = np.uint32((1 << (drop - 1)) - 1)
    odd = (b >> np.uint32(drop)) & np.uint32(1)
    rounded = (b + half + odd) & np.uint32((0xFFFFFFFF >> drop) << drop)
    b[finite] = rounded[finite]
    return a


def _encoding(ds: xr.Dataset, complevel: int = 4) -> dict[str, dict]:
    """zlib with the shuffle filter; float time histories as 32-bit floats."""
    enc = {}
    for name, v in ds.variables.items():
        if v.dtype.kind != "f" or v.size <= 1000:
            continue
        enc[name] = {"zlib": True, "complevel": complevel, "shuffle": True}
        if "significant_bits" in v.attrs:
            enc[name]["dtype"] = "float32"
    return enc


def _rounded(ds: xr.Dataset) -> xr.Dataset:
    out = ds.copy()
    for name, v in ds.data_vars.items():
        if "significant_bits" in v.attrs:
            out[name] = v.copy(data=bitround(v.values, v.attrs["significant_bits"]))
    return out


def write_netcdf(datasets: Mapping[str, xr.Dataset], path: str | Path) -> None:
    """Write the root dataset and every speed group to ``path`` (netCDF-4, h5netcdf).

    Time histories are written as 32-bit floats of their ``significant_bits``. The
    caller writes to a temporary name and renames (see :mod:`bridgedyn.results.store`).
    """
    mode = "w"
    for group, ds in datasets.items():
        ds = _rounded(ds)
        ds.to_netcdf(path, mode=mode, engine="h5netcdf", group=None if group == ROOT else group,
                     encoding=_encoding(ds))
        mode = "a"


def load_root(path: str | Path) -> xr.Dataset:
    """The root dataset of a ``results.nc`` (speeds, DAFs, modes, scenario attributes), loaded."""
    return xr.load_dataset(path, engine="h5netcdf")


def load_speed(path: str | Path, speed_kmh: float) -> xr.Dataset:
    """The group of one speed [km/h] of a ``results.nc``, loaded.

    Raises
    ------
    KeyError
        When the file holds no such speed (the message lists those it holds).
    """
    root = xr.open_dataset(path, engine="h5netcdf")
    try:
        groups = json.loads(root.attrs["speed_groups"])
    finally:
        root.close()
    name = speed_group(speed_kmh)
    if name not in groups:
        msg = f"{path} holds no speed {speed_kmh:g} km/h (groups: {', '.join(groups)})"
        raise KeyError(msg)
    return xr.load_dataset(path, engine="h5netcdf", group=name)
