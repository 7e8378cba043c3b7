"""Result records of one speed run of the iterative vehicle-bridge method.

Units: m, rad, kN, kN·m, s, Hz. Rows are stations / wheels / spans, columns
time steps (the time vector ``SpeedRun.t`` is shared by every iteration).
Displacements reported as span maxima are **downward positive** (the paper's
Table 5); time histories keep the package's Z-up sign (a sagging deck has a
negative vertical displacement). All responses are those of the vehicle load
about the bridge's self-weight equilibrium, unless the run was started with
``start_from="self-weight"`` (then the self-weight response is included).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from bridgedyn.vehicle import CondensedForces


@dataclass(frozen=True)
class StationHistories:
    """Bridge response at chosen deck stations; rows = stations, columns = time.

    Attributes
    ----------
    stations : ndarray (n_s,)
        Deck stations [m].
    vertical_displacement, lateral_displacement : ndarray (n_s, n_t)
        Deck-axis displacement along the deck frame's e_z (up) and e_y (left) [m].
    moment_vertical : ndarray (n_s, n_t)
        Vertical bending moment, sagging positive [kN·m].
    moment_lateral, torsion : ndarray (n_s, n_t)
        Lateral bending moment and torsion [kN·m] (section_force_operator signs).
    shear_vertical : ndarray (n_s, n_t) or None
        Vertical shear V [kN] (section_force_operator sign: dM/ds = −V).
    vertical_acceleration : ndarray (n_s, n_t) or None
        Deck vertical acceleration [m/s²] (None where not recorded, e.g. a crawl).
    """

    stations: np.ndarray
    vertical_displacement: np.ndarray
    lateral_displacement: np.ndarray
    moment_vertical: np.ndarray
    moment_lateral: np.ndarray
    torsion: np.ndarray
    shear_vertical: np.ndarray | None = None
    vertical_acceleration: np.ndarray | None = None


@dataclass(frozen=True)
class Envelope:
    """Maximum and minimum over time of some outputs, with when and where they occur.

    Attributes
    ----------
    maximum, minimum : ndarray (n,) or (n, k)
        The extremes (units of the quantity).
    time_of_maximum, time_of_minimum : ndarray, same shape
        Time of the first occurrence [s].
    cm_station_at_maximum, cm_station_at_minimum : ndarray, same shape
        Deck station of the (first) vehicle's CM at that time [m].
    """

    maximum: np.ndarray
    minimum: np.ndarray
    time_of_maximum: np.ndarray
    time_of_minimum: np.ndarray
    cm_station_at_maximum: np.ndarray
    cm_station_at_minimum: np.ndarray

    def rows(self, rows, width: int = 1) -> Envelope:
        """The envelope of the rows ``rows`` (a slice), as (n,) or grouped (n, width)."""
        def pick(a):
            a = np.asarray(a)[rows]
            return a if width == 1 else a.reshape(-1, width)
        return Envelope(*(pick(getattr(self, f.name)) for f in fields(self)))


@dataclass(frozen=True)
class DeckEnvelopes:
    """Envelopes at every deck node (the ``station`` axis), with their times and the
    vehicle's position then, and the concurrent values.

    Attributes
    ----------
    station : ndarray (n_nodes,)
        Arc length along the deck axis from E1 [m] (repeated at an expansion joint).
    span : ndarray of int (n_nodes,)
        0-based span of each node (as the span envelopes count it).
    vertical_displacement : Envelope
        Deck e_z displacement, Z up [m] (its minimum is the largest deflection).
    vertical_acceleration : Envelope or None
        [m/s²]: Newmark's own acceleration (newmark), the retained modes' Φ q̈ (modal),
        the coupled step's ü (coupled).
    moment : Envelope
        Vertical bending moment, sagging positive [kN·m] (max: sagging, min: hogging).
    shear : Envelope
        Vertical shear [kN], section_force_operator sign (dM/ds = −V); at an interior
        node of a continuous deck the mean of both sides.
    torsion : Envelope
        [kN·m].
    moment_at_max_shear, moment_at_min_shear : ndarray (n_nodes,)
        Moment at the same station at the time of the shear's maximum / minimum [kN·m].
    shear_at_max_moment, shear_at_min_moment : ndarray (n_nodes,)
        Shear at the time of the moment's maximum / minimum [kN].
    """

    station: np.ndarray
    span: np.ndarray
    vertical_displacement: Envelope
    vertical_acceleration: Envelope | None
    moment: Envelope
    shear: Envelope
    torsion: Envelope
    moment_at_max_shear: np.ndarray
    moment_at_min_shear: np.ndarray
    shear_at_max_moment: np.ndarray
    shear_at_min_moment: np.ndarray

    def span_maximum_magnitude(self, quantity: str, n_spans: int) -> np.ndarray:
        """Largest |value| over each span's nodes of ``quantity`` (an Envelope field name)
        (n_spans,), NaN for a span without nodes or a quantity not recorded."""
        env = getattr(self, quantity)
        out = np.full(n_spans, np.nan)
        if env is None:
            return out
        mag = np.maximum(env.maximum, -env.minimum)
        for k in range(n_spans):
            sel = self.span == k
            if sel.any():
                out[k] = mag[sel].max()
        return out


@dataclass(frozen=True)
class SupportReactions:
    """Support and bearing reactions: the force of each on the deck, deck frame at the
    support, columns ``[F_long, F_lat, F_vert (up +)]`` [kN].

    Attributes
    ----------
    names : tuple of str
    stations : ndarray (n_sup,) [m]
    force : Envelope of (n_sup, 3)
        Each support (the sum of its bearings).
    bearing_support : ndarray of int (n_bearings,)
        Support of each bearing (bearings support after support, input order).
    bearing_force : Envelope of (n_bearings, 3)
    vertical_history : ndarray (n_sup, n_t)
        Vertical reaction of each support in time [kN].
    """

    names: tuple[str, ...]
    stations: np.ndarray
    force: Envelope
    bearing_support: np.ndarray
    bearing_force: Envelope
    vertical_history: np.ndarray


@dataclass(frozen=True)
class PierResponses:
    """Pier tops and bases (deck frame at the support).

    Attributes
    ----------
    names : tuple of str
    stations : ndarray (n_piers,) [m]
    top_displacement : Envelope of (n_piers, 3)
        ``[u_long, u_lat, u_vert]`` of the pier top [m].
    base_force : Envelope of (n_piers, 6)
        Force of the foundation on the pier ``[F_long, F_lat, F_vert, M_long, M_lat,
        M_vert]`` [kN, kN·m].
    """

    names: tuple[str, ...]
    stations: np.ndarray
    top_displacement: Envelope
    base_force: Envelope


@dataclass(frozen=True)
class SpanEnvelopes:
    """Span envelopes over time (or crawl positions), one value per span.

    Attributes
    ----------
    span_max_displacement : ndarray (n_spans,)
        Maximum downward deck displacement [m].
    span_max_positive_moment, span_min_moment : ndarray (n_spans,)
        Maximum sagging and minimum (most hogging) vertical moment [kN·m].
    span_max_torsion : ndarray (n_spans,)
        Maximum absolute torsion [kN·m].
    """

    span_max_displacement: np.ndarray
    span_max_positive_moment: np.ndarray
    span_min_moment: np.ndarray
    span_max_torsion: np.ndarray


@dataclass(frozen=True)
class DynamicAmplification:
    """DAFs per span: a dynamic envelope over the crawl's (NaN where the crawl value is
    not clearly non-zero, :func:`bridgedyn.coupling.crawl.dynamic_amplification`).

    Attributes
    ----------
    displacement, moment : ndarray (n_spans,)
        Downward displacement and sagging moment.
    negative_moment : ndarray (n_spans,)
        Hogging moment, ratio of magnitudes.
    torsion : ndarray (n_spans,)
        Largest torsion magnitude.
    null_reasons : tuple of (str, int, str)
        Each NaN's (kind, 0-based span, reason); kind is a field name above.
    """

    displacement: np.ndarray
    moment: np.ndarray
    negative_moment: np.ndarray
    torsion: np.ndarray
    null_reasons: tuple[tuple[str, int, str], ...] = ()


@dataclass(frozen=True)
class IterationRecord:
    """One pass of the iteration (section 3, steps 1-8 of the paper).

    Attributes
    ----------
    index : int
        1-based; 1 = rigid deck (the paper's first iteration).
    deviation_percent : float or None
        Eq. 10 against the previous iteration; None for the first.
    road_under_wheels : ndarray (n_wheels, n_t)
        (Equivalent) irregularity under each wheel used in this iteration [m],
        eq. 9: road elevation plus the deck's vertical motion (Z up).
    contact_forces : ndarray (n_wheels, n_t)
        Tyre forces, compression positive, static + dynamic [kN].
    condensed : CondensedForces
        f_w, m_x, m_y at the vehicle CM (vehicle frame) [kN, kN·m].
    deck_forces : ndarray (6, n_t)
        [Fx, Fy, Fz, Mx, My, Mz] applied at the CM station about the section
        centroid, deck frame [kN, kN·m] (eqs. 4-8; zero while the CM is off the deck).
        With ``load_mode="wheels"`` this is the condensed equivalent of the wheel
        loads actually applied (it is what eq. 10 compares).
    spectrum_frequency_hz, spectrum_amplitude : ndarray (n_f,)
        One-sided FFT amplitude of F_z (the applied vertical force) [Hz, kN].
    histories : StationHistories or None
        None where the iteration's outputs were not recorded (``outputs == "none"``).
    span_max_displacement : ndarray (n_spans,)
        Maximum downward deck displacement over the span and time [m] (NaN where not
        recorded, as the other span maxima).
    span_max_positive_moment, span_min_moment : ndarray (n_spans,)
        Maximum sagging and minimum (most hogging) vertical moment [kN·m].
    span_max_torsion : ndarray (n_spans,)
        Maximum absolute torsion [kN·m].
    bridge_warnings : tuple of str
        Anything in this iteration that makes it less trustworthy (e.g. wheel lift-off).
    time_deviation_percent : float or None
        Relative L2 change of the contact-force history against the previous iteration
        while the vehicle is on the deck [%] (:func:`~bridgedyn.coupling.deviation.time_deviation`);
        None for the first.
    deck_envelopes : DeckEnvelopes or None
        Envelopes at every deck node.
    support_reactions : SupportReactions or None
    pier_responses : PierResponses or None
    vehicle_acceleration : ndarray (n_vehicle_dofs, n_t) or None
        Acceleration of every vehicle DOF (body bounce, roll, pitch, ..., then the
        wheels; vehicle after vehicle) [m/s², rad/s²]: Newmark's own (the rigid-deck
        filter or the coupled step).
    vehicle_dofs : tuple of str
        Label of each row of ``vehicle_acceleration`` ("bounce", "roll", "pitch", ...,
        "wheel 1", ...; prefixed "vehicle k: " after the first vehicle).
    outputs : {"all", "spans", "none"}
        Which bridge outputs this iteration recorded
        (:class:`~bridgedyn.coupling.options.RecordingOptions`): all, those of the span
        envelopes and the history stations (no deck envelopes, reactions or piers, no
        accelerations), or none (an intermediate iteration: its transient gave the eq. 9
        read-outs only).
    """

    index: int
    deviation_percent: float | None
    road_under_wheels: np.ndarray
    contact_forces: np.ndarray
    condensed: CondensedForces
    deck_forces: np.ndarray
    spectrum_frequency_hz: np.ndarray
    spectrum_amplitude: np.ndarray
    histories: StationHistories | None
    span_max_displacement: np.ndarray
    span_max_positive_moment: np.ndarray
    span_min_moment: np.ndarray
    span_max_torsion: np.ndarray
    bridge_warnings: tuple[str, ...] = ()
    time_deviation_percent: float | None = None
    deck_envelopes: DeckEnvelopes | None = None
    support_reactions: SupportReactions | None = None
    pier_responses: PierResponses | None = None
    vehicle_acceleration: np.ndarray | None = None
    vehicle_dofs: tuple[str, ...] = ()
    outputs: str = "all"

    @property
    def recorded(self) -> bool:
        """Whether this iteration's bridge outputs were recorded (not read-outs only)."""
        return self.outputs != "none"

    @property
    def body_vertical_acceleration(self) -> np.ndarray | None:
        """The first vehicle's body bounce (CM vertical) acceleration (n_t,) [m/s²], or None."""
        if self.vehicle_acceleration is None or "bounce" not in self.vehicle_dofs:
            return None
        return self.vehicle_acceleration[self.vehicle_dofs.index("bounce")]

    @property
    def envelopes(self) -> SpanEnvelopes:
        """The span envelopes of this iteration as one record."""
        return SpanEnvelopes(self.span_max_displacement, self.span_max_positive_moment,
                             self.span_min_moment, self.span_max_torsion)


