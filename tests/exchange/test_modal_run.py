"""Running the methods on an imported modal deck (``[bridge] modes_file``), issue 15.

The reference of every comparison is bridgedyn's native modal run of the same bridge with
``static_correction = False``: a file carries the retained modes only, so the file's run is
that run (docs/modal-file.md, "Running on an imported model").
"""

from __future__ import annotations

import dataclasses
import tomllib

import numpy as np
import pytest

from bridgedyn.cli import main
from bridgedyn.coupling import PreparedBridge
from bridgedyn.coupling.coupled import METHODS
from bridgedyn.errors import InputError
from bridgedyn.inputs.examples import text
from bridgedyn.inputs.scenario import load_scenario
from bridgedyn.run import run_scenario
from bridgedyn.units import kmh_to_ms


def imported_scenario(example: str, bridge: dict, **analysis) -> dict:
    """The example's scenario with ``[bridge]`` replaced by an imported form."""
    data = tomllib.loads(text(example))
    data["bridge"] = bridge
    data["analysis"].pop("integrator", None)
    data["analysis"].update(analysis)
    return data


def native_run(example: str, speed_kmh: float, **analysis):
    """The native modal run without static correction (the reference), one speed."""
    sc = load_scenario(example).with_analysis(integrator="modal", speeds_kmh=[speed_kmh],
                                              **analysis)
    method = sc.analysis.method
    result_bridge = sc.bridge.build()
    a = sc.analysis
    opt = a.to_options()
    opt = dataclasses.replace(opt, integration=dataclasses.replace(opt.integration,
                                                                   static_correction=False))
    vehicle = sc.vehicle.build()
    from bridgedyn.run import road_extent

    lo, hi = road_extent(sc, result_bridge.deck_length, vehicle.length)
    profile = sc.road.build_profile(length=hi - lo, x_start=lo, rng=sc.rng("road"))
    return METHODS[method](PreparedBridge(result_bridge), vehicle, profile,
                           speed=kmh_to_ms(speed_kmh), lane=a.lane(), options=opt)


def _table5(run):
    first, last = run.iterations[0], run.iterations[-1]
    return np.concatenate([first.span_max_displacement, first.span_max_positive_moment,
                           last.span_max_displacement, last.span_max_positive_moment])


def test_round_trip_of_the_paper_bridge_gives_table5(tmp_path):
    """Issue 15's round trip: `bridgedyn export-modes anhanguera-900 modes.nc`, run from the
    file (`[bridge] modes_file`), gives Table 5 (span max displacement and sagging moment,
    iterations 1 and last) equal to the native modal run within 0.1 %. One speed (80 km/h, the
    paper's highest) to keep the suite fast; measured agreement ~1e-10 at every speed tried."""
    nc = tmp_path / "modes.nc"
    assert main(["export-modes", "anhanguera-900", str(nc)]) == 0
    data = imported_scenario("anhanguera-900", {"modes_file": str(nc)}, speeds_kmh=[80.0])
    result = run_scenario(load_scenario(data))
    ref = native_run("anhanguera-900", 80.0)
    got, want = _table5(result.runs[0]), _table5(ref)
    assert len(result.runs[0].iterations) == len(ref.iterations)
    np.testing.assert_allclose(got, want, rtol=1e-3)
    # What is measured: round-off on the four curved spans; the two straight spans beyond
    # the joint at P4 differ by ~4e-5 since the paper scheme's eq. 9 read-out at the CM is
    # interpolated (the FE deck and the path's locate() treat the joint station apart).
    curved = np.r_[0:4, 6:10, 12:16, 18:22]
    np.testing.assert_allclose(got[curved], want[curved], rtol=1e-8)


@pytest.mark.parametrize("method,load_mode", [("moving-force", "node"),
                                              ("iterative", "consistent"),
                                              ("iterative", "wheels"),
                                              ("coupled", "node")])
