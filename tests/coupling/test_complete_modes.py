"""The direct integrator's complete modal path (coupling/complete_modes.py): Newmark's rule on
every mode of (K, M) is the banded Newmark solution to round-off, chosen where it is exact."""

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from coupling_beams import beam

from bridgedyn.coupling import PreparedBridge, SpeedSetup
from bridgedyn.coupling.complete_modes import (
    MAX_COMPLETE_DOFS,
    CompleteModalNewmark,
    Unavailable,
    choose_direct_solver,
    complete_modes,
    is_rayleigh,
)
from bridgedyn.errors import InputError
from bridgedyn.inputs.scenario import load_scenario
from bridgedyn.run import road_extent, run_scenario
from bridgedyn.solvers import BandedNewmark
from bridgedyn.units import kmh_to_ms


def rel(x, y) -> float:
    """max |x - y| / max |y| over the finite entries of y."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = np.isfinite(y)
    assert np.array_equal(ok, np.isfinite(x))
    return float(np.abs(x[ok] - y[ok]).max() / np.abs(y[ok]).max()) if ok.any() else 0.0


# ----------------------------------------------------------------------- the modes
def test_complete_modes_are_mass_normalised_and_the_low_ones_are_the_shift_invert_modes():
    """Reference: the definition (Chopra, Dynamics of Structures, section 10.9): the complete
    modes give Φᵀ K Φ = Ω² and Φᵀ M Φ = I; their lowest frequencies are those of scipy's
    shift-invert eigsh (an independent solver) to 1e-10, which the flexibility form
    M y = μ K y keeps to round-off (the stiffness form, dense eigh(K, M), lost 1.4e-8 in ω₁
    on this beam and 1.2e-7 on the paper's bridge)."""
    b = beam(20.0, element=2.0)
    K, M = b.assembly.K, b.assembly.M
    full = complete_modes(K, M)
    n = K.shape[0]
    assert full.omega.size == n and np.all(np.diff(full.omega) >= 0.0)
    phi = full.phi
    kk = phi.T @ (K @ phi) / np.outer(full.omega, full.omega)
    assert np.abs(kk - np.eye(n)).max() < 1e-10
    mm = phi.T @ (M @ phi)
    low = slice(0, 20)
    assert np.abs(mm[low, low] - np.eye(20)).max() < 1e-10
    lam = np.sort(spla.eigsh(sp.csc_matrix(K), k=20, M=sp.csc_matrix(M), sigma=0.0,
                             which="LM", tol=1e-14)[0])
    assert np.abs(full.omega[low] / np.sqrt(lam) - 1.0).max() < 1e-10


def test_a_massless_dof_has_no_complete_modal_basis():
    """Reference: a mass matrix with a zero row (a massless DOF) is not positive definite, so
    no mass-normalised basis exists (Chopra, section 10.9); the stiffness matrix of a
    mechanism is not positive definite either (no flexibility form)."""
    K = sp.csr_matrix(np.array([[2.0, -1.0], [-1.0, 1.0]]))
    assert isinstance(complete_modes(K, sp.diags([1.0, 0.0])), Unavailable)
    assert "M is not positive definite" in complete_modes(K, sp.diags([1.0, 0.0])).reason
    mechanism = sp.csr_matrix(np.array([[1.0, -1.0], [-1.0, 1.0]]))
    assert isinstance(complete_modes(mechanism, sp.eye(2)), Unavailable)


def test_rayleigh_damping_is_classical_and_a_local_damper_is_not():
    """Reference: C = a0 M + a1 K is classical (Caughey's condition, Chopra section 11.4);
    a dashpot on one DOF added to it is not."""
    b = beam(20.0, element=2.0)
    K, M = b.assembly.K, b.assembly.M
    C = 0.3 * M + 1e-3 * K
    assert is_rayleigh(C, K, M, 0.3, 1e-3)
    damper = sp.csr_matrix(([50.0], ([2], [2])), shape=K.shape)
    assert not is_rayleigh(C + damper, K, M, 0.3, 1e-3)


# ----------------------------------------------------------------------- the choice
def _choose(requested="auto", *, alpha=0.0, classical=True, n_free=100, modes=None):
    calls = []

    def solve():
        calls.append(1)
        return modes if modes is not None else complete_modes(sp.eye(2) * 4.0, sp.eye(2))

    return choose_direct_solver(requested, alpha=alpha, classical=classical, n_free=n_free,
                                modes=solve), calls


def test_auto_takes_the_complete_modal_path_where_it_is_exact_and_says_why_not_elsewhere():
    """The rule of the brief (issue 14 item 2): complete modal for classical damping,
    alpha = 0 and a positive-definite M; banded for HHT, non-classical damping, a singular
    M, a large model or when forced; the line says which and why; the eigenproblem is not
    solved when the banded path is chosen before it is needed."""
    c, calls = _choose()
    assert c.solver == "complete-modal" and calls == [1]
    assert c.line == ("bridge integration: complete modal Newmark (2 modes, exact for "
                      "Rayleigh damping)")
    for kw, words in ((dict(requested="banded"), "analysis.direct_solver = 'banded'"),
                      (dict(alpha=-0.1), "HHT alpha = -0.1"),
                      (dict(classical=False), "not classical"),
                      (dict(n_free=MAX_COMPLETE_DOFS + 1), f"{MAX_COMPLETE_DOFS + 1} DOFs")):
        c, calls = _choose(**kw)
        assert c.solver == "banded" and words in c.line and calls == [], kw
        assert c.line.startswith("bridge integration: banded Newmark on the full model (")
    c, calls = _choose(modes=Unavailable("M is not positive definite (massless DOFs)"))
    assert c.solver == "banded" and "M is not positive definite" in c.line


def test_forcing_the_complete_modal_path_where_it_is_not_exact_is_an_input_error():
    """direct_solver = "complete-modal" never silently falls back: HHT, non-classical damping
    and a singular M are InputErrors naming analysis.direct_solver; the size limit does not
    apply when forced; an unknown name is an InputError too."""
    for kw in (dict(alpha=-0.05), dict(classical=False),
               dict(modes=Unavailable("M is not positive definite"))):
        with pytest.raises(InputError) as err:
            _choose("complete-modal", **kw)
        assert err.value.field == "analysis.direct_solver"
    c, _ = _choose("complete-modal", n_free=MAX_COMPLETE_DOFS + 1)
    assert c.solver == "complete-modal"
    with pytest.raises(InputError, match="'auto', 'complete-modal' or 'banded'"):
        _choose("fastest")


def test_the_scenario_option_is_checked_where_it_cannot_apply():
    """analysis.direct_solver: a forced choice with the modal integrator or "complete-modal"
    with HHT are one-line InputErrors on that key; "complete-modal" with the coupled method
    is allowed (its compiled loop steps every mode)."""
    sc = load_scenario("straight-beam")
    assert sc.analysis.direct_solver == "auto"
    assert sc.analysis.to_options().integration.direct_solver == "auto"
    for kw in (dict(integrator="modal", direct_solver="banded"),
               dict(newmark={"alpha": -0.1}, direct_solver="complete-modal")):
        with pytest.raises(InputError) as err:
            sc.with_analysis(**kw)
        assert err.value.field == "analysis.direct_solver", kw
    assert sc.with_analysis(method="coupled", direct_solver="complete-modal").analysis \
        .direct_solver == "complete-modal"
    banded = sc.with_analysis(direct_solver="banded", newmark={"alpha": -0.1})
    assert banded.analysis.to_options().integration.direct_solver == "banded"


# ------------------------------------------------- equality with the banded Newmark
@pytest.fixture(scope="module")
def paper_80():
    """The paper's bridge at 80 km/h: a banded and a complete-modal set-up sharing one
    prepared bridge (the same modes, Rayleigh coefficients, dt and outputs)."""
    sc = load_scenario("anhanguera-900")
    a = sc.analysis
    prepared = PreparedBridge(sc.bridge.build())
    vehicle = sc.vehicle.build()
    lo, hi = road_extent(sc, prepared.bridge.deck_length, vehicle.length)
    profile = sc.road.build_profile(length=hi - lo, x_start=lo, rng=sc.rng("road"))
    opt = a.to_options()

    def setup(solver):
        o = dataclasses.replace(opt, integration=dataclasses.replace(
            opt.integration, direct_solver=solver))
        return SpeedSetup.build(prepared, o, vehicle, profile, kmh_to_ms(80.0), a.lane())

    return setup("banded"), setup("auto")


def _window(setup, n: int):
    """The rigid-deck load of the set-up's first iteration over the n steps from the first
    loaded one (the deck entry), and the recorder of every fixed output, rate and eq. 9
    read-out over those steps."""
    forces = setup.vehicle_response(setup.road).contact_forces
    F = setup.traffic_load(forces, setup.traffic_deck_forces(forces))
    first = int(np.flatnonzero(np.asarray(abs(F).sum(axis=0)).ravel() > 0)[0])
    sl = slice(first, first + n)
    reads = tuple(dataclasses.replace(r, rows=r.rows[sl], weights=r.weights[sl],
                                      active=r.active[sl]) for r in setup.readouts)
    return F[:, sl], lambda: setup.outputs.recorder(n, reads)


def test_complete_modal_newmark_equals_banded_newmark_on_the_paper_bridge(paper_80):
    """Reference: the banded Newmark on the full model (BandedNewmark). Newmark's rule on
    every mode of (K, M) with Rayleigh damping is the same solution in another basis
    (Chopra sections 10.9, 11.4; Newmark's rule is linear). The paper's bridge (1404 DOFs,
    ω²_max / ω²_min = 2e11) at 80 km/h, 2000 steps of the rigid-deck load from the deck
    entry: every recorded output agrees to round-off. Tolerance, per output block relative to
    its largest value: 1e-8 on the deck, supports and bearings (measured over six runs: deck
    <= 1.2e-9, support reactions <= 3.9e-9), 3e-8 on the pier tops and bases (<= 6.7e-9),
    where two direct factorisations of the same Newmark step (banded Cholesky against the
    generic sparse LU, solvers.newmark.Newmark) differ by up to 1.9e-9 and 1.4e-8
    themselves (the six runs predate the seeded ARPACK start vector, which moved the
    Rayleigh pair at 1e-12 between them; runs now repeat bit for bit, and the margin over
    the measured worst is 2.5x). The steps of the extremes are the same but for near-ties, which
    round-off may resolve either way (at most 1 % of the rows)."""
    banded, exact = paper_80
    assert isinstance(banded.integrator, BandedNewmark)
    assert isinstance(exact.integrator, CompleteModalNewmark)
    assert exact.integrator.phi.shape == (1404, 1404)      # what a modal consumer reads
    a0, a1 = exact.damping[1:]
    w = exact.integrator.omega
    np.testing.assert_allclose(exact.integrator.zeta, a0 / (2 * w) + a1 * w / 2, rtol=1e-14)
    assert exact.bridge_integration.line == ("bridge integration: complete modal Newmark "
                                             "(1404 modes, exact for Rayleigh damping)")
    F, recorder = _window(banded, 2000)
    rb = banded.integrator.run_recorded(F, recorder())
    rm = exact.integrator.run_recorded(F, recorder())
    o = banded.outputs
    for name, rows in o.layout.items():
        tol = 3e-8 if name.startswith("pier") else 1e-8
        for kind in ("maximum", "minimum"):
            a, b = getattr(rm, kind)[rows], getattr(rb, kind)[rows]
            if b.size:
                assert rel(a, b) < tol, (name, kind, rel(a, b))
    for kind, comp in (("step_of_maximum", "companion_at_maximum"),
                       ("step_of_minimum", "companion_at_minimum")):
        same = getattr(rm.extremes, kind) == getattr(rb.extremes, kind)
        assert same.mean() >= 0.99, kind
        a, b = getattr(rm.extremes, comp), getattr(rb.extremes, comp)
        assert np.all(np.abs(a - b)[same] <= 1e-8 * np.abs(b).max()), comp
    assert rel(rm.history, rb.history) < 1e-8
    # Accelerations: the second difference of the displacements on both paths.
    assert rel(rm.rates.maximum, rb.rates.maximum) < 1e-8
    assert rel(rm.rates.minimum, rb.rates.minimum) < 1e-8
    assert rel(rm.rate_history, rb.rate_history) < 1e-8
    for a, b in zip(rm.readouts, rb.readouts, strict=True):
        assert rel(a, b) < 1e-8


@pytest.fixture(scope="module")
def beam_runs():
    """The straight-beam example at 80 km/h by both direct paths: (complete modal, banded)."""
    sc = load_scenario("straight-beam").with_speeds([80.0]).with_analysis(
        recorded_iterations="all")     # every iteration's outputs are compared
    return run_scenario(sc), run_scenario(sc.with_analysis(direct_solver="banded"))


def test_complete_modal_newmark_equals_banded_newmark_on_the_straight_beam_run(beam_runs):
    """Reference: the banded Newmark (direct_solver = "banded"), the whole run of the
    straight-beam example at 80 km/h (iterated to convergence, 126 DOFs; the other speeds
    agree as well: 1.2e-10 at most over 40/60/80 km/h): every iteration's span envelopes,
    contact forces, station histories, deck envelopes (accelerations included) and DAFs
    agree to 1e-9 relative."""
    exact, banded = beam_runs
    for a, b in zip(exact.runs, banded.runs, strict=True):
        assert a.bridge_integration.startswith("bridge integration: complete modal Newmark")
        assert "'banded'" in b.bridge_integration
        assert len(a.iterations) == len(b.iterations)
        for ia, ib in zip(a.iterations, b.iterations, strict=True):
            for f in ("span_max_displacement", "span_max_positive_moment", "span_min_moment",
                      "contact_forces", "road_under_wheels", "vehicle_acceleration"):
                assert rel(getattr(ia, f), getattr(ib, f)) < 1e-9, f
            for f in ("vertical_displacement", "moment_vertical", "shear_vertical",
                      "vertical_acceleration"):
                assert rel(getattr(ia.histories, f), getattr(ib.histories, f)) < 1e-9, f
            for f in ("vertical_displacement", "vertical_acceleration", "moment", "shear"):
                ea, eb = getattr(ia.deck_envelopes, f), getattr(ib.deck_envelopes, f)
                assert rel(ea.maximum, eb.maximum) < 1e-9, f
                assert rel(ea.minimum, eb.minimum) < 1e-9, f
        for f in ("daf_displacement", "daf_moment"):
            assert rel(getattr(a, f), getattr(b, f)) < 1e-9


def test_the_run_output_says_which_bridge_solver_ran_and_why(beam_runs):
    """The console line, summary.json's runs[].bridge_integration and the speed group's
    attribute carry the choice (issue 14 item 2: "saying which in the run output")."""
    from bridgedyn.cli.run import integration_lines
    from bridgedyn.results.dataset import speed_dataset
    from bridgedyn.results.summary import summary

    exact, banded = beam_runs
    line = exact.runs[0].bridge_integration
    assert line == ("bridge integration: complete modal Newmark (126 modes, exact for "
                    "Rayleigh damping)")
    assert integration_lines(exact) == [line]
    assert summary(exact)["runs"][0]["bridge_integration"] == line
    assert speed_dataset(exact.runs[0]).attrs["bridge_integration"] == line
    assert integration_lines(banded) == [("bridge integration: banded Newmark on the full "
                                          "model (analysis.direct_solver = 'banded')")]


def test_the_modal_integrator_and_the_coupled_solver_say_what_they_ran():
    """Modal superposition names its modes and the static correction; the coupled method
    says it stepped the vehicle with every mode (the complete modal direct path)."""
    from coupling_beams import options, rough_road

    from bridgedyn.coupling import Lane, run_coupled
    from bridgedyn.vehicle import library

    prepared = PreparedBridge(beam(20.0, element=2.0))
    truck, lane = library.get("3C"), Lane(lane_offset=1.0)
    modal = SpeedSetup.build(prepared, options(dt=4e-3, n_modes=8, integrator="modal"), truck,
                             rough_road(), 15.0, lane)
    assert modal.bridge_integration.line == ("bridge integration: modal superposition "
                                             "(8 modes with static correction)")
    run = run_coupled(prepared, truck, rough_road(), speed=15.0, lane=lane,
                      options=options(dt=4e-3, n_modes=8))
    n = prepared.bridge.assembly.n_free
    assert run.bridge_integration == ("bridge integration: coupled vehicle-bridge solver "
                                      f"(Newmark on every mode, {n}: exact for Rayleigh "
                                      "damping)")
