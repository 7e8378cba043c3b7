"""The run's threads (bridgedyn.threads) and the modal transient on two of them.

The kernels split independent work (modes of the recurrence, steps of the read-outs and
second differences), so two threads give the one-thread numbers bit for bit: the
references are the serial kernels and the one-thread transient (tolerance 0, exact
equality). The dense products split between threads change OpenBLAS's blocking and so
their round-off (~1e-16 of each product), which the whole transient shows at 1e-13 of each
quantity's largest value (test_modal_transient's TOL, 1e-10, as the margin).

The suite runs one thread per process (conftest.py); these tests ask for 2 explicitly.
"""

import os
import threading
import warnings

import numba
import numpy as np
import pytest
import scipy.sparse as sp
from test_modal_transient import _assert_same, _moving_load, _recorder, _system
from threadpoolctl import threadpool_info

from bridgedyn import threads as th
from bridgedyn.cli import main
from bridgedyn.errors import InputError
from bridgedyn.inputs.scenario import load_scenario
from bridgedyn.run import run_scenario
from bridgedyn.solvers import modal_kernels as mk
from bridgedyn.solvers import modal_transient
from bridgedyn.solvers.modal import modal
from bridgedyn.solvers.modal_superposition import ModalSuperposition
from bridgedyn.threads import SINGLE_THREAD_ENV

TWO = 2
needs_two = pytest.mark.skipif(th.max_threads() < TWO, reason="numba has fewer than 2 threads")


@pytest.fixture
def two_threads():
    with th.numba_threads(TWO):
        yield


def _blas() -> list[int]:
    return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]


# ------------------------------------------------------------------------- thread policy
@numba.njit(parallel=True)
def _thread_ids(n):
    ids = np.empty(n, dtype=np.int64)
    for i in numba.prange(n):
        ids[i] = numba.get_thread_id()
    return ids


@needs_two
def test_numba_runs_two_threads_under_one_omp_thread(two_threads):
    """The package's OMP_NUM_THREADS=1 (conftest: limit_blas_threads) limits BLAS/OpenMP
    libraries, not numba's own pool: a parallel loop on 2 threads runs on 2 distinct threads
    (static schedule: each takes its half of the iterations)."""
    assert os.environ.get("OMP_NUM_THREADS") == "1"
    assert set(_thread_ids(64).tolist()) == {0, 1}
    with th.numba_threads(1):      # the package's kernels then take their serial path
        assert th.kernel_threads() == 1


def test_run_threads_default_is_one_thread(monkeypatch):
    """More threads are asked for, not taken: two were slower than one on a machine with other
    work (th.DEFAULT_THREADS's measured reason)."""
    monkeypatch.delenv(th.THREADS_ENV, raising=False)
    assert th.run_threads() == th.DEFAULT_THREADS == 1


@needs_two
def test_run_threads_takes_the_environment_variable(monkeypatch):
    monkeypatch.setenv(th.THREADS_ENV, " 2 ")
    assert th.run_threads() == 2
    monkeypatch.setenv(th.THREADS_ENV, "1")
    assert th.run_threads() == 1


@pytest.mark.parametrize("text", ["0", "-1", "two", "1.5", "", "100000"])
def test_a_bad_environment_variable_is_an_input_error_naming_it(monkeypatch, text):
    monkeypatch.setenv(th.THREADS_ENV, text)
    with pytest.raises(InputError) as e:
        th.run_threads()
    assert e.value.field == th.THREADS_ENV and "whole number of threads" in e.value.allowed


@pytest.mark.parametrize("value", [0, -2, 1.5, True, None, "x", 10 ** 6, float("inf"),
                                   float("nan")])
def test_check_threads_refuses_what_is_not_a_thread_count(value):
    with pytest.raises(InputError) as e:
        th.check_threads("threads", value)
    assert e.value.field == "threads"


def test_check_threads_accepts_a_whole_count():
    assert th.check_threads("threads", 1) == 1
    assert th.check_threads("threads", np.int64(1)) == 1
    assert th.check_threads("threads", 1.0) == 1


@needs_two
def test_numba_threads_are_restored_after_the_block():
    before = numba.get_num_threads()
    with th.numba_threads(TWO):
        assert numba.get_num_threads() == TWO
    assert numba.get_num_threads() == before


@needs_two
def test_blas_threads_nest_and_concurrent_blocks_take_the_largest():
    """One thread outside (conftest); a block sets its count, an inner one its own until it
    ends; a block in another thread at the same time: the larger of the two; the count from
    before comes back after the last."""
    before = _blas()
    with th.blas_threads(2):
        assert set(_blas()) == {2}
        with th.blas_threads(1):
            assert set(_blas()) == {1}
        assert set(_blas()) == {2}
    assert _blas() == before
    entered, leave = threading.Event(), threading.Event()

    def other():
        with th.blas_threads(2):
            entered.set()
            leave.wait(10)

    worker = threading.Thread(target=other)
    with th.blas_threads(1):
        worker.start()
        entered.wait(10)
        assert set(_blas()) == {2}
        leave.set()
        worker.join(10)
        assert set(_blas()) == {1}
    assert _blas() == before


