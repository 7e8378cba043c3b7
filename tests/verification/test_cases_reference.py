"""The independent modal reference itself, against Frýba's closed-form series."""

import numpy as np
import pytest

from bridgedyn.units import G
from bridgedyn.verification.fryba import fryba_daf
from bridgedyn.verification.modal_vbi import ModalBeam, sprung_vehicle_on_beam


@pytest.mark.parametrize("alpha", [0.25, 1.0])
def test_modal_reference_soft_sprung_mass_is_fryba_force(alpha):
    """A mass on a spring 100x softer (in frequency) than the beam transmits a constant force,
    so the reference must give Frýba's (1999, ch. 1) DAF; 8 modes truncate the series by
    < 1e-3 at midspan, hence the 0.2 % tolerance."""
    L, EI, m = 25.0, 8.323e6, 2.303
    beam = ModalBeam(L, EI, m)
    f1 = beam.omega(1)[0] / (2 * np.pi)
    k = 1.0 * (2 * np.pi * f1 / 100) ** 2
    speed = alpha * 2 * f1 * L
    ref = sprung_vehicle_on_beam(beam, np.array([[1.0]]), np.zeros((1, 1)), np.array([[k]]),
                                 np.array([0]), np.zeros(1), np.array([k]), np.zeros(1), speed,
                                 n_modes=8, n_out=801, rtol=1e-9)
    v0 = G * L**3 / (48.0 * EI)
    assert -ref.peak_value / v0 == pytest.approx(fryba_daf(alpha), rel=2e-3)
