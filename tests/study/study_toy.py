"""A small real computation for the study tests: seeded SDOF spans under a crossing load.

Each span is one single-degree-of-freedom oscillator (its first mode) loaded by
a half-sine pulse P sin(pi v t / L) of the crossing time L / v, modulated by a
seeded random roughness term whose amplitude grows with the IRI. Newmark gives
the response; the DAF is its maximum over the static maximum. It is cheap
(a few ms) and deterministic in (scenario, speed, seed), which is all the
engine tests need. Units: kN, m, s, t.
"""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field

from bridgedyn.inputs.base import Frozen, validate
from bridgedyn.solvers.newmark import Newmark
from bridgedyn.units import kmh_to_ms


class ToyRoad(Frozen):
    iri_m_per_km: float = Field(2.0, gt=0)
    road_class: Literal["A", "B", "C", "D"] = "A"


class ToyAnalysis(Frozen):
    speeds_kmh: list[float] = Field(default_factory=lambda: [40.0, 60.0])
    lane_offset: float = 0.0
    fail_above_kmh: float | None = None
    crash_at_kmh: float | None = None      # the worker process dies (SIGKILL) on this run
    gate_dir: str | None = None


class ToyBridge(Frozen):
    span_lengths: list[float] = Field(default_factory=lambda: [20.0, 30.0])
    frequency_hz: float = Field(4.0, gt=0)
    damping: float = Field(0.02, ge=0, lt=1)


class ToyScenario(Frozen):
    name: str = "toy"
    seed: int = Field(0, ge=0)
    road: ToyRoad = Field(default_factory=ToyRoad)
    analysis: ToyAnalysis = Field(default_factory=ToyAnalysis)
    bridge: ToyBridge = Field(default_factory=ToyBridge)


def toy_load(data: dict) -> ToyScenario:
    """Validate a toy scenario dict (the plan's scenario loader in tests)."""
    return validate(ToyScenario, data)


TOY_BASE = {"name": "toy", "seed": 1,
            "road": {"iri_m_per_km": 2.0},
            "analysis": {"speeds_kmh": [40.0, 60.0]},
            "bridge": {"span_lengths": [20.0, 30.0]}}


def toy_run(scenario_dict: dict, speed_kmh: float, seed: int) -> dict:
    """The study record of one toy run (see bridgedyn.study.execute)."""
    sc = toy_load({**scenario_dict, "seed": seed})
    if sc.analysis.fail_above_kmh is not None and speed_kmh > sc.analysis.fail_above_kmh:
        msg = f"toy failure above {sc.analysis.fail_above_kmh} km/h"
        raise RuntimeError(msg)
    if sc.analysis.crash_at_kmh is not None and speed_kmh == sc.analysis.crash_at_kmh:
        os.kill(os.getpid(), signal.SIGKILL)
    if sc.analysis.gate_dir is not None:
        wait_at_gate(Path(sc.analysis.gate_dir), f"{os.getpid()}-{seed}-{speed_kmh:g}")
    rng = np.random.default_rng(seed)
    v = kmh_to_ms(speed_kmh)
    P, k = 100.0, 1.0e4
    w = 2 * np.pi * sc.bridge.frequency_hz
    m = k / w**2
    c = 2 * sc.bridge.damping * np.sqrt(k * m)
    amp = 0.02 * sc.road.iri_m_per_km * (1 + 0.1 * abs(sc.analysis.lane_offset))
    disp, dafs = [], []
    for L in sc.bridge.span_lengths:
        dt = 0.002
        t = np.arange(0.0, L / v + 1.0, dt)
        phase = rng.uniform(0, 2 * np.pi, 3)
        rough = amp * sum(np.sin(2 * np.pi * f * t + p)
                          for f, p in zip((1.5, 3.0, 7.0), phase, strict=True))
        p = np.where(t <= L / v, P * np.sin(np.pi * v * t / L) * (1 + rough), 0.0)
        u = Newmark([[m]], [[c]], [[k]], dt).run(p[None, :]).u[0]
        disp.append(float(u.max()))
        dafs.append(float(u.max() / (P / k)))
    return {"span_max_displacement": disp,
            "span_max_positive_moment": [d * k * L / 4 for d, L in
                                         zip(disp, sc.bridge.span_lengths, strict=True)],
            "daf_displacement": dafs, "daf_moment": dafs,
            "converged": sc.road.iri_m_per_km < 8.0, "n_iterations": 1,
            "deviation_percent": None, "warnings": []}


def toy_run_real_scenario(scenario_dict: dict, speed_kmh: float, seed: int) -> dict:
    """The toy run on a real scenario dict (its span lengths and IRI), for CLI tests."""
    spans = [s["length"] for s in scenario_dict.get("bridge", {}).get("spans", [])] or [30.0]
    iri = scenario_dict.get("road", {}).get("iri_m_per_km") or 2.0
    toy = {"road": {"iri_m_per_km": iri}, "bridge": {"span_lengths": spans},
           "analysis": {"speeds_kmh": [speed_kmh]}}
    return toy_run(toy, speed_kmh, seed)


def wait_at_gate(folder: Path, name: str, limit_s: float = 120.0) -> None:
    """Say this task has started (a file in ``folder``), then hold it until ``folder/open``
    exists: a test can act while tasks are known to be running, whatever the timing."""
    (folder / f"started-{name}").touch()
    deadline = time.monotonic() + limit_s
    while not (folder / "open").exists():
        if time.monotonic() > deadline:
            msg = f"the gate {folder} was never opened"
            raise RuntimeError(msg)
        time.sleep(0.01)
