"""Test-wide set-up: one BLAS thread per test process, as the command line uses
(bridgedyn.threads; it is set at run time where NumPy is loaded already).

A run's kernels take one thread unless asked (:data:`bridgedyn.threads.DEFAULT_THREADS`), so
the suite's 2 pytest workers (``-n 2``) do not oversubscribe the 2 cores; the parallel paths
are tested with 2 threads explicitly (tests/solvers/test_modal_threads.py,
test_envelope_threads.py).
"""

from bridgedyn.threads import limit_blas_threads

limit_blas_threads()
