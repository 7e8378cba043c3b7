"""Studies of many runs: speed sweeps and Monte Carlo over roads and vehicles, on Dask.

A study file (:mod:`~bridgedyn.study.spec`) names a base scenario and what
varies; :func:`plan_study` expands it into runs that can each be repeated
alone; :func:`run_study` runs them as independent Dask tasks and stores each
as it arrives, so that a stopped study resumes with the same call;
:mod:`~bridgedyn.study.stats` and :func:`write_report` turn the stored runs
into statistics, DAF-speed curves with bands and sensitivities.
"""

from bridgedyn.study.execute import (
    StudyOutcome,
    StudyProgress,
    local_cluster,
    run_alone,
    run_one,
    run_study,
)
from bridgedyn.study.plan import RunSpec, StudyPlan, plan_study
from bridgedyn.study.report import write_report
from bridgedyn.study.spec import Distribution, StudyInput, load_study
from bridgedyn.study.stats import daf_against_speed, sensitivity, span_statistics
from bridgedyn.study.store import consolidate, load_dataset, read_run, stored_indices

__all__ = [
    "Distribution",
    "RunSpec",
    "StudyInput",
    "StudyOutcome",
    "StudyPlan",
    "StudyProgress",
    "consolidate",
    "daf_against_speed",
    "load_dataset",
    "load_study",
    "local_cluster",
    "plan_study",
    "read_run",
    "run_alone",
    "run_one",
    "run_study",
    "sensitivity",
    "span_statistics",
    "stored_indices",
    "write_report",
]
