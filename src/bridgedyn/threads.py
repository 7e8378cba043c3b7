"""The threads of a run: one BLAS thread per process by default, the run's own threads inside.

bridgedyn's hot loops are sparse or banded solves and small dense products, which
gain nothing from threaded BLAS; on a small machine shared with other work the
threads compete and a run becomes 5-10 times slower (measured on 2 cores: the 30
modes of the paper's bridge in 0.05 s with one thread, 0.6 s with OpenBLAS's
default under load). The command line and the study workers therefore ask for
one thread (:func:`limit_blas_threads`); a user who sets these variables keeps their own
values.

A run itself (:func:`bridgedyn.run.run_scenario`) uses :func:`run_threads` threads for its
compiled kernels (numba's threads, set per calling thread by :func:`numba_threads`) and for
the modal transient's dense products, split between threads that each call BLAS on one
(:func:`bridgedyn.solvers.modal_transient.dense_product`); BLAS itself stays at one thread
(:func:`blas_threads`): OpenBLAS's own threads spin after each call, and next to numba's
threads on a loaded machine made the transient 3-8x slower than one thread. A study's
workers run one thread each (their parallelism is the workers').
"""

from __future__ import annotations

import os
import sys
import threading
import warnings
from collections.abc import Iterator
from contextlib import contextmanager

from bridgedyn.errors import InputError

#: The thread-count variables of the BLAS/OpenMP libraries NumPy and SciPy may use.
SINGLE_THREAD_ENV: dict[str, str] = {
    "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
    "VECLIB_MAXIMUM_THREADS": "1", "NUMEXPR_NUM_THREADS": "1",
}

#: The environment variable that sets a run's threads (:func:`run_threads`).
THREADS_ENV = "BRIDGEDYN_THREADS"

# numba's threads (its "omp" layer, libgomp) wait passively between parallel loops unless the
# user chose otherwise: libgomp's default spin after each loop took the CPU the run's own
# serial work needed on a loaded machine (the 80 km/h complete-modal transient on 2 threads,
# load 4-5 on 2 cores: 4.7-6.1 s and 3.2-4.0 s CPU spinning, 1.7-2.6 s and 1.5 s CPU
# passive, 1.3-1.4 s on one thread). Read when libgomp loads: numba's first use of threads.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")


def limit_blas_threads() -> None:
    """Default every BLAS thread count to 1 unless the user set it.

    The variables reach the BLAS of NumPy only if it is not loaded yet (and every process
    started later); where NumPy is loaded already (``import bridgedyn`` loads it, so the
    command line's own import comes too late for the variables) its BLAS is set to one
    thread at run time (threadpoolctl), unless the user set a thread count."""
    chosen = any(key in os.environ for key in SINGLE_THREAD_ENV if key != "NUMEXPR_NUM_THREADS")
    for key, value in SINGLE_THREAD_ENV.items():
        os.environ.setdefault(key, value)
    if not chosen and "numpy" in sys.modules:
        from threadpoolctl import threadpool_limits

        threadpool_limits(1, user_api="blas")


def max_threads() -> int:
    """The most threads a run may use: numba's ``NUMBA_NUM_THREADS`` (its pool's size, by
    default the machine's CPUs; ``numba.set_num_threads`` refuses more)."""
    import numba

    return int(numba.config.NUMBA_NUM_THREADS)


def check_threads(field: str, value) -> int:
    """``value`` as a number of threads (an integer 1 .. :func:`max_threads`; 1 in a process
    :func:`forked_after_threads`), else an :class:`InputError` naming ``field``."""
    n = _count(field, value)
    if n > 1 and _fork["after_threads"]:
        raise InputError(field, value, "must be 1 in a process forked after numba's threads "
                         "started (GNU OpenMP is not fork-safe): start processes with 'spawn'")
    return n


def _count(field: str, value) -> int:
    """``value`` as an integer 1 .. :func:`max_threads`, else an InputError naming field."""
    top = max_threads()
    allowed = (f"must be a whole number of threads from 1 to {top} (numba's NUMBA_NUM_THREADS, "
               f"by default this machine's CPUs)")
    if isinstance(value, bool):
        raise InputError(field, value, allowed)
    try:
        n = int(str(value).strip()) if isinstance(value, str) else int(value)
    except (TypeError, ValueError, OverflowError):
        raise InputError(field, value, allowed) from None
    if n != value and not isinstance(value, str):      # 1.5 is not a number of threads
        raise InputError(field, value, allowed)
    if not 1 <= n <= top:
        raise InputError(field, value, allowed)
    return n


_fork = {"after_threads": False}


def _forked() -> None:
    """In a child process: whether the parent had started numba's threads (GNU OpenMP is not
    fork-safe: numba terminates a child that starts a parallel loop then); the BLAS blocks of
    the parent's other threads, which the child has not, dropped."""
    global _blas_lock
    _blas_lock = threading.Lock()
    me = threading.get_ident()
    _blas_state["asked"] = {k: v for k, v in _blas_state["asked"].items() if k == me}
    # numba's record that it launched its threads (unknown: assume it did), and on which
    # layer: only GNU OpenMP's ("omp") is not fork-safe; tbb and workqueue are.
    parallel = sys.modules.get("numba.np.ufunc.parallel")
    started = parallel is not None and bool(getattr(parallel, "_is_initialized", True)) \
        and getattr(parallel, "_threading_layer", "omp") in ("omp", None)
    _fork["after_threads"] = _fork["after_threads"] or started


