"""Unit checks of the 3D frame element matrices, axes and shape functions."""

import numpy as np
import pytest

from bridgedyn.bridge import element as el
from bridgedyn.errors import InputError

PROPS = dict(length=3.0, E=3.0e7, G=1.25e7, area=0.8, inertia_vertical=0.05,
             inertia_lateral=0.2, torsion_constant=0.1)


def test_przemieniecki_stiffness_entries():
    """Przemieniecki (1968) chapter 5 with Φ = 0 (McGuire et al. 2000, chapter 4), entry by entry.

    The matrix is written from the same closed-form entries, so it must agree to round-off (1e-12).
    """
    L, E, G, A, Iv, Il, J = PROPS.values()
    k = el.local_stiffness(**PROPS)
    expected = {
        (0, 0): E * A / L, (0, 6): -E * A / L, (3, 3): G * J / L, (3, 9): -G * J / L,
        (1, 1): 12 * E * Il / L**3, (1, 5): 6 * E * Il / L**2, (1, 11): 6 * E * Il / L**2,
        (5, 5): 4 * E * Il / L, (5, 11): 2 * E * Il / L, (1, 7): -12 * E * Il / L**3,
        (2, 2): 12 * E * Iv / L**3, (2, 4): -6 * E * Iv / L**2, (2, 10): -6 * E * Iv / L**2,
        (4, 4): 4 * E * Iv / L, (4, 10): 2 * E * Iv / L, (4, 8): 6 * E * Iv / L**2,
    }
    for (i, j), v in expected.items():
        assert k[i, j] == pytest.approx(v, rel=1e-12)
        assert k[j, i] == pytest.approx(v, rel=1e-12)
    np.testing.assert_allclose(k, k.T, rtol=0, atol=1e-9 * np.abs(k).max())


def test_stiffness_has_six_rigid_body_modes_and_is_psd():
    """A free element's stiffness has exactly the six rigid-body motions as null space
    (round-off threshold 1e-9 of the largest eigenvalue)."""
    for shear in (0.0, 0.6):
        k = el.local_stiffness(**PROPS, shear_area_vertical=shear, shear_area_lateral=shear)
        lam = np.linalg.eigvalsh(k)
        assert np.sum(np.abs(lam) < 1e-9 * lam.max()) == 6
        assert lam.min() > -1e-9 * lam.max()


def test_consistent_mass_is_integral_of_shape_functions():
    """The consistent mass is ∫ Nᵀ diag(m, m, m, I_m, 0, 0) N ds (Przemieniecki chapter 11).

    Gauss-Legendre with 5 points integrates the degree-6 products exactly, so the tolerance is
    round-off (1e-12 relative).
    """
    L, m, Im = 3.0, 2.4, 0.7
    xg, wg = np.polynomial.legendre.leggauss(5)
    s = 0.5 * L * (xg + 1)
    N = el.shape_matrix(s, L)
    W = np.diag([m, m, m, Im, 0.0, 0.0])
    integral = np.einsum("g,gai,ab,gbj->ij", 0.5 * L * wg, N, W, N)
    M = el.local_mass(L, m, Im)
    np.testing.assert_allclose(M, integral, rtol=0, atol=1e-12 * np.abs(M).max())
    assert np.linalg.eigvalsh(M).min() > 0


@pytest.mark.parametrize("lumped", [False, True])
def test_mass_total_translational_and_polar(lumped):
    """A unit rigid translation carries m L and a unit rigid twist I_m L (exact)."""
    L, m, Im = 2.5, 3.0, 0.4
    M = el.local_mass(L, m, Im, lumped=lumped)
    for c, total in ((0, m * L), (1, m * L), (2, m * L), (3, Im * L)):
        r = np.zeros(12)
        r[[c, c + 6]] = 1.0
        assert r @ M @ r == pytest.approx(total, rel=1e-13)
    assert np.linalg.eigvalsh(M).min() > 0


