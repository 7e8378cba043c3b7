r"""International Roughness Index by the Golden Car (ASTM E1926; Sayers 1995).

The reference quarter car, per unit sprung mass: tyre k1 = 653 s⁻², suspension
k2 = 63.3 s⁻², damper c = 6 s⁻¹, unsprung mass ratio mu = 0.15, travelling at
80 km/h over the profile smoothed by a 250 mm moving average. With the sprung and
unsprung displacements zs, zu and the road elevation y:

.. math::
    \ddot z_s + c(\dot z_s-\dot z_u) + k_2(z_s-z_u) = 0,\qquad
    \mu\ddot z_u - c(\dot z_s-\dot z_u) - k_2(z_s-z_u) + k_1(z_u-y) = 0.

As in Sayers' algorithm the model is driven by the *slope* of the smoothed profile,
so its states are the slopes of zs, zu (and their rates) and the IRI is the mean of
|dzs/dx - dzu/dx| [m/m], times 1000 for m/km. The distance-domain state equations are
discretised exactly over the profile spacing with the input held constant over a step
(state-transition matrix ``scipy.linalg.expm``), and the recursion runs as a linear
filter (``scipy.signal.sosfilt``). The states start at the 11 m lead-in slope
Z1 = Z3 = (y(11 m) - y(0)) / 11, Z2 = Z4 = 0 (ASTM E1926): that state is the model's
equilibrium on a constant slope s0, so the response equals that of the zero-state
model driven by (slope - s0).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.linalg as sla
import scipy.signal as sig

from bridgedyn.errors import InputError
from bridgedyn.road.profile import RoadProfile, as_generator, synthesize
from bridgedyn.road.psd import RoadPSD
from bridgedyn.units import kmh_to_ms

#: Golden Car parameters per unit sprung mass: k1 [s^-2], k2 [s^-2], c [s^-1], mu [-].
K1, K2, C, MU = 653.0, 63.3, 6.0, 0.15
#: Reference speed [m/s] (80 km/h).
SPEED = kmh_to_ms(80.0)
#: Moving-average base [m] and initialisation lead-in [m].
BASE_LENGTH, LEAD_IN = 0.25, 11.0


#: Largest IRI of any road [m/km]: unpaved roads in poor condition reach ~20-25 m/km
#: (Sayers, Gillespie & Queiroz 1986, World Bank Technical Paper 45, Fig. 1.2).
MAX_ROAD_IRI = 30.0


def check_road_iri(value: float, field: str) -> float:
    """Refuse an IRI [m/km] beyond any road (> :data:`MAX_ROAD_IRI`): the profile's units
    are most likely wrong (millimetres read as metres give 1000 times the IRI)."""
    if not (value <= MAX_ROAD_IRI):
        raise InputError(field, f"IRI {value:.4g} m/km",
                         f"no road is rougher than {MAX_ROAD_IRI:g} m/km: are the elevations "
                         f"in millimetres? Give stations and elevations in metres (read as "
                         f"millimetres, this profile has IRI {value / 1000:.3g} m/km)")
    return value


def _continuous() -> tuple[np.ndarray, np.ndarray]:
    """A, B of the Golden Car in time, states (zs, zs', zu, zu'), input y."""
    a = np.array([[0.0, 1.0, 0.0, 0.0],
                  [-K2, -C, K2, C],
                  [0.0, 0.0, 0.0, 1.0],
                  [K2 / MU, C / MU, -(K1 + K2) / MU, -C / MU]])
    b = np.array([0.0, 0.0, 0.0, K1 / MU])
    return a, b


@lru_cache(maxsize=32)
def _filter(dx: float) -> np.ndarray:
    """Second-order sections from the held input slope to Z1 - Z3 after each step."""
    a, b = _continuous()
    a_x, b_x = a / SPEED, b / SPEED  # d/dx = (1/V) d/dt
    st = sla.expm(a_x * dx)
    pr = np.linalg.solve(a_x, (st - np.eye(4)) @ b_x)
    c = np.array([[1.0, 0.0, -1.0, 0.0]])
    # output after the update: y_i = C x_{i+1} = (C ST) x_i + (C PR) u_i
    num, den = sig.ss2tf(st, pr[:, None], c @ st, c @ pr[:, None])
    return sig.tf2sos(num[0], den)


def _uniform_spacing(x: np.ndarray) -> float:
    d = np.diff(x)
    if d.size == 0 or np.any(d <= 0.0):
        raise InputError("x", "not increasing", "stations must be strictly increasing")
    dx = float(d.mean())
    if np.ptp(d) > 1e-6 * dx:
        raise InputError("x", f"spacing {d.min():.6g} .. {d.max():.6g} m",
                         "the IRI needs uniformly spaced stations; resample the profile first")
    return dx


def rectified_slope(x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The Golden Car's rectified slope |dzs/dx - dzu/dx| [m/m] after each profile step.

    Parameters
    ----------
    x : array_like, shape (n,)
        Uniformly spaced stations [m], at least 11 m + 250 mm long.
    z : array_like, shape (n,)
        Elevation [m].

    Returns
    -------
    stations : ndarray, shape (m,)
        Station [m] of the end of each step (m = n - base samples).
    rs : ndarray, shape (m,)
        Rectified slope [m/m]; the IRI is 1000 * mean(rs) m/km.
    """
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    if x.ndim != 1 or z.shape != x.shape:
        raise InputError("z", z.shape, f"must have the shape of the stations {x.shape}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(z))):
        raise InputError("z", "non-finite values", "stations and elevations must be finite")
    dx = _uniform_spacing(x)
    nb = max(round(BASE_LENGTH / dx), 1)
    i11 = round(LEAD_IN / dx)
    if i11 + nb >= x.size:
        raise InputError("profile length", x[-1] - x[0],
                         f"the IRI needs at least {LEAD_IN + BASE_LENGTH:g} m of profile")
    slope = (z[nb:] - z[:-nb]) / (nb * dx)  # slope of the 250 mm moving average
    s0 = (z[i11] - z[0]) / (x[i11] - x[0])
    rs = np.abs(sig.sosfilt(_filter(round(dx, 12)), slope - s0))
    return x[nb:], rs


def iri(x: np.ndarray, z: np.ndarray) -> float:
    """International Roughness Index [m/km] of a profile (ASTM E1926, Golden Car).

    Parameters
    ----------
    x : array_like, shape (n,)
        Uniformly spaced stations [m], spacing <= ~0.25 m for a standard IRI.
    z : array_like, shape (n,)
        Elevation [m].
    """
    return 1000.0 * float(np.mean(rectified_slope(x, z)[1]))


def iri_of_profile(profile: RoadProfile, track: int = 0) -> float:
    """IRI [m/km] of one track of a :class:`RoadProfile`."""
    return iri(profile.x, profile.elevation_at(profile.x, track))


def golden_car_gain(n: np.ndarray) -> np.ndarray:
    r"""Steady-state gain from elevation amplitude [m] to rectified-slope amplitude [m/m].

    Derivation: with s = iω, ω = 2πnV, the Golden Car equations give
    :math:`Z_s = P Z_u/(s^2+P)`, P = cs + k2, and

    .. math:: \frac{Z_s - Z_u}{Y} = H_{rel}(s) = \frac{-k_1 s^2}{(\mu s^2+P+k_1)(s^2+P)-P^2}.

    The 250 mm moving average (base b) turns an elevation A sin(2πnx) into a slope of
    amplitude :math:`2\pi n A\,|\mathrm{sinc}(nb)|` (sinc(u) = sin(πu)/(πu)), and the slope
    form of the model has the same H_rel, so the output amplitude per unit A is

    .. math:: g(n) = 2\pi n\,|H_{rel}(i 2\pi n V)|\,|\mathrm{sinc}(n b)|.
    """
    n = np.asarray(n, dtype=float)
    s = 2j * np.pi * n * SPEED
    p = C * s + K2
    h_rel = -K1 * s**2 / ((MU * s**2 + p + K1) * (s**2 + p) - p**2)
    return 2.0 * np.pi * n * np.abs(h_rel) * np.abs(np.sinc(n * BASE_LENGTH))


def sine_iri(amplitude: float, wavelength: float) -> float:
    """Steady-state IRI [m/km] of y = A sin(2πx/λ): 1000 (2/π) A g(1/λ) (mean |sin| = 2/π)."""
    return 1000.0 * 2.0 / np.pi * amplitude * float(golden_car_gain(1.0 / wavelength))


def expected_iri(psd: RoadPSD, n_min: float, n_max: float, n_points: int = 20001) -> float:
    r"""Expected IRI [m/km] of a Gaussian profile with PSD G over [n_min, n_max].

    The rectified slope is |u| with u Gaussian of variance :math:`\sigma^2=\int G g^2 dn`,
    so E|u| = sqrt(2/π) σ. A sum of many cosines is close to Gaussian.
    """
    n = np.geomspace(n_min, n_max, n_points)
    var = np.trapezoid(psd.one_sided(n) * golden_car_gain(n) ** 2, n)
    return 1000.0 * float(np.sqrt(2.0 / np.pi * var))


def calibrated_profile(psd: RoadPSD, target_iri: float, *, length: float,
                       rng: np.random.Generator | int, x_start: float = 0.0, track: int = 0,
                       **synthesis) -> tuple[RoadPSD, RoadProfile, float]:
    """The profile of a PSD scaled to a target IRI, drawn once.

    The IRI is linear in the profile amplitude (the Golden Car is linear and the
    rectified slope homogeneous), and the synthesised profile is linear in the amplitudes
    sqrt(G): the profile of ``psd.scaled(f)`` is that of ``psd`` times sqrt(f) with the
    same random numbers. So the profile is synthesised once, its IRI measured, and it is
    scaled by sqrt(f) with f = (target / IRI)²: the same profile as synthesising the
    scaled PSD, to round-off, and with the target IRI (both checked by
    tests/road/test_road_chirp.py).

    Parameters
    ----------
    psd : RoadPSD
        Spectrum to scale.
    target_iri : float
        IRI asked for [m/km], > 0.
    length, x_start, rng, **synthesis
        Passed to :func:`synthesize` (dx, n_terms, wavelength_min/max, tracks, jitter); a
        Generator ``rng`` is advanced as by one synthesis.
    track : int
        Track whose IRI is matched.

    Returns
    -------
    scaled_psd : RoadPSD
    profile : RoadProfile
        What ``synthesize(scaled_psd, ...)`` gives with the same ``rng``.
    achieved_iri : float
        IRI [m/km] of ``profile``.
    """
    if not (np.isfinite(target_iri) and target_iri > 0.0):
        raise InputError("iri_m_per_km", target_iri, "a target IRI must be finite and > 0 m/km")
    drawn = synthesize(psd, length=length, x_start=x_start, rng=rng, **synthesis)
    first = iri_of_profile(drawn, track)
    if first <= 0.0:
        raise InputError("psd", psd.describe(), "gives a flat profile; it cannot be scaled")
    factor = (target_iri / first) ** 2
    scaled = psd.scaled(factor)
    # synthesize's source starts with the PSD's description: name the scaled one.
    profile = RoadProfile(drawn.x, np.sqrt(factor) * drawn.elevation,
                          scaled.describe() + drawn.source.removeprefix(psd.describe()))
    # The IRI is linear in the profile (a linear filter's mean absolute slope): the scaled
    # road's is the first draw's scaled, without a second pass of the Golden Car.
    return scaled, profile, float(np.sqrt(factor) * first)


def calibrate_to_iri(psd: RoadPSD, target_iri: float, *, length: float,
                     rng: np.random.Generator | int, x_start: float = 0.0, track: int = 0,
                     **synthesis) -> tuple[RoadPSD, float]:
    """Scale a PSD so the profile generated with the same random numbers has a target IRI.

    The IRI is proportional to the square root of the PSD scale: the factor
    (target / IRI)² of the profile drawn with ``psd`` (:func:`calibrated_profile`, whose
    parameters these are). A Generator ``rng`` is not advanced: the calibration draws from a
    copy of its state, so ``synthesize(scaled, ..., rng=rng)`` afterwards gives the
    calibrated profile.

    Returns
    -------
    scaled_psd : RoadPSD
    achieved_iri : float
        IRI [m/km] of the profile generated with ``scaled_psd`` and the same random numbers.
    """
    if isinstance(rng, np.random.Generator):
        copy = np.random.Generator(type(rng.bit_generator)())
        copy.bit_generator.state = rng.bit_generator.state
    else:
        as_generator(rng)  # validate the seed
        copy = int(rng)
    scaled, _, achieved = calibrated_profile(psd, target_iri, length=length, rng=copy,
                                             x_start=x_start, track=track, **synthesis)
    return scaled, achieved


__all__ = ["BASE_LENGTH", "LEAD_IN", "SPEED", "calibrate_to_iri", "calibrated_profile",
           "expected_iri", "golden_car_gain", "iri", "iri_of_profile", "rectified_slope",
           "sine_iri"]
