"""Modal superposition with a static correction for the truncated modes.

The response of ``M a + C v + K u = f(t)`` is approximated by the retained
mass-normalised modes ``Φ`` (n, m) plus the quasi-static response of the
modes left out (the mode-acceleration or residual-flexibility correction):

.. math:: u(t) \\approx \\Phi q(t) + R f(t), \\qquad
          R = K^{-1} - \\Phi \\Omega^{-2} \\Phi^T

Each modal equation ``q'' + 2 ζ ω q' + ω² q = φᵀ f`` is integrated
**exactly for a load that varies linearly within each step** (the
piecewise-linear "interpolation of excitation" recurrence, Chopra section
5.2, obtained here from the matrix exponential of the augmented 4x4 system,
so that any damping ratio and ω = 0 are handled alike). For a given load
history all modes are stepped at once by a compiled loop
(:mod:`bridgedyn.solvers.modal_kernels`); a callable load or an observer falls
back to a Python step loop that gives the same numbers. A recorded run
(:meth:`ModalSuperposition.run_recorded`) keeps only what its recorder asks for
(:mod:`bridgedyn.solvers.modal_transient`).

``K`` is factorised once (sparse LU) for the residual flexibility; the
correction is applied to displacements only (velocities and accelerations
are those of the retained modes), which is the usual mode-acceleration
practice: the truncated stiff modes respond quasi-statically.

With Rayleigh damping ``C = a0 M + a1 K`` the truncated modes are not
quite static: for a stiff mode inertia and the mass term are negligible and
``a1 K u' + K u = f`` remains, so the residual response lags the load as a
first-order system of time constant ``a1``:
``u_r + a1 u_r' = R f``. This lag (``static_lag``, default ``a1`` for
Rayleigh damping, 0 for modal ratios) is integrated exactly for a load
linear within each step. On the paper's bridge with a node-to-node moving
load it brings the span envelopes of 30 modes from 0.6 % to 0.15 % of
direct Newmark.

Units: t, kN·s/m, kN/m, kN; m, s. Arrays: rows are DOFs, columns time steps.

References
----------
Chopra, A. K. Dynamics of Structures, 4th ed., sections 5.2 (exact
recurrence for piecewise-linear excitation) and 12.12 (static correction).
Cornwell, R. E., Craig, R. R., Johnson, C. P. (1983). On the application of
the mode-acceleration method to structural engineering problems. Earthquake
Eng. Struct. Dyn. 11, 679-688.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.linalg as sla
import scipy.signal as sig
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from bridgedyn.errors import InputError
from bridgedyn.solvers.modal_kernels import modal_recurrence
from bridgedyn.solvers.modal_transient import OutputMaps, RecordedTransient
from bridgedyn.solvers.newmark import Load, Matrix, TimeHistory, load_getter, steps_of
from bridgedyn.solvers.recorder import OutputRecorder, Recorded


def _modal_damping(damping, omega: np.ndarray) -> np.ndarray:
    """Modal damping ratios from ratios (float / array) or Rayleigh ``(a0, a1)`` (tuple)."""
    if isinstance(damping, tuple):
        if len(damping) != 2:
            raise InputError("damping", damping, "a tuple must be the Rayleigh pair (a0, a1)")
        a0, a1 = (float(x) for x in damping)
        if not (a0 >= 0.0 and a1 >= 0.0):
            raise InputError("damping", damping, "Rayleigh coefficients must be >= 0")
        with np.errstate(divide="ignore"):
            zeta = np.where(omega > 0.0, a0 / (2.0 * np.where(omega > 0, omega, 1.0))
                            + a1 * omega / 2.0, 0.0)
        return zeta
    zeta = np.broadcast_to(np.asarray(damping, dtype=float), omega.shape).copy()
    if not np.all((zeta >= 0.0) & np.isfinite(zeta)):
        raise InputError("damping", damping, "modal damping ratios must be finite and >= 0")
    return zeta


def _transition(omega: np.ndarray, zeta: np.ndarray, h: float):
    """Exact one-step coefficients ``x1 = P x0 + G0 p0 + G1 p1`` per mode.

    x = (q, q'), p the modal load at the two ends of the step, linear in
    between. Returns P (m, 2, 2), G0 (m, 2), G1 (m, 2).
    """
    m = omega.size
    P = np.empty((m, 2, 2))
    G0 = np.empty((m, 2))
    G1 = np.empty((m, 2))
    for j in range(m):
        # State (q, q', p, p') with p' constant within the step.
        A = np.array([[0.0, 1.0, 0.0, 0.0],
                      [-omega[j] ** 2, -2.0 * zeta[j] * omega[j], 1.0, 0.0],
                      [0.0, 0.0, 0.0, 1.0],
                      [0.0, 0.0, 0.0, 0.0]])
        E = sla.expm(A * h)
        P[j] = E[:2, :2]
        G1[j] = E[:2, 3] / h
        G0[j] = E[:2, 2] - G1[j]
    return P, G0, G1


def newmark_transition(omega: np.ndarray, zeta: np.ndarray, h: float, beta: float = 0.25,
                       gamma: float = 0.5):
    """Newmark's one-step coefficients ``x1 = P x0 + G0 p0 + G1 p1`` per mode.

    The same rule as :class:`bridgedyn.solvers.newmark.Newmark` applied to each modal
    equation ``q'' + 2 ζ ω q' + ω² q = p`` (x = (q, q'), the accelerations from the
    equation at both ends of the step). With classical damping and every mode kept, the
    modal recurrence is the direct Newmark solution in another basis (equal to round-off).
    Returns P (m, 2, 2), G0 (m, 2), G1 (m, 2).
    """
    c, k = 2.0 * zeta * omega, omega ** 2
    b, g = beta, gamma
    # L x1 = N x0 + n0 p0 + n1 p1, from q1 = q0 + h q0' + h²((1/2 - β) a0 + β a1),
    # q1' = q0' + h((1 - γ) a0 + γ a1), a = p - c q' - k q at both ends.
    L = np.empty((omega.size, 2, 2))
    L[:, 0, 0], L[:, 0, 1] = 1.0 + h * h * b * k, h * h * b * c
    L[:, 1, 0], L[:, 1, 1] = h * g * k, 1.0 + h * g * c
    N = np.empty_like(L)
    N[:, 0, 0], N[:, 0, 1] = 1.0 - h * h * (0.5 - b) * k, h - h * h * (0.5 - b) * c
    N[:, 1, 0], N[:, 1, 1] = -h * (1.0 - g) * k, 1.0 - h * (1.0 - g) * c
    n0 = np.broadcast_to([h * h * (0.5 - b), h * (1.0 - g)], (omega.size, 2))
    n1 = np.broadcast_to([h * h * b, h * g], (omega.size, 2))
    Linv = np.linalg.inv(L)
    return (Linv @ N, np.einsum("mij,mj->mi", Linv, n0), np.einsum("mij,mj->mi", Linv, n1))


def residual_lag_filter(tau: float, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Filter of ``tau y' + y = x``, exact for ``x`` linear within each step of ``dt``.

    Returns ``(b, a, zi)`` for :func:`scipy.signal.lfilter`, with ``zi`` the
    initial condition per unit input for a start in steady state (``y0 = x0``).
    ``tau = 0`` gives the identity ``y = x``.
    """
    if tau <= 0.0:
        return np.array([1.0, 0.0]), np.array([1.0, 0.0]), np.array([0.0])
    E = np.exp(-dt / tau)
    c = tau * (1.0 - E) / dt
    b, a = np.array([1.0 - c, c - E]), np.array([1.0, -E])
    return b, a, sig.lfilter_zi(b, a)


