"""Results of a run: netCDF dataset, summary, the paper's tables beside ours, figures, files.

Everything here consumes the result types of :mod:`bridgedyn.coupling` and
:class:`bridgedyn.run.RunResult`; only :mod:`bridgedyn.results.store` writes files.
"""

from bridgedyn.results.store import AtomicFiles, atomic_path, provenance, write_run
from bridgedyn.results.summary import deviation_between, is_trusted, summary
from bridgedyn.results.tables import ComparisonTable, table3, table4, table5

__all__ = [
    "AtomicFiles",
    "ComparisonTable",
    "atomic_path",
    "deviation_between",
    "is_trusted",
    "provenance",
    "summary",
    "table3",
    "table4",
    "table5",
    "write_run",
]
