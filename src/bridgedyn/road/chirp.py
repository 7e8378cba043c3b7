r"""The sum of cosines on uniform frequencies and stations, by the chirp-z transform.

With midpoint frequencies :math:`n_k = n_0 + k\,\Delta n` and stations
:math:`x_j = x_0 + j\,\Delta x` the synthesis sum of :mod:`bridgedyn.road.profile`,

.. math:: y_j = \sum_k c_k\, e^{i 2\pi n_k x_j}
          = e^{i 2\pi n_0 x_j} \sum_k \big(c_k e^{i 2\pi k \Delta n x_0}\big)\, w^{jk},
          \qquad w = e^{i 2\pi \Delta n \Delta x},

is a chirp-z transform, evaluated exactly by Bluestein's identity
:math:`jk = (j^2 + k^2 - (j - k)^2)/2` as one FFT convolution: O((N + n_x) log) work
instead of N n_x. Its accuracy rests on the phases: the chirp's
:math:`\Delta n \Delta x\, k^2 / 2` reaches 10⁴ cycles and more, where plain double
products lose 10⁻¹¹ of the result (``scipy.signal.czt``'s ``w ** (k**2 / 2)``); every
phase here is reduced modulo one cycle from error-free products (Dekker's splitting), so
the sum is exact to round-off of the FFT (~1e-15 of the largest value, against ~1e-13 for
the blocked complex products it replaces).
"""

from __future__ import annotations

import numpy as np
import scipy.fft as sfft

#: Veltkamp's splitting constant for float64: 2**27 + 1.
_SPLIT = 134217729.0


def _split(a):
    """``a = hi + lo`` with hi and lo of at most 26 significant bits (products exact)."""
    c = _SPLIT * a
    hi = c - (c - a)
    return hi, a - hi


def _frac(x):
    """x minus its nearest integer, in [-0.5, 0.5] (exact for float64)."""
    return x - np.round(x)


def _two_product(a: float, b: float) -> tuple[float, float]:
    """``a b = p + e`` exactly (Dekker): p the rounded product, e its error."""
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    e = ((ah * bh - p) + ah * bl + al * bh) + al * bl
    return p, e


def cycles(m: np.ndarray, a: float, b: float) -> np.ndarray:
    """Fractional part of ``m · a · b`` [cycles] for floats m (array), a and b, to ~1e-16
    whatever the size of the product (m: integers or half-integers in the callers)."""
    p, e = _two_product(float(a), float(b))
    ph, pl = _split(p)
    mh, ml = _split(np.asarray(m, dtype=float))
    # Each partial product is exact; their fractions summed keep the phase to round-off.
    out = _frac(mh * ph) + _frac(mh * pl) + _frac(ml * ph) + _frac(ml * pl) + _frac(m * e)
    return _frac(out)


#: Memory budget of one block of stations [bytes]: the complex work arrays of a block
#: (chirp, two FFT operands and their transforms) stay about this size.
_BLOCK_BYTES = 32 * 2**20


def uniform_sum(coef: np.ndarray, n0: float, dn: float, x0: float, dx: float,
                n_x: int) -> np.ndarray:
    """Re Σ_k coef[t, k] exp(i 2π (n0 + k dn) x_j) at x_j = x0 + j dx, shape (n_tracks, n_x).

    The stations are taken in blocks (memory bounded by :data:`_BLOCK_BYTES`), each one
    chirp-z transform; a block starting at station j0 carries the exact phase of its
    offset (``cycles`` of the integers k·j0), so the blocks join without round-off.

    Parameters
    ----------
    coef : complex ndarray (n_tracks, N)
        Complex amplitudes of the N terms [m].
    n0, dn : float
        First frequency and spacing [cycle/m].
    x0, dx : float
        First station and spacing [m].
    n_x : int
        Number of stations.
    """
    coef = np.atleast_2d(np.asarray(coef, dtype=complex))
    n_tracks, n_terms = coef.shape
    k = np.arange(n_terms, dtype=float)
    c = coef * np.exp(2j * np.pi * cycles(k, dn, x0))                  # c_k e^{i2π k dn x0}
    block = max(n_terms, _BLOCK_BYTES // (16 * 6 * n_tracks) - n_terms)
    out = np.empty((n_tracks, n_x))
    for j0 in range(0, n_x, block):
        m = min(block, n_x - j0)
        # w^{j0 k}: the block's first station, exact for the integers k j0 (< 2**53).
        shift = np.exp(2j * np.pi * cycles(k * j0, dn, dx)) if j0 else 1.0
        y = _chirp_z(c * shift, dn, dx, m)
        j = np.arange(j0, j0 + m, dtype=float)
        # e^{i2π n0 x_j} = e^{i2π n0 x0} e^{i2π j n0 dx}
        y *= np.exp(2j * np.pi * (cycles(np.ones(1), n0, x0) + cycles(j, n0, dx)))
        out[:, j0:j0 + m] = y.real
    return out


def _chirp_z(c: np.ndarray, dn: float, dx: float, n_x: int) -> np.ndarray:
    """Σ_k c[t, k] w^{jk}, w = e^{i2π dn dx}, j = 0 .. n_x - 1 (Bluestein), (n_tracks, n_x).

    The chirp's phases dn dx m²/2 are reduced modulo a cycle by :func:`cycles` from dn and
    dx themselves (their product rounded first would cost ~1e-11 of the result)."""
    n_terms = c.shape[1]
    # Chirp w^{m²/2} for m = -(N-1) .. max(N, n_x) - 1 (m²/2 is exact in float64).
    m = np.arange(-(n_terms - 1), max(n_terms, n_x), dtype=float)
    chirp = np.exp(2j * np.pi * cycles(0.5 * m * m, dn, dx))
    size = sfft.next_fast_len(n_terms + n_x - 1)
    a = np.zeros((c.shape[0], size), dtype=complex)
    a[:, :n_terms] = c * chirp[n_terms - 1:2 * n_terms - 1]             # c_k w^{k²/2}
    b = np.zeros(size, dtype=complex)
    b[:n_terms + n_x - 1] = np.conj(chirp[:n_terms + n_x - 1])          # w^{-(j-k)²/2}
    y = sfft.ifft(sfft.fft(a, axis=-1) * sfft.fft(b), axis=-1)[:, n_terms - 1:n_terms - 1 + n_x]
    return y * chirp[n_terms - 1:n_terms - 1 + n_x]                     # w^{j²/2}
