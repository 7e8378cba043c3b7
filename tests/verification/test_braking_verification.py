"""Verification of variable speed (issue 13 item 4).

1. VBI-2D's accelerating sprung-mass case (Cantero, VBI-2D, SoftwareX 2024: the analytical
   verification case "Verification_Analytical_AccOn" of its repository,
   V01_Analytical_Verification_Examples.m: L = 25 m, E = 35 GPa, I = 1.3901 m⁴,
   m = 18 358 kg/m; m_v = 5750 kg, k_v = 1595 kN/m, c_v = 400 kN·s/m; v0 = 25 m/s,
   a = 10 m/s² from the entry; a 10 mm ramp from L/3 to L/2). Two references: VBI-2D's
   published result (the midspan displacement history it stores,
   Verification/Verification_Analytical_AccOn.mat: its analytical formulation, 100 modes,
   dt = 1 ms; peak -0.46912 mm at t = 0.414 s) and the independent modal (Galerkin)
   solution of the same problem written here,
   :func:`bridgedyn.verification.modal_vbi.sprung_vehicle_on_beam` with the acceleration
   (scipy solve_ivp, not the package's finite elements, Newmark or paths).
2. Statics of a braking 3C on the paper's bridge (a quasi-static crawl): the bearings take
   the longitudinal force m a.
"""

import warnings

import numpy as np
import pytest

from bridgedyn.coupling import (
    AnalysisOptions,
    IntegrationOptions,
    IterationOptions,
    Lane,
    LoadOptions,
    PreparedBridge,
    run_coupled,
    run_iterative,
)
from bridgedyn.coupling.braking import quasi_static_braking_load
from bridgedyn.coupling.path import DeckAxis, VehiclePath
from bridgedyn.inputs.scenario import load_scenario
from bridgedyn.road.profile import RoadProfile
from bridgedyn.vehicle import library
from bridgedyn.vehicle.reduced import SprungMass
from bridgedyn.verification.cases import _ramp, simple_beam
from bridgedyn.verification.modal_vbi import ModalBeam, sprung_vehicle_on_beam

#: VBI-2D "Validation_Analytical_AccOn" (Cantero 2024, VBI-2D repository), package units.
VBI2D = {"span": 25.0, "E": 3.5e7, "I": 1.3901, "mass_per_length": 18.358, "mass": 5.75,
         "stiffness": 1595.0, "damping": 400.0, "speed": 25.0, "acceleration": 10.0,
         "ramp": (25.0 / 3.0, 12.5, 0.01)}


#: VBI-2D's published midspan peak [m, up +] of that case: the minimum of Data.MidSpan.Disp
#: in Verification/Verification_Analytical_AccOn.mat of github.com/DanielCanteroNTNU/VBI-2D
#: (read 15 Dec 2026; -4.691166e-4 m at t = 0.414 s).
VBI2D_PUBLISHED_PEAK = -4.691166e-4


def _vbi2d_reference(acceleration: float) -> float:
    """Peak midspan displacement [m, up +] of the modal reference (6 modes: within 0.01 % of
    20 modes, -0.46832 mm)."""
    p = VBI2D
    veh = SprungMass(mass=p["mass"], stiffness=p["stiffness"], damping=p["damping"])
    road, slope = _ramp(*p["ramp"])
    ref = sprung_vehicle_on_beam(
        ModalBeam(p["span"], p["E"] * p["I"], p["mass_per_length"]), *veh.matrices(),
        veh.wheel_dof, veh.wheel_x, veh.tyre_stiffness, veh.tyre_damping, p["speed"],
        road=road, road_slope=slope, road_breaks=p["ramp"][:2], x_start=0.0, n_modes=6,
        n_out=601, rtol=1e-9, acceleration=acceleration)
    return ref.peak_value


