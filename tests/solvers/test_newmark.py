"""Verification of the Newmark integrator."""

import numpy as np
import pytest

from bridgedyn.errors import InputError
from bridgedyn.solvers.newmark import Newmark


def test_chopra_example_5_4_half_sine_pulse():
    """Chopra, Dynamics of Structures, Ex. 5.4 (average acceleration, dt = 0.1 s).

    m = 0.2533, k = 10, zeta = 0.05, p = 10 sin(pi t / 0.6) for t <= 0.6.
    The book tabulates u to four digits, so the tolerance is one unit of the
    last tabulated digit: the book carries rounded intermediate values, so one unit (1e-4).
    """
    m, k, zeta = 0.2533, 10.0, 0.05
    c = 2 * zeta * np.sqrt(k * m)
    dt = 0.1
    t = np.arange(11) * dt
    p = np.where(t <= 0.6 + 1e-12, 10 * np.sin(np.pi * t / 0.6), 0.0)
    res = Newmark([[m]], [[c]], [[k]], dt).run(p[None, :])
    book = [0.0437, 0.2326, 0.6121, 1.0825, 1.4309, 1.4231, 0.9622, 0.1908, -0.6044, -1.1442]
    np.testing.assert_allclose(res.u[0, 1:], book, atol=1e-4)


def test_free_vibration_second_order_convergence():
    """Average acceleration is second-order accurate: halving dt quarters the error."""
    k, m = 4.0 * np.pi**2, 1.0  # 1 Hz
    errs = []
    for dt in (0.02, 0.01, 0.005):
        n = round(2.0 / dt) + 1
        res = Newmark([[m]], None, [[k]], dt).run(np.zeros((1, n)), u0=np.array([1.0]))
        exact = np.cos(2 * np.pi * res.t)
        errs.append(np.max(np.abs(res.u[0] - exact)))
    rates = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    np.testing.assert_allclose(rates, 2.0, atol=0.1)


def test_average_acceleration_conserves_energy_and_period_elongation():
    """Undamped average acceleration conserves energy exactly and elongates the period by
    T'/T = (w dt / 2) / atan(w dt / 2) (Chopra, section 5.5 / Hughes, ch. 9)."""
    k, m, dt = 4.0 * np.pi**2, 1.0, 0.05
    res = Newmark([[m]], None, [[k]], dt).run(np.zeros((1, 2001)), u0=np.array([1.0]))
    energy = 0.5 * k * res.u[0] ** 2 + 0.5 * m * res.v[0] ** 2
    np.testing.assert_allclose(energy, energy[0], rtol=1e-10)
    w = 2 * np.pi
    omega_num = 2.0 / dt * np.arctan(w * dt / 2.0)
    np.testing.assert_allclose(res.u[0], np.cos(omega_num * res.t), atol=1e-9)


def test_hht_alpha_damps_high_frequency():
    """HHT with alpha = -0.3 dissipates a mode with w dt = 10; Newmark does not."""
    k, m, dt = 100.0**2, 1.0, 0.1
    n = 201
    plain = Newmark([[m]], None, [[k]], dt).run(np.zeros((1, n)), u0=np.array([1.0]))
    hht = Newmark([[m]], None, [[k]], dt, alpha=-0.3).run(np.zeros((1, n)), u0=np.array([1.0]))
    assert abs(plain.u[0, -1]) > 0.1 or abs(plain.v[0, -1]) > 1.0
    assert np.max(np.abs(hht.u[0, -50:])) < 1e-3


def test_sparse_and_dense_agree():
    import scipy.sparse as sp

    rng = np.random.default_rng(0)
    A = rng.normal(size=(5, 5))
    K = A @ A.T + 5 * np.eye(5)
    M = np.diag(rng.uniform(1, 2, 5))
    C = 0.01 * K
    F = rng.normal(size=(5, 50))
    d = Newmark(M, C, K, 0.01).run(F)
    s = Newmark(sp.csr_matrix(M), sp.csr_matrix(C), sp.csr_matrix(K), 0.01).run(sp.csc_matrix(F))
    np.testing.assert_allclose(d.u, s.u, rtol=1e-10, atol=1e-14)


@pytest.mark.parametrize("dt", [0.0, -1.0, float("nan")])
def test_bad_time_step_names_the_field(dt):
    with pytest.raises(InputError, match="dt"):
        Newmark([[1.0]], None, [[1.0]], dt)


def test_bad_gamma_and_step_count_name_their_fields():
    with pytest.raises(InputError, match="gamma"):
        Newmark([[1.0]], None, [[1.0]], 0.1, gamma=-0.5)
    with pytest.raises(InputError, match="n_steps"):
        Newmark([[1.0]], None, [[1.0]], 0.1).run(np.zeros((1, 5)), n_steps=100)


def test_negative_stiffness_is_refused_by_the_eigensolver():
    """A stiffness with a negative eigenvalue is an unstable model, not a zero frequency."""
    from bridgedyn.solvers.modal import modal

    with pytest.raises(InputError, match="K"):
        modal(np.diag([-1.0, 1.0, 2.0]), np.eye(3), 2)
