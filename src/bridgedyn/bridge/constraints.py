"""Master-slave elimination of linear homogeneous constraints: the transformation T.

Each constraint is a linear equation ``Σ c_d u_d = 0`` on the full DOF vector
(a restraint ``u_d = 0``, one equation of a rigid link, one rigid DOF of a
connector). They are eliminated one by one: the constraint is first written in
the DOFs still independent, one of them (the intended slave when it is still
independent, else the one with the largest coefficient) is solved for and
substituted everywhere. The result is a sparse ``T`` with ``u_full = T u_free``
whose columns are the surviving (master) DOFs, so ``Tᵀ K T`` keeps the
sparsity of K and no penalty stiffness is introduced (Cook, Malkus, Plesha,
Witt, Concepts and Applications of Finite Element Analysis, 4th ed.,
chapter 9, multipoint constraints).

:func:`constraint_transformation` writes the constraints of a
:class:`~bridgedyn.bridge.frame.FrameModel` (rigid links, rigid connector DOFs,
restraints); :func:`connector_kinematics` is the relative-motion map of the
connectors, shared by their stiffness and their rigid DOFs.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

#: Coefficients smaller than this (relative to the largest of the equation) are round-off.
_DROP = 1e-12


class ConstraintSet:
    """Accumulates constraints and eliminates them into a transformation T.

    Parameters
    ----------
    n_dof : int
        Size of the full DOF vector.
    """

    def __init__(self, n_dof: int) -> None:
        self.n_dof = n_dof
        # expr[d] = {master: coeff}; a DOF not in expr is its own master.
        self._expr: dict[int, dict[int, float]] = {}
        # users[p] = full DOFs whose expression contains master p.
        self._users: dict[int, set[int]] = {}
        self._eliminated: set[int] = set()

    def _expression(self, d: int) -> dict[int, float]:
        if d in self._expr:
            return self._expr[d]
        return {d: 1.0}

    def add(self, coefficients: dict[int, float], prefer=()) -> bool:
        """Impose ``Σ coefficients[d] * u_d = 0``.

        Parameters
        ----------
        coefficients : dict
            Full DOF index -> coefficient.
        prefer : sequence of sequences of int
            Groups of DOFs to make dependent, in order of preference: the
            first group with a still-independent DOF of significant
            coefficient gives the pivot (its largest coefficient); if none,
            the largest coefficient of the equation.

        Returns
        -------
        bool
            False when the equation was already implied by earlier ones.
        """
        g: dict[int, float] = {}
        for d, c in coefficients.items():
            for k, v in self._expression(d).items():
                g[k] = g.get(k, 0.0) + c * v
        if not g:
            return False
        big = max(abs(v) for v in g.values())
        g = {k: v for k, v in g.items() if abs(v) > _DROP * big}
        if not g:
            return False
        p = None
        for group in prefer:
            cand = [d for d in group if d in g and abs(g[d]) > 1e-3 * big]
            if cand:
                p = max(cand, key=lambda k: (abs(g[k]), -k))
                break
        if p is None:
            p = max(g, key=lambda k: (abs(g[k]), -k))
        gp = g.pop(p)
        sub = {k: -v / gp for k, v in g.items()}
        for d in self._users.pop(p, {p}):
            e = dict(self._expression(d))
            c = e.pop(p)
            for k, v in sub.items():
                e[k] = e.get(k, 0.0) + c * v
                self._users.setdefault(k, {k}).add(d)
            self._expr[d] = e
        self._eliminated.add(p)
        return True

    def transformation(self) -> tuple[sp.csr_matrix, np.ndarray]:
        """The transformation and the full index of each free DOF.

        Returns
        -------
        T : scipy.sparse.csr_matrix, shape (n_dof, n_free)
        masters : ndarray of int, shape (n_free,)
            Full DOF index of each free DOF (column of T), ascending.
        """
        masters = np.setdiff1d(np.arange(self.n_dof), np.fromiter(self._eliminated, int,
                                                                    len(self._eliminated)))
        col = np.full(self.n_dof, -1)
        col[masters] = np.arange(masters.size)
        plain = np.setdiff1d(masters, np.fromiter(self._expr.keys(), int, len(self._expr)))
        rows, cols, vals = [plain], [col[plain]], [np.ones(plain.size)]
        entries = [(d, col[k], x) for d, e in self._expr.items() for k, x in e.items()]
        if entries:
            r, c, v = zip(*entries, strict=True)
            rows.append(np.asarray(r, dtype=int))
            cols.append(np.asarray(c, dtype=int))
            vals.append(np.asarray(v, dtype=float))
        T = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                          shape=(self.n_dof, masters.size))
        return T, masters


def _skew(r):
    """Matrices S with S @ a = r × a, shape (..., 3, 3)."""
    S = np.zeros((*r.shape[:-1], 3, 3))
    S[..., 0, 1], S[..., 0, 2] = -r[..., 2], r[..., 1]
    S[..., 1, 0], S[..., 1, 2] = r[..., 2], -r[..., 0]
    S[..., 2, 0], S[..., 2, 1] = -r[..., 1], r[..., 0]
    return S


def connector_kinematics(model) -> np.ndarray:
    """Map from the two nodes' 12 global DOFs to the 6 relative DOFs in the connector frame.

    Returns
    -------
    ndarray (n_con, 6, 12)
        δ = R6 [u_j − u_i − θ_i × (x_j − x_i); θ_j − θ_i].
    """
    con = model.connectors
    r = model.nodes[con[:, 1]] - model.nodes[con[:, 0]]
    B = np.zeros((con.shape[0], 6, 12))
    eye = np.eye(3)
    B[:, 0:3, 0:3], B[:, 0:3, 3:6], B[:, 0:3, 6:9] = -eye, _skew(r), eye
    B[:, 3:6, 3:6], B[:, 3:6, 9:12] = -eye, eye
    R6 = np.zeros((con.shape[0], 6, 6))
    R6[:, :3, :3] = R6[:, 3:, 3:] = model.connector_frames
    return R6 @ B


def constraint_transformation(model) -> tuple[sp.csr_matrix, np.ndarray]:
    """T and the master DOFs of a :class:`~bridgedyn.bridge.frame.FrameModel`.

    Order: rigid links (slave DOFs eliminated), rigid connector DOFs (node j,
    else node i eliminated), restraints.
    """
    cs = ConstraintSet(6 * model.n_nodes)
    for m, s in model.rigid_links:
        r = model.nodes[s] - model.nodes[m]
        Sr = _skew(r)
        for a in range(3):
            # u_s = u_m - r × θ_m  (θ × r = -r × θ)
            coeff = {6 * s + a: 1.0, 6 * m + a: -1.0}
            for b in range(3):
                if Sr[a, b] != 0.0:
                    coeff[6 * m + 3 + b] = coeff.get(6 * m + 3 + b, 0.0) + Sr[a, b]
            cs.add(coeff, prefer=[[6 * s + a]])
            cs.add({6 * s + 3 + a: 1.0, 6 * m + 3 + a: -1.0}, prefer=[[6 * s + 3 + a]])
    if model.connectors.size:
        B = connector_kinematics(model)
        for c, d in zip(*np.nonzero(np.isinf(model.connector_stiffness)), strict=True):
            i, j = model.connectors[c]
            dofs = np.r_[6 * i:6 * i + 6, 6 * j:6 * j + 6]
            row = B[c, d]
            coeff = {int(q): float(v) for q, v in zip(dofs, row, strict=True) if v != 0.0}
            # Prefer eliminating node j (then node i) over DOFs reached through links.
            cs.add(coeff, prefer=[dofs[6:].tolist(), dofs[:6].tolist()])
    for d in np.flatnonzero(model.restraints.ravel()):
        cs.add({int(d): 1.0}, prefer=[[int(d)]])
    return cs.transformation()
