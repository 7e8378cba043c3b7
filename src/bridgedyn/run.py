"""Run a scenario end to end: build vehicle, road and bridge, and analyse every speed.

This is the orchestration of the paper's flowchart (Schmidt & Mazzilli 2017,
Fig. 9) for a whole scenario: the vehicle and bridge models and their modes
(Table 3), one road profile drawn from the scenario seed and shared by every
speed (so the speeds differ only in speed), then per speed the iterative method
(or its first iteration only, ``method = "moving-force"``) from
:mod:`bridgedyn.coupling`. No file is written here; see
:func:`bridgedyn.results.store.write_run`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from bridgedyn import __version__
from bridgedyn.bridge.analysis import check_mechanisms
from bridgedyn.coupling import PreparedBridge, VehicleEntry, method_runner
from bridgedyn.errors import InputError
from bridgedyn.inputs.bridge import ImportedBridgeInput
from bridgedyn.inputs.scenario import Scenario
from bridgedyn.sizing import check_run_size, check_scenario
from bridgedyn.threads import blas_threads, check_threads, numba_threads, run_threads
from bridgedyn.units import kmh_to_ms

#: Road beyond the vehicle's extreme wheels at both ends of the path [m], so that
#: every wheel position of the run lies inside the synthesised profile.
ROAD_MARGIN = 5.0


@dataclass(frozen=True)
class RunProgress:
    """What :func:`run_scenario` reports to its ``progress`` callback.

    Attributes
    ----------
    speed_kmh : float
        Speed being analysed [km/h].
    speed_index, n_speeds : int
        0-based index of the speed and number of speeds.
    iteration : int
        1-based iteration just finished (0 before the first).
    deviation_percent : float or None
        Eq. 10 deviation of that iteration (None for the first).
    stage : {"iteration", "done"}
        An iteration finished, or the whole speed.
    converged : bool
        Meaningful with ``stage == "done"``.
    """

    speed_kmh: float
    speed_index: int
    n_speeds: int
    iteration: int
    deviation_percent: float | None
    stage: str
    converged: bool = False


@dataclass(frozen=True)
class RunResult:
    """Everything a scenario run produced.

    Attributes
    ----------
    scenario : Scenario
        The scenario as run (speeds included).
    runs : tuple of SpeedRun
        One per speed, in the order of ``scenario.analysis.speeds_kmh``.
    bridge_modes : BridgeModes or None
        The bridge's lowest modes (Table 3); None without a bridge.
    vehicle_modes : VehicleModes
        The vehicle's modes (Table 3).
    version : str
        bridgedyn version.
    seed : int
        The scenario seed.
    bridge : BridgeModel or None
        The bridge model (for figures and post-processing).
    profile : RoadProfile
        The road profile used by every speed.
    accurate_scheme : RunResult or None
        The same scenario run with the accurate load scheme beside its own
        (``bridgedyn run`` with no argument: :func:`bridgedyn.cli.run.accurate_scheme`).
    """

    scenario: Scenario
    runs: tuple
    bridge_modes: object
    vehicle_modes: object
    version: str
    seed: int
    bridge: object = None
    profile: object = None
    accurate_scheme: object = None

    @property
    def converged(self) -> bool:
        """True when every speed converged."""
        return all(r.converged for r in self.runs)

    @property
    def summary(self) -> dict:
        """The ``summary.json`` content of this run (:func:`bridgedyn.results.summary.summary`)."""
        from bridgedyn.results.summary import summary

        return summary(self)

    def to_xarray(self):
        """The run as an :class:`xarray.DataTree`, what ``results.nc`` holds: the root
        dataset (per-speed and per-span values, modes) and one group per speed with its
        own ``time`` coordinate (:func:`bridgedyn.results.dataset.to_datasets`)."""
        import xarray as xr

        from bridgedyn.results.dataset import to_datasets

        return xr.DataTree.from_dict(to_datasets(self))

    def write(self, out_dir, *, figures: bool = True) -> tuple:
        """Write the run's files into ``out_dir`` (:func:`bridgedyn.results.store.write_run`)."""
        from bridgedyn.results.store import write_run

        return write_run(self, out_dir, figures=figures)


