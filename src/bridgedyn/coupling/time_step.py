"""Choice and check of the time step of a vehicle-bridge run.

The step resolves the frequencies that matter to the response, each with
``points_per_period`` steps per period (20 by default: Newmark's average
acceleration rule then has a period error of about 0.8 %, Chopra Fig. 5.5.2):

- the vehicle's highest natural frequency (the wheel-hop modes, ~10.5 Hz for the
  3C truck): the contact forces carry it;
- the road excitation ``v / λ_min`` (the shortest roughness wavelength passed at the
  speed v): the highest frequency of the road input;
- the bridge modes at or below the **cut-off** ``f_cut = max(f_vehicle, v / λ_min)``,
  the highest frequency of the moving load, and always the lowest bridge mode (it
  carries the free vibration the load's entry and exit excite).

Why that cut-off: the moving load (the contact forces of the vehicle on the road)
has no content above ``f_cut``, so a bridge mode above it is driven below its own
frequency and responds quasi-statically (amplification ``1 / (1 − r²)``, r the
frequency ratio); a mode up to ``2 f_cut`` is still resolved with at least
``points_per_period / 2`` steps (10: a 3 % period error, what
:func:`check_time_step` accepts), and above ``2 f_cut`` (r < 1/2) its dynamic part is
at most a third of its static share, itself small for a high mode. The step
therefore no longer follows the highest mode computed: on the straight-beam example
``n_modes = 100`` gives the dt of ``n_modes = 6``. The modes above the cut-off are
still in the model and their quasi-static response is exact at any step:

- the direct Newmark integrator (average acceleration, unconditionally stable)
  integrates them with a lengthened period and no growth: they are filtered, not a
  stability issue;
- the modal integrator (:mod:`bridgedyn.solvers.modal_superposition`) integrates every
  retained mode exactly for a load linear within each step (the recurrence is the
  matrix exponential of the modal equation), and the truncated ones by the static
  correction: dt affects only how finely the load is sampled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bridgedyn.errors import InputError, require_positive
from bridgedyn.road.profile import RoadProfile


@dataclass(frozen=True)
class TimeStep:
    """The step of a run and why.

    Attributes
    ----------
    dt : float
        Time step [s].
    note : str
        What set dt: the governing frequency [Hz] and what it belongs to, and the
        cut-off above which bridge modes do not set it.
    warnings : tuple of str
        A user-given step too coarse for a frequency that matters (see
        :func:`check_time_step`); empty for a chosen step.
    """

    dt: float
    note: str
    warnings: tuple[str, ...] = ()


def cutoff_frequency(f_vehicle_max_hz: float, speed: float, wavelength_min: float) -> float:
    """The highest frequency of the moving load [Hz], ``max(f_vehicle, v / λ_min)``:
    bridge modes above it respond quasi-statically and do not set dt (module docstring)."""
    require_positive("f_vehicle_max_hz", f_vehicle_max_hz)
    require_positive("speed", speed)
    require_positive("wavelength_min", wavelength_min)
    return max(float(f_vehicle_max_hz), float(speed) / float(wavelength_min))


def _bridge_modes(bridge) -> tuple[np.ndarray, tuple[str, ...]]:
    """Frequencies [Hz] and types of the retained bridge modes: a modes record
    (``frequencies_hz``, optional ``types``), an array of frequencies or one frequency."""
    f = getattr(bridge, "frequencies_hz", bridge)
    f = np.atleast_1d(np.asarray(f, dtype=float))
    if f.size == 0 or not np.all(np.isfinite(f)) or np.any(f <= 0.0):
        raise InputError("bridge modes", f.tolist() if f.size < 8 else f"{f.size} modes",
                         "frequencies must be finite and > 0 Hz")
    types = tuple(str(t) for t in getattr(bridge, "types", ())) or ("",) * f.size
    return f, types


def _limits(f_vehicle_max_hz: float, bridge, speed: float,
            wavelength_min: float) -> tuple[list[tuple[float, str]], str]:
    """The frequencies that matter, each with what it belongs to, and the cut-off's note."""
    f_cut = cutoff_frequency(f_vehicle_max_hz, speed, wavelength_min)
    f_b, types = _bridge_modes(bridge)
    f_road = speed / wavelength_min
    limits = [
        (float(f_vehicle_max_hz), f"highest vehicle frequency {f_vehicle_max_hz:.4g} Hz"),
        (f_road, f"road excitation v/λ_min = {speed:.4g} m/s / {wavelength_min:.4g} m "
                 f"= {f_road:.4g} Hz"),
    ]
    order = np.argsort(f_b)
    kept = [k for k in order if f_b[k] <= f_cut] or [int(order[0])]
    k = max(kept, key=lambda j: f_b[j])
    kind = f" ({types[k]})" if types[k] else ""
    label = "lowest bridge mode" if f_b[k] > f_cut else "highest bridge mode below the cut-off"
    limits.append((float(f_b[k]), f"{label}: mode {k + 1}{kind} {f_b[k]:.4g} Hz"))
    above = int(np.sum(f_b > f_cut)) - (1 if f_b[k] > f_cut else 0)
    cut = (f"cut-off {f_cut:.4g} Hz = the moving load's highest frequency; "
           + (f"{above} bridge mode(s) above it (to {f_b.max():.4g} Hz) respond "
              "quasi-statically and do not set dt" if above else
              "no retained bridge mode above it"))
    return limits, cut


