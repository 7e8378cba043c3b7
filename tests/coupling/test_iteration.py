"""The iterative method on small beams: convergence, reporting, integrators, options."""


import numpy as np
import pytest
from coupling_beams import beam, options, rough_road

from bridgedyn.bridge import static as static_solve
from bridgedyn.coupling import Lane, run_iterative, run_moving_force
from bridgedyn.errors import InputError
from bridgedyn.vehicle import library, rigid_deck_response

TRUCK = library.get("3C")
ROAD = rough_road()
BASE = {"dt": 4e-3, "n_modes": 8, "load_mode": "node"}
LANE = Lane(lane_offset=1.0, approach_length=0.0)   # the road starts at -20 m: no run-up


def _run(bridge, **kw):
    return run_iterative(bridge, TRUCK, ROAD, speed=15.0, lane=LANE,
                         options=options(**{**BASE, **kw}))


@pytest.fixture(scope="module")
def flexible():
    return beam(20.0, element=2.0, inertia=0.5)


def test_stiff_bridge_converges_to_the_rigid_deck_forces():
    """A deck 10⁴ times stiffer barely moves: iteration 2 reproduces the rigid-deck contact
    forces (dynamic part within 1e-3) and eq. 10 converges at once (<= 2 iterations)."""
    r = _run(beam(20.0, element=2.0, E=3.0e11))
    assert r.converged and len(r.iterations) <= 2
    f1, f2 = r.iterations[0].contact_forces, r.iterations[-1].contact_forces
    dyn = f1 - TRUCK.static_wheel_loads()[:, None]
    assert np.abs(f2 - f1).max() < 1e-3 * np.abs(dyn).max()
    assert abs(r.iterations[-1].deviation_percent) < 1e-2


def test_flexible_bridge_iterates_and_records(flexible):
    """A flexible deck changes the forces (|deviation 1-2| > 0.01 %), then converges;
    every iteration is kept, with its spectrum, histories and envelopes."""
    r = _run(flexible, tolerance_percent=0.5)
    assert r.converged and len(r.iterations) >= 2
    assert r.iterations[0].deviation_percent is None
    assert abs(r.iterations[1].deviation_percent) > 0.01
    it = r.final
    n_t = r.t.size
    assert it.contact_forces.shape == (6, n_t) and it.deck_forces.shape == (6, n_t)
    assert it.histories.moment_vertical.shape == (1, n_t)
    assert it.span_max_displacement[0] > 0 and it.span_max_positive_moment[0] > 0
    assert 0.9 < r.daf_moment[0] < 1.5 and 0.9 < r.daf_displacement[0] < 1.5
    # Eq. 9: a wheel off the deck sees the bare road.
    off = ~(r.wheel_stations[0] >= 0.0) | (r.wheel_stations[0] > 20.0)
    assert np.allclose(it.road_under_wheels[0, off], r.iterations[0].road_under_wheels[0, off])


def test_non_convergence_is_reported(flexible):
    """max_iterations = 1 (or a tolerance no run can meet) gives converged=False and a
    warning in the result that says so."""
    for kw in ({"max_iterations": 1}, {"max_iterations": 2, "tolerance_percent": 1e-12}):
        r = _run(flexible, **kw)
        assert r.converged is False
        assert any("did not converge" in w for w in r.warnings)


def test_moving_force_is_the_first_iteration(flexible):
    """run_moving_force = iteration 1 of run_iterative (same numbers), marked converged."""
    mf = run_moving_force(flexible, TRUCK, ROAD, speed=15.0, lane=LANE, options=options(**BASE))
    it = _run(flexible)
    assert mf.method == "moving-force" and len(mf.iterations) == 1 and mf.converged
    assert np.array_equal(mf.final.span_max_positive_moment,
                          it.iterations[0].span_max_positive_moment)


def test_modal_agrees_with_newmark(flexible):
    """Modal superposition (8 modes + static correction) within 0.5 % of direct Newmark
    for the span envelopes of every iteration (the issue's tolerance)."""
    a = _run(flexible, integrator="newmark", max_iterations=3, tolerance_percent=1e-9,
             iterations="all")
    b = _run(flexible, integrator="modal", max_iterations=3, tolerance_percent=1e-9,
             iterations="all")
    for ia, ib in zip(a.iterations, b.iterations, strict=True):
        assert ib.span_max_displacement[0] == pytest.approx(ia.span_max_displacement[0],
                                                            rel=5e-3)
        assert ib.span_max_positive_moment[0] == pytest.approx(
            ia.span_max_positive_moment[0], rel=5e-3)


