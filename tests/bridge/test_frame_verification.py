"""Closed-form verification of the 3D frame model (beams, shafts, continuous and curved beams).

Derivations of the references: docs/verification-frame.md.
"""

import numpy as np
import pytest

from bridgedyn.bridge import (
    FrameModel,
    assemble,
    bridge_modes,
    gravity_end_loads,
    gravity_load,
    static,
)
from bridgedyn.bridge.analysis import support_reactions
from bridgedyn.units import G as GRAV

E, G = 3.0e7, 1.2e7  # kPa
A, IV, IL, J = 1.0, 0.1, 0.3, 0.2  # m², m⁴
M, IM = 2.5, 0.4  # t/m, t·m
SECTION = dict(E=E, G=G, area=A, inertia_vertical=IV, inertia_lateral=IL, torsion_constant=J,
               mass_per_length=M, rotational_mass_per_length=IM)


def beam(length, n, fixed_start, fixed_end=(), **kw):
    """Straight beam along X with restrained DOF lists at its two ends."""
    x = np.linspace(0.0, length, n + 1)
    rest = np.zeros((n + 1, 6), bool)
    rest[0, list(fixed_start)] = True
    rest[-1, list(fixed_end)] = True
    model = FrameModel.create(np.c_[x, 0 * x, 0 * x], np.c_[np.arange(n), np.arange(1, n + 1)],
                              restraints=rest, **{**SECTION, **kw})
    return assemble(model)


def frequencies_of(modes, kind):
    """Circular frequencies of the modes whose type is ``kind``, ascending."""
    return np.sort(modes.omega[[t == kind for t in modes.types]])


@pytest.mark.parametrize(("kind", "inertia"), [("vertical bending", IV),
                                               ("lateral bending", IL)])
def test_simply_supported_beam_frequencies(kind, inertia):
    """ω_n = (nπ/L)² sqrt(EI/m) (Clough & Penzien, Dynamics of Structures, chapter 18).

    The Hermite element with consistent mass converges as h⁴: the relative error of ω_n is
    ≈ (k h)⁴ / 1440 with k = nπ/L, 3.4e-5 for n = 3 on 20 elements, so the tolerance is 1e-4;
    halving h must divide the error of mode 3 by about 16 (h⁴, between 12 and 20).
    """
    L = 10.0
    exact = (np.arange(1, 4) * np.pi / L) ** 2 * np.sqrt(E * inertia / M)
    errors = []
    for n in (20, 40):
        a = beam(L, n, [0, 1, 2, 3], [1, 2])
        w = frequencies_of(bridge_modes(a, 14), kind)[:3]
        errors.append(w / exact - 1)
    np.testing.assert_allclose(errors[0], 0.0, atol=1e-4)
    assert 12 < errors[0][2] / errors[1][2] < 20


def test_simply_supported_beam_lumped_mass():
    """Same closed form with the HRZ lumped mass: it underestimates the frequencies and converges
    as h² (mode 3 on 20 elements: −0.29 %), so the tolerance is 0.5 % and the
    error must shrink about four times when h is halved (3.5 to 4.5)."""
    L = 10.0
    exact = (np.arange(1, 4) * np.pi / L) ** 2 * np.sqrt(E * IV / M)
    errors = []
    for n in (20, 40):
        a = beam(L, n, [0, 1, 2, 3], [1, 2], lumped_mass=True)
        errors.append(frequencies_of(bridge_modes(a, 14), "vertical bending")[:3] / exact - 1)
    assert np.all(errors[0] < 0)
    np.testing.assert_allclose(errors[0], 0.0, atol=5e-3)
    assert np.all((errors[0] / errors[1] > 3.5) & (errors[0] / errors[1] < 4.5))


def test_cantilever_frequencies():
    """β_n L = 1.875104, 4.694091, 7.854757, ω_n = (β_n L)² sqrt(EI / (m L⁴)) (Clough & Penzien
    chapter 18). With 20 elements the h⁴ error of mode 3 is ≈ 2e-5: tolerance 1e-4."""
    L = 10.0
    beta_l = np.array([1.875104068711961, 4.694091132974175, 7.854757438237613])
    a = beam(L, 20, range(6))
    modes = bridge_modes(a, 14)
    for kind, inertia in (("vertical bending", IV), ("lateral bending", IL)):
        exact = beta_l**2 * np.sqrt(E * inertia / (M * L**4))
        np.testing.assert_allclose(frequencies_of(modes, kind)[:3], exact, rtol=1e-4)


def test_fixed_free_shaft_torsional_frequency():
    """ω_1 = (π / 2L) sqrt(GJ / I_m) (Meirovitch, Fundamentals of Vibrations, torsion of shafts;
    I_m = polar mass per length).

    Linear torsion elements with consistent mass overestimate ω by (k h)² / 24 (k = π/2L): the
    test compares the error with that estimate to 2 % of itself, and the frequency with the closed
    form to 3e-4 (the estimate is 2.57e-4 on 20 elements).
    """
    L = 10.0
    exact = np.pi / (2 * L) * np.sqrt(G * J / IM)
    a = beam(L, 20, range(6))
    w = frequencies_of(bridge_modes(a, 14), "torsion")[0]
    estimate = (np.pi / (2 * L) * L / 20) ** 2 / 24
    assert w / exact - 1 == pytest.approx(estimate, rel=0.02)
    assert w == pytest.approx(exact, rel=3e-4)


