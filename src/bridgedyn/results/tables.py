"""The paper's Tables 3, 4 and 5, stored once as data, and ours beside them.

Source of every reference value: E. P. Schmidt and C. E. N. Mazzilli (2017),
"The influence of deck flexibility on the dynamic response of road bridges",
Revista IBRACON de Estruturas e Materiais (the Anhanguera complex, branch 900
bridge under a 3C truck). Table 3: natural frequencies of the bridge and the
vehicle. Table 4: eq. 10 deviation between iterations. Table 5: maximum
displacement [cm] and maximum positive bending moment [kN·m] of the four
curved spans, 1st (rigid deck) and 3rd iteration.

A :class:`ComparisonTable` is plain text cells; :meth:`ComparisonTable.to_rich`
and :meth:`ComparisonTable.to_text` render it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

PAPER_SOURCE = ("Schmidt & Mazzilli (2017), The influence of deck flexibility on the dynamic "
                "response of road bridges, Rev. IBRACON Estrut. Mater.")

#: Table 3, bridge: (mode, frequency [Hz], mode type as printed in the paper).
PAPER_BRIDGE_MODES: tuple[tuple[int, float, str], ...] = (
    (1, 0.47, "vertical bending"),
    (2, 0.59, "torsion with longitudinal displacement"),
    (3, 0.62, "lateral bending of the straight span"),
    (4, 0.69, "vertical bending"),
    (5, 0.89, "lateral bending with torsion"),
    (6, 0.92, "lateral bending with torsion"),
)

#: Table 3, vehicle (3C truck, 9 DOF): (mode, frequency [Hz], mode as printed in the paper).
PAPER_VEHICLE_MODES: tuple[tuple[int, float, str], ...] = (
    (1, 1.68, "bounce of the suspended mass"),
    (2, 2.15, "roll of the suspended mass"),
    (3, 2.23, "pitch of the suspended mass"),
    (4, 10.06, "roll of the non-suspended mass"),
    (5, 10.14, "pitch of the non-suspended mass"),
    (6, 10.40, "roll of the non-suspended mass"),
)

#: Table 4: speed [km/h] -> {(iteration a, iteration b): eq. 10 deviation of b against a [%]}.
PAPER_DEVIATIONS: dict[float, dict[tuple[int, int], float]] = {
    80.0: {(1, 2): -3.60, (2, 3): -0.10, (1, 3): -3.70},
    60.0: {(1, 2): 0.34, (2, 3): -0.20, (1, 3): 0.14},
    40.0: {(1, 2): 8.5, (2, 3): -0.03, (1, 3): 8.47},
}

#: Table 5: speed [km/h] -> iteration (1 or 3) -> per curved span
#: (maximum displacement [cm], maximum positive bending moment [kN·m]).
PAPER_SPAN_MAXIMA: dict[float, dict[int, tuple[tuple[float, float], ...]]] = {
    40.0: {1: ((1.01, 4429.65), (1.32, 4459.04), (1.36, 4574.83), (0.98, 4760.27)),
           3: ((1.02, 4609.40), (1.32, 4565.55), (1.36, 4781.33), (0.98, 4776.20))},
    60.0: {1: ((0.99, 4428.30), (1.30, 4361.08), (1.35, 4660.32), (0.96, 4693.66)),
           3: ((0.99, 4589.45), (1.30, 4478.83), (1.35, 4656.25), (0.96, 4694.49))},
    80.0: {1: ((1.01, 4720.57), (1.33, 4681.77), (1.34, 4758.53), (0.94, 4676.79)),
           3: ((1.01, 4691.20), (1.33, 4545.50), (1.34, 4673.27), (0.94, 4673.47))},
}

#: The paper's last iteration (Table 5 reports the 3rd).
PAPER_LAST_ITERATION = 3

_DASH = "—"
#: The cell of a value an iteration did not record (``analysis.recorded_iterations``).
NOT_RECORDED = "not recorded"


@dataclass(frozen=True)
class ComparisonTable:
    """A table of text cells with a title and a footnote."""

    title: str
    columns: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    note: str = ""
    #: Leading columns that name a row (repeated in every part of :meth:`fit`).
    keys: int = 1

    def to_rich(self):
        """A :class:`rich.table.Table` of the cells (the note is left to the caller).

        Cells never wrap: print the parts of :meth:`fit` for a narrow console.
        """
        from rich.table import Table
        from rich.text import Text

        # Text objects, not markup: "[cm]" in a header is a unit, not a style.
        table = Table(title=Text(self.title), title_justify="left")
        for i, col in enumerate(self.columns):
            table.add_column(Text(col), justify="left" if i == 0 else "right", no_wrap=True)
        for row in self.rows:
            table.add_row(*(Text(c) for c in row))
        return table

    def width(self) -> int:
        """Terminal columns :meth:`to_rich` takes (rich's box: 3 per column and 1)."""
        from rich.cells import cell_len

        return 1 + sum(3 + max(cell_len(r[i]) for r in (self.columns, *self.rows))
                       for i in range(len(self.columns)))

    def fit(self, width: int) -> list[ComparisonTable]:
        """This table split by columns into parts that each fit ``width`` terminal columns.

        Every part repeats the :attr:`keys` columns, so each row stays on one line;
        the note goes with the last part. A table that fits is returned alone.
        """
        if self.width() <= width or len(self.columns) <= self.keys + 1:
            return [self]
        k = self.keys
        parts: list[list[int]] = [[]]
        for i in range(k, len(self.columns)):
            trial = self._select([*range(k), *parts[-1], i])
            if parts[-1] and trial.width() > width:
                parts.append([])
            parts[-1].append(i)
        out = [self._select([*range(k), *cols], "" if j < len(parts) - 1 else self.note,
                            self.title if j == 0 else f"{self.title} (continued)")
               for j, cols in enumerate(parts)]
        return out

    def _select(self, cols, note: str = "", title: str | None = None) -> ComparisonTable:
        return ComparisonTable(self.title if title is None else title,
                               tuple(self.columns[i] for i in cols),
                               tuple(tuple(r[i] for i in cols) for r in self.rows), note,
                               self.keys)

    def to_html(self) -> str:
        """The table as an HTML ``<table>`` (escaped text; numbers right-aligned) with its note."""
        import re
        from html import escape

        number = re.compile(r"[-+]?[\d.,]+(e[-+]?\d+)?|—")

        def cell(c: str) -> str:
            return f'<td class="num">{escape(c)}</td>' if number.fullmatch(c) else \
                f"<td>{escape(c)}</td>"

        head = "".join(f"<th>{escape(c)}</th>" for c in self.columns)
        body = "".join("<tr>" + "".join(cell(c) for c in row) + "</tr>" for row in self.rows)
        note = f'<p class="note">{escape(self.note)}</p>' if self.note else ""
        return (f'<div class="scroll"><table><caption>{escape(self.title)}</caption>'
                f"<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table></div>{note}")

    def to_text(self) -> str:
        """The table as aligned plain text."""
        cells = [self.columns, *self.rows]
        widths = [max(len(r[i]) for r in cells) for i in range(len(self.columns))]
        lines = [self.title]
        for k, row in enumerate(cells):
            lines.append("  ".join(c.rjust(w) if i else c.ljust(w)
                                   for i, (c, w) in enumerate(zip(row, widths, strict=True))))
            if k == 0:
                lines.append("  ".join("-" * w for w in widths))
        if self.note:
            lines.append(self.note)
        return "\n".join(lines)


def _f(value: float | None, digits: int) -> str:
    if value is None or not np.isfinite(value):
        return _DASH
    return f"{value:.{digits}f}"


def _paper_speed(speed_kmh: float) -> float | None:
    for v in PAPER_DEVIATIONS:
        if abs(v - speed_kmh) < 1e-9:
            return v
    return None


def _paper_mode(modes, k: int) -> list[str]:
    return [_f(modes[k][1], 2), modes[k][2]] if k < len(modes) else [_DASH, _DASH]


def _modes_table(title: str, what: str, frequencies_hz: Sequence[float], kinds: Sequence[str],
                 paper: tuple[tuple[int, float, str], ...], reference: bool,
                 n: int) -> ComparisonTable:
    rows = []
    for k in range(n):
        f = frequencies_hz[k] if k < len(frequencies_hz) else None
        kind = kinds[k] if k < len(kinds) else ""
        row = [str(k + 1), _f(f, 2), kind]
        if reference:
            row += _paper_mode(paper, k)
        rows.append(tuple(row))
    cols = ["Mode", f"{what} [Hz]", f"{what} mode"]
    if reference:
        cols += ["Paper [Hz]", "Paper mode"]
    note = f"Paper: {PAPER_SOURCE}, Table 3." if reference else ""
    return ComparisonTable(title, tuple(cols), tuple(rows), note)


def table3(bridge_frequencies_hz: Sequence[float], bridge_types: Sequence[str],
           vehicle_frequencies_hz: Sequence[float], vehicle_labels: Sequence[str], *,
           reference: bool = True, n: int = 6) -> tuple[ComparisonTable, ComparisonTable]:
    """Table 3: natural frequencies [Hz] and mode types, ours and the paper's.

    Returns the bridge's and the vehicle's halves of the table.
    """
    return (_modes_table("Table 3: bridge natural frequencies", "Bridge", bridge_frequencies_hz,
                         bridge_types, PAPER_BRIDGE_MODES, reference, n),
            _modes_table("Table 3: vehicle natural frequencies", "Vehicle",
                         vehicle_frequencies_hz, vehicle_labels, PAPER_VEHICLE_MODES, reference, n))


def iteration_pairs(n_iterations: int) -> list[tuple[int, int]]:
    """Consecutive pairs (1, 2), (2, 3), ... and, with three or more iterations, (1, last)."""
    pairs = [(i, i + 1) for i in range(1, n_iterations)]
    if n_iterations >= 3:
        pairs.append((1, n_iterations))
    return pairs


def table4(runs, deviation_between, *, reference: bool = True) -> ComparisonTable:
    """Table 4: eq. 10 deviation [%] for each iteration pair and speed, ours and the paper's.

    Parameters
    ----------
    runs : sequence of SpeedRun
    deviation_between : callable
        ``deviation_between(run, a, b) -> float`` [%]: eq. 10 of iteration b
        against iteration a (1-based).
    reference : bool
        Add the paper's column.
    """
    rows = []
    for run in runs:
        n_it = len(run.iterations)
        paper = PAPER_DEVIATIONS.get(_paper_speed(run.speed_kmh), {}) if reference else {}
        pairs = iteration_pairs(n_it)
        if reference:
            pairs += [p for p in paper if p not in pairs]
        for a, b in pairs or [(1, 1)]:
            ours = deviation_between(run, a, b) if a != b and b <= n_it else None
            row = [f"{run.speed_kmh:g}", f"{a}-{b}" if a != b else "1 (only)", _f(ours, 2)]
            if reference:
                row.append(_f(paper.get((a, b)), 2))
            t_dev = (getattr(run.iterations[b - 1], "time_deviation_percent", None)
                     if b == a + 1 and b <= n_it else None)
            row.append(_f(t_dev, 2))
            rows.append(tuple(row))
    cols = ["Speed [km/h]", "Iterations", "Deviation [%]"]
    if reference:
        cols.append("Paper [%]")
    cols.append("Time-domain change [%]")
    note = ("Deviation of eq. 10: SRSS of |FFT(F_z)| of the later iteration over the earlier, "
            "minus 1 (signed: - when the forces shrank; a ratio of RMS values, blind to phase). "
            "Time-domain change: relative L2 change of the contact-force histories while the "
            "vehicle is on the deck (consecutive iterations).")
    if reference:
        note += f" Paper: {PAPER_SOURCE}, Table 4."
    return ComparisonTable("Table 4: deviation between iterations", tuple(cols), tuple(rows), note,
                           keys=2)


def table5(runs, *, reference: bool = True) -> ComparisonTable:
    """Table 5: per span the maximum displacement [cm] and positive moment [kN·m], 1st and last."""
    rows = []
    for run in runs:
        first, last = run.iterations[0], run.iterations[-1]
        paper = PAPER_SPAN_MAXIMA.get(_paper_speed(run.speed_kmh)) if reference else None
        for k in range(len(first.span_max_displacement)):
            row = [f"{run.speed_kmh:g}", str(k + 1)]
            for it, paper_it in ((first, 1), (last, PAPER_LAST_ITERATION)):
                u = 100.0 * float(it.span_max_displacement[k])
                m = float(it.span_max_positive_moment[k])
                ref = paper[paper_it][k] if paper is not None and k < len(paper[paper_it]) else None
                shown = _f(u, 2), _f(m, 0)
                if getattr(it, "outputs", "all") == "none":
                    shown = NOT_RECORDED, NOT_RECORDED
                row.append(shown[0])
                if reference:
                    row.append(_f(ref[0] if ref else None, 2))
                row.append(shown[1])
                if reference:
                    row.append(_f(ref[1] if ref else None, 0))
            rows.append(tuple(row))
    n_last = "last"
    cols = ["Speed [km/h]", "Span"]
    for label in ("1st", n_last):
        cols.append(f"u {label} [cm]")
        if reference:
            cols.append("paper")
        cols.append(f"M+ {label} [kN·m]")
        if reference:
            cols.append("paper")
    note = ("Maximum downward displacement and maximum positive (sagging) moment in each span; "
            "1st = rigid-deck iteration, last = converged iteration.")
    if reference:
        note += (f" Paper: {PAPER_SOURCE}, Table 5 (curved spans 1-4, "
                 f"iterations 1 and {PAPER_LAST_ITERATION}).")
    return ComparisonTable("Table 5: span maxima", tuple(cols), tuple(rows), note, keys=2)


def _yes(flag: bool) -> str:
    return "yes" if flag else "NO"


def table5_schemes(runs, accurate_runs) -> ComparisonTable:
    """Table 5's last iteration for the example's (the paper's) scheme and the accurate one,
    side by side with the paper's 3rd iteration: displacement [cm], sagging moment [kN·m]."""
    rows = []
    for run, acc in zip(runs, accurate_runs, strict=True):
        paper = PAPER_SPAN_MAXIMA.get(_paper_speed(run.speed_kmh))
        a, b = run.iterations[-1], acc.iterations[-1]
        for k in range(len(a.span_max_displacement)):
            ref = paper[PAPER_LAST_ITERATION][k] if paper and k < len(
                paper[PAPER_LAST_ITERATION]) else None
            rows.append((f"{run.speed_kmh:g}", str(k + 1),
                         _f(100.0 * float(a.span_max_displacement[k]), 2),
                         _f(100.0 * float(b.span_max_displacement[k]), 2),
                         _f(ref[0] if ref else None, 2),
                         _f(float(a.span_max_positive_moment[k]), 0),
                         _f(float(b.span_max_positive_moment[k]), 0),
                         _f(ref[1] if ref else None, 0),
                         f"{_yes(run.converged)} / {_yes(acc.converged)}"))
    cols = ("Speed [km/h]", "Span", "u paper scheme [cm]", "u accurate [cm]", "paper",
            "M+ paper scheme [kN·m]", "M+ accurate [kN·m]", "paper", "converged")
    note = ("Last iteration. Paper scheme: the load on the deck node under the CM, eq. 9 from "
            "the deck motion at the CM (the example's [analysis]); accurate: each tyre force "
            "and each wheel's deck motion by the shape functions (the package's defaults). "
            f"Paper: {PAPER_SOURCE}, Table 5, iteration {PAPER_LAST_ITERATION}.")
    return ComparisonTable("Table 5 by load scheme: span maxima, last iteration", cols,
                           tuple(rows), note)


def daf_table(runs, code_rows) -> ComparisonTable:
    """Dynamic amplification factors per speed and span beside the design codes' factors.

    ``code_rows`` are the rows of :func:`bridgedyn.codes.factor_table`.
    """
    from bridgedyn.codes import PRINTED_FACTORS, factors_exceeded

    codes = {c["span"]: c for c in code_rows}
    rows = []
    for run in runs:
        for k in range(len(run.daf_displacement)):
            c = codes.get(k + 1)
            row = [f"{run.speed_kmh:g}", str(k + 1)]
            for values in (run.daf_displacement, run.daf_moment, run.daf_negative_moment,
                           run.daf_torsion):
                v = None if values is None else float(values[k])
                row.append(_f(v, 3) + (" !" if v is not None and factors_exceeded(v, c)
                                       else ""))
            row += [_f(c[key], 3) if c else _DASH for key, _ in PRINTED_FACTORS]
            rows.append(tuple(row))
    cols = ("Speed [km/h]", "Span", "DAF u", "DAF M+", "DAF M-", "DAF T", "NBR 7188 CIV",
            "NBR 7187 φ", "AASHTO 1+IM")
    note = ("DAF = span maximum of the last iteration over the maximum of a quasi-static "
            "crawl of the same vehicle on the same path. Codes: "
            + ("; ".join(code_rows[0]["clauses"][:3]) if code_rows else "none")
            + "; EN 1991-2 includes the dynamic amplification in its load models. "
            "! = above a code factor of its row (summary.json: daf_above_code); "
            f"{_DASH} = no DAF: the crawl's value is not clearly non-zero (summary.json: "
            "daf_null_reasons).")
    return ComparisonTable("Dynamic amplification factors and code impact factors", cols,
                           tuple(rows), note, keys=2)