class ModalSuperposition:
    """Modal superposition integrator, ``.run`` compatible with :class:`Newmark`.

    Parameters
    ----------
    K, M : ndarray or sparse matrix, shape (n, n)
        Stiffness [kN/m] and mass [t] of the structure (free DOFs).
    modes : ModalResult or BridgeModes
        Anything with ``omega`` (m,) [rad/s] and mass-normalised ``phi`` (n, m).
    damping : float, ndarray (m,) or tuple (a0, a1)
        Modal damping ratios (one for all modes or one per mode), or a tuple
        read as Rayleigh coefficients ``C = a0 M + a1 K`` [1/s, s], giving
        ``ζ_j = a0 / (2 ω_j) + a1 ω_j / 2``.
    dt : float
        Time step [s], > 0.
    static_correction : bool, optional
        Add the quasi-static response of the truncated modes (default True).
        Needs one sparse factorisation of K (K must be non-singular).
    static_lag : float, optional
        Time constant [s] of the truncated modes' response (see the module
        notes); default ``a1`` for Rayleigh damping, else 0 (no lag).
    recurrence : {"exact", "newmark"}, optional
        ``"exact"`` (default): exact per step for a load linear within the step;
        ``"newmark"``: Newmark's rule with ``beta``, ``gamma`` on each modal equation, so
        that with every mode kept (and no static correction) the result is the direct
        Newmark solution to round-off (:func:`newmark_transition`).
    k_solve : callable, optional
        ``k_solve(B) = K^-1 B`` from a factorisation of K the caller already has
        (shared by several runs); default: K is factorised here.
    """

    def __init__(self, K: Matrix, M: Matrix, modes, damping, dt: float, *,
                 static_correction: bool = True, static_lag: float | None = None,
                 k_solve: Callable[[np.ndarray], np.ndarray] | None = None,
                 recurrence: str = "exact", beta: float = 0.25, gamma: float = 0.5,
                 rates: str = "modal", cache: dict | None = None) -> None:
        if recurrence not in ("exact", "newmark"):
            raise InputError("recurrence", recurrence, "'exact' (piecewise-linear load) or "
                             "'newmark' (Newmark's rule per mode)")
        if rates not in ("modal", "second difference"):
            raise InputError("rates", rates, "'modal' (q'' of the modal equations) or "
                             "'second difference' (of the displacements, as Newmark records)")
        self.rates = rates
        if not (dt > 0.0 and np.isfinite(dt)):
            raise InputError("dt", dt, "the time step must be a finite number > 0")
        phi = np.asarray(modes.phi, dtype=float)
        omega = np.asarray(modes.omega, dtype=float)
        if phi.ndim != 2 or phi.shape[1] != omega.size or phi.shape[0] != K.shape[0]:
            raise InputError("modes", phi.shape,
                             f"phi must be (n_dof={K.shape[0]}, n_modes={omega.size})")
        self.n = K.shape[0]
        self.dt = float(dt)
        self.phi = phi
        self.omega = omega
        self.zeta = _modal_damping(damping, omega)
        self.static_correction = bool(static_correction)
        if static_lag is None:
            static_lag = float(damping[1]) if isinstance(damping, tuple) else 0.0
        if not (static_lag >= 0.0 and np.isfinite(static_lag)):
            raise InputError("static_lag", static_lag, "must be a finite time >= 0 [s]")
        self.static_lag = float(static_lag)
        self._lag = residual_lag_filter(self.static_lag, self.dt)
        self.M = sp.csr_matrix(M) if sp.issparse(M) else np.asarray(M, dtype=float)
        self.K = sp.csr_matrix(K) if sp.issparse(K) else np.asarray(K, dtype=float)
        self.recurrence = recurrence
        self._P, self._G0, self._G1 = (
            _transition(omega, self.zeta, self.dt) if recurrence == "exact"
            else newmark_transition(omega, self.zeta, self.dt, beta, gamma))
        self._k_solve: Callable[[np.ndarray], np.ndarray] | None = None
        self._cache: dict = {} if cache is None else cache
        if self.static_correction:
            if np.any(omega <= 0.0):
                raise InputError("modes.omega", float(omega.min()),
                                 "the static correction needs K non-singular (no rigid-body mode)")
            if k_solve is not None:
                self._k_solve = k_solve
            elif sp.issparse(K):
                lu = spla.splu(sp.csc_matrix(K))
                self._k_solve = lu.solve
            else:
                lu = sla.lu_factor(np.asarray(K, dtype=float))
                self._k_solve = lambda b: sla.lu_solve(lu, b)

    # -- modal coordinates -------------------------------------------------------------------
    @property
    def recurrence_coefficients(self) -> np.ndarray:
        """(10, m): P00, P01, P10, P11, G0 (q, q'), G1 (q, q'), 2ζω, ω² of every mode
        (the arrays of :func:`bridgedyn.solvers.modal_kernels.modal_recurrence`)."""
        P, G0, G1 = self._P, self._G0, self._G1
        return np.ascontiguousarray(np.vstack([
            P[:, 0, 0], P[:, 0, 1], P[:, 1, 0], P[:, 1, 1], G0[:, 0], G0[:, 1], G1[:, 0],
            G1[:, 1], 2.0 * self.zeta * self.omega, self.omega ** 2]))

    def modal_load(self, force) -> np.ndarray:
        """Modal forces ``Φᵀ f`` [kN·√t... per unit modal mass], shape (m, n_t)."""
        if sp.issparse(force):
            return np.asarray((sp.csr_matrix(force).T @ self.phi).T)
        return self.phi.T @ np.asarray(force, dtype=float)

    def modal_response(self, p: np.ndarray, q0=None, qd0=None):
        """Integrate all modal equations for the modal load history ``p`` (m, n_t).

        Returns q, q', q'' (m, n_t), exact for p linear within each step.
        """
        m, n_t = p.shape
        state = np.zeros((3, m))
        if q0 is not None:
            state[0] = q0
        if qd0 is not None:
            state[1] = qd0
        Q, Qd, Qdd = (np.empty((n_t, m)) for _ in range(3))
        none_i = np.zeros(1, dtype=np.int64)
        modal_recurrence(self.recurrence_coefficients, np.ascontiguousarray(p.T, dtype=float),
                         np.zeros((0, m)), none_i, none_i, np.zeros(0), state, 0, Q, Qd, Qdd)
        return Q.T, Qd.T, Qdd.T

    # -- static correction -------------------------------------------------------------------
    def residual_flexibility(self, rows, cols) -> np.ndarray:
        """Block ``R[rows, cols]`` of ``K^-1 - Φ Ω^-2 Φᵀ``, dense (len(rows), len(cols)).

        The cheaper side is solved: K is symmetric, so ``K^-1[rows, cols]`` is
        obtained from min(len(rows), len(cols)) right-hand sides.
        """
        rows = np.asarray(rows, dtype=int)
        cols = np.asarray(cols, dtype=int)
        if self._k_solve is None:
            return np.zeros((rows.size, cols.size))
        small, other, transpose = (cols, rows, False) if cols.size <= rows.size \
            else (rows, cols, True)
        E = np.zeros((self.n, small.size))
        E[small, np.arange(small.size)] = 1.0
        X = self._k_solve(E)[other]           # K^-1[other, small], a new array
        modal = (self.phi[rows] / self.omega ** 2) @ self.phi[cols].T
        if transpose:
            return X.T - modal
        X -= modal                            # in place: the same numbers, one array less
        return X

    # -- the Newmark-compatible driver -------------------------------------------------------
    def run(
        self,
        force: Load,
        n_steps: int | None = None,
        *,
        u0: np.ndarray | None = None,
        v0: np.ndarray | None = None,
        record: np.ndarray | None = None,
        observer: Callable[[int, np.ndarray, np.ndarray, np.ndarray], None] | None = None,
    ) -> TimeHistory:
        """Integrate from t = 0; same arguments and result as :meth:`Newmark.run`.

        The initial state is projected on the retained modes (``q0 = Φᵀ M u0``);
        the part of ``u0`` outside them is not represented.
        """
        dofs = np.arange(self.n) if record is None else np.asarray(record, dtype=int)
        q0 = None if u0 is None else self.phi.T @ (self.M @ np.asarray(u0, dtype=float))
        qd0 = None if v0 is None else self.phi.T @ (self.M @ np.asarray(v0, dtype=float))
        if callable(force) or observer is not None:
            return self._run_stepwise(force, n_steps, q0, qd0, dofs, observer)
        if force.shape[0] != self.n:
            raise InputError("force", force.shape, f"the load must have {self.n} rows, one per DOF")
        n_t = steps_of(force, n_steps)
        p = self.modal_load(force)
        Q, Qd, Qdd = self.modal_response(p, q0, qd0)
        U = self.phi[dofs] @ Q
        if self.static_correction:
            F = sp.csr_matrix(force)
            loaded = np.flatnonzero(np.diff(F.indptr))
            if loaded.size:
                R = self.residual_flexibility(dofs, loaded)
                Ur = np.asarray((F[loaded].T @ R.T).T)
                b, a, zi = self._lag
                U += sig.lfilter(b, a, Ur, axis=1, zi=Ur[:, :1] * zi)[0]
        return TimeHistory(t=np.arange(n_t) * self.dt, u=U, v=self.phi[dofs] @ Qd,
                           a=self.phi[dofs] @ Qdd, dofs=dofs)

    def run_recorded(self, F, recorder: OutputRecorder) -> Recorded:
        """Integrate from rest under the sparse load F (n, n_t), keeping what ``recorder``
        asks for, straight from the modal coordinates (:mod:`~bridgedyn.solvers.modal_transient`).

        Fixed outputs: ``Y = (O Φ) q + (O R_S) z_S``, z_S the loads on the loaded DOFs S
        lagged as in :meth:`run`; their envelopes are the exact discrete extremes (found
        without evaluating every output at every step), their histories full. Read-outs:
        the rows they need, ``Φ[rows] q + R[rows, S] f_S`` with the few loaded DOFs of each
        step. Accelerations of the rate rows: ``(O Φ) q̈``, exact for the modal equations
        (q̈ from each modal equation at the step); the truncated modes' quasi-static
        correction adds none (their response follows the load without inertia).
        """
        F = sp.csc_matrix(F)
        F.sum_duplicates()
        F.sort_indices()
        if F.shape[0] != self.n:
            raise InputError("force", F.shape, f"the load must have {self.n} rows, one per DOF")
        # The loaded DOFs: the rows holding an entry (without converting F to rows).
        S = np.flatnonzero(np.bincount(F.indices, minlength=self.n))
        maps = self._output_maps(recorder, S)
        return RecordedTransient(self, F, S, recorder, maps).run()

    def _output_maps(self, recorder: OutputRecorder, S: np.ndarray) -> OutputMaps | None:
        """``O_D Φ_D``, ``O_D R_DS`` and ``R_DS`` (None without correction), kept in the
        cache per output operator while the outputs, the loaded DOFs and the modes stay the
        same (every iteration of a speed; every speed with a shared cache). Several output
        sets (e.g. every output, and the eq. 9 read-outs alone) each keep their own maps and
        share one residual flexibility (:meth:`_residual_rows`)."""
        D = recorder.dofs
        correct = self.static_correction and S.size > 0
        if not (recorder.fixed_D.shape[0] or (correct and recorder.readouts)):
            return None
        key = ("output maps", id(recorder.fixed), D.tobytes(), S.tobytes(), correct,
               self.omega.tobytes())
        entry = self._cache.get(key)
        # The entry keeps recorder.fixed alive: its id in the key cannot name another operator.
        if entry is None or not self._same_modes(entry[1]):
            fixed_D = recorder.fixed_D
            A = np.asarray(fixed_D @ self.phi[D]) if fixed_D.shape[0] \
                else np.zeros((0, self.omega.size))
            R_DS = self._residual_rows(D, S) if correct else None
            B = np.asarray(fixed_D @ R_DS) if correct else None
            entry = (recorder.fixed, self.phi, OutputMaps(A, B, R_DS))
            self._cache[key] = entry
        return entry[2]

    def _same_modes(self, phi) -> bool:
        return phi is self.phi or np.array_equal(phi, self.phi)

    def _residual_rows(self, D: np.ndarray, S: np.ndarray) -> np.ndarray:
        """``R[D, S]`` (:meth:`residual_flexibility`), solved once for the loaded DOFs S: the
        rows of a DOF set within one solved before (sorted D) are taken from it."""
        key = ("residual flexibility", S.tobytes(), self.omega.tobytes())
        entry = self._cache.get(key)
        if entry is not None and self._same_modes(entry[1]):
            D_all, R = entry[0], entry[2]
            pos = np.minimum(np.searchsorted(D_all, D), max(D_all.size - 1, 0))
            if D_all.size and np.array_equal(D_all[pos], D):
                return np.ascontiguousarray(R[pos])
        R = self.residual_flexibility(D, S)
        if entry is None or D.size >= entry[0].size:
            self._cache[key] = (D.copy(), self.phi, R)
        return R

    def _run_stepwise(self, force, n_steps, q0, qd0, dofs, observer) -> TimeHistory:
        get = load_getter(force, self.n)
        n_t = steps_of(force, n_steps)
        if n_t is None or n_t < 1:
            raise InputError("n_steps", n_t, "the number of time points must be >= 1")
        m = self.omega.size
        q = np.zeros(m) if q0 is None else q0.copy()
        qd = np.zeros(m) if qd0 is None else qd0.copy()
        P, G0, G1 = self._P, self._G0, self._G1
        w2 = self.omega ** 2
        c = 2.0 * self.zeta * self.omega
        phi_w = self.phi / w2 if self.static_correction else None
        b_lag, a_lag, _ = self._lag
        ur = x_prev = None
        U, V, A = (np.empty((dofs.size, n_t)) for _ in range(3))
        f = get(0)
        p = self.phi.T @ f
        for i in range(n_t):
            if i > 0:
                f_next = get(i)
                p_next = self.phi.T @ f_next
                q, qd = (P[:, 0, 0] * q + P[:, 0, 1] * qd + G0[:, 0] * p + G1[:, 0] * p_next,
                         P[:, 1, 0] * q + P[:, 1, 1] * qd + G0[:, 1] * p + G1[:, 1] * p_next)
                f, p = f_next, p_next
            qdd = p - c * qd - w2 * q
            u = self.phi @ q
            if self.static_correction:
                x = self._k_solve(f) - phi_w @ p
                # The lag filter's recurrence: ur_i = E ur_{i-1} + b0 x_i + b1 x_{i-1}.
                ur = x if ur is None else -a_lag[1] * ur + b_lag[0] * x + b_lag[1] * x_prev
                x_prev = x
                u = u + ur
            v, a = self.phi @ qd, self.phi @ qdd
            U[:, i], V[:, i], A[:, i] = u[dofs], v[dofs], a[dofs]
            if observer is not None:
                observer(i, u, v, a)
        return TimeHistory(t=np.arange(n_t) * self.dt, u=U, v=V, a=A, dofs=dofs)

