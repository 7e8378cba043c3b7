"""Frýba's series solution: a constant force crossing a simply supported beam.

A force P moves at constant speed c over an Euler-Bernoulli beam of span L,
bending stiffness EI and mass μ per length, with viscous damping
``2 μ ω_b ẇ`` (Frýba's damping model: the same ω_b for every mode, so the
modal damping ratio of mode j is ``ζ_j = ω_b / ω_j = ζ_1 / j²``). The
deflection is the sum over the sine modes ``sin(jπx/L)`` of damped
oscillators driven by ``sin(j π c t / L)`` while the force is on the beam,
followed by their free vibration after it has left. Everything is written in
Frýba's dimensionless form: the deflection divided by the static midspan
deflection ``v0 = P L³ / (48 EI)`` and the speed parameter

.. math:: \\alpha = \\frac{c}{2 f_1 L} = \\frac{\\omega}{\\omega_{(1)}},
          \\qquad \\omega = \\pi c / L.

With the first term only and no damping, the midspan deflection when the
force leaves the beam at ``α = 1`` is exactly ``(96/π⁴)(π/2) = 48/π³``
(≈ 1.548): the first mode is driven at resonance for half a period.

References
----------
Frýba, L. (1999). Vibration of Solids and Structures under Moving Loads,
3rd ed., Thomas Telford, London; chapter 1 "Simply supported beam subjected
to a moving constant force", sections 1.2 (solution) and 1.3 (no damping,
light damping).
Olsson, M. (1991). On the fundamental moving load problem. J. Sound Vib.
145(2), 299-307 (reference data and finite-element comparison).
"""

from __future__ import annotations

import numpy as np
import scipy.optimize as opt

from bridgedyn.errors import InputError


def _forced_from_rest(t, omega, zeta, big_omega):
    """y(t) and y'(t) of ``y'' + 2ζω y' + ω² y = sin(Ω t)`` from rest (ζ < 1)."""
    wd = omega * np.sqrt(1.0 - zeta ** 2)
    D = (omega ** 2 - big_omega ** 2) ** 2 + (2.0 * zeta * omega * big_omega) ** 2
    if zeta == 0.0 and abs(omega - big_omega) <= 1e-12 * omega:
        # Undamped resonance: y = (sin ωt − ωt cos ωt) / (2 ω²).
        y = (np.sin(omega * t) - omega * t * np.cos(omega * t)) / (2.0 * omega ** 2)
        yd = t * np.sin(omega * t) / 2.0
        return y, yd
    ap = (omega ** 2 - big_omega ** 2) / D          # particular: ap sin Ωt + bp cos Ωt
    bp = -2.0 * zeta * omega * big_omega / D
    A = -bp                                          # y(0) = 0
    B = (zeta * omega * A - ap * big_omega) / wd     # y'(0) = 0
    e = np.exp(-zeta * omega * t)
    c, s = np.cos(wd * t), np.sin(wd * t)
    y = ap * np.sin(big_omega * t) + bp * np.cos(big_omega * t) + e * (A * c + B * s)
    yd = (ap * big_omega * np.cos(big_omega * t) - bp * big_omega * np.sin(big_omega * t)
          + e * ((-zeta * omega * A + wd * B) * c + (-zeta * omega * B - wd * A) * s))
    return y, yd


def _free(tau, omega, zeta, y0, yd0):
    """Free vibration from (y0, y0') after a time tau (ζ < 1)."""
    wd = omega * np.sqrt(1.0 - zeta ** 2)
    e = np.exp(-zeta * omega * tau)
    return e * (y0 * np.cos(wd * tau) + (yd0 + zeta * omega * y0) / wd * np.sin(wd * tau))


def _check(alpha, damping_ratio, n_terms):
    if not (alpha > 0.0 and np.isfinite(alpha)):
        raise InputError("alpha", alpha, "the speed parameter must be a finite number > 0")
    if not (0.0 <= damping_ratio < 1.0):
        raise InputError("damping_ratio", damping_ratio, "must lie in [0, 1)")
    if not (isinstance(n_terms, int | np.integer) and n_terms >= 1):
        raise InputError("n_terms", n_terms, "must be an integer >= 1")


def fryba_deflection(xi, tau, alpha: float, *, damping_ratio: float = 0.0,
                     n_terms: int = 50) -> np.ndarray:
    """Dimensionless deflection ``v(x, t) / v0`` of the beam under the moving force.

    Parameters
    ----------
    xi : float or ndarray
        Position along the span as a fraction of L (0..1).
    tau : ndarray, shape (n_t,)
        Dimensionless time ``c t / L``: the force is at ``x = τ L`` while
        ``0 <= τ <= 1``; for ``τ > 1`` the beam vibrates freely.
    alpha : float
        Speed parameter ``c / (2 f1 L)``, > 0.
    damping_ratio : float, optional
        Damping ratio of the first mode, ``ω_b / ω_1`` (Frýba's β); mode j has
        ``ζ_1 / j²``.
    n_terms : int, optional
        Number of sine modes in the series.

    Returns
    -------
    ndarray, shape (n_xi, n_t) (or (n_t,) for a scalar ``xi``)
    """
    _check(alpha, damping_ratio, n_terms)
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    xi_arr = np.atleast_1d(np.asarray(xi, dtype=float))
    # Time unit: ω_1 = 1, so the force crosses in T = π / (α ω_1) ... in units of 1/ω_1.
    T = np.pi / alpha
    t = tau * T
    on = t <= T
    out = np.zeros((xi_arr.size, tau.size))
    for j in range(1, n_terms + 1):
        w = float(j * j)
        z = damping_ratio / (j * j)
        W = j * alpha                      # Ω_j / ω_1
        y = np.empty_like(t)
        y[on], _ = _forced_from_rest(t[on], w, z, W)
        if np.any(~on):
            yT, ydT = _forced_from_rest(np.array([T]), w, z, W)
            y[~on] = _free(t[~on] - T, w, z, yT[0], ydT[0])
        # Modal amplitude per unit v0: 2P/(μL) = (96/π⁴) v0 ω_1².
        out += (96.0 / np.pi ** 4) * np.outer(np.sin(j * np.pi * xi_arr), y)
    return out[0] if np.ndim(xi) == 0 else out


def fryba_daf(alpha: float, *, damping_ratio: float = 0.0, n_terms: int = 50,
              include_free_vibration: bool = False, n_points: int = 2001) -> float:
    """Midspan dynamic amplification ``max_t v(L/2, t) / v0`` (Frýba's dynamic coefficient).

    The maximum is over the passage of the force (0 <= τ <= 1), or also over
    one further fundamental period of free vibration when
    ``include_free_vibration``; it is found on a grid of ``n_points`` and
    refined by a bounded scalar search around the best grid point.
    """
    tau_end = 1.0 + (2.0 * alpha if include_free_vibration else 0.0)  # one period = 2α in τ
    tau = np.linspace(0.0, tau_end, n_points)
    v = fryba_deflection(0.5, tau, alpha, damping_ratio=damping_ratio, n_terms=n_terms)
    k = int(np.argmax(v))
    lo, hi = tau[max(k - 1, 0)], tau[min(k + 1, tau.size - 1)]
    if hi > lo:
        res = opt.minimize_scalar(
            lambda s: -fryba_deflection(0.5, np.array([s]), alpha, damping_ratio=damping_ratio,
                                        n_terms=n_terms)[0],
            bounds=(lo, hi), method="bounded", options={"xatol": 1e-10})
        return float(max(-res.fun, v[k]))
    return float(v[k])
