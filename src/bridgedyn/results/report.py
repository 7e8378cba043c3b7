"""``report.html``: the whole story of a run in one self-contained page.

Built from what a run writes (``summary.json``, ``provenance.json``,
``scenario.toml``, ``figures/*.png``), so that :func:`write_report` rebuilds it
from a result folder (``bridgedyn report DIR``) and
:func:`bridgedyn.results.store.write_run` writes it beside the other files from
the same data. Sections, in order: trust warnings, scenario, bridge and vehicle
modes (Table 3), the iteration tables (Tables 4 and 5, with the paper's values
beside ours for the paper case), DAFs beside the codes' impact factors, the
iteration record, then, when the summary carries them, envelopes along the deck,
support reactions, ride comfort and fatigue; the figures (PNG embedded as base64)
and the provenance. No external resource: one file, readable offline on a laptop
or a phone (responsive CSS; wide tables scroll sideways).

A tiny inline script marks the page when loaded (``data-rendered`` on ``<html>``
and the load time in ms), for the headless-browser test.
"""

from __future__ import annotations

import base64
import json
import math
import tomllib
from dataclasses import dataclass, field
from html import escape
from pathlib import Path
from typing import Any

import numpy as np

from bridgedyn.results.tables import ComparisonTable

#: The built-in scenario whose tables are printed beside the paper's.
PAPER_CASE = "anhanguera-900"

#: Figure name (or its prefix before the speed) -> caption.
CAPTIONS = {
    "deck_plan": "Deck plan: axis, supports, joints and the vehicle path.",
    "bridge_modes": "Bridge mode shapes along the deck, torsional rotation on the right axis.",
    "roughness": "Road roughness under the wheel tracks (deck shaded).",
    "contact_forces": "Tyre contact forces, 1st (rigid-deck) iteration.",
    "applied_forces": "Forces applied to the deck, 1st and last iteration (paper Figs. 10-12).",
    "spectrum": "|FFT| of the vertical force F_z of every iteration (paper Figs. 13-15).",
    "displacement": "Vertical displacement at the recorded stations (paper Fig. 16).",
    "moment": "Vertical bending moment at the recorded stations (paper Fig. 17).",
    "deck_envelopes": "Envelopes along the deck: max / min over time at every deck node.",
    "axle_accelerations": "Spectrum of the wheel (axle) accelerations, bridge frequencies "
                          "marked.",
}

_CSS = """
:root{--fg:#1b1f24;--muted:#5a6470;--line:#d0d7de;--bg:#fff;--warn:#b42318;--ok:#1a7f37}
*{box-sizing:border-box}
body{margin:0;font:15px/1.5 system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;
color:var(--fg);background:var(--bg)}
main{max-width:72rem;margin:0 auto;padding:1rem}
h1{font-size:1.5rem;margin:.5rem 0}h2{font-size:1.2rem;margin:1.6rem 0 .5rem;
border-bottom:1px solid var(--line)}
nav a{margin-right:.8rem;white-space:nowrap}
.scroll{overflow-x:auto;margin:.5rem 0}
table{border-collapse:collapse;font-variant-numeric:tabular-nums;font-size:.9rem}
caption{text-align:left;font-weight:600;padding:.3rem 0}
th,td{border:1px solid var(--line);padding:.2rem .5rem;text-align:left;white-space:nowrap}
td.num{text-align:right}
th{background:#f6f8fa}
.note{color:var(--muted);font-size:.85rem;margin:.2rem 0 1rem}
.trust{border-left:6px solid var(--ok);padding:.5rem 1rem;background:#f0fff4}
.trust.bad{border-color:var(--warn);background:#fff5f5}
.trust.bad strong{color:var(--warn)}
dl.kv{display:grid;grid-template-columns:max-content 1fr;gap:.2rem 1rem}
dl.kv dt{color:var(--muted)}dl.kv dd{margin:0}
figure{margin:1rem 0}figure img{max-width:100%;height:auto;border:1px solid var(--line)}
figcaption{color:var(--muted);font-size:.85rem}
pre{overflow-x:auto;background:#f6f8fa;padding:.5rem;font-size:.8rem}
@media (max-width:40rem){body{font-size:14px}main{padding:.5rem}}
"""

