"""``bridgedyn verify``: run the verification cases and write their report."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from bridgedyn.cli.app import app


@app.command("verify")
def verify(
    out: Annotated[Path, typer.Option("--out", help="Folder of the report and its figures.")
                   ] = Path("bridgedyn-verification"),
    fast: Annotated[bool, typer.Option("--fast", help="Coarse resolution (the test suite's); "
                                                      "seconds instead of minutes.")] = False,
    case: Annotated[list[str] | None, typer.Option(
        "--case", help="Run only this case (repeat for several); default all.")] = None,
    no_figures: Annotated[bool, typer.Option("--no-figures", help="Skip the PNG figures.")
                          ] = False,
) -> None:
    """Verify the solvers against independent references; write verification-report.md.

    Cases: Frýba's moving force, Yang & Yau's sprung mass (with a damped
    suspension and a ramp), a half car, the modal bridge, the energy balance,
    the iteration against the coupled solver, the 3C truck's frequencies and a
    curved span's frequencies.
    Exit status 0 if every case passes, 1 otherwise.
    """
    from bridgedyn.verification.report import REPORT_FILE
    from bridgedyn.verification.report import verify as run_verify

    def progress(key: str) -> None:
        typer.echo(f"running {key} ...", err=True)

    cases, _ = run_verify(out, fast=fast, keys=case or None, figures=not no_figures,
                          progress=progress)
    for c in cases:
        worst = max(c.checks, key=lambda k: k.error / k.tolerance)
        typer.echo(f"{'pass' if c.passed else 'FAIL'}  {c.key:18s} worst: {worst.quantity} "
                   f"error {worst.error:.2e} (tolerance {worst.tolerance:.1e})")
    typer.echo(f"report: {out / REPORT_FILE}")
    failed = [c.key for c in cases if not c.passed]
    if failed:
        typer.echo(f"FAILED: {', '.join(failed)}", err=True)
        raise typer.Exit(code=1)