@needs_two
@pytest.mark.filterwarnings("ignore::DeprecationWarning")     # fork() of a threaded process
def test_a_process_forked_after_the_threads_started_runs_one_thread(system):
    """GNU OpenMP (numba's "omp" layer) is not fork-safe: numba terminates a forked child
    that starts a parallel loop. A child forked after the threads started takes one thread
    (run_threads, kernel_threads), refuses more, and runs the transient (serial kernels) to
    the parent's record bit for bit (exit status 0: every check passed in the child)."""
    with th.numba_threads(TWO):
        _thread_ids(8)                           # the threads have started
        parent = _run(system, 14, "modal")
        pid = os.fork()
        if pid == 0:                             # the child: report by the exit status
            code = 1
            try:
                assert th.forked_after_threads() and th.kernel_threads() == 1
                os.environ[th.THREADS_ENV] = str(TWO)      # the parent's setting: not here
                with warnings.catch_warnings(record=True) as said:
                    warnings.simplefilter("always")
                    assert th.run_threads() == 1
                assert any("not followed" in str(w.message) for w in said)   # not silent
                try:
                    th.check_threads("threads", TWO)
                except InputError:
                    child = _run(system, 14, "modal")
                    _assert_same(child, parent, tol=0.0)
                    code = 0
            finally:
                os._exit(code)
        _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0
    assert not th.forked_after_threads()


# ------------------------------------------------------------------------ kernels exact
def _load(n, n_t, seed=5):
    return sp.random(n, n_t, density=6 / n, format="csc", random_state=seed)


@pytest.mark.parametrize("m, blocks", [(37, 2), (300, 2), (301, 3), (64, 7), (5, 2)])
@pytest.mark.parametrize("given", [False, True])
def test_parallel_recurrence_is_the_serial_one_bit_for_bit(two_threads, m, blocks, given):
    """Every mode's states, rates and final state equal the serial kernel's exactly, for
    mode counts that do not divide into the blocks (ALIGN) and more blocks than threads."""
    rng = np.random.default_rng(m)
    n, c, t0 = 40, 333, 17
    coef = rng.standard_normal((10, m)) * 0.3
    phi = rng.standard_normal((n, m))
    F = _load(n, t0 + c + 1)
    args = (F.indptr.astype(np.int64), F.indices.astype(np.int64), F.data)
    p = rng.standard_normal((c, m)) if given else np.zeros((0, m))
    out = []
    for kernel, extra in ((mk.modal_recurrence, ()), (mk.modal_recurrence_parallel, (blocks,))):
        state = np.random.default_rng(9).standard_normal((3, m))
        Q, Qd, A = (np.empty((c, m)) for _ in range(3))
        kernel(coef, p, phi, *args, state, t0, Q, Qd, A, *extra)
        out.append((Q, Qd, A, state))
    for a, b in zip(*out, strict=True):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("m, blocks", [(37, 2), (300, 2), (601, 3)])
def test_parallel_recurrence_two_steps_at_a_time_is_the_serial_one(two_threads, m, blocks):
    """Each load on the same DOFs for three steps (the steps advanced two at a time where
    they share them) and mode blocks of the threads and of REC_BLOCK that do not coincide:
    q and the final state equal the serial kernel's exactly."""
    rng = np.random.default_rng(m)
    n, c, t0 = 40, 333, 17
    coef = rng.standard_normal((10, m)) * 0.3
    phi = rng.standard_normal((n, m))
    F = sp.csc_matrix(np.repeat(_load(n, t0 + c + 1).toarray(), 3, axis=1)[:, :t0 + c + 1])
    args = (F.indptr.astype(np.int64), F.indices.astype(np.int64), F.data)
    none = np.zeros((0, m))
    out = []
    for kernel, extra in ((mk.modal_recurrence, ()), (mk.modal_recurrence_parallel, (blocks,))):
        state = np.random.default_rng(9).standard_normal((3, m))
        Q = np.empty((c, m))
        kernel(coef, none, phi, *args, state, t0, Q, none, none, *extra)
        out.append((Q, state))
    for a, b in zip(*out, strict=True):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("t_start, rows", [(0, 299), (100, 300), (700, 300)])
def test_parallel_second_difference_is_the_serial_one_bit_for_bit(two_threads, t_start, rows):
    """Middle chunks (a next step for each) and the run's last (backward difference)."""
    rng = np.random.default_rng(1)
    n_t, m = 1000, 45
    Q = rng.standard_normal((300, m))
    before = rng.standard_normal(m)
    R1, R2 = np.full((300, m), np.nan), np.full((300, m), np.nan)
    mk.second_difference(Q, before, t_start, rows, n_t, 4e-6, R1)
    mk.second_difference_parallel(Q, before, t_start, rows, n_t, 4e-6, R2, 3)
    np.testing.assert_array_equal(R1, R2)


