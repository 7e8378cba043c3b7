"""The recorded modal transient (compiled recurrence, exact envelopes by branch and bound)
against the implementation it replaced, kept in ``modal_reference.py`` (every output
evaluated at every step, the modes integrated by ``scipy.signal.lfilter``), and, with every
mode kept and Newmark's rule per mode, against direct Newmark on the full model.

Tolerance 1e-10 of each quantity's largest magnitude (measured: ~1e-12, the round-off of
two recurrences and of dot products in another order); the steps of the extremes equal.
"""

import numpy as np
import pytest
import scipy.sparse as sp
from modal_reference import run_recorded as reference_run

from bridgedyn.solvers import modal_transient
from bridgedyn.solvers.modal import modal
from bridgedyn.solvers.modal_superposition import ModalSuperposition
from bridgedyn.solvers.newmark import Newmark
from bridgedyn.solvers.recorder import OutputRecorder

TOL = 1e-10


class _Readout:
    """A step read-out: rows (n_t, k) and weights (n_t, k, q)."""

    def __init__(self, rows, weights):
        self.rows, self.weights = rows, weights


def _system(n=48, seed=0):
    """A random sparse SPD chain-like structure (K [kN/m], M [t])."""
    rng = np.random.default_rng(seed)
    main = rng.uniform(2.0, 4.0, n) * 1e4
    off = -rng.uniform(0.5, 1.0, n - 1) * 1e4
    K = sp.diags([main, off, off], [0, -1, 1]).tocsc()
    A = sp.random(n, n, density=0.05, random_state=seed)
    K = (K + 1e3 * (A @ A.T)).tocsc()
    M = sp.diags(rng.uniform(1.0, 2.0, n)).tocsc()
    return K, M


def _moving_load(n, n_t, seed=1):
    """A load moving over the DOFs, two loaded DOFs per step (lever rule), varying in time
    (kN), zero at the start: the pattern of a vehicle crossing the deck."""
    rng = np.random.default_rng(seed)
    pos = np.linspace(0.0, n - 1.001, n_t)
    i = pos.astype(int)
    w = pos - i
    f = 100.0 * (1.0 + 0.3 * np.sin(np.linspace(0, 40, n_t))) * (np.arange(n_t) > 5)
    rows = np.concatenate([i, i + 1])
    cols = np.concatenate([np.arange(n_t)] * 2)
    vals = np.concatenate([(1 - w) * f, w * f]) * rng.choice([1.0, 1.0], 2 * n_t)
    return sp.csc_matrix((vals, (rows, cols)), shape=(n, n_t))


def _recorder(n, n_t, seed=2, nan_row=False):
    """Fixed outputs (sparse rows of 1-3 DOFs, one identically zero row), histories, rates,
    companions and a read-out of two rows that follow the load."""
    rng = np.random.default_rng(seed)
    n_out = 40
    O = sp.random(n_out, n, density=0.05, random_state=seed, format="lil")
    O[5, :] = 0.0                           # an output that stays 0: every step ties
    O[7, 3] = 1.0
    O = O.tocsr()
    if nan_row:
        O = O.tolil()
        O[9, 2] = np.nan
        O = O.tocsr()
    comp = np.arange(n_out)
    comp[10:15], comp[15:20] = np.arange(15, 20), np.arange(10, 15)
    pos = np.linspace(0.0, n - 1.001, n_t).astype(int)
    rows = np.column_stack([pos, pos + 1])
    weights = rng.uniform(0.5, 1.0, (n_t, 2, 2))
    return OutputRecorder(O, [0, 7, 21], [_Readout(rows, weights)], n_t,
                          rate_rows=np.arange(0, 30, 2), rate_history=[1, 4], companions=comp)


