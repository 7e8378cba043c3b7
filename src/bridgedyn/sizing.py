"""The size of a run, estimated before anything big is allocated.

From the validated scenario (and, when it is cheap, the built bridge's DOF count):
the number of time steps of each speed, the number of bridge DOFs and the memory
the run needs. :func:`check_run_size` refuses with one :class:`InputError` naming the
field that drives the excess -- ``analysis.dt``, ``analysis.speeds_kmh[i]``,
``bridge.element_length``, ``analysis.n_modes`` -- and the estimate, when the run
would exceed the memory available or ``analysis.max_steps`` (which the scenario can
raise). Building the bridge (assembly) is cheap; its modes are not, so they are not
computed here.

The estimates are deliberately simple and on the generous side (they are a guard,
not a prediction):

* time steps = path length / speed / dt, the path being the road the run needs
  (:func:`bridgedyn.run.road_extent`: approach, deck, vehicle length, margins);
  with ``dt`` automatic, dt is estimated as 1/20 of the period of the highest
  vehicle frequency or of the road excitation v/λ_min, whichever is shorter
  (the bridge modes can only shorten it further, so the estimate is a lower
  bound of the steps);
* memory = per step (contact forces and positions per wheel, modal coordinates,
  the kept histories) x steps of every speed x 2 (the iteration keeps the previous
  iterate), plus per DOF (the sparse stiffness, mass and damping, a banded
  factorisation and the retained modes).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

from bridgedyn.errors import InputError

#: Steps per period of the highest frequency in the automatic step (as
#: :func:`bridgedyn.coupling.time_step.choose_time_step`).
POINTS_PER_PERIOD = 20
#: Floats kept per time step and wheel (contact force, deck position and load
#: operator entries of the consistent/wheel loads, tyre deflection, three iterates).
FLOATS_PER_WHEEL_STEP = 40
#: Floats kept per time step and history station (displacements, forces, envelopes).
FLOATS_PER_STATION_STEP = 40
#: Floats per time step apart from wheels, stations and modes (time, vehicle states).
FLOATS_PER_STEP = 100
#: Bytes per bridge DOF apart from the modes: three sparse matrices (~72 non-zeros a
#: row, 12 bytes each) and a banded factorisation (~150 doubles a row).
BYTES_PER_DOF = 3 * 72 * 12 + 150 * 8
#: Share of the available memory a run may plan to use.
MEMORY_SHARE = 0.8
#: Largest number of stations of a road profile (16 MB a track).
MAX_PROFILE_STATIONS = 2_000_000
#: DOF estimate above which the bridge is not built for an exact count.
BUILD_LIMIT_DOF = 300_000


@dataclass(frozen=True)
class RunSize:
    """The estimated size of a run.

    Attributes
    ----------
    n_dof : int
        Bridge DOFs (free DOFs of the assembly when it was built, else the estimate).
    dt : float
        Time step [s] (given, or the estimate described in the module docstring).
    dt_source : str
        What set ``dt``.
    steps : tuple of int
        Time steps of each speed, in the order of ``analysis.speeds_kmh``.
    bytes_steps, bytes_dofs : int
        Memory of the time histories and of the bridge matrices and modes [bytes].
    """

    n_dof: int
    dt: float
    dt_source: str
    steps: tuple[int, ...]
    bytes_steps: int
    bytes_dofs: int

    @property
    def bytes(self) -> int:
        """Total estimated memory [bytes]."""
        return self.bytes_steps + self.bytes_dofs


def available_memory() -> int | None:
    """Memory the system can give a new allocation [bytes]: MemAvailable of /proc/meminfo,
    else free physical pages (os.sysconf); None when neither is known."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def gib(n_bytes: float) -> str:
    """``n_bytes`` as a short GiB/MiB text."""
    return f"{n_bytes / 2**30:.3g} GiB" if n_bytes >= 2**30 else f"{n_bytes / 2**20:.3g} MiB"