def test_self_weight_start_adds_the_static_state(flexible):
    """start_from="self-weight" shifts the histories by the static self-weight deflection
    (the model is linear): to round-off."""
    rest = _run(flexible, max_iterations=1)
    sw = _run(flexible, max_iterations=1, start_from="self-weight")
    u_sw = static_solve(flexible.assembly, flexible.self_weight())
    mid = flexible.load_operator(10.0, mode="consistent")[:, 2].toarray().ravel() @ u_sw
    diff = sw.final.histories.vertical_displacement - rest.final.histories.vertical_displacement
    assert np.allclose(diff, mid, rtol=1e-9, atol=1e-12)
    assert mid < 0
    # The DAF is the vehicle's: the same from rest and from the self-weight state
    # (review: it read 10x too large when the self-weight entered the numerator only).
    np.testing.assert_allclose(sw.daf_displacement, rest.daf_displacement, rtol=1e-9)
    np.testing.assert_allclose(sw.daf_moment, rest.daf_moment, rtol=1e-9)


def test_relaxation_blends_the_contact_forces(flexible):
    """relaxation ω: F_2 = ω F(r_eq,2) + (1 − ω) F_1, to round-off."""
    r = _run(flexible, relaxation=0.5, max_iterations=2, tolerance_percent=1e-12)
    one, two = r.iterations
    fresh = rigid_deck_response(TRUCK, two.road_under_wheels, r.dt).contact_forces
    assert np.allclose(two.contact_forces, 0.5 * fresh + 0.5 * one.contact_forces,
                       rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize(("mode", "tol"), [("consistent", 0.01), ("wheels", 0.10)])
def test_other_load_and_irregularity_modes(flexible, mode, tol):
    """Eq. 9 under each wheel instead of at the CM changes the consistent-load result by
    < 1 % on this short beam; loading wheel by wheel gives a dynamic amplification
    (over the crawl of the same mode) within 10 % of the condensed consistent load (the
    spread load is less impulsive; its peaks are lower: 229 kN over 6 m of a 20 m span)."""
    ref = _run(flexible, max_iterations=2, tolerance_percent=1e-12, load_mode="consistent")
    r = _run(flexible, max_iterations=2, tolerance_percent=1e-12, load_mode=mode,
             irregularity_from="wheels")
    assert r.daf_moment[0] == pytest.approx(ref.daf_moment[0], rel=tol)
    assert r.daf_displacement[0] == pytest.approx(ref.daf_displacement[0], rel=tol)


def test_bad_options():
    """Unknown modes and out-of-range values name the analysis field (checked once, by the
    input layer that builds the typed options)."""
    from bridgedyn.inputs.analysis import AnalysisInput
    from bridgedyn.inputs.base import validate

    for data, key in (({"load_mode": "everywhere"}, "analysis.load_mode"),
                      ({"relaxation": 0.0}, "analysis.relaxation"), ({"dt": 0.0}, "analysis.dt")):
        with pytest.raises(InputError) as err:
            validate(AnalysisInput, data, "analysis")
        assert err.value.field == key
    with pytest.raises(InputError, match="speed"):
        run_iterative(beam(10.0), TRUCK, ROAD, speed=0.0)


def test_reverse_travel_mirrors_forward_travel():
    """On a symmetric straight span and a flat road, crossing in reverse on the mirrored
    lane (l -> -l) is the mirror image of the forward crossing: the same span envelopes
    and crawl (1e-6; the bearings differ only longitudinally)."""
    from coupling_beams import flat_road

    b = beam(20.0, element=2.0, inertia=0.5)
    opt = options(**{**BASE, "max_iterations": 2, "tolerance_percent": 1e-12,
                     "load_mode": "consistent"})
    fw = run_iterative(b, TRUCK, flat_road(), speed=15.0,
                       lane=Lane(lane_offset=1.0, approach_length=0.0), options=opt)
    rv = run_iterative(b, TRUCK, flat_road(), speed=15.0,
                       lane=Lane(lane_offset=-1.0, direction="reverse", approach_length=0.0),
                       options=opt)
    for name in ("span_max_displacement", "span_max_positive_moment", "span_max_torsion"):
        assert getattr(rv.final, name)[0] == pytest.approx(getattr(fw.final, name)[0],
                                                           rel=1e-6)
    assert rv.crawl_span_max_positive_moment[0] == pytest.approx(
        fw.crawl_span_max_positive_moment[0], rel=1e-6)


def test_smooth_road_iteration_has_a_finite_deviation_and_converges():
    """On a flat road the rigid-deck F_z is constant: eq. 10's ratio would be 1e30 %
    (audit, docs/conventions.md). With the denominator floored at 1 % of the static
    load (coupling.deviation) the deviation is finite, and the deck-motion part of the
    contact forces converges on this flexible span within a few iterations."""
    from coupling_beams import flat_road

    b = beam(20.0, element=2.0, inertia=0.5)
    run = run_iterative(b, TRUCK, flat_road(), speed=15.0, lane=LANE,
                        options=options(**{**BASE, "max_iterations": 6}))
    devs = [it.deviation_percent for it in run.iterations[1:]]
    assert all(abs(d) < 1e3 for d in devs)
    assert run.converged and len(run.iterations) <= 6
