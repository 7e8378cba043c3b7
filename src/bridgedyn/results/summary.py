"""The ``summary.json`` of a run: the numbers an engineer reads first, as plain JSON.

Schema (every key always present; NaN and missing values are ``null``)::

    {
      "schema": "bridgedyn.summary/1",
      "scenario": {"name", "hash", "seed"},
      "bridgedyn_version": str,
      "trusted": bool,              # every speed converged and no warning
      "warnings": [str],            # all runs' warnings, prefixed by the speed
      "bridge_modes": [{"mode", "frequency_hz", "type"}],
      "vehicle_modes": [{"mode", "frequency_hz", "label"}],
      "code_factors": [{"span", "length_m", "liv_m", "nbr7188_civ", "nbr7187_phi",
                        "aashto_1_plus_im", "en1991_2", "clauses"}],
      "road": {"iri_m_per_km", "iso8608_class", "gd_n0_m3", "description", "label"},
      "runs": [{
        "speed_kmh", "speed_m_per_s",
        "acceleration_m_s2",                     # the vehicle's (0: constant speed; < 0: braking)
        "dt_s", "dt_note", "method", "converged",
        "bridge_integration",                    # which bridge solver ran, and why
        "n_iterations", "warnings": [str],
        "deviation_first_to_last_percent",
        "iterations": [{
          "index", "deviation_percent",          # null for the first
          "time_deviation_percent",              # relative L2 change of F(t); null for the first
          "spectrum_peak_hz", "warnings": [str],
          "outputs",                             # "all", "spans" or "none" (not recorded)
          "spans": [{"span", "max_displacement_m", "max_positive_moment_kNm",
                     "min_moment_kNm", "max_torsion_kNm"}]}],   # null where not recorded
        "spans": [{"span", "crawl_max_displacement_m", "crawl_max_positive_moment_kNm",
                   "daf_displacement", "daf_moment", "daf_negative_moment",
                   "daf_torsion", "max_acceleration_m_s2", "max_shear_kN",
                   "daf_null_reasons": {daf key: reason},     # each null DAF's reason
                   "daf_above_code": {daf key: ["<code> <factor>"]}}],
        "supports": [{"name", "max_reaction_kN", "min_reaction_kN"}],   # vertical, up +
        "vehicle": {"weighted_rms_acceleration_m_s2", "comfort",
                    "max_body_acceleration_m_s2"},
        "fatigue": [{"station_m", "m", "dynamic_range_kNm", "crawl_range_kNm", "factor",
                     "distance_to_joint_m", "en1991_factor", "clause"}]}],
      "accurate_scheme": null or {"load_mode", "irregularity_from", "runs": [as "runs"]},
      "damping": null or {"model", "vehicle_bounce_hz", "ratio_at_vehicle_bounce",
                          "spans": [{"span", "mode", "frequency_hz", "ratio"}]}
    }

``accurate_scheme`` is filled when the run also ran the accurate load scheme beside the
scenario's own (``bridgedyn run`` with no argument: the paper's example in the paper's
scheme, ``runs``, and with per-wheel loads and eq. 9, ``accurate_scheme.runs``).

Spans are numbered from 1 at abutment E1; displacements are downward
positive [m], moments sagging positive [kN·m]. The last iteration's deck
envelopes give per span the largest |vertical acceleration| [m/s²] and |shear|
[kN]; ``supports`` the extremes of each support's vertical reaction on the deck
(vehicle response, plus self-weight with ``start_from="self-weight"``);
``vehicle`` the ISO 2631-1 Wk-weighted RMS of the first vehicle's body (CM bounce)
acceleration over the whole recorded crossing, its Annex C comfort band and its peak.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

SCHEMA = "bridgedyn.summary/1"


def _num(x) -> float | None:
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _optional(values, k: int) -> float | None:
    return None if values is None else _num(values[k])


def deviation_between(run, a: int, b: int) -> float:
    """Eq. 10 of iteration ``b`` against iteration ``a`` (1-based) from the stored F_z spectra [%].

    For consecutive iterations this is the deviation the iteration itself
    recorded (returned as is, so the two always agree); otherwise eq. 10 over
    all frequencies above 0 Hz of the stored spectra.
    """
    from bridgedyn.coupling.deviation import deviation_floor, srss_deviation

    its = run.iterations
    if b == a + 1 and its[b - 1].deviation_percent is not None:
        return float(its[b - 1].deviation_percent)
    new, old = its[b - 1], its[a - 1]
    return srss_deviation(new.spectrum_amplitude, old.spectrum_amplitude, old.spectrum_frequency_hz,
                          floor=deviation_floor(old.deck_forces[2]))


def _spectrum_peak(it) -> float | None:
    amp = np.asarray(it.spectrum_amplitude)
    if amp.size == 0:
        return None
    return _num(np.asarray(it.spectrum_frequency_hz)[int(np.argmax(amp))])


def _iteration(it) -> dict[str, Any]:
    spans = [
        {"span": k + 1,
         "max_displacement_m": _num(it.span_max_displacement[k]),
         "max_positive_moment_kNm": _num(it.span_max_positive_moment[k]),
         "min_moment_kNm": _num(it.span_min_moment[k]),
         "max_torsion_kNm": _num(it.span_max_torsion[k])}
        for k in range(len(it.span_max_displacement))
    ]
    return {"index": int(it.index), "deviation_percent": _num(it.deviation_percent),
            "time_deviation_percent": _num(it.time_deviation_percent),
            "spectrum_peak_hz": _spectrum_peak(it), "warnings": list(it.bridge_warnings),
            "outputs": str(getattr(it, "outputs", "all")), "spans": spans}


def _daf_notes(run, k: int, code_row) -> dict[str, Any]:
    """A span's null-DAF reasons and the code factors its DAFs exceed, by DAF key."""
    from bridgedyn.codes import factors_exceeded

    null = {f"daf_{kind}": why for kind, span, why in getattr(run, "daf_null_reasons", ())
            if span == k}
    above = {}
    for kind in ("displacement", "moment", "negative_moment", "torsion"):
        values = getattr(run, f"daf_{kind}")
        hit = () if values is None else factors_exceeded(float(values[k]), code_row)
        if hit:
            above[f"daf_{kind}"] = list(hit)
    return {"daf_null_reasons": null, "daf_above_code": above}


