"""Modal superposition with static correction against closed forms and direct Newmark."""

import numpy as np
import pytest
import scipy.sparse as sp

from bridgedyn.bridge import FrameModel, assemble
from bridgedyn.errors import InputError
from bridgedyn.solvers.modal import modal
from bridgedyn.solvers.modal_superposition import ModalSuperposition
from bridgedyn.solvers.newmark import Newmark


def _random_system(n=30, seed=0):
    rng = np.random.default_rng(seed)
    A = sp.random(n, n, density=0.15, random_state=seed)
    K = (A @ A.T + 5.0 * sp.eye(n)).tocsc() * 100.0
    M = sp.diags(rng.uniform(1.0, 2.0, n)).tocsc()
    return K, M


def test_exact_recurrence_for_a_ramp_load():
    """Chopra §5.2: the recurrence is exact for a load linear in each step.

    Undamped SDOF (ω = 2π) under p = r t from rest: q = (r/ω²)(t − sin(ωt)/ω).
    A coarse step (ω dt = 0.63) still gives the closed form to round-off (1e-12).
    """
    w, r, dt = 2.0 * np.pi, 3.0, 0.1
    t = np.arange(60) * dt

    class Mode:
        omega = np.array([w])
        phi = np.array([[1.0]])

    ms = ModalSuperposition(np.array([[w * w]]), np.array([[1.0]]), Mode(), 0.0, dt,
                            static_correction=False)
    h = ms.run(r * t[None, :])
    exact = r / w ** 2 * (t - np.sin(w * t) / w)
    assert np.abs(h.u[0] - exact).max() < 1e-12 * np.abs(exact).max()
    assert np.abs(h.v[0] - r / w ** 2 * (1 - np.cos(w * t))).max() < 1e-12


def test_all_modes_match_newmark_on_random_sparse_system():
    """With every mode retained the modal solution is the exact one; Newmark's period
    error at ω_max dt ≈ 0.07 is ~ (ω dt)²/12 ≈ 4e-4: agreement within 1e-3."""
    K, M = _random_system()
    md = modal(K, M, K.shape[0])
    dt, n_t = 1e-3, 800
    t = np.arange(n_t) * dt
    F = np.zeros((K.shape[0], n_t))
    F[3] = 10.0 * np.sin(5.0 * t)
    F[7] = 3.0 * t
    h = ModalSuperposition(K, M, md, 0.02, dt, static_correction=False).run(F)
    C = M * 0.0
    ref = Newmark(M, C, K, dt).run(F)
    undamped = ModalSuperposition(K, M, md, 0.0, dt, static_correction=False).run(F)
    assert np.abs(undamped.u - ref.u).max() < 1e-3 * np.abs(ref.u).max()
    assert np.abs(h.u).max() < np.abs(undamped.u).max() * 1.01


def test_stepwise_and_vectorised_paths_agree():
    """A callable load / an observer use the step loop: the same numbers (1e-12)."""
    K, M = _random_system(seed=3)
    md = modal(K, M, 8)
    dt, n_t = 2e-3, 300
    F = np.zeros((K.shape[0], n_t))
    F[5] = np.linspace(0.0, 50.0, n_t)
    ms = ModalSuperposition(K, M, md, (0.1, 1e-3), dt)
    a = ms.run(F)
    seen = []
    b = ms.run(lambda i: F[:, i], n_t, observer=lambda i, u, v, acc: seen.append(i))
    assert np.abs(a.u - b.u).max() < 1e-12 * np.abs(a.u).max()
    assert np.abs(a.a - b.a).max() < 1e-10 * np.abs(a.a).max()
    assert seen == list(range(n_t))


def _simply_supported_beam(n_el=20, L=20.0):
    x = np.linspace(0.0, L, n_el + 1)
    nodes = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    elements = np.column_stack([np.arange(n_el), np.arange(1, n_el + 1)])
    restraints = np.zeros((n_el + 1, 6), dtype=bool)
    restraints[0, :4] = True            # pin + torsion
    restraints[-1, 1:4] = True          # roller
    model = FrameModel.create(nodes, elements, E=3.0e7, G=1.25e7, area=5.0,
                              inertia_vertical=2.0, inertia_lateral=20.0, torsion_constant=4.0,
                              mass_per_length=12.5, rotational_mass_per_length=10.0,
                              restraints=restraints)
    return assemble(model), x


