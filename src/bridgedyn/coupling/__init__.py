"""Vehicle-bridge coupling: the moving load (eqs. 4-8), the iterative method (section 3).

The only place where vehicle and bridge meet. A speed is one
:class:`SpeedSetup` (everything the methods share, built once) and a short
loop over it: :func:`iterate` (the paper's steps 1-9; ``rigid_deck_only`` for
the moving-force method) or :func:`couple` (the fully coupled solver);
:func:`run_iterative`, :func:`run_moving_force` and :func:`run_coupled` build
the set-up and run; :func:`method_runner` picks one by name. The bridge is
prepared once per scenario (:class:`PreparedBridge`). No file is written here.
Units: m, s, kN, kN·m, t, rad.
"""

from bridgedyn.coupling.contact import VehicleEntry
from bridgedyn.coupling.coupled import METHOD_NAMES, couple, method_runner, run_coupled
from bridgedyn.coupling.crawl import CrawlResult, run_crawl
from bridgedyn.coupling.deviation import deviation_percent, srss_deviation
from bridgedyn.coupling.iteration import iterate, run_iterative, run_moving_force
from bridgedyn.coupling.options import (
    AnalysisOptions,
    CouplingOptions,
    IntegrationOptions,
    IterationOptions,
    LoadOptions,
    RecordingOptions,
)
from bridgedyn.coupling.path import Lane, VehiclePath
from bridgedyn.coupling.placement import LOAD_MODES
from bridgedyn.coupling.prepared import PreparedBridge
from bridgedyn.coupling.results import (
    DeckEnvelopes,
    DynamicAmplification,
    Envelope,
    IterationRecord,
    PierResponses,
    SpanEnvelopes,
    SpeedRun,
    StationHistories,
    SupportReactions,
)
from bridgedyn.coupling.speed_setup import SpeedSetup

__all__ = [
    "LOAD_MODES",
    "METHOD_NAMES",
    "AnalysisOptions",
    "CouplingOptions",
    "CrawlResult",
    "DeckEnvelopes",
    "DynamicAmplification",
    "Envelope",
    "IntegrationOptions",
    "IterationOptions",
    "IterationRecord",
    "Lane",
    "LoadOptions",
    "PierResponses",
    "PreparedBridge",
    "RecordingOptions",
    "SpanEnvelopes",
    "SpeedRun",
    "SpeedSetup",
    "StationHistories",
    "SupportReactions",
    "VehicleEntry",
    "VehiclePath",
    "couple",
    "deviation_percent",
    "iterate",
    "method_runner",
    "run_coupled",
    "run_crawl",
    "run_iterative",
    "run_moving_force",
    "srss_deviation",
]
