r"""Road profiles: the :class:`RoadProfile` container and synthesis by a sum of cosines.

The synthesised profile is the paper's eq. 2 written for a one-sided PSD G(n) [m³]:

.. math:: r(x) = \sum_{k=1}^{N} a_k \cos(2\pi n_k x + \varphi_k),\qquad
          a_k = \sqrt{2\,G(n_k)\,\Delta n}

(eq. 3's :math:`2\sqrt{S\Delta n}` is the same amplitude for a two-sided S = G/2).
The frequencies are the midpoints of N equal cells of the band
[1/wavelength_max, 1/wavelength_min], :math:`\Delta n = (n_{max}-n_{min})/N` as in
Yang & Lin (paper, section 2.3); with ``jitter=True`` each frequency is drawn uniformly
inside its cell, which removes the exact periodicity 1/Δn of the midpoint series.
The midpoint series is summed by a chirp-z transform (:mod:`bridgedyn.road.chirp`), the
jittered one by blocks of complex products. The phases are uniform in [0, 2π) from the
given generator.

Two wheel tracks are either identical (the paper's choice) or partly correlated
through the isotropic-surface coherence of Kamash & Robson (1978) (see :class:`Coherence`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np
from scipy.special import gamma as gamma_fn
from scipy.special import kv

from bridgedyn.errors import InputError
from bridgedyn.road.chirp import uniform_sum
from bridgedyn.road.psd import RoadPSD

#: Memory budget of one block of complex exponentials during synthesis [bytes].
_BLOCK_BYTES = 32 * 2**20


def as_generator(rng: np.random.Generator | int) -> np.random.Generator:
    """The generator to draw from: a Generator as is, an int seed through default_rng."""
    if isinstance(rng, np.random.Generator):
        return rng
    if isinstance(rng, int | np.integer) and not isinstance(rng, bool) and rng >= 0:
        return np.random.default_rng(int(rng))
    raise InputError("rng", rng, "must be a numpy.random.Generator or an int seed >= 0")


@dataclass(frozen=True, eq=False)
class RoadProfile:
    """Elevation of one or more wheel tracks along the road.

    Attributes
    ----------
    x : ndarray, shape (n_x,)
        Stations [m], strictly increasing.
    elevation : ndarray, shape (n_tracks, n_x)
        Elevation r [m], positive up. Track 0 is the left wheel track (y > 0), track 1
        the right one.
    source : str
        What produced the profile (model and parameters, or a file name).
    """

    x: np.ndarray
    elevation: np.ndarray
    source: str = ""

    def __post_init__(self) -> None:
        x = np.asarray(self.x, dtype=float)
        z = np.asarray(self.elevation, dtype=float)
        if z.ndim == 1:
            z = z[None, :]
        if x.ndim != 1 or x.size < 2:
            raise InputError("profile.x", x.shape, "must be a 1-D array of at least 2 stations")
        if z.ndim != 2 or z.shape[1] != x.size:
            raise InputError("profile.elevation", z.shape, f"must have shape (n_tracks, {x.size})")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(z))):
            raise InputError("profile", "non-finite values",
                             "stations and elevations must be finite")
        if np.any(np.diff(x) <= 0.0):
            raise InputError("profile.x", "not increasing", "stations must be strictly increasing")
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "elevation", z)

    @property
    def n_tracks(self) -> int:
        """Number of wheel tracks."""
        return self.elevation.shape[0]

    @property
    def length(self) -> float:
        """x[-1] - x[0] [m]."""
        return float(self.x[-1] - self.x[0])

    @property
    def dx(self) -> float | None:
        """The station spacing [m] if uniform (to 1e-6 relative), else None."""
        d = np.diff(self.x)
        return float(d.mean()) if np.ptp(d) <= 1e-6 * d.mean() else None

    def _track(self, track: int) -> np.ndarray:
        if not isinstance(track, int | np.integer) or not 0 <= track < self.n_tracks:
            raise InputError("track", track, f"must be an integer 0 .. {self.n_tracks - 1}")
        return self.elevation[track]

    def _check_inside(self, x: np.ndarray, outside: float | None) -> None:
        if outside is None and x.size:
            lo, hi = self.x[0], self.x[-1]
            tol = 1e-9 * max(1.0, abs(lo), abs(hi))
            if x.min() < lo - tol or x.max() > hi + tol:
                raise InputError("x", f"[{x.min():.6g}, {x.max():.6g}]",
                                 f"the road profile covers only {lo:.6g} .. {hi:.6g} m; "
                                 "lengthen it or pass outside=0.0")

    def elevation_at(self, x: np.ndarray | float, track: int = 0, *,
                     outside: float | None = None) -> np.ndarray:
        """Elevation [m] at stations ``x`` [m] by linear interpolation.

        Parameters
        ----------
        x : float or array_like
            Stations [m], any shape.
        track : int
            Wheel track (0 left, 1 right).
        outside : float, optional
            Value returned outside the profile; by default a station outside raises
            :class:`InputError`.
        """
        xq = np.asarray(x, dtype=float)
        z = self._track(track)
        self._check_inside(xq, outside)
        fill = 0.0 if outside is None else outside
        return np.interp(xq, self.x, z, left=fill, right=fill)

    def slope_at(self, x: np.ndarray | float, track: int = 0, *,
                 outside: float | None = None) -> np.ndarray:
        """Slope dr/dx [m/m] at stations ``x`` [m].

        The slope at the stations is the second-order finite difference
        (``numpy.gradient``), interpolated linearly between them, so it is continuous
        and second-order accurate for a smooth profile. Outside the profile the slope is
        ``outside`` when given (0.0 for a flat run-on), else :class:`InputError`.
        """
        xq = np.asarray(x, dtype=float)
        self._track(track)
        self._check_inside(xq, outside)
        fill = 0.0 if outside is None else outside
        return np.interp(xq, self.x, self._gradient[track], left=fill, right=fill)

    @cached_property
    def slope_wavelength_min(self) -> float:
        """Shortest wavelength that matters [m]: the one below which 1 % of the slope
        variance lies, from the Hann-windowed periodogram of track 0 (the window keeps the
        leakage of the profile's ends out of the short waves); computed once (every speed
        of a run asks it for its time step)."""
        z = np.asarray(self.elevation, dtype=float)[0]
        dx = float(np.mean(np.diff(self.x)))
        n = np.fft.rfftfreq(z.size, dx)
        slope_power = np.abs(np.fft.rfft((z - z.mean()) * np.hanning(z.size))) ** 2 * n ** 2
        cum = np.cumsum(slope_power)
        if not cum[-1] > 0.0:
            return 20.0 * dx          # a flat profile: no road limit beyond its sampling
        return float(1.0 / n[np.searchsorted(cum, 0.99 * cum[-1])])

    @cached_property
    def _gradient(self) -> np.ndarray:
        """dr/dx at the stations, (n_tracks, n_x), computed once (calls come per time step)."""
        edge = 2 if self.x.size > 2 else 1
        return np.gradient(self.elevation, self.x, axis=1, edge_order=edge)


@dataclass(frozen=True)
class Coherence:
    r"""Coherence of two parallel wheel tracks of an isotropic road surface.

    For an isotropic surface whose single-track PSD is G(n) ∝ n^-w, the coherency
    (real cross-PSD over the auto-PSD) of two tracks a distance B apart is
    (Dodds & Robson 1973; Kamash & Robson 1978, J. Sound Vib. 57(1) 89-100):

    .. math:: \rho(n) = \frac{2^{1-\nu}}{\Gamma(\nu)}\,z^{\nu} K_\nu(z),\qquad
              z = 2\pi n B,\quad \nu = w/2,

    (for w = 2: ρ = z K1(z)); ρ → 1 for long waves and → 0 for waves short compared
    with B. The magnitude-squared coherence a Welch estimate returns is ρ².

    The right track is built from the left one's components and independent ones:
    :math:`c_R = a_k(\rho_k e^{i\varphi_k} + \sqrt{1-\rho_k^2}\,e^{i\psi_k})`, whose
    expected auto-PSD is the left track's and expected coherency ρ_k.

    Parameters
    ----------
    track_spacing : float
        B, distance between the wheel tracks [m] (the vehicle's track width).
    waviness : float, optional
        w of the surface; by default the PSD's own waviness.
    """

    track_spacing: float
    waviness: float | None = None

    def __post_init__(self) -> None:
        if not (np.isfinite(self.track_spacing) and self.track_spacing > 0.0):
            raise InputError("track_spacing", self.track_spacing, "must be finite and > 0 m")
        if self.waviness is not None and not (np.isfinite(self.waviness) and self.waviness > 0):
            raise InputError("coherence_waviness", self.waviness, "must be finite and > 0")

    def coherency(self, n: np.ndarray, waviness: float | None = None) -> np.ndarray:
        """ρ(n) in [0, 1] at n [cycle/m]; ``waviness`` is used when the object has none."""
        w = self.waviness if self.waviness is not None else (2.0 if waviness is None else waviness)
        nu = 0.5 * w
        z = 2.0 * np.pi * np.asarray(n, dtype=float) * self.track_spacing
        with np.errstate(over="ignore", invalid="ignore"):
            rho = 2.0 ** (1.0 - nu) / gamma_fn(nu) * z**nu * kv(nu, z)
        # z -> 0: the limit is 1 (kv overflows first); large z: underflow to 0
        return np.clip(np.where(np.isfinite(rho), rho, 1.0), 0.0, 1.0)


def _sum_of_cosines(coef: np.ndarray, freq: np.ndarray, x0: float, dx: float, n_x: int,
                    ) -> np.ndarray:
    """Re Σ_k coef[t, k] exp(i 2π freq_k x_j) at x_j = x0 + j dx, shape (n_tracks, n_x),
    for any frequencies (the jittered ones; midpoint frequencies: :func:`uniform_sum`).

    The stations are split as j = p Q + q, so exp(i2πn(x0 + pQdx + q dx)) factors into a
    (P x N) and an (N x Q) matrix and the sum becomes one matrix product per block of
    frequencies: exact, vectorised and fast (BLAS), with memory bounded by _BLOCK_BYTES.
    """
    n_tracks, n_terms = coef.shape
    q_len = int(np.ceil(np.sqrt(n_x)))
    p_len = int(np.ceil(n_x / q_len))
    xp = x0 + np.arange(p_len) * (q_len * dx)
    xq = np.arange(q_len) * dx
    block = max(1, int(_BLOCK_BYTES // (16 * (n_tracks * p_len + q_len))))
    out = np.zeros((n_tracks, p_len, q_len))
    for s in range(0, n_terms, block):
        f = freq[s : s + block]
        right = np.exp(2j * np.pi * np.outer(f, xq))  # (Nb, Q)
        right_re, right_im = np.ascontiguousarray(right.real), np.ascontiguousarray(right.imag)
        base = np.exp(2j * np.pi * np.outer(xp, f))  # (P, Nb)
        for t in range(n_tracks):
            left = base * coef[t, s : s + block]
            # Re(L R) with two real products: half the work of a complex product
            out[t] += np.ascontiguousarray(left.real) @ right_re
            out[t] -= np.ascontiguousarray(left.imag) @ right_im
    return out.reshape(n_tracks, -1)[:, :n_x]


def frequency_grid(wavelength_min: float, wavelength_max: float, n_terms: int,
                   ) -> tuple[np.ndarray, float]:
    """Midpoint frequencies n_k [cycle/m] of N equal cells of the band, and Δn."""
    n_min, n_max = 1.0 / wavelength_max, 1.0 / wavelength_min
    dn = (n_max - n_min) / n_terms
    return n_min + (np.arange(n_terms) + 0.5) * dn, dn


def _check_synthesis(length: float, dx: float, n_terms: int, wavelength_min: float,
                     wavelength_max: float) -> None:
    for name, v in (("length", length), ("dx", dx), ("wavelength_min", wavelength_min),
                    ("wavelength_max", wavelength_max)):
        if not (np.isfinite(v) and v > 0.0):
            raise InputError(name, v, "must be finite and > 0 m")
    if wavelength_min >= wavelength_max:
        raise InputError("wavelength_min", wavelength_min,
                         f"must be < wavelength_max = {wavelength_max!r} m")
    if dx >= 0.5 * wavelength_min:
        raise InputError("dx", dx, f"must be < wavelength_min / 2 = {wavelength_min / 2:.6g} m "
                         "(otherwise the shortest waves alias)")
    if not isinstance(n_terms, int | np.integer) or n_terms < 1:
        raise InputError("n_terms", n_terms, "must be an integer >= 1")


def synthesize(psd: RoadPSD, *, length: float, rng: np.random.Generator | int,
               x_start: float = 0.0, dx: float = 0.05, n_terms: int = 2000,
               wavelength_min: float = 0.5, wavelength_max: float = 50.0,
               tracks: Literal["identical"] | Coherence = "identical",
               jitter: bool = False) -> RoadProfile:
    """Generate a random road profile from a PSD by the sum of cosines (paper eqs. 2-3).

    Parameters
    ----------
    psd : RoadPSD
        Target spectrum (one-sided G(n) [m³]).
    length : float
        Profile length [m]; the stations x_start + j dx cover at least this length.
    rng : numpy.random.Generator or int
        Source of the random phases (a seed makes a new default_rng); never the global state.
    x_start, dx : float
        First station and spacing [m]; dx < wavelength_min / 2.
    n_terms : int
        N, number of cosines.
    wavelength_min, wavelength_max : float
        Band of wavelengths [m] (paper: 0.5 and 50 m).
    tracks : "identical" or Coherence
        Two identical tracks (the paper) or two tracks correlated by ``Coherence``.
    jitter : bool
        Draw each frequency uniformly inside its cell instead of at its midpoint.

    Returns
    -------
    RoadProfile
        Two tracks (rows 0 left, 1 right) at uniform stations.
    """
    _check_synthesis(length, dx, n_terms, wavelength_min, wavelength_max)
    if not (tracks == "identical" or isinstance(tracks, Coherence)):
        raise InputError("tracks", tracks, "must be 'identical' or a Coherence")
    gen = as_generator(rng)
    n_k, dn = frequency_grid(wavelength_min, wavelength_max, int(n_terms))
    phase = gen.uniform(0.0, 2.0 * np.pi, n_k.size)
    if jitter:
        n_k = n_k + gen.uniform(-0.5 * dn, 0.5 * dn, n_k.size)
    amp = np.sqrt(2.0 * psd.one_sided(n_k) * dn)  # eq. 3 for the one-sided G
    left = amp * np.exp(1j * phase)
    if isinstance(tracks, Coherence):
        rho = tracks.coherency(n_k, psd.waviness)
        psi = gen.uniform(0.0, 2.0 * np.pi, n_k.size)
        right = amp * (rho * np.exp(1j * phase) + np.sqrt(1.0 - rho**2) * np.exp(1j * psi))
        coef = np.vstack([left, right])
        how = f"coherent tracks B = {tracks.track_spacing:g} m"
    else:
        coef = left[None, :]
        how = "identical tracks"
    n_x = int(np.ceil(length / dx - 1e-9)) + 1
    if jitter:
        z = _sum_of_cosines(coef, n_k, x_start, dx, n_x)
    else:       # midpoint frequencies n_k = n_k[0] + k dn: one chirp-z transform
        z = uniform_sum(coef, n_k[0], dn, x_start, dx, n_x)
    if z.shape[0] == 1:
        z = np.vstack([z, z])
    x = x_start + dx * np.arange(n_x)
    src = (f"{psd.describe()}; {wavelength_min:g}-{wavelength_max:g} m, N = {n_terms}, "
           f"dx = {dx:g} m, {how}{', jitter' if jitter else ''}")
    return RoadProfile(x, z, src)
