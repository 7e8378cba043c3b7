"""Modal analysis of an assembled frame, mode classification, Rayleigh damping, reactions.

Mode types come from the modal kinetic energy split by direction in each node's
local frame (for a deck: tangent, lateral, vertical): the share of a DOF group
is ``Σ_d φ_d (M φ)_d`` over its DOFs, after rotating the mode into the node
frames (the shares sum to one; with a consistent mass small negative parts are
clipped). Groups: vertical bending (vertical translation and rotation about
the lateral axis), lateral bending (lateral translation, rotation about the
vertical), torsion (rotation about the tangent) and longitudinal (tangent
translation). Units: kN, m, s, t, rad.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from bridgedyn.bridge.frame import Assembly
from bridgedyn.errors import InputError
from bridgedyn.solvers.modal import arpack_start, modal, rayleigh_coefficients

#: Classes of the energy shares, in the column order of ``BridgeModes.energy_shares``.
MODE_CLASSES = ("vertical bending", "lateral bending", "torsion", "longitudinal")
# Local node DOF (ux, uy, uz, rx, ry, rz in the node frame) -> class index.
_CLASS_OF_LOCAL_DOF = np.array([3, 1, 0, 2, 0, 1])
#: Names of the effective-mass columns.
EFFECTIVE_MASS_AXES = ("X", "Y", "Z", "RX", "RY", "RZ")


@dataclass(frozen=True)
class BridgeModes:
    """Natural modes of a frame with their classification.

    Attributes
    ----------
    omega : ndarray (n_modes,)
        Circular frequencies [rad/s], ascending.
    phi : ndarray (n_free, n_modes)
        Mass-normalised mode shapes in the free DOFs (``T @ phi`` gives all DOFs).
    types : tuple of str
        Mode type per mode: one of :data:`MODE_CLASSES`, or "A with B" when the
        second largest share is at least ``combine_ratio`` times the largest.
    energy_shares : ndarray (n_modes, 4)
        Kinetic-energy fractions in the order of :data:`MODE_CLASSES`.
    effective_masses : ndarray (n_modes, 6)
        Effective modal masses Γ² [t, t·m²] for global X, Y, Z translations and
        rotations RX, RY, RZ about ``reference_point``, Γ = φᵀ Tᵀ M_full r with r
        the rigid-body motion of all nodes (supports included), i.e. the modal
        participation in a uniform support motion (Chopra, Dynamics of
        Structures, chapter 13).
    effective_mass_ratios : ndarray (n_modes, 6)
        ``effective_masses`` divided by the total rigid-body mass (inertia) of
        the model in that direction, restrained nodes included; over all modes
        a column sums to one for a free structure and to less than one when
        part of the mass sits on the supports.
    reference_point : ndarray (3,)
        Point of the rotational influence vectors [m] (the centre of mass).
    """

    omega: np.ndarray
    phi: np.ndarray
    types: tuple[str, ...]
    energy_shares: np.ndarray
    effective_masses: np.ndarray
    effective_mass_ratios: np.ndarray
    reference_point: np.ndarray

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies [Hz]."""
        return self.omega / (2.0 * np.pi)

    @property
    def periods(self) -> np.ndarray:
        """Natural periods [s] (inf for a rigid-body mode)."""
        with np.errstate(divide="ignore"):
            return 2.0 * np.pi / self.omega


def _node_frames(assembly: Assembly, node_frames) -> np.ndarray:
    n = assembly.model.n_nodes
    if node_frames is None:
        return np.broadcast_to(np.eye(3), (n, 3, 3))
    F = np.asarray(node_frames, dtype=float)
    if F.shape != (n, 3, 3):
        raise InputError("node_frames", F.shape, f"must have shape ({n}, 3, 3)")
    err = np.abs(F @ F.transpose(0, 2, 1) - np.eye(3)).max(axis=(1, 2))
    if np.any(~(err < 1e-6)):
        i = int(np.argmax(~(err < 1e-6)))
        raise InputError(f"node_frames[{i}]", F[i].tolist(), "rows must be orthonormal")
    return F


def _frame_rotation(frames) -> sp.csr_matrix:
    """Block-diagonal Q (6 n x 6 n) rotating global node DOFs into the node frames."""
    n = frames.shape[0]
    blocks = np.zeros((n, 2, 3, 3))
    blocks[:, 0] = blocks[:, 1] = frames
    base = 3 * np.arange(2 * n)
    rows = (base[:, None, None] + np.arange(3)[None, :, None]).repeat(3, axis=2)
    cols = (base[:, None, None] + np.arange(3)[None, None, :]).repeat(3, axis=1)
    return sp.csr_matrix((blocks.reshape(-1), (rows.ravel(), cols.ravel())), shape=(6 * n, 6 * n))


