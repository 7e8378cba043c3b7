"""Road roughness: PSD models, profile synthesis, IRI and measured profiles.

Conventions (docs/roughness.md): every PSD is handled as the one-sided displacement
PSD G(n) [m³] at the spatial frequency n [cycle/m]; elevations are in m, positive up;
track 0 is the left wheel track, track 1 the right one.
"""

from bridgedyn.road.iri import (
    calibrate_to_iri,
    expected_iri,
    golden_car_gain,
    iri,
    iri_of_profile,
    rectified_slope,
    sine_iri,
)
from bridgedyn.road.measured import estimate_psd, read_profile_csv, resample, write_profile_csv
from bridgedyn.road.profile import Coherence, RoadProfile, frequency_grid, synthesize
from bridgedyn.road.psd import ISO8608PSD, ISO_CLASSES, HondaPSD, RoadPSD, TablePSD, band_variance

__all__ = [
    "ISO8608PSD",
    "ISO_CLASSES",
    "Coherence",
    "HondaPSD",
    "RoadPSD",
    "RoadProfile",
    "TablePSD",
    "band_variance",
    "calibrate_to_iri",
    "estimate_psd",
    "expected_iri",
    "frequency_grid",
    "golden_car_gain",
    "iri",
    "iri_of_profile",
    "read_profile_csv",
    "rectified_slope",
    "resample",
    "sine_iri",
    "synthesize",
    "write_profile_csv",
]
