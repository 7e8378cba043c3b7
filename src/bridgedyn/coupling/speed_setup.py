"""Everything the three methods share at one speed, built once: :class:`SpeedSetup`.

Validate, build, loop, result record (the shape of scipy's ``solve_ivp``):
:meth:`SpeedSetup.build` takes the prepared bridge, the typed options, the
vehicle(s), the road profile and the speed, and fixes the time step (with its
reasons), the paths on the deck, the road under the wheels, the outputs kept
(the recorder's spec), the damping and the integrator, and the load placement
and eq. 9 read-out (:mod:`bridgedyn.coupling.placement`). A method is a short
loop over it (:mod:`bridgedyn.coupling.iteration`,
:mod:`bridgedyn.coupling.coupled`); :meth:`SpeedSetup.finish` solves the crawl,
forms the DAFs and returns the speed's :class:`SpeedRun`. Units: m, s, kN, kN·m, rad.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from bridgedyn.coupling.complete_modes import (
    BridgeIntegration,
    CompleteModalNewmark,
    choose_direct_solver,
    is_rayleigh,
)
from bridgedyn.coupling.contact import Traffic, VehicleEntry, build_traffic
from bridgedyn.coupling.crawl import dynamic_amplification, run_crawl, run_traffic_crawl
from bridgedyn.coupling.deviation import force_spectrum
from bridgedyn.coupling.options import AnalysisOptions, LoadOptions
from bridgedyn.coupling.path import (
    DEFAULT_LANE,
    DeckAxis,
    Lane,
    default_run_out,
    peak_speed,
    run_up_length,
    travel_state,
)
from bridgedyn.coupling.placement import LoadPlacement
from bridgedyn.coupling.plausibility import check_run
from bridgedyn.coupling.prepared import Outputs, PreparedBridge
from bridgedyn.coupling.results import IterationRecord, SpanEnvelopes, SpeedRun
from bridgedyn.coupling.time_step import profile_wavelength_min, run_time_step
from bridgedyn.coupling.vehicle_run import VehicleFilter
from bridgedyn.errors import InputError, require_positive
from bridgedyn.solvers import StructureMatrices, recording_integrator
from bridgedyn.units import ms_to_kmh
from bridgedyn.vehicle import condense_to_centre, vehicle_modes


@dataclass(frozen=True, eq=False)
class SpeedSetup:
    """The shared set-up of one speed (module docstring); build with :meth:`build`.

    Attributes
    ----------
    prepared : PreparedBridge
    options : AnalysisOptions
    entries : tuple of VehicleEntry
        The vehicles, the first on ``lane`` (only the first for the iterative method).
    lane : Lane
    speed : float
        [m/s] (of every vehicle that does not give its own).
    dt : float
        Time step [s].
    notes : tuple of str
        Anything about the step or the road that makes the run less trustworthy.
    traffic : Traffic
        Every vehicle's path on the common time grid.
    road, road_rate : ndarray (n_wheels, n_t)
        Road elevation r [m] and dr/dt [m/s] under every wheel.
    outputs : Outputs
        The fixed outputs kept (envelopes, station histories).
    dt_note : str
        What set dt (:class:`bridgedyn.coupling.time_step.TimeStep`).
    """

    prepared: PreparedBridge
    options: AnalysisOptions
    entries: tuple[VehicleEntry, ...]
    lane: Lane
    speed: float
    dt: float
    notes: tuple[str, ...]
    traffic: Traffic
    road: np.ndarray
    road_rate: np.ndarray
    outputs: Outputs
    dt_note: str = ""

    @classmethod
    def build(cls, bridge, options: AnalysisOptions, vehicles, profile, speed: float,
              lane: Lane = DEFAULT_LANE) -> SpeedSetup:
        """Validate and build the set-up (``vehicles``: a vehicle, a VehicleEntry or a list)."""
        require_positive("analysis.speed", speed)
        prepared = PreparedBridge.of(bridge)
        bridge = prepared.bridge
        entries = _entries(vehicles, lane)
        ig = options.integration
        f_veh = max(float(np.max(vehicle_modes(e.vehicle).frequencies_hz)) for e in entries)
        v_max = max(peak_speed(speed if e.speed is None else e.speed, e.acceleration,
                               bridge.deck_length + e.vehicle.length) for e in entries)
        step = run_time_step(f_veh, prepared.modes(ig.n_modes), v_max,
                             profile_wavelength_min(profile), dt=ig.dt,
                             points_per_period=ig.points_per_period)
        dt = step.dt
        approach = approach_length(lane, entries, speed, profile, bridge.deck_length)
        run_out = (default_run_out(float(np.min(prepared.modes(ig.n_modes).frequencies_hz)))
                   if ig.run_out is None else float(ig.run_out))
        traffic = build_traffic(entries, dt=dt, deck_length=bridge.deck_length,
                                entry_station=lane.entry_station, approach_length=approach,
                                deck_width=getattr(bridge, "deck_width", None),
                                default_speed=speed, run_out=run_out,
                                axis=DeckAxis.of(bridge, prepared.operators))
        road, rate, road_notes = road_under_wheels(profile, traffic, lane.approach)
        return cls(prepared, options, entries, lane, float(speed), float(dt),
                   step.warnings + tuple(road_notes) + tuple(prepared.notes), traffic, road,
                   rate, prepared.outputs(ig.history_stations), step.note)

    # ------------------------------------------------------------ shared pieces
    @property
    def bridge(self):
        """The bridge model."""
        return self.prepared.bridge

    @property
    def vehicle(self):
        """The first (for the iterative method: the only) vehicle."""
        return self.entries[0].vehicle

    @property
    def path(self):
        """The first vehicle's path."""
        return self.traffic.paths[0]

    @cached_property
    def modes(self):
        """The retained bridge modes."""
        return self.prepared.modes(self.options.integration.n_modes)

    @cached_property
    def damping(self):
        """Rayleigh damping ``(C, a0, a1)``."""
        return self.prepared.rayleigh()

    @cached_property
    def modal_ratios(self) -> np.ndarray | None:
        """The bridge's modal damping ratios of the retained modes when the scenario gives
        them (``damping.modal_ratios``; the modal integrator uses them) or an imported bridge
        carries per-mode ratios, else None."""
        if self.prepared.damping_ratios is not None:
            return np.asarray(self.prepared.damping_ratios)
        damping = getattr(self.bridge, "damping", None)
        if damping is None or not getattr(damping, "modal_ratios", ()):
            return None
        return self.bridge.modal_damping_ratios(self.modes)

    @cached_property
    def views(self) -> tuple:
        """Each vehicle's path on the common time grid (a lone vehicle: its own path)."""
        tr = self.traffic
        if len(self.entries) == 1:
            return (tr.paths[0],)
        return tuple(p.on_grid(tr.station[sl], tr.on_deck[sl], tr.cm_station[k])
                     for k, (p, sl) in enumerate(zip(tr.paths, tr.wheel_slices, strict=True)))

    @cached_property
    def placements(self) -> tuple[LoadPlacement, ...]:
        """Load and eq. 9 read-out operators of every vehicle along its path (common grid)."""
        return tuple(LoadPlacement.build(self.prepared.operators, e.vehicle, view,
                                         self.options.loads,
                                         self.options.iteration.irregularity_from)
                     for e, view in zip(self.entries, self.views, strict=True))

    @property
    def placement(self) -> LoadPlacement:
        """Load and eq. 9 read-out operators of the first vehicle along its path."""
        return self.placements[0]

    @property
    def readouts(self) -> tuple:
        """Eq. 9's read-outs of every vehicle, vehicle after vehicle."""
        return tuple(r for pl in self.placements for r in pl.readouts)

    @cached_property
    def vehicle_filters(self) -> tuple[VehicleFilter, ...]:
        """Every vehicle's rigid-deck response (steps 1 and 6), for this dt."""
        return tuple(VehicleFilter(e.vehicle, self.dt, view)
                     for e, view in zip(self.entries, self.views, strict=True))

    @property
    def vehicle_filter(self) -> VehicleFilter:
        """The first vehicle's rigid-deck response (steps 1 and 6), for this dt."""
        return self.vehicle_filters[0]

    @cached_property
    def bridge_integration(self) -> BridgeIntegration:
        """Which solver :attr:`integrator` is and why (the run output's line): for
        ``"newmark"`` the complete modal Newmark where it is exact, else the banded one
        (:func:`bridgedyn.coupling.complete_modes.choose_direct_solver`)."""
        ig = self.options.integration
        if ig.integrator != "newmark":
            fix = " with static correction" if ig.static_correction else ""
            return BridgeIntegration("modal", f"modal superposition ({self.modes.omega.size} "
                                              f"modes{fix})")
        asm = self.bridge.assembly
        C, a0, a1 = self.damping
        return choose_direct_solver(ig.direct_solver, alpha=ig.alpha,
                                    classical=is_rayleigh(C, asm.K, asm.M, a0, a1),
                                    n_free=asm.n_free,
                                    modes=lambda: self.prepared.complete_modes)

    @cached_property
    def integrator(self):
        """The bridge's recording integrator for this dt (:data:`bridgedyn.solvers.INTEGRATORS`,
        or the complete modal Newmark: :attr:`bridge_integration`)."""
        ig = self.options.integration
        asm = self.bridge.assembly
        C, a0, a1 = self.damping
        # Its maps are keyed by the modes, so one cache per bridge serves both paths.
        cache = self.prepared.integrator_cache
        if self.bridge_integration.solver == "complete-modal":
            return CompleteModalNewmark(asm.K, asm.M, self.prepared.complete_modes, (a0, a1),
                                        self.dt, beta=ig.beta, gamma=ig.gamma, cache=cache)
        structure = StructureMatrices(asm.K, asm.M, C, (a0, a1), self.modes,
                                      k_solve=self.prepared.k_solve,
                                      modal_ratios=self.modal_ratios, cache=cache)
        return recording_integrator(ig.integrator, structure, self.dt, beta=ig.beta,
                                    gamma=ig.gamma, alpha=ig.alpha,
                                    static_correction=ig.static_correction)

    @cached_property
    def self_weight_outputs(self) -> np.ndarray | None:
        """The self-weight state's outputs, added with ``start_from="self-weight"``."""
        if self.options.integration.start_from != "self-weight":
            return None
        o = self.outputs
        return o.operator @ self.prepared.self_weight_state() + o.self_weight_correction

    # ------------------------------------------------------------------ steps
    def vehicle_response(self, road: np.ndarray):
        """The first vehicle on a rigid deck with the (equivalent) road ``road`` under it."""
        return self.vehicle_filter.response(road, wheel_positions=self.path.wheel_stations)

    def vehicle_responses(self, road: np.ndarray) -> tuple:
        """Every vehicle on a rigid deck, each on its rows of the (equivalent) road ``road``
        (n_wheels of all vehicles, n_t): one VehicleResponse per vehicle."""
        return tuple(f.response(road[sl], wheel_positions=view.wheel_stations)
                     for f, view, sl in zip(self.vehicle_filters, self.views,
                                            self.traffic.wheel_slices, strict=True))

    def traffic_deck_forces(self, forces: np.ndarray) -> tuple[np.ndarray, ...]:
        """Eqs. 4-8 of every vehicle: its condensed deck forces (6, n_t) at its CM."""
        return tuple(pl.deck_forces(forces[sl]) for pl, sl in
                     zip(self.placements, self.traffic.wheel_slices, strict=True))

    def traffic_load(self, forces: np.ndarray, deck_forces) -> sp.csc_matrix:
        """The free-DOF load history (n_free, n_t) of every vehicle's tyre forces, summed
        (``deck_forces``: :meth:`traffic_deck_forces`)."""
        total = None
        for pl, sl, g in zip(self.placements, self.traffic.wheel_slices, deck_forces,
                             strict=True):
            F = pl.load(forces[sl], g)
            total = F if total is None else total + F
        return total.tocsc()

    def deck_under_wheels(self, readouts: tuple[np.ndarray, ...]) -> np.ndarray:
        """Eq. 9: the deck's vertical motion under every wheel of every vehicle
        (n_wheels, n_t), each vehicle's from its own read-outs of the one bridge response."""
        out, i = [], 0
        for pl in self.placements:
            n = len(pl.readouts)
            out.append(pl.deck_under_wheels(tuple(readouts[i:i + n])))
            i += n
        return np.vstack(out)

    @cached_property
    def recorded_outputs(self) -> Outputs:
        """The outputs a recorded iteration keeps (``recording.outputs``: all of
        :attr:`outputs`, or those of the span envelopes and the history stations)."""
        return self.outputs.select(self.options.recording.outputs)

    def bridge_response(self, F, recorded: bool = True):
        """Integrate the bridge from rest under F (n_free, n_t): the recorded outputs
        (:attr:`recorded_outputs`; none if not ``recorded``) and the eq. 9 read-outs of every
        vehicle (from rest: the steps of the vehicles' run-up on the approach, before the
        first load, are integrated too and give the rest state)."""
        if recorded:
            rec = self.recorded_outputs.recorder(F.shape[1], self.readouts)
            return self.integrator.run_recorded(F, rec)
        rec = self.outputs.readout_recorder(F.shape[1], self.readouts)
        return self.integrator.run_recorded(F, rec)

    def record(self, index: int, deviation, road, forces, deck_forces, response,
               bridge_warnings=(), time_deviation=None, vehicle_acceleration=None,
               recorded: bool = True) -> tuple[IterationRecord, SpanEnvelopes]:
        """The iteration record of a bridge response (a :class:`~bridgedyn.solvers.Recorded`
        of :attr:`recorded_outputs`, or of the read-outs only if not ``recorded``: then the
        span maxima are NaN and the histories and envelopes None), and its span envelopes
        without self-weight (the DAF's numerator).

        ``vehicle_acceleration`` (n_vehicle_dofs, n_t): the vehicle DOFs' accelerations;
        default: those of the first vehicle's rigid-deck response on ``road`` (the one
        this iteration ran, :meth:`vehicle_response`).
        """
        n_spans = len(self.bridge.spans)
        o = self.recorded_outputs
        if recorded:
            maximum, minimum, history = response.maximum, response.minimum, response.history
            vehicle_only = o.envelopes(maximum, minimum, n_spans)
            sw = self._recorded_self_weight
            if sw is not None:
                maximum, minimum = maximum + sw, minimum + sw
                history = history + sw[o.history_rows][:, None]
            env = o.envelopes(maximum, minimum, n_spans)
            histories = o.histories(history, response.rate_history)
            extra = self._deck_records(response, sw)
            what = self.options.recording.outputs
        else:
            env = vehicle_only = SpanEnvelopes(*np.full((4, n_spans), np.nan))
            histories, extra, what = None, {}, "none"
        fr, amp = self.spectrum(deck_forces)
        if vehicle_acceleration is None:
            vehicle_acceleration = self.vehicle_response(road).a
        rec = IterationRecord(
            index=index, deviation_percent=deviation, road_under_wheels=road,
            contact_forces=forces, condensed=condense_to_centre(self.vehicle, forces[:self._n0]),
            deck_forces=deck_forces, spectrum_frequency_hz=fr, spectrum_amplitude=amp,
            histories=histories,
            span_max_displacement=env.span_max_displacement,
            span_max_positive_moment=env.span_max_positive_moment,
            span_min_moment=env.span_min_moment, span_max_torsion=env.span_max_torsion,
            bridge_warnings=tuple(bridge_warnings), time_deviation_percent=time_deviation,
            vehicle_acceleration=vehicle_acceleration,
            vehicle_dofs=self._vehicle_dofs(vehicle_acceleration.shape[0]), outputs=what,
            **extra)
        return rec, vehicle_only

    @cached_property
    def _recorded_self_weight(self) -> np.ndarray | None:
        """:attr:`self_weight_outputs` of the :attr:`recorded_outputs` rows (or None)."""
        sw = self.self_weight_outputs
        rows = self.recorded_outputs.source_rows
        return sw if sw is None or rows is None else sw[rows]

    def _vehicle_dofs(self, n: int) -> tuple[str, ...]:
        """Labels of the vehicle DOF rows (the first ``n`` of all vehicles, stacked)."""
        out = []
        for k, e in enumerate(self.entries):
            v = e.vehicle
            body = tuple(v.body_motion)
            own = body + tuple(f"wheel {w + 1}" for w in range(v.n_dof - len(body)))
            out += [m if k == 0 else f"vehicle {k + 1}: {m}" for m in own]
        return tuple(out[:n])

    def _deck_records(self, response, sw) -> dict:
        """Deck envelopes, support reactions and pier responses of a recorded response (none
        when only the span outputs are recorded)."""
        o, t, cm = self.recorded_outputs, self.traffic.t, self.traffic.cm_station[0]
        if response.extremes is None or o.source_rows is not None:
            return {}
        return {"deck_envelopes": o.deck_envelopes(response, t, cm, sw),
                "support_reactions": o.support_reactions(response, t, cm, sw),
                "pier_responses": o.pier_responses(response, t, cm, sw)}

    @property
    def _n0(self) -> int:
        sl = self.traffic.wheel_slices[0]
        return sl.stop - sl.start

    def vertical_force(self, deck_forces: np.ndarray, k: int = 0) -> np.ndarray:
        """F_z of vehicle k while its CM is on the deck (all of it if at most one step is):
        eq. 10's input."""
        on = self.traffic.paths[k].on_deck(self.traffic.cm_station[k])
        return deck_forces[2, on] if on.sum() > 1 else deck_forces[2]

    def spectrum(self, deck_forces: np.ndarray, k: int = 0):
        """One-sided amplitude spectrum of vehicle k's vertical force (eq. 10's input).

        Kept for the last few deck-force arrays asked (an iteration's spectrum is asked by
        its record and by the next iteration's eq. 10): the same array object gives the
        same spectrum without another FFT."""
        memo = self._spectra
        for held, kk, out in memo:
            if held is deck_forces and kk == k:
                return out
        out = force_spectrum(self.vertical_force(deck_forces, k), self.dt)
        memo.append((deck_forces, k, out))
        del memo[:-4]
        return out

    @cached_property
    def _spectra(self) -> list:
        return []

    @property
    def any_on_deck(self) -> np.ndarray:
        """(n_t,) bool: some vehicle's CM is on the deck."""
        tr = self.traffic
        return np.any([p.on_deck(cm) for p, cm in zip(tr.paths, tr.cm_station, strict=True)],
                      axis=0)

    # ----------------------------------------------------------------- finish
    def finish(self, records, dynamic: SpanEnvelopes, *, method: str, converged: bool,
               warnings=(), crawl_loads: LoadOptions | None = None) -> SpeedRun:
        """The speed's result: the crawl (of the vehicle, or of the whole traffic on this
        grid), the DAFs of ``dynamic`` over it."""
        first = self.entries[0]
        loads = self.options.loads if crawl_loads is None else crawl_loads
        stations = tuple(self.outputs.history_stations)
        if len(self.entries) > 1:
            crawl = run_traffic_crawl(self.prepared, self.traffic, loads=loads,
                                      history_stations=stations)
        else:
            crawl = run_crawl(self.prepared, first.vehicle,
                              Lane(lane_offset=first.lane_offset, direction=first.direction,
                                   entry_station=self.lane.entry_station), loads=loads,
                              history_stations=stations,
                              speed=self.speed if first.speed is None else first.speed)
        daf = dynamic_amplification(dynamic, crawl)
        implausible = check_run(self, records[-1], dynamic, daf)
        return SpeedRun(
            speed_kmh=ms_to_kmh(self.speed), speed=self.speed, dt=self.dt, dt_note=self.dt_note,
            t=self.traffic.t,
            cm_station=self.traffic.cm_station[0], wheel_stations=self.traffic.station,
            iterations=tuple(records), converged=converged,
            warnings=tuple(self.notes) + tuple(warnings) + tuple(implausible),
            crawl_span_max_displacement=crawl.span_max_displacement,
            crawl_span_max_positive_moment=crawl.span_max_positive_moment,
            crawl_histories=crawl.histories, crawl_cm_station=crawl.cm_station,
            daf_displacement=daf.displacement, daf_moment=daf.moment,
            daf_negative_moment=daf.negative_moment, daf_torsion=daf.torsion,
            daf_null_reasons=daf.null_reasons, method=method,
            lane_offset=float(first.lane_offset), load_mode=loads.load_mode,
            integrator=self.options.integration.integrator,
            bridge_integration=self._integration_line(method))

    def _integration_line(self, method: str) -> str:
        """What integrated the bridge: the coupled solver its own, else :attr:`integrator`."""
        if method != "coupled":
            return self.bridge_integration.line
        if self.options.integration.integrator != "newmark":
            what = f"{self.modes.omega.size} modes"
        elif self.bridge_integration.solver == "complete-modal":
            what = (f"Newmark on every mode, {self.bridge.assembly.n_free}: exact for "
                    "Rayleigh damping")
        else:
            what = "Newmark on the full model"
        return f"bridge integration: coupled vehicle-bridge solver ({what})"


