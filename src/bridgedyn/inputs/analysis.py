"""The ``[analysis]`` table of a scenario: speeds, method, integrator, path and iteration.

Units: speeds in km/h (``speeds_kmh``, the only field that says so), every
other length in m, time in s. The defaults are the accurate choices for any
scenario: the iterative method with a 1 % tolerance, each tyre force placed at
its own wheel by the shape functions of the element under it, and eq. 9 read
under each wheel. The paper's scheme (Schmidt & Mazzilli 2017, section 3: the
whole load on the deck node under the centre of mass, the deck motion read at
the centre of mass) is the explicit choice ``load_mode = "node"``,
``irregularity_from = "centre"``, which the shipped paper example sets.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, ValidationInfo, field_validator, model_validator

from bridgedyn.errors import InputError
from bridgedyn.inputs.base import Frozen

#: A speed [km/h]: finite and > 0.
SpeedKmh = Annotated[float, Field(gt=0.0, le=400.0, allow_inf_nan=False)]
FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]


class NewmarkInput(Frozen):
    """Parameters of the Newmark / HHT-alpha integrator (``[analysis.newmark]``).

    ``beta`` and ``gamma`` left out give the average-acceleration rule (1/4,
    1/2) for ``alpha = 0`` and Hilber-Hughes-Taylor's values
    ``(1 - alpha)^2 / 4`` and ``1/2 - alpha`` otherwise.
    """

    beta: float | None = Field(None, gt=0.0, le=1.0, description="Newmark beta [-]")
    gamma: float | None = Field(None, ge=0.0, le=1.0, description="Newmark gamma [-]")
    alpha: float = Field(0.0, ge=-1.0 / 3.0, le=0.0, description="HHT alpha in [-1/3, 0]")


class AnalysisInput(Frozen):
    """What to run: speeds, method, load distribution, time step, vehicle path, iteration.

    Attributes
    ----------
    speeds_kmh : list of float
        Vehicle speeds [km/h], each in (0, 400]; one run per speed.
    method : {"iterative", "moving-force", "coupled"}
        The paper's iterative method (Fig. 9), its first iteration only
        (rigid-deck contact forces as a moving load), or the fully coupled
        vehicle-bridge solver (vehicle and bridge integrated together, each
        tyre on the deck at its own position; the reference for the other two).
    integrator : {"newmark", "modal"}
        Direct Newmark on the full model, or modal superposition over
        ``n_modes`` modes with a static correction for the others.
    direct_solver : {"auto", "complete-modal", "banded"}
        How ``integrator = "newmark"`` solves the full model: Newmark's rule on every
        mode of (K, M) (exact: the banded solution to round-off, as the modes decouple
        Rayleigh damping), or the banded (sparse) Newmark. "auto" (default) takes the
        complete modal path unless HHT alpha != 0, the damping is not classical, M is not
        positive definite or the model is large, and the run says which it took and why.
        Applies to every method with the newmark integrator (the coupled solver steps
        the vehicles with every mode, or with the banded full model).
    load_mode : {"node", "consistent", "wheels"}
        Where the load goes: the deck node nearest the centre of mass (the
        paper), the element under it by its shape functions, or each tyre
        force at its own wheel (the default).
    dt : float or None
        Time step [s], > 0; None chooses it from the vehicle and bridge
        frequencies and the shortest roughness wavelength at the speed.
    tolerance_percent : float
        Convergence limit of the eq. 10 deviation [%], > 0.
    convergence : {"both", "spectral", "time"}
        Which measure must be below its limit: eq. 10 (the paper's spectral
        deviation of F_z, a ratio of RMS values), the relative L2 change of the
        contact-force history while the vehicle is on the deck, or both (the
        default: eq. 10 alone is blind to a change of phase).
    time_tolerance_percent : float or None
        Limit of the time-domain measure [%], > 0; None = ``tolerance_percent``.
    max_iterations : int
        Largest number of iterations, the rigid-deck one included.
    relaxation : float
        Under-relaxation of the contact forces between iterations, in (0, 1]; 1 = none.
    irregularity_from : {"centre", "wheels"}
        Eq. 9 from the deck motion at the centre of mass (the paper; always
        interpolated by the shape functions of the element under it) or under
        each wheel (the default).
    lane_offset : float
        Lateral offset of the vehicle axis from the deck axis [m], positive to
        the left of the direction of increasing station (paper: 3.15 m).
    direction : {"forward", "reverse"}
        Travel towards increasing ("forward") or decreasing station.
    entry_station : float or None
        Deck station where the vehicle enters [m]; None = the deck end it
        drives onto (0 forward, the deck length in reverse).
    approach_length : float or None
        Distance the front axle travels before reaching the entry station [m],
        >= 0; None (default) = the run-up in which the vehicle's least damped
        mode decays three times (3 v / σ_min,
        :func:`bridgedyn.coupling.path.run_up_length`), so that it reaches the
        deck in a steady state.
    approach : {"rough", "smooth"}
        The road profile continues on the approach (default), or the approach
        is flat and the profile blends into it over ``approach_length`` by a
        raised cosine (no step in the road at the deck ends either way).
    acceleration_m_s2 : float
        Constant acceleration [m/s²] of the vehicle from the instant its front axle
        reaches the entry station, at the speed of ``speeds_kmh`` there (the speed
        **at the entry**; the approach is run at that speed); negative = braking, to a
        stop on the deck allowed (the vehicle then stands to the end of the run).
        0 (default) = constant speed. Its tyre forces load the deck and pitch the body
        (:mod:`bridgedyn.coupling.braking`).
    run_out_s : float or None
        Time the run continues after the vehicle has left the deck [s], >= 0;
        None (default) = one period of the bridge's lowest mode, within which a
        maximum of the free vibration after the exit is reached
        (:func:`bridgedyn.coupling.path.default_run_out`); 0 = stop at the exit.
    history_stations : list of float or None
        Stations [m] whose time histories are kept; None = the span midpoints.
    n_modes : int
        Bridge modes computed (Table 3 prints the first six) and, for the
        modal integrator, retained.
    newmark : NewmarkInput
        Integrator parameters.
    start_from : {"rest", "self-weight"}
        Initial state of the bridge. Both give the same response to the moving
        vehicle (the model is linear); "self-weight" adds the static deflection
        under the bridge's own weight to the stored histories.
    centrifugal_mass : {"total", "sprung"}
        Mass of the centrifugal force m v²/R: the whole vehicle (default: the
        deck carries the centripetal force of the axles too) or the sprung body
        only (the paper's literal reading, section 2.1).
    recorded_iterations : {"first and last", "all", "last"}
        Iterations whose bridge outputs are recorded (envelopes, station histories,
        reactions): the first and the last (default; the paper's Table 5 compares them),
        every one, or the last only. The others integrate the bridge for the eq. 9
        read-outs only: their span maxima are NaN and their histories absent ("not
        recorded" in the report and the files).
    outputs : {"all", "spans"}
        Outputs recorded: every one (default), or only what the span envelopes and the
        history stations need (deck displacement, moment and torsion; the histories without
        accelerations): no deck envelopes, support, bearing or pier results.
    """

    speeds_kmh: list[SpeedKmh] = Field(default_factory=lambda: [40.0, 60.0, 80.0], min_length=1)
    method: Literal["iterative", "moving-force", "coupled"] = "iterative"
    integrator: Literal["newmark", "modal"] = "newmark"
    direct_solver: Literal["auto", "complete-modal", "banded"] = Field(
        "auto", description="Newmark's solver: every mode of (K, M) (exact for Rayleigh "
                            "damping) or the banded one; auto: the first where it applies")
    load_mode: Literal["node", "consistent", "wheels"] = "wheels"
    dt: float | None = Field(None, gt=0.0, le=1.0, allow_inf_nan=False)
    tolerance_percent: float = Field(1.0, gt=0.0, le=100.0)
    convergence: Literal["both", "spectral", "time"] = "both"
    time_tolerance_percent: float | None = Field(None, gt=0.0, le=100.0)
    max_iterations: int = Field(10, ge=1, le=100)
    relaxation: float = Field(1.0, gt=0.0, le=1.0)
    irregularity_from: Literal["centre", "wheels"] = "wheels"
    lane_offset: FiniteFloat = 3.15
    direction: Literal["forward", "reverse"] = "forward"
    entry_station: FiniteFloat | None = None
    approach_length: float | None = Field(None, ge=0.0, le=10_000.0)
    approach: Literal["smooth", "rough"] = "rough"
    acceleration_m_s2: float = Field(0.0, ge=-15.0, le=15.0, allow_inf_nan=False,
                                     description="constant acceleration from the deck entry "
                                                 "(speeds_kmh there) [m/s²]; < 0 braking")
    run_out_s: float | None = Field(None, ge=0.0, le=600.0, allow_inf_nan=False)
    history_stations: list[FiniteFloat] | None = Field(None, min_length=1)
    n_modes: int = Field(30, ge=1, le=2000)
    newmark: NewmarkInput = Field(default_factory=NewmarkInput)
    start_from: Literal["rest", "self-weight"] = "rest"
    centrifugal_mass: Literal["total", "sprung"] = "total"
    recorded_iterations: Literal["first and last", "all", "last"] = Field(
        "first and last", description="iterations whose bridge outputs are recorded "
                                      "(the others: the eq. 9 read-outs only)")
    outputs: Literal["all", "spans"] = Field(
        "all", description="outputs recorded: all, or those of the span envelopes and the "
                           "history stations")
    max_steps: int = Field(
        1_000_000, ge=100, le=10**9,
        description="largest number of time steps of one speed, checked before the run "
                    "(bridgedyn.sizing); raise it for a long, slow crossing [-]")

    @field_validator("newmark")
    @classmethod
    def _hht_needs_newmark(cls, nm: NewmarkInput, info: ValidationInfo) -> NewmarkInput:
        if info.data.get("integrator") == "modal" and nm.alpha != 0.0:
            msg = ("alpha (HHT) applies to the direct integrator only; the modal integrator "
                   "solves each mode exactly: set alpha = 0 or integrator = 'newmark'")
            raise ValueError(msg)
        return nm

    @model_validator(mode="after")
    def _direct_solver_applies(self) -> AnalysisInput:
        forced = self.direct_solver
        if forced == "auto":
            return self
        if self.integrator != "newmark":
            why = ("chooses the solver of integrator = 'newmark'; the modal integrator has "
                   "none: leave 'auto'")
        elif forced == "complete-modal" and self.newmark.alpha != 0.0:
            why = ("is plain Newmark on every mode, exact for alpha = 0 only: set "
                   "newmark.alpha = 0 or direct_solver = 'auto' or 'banded'")
        else:
            return self
        raise InputError("direct_solver", forced, why)

    @field_validator("speeds_kmh")
    @classmethod
    def _distinct_speeds(cls, speeds: list[float]) -> list[float]:
        for i, v in enumerate(speeds):
            if v in speeds[:i]:
                msg = f"the speed {v} km/h is given twice (item [{i}]); give each speed once"
                raise ValueError(msg)
        return speeds

    def lane(self):
        """The vehicle's lane and path record (:class:`bridgedyn.coupling.path.Lane`)."""
        from bridgedyn.coupling.path import Lane

        return Lane(lane_offset=self.lane_offset, direction=self.direction,
                    entry_station=self.entry_station, approach_length=self.approach_length,
                    approach=self.approach, acceleration=self.acceleration_m_s2)

    def to_options(self):
        """The coupling's typed options (:class:`bridgedyn.coupling.options.AnalysisOptions`)."""
        from bridgedyn.coupling.options import (
            AnalysisOptions,
            IntegrationOptions,
            IterationOptions,
            LoadOptions,
            RecordingOptions,
        )

        nm = self.newmark
        hist = None if self.history_stations is None else tuple(self.history_stations)
        return AnalysisOptions(
            integration=IntegrationOptions(
                integrator=self.integrator, n_modes=self.n_modes, beta=nm.beta, gamma=nm.gamma,
                alpha=nm.alpha, dt=self.dt, start_from=self.start_from, history_stations=hist,
                run_out=self.run_out_s, direct_solver=self.direct_solver),
            loads=LoadOptions(load_mode=self.load_mode, centrifugal_mass=self.centrifugal_mass),
            iteration=IterationOptions(
                tolerance_percent=self.tolerance_percent, max_iterations=self.max_iterations,
                relaxation=self.relaxation, irregularity_from=self.irregularity_from,
                convergence=self.convergence, time_tolerance_percent=self.time_tolerance_percent),
            recording=RecordingOptions(iterations=self.recorded_iterations,
                                       outputs=self.outputs))
