"""The envelope search on numba's threads (solvers/envelope.py): the same record to the
last bit as on one thread.

Reference: the serial kernels (one thread). With more threads, :func:`envelope.refine_chunk`
shares the rows out and each (row, sense) meets the same blocks, thresholds and best values
in the same order, and :func:`envelope.chord_residuals` shares the blocks out and merges
the columns' maxima (a maximum is exact): every envelope, step and companion value must be
*equal* (np.array_equal, tolerance 0), not merely close.
"""

import dataclasses

import numba
import numpy as np
import pytest

from bridgedyn.coupling import PreparedBridge, SpeedSetup
from bridgedyn.inputs.scenario import load_scenario
from bridgedyn.run import road_extent
from bridgedyn.solvers import envelope as env
from bridgedyn.threads import numba_threads
from bridgedyn.units import kmh_to_ms

pytestmark = pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2,
                                reason="numba has one thread on this machine")




@pytest.fixture
def counted(monkeypatch):
    """The calls of the parallel kernels (to show which path ran), with no least work: every
    chunk with work to share goes to the threads."""
    monkeypatch.setattr(env, "PARALLEL_MIN_PAIR_COLUMNS", 0)
    monkeypatch.setattr(env, "PARALLEL_MIN_ELEMENTS", 0)
    calls = {"refine": 0, "chord": 0}

    def wrap(name, key):
        kernel = getattr(env, name)

        def counting(*args):
            calls[key] += 1
            return kernel(*args)

        monkeypatch.setattr(env, name, counting)

    wrap("_refine_chunk_parallel", "refine")
    wrap("_chord_residuals_parallel", "chord")
    return calls


def _record(setup, n_steps):
    """The set-up's first-iteration transient (rigid-deck load) over its first n_steps steps
    from the deck entry, recorded: every fixed output, rate and eq. 9 read-out."""
    forces = setup.vehicle_response(setup.road).contact_forces
    F = setup.traffic_load(forces, setup.traffic_deck_forces(forces))
    first = int(np.flatnonzero(np.asarray(abs(F).sum(axis=0)).ravel() > 0)[0])
    sl = slice(max(first - 40, 0), first + n_steps)
    reads = tuple(dataclasses.replace(r, rows=r.rows[sl], weights=r.weights[sl],
                                      active=r.active[sl]) for r in setup.readouts)
    n = sl.stop - sl.start
    return lambda: setup.integrator.run_recorded(F[:, sl], setup.outputs.recorder(n, reads))


def _arrays(rec):
    """Every array of a Recorded (envelopes, extremes with steps and companions, rates,
    histories, read-outs), by name."""
    out = {"maximum": rec.maximum, "minimum": rec.minimum, "history": rec.history,
           "rate_history": rec.rate_history}
    for name, x in (("extremes", rec.extremes), ("rates", rec.rates)):
        if x is not None:
            out.update({f"{name}.{k}": v for k, v in dataclasses.asdict(x).items()})
    out.update({f"readouts[{i}]": r for i, r in enumerate(rec.readouts)})
    return out


@pytest.fixture(scope="module")
def paper_80():
    """The paper's bridge at 80 km/h, one prepared bridge: the direct path (complete modal
    Newmark, 1404 modes, no lag) and the modal path (the scenario's modes with the static
    correction: the lag columns of the search)."""
    sc = load_scenario("anhanguera-900")
    prepared = PreparedBridge(sc.bridge.build())
    vehicle = sc.vehicle.build()
    lo, hi = road_extent(sc, prepared.bridge.deck_length, vehicle.length)
    profile = sc.road.build_profile(length=hi - lo, x_start=lo, rng=sc.rng("road"))

    def setup(integrator):
        a = sc.with_analysis(integrator=integrator).analysis
        return SpeedSetup.build(prepared, a.to_options(), vehicle, profile, kmh_to_ms(80.0),
                                a.lane())

    return {"direct": setup("newmark"), "modal": setup("modal")}


