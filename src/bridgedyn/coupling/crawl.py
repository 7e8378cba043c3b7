"""The quasi-static crawl of the vehicle, the reference of the dynamic amplification factors.

The same vehicle on the same lane and path, static wheel loads and the
centrifugal force of the dynamic run's speed (a static load at that speed, so
that the DAF measures the dynamic amplification alone: without it the curved
bridge's DAFs at 80 km/h grew by 0.4-1.4 % and torsion by 9-14 %), is placed
at positions spaced at most a quarter of the shortest deck element and solved
statically,
``K u = f(position)``, with one sparse factorisation of K for all positions
(cached per bridge). The DAF of a span is the dynamic maximum over the crawl
maximum (the same quantity, the same span):

.. math:: DAF = \\max_t R_{dyn}(t) / \\max_{pos} R_{static}(pos).

Units: m, kN, kN·m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bridgedyn.coupling.moving_load import (
    condensed_deck_forces,
    deck_load_history,
    wheel_deck_forces,
)
from bridgedyn.coupling.path import VehiclePath
from bridgedyn.coupling.results import StationHistories
from bridgedyn.coupling.setup import bridge_cache

#: Positions solved per block of right-hand sides.
_BLOCK = 512


@dataclass(frozen=True)
class CrawlResult:
    """Static response of the crawling vehicle.

    Attributes
    ----------
    cm_station : ndarray (n_pos,)
        Positions of the CM [m].
    histories : StationHistories
        Responses at the history stations against the position (columns = positions).
    span_max_displacement, span_max_positive_moment, span_min_moment, span_max_torsion :
        ndarray (n_spans,) [m downward, kN·m].
    """

    cm_station: np.ndarray
    histories: StationHistories
    span_max_displacement: np.ndarray
    span_max_positive_moment: np.ndarray
    span_min_moment: np.ndarray
    span_max_torsion: np.ndarray


def run_crawl(bridge, vehicle, *, lane_offset: float = 0.0, direction: str = "forward",
              entry_station: float | None = None, load_mode: str = "node",
              history_stations=None, spacing: float | None = None, speed: float = 0.0,
              centrifugal: str = "total") -> CrawlResult:
    """Quasi-static crawl of ``vehicle`` over ``bridge`` (module docstring).

    Parameters
    ----------
    bridge : BridgeModel
    vehicle : RoadVehicle
    lane_offset, direction, entry_station :
        As for :class:`VehiclePath`.
    load_mode : {"node", "consistent", "wheels"}
        As for the dynamic run (use the same).
    history_stations : sequence of float, optional
        Stations of the response histories; default the span midpoints.
    spacing : float, optional
        Distance between positions [m]; default a quarter of the shortest
        deck element (node-mode loads at every node are then reached).
    speed : float
        Speed of the dynamic run [m/s] whose centrifugal force the crawl carries
        (0: none).
    centrifugal : {"total", "sprung", "none"}
        Mass of that centrifugal force, as in the dynamic run.
    """
    cache = bridge_cache(bridge)
    if history_stations is None:
        history_stations = tuple(0.5 * (a + b) for a, b in bridge.spans)
    # Keyed by what the crawl depends on (not by object identity, which can be reused).
    shape = np.concatenate([vehicle.static_wheel_loads(), vehicle.wheel_x, vehicle.wheel_y,
                            [vehicle.cm_height]])
    key = (float(lane_offset), direction, entry_station, load_mode,
           tuple(float(s) for s in history_stations), spacing, shape.tobytes(),
           float(speed), centrifugal)
    if key in cache.crawl:
        return cache.crawl[key]
    if spacing is None:
        st = bridge.deck_element_stations
        spacing = float(np.min(st[:, 1] - st[:, 0])) / 4.0
    # Positions `spacing` apart; the path's speed is the run's, for the centrifugal force.
    v = float(speed) if speed > 0.0 else spacing
    path = VehiclePath(speed=v, dt=spacing / v, deck_length=bridge.deck_length,
                       wheel_x=vehicle.wheel_x, wheel_y=vehicle.wheel_y,
                       lane_offset=lane_offset, direction=direction,
                       entry_station=entry_station, approach_length=0.0)
    ops = cache.operators
    outputs = cache.outputs(tuple(history_stations))
    P = np.repeat(vehicle.static_wheel_loads()[:, None], path.n_t, axis=1)
    fc_mass = centrifugal if speed > 0.0 else "none"
    if load_mode == "wheels":
        g = wheel_deck_forces(vehicle, P, path, ops.geometry(path.wheel_stations),
                              centrifugal=fc_mass)
    else:
        g = condensed_deck_forces(vehicle, P, path, ops.geometry(path.cm_station),
                                  centrifugal=fc_mass)
    F = deck_load_history(bridge, path, g, load_mode, operators=ops).tocsc()
    O = outputs.operator
    Y = np.empty((O.shape[0], path.n_t))
    for a in range(0, path.n_t, _BLOCK):
        b = min(a + _BLOCK, path.n_t)
        X = cache.k_solve(F[:, a:b].toarray())
        Y[:, a:b] = O @ X
    env = outputs.envelopes(Y.max(axis=1), Y.min(axis=1), len(bridge.spans))
    result = CrawlResult(cm_station=path.cm_station,
                         histories=outputs.histories(Y[outputs.history_rows]),
                         span_max_displacement=env[0], span_max_positive_moment=env[1],
                         span_min_moment=env[2], span_max_torsion=env[3])
    cache.crawl[key] = result
    return result


@dataclass(frozen=True)
class SpanEnvelopes:
    """Span envelopes of the vehicle's own response (no self-weight), the DAF's numerator."""

    span_max_displacement: np.ndarray
    span_max_positive_moment: np.ndarray
    span_min_moment: np.ndarray
    span_max_torsion: np.ndarray


def dynamic_amplification(record, crawl: CrawlResult) -> dict[str, np.ndarray]:
    """DAFs per span: the dynamic envelopes of ``record`` over the crawl's (module docstring).

    ``record`` holds the vehicle's response alone (:class:`SpanEnvelopes` or an
    iteration record of a run from rest): the crawl carries no self-weight.

    Returns the ``SpeedRun`` fields ``daf_displacement``, ``daf_moment`` (sagging),
    ``daf_negative_moment`` (hogging, ratio of magnitudes) and ``daf_torsion``, each
    (n_spans,), NaN where the crawl value is zero or of the other sign.
    """
    pairs = {
        "daf_displacement": (record.span_max_displacement, crawl.span_max_displacement),
        "daf_moment": (record.span_max_positive_moment, crawl.span_max_positive_moment),
        "daf_negative_moment": (-np.asarray(record.span_min_moment),
                                -np.asarray(crawl.span_min_moment)),
        "daf_torsion": (record.span_max_torsion, crawl.span_max_torsion),
    }
    out = {}
    with np.errstate(divide="ignore", invalid="ignore"):
        for name, (dyn, static) in pairs.items():
            dyn, static = np.asarray(dyn, dtype=float), np.asarray(static, dtype=float)
            out[name] = np.where(static > 0, dyn / static, np.nan)
    return out