#: Marks the page as rendered, with the time to the load event [ms].
_SCRIPT = ("window.addEventListener('load',function(){var d=document.documentElement;"
           "d.setAttribute('data-load-ms',String(Math.round(performance.now())));"
           "d.setAttribute('data-rendered','yes');});")


@dataclass(frozen=True)
class ReportInputs:
    """What a report is made of: the run's files, read or in memory.

    Attributes
    ----------
    summary : dict
        ``summary.json``.
    provenance : dict
        ``provenance.json``.
    scenario_toml : str
        ``scenario.toml``.
    figures : dict of str to bytes
        Figure name -> PNG bytes, in drawing order (empty without figures).
    """

    summary: dict[str, Any]
    provenance: dict[str, Any]
    scenario_toml: str
    figures: dict[str, bytes] = field(default_factory=dict)


def read_folder(folder: str | Path) -> ReportInputs:
    """The report's inputs from a result folder (figures in the order :data:`CAPTIONS` lists)."""
    from bridgedyn.results.store import (
        FIGURES_DIR,
        PROVENANCE_FILE,
        SCENARIO_FILE,
        SUMMARY_FILE,
    )

    out = Path(folder)
    summary = json.loads((out / SUMMARY_FILE).read_text(encoding="utf-8"))
    prov_path = out / PROVENANCE_FILE
    prov = json.loads(prov_path.read_text(encoding="utf-8")) if prov_path.is_file() else {}
    sc_path = out / SCENARIO_FILE
    toml = sc_path.read_text(encoding="utf-8") if sc_path.is_file() else ""
    order = list(CAPTIONS)

    def key(p: Path):  # as draw_all: the run's figures, then each speed's (ascending)
        prefix = _prefix(p.stem)
        speed = -1.0 if prefix == p.stem else _speed_of(p.stem)
        return (speed, order.index(prefix) if prefix in order else len(order), p.stem)

    pngs = sorted((out / FIGURES_DIR).glob("*.png"), key=key)
    return ReportInputs(summary, prov, toml, {p.stem: p.read_bytes() for p in pngs})


def write_report(folder: str | Path) -> Path:
    """(Re)build ``report.html`` in a result folder from its files; return its path."""
    from bridgedyn.atomic import write_text
    from bridgedyn.results.store import REPORT_FILE

    return write_text(Path(folder) / REPORT_FILE, render(read_folder(folder)))


def _prefix(name: str) -> str:
    """The figure's kind: its name without the ``_<v>kmh`` speed tag."""
    head, _, tail = name.rpartition("_")
    return head if head and tail.endswith("kmh") else name


def _speed_of(name: str) -> float:
    """The speed [km/h] of a figure name ``<kind>_<v>kmh`` (``62p5kmh`` is 62.5)."""
    tag = name.rpartition("_")[2].removesuffix("kmh").replace("p", ".")
    try:
        return float(tag)
    except ValueError:
        return math.inf


# -- the summary as the objects the table functions read ------------------------------

@dataclass(frozen=True)
class _Iteration:
    index: int
    deviation_percent: float | None
    span_max_displacement: np.ndarray
    span_max_positive_moment: np.ndarray
    time_deviation_percent: float | None = None
    outputs: str = "all"


@dataclass(frozen=True)
class _Run:
    speed_kmh: float
    iterations: tuple[_Iteration, ...]
    first_to_last: float | None
    daf_displacement: np.ndarray
    daf_moment: np.ndarray
    daf_negative_moment: np.ndarray
    daf_torsion: np.ndarray


def _arr(values) -> np.ndarray:
    return np.array([np.nan if v is None else float(v) for v in values], dtype=float)