def forked_after_threads() -> bool:
    """Whether this process was forked from one that had started numba's threads: it may run
    no parallel loop (GNU OpenMP, numba's "omp" layer, is not fork-safe), so one thread."""
    return _fork["after_threads"]


def kernel_threads() -> int:
    """The threads the compiled kernels and dense products take now: the count of the
    calling thread's innermost :func:`numba_threads` block, else :data:`DEFAULT_THREADS`;
    1 in a process :func:`forked_after_threads`. Every caller of the solvers, inside a run
    or not, gets the same default."""
    return 1 if _fork["after_threads"] else getattr(_local, "n", DEFAULT_THREADS)


#: A run's threads unless asked (``BRIDGEDYN_THREADS``, ``--threads``, ``threads=``): one.
#: Two threads made the paper case's direct path 1.4x faster on an otherwise idle 2-core
#: machine (10.2-10.6 -> 7.3-7.6 s) but slower as soon as other work ran beside it (13.2 s
#: against 10.7 s with one busy process; a 35 + 45 m bridge 25.4 s against 10.3 s next to a
#: test suite, 15 Dec 2026): each parallel loop waits for the thread the other work holds
#: up. More threads are the user's choice for a machine they know to be free.
DEFAULT_THREADS = 1


def run_threads() -> int:
    """The threads a run's compiled kernels and dense products use: ``BRIDGEDYN_THREADS``
    if set (checked: :func:`check_threads`), else :data:`DEFAULT_THREADS`; 1 in a process
    forked after numba's threads started (:func:`forked_after_threads`), with a
    RuntimeWarning where the variable asks for more.

    Raises
    ------
    InputError
        ``BRIDGEDYN_THREADS`` is not a whole number from 1 to :func:`max_threads`.
    """
    text = os.environ.get(THREADS_ENV)
    n = None if text is None else _count(THREADS_ENV, text)
    if _fork["after_threads"]:
        if n is not None and n > 1:
            # The variable is the parent's too (inherited): said, not refused.
            warnings.warn(f"{THREADS_ENV}={text} is not followed in a process forked after "
                          "numba's threads started (GNU OpenMP is not fork-safe): one thread "
                          "(start processes with 'spawn' to use more)", RuntimeWarning,
                          stacklevel=2)
        return 1
    return DEFAULT_THREADS if n is None else n


_local = threading.local()         # the count of this thread's numba_threads block


@contextmanager
def numba_threads(n: int) -> Iterator[int]:
    """The calling thread's kernels on ``n`` threads (a checked count) inside the block
    (:func:`kernel_threads`), restored after; numba's own count (per calling thread: runs
    in other threads keep theirs) is set only for more than one, so that a one-thread run
    never starts numba's thread pool."""
    outer = getattr(_local, "n", None)
    _local.n = n
    before = None
    if n > 1:
        import numba

        before = numba.get_num_threads()
        numba.set_num_threads(n)
    try:
        yield n
    finally:
        if before is not None:
            numba.set_num_threads(before)
        if outer is None:
            del _local.n
        else:
            _local.n = outer


_blas_lock = threading.Lock()
_blas_state: dict = {"libs": None, "before": None, "asked": {}}


@contextmanager
def blas_threads(n: int) -> Iterator[int]:
    """The BLAS libraries (threadpoolctl, ``user_api="blas"``) at ``n`` threads inside the
    block, restored after.

    BLAS's thread count is the process's, not the calling thread's. Blocks nest (the inner
    one's count inside it); blocks in several threads at once give BLAS the largest count
    any of them asks for (each thread's innermost block), and the count the process had
    before the first comes back after the last. The count changes the dense products'
    round-off (OpenBLAS splits them differently: ~1e-16 of their size), nothing more.
    """
    me = threading.get_ident()
    with _blas_lock:
        state = _blas_state
        if state["libs"] is None:            # found once (~1 ms), then ~10 µs a block
            from threadpoolctl import ThreadpoolController

            state["libs"] = ThreadpoolController().select(user_api="blas").lib_controllers
        if not state["asked"]:
            state["before"] = [lib.get_num_threads() for lib in state["libs"]]
        state["asked"].setdefault(me, []).append(n)
        _set_blas(state)
    try:
        yield n
    finally:
        with _blas_lock:
            stack = state["asked"][me]
            stack.pop()
            if not stack:
                del state["asked"][me]
            _set_blas(state)


def _set_blas(state: dict) -> None:
    """BLAS at the largest count the threads' innermost blocks ask, or back as it was."""
    asked = state["asked"]
    counts = ([max(stack[-1] for stack in asked.values())] * len(state["libs"]) if asked
              else state["before"])
    for lib, k in zip(state["libs"], counts, strict=True):
        if lib.get_num_threads() != k:
            # threadpoolctl 3.8 lets only the thread that first set OpenBLAS's (process-wide)
            # count set it again, silently: these blocks are serialised by _blas_lock.
            clear = getattr(lib, "clear_controlling_thread", None)
            if clear is not None:
                clear(force=True)
            lib.set_num_threads(k)


os.register_at_fork(after_in_child=_forked)
