"""A generic 3D frame model, its sparse assembly and static analysis.

:class:`FrameModel` holds nodes, 3D frame elements (:mod:`bridgedyn.bridge.element`),
restraints, springs to ground, lumped node masses, rigid links and connectors
(bearings: springs between two nodes in a connector frame, per DOF, 0 = free,
``inf`` = rigid). :func:`assemble` builds the full sparse stiffness and mass
in global axes and eliminates every rigid constraint (restraints, links,
rigid connector DOFs) with one transformation ``u_full = T u_free`` (master-slave,
no penalties), so a free structure keeps exactly six rigid-body modes.

Global DOF ``6 * node + c`` with c in ``[ux, uy, uz, rx, ry, rz]``. Units: kN, m,
t, s, rad; stiffness kN/m and kN·m/rad, moduli kPa.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from bridgedyn.bridge import element as el
from bridgedyn.bridge.constraints import connector_kinematics, constraint_transformation
from bridgedyn.errors import InputError
from bridgedyn.units import G as GRAVITY

#: Names of the six DOFs of a node, in order.
COMPONENTS = ("ux", "uy", "uz", "rx", "ry", "rz")

_ELEMENT_FIELDS = ("E", "G", "area", "inertia_vertical", "inertia_lateral", "torsion_constant",
                   "shear_area_vertical", "shear_area_lateral", "mass_per_length",
                   "rotational_mass_per_length", "roll")
_POSITIVE = ("E", "G", "area", "inertia_vertical", "inertia_lateral", "torsion_constant")


def _check_finite(name, a, *, low=None, strict=False, allow_inf=False):
    """Raise InputError at the first entry that is NaN, infinite or below ``low``."""
    bad = np.isnan(a)
    if not allow_inf:
        bad |= np.isinf(a)
    if low is not None:
        bad |= (a <= low) if strict else (a < low)
    if np.any(bad):
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        where = ", ".join(str(i) for i in idx)
        allowed = (f"must be a finite number {'>' if strict else '>='} {low}" if low is not None
                   else "must be a finite number")
        if allow_inf:
            allowed += " (inf = rigid)"
        raise InputError(f"{name}[{where}]", float(a[idx]), allowed)


def _check_indices(name, a, n_nodes):
    bad = (a < 0) | (a >= n_nodes)
    if np.any(bad):
        i = int(np.argwhere(bad)[0][0])
        raise InputError(f"{name}[{i}]", a[i].tolist(),
                         f"node indices must lie in 0..{n_nodes - 1}")
    same = a[:, 0] == a[:, 1]
    if np.any(same):
        i = int(np.argmax(same))
        raise InputError(f"{name}[{i}]", a[i].tolist(), "the two nodes must differ")


@dataclass(frozen=True, kw_only=True, eq=False)
class FrameModel:
    """A 3D frame: nodes, elements and their supports, links and connectors.

    Per-element arrays have shape (n_el,); per-node arrays (n_nodes, 6) in
    global axes. Optional fields default to "none" (no springs, no links...).
    Use :meth:`create` to broadcast scalar section properties.

    Attributes
    ----------
    nodes : ndarray (n_nodes, 3)
        Global X, Y, Z [m], Z up.
    elements : ndarray of int (n_el, 2)
        Node indices (i, j); local x runs from i to j.
    E, G : ndarray (n_el,)
        Moduli [kPa].
    area, inertia_vertical, inertia_lateral, torsion_constant : ndarray (n_el,)
        A [m²]; second moments about local y (vertical bending) and local z
        (lateral bending) [m⁴]; St Venant J [m⁴].
    shear_area_vertical, shear_area_lateral : ndarray (n_el,)
        κA along local z and y [m²]; 0 = Euler-Bernoulli (no shear deformation).
    mass_per_length, rotational_mass_per_length : ndarray (n_el,)
        [t/m] and polar mass moment of inertia per length [t·m].
    orientation : ndarray (n_el, 3)
        Vector in the local x-z plane (section "up" before roll).
    roll : ndarray (n_el,)
        Section roll about local x [rad] (superelevation), right-handed.
    restraints : ndarray of bool (n_nodes, 6)
        True = DOF fixed (global axes).
    node_springs : ndarray (n_nodes, 6)
        Springs to ground [kN/m, kN·m/rad], global axes.
    node_masses : ndarray (n_nodes, 6)
        Lumped masses [t] and rotational inertias [t·m²], global axes.
    rigid_links : ndarray of int (n_links, 2)
        (master, slave): the slave node follows the master rigidly,
        u_s = u_m + θ_m × (x_s − x_m), θ_s = θ_m.
    connectors : ndarray of int (n_con, 2)
        Node pairs (i, j) of springs/bearings. The relative motion is that of
        node j with respect to a rigid arm from node i to node j, so a
        connector between separate nodes does not resist rigid-body motion.
    connector_stiffness : ndarray (n_con, 6)
        Per-DOF stiffness in the connector frame [kN/m, kN·m/rad]; 0 = free,
        ``np.inf`` = rigid (imposed by constraint, equal DOF in that frame).
    connector_frames : ndarray (n_con, 3, 3)
        Rows = connector local axes in global coordinates (orthonormal).
    lumped_mass : bool
        HRZ lumped element masses instead of consistent.
    """

    nodes: np.ndarray
    elements: np.ndarray
    E: np.ndarray
    G: np.ndarray
    area: np.ndarray
    inertia_vertical: np.ndarray
    inertia_lateral: np.ndarray
    torsion_constant: np.ndarray
    mass_per_length: np.ndarray
    orientation: np.ndarray
    shear_area_vertical: np.ndarray | None = None
    shear_area_lateral: np.ndarray | None = None
    rotational_mass_per_length: np.ndarray | None = None
    roll: np.ndarray | None = None
    restraints: np.ndarray | None = None
    node_springs: np.ndarray | None = None
    node_masses: np.ndarray | None = None
    rigid_links: np.ndarray | None = None
    connectors: np.ndarray | None = None
    connector_stiffness: np.ndarray | None = None
    connector_frames: np.ndarray | None = None
    lumped_mass: bool = False

    def __post_init__(self) -> None:
        def put(name, value):
            object.__setattr__(self, name, value)

        nodes = np.asarray(self.nodes, dtype=float)
        if nodes.ndim != 2 or nodes.shape[1] != 3 or nodes.shape[0] < 2:
            raise InputError("nodes", nodes.shape, "must have shape (n_nodes >= 2, 3)")
        _check_finite("nodes", nodes)
        n = nodes.shape[0]
        put("nodes", nodes)
        elements = np.asarray(self.elements)
        if elements.ndim != 2 or elements.shape[1] != 2 or elements.shape[0] < 1:
            raise InputError("elements", elements.shape, "must have shape (n_el >= 1, 2)")
        if not np.issubdtype(elements.dtype, np.integer):
            raise InputError("elements", elements.dtype.name, "node indices must be integers")
        _check_indices("elements", elements, n)
        put("elements", elements.astype(np.int64))
        n_el = elements.shape[0]
        defaults = {"shear_area_vertical": 0.0, "shear_area_lateral": 0.0,
                    "rotational_mass_per_length": 0.0, "roll": 0.0}
        for name in _ELEMENT_FIELDS:
            value = getattr(self, name)
            value = defaults[name] if value is None else value
            arr = np.asarray(value, dtype=float)
            if arr.ndim > 1 or (arr.ndim == 1 and arr.size != n_el):
                raise InputError(name, arr.shape, f"must be a scalar or have shape ({n_el},)")
            arr = np.broadcast_to(arr, (n_el,)).copy()
            if name == "roll":
                _check_finite(name, arr)
            else:
                _check_finite(name, arr, low=0.0, strict=name in _POSITIVE)
            put(name, arr)
        orient = np.asarray(self.orientation, dtype=float)
        if orient.shape not in ((3,), (n_el, 3)):
            raise InputError("orientation", orient.shape, f"must have shape (3,) or ({n_el}, 3)")
        orient = np.broadcast_to(orient, (n_el, 3)).copy()
        _check_finite("orientation", orient)
        put("orientation", orient)
        d = nodes[elements[:, 1]] - nodes[elements[:, 0]]
        length = np.linalg.norm(d, axis=1)
        if np.any(length <= 1e-9 * max(1.0, np.ptp(nodes, axis=0).max())):
            i = int(np.argmin(length))
            raise InputError(f"elements[{i}]", elements[i].tolist(),
                             "the end nodes coincide; element length must be > 0")
        cross = np.linalg.norm(np.cross(orient, d / length[:, None]), axis=1)
        bad = ~(cross > 1e-6 * np.linalg.norm(orient, axis=1))
        if np.any(bad):
            i = int(np.argmax(bad))
            raise InputError(f"orientation[{i}]", orient[i].tolist(),
                             "must be non-zero and not parallel to the element axis")
        for name, low, dtype in (("restraints", None, bool), ("node_springs", 0.0, float),
                                 ("node_masses", 0.0, float)):
            value = getattr(self, name)
            arr = np.zeros((n, 6), dtype) if value is None else np.asarray(value, dtype=dtype)
            if arr.shape != (n, 6):
                raise InputError(name, arr.shape, f"must have shape ({n}, 6)")
            if low is not None:
                _check_finite(name, arr, low=low)
            put(name, arr)
        for name in ("rigid_links", "connectors"):
            value = getattr(self, name)
            arr = np.zeros((0, 2), np.int64) if value is None else np.asarray(value)
            arr = arr.reshape(-1, 2) if arr.size == 0 else arr
            if arr.ndim != 2 or arr.shape[1] != 2:
                raise InputError(name, arr.shape, "must have shape (n, 2)")
            if arr.size and not np.issubdtype(arr.dtype, np.integer):
                raise InputError(name, arr.dtype.name, "node indices must be integers")
            _check_indices(name, arr, n)
            put(name, arr.astype(np.int64))
        n_con = self.connectors.shape[0]
        ks = np.zeros((n_con, 6)) if self.connector_stiffness is None else \
            np.asarray(self.connector_stiffness, dtype=float)
        if ks.shape != (n_con, 6):
            raise InputError("connector_stiffness", ks.shape, f"must have shape ({n_con}, 6)")
        _check_finite("connector_stiffness", ks, low=0.0, allow_inf=True)
        put("connector_stiffness", ks)
        frames = np.broadcast_to(np.eye(3), (n_con, 3, 3)).copy() if self.connector_frames is None \
            else np.asarray(self.connector_frames, dtype=float)
        if frames.shape != (n_con, 3, 3):
            raise InputError("connector_frames", frames.shape, f"must have shape ({n_con}, 3, 3)")
        ortho = np.abs(frames @ frames.transpose(0, 2, 1) - np.eye(3)).max(axis=(1, 2)) \
            if n_con else np.zeros(0)
        if np.any(~(ortho < 1e-8)):
            i = int(np.argmax(~(ortho < 1e-8)))
            raise InputError(f"connector_frames[{i}]", frames[i].tolist(),
                             "rows must be orthonormal unit vectors")
        put("connector_frames", frames)

    @classmethod
    def create(cls, nodes, elements, *, orientation=(0.0, 0.0, 1.0), **kwargs) -> FrameModel:
        """Build a model, broadcasting scalar section properties to every element.

        Parameters
        ----------
        nodes : array_like (n_nodes, 3)
        elements : array_like of int (n_el, 2)
        orientation : array_like (3,) or (n_el, 3)
            Default global Z (up); give another vector for vertical members.
        **kwargs
            Any other field of :class:`FrameModel`; element properties may be scalars.
        """
        return cls(nodes=nodes, elements=elements, orientation=orientation, **kwargs)

    @property
    def n_nodes(self) -> int:
        """Number of nodes."""
        return self.nodes.shape[0]

    @property
    def lengths(self) -> np.ndarray:
        """Element lengths [m], shape (n_el,)."""
        d = self.nodes[self.elements[:, 1]] - self.nodes[self.elements[:, 0]]
        return np.linalg.norm(d, axis=1)


def _block_pairs(dofs, blocks, n):
    """Sparse matrix from per-item dense blocks on the given DOF lists (vectorised COO)."""
    k = dofs.shape[1]
    rows = np.repeat(dofs, k, axis=1).ravel()
    cols = np.tile(dofs, (1, k)).ravel()
    return sp.coo_matrix((blocks.reshape(-1), (rows, cols)), shape=(n, n)).tocsr()


@dataclass(frozen=True, eq=False)
class Assembly:
    """Assembled, constrained matrices of a :class:`FrameModel`.

    Attributes
    ----------
    model : FrameModel
    K, M : scipy.sparse.csc_matrix (n_free, n_free)
        Stiffness [kN/m...] and mass [t...] in the free DOFs, ``Tᵀ K_full T``.
    T : scipy.sparse.csr_matrix (6 n_nodes, n_free)
        ``u_full = T @ u_free``; loads map as ``f_free = Tᵀ @ f_full``.
    n_free : int
    K_full, M_full : scipy.sparse.csr_matrix (6 n_nodes, 6 n_nodes)
        Unconstrained global matrices (elements, springs to ground, connectors;
        node masses).
    masters : ndarray of int (n_free,)
        Full DOF index of each free DOF.
    rotations : ndarray (n_el, 3, 3)
        Element direction cosines (rows = local axes).
    k_local : ndarray (n_el, 12, 12)
        Element stiffness in local axes.
    element_dofs : ndarray of int (n_el, 12)
        Full DOF indices of each element.
    """

    model: FrameModel
    K: sp.csc_matrix
    M: sp.csc_matrix
    T: sp.csr_matrix
    n_free: int
    K_full: sp.csr_matrix
    M_full: sp.csr_matrix
    masters: np.ndarray
    rotations: np.ndarray
    k_local: np.ndarray
    element_dofs: np.ndarray
    _free_of_full: np.ndarray = field(repr=False)

    def dof(self, node: int, component: int | str) -> int:
        """Free DOF index of a node's component, -1 if fixed or dependent.

        ``component`` is 0-5 or one of ``"ux", "uy", "uz", "rx", "ry", "rz"``
        (global axes). Prefer ``T`` for loads and recovery: a dependent DOF
        (rigid-link slave) still moves.
        """
        c = COMPONENTS.index(component) if isinstance(component, str) else int(component)
        if not (0 <= int(node) < self.model.n_nodes) or not 0 <= c < 6:
            raise InputError("node", (node, component),
                             f"node in 0..{self.model.n_nodes - 1}, component in {COMPONENTS}")
        return int(self._free_of_full[6 * int(node) + c])

    def full(self, u_free) -> np.ndarray:
        """Node displacements in global axes, shape (n_nodes, 6) (or (n_nodes, 6, k))."""
        u = self.T @ np.asarray(u_free)
        return u.reshape((self.model.n_nodes, 6, *u.shape[1:]))

    def element_force_operator(self, element: int) -> sp.csr_matrix:
        """Sparse (12, n_free) map u_free -> local end forces ``K_local Λ T_e u_free``.

        End forces act on the element at its nodes, in local axes
        [N1, V1y, V1z, T1, M1y, M1z, N2, ...] [kN, kN·m]; element loads (e.g.
        the consistent gravity loads of :func:`gravity_end_loads`) are not
        included and must be subtracted by the caller.
        """
        e = self._element(element)
        lam = el.transformation(self.rotations[e])
        Te = self.T[self.element_dofs[e]]
        return sp.csr_matrix(self.k_local[e] @ lam) @ Te

    def element_end_forces(self, u_free, element: int) -> np.ndarray:
        """Local end forces ``K_local @ u_local`` of one element, shape (12,) (see operator)."""
        e = self._element(element)
        u_loc = el.transformation(self.rotations[e]) @ (self.T[self.element_dofs[e]] @ u_free)
        return self.k_local[e] @ u_loc

    def end_forces(self, u_free) -> np.ndarray:
        """Local end forces of all elements at once (vectorised ``element_end_forces``).

        Forces act on the element at its ends, local axes. The section force at
        node j is +f[6:], at node i −f[:6]; with local z up the internal moment
        about local y is hogging-positive, so the sagging moment is −f[10] at
        node j and +f[4] at node i (after subtracting element loads).

        Parameters
        ----------
        u_free : ndarray (n_free,) or (n_free, k)

        Returns
        -------
        ndarray (n_el, 12) or (n_el, 12, k) [kN, kN·m]
        """
        u = np.asarray(self.T @ np.asarray(u_free, dtype=float))
        u_el = u[self.element_dofs]  # (n_el, 12[, k])
        u_el = u_el.reshape(u_el.shape[0], 4, 3, -1)
        u_loc = np.einsum("eij,ebjk->ebik", self.rotations, u_el).reshape(u_el.shape[0], 12, -1)
        f = np.einsum("eij,ejk->eik", self.k_local, u_loc)
        return f[..., 0] if np.ndim(u_free) == 1 else f

    def total_mass(self, direction: int | str) -> float:
        """Total mass [t] moving with a unit rigid translation along global X, Y or Z.

        Uses the unconstrained mass (restraints do not remove mass).
        """
        c = ("x", "y", "z").index(direction.lower()[-1]) if isinstance(direction, str) \
            else int(direction)
        if c not in (0, 1, 2):
            raise InputError("direction", direction, "0, 1, 2 or 'X', 'Y', 'Z'")
        r = np.zeros(6 * self.model.n_nodes)
        r[c::6] = 1.0
        return float(r @ (self.M_full @ r))

    def _element(self, element: int) -> int:
        n_el = self.model.elements.shape[0]
        if not 0 <= int(element) < n_el:
            raise InputError("element", element, f"must lie in 0..{n_el - 1}")
        return int(element)


def assemble(model: FrameModel) -> Assembly:
    """Assemble the sparse stiffness and mass and eliminate the rigid constraints.

    Element matrices are built for all elements at once (vectorised) and
    scattered into COO format; springs to ground and node masses go on the
    diagonal; connectors add ``Bᵀ D B``.
    """
    n = 6 * model.n_nodes
    R = el.rotation(model.nodes[model.elements[:, 0]], model.nodes[model.elements[:, 1]],
                    model.orientation, model.roll)
    L = model.lengths
    k_loc = el.local_stiffness(L, model.E, model.G, model.area, model.inertia_vertical,
                               model.inertia_lateral, model.torsion_constant,
                               shear_area_vertical=model.shear_area_vertical,
                               shear_area_lateral=model.shear_area_lateral)
    m_loc = el.local_mass(L, model.mass_per_length, model.rotational_mass_per_length,
                          lumped=model.lumped_mass)
    R, k_loc, m_loc = np.atleast_3d(R), k_loc.reshape(-1, 12, 12), m_loc.reshape(-1, 12, 12)
    dofs = (6 * model.elements[:, :, None] + np.arange(6)).reshape(-1, 12)
    K_full = _block_pairs(dofs, el.to_global(k_loc, R), n)
    M_full = _block_pairs(dofs, el.to_global(m_loc, R), n)
    K_full = K_full + sp.diags(model.node_springs.ravel())
    M_full = M_full + sp.diags(model.node_masses.ravel())
    if model.connectors.size:
        B = connector_kinematics(model)
        D = np.where(np.isinf(model.connector_stiffness), 0.0, model.connector_stiffness)
        kc = np.einsum("cdi,cd,cdj->cij", B, D, B)
        con = model.connectors
        cdofs = (6 * con[:, :, None] + np.arange(6)).reshape(-1, 12)
        K_full = K_full + _block_pairs(cdofs, kc, n)
    T, masters = constraint_transformation(model)
    Tt = T.T.tocsr()
    K = (Tt @ K_full @ T).tocsc()
    M = (Tt @ M_full @ T).tocsc()
    # Symmetrise away round-off of the triple products.
    K = ((K + K.T) * 0.5).tocsc()
    M = ((M + M.T) * 0.5).tocsc()
    free_of_full = np.full(n, -1)
    free_of_full[masters] = np.arange(masters.size)
    return Assembly(model=model, K=K, M=M, T=T, n_free=int(masters.size), K_full=K_full.tocsr(),
                    M_full=M_full.tocsr(), masters=masters, rotations=R, k_local=k_loc,
                    element_dofs=dofs, _free_of_full=free_of_full)


def static(assembly: Assembly, f_free) -> np.ndarray:
    """Solve ``K u = f`` in the free DOFs (sparse direct).

    Parameters
    ----------
    assembly : Assembly
    f_free : array_like (n_free,) or (n_free, n_cases)
        Loads [kN, kN·m] in the free DOFs (``T.T @ f_full``).

    Returns
    -------
    ndarray, same shape as ``f_free``
        Displacements [m, rad].

    Raises
    ------
    InputError
        If the structure is a mechanism (K singular: insufficient supports).
    """
    f = np.asarray(f_free, dtype=float)
    if f.shape[0] != assembly.n_free:
        raise InputError("f_free", f.shape, f"first dimension must be n_free = {assembly.n_free}")
    msg = "the structure is a mechanism (singular stiffness): add supports or springs"
    try:
        lu = spla.splu(assembly.K.tocsc())
    except RuntimeError:
        raise InputError("supports", "insufficient", msg) from None
    piv = np.abs(lu.U.diagonal())
    if piv.min() <= 1e-11 * piv.max():
        raise InputError("supports", "insufficient", msg)
    return lu.solve(f)


def gravity_load(assembly: Assembly, *, full: bool = False) -> np.ndarray:
    """Self-weight load vector (−Z) from the element and node masses [kN, kN·m].

    ``M_full @ (−g e_Z)``: with consistent masses these are the consistent
    nodal loads of the distributed weight (including the q L² / 12 end moments).

    Parameters
    ----------
    full : bool
        Return the full (6 n_nodes,) vector instead of the free-DOF one.
    """
    a = np.zeros(6 * assembly.model.n_nodes)
    a[2::6] = -GRAVITY
    f = assembly.M_full @ a
    return f if full else assembly.T.T @ f


def gravity_end_loads(assembly: Assembly) -> np.ndarray:
    """Consistent nodal loads of each element's self-weight in local axes, (n_el, 12) [kN, kN·m].

    Subtract from ``element_end_forces`` to get the end forces under gravity:
    ``K_local u_local − f_local``.
    """
    model = assembly.model
    m_loc = el.local_mass(model.lengths, model.mass_per_length,
                          model.rotational_mass_per_length, lumped=model.lumped_mass)
    m_loc = m_loc.reshape(-1, 12, 12)
    a_glob = np.zeros(12)
    a_glob[[2, 8]] = -GRAVITY
    a_loc = np.einsum("eij,j->ei", el.transformation(assembly.rotations), a_glob)
    return np.einsum("eij,ej->ei", m_loc, a_loc)
