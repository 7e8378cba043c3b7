"""``bridgedyn modes``: natural frequencies and labelled modes of the vehicle.

The bridge joins this command when the bridge model exists: the JSON object
then gets a ``"bridge"`` entry beside ``"vehicle"``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from bridgedyn.cli.app import app
from bridgedyn.errors import InputError
from bridgedyn.inputs.base import read_toml, validate
from bridgedyn.inputs.vehicle import VehicleInput
from bridgedyn.vehicle import library
from bridgedyn.vehicle.model import RoadVehicle
from bridgedyn.vehicle.modes import vehicle_modes


def vehicle_modes_payload(vehicle: RoadVehicle) -> dict[str, Any]:
    """The vehicle part of the ``modes --json`` output.

    Returns
    -------
    dict
        ``{"name": str, "frequencies_hz": [float, ...] (ascending, undamped),
        "modes": [label, ...]}``; the command prints it as ``{"vehicle": ...}``.
    """
    modes = vehicle_modes(vehicle)
    return {
        "name": vehicle.name,
        "frequencies_hz": [float(f) for f in modes.frequencies_hz],
        "modes": list(modes.labels),
    }


def _vehicle_from(scenario: Path | None, name: str | None) -> RoadVehicle:
    if name is not None or scenario is None:
        return library.get(name or "3C")
    data = read_toml(scenario)
    if "vehicle" not in data:
        error = InputError("vehicle", "<missing>", f"{scenario} has no [vehicle] table")
        raise error
    return validate(VehicleInput, data["vehicle"], "vehicle").build()


def _table(payload: dict[str, Any]) -> str:
    lines = [f"vehicle {payload['name']}", f"{'mode':>4}  {'f [Hz]':>8}  motion"]
    for k, (f, label) in enumerate(zip(payload["frequencies_hz"], payload["modes"],
                                       strict=True), start=1):
        lines.append(f"{k:>4}  {f:>8.3f}  {label}")
    return "\n".join(lines)


@app.command("modes")
def modes(
    scenario: Annotated[Path | None, typer.Argument(
        help="Scenario file (TOML); its vehicle table is analysed.")] = None,
    vehicle: Annotated[str | None, typer.Option(
        "--vehicle",
        help="Built-in vehicle (default 3C); overrides the scenario's vehicle.")] = None,
    as_json: Annotated[bool, typer.Option(
        "--json", help="Print one JSON object instead of a table.")] = False,
) -> None:
    """Print the vehicle's undamped natural frequencies, ascending, and what moves in each mode."""
    payload = {"vehicle": vehicle_modes_payload(_vehicle_from(scenario, vehicle))}
    if as_json:
        typer.echo(json.dumps(payload))
    else:
        typer.echo(_table(payload["vehicle"]))
