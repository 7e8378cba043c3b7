"""The paper's iterative vehicle-bridge method (section 3, steps 1-9, Fig. 9).

1. Rigid deck: the vehicle runs over the road profile under its wheels
   (:func:`bridgedyn.vehicle.rigid_deck_response`, evaluated as a linear filter by
   :class:`~bridgedyn.coupling.vehicle_run.VehicleFilter`), giving the contact forces.
2-3. They are condensed at the CM, decomposed by the superelevation and
   transported to the section centroid (eqs. 4-8,
   :mod:`bridgedyn.coupling.moving_load`) and applied to the bridge as a
   moving load (``load_mode``)
   (:mod:`bridgedyn.coupling.placement`).
4. The bridge is integrated in time (direct Newmark or modal superposition,
   :data:`bridgedyn.solvers.INTEGRATORS`, one factorisation per speed run,
   reused by every iteration).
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
   CM is on the deck, mean removed) with the previous iteration, and the
   time-domain measure the contact-force histories themselves
   (:func:`bridgedyn.coupling.deviation.time_deviation`); the iteration stops
   when the measures ``convergence`` names ("both" by default) are below their
   tolerances.

Several vehicles (``[[traffic]]``, :class:`~bridgedyn.coupling.contact.VehicleEntry`)
on the common time grid: steps 1 and 6 run each vehicle on its own (equivalent)
road, steps 2-3 condense and place each vehicle's forces on its own path and
the bridge is integrated once under their sum; eq. 9 gives every vehicle's
equivalent irregularity from the one bridge response, read under its own wheels.
Eq. 10 is the largest of the vehicles' own deviations (each vehicle's F_z while
its CM is on the deck) and the time-domain measure is over all vehicles'
contact forces while some vehicle is on the deck.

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

import numpy as np

from bridgedyn.coupling.deviation import deviation_floor, srss_deviation, time_deviation
from bridgedyn.coupling.options import DEFAULT_OPTIONS, AnalysisOptions
from bridgedyn.coupling.path import DEFAULT_LANE, Lane
from bridgedyn.coupling.results import SpeedRun
from bridgedyn.coupling.speed_setup import SpeedSetup
from bridgedyn.units import ms_to_kmh


def iterate(setup: SpeedSetup, progress: Callable[..., None] | None = None, *,
            rigid_deck_only: bool = False) -> SpeedRun:
    """The paper's steps 1-9 on a :class:`SpeedSetup` (module docstring).

    ``rigid_deck_only`` stops after step 4 of the first iteration (the moving-force
    method). ``progress(iteration, deviation_percent)`` is called after each iteration.
    An iteration's bridge outputs are recorded as ``options.recording.iterations`` says
    (the first and the last by default; the others give the eq. 9 read-outs only).
    """
    opt, recording = setup.options.iteration, setup.options.recording
    n_max = 1 if rigid_deck_only else opt.max_iterations
    records, warnings = [], []
    road, forces_prev, spectra_prev, dynamic = setup.road, None, None, None
    converged = rigid_deck_only
    several = len(setup.entries) > 1
    for j in range(1, n_max + 1):
        vehicles = setup.vehicle_responses(road)                      # steps 1 and 6
        forces = relax(np.vstack([v.contact_forces for v in vehicles]), forces_prev,
                       opt.relaxation)
        deck_forces = setup.traffic_deck_forces(forces)               # steps 2-3, eqs. 4-8
        spectra = [setup.spectrum(g, k) for k, g in enumerate(deck_forces)]
        # Steps 7-9 need the forces only: whether this iteration is the last is known
        # before its bridge transient, which records its outputs only if asked.
        dev = None if spectra_prev is None else deviation(setup, deck_forces, spectra_prev)
        dev_t = None if not records else time_change(setup, forces, records[-1])
        done = opt.converged(dev, dev_t)
        recorded = recording.records(j, done or j == n_max)
        bridge = setup.bridge_response(setup.traffic_load(forces, deck_forces),  # step 4
                                       recorded=recorded)
        vehicle_warnings = [(f"vehicle {k + 1}: {w}" if several else w)
                            for k, v in enumerate(vehicles) for w in v.warnings]
        record, dynamic = setup.record(j, dev, road, forces, deck_forces[0], bridge,
                                       vehicle_warnings, time_deviation=dev_t,
                                       vehicle_acceleration=np.vstack([v.a for v in vehicles]),
                                       recorded=recorded)
        records.append(record)
        warnings += [f"iteration {j}: {w}" for w in vehicle_warnings]
        if progress is not None:
            progress(j, dev)
        if done:
            converged = True
            break
        road = setup.road + setup.deck_under_wheels(bridge.readouts)  # eq. 9, every wheel
        forces_prev, spectra_prev = forces, spectra
    if not converged:
        warnings.insert(0, not_converged(setup, records))
    return setup.finish(records, dynamic, method="moving-force" if rigid_deck_only
                        else "iterative", converged=converged, warnings=warnings)


def relax(forces: np.ndarray, previous: np.ndarray | None, relaxation: float) -> np.ndarray:
    """Step 6's under-relaxation ``ω F_new + (1 − ω) F_previous`` (none for ω = 1)."""
    if previous is None or relaxation >= 1.0:
        return forces
    return relaxation * forces + (1.0 - relaxation) * previous