def rigid_body_vectors(assembly: Assembly, reference_point=None) -> tuple[np.ndarray, np.ndarray]:
    """Full-DOF rigid-body vectors for X, Y, Z, RX, RY, RZ and the reference point.

    Returns
    -------
    r_full : ndarray (6 n_nodes, 6)
    point : ndarray (3,)
        ``reference_point`` or, by default, the centre of mass [m].
    """
    model = assembly.model
    n = model.n_nodes
    r = np.zeros((6 * n, 6))
    for c in range(3):
        r[c::6, c] = 1.0
    if reference_point is None:
        masses = np.array([r[:, c] @ (assembly.M_full @ r[:, c]) for c in range(3)])
        moment = np.array([(assembly.M_full @ r[:, c]).reshape(n, 6)[:, c] @ model.nodes[:, c]
                           for c in range(3)])
        point = np.where(masses > 0, moment / np.where(masses > 0, masses, 1.0), 0.0)
    else:
        point = np.asarray(reference_point, dtype=float)
    x = model.nodes - point
    for c in range(3):
        e = np.eye(3)[c]
        u = np.cross(e, x)  # rotation about axis c: u = e × x
        for a in range(3):
            r[a::6, 3 + c] = u[:, a]
        r[3 + c::6, 3 + c] = 1.0
    return r, point


def mode_type(shares, combine_ratio: float = 0.5) -> str:
    """Name of a mode from its energy shares in the order of :data:`MODE_CLASSES`.

    The largest share names the mode; when the second largest is at least
    ``combine_ratio`` times the largest, it is "largest with second", e.g.
    "lateral bending with torsion".
    """
    s = np.asarray(shares, dtype=float)
    order = np.argsort(-s, kind="stable")
    name = MODE_CLASSES[order[0]]
    if s[order[1]] >= combine_ratio * s[order[0]] and s[order[1]] > 0:
        name = f"{name} with {MODE_CLASSES[order[1]]}"
    return name


def bridge_modes(assembly: Assembly, n_modes: int, *, node_frames=None,
                 reference_point=None, combine_ratio: float = 0.5) -> BridgeModes:
    """Lowest natural modes, classified by kinetic energy in the node frames.

    Parameters
    ----------
    assembly : Assembly
    n_modes : int
        Number of modes (dense solve for small models, sparse shift-invert
        above :mod:`bridgedyn.solvers.modal`'s limit).
    node_frames : ndarray (n_nodes, 3, 3), optional
        Rows e_x (tangent), e_y (lateral), e_z (vertical) of each node's frame
        in global coordinates; default the global axes.
    reference_point : array_like (3,), optional
        Point for the rotational effective masses; default the centre of mass.
    combine_ratio : float
        Second share / largest share from which a mode is named "A with B".

    Returns
    -------
    BridgeModes
    """
    if not 0.0 < combine_ratio <= 1.0:
        raise InputError("combine_ratio", combine_ratio, "must lie in (0, 1]")
    frames = _node_frames(assembly, node_frames)
    res = modal(assembly.K, assembly.M, n_modes)
    phi = res.phi
    # Kinetic-energy shares per DOF group in the node frames.
    Q = _frame_rotation(frames)
    phi_full = assembly.T @ phi
    loc = Q @ phi_full
    m_loc = Q @ (assembly.M_full @ phi_full)
    contrib = (loc * m_loc).reshape(assembly.model.n_nodes, 6, -1).sum(axis=0)
    shares = np.zeros((phi.shape[1], len(MODE_CLASSES)))
    for d, c in enumerate(_CLASS_OF_LOCAL_DOF):
        shares[:, c] += contrib[d]
    shares = np.clip(shares, 0.0, None)
    total = shares.sum(axis=1, keepdims=True)
    shares = shares / np.where(total > 0, total, 1.0)
    types = tuple(mode_type(row, combine_ratio) for row in shares)
    # Effective masses: Γ = φᵀ Tᵀ M_full r, the load of a rigid support motion r (its
    # consistent-mass coupling to the supports included); ratios to the total rigid-body mass.
    r_full, point = rigid_body_vectors(assembly, reference_point)
    Mr_full = assembly.M_full @ r_full
    gamma = phi.T @ (assembly.T.T @ Mr_full)
    m_eff = gamma**2
    total_rigid = np.einsum("ij,ij->j", r_full, Mr_full)
    ratios = m_eff / np.where(total_rigid > 0, total_rigid, np.inf)
    return BridgeModes(omega=res.omega, phi=phi, types=types, energy_shares=shares,
                       effective_masses=m_eff, effective_mass_ratios=ratios,
                       reference_point=point)