@pytest.mark.parametrize("path", ["direct", "modal"])
def test_two_threads_give_the_one_thread_record_bit_for_bit(paper_80, counted, path):
    """Reference: the same transient on one thread (the serial kernels). The paper's bridge
    at 80 km/h, 6000 steps from the deck entry (12 time chunks of the direct path, 188
    first-level blocks), recorded on 1 and on 2 threads: every envelope, step of an
    extreme, companion value, rate, history and read-out equal (tolerance 0); the parallel
    kernels ran on 2 threads only (every chunk with two pairs or more: no least work)."""
    run = _record(paper_80[path], 6000)
    with numba_threads(1):
        one = _arrays(run())
    assert counted == {"refine": 0, "chord": 0}
    with numba_threads(2):
        two = _arrays(run())
    assert counted["refine"] > 0 and counted["chord"] > 0
    assert one.keys() == two.keys()
    for name, x in one.items():
        assert np.array_equal(x, two[name], equal_nan=True), name
    assert np.isfinite(one["maximum"]).all() and np.ptp(one["maximum"]) > 0.0


def test_chord_residuals_on_two_threads_equal_one_thread(counted):
    """Reference: the serial kernel. Random states (odd block lengths, a block of one step,
    rows before and after the blocks, a NaN): residuals and columns' largest values equal
    (tolerance 0), from a non-zero starting xmax."""
    rng = np.random.default_rng(3)
    X = rng.normal(size=(300, 17))
    X[150, 4] = np.nan
    bounds = np.array([5, 37, 38, 70, 101, 133, 200, 290], dtype=np.int64)
    xmax0 = np.abs(rng.normal(size=17)) * 2.5
    res = {}
    for n in (1, 2):
        out, xmax = np.empty((bounds.size - 1, 17)), xmax0.copy()
        with numba_threads(n):
            env.chord_residuals(X, bounds, out, xmax)
        res[n] = out, xmax
    assert counted["chord"] == 1
    for a, b in zip(res[1], res[2], strict=True):
        assert np.array_equal(a, b, equal_nan=True)
    assert (res[1][1] > xmax0).any() and (res[1][0] > 0).any()


def test_small_chunks_stay_on_the_calling_thread(monkeypatch):
    """Below the least work (PARALLEL_MIN_ELEMENTS, PARALLEL_MIN_PAIR_COLUMNS) the serial
    kernel runs on 2 threads too; at it, the parallel one."""
    ran = []
    monkeypatch.setattr(env, "_chord_residuals_parallel", lambda *a: ran.append(a[0].size))
    bounds = np.array([0, 32, 64], dtype=np.int64)
    for rows in (65, env.PARALLEL_MIN_ELEMENTS // 8 + 1):
        X = np.ones((rows, 8))
        with numba_threads(2):
            env.chord_residuals(X, bounds, np.empty((2, 8)), np.zeros(8))
    assert ran == [8 * (env.PARALLEL_MIN_ELEMENTS // 8 + 1)]


def test_row_split_balances_the_pairs():
    """Reference: the counts themselves. Rows with 1, 1, 10, 1, 1 pairs (14) in halves: the
    split at row 3 (12 against 2 is the best a contiguous split can do: rows 0-2 hold 12);
    even counts split evenly; more parts than rows leave empty parts, never a lost row."""
    pairs = np.array([[r, 0] for r, c in enumerate([1, 1, 10, 1, 1]) for _ in range(c)],
                     dtype=np.int64)
    assert env.row_split(pairs, 0, pairs.shape[0], 5, 2).tolist() == [0, 3, 5]
    even = np.array([[r, s] for r in range(6) for s in (0, 1)], dtype=np.int64)
    assert env.row_split(even, 0, 12, 6, 2).tolist() == [0, 3, 6]
    assert env.row_split(even, 0, 12, 6, 3).tolist() == [0, 2, 4, 6]
    few = env.row_split(even[:2], 0, 2, 6, 4)
    assert few[0] == 0 and few[-1] == 6 and (np.diff(few) >= 0).all()
