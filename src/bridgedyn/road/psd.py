"""Road roughness spectra (PSD models) in one convention.

Every model answers ``one_sided(n) -> G(n)``: the **one-sided displacement PSD
in m³ (= m² per cycle/m) at the spatial frequency n [cycle/m]**, so that the
profile variance over a band is ``∫ G(n) dn`` and a cosine of amplitude
``sqrt(2 G(n_k) Δn)`` carries the power of its band. Synthesis, IRI and the
Welch estimates all work in this convention; each model converts its own
published definition to it (see the class docstrings and docs/roughness.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Literal, Protocol, runtime_checkable

import numpy as np

from bridgedyn.errors import InputError

#: Reference spatial frequency of ISO 8608 [cycle/m].
ISO_N0: float = 0.1

#: ISO 8608 road classes and Gd(n0) [m³], the geometric mean of each class's limits:
#: 16e-6 m³ for A (limits 8e-6 .. 32e-6 by the x4 progression), x4 per class.
ISO_CLASSES: dict[str, float] = {c: 16e-6 * 4.0**i for i, c in enumerate("ABCDEFGH")}

HondaReading = Literal["two-sided-cycles", "two-sided-radians"]


@runtime_checkable
class RoadPSD(Protocol):
    """What synthesis, calibration and plotting need from a roughness spectrum."""

    def one_sided(self, n: np.ndarray) -> np.ndarray:
        """One-sided displacement PSD G(n) [m³] at spatial frequencies n [cycle/m]."""
        ...

    def describe(self) -> str:
        """One line naming the model and its parameters."""
        ...

    def scaled(self, factor: float) -> RoadPSD:
        """The same model with G multiplied by ``factor`` (> 0)."""
        ...

    @property
    def waviness(self) -> float:
        """Log-log slope magnitude w of G (G ∝ n^-w), used by the coherence model."""
        ...


def _positive_frequencies(n: np.ndarray | float, field_name: str = "n") -> np.ndarray:
    arr = np.asarray(n, dtype=float)
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0.0):
        raise InputError(field_name, n, "spatial frequencies must be finite and > 0 cycle/m")
    return arr


def _check_factor(factor: float) -> float:
    if not (np.isfinite(factor) and factor > 0.0):
        raise InputError("factor", factor, "a PSD scale factor must be finite and > 0")
    return float(factor)


@dataclass(frozen=True)
class HondaPSD:
    r"""Honda et al. (1982) power law :math:`S = \alpha\,\omega^{-\beta}` (paper eq. 1).

    ``beta`` is 2.03 for asphalt and 1.85 for concrete pavements (paper, section 2.3).
    The paper defines the frequency as cycles per metre but pairs alpha with the IRI
    (Table 2) in a way that may assume rad/m, so both readings are offered; each is
    converted exactly to the package's one-sided G(n) [m³], n in cycle/m.

    **Reading 1, ``"two-sided-cycles"``** — S(n) two-sided in n [cycle/m], which is
    what eq. 3's amplitude :math:`a_k = 2\sqrt{S(n_k)\Delta n}` implies: a cosine of
    amplitude a_k has variance :math:`a_k^2/2 = 2 S \Delta n`, and equating it with the
    one-sided power :math:`G \Delta n` gives

    .. math:: G(n) = 2\,S(n) = 2\,\alpha\,n^{-\beta}.

    (Equivalently, :math:`\int_{-\infty}^{\infty} S\,dn = 2\int_0^\infty S\,dn`.)

    **Reading 2, ``"two-sided-radians"``** — S(Ω) two-sided in the wavenumber
    Ω = 2πn [rad/m], :math:`S(\Omega) = \alpha\,\Omega^{-\beta}`. The one-sided PSD in Ω is
    2S(Ω); conserving power, :math:`G(n)\,dn = 2S(\Omega)\,d\Omega` with dΩ = 2π dn:

    .. math:: G(n) = 4\pi\,S(2\pi n) = 4\pi\,(2\pi)^{-\beta}\,\alpha\,n^{-\beta}.

    For beta = 1.85 reading 2 gives 0.2096 times the PSD of reading 1
    (0.458 times its IRI).

    Parameters
    ----------
    alpha : float
        Roughness coefficient [m³ for reading 1; m^(2-β)·(rad/m)^(β-1) for reading 2].
    beta : float
        Exponent (waviness), > 0.
    reading : {"two-sided-cycles", "two-sided-radians"}
        How to read the paper's S and alpha (above).
    """

    alpha: float
    beta: float
    reading: HondaReading = "two-sided-cycles"

    def __post_init__(self) -> None:
        if not (np.isfinite(self.alpha) and self.alpha > 0.0):
            raise InputError("alpha", self.alpha, "must be finite and > 0")
        if not (np.isfinite(self.beta) and self.beta > 0.0):
            raise InputError("beta", self.beta,
                             "must be finite and > 0 (2.03 asphalt, 1.85 concrete)")
        if self.reading not in ("two-sided-cycles", "two-sided-radians"):
            raise InputError("alpha_reading", self.reading,
                             "must be 'two-sided-cycles' or 'two-sided-radians'")

    @property
    def coefficient(self) -> float:
        """C of the one-sided G(n) = C n^-beta [m³·(cycle/m)^beta]."""
        if self.reading == "two-sided-cycles":
            return 2.0 * self.alpha
        return 4.0 * np.pi * (2.0 * np.pi) ** (-self.beta) * self.alpha

    @property
    def waviness(self) -> float:
        return self.beta

    def one_sided(self, n: np.ndarray) -> np.ndarray:
        """One-sided G(n) [m³] at n [cycle/m]; see the class docstring for the conversion."""
        return self.coefficient * _positive_frequencies(n) ** (-self.beta)

    def describe(self) -> str:
        return f"Honda S = {self.alpha:.4g} n^-{self.beta:.3g} ({self.reading})"

    def scaled(self, factor: float) -> HondaPSD:
        return replace(self, alpha=self.alpha * _check_factor(factor))


@dataclass(frozen=True)
class ISO8608PSD:
    r"""ISO 8608 one-sided displacement PSD :math:`G_d(n) = G_d(n_0)\,(n/n_0)^{-w}`.

    n0 = 0.1 cycle/m; the standard's PSD is already one-sided in cycle/m, so it is used
    as is. A class (A-H) takes the geometric mean of its limits: 16e-6 m³ for A and x4
    per class (B 64e-6, C 256e-6, ...). Give either ``road_class`` or ``gd0``.

    Parameters
    ----------
    road_class : str, optional
        "A" .. "H".
    gd0 : float, optional
        Gd(n0) [m³].
    waviness : float
        w, 2.0 in the standard's classification.
    """

    road_class: str | None = None
    gd0: float | None = None
    waviness: float = 2.0

    def __post_init__(self) -> None:
        if (self.road_class is None) == (self.gd0 is None):
            raise InputError("road_class", self.road_class,
                             "give exactly one of road_class (A-H) or gd0 [m³]")
        if self.road_class is not None and self.road_class not in ISO_CLASSES:
            raise InputError("road_class", self.road_class, "must be one of A, B, C, D, E, F, G, H")
        if self.gd0 is not None and not (np.isfinite(self.gd0) and self.gd0 > 0.0):
            raise InputError("gd0", self.gd0, "must be finite and > 0 m³")
        if not (np.isfinite(self.waviness) and self.waviness > 0.0):
            raise InputError("waviness", self.waviness, "must be finite and > 0 (2.0 in ISO 8608)")

    @property
    def gd_n0(self) -> float:
        """Gd(n0) [m³] (the class value or the given gd0)."""
        return ISO_CLASSES[self.road_class] if self.road_class is not None else float(self.gd0)

    def one_sided(self, n: np.ndarray) -> np.ndarray:
        """One-sided Gd(n) [m³] at n [cycle/m]."""
        return self.gd_n0 * (_positive_frequencies(n) / ISO_N0) ** (-self.waviness)

    def describe(self) -> str:
        what = f"class {self.road_class}, " if self.road_class else ""
        return f"ISO 8608 {what}Gd(n0) = {self.gd_n0:.4g} m³, w = {self.waviness:.3g}"

    def scaled(self, factor: float) -> ISO8608PSD:
        return ISO8608PSD(gd0=self.gd_n0 * _check_factor(factor), waviness=self.waviness)


@dataclass(frozen=True, eq=False)
class TablePSD:
    """A user table of the one-sided G(n) [m³], interpolated linearly in log-log.

    Parameters
    ----------
    n : array_like, shape (m,)
        Spatial frequencies [cycle/m], strictly increasing, > 0, m >= 2.
    G : array_like, shape (m,)
        One-sided PSD values [m³], > 0.

    Frequencies outside [n[0], n[-1]] raise :class:`InputError` (no extrapolation).
    """

    n: np.ndarray
    G: np.ndarray
    _log_n: np.ndarray = field(init=False, repr=False)
    _log_g: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        n = np.asarray(self.n, dtype=float).ravel()
        g = np.asarray(self.G, dtype=float).ravel()
        if n.size < 2:
            raise InputError("n", self.n, "a PSD table needs at least 2 frequencies")
        if g.size != n.size:
            raise InputError("G", self.G, f"must have as many values as n ({n.size})")
        if not np.all(np.isfinite(n)) or n[0] <= 0.0 or np.any(np.diff(n) <= 0.0):
            raise InputError("n", self.n, "must be finite, > 0 and strictly increasing [cycle/m]")
        if not np.all(np.isfinite(g)) or np.any(g <= 0.0):
            raise InputError("G", self.G, "must be finite and > 0 [m³]")
        object.__setattr__(self, "n", n)
        object.__setattr__(self, "G", g)
        object.__setattr__(self, "_log_n", np.log(n))
        object.__setattr__(self, "_log_g", np.log(g))

    @property
    def waviness(self) -> float:
        """Least-squares log-log slope magnitude of the table."""
        return float(-np.polyfit(self._log_n, self._log_g, 1)[0])

    def one_sided(self, n: np.ndarray) -> np.ndarray:
        """G(n) [m³] by log-log interpolation; InputError outside the table."""
        arr = _positive_frequencies(n)
        lo, hi = self.n[0], self.n[-1]
        # a relative slack so that band edges computed in floating point still hit the table
        if np.any(arr < lo * (1 - 1e-12)) or np.any(arr > hi * (1 + 1e-12)):
            raise InputError("n", f"[{arr.min():.6g}, {arr.max():.6g}]",
                             f"the PSD table covers only {lo:.6g} .. {hi:.6g} cycle/m")
        return np.exp(np.interp(np.log(arr), self._log_n, self._log_g))

    def describe(self) -> str:
        return f"table PSD, {self.n.size} points over {self.n[0]:.4g}-{self.n[-1]:.4g} cycle/m"

    def scaled(self, factor: float) -> TablePSD:
        return TablePSD(self.n.copy(), self.G * _check_factor(factor))


def band_variance(psd: RoadPSD, n_min: float, n_max: float, n_points: int = 4001) -> float:
    """∫ G(n) dn [m²] over [n_min, n_max] (trapezoid on a log grid), the profile variance."""
    n = np.geomspace(n_min, n_max, n_points)
    return float(np.trapezoid(psd.one_sided(n), n))