def _entries(vehicles, lane: Lane) -> tuple[VehicleEntry, ...]:
    """The vehicles as entries; a bare vehicle drives on ``lane``."""
    if isinstance(vehicles, VehicleEntry) or hasattr(vehicles, "matrices"):
        vehicles = [vehicles]
    out = tuple(v if isinstance(v, VehicleEntry) else
                VehicleEntry(v, lane_offset=lane.lane_offset, direction=lane.direction,
                             acceleration=lane.acceleration)
                for v in vehicles)
    if not out:
        raise InputError("traffic", vehicles, "at least one vehicle")
    return out


def approach_length(lane: Lane, entries, speed: float, profile=None,
                    deck_length: float | None = None) -> float:
    """The lane's approach run-up [m]; None: the longest :func:`run_up_length` of the vehicles
    (one length for all, so that every vehicle's delay keeps its meaning), shortened to what
    the road profile covers before the entry (a measured road may be short: the vehicle then
    starts where the road starts, rather than before a step)."""
    if lane.approach_length is not None:
        return float(lane.approach_length)
    run_up = max(run_up_length(e.vehicle, speed if e.speed is None else e.speed)
                 for e in entries)
    if profile is None or deck_length is None:
        return run_up
    length = max(float(np.ptp(e.vehicle.wheel_x)) for e in entries)
    entry = lane.entry_station
    forward = all(e.direction == "forward" for e in entries)
    if entry is None:
        entry = 0.0 if forward else deck_length
    room = (entry - float(profile.x[0])) if forward else (float(profile.x[-1]) - entry)
    return float(np.clip(room - length, 0.0, run_up))


