"""``bridgedyn example``: list and print the built-in scenario files."""

from __future__ import annotations

from typing import Annotated

import typer

from bridgedyn.cli.app import app, fail
from bridgedyn.inputs import examples


@app.command("example")
def example(
    name: Annotated[str | None, typer.Argument(help="Example to print.")] = None,
    list_: Annotated[bool, typer.Option("--list", help="List the example names.")] = False,
) -> None:
    """Print a ready scenario file (TOML), or list them with --list."""
    if list_ or name is None:
        for n in examples.names():
            typer.echo(n)
        return
    if name not in examples.names():
        raise fail(f"example = {name!r}: must be one of {', '.join(examples.names())}")
    typer.echo(examples.text(name), nl=False)