@dataclass(frozen=True)
class ScenarioModes:
    """The natural modes of a scenario's vehicle and bridge (Table 3).

    Attributes
    ----------
    vehicle : VehicleModes
        Frequencies [Hz] and labels of the vehicle's modes.
    bridge : BridgeModes or None
        Frequencies [Hz], types and shapes of the lowest bridge modes; None
        without a ``[bridge]`` table.
    """

    vehicle: object
    bridge: object = None


def modes(scenario: Scenario, *, n_modes: int = 6) -> ScenarioModes:
    """The vehicle's modes and the bridge's lowest ``n_modes`` modes of ``scenario``."""
    from bridgedyn.vehicle import vehicle_modes

    bridge = None
    if isinstance(scenario.bridge, ImportedBridgeInput):
        bridge = _imported(scenario).modes(int(n_modes))
    elif scenario.bridge is not None:
        model = scenario.bridge.build()
        bridge = model.modes(min(int(n_modes), model.assembly.n_free - 1))
    return ScenarioModes(vehicle=vehicle_modes(scenario.vehicle.build()), bridge=bridge)


def road_extent(scenario: Scenario, deck_length: float,
                vehicle_length: float) -> tuple[float, float]:
    """Stations [m] from which and to which the road profile must exist for every speed.

    Covers the approach road before either deck end (the direction may be
    reversed), an explicit entry station, the vehicle's own length plus
    :data:`ROAD_MARGIN` at both ends, and the distance a delayed [[traffic]]
    vehicle starts behind the first.
    """
    a = scenario.analysis
    approach = a.approach_length
    if approach is None and getattr(scenario.road, "profile_csv", None) is not None:
        approach = 0.0      # a measured road: the default run-up is what it covers (SpeedSetup)
    elif approach is None:
        # The default run-up at the scenario's fastest speed (the synthesised road, one random
        # realisation over this extent, is that of the scenario's speeds together).
        from bridgedyn.coupling.path import run_up_length

        approach = run_up_length(scenario.vehicle.build(), kmh_to_ms(max(a.speeds_kmh)))
    reach = approach + vehicle_length + ROAD_MARGIN + _traffic_lag(scenario)
    lo, hi = -reach, deck_length + reach
    if a.entry_station is not None:
        lo = min(lo, a.entry_station - reach)
        hi = max(hi, a.entry_station + reach)
    return lo, hi


def _traffic_lag(scenario: Scenario) -> float:
    """How far [m] behind the first vehicle's start a [[traffic]] vehicle starts: its delay
    at its speed (its path on the common grid starts that much further back)."""
    v_max = kmh_to_ms(max(scenario.analysis.speeds_kmh))
    lags = [t.delay_s * (v_max if t.speed_kmh is None else kmh_to_ms(t.speed_kmh))
            for t in scenario.traffic]
    return max(lags, default=0.0)


@dataclass(frozen=True)
class ScenarioBridge:
    """A scenario's bridge checked and prepared: what every speed, and every run of a study
    on the same bridge, shares (:func:`prepare_bridge`).

    Attributes
    ----------
    key : str
        :func:`bridge_key` of the scenario it was prepared from.
    model : BridgeModel or None
        The built native bridge (None for an imported one).
    modes : BridgeModes
        The bridge's lowest modes for Table 3.
    prepared : PreparedBridge
        Operators, modes, K factor and crawls, built on first use and kept.
    """

    key: str
    model: object
    modes: object
    prepared: object


def bridge_key(scenario: Scenario) -> str:
    """SHA-256 of what :func:`prepare_bridge` depends on: the ``[bridge]`` table,
    ``analysis.n_modes``, ``analysis.method`` and, for an imported bridge (files named
    relative to it), the working folder."""
    import hashlib
    import json
    import os

    b, a = scenario.bridge, scenario.analysis
    what = {"bridge": None if b is None else b.model_dump(mode="json"), "n_modes": a.n_modes,
            "method": a.method,
            "cwd": os.getcwd() if isinstance(b, ImportedBridgeInput) else None}
    return hashlib.sha256(json.dumps(what, sort_keys=True).encode()).hexdigest()


