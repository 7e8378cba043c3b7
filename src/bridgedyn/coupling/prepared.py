"""What every speed of a scenario shares: the prepared bridge (operators, modes, outputs, K).

Everything here depends on the bridge (and the options) only, not on the
speed or the iteration: the deck operators, the modes, the Rayleigh damping,
the stacked output operators (the recorder's spec), the sparse factorisation
of K and the crawls. :class:`PreparedBridge` is built once per bridge by
:func:`bridgedyn.run.run_scenario` and passed explicitly to every speed (no
module-level cache), so the speeds of a scenario build these once.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from bridgedyn.bridge.analysis import BridgeModes
from bridgedyn.coupling.complete_modes import complete_modes
from bridgedyn.coupling.deck_operators import DeckOperators
from bridgedyn.coupling.results import (
    DeckEnvelopes,
    Envelope,
    PierResponses,
    SpanEnvelopes,
    StationHistories,
    SupportReactions,
)
from bridgedyn.errors import InputError
from bridgedyn.solvers.recorder import OutputRecorder


class PreparedBridge:
    """A bridge model with the pieces every run needs, built on first use and kept.

    Parameters
    ----------
    bridge : BridgeModel
    """

    #: Per-mode damping ratios replacing the Rayleigh pair in the modal integrator (None:
    #: Rayleigh); a bridge imported as modes may set them (coupling/prepared_modal.py).
    damping_ratios = None
    #: Notes every speed's run carries about the bridge (an imported bridge's limits).
    notes: tuple[str, ...] = ()

    def __init__(self, bridge) -> None:
        self.bridge = bridge
        self.operators = DeckOperators(bridge)
        self._modes: dict[int, object] = {}
        self._outputs: dict[tuple, Outputs] = {}
        self._k_factor = None
        self._self_weight = None
        #: Crawls already solved, keyed by what they depend on (:func:`run_crawl`).
        self.crawls: dict[tuple, object] = {}

    @classmethod
    def of(cls, bridge) -> PreparedBridge:
        """``bridge`` itself if already prepared, else a new :class:`PreparedBridge`."""
        return bridge if isinstance(bridge, PreparedBridge) else cls(bridge)

    def modes(self, n_modes: int):
        """The lowest ``n_modes`` bridge modes (computed once for the largest n asked)."""
        n = int(min(n_modes, self.bridge.assembly.n_free - 1))
        have = [k for k in self._modes if k >= n]
        if have:
            m = self._modes[min(have)]
            if m.omega.size == n:
                return m
            return _first_modes(m, n)
        self._modes[n] = self.bridge.modes(n)
        return self._modes[n]

    @cached_property
    def complete_modes(self):
        """Every mode of (K, M), solved once (dense eigh), or why there are none
        (:class:`~bridgedyn.coupling.complete_modes.Unavailable`:
        :func:`bridgedyn.coupling.complete_modes.complete_modes`)."""
        return complete_modes(self.bridge.assembly.K, self.bridge.assembly.M)

    @cached_property
    def integrator_cache(self) -> dict:
        """What every speed's integrator keeps across speeds (its dt-independent output maps
        and the modal integrator's residual flexibility): solved once per bridge."""
        return {}

    def rayleigh(self):
        """Rayleigh damping ``(C, a0, a1)`` fitted on the bridge's damping modes."""
        return self.bridge.rayleigh(self.modes(max(self.bridge.damping_modes)))

    def k_factor(self):
        """Sparse LU of K (static solves: crawl, self-weight, residual flexibility)."""
        if self._k_factor is None:
            self._k_factor = spla.splu(sp.csc_matrix(self.bridge.assembly.K))
        return self._k_factor

    def k_solve(self, B: np.ndarray) -> np.ndarray:
        """``K^-1 B`` (B (n,) or (n, k)) with the kept factor, in blocks of columns."""
        return solve_in_blocks(self.k_factor().solve, B)

    def static_influence(self, outputs: Outputs, rows: np.ndarray) -> np.ndarray:
        """``O[rows] K⁻¹`` (len(rows), n_free): the static response of the outputs ``rows``
        to a unit load on each free DOF, kept per outputs and rows (K is symmetric: the
        solves of ``K X = O[rows]ᵀ``). A crawl is then one product with its sparse loads
        instead of a solve per position."""
        cache = self.__dict__.setdefault("_influence", {})
        key = (id(outputs), rows.tobytes())
        hit = cache.get(key)
        if hit is None or hit[0] is not outputs:
            O = outputs.operator[rows]
            hit = (outputs, np.ascontiguousarray(self.k_solve(O.T.toarray()).T))
            cache[key] = hit
        return hit[1]

    def self_weight_state(self) -> np.ndarray:
        """Static displacement under self-weight [m, rad], (n_free,)."""
        if self._self_weight is None:
            self._self_weight = self.k_solve(self.bridge.self_weight())
        return self._self_weight

    def outputs(self, history_stations: tuple[float, ...] | None) -> Outputs:
        """Stacked fixed output operators for the envelopes and the station histories
        (None: the span midpoints)."""
        if history_stations is None:
            history_stations = tuple(0.5 * (a + b) for a, b in self.bridge.spans)
        key = tuple(float(s) for s in history_stations)
        if key not in self._outputs:
            self._outputs[key] = Outputs.build(self.bridge, self.operators, key)
        return self._outputs[key]


