"""The paper's iterative vehicle-bridge method (section 3, steps 1-9, Fig. 9).

1. Rigid deck: the vehicle runs over the road profile under its wheels
   (:func:`bridgedyn.vehicle.rigid_deck_response`, evaluated as a linear filter by
   :class:`~bridgedyn.coupling.vehicle_run.VehicleFilter`), giving the contact forces.
2-3. They are condensed at the CM, decomposed by the superelevation and
   transported to the section centroid (eqs. 4-8,
   :mod:`bridgedyn.coupling.moving_load`) and applied to the bridge as a
   moving load (``load_mode``).
4. The bridge is integrated in time (direct Newmark or modal superposition,
   one factorisation per speed run, reused by every iteration).
5. Eq. 9, the equivalent irregularity of wheel i,

   .. math:: r_{eq,i}(t) = r(s_i(t)) + w_i(t),

   with w_i the deck's vertical motion (Z up) under the wheel:
   ``"centre"`` (the paper) from the deck motion at the CM station,
   ``w_i = u_z + e_i θ_x − Δx_i θ_y`` (e_i the wheel's lateral offset from the
   deck axis, l ± d4; Δx_i its distance ahead of the CM along e_x), or
   ``"wheels"`` from the deck motion at the wheel's own station,
   ``w_i = u_z + e_i θ_x``. A deck moving down (w < 0) lowers the road the
   tyre sees; a wheel off the deck sees the road only.
6. The vehicle is run again on r_eq (optionally under-relaxed:
   ``F_j = ω F_new + (1 − ω) F_{j−1}`` on the contact forces).
7-9. Eq. 10 compares the FFT of F_z (the applied vertical force, while the
   CM is on the deck, mean removed) with the previous iteration; the
   iteration stops when |deviation| < ``tolerance_percent``.

The bridge response is that of the vehicle about the bridge's static
self-weight equilibrium: the bridge starts at rest in that deflected state
(``start_from="rest"``, the default, the paper's Table 5 quantities) and the
vehicle drives onto it in static equilibrium on its tyres. Being linear,
``start_from="self-weight"`` gives the same motion and only adds the
self-weight response to the recorded envelopes and histories; eq. 9 always
uses the vehicle-induced deck motion (the profile is that of the deflected
deck). Units: m, s, kN, kN·m, rad.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from bridgedyn.coupling.bridge_run import BridgeSolver
from bridgedyn.coupling.crawl import SpanEnvelopes, dynamic_amplification, run_crawl
from bridgedyn.coupling.deviation import deviation_floor, force_spectrum, srss_deviation
from bridgedyn.coupling.moving_load import (
    LOAD_MODES,
    condensed_deck_forces,
    sum_wheel_loads,
    wheel_deck_forces,
)
from bridgedyn.coupling.path import VehiclePath
from bridgedyn.coupling.results import IterationRecord, SpeedRun
from bridgedyn.coupling.setup import bridge_cache
from bridgedyn.coupling.time_step import profile_wavelength_min, run_time_step
from bridgedyn.coupling.vehicle_run import VehicleFilter
from bridgedyn.errors import InputError, require_positive
from bridgedyn.units import ms_to_kmh
from bridgedyn.vehicle import condense_to_centre, vehicle_modes


@dataclass(frozen=True)
class IterationOptions:
    """Options of the iterative method (defaults: the paper's choices).

    Attributes
    ----------
    tolerance_percent : float
        Convergence limit on |eq. 10 deviation| [%] (1 %).
    max_iterations : int
        Iterations including the rigid-deck one (10).
    relaxation : float
        Under-relaxation ω of the contact forces in (0, 1]; 1 = none.
    irregularity_from : {"centre", "wheels"}
        Eq. 9 from the deck motion at the CM (the paper) or under each wheel.
    load_mode : {"node", "consistent", "wheels"}
        How the load goes on the deck (:func:`deck_load_history`).
    integrator : {"newmark", "modal"}
        Direct Newmark on the full model or modal superposition.
    n_modes : int
        Bridge modes computed (for the modal integrator: retained) (30).
    beta, gamma, alpha : float or None
        Newmark / HHT parameters (None: average acceleration).
    dt : float or None
        Time step [s]; None chooses it (:func:`choose_time_step`).
    start_from : {"rest", "self-weight"}
        See the module docstring ("rest": response to the vehicle about the
        self-weight equilibrium).
    history_stations : tuple of float or None
        Stations of the kept time histories; None = span midpoints.
    centrifugal_mass : {"total", "sprung"}
        Mass of the centrifugal force (:mod:`bridgedyn.coupling.moving_load`).
    static_correction : bool
        Residual-flexibility correction of the modal integrator.
    points_per_period : int
        Steps per period of the governing frequency when dt is chosen.
    band_hz : (float, float or None)
        Frequency band of eq. 10 [Hz] (default all frequencies above 0).
    """

    tolerance_percent: float = 1.0
    max_iterations: int = 10
    relaxation: float = 1.0
    irregularity_from: str = "centre"
    load_mode: str = "node"
    integrator: str = "newmark"
    n_modes: int = 30
    beta: float | None = None
    gamma: float | None = None
    alpha: float = 0.0
    dt: float | None = None
    start_from: str = "rest"
    history_stations: tuple[float, ...] | None = None
    centrifugal_mass: str = "total"
    static_correction: bool = True
    points_per_period: int = 20
    band_hz: tuple[float, float | None] = (0.0, None)

    def __post_init__(self) -> None:
        p = "analysis."
        require_positive(p + "tolerance_percent", self.tolerance_percent)
        if not (isinstance(self.max_iterations, int) and self.max_iterations >= 1):
            raise InputError(p + "max_iterations", self.max_iterations, "an integer >= 1")
        if not (0.0 < self.relaxation <= 1.0):
            raise InputError(p + "relaxation", self.relaxation, "must lie in (0, 1]")
        for name, allowed in (("irregularity_from", ("centre", "wheels")),
                              ("load_mode", LOAD_MODES), ("integrator", ("newmark", "modal")),
                              ("start_from", ("rest", "self-weight")),
                              ("centrifugal_mass", ("total", "sprung"))):
            if getattr(self, name) not in allowed:
                raise InputError(p + name, getattr(self, name), f"one of {allowed}")
        if not (isinstance(self.n_modes, int) and self.n_modes >= 1):
            raise InputError(p + "n_modes", self.n_modes, "an integer >= 1")
        if self.dt is not None:
            require_positive(p + "dt", self.dt)


#: Kept for callers of the first version; use :func:`profile_wavelength_min`.
_wavelength_min = profile_wavelength_min


def _road_under_wheels(profile, path: VehiclePath, approach: str) -> tuple[np.ndarray, list]:
    """Road elevation r(s_i(t)) under each wheel (n_wheels, n_t) and any warnings."""
    out = np.zeros(path.wheel_stations.shape)
    notes = []
    lo, hi = float(profile.x[0]), float(profile.x[-1])
    for w in range(out.shape[0]):
        track = 0 if (path.wheel_y[w] >= 0.0 or profile.n_tracks == 1) else 1
        s = path.wheel_stations[w]
        out[w] = profile.elevation_at(s, track, outside=0.0)
        if approach == "smooth":
            out[w, ~path.wheels_on_deck[w]] = 0.0
        elif np.any((s < lo) | (s > hi)):
            notes.append(f"the road profile ({lo:g} to {hi:g} m) does not cover wheel {w + 1}'s "
                         "whole path: it sees a flat road there")
    return out, notes


def _deck_motion(rec, path: VehiclePath, mode: str) -> np.ndarray:
    """w_i(t): deck vertical motion under each wheel (n_wheels, n_t), eq. 9 (Z up)."""
    e = path.wheel_lateral
    if mode == "centre":
        m = rec.readouts[0]                          # (6, n_t) at the CM station
        dx = path.sign * path.wheel_x
        w = m[2][None, :] + e[:, None] * m[3][None, :] - dx[:, None] * m[4][None, :]
        return w * (path.wheels_on_deck & path.cm_on_deck[None, :])
    w = np.vstack([r[0] for r in rec.readouts])
    return w * path.wheels_on_deck


def run_iterative(bridge, vehicle, profile, *, speed: float, lane_offset: float = 0.0,
                  direction: str = "forward", entry_station: float | None = None,
                  approach_length: float = 0.0, approach: str = "smooth",
                  options: IterationOptions | None = None,
                  progress: Callable[..., None] | None = None,
                  method: str = "iterative") -> SpeedRun:
    """Run the iterative method at one speed (module docstring).

    Parameters
    ----------
    bridge : BridgeModel
    vehicle : RoadVehicle
    profile : RoadProfile
        Road elevation along the deck stations (track 0 left, 1 right wheels).
    speed : float
        [m/s], > 0.
    lane_offset, direction, entry_station, approach_length :
        The path (:class:`VehiclePath`).
    approach : {"smooth", "rough"}
        Whether the road off the deck is flat or carries the profile.
    options : IterationOptions
    progress : callable, optional
        Called as ``progress(iteration, deviation_percent)`` after each iteration.
    method : {"iterative", "moving-force"}
        "moving-force" stops after the rigid-deck iteration.

    Returns
    -------
    SpeedRun
    """
    opt = options if options is not None else IterationOptions()
    require_positive("analysis.speed", speed)
    if approach not in ("smooth", "rough"):
        raise InputError("analysis.approach", approach, "'smooth' or 'rough'")
    if method not in ("iterative", "moving-force"):
        raise InputError("analysis.method", method, "'iterative' or 'moving-force'")
    cache = bridge_cache(bridge)
    ops = cache.operators
    modes = cache.modes(opt.n_modes)
    run_warnings: list[str] = []
    lam_min = profile_wavelength_min(profile)
    f_veh = float(np.max(vehicle_modes(vehicle).frequencies_hz))
    f_br = float(np.max(modes.frequencies_hz))
    dt, notes = run_time_step(f_veh, f_br, speed, lam_min, dt=opt.dt,
                              points_per_period=opt.points_per_period)
    run_warnings += notes
    path = VehiclePath(speed=speed, dt=dt, deck_length=bridge.deck_length,
                       wheel_x=vehicle.wheel_x, wheel_y=vehicle.wheel_y,
                       lane_offset=lane_offset, direction=direction,
                       entry_station=entry_station, approach_length=approach_length)
    hist = opt.history_stations if opt.history_stations is not None \
        else tuple(0.5 * (a + b) for a, b in bridge.spans)
    outputs = cache.outputs(tuple(hist))
    C, a0, a1 = bridge.rayleigh(cache.modes(max(bridge.damping_modes)))
    asm = bridge.assembly
    solver = BridgeSolver(asm.K, asm.M, C, (a0, a1), modes, dt, integrator=opt.integrator,
                          beta=opt.beta, gamma=opt.gamma, alpha=opt.alpha,
                          static_correction=opt.static_correction,
                          k_inverse_columns=cache.k_inverse_columns)
    # Load and read-out operators: the CM (and wheel) station sequence is the same every iteration.
    cm_mode = opt.load_mode if opt.load_mode != "wheels" else "consistent"
    cm_op = ops.at(path.cm_station, cm_mode)
    geo_cm = ops.geometry(path.cm_station)
    geo_w = ops.geometry(path.wheel_stations) if opt.load_mode == "wheels" else None
    wheel_ops = [ops.at(path.wheel_stations[w], "consistent") for w in range(path.wheel_x.size)] \
        if (opt.load_mode == "wheels" or opt.irregularity_from == "wheels") else []
    if opt.irregularity_from == "centre":
        readouts = (cm_op,)
    else:
        readouts = tuple(op.combine(np.array([0.0, 0.0, 1.0, e, 0.0, 0.0]))
                         for op, e in zip(wheel_ops, path.wheel_lateral, strict=True))
    vehicle_run = VehicleFilter(vehicle, dt)          # step 1 and 6: one set-up per speed
    road, notes = _road_under_wheels(profile, path, approach)
    run_warnings += notes
    sw_out = None
    if opt.start_from == "self-weight":
        sw_out = outputs.operator @ cache.self_weight_state() + outputs.self_weight_correction

    def load_history(forces: np.ndarray, deck_forces: np.ndarray):
        if opt.load_mode == "wheels":
            g = wheel_deck_forces(vehicle, forces, path, geo_w, centrifugal=opt.centrifugal_mass)
            return sum_wheel_loads(wheel_ops, g)
        return cm_op.load(deck_forces)

    on = path.cm_on_deck
    n_max = 1 if method == "moving-force" else opt.max_iterations
    records: list[IterationRecord] = []
    road_j = road
    forces_prev = None
    converged = method == "moving-force"
    for j in range(1, n_max + 1):
        resp = vehicle_run.response(road_j, wheel_positions=path.wheel_stations)
        forces = resp.contact_forces
        if forces_prev is not None and opt.relaxation < 1.0:
            forces = opt.relaxation * forces + (1.0 - opt.relaxation) * forces_prev
        deck_forces = condensed_deck_forces(vehicle, forces, path, geo_cm,
                                            centrifugal=opt.centrifugal_mass)
        rec = solver.run(load_history(forces, deck_forces), outputs.operator,
                         outputs.history_rows, readouts)
        maximum, minimum, history = rec.maximum, rec.minimum, rec.history
        vehicle_only = SpanEnvelopes(*outputs.envelopes(maximum, minimum, len(bridge.spans)))
        if sw_out is not None:
            maximum, minimum = maximum + sw_out, minimum + sw_out
            history = history + sw_out[outputs.history_rows][:, None]
        env = outputs.envelopes(maximum, minimum, len(bridge.spans))
        fz = deck_forces[2, on] if on.sum() > 1 else deck_forces[2]
        fr, amp = force_spectrum(fz, dt)
        dev = None
        if records:
            dev = srss_deviation(amp, records[-1].spectrum_amplitude, fr,
                                 f_min=opt.band_hz[0], f_max=opt.band_hz[1],
                                 floor=deviation_floor(fz))
        records.append(IterationRecord(
            index=j, deviation_percent=dev, road_under_wheels=road_j, contact_forces=forces,
            condensed=condense_to_centre(vehicle, forces), deck_forces=deck_forces,
            spectrum_frequency_hz=fr, spectrum_amplitude=amp,
            histories=outputs.histories(history), span_max_displacement=env[0],
            span_max_positive_moment=env[1], span_min_moment=env[2], span_max_torsion=env[3],
            bridge_warnings=tuple(resp.warnings)))
        if progress is not None:
            progress(j, dev)
        if dev is not None and abs(dev) < opt.tolerance_percent:
            converged = True
            break
        if j < n_max:
            road_j = road + _deck_motion(rec, path, opt.irregularity_from)
            forces_prev = forces
    if not converged:
        last = records[-1].deviation_percent
        text = (f"the iteration did not converge at {ms_to_kmh(speed):.4g} km/h: after "
                f"{len(records)} iteration(s) the eq. 10 deviation is "
                + ("not measurable (one iteration only)" if last is None else f"{last:.3g} %")
                + f", tolerance {opt.tolerance_percent:g} %")
        run_warnings.append(text)
    for r in records:
        run_warnings += [f"iteration {r.index}: {w}" for w in r.bridge_warnings]
    crawl = run_crawl(bridge, vehicle, lane_offset=lane_offset, direction=direction,
                      entry_station=entry_station, load_mode=opt.load_mode,
                      history_stations=hist, speed=speed, centrifugal=opt.centrifugal_mass)
    daf = dynamic_amplification(vehicle_only, crawl)  # the last iteration's, without self-weight
    return SpeedRun(
        speed_kmh=ms_to_kmh(speed), speed=float(speed), dt=float(dt), t=path.t,
        cm_station=path.cm_station, wheel_stations=path.wheel_stations,
        iterations=tuple(records), converged=converged, warnings=tuple(run_warnings),
        crawl_span_max_displacement=crawl.span_max_displacement,
        crawl_span_max_positive_moment=crawl.span_max_positive_moment,
        method=method, **daf,
        lane_offset=float(lane_offset), load_mode=opt.load_mode, integrator=opt.integrator)


def run_moving_force(bridge, vehicle, profile, *, speed: float, options=None, **path_options
                     ) -> SpeedRun:
    """The first iteration only: the rigid-deck contact forces as a moving load on the bridge."""
    opt = options if options is not None else IterationOptions()
    return run_iterative(bridge, vehicle, profile, speed=speed, options=replace(opt),
                         method="moving-force", **path_options)