def test_every_method_on_the_straight_beam_from_its_modes(tmp_path, method, load_mode):
    """Each method and load mode on the straight beam's modal file equals the native modal
    run (no static correction): envelopes, midspan histories, contact forces to 1e-8
    (the Hermite interpolation along the path is the FE deck's consistent shape functions)."""
    nc = tmp_path / "modes.nc"
    assert main(["export-modes", "straight-beam", str(nc)]) == 0
    data = imported_scenario("straight-beam", {"modes_file": str(nc)}, speeds_kmh=[60.0],
                             method=method, load_mode=load_mode)
    got = run_scenario(load_scenario(data)).runs[0]
    want = native_run("straight-beam", 60.0, method=method, load_mode=load_mode)
    for a, b in zip(got.iterations, want.iterations, strict=True):
        for name in ("span_max_displacement", "span_max_positive_moment", "span_min_moment",
                     "span_max_torsion"):
            np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=1e-8)
        np.testing.assert_allclose(a.contact_forces, b.contact_forces, rtol=1e-8, atol=1e-8)
        assert a.outputs == b.outputs
        if not b.recorded:        # an intermediate iteration: the eq. 9 read-outs only
            continue
        np.testing.assert_allclose(a.histories.vertical_displacement,
                                   b.histories.vertical_displacement, rtol=1e-8, atol=1e-12)
        np.testing.assert_allclose(a.histories.moment_vertical, b.histories.moment_vertical,
                                   rtol=1e-8, atol=1e-6)


def test_damping_override_and_support_stations(tmp_path):
    """`damping` and `support_stations` of the modes form: Rayleigh damping fitted at the
    file's modes (the same ratios as the native model's, so the same run) and span ends
    splitting the envelopes (two "spans" 0-15-30 m: both halves' maxima, whose larger is the
    one-span maximum)."""
    nc = tmp_path / "modes.nc"
    assert main(["export-modes", "straight-beam", str(nc)]) == 0
    base = {"modes_file": str(nc), "damping": {"ratio": 0.025, "modes": [1, 2]}}
    one = run_scenario(load_scenario(imported_scenario(
        "straight-beam", base, speeds_kmh=[60.0], method="moving-force"))).runs[0]
    two = run_scenario(load_scenario(imported_scenario(
        "straight-beam", {**base, "support_stations": [0.0, 15.0, 30.0]}, speeds_kmh=[60.0],
        method="moving-force"))).runs[0]
    want = native_run("straight-beam", 60.0, method="moving-force")
    np.testing.assert_allclose(one.iterations[0].span_max_displacement,
                               want.iterations[0].span_max_displacement, rtol=1e-8)
    d2 = two.iterations[0].span_max_displacement
    assert d2.shape == (2,)
    np.testing.assert_allclose(d2.max(), one.iterations[0].span_max_displacement[0], rtol=1e-12)


def test_the_bridge_table_is_native_or_imported_never_both(tmp_path):
    """The exclusive forms: import keys with native keys, two import sources, or keys of
    another source are refused with the key path; a modes file needs the modal integrator."""
    nc = str(tmp_path / "modes.nc")
    cases = [({"modes_file": nc, "spans": []}, "bridge.spans"),
             ({"modes_file": nc, "opensees_script": "m.py"}, "bridge"),
             ({"modes_file": nc, "deck_nodes": [1, 2]}, "bridge"),
             ({"matrices": {"stiffness": "K", "mass": "M", "dofs": "d", "deck": "e"},
               "n_modes": 4}, "bridge")]
    for bridge, field in cases:
        with pytest.raises(InputError) as exc:
            load_scenario(imported_scenario("straight-beam", bridge))
        assert exc.value.field == field
    with pytest.raises(InputError) as exc:
        load_scenario(imported_scenario("straight-beam", {"modes_file": nc},
                                        integrator="newmark"))
    assert exc.value.field == "analysis.integrator"
    native = load_scenario("straight-beam")
    assert native.bridge.build().deck_length == 30.0          # the native form is unchanged