def estimate_dof(bridge_input) -> int:
    """Free DOFs of a bridge from its input, without building it (an upper estimate).

    Deck nodes (``ceil(span / element_length)`` per span, one more per span end and
    per joint), two nodes per bearing and side, and the pier nodes, six DOFs each.
    """
    b = bridge_input
    h = b.element_length if b.element_length is not None else b.default_element_length()
    nodes = sum(math.ceil(s.length / h - 1e-9) + 1 for s in b.spans)
    for sup in b.supports:
        n_bear = sum(1 for x in b.bearings if x.support == sup.name)
        nodes += 2 * n_bear * (2 if sup.joint else 1)
        if sup.pier is not None:
            el = sup.pier.element_length or sup.pier.height / 4.0
            nodes += max(4, math.ceil(sup.pier.height / el - 1e-9)) + 2
    return 6 * nodes


def _vehicles(scenario):
    """(vehicle model, speed override [m/s] or None) of every vehicle of the run."""
    from bridgedyn.units import kmh_to_ms

    out = [(scenario.vehicle.build(), None)]
    for t in scenario.traffic:
        out.append((t.vehicle.build(), None if t.speed_kmh is None else kmh_to_ms(t.speed_kmh)))
    return out


def _wavelength_min(road) -> float | None:
    if road.psd == "smooth" and road.profile_csv is None:
        return None
    if road.profile_csv is not None:
        return 2.0 * road.dx
    return road.wavelength_min


def _deck(scenario, model) -> tuple[float, int]:
    """Deck length [m] and number of spans: the built model's (``model.deck_length``,
    ``model.spans``), else the native input's."""
    if model is not None:
        return float(model.deck_length), len(model.spans)
    return sum(s.length for s in scenario.bridge.spans), len(scenario.bridge.spans)


def estimate_run_size(scenario, *, n_dof: int | None = None, model=None) -> RunSize:
    """Estimate the steps, DOFs and memory of a scenario's run (see the module docstring).

    Parameters
    ----------
    scenario : bridgedyn.inputs.scenario.Scenario
        Validated, with a bridge.
    n_dof : int, optional
        The built bridge's free DOFs; default :func:`estimate_dof`.
    model : BridgeModel or ModalDeckModel, optional
        The built bridge (its ``deck_length`` and ``spans``); required for an imported
        bridge, whose length is known only from its file.
    """
    from bridgedyn.run import road_extent
    from bridgedyn.units import kmh_to_ms
    from bridgedyn.vehicle import vehicle_modes

    a = scenario.analysis
    vehicles = _vehicles(scenario)
    f_veh = max(float(max(vehicle_modes(v).frequencies_hz)) for v, _ in vehicles)
    n_wheels = sum(v.n_wheels for v, _ in vehicles)
    length = max(v.length for v, _ in vehicles)
    deck_length, n_spans = _deck(scenario, model)
    lo, hi = road_extent(scenario, deck_length, length)
    path = hi - lo  # the road the run needs: approach, deck, vehicle length and margins
    lam = _wavelength_min(scenario.road)
    delays = max((t.delay_s for t in scenario.traffic), default=0.0)
    steps, dts = [], []
    dt_source = "analysis.dt"
    for v_kmh in a.speeds_kmh:
        v = kmh_to_ms(v_kmh)
        slowest = min([v] + [s for _, s in vehicles if s is not None])
        if a.dt is not None:
            dt = a.dt
        else:
            f_max = max(f_veh, v / lam if lam else 0.0)
            dt = 1.0 / (POINTS_PER_PERIOD * f_max)
            dt_source = (f"estimated: {POINTS_PER_PERIOD} steps per period of the vehicle's "
                         f"highest frequency {f_veh:.3g} Hz or of the road excitation v/λ_min")
        dts.append(dt)
        steps.append(math.ceil((path / slowest + delays) / dt) + 1)
    if n_dof is None:
        n_dof = estimate_dof(scenario.bridge)
    n_hist = len(a.history_stations) if a.history_stations else n_spans
    per_step = (FLOATS_PER_WHEEL_STEP * n_wheels + FLOATS_PER_STATION_STEP * n_hist
                + 3 * min(a.n_modes, n_dof) + FLOATS_PER_STEP)
    bytes_steps = 2 * 8 * per_step * sum(steps)
    bytes_dofs = n_dof * (BYTES_PER_DOF + 8 * 3 * min(a.n_modes, n_dof))
    return RunSize(n_dof=int(n_dof), dt=min(dts), dt_source=dt_source, steps=tuple(steps),
                   bytes_steps=int(bytes_steps), bytes_dofs=int(bytes_dofs))


