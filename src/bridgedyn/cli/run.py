"""``bridgedyn run``: the paper's iterative vehicle-bridge analysis of a scenario, end to end."""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Annotated

import typer

from bridgedyn.cli.app import app
from bridgedyn.errors import InputError

#: The built-in scenario run when no scenario is given: the paper's case study.
PAPER_CASE = "anhanguera-900"


def accurate_scheme(scenario):
    """The scenario with the accurate load scheme: each tyre force at its wheel and eq. 9
    under each wheel (the package's defaults), everything else as given."""
    a = scenario.analysis.model_copy(update={"load_mode": "wheels",
                                             "irregularity_from": "wheels"})
    return scenario.model_copy(update={"analysis": a})


def parse_speeds(text: str) -> list[float]:
    """Speeds [km/h] from ``"40,60,80"``; each must be a finite number > 0."""
    allowed = "comma-separated speeds in km/h, each a number > 0, e.g. --speeds 40,60,80"
    items = [s.strip() for s in text.split(",")]
    if not text.strip() or any(not s for s in items):
        raise InputError("--speeds", text, allowed)
    speeds = []
    for s in items:
        try:
            v = float(s)
        except ValueError:
            raise InputError("--speeds", s, allowed) from None
        if not (math.isfinite(v) and v > 0.0):
            raise InputError("--speeds", s, allowed)
        speeds.append(v)
    return speeds


class _ProgressBar:
    """A rich progress bar with one task per speed, advanced per iteration."""

    def __init__(self, console, speeds_kmh, max_iterations: int) -> None:
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        self.max_iterations = max_iterations
        self.progress = Progress(TextColumn("{task.description}"), BarColumn(),
                                 TextColumn("{task.fields[status]}"), TimeElapsedColumn(),
                                 console=console, transient=False)
        self.tasks = {v: self.progress.add_task(f"{v:g} km/h", total=max_iterations,
                                                status="waiting", start=False)
                      for v in speeds_kmh}

    def __enter__(self):
        self.progress.__enter__()
        return self

    def __exit__(self, *exc) -> None:
        self.progress.__exit__(*exc)

    def __call__(self, event) -> None:
        task = self.tasks.get(event.speed_kmh)
        if task is None:
            return
        self.progress.start_task(task)
        if event.stage == "done":
            status = "converged" if event.converged else "NOT converged"
            self.progress.update(task, completed=self.max_iterations, status=status)
            return
        d = event.deviation_percent
        dev = "" if d is None else f", deviation {d:+.2f} %"
        self.progress.update(task, completed=min(event.iteration, self.max_iterations),
                             status=f"iteration {event.iteration}{dev}")


@app.command("run")
def run(
    scenario: Annotated[str | None, typer.Argument(
        help=f"Scenario TOML file or built-in example name; default: the paper's case "
             f"study ({PAPER_CASE}).")] = None,
    out: Annotated[str, typer.Option(
        "--out", "-o", help="Output folder for results.nc, summary.json, figures/ and the "
                            "scenario copy.")] = "bridgedyn-out",
    speeds: Annotated[str | None, typer.Option(
        "--speeds", help="Comma-separated speeds in km/h (e.g. 40,60,80); overrides "
                         "analysis.speeds_kmh.")] = None,
    no_figures: Annotated[bool, typer.Option(
        "--no-figures", help="Skip the PNG figures.")] = False,
    quiet: Annotated[bool, typer.Option(
        "--quiet", "-q", help="No progress bar and no tables; only errors and warnings.")] = False,
    force: Annotated[bool, typer.Option(
        "--force", help="Replace the results of an earlier run in the output folder.")] = False,
    threads: Annotated[str | None, typer.Option(
        "--threads", help="Threads of the run's compiled kernels and of the modal transient's "
                          "dense products (1 to numba's thread count; more only on a machine "
                          "otherwise idle); default: BRIDGEDYN_THREADS, else 1.")] = None,
) -> None:
    """Run the iterative vehicle-bridge analysis of a scenario and write its results.

    With no SCENARIO, runs the paper's case study (Anhanguera bridge, 3C truck,
    40, 60 and 80 km/h) in the paper's load scheme and in the accurate one, and prints
    Tables 3, 4 and 5 beside the paper's values and Table 5 for both schemes.
    Exit status: 0 trusted result, 1 a speed did not converge or a result
    carries a trust warning, 2 bad input.
    """
    from bridgedyn.cli.guard import output_folder, preflight
    from bridgedyn.inputs.scenario import load_scenario
    from bridgedyn.results import store
    from bridgedyn.threads import check_threads, run_threads

    new_speeds = None if speeds is None else parse_speeds(speeds)
    n_threads = run_threads() if threads is None else check_threads("--threads", threads)
    source = PAPER_CASE if scenario is None else scenario
    sc = load_scenario(source)
    if new_speeds is not None:
        sc = sc.with_speeds(new_speeds)
    if sc.bridge is None:
        raise InputError("bridge", None, "a run needs a [bridge] table (the bridge to cross)")
    results = (store.RESULTS_FILE, store.SUMMARY_FILE, store.PROVENANCE_FILE)
    with output_folder(out, force=force, results=results) as folder:
        preflight(sc)
        _run_and_write(sc, scenario, folder, speeds, no_figures, quiet, source == PAPER_CASE,
                       n_threads)


