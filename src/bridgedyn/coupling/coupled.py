r"""The fully coupled vehicle-bridge run at one speed, and the registry of the three methods.

:func:`run_coupled` sets up the vehicles' paths (:mod:`bridgedyn.coupling.contact`),
the road under every wheel, the bridge representation and the uncoupled part of
the load, integrates with :func:`bridgedyn.coupling.coupled_step.integrate_coupled`
and returns the same :class:`SpeedRun` as the iterative method.

The tyre force acts vertically (deck e_z) at the wheel; the loads the vertical
contact does not carry — the centrifugal force with its moment and the
superelevation and centroid-depth terms of the static wheel loads — are applied
as an uncoupled moving load, exactly as the iterative method's ``"wheels"``
mode applies them (:func:`bridgedyn.coupling.moving_load.wheel_deck_forces`).
A negative contact force (lift-off) is not modelled: the run warns.
:func:`method_runner` maps ``analysis.method`` to the run function of each method.

Units: kN, m, s, t throughout.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sp

from bridgedyn.coupling.contact import (
    DeckContact,
    Traffic,
    VehicleEntry,
    WheelKinematics,
    build_traffic,
)
from bridgedyn.coupling.coupled_step import (
    DirectBridge,
    ModalBridge,
    VehicleBlock,
    integrate_coupled,
)
from bridgedyn.coupling.results import IterationRecord, SpeedRun
from bridgedyn.errors import InputError, require_positive


def _road(profile, traffic: Traffic, approach: str) -> tuple[np.ndarray, np.ndarray]:
    """Road elevation r and its rate ṙ = ± v dr/ds under every wheel (n_wheels, n_t)."""
    r = np.zeros(traffic.station.shape)
    rd = np.zeros(traffic.station.shape)
    for p, sl in zip(traffic.paths, traffic.wheel_slices, strict=True):
        for w, row in enumerate(range(sl.start, sl.stop)):
            track = 0 if (p.wheel_y[w] >= 0.0 or profile.n_tracks == 1) else 1
            s = traffic.station[row]
            r[row] = profile.elevation_at(s, track, outside=0.0)
            rd[row] = p.sign * p.speed * profile.slope_at(s, track, outside=0.0)
    if approach == "smooth":
        r[~traffic.on_deck] = 0.0
        rd[~traffic.on_deck] = 0.0
    return r, rd


def _entries(vehicles, lane_offset: float, direction: str) -> tuple[VehicleEntry, ...]:
    if isinstance(vehicles, VehicleEntry):
        return (vehicles,)
    if hasattr(vehicles, "matrices"):
        return (VehicleEntry(vehicles, lane_offset=lane_offset, direction=direction),)
    out = tuple(v if isinstance(v, VehicleEntry) else
                VehicleEntry(v, lane_offset=lane_offset, direction=direction) for v in vehicles)
    if not out:
        raise InputError("traffic", vehicles, "at least one vehicle")
    return out


def _external_loads(bridge, ops, traffic: Traffic, opt) -> sp.csc_matrix | None:
    """The loads the vertical contact does not carry: centrifugal force, transport to the centroid.

    :func:`bridgedyn.coupling.moving_load.wheel_deck_forces` of the static
    wheel loads, minus the vertical force and its lateral-offset moment that
    the contact applies, i.e. the centrifugal force with its moment and the
    superelevation terms of the static loads (zero on a straight flat deck).
    """
    from bridgedyn.coupling.moving_load import sum_wheel_loads, wheel_deck_forces

    total = None
    for e, p, sl in zip(traffic.entries, traffic.paths, traffic.wheel_slices, strict=True):
        veh = e.vehicle
        st = traffic.station[sl]
        path = _ShiftedPath(p, st, traffic.on_deck[sl])
        P = np.repeat(np.asarray(veh.static_wheel_loads(), float)[:, None], st.shape[1], axis=1)
        g = wheel_deck_forces(veh, P, path, ops.geometry(st), centrifugal=opt.centrifugal_mass)
        g[:, 2] += P * path.wheels_on_deck
        g[:, 3] += P * p.wheel_lateral[:, None] * path.wheels_on_deck
        if not np.any(np.abs(g) > 1e-9 * max(1.0, float(P.max()))):
            continue
        Fv = sum_wheel_loads([ops.at(st[w], "consistent") for w in range(st.shape[0])], g)
        total = Fv if total is None else total + Fv
    return None if total is None else total.tocsc()


class _ShiftedPath:
    """A VehiclePath seen on the common time grid of the traffic (the time-dependent
    attributes are replaced; everything else is the path's own)."""

    def __init__(self, path, stations, on_deck, cm_station=None, deck_length=None) -> None:
        self._path = path
        self.wheel_stations, self.wheels_on_deck = stations, on_deck
        if cm_station is not None:
            self.cm_station = cm_station
            self.cm_on_deck = (cm_station >= 0.0) & (cm_station <= deck_length)
            self.n_t = cm_station.size

    def __getattr__(self, name):
        return getattr(self._path, name)


def run_coupled(bridge, vehicles, profile, *, speed: float, lane_offset: float = 0.0,
                direction: str = "forward", entry_station: float | None = None,
                approach_length: float = 0.0, approach: str = "smooth", options=None,
                progress: Callable[..., None] | None = None, convective: bool = True,
                deck_width: float | None = None) -> SpeedRun:
    """The fully coupled vehicle-bridge run at one speed, as a :class:`SpeedRun`.

    Same inputs and result type as :func:`bridgedyn.coupling.iteration.run_iterative`
    (``method="coupled"``, one record: ``iterations[0]``), so the three
    methods tabulate alike.

    Parameters
    ----------
    bridge : BridgeModel
    vehicles : RoadVehicle, VehicleEntry or sequence of them
        One vehicle (on the path given by ``lane_offset`` and ``direction``)
        or several, each with its own lane, direction, delay and speed.
    profile : RoadProfile
        Road elevation along the stations (track 0 under left wheels, 1 right).
    speed : float
        [m/s] (of every vehicle that does not give its own).
    lane_offset, direction, entry_station, approach_length, approach :
        The path, as for ``run_iterative``.
    options : IterationOptions, optional
        Used fields: ``integrator`` ("newmark" or "modal": the retained
        ``n_modes``, no static correction), ``n_modes``, ``beta``/``gamma``
        (``alpha`` must be 0), ``dt``, ``start_from``, ``history_stations``,
        ``centrifugal_mass``, ``points_per_period``. ``load_mode`` does not
        apply: every tyre acts on the element under it by its shape functions.
    progress : callable, optional
        Called as ``progress(1, None)`` when done.
    convective : bool
        Include v ∂w/∂s in the tyre-damper velocity.
    deck_width : float, optional
        Deck width [m] for the lane check; default ``bridge.deck_width`` if
        the model has one, else no check.

    Returns
    -------
    SpeedRun
        ``iterations[0].contact_forces`` has the wheels of all vehicles
        (vehicle after vehicle); ``condensed`` and ``deck_forces`` are those
        of the first vehicle; the crawl (for the DAF) is that of the first
        vehicle, with the wheels at their own positions.
    """
    from bridgedyn.coupling.crawl import SpanEnvelopes, dynamic_amplification, run_crawl
    from bridgedyn.coupling.deviation import force_spectrum
    from bridgedyn.coupling.iteration import IterationOptions
    from bridgedyn.coupling.moving_load import condensed_deck_forces
    from bridgedyn.coupling.setup import bridge_cache
    from bridgedyn.coupling.time_step import profile_wavelength_min, run_time_step
    from bridgedyn.units import ms_to_kmh
    from bridgedyn.vehicle import condense_to_centre, vehicle_modes

    opt = options if options is not None else IterationOptions()
    require_positive("analysis.speed", speed)
    if approach not in ("smooth", "rough"):
        raise InputError("analysis.approach", approach, "'smooth' or 'rough'")
    if opt.alpha != 0.0:
        raise InputError("analysis.newmark.alpha", opt.alpha,
                         "the coupled solver uses Newmark's rule: alpha must be 0")
    entries = _entries(vehicles, lane_offset, direction)
    cache = bridge_cache(bridge)
    ops = cache.operators
    modes = cache.modes(opt.n_modes)
    warn: list[str] = []
    lam_min = profile_wavelength_min(profile)
    f_veh = max(float(np.max(vehicle_modes(e.vehicle).frequencies_hz)) for e in entries)
    f_br = float(np.max(modes.frequencies_hz))
    v_max = max(speed if e.speed is None else e.speed for e in entries)
    dt, notes = run_time_step(f_veh, f_br, v_max, lam_min, dt=opt.dt,
                              points_per_period=opt.points_per_period)
    warn += notes
    width = deck_width if deck_width is not None else getattr(bridge, "deck_width", None)
    traffic = build_traffic(entries, dt=dt, deck_length=bridge.deck_length,
                            entry_station=entry_station, approach_length=approach_length,
                            deck_width=width, default_speed=speed)
    r, rd = _road(profile, traffic, approach)
    kin = WheelKinematics(t=traffic.t, station=traffic.station, lateral=traffic.lateral,
                          on_deck=traffic.on_deck, road=r, road_rate=rd)
    # Each tyre on the element under it by its shape functions, whatever load_mode says:
    # the paper's node lumping is a device of the uncoupled method, and the DAF's crawl
    # ("wheels") must see the same load distribution.
    contact = DeckContact(bridge, kin, "consistent")
    hist = opt.history_stations if opt.history_stations is not None \
        else tuple(0.5 * (a + b) for a, b in bridge.spans)
    outputs = cache.outputs(tuple(hist))
    C, a0, a1 = bridge.rayleigh(cache.modes(max(bridge.damping_modes)))
    asm = bridge.assembly
    if opt.integrator == "modal":
        rep = ModalBridge(modes.phi, modes.omega, rayleigh=(a0, a1))
    elif opt.integrator == "newmark":
        rep = DirectBridge(asm.M, C, asm.K)
    else:
        raise InputError("analysis.integrator", opt.integrator, "'newmark' or 'modal'")
    ext = _external_loads(bridge, ops, traffic, opt)
    external = None
    if ext is not None:
        ptr, idx, val = ext.indptr, ext.indices, ext.data

        def external(i: int) -> np.ndarray:
            f = np.zeros(asm.n_free)
            f[idx[ptr[i]:ptr[i + 1]]] = val[ptr[i]:ptr[i + 1]]
            return f

    beta = 0.25 if opt.beta is None else opt.beta
    gamma = 0.5 if opt.gamma is None else opt.gamma
    h = integrate_coupled(rep, VehicleBlock.of([e.vehicle for e in entries]), contact,
                          output_operator=outputs.operator, history_rows=outputs.history_rows,
                          beta=beta, gamma=gamma, convective=convective, external=external)
    maximum, minimum, history = h.maximum, h.minimum, h.outputs
    vehicle_only = SpanEnvelopes(*outputs.envelopes(maximum, minimum, len(bridge.spans)))
    if opt.start_from == "self-weight":
        sw = outputs.operator @ cache.self_weight_state() + outputs.self_weight_correction
        maximum, minimum = maximum + sw, minimum + sw
        history = history + sw[outputs.history_rows][:, None]
    env = outputs.envelopes(maximum, minimum, len(bridge.spans))
    if np.any(h.contact_forces < 0.0):
        w = np.flatnonzero((h.contact_forces < 0.0).any(axis=1))
        warn.append(f"wheel lift-off (negative contact force) at wheel(s) {(w + 1).tolist()}: "
                    "the linear contact model pulls the wheel down; results are not reliable")
    first, p0, sl0 = entries[0].vehicle, traffic.paths[0], traffic.wheel_slices[0]
    forces0 = h.contact_forces[sl0]
    view = _ShiftedPath(p0, traffic.station[sl0], traffic.on_deck[sl0], traffic.cm_station[0],
                        bridge.deck_length)
    geo = ops.geometry(traffic.cm_station[0])
    deck_forces = condensed_deck_forces(first, forces0, view, geo,
                                        centrifugal=opt.centrifugal_mass)
    on = view.cm_on_deck
    fr, amp = force_spectrum(deck_forces[2, on] if on.sum() > 1 else deck_forces[2], dt)
    record = IterationRecord(
        index=1, deviation_percent=None, road_under_wheels=r + h.deck_under_wheels,
        contact_forces=h.contact_forces, condensed=condense_to_centre(first, forces0),
        deck_forces=deck_forces, spectrum_frequency_hz=fr, spectrum_amplitude=amp,
        histories=outputs.histories(history), span_max_displacement=env[0],
        span_max_positive_moment=env[1], span_min_moment=env[2], span_max_torsion=env[3])
    crawl = run_crawl(bridge, first, lane_offset=entries[0].lane_offset,
                      direction=entries[0].direction, entry_station=entry_station,
                      load_mode="wheels", history_stations=hist,
                      speed=speed if entries[0].speed is None else entries[0].speed,
                      centrifugal=opt.centrifugal_mass)
    daf = dynamic_amplification(vehicle_only, crawl)
    if len(entries) > 1:
        warn.append("several vehicles: the DAF divides by the crawl of the first vehicle alone")
    if progress is not None:
        progress(1, None)
    return SpeedRun(
        speed_kmh=ms_to_kmh(speed), speed=float(speed), dt=float(dt), t=traffic.t,
        cm_station=traffic.cm_station[0], wheel_stations=traffic.station, iterations=(record,),
        converged=True, warnings=tuple(warn),
        crawl_span_max_displacement=crawl.span_max_displacement,
        crawl_span_max_positive_moment=crawl.span_max_positive_moment,
        method="coupled", **daf,
        lane_offset=float(entries[0].lane_offset),
        load_mode="wheels", integrator=opt.integrator)


#: The analysis methods by their scenario name (``analysis.method``).
METHOD_NAMES = ("moving-force", "iterative", "coupled")


def method_runner(method: str) -> Callable[..., SpeedRun]:
    """The run function of an analysis method: ``f(bridge, vehicle, profile, *, speed, ...)``.

    Raises
    ------
    InputError
        ``analysis.method`` not one of :data:`METHOD_NAMES` (with the closest name).
    """
    import difflib

    from bridgedyn.coupling import iteration

    runners = {"moving-force": iteration.run_moving_force, "iterative": iteration.run_iterative,
               "coupled": run_coupled}
    if method not in runners:
        close = difflib.get_close_matches(str(method), METHOD_NAMES, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise InputError("analysis.method", method, f"one of {', '.join(METHOD_NAMES)}{hint}")
    return runners[method]


__all__ = ["METHOD_NAMES", "VehicleEntry", "method_runner", "run_coupled"]