def _moving_force(asm, x, speed, dt, P=100.0):
    """Nodal (lever-rule) loads of a force P crossing the beam, (n_free, n_t)."""
    L = x[-1]
    n_t = int(L / speed / dt) + 1
    F = np.zeros((asm.n_free, n_t))
    for i in range(n_t):
        s = min(speed * i * dt, L)
        e = min(int(s / (x[1] - x[0])), x.size - 2)
        xi = (s - x[e]) / (x[1] - x[0])
        for node, w in ((e, 1 - xi), (e + 1, xi)):
            d = asm.dof(node, "uz")
            if d >= 0:
                F[d, i] -= P * w
    return F


def test_static_correction_matters_on_a_beam():
    """Moving force on a 20-element simply supported beam, 2 % modal damping.

    Three modes (two vertical) with the residual-flexibility correction are within
    0.5 % of direct Newmark on the full model (midspan deflection and the midspan
    bending moment from the element end forces); without it the moment error is
    several times larger. Newmark's own error at 400 steps per fundamental period
    is ~2e-5, well below the 0.5 % tolerance of the issue.
    """
    asm, x = _simply_supported_beam()
    md = modal(asm.K, asm.M, 6)
    vertical = [j for j in range(6) if abs(md.phi[asm.dof(10, "uz"), j]) > 1e-6 or
                abs(md.phi[asm.dof(5, "uz"), j]) > 1e-6][:2]
    f1 = md.frequencies_hz[vertical[0]]
    dt = 1.0 / (400 * f1)
    F = _moving_force(asm, x, speed=0.6 * 2 * f1 * x[-1], dt=dt)
    zeta = 0.02
    w = md.omega
    a0, a1 = 2 * zeta * w[vertical[0]] * w[vertical[1]] / (w[vertical[0]] + w[vertical[1]]), \
        2 * zeta / (w[vertical[0]] + w[vertical[1]])
    ref = Newmark(asm.M, a0 * asm.M + a1 * asm.K, asm.K, dt).run(F)
    op = asm.element_force_operator(9)          # element ending at midspan
    m_ref = (op @ ref.u)[10]                    # end-j moment about local y
    d = asm.dof(10, "uz")

    class Few:
        omega = md.omega[:3]
        phi = md.phi[:, :3]

    errors = {}
    for corr in (True, False):
        h = ModalSuperposition(asm.K, asm.M, Few(), (a0, a1), dt, static_correction=corr).run(F)
        m = (op @ h.u)[10]
        errors[corr] = (abs(np.abs(h.u[d]).max() / np.abs(ref.u[d]).max() - 1),
                        abs(np.abs(m).max() / np.abs(m_ref).max() - 1))
    assert max(errors[True]) < 0.005
    assert errors[False][1] > 3 * errors[True][1]


def test_bad_input():
    """dt <= 0 and mismatched modes are InputErrors naming the field."""
    K, M = _random_system()
    md = modal(K, M, 3)
    with pytest.raises(InputError, match="dt"):
        ModalSuperposition(K, M, md, 0.02, 0.0)
    with pytest.raises(InputError, match="damping"):
        ModalSuperposition(K, M, md, -0.1, 1e-3)

    class Bad:
        omega = md.omega
        phi = md.phi[:5]

    with pytest.raises(InputError, match="modes"):
        ModalSuperposition(K, M, Bad(), 0.02, 1e-3)