def _dof_driver(bridge_input) -> tuple[str, object]:
    """The key path (and value) that sets the number of bridge DOFs."""
    if getattr(bridge_input, "kind", None) is not None:      # imported: its file
        kind = bridge_input.kind
        if kind != "matrices" and bridge_input.n_modes is not None:
            return "bridge.n_modes", bridge_input.n_modes
        value = getattr(bridge_input, kind)
        return f"bridge.{kind}", value.model_dump() if kind == "matrices" else value
    b = bridge_input
    return "bridge.element_length", (b.element_length if b.element_length is not None
                                     else b.default_element_length())


def _step_driver(scenario, size: RunSize) -> tuple[str, object]:
    """The key path (and value) that sets the number of steps: dt, or the slowest speed."""
    a = scenario.analysis
    if a.dt is not None:
        return "analysis.dt", a.dt
    i = max(range(len(size.steps)), key=size.steps.__getitem__)
    return f"analysis.speeds_kmh[{i}]", a.speeds_kmh[i]


def check_run_size(scenario, *, n_dof: int | None = None, model=None,
                   memory: int | None = None) -> RunSize:
    """Refuse a run larger than ``analysis.max_steps`` or than the memory available.

    Parameters
    ----------
    scenario : Scenario
        Validated, with a bridge.
    n_dof : int, optional
        The built bridge's free DOFs (default: estimated from the input).
    model : optional
        The built bridge (:func:`estimate_run_size`).
    memory : int, optional
        Memory available [bytes]; default :func:`available_memory`.

    Returns
    -------
    RunSize

    Raises
    ------
    InputError
        Naming the field that drives the excess and the estimate.
    """
    size = estimate_run_size(scenario, n_dof=n_dof, model=model)
    check_road_size(scenario, model=model)
    limit = getattr(scenario.analysis, "max_steps", None)
    worst = max(size.steps)
    if limit is not None and worst > limit:
        key, value = _step_driver(scenario, size)
        raise InputError(key, value, f"gives about {worst:.3g} time steps (dt {size.dt:.3g} s, "
                         f"{size.dt_source.split(':')[0]}), more than analysis.max_steps = "
                         f"{limit}; use a larger dt or speed, or raise analysis.max_steps")
    memory = available_memory() if memory is None else memory
    if memory is not None and size.bytes > MEMORY_SHARE * memory:
        if size.bytes_dofs >= size.bytes_steps:
            key, value = _dof_driver(scenario.bridge)
            what = f"{size.n_dof} DOFs"
        else:
            key, value = _step_driver(scenario, size)
            what = f"{worst:.3g} time steps per speed at dt {size.dt:.3g} s"
        raise InputError(key, value, f"the run would need about {gib(size.bytes)} ({what}); "
                         f"{gib(memory)} of memory is available")
    return size


#: Largest synthesis work of a road profile: cosines x stations (~1e9 a second).
MAX_SYNTHESIS_TERMS = 2e10


