"""The 3D frame (beam-column) element: local stiffness, mass, axes and shape functions.

Two-node element with six DOFs per node in the order ``[ux, uy, uz, rx, ry, rz]``
(local DOF vector ``[u1, v1, w1, θx1, θy1, θz1, u2, v2, w2, θx2, θy2, θz2]``).
Local axes: x from node i to node j, z the section's "vertical" axis, y = z × x.
Bending in the local x-z plane (deflection w, rotation θy = -dw/dx) uses
``inertia_vertical`` (about local y); bending in the x-y plane (v, θz = dv/dx)
uses ``inertia_lateral`` (about local z). Axial force and St Venant torsion are
uncoupled from bending.

Units: kN, m, t, rad; E and G in kPa (kN/m²), inertias in m⁴, mass per length
in t/m, rotational (polar) mass per length in t·m²/m = t·m.

Every function accepts scalars or equal-length 1D arrays (one entry per
element) and returns ``(12, 12)`` or ``(n, 12, 12)`` accordingly, so the
assembly builds all element matrices in one vectorised call.

References
----------
Przemieniecki, J. S. (1968). Theory of Matrix Structural Analysis. McGraw-Hill,
chapter 5 (beam stiffness, with shear deformation) and chapter 11 (consistent
mass).
McGuire, W., Gallagher, R. H., Ziemian, R. D. (2000). Matrix Structural
Analysis, 2nd ed., Wiley, chapters 4 and 5 (3D frame element, transformation).
Hinton, E., Rock, T., Zienkiewicz, O. C. (1976). A note on mass lumping and
related processes in the finite element method. Earthquake Eng. Struct. Dyn.
4, 245-249 (HRZ lumping used for ``lumped=True``).
"""

from __future__ import annotations

import numpy as np

from bridgedyn.errors import InputError

#: Index of each local DOF in the element vector.
U1, V1, W1, TX1, TY1, TZ1, U2, V2, W2, TX2, TY2, TZ2 = range(12)


def _batch(*values):
    arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in values))
    scalar = arrays[0].ndim == 0
    return scalar, [np.atleast_1d(a) for a in arrays]


def _bending_block(k, L, a_vv, a_vt, a_tt, a_tt2, sign):
    """4x4 bending matrix pattern ``k * [[a_vv, s a_vt L, ...]]`` for one plane.

    ``sign`` is +1 for the x-y plane (θz = dv/dx) and -1 for the x-z plane
    (θy = -dw/dx): it flips the translation-rotation coupling terms.
    """
    s = sign * L
    b = np.empty((*L.shape, 4, 4))
    b[:, 0, 0] = a_vv
    b[:, 0, 1] = s * a_vt
    b[:, 0, 2] = -a_vv
    b[:, 0, 3] = s * a_vt
    b[:, 1, 1] = a_tt * L**2
    b[:, 1, 2] = -s * a_vt
    b[:, 1, 3] = a_tt2 * L**2
    b[:, 2, 2] = a_vv
    b[:, 2, 3] = -s * a_vt
    b[:, 3, 3] = a_tt * L**2
    iu = np.triu_indices(4, 1)
    b[:, iu[1], iu[0]] = b[:, iu[0], iu[1]]
    return k[:, None, None] * b