def test_a_bad_modes_file_is_one_line_with_the_key_path(tmp_path, capsys):
    """A missing or broken file: `error: bridge.modes_file = '<file>': <file>: <what>`, exit 2."""
    bad = tmp_path / "broken.nc"
    bad.write_text("not netCDF")
    for target, what in ((tmp_path / "missing.nc", "does not exist"), (bad, "netCDF-4")):
        data = imported_scenario("straight-beam", {"modes_file": str(target)},
                                 speeds_kmh=[60.0])
        with pytest.raises(InputError) as exc:
            run_scenario(load_scenario(data))
        assert exc.value.field == "bridge.modes_file"
        assert str(target) in str(exc.value) and what in str(exc.value)
        toml = tmp_path / "s.toml"
        toml.write_text(f'name = "x"\nseed = 1\n[vehicle]\npreset = "3C"\n[road]\n'
                        f'psd = "honda"\n[bridge]\nmodes_file = "{target.name}"\n',
                        encoding="utf-8")
        assert main(["run", str(toml), "--out", str(tmp_path / "out"), "--quiet"]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("error: bridge.modes_file = ")
        assert what in err[0]


def test_the_worked_examples_of_the_docs_are_valid():
    """Every ```toml block of docs/modal-file.md's "Running on an imported model" is a valid
    `[bridge]` table (with the straight-beam's vehicle, road and analysis)."""
    import re
    from pathlib import Path

    from bridgedyn.inputs.bridge import ImportedBridgeInput

    doc = (Path(__file__).parents[2] / "docs" / "modal-file.md").read_text(encoding="utf-8")
    section = doc.split("## Running on an imported model", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```toml\n(.*?)```", section, flags=re.S)
    assert len(blocks) == 4
    for block in blocks:
        bridge = tomllib.loads(block)["bridge"]
        sc = load_scenario(imported_scenario("straight-beam", bridge))
        assert isinstance(sc.bridge, ImportedBridgeInput)
        assert sc.analysis.integrator == ("newmark" if "matrices" in bridge else "modal")


def test_modal_deck_interpolation_is_the_fe_deck_of_the_curved_paper_bridge():
    """On the curved paper bridge (R = 234.5 m, a joint at P4), the modal deck's operators at
    200 stations equal the FE deck's projected on the modes, Φᵀ L(s) (DeckOperators, the
    element shape functions), for "consistent" and "node", to 1e-9 of the largest; the eqs.
    4-8 geometry (superelevation, radius) equals the alignment's. Reference: the FE model's
    own operators (coupling/deck_operators.py)."""
    from exchange_models import paper_bridge

    from bridgedyn.coupling.deck_operators import DeckOperators
    from bridgedyn.coupling.modal_deck import ModalDeckOperators
    from bridgedyn.exchange.bridge_export import modal_deck_of_bridge

    bridge = paper_bridge()
    modes = bridge.modes(10)
    deck = modal_deck_of_bridge(bridge, 10, modes=modes)
    fe, md = DeckOperators(bridge), ModalDeckOperators(deck, 10)
    s = np.sort(np.random.default_rng(15).uniform(0.0, bridge.deck_length, 200))
    s = np.concatenate([s, [450.0, 0.0, bridge.deck_length]])          # the joint, the ends
    for mode in ("consistent", "node"):
        op = fe.at(s, mode)
        want = np.einsum("nkm,nkq->nmq", modes.phi[op.rows], op.weights)
        got = md.at(s, mode).weights
        assert np.abs(got - want).max() <= 1e-9 * np.abs(want).max()
    phi_fe, r_fe, _ = fe.geometry(s)
    phi_md, r_md, _ = md.geometry(s)
    np.testing.assert_allclose(phi_md, phi_fe, atol=1e-12)
    np.testing.assert_allclose(1.0 / r_md, 1.0 / r_fe, atol=1e-9)


def test_per_mode_damping_ratios_of_a_file(tmp_path):
    """A file whose damping ratios are not a Rayleigh pair's (5 % in every mode): the modal
    integrator takes them per mode (ζ of the integrator = the file's), and the coupled method,
    whose solver takes a Rayleigh pair, asks for `bridge.damping` (key path)."""
    import dataclasses as dc

    from exchange_models import straight_bridge

    from bridgedyn.coupling.speed_setup import SpeedSetup
    from bridgedyn.exchange.bridge_export import modal_deck_of_bridge
    from bridgedyn.exchange.modal_file import write_modal_file

    bridge = straight_bridge()
    deck = modal_deck_of_bridge(bridge, 6)
    nc = write_modal_file(dc.replace(deck, damping_ratio=np.full(6, 0.05)), tmp_path / "m.nc")
    sc = load_scenario(imported_scenario("straight-beam", {"modes_file": str(nc)},
                                         speeds_kmh=[60.0]))
    from bridgedyn.coupling.prepared_modal import prepare_imported

    prepared = prepare_imported(sc.bridge.build(), sc.bridge, n_modes=sc.analysis.n_modes)
    np.testing.assert_array_equal(prepared.damping_ratios, np.full(6, 0.05))
    vehicle = sc.vehicle.build()
    profile = sc.road.build_profile(length=80.0, x_start=-25.0, rng=sc.rng("road"))
    setup = SpeedSetup.build(prepared, sc.analysis.to_options(), vehicle, profile, 60 / 3.6)
    np.testing.assert_allclose(setup.integrator.zeta, 0.05, rtol=1e-15)
    coupled = imported_scenario("straight-beam", {"modes_file": str(nc)}, method="coupled")
    with pytest.raises(InputError) as exc:
        run_scenario(load_scenario(coupled))
    assert exc.value.field == "bridge.damping"