def prepare_bridge(scenario: Scenario) -> ScenarioBridge:
    """Check (size, mechanisms) and prepare the scenario's bridge, once for every speed.

    Raises
    ------
    InputError
        No ``[bridge]``, a run too large, a mechanism (:func:`bridgedyn.sizing.check_scenario`).
    """
    if scenario.bridge is None:
        raise InputError("bridge", None, "a run needs a [bridge] table (the bridge to cross)")
    # The CLI's preflight: size, then (below, on the run's own modes) mechanisms.
    checked = check_scenario(scenario, mechanisms=False)
    n_table = max(6, min(scenario.analysis.n_modes, 12))
    if isinstance(scenario.bridge, ImportedBridgeInput):   # issue 15: modes or matrices
        prepared = _imported(scenario, checked)
        return ScenarioBridge(bridge_key(scenario), None, prepared.modes(n_table), prepared)
    bridge = checked
    prepared = PreparedBridge(bridge)        # operators, modes, K factor, crawls: once
    # One eigensolution: the run's, which also shows a mechanism (a mode below MECHANISM_HZ);
    # where it fails (round-off makes a free motion's eigenvalue negative), the check's own.
    try:
        run_modes = prepared.modes(max(n_table, scenario.analysis.n_modes))
    except InputError:
        check_mechanisms(bridge, "bridge")
        raise
    check_mechanisms(bridge, "bridge", run_modes)
    return ScenarioBridge(bridge_key(scenario), bridge, prepared.modes(n_table), prepared)


def run_scenario(scenario: Scenario, *, speeds_kmh: list[float] | None = None,
                 progress: Callable[[RunProgress], None] | None = None,
                 bridge: ScenarioBridge | None = None, threads: int | None = None) -> RunResult:
    """Analyse a scenario at each of its speeds.

    Parameters
    ----------
    scenario : Scenario
        The validated scenario.
    speeds_kmh : list of float, optional
        Other speeds [km/h] than ``scenario.analysis.speeds_kmh``.
    progress : callable, optional
        Called with a :class:`RunProgress` after every iteration and speed.
    bridge : ScenarioBridge, optional
        The bridge already prepared (:func:`prepare_bridge`) from a scenario with the same
        :func:`bridge_key` (a study's worker keeps it between runs); only the run's size
        is checked again. Default: prepared here.
    threads : int, optional
        Threads of the run's compiled kernels and, inside the modal transient, of its dense
        products (numba's threads for the calling thread, restored after; BLAS stays at one
        thread elsewhere). Default :func:`bridgedyn.threads.run_threads`: ``BRIDGEDYN_THREADS``,
        else 1 (more pay only on a machine otherwise idle). A process running several runs
        at once (a study's worker) gives each 1.

    Returns
    -------
    RunResult

    Raises
    ------
    InputError
        When the scenario cannot be run (no bridge, a lane outside the deck,
        a bridge shorter than the vehicle, ...), naming the key path; ``threads`` (or
        ``BRIDGEDYN_THREADS``) not a whole number from 1 to numba's thread count.
    ValueError
        When ``bridge`` was prepared from another bridge.
    """
    n = run_threads() if threads is None else check_threads("threads", threads)
    with numba_threads(n), blas_threads(1):
        return _run_speeds(scenario, speeds_kmh, progress, bridge)


