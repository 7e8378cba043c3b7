"""The figures of a run, as a bridge engineer draws them (PNG via matplotlib's Agg canvas).

- ``deck_plan``: the deck axis in plan with supports, joints and the vehicle path;
- ``bridge_modes``: the first six bridge modes along the deck, torsional rotation included;
- ``roughness``: the road profile under the left and right wheel tracks, IRI and ISO 8608
  class in the title;
- ``contact_forces_<v>kmh``: tyre forces per wheel, 1st (rigid-deck) iteration;
- ``applied_forces_<v>kmh``: F_z, F_y, M_x, M_y applied to the deck, 1st vs last
  iteration (the paper's Figs. 10-12);
- ``spectrum_<v>kmh``: |FFT| of F_z for every iteration (Figs. 13-15);
- ``displacement_<v>kmh`` and ``moment_<v>kmh``: vertical displacement and
  bending moment histories at the recorded stations (midspans by default),
  1st vs last iteration (Figs. 16-17).

``acceleration_spectrum`` draws the amplitude spectra of acceleration histories (the
axles of a vehicle) with the bridge frequencies marked, from plain arrays.

Figures are built on :class:`matplotlib.figure.Figure` directly (no pyplot
state), and matplotlib is imported only when a figure is drawn.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

_TRACKS = ("left track", "right track")


def _figure(nrows: int = 1, ncols: int = 1, *, size=(9.0, 5.0), sharex: bool = True):
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    axes = fig.subplots(nrows, ncols, sharex=sharex, squeeze=False)
    return fig, axes


def speed_tag(speed_kmh: float) -> str:
    """The speed in file and group names: ``60kmh``, ``62p5kmh``."""
    return f"{speed_kmh:g}kmh".replace(".", "p")


def support_labels(n_spans: int) -> list[str]:
    """Names of the supports from abutment E1 through piers P1... to abutment E2."""
    return ["E1", *(f"P{k}" for k in range(1, n_spans)), "E2"]


def deck_plan(bridge, lane_offset: float = 0.0, direction: str = "forward"):
    """Plan view of the deck axis, its supports and joints, and the vehicle path [m]."""
    fig, ax = _figure(size=(8.0, 7.0))
    ax = ax[0, 0]
    s = np.linspace(0.0, bridge.deck_length, 600)
    pts = [bridge.deck_point(x) for x in s]
    xy = np.array([p.position[:2] for p in pts])
    lat = np.array([p.lateral[:2] for p in pts])
    ax.plot(xy[:, 0], xy[:, 1], "k-", lw=2.0, label="deck axis")
    path = xy + lane_offset * lat
    ax.plot(path[:, 0], path[:, 1], "C3--", lw=1.2,
            label=f"vehicle path (offset {lane_offset:g} m)")
    k, step = len(path) // 2, (10 if direction == "forward" else -10)
    ax.annotate("", xy=path[k + step], xytext=path[k - step],
                arrowprops={"arrowstyle": "->", "color": "C3", "lw": 1.5})
    ax.plot([], [], color="C3", marker=">", ls="none", label=f"direction of travel ({direction})")
    supports = getattr(bridge, "supports", ())
    if supports:
        names, bounds = [sp.name for sp in supports], [sp.station for sp in supports]
    else:
        bounds = [bridge.spans[0][0], *(b for _, b in bridge.spans)]
        names = support_labels(len(bridge.spans))
    for name, sb in zip(names, bounds, strict=True):
        p = bridge.deck_point(min(max(sb, 0.0), bridge.deck_length)).position
        ax.plot(p[0], p[1], "^", color="C0", ms=9, ls="none", label="support (E abutment, P pier)")
        ax.annotate(name, p[:2], textcoords="offset points", xytext=(6, 6), color="C0")
    for sj in getattr(bridge, "joints", ()):
        p = bridge.deck_point(sj).position
        ax.plot(p[0], p[1], "s", mfc="none", mec="C2", ms=12, ls="none", label="expansion joint")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    n = len(bridge.spans)
    ax.set_title(f"Deck plan: {n} span{'s' if n > 1 else ''}, "
                 f"deck length {bridge.deck_length:.1f} m")
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles, strict=True))
    ax.legend(unique.values(), unique.keys(), loc="best")
    ax.grid(True, alpha=0.3)
    return fig


def roughness(profile, deck_length: float | None = None, label: str | None = None):
    """Road elevation [mm] under each wheel track along the road [m].

    ``label`` (e.g. :meth:`bridgedyn.results.road.RoadRoughness.label`: IRI and ISO 8608
    class) goes into the title.
    """
    fig, ax = _figure(size=(10.0, 4.0))
    ax = ax[0, 0]
    z = profile.elevation
    if z.shape[0] == 2 and np.array_equal(z[0], z[1]):
        ax.plot(profile.x, 1e3 * z[0], lw=0.7, label="left and right tracks (identical)")
    else:
        for k in range(z.shape[0]):
            label = _TRACKS[k] if k < 2 else f"track {k}"
            ax.plot(profile.x, 1e3 * z[k], lw=0.7, label=label)
    if deck_length is not None:
        for sb in (0.0, deck_length):
            ax.axvline(sb, color="k", ls=":", lw=1.0)
        ax.axvspan(0.0, deck_length, color="0.9", zorder=-1, label="deck")
    ax.set_xlabel("station [m]")
    ax.set_ylabel("road elevation [mm]")
    ax.set_title("Road roughness profile" + (f": {label}" if label else ""))
    ax.legend(loc="upper right")
    ax.grid(True, alpha=0.3)
    return fig


def contact_forces(run, n_left: int | None = None):
    """Tyre contact forces [kN] per wheel in the 1st (rigid-deck) iteration."""
    forces = run.iterations[0].contact_forces
    n_w = forces.shape[0]
    n_left = n_w // 2 if n_left is None else n_left
    n_rows = max(n_left, n_w - n_left, 1)
    fig, axes = _figure(n_rows, 2, size=(10.0, 1.8 + 1.6 * n_rows))
    for i in range(n_w):
        side, row = (0, i) if i < n_left else (1, i - n_left)
        ax = axes[row, side]
        ax.plot(run.t, forces[i], lw=0.7, color="C0" if side == 0 else "C1")
        ax.set_ylabel(f"wheel {i + 1} [kN]")
        ax.grid(True, alpha=0.3)
    axes[0, 0].set_title("left wheels (front to back)")
    axes[0, 1].set_title("right wheels (front to back)")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"Contact forces, 1st iteration (rigid deck), v = {run.speed_kmh:g} km/h")
    return fig


#: Deck-frame components drawn in the iteration comparison: (row in deck_forces, label, unit).
_APPLIED = ((2, "F_z", "kN"), (1, "F_y", "kN"), (3, "M_x", "kN·m"), (4, "M_y", "kN·m"))


def applied_forces(run):
    """F_z, F_y, M_x, M_y applied to the deck, 1st vs last iteration (paper's Figs. 10-12);
    F_x too when the vehicle accelerates or brakes (``analysis.acceleration_m_s2``)."""
    first, last = run.iterations[0], run.iterations[-1]
    panels = _APPLIED
    if np.any(first.deck_forces[0] != 0.0):
        panels = ((0, "F_x", "kN"), *_APPLIED)
    fig, axes = _figure(len(panels), 1, size=(10.0, 9.0 * len(panels) / len(_APPLIED)))
    for ax, (row, name, unit) in zip(axes[:, 0], panels, strict=True):
        ax.plot(run.t, first.deck_forces[row], lw=0.8, label="1st iteration (rigid deck)")
        if len(run.iterations) > 1:
            ax.plot(run.t, last.deck_forces[row], lw=0.8, ls="--",
                    label=f"{last.index}{_ordinal(last.index)} iteration")
        ax.set_ylabel(f"{name} [{unit}]")
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(loc="best")
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"Forces applied to the bridge, v = {run.speed_kmh:g} km/h")
    return fig


def _ordinal(n: int) -> str:
    return {1: "st", 2: "nd", 3: "rd"}.get(n if n < 20 else n % 10, "th")


def spectrum(run, f_max: float = 15.0):
    """|FFT| of F_z [kN] for every iteration (paper's Figs. 13-15)."""
    fig, ax = _figure(size=(9.0, 4.5))
    ax = ax[0, 0]
    for it in run.iterations:
        f, a = it.spectrum_frequency_hz, it.spectrum_amplitude
        keep = f <= f_max
        label = f"{it.index}{_ordinal(it.index)} iteration"
        if a.size:
            k = int(np.argmax(a))
            label += f" (peak {a[k]:.3g} kN at {f[k]:.2f} Hz)"
        ax.plot(f[keep], a[keep], lw=0.9, label=label)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("|FFT(F_z)| [kN]")
    ax.set_title(f"Fourier analysis of the bounce force F_z, v = {run.speed_kmh:g} km/h")
    ax.legend(loc="upper right")
    ax.grid(True, alpha=0.3)
    return fig


def _span_names(bridge, stations) -> list[str]:
    out = []
    for s in stations:
        if bridge is not None:
            out.append(f"span {bridge.span_of(float(s)) + 1}, s = {s:.1f} m")
        else:
            out.append(f"s = {s:.1f} m")
    return out


def station_histories(run, quantity: str, bridge=None):
    """Vertical displacement [cm] or bending moment [kN·m] at each recorded station against
    the position of the vehicle's CM: 1st and last iteration, and the static crawl of the
    same vehicle beside them (what the DAF divides by). An iteration whose outputs were not
    recorded (``analysis.recorded_iterations``) has no curve; the legend says so."""
    first, last = run.iterations[0], run.iterations[-1]
    stations = last.histories.stations
    if quantity == "displacement":
        get, scale, ylabel = (lambda h: h.vertical_displacement), 100.0, "u_z [cm]"
        title = "Vertical displacement"
    else:
        get, scale, ylabel = (lambda h: h.moment_vertical), 1.0, "M [kN·m]"
        title = "Vertical bending moment (sagging +)"
    crawl = getattr(run, "crawl_histories", None)
    crawl_x = getattr(run, "crawl_cm_station", None)
    n = max(len(stations), 1)
    fig, axes = _figure(n, 1, size=(10.0, 1.5 + 1.8 * n))
    for k, (ax, name) in enumerate(zip(axes[:, 0], _span_names(bridge, stations), strict=True)):
        if first.histories is not None:
            ax.plot(run.cm_station, scale * get(first.histories)[k], lw=0.8,
                    label="1st iteration")
        else:
            ax.plot([], [], lw=0.8, label="1st iteration: not recorded")
        if len(run.iterations) > 1:
            ax.plot(run.cm_station, scale * get(last.histories)[k], lw=0.8, ls="--",
                    label=f"{last.index}{_ordinal(last.index)} iteration")
        if crawl is not None and crawl_x is not None:
            ax.plot(crawl_x, scale * get(crawl)[k], lw=1.0, color="0.2", ls=":",
                    label="static crawl")
        ax.axvline(stations[k], color="0.6", lw=0.6)
        ax.set_ylabel(ylabel)
        ax.set_title(name, fontsize=9, loc="left")
        ax.grid(True, alpha=0.3)
    if crawl_x is not None and np.size(crawl_x):
        # From the vehicle's entry on (the run-up on the approach carries no load).
        span = float(np.max(run.cm_station) - np.min(crawl_x))
        axes[0, 0].set_xlim(float(np.min(crawl_x)) - 0.05 * span, float(np.max(run.cm_station)))
    axes[0, 0].legend(loc="best", fontsize=8)
    axes[-1, 0].set_xlabel("station of the vehicle's centre of mass [m] (grey line: the section)")
    fig.suptitle(f"{title}, v = {run.speed_kmh:g} km/h")
    return fig


@dataclass(frozen=True)
class DeckModeShape:
    """A bridge mode along the deck, in the deck frame (rows: deck nodes by station).

    Attributes
    ----------
    stations : ndarray (n,)
        Deck stations [m]; a NaN row separates the two sides of an expansion joint.
    longitudinal, lateral, vertical : ndarray (n,)
        Translations along e_x, e_y, e_z of the mass-normalised shape [m/sqrt(t)].
    torsion : ndarray (n,)
        Rotation about the deck axis e_x [rad/sqrt(t)].
    """

    stations: np.ndarray
    longitudinal: np.ndarray
    lateral: np.ndarray
    vertical: np.ndarray
    torsion: np.ndarray


def deck_mode_shape(bridge, modes, k: int) -> DeckModeShape:
    """Mode ``k`` (0-based) of ``modes`` (:class:`BridgeModes`) along the deck of ``bridge``."""
    u = bridge.assembly.full(modes.phi[:, k])
    dn = bridge.deck_nodes
    frames = bridge.node_frames[dn]
    # Rows of a node frame are e_x, e_y, e_z: R u gives the deck-frame components.
    trans = np.einsum("nij,nj->ni", frames, u[dn, :3])
    rot = np.einsum("nij,nj->ni", frames, u[dn, 3:6])
    cut = np.flatnonzero(np.diff(bridge.deck_stations) == 0.0) + 1  # joint: break the line
    st, trans, rot = (np.insert(np.asarray(a, float), cut, np.nan, axis=0)
                      for a in (bridge.deck_stations, trans, rot))
    return DeckModeShape(st, trans[:, 0], trans[:, 1], trans[:, 2], rot[:, 0])


def mode_shapes(bridge, modes, n: int = 6):
    """The first ``n`` bridge modes along the deck: translations [m] and, on the right axis in
    red, the torsional rotation [rad] (deck-frame components of the mass-normalised shapes,
    i.e. per sqrt(t) of modal mass)."""
    n = min(n, len(modes.frequencies_hz))
    fig, axes = _figure(n, 1, size=(10.0, 1.2 + 1.9 * n))
    supports = [sp.station for sp in getattr(bridge, "supports", ())]
    for k, ax in enumerate(axes[:, 0]):
        shape = deck_mode_shape(bridge, modes, k)
        ax.axhline(0.0, color="0.75", lw=0.8)
        for s in supports:
            ax.axvline(s, color="0.85", lw=0.8)
        ax.plot(shape.stations, shape.vertical, "-", color="C0", label="vertical u_z")
        ax.plot(shape.stations, shape.lateral, "--", color="C1", label="lateral u_y")
        ax.plot(shape.stations, shape.longitudinal, ":", color="C2", label="longitudinal u_x")
        ax.set_ylabel("translation [m]")
        tw = ax.twinx()
        tw.plot(shape.stations, shape.torsion, "-", color="C3", lw=1.0, alpha=0.8,
                label="torsional rotation θ_x")
        tw.set_ylabel("θ_x [rad]", color="C3")
        tw.tick_params(axis="y", colors="C3")
        ax.set_title(f"mode {k + 1}: {modes.frequencies_hz[k]:.3f} Hz, {modes.types[k]}",
                     fontsize=9, loc="left")
        ax.grid(True, alpha=0.3)
        if k == 0:
            h1, l1 = ax.get_legend_handles_labels()
            h2, l2 = tw.get_legend_handles_labels()
            ax.legend(h1 + h2, l1 + l2, loc="upper right", fontsize=7, ncols=4)
    axes[-1, 0].set_xlabel("station [m]")
    fig.suptitle("Bridge mode shapes along the deck (deck frame, mass-normalised)")
    return fig


def acceleration_spectrum(t, accelerations, labels, bridge_frequencies_hz=(),
                          f_max: float = 20.0, title: str = "Axle accelerations"):
    """Amplitude spectra of acceleration histories [m/s²] with the bridge frequencies marked.

    Parameters
    ----------
    t : array_like (n_t,)
        Time [s] at a constant step.
    accelerations : array_like (n_rows, n_t)
        Histories [m/s²], e.g. the vertical acceleration of each axle.
    labels : sequence of str
        One per row.
    bridge_frequencies_hz : sequence of float
        Natural frequencies drawn as vertical lines (can the vehicle see the bridge?).
    f_max : float
        Upper frequency of the plot [Hz].
    """
    from bridgedyn.coupling.deviation import force_spectrum  # one-sided amplitude, mean removed

    t = np.asarray(t, dtype=float)
    acc = np.atleast_2d(np.asarray(accelerations, dtype=float))
    fig, ax = _figure(size=(9.0, 4.5))
    ax = ax[0, 0]
    for row, label in zip(acc, labels, strict=True):
        f, amp = force_spectrum(row, float(t[1] - t[0]))
        keep = f <= f_max
        ax.plot(f[keep], amp[keep], lw=0.9, label=label)
    for k, fb in enumerate(bridge_frequencies_hz):
        if fb <= f_max:
            ax.axvline(fb, color="k", ls=":", lw=0.9,
                       label="bridge natural frequencies" if k == 0 else None)
            ax.annotate(f"{fb:.2f}", (fb, 1.0), xycoords=("data", "axes fraction"),
                        rotation=90, va="top", ha="right", fontsize=7)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("amplitude [m/s²]")
    ax.set_title(title)
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(True, alpha=0.3)
    return fig


def deck_envelopes(run, bridge=None):
    """Envelopes along the deck (last iteration): max / min over time at every deck node of
    the vertical displacement [mm], acceleration [m/s²], moment [kN·m] and shear [kN]."""
    deck = run.deck_envelopes
    panels = [("vertical_displacement", "displacement [mm]", 1e3),
              ("vertical_acceleration", "acceleration [m/s²]", 1.0),
              ("moment", "moment [kN·m]", 1.0), ("shear", "shear [kN]", 1.0)]
    panels = [p for p in panels if getattr(deck, p[0]) is not None]
    fig, axes = _figure(len(panels), 1, size=(9.0, 2.2 * len(panels)))
    for ax, (name, label, scale) in zip(axes[:, 0], panels, strict=True):
        env = getattr(deck, name)
        ax.plot(deck.station, env.maximum * scale, lw=1.0, label="max")
        ax.plot(deck.station, env.minimum * scale, lw=1.0, label="min")
        if bridge is not None:
            for a, _ in bridge.spans[1:]:
                ax.axvline(a, color="k", lw=0.6, alpha=0.4)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(loc="upper right", fontsize=8)
    axes[-1, 0].set_xlabel("station [m]")
    fig.suptitle(f"Envelopes along the deck, {run.speed_kmh:g} km/h")
    return fig


def axle_accelerations(run, bridge_frequencies_hz=()):
    """Spectrum of the wheel (axle) DOF accelerations of the first vehicle, bridge
    frequencies marked, or None when the vehicle accelerations are not recorded."""
    it = run.final
    acc, dofs = it.vehicle_acceleration, tuple(it.vehicle_dofs)
    rows = [k for k, d in enumerate(dofs) if d.startswith("wheel")]
    if acc is None or not rows:
        return None
    return acceleration_spectrum(run.t, acc[rows], [dofs[k] for k in rows],
                                 bridge_frequencies_hz,
                                 title=f"Wheel (axle) accelerations, {run.speed_kmh:g} km/h")


def draw_all(result) -> Iterator[tuple[str, object]]:
    """Every figure of a run as ``(name, Figure)``, drawn one at a time."""
    bridge = getattr(result, "bridge", None)
    profile = getattr(result, "profile", None)
    a = result.scenario.analysis
    if bridge is not None:
        yield "deck_plan", deck_plan(bridge, a.lane_offset, a.direction)
    if bridge is not None and result.bridge_modes is not None:
        yield "bridge_modes", mode_shapes(bridge, result.bridge_modes)
    if profile is not None:
        from bridgedyn.results.road import road_roughness

        label = road_roughness(result).label()
        yield "roughness", roughness(profile, None if bridge is None else bridge.deck_length,
                                     label)
    for run in result.runs:
        tag = speed_tag(run.speed_kmh)
        yield f"contact_forces_{tag}", contact_forces(run)
        yield f"applied_forces_{tag}", applied_forces(run)
        yield f"spectrum_{tag}", spectrum(run)
        yield f"displacement_{tag}", station_histories(run, "displacement", bridge)
        yield f"moment_{tag}", station_histories(run, "moment", bridge)
        if getattr(run, "deck_envelopes", None) is not None:
            yield f"deck_envelopes_{tag}", deck_envelopes(run, bridge)
        freqs = () if result.bridge_modes is None else result.bridge_modes.frequencies_hz
        axle = axle_accelerations(run, freqs) if hasattr(run.final, "vehicle_dofs") else None
        if axle is not None:
            yield f"axle_accelerations_{tag}", axle
