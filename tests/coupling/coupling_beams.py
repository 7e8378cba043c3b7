"""Small bridges and roads for the coupling tests (built with the package's own builder)."""

import numpy as np

from bridgedyn.inputs.bridge import BridgeInput
from bridgedyn.road import RoadProfile


def beam(length=20.0, *, n_spans=1, radius=float("inf"), superelevation=0.0, element=1.0,
         centroid_height=0.0, E=3.0e7, inertia=2.0, mass=12.5):
    """A straight (or curved) box-girder deck simply supported on two bearings per support.

    The bearings at ±2 m restrain torsion; one support is fixed, the others guided, so
    the vertical behaviour is that of a simply supported (continuous) Euler-Bernoulli beam.
    """
    bearings = [dict(support="S0", type="fixed", offset=2.0),
                dict(support="S0", type="free", offset=-2.0)]
    for i in range(1, n_spans + 1):
        bearings += [dict(support=f"S{i}", type="guided", offset=2.0),
                     dict(support=f"S{i}", type="free", offset=-2.0)]
    data = dict(
        spans=[dict(length=length, radius=radius, section="box") for _ in range(n_spans)],
        sections={"box": dict(area=5.0, inertia_vertical=inertia, inertia_lateral=20.0,
                              torsion_constant=4.0, mass_per_length=mass,
                              centroid_height=centroid_height)},
        supports=[dict(name=f"S{i}", kind="abutment") for i in range(n_spans + 1)],
        bearings=bearings, material=dict(E=E, poisson=0.2, density=2.5),
        element_length=element, superelevation=superelevation)
    return BridgeInput.model_validate(data).build()


def rough_road(x0=-20.0, x1=80.0, *, amplitude=1e-3, seed=1):
    """A two-track (identical) sum of cosines with wavelengths 1-20 m [m]."""
    x = np.arange(x0, x1, 0.05)
    rng = np.random.default_rng(seed)
    z = np.zeros_like(x)
    for lam in np.linspace(1.0, 20.0, 30):
        z += amplitude * rng.normal() * np.cos(2 * np.pi * x / lam + rng.uniform(0, 2 * np.pi))
    return RoadProfile(x=x, elevation=np.vstack([z, z]), source="test road")


def flat_road(x0=-20.0, x1=80.0):
    """A perfectly smooth road [m]."""
    x = np.arange(x0, x1, 0.05)
    return RoadProfile(x=x, elevation=np.zeros((2, x.size)), source="flat")


def options(**fields):
    """AnalysisOptions from flat field names (each goes to the record that has it)."""
    import dataclasses

    from bridgedyn.coupling import (
        AnalysisOptions,
        CouplingOptions,
        IntegrationOptions,
        IterationOptions,
        LoadOptions,
        RecordingOptions,
    )

    parts = {}
    for name, cls in (("integration", IntegrationOptions), ("loads", LoadOptions),
                      ("iteration", IterationOptions), ("coupling", CouplingOptions),
                      ("recording", RecordingOptions)):
        names = {f.name for f in dataclasses.fields(cls)}
        parts[name] = cls(**{k: v for k, v in fields.items() if k in names})
        fields = {k: v for k, v in fields.items() if k not in names}
    if fields:
        raise TypeError(f"unknown option(s) {sorted(fields)}")
    return AnalysisOptions(**parts)