def _runs(summary: dict[str, Any]) -> list[_Run]:
    out = []
    for r in summary["runs"]:
        its = tuple(_Iteration(int(it["index"]), it["deviation_percent"],
                               _arr(s["max_displacement_m"] for s in it["spans"]),
                               _arr(s["max_positive_moment_kNm"] for s in it["spans"]),
                               it.get("time_deviation_percent"), it.get("outputs", "all"))
                    for it in r["iterations"])
        spans = r["spans"]
        out.append(_Run(float(r["speed_kmh"]), its, r.get("deviation_first_to_last_percent"),
                        *(_arr(s.get(k) for s in spans) for k in
                          ("daf_displacement", "daf_moment", "daf_negative_moment",
                           "daf_torsion"))))
    return out


def _deviation_between(run: _Run, a: int, b: int) -> float:
    """Eq. 10 of b against a from the summary: recorded steps; eq. 10 ratios multiply."""
    its = run.iterations
    if b == a + 1 and its[b - 1].deviation_percent is not None:
        return float(its[b - 1].deviation_percent)
    if a == 1 and b == len(its) and run.first_to_last is not None:
        return float(run.first_to_last)
    ratio = 1.0
    for it in its[a:b]:
        ratio *= 1.0 + float(it.deviation_percent) / 100.0
    return 100.0 * (ratio - 1.0)


def _tables(summary: dict[str, Any]) -> list[ComparisonTable]:
    from bridgedyn.results import tables

    reference = summary["scenario"]["name"] == PAPER_CASE
    runs = _runs(summary)
    bm, vm = summary["bridge_modes"], summary["vehicle_modes"]
    out = list(tables.table3([m["frequency_hz"] for m in bm], [m["type"] for m in bm],
                             [m["frequency_hz"] for m in vm], [m["label"] for m in vm],
                             reference=reference))
    if any(len(r.iterations) > 1 for r in runs) or reference:
        out.append(tables.table4(runs, _deviation_between, reference=reference))
    out.append(tables.table5(runs, reference=reference))
    out.append(tables.daf_table(runs, summary["code_factors"]))
    return out


# -- HTML pieces ------------------------------------------------------------------------

def _fmt(value) -> str:
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return "—" if not math.isfinite(value) else f"{value:.4g}"
    if isinstance(value, list | tuple):
        return ", ".join(_fmt(v) for v in value)
    return str(value)


def dict_table(title: str, rows: list[dict[str, Any]], note: str = "") -> ComparisonTable:
    """A table of a list of flat dicts (columns: the keys in first-seen order)."""
    cols: list[str] = []
    for r in rows:
        cols += [k for k in r if k not in cols and not isinstance(r[k], dict)]
    return ComparisonTable(title, tuple(cols),
                           tuple(tuple(_fmt(r.get(c)) for c in cols) for r in rows), note)


def _kv(pairs) -> str:
    return ('<dl class="kv">' + "".join(f"<dt>{escape(str(k))}</dt><dd>{escape(_fmt(v))}</dd>"
                                        for k, v in pairs) + "</dl>")


def _section(ident: str, title: str, body: str) -> str:
    return f'<section id="{ident}"><h2>{escape(title)}</h2>{body}</section>'


def _trust(summary: dict[str, Any]) -> str:
    runs = summary["runs"]
    unconverged = [f"{r['speed_kmh']:g}" for r in runs if not r["converged"]]
    if summary["trusted"]:
        body = ('<div class="trust"><strong>Trusted:</strong> every speed converged and '
                "nothing warns against the numbers.</div>")
    else:
        items = "".join(f"<li>{escape(w)}</li>" for w in summary["warnings"])
        if unconverged:
            items = f"<li>not converged at {', '.join(unconverged)} km/h</li>" + items
        body = ('<div class="trust bad"><strong>WARNING: these results cannot be trusted as '
                f"they stand.</strong><ul>{items}</ul></div>")
    return _section("trust", "Trust", body)