#: Right-hand sides per SuperLU call: one big block is slow (its internal BLAS calls
#: thrash when the threads are oversubscribed); 64 columns at a time is ~10x faster.
_SOLVE_BLOCK = 64


def solve_in_blocks(solve, B: np.ndarray, block: int = _SOLVE_BLOCK) -> np.ndarray:
    """``solve(B)`` column block by column block."""
    B = np.asarray(B, dtype=float)
    if B.ndim == 1 or B.shape[1] <= block:
        return solve(B)
    return np.hstack([solve(B[:, j:j + block]) for j in range(0, B.shape[1], block)])


def _first_modes(modes, n: int):
    """The first n modes of a larger modal result: a :class:`BridgeModes` sliced (every
    field is per mode), anything else as :class:`_Truncated`."""
    if isinstance(modes, BridgeModes):
        return dataclasses.replace(
            modes, omega=modes.omega[:n], phi=modes.phi[:, :n], types=modes.types[:n],
            energy_shares=modes.energy_shares[:n], effective_masses=modes.effective_masses[:n],
            effective_mass_ratios=modes.effective_mass_ratios[:n])
    return _Truncated(modes, n)


class _Truncated:
    """The first n modes of a larger modal result."""

    def __init__(self, modes, n: int) -> None:
        self.omega = modes.omega[:n]
        self.phi = modes.phi[:, :n]
        self.frequencies_hz = self.omega / (2.0 * np.pi)


#: Rows per history station: [uz, uy, M_vertical, M_lateral, T, V_vertical].
_PER_STATION = 6