def rayleigh_damping(assembly: Assembly, modes: BridgeModes, zeta: float,
                     pair: tuple[int, int] = (1, 2)) -> tuple[sp.csc_matrix, float, float]:
    """Rayleigh damping ``C = a0 M + a1 K`` with ratio ``zeta`` at two modes.

    Parameters
    ----------
    assembly : Assembly
    modes : BridgeModes
    zeta : float
        Damping ratio (the paper: 0.025).
    pair : (int, int)
        1-based mode numbers (the paper: modes 1 and 2).

    Returns
    -------
    C : scipy.sparse.csc_matrix (n_free, n_free) [kN·s/m]
    a0 : float [1/s]
    a1 : float [s]
    """
    n = modes.omega.size
    i, j = pair
    if not (1 <= i <= n and 1 <= j <= n and i != j):
        raise InputError("damping.modes", pair, f"two different mode numbers in 1..{n}")
    a0, a1 = rayleigh_coefficients(modes.omega[i - 1], modes.omega[j - 1], zeta)
    C = (a0 * assembly.M + a1 * assembly.K).tocsc()
    return C, a0, a1


def support_reactions(assembly: Assembly, u_free, f_full=None) -> np.ndarray:
    """Forces exerted by the ground on the structure, per node, global axes.

    At restrained DOFs the reaction is the residual ``K_full u_full − f_full``
    (elements and connectors, without the springs to ground); at springs to
    ground it is ``−k u``. Restrained DOFs should be on nodes that are not
    rigid-link slaves or rigid-connector nodes, else the residual also contains
    the constraint force of the link.

    Parameters
    ----------
    assembly : Assembly
    u_free : ndarray (n_free,)
        Static displacements [m, rad].
    f_full : ndarray (6 n_nodes,), optional
        Applied loads in all DOFs [kN, kN·m] (e.g. ``gravity_load(a, full=True)``);
        default none.

    Returns
    -------
    ndarray (n_nodes, 6)
        [Fx, Fy, Fz, Mx, My, Mz] [kN, kN·m]; zero at nodes without supports.
    """
    model = assembly.model
    u = assembly.T @ np.asarray(u_free, dtype=float)
    f = np.zeros_like(u) if f_full is None else np.asarray(f_full, dtype=float)
    if f.shape != u.shape:
        raise InputError("f_full", f.shape, f"must have shape ({u.size},)")
    k = model.node_springs.ravel()
    residual = assembly.K_full @ u - k * u - f
    fixed = model.restraints.ravel()
    out = np.where(fixed, residual, 0.0) - np.where(fixed, 0.0, k * u)
    return out.reshape(model.n_nodes, 6)


#: Frequency [Hz] below which a bridge mode is a mechanism (a free or nearly free motion),
#: not a vibration of the structure: the lowest modes of the longest suspension bridges
#: are ~0.05 Hz, a mechanism held by round-off only is ~1e-4 Hz or lower.
MECHANISM_HZ = 0.01
#: Bearing DOF names, in the connector DOF order (the keys of ``[[bridge.bearings]]``).
BEARING_DOFS = ("longitudinal", "lateral", "vertical", "rotation_x", "rotation_y", "rotation_z")
_MOTIONS = ("translation along the deck axis e_x (longitudinal)",
            "translation along e_y (lateral)", "translation along e_z (vertical)",
            "twist about the deck axis e_x", "rotation about the lateral axis e_y (pitch)",
            "rotation about the vertical axis e_z (in plan)")


