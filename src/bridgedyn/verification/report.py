"""The verification report: every case's reference, our value, the error and a figure.

:func:`verify` runs the cases of :mod:`bridgedyn.verification.cases` and
writes ``verification-report.md`` with one PNG per case in ``figures/``, all
at once (:class:`bridgedyn.results.store.AtomicFiles`: an interrupted run
leaves no half-written file). matplotlib is imported only to draw.
"""

from __future__ import annotations

import platform
import time
from collections.abc import Callable
from pathlib import Path

from bridgedyn.verification.cases import CaseResult, run_cases

REPORT_FILE = "verification-report.md"
FIGURES_DIR = "figures"


def case_figure(case: CaseResult):
    """The figure of a case: its series, reference first (a matplotlib Figure, no pyplot)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.5, 4.2), layout="constrained")
    ax = fig.subplots()
    for s in case.series:
        ax.plot(s.x, s.y, s.style, label=s.label, ms=5)
    if case.key == "iterative":
        ax.set_yscale("log")
    ax.set_xlabel(case.xlabel)
    ax.set_ylabel(case.ylabel)
    ax.set_title(case.title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def _num(x: float) -> str:
    return f"{x:.6g}"


def markdown(cases: tuple[CaseResult, ...], *, fast: bool, seconds: float) -> str:
    """The report text (Markdown)."""
    from bridgedyn import __version__

    n_pass = sum(c.passed for c in cases)
    lines = [
        "# bridgedyn verification report",
        "",
        f"bridgedyn {__version__}, Python {platform.python_version()}, "
        f"{'fast (test) resolution' if fast else 'full resolution'}; {len(cases)} cases, "
        f"{n_pass} passed, {seconds:.1f} s. Regenerate with `bridgedyn verify`.",
        "",
        "| case | quantity | reference | bridgedyn | error | tolerance | |",
        "|---|---|---:|---:|---:|---:|---|",
    ]
    for c in cases:
        for k in c.checks:
            unit = f" {k.unit}" if k.unit else ""
            lines.append(f"| [{c.key}](#{c.key}) | {k.quantity} | {_num(k.reference)}{unit} | "
                         f"{_num(k.value)}{unit} | {k.error:.2e} | {k.tolerance:.1e} | "
                         f"{'pass' if k.passed else '**FAIL**'} |")
    for c in cases:
        lines += ["", f"## {c.key}", "", f"**{c.title}** — {'pass' if c.passed else '**FAIL**'} "
                  f"({c.seconds:.1f} s)", "", f"- Reference: {c.reference}",
                  f"- Tolerance: {c.tolerance_reason}"]
        if c.notes:
            lines.append(f"- Notes: {c.notes}")
        lines += ["", f"![{c.key}]({FIGURES_DIR}/{c.key}.png)"]
    return "\n".join(lines) + "\n"


def write_report(cases: tuple[CaseResult, ...], out_dir: str | Path, *, fast: bool = False,
                 seconds: float = 0.0, figures: bool = True) -> tuple[Path, ...]:
    """Write the report and its figures into ``out_dir``, all or nothing; return the paths."""
    from bridgedyn.results.store import AtomicFiles

    with AtomicFiles(out_dir) as files:
        files.write_text(REPORT_FILE, markdown(cases, fast=fast, seconds=seconds))
        if figures:
            for c in cases:
                fig = case_figure(c)
                files.write_with(Path(FIGURES_DIR) / f"{c.key}.png",
                                 lambda p, fig=fig: fig.savefig(p, format="png", dpi=100))
        written = files.targets
    return written


def verify(out_dir: str | Path, *, fast: bool = False, keys=None, figures: bool = True,
           progress: Callable[[str], None] | None = None
           ) -> tuple[tuple[CaseResult, ...], tuple[Path, ...]]:
    """Run the verification cases and write the report.

    Parameters
    ----------
    out_dir : str or Path
        Folder of ``verification-report.md`` and ``figures/``.
    fast : bool
        The coarse (test-suite) resolution instead of the full one.
    keys : sequence of str, optional
        Cases to run (default all, :data:`bridgedyn.verification.cases.CASES`).
    figures : bool
        Draw the PNGs.
    progress : callable(str), optional
        Called with each case's key before it runs.

    Returns
    -------
    (cases, paths)
    """
    t0 = time.perf_counter()
    cases = run_cases(keys, fast=fast, progress=progress)
    paths = write_report(cases, out_dir, fast=fast, seconds=time.perf_counter() - t0,
                         figures=figures)
    return cases, paths