def check_road_size(scenario, *, model=None) -> None:
    """Refuse a road profile with too many stations (``road.dx``) or too much synthesis
    work (``road.n_terms``) for the road the run needs (``model``: the built bridge, as in
    :func:`estimate_run_size`)."""
    from bridgedyn.run import road_extent

    road = scenario.road
    length = max(v.length for v, _ in _vehicles(scenario))
    lo, hi = road_extent(scenario, _deck(scenario, model)[0], length)
    n = check_profile_stations(hi - lo, road.dx, "road.dx", value=road.dx)
    if road.profile_csv is None and road.psd != "smooth" and n * road.n_terms > \
            MAX_SYNTHESIS_TERMS:
        raise InputError("road.n_terms", road.n_terms,
                         f"times {n} stations is {n * road.n_terms:.3g} cosine evaluations; "
                         f"at most {MAX_SYNTHESIS_TERMS:.3g} (fewer terms or a coarser dx)")


def check_profile_stations(length: float, dx: float, field: str = "--length",
                           value: float | None = None) -> int:
    """Number of stations of a profile ``length`` [m] at ``dx`` [m], refusing more than
    :data:`MAX_PROFILE_STATIONS`; the error names ``field`` (with ``value``, default the
    length)."""
    if not (math.isfinite(length) and length > 0.0):
        raise InputError(field, length, "must be a finite number > 0 m")
    n = length / dx + 1
    if n > MAX_PROFILE_STATIONS:
        raise InputError(field, length if value is None else value,
                         f"gives {n:.3g} profile stations ({length:.6g} m at dx = {dx:g} m); "
                         f"at most {MAX_PROFILE_STATIONS} ({MAX_PROFILE_STATIONS * dx:g} m "
                         "at this dx)")
    return int(n)


def check_scenario(scenario, *, prefix: str = "bridge", mechanisms: bool = True):
    """The checks before a run allocates anything big: its size and the bridge's mechanisms.

    Native bridge: the size from the input's DOF estimate (:func:`check_run_size`; the
    bridge is not built above :data:`BUILD_LIMIT_DOF`), then built, sized again with its
    exact DOF count and checked for mechanisms
    (:func:`bridgedyn.bridge.analysis.check_mechanisms`). Imported bridge (modes file,
    matrices, OpenSeesPy script): read once
    (:func:`bridgedyn.coupling.prepared_modal.read_imported`, so the run that follows reuses
    it), sized with its modes (or matrix rows) and deck length, and refused when its lowest
    frequency is below :data:`~bridgedyn.bridge.analysis.MECHANISM_HZ` (the first mode of a
    file or a script's eigen solve; the lowest eigenvalue of (K, M) of matrices).

    ``mechanisms=False`` leaves a native bridge's mechanism check to the caller (a run checks
    it on its own eigensolution: :func:`bridgedyn.run.prepare_bridge`).

    Returns
    -------
    BridgeModel or ImportedBridge
        The built bridge (native) or the prepared imported bridge.

    Raises
    ------
    InputError
        Naming the key that drives the excess or the mechanism.
    """
    from bridgedyn.bridge.analysis import check_mechanisms

    b = scenario.bridge
    if getattr(b, "kind", None) is not None:
        from bridgedyn.coupling.prepared_modal import checked_imported

        prepared = checked_imported(b, n_modes=scenario.analysis.n_modes, prefix=prefix)
        check_run_size(scenario, n_dof=prepared.bridge.assembly.n_free, model=prepared.bridge)
        return prepared
    check_run_size(scenario)  # before building: the input's own DOF estimate
    n_est = estimate_dof(b)
    if n_est > BUILD_LIMIT_DOF:
        h = b.element_length if b.element_length is not None else b.default_element_length()
        raise InputError(f"{prefix}.element_length", h,
                         f"gives about {n_est} bridge DOFs; at most {BUILD_LIMIT_DOF} are built "
                         "(use longer elements)")
    bridge = b.build()
    check_run_size(scenario, n_dof=bridge.assembly.n_free, model=bridge)
    if mechanisms:
        check_mechanisms(bridge, prefix)
    return bridge