def local_stiffness(length, E, G, area, inertia_vertical, inertia_lateral, torsion_constant, *,
                    shear_area_vertical=0.0, shear_area_lateral=0.0) -> np.ndarray:
    """Stiffness matrix of the 3D frame element in local axes.

    Parameters
    ----------
    length : float or ndarray (n,)
        Element length L [m], > 0.
    E, G : float or ndarray (n,)
        Young's and shear moduli [kPa].
    area : float or ndarray (n,)
        Cross-section area A [m²].
    inertia_vertical, inertia_lateral : float or ndarray (n,)
        Second moments [m⁴] about local y (vertical bending, x-z plane) and
        about local z (lateral bending, x-y plane).
    torsion_constant : float or ndarray (n,)
        St Venant torsion constant J [m⁴].
    shear_area_vertical, shear_area_lateral : float or ndarray (n,), optional
        Effective shear areas κA [m²] for shear along local z and local y.
        0 (default) is Euler-Bernoulli; > 0 adds Timoshenko shear flexibility
        through Φ = 12 E I / (G κA L²) (Przemieniecki, chapter 5).

    Returns
    -------
    ndarray, shape (12, 12) or (n, 12, 12)
        Symmetric stiffness [kN/m, kN, kN·m].
    """
    scalar, (L, E, G, A, Iv, Il, J, Asv, Asl) = _batch(
        length, E, G, area, inertia_vertical, inertia_lateral, torsion_constant,
        shear_area_vertical, shear_area_lateral)
    if np.any(~(L > 0)):
        raise InputError("length", length, "element length must be > 0")
    # Φ = 0 when no shear area is given (Euler-Bernoulli limit).
    with np.errstate(divide="ignore", invalid="ignore"):
        phi_z = np.where(Asv > 0, 12 * E * Iv / (G * Asv * L**2), 0.0)
        phi_y = np.where(Asl > 0, 12 * E * Il / (G * Asl * L**2), 0.0)
    k = np.zeros((*L.shape, 12, 12))
    ax = E * A / L
    tor = G * J / L
    for (a, b), c in (((U1, U1), 1), ((U1, U2), -1), ((U2, U2), 1)):
        k[:, a, b] = k[:, b, a] = c * ax
    for (a, b), c in (((TX1, TX1), 1), ((TX1, TX2), -1), ((TX2, TX2), 1)):
        k[:, a, b] = k[:, b, a] = c * tor
    for inertia, phi, idx, sign in ((Il, phi_y, [V1, TZ1, V2, TZ2], 1.0),
                                    (Iv, phi_z, [W1, TY1, W2, TY2], -1.0)):
        kb = E * inertia / ((1 + phi) * L**3)
        block = _bending_block(kb, L, 12.0, 6.0, 4.0 + phi, 2.0 - phi, sign)
        k[:, np.array(idx)[:, None], np.array(idx)[None, :]] = block
    return k[0] if scalar else k


def local_mass(length, mass_per_length, rotational_mass_per_length, *,
               lumped=False) -> np.ndarray:
    """Mass matrix of the 3D frame element in local axes.

    Consistent (default): linear shape functions for axial and torsional
    motion, Hermite cubics for bending (Przemieniecki, chapter 11); the rotary
    inertia of the bending rotations is neglected (Euler-Bernoulli), the
    torsional (polar) inertia ``rotational_mass_per_length`` is included.
    Lumped (``lumped=True``): HRZ diagonal scaling of the consistent matrix,
    i.e. m L / 2 per translation, I_m L / 2 per twist and m L³ / 78 per
    bending rotation (Hinton, Rock and Zienkiewicz 1976), so it stays
    positive definite.

    Parameters
    ----------
    length : float or ndarray (n,)
        Element length L [m].
    mass_per_length : float or ndarray (n,)
        m [t/m].
    rotational_mass_per_length : float or ndarray (n,)
        I_m, mass moment of inertia about the element axis per length [t·m].
    lumped : bool
        Diagonal (HRZ) instead of consistent.

    Returns
    -------
    ndarray, shape (12, 12) or (n, 12, 12)
        Symmetric mass [t, t·m, t·m²].
    """
    scalar, (L, m, Im) = _batch(length, mass_per_length, rotational_mass_per_length)
    if np.any(~(L > 0)):
        raise InputError("length", length, "element length must be > 0")
    M = np.zeros((*L.shape, 12, 12))
    mL = m * L
    if lumped:
        d = np.zeros((*L.shape, 12))
        d[:, [U1, V1, W1, U2, V2, W2]] = (mL / 2)[:, None]
        d[:, [TX1, TX2]] = (Im * L / 2)[:, None]
        d[:, [TY1, TZ1, TY2, TZ2]] = (mL * L**2 / 78)[:, None]
        M[:, np.arange(12), np.arange(12)] = d
        return M[0] if scalar else M
    for (a, b), c in (((U1, U1), 2), ((U1, U2), 1), ((U2, U2), 2)):
        M[:, a, b] = M[:, b, a] = c * mL / 6
    for (a, b), c in (((TX1, TX1), 2), ((TX1, TX2), 1), ((TX2, TX2), 2)):
        M[:, a, b] = M[:, b, a] = c * Im * L / 6
    for idx, sign in (([V1, TZ1, V2, TZ2], 1.0), ([W1, TY1, W2, TY2], -1.0)):
        s = sign * L
        b = np.empty((*L.shape, 4, 4))
        b[:, 0] = np.stack([np.full_like(L, 156), 22 * s, np.full_like(L, 54), -13 * s], -1)
        b[:, 1] = np.stack([22 * s, 4 * L**2, 13 * s, -3 * L**2], -1)
        b[:, 2] = np.stack([np.full_like(L, 54), 13 * s, np.full_like(L, 156), -22 * s], -1)
        b[:, 3] = np.stack([-13 * s, -3 * L**2, -22 * s, 4 * L**2], -1)
        M[:, np.array(idx)[:, None], np.array(idx)[None, :]] = (mL / 420)[:, None, None] * b
    return M[0] if scalar else M


