"""Test-wide set-up: one BLAS thread per process, as the command line uses (bridgedyn.threads)."""

from bridgedyn.threads import limit_blas_threads

limit_blas_threads()