def _run_speeds(scenario: Scenario, speeds_kmh, progress, bridge) -> RunResult:
    """:func:`run_scenario`'s work, its threads set."""
    from bridgedyn.vehicle import vehicle_modes as compute_vehicle_modes

    if speeds_kmh is not None:
        scenario = scenario.with_speeds(speeds_kmh)
    if bridge is None:
        bridge = prepare_bridge(scenario)
    elif bridge.key != bridge_key(scenario):
        msg = "the prepared bridge is not this scenario's (its bridge_key differs)"
        raise ValueError(msg)
    else:        # the speeds and duration of this scenario: the bridge is checked already
        check_run_size(scenario, n_dof=bridge.prepared.bridge.assembly.n_free,
                       model=bridge.prepared.bridge)
    a = scenario.analysis
    vehicle = scenario.vehicle.build()
    prepared, bridge_modes = bridge.prepared, bridge.modes
    _check_geometry(scenario, prepared.bridge, vehicle)
    vehicles = _vehicles(scenario, vehicle)
    longest = max(e.vehicle.length for e in vehicles) if scenario.traffic else vehicle.length
    lo, hi = road_extent(scenario, prepared.bridge.deck_length, longest)
    profile = scenario.road.build_profile(length=hi - lo, x_start=lo, rng=scenario.rng("road"))
    veh_modes = compute_vehicle_modes(vehicle)
    options = a.to_options()

    runs = []
    n_speeds = len(a.speeds_kmh)
    for k, v_kmh in enumerate(a.speeds_kmh):
        report = None if progress is None else _reporter(progress, v_kmh, k, n_speeds)
        run = method_runner(a.method)(prepared, vehicles, profile, speed=kmh_to_ms(v_kmh),
                                      lane=a.lane(), options=options, progress=report)
        # Keep the speed exactly as given (km/h -> m/s -> km/h may round).
        run = dataclasses.replace(run, speed_kmh=float(v_kmh))
        runs.append(run)
        if progress is not None:
            progress(RunProgress(v_kmh, k, n_speeds, len(run.iterations),
                                 run.iterations[-1].deviation_percent, "done", run.converged))
    return RunResult(scenario=scenario, runs=tuple(runs), bridge_modes=bridge_modes,
                     vehicle_modes=veh_modes, version=__version__, seed=scenario.seed,
                     bridge=bridge.model, profile=profile)


def _imported(scenario: Scenario, prepared):
    """The prepared imported ``[bridge]`` (modes file, matrices, OpenSeesPy) that
    :func:`~bridgedyn.sizing.check_scenario` read and checked, refused for the coupled method
    without Rayleigh damping."""
    from bridgedyn.coupling.prepared_modal import check_coupled_damping

    if scenario.analysis.method == "coupled":
        check_coupled_damping(prepared, scenario.bridge)
    return prepared


def _reporter(progress, speed_kmh: float, k: int, n_speeds: int):
    def report(iteration: int, deviation_percent: float | None = None, *_args, **_kw) -> None:
        progress(RunProgress(speed_kmh, k, n_speeds, int(iteration), deviation_percent,
                             "iteration"))

    return report


def _vehicles(scenario: Scenario, vehicle):
    """The scenario's vehicle, followed by its [[traffic]] vehicles (if any) as entries."""
    if not scenario.traffic:
        return vehicle
    a = scenario.analysis
    return [VehicleEntry(vehicle, a.lane_offset, a.direction,
                         acceleration=a.acceleration_m_s2),
            *(VehicleEntry(_traffic_vehicle(t, k), t.lane_offset, t.direction, t.delay_s,
                           None if t.speed_kmh is None else kmh_to_ms(t.speed_kmh))
              for k, t in enumerate(scenario.traffic))]


def _traffic_vehicle(entry, k: int):
    """Build a [[traffic]] vehicle; its errors name ``traffic[k].vehicle...``."""
    try:
        return entry.vehicle.build()
    except InputError as exc:
        field = exc.field.removeprefix("vehicle")
        raise InputError(f"traffic[{k}].vehicle{field}", exc.value, exc.allowed) from None


def _check_geometry(scenario: Scenario, bridge, vehicle) -> None:
    a = scenario.analysis
    if bridge.deck_length <= vehicle.length:
        raise InputError("bridge", f"deck length {bridge.deck_length:g} m",
                         f"must be longer than the vehicle ({vehicle.length:g} m)")
    width = getattr(bridge, "deck_width", None)
    if width is not None:
        # Wheel offsets from the deck axis: l ± y_i (the sign flips in reverse, |.| does not).
        reach = float(np.max(np.abs(a.lane_offset + np.asarray(vehicle.wheel_y))))
        reach = max(reach, float(np.max(np.abs(a.lane_offset - np.asarray(vehicle.wheel_y)))))
        if reach > 0.5 * width:
            raise InputError("analysis.lane_offset", a.lane_offset,
                             f"puts a wheel {reach:.3g} m from the deck axis, outside the deck "
                             f"(half width {0.5 * width:g} m)")
    if a.history_stations is not None:
        for i, s in enumerate(a.history_stations):
            if not 0.0 <= s <= bridge.deck_length:
                raise InputError(f"analysis.history_stations[{i}]", s,
                                 f"must lie on the deck, 0 to {bridge.deck_length:g} m")