def _scenario(summary: dict[str, Any], toml_text: str) -> str:
    try:
        sc = tomllib.loads(toml_text) if toml_text else {}
    except tomllib.TOMLDecodeError:
        sc = {}
    veh, road, an = sc.get("vehicle", {}), sc.get("road", {}), sc.get("analysis", {})
    spans = [c["length_m"] for c in summary["code_factors"]]
    rough = summary.get("road") or {}
    pairs = [
        ("scenario", summary["scenario"]["name"]),
        ("description", sc.get("description", "")),
        ("seed", summary["scenario"]["seed"]),
        ("bridge", f"{len(spans)} spans, {sum(spans):.1f} m: "
                   + " + ".join(f"{s:g}" for s in spans) + " m" if spans else "—"),
        ("vehicle", veh.get("preset", "custom")),
        ("road", rough.get("label") or road.get("psd", "—")),
        ("speeds [km/h]", [r["speed_kmh"] for r in summary["runs"]]),
        ("method", an.get("method", "iterative")),
        ("integrator", an.get("integrator", "newmark")),
        ("bridge integration", "; ".join(dict.fromkeys(
            r["bridge_integration"].removeprefix("bridge integration: ")
            for r in summary["runs"] if r.get("bridge_integration"))) or "—"),
        ("acceleration [m/s²]", _acceleration(an.get("acceleration_m_s2", 0.0))),
        ("lane offset [m]", an.get("lane_offset", 3.15)),
        ("recorded iterations", an.get("recorded_iterations", "first and last")),
        ("recorded outputs", an.get("outputs", "all")),
        ("bridgedyn", summary["bridgedyn_version"]),
    ]
    return _section("scenario", "Scenario", _kv(pairs))


def _acceleration(a: float) -> str:
    """The variable-speed line: none, or braking / accelerating from the deck entry."""
    if not a:
        return "0 (constant speed)"
    return f"{a:g} ({'braking' if a < 0 else 'accelerating'} from the deck entry)"


#: The iteration table's words for ``IterationRecord.outputs``.
_OUTPUTS = {"all": "recorded", "spans": "recorded (span outputs)",
            "none": "not recorded (eq. 9 read-outs only)"}


def _iteration_record(summary: dict[str, Any]) -> str:
    rows = []
    for r in summary["runs"]:
        for it in r["iterations"]:
            rows.append({"speed [km/h]": r["speed_kmh"], "iteration": it["index"],
                         "deviation [%]": it["deviation_percent"],
                         "F_z spectrum peak [Hz]": it["spectrum_peak_hz"],
                         "bridge outputs": _OUTPUTS.get(it.get("outputs", "all"), "?"),
                         "warnings": "; ".join(it["warnings"]) or "—"})
    converged = "; ".join(f"{r['speed_kmh']:g} km/h {'yes' if r['converged'] else 'NO'} in "
                          f"{r['n_iterations']}" for r in summary["runs"])
    note = ("Deviation of eq. 10 against the previous iteration; iteration 1 is the rigid "
            "deck. Bridge outputs: what the iteration's bridge transient recorded "
            "(analysis.recorded_iterations, analysis.outputs); an iteration not recorded "
            "ran it for the eq. 9 read-outs only. Converged: " + converged)
    return _section("iterations", "Iteration record",
                    dict_table("Iterations", rows, note).to_html())