def _run(run, code_rows=(), joints=(), acceleration: float = 0.0) -> dict[str, Any]:
    n_it = len(run.iterations)
    codes = {c["span"]: c for c in code_rows}
    spans = [
        {"span": k + 1,
         "crawl_max_displacement_m": _num(run.crawl_span_max_displacement[k]),
         "crawl_max_positive_moment_kNm": _num(run.crawl_span_max_positive_moment[k]),
         "daf_displacement": _num(run.daf_displacement[k]),
         "daf_moment": _num(run.daf_moment[k]),
         "daf_negative_moment": _optional(run.daf_negative_moment, k),
         "daf_torsion": _optional(run.daf_torsion, k),
         **_span_envelopes(run, k), **_daf_notes(run, k, codes.get(k + 1))}
        for k in range(len(run.daf_displacement))
    ]
    return {
        "speed_kmh": float(run.speed_kmh),
        "speed_m_per_s": float(run.speed),
        "acceleration_m_s2": float(acceleration),
        "dt_s": float(run.dt),
        "dt_note": str(getattr(run, "dt_note", "")),
        "method": str(run.method),
        "converged": bool(run.converged),
        "bridge_integration": str(getattr(run, "bridge_integration", "")),
        "n_iterations": n_it,
        "warnings": list(run.warnings),
        "deviation_first_to_last_percent": (_num(deviation_between(run, 1, n_it))
                                            if n_it > 1 else None),
        "iterations": [_iteration(it) for it in run.iterations],
        "spans": spans,
        "supports": _supports(run),
        "vehicle": _vehicle(run),
        "fatigue": _fatigue(run, joints),
    }


#: S-N slope of the equivalent moment ranges (stated, not a detail category's): m = 5, the
#: slope of EN 1993-1-9's constant-amplitude curves beyond the constant-amplitude limit,
#: where the many small ranges of a crossing fall. The factor moves little with m.
FATIGUE_SLOPE = 5.0


def _joints(bridge) -> tuple[float, ...]:
    """Expansion joint stations for EN 1991-2's Δφ_fat (:func:`fatigue.joint_stations`)."""
    from bridgedyn.results.fatigue import joint_stations

    return () if bridge is None else joint_stations(bridge)


def _fatigue(run, joints) -> list[dict[str, Any]]:
    """Per history station: equivalent moment ranges of the crossing (last iteration) and of
    the crawl, their ratio (the dynamic factor for fatigue) and EN 1991-2's Δφ_fat where it
    applies (:func:`bridgedyn.results.fatigue.fatigue_factor`)."""
    from bridgedyn.results.fatigue import fatigue_factor

    crawl = getattr(run, "crawl_histories", None)
    if crawl is None:
        return []
    dyn = run.final.histories
    out = []
    for i, s in enumerate(dyn.stations):
        if not (np.all(np.isfinite(dyn.moment_vertical[i]))
                and np.all(np.isfinite(crawl.moment_vertical[i]))):
            continue
        f = fatigue_factor(dyn.moment_vertical[i], crawl.moment_vertical[i], FATIGUE_SLOPE,
                           station=float(s), joints=joints)
        out.append({"station_m": float(s), "m": f.m, "dynamic_range_kNm": _num(f.dynamic_range),
                    "crawl_range_kNm": _num(f.crawl_range), "factor": _num(f.factor),
                    "distance_to_joint_m": _num(f.distance_to_joint),
                    "en1991_factor": _num(f.en1991_factor), "clause": f.clause})
    return out