@pytest.mark.parametrize("correct", [False, True])
def test_parallel_readouts_are_the_serial_ones_bit_for_bit(two_threads, correct):
    rng = np.random.default_rng(2)
    m, n, n_d, n_t, c, t0 = 133, 30, 20, 900, 401, 250
    F = _load(n, n_t)
    Q = rng.standard_normal((c, m))
    phi_D = rng.standard_normal((n_d, m))
    pos = rng.integers(0, n_d, (n_t, 3)).astype(np.int64)
    W = rng.standard_normal((n_t, 3, 2))
    R = rng.standard_normal((n_d, n)) if correct else np.zeros((0, 0))
    args = (R, F.indptr.astype(np.int64), F.indices.astype(np.int64), F.data)
    out1, out2 = np.zeros((2, n_t)), np.zeros((2, n_t))
    mk.readouts(Q, t0, phi_D, pos, W, *args, out1)
    mk.readouts_parallel(Q, t0, phi_D, pos, W, *args, out2, 2)
    np.testing.assert_array_equal(out1, out2)


@pytest.mark.parametrize("n, blocks, align", [(0, 2, 8), (5, 2, 8), (17, 2, 8), (1404, 2, 8),
                                              (100, 7, 1), (3, 4, 1)])
def test_thread_blocks_cover_the_range_aligned(n, blocks, align):
    b = mk.thread_blocks(n, blocks, align)
    assert b[0] == 0 and b[-1] == n and (np.diff(b) >= 0).all()
    assert 1 <= b.size - 1 <= blocks
    assert (b[:-1] % align == 0).all()


# -------------------------------------------------------------------- the whole transient
@pytest.fixture(scope="module")
def system():
    K, M = _system()
    n_t = 3100
    return K, M, _moving_load(K.shape[0], n_t), n_t


def _run(system, n_modes, rates):
    K, M, F, n_t = system
    ms = ModalSuperposition(K, M, modal(K, M, n_modes), (0.4, 2e-3), 2e-3, rates=rates)
    return ms.run_recorded(F, _recorder(K.shape[0], n_t))


@needs_two
@pytest.mark.parametrize("n_modes, rates", [(48, "modal"), (48, "second difference"),
                                            (14, "modal")])
def test_two_threads_give_the_one_thread_record(system, monkeypatch, n_modes, rates):
    """Every mode (48) or 14 with the static correction's lag, the refinement recomputing
    its chunks (KEEP_BYTES = HOLD_BYTES = 0) and every kernel call on the threads
    (PARALLEL_WORK = 0): with the dense products whole the record (envelopes, steps,
    companions, histories, rates, read-outs) is the one-thread record bit for bit; with them
    split (every product, SPLIT_WORK = 0) it is within 1e-13 of each quantity's largest
    value (OpenBLAS's round-off by the pieces' shapes) and the steps of the extremes are
    the same."""
    one = _run(system, n_modes, rates)
    monkeypatch.setattr(modal_transient, "KEEP_BYTES", 0)
    monkeypatch.setattr(modal_transient, "HOLD_BYTES", 0)
    monkeypatch.setattr(modal_transient, "PARALLEL_WORK", 0)
    calls = []
    kernels = {name: getattr(modal_transient, name)
               for name in ("modal_recurrence_parallel", "readouts_parallel",
                            "second_difference_parallel", "lag_level1_parallel")}

    def counted(name):
        def call(*args):
            calls.append(name)
            kernels[name](*args)
        return call

    for name in kernels:
        monkeypatch.setattr(modal_transient, name, counted(name))
    with th.numba_threads(TWO):
        monkeypatch.setattr(modal_transient, "SPLIT_WORK", 2 ** 62)
        whole = _run(system, n_modes, rates)
        monkeypatch.setattr(modal_transient, "SPLIT_WORK", 0)
        monkeypatch.setattr(modal_transient, "SPLIT_ALIGN", 8)
        split = _run(system, n_modes, rates)
    used = {"modal_recurrence_parallel", "readouts_parallel",
            "second_difference_parallel" if rates == "second difference" else
            "lag_level1_parallel" if n_modes < 48 else "modal_recurrence_parallel"}
    assert used <= set(calls)
    _assert_same(whole, one, tol=0.0)
    _assert_same(split, one, tol=1e-13)