def _assert_same(new, ref, tol=TOL, rates=True):
    def close(a, b):
        a, b = np.asarray(a, float), np.asarray(b, float)
        scale = np.nanmax(np.abs(b[np.isfinite(b)])) if np.isfinite(b).any() else 1.0
        both = np.isfinite(a) & np.isfinite(b)
        assert np.array_equal(np.isfinite(a), np.isfinite(b))
        assert np.array_equal(np.isnan(a), np.isnan(b))
        assert np.abs(a[both] - b[both]).max(initial=0.0) <= tol * max(scale, 1e-300)

    close(new.maximum, ref.maximum)
    close(new.minimum, ref.minimum)
    close(new.history, ref.history)
    for a, b in zip(new.readouts, ref.readouts, strict=True):
        close(a, b)
    pairs = [(new.extremes, ref.extremes)] + ([(new.rates, ref.rates)] if rates else [])
    for e, f in pairs:
        close(e.maximum, f.maximum)
        close(e.minimum, f.minimum)
        np.testing.assert_array_equal(e.step_of_maximum, f.step_of_maximum)
        np.testing.assert_array_equal(e.step_of_minimum, f.step_of_minimum)
        close(e.companion_at_maximum, f.companion_at_maximum)
        close(e.companion_at_minimum, f.companion_at_minimum)
    if rates:
        close(new.rate_history, ref.rate_history)


@pytest.fixture(scope="module")
def problem():
    K, M = _system()
    md = modal(K, M, 14)
    n_t = 3100                              # 96 first-level blocks, a short last one
    return K, M, md, _moving_load(K.shape[0], n_t), n_t


@pytest.mark.parametrize("lag", [None, 0.0])
def test_truncated_modes_with_correction_equal_the_reference(problem, lag):
    """14 of 48 modes, Rayleigh damping, the static correction with its lag (a1) and
    without (0): envelopes, their steps and companions, histories, accelerations and the
    read-out equal the former full evaluation (modal_reference.py) to 1e-10."""
    K, M, md, F, n_t = problem
    ms = ModalSuperposition(K, M, md, (0.4, 2e-3), 2e-3, static_lag=lag)
    _assert_same(ms.run_recorded(F, _recorder(K.shape[0], n_t)),
                 reference_run(ms, F, _recorder(K.shape[0], n_t)))


def test_states_recomputed_in_the_second_pass_give_the_same_record(problem, monkeypatch):
    """Without room to keep or hold the states (KEEP_BYTES = HOLD_BYTES = 0) the second
    pass runs the recurrence again in one pass: the same record (1e-13; the numbers are
    the same)."""
    K, M, md, F, n_t = problem
    ms = ModalSuperposition(K, M, md, (0.4, 2e-3), 2e-3)
    kept = ms.run_recorded(F, _recorder(K.shape[0], n_t))
    monkeypatch.setattr(modal_transient, "KEEP_BYTES", 0)
    monkeypatch.setattr(modal_transient, "HOLD_BYTES", 0)
    again = ms.run_recorded(F, _recorder(K.shape[0], n_t))
    _assert_same(again, kept, tol=1e-13)


def test_non_finite_outputs_stay_as_the_reference_has_them(problem):
    """An output with a NaN coefficient (an unsupported output of an imported bridge) is
    NaN in the envelopes exactly as before; the others are unaffected."""
    K, M, md, F, n_t = problem
    ms = ModalSuperposition(K, M, md, 0.02, 2e-3)
    new = ms.run_recorded(F, _recorder(K.shape[0], n_t, nan_row=True))
    ref = reference_run(ms, F, _recorder(K.shape[0], n_t, nan_row=True))
    assert np.isnan(new.maximum[9])
    _assert_same(new, ref)


