"""Typed options of a speed run, one record per concern (defaults: the accurate choices;
the paper's scheme, ``load_mode="node"`` with ``irregularity_from="centre"``, is explicit).

The input layer (:meth:`bridgedyn.inputs.analysis.AnalysisInput.to_options`)
validates the scenario and builds these records; here they are plain data,
with ``Literal`` types for the choices, and are not re-checked.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

LoadMode = Literal["node", "consistent", "wheels"]
Integrator = Literal["newmark", "modal"]
DirectSolver = Literal["auto", "complete-modal", "banded"]
RecordedIterations = Literal["first and last", "all", "last"]
RecordedOutputs = Literal["all", "spans"]


@dataclass(frozen=True)
class IntegrationOptions:
    """How the bridge is integrated in time.

    Attributes
    ----------
    integrator : {"newmark", "modal"}
        Direct Newmark on the full model or modal superposition
        (:data:`bridgedyn.solvers.INTEGRATORS`).
    n_modes : int
        Bridge modes computed (for the modal integrator: retained) (30).
    beta, gamma, alpha : float or None
        Newmark / HHT parameters (None: average acceleration).
    dt : float or None
        Time step [s]; None chooses it (:func:`bridgedyn.coupling.time_step.choose_time_step`).
    points_per_period : int
        Steps per period of the governing frequency when dt is chosen.
    static_correction : bool
        Residual-flexibility correction of the modal integrator.
    start_from : {"rest", "self-weight"}
        "rest": the response to the vehicle about the self-weight equilibrium;
        "self-weight" adds the self-weight state to the recorded outputs.
    history_stations : tuple of float or None
        Stations of the kept time histories [m]; None = span midpoints.
    run_out : float or None
        Time the run continues after the vehicle has left the deck [s] (the free
        vibration); None = one period of the bridge's lowest mode
        (:func:`bridgedyn.coupling.path.default_run_out`); 0 = stop at the exit.
    direct_solver : {"auto", "complete-modal", "banded"}
        How the ``"newmark"`` integrator solves the full model: Newmark on every mode of
        (K, M), equal to the banded solver to round-off where the modes decouple the
        damping, or the banded (sparse) Newmark; "auto" (default) takes the first where it
        is exact and available (:func:`bridgedyn.coupling.complete_modes.choose_direct_solver`).
    """

    integrator: Integrator = "newmark"
    n_modes: int = 30
    beta: float | None = None
    gamma: float | None = None
    alpha: float = 0.0
    dt: float | None = None
    points_per_period: int = 20
    static_correction: bool = True
    start_from: Literal["rest", "self-weight"] = "rest"
    history_stations: tuple[float, ...] | None = None
    run_out: float | None = None
    direct_solver: DirectSolver = "auto"


@dataclass(frozen=True)
class LoadOptions:
    """How the vehicle loads the deck (eqs. 4-8).

    Attributes
    ----------
    load_mode : {"node", "consistent", "wheels"}
        The whole load on the deck node nearest the CM (the paper), on the
        element under it by its shape functions, or each tyre at its own wheel
        (:mod:`bridgedyn.coupling.placement`; the default "wheels").
    centrifugal_mass : {"total", "sprung"}
        Mass of the centrifugal force (:mod:`bridgedyn.coupling.moving_load`).
    """

    load_mode: LoadMode = "wheels"
    centrifugal_mass: Literal["total", "sprung"] = "total"


@dataclass(frozen=True)
class IterationOptions:
    """The paper's iteration (section 3, steps 1-9).

    Attributes
    ----------
    tolerance_percent : float
        Convergence limit on |eq. 10 deviation| [%] (1 %).
    max_iterations : int
        Iterations including the rigid-deck one (10).
    relaxation : float
        Under-relaxation ω of the contact forces in (0, 1]; 1 = none.
    irregularity_from : {"centre", "wheels"}
        Eq. 9 from the deck motion at the CM (the paper; interpolated by the shape
        functions of the element under the CM) or under each wheel (the default).
    band_hz : (float, float or None)
        Frequency band of eq. 10 [Hz] (default all frequencies above 0).
    convergence : {"both", "spectral", "time"}
        Which measure must fall below its tolerance: eq. 10 (the paper), the relative
        L2 change of the contact-force history
        (:func:`bridgedyn.coupling.deviation.time_deviation`), or both (the default:
        eq. 10 alone, a ratio of RMS values, can pass a history that changed in phase).
    time_tolerance_percent : float or None
        Limit of the time-domain measure [%]; None = ``tolerance_percent``.
    """

    tolerance_percent: float = 1.0
    max_iterations: int = 10
    relaxation: float = 1.0
    irregularity_from: Literal["centre", "wheels"] = "wheels"
    band_hz: tuple[float, float | None] = (0.0, None)
    convergence: Literal["both", "spectral", "time"] = "both"
    time_tolerance_percent: float | None = None

    @property
    def time_limit(self) -> float:
        """The time-domain measure's limit [%]."""
        return (self.tolerance_percent if self.time_tolerance_percent is None
                else self.time_tolerance_percent)

    def converged(self, spectral: float | None, time: float | None) -> bool:
        """Whether the measures of an iteration (None for the first) meet the criterion."""
        if spectral is None or time is None:
            return False
        ok_s = abs(spectral) < self.tolerance_percent
        ok_t = time < self.time_limit
        return {"both": ok_s and ok_t, "spectral": ok_s, "time": ok_t}[self.convergence]


@dataclass(frozen=True)
class CouplingOptions:
    """The fully coupled solver.

    Attributes
    ----------
    convective : bool
        Include v ∂w/∂s in the tyre-damper velocity.
    """

    convective: bool = True


@dataclass(frozen=True)
class RecordingOptions:
    """What the bridge transients record besides the eq. 9 read-outs (which every iteration
    needs).

    Attributes
    ----------
    iterations : {"first and last", "all", "last"}
        Iterations whose bridge outputs (envelopes, histories, reactions) are recorded: the
        first and the last (default: what the paper's Table 5 and Figs. 16-17 compare), every
        one, or the last only (a study). Another iteration runs its transient with the
        read-outs only; its record has NaN span maxima and no histories or envelopes
        (``IterationRecord.outputs == "none"``). The iteration knows it is the last before
        its transient (its convergence measures come from the forces of its vehicle run).
    outputs : {"all", "spans"}
        Outputs a recorded iteration keeps: all of them (default: deck displacement,
        acceleration, moment, shear and torsion at every node, the supports, bearings and
        piers, the history stations), or what the span envelopes and the history stations
        need (deck displacement, moment and torsion at every node; the station histories
        without accelerations; no deck envelopes, reactions or piers: those are None).
    """

    iterations: RecordedIterations = "first and last"
    outputs: RecordedOutputs = "all"

    def records(self, index: int, last: bool) -> bool:
        """Whether iteration ``index`` (1-based; ``last``: it is the last) is recorded."""
        if self.iterations == "all" or last:
            return True
        return self.iterations == "first and last" and index == 1


@dataclass(frozen=True)
class AnalysisOptions:
    """Every option of a speed run, by concern."""

    integration: IntegrationOptions = field(default_factory=IntegrationOptions)
    loads: LoadOptions = field(default_factory=LoadOptions)
    iteration: IterationOptions = field(default_factory=IterationOptions)
    coupling: CouplingOptions = field(default_factory=CouplingOptions)
    recording: RecordingOptions = field(default_factory=RecordingOptions)


#: The defaults (frozen, so one shared instance serves as every default argument).
DEFAULT_OPTIONS = AnalysisOptions()
