"""The independent modal reference itself: static limit and mode convergence."""

import numpy as np
import pytest

from bridgedyn.units import G
from bridgedyn.verification.modal_vbi import ModalBeam, sprung_vehicle_on_beam


def test_modal_reference_crawl_matches_static_deflection():
    """A stiff-sprung mass crawling (v = 0.5 m/s) gives the static midspan deflection
    P L³ / (48 EI) when it passes midspan (Euler-Bernoulli statics); 12 modes truncate the
    point-load series by < 1e-3, the residual dynamics at this speed by < 1e-3."""
    L, EI, m = 25.0, 8.323e6, 2.303
    M = np.array([[5.75]])
    k = 1.0e5
    ref = sprung_vehicle_on_beam(ModalBeam(L, EI, m), M, np.zeros((1, 1)), np.array([[k]]),
                                 np.array([0]), np.zeros(1), np.array([k]), np.zeros(1), 0.5,
                                 n_modes=12, n_out=501, rtol=1e-8)
    static = 5.75 * G * L**3 / (48.0 * EI)
    assert -ref.peak_value == pytest.approx(static, rel=2e-3)
    assert ref.peak_time == pytest.approx(L / 2 / 0.5, rel=2e-3)