def test_every_mode_with_newmarks_rule_is_direct_newmark(problem):
    """Every mode, ``recurrence="newmark"``, no correction (the exact direct path): the
    record equals the reference, and its displacement outputs (envelopes with their steps,
    histories, read-out) equal direct Newmark on the full model (:class:`Newmark`,
    Rayleigh C) to 1e-9 (Newmark is linear: the same scheme in the modal basis)."""
    K, M, _, F, n_t = problem
    n = K.shape[0]
    md = modal(K, M, n)
    a0, a1 = 0.4, 2e-3
    ms = ModalSuperposition(K, M, md, (a0, a1), 2e-3, static_correction=False,
                            recurrence="newmark")
    new = ms.run_recorded(F, _recorder(n, n_t))
    _assert_same(new, reference_run(ms, F, _recorder(n, n_t)))
    direct = Newmark(M, a0 * M + a1 * K, K, 2e-3).run_recorded(F, _recorder(n, n_t))
    _assert_same(new, direct, tol=1e-9, rates=False)
    # With the accelerations as Newmark records them (the second difference of the
    # displacements), the whole record is the direct one, accelerations included.
    ms2 = ModalSuperposition(K, M, md, (a0, a1), 2e-3, static_correction=False,
                             recurrence="newmark", rates="second difference")
    _assert_same(ms2.run_recorded(F, _recorder(n, n_t)), direct, tol=1e-9)


def test_second_difference_rates_without_kept_states(problem, monkeypatch):
    """The second difference across chunk boundaries (states recomputed, short chunks)
    equals the one of kept states (1e-13)."""
    K, M, md, F, n_t = problem
    ms = ModalSuperposition(K, M, md, (0.4, 2e-3), 2e-3, rates="second difference")
    kept = ms.run_recorded(F, _recorder(K.shape[0], n_t))
    monkeypatch.setattr(modal_transient, "KEEP_BYTES", 0)
    monkeypatch.setattr(modal_transient, "HOLD_BYTES", 0)
    monkeypatch.setattr(modal_transient, "CHUNK_STEPS", 512)
    _assert_same(ms.run_recorded(F, _recorder(K.shape[0], n_t)), kept, tol=1e-13)


