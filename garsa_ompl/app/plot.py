"""Matplotlib figures: the network as a width heat map, routes over the map, W(s) profiles.

Needs the ``plot`` extra (matplotlib); figures are drawn on their own Agg canvas (no pyplot, no
process-wide backend), no display.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..network.spi import spi_text

if TYPE_CHECKING:
    from ..network.graph import RouteNetwork
    from ..network.routes import Assessment


def _figure(**kw: Any) -> Any:
    """A matplotlib Figure on its own Agg canvas: no pyplot state, no backend switched for
    the rest of the process."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(**kw)
    FigureCanvasAgg(fig)
    return fig


def _draw_water(ax: Any, network: RouteNetwork) -> None:
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MPath

    for part in network.waterway.parts():
        rings = [part.exterior, *part.interiors]
        verts, codes = [], []
        for ring in rings:
            xy = np.asarray(ring.coords)
            verts.append(xy)
            codes.append([MPath.MOVETO] + [MPath.LINETO] * (len(xy) - 2) + [MPath.CLOSEPOLY])
        path = MPath(np.concatenate(verts), np.concatenate(codes))
        ax.add_patch(PathPatch(path, facecolor="#dcebf7", edgecolor="#4a6378", lw=0.6))


def plot_assessment(network: RouteNetwork, assessment: Assessment | None, out: str | Path,
                    top: int = 3) -> Path:
    """Network heat map (blue wide, red narrow; junctions numbered) with the top routes
    and their W(s) profiles against xi; written as PNG to ``out``."""
    from matplotlib.collections import LineCollection
    from matplotlib.colors import LinearSegmentedColormap, Normalize

    with_profiles = assessment is not None and assessment.routes
    fig = _figure(figsize=(12, 8.5 if with_profiles else 6.5), dpi=110)
    ax = fig.add_axes((0.05, 0.36, 0.82, 0.6) if with_profiles else (0.05, 0.06, 0.82, 0.9))
    _draw_water(ax, network)
    segs, widths = [], []
    for _, _, pw in network.graph.edges(data="pathway"):
        segs.append(np.stack([pw.xy[:-1], pw.xy[1:]], axis=1))
        widths.append(0.5 * (pw.width[:-1] + pw.width[1:]))
    seg = np.concatenate(segs)
    wid = np.concatenate(widths)
    cmap = LinearSegmentedColormap.from_list("dwc", ["#b2182b", "#f4a582", "#92c5de", "#2166ac"])
    norm = Normalize(vmin=0.0, vmax=float(np.percentile(wid, 95)))
    lc = LineCollection(list(seg), cmap=cmap, norm=norm, linewidths=2.2, zorder=3)
    lc.set_array(wid)
    ax.add_collection(lc)
    cax = fig.add_axes((0.89, 0.36 if with_profiles else 0.06, 0.015, 0.6 if with_profiles
                        else 0.9))
    fig.colorbar(lc, cax=cax, label="DWC (m)")
    junctions = [(n, d) for n, d in network.graph.nodes(data=True) if d["kind"] == "junction"]
    for i, (_, d) in enumerate(sorted(junctions, key=lambda t: (t[1]["xy"][0], t[1]["xy"][1]))):
        x, y = d["xy"]
        ax.plot(x, y, "o", ms=9, mfc="white", mec="black", zorder=5)
        ax.text(x, y, str(i + 1), ha="center", va="center", fontsize=6.5, zorder=6)
    colors = ["#1b9e77", "#7570b3", "#e7298a", "#66a61e", "#e6ab02"]
    if with_profiles:
        assert assessment is not None
        for i, r in enumerate(assessment.routes[:top]):
            c = colors[i % len(colors)]
            ax.plot(r.xy[:, 0], r.xy[:, 1], color=c, lw=5, alpha=0.35, zorder=2,
                    label=f"route {i + 1}: {r.length:.0f} m, SPI {spi_text(r.spi)}")
        sx, sy = assessment.start.point
        gx, gy = assessment.goal.point
        ax.plot(sx, sy, "k^", ms=9, zorder=7, label="start")
        ax.plot(gx, gy, "k*", ms=12, zorder=7, label="goal")
        ax.legend(loc="upper left", fontsize=8, framealpha=0.9)
        pax = fig.add_axes((0.07, 0.06, 0.8, 0.24))
        for i, r in enumerate(assessment.routes[:top]):
            s, w = r.profile()
            pax.plot(s, w, color=colors[i % len(colors)], lw=1.4, label=f"route {i + 1}")
        pax.axhline(assessment.routes[0].xi, color="k", ls="--", lw=1,
                    label=f"xi = {assessment.routes[0].xi:g} m")
        pax.set_xlabel("s (m)")
        pax.set_ylabel("W(s) (m)")
        pax.set_ylim(bottom=0)
        pax.legend(fontsize=8, ncol=4)
        pax.grid(alpha=0.3)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_title(f"{network.waterway.name}: route network coloured by DWC")
    ax.tick_params(labelsize=7)
    out = Path(out)
    fig.savefig(out)
    return out


