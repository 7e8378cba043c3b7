"""One BLAS thread per process, set before NumPy loads.

bridgedyn's hot loops are sparse or banded solves and small dense products, which
gain nothing from threaded BLAS; on a small machine shared with other work the
threads compete and a run becomes 5-10 times slower (measured on 2 cores: the 30
modes of the paper's bridge in 0.05 s with one thread, 0.6 s with OpenBLAS's
default under load). The command line and the study workers therefore ask for
one thread; a user who sets these variables keeps their own values.
"""

from __future__ import annotations

import os

#: The thread-count variables of the BLAS/OpenMP libraries NumPy and SciPy may use.
SINGLE_THREAD_ENV: dict[str, str] = {
    "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
    "VECLIB_MAXIMUM_THREADS": "1", "NUMEXPR_NUM_THREADS": "1",
}


def limit_blas_threads() -> None:
    """Default every BLAS thread count to 1 unless the user set it (call before NumPy loads)."""
    for key, value in SINGLE_THREAD_ENV.items():
        os.environ.setdefault(key, value)