def test_the_refinement_recomputes_only_the_chunks_it_needs(problem, monkeypatch):
    """Without kept states, the refinement pass runs the recurrence again only over the
    chunks with blocks to refine, each from the state the first pass kept at its start: a
    load that leaves the structure halfway (free decay after it) leaves chunks out, and the
    record is the kept one (1e-13: the same numbers) and the reference's (1e-10)."""
    K, M, md, F, n_t = problem
    F = sp.csc_matrix(F.multiply((np.arange(n_t) < n_t // 2)[None, :]))
    ms = ModalSuperposition(K, M, md, (0.4, 2e-3), 2e-3)
    kept = ms.run_recorded(F, _recorder(K.shape[0], n_t))
    calls = []
    recurrence = modal_transient.modal_recurrence

    def counted(*args):
        calls.append(args[7])                       # the chunk's first step
        recurrence(*args)

    monkeypatch.setattr(modal_transient, "KEEP_BYTES", 0)
    monkeypatch.setattr(modal_transient, "HOLD_BYTES", 0)
    monkeypatch.setattr(modal_transient, "CHUNK_STEPS", 256)
    monkeypatch.setattr(modal_transient, "modal_recurrence", counted)
    again = ms.run_recorded(F, _recorder(K.shape[0], n_t))
    n_chunks = -(-(n_t - 1) // 256)
    assert len(calls) < 2 * n_chunks                # the first pass, then fewer chunks
    assert len(calls) > n_chunks                    # ... but some refinement ran
    _assert_same(again, kept, tol=1e-13)
    _assert_same(again, reference_run(ms, F, _recorder(K.shape[0], n_t)))


@pytest.mark.parametrize("rates", ["modal", "second difference"])
def test_chunks_held_by_the_first_pass_are_not_computed_again(problem, monkeypatch,
                                                            rates):
    """Without kept states (KEEP_BYTES = 0) but room to hold chunks (HOLD_BYTES), the first
    pass holds the chunks it computes and the refinement pass takes them instead of
    running the recurrence again: fewer recurrence calls than without room, and
    the record is the kept one (1e-13: the same numbers), second differences computed
    late (chunks held without them) included."""
    K, M, md, F, n_t = problem
    ms = ModalSuperposition(K, M, md, (0.4, 2e-3), 2e-3, rates=rates)
    kept = ms.run_recorded(F, _recorder(K.shape[0], n_t))
    recurrence = modal_transient.modal_recurrence
    monkeypatch.setattr(modal_transient, "CHUNK_STEPS", 256)
    monkeypatch.setattr(modal_transient, "KEEP_BYTES", 0)
    counts = []
    for room in (0, 4 * ms.omega.size * n_t * 8):
        calls = []

        def counted(*args, calls=calls):
            calls.append(args[7])
            recurrence(*args)

        monkeypatch.setattr(modal_transient, "HOLD_BYTES", room)
        monkeypatch.setattr(modal_transient, "modal_recurrence", counted)
        _assert_same(ms.run_recorded(F, _recorder(K.shape[0], n_t)), kept, tol=1e-13)
        counts.append(len(calls))
    n_chunks = -(-(n_t - 1) // 256)
    assert counts[1] < counts[0]
    assert counts[1] == n_chunks                    # room for all: the first pass only


def test_second_difference_kernel_is_the_recorders_second_difference():
    """The compiled second difference of a chunked history (the complete modal path's
    accelerations) equals :class:`SecondDifference` (the banded Newmark's) bit for bit:
    the same operations in the same order, chunk boundaries and the last step's backward
    difference included."""
    from bridgedyn.solvers.modal_kernels import second_difference
    from bridgedyn.solvers.recorder import SecondDifference

    rng = np.random.default_rng(3)
    n_t, m, h = 1000, 7, 1.3e-3
    Q = np.cumsum(rng.normal(size=(n_t, m)), axis=0)
    ref = SecondDifference(h)
    parts = [ref.push(0, Q[:400].T)[1], ref.push(400, Q[400:].T)[1], ref.finish()[1]]
    expected = np.concatenate(parts, axis=1).T
    got = np.empty((n_t, m))
    for t0, t1 in ((0, 300), (300, 640), (640, n_t - 1)):   # as the transient's chunks
        rows = t1 - t0 + 1
        R = np.empty((rows, m))
        second_difference(Q[t0:min(t1 + 1, n_t - 1) + 1], Q[max(t0 - 1, 0)], t0, rows, n_t,
                          h * h, R)
        got[t0:t0 + rows] = R
    np.testing.assert_array_equal(got, expected)


def test_selection_kernels_equal_the_numpy_selection():
    """The compiled block-end extremes and pair selection equal the vectorised numpy
    expressions (the same values and first steps; the same pairs in the same order; a bound
    equal to the threshold is taken only up to the threshold's first step)."""
    from bridgedyn.solvers import envelope as env

    rng = np.random.default_rng(4)
    n_b, n_out = 37, 23
    E1, D1 = rng.normal(size=(n_b + 1, n_out)), rng.uniform(0, 0.3, (n_b, n_out))
    E1[[3, 9, 20], 5] = E1[:, 5].max()                # a maximum attained three times
    tol = rng.uniform(0, 1e-3, n_out)
    dense = np.zeros(n_out, dtype=bool)
    dense[[2, 11]] = True
    ends = np.arange(n_b + 1) * 8
    top, steps = env.block_end_extremes(E1, ends)
    np.testing.assert_array_equal(top, np.column_stack([E1.max(axis=0), -E1.min(axis=0)]))
    np.testing.assert_array_equal(steps, ends[np.column_stack([E1.argmax(axis=0),
                                                               E1.argmin(axis=0)])])
    assert steps[5, 0] == ends[3]
    # Ties: blocks 5 and 30 of row 3 with the same bound, the threshold, first attained
    # at the step ends[20], between them.
    E1[[30, 31], 3], D1[30, 3] = E1[[5, 6], 3], D1[5, 3]
    hi = np.maximum(E1[:-1], E1[1:]) + D1 + tol
    lo = np.minimum(E1[:-1], E1[1:]) - D1 - tol
    ub = np.stack([hi, -lo], axis=2)
    thr = top + rng.uniform(-0.2, 0.2, (n_out, 2))
    tie = rng.integers(0, 8 * n_b, (n_out, 2))
    thr[3, 0], tie[3, 0] = ub[5, 3, 0], ends[20]
    pairs, ptr = env.select_pairs(E1, D1, tol, dense, thr, tie, ends)
    mask = (ub > thr[None]) | ((ub == thr[None]) & (ends[:-1, None, None] <= tie[None]))
    mask[:, dense] = False
    assert mask[5, 3, 0] and not mask[30, 3, 0]
    blocks, r, s = np.nonzero(mask)
    np.testing.assert_array_equal(pairs, np.column_stack([r, s]))
    np.testing.assert_array_equal(ptr, np.searchsorted(blocks, np.arange(n_b + 1)))


@pytest.mark.parametrize("n_t", [1, 2, 3, 257, 513])
def test_short_runs_equal_the_reference(problem, n_t):
    """Runs of 1, 2, 3 steps and of one or two first-level blocks and a step: the same
    record as the reference (1e-10)."""
    K, M, md, _, _ = problem
    F = _moving_load(K.shape[0], n_t)
    F = F + sp.csc_matrix(([50.0], ([4], [0])), shape=F.shape)     # a load at step 0 too
    ms = ModalSuperposition(K, M, md, (0.4, 2e-3), 2e-3)
    _assert_same(ms.run_recorded(F, _recorder(K.shape[0], n_t)),
                 reference_run(ms, F, _recorder(K.shape[0], n_t)))


def test_straight_beam_example_equals_the_reference():
    """The straight-beam example's first bridge transient (the truck's rigid-deck forces,
    12 modes with the correction, its real outputs: every deck node, station, support and
    bearing, with companions and eq. 9's read-outs): the same record as the reference."""
    from bridgedyn.coupling import PreparedBridge, SpeedSetup
    from bridgedyn.inputs.scenario import load_scenario

    sc = load_scenario("straight-beam").with_analysis(integrator="modal")
    prepared = PreparedBridge(sc.bridge.build())
    a = sc.analysis
    profile = sc.road.build_profile(length=120.0, x_start=-60.0, rng=sc.rng("road"))
    setup = SpeedSetup.build(prepared, a.to_options(), sc.vehicle.build(), profile,
                             a.speeds_kmh[0] / 3.6, a.lane())
    veh = setup.vehicle_response(setup.road)
    g = setup.traffic_deck_forces(veh.contact_forces)
    F = setup.traffic_load(veh.contact_forces, g)
    ms = setup.integrator
    new = ms.run_recorded(F, setup.outputs.recorder(F.shape[1], setup.readouts))
    ref = reference_run(ms, F, setup.outputs.recorder(F.shape[1], setup.readouts))
    _assert_same(new, ref)


def test_time_major_running_extremes_equal_the_row_major_ones():
    """:meth:`_RunningExtremes.update_steps` (time-major chunks, compiled) keeps the same
    envelopes, first steps and companion values as :meth:`update` (numpy's argmax /
    argmin), ties (a constant row) and NaN rows (as numpy: the first NaN) included."""
    from bridgedyn.solvers.recorder import _RunningExtremes

    rng = np.random.default_rng(5)
    Y = rng.normal(size=(700, 13))
    Y[100:, 3], Y[0, 5], Y[:, 7] = np.nan, np.nan, 1.0
    comp = rng.integers(0, 13, 13)
    a, b = _RunningExtremes(13, comp), _RunningExtremes(13, comp)
    for k in range(3):
        Z = Y + 0.3 * k * rng.normal(size=Y.shape)
        a.update(k * 700, Z.T)
        b.update_steps(k * 700, Z)
    for x, y in zip(a.result().__dict__.values(), b.result().__dict__.values(), strict=True):
        np.testing.assert_array_equal(x, y)


def test_single_precision_chord_bounds_never_fall_below_the_exact_product():
    """The first pass's chord bounds (single precision, factors rounded up, widened,
    :meth:`_Search._chord_bounds`) are at least the exact ``res @ |A|ᵀ`` (``math.fsum`` of
    each row's products, exact to one rounding) and at most 2⁻⁷ above it, for magnitudes
    from the subnormal range to 1e30, a zero row staying exactly zero."""
    import math
    from types import SimpleNamespace

    rng = np.random.default_rng(7)
    m, n_b = 300, 9
    A = rng.normal(size=(6, m)) * 10.0 ** rng.uniform(-30, 6, (6, m))
    A[2] = 0.0
    A[4, :150] = 1e-40                                    # subnormal in single precision
    res = rng.uniform(0, 1, (n_b, m)) * 10.0 ** rng.uniform(-44, 20, (n_b, m))
    res[3] = 0.0
    maps = modal_transient.OutputMaps(A, None, None)
    out = np.empty((n_b, A.shape[0]))
    modal_transient._Search._chord_bounds(SimpleNamespace(maps=maps), res, out, 1)
    exact = np.array([[math.fsum(res[b] * np.abs(A[r])) for r in range(A.shape[0])]
                      for b in range(n_b)])
    assert (out >= exact).all()
    assert (out <= exact * (1 + 2.0 ** -7) + maps.floor[None]).all()
    assert (out[:, 2] == 0.0).all() and (out[3] == maps.floor).all()
    # Many terms of one size: the single-precision sums' own round-off (without the
    # widening, 13 of these 800 bounds fall up to 8e-8 below the exact product).
    A, res = rng.uniform(0.5, 1, (40, 3000)), rng.uniform(0.5, 1, (20, 3000))
    maps = modal_transient.OutputMaps(A, None, None)
    out = np.empty((20, 40))
    modal_transient._Search._chord_bounds(SimpleNamespace(maps=maps), res, out, 1)
    exact = np.array([[math.fsum(res[b] * A[r]) for r in range(40)] for b in range(20)])
    assert (out >= exact).all() and (out <= exact * (1 + 2.0 ** -7)).all()
    # Beyond single precision's range (a residual of 1e39 beside zero coefficients: inf × 0
    # would be NaN): the double-precision product, exact as in double.
    A = np.zeros((3, 4))
    A[0, 0], A[1, 1:] = 2.0, 1.0
    res = np.array([[1e39, 1.0, 0.0, 3.0]])
    maps = modal_transient.OutputMaps(A, None, None)
    out = np.empty((1, 3))
    modal_transient._Search._chord_bounds(SimpleNamespace(maps=maps), res, out, 1)
    np.testing.assert_array_equal(out, [[2e39, 4.0, 0.0]])


def test_block_products_gathered_over_chunks_give_the_same_record(problem, monkeypatch):
    """The first pass's end values and chord bounds computed chunk by chunk
    (STAGE_BLOCKS = 1) and gathered over many chunks (the default) give the same record
    (1e-13: only BLAS's blocking of the products differs), with kept and recomputed
    states."""
    K, M, md, F, n_t = problem
    ms = ModalSuperposition(K, M, md, (0.4, 2e-3), 2e-3)
    monkeypatch.setattr(modal_transient, "CHUNK_STEPS", 256)
    for keep in (modal_transient.KEEP_BYTES, 0):
        monkeypatch.setattr(modal_transient, "KEEP_BYTES", keep)
        monkeypatch.setattr(modal_transient, "STAGE_BLOCKS", 1)
        alone = ms.run_recorded(F, _recorder(K.shape[0], n_t))
        # 128: one flush at the end (97 blocks); 20 and 3: flushes within the run, of
        # gatherings that do not divide a chunk's 8 blocks (the lag's share after each).
        for stage in (128, 20, 3):
            monkeypatch.setattr(modal_transient, "STAGE_BLOCKS", stage)
            gathered = ms.run_recorded(F, _recorder(K.shape[0], n_t))
            _assert_same(gathered, alone, tol=1e-13)