def approach_taper(station: np.ndarray, deck_length: float, length: float
                   ) -> tuple[np.ndarray, np.ndarray]:
    """The smooth approach's weight of the road profile and its slope d/ds [1/m].

    1 on the deck, a raised cosine 0.5 (1 + cos(π d / length)) at the distance
    d off the deck end within ``length``, 0 beyond (no step in the road; with
    ``length`` 0 the road steps at the deck end, as a flat approach must).
    """
    below, above = -station, station - deck_length
    d = np.maximum(np.maximum(below, above), 0.0)
    if length <= 0.0:
        on = (d <= 0.0).astype(float)
        return on, np.zeros_like(on)
    x = np.clip(d / length, 0.0, 1.0)
    weight = 0.5 * (1.0 + np.cos(np.pi * x))
    dd_ds = np.where(below > 0.0, -1.0, np.where(above > 0.0, 1.0, 0.0))
    slope = np.where(x < 1.0, -0.5 * np.pi / length * np.sin(np.pi * x), 0.0) * dd_ds
    return weight, slope


def road_under_wheels(profile, traffic: Traffic, approach: str
                      ) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Road elevation r, its rate ṙ = ± v dr/dσ under every wheel (n_wheels, n_t), and notes.

    The profile's abscissa is the distance σ along the vehicle's lane (what a
    profilometer driven in the lane records; σ = the axis station on a straight deck and
    before the first curve, :meth:`VehiclePath.lane_distance`), so the wavelengths the
    vehicle sees at v are the profile's own. Track 0 is under the left wheels, 1 under
    the right. ``approach="rough"``: the profile everywhere; ``"smooth"``: the profile
    blended to a flat road off the deck over each path's approach length
    (:func:`approach_taper`).
    """
    if approach not in ("smooth", "rough"):
        raise InputError("analysis.approach", approach, "'smooth' or 'rough'")
    r = np.zeros(traffic.station.shape)
    rd = np.zeros(traffic.station.shape)
    notes = []
    lo, hi = float(profile.x[0]), float(profile.x[-1])
    for p, sl in zip(traffic.paths, traffic.wheel_slices, strict=True):
        speed = p.sign * travel_state(p.on_grid(traffic.station[sl], None))[0]
        for w, row in enumerate(range(sl.start, sl.stop)):
            track = 0 if (p.wheel_y[w] >= 0.0 or profile.n_tracks == 1) else 1
            s = traffic.station[row]
            x = p.lane_distance(s)
            elev = profile.elevation_at(x, track, outside=0.0)
            slope = profile.slope_at(x, track, outside=0.0)
            if approach == "smooth":
                weight, d_weight = approach_taper(s, p.deck_length, p.approach_length)
                elev, slope = weight * elev, weight * slope + d_weight * elev
            r[row] = elev
            rd[row] = speed * slope
            # Only where the road matters: up to the exit (after it the vehicle is off the deck).
            used = x[:min(p.n_exit, x.size)]
            if approach == "rough" and np.any((used < lo) | (used > hi)):
                notes.append(f"the road profile ({lo:g} to {hi:g} m) does not cover wheel "
                             f"{row + 1}'s whole path: it sees a flat road there")
    return r, rd, notes