@dataclass(frozen=True)
class Outputs:
    """Fixed outputs: row blocks of one sparse operator (n_out, n_free).

    Blocks (:attr:`layout`), in order: ``displacement`` (vertical displacement of every
    deck node, deck e_z), ``moment`` and ``torsion`` at every deck station, ``history``
    (per history station [uz, uy, M_vertical, M_lateral, T, V_vertical]), ``shear``
    (V_vertical at every deck station), ``support`` ([F_long, F_lat, F_vert] of each
    support on the deck), ``bearing`` (the same per bearing), ``pier_top`` ([u_long,
    u_lat, u_vert] of each pier top) and ``pier_base`` (the foundation's 6 forces on each
    pier), support frames. The accelerations of the ``displacement`` rows and of the
    history stations' uz are recorded too (:attr:`rate_rows`); the vertical reactions of
    the supports keep their histories. Units: m, kN, kN·m (accelerations m/s²).
    """

    operator: sp.csr_matrix
    node_span: np.ndarray
    station_span: np.ndarray
    n_nodes: int
    n_stations: int
    history_stations: np.ndarray
    self_weight_correction: np.ndarray     # section-force element-load terms for "self-weight"
    layout: dict = field(default_factory=dict)
    stations: np.ndarray | None = None     # deck station of every deck node [m]
    support_names: tuple[str, ...] = ()
    support_stations: np.ndarray | None = None
    bearing_support: np.ndarray | None = None
    piers: tuple[int, ...] = ()
    #: Whether the accelerations of :attr:`rate_rows` are recorded.
    rates: bool = True
    #: Rows of the complete outputs these are (None: these are the complete outputs).
    source_rows: np.ndarray | None = None

    #: Blocks the span envelopes and the station histories need (:meth:`select`).
    SPAN_BLOCKS = ("displacement", "moment", "torsion", "history")

    @classmethod
    def build(cls, bridge, ops: DeckOperators, history_stations) -> Outputs:
        nodes = ops.node_motion()[2::6]                        # uz of every deck node
        st = np.asarray(bridge.deck_stations, dtype=float)
        sec = ops.section_forces(st)
        sw = ops.self_weight_section_forces(st)
        hist = np.asarray(history_stations, dtype=float)
        n_free = bridge.assembly.n_free
        if hist.size:
            motion = ops.deck_motion(hist, "consistent")
            hsec = ops.section_forces(hist)
            c = ops.self_weight_section_forces(hist)
            # Per station [uz, uy, M_vertical, M_lateral, T, V_vertical]: rows of the
            # motions (6 per station), then of the section forces (after all the motions).
            m6 = 6 * np.arange(hist.size)[:, None]
            pick = np.concatenate([m6 + np.array([2, 1]), 6 * hist.size + m6
                                   + np.array([4, 5, 3, 2])], axis=1).ravel()
            history = sp.vstack([motion, hsec]).tocsr()[pick]
            hcorr = np.concatenate([np.zeros((hist.size, 2)), c[:, [4, 5, 3, 2]]],
                                   axis=1).ravel()
        else:
            history, hcorr = sp.csr_matrix((0, n_free)), []
        bearing = bridge.bearing_force_operator()
        support = bridge.support_force_operator(bearing)
        pier_top = bridge.pier_top_motion_operator()
        pier_base = bridge.pier_base_force_operator()
        named = (("displacement", nodes, np.zeros(nodes.shape[0])),
                 ("moment", sec[4::6], sw[:, 4]), ("torsion", sec[3::6], sw[:, 3]),
                 ("history", history, np.asarray(hcorr, dtype=float)),
                 ("shear", sec[2::6], sw[:, 2]),
                 ("support", support, np.zeros(support.shape[0])),
                 ("bearing", bearing, np.zeros(bearing.shape[0])),
                 ("pier_top", pier_top, np.zeros(pier_top.shape[0])),
                 ("pier_base", pier_base, bridge.pier_base_gravity()))
        return cls.from_blocks(
            named, node_span=np.asarray(bridge.deck_node_span, dtype=int),
            station_span=ops.span_of(st),
            history_stations=hist, stations=st,
            support_names=tuple(sup.name for sup in bridge.supports),
            support_stations=np.array([sup.station for sup in bridge.supports]),
            bearing_support=bridge.bearing_support, piers=bridge.piers)

    @classmethod
    def from_blocks(cls, named, *, node_span, station_span, history_stations, stations,
                    **fields) -> Outputs:
        """The outputs of named row blocks ``(name, operator, self-weight correction)`` in
        the order of :attr:`layout` (any bridge representation: FE model, imported modes or
        matrices); ``fields``: the support, bearing and pier descriptions."""
        layout, first = {}, 0
        for name, block, _ in named:
            layout[name] = slice(first, first + block.shape[0])
            first += block.shape[0]
        # A representation without supports, bearings or piers (an imported model): none.
        fields.setdefault("support_stations", np.zeros(0))
        fields.setdefault("bearing_support", np.zeros(0, dtype=int))
        return cls(operator=sp.csr_matrix(sp.vstack([sp.csr_matrix(b) for _, b, _ in named])),
                   node_span=np.asarray(node_span, dtype=int),
                   station_span=np.asarray(station_span, dtype=int),
                   n_nodes=layout["displacement"].stop - layout["displacement"].start,
                   n_stations=layout["moment"].stop - layout["moment"].start,
                   history_stations=np.asarray(history_stations, dtype=float),
                   self_weight_correction=np.concatenate([np.asarray(c, dtype=float)
                                                          for _, _, c in named]),
                   layout=layout, stations=np.asarray(stations, dtype=float), **fields)

    @staticmethod
    def unsupported(n_rows: int, n_free: int) -> sp.csr_matrix:
        """``n_rows`` outputs a representation cannot give (NaN: their envelopes are NaN)."""
        return sp.csr_matrix((np.full(n_rows, np.nan), (np.arange(n_rows),
                                                        np.zeros(n_rows, dtype=int))),
                             shape=(n_rows, n_free))

    @staticmethod
    def imported_blocks(displacement, moment, torsion, shear, history, n_free: int):
        """The named blocks of an imported bridge: no supports, bearings or piers."""
        empty = sp.csr_matrix((0, n_free))
        z = lambda b: np.zeros(b.shape[0])  # noqa: E731
        blocks = (("displacement", displacement), ("moment", moment), ("torsion", torsion),
                  ("history", history), ("shear", shear), ("support", empty),
                  ("bearing", empty), ("pier_top", empty), ("pier_base", empty))
        return tuple((name, b, z(b)) for name, b in blocks)

    def select(self, which: str) -> Outputs:
        """The outputs a run records: ``"all"`` (these) or ``"spans"`` (:attr:`SPAN_BLOCKS`
        only, without accelerations; the other blocks empty), kept so that every transient
        of the bridge gets the same operator object (its integrator's maps are cached by
        it)."""
        if which == "all":
            return self
        if which != "spans":
            raise InputError("analysis.outputs", which, "'all' or 'spans'")
        return self._spans

    @cached_property
    def _spans(self) -> Outputs:
        keep = np.concatenate([self.rows(name) for name in self.SPAN_BLOCKS])
        layout, first = {}, 0
        for name in self.SPAN_BLOCKS:
            n = self.layout[name].stop - self.layout[name].start
            layout[name] = slice(first, first + n)
            first += n
        for name in self.layout:
            layout.setdefault(name, slice(first, first))
        return dataclasses.replace(
            self, operator=self.operator[keep], layout=layout,
            self_weight_correction=self.self_weight_correction[keep], rates=False,
            support_names=(), support_stations=np.zeros(0), bearing_support=np.zeros(0, int),
            piers=(), source_rows=keep)

    @cached_property
    def _no_fixed(self) -> sp.csr_matrix:
        return sp.csr_matrix((0, self.operator.shape[1]))

    def readout_recorder(self, n_t: int, readouts) -> OutputRecorder:
        """A recorder of the read-outs only (an iteration whose outputs are not recorded),
        with one empty operator for every transient of the bridge."""
        return OutputRecorder(self._no_fixed, np.zeros(0, dtype=int), readouts, n_t)

    def rows(self, name: str) -> np.ndarray:
        """Rows of the block ``name`` (:attr:`layout`)."""
        sl = self.layout[name]
        return np.arange(sl.start, sl.stop)

    @property
    def _support_vertical_rows(self) -> np.ndarray:
        return self.rows("support")[2::3]

    @property
    def history_rows(self) -> np.ndarray:
        """Rows whose histories are kept: the history block, then the supports' vertical
        reactions."""
        return np.concatenate([self.rows("history"), self._support_vertical_rows])

    @property
    def rate_rows(self) -> np.ndarray:
        """Rows whose accelerations are recorded: every deck node's and every history
        station's vertical displacement (none without :attr:`rates`)."""
        if not self.rates:
            return np.zeros(0, dtype=int)
        return np.concatenate([self.rows("displacement"), self.rows("history")[::_PER_STATION]])

    @property
    def rate_history(self) -> np.ndarray:
        """Positions in :attr:`rate_rows` whose acceleration histories are kept (the
        history stations)."""
        if not self.rates:
            return np.zeros(0, dtype=int)
        return self.n_nodes + np.arange(self.history_stations.size)

    @property
    def companions(self) -> np.ndarray:
        """Row kept at each row's extremes: the moment at the shear's and vice versa."""
        comp = np.arange(self.operator.shape[0])
        if self.rows("shear").size:
            comp[self.rows("shear")] = self.rows("moment")
            comp[self.rows("moment")] = self.rows("shear")
        return comp

    def recorder(self, n_t: int, readouts=(), fixed=None) -> OutputRecorder:
        """The recorder of these outputs for ``n_t`` steps (``fixed``: the operator in
        another representation's coordinates, e.g. modal)."""
        return OutputRecorder(self.operator if fixed is None else fixed, self.history_rows,
                              readouts, n_t, rate_rows=self.rate_rows,
                              rate_history=self.rate_history, companions=self.companions)

    def envelopes(self, maximum: np.ndarray, minimum: np.ndarray, n_spans: int
                  ) -> SpanEnvelopes:
        """Span envelopes: max downward displacement, max / min moment, max |torsion|."""
        d, m, t = (self.layout[k] for k in ("displacement", "moment", "torsion"))
        disp_min = minimum[d]
        m_max, m_min = maximum[m], minimum[m]
        t_max = np.maximum(maximum[t], -minimum[t])
        out = np.full((4, n_spans), np.nan)
        for k in range(n_spans):
            a = self.node_span == k
            b = self.station_span == k
            if a.any():
                out[0, k] = -disp_min[a].min()
            if b.any():
                out[1, k] = m_max[b].max()
                out[2, k] = m_min[b].min()
                out[3, k] = t_max[b].max()
        return SpanEnvelopes(*out)

    def histories(self, history: np.ndarray, accelerations: np.ndarray | None = None
                  ) -> StationHistories:
        """Station histories from the recorded history rows (:attr:`history_rows`) and the
        history stations' accelerations (None: not recorded)."""
        n_s = self.history_stations.size
        h = history[:_PER_STATION * n_s].reshape(n_s, _PER_STATION, -1)
        return StationHistories(stations=self.history_stations, vertical_displacement=h[:, 0],
                                lateral_displacement=h[:, 1], moment_vertical=h[:, 2],
                                moment_lateral=h[:, 3], torsion=h[:, 4], shear_vertical=h[:, 5],
                                vertical_acceleration=accelerations)

    # ------------------------------------------------------------- records
    def deck_envelopes(self, rec, t, cm_station, offset=None) -> DeckEnvelopes:
        """The envelopes along the deck from a recorder's result (``offset``: the
        self-weight outputs added to every row, or None)."""
        env = _envelope_of(rec.extremes, t, cm_station, offset)
        e = rec.extremes
        sw = np.zeros(self.operator.shape[0]) if offset is None else offset
        comp = self.companions
        at_max = e.companion_at_maximum + sw[comp]
        at_min = e.companion_at_minimum + sw[comp]
        m, v = self.layout["moment"], self.layout["shear"]
        acc = _envelope_of(rec.rates, t, cm_station, None) if rec.rates is not None else None
        return DeckEnvelopes(
            station=self.stations, span=self.node_span,
            vertical_displacement=env.rows(self.layout["displacement"]),
            vertical_acceleration=None if acc is None else acc.rows(slice(0, self.n_nodes)),
            moment=env.rows(m), shear=env.rows(v), torsion=env.rows(self.layout["torsion"]),
            moment_at_max_shear=at_max[v], moment_at_min_shear=at_min[v],
            shear_at_max_moment=at_max[m], shear_at_min_moment=at_min[m])

    def support_reactions(self, rec, t, cm_station, offset=None) -> SupportReactions:
        """Support and bearing reactions from a recorder's result."""
        env = _envelope_of(rec.extremes, t, cm_station, offset)
        hist = rec.history[-len(self.support_names):] if self.support_names \
            else np.zeros((0, np.size(t)))
        if offset is not None:
            hist = hist + offset[self._support_vertical_rows][:, None]
        return SupportReactions(
            names=self.support_names, stations=self.support_stations,
            force=env.rows(self.layout["support"], 3), bearing_support=self.bearing_support,
            bearing_force=env.rows(self.layout["bearing"], 3), vertical_history=hist)

    def pier_responses(self, rec, t, cm_station, offset=None) -> PierResponses:
        """Pier top displacements and base forces from a recorder's result."""
        env = _envelope_of(rec.extremes, t, cm_station, offset)
        return PierResponses(
            names=tuple(self.support_names[k] for k in self.piers),
            stations=np.array([self.support_stations[k] for k in self.piers], dtype=float),
            top_displacement=env.rows(self.layout["pier_top"], 3),
            base_force=env.rows(self.layout["pier_base"], 6))


def _envelope_of(extremes, t, cm_station, offset) -> Envelope:
    """An :class:`Envelope` of every row from the recorder's extremes (steps -> time, CM)."""
    t, cm = np.asarray(t, dtype=float), np.asarray(cm_station, dtype=float)
    sw = 0.0 if offset is None else offset
    return Envelope(maximum=extremes.maximum + sw, minimum=extremes.minimum + sw,
                    time_of_maximum=t[extremes.step_of_maximum],
                    time_of_minimum=t[extremes.step_of_minimum],
                    cm_station_at_maximum=cm[extremes.step_of_maximum],
                    cm_station_at_minimum=cm[extremes.step_of_minimum])