def plot_comparison(network: RouteNetwork, paths: dict[str, np.ndarray],
                    out: str | Path) -> Path:
    """Paths of several methods over the map, each with its narrowest cross-section marked
    (the paper's Fig. 10), and below it the ship's clearance along each path against the DWC
    of the cross-sections it passes; PNG to ``out``."""
    from ..evaluation.evaluate import resample
    from ..field.axis import ridge_dwc

    fig = _figure(figsize=(11, 9), dpi=110)
    ax, cax = fig.subplots(2, 1, gridspec_kw={"height_ratios": [3, 1.2]})
    _draw_water(ax, network)
    colors = ["#d95f02", "#7570b3", "#1b9e77", "#e7298a", "#66a61e"]

    for (name, xy), c in zip(paths.items(), colors, strict=False):
        s, pts = resample(xy, 2.0)
        own = network.waterway.clearance(pts[:, 0], pts[:, 1])
        w = ridge_dwc(network, pts, own)
        i = int(np.argmin(w))
        ax.plot(xy[:, 0], xy[:, 1], color=c, lw=2,
                label=f"{name}: narrowest {w[i]:.0f} m, closest to shore {own.min():.0f} m")
        ax.plot(*pts[i], "o", ms=14, mfc="none", mec=c, mew=2)
        cax.plot(s / 1000.0, own, color=c, lw=1.5, label=f"{name} clearance")
        cax.plot(s / 1000.0, w, color=c, lw=0.8, ls=":")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.legend(loc="upper left", fontsize=8, framealpha=0.9)
    ax.set_title(f"{network.waterway.name}: paths compared (circles: narrowest cross-section)")
    ax.tick_params(labelsize=7)
    cax.set_xlabel("distance along the path (km)")
    cax.set_ylabel("m")
    cax.set_title("clearance to the shore (solid) and DWC of the cross-section (dotted)",
                  fontsize=9)
    cax.set_ylim(bottom=0)
    cax.tick_params(labelsize=7)
    fig.tight_layout()
    out = Path(out)
    fig.savefig(out, bbox_inches="tight")
    return out


def plot_trajectory(traj: Any, out: str | Path, v_lim: bool = True) -> Path:
    """Speed (with v_lim, shaded by the limit that binds) and turn-rate profiles of a
    trajectory; PNG to ``out``."""
    from ..trajectory.ruckig_profile import LIMITS

    fig = _figure(figsize=(10, 5), dpi=110)
    a1, a2 = fig.subplots(2, 1, sharex=True)
    a1.plot(traj.t, traj.speed, lw=1.4, label="speed")
    if v_lim:
        a1.plot(traj.t, traj.v_lim, lw=1, ls="--", color="k", label="v_lim(s)")
    binding = getattr(traj, "binding", None)
    if binding is not None and len(binding):
        shades = {"turn rate": "#fdd0a2", "lateral acceleration": "#fdae6b", "width": "#c6dbef",
                  "squat": "#c7e9c0"}
        seen: set[str] = set()
        start = 0
        for i in range(1, len(binding) + 1):
            if i == len(binding) or binding[i] != binding[start]:
                name = LIMITS[int(binding[start])]
                if name in shades:
                    a1.axvspan(traj.t[start], traj.t[i - 1], color=shades[name], lw=0,
                               label=None if name in seen else f"{name} binds")
                    seen.add(name)
                start = i
    a1.set_ylabel("speed (m/s)")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    a2.plot(traj.t, np.degrees(traj.turn_rate), lw=1.2, color="#d95f02")
    a2.set_ylabel("turn rate (deg/s)")
    a2.set_xlabel("t (s)")
    a2.grid(alpha=0.3)
    out = Path(out)
    fig.savefig(out, bbox_inches="tight")
    return out