def _package_midspan(method) -> float:
    """Lowest midspan displacement [m] of the package's run of the VBI-2D case, while the
    vehicle is on the beam (VBI-2D's window)."""
    p = VBI2D
    L = p["span"]
    veh = SprungMass(mass=p["mass"], stiffness=p["stiffness"], damping=p["damping"])
    road, _ = _ramp(*p["ramp"])
    x = np.linspace(-30.0, L + 60.0, 18001)
    profile = RoadProfile(x, np.vstack([road(x)] * 2), "VBI-2D ramp")
    bridge = simple_beam(L, p["E"] * p["I"], p["mass_per_length"], element_length=0.5,
                         E=p["E"])
    opt = AnalysisOptions(
        integration=IntegrationOptions(dt=1e-3, n_modes=10, run_out=0.0),
        loads=LoadOptions("consistent"),
        iteration=IterationOptions(tolerance_percent=1e-3, max_iterations=30,
                                   irregularity_from="centre"))
    lane = Lane(approach="rough", approach_length=0.0, acceleration=p["acceleration"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        run = method(bridge, veh, profile, speed=p["speed"], lane=lane, options=opt)
    h = run.final.histories
    k = int(np.argmin(np.abs(h.stations - L / 2.0)))
    exit_time = (np.sqrt(p["speed"] ** 2 + 2.0 * p["acceleration"] * L) - p["speed"]) \
        / p["acceleration"]
    return float(h.vertical_displacement[k, run.t <= exit_time + 1e-9].min())


@pytest.fixture(scope="module")
def vbi2d_reference() -> float:
    return _vbi2d_reference(VBI2D["acceleration"])


@pytest.mark.parametrize("method", [run_coupled, run_iterative])
def test_vbi2d_accelerating_sprung_mass_within_half_a_percent(method, vbi2d_reference):
    """VBI-2D's accelerating sprung mass (module docstring): the package's coupled run and its
    converged iterative run, driven by the package's accelerating path, give the midspan
    peak of the independent modal reference (-0.4683 mm) within 0.5 % (issue 13)."""
    ours = _package_midspan(method)
    assert ours == pytest.approx(vbi2d_reference, rel=5e-3)
    # VBI-2D's own published peak (measured: coupled -0.20 %, iterative -0.18 %).
    assert ours == pytest.approx(VBI2D_PUBLISHED_PEAK, rel=5e-3)


def test_vbi2d_case_is_sensitive_to_the_acceleration(vbi2d_reference):
    """The check can fail: at constant speed the same case peaks 1.4 % lower in magnitude
    (-0.4620 mm), more than twice the tolerance."""
    constant = _vbi2d_reference(0.0)
    assert abs(constant - vbi2d_reference) > 2.0 * 5e-3 * abs(vbi2d_reference)


def _global_reactions(bridge, u) -> np.ndarray:
    """Force of every support on the deck in global axes, (n_supports, 3, n_t) [kN]."""
    R = bridge.support_reactions(u)
    return np.stack([sup.frame.T @ R[k, :3] for k, sup in enumerate(bridge.supports)])


def _braking_path(bridge, prepared, truck, entry: float, a: float) -> VehiclePath:
    """The truck braking at ``a`` [m/s²] from 20 m/s at ``entry`` [m], 3.15 m off the axis."""
    return VehiclePath(speed=20.0, dt=0.05, deck_length=bridge.deck_length,
                       wheel_x=truck.wheel_x, wheel_y=truck.wheel_y, lane_offset=3.15,
                       entry_station=entry, approach_length=0.0, acceleration=a,
                       stop_run_out=0.0, axis=DeckAxis.of(bridge, prepared.operators))


@pytest.fixture(scope="module")
def anhanguera():
    bridge = load_scenario("anhanguera-900").bridge.build()
    return bridge, PreparedBridge(bridge)


@pytest.mark.parametrize("mode", ["node", "consistent", "wheels"])
def test_braking_3c_bearings_take_m_a_on_the_straight_spans(anhanguera, mode):
    """A 3C braking at 3 m/s² (quasi-static crawl) over the straight spans P4-E2 of the paper's
    bridge, 3.15 m off the axis: the bearings' longitudinal reactions sum to m a = 70.08 kN
    (statics, to 1e-6 relative; the issue asks 1 %), the vertical ones to the weight, in
    every load mode; the longitudinally fixed bearings at P5 take most of it (> 85 %, the
    laminated pads at P4 and E2 the rest)."""
    bridge, prepared = anhanguera
    truck = library.get("3C")
    a = -3.0
    path = _braking_path(bridge, prepared, truck, 452.0, a)
    F = quasi_static_braking_load(prepared.operators, truck, path, LoadOptions(mode))
    u = prepared.k_solve(F.toarray())
    straight = (path.wheel_stations.min(axis=0) > 452.0) & (path.cm_acceleration != 0.0)
    assert straight.sum() > 20
    Rg = _global_reactions(bridge, u[:, straight])
    tangent = bridge.deck_point(500.0).tangent
    total = Rg.sum(axis=0)
    m_a = truck.total_mass * a
    assert np.allclose(tangent @ total, m_a, rtol=1e-6, atol=0.0)
    assert np.allclose(total[2], truck.weight, rtol=1e-6)
    names = [s.name for s in bridge.supports]
    p5 = tangent @ Rg[names.index("P5")]
    assert np.all(p5 / m_a > 0.85)


def test_braking_3c_curved_girder_reactions_balance_m_a(anhanguera):
    """On curved span 2 (R = 234.5 m), node load mode: the girder's bearings (fixed at P1-P3,
    guided at E1 and P4) take −m a along the tangent at the CM and nothing across it
    (statics, 1e-6 of m a); the fixed bearings P1-P3 alone take m a within 1 % at the
    middle of the span (the guided bearings' radial reactions carry the rest)."""
    bridge, prepared = anhanguera
    truck = library.get("3C")
    a = -3.0
    path = _braking_path(bridge, prepared, truck, 150.0, a)
    F = quasi_static_braking_load(prepared.operators, truck, path, LoadOptions("node"))
    n = int(np.argmin(np.abs(path.cm_station - 162.5)))        # the middle of span 2
    u = prepared.k_solve(F[:, [n]].toarray())
    Rg = _global_reactions(bridge, u)[:, :, 0]
    tangent = bridge.deck_point(float(path.cm_station[n])).tangent
    m_a = truck.total_mass * a
    horizontal = Rg.sum(axis=0) - m_a * tangent
    assert np.abs(horizontal[:2]).max() < 1e-6 * abs(m_a)
    names = [s.name for s in bridge.supports]
    fixed = sum(Rg[names.index(s)] for s in ("P1", "P2", "P3"))
    assert tangent @ fixed == pytest.approx(m_a, rel=1e-2)


@pytest.mark.parametrize("t_end", [None, 3.0])
def test_modal_reference_refuses_a_vehicle_that_stops_before_the_end(t_end):
    """The modal reference integrates a moving vehicle only: braking at -10 m/s² from
    25 m/s stops after 31.25 m (v²/2|a|) and at t = 2.5 s, before a 25 m beam is crossed
    (the wheel starts 10 m before it) or before t_end = 3 s; either is refused, not run
    with a vehicle that reverses."""
    p = VBI2D
    veh = SprungMass(mass=p["mass"], stiffness=p["stiffness"], damping=p["damping"])
    with pytest.raises(ValueError, match="stops"):
        sprung_vehicle_on_beam(
            ModalBeam(p["span"], p["E"] * p["I"], p["mass_per_length"]), *veh.matrices(),
            veh.wheel_dof, veh.wheel_x, veh.tyre_stiffness, veh.tyre_damping, p["speed"],
            x_start=-10.0, n_modes=2, n_out=11, acceleration=-10.0, t_end=t_end)