def choose_time_step(f_vehicle_max_hz: float, bridge, speed: float,
                     wavelength_min: float, *,
                     points_per_period: int = 20) -> tuple[float, tuple[str, ...]]:
    """Time step resolving every frequency that matters with ``points_per_period`` steps.

    Parameters
    ----------
    f_vehicle_max_hz : float
        Highest vehicle natural frequency [Hz].
    bridge : modes record, array_like or float
        The retained bridge modes (``frequencies_hz`` [Hz] and optionally ``types``),
        their frequencies, or one frequency [Hz]; only those at or below the cut-off
        (:func:`cutoff_frequency`) and the lowest count.
    speed : float
        Vehicle speed [m/s].
    wavelength_min : float
        Shortest roughness wavelength in the profile [m].
    points_per_period : int, optional
        Steps per period of the governing frequency (>= 4).

    Returns
    -------
    dt : float
        The step [s]: ``1 / (points_per_period · f_max)`` rounded down to 3
        significant digits.
    reasons : tuple of str
        What set dt (the governing frequency and what it belongs to, and the cut-off)
        first, then the other frequencies resolved.
    """
    if not (isinstance(points_per_period, int) and points_per_period >= 4):
        raise InputError("points_per_period", points_per_period, "must be an integer >= 4")
    limits, cut = _limits(f_vehicle_max_hz, bridge, speed, wavelength_min)
    limits.sort(key=lambda x: x[0], reverse=True)
    raw = 1.0 / (points_per_period * limits[0][0])
    scale = 10.0 ** (math.floor(math.log10(raw)) - 2)
    dt = math.floor(raw / scale) * scale
    governing = (f"dt = {dt:.4g} s: {points_per_period} steps per period of the "
                 f"{limits[0][1]} (governing); {cut}")
    return dt, (governing, *(f"also resolved: {text}" for _, text in limits[1:]))


def check_time_step(dt: float, f_vehicle_max_hz: float, bridge, speed: float,
                    wavelength_min: float, *, points_per_period: int = 10) -> list[str]:
    """Warnings for a user-given step that resolves a frequency that matters (those of
    :func:`choose_time_step`) with too few points.

    ``points_per_period`` is the least acceptable number of steps per period
    (10 by default: a 3 % period error with the average acceleration rule).
    Returns an empty list when the step is fine.
    """
    require_positive("dt", dt)
    out = []
    for f, text in _limits(f_vehicle_max_hz, bridge, speed, wavelength_min)[0]:
        n = 1.0 / (dt * f)
        if n < points_per_period:
            out.append(f"time step dt = {dt:.4g} s resolves the {text} with only {n:.3g} "
                       f"steps per period (at least {points_per_period} wanted): "
                       "the response at that frequency is not accurate")
    return out


def run_time_step(f_vehicle_max_hz: float, bridge, speed: float, wavelength_min: float, *,
                  dt: float | None = None, points_per_period: int = 20) -> TimeStep:
    """The step of a run: chosen (:func:`choose_time_step`) when ``dt`` is None, else the
    user's ``dt`` (``analysis.dt``) with the warnings of :func:`check_time_step`."""
    if dt is None:
        chosen, reasons = choose_time_step(f_vehicle_max_hz, bridge, speed, wavelength_min,
                                           points_per_period=points_per_period)
        return TimeStep(chosen, reasons[0])
    warnings = check_time_step(dt, f_vehicle_max_hz, bridge, speed, wavelength_min)
    return TimeStep(float(dt), f"dt = {float(dt):.4g} s given by analysis.dt",
                    tuple(warnings))


def profile_wavelength_min(profile) -> float:
    """Shortest wavelength that matters in a road profile [m].

    The profile's own ``wavelength_min`` if it has one, else the wavelength below which
    1 % of the slope variance lies (:attr:`bridgedyn.road.RoadProfile.slope_wavelength_min`,
    kept by the profile; any other object with ``x`` and ``elevation`` is read as one).
    """
    lam = getattr(profile, "wavelength_min", None)
    if lam is not None:
        return float(lam)
    if not isinstance(profile, RoadProfile):
        profile = RoadProfile(profile.x, profile.elevation)
    return profile.slope_wavelength_min