def rotation(xi, xj, orientation, roll=0.0) -> np.ndarray:
    """Direction cosines of the element's local axes.

    Parameters
    ----------
    xi, xj : array_like, shape (3,) or (n, 3)
        Global coordinates of the end nodes [m].
    orientation : array_like, shape (3,) or (n, 3)
        A vector in the local x-z plane pointing to the section's "up"
        (local z before roll); any length, not parallel to the element.
    roll : float or ndarray (n,)
        Rotation [rad] of the section about local x, right-handed (positive
        turns local y towards local z), e.g. a deck's superelevation.

    Returns
    -------
    ndarray, shape (3, 3) or (n, 3, 3)
        Rows are the local unit axes e_x, e_y, e_z in global coordinates, so
        ``R @ v_global`` gives local components.
    """
    xi, xj, v = (np.asarray(a, dtype=float) for a in (xi, xj, orientation))
    scalar = xi.ndim == 1 and xj.ndim == 1 and v.ndim == 1
    xi, xj, v = np.atleast_2d(xi), np.atleast_2d(xj), np.atleast_2d(v)
    d = xj - xi
    L = np.linalg.norm(d, axis=-1)
    if np.any(~(L > 0)):
        raise InputError("length", L, "element end nodes coincide; length must be > 0")
    ex = d / L[:, None]
    ey = np.cross(v, ex)
    ny = np.linalg.norm(ey, axis=-1)
    nv = np.linalg.norm(v, axis=-1)
    bad = ~(ny > 1e-9 * nv)
    if np.any(bad):
        raise InputError("orientation", v[bad][0].tolist(),
                         "must be a non-zero vector not parallel to the element axis")
    ey = ey / ny[:, None]
    ez = np.cross(ex, ey)
    r = np.broadcast_to(np.asarray(roll, dtype=float), L.shape)
    c, s = np.cos(r)[:, None], np.sin(r)[:, None]
    R = np.stack([ex, c * ey + s * ez, -s * ey + c * ez], axis=1)
    return R[0] if scalar else R


def transformation(R) -> np.ndarray:
    """12x12 block-diagonal transformation Λ = diag(R, R, R, R); u_local = Λ u_global.

    Parameters
    ----------
    R : ndarray, shape (3, 3) or (n, 3, 3)

    Returns
    -------
    ndarray, shape (12, 12) or (n, 12, 12)
    """
    R = np.asarray(R, dtype=float)
    lam = np.zeros((*R.shape[:-2], 12, 12))
    for b in range(4):
        lam[..., 3 * b:3 * b + 3, 3 * b:3 * b + 3] = R
    return lam


def to_global(k_local, R) -> np.ndarray:
    """Λᵀ k Λ for one or many elements (McGuire et al., chapter 5), vectorised.

    Parameters
    ----------
    k_local : ndarray, shape (12, 12) or (n, 12, 12)
    R : ndarray, shape (3, 3) or (n, 3, 3)
    """
    k = np.asarray(k_local).reshape((*k_local.shape[:-2], 4, 3, 4, 3))
    out = np.einsum("...ip,...aibj,...jq->...apbq", R, k, R, optimize=True)
    return out.reshape(k_local.shape)


