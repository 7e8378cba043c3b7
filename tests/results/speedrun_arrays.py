"""Small SpeedRun records built from arrays: test data for the writers (not a model run)."""

import numpy as np

from bridgedyn.coupling.results import IterationRecord, SpeedRun, StationHistories
from bridgedyn.vehicle import CondensedForces


def iteration(index, n_t, dt, *, scale=1.0, n_wheels=6, n_spans=3, n_stations=2):
    t = np.arange(n_t) * dt
    wave = np.sin(2 * np.pi * 1.7 * t)
    forces = scale * (40.0 + 5.0 * wave) * np.ones((n_wheels, 1))
    freq = np.fft.rfftfreq(n_t, dt)
    amp = np.abs(np.fft.rfft(forces.sum(axis=0))) * 2 / n_t
    hist = np.vstack([-0.01 * scale * wave] * n_stations)
    return IterationRecord(
        index=index,
        deviation_percent=None if index == 1 else 100.0 * (scale - 1.0),
        road_under_wheels=1e-3 * np.ones((n_wheels, n_t)),
        contact_forces=forces,
        condensed=CondensedForces(f_w=forces.sum(axis=0), m_x=0.1 * wave, m_y=0.2 * wave),
        deck_forces=np.vstack([np.zeros(n_t), wave, -forces.sum(axis=0), wave, wave, 0 * wave]),
        spectrum_frequency_hz=freq,
        spectrum_amplitude=amp,
        histories=StationHistories(
            stations=np.linspace(10.0, 20.0, n_stations), vertical_displacement=hist,
            lateral_displacement=0.1 * hist, moment_vertical=1e5 * hist,
            moment_lateral=1e4 * hist, torsion=1e3 * hist),
        span_max_displacement=0.01 * scale * np.arange(1, n_spans + 1),
        span_max_positive_moment=4000.0 * scale * np.ones(n_spans),
        span_min_moment=-1000.0 * np.ones(n_spans),
        span_max_torsion=300.0 * np.ones(n_spans),
    )


def speed_run(speed_kmh, n_t, *, scales=(1.0, 1.05, 1.0505), converged=True, warnings=(),
              n_spans=3, n_stations=2):
    dt = 0.01
    its = tuple(iteration(k + 1, n_t, dt, scale=s, n_spans=n_spans, n_stations=n_stations)
                for k, s in enumerate(scales))
    t = np.arange(n_t) * dt
    v = speed_kmh / 3.6
    x = np.array([4.0, 0.0, -1.6, 4.0, 0.0, -1.6])
    return SpeedRun(
        speed_kmh=speed_kmh, speed=v, dt=dt, t=t, cm_station=v * t,
        wheel_stations=v * t[None, :] + x[:, None], iterations=its, converged=converged,
        warnings=tuple(warnings), crawl_span_max_displacement=0.009 * np.arange(1, n_spans + 1),
        crawl_span_max_positive_moment=3800.0 * np.ones(n_spans),
        daf_displacement=np.full(n_spans, 1.1), daf_moment=np.full(n_spans, np.nan),
        method="iterative")