def _run_and_write(sc, scenario, out: Path, speeds, no_figures: bool, quiet: bool,
                   reference: bool, threads: int) -> None:
    from rich.console import Console
    from rich.markup import escape
    from rich.text import Text

    from bridgedyn.results import store
    from bridgedyn.results.summary import all_warnings, is_trusted
    from bridgedyn.run import run_scenario

    # The terminal's own width (80 when not a terminal): tables are split to fit it.
    console = Console(file=sys.stdout)
    err = Console(file=sys.stderr)

    schemes = [sc, accurate_scheme(sc)] if reference else [sc]
    results = []
    for scheme in schemes:
        if quiet:
            results.append(run_scenario(scheme, threads=threads))
        else:
            bar = _ProgressBar(err, scheme.analysis.speeds_kmh, scheme.analysis.max_iterations)
            with bar:
                results.append(run_scenario(scheme, progress=bar, threads=threads))
    result = results[0]
    if reference:
        import dataclasses

        result = dataclasses.replace(result, accurate_scheme=results[1])
    command = ["bridgedyn", "run", *([] if scenario is None else [scenario]), "--out", str(out),
               *([] if speeds is None else ["--speeds", speeds]),
               *(["--no-figures"] if no_figures else []), *(["--quiet"] if quiet else [])]
    store.write_run(result, out, figures=not no_figures, command=command)

    if not quiet:
        for table in _tables(result, reference):
            for part in table.fit(console.width):
                console.print(part.to_rich())
            if table.note:
                console.print(Text(table.note, style="dim"))
            console.print()
        for r in result.runs:
            note = getattr(r, "dt_note", "")
            console.print(Text(f"{r.speed_kmh:g} km/h: " + (note or f"dt = {r.dt:.3g} s")))
        for line in integration_lines(result) + recording_lines(result):
            console.print(Text(line))
        a = sc.analysis.acceleration_m_s2
        if a != 0.0:
            what = "braking" if a < 0.0 else "accelerating"
            console.print(Text(f"variable speed: {what} at {a:g} m/s² from the deck entry, "
                               "each speed above being the speed at the entry "
                               "(analysis.acceleration_m_s2)"))
        console.print()
        from bridgedyn.coupling.damping_report import damping_lines
        from bridgedyn.results.summary import damping

        report = damping(result)
        if report is not None:
            for line in damping_lines(report):
                console.print(Text(line))
            console.print()
        console.print(Text(f"results written to {out}/ ({store.RESULTS_FILE}, "
                           f"{store.SUMMARY_FILE}, {store.SCENARIO_FILE}, {store.PROVENANCE_FILE}, "
                           f"{store.REPORT_FILE}{'' if no_figures else ', figures/'})"))
    if not is_trusted(result) or (result.accurate_scheme is not None
                                  and not is_trusted(result.accurate_scheme)):
        err.print("[bold red]WARNING: these results cannot be trusted as they stand:[/]")
        for label, res in (("", result), ("accurate scheme: ", result.accurate_scheme)):
            if res is None:
                continue
            unconverged = [f"{r.speed_kmh:g}" for r in res.runs if not r.converged]
            if unconverged:
                err.print(f"[red]  {label}not converged at {', '.join(unconverged)} km/h[/]")
            for w in all_warnings(res):
                err.print(f"[red]  {label}{escape(w)}[/]")
        raise typer.Exit(code=1)


def integration_lines(result) -> list[str]:
    """Which solver integrated the bridge, and why: one line if every speed (and the
    accurate scheme) used the same, else one per speed."""
    runs = [("", r) for r in result.runs]
    if result.accurate_scheme is not None:
        runs += [("accurate scheme, ", r) for r in result.accurate_scheme.runs]
    lines = [(label, r.speed_kmh, getattr(r, "bridge_integration", "")) for label, r in runs]
    if len({line for *_, line in lines}) == 1:
        return [lines[0][2]] if lines and lines[0][2] else []
    return [f"{label}{v:g} km/h: {line}" for label, v, line in lines if line]


def recording_lines(result) -> list[str]:
    """Which iterations recorded the bridge's outputs, when some did not or recorded the
    span outputs only: one line (none when every iteration recorded everything)."""
    runs = result.runs
    its = [it for r in runs for it in r.iterations]
    if all(getattr(it, "outputs", "all") == "all" for it in its):
        return []
    per_speed = []
    for r in runs:
        kept = [str(it.index) for it in r.iterations if it.outputs != "none"]
        per_speed.append(f"{' and '.join(kept) or 'none'} of {len(r.iterations)} at "
                         f"{r.speed_kmh:g} km/h")
    spans = " (span outputs only)" if any(it.outputs == "spans" for it in its) else ""
    others = ("; the others ran for the eq. 9 read-outs only"
              if any(it.outputs == "none" for it in its) else "")
    a = result.scenario.analysis
    return [f"bridge outputs recorded{spans} in iteration(s) {', '.join(per_speed)}{others} "
            f"(analysis.recorded_iterations = {a.recorded_iterations!r}, "
            f"analysis.outputs = {a.outputs!r})"]


def _tables(result, reference: bool):
    from bridgedyn.results import tables
    from bridgedyn.results.summary import code_factors, deviation_between

    out = []
    bm, vm = result.bridge_modes, result.vehicle_modes
    if bm is not None and vm is not None:
        out += tables.table3(bm.frequencies_hz, bm.types, vm.frequencies_hz, vm.labels,
                             reference=reference)
    if any(len(r.iterations) > 1 for r in result.runs) or reference:
        out.append(tables.table4(result.runs, deviation_between, reference=reference))
    out.append(tables.table5(result.runs, reference=reference))
    if result.accurate_scheme is not None:
        out.append(tables.table5_schemes(result.runs, result.accurate_scheme.runs))
    out.append(tables.daf_table(result.runs, code_factors(result.bridge)))
    return out
