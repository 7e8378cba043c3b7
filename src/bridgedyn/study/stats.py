"""Statistics of a study: per-span distributions, DAF against speed, and sensitivities.

All functions take the consolidated dataset of :func:`bridgedyn.study.store.consolidate`
and use only the runs whose ``status`` is ``"ok"`` (converged); the others are
counted but not mixed in, since their numbers cannot be trusted. Units are
those of the dataset: displacements [m], moments [kN·m], DAFs dimensionless,
speeds [km/h].

The characteristic value is the 95 % fractile of the sample, estimated by
linear interpolation between order statistics (NumPy's default, Hyndman & Fan
type 7); with n runs it is reliable only for n well above 20.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np
import xarray as xr

#: The responses of a run, per span, with their units.
RESPONSES: dict[str, str] = {
    "daf_displacement": "1",
    "daf_moment": "1",
    "span_max_displacement": "m",
    "span_max_positive_moment": "kN*m",
}
#: Percentiles reported besides mean and standard deviation [%].
PERCENTILES: tuple[float, ...] = (5.0, 50.0, 95.0)
#: Fractile of the characteristic value.
CHARACTERISTIC_FRACTILE = 0.95


def trusted(ds: xr.Dataset) -> xr.Dataset:
    """The runs of ``ds`` that converged without a trust warning and did not fail."""
    return ds.isel(run=np.flatnonzero(np.asarray(ds["status"].values, dtype=str) == "ok"))


@dataclass(frozen=True)
class SpanStatistics:
    """Distribution of one response over the trusted runs, for one span."""

    response: str
    span: int
    n: int
    mean: float
    std: float
    percentiles: dict[float, float]
    characteristic: float


def _describe(x: np.ndarray) -> tuple[int, float, float, dict[float, float], float]:
    x = x[np.isfinite(x)]
    if x.size == 0:
        nan = float("nan")
        return 0, nan, nan, dict.fromkeys(PERCENTILES, nan), nan
    std = float(np.std(x, ddof=1)) if x.size > 1 else float("nan")
    pct = {p: float(np.percentile(x, p)) for p in PERCENTILES}
    return x.size, float(np.mean(x)), std, pct, float(np.quantile(x, CHARACTERISTIC_FRACTILE))


def span_statistics(ds: xr.Dataset) -> list[SpanStatistics]:
    """Mean, std (sample, ddof = 1), percentiles and 95 % fractile per response and span."""
    ok = trusted(ds)
    out = []
    for resp in RESPONSES:
        for j, span in enumerate(ds["span"].values):
            n, mean, std, pct, char = _describe(np.asarray(ok[resp].values)[:, j])
            out.append(SpanStatistics(resp, int(span), n, mean, std, pct, char))
    return out


def daf_against_speed(ds: xr.Dataset, response: str = "daf_moment") -> xr.Dataset:
    """Statistics of a response at each speed.

    Returns
    -------
    xarray.Dataset
        Dimensions ``speed_kmh`` (sorted) and ``span``; variables ``mean``,
        ``std``, ``p05``, ``p50``, ``p95`` and ``n`` (trusted runs per speed).
    """
    ok = trusted(ds)
    speeds = np.unique(np.asarray(ds["speed_kmh"].values, float))
    spans = ds["span"].values
    names = ("mean", "std", "p05", "p50", "p95", "n")
    table = {k: np.full((speeds.size, spans.size), np.nan) for k in names}
    run_speed = np.asarray(ok["speed_kmh"].values, float)
    values = np.asarray(ok[response].values, float)
    for i, v in enumerate(speeds):
        rows = values[run_speed == v]
        for j in range(spans.size):
            n, mean, std, pct, _ = _describe(rows[:, j])
            for k, val in zip(names, (mean, std, pct[5.0], pct[50.0], pct[95.0], n),
                              strict=True):
                table[k][i, j] = val
    return xr.Dataset({k: (("speed_kmh", "span"), v) for k, v in table.items()},
                      coords={"speed_kmh": speeds, "span": spans},
                      attrs={"response": response, "units": RESPONSES[response]})


def _ranks_of(values: np.ndarray) -> np.ndarray:
    """Numbers for a parameter: as is when numeric, else the sorted category's rank."""
    if values.dtype.kind in "fiu":
        return values.astype(float)
    # Categories such as ISO road classes A-H are ordered by name.
    cats = sorted(set(values.tolist()))
    return np.array([cats.index(v) for v in values.tolist()], dtype=float)


def sensitivity(ds: xr.Dataset, response: str = "daf_moment") -> dict[str, np.ndarray]:
    """Spearman rank correlation of a response with each varied parameter, per span.

    Returns
    -------
    dict
        Parameter key (``analysis.speeds_kmh`` for the speed) -> (n_spans,)
        correlation in [-1, 1]; NaN where the parameter or the response does
        not vary over the trusted runs.
    """
    from scipy.stats import spearmanr

    ok = trusted(ds)
    keys = json.loads(ds.attrs.get("varied", "[]"))
    values = np.asarray(ok[response].values, float)
    out = {}
    for key in keys:
        coord = "speed_kmh" if key == "analysis.speeds_kmh" else key
        if coord not in ok.coords:
            continue
        x = _ranks_of(np.asarray(ok[coord].values))
        rho = np.full(values.shape[1], np.nan)
        for j in range(values.shape[1]):
            y = values[:, j]
            good = np.isfinite(x) & np.isfinite(y)
            # spearmanr warns on constant input; a constant has no correlation to report.
            if good.sum() > 2 and np.ptp(x[good]) > 0 and np.ptp(y[good]) > 0:
                rho[j] = float(spearmanr(x[good], y[good]).statistic)
        out[key] = rho
    return out


def status_counts(ds: xr.Dataset) -> dict[str, int]:
    """Runs stored per status ("ok", "warned", "not-converged", "failed") and planned."""
    status = np.asarray(ds["status"].values, dtype=str).tolist()
    counts = {s: status.count(s) for s in ("ok", "warned", "not-converged", "failed")}
    counts["planned"] = int(ds.attrs.get("n_planned", len(status)))
    counts["missing"] = counts["planned"] - len(status)
    return counts
