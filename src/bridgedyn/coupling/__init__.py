"""Vehicle-bridge coupling: the moving load (eqs. 4-8) and the iterative method (section 3).

The only place where vehicle and bridge meet. :func:`run_iterative` runs the
paper's method at one speed; :func:`run_moving_force` its first (rigid-deck)
iteration; :func:`run_coupled` the fully coupled vehicle-bridge solver (one or
several vehicles); :func:`run_crawl` the quasi-static reference of the DAFs;
:func:`method_runner` picks one of the three by name. No file is written here.
Units: m, s, kN, kN·m, t, rad.
"""

from bridgedyn.coupling.contact import DeckContact, WheelKinematics, build_traffic
from bridgedyn.coupling.coupled import METHOD_NAMES, VehicleEntry, method_runner, run_coupled
from bridgedyn.coupling.coupled_step import (
    CoupledHistory,
    DirectBridge,
    ModalBridge,
    VehicleBlock,
    integrate_coupled,
)
from bridgedyn.coupling.crawl import CrawlResult, run_crawl
from bridgedyn.coupling.deck_operators import DeckOperators, StepOperator
from bridgedyn.coupling.deviation import deviation_percent, force_spectrum, srss_deviation
from bridgedyn.coupling.iteration import IterationOptions, run_iterative, run_moving_force
from bridgedyn.coupling.moving_load import (
    LOAD_MODES,
    centrifugal_mass,
    condensed_deck_forces,
    deck_load_history,
    wheel_deck_forces,
)
from bridgedyn.coupling.path import VehiclePath
from bridgedyn.coupling.results import IterationRecord, SpeedRun, StationHistories
from bridgedyn.coupling.time_step import (
    check_time_step,
    choose_time_step,
    profile_wavelength_min,
    run_time_step,
)

__all__ = [
    "LOAD_MODES",
    "METHOD_NAMES",
    "CoupledHistory",
    "CrawlResult",
    "DeckContact",
    "DeckOperators",
    "DirectBridge",
    "IterationOptions",
    "IterationRecord",
    "ModalBridge",
    "SpeedRun",
    "StationHistories",
    "StepOperator",
    "VehicleBlock",
    "VehicleEntry",
    "VehiclePath",
    "WheelKinematics",
    "build_traffic",
    "centrifugal_mass",
    "check_time_step",
    "choose_time_step",
    "condensed_deck_forces",
    "deck_load_history",
    "deviation_percent",
    "force_spectrum",
    "integrate_coupled",
    "method_runner",
    "profile_wavelength_min",
    "run_coupled",
    "run_crawl",
    "run_iterative",
    "run_moving_force",
    "run_time_step",
    "srss_deviation",
    "wheel_deck_forces",
]