#: The entries of the shape matrix that can be non-zero, row by row and column by column
#: within a row: (row, column, term of :func:`_shape_terms`, sign).
SHAPE_ENTRIES = (
    (0, U1, 0, 1.0), (0, U2, 1, 1.0),
    (1, V1, 2, 1.0), (1, TZ1, 3, 1.0), (1, V2, 4, 1.0), (1, TZ2, 5, 1.0),
    (2, W1, 2, 1.0), (2, TY1, 3, -1.0), (2, W2, 4, 1.0), (2, TY2, 5, -1.0),
    (3, TX1, 0, 1.0), (3, TX2, 1, 1.0),
    (4, W1, 6, -1.0), (4, TY1, 7, 1.0), (4, W2, 8, -1.0), (4, TY2, 9, 1.0),
    (5, V1, 6, 1.0), (5, TZ1, 7, 1.0), (5, V2, 8, 1.0), (5, TZ2, 9, 1.0),
)


def _shape_terms(xi: np.ndarray, L: float) -> tuple[np.ndarray, ...]:
    """The distinct functions of the shape matrix at ξ = s / L: linear (1 − ξ, ξ), the
    Hermite cubics n1..n4 and their slopes d1..d4."""
    n1, n2 = 1 - 3 * xi**2 + 2 * xi**3, L * (xi - 2 * xi**2 + xi**3)
    n3, n4 = 3 * xi**2 - 2 * xi**3, L * (-(xi**2) + xi**3)
    d1, d2 = (-6 * xi + 6 * xi**2) / L, 1 - 4 * xi + 3 * xi**2
    d3, d4 = (6 * xi - 6 * xi**2) / L, -2 * xi + 3 * xi**2
    return 1 - xi, xi, n1, n2, n3, n4, d1, d2, d3, d4


def shape_nonzeros(s, length) -> np.ndarray:
    """The entries of :func:`shape_matrix` that can be non-zero (:data:`SHAPE_ENTRIES`),
    (n_entries, n_s): the same numbers without the (n_s, 6, 12) array of mostly zeros.

    Parameters
    ----------
    s : ndarray (n_s,)
        Distance from node i along the element [m], 0 <= s <= L.
    length : float
        Element length L [m].
    """
    L = float(length)
    if not L > 0:
        raise InputError("length", length, "element length must be > 0")
    s_arr = np.asarray(s, dtype=float)
    if np.any((s_arr < -1e-9 * L) | (s_arr > L * (1 + 1e-9))):
        raise InputError("s", s, f"must lie on the element, 0 <= s <= {L}")
    terms = _shape_terms(np.atleast_1d(np.clip(s_arr / L, 0.0, 1.0)), L)
    out = np.empty((len(SHAPE_ENTRIES), terms[0].size))
    for m, (_, _, term, sign) in enumerate(SHAPE_ENTRIES):
        out[m] = terms[term] if sign > 0 else -terms[term]
    return out


def shape_matrix(s, length) -> np.ndarray:
    """Interpolation of the local displacement field from the end DOFs.

    Parameters
    ----------
    s : float or ndarray (n_s,)
        Distance from node i along the element [m], 0 <= s <= L.
    length : float
        Element length L [m].

    Returns
    -------
    ndarray, shape (6, 12) or (n_s, 6, 12)
        Rows (u, v, w, θx, θy, θz) in local axes: linear for axial and torsion,
        Hermite cubics for bending, with θz = dv/dx and θy = -dw/dx. Its
        transpose maps a point force/moment (local axes) to consistent nodal
        loads.
    """
    values = shape_nonzeros(s, length)
    N = np.zeros((values.shape[1], 6, 12))
    for m, (r, c, _, _) in enumerate(SHAPE_ENTRIES):
        N[:, r, c] = values[m]
    return N[0] if np.ndim(s) == 0 else N