def test_three_span_continuous_beam_clapeyron():
    """Three equal spans L under uniform load q: the three-moment equation (Clapeyron; Timoshenko &
    Young, Theory of Structures, continuous beams) gives support moments −qL²/10 and reactions
    0.4, 1.1, 1.1, 0.4 qL; the deflection of a span is that of a simply supported span under q plus
    its end moments (docs/verification-frame.md). With consistent loads the Euler-Bernoulli element
    is exact at the nodes, so the tolerance is round-off (1e-6 relative)."""
    L, n_span = 20.0, 8
    x = np.linspace(0.0, 3 * L, 3 * n_span + 1)
    rest = np.zeros((x.size, 6), bool)
    rest[:, [1, 3]] = True  # planar problem: no lateral motion, no twist
    rest[0, 0] = True
    rest[::n_span, 2] = True
    model = FrameModel.create(np.c_[x, 0 * x, 0 * x], np.c_[np.arange(x.size - 1),
                                                            np.arange(1, x.size)],
                              restraints=rest, **SECTION)
    a = assemble(model)
    u = static(a, gravity_load(a))
    q = M * GRAV
    react = support_reactions(a, u, gravity_load(a, full=True))[::n_span, 2]
    np.testing.assert_allclose(react, q * L * np.array([0.4, 1.1, 1.1, 0.4]), rtol=1e-6)
    EI = E * IV
    ends = [(0.0, -0.1), (-0.1, -0.1), (-0.1, 0.0)]  # support moments / (q L²), sagging +
    w_exact = []
    for span, (ma, mb) in enumerate(ends):
        s = x[span * n_span:(span + 1) * n_span + 1] - span * L
        down = q * s * (L**3 - 2 * L * s**2 + s**3) / (24 * EI)
        moments = ma * s * (L - s) * (2 * L - s) + mb * s * (L - s) * (L + s)
        down += q * L**2 * moments / (6 * EI * L)
        w_exact.append(-down if span == 0 else -down[1:])
    w_exact = np.concatenate(w_exact)
    w = a.full(u)[:, 2]
    np.testing.assert_allclose(w, w_exact, rtol=0, atol=1e-6 * np.abs(w_exact).max())


