"""Test-wide set-up: one thread per test process, BLAS and numba alike (bridgedyn.threads).

The suite runs on 2 pytest workers (``-n 2``) on 2 cores: a run's default (every core,
:func:`bridgedyn.threads.run_threads`) in each would oversubscribe them. The parallel paths
are tested with 2 threads explicitly (tests/solvers/test_modal_threads.py).
"""

import os

from bridgedyn.threads import THREADS_ENV, limit_blas_threads

limit_blas_threads()
os.environ.setdefault(THREADS_ENV, "1")

import numba  # noqa: E402
from threadpoolctl import threadpool_limits  # noqa: E402

numba.set_num_threads(1)
# NumPy is loaded by now (bridgedyn's own import), its BLAS at its default: one thread.
threadpool_limits(1, user_api="blas")