def test_residual_lag_of_rayleigh_damping_on_a_node_to_node_load():
    """A force jumping from node to node (the paper's `node` loading) on a Rayleigh-damped beam.

    The truncated modes are not static under C = a0 M + a1 K: a1 K u' + K u = f makes
    the residual response lag the load with time constant a1 (module notes). The
    reference is direct Newmark on the full model at 400 steps per fundamental period
    (its own error ~2e-5). With six modes, measured: the midspan-moment history error
    is 1.7 % of the peak with the lag against 6.5 % without, and the peak moment is
    within 4e-5 either way; the asserted bounds (a factor 2; 0.5 % on the peak) leave
    margin for the platform's round-off.
    """
    asm, x = _simply_supported_beam()
    md = modal(asm.K, asm.M, 6)
    f1 = md.frequencies_hz[0]
    dt = 1.0 / (400 * f1)
    lever = _moving_force(asm, x, speed=0.1 * 2 * f1 * x[-1], dt=dt)
    # Put each step's load on its nearest node only: the load jumps as in `node` mode.
    F = np.zeros_like(lever)
    F[np.argmax(np.abs(lever), axis=0), np.arange(F.shape[1])] = lever.sum(axis=0)
    zeta = 0.05
    w1, w2 = md.omega[0], md.omega[1]
    a0, a1 = 2 * zeta * w1 * w2 / (w1 + w2), 2 * zeta / (w1 + w2)
    ref = Newmark(asm.M, a0 * asm.M + a1 * asm.K, asm.K, dt).run(F)
    op = asm.element_force_operator(9)
    m_ref = (op @ ref.u)[10]
    err, peak = {}, {}
    for lag in (None, 0.0):
        h = ModalSuperposition(asm.K, asm.M, md, (a0, a1), dt, static_lag=lag).run(F)
        m = (op @ h.u)[10]
        err[lag] = np.abs(m - m_ref).max() / np.abs(m_ref).max()
        peak[lag] = abs(np.abs(m).max() / np.abs(m_ref).max() - 1)
    assert err[0.0] > 2 * err[None]
    assert peak[None] < 0.005


def test_newmark_recurrence_with_every_mode_equals_direct_newmark():
    """Reference: Newmark's rule is linear, so with classical (Rayleigh) damping and every
    mode kept the modal recurrence of ``newmark_transition`` is the direct Newmark solution
    in the modal basis (:class:`Newmark`): equal to round-off (1e-10 of the peak)."""
    from scipy.linalg import eigh

    from bridgedyn.solvers.newmark import Newmark

    rng = np.random.default_rng(7)
    n = 12
    A = rng.normal(size=(n, n))
    K = A @ A.T + n * np.eye(n)
    B = rng.normal(size=(n, n))
    M = B @ B.T / n + np.eye(n)
    a0, a1 = 0.3, 0.002
    C = a0 * M + a1 * K
    w2, phi = eigh(K, M)

    class Modes:
        omega = np.sqrt(w2)

    Modes.phi = phi
    dt, n_t = 0.01, 400
    t = np.arange(n_t) * dt
    F = np.outer(rng.normal(size=n), np.sin(7.0 * t) * (t > 0.05))
    direct = Newmark(M, C, K, dt).run(F)
    modal = ModalSuperposition(K, M, Modes, (a0, a1), dt, static_correction=False,
                               recurrence="newmark").run(F)
    scale = np.abs(direct.u).max()
    assert np.abs(modal.u - direct.u).max() < 1e-10 * scale
    assert np.abs(modal.a - direct.a).max() < 1e-10 * np.abs(direct.a).max()


@pytest.mark.parametrize("n_rows, n_cols", [(12, 5), (5, 12)])
def test_residual_flexibility_is_the_inverse_less_the_retained_modes(n_rows, n_cols):
    """R[rows, cols] = K⁻¹[rows, cols] − Φ_rows Ω⁻² Φ_colsᵀ (its definition, with K⁻¹ from a
    dense inverse: 1e-12 of K⁻¹'s largest entry), solved on either side (fewer columns or
    fewer rows) and computed in place, C-ordered either way."""
    K, M = _random_system()
    n = K.shape[0]
    md = modal(K, M, 8)
    ms = ModalSuperposition(K, M, md, 0.02, 1e-3)
    rng = np.random.default_rng(5)
    rows, cols = rng.choice(n, n_rows, replace=False), rng.choice(n, n_cols, replace=False)
    Kinv = np.linalg.inv(K.toarray())
    ref = Kinv[np.ix_(rows, cols)] - (md.phi[rows] / md.omega ** 2) @ md.phi[cols].T
    R = ms.residual_flexibility(rows, cols)
    assert R.flags.c_contiguous
    assert np.abs(R - ref).max() < 1e-12 * np.abs(Kinv).max()
