r"""The fully coupled vehicle-bridge run at one speed, and the registry of the three methods.

:func:`run_coupled` sets up the vehicles' paths (:mod:`bridgedyn.coupling.contact`),
the road under every wheel and the outputs on a :class:`SpeedSetup`, adds
the bridge representation and the uncoupled part of the load, integrates
with :func:`bridgedyn.coupling.coupled_step.integrate_coupled` and returns the
same :class:`SpeedRun` as the iterative method.

The tyre force acts vertically (deck e_z) at the wheel; the loads the vertical
contact does not carry — the centrifugal force with its moment and the
superelevation and centroid-depth terms of the static wheel loads — are applied
as an uncoupled moving load, exactly as the iterative method's ``"wheels"``
mode applies them (:func:`bridgedyn.coupling.placement.uncoupled_wheel_loads`).
A negative contact force (lift-off) is not modelled: the run warns
(:mod:`bridgedyn.coupling.plausibility`).

On a modal bridge the coupled loop (:mod:`bridgedyn.coupling.coupled_kernel`) gives the tyre
forces; the bridge's recorded outputs are then those of the run's own integrator under the
coupled load (every tyre force at its wheel plus the uncoupled part), exactly as the
iterative method records its bridge response: with the modal integrator's static correction
for the truncated modes, without which the section forces under the wheels lack the
truncated modes' share (the sagging moments of the paper's bridge were 6-18 % low with 60
modes, the displacements 0.1 %). On the full model the loop records the outputs itself.
:func:`method_runner` maps ``analysis.method`` to the run function of each method.

Units: kN, m, s, t throughout.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable

import numpy as np
import scipy.sparse as sp

from bridgedyn.coupling.braking import refuse_coupled_braking
from bridgedyn.coupling.contact import DeckContact, WheelKinematics
from bridgedyn.coupling.coupled_step import (
    DirectBridge,
    ModalBridge,
    VehicleBlock,
    integrate_coupled,
)
from bridgedyn.coupling.iteration import run_iterative, run_moving_force
from bridgedyn.coupling.moving_load import condensed_deck_forces
from bridgedyn.coupling.options import DEFAULT_OPTIONS, AnalysisOptions, LoadOptions
from bridgedyn.coupling.path import DEFAULT_LANE, Lane
from bridgedyn.coupling.placement import uncoupled_wheel_loads
from bridgedyn.coupling.results import SpeedRun
from bridgedyn.coupling.speed_setup import SpeedSetup
from bridgedyn.errors import InputError


def couple(setup: SpeedSetup, progress: Callable[..., None] | None = None) -> SpeedRun:
    """The fully coupled run on a :class:`SpeedSetup`: one record, ``iterations[0]``.

    Each tyre acts on the element under it by its shape functions, whatever
    ``load_mode`` says: the paper's node lumping is a device of the uncoupled
    method, and the DAF's crawl ("wheels") sees the same load distribution.
    ``contact_forces`` has the wheels of all vehicles (vehicle after vehicle);
    ``condensed`` and ``deck_forces`` are those of the first vehicle; with several
    vehicles the DAF's crawl is that of the whole traffic on the run's time grid.
    """
    ig, tr = setup.options.integration, setup.traffic
    refuse_coupled_braking(setup.entries)
    if ig.alpha != 0.0:
        raise InputError("analysis.newmark.alpha", ig.alpha,
                         "the coupled solver uses Newmark's rule: alpha must be 0")
    kin = WheelKinematics(t=tr.t, station=tr.station, lateral=tr.lateral, on_deck=tr.on_deck,
                          road=setup.road, road_rate=setup.road_rate)
    contact = DeckContact(setup.prepared.operators, kin, "consistent")
    rep = _bridge_representation(setup)
    modal = isinstance(rep, ModalBridge)
    external = uncoupled_wheel_loads(setup.prepared.operators, tr, setup.options.loads)
    h = integrate_coupled(
        rep, VehicleBlock.of([e.vehicle for e in setup.entries]), contact,
        outputs=None if modal else setup.recorded_outputs,
        beta=0.25 if ig.beta is None else ig.beta, gamma=0.5 if ig.gamma is None else ig.gamma,
        convective=setup.options.coupling.convective, external=external)
    recorded = h.recorded
    if modal:
        load = coupled_load(contact, h.contact_forces, setup.prepared.operators.n_free,
                            external)
        recorded = setup.integrator.run_recorded(load,
                                                setup.recorded_outputs.recorder(tr.t.size))
    sl0 = tr.wheel_slices[0]
    forces0 = h.contact_forces[sl0]
    view = setup.path.on_grid(tr.station[sl0], tr.on_deck[sl0], tr.cm_station[0])
    loads = LoadOptions("wheels", setup.options.loads.centrifugal_mass)
    deck_forces = _condensed(setup, forces0, view)
    record, dynamic = setup.record(1, None, setup.road + h.deck_under_wheels, h.contact_forces,
                                   deck_forces, recorded,
                                   vehicle_acceleration=h.vehicle_acceleration)
    if progress is not None:
        progress(1, None)
    return setup.finish([record], dynamic, method="coupled", converged=True,
                        crawl_loads=loads)


def _condensed(setup: SpeedSetup, forces, view) -> np.ndarray:
    return condensed_deck_forces(setup.vehicle, forces, view,
                                 setup.prepared.operators.geometry(view.cm_station),
                                 centrifugal=setup.options.loads.centrifugal_mass)


def _bridge_representation(setup: SpeedSetup):
    """The coupled loop's bridge: the modes of the run's integrator when it integrates modes
    (``"modal"``; and a direct integrator that is the complete modal solution, every mode
    of the free DOFs), so that the loop and the outputs recovered by that integrator share
    one basis and damping; otherwise the full model (:class:`DirectBridge`)."""
    ig = setup.options.integration
    if ig.integrator not in ("modal", "newmark"):
        raise InputError("analysis.integrator", ig.integrator, "'newmark' or 'modal'")
    integ = setup.integrator
    phi = getattr(integ, "phi", None)
    if phi is not None and (ig.integrator == "modal"
                            or phi.shape[1] == setup.prepared.operators.n_free):
        return ModalBridge(phi, integ.omega, zeta=integ.zeta)
    C, _, _ = setup.damping
    asm = setup.bridge.assembly
    return DirectBridge(asm.M, C, asm.K)


def coupled_load(contact: DeckContact, forces: np.ndarray, n_free: int,
                 external=None) -> sp.csc_matrix:
    """The bridge's load history of a coupled run, sparse (n_free, n_t) [kN]: every tyre
    force ``F_w`` (compression +) pushing the deck down at its wheel, ``−Σ_w g_w F_w``
    (:attr:`DeckContact.columns`), plus the uncoupled load ``external`` (n_free, n_t)."""
    rows, wts = contact.columns
    n_w, n_t, k = rows.shape
    n = int(n_free)
    data = -(wts * forces[:, :, None]).transpose(1, 0, 2).ravel()
    F = sp.csc_matrix((data, rows.transpose(1, 0, 2).ravel(),
                       np.arange(n_t + 1) * (n_w * k)), shape=(n, n_t))
    F.sum_duplicates()
    F.eliminate_zeros()
    return F if external is None else (F + sp.csc_matrix(external)).tocsc()


def run_coupled(bridge, vehicles, profile, *, speed: float, lane: Lane = DEFAULT_LANE,
                options: AnalysisOptions = DEFAULT_OPTIONS,
                progress: Callable[..., None] | None = None) -> SpeedRun:
    """The fully coupled vehicle-bridge run at one speed [m/s], as a :class:`SpeedRun`.

    ``vehicles``: a RoadVehicle (on ``lane``), a VehicleEntry or a sequence of them
    (each with its own lane, direction, delay and speed). See :func:`couple`.
    """
    return couple(SpeedSetup.build(bridge, options, vehicles, profile, speed, lane), progress)


#: The analysis methods by their scenario name (``analysis.method``).
METHODS: dict[str, Callable[..., SpeedRun]] = {
    "moving-force": run_moving_force, "iterative": run_iterative, "coupled": run_coupled}
METHOD_NAMES = tuple(METHODS)


def method_runner(method: str) -> Callable[..., SpeedRun]:
    """The run function of an analysis method: ``f(bridge, vehicle, profile, *, speed, ...)``.

    Raises
    ------
    InputError
        ``analysis.method`` not one of :data:`METHOD_NAMES` (with the closest name).
    """
    if method not in METHODS:
        close = difflib.get_close_matches(str(method), METHOD_NAMES, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise InputError("analysis.method", method, f"one of {', '.join(METHOD_NAMES)}{hint}")
    return METHODS[method]
