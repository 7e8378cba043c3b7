"""Choice and check of the time step of a vehicle-bridge run.

Three frequencies limit the step: the highest vehicle natural frequency
(the wheel-hop modes, ~10 Hz for the 3C truck), the highest retained bridge
mode, and the highest road-excitation frequency ``v / λ_min`` (the shortest
roughness wavelength passed at the speed v). Each is resolved with
``points_per_period`` steps per period (20 by default: Newmark's average
acceleration rule then has a period error of about 0.8 %, Chopra Fig. 5.5.2).
"""

from __future__ import annotations

import math

import numpy as np

from bridgedyn.errors import InputError, require_positive


def _limits(f_vehicle_max_hz: float, f_bridge_max_hz: float, speed: float,
            wavelength_min: float) -> list[tuple[float, str]]:
    require_positive("f_vehicle_max_hz", f_vehicle_max_hz)
    require_positive("f_bridge_max_hz", f_bridge_max_hz)
    require_positive("speed", speed)
    require_positive("wavelength_min", wavelength_min)
    f_road = speed / wavelength_min
    return [
        (f_vehicle_max_hz, f"highest vehicle frequency {f_vehicle_max_hz:.4g} Hz"),
        (f_bridge_max_hz, f"highest retained bridge mode {f_bridge_max_hz:.4g} Hz"),
        (f_road, f"road excitation v/λ_min = {speed:.4g} m/s / {wavelength_min:.4g} m "
                 f"= {f_road:.4g} Hz"),
    ]


def choose_time_step(f_vehicle_max_hz: float, f_bridge_max_hz: float, speed: float,
                     wavelength_min: float, *,
                     points_per_period: int = 20) -> tuple[float, tuple[str, ...]]:
    """Time step resolving every relevant frequency with ``points_per_period`` steps.

    Parameters
    ----------
    f_vehicle_max_hz, f_bridge_max_hz : float
        Highest vehicle and highest retained bridge natural frequency [Hz].
    speed : float
        Vehicle speed [m/s].
    wavelength_min : float
        Shortest roughness wavelength in the profile [m].
    points_per_period : int, optional
        Steps per period of the highest frequency (>= 4).

    Returns
    -------
    dt : float
        The step [s]: ``1 / (points_per_period · f_max)`` rounded down to 3
        significant digits.
    reasons : tuple of str
        The governing frequency first, then the others.
    """
    if not (isinstance(points_per_period, int) and points_per_period >= 4):
        raise InputError("points_per_period", points_per_period, "must be an integer >= 4")
    limits = sorted(_limits(f_vehicle_max_hz, f_bridge_max_hz, speed, wavelength_min),
                    reverse=True)
    f_max = limits[0][0]
    raw = 1.0 / (points_per_period * f_max)
    scale = 10.0 ** (math.floor(math.log10(raw)) - 2)
    dt = math.floor(raw / scale) * scale
    governing = (f"dt = {dt:.4g} s: {points_per_period} steps per period of the "
                 f"{limits[0][1]} (governing)")
    reasons = (governing, *(f"also resolved: {text}" for _, text in limits[1:]))
    return dt, reasons


def check_time_step(dt: float, f_vehicle_max_hz: float, f_bridge_max_hz: float, speed: float,
                    wavelength_min: float, *, points_per_period: int = 10) -> list[str]:
    """Warnings for a user-given step that resolves a frequency with too few points.

    ``points_per_period`` is the least acceptable number of steps per period
    (10 by default: a 3 % period error with the average acceleration rule).
    Returns an empty list when the step is fine.
    """
    require_positive("dt", dt)
    out = []
    for f, text in _limits(f_vehicle_max_hz, f_bridge_max_hz, speed, wavelength_min):
        n = 1.0 / (dt * f)
        if n < points_per_period:
            out.append(f"time step dt = {dt:.4g} s resolves the {text} with only {n:.3g} "
                       f"steps per period (at least {points_per_period} wanted): "
                       "the response at that frequency is not accurate")
    return out


def run_time_step(f_vehicle_max_hz: float, f_bridge_max_hz: float, speed: float,
                  wavelength_min: float, *, dt: float | None = None,
                  points_per_period: int = 20) -> tuple[float, list[str]]:
    """The step of a run: chosen (:func:`choose_time_step`) when ``dt`` is None, else the
    user's ``dt`` with the warnings of :func:`check_time_step`. Returns (dt, warnings)."""
    if dt is None:
        chosen, _ = choose_time_step(f_vehicle_max_hz, f_bridge_max_hz, speed, wavelength_min,
                                     points_per_period=points_per_period)
        return chosen, []
    return float(dt), check_time_step(dt, f_vehicle_max_hz, f_bridge_max_hz, speed,
                                      wavelength_min)


def profile_wavelength_min(profile) -> float:
    """Shortest wavelength that matters in a road profile [m].

    The profile's own ``wavelength_min`` if it has one, else the wavelength
    below which 1 % of the slope variance lies, from the Hann-windowed
    periodogram of track 0 (the window keeps the leakage of the profile's
    ends out of the short waves).
    """
    lam = getattr(profile, "wavelength_min", None)
    if lam is not None:
        return float(lam)
    z = np.asarray(profile.elevation, dtype=float)[0]
    dx = float(np.mean(np.diff(profile.x)))
    n = np.fft.rfftfreq(z.size, dx)
    slope_power = np.abs(np.fft.rfft((z - z.mean()) * np.hanning(z.size))) ** 2 * n ** 2
    cum = np.cumsum(slope_power)
    if not cum[-1] > 0.0:
        return 20.0 * dx          # a flat profile: no road limit beyond its sampling
    return float(1.0 / n[np.searchsorted(cum, 0.99 * cum[-1])])