def _span_envelopes(run, k: int) -> dict[str, Any]:
    deck = getattr(run, "deck_envelopes", None)
    if deck is None:
        return {"max_acceleration_m_s2": None, "max_shear_kN": None}
    n = len(run.daf_displacement)
    return {"max_acceleration_m_s2": _num(deck.span_maximum_magnitude(
                "vertical_acceleration", n)[k]),
            "max_shear_kN": _num(deck.span_maximum_magnitude("shear", n)[k])}


def _supports(run) -> list[dict[str, Any]]:
    rea = getattr(run, "support_reactions", None)
    if rea is None:
        return []
    return [{"name": name, "max_reaction_kN": _num(rea.force.maximum[k, 2]),
             "min_reaction_kN": _num(rea.force.minimum[k, 2])}
            for k, name in enumerate(rea.names)]


def _vehicle(run) -> dict[str, Any]:
    from bridgedyn.results.comfort import comfort_label, weighted_rms

    a = run.final.body_vertical_acceleration if hasattr(run.final, "vehicle_dofs") else None
    if a is None or a.size < 2 or not np.isfinite(a).all():
        return {"weighted_rms_acceleration_m_s2": None, "comfort": None,
                "max_body_acceleration_m_s2": None}
    aw = float(weighted_rms(a, float(run.dt), "Wk"))
    return {"weighted_rms_acceleration_m_s2": _num(aw), "comfort": comfort_label(aw),
            "max_body_acceleration_m_s2": _num(np.abs(a).max())}


def all_warnings(result) -> list[str]:
    """Every speed's warnings, prefixed by the speed.

    A speed's warnings include its iterations' (e.g. wheel lift-off), as the
    coupling collects them into ``SpeedRun.warnings``.
    """
    return [f"{r.speed_kmh:g} km/h: {w}" for r in result.runs for w in r.warnings]


def is_trusted(result) -> bool:
    """True when every speed converged and nothing warns against trusting the numbers."""
    return all(r.converged for r in result.runs) and not all_warnings(result)


def summary(result, roughness=None) -> dict[str, Any]:
    """The ``summary.json`` content of a run (see the module docstring for the schema).

    ``roughness`` (:class:`bridgedyn.results.road.RoadRoughness`) is computed when not given.
    """
    from bridgedyn.inputs.scenario import scenario_hash
    from bridgedyn.results.road import road_roughness

    rough = road_roughness(result) if roughness is None else roughness

    bm, vm = result.bridge_modes, result.vehicle_modes
    bridge_modes = [] if bm is None else [
        {"mode": k + 1, "frequency_hz": _num(f), "type": str(t)}
        for k, (f, t) in enumerate(zip(bm.frequencies_hz, bm.types, strict=True))]
    vehicle_modes = [] if vm is None else [
        {"mode": k + 1, "frequency_hz": _num(f), "label": str(lab)}
        for k, (f, lab) in enumerate(zip(vm.frequencies_hz, vm.labels, strict=True))]
    return {
        "schema": SCHEMA,
        "scenario": {"name": result.scenario.name, "hash": scenario_hash(result.scenario),
                     "seed": int(result.seed)},
        "bridgedyn_version": str(result.version),
        "trusted": is_trusted(result),
        "warnings": all_warnings(result),
        "bridge_modes": bridge_modes,
        "vehicle_modes": vehicle_modes,
        "code_factors": (rows := code_factors(result.bridge)),
        "road": {"iri_m_per_km": _num(rough.iri_m_per_km), "iso8608_class": rough.iso8608_class,
                 "gd_n0_m3": _num(rough.gd_n0_m3), "description": rough.description,
                 "label": rough.label()},
        "runs": [_run(r, rows, joints := _joints(result.bridge),
                      result.scenario.analysis.acceleration_m_s2) for r in result.runs],
        "accurate_scheme": _accurate(getattr(result, "accurate_scheme", None), rows, joints),
        "damping": damping(result),
    }


def damping(result) -> dict[str, Any] | None:
    """The damping ratios at the vehicle's bounce and each span's first vertical mode
    (:func:`bridgedyn.coupling.damping_report.damping_report`); None without a bridge."""
    from bridgedyn.coupling.damping_report import damping_report

    if result.bridge is None or result.bridge_modes is None or result.vehicle_modes is None:
        return None
    return damping_report(result.bridge, result.bridge_modes, result.vehicle_modes,
                          result.scenario.analysis.integrator)


def _accurate(result, code_rows=(), joints=()) -> dict[str, Any] | None:
    if result is None:
        return None
    a = result.scenario.analysis
    return {"load_mode": a.load_mode, "irregularity_from": a.irregularity_from,
            "runs": [_run(r, code_rows, joints, a.acceleration_m_s2) for r in result.runs]}


def code_factors(bridge) -> list[dict[str, Any]]:
    """The design codes' impact factors of each span (printed beside the DAFs)."""
    from bridgedyn.codes import factor_table

    if bridge is None:
        return []
    return factor_table([b - a for a, b in bridge.spans], bridge.continuous_girders())