def rigid_fit(bridge, u_nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Rigid motion of the deck nearest to a displacement field, in the deck frame.

    Parameters
    ----------
    bridge : BridgeModel
    u_nodes : ndarray (n_nodes, 6)
        Displacements and rotations of every node [m, rad], global axes.

    Returns
    -------
    amplitudes : ndarray (6,)
        |translation| along e_x, e_y, e_z [m] and |rotation| about them times the
        largest lever arm of the deck [m], in the deck frame at the deck node nearest
        to the centre of the moving deck nodes, the rotations times half the deck's
        extent (so the six are comparable).
    stations : ndarray (2,)
        First and last deck station [m] that moves (|u| > 10 % of the largest).
    residual : float
        Relative misfit of the rigid motion (0 = exactly rigid).
    """
    dn = np.asarray(bridge.deck_nodes)
    x = bridge.frame.nodes[dn]
    u = u_nodes[dn]
    arm = max(float(np.ptp(x, axis=0).max()) / 2.0, 1.0)
    size = np.linalg.norm(u[:, :3], axis=1) + arm * np.linalg.norm(u[:, 3:], axis=1)
    moving = size > 0.1 * max(size.max(), 1e-300)
    c = x[moving].mean(axis=0)
    rows, rhs = [], []
    for xi, ui in zip(x[moving], u[moving], strict=True):
        r = xi - c
        skew = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
        rows += [np.hstack([np.eye(3), -skew]), np.hstack([np.zeros((3, 3)), arm * np.eye(3)])]
        rhs += [ui[:3], arm * ui[3:]]
    A, b = np.vstack(rows), np.concatenate(rhs)
    coef = np.linalg.lstsq(A, b, rcond=None)[0]
    residual = float(np.linalg.norm(A @ coef - b) / max(np.linalg.norm(b), 1e-300))
    F = bridge.node_frames[dn[np.argmin(np.linalg.norm(x - c, axis=1))]]
    amp = np.concatenate([np.abs(F @ coef[:3]), arm * np.abs(F @ coef[3:])])
    st = np.asarray(bridge.deck_stations)[moving]
    return amp, np.array([st.min(), st.max()]), residual


def lowest_frequency_hz(K, M) -> float:
    """The lowest natural frequency [Hz] of (K [kN/m], M [t]), 0 for a mechanism (one
    eigen solve, a singular K is fine): the mechanism test of a model from matrices."""
    lam, _ = _lowest_eigenpairs(K, M, 1)
    return float(np.sqrt(max(lam[0], 0.0))) / (2.0 * np.pi)


def _lowest_eigenpairs(K, M, k: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``k`` lowest eigenpairs of (K, M), round-off negatives kept (a singular K is fine)."""
    import scipy.linalg as sla
    import scipy.sparse.linalg as spla

    n = K.shape[0]
    if n <= 600:
        lam, phi = sla.eigh(sp.csc_matrix(K).toarray(), sp.csc_matrix(M).toarray(),
                            subset_by_index=[0, k - 1])
    else:
        # Shift below zero: K - sigma M is positive definite even with a mechanism.
        lam, phi = spla.eigsh(sp.csc_matrix(K), k=k, M=sp.csc_matrix(M), sigma=-1.0,
                              which="LM", v0=arpack_start(n))
    order = np.argsort(lam)
    return lam[order], phi[:, order]


def check_mechanisms(bridge, prefix: str = "bridge", modes=None) -> None:
    """Refuse a bridge with a free (or nearly free) motion: a mode below :data:`MECHANISM_HZ`.

    One shift-invert solve for the three lowest modes (shifted below zero, so a
    singular stiffness is no obstacle), or the lowest of ``modes`` (``omega`` [rad/s],
    ``phi`` over the free DOFs: the run's own eigensolution, so that a run solves once).
    Its error names the bearings whose free DOFs the motion uses and the motion in the
    deck frame, e.g. "twist about the deck axis e_x".

    Raises
    ------
    InputError
        ``bridge.bearings = [support names]: leave the <motion> free ...``.
    """
    a = bridge.assembly
    n = a.n_free
    if n < 2:
        return
    if modes is not None:
        lam, phi = np.asarray(modes.omega) ** 2, np.asarray(modes.phi)
    else:
        lam, phi = _lowest_eigenpairs(a.K, a.M, min(3, n - 1))
    f0 = float(np.sqrt(max(lam[0], 0.0))) / (2.0 * np.pi)
    if not f0 >= MECHANISM_HZ:
        u = (a.T @ phi[:, 0]).reshape(-1, 6)
        amp, st, residual = rigid_fit(bridge, u)
        motion = _MOTIONS[int(np.argmax(amp))]
        where = (f" of the deck between stations {st[0]:.4g} and {st[1]:.4g} m"
                 if residual > 0.5 or st[1] - st[0] < 0.99 * bridge.deck_length else "")
        frame = bridge.frame
        used = []
        for sup in bridge.supports:
            for c in sup.bearings:
                i, j = frame.connectors[c]
                R = frame.connector_frames[c]
                d = np.concatenate([R @ (u[j, :3] - u[i, :3]), R @ (u[j, 3:] - u[i, 3:])])
                free = frame.connector_stiffness[c] == 0.0
                dofs = [BEARING_DOFS[k] for k in range(6)
                        if free[k] and abs(d[k]) > 1e-3 * max(np.abs(u).max(), 1e-300)]
                if dofs:
                    used.append(f"{sup.name} ({', '.join(dofs)} free)")
        names = sorted(set(used), key=used.index) or [s.name for s in bridge.supports]
        raise InputError(f"{prefix}.bearings", ", ".join(names),
                         f"leave the {motion}{where} free: a mechanism (lowest mode "
                         f"{f0:.2g} Hz < {MECHANISM_HZ:g} Hz); restrain it at a bearing "
                         "(e.g. rotation_x = 'fixed', or two bearings with lateral offsets)")
