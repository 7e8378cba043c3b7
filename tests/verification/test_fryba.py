"""Frýba's series for a constant force crossing a simply supported beam (the reference).

The finite-element chain is compared with it in tests/coupling/test_fryba_moving_force.py.
"""

import numpy as np
import pytest

from bridgedyn.verification import fryba_daf, fryba_deflection


def test_fryba_alpha_one_first_mode_is_48_over_pi_cubed():
    """Frýba (1999) ch. 1, undamped, α = 1: the first term at the exit is (96/π⁴)(π/2) = 48/π³.

    Closed form, so to round-off (1e-12); with 50 terms the DAF stays within 0.1 %
    (the higher modes are small at midspan when the force reaches the support).
    """
    v = fryba_deflection(0.5, np.array([1.0]), 1.0, n_terms=1)[0]
    assert v == pytest.approx(48.0 / np.pi ** 3, rel=1e-12)
    assert fryba_daf(1.0) == pytest.approx(48.0 / np.pi ** 3, rel=1e-3)


def test_fryba_crawl_limit_is_static_influence_line():
    """α → 0: v(ξ, τ)/v0 is the static deflection 8 b x (1 − b² − x²) of a point load
    (x ≤ a, b = 1 − a, lengths over L); α = 1e-4 is quasi-static to 0.1 %."""
    xi, tau = 0.3, 0.6
    b = 1.0 - tau
    static = 8.0 * b * xi * (1.0 - b ** 2 - xi ** 2)
    assert fryba_deflection(xi, np.array([tau]), 1e-4, n_terms=200)[0] == pytest.approx(
        static, rel=1e-3)


def test_fryba_damping_lowers_the_peak():
    """Frýba 1.3.3: light damping (ζ1 = 5 %) reduces the DAF at α = 0.5, by less than 15 %."""
    undamped, damped = fryba_daf(0.5), fryba_daf(0.5, damping_ratio=0.05)
    assert damped < undamped
    assert damped > 0.85 * undamped