def _optional_sections(summary: dict[str, Any]) -> list[str]:
    """Envelopes, reactions, comfort and fatigue: present when the summary carries them."""
    from bridgedyn.results.comfort import comfort_label

    out = []
    env_keys = ("max_acceleration_m_s2", "max_shear_kN")
    env = [{"speed [km/h]": r["speed_kmh"], "span": s["span"],
            **{k: s.get(k) for k in env_keys if k in s}}
           for r in summary["runs"] for s in r["spans"]
           if any(s.get(k) is not None for k in env_keys)]
    if env:
        out.append(_section("envelopes", "Envelopes along the deck",
                            dict_table("Span envelopes", env).to_html()))
    sup = [{"speed [km/h]": r["speed_kmh"], **s} for r in summary["runs"]
           for s in r.get("supports", ())]
    if sup:
        out.append(_section("reactions", "Support reactions",
                            dict_table("Reactions per support [kN]", sup).to_html()))
    spans_only = [r["speed_kmh"] for r in summary["runs"]
                  if (r.get("iterations") or [{}])[-1].get("outputs") == "spans"]
    if spans_only and not (env or sup):
        out.append(_section("envelopes", "Envelopes along the deck and support reactions", (
            "<p>Not recorded at " + ", ".join(f"{v:g}" for v in spans_only) + " km/h: "
            "<code>analysis.outputs = 'spans'</code> keeps the span maxima and the station "
            "histories only (set <code>'all'</code> for the envelopes of every deck node, the "
            "accelerations, the support, bearing and pier forces).</p>")))
    comfort = []
    for r in summary["runs"]:
        aw = (r.get("vehicle") or {}).get("weighted_rms_acceleration_m_s2")
        if aw is not None:
            comfort.append({"speed [km/h]": r["speed_kmh"], "a_w [m/s²]": aw,
                            "ISO 2631-1 Annex C": comfort_label(float(aw))})
    if comfort:
        out.append(_section("comfort", "Ride comfort (ISO 2631-1)", dict_table(
            "Frequency-weighted RMS acceleration of the body (Wk)", comfort,
            "Comfort reactions of ISO 2631-1:1997 Annex C.2.3 (public transport).").to_html()))
    fat = [{"speed [km/h]": r["speed_kmh"], **f} for r in summary["runs"]
           for f in r.get("fatigue", ())]
    if fat:
        out.append(_section("fatigue", "Fatigue", dict_table(
            "Equivalent moment ranges and the dynamic factor for fatigue", fat,
            "Factor = equivalent range of the crossing over that of the crawl; EN 1991-2 "
            "Δφ_fat = 1.30 (1 − D/26) within 6 m of an expansion joint (4.6.1(6), "
            "Fig. 4.7).").to_html()))
    return out


def _figures(figs: dict[str, bytes]) -> str:
    if not figs:
        return _section("figures", "Figures", "<p>No figures were drawn for this run.</p>")
    items = []
    for name, png in figs.items():
        caption = CAPTIONS.get(_prefix(name), name)
        if _prefix(name) != name:
            caption += f" {_speed_of(name):g} km/h."
        data = base64.b64encode(png).decode("ascii")
        items.append(f'<figure id="fig-{escape(name)}"><img alt="{escape(name)}" '
                     f'src="data:image/png;base64,{data}" loading="lazy">'
                     f"<figcaption>{escape(caption)}</figcaption></figure>")
    return _section("figures", "Figures", "".join(items))


def _provenance(prov: dict[str, Any], toml_text: str) -> str:
    pairs = [(k, " ".join(v) if k == "command" else v) for k, v in prov.items()]
    toml = (f"<details><summary>scenario.toml</summary><pre>{escape(toml_text)}</pre></details>"
            if toml_text else "")
    return _section("provenance", "Provenance", _kv(pairs) + toml)


def render(inputs: ReportInputs) -> str:
    """The HTML text of the report (see the module docstring for its sections)."""
    s = inputs.summary
    tables = _tables(s)
    modes = "".join(t.to_html() for t in tables[:2])
    iteration_tables = "".join(t.to_html() for t in tables[2:-1])
    sections = [
        _trust(s),
        _scenario(s, inputs.scenario_toml),
        _section("modes", "Bridge and vehicle modes", modes),
        _section("tables", "Iterations and span maxima", iteration_tables),
        _section("daf", "Dynamic amplification beside the codes", tables[-1].to_html()),
        _iteration_record(s),
        *_optional_sections(s),
        _figures(inputs.figures),
        _provenance(inputs.provenance, inputs.scenario_toml),
    ]
    labels = {"daf": "DAF"}          # every section present, by its id (optional ones too)
    ids = [sec.split('"', 2)[1] for sec in sections if sec.startswith('<section id="')]
    nav = " ".join(f'<a href="#{i}">{labels.get(i, i)}</a>' for i in ids)
    name = escape(s["scenario"]["name"])
    return ("<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            '<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>bridgedyn report: {name}</title><style>{_CSS}</style></head><body><main>"
            f"<header><h1>bridgedyn report: {name}</h1><nav>{nav}</nav></header>"
            + "".join(sections)
            + f"</main><script>{_SCRIPT}</script></body></html>\n")
