"""Plan alignment of a deck axis: a chain of straight and circular segments.

Stations ``s`` [m] run from 0 at the first abutment along the *plan projection*
of the deck axis (equal to the true length when the grade is zero; a 5 % grade
changes lengths by 0.12 %). The chain starts at ``start`` with the plan heading
``heading`` [rad, from global X towards Y]. Each segment keeps the tangent
continuous. A radius is signed: positive = the axis turns to the left (towards
+e_y), negative = to the right, ``inf`` = straight.

Deck frame at a station (the package convention): e_x = unit tangent in the
direction of increasing station, e_y = e_z_global × e_x normalised (horizontal,
to the left), e_z = e_x × e_y (global vertical up when the grade is zero).

Superelevation is a cross slope ``tan(alpha)`` given constant or as a table of
(station, slope) pairs, linear between them. The angle ``alpha`` [rad] is the
roll of the cross-section about +e_x (right-hand rule): **positive alpha = the
deck surface falls towards -e_y (the right-hand side)**, i.e. the banking of a
curve to the right. A curve to the left is banked by a negative slope.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from bridgedyn.errors import InputError


@dataclass(frozen=True)
class Segment:
    """One piece of the plan alignment.

    Attributes
    ----------
    length : float
        Plan length [m], > 0.
    radius : float
        Signed plan radius [m]: > 0 turns left, < 0 turns right, ``inf`` straight.
    """

    length: float
    radius: float = float("inf")

    @property
    def curvature(self) -> float:
        """Signed plan curvature 1/R [1/m] (0 on a straight)."""
        return 0.0 if np.isinf(self.radius) else 1.0 / self.radius


@dataclass(frozen=True, eq=False)
class Alignment:
    """A chain of segments with a constant grade and a superelevation law.

    Parameters
    ----------
    segments : tuple of Segment
        In station order.
    start : array_like, shape (3,)
        Global position of station 0 [m].
    heading : float
        Plan angle of the tangent at station 0 [rad], from X towards Y.
    grade : float
        Constant longitudinal slope dz/ds [-].
    superelevation : float or sequence of (station, slope)
        Cross slope tan(alpha) [-], sign as in the module docstring.
    """

    segments: tuple[Segment, ...]
    start: np.ndarray = field(default_factory=lambda: np.zeros(3))
    heading: float = 0.0
    grade: float = 0.0
    superelevation: float | tuple[tuple[float, float], ...] = 0.0

    def __post_init__(self) -> None:
        if not self.segments:
            raise InputError("alignment.segments", (), "needs at least one segment")
        for i, seg in enumerate(self.segments):
            if not (seg.length > 0 and np.isfinite(seg.length)):
                raise InputError(f"alignment.segments[{i}].length", seg.length, "must be > 0")
            if seg.radius == 0 or np.isnan(seg.radius):
                raise InputError(f"alignment.segments[{i}].radius", seg.radius,
                                 "must be non-zero (inf for a straight)")
        object.__setattr__(self, "start", np.asarray(self.start, dtype=float).reshape(3))
        # Start station, plan position and heading of each segment, chained.
        s0, xy, th = [0.0], [self.start[:2].copy()], [float(self.heading)]
        for seg in self.segments[:-1]:
            p, t = _advance(xy[-1], th[-1], seg.curvature, seg.length)
            s0.append(s0[-1] + seg.length)
            xy.append(p)
            th.append(t)
        object.__setattr__(self, "_s0", np.array(s0))
        object.__setattr__(self, "_xy0", np.array(xy))
        object.__setattr__(self, "_th0", np.array(th))
        object.__setattr__(self, "_k", np.array([seg.curvature for seg in self.segments]))

    # ------------------------------------------------------------------ basic
    @property
    def length(self) -> float:
        """Total plan length [m]."""
        return float(self._s0[-1] + self.segments[-1].length)

    def segment_index(self, station) -> np.ndarray:
        """Index of the segment holding each station (a boundary belongs to the next one)."""
        s = np.atleast_1d(np.asarray(station, dtype=float))
        tol = 1e-9 * max(self.length, 1.0)
        if np.any(s < -tol) or np.any(s > self.length + tol):
            bad = s[(s < -tol) | (s > self.length + tol)][0]
            raise InputError("station", float(bad), f"must lie in [0, {self.length:g}] m")
        return np.clip(np.searchsorted(self._s0, s, side="right") - 1, 0, len(self.segments) - 1)

    def _local(self, station):
        s = np.atleast_1d(np.asarray(station, dtype=float))
        i = self.segment_index(s)
        return i, s - self._s0[i]

    def plan_heading(self, station) -> np.ndarray:
        """Plan angle of the tangent [rad], shape (n,)."""
        i, ds = self._local(station)
        return self._th0[i] + self._k[i] * ds

    def position(self, station) -> np.ndarray:
        """Global position of the deck axis [m], shape (n, 3)."""
        s = np.atleast_1d(np.asarray(station, dtype=float))
        i, ds = self._local(s)
        th0, k = self._th0[i], self._k[i]
        straight = k == 0.0
        ks = np.where(straight, 1.0, k)
        th1 = th0 + k * ds
        dx = np.where(straight, ds * np.cos(th0), (np.sin(th1) - np.sin(th0)) / ks)
        dy = np.where(straight, ds * np.sin(th0), -(np.cos(th1) - np.cos(th0)) / ks)
        xy = self._xy0[i] + np.column_stack([dx, dy])
        z = self.start[2] + self.grade * s
        return np.column_stack([xy, z])

    def tangent(self, station) -> np.ndarray:
        """Unit tangent e_x [-], shape (n, 3), including the grade."""
        th = self.plan_heading(station)
        t = np.column_stack([np.cos(th), np.sin(th), np.full_like(th, self.grade)])
        return t / np.linalg.norm(t, axis=1, keepdims=True)

    def radius(self, station) -> np.ndarray:
        """Signed plan radius [m] (+ left, inf straight), shape (n,)."""
        i, _ = self._local(station)
        k = self._k[i]
        with np.errstate(divide="ignore"):
            return np.where(k == 0.0, np.inf, 1.0 / np.where(k == 0.0, 1.0, k))

    def frame(self, station) -> np.ndarray:
        """Deck frames, shape (n, 3, 3): rows e_x (tangent), e_y (left), e_z (up).

        e_y = e_Z × e_x normalised and e_z = e_x × e_y, the cross products written out
        component by component (the same operations as ``np.cross``, at a fraction of its
        cost for the tens of thousands of stations of a run), on contiguous components
        (the same numbers as on the frame's strided columns, at half the cost)."""
        th = self.plan_heading(station)
        c, sn, g = np.cos(th), np.sin(th), self.grade
        norm = np.sqrt(c * c + sn * sn + g * g)
        x0, x1, x2 = c / norm, sn / norm, g / norm
        norm = np.sqrt(x1 * x1 + x0 * x0)            # |(−x1, x0, 0)|
        y0, y1 = -x1 / norm, x0 / norm
        out = np.empty((th.size, 3, 3))
        out[:, 0, 0], out[:, 0, 1], out[:, 0, 2] = x0, x1, x2
        out[:, 1, 0], out[:, 1, 1], out[:, 1, 2] = y0, y1, 0.0
        out[:, 2, 0] = -(x2 * y1)
        out[:, 2, 1] = x2 * y0
        out[:, 2, 2] = x0 * y1 - x1 * y0
        return out

    def superelevation_angle(self, station) -> np.ndarray:
        """Cross-slope angle alpha [rad] (+ = surface falls to the right), shape (n,)."""
        s = np.atleast_1d(np.asarray(station, dtype=float))
        law = self.superelevation
        if isinstance(law, tuple):
            st = np.array([p[0] for p in law], dtype=float)
            sl = np.array([p[1] for p in law], dtype=float)
            slope = np.interp(s, st, sl)
        else:
            slope = np.full(s.shape, float(law))
        return np.arctan(slope)

    # ------------------------------------------------------------- projection
    def project(self, point) -> tuple[float, float]:
        """Station and lateral offset (+ left) of the axis point nearest to ``point``.

        Parameters
        ----------
        point : array_like, shape (2,) or (3,)
            Global X, Y [m] (Z ignored).

        Returns
        -------
        station, offset : float
            [m]; the inverse of ``position(s) + offset * e_y`` in plan.
        """
        p = np.asarray(point, dtype=float)[:2]
        best = (np.inf, 0.0, 0.0)
        for j, seg in enumerate(self.segments):
            xy0, th0, k = self._xy0[j], self._th0[j], self._k[j]
            t0 = np.array([np.cos(th0), np.sin(th0)])
            if k == 0.0:
                ds = float(np.clip((p - xy0) @ t0, 0.0, seg.length))
            else:
                centre = xy0 + np.array([-t0[1], t0[0]]) / k
                r = p - centre
                # Angle swept from the segment start in the direction of travel, in
                # [0, 2 pi); beyond the arc's opening angle the nearer end is taken (an
                # arc may open up to a semicircle and more, so no wrap at pi).
                a0 = np.arctan2(*(xy0 - centre)[::-1])
                a = np.arctan2(r[1], r[0])
                sweep = float(np.mod((a - a0) * np.sign(k), 2 * np.pi))
                opening = seg.length * abs(k)
                if sweep > opening:
                    sweep = opening if sweep - opening < 2 * np.pi - sweep else 0.0
                ds = float(np.clip(sweep / abs(k), 0.0, seg.length))
            q, th = _advance(xy0, th0, k, ds)
            n = np.array([-np.sin(th), np.cos(th)])
            d = p - q
            dist = float(np.hypot(*d))
            if dist < best[0] - 1e-12:
                best = (dist, float(self._s0[j] + ds), float(d @ n))
        return best[1], best[2]


def _advance(xy, heading, curvature, ds):
    """Plan position and heading after ``ds`` along an arc (or straight) from ``xy``."""
    xy = np.asarray(xy, dtype=float)
    if curvature == 0.0:
        return xy + ds * np.array([np.cos(heading), np.sin(heading)]), heading
    th1 = heading + curvature * ds
    d = np.array([np.sin(th1) - np.sin(heading), -(np.cos(th1) - np.cos(heading))]) / curvature
    return xy + d, th1
