"""The ``bridgedyn`` command: a thin layer of subcommands over the library.

Each subcommand lives in its own module of this package and registers itself
on :data:`bridgedyn.cli.app.app`; :func:`main` imports them all. Bad input is
printed as one line ``error: <key> = <value>: <what is allowed>`` on stderr
with exit status 2, never as a traceback.
"""

from bridgedyn.threads import limit_blas_threads

# Before anything imports NumPy (see bridgedyn.threads for the measured reason).
limit_blas_threads()

from bridgedyn.cli.app import main  # noqa: E402

__all__ = ["main"]