def deviation(setup: SpeedSetup, deck_forces, previous_spectra) -> float:
    """Eq. 10: the spectral deviation of F_z from the previous iteration [%]; with several
    vehicles the largest of the vehicles' own deviations (each its F_z while its CM is on
    the deck). ``deck_forces``: each vehicle's (6, n_t); ``previous_spectra``: each
    vehicle's ``(frequency, amplitude)`` of the previous iteration."""
    band = setup.options.iteration.band_hz
    devs = []
    for k, (g, (_, amp_prev)) in enumerate(zip(deck_forces, previous_spectra, strict=True)):
        fz = setup.vertical_force(g, k)
        fr, amp = setup.spectrum(g, k)
        devs.append(srss_deviation(amp, amp_prev, fr, f_min=band[0], f_max=band[1],
                                   floor=deviation_floor(fz)))
    return max(devs)


def time_change(setup: SpeedSetup, forces: np.ndarray, previous) -> float:
    """The time-domain measure: relative L2 change of every vehicle's contact forces while
    some vehicle's CM is on the deck [%] (:func:`time_deviation`)."""
    on = setup.any_on_deck
    return time_deviation(forces, previous.contact_forces, on if on.sum() > 1 else None)


def not_converged(setup: SpeedSetup, records) -> str:
    """The warning of a speed that did not converge."""
    opt = setup.options.iteration
    last, last_t = records[-1].deviation_percent, records[-1].time_deviation_percent
    if last is None:
        state = "the deviation is not measurable (one iteration only)"
    else:
        state = (f"the eq. 10 deviation is {last:.3g} % (tolerance {opt.tolerance_percent:g} %)"
                 f", the time-domain change {last_t:.3g} % (tolerance {opt.time_limit:g} %)")
    return (f"the iteration did not converge at {ms_to_kmh(setup.speed):.4g} km/h "
            f"(criterion: {opt.convergence}): after {len(records)} iteration(s) {state}")


def run_iterative(bridge, vehicle, profile, *, speed: float, lane: Lane = DEFAULT_LANE,
                  options: AnalysisOptions = DEFAULT_OPTIONS,
                  progress: Callable[..., None] | None = None) -> SpeedRun:
    """The iterative method at one speed [m/s] (``bridge``: a BridgeModel or PreparedBridge).

    Builds the :class:`SpeedSetup` and runs :func:`iterate` on it.
    """
    return iterate(SpeedSetup.build(bridge, options, vehicle, profile, speed, lane), progress)


def run_moving_force(bridge, vehicle, profile, *, speed: float, lane: Lane = DEFAULT_LANE,
                     options: AnalysisOptions = DEFAULT_OPTIONS,
                     progress: Callable[..., None] | None = None) -> SpeedRun:
    """The first iteration only: the rigid-deck contact forces as a moving load on the bridge."""
    return iterate(SpeedSetup.build(bridge, options, vehicle, profile, speed, lane), progress,
                   rigid_deck_only=True)
