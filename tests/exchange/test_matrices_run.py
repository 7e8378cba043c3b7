"""The direct integrator on a bridge given by its matrices (``[bridge] matrices``), issue 15.

Reference: the native direct (Newmark) run of the same scenario; `bridgedyn export-matrices`
writes the free-DOF K and M to 17 digits, so the route must reproduce it to round-off.
"""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

from bridgedyn.cli import main
from bridgedyn.errors import InputError
from bridgedyn.inputs.examples import text
from bridgedyn.inputs.scenario import load_scenario
from bridgedyn.run import run_scenario


def _scenarios(folder, method: str, load_mode: str):
    native = tomllib.loads(text("straight-beam"))
    # Every iteration is compared: every iteration records its outputs.
    native["analysis"].update(speeds_kmh=[80.0], method=method, load_mode=load_mode,
                              recorded_iterations="all")
    imported = tomllib.loads(text("straight-beam"))
    imported["analysis"].update(speeds_kmh=[80.0], method=method, load_mode=load_mode,
                                recorded_iterations="all")
    imported["bridge"] = {
        "matrices": {"stiffness": str(folder / "K.mtx"), "mass": str(folder / "M.mtx"),
                     "dofs": str(folder / "dofs.csv"), "deck": str(folder / "deck.csv")},
        "damping": {"ratio": 0.025, "modes": [1, 2]}, "support_stations": [0.0, 30.0]}
    return load_scenario(native), load_scenario(imported)


@pytest.mark.parametrize("method,load_mode", [("iterative", "node"), ("iterative", "wheels"),
                                              ("coupled", "node")])
def test_matrices_route_equals_the_native_direct_run(tmp_path, method, load_mode):
    """Issue 15: `export-matrices straight-beam`, run with `[bridge] matrices` and the direct
    integrator, equals the native direct run to 1e-8: span max displacement, midspan
    displacement histories, contact forces (measured: identical, 0.0). Moments are not
    available from matrices (NaN), said in the run's warnings."""
    assert main(["export-matrices", "straight-beam", str(tmp_path)]) == 0
    native, imported = _scenarios(tmp_path, method, load_mode)
    want, got = run_scenario(native).runs[0], run_scenario(imported).runs[0]
    assert got.dt == want.dt
    assert len(got.iterations) == len(want.iterations)
    for a, b in zip(got.iterations, want.iterations, strict=True):
        np.testing.assert_allclose(a.span_max_displacement, b.span_max_displacement, rtol=1e-8)
        np.testing.assert_allclose(a.histories.vertical_displacement,
                                   b.histories.vertical_displacement, rtol=1e-8, atol=1e-14)
        np.testing.assert_allclose(a.contact_forces, b.contact_forces, rtol=1e-8)
        assert np.all(np.isnan(a.span_max_positive_moment))
    assert any("no section forces" in w for w in got.warnings)


def test_a_bad_matrix_file_names_the_key_path(tmp_path):
    """A missing K: `bridge.matrices = {...}: <file>: ... does not exist`, one line."""
    assert main(["export-matrices", "straight-beam", str(tmp_path)]) == 0
    (tmp_path / "K.mtx").unlink()
    _, imported = _scenarios(tmp_path, "iterative", "node")
    with pytest.raises(InputError) as exc:
        run_scenario(imported)
    assert exc.value.field == "bridge.matrices"
    assert "K.mtx" in str(exc.value) and "does not exist" in str(exc.value)
    assert "\n" not in str(exc.value)