@pytest.mark.parametrize("shape", [(700, 300, 50), (20, 300, 700), (5, 7, 3)])
def test_dense_product_split_is_the_product(shape):
    """Split by its larger side (rows, columns) or whole (too small, or one thread): the
    product to 1e-14 of its largest value (numpy's, one BLAS call), exact on one thread."""
    r, k, c = shape
    rng = np.random.default_rng(r)
    X, A = rng.standard_normal((r, k)), rng.standard_normal((c, k))
    ref = X @ A.T
    for threads, work in ((1, 0), (2, 0), (2, 2 ** 62), (3, 0)):
        out = np.full((r, c), np.nan)
        orig = modal_transient.SPLIT_WORK
        modal_transient.SPLIT_WORK = work
        try:
            modal_transient.dense_product(X, A.T, out, threads)
        finally:
            modal_transient.SPLIT_WORK = orig
        if threads == 1 or work:
            np.testing.assert_array_equal(out, ref)
        else:
            np.testing.assert_allclose(out, ref, rtol=0, atol=1e-14 * np.abs(ref).max())


# ------------------------------------------------------------------ run_scenario and CLI
@needs_two
def test_run_scenario_runs_on_its_threads_and_restores_them():
    """Inside the run (its progress callback) numba has the run's threads and BLAS one;
    after it, both as before; the run equals the one-thread run (1e-12 of each value)."""
    sc = load_scenario("straight-beam").with_speeds([60.0])
    seen = []

    def progress(_event):
        seen.append((numba.get_num_threads(), tuple(_blas())))

    before = (numba.get_num_threads(), _blas())
    one = run_scenario(sc, threads=1)
    two = run_scenario(sc, threads=TWO, progress=progress)
    assert seen and {s[0] for s in seen} == {TWO} and {b for s in seen for b in s[1]} == {1}
    assert (numba.get_num_threads(), _blas()) == before
    for it1, it2 in zip(one.runs[0].iterations, two.runs[0].iterations, strict=True):
        for key in ("contact_forces", "deck_forces", "span_max_displacement"):
            a, b = getattr(it1, key), getattr(it2, key)
            np.testing.assert_allclose(b, a, rtol=0, atol=1e-12 * np.abs(a).max())


@pytest.mark.parametrize("value", [0, 2.5, "two"])
def test_run_scenario_refuses_a_bad_thread_count(value):
    with pytest.raises(InputError) as e:
        run_scenario(load_scenario("straight-beam"), threads=value)
    assert e.value.field == "threads"


@pytest.mark.parametrize("text", ["0", "x", "100000"])
def test_cli_bad_threads_is_one_error_line_and_exit_2(text, tmp_path, capsys):
    status = main(["run", "straight-beam", "--threads", text, "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert status == 2
    assert err.startswith(f"error: --threads = '{text}'") and err.count("\n") == 1
    assert not (tmp_path / "o").exists()


def test_cli_bad_environment_variable_is_one_error_line(monkeypatch, tmp_path, capsys):
    monkeypatch.setenv(th.THREADS_ENV, "many")
    status = main(["run", "straight-beam", "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert status == 2
    assert err.startswith(f"error: {th.THREADS_ENV} = 'many'") and err.count("\n") == 1


def test_the_command_line_runs_one_blas_thread_though_bridgedyn_loads_numpy_first():
    """``import bridgedyn.cli`` loads NumPy (through ``bridgedyn``) before its
    limit_blas_threads call: the thread variables then come too late for NumPy's BLAS, so
    the call sets it to one thread at run time (OpenBLAS's default here: every CPU); a
    user's own OPENBLAS_NUM_THREADS is kept."""
    import subprocess
    import sys

    code = ("import bridgedyn.cli\nfrom threadpoolctl import threadpool_info\n"
            "print(max(i['num_threads'] for i in threadpool_info() if i['user_api'] == 'blas'))")
    env = {k: v for k, v in os.environ.items() if k not in SINGLE_THREAD_ENV}
    one = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, check=True)
    assert one.stdout.strip() == "1"
    if (os.cpu_count() or 1) > 1:
        own = subprocess.run([sys.executable, "-c", code],
                             env={**env, "OPENBLAS_NUM_THREADS": "2"}, capture_output=True,
                             text=True, check=True)
        assert own.stdout.strip() == "2"


def test_solver_callers_outside_a_run_take_the_default_one_thread():
    """The default is applied where the kernels read their count (kernel_threads), not only
    in run_scenario: a caller of the solvers outside any numba_threads block (run_iterative,
    bridgedyn verify, a ModalSuperposition of one's own) gets DEFAULT_THREADS, whatever
    numba's own count is; a block sets it and restores the default after."""
    assert th.kernel_threads() == th.DEFAULT_THREADS == 1
    if th.max_threads() >= TWO:
        with th.numba_threads(TWO):
            assert th.kernel_threads() == TWO
            with th.numba_threads(1):
                assert th.kernel_threads() == 1
            assert th.kernel_threads() == TWO
    assert th.kernel_threads() == 1
