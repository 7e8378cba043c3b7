"""``[road]``: the roughness of the road (a PSD model, a measured profile or a smooth road).

Lengths in m, spatial frequencies in cycle/m, PSD values in m³ (one-sided, see
docs/roughness.md); only ``iri_m_per_km`` carries m/km, as its name says. The paper's
case (section 2.3) is :meth:`RoadInput.paper`: Honda alpha = 1.5e-6, beta = 1.85,
wavelengths 0.5-50 m, calibrated to IRI = 4.10 m/km.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field, ValidationInfo, field_validator

from bridgedyn.errors import InputError
from bridgedyn.inputs.base import Frozen
from bridgedyn.road.iri import (
    BASE_LENGTH,
    LEAD_IN,
    MAX_ROAD_IRI,
    calibrate_to_iri,
    calibrated_profile,
    check_road_iri,
    iri_of_profile,
)
from bridgedyn.road.measured import read_profile_csv, resample
from bridgedyn.road.profile import Coherence, RoadProfile, synthesize
from bridgedyn.road.psd import ISO8608PSD, HondaPSD, HondaReading, RoadPSD, TablePSD

#: The paper's reading of its alpha: with wavenumbers in rad/m alpha = 1.5e-6 gives an
#: expected IRI of 3.96 m/km, beside the 4.10 quoted; in cycle/m it would give 8.65.
PAPER_ALPHA_READING: HondaReading = "two-sided-radians"


class RoadInput(Frozen):
    """Road roughness input.

    Attributes
    ----------
    psd : {"honda", "iso8608", "table", "smooth"}
        Spectrum model; "smooth" is a perfectly flat road. Ignored with ``profile_csv``.
    profile_csv : str, optional
        A measured profile (station, elevation[, second track], m) used instead of a PSD.
        Its stations are in the deck's frame: station 0 is the deck start (the first
        abutment), the road before the deck has negative stations.
    profile_station_offset : float
        Added to the stations of ``profile_csv`` [m] to put them in the deck's frame;
        e.g. a profile written by ``bridgedyn profile --out`` starts at 0, and an offset
        of minus the road needed before the deck (the error of a profile too short says
        how much) makes it usable as it is.
    alpha, beta, alpha_reading
        Honda S = alpha n^-beta and how alpha is read (see :class:`~bridgedyn.road.HondaPSD`).
    road_class, gd0, waviness
        ISO 8608: class A-H or Gd(n0) [m³] at n0 = 0.1 cycle/m, and the waviness w.
    n, G
        Table PSD: spatial frequencies [cycle/m] and one-sided G [m³]; must cover the band.
    iri_m_per_km : float, optional
        Target IRI [m/km]: the PSD is scaled so the generated profile has it.
    wavelength_min, wavelength_max : float
        Band of the synthesised wavelengths [m], min < max.
    n_terms : int
        Number of cosines.
    dx : float
        Station spacing of the profile [m].
    tracks : {"identical", "coherent"}
        Two identical wheel tracks (the paper) or tracks correlated by the isotropic
        coherence with ``track_spacing`` [m] (and ``coherence_waviness``, default the PSD's).
    jitter : bool
        Random frequencies inside each cell (no periodicity) instead of midpoints.
    """

    psd: Literal["honda", "iso8608", "table", "smooth"] = "honda"
    profile_csv: str | None = Field(
        None, description="measured profile CSV (station, elevation[, second track], m); "
                          "stations in the deck's frame: 0 = deck start, the approach negative")
    profile_station_offset: float = Field(
        0.0, ge=-1e5, le=1e5,
        description="added to the stations of profile_csv to put them in the deck's frame "
                    "(0 = deck start) [m]; within ±100 km")
    alpha: float = Field(1.5e-6, gt=0, le=1.0, allow_inf_nan=False,
                         description="Honda alpha [m² or as alpha_reading says]; <= 1 (roads "
                                     "are ~1e-7-1e-4)")
    beta: float = Field(1.85, gt=0, le=5, allow_inf_nan=False)
    alpha_reading: HondaReading = PAPER_ALPHA_READING
    road_class: Literal["A", "B", "C", "D", "E", "F", "G", "H"] | None = None
    gd0: float | None = Field(None, gt=0, le=1.0, allow_inf_nan=False,
                              description="ISO 8608 Gd(n0) [m³]; <= 1 (class H is 1.6e-2)")
    waviness: float = Field(2.0, gt=0, le=5, allow_inf_nan=False)
    n: tuple[float, ...] | None = None
    G: tuple[float, ...] | None = None
    iri_m_per_km: float | None = Field(
        None, gt=0, le=MAX_ROAD_IRI, allow_inf_nan=False,
        description="target IRI [m/km]; <= 30 (no road is rougher: poor unpaved roads "
                    "reach 20-25, Sayers et al. 1986)")
    wavelength_min: float = Field(0.5, ge=0.01, le=1000.0, allow_inf_nan=False,
                                  description="shortest wavelength [m]; 0.01-1000 (shorter "
                                              "is texture, filtered by the tyre contact)")
    wavelength_max: float = Field(50.0, gt=0, le=1000.0, allow_inf_nan=False,
                                  description="longest wavelength [m]; <= 1000")
    n_terms: int = Field(2000, ge=10, le=200_000)
    dx: float = Field(0.05, ge=1e-3, le=1.0, allow_inf_nan=False,
                      description="station spacing of the profile [m]; 0.001-1")
    tracks: Literal["identical", "coherent"] = "identical"
    track_spacing: float | None = Field(None, gt=0, le=10, allow_inf_nan=False)
    coherence_waviness: float | None = Field(None, gt=0, le=5, allow_inf_nan=False)
    jitter: bool = False

    @field_validator("profile_csv")
    @classmethod
    def _csv_or_psd(cls, v: str | None, info: ValidationInfo) -> str | None:
        if v is not None and info.data.get("psd") not in (None, "honda"):
            msg = f"give either profile_csv or psd = {info.data['psd']!r}, not both"
            raise ValueError(msg)
        return v

    @field_validator("road_class", "gd0", "n", "G")
    @classmethod
    def _applies(cls, v: object, info: ValidationInfo) -> object:
        wanted = "iso8608" if info.field_name in ("road_class", "gd0") else "table"
        if v is not None and info.data.get("psd") not in (wanted, None):
            msg = f"applies to psd = {wanted!r} only (psd is {info.data['psd']!r})"
            raise ValueError(msg)
        return v

    @field_validator("gd0")
    @classmethod
    def _iso_level(cls, v: float | None, info: ValidationInfo) -> float | None:
        cls_given = info.data.get("road_class") is not None
        if info.data.get("psd") == "iso8608" and not info.data.get("profile_csv"):
            if v is None and not cls_given:
                msg = "psd = 'iso8608' needs road_class (A-H) or gd0 [m³]"
                raise ValueError(msg)
            if v is not None and cls_given:
                msg = "give road_class or gd0, not both"
                raise ValueError(msg)
        return v

    @field_validator("G")
    @classmethod
    def _table(cls, v: tuple[float, ...] | None, info: ValidationInfo) -> tuple[float, ...] | None:
        if info.data.get("psd") != "table" or info.data.get("profile_csv"):
            return v
        n = info.data.get("n")
        if n is None or v is None:
            msg = "psd = 'table' needs the lists n [cycle/m] and G [m³]"
            raise ValueError(msg)
        try:
            TablePSD(np.array(n), np.array(v))
        except InputError as exc:
            msg = f"bad PSD table: {exc}"
            raise ValueError(msg) from None
        return v

    @field_validator("iri_m_per_km")
    @classmethod
    def _iri_needs_psd(cls, v: float | None, info: ValidationInfo) -> float | None:
        if v is not None and (info.data.get("profile_csv") or info.data.get("psd") == "smooth"):
            msg = "a target IRI applies to a PSD road only (not to a smooth or measured road)"
            raise ValueError(msg)
        return v

    @field_validator("wavelength_max")
    @classmethod
    def _band(cls, v: float, info: ValidationInfo) -> float:
        lo = info.data.get("wavelength_min")
        if lo is not None and v <= lo:
            msg = (f"must be > wavelength_min = {lo!r} m "
                   "(the band is wavelength_min < wavelength_max)")
            raise ValueError(msg)
        n_lo = info.data.get("n")
        if info.data.get("psd") == "table" and n_lo and lo is not None and (
                1.0 / v < min(n_lo) * (1 - 1e-9) or 1.0 / lo > max(n_lo) * (1 + 1e-9)):
            msg = (f"the band {lo!r}-{v!r} m ({1 / v:.4g}-{1 / lo:.4g} cycle/m) must lie within "
                   f"the PSD table n = {min(n_lo):.4g}-{max(n_lo):.4g} cycle/m")
            raise ValueError(msg)
        return v

    @field_validator("dx")
    @classmethod
    def _spacing(cls, v: float, info: ValidationInfo) -> float:
        lo = info.data.get("wavelength_min")
        if lo is not None and v >= 0.5 * lo:
            msg = (f"must be < wavelength_min / 2 = {lo / 2:.6g} m "
                   "so the shortest waves do not alias")
            raise ValueError(msg)
        return v

    @field_validator("track_spacing")
    @classmethod
    def _spacing_needed(cls, v: float | None, info: ValidationInfo) -> float | None:
        if info.data.get("tracks") == "coherent" and v is None:
            msg = "tracks = 'coherent' needs track_spacing [m] (the vehicle's track width)"
            raise ValueError(msg)
        return v

    @classmethod
    def paper(cls) -> RoadInput:
        """The paper's road (section 2.3, Fig. 5): Honda 1.5e-6, 1.85, 0.5-50 m, IRI 4.10."""
        return cls(psd="honda", alpha=1.5e-6, beta=1.85, alpha_reading=PAPER_ALPHA_READING,
                   wavelength_min=0.5, wavelength_max=50.0, iri_m_per_km=4.10)

    def build_psd(self) -> RoadPSD | None:
        """The PSD model (before any IRI calibration), None for a smooth or measured road."""
        if self.profile_csv is not None or self.psd == "smooth":
            return None
        if self.psd == "honda":
            return HondaPSD(self.alpha, self.beta, self.alpha_reading)
        if self.psd == "iso8608":
            return ISO8608PSD(road_class=self.road_class, gd0=self.gd0, waviness=self.waviness)
        return TablePSD(np.array(self.n), np.array(self.G))

    def _synthesis(self) -> dict:
        tracks: str | Coherence = "identical"
        if self.tracks == "coherent":
            tracks = Coherence(self.track_spacing, self.coherence_waviness)
        return dict(dx=self.dx, n_terms=self.n_terms, wavelength_min=self.wavelength_min,
                    wavelength_max=self.wavelength_max, tracks=tracks, jitter=self.jitter)

    def target_psd(self, *, length: float, rng: np.random.Generator | int,
                   x_start: float = 0.0) -> RoadPSD | None:
        """The PSD the profile is drawn from: calibrated to ``iri_m_per_km`` when given.

        None for a smooth or measured road. The calibration uses the same random numbers
        as :meth:`build_profile` with the same ``length``, ``rng`` and ``x_start``.
        """
        psd = self.build_psd()
        if psd is not None and self.iri_m_per_km is not None:
            psd, _ = calibrate_to_iri(psd, self.iri_m_per_km, length=length, rng=rng,
                                      x_start=x_start, **self._synthesis())
        return psd

    def _measured(self, x_start: float, length: float) -> RoadProfile:
        """The measured profile in the deck's frame, checked to cover [x_start, + length]."""
        raw = read_profile_csv(self.profile_csv, "road.profile_csv")
        raw = RoadProfile(raw.x + self.profile_station_offset, raw.elevation, raw.source)
        prof = resample(raw, self.dx)
        end = x_start + length
        if prof.x[0] > x_start + 1e-9 or prof.x[-1] < end - 1e-9:
            shift = x_start - prof.x[0] + self.profile_station_offset
            fits = prof.length >= length - 1e-9
            hint = (f"set road.profile_station_offset = {shift:.6g} to start it at "
                    f"{x_start:.6g} m" if fits else
                    f"the profile is {prof.length:.6g} m long; {length:.6g} m are needed")
            raise InputError("road.profile_csv", self.profile_csv,
                             f"covers deck stations {prof.x[0]:.6g} to {prof.x[-1]:.6g} m "
                             f"(station 0 = deck start, after profile_station_offset = "
                             f"{self.profile_station_offset:g}); {x_start:.6g} to {end:.6g} m "
                             f"is needed: {hint}")
        if prof.length > LEAD_IN + BASE_LENGTH:
            check_road_iri(iri_of_profile(prof, 0), "road.profile_csv")
        z = prof.elevation if prof.n_tracks > 1 else np.vstack([prof.elevation] * 2)
        return RoadProfile(prof.x, z, prof.source)

    def build_profile(self, *, length: float, rng: np.random.Generator | int,
                      x_start: float = 0.0) -> RoadProfile:
        """The road profile (two tracks) over [x_start, x_start + length] [m].

        A smooth road is zeros; a measured one is read, resampled at ``dx`` and checked to
        cover the range; a PSD road is synthesised (and first calibrated to
        ``iri_m_per_km`` when given, with the same random numbers). A generator ``rng``
        is advanced by the synthesis only (the calibration works on copies of its state).
        """
        if not (np.isfinite(length) and length > 0.0):
            raise InputError("length", length, "must be finite and > 0 m")
        if self.profile_csv is not None:
            return self._measured(x_start, length)
        psd = self.build_psd()
        if psd is not None and self.iri_m_per_km is not None:
            # Drawn once and scaled (what target_psd's PSD gives with the same rng).
            return calibrated_profile(psd, self.iri_m_per_km, length=length, rng=rng,
                                      x_start=x_start, **self._synthesis())[1]
        if psd is None:
            n_x = int(np.ceil(length / self.dx - 1e-9)) + 1
            x = x_start + self.dx * np.arange(n_x)
            return RoadProfile(x, np.zeros((2, n_x)), "smooth road")
        return synthesize(psd, length=length, x_start=x_start, rng=rng, **self._synthesis())