def test_shape_functions_at_the_ends_and_rigid_rotation():
    """N(0) and N(L) pick the end DOFs; a rigid rotation θz gives v = θz s (Hermite exactness)."""
    L = 4.0
    N = el.shape_matrix(np.array([0.0, L]), L)
    np.testing.assert_allclose(N[0], np.eye(12)[:6], atol=1e-14)
    np.testing.assert_allclose(N[1], np.eye(12)[6:], atol=1e-14)
    u = np.zeros(12)
    u[[5, 11]] = 0.01  # θz at both ends
    u[7] = 0.01 * L  # v2 = θz L
    u[[4, 10]] = 0.02  # θy at both ends: w = -θy s
    u[8] = -0.02 * L
    s = np.linspace(0, L, 7)
    disp = el.shape_matrix(s, L) @ u
    np.testing.assert_allclose(disp[:, 1], 0.01 * s, atol=1e-14)
    np.testing.assert_allclose(disp[:, 2], -0.02 * s, atol=1e-14)
    np.testing.assert_allclose(disp[:, 4], 0.02, atol=1e-14)


def test_rotation_axes_and_roll():
    """Local axes are orthonormal and right-handed; roll turns y towards z about x."""
    R = el.rotation([0, 0, 0], [3, 4, 0], [0, 0, 1])
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-14)
    np.testing.assert_allclose(R[0], [0.6, 0.8, 0])
    np.testing.assert_allclose(R[2], [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(np.cross(R[2], R[0]), R[1], atol=1e-15)
    a = 0.06
    Rr = el.rotation([0, 0, 0], [3, 4, 0], [0, 0, 1], a)
    np.testing.assert_allclose(Rr[1], np.cos(a) * R[1] + np.sin(a) * R[2], atol=1e-15)
    np.testing.assert_allclose(Rr[2], -np.sin(a) * R[1] + np.cos(a) * R[2], atol=1e-15)


def test_orientation_parallel_to_axis_is_rejected():
    with pytest.raises(InputError, match="orientation"):
        el.rotation([0, 0, 0], [0, 0, 5], [0, 0, 1])


def test_zero_length_is_rejected():
    with pytest.raises(InputError, match="length"):
        el.local_stiffness(**{**PROPS, "length": 0.0})


def test_vectorised_matches_single():
    """The batch call gives the same matrices as one call per element (exact)."""
    L = np.array([1.0, 2.0, 3.5])
    k = el.local_stiffness(L, 3e7, 1.2e7, 1.0, 0.1, 0.2, 0.3, shear_area_vertical=[0, 0.5, 0.7])
    for i in range(3):
        np.testing.assert_array_equal(
            k[i], el.local_stiffness(L[i], 3e7, 1.2e7, 1.0, 0.1, 0.2, 0.3,
                                     shear_area_vertical=[0, 0.5, 0.7][i]))


def test_shape_nonzeros_are_the_hermite_values_at_midspan_and_the_rest_of_n_is_zero():
    """At ξ = ½ the Hermite cubics are n1 = n3 = ½, n2 = −n4 = L/8 and their slopes
    d1 = −d3 = −1.5/L, d2 = d4 = −¼ (closed form, 1e-15); shape_nonzeros gives the entries
    SHAPE_ENTRIES names, shape_matrix holds exactly those (tolerance 0) and zeros elsewhere."""
    L = 3.0
    v = el.shape_nonzeros(np.array([0.5 * L, 0.2 * L]), L)
    N = el.shape_matrix(np.array([0.5 * L, 0.2 * L]), L)
    at = {(r, c): v[m] for m, (r, c, _, _) in enumerate(el.SHAPE_ENTRIES)}
    expect = {(1, el.V1): 0.5, (1, el.TZ1): L / 8, (1, el.V2): 0.5, (1, el.TZ2): -L / 8,
              (2, el.TY1): -L / 8, (2, el.TY2): L / 8, (5, el.V1): -1.5 / L,
              (5, el.TZ1): -0.25, (5, el.V2): 1.5 / L, (5, el.TZ2): -0.25,
              (4, el.W1): 1.5 / L, (4, el.W2): -1.5 / L, (0, el.U1): 0.5, (3, el.TX2): 0.5}
    for key, value in expect.items():
        assert at[key][0] == pytest.approx(value, abs=1e-15)
    mask = np.zeros((6, 12), dtype=bool)
    for (r, c), x in at.items():
        mask[r, c] = True
        assert np.array_equal(N[:, r, c], x)
    assert not np.any(N[:, ~mask])