@dataclass(frozen=True)
class SpeedRun:
    """The whole iterative analysis of one vehicle crossing at one speed.

    Attributes
    ----------
    speed_kmh, speed : float
        Vehicle speed [km/h] and [m/s].
    dt : float
        Time step [s].
    dt_note : str
        What set dt: the governing frequency [Hz] and what it belongs to.
    t : ndarray (n_t,)
        Time [s], from the start of the path until the last axle leaves the deck.
    cm_station : ndarray (n_t,)
        Deck station of the vehicle CM [m] (outside [0, deck_length] on the approach).
    wheel_stations : ndarray (n_wheels, n_t)
        Deck station of each wheel [m].
    iterations : tuple of IterationRecord
        Every iteration, first = rigid deck.
    converged : bool
        |eq. 10 deviation| of the last iteration below the tolerance (always True
        for ``method="moving-force"``, which does not iterate).
    warnings : tuple of str
        Anything that makes the result less trustworthy (non-convergence,
        coarse time step, wheel lift-off...).
    crawl_span_max_displacement, crawl_span_max_positive_moment : ndarray (n_spans,)
        Same envelopes from the quasi-static crawl of the same vehicle [m, kN·m].
    daf_displacement, daf_moment : ndarray (n_spans,)
        Last iteration's span maximum over the crawl maximum (NaN where the crawl
        maximum is not clearly positive, with the reason in ``daf_null_reasons``):
        displacement and positive (sagging) moment.
    daf_negative_moment, daf_torsion : ndarray (n_spans,)
        The same for the hogging moment (most negative, ratio of magnitudes) and
        the largest torsion magnitude.
    method : str
        "iterative", "moving-force" or "coupled".
    lane_offset : float
        Lateral offset of the vehicle axis from the deck axis [m] (deck e_y, left +).
    load_mode : str
        "node", "consistent" or "wheels".
    integrator : str
        "newmark" or "modal".
    daf_null_reasons : tuple of (str, int, str)
        Each null DAF's (kind, 0-based span, reason), kind one of "displacement",
        "moment", "negative_moment", "torsion".
    crawl_histories : StationHistories or None
        The crawl's responses at the history stations against the crawl position (the
        fatigue factor's reference; the static curve beside the dynamic one).
    crawl_cm_station : ndarray (n_pos,) or None
        The crawl's positions: the CM station of each column of ``crawl_histories`` [m].
    bridge_integration : str
        Which solver integrated the bridge and why, e.g. "bridge integration: complete
        modal Newmark (1404 modes, exact for Rayleigh damping)"
        (:class:`bridgedyn.coupling.complete_modes.BridgeIntegration`).
    """

    speed_kmh: float
    speed: float
    dt: float
    t: np.ndarray
    cm_station: np.ndarray
    wheel_stations: np.ndarray
    iterations: tuple[IterationRecord, ...]
    converged: bool
    warnings: tuple[str, ...]
    crawl_span_max_displacement: np.ndarray
    crawl_span_max_positive_moment: np.ndarray
    daf_displacement: np.ndarray
    daf_moment: np.ndarray
    method: str
    lane_offset: float = 0.0
    load_mode: str = "node"
    integrator: str = "newmark"
    daf_negative_moment: np.ndarray | None = None
    daf_torsion: np.ndarray | None = None
    dt_note: str = ""
    daf_null_reasons: tuple[tuple[str, int, str], ...] = ()
    crawl_histories: StationHistories | None = None
    crawl_cm_station: np.ndarray | None = None
    bridge_integration: str = ""

    @property
    def final(self) -> IterationRecord:
        """The last iteration."""
        return self.iterations[-1]

    @property
    def deck_envelopes(self) -> DeckEnvelopes | None:
        """The last iteration's envelopes along the deck."""
        return self.final.deck_envelopes

    @property
    def support_reactions(self) -> SupportReactions | None:
        """The last iteration's support and bearing reactions."""
        return self.final.support_reactions

    @property
    def pier_responses(self) -> PierResponses | None:
        """The last iteration's pier top displacements and base forces."""
        return self.final.pier_responses

    @property
    def daf(self) -> DynamicAmplification:
        """The DAFs as one record."""
        return DynamicAmplification(self.daf_displacement, self.daf_moment,
                                    self.daf_negative_moment, self.daf_torsion,
                                    self.daf_null_reasons)