def test_simply_supported_midspan_moment_from_end_forces():
    """Uniform load q on a simply supported span: midspan sagging moment qL²/8, end shear qL/2
    (statics). End forces K u minus the element's consistent loads are exact for the EB element,
    tolerance 1e-9. Sign: local z up, so the sagging moment is −f[10] at node j and +f[4] at
    node i (the internal moment about local y is hogging-positive)."""
    L, n = 12.0, 10
    a = beam(L, n, [0, 1, 2, 3], [1, 2])
    u = static(a, gravity_load(a))
    f = a.end_forces(u) - gravity_end_loads(a)
    q = M * GRAV
    assert -f[n // 2 - 1, 10] == pytest.approx(q * L**2 / 8, rel=1e-9)
    assert f[n // 2, 4] == pytest.approx(q * L**2 / 8, rel=1e-9)
    assert f[0, 2] == pytest.approx(q * L / 2, rel=1e-9)  # upward end force at the left support


def arc_model(R, angle, n):
    th = np.linspace(0.0, angle, n + 1)
    nodes = np.c_[R * np.cos(th), R * np.sin(th), 0 * th]
    return nodes, np.c_[np.arange(n), np.arange(1, n + 1)]


def test_curved_cantilever_castigliano():
    """Quarter-circle cantilever, radius R, out-of-plane tip load P: δ = P R³ [π/(4EI) +
    (3π/4 − 2)/(GJ)] (Castigliano's theorem with bending and St Venant torsion; derived in
    docs/verification-frame.md). Straight chords converge as h²: the error is 0.16 % with 16
    chords, tolerance 0.5 %; doubling the chords must divide it by about 4 (3.5 to 4.5)."""
    R, P = 20.0, 10.0
    exact = P * R**3 * (np.pi / (4 * E * IV) + (3 * np.pi / 4 - 2) / (G * J))
    errors = []
    for n in (16, 32):
        nodes, els = arc_model(R, np.pi / 2, n)
        rest = np.zeros((n + 1, 6), bool)
        rest[0] = True
        a = assemble(FrameModel.create(nodes, els, restraints=rest, **SECTION))
        f = np.zeros(6 * (n + 1))
        f[6 * n + 2] = -P
        u = static(a, a.T.T @ f)
        errors.append(-a.full(u)[n, 2] / exact - 1)
    assert abs(errors[0]) < 5e-3
    assert 3.5 < errors[0] / errors[1] < 4.5


def fork_arc_frequencies(R, angle, n, rotational_mass):
    """Out-of-plane circular frequencies of a fork-supported circular arc (chord model).

    Both ends: translations fixed; twist about the arc tangent fixed through a rigid connector
    DOF (frame = tangent, radial, vertical) to a fixed ground node; bending rotations free.
    """
    nodes, els = arc_model(R, angle, n)
    nodes = np.vstack([nodes, nodes[0], nodes[n]])
    rest = np.zeros((n + 3, 6), bool)
    rest[[0, n], :3] = True
    rest[n + 1:] = True
    frames = []
    for th in (0.0, angle):
        t = np.array([-np.sin(th), np.cos(th), 0.0])
        frames.append([t, np.cross([0.0, 0.0, 1.0], t), [0.0, 0.0, 1.0]])
    model = FrameModel.create(nodes, els, restraints=rest, connectors=[[n + 1, 0], [n + 2, n]],
                              connector_stiffness=[[0, 0, 0, np.inf, 0, 0]] * 2,
                              connector_frames=frames,
                              **{**SECTION, "rotational_mass_per_length": rotational_mass})
    modes = bridge_modes(assemble(model), 12)
    # Out of plane = vertical translation plus rotations about the horizontal axes.
    out_of_plane = modes.energy_shares[:, 0] + modes.energy_shares[:, 2] > 0.99
    return modes.omega[out_of_plane][:3]


@pytest.mark.parametrize("angle", [np.pi / 2, np.pi / 3])
def test_curved_fork_beam_out_of_plane_frequencies_neglecting_rotary_inertia(angle):
    """Horizontally curved beam, fork supports (torsion restrained, warping free), no torsional
    rotary inertia: ω_n² = EI λ² (λ² − 1)² / (m R⁴ (λ² + EI/GJ)), λ = nπ/Φ (Culver 1967, J. Struct.
    Div. ASCE 93(ST2), without warping; derivation in docs/verification-frame.md).

    I_m = 1e-5 t·m (1e-8 of m R²) stands for zero and keeps the mass definite. Chords converge as
    h², 0.03 % with 32 chords for Φ = π/2: tolerance 0.1 % (the issue's target is 0.5 %).
    """
    R, n = 20.0, 32
    lam = np.arange(1, 4) * np.pi / angle
    EI, GJ = E * IV, G * J
    exact = np.sqrt(EI * lam**2 * (lam**2 - 1) ** 2 / (M * R**4 * (lam**2 + EI / GJ)))
    np.testing.assert_allclose(fork_arc_frequencies(R, angle, n, 1e-5), exact, rtol=1e-3)


def test_curved_fork_beam_out_of_plane_frequencies_with_rotary_inertia():
    """Same arc with the torsional rotary inertia I_m: w = R a sin(λθ), φ = B sin(λθ) is exact
    for fork supports, so ω² is the lower eigenvalue of the 2x2 problem
    (1/R²) [[EI λ⁴ + GJ λ², (EI + GJ) λ²], [(EI + GJ) λ², EI + GJ λ²]] = ω² diag(m R², I_m)
    (docs/verification-frame.md). Chord error as above: tolerance 0.1 %."""
    R, n, angle = 20.0, 32, np.pi / 2
    EI, GJ = E * IV, G * J
    exact = []
    for lam in np.arange(1, 4) * np.pi / angle:
        K = np.array([[EI * lam**4 + GJ * lam**2, (EI + GJ) * lam**2],
                      [(EI + GJ) * lam**2, EI + GJ * lam**2]]) / R**2
        exact.append(np.sqrt(np.linalg.eigvalsh(K / np.sqrt(np.outer([M * R**2, IM],
                                                                     [M * R**2, IM])))[0]))
    np.testing.assert_allclose(fork_arc_frequencies(R, angle, n, IM), exact, rtol=1e-3)


def test_timoshenko_cantilever_tip_deflection():
    """Short cantilever (L = 2 m, depth-like I): δ = P L³/(3EI) + P L/(κ G A) (Timoshenko &
    Gere, Mechanics of Materials, shear deflections of beams). The shear-flexible element with Φ =
    12EI/(κGA L²) (Przemieniecki, chapter 5) is exact for a tip load: tolerance 1e-9 on a
    4-element mesh; the Euler-Bernoulli model misses the shear term."""
    L, P, kga = 2.0, 100.0, 0.8
    a = beam(L, 4, range(6), shear_area_vertical=kga, shear_area_lateral=kga)
    f = np.zeros(a.n_free)
    f[a.dof(4, "uz")] = -P
    u = static(a, f)
    exact = P * L**3 / (3 * E * IV) + P * L / (kga * G)
    assert -a.full(u)[4, 2] == pytest.approx(exact, rel=1e-9)
    eb = beam(L, 4, range(6))
    u_eb = static(eb, f)
    assert -eb.full(u_eb)[4, 2] == pytest.approx(P * L**3 / (3 * E * IV), rel=1e-9)
