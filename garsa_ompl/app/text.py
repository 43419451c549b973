"""What the commands print: the route table (the paper's Table I, with depths, clearances and
fairway shares on charts), where each route is narrowest and why, and the time of each stage."""

from __future__ import annotations

import math
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np

from ..io.records import (
    fairway_share,
    overhead_clearance,
)
from ..network.graph import RouteNetwork
from ..network.ranking import explain_choice
from ..network.routes import Assessment, route_limit
from ..network.spi import spi_text
from ..water.waterway import Waterway
from .parser import (
    PROG,
)


class Stages:
    """Wall time of each stage of a command (s); a stage still running after ``notice`` s
    says so on stderr, and how long it took when it ends."""

    def __init__(self, notice: float = 2.0, show: bool | None = None) -> None:
        self.times: dict[str, float] = {}
        self.notice = notice
        # progress lines are for a person watching: a terminal, or --verbose
        self.show = sys.stderr.isatty() if show is None else show

    @contextmanager
    def __call__(self, name: str) -> Iterator[None]:
        slow = threading.Event()

        def announce() -> None:
            slow.set()
            print(f"{PROG}: {name} ...", file=sys.stderr, flush=True)

        timer = threading.Timer(self.notice, announce)
        timer.daemon = True
        t0 = time.perf_counter()
        if self.show:
            timer.start()
        try:
            yield
        finally:
            timer.cancel()
            dt = time.perf_counter() - t0
            self.times[name] = self.times.get(name, 0.0) + dt
            if slow.is_set():
                print(f"{PROG}: {name} done in {dt:.1f} s", file=sys.stderr, flush=True)

    def line(self) -> str:
        return "timings (s): " + ", ".join(f"{k} {v:.2f}" for k, v in self.times.items())


#: Routes whose narrowest point the table explains.
LIMITS_SHOWN = 3


def print_table(waterway: Waterway, net: RouteNetwork, result: Assessment, xi: float) -> None:
    s = net.summary()
    print(f"{waterway.name} ({waterway.epsg}), xi = {xi:g} m, ds = {net.ds:g} m")
    print(f"network: {s['junctions']} junctions, {s['dead_ends']} dead ends, "
          f"{s['edges']} pathways, {s['length_m']:.0f} m of ridge")
    more = f" (capped at {result.max_routes}: more exist)" if result.truncated else ""
    fam = "" if sum(result.variants) == len(result.routes) else (
        f" (one per family of {sum(result.variants)} variants round islets under 1 ha)")
    if result.families_left_out:
        fam += (f" ({result.families_left_out} more families, ranked after these, not "
                "shown)")
    print(f"{len(result.routes)} candidate routes{more}{fam}, best first "
          "(* dominated: another is at least as safe and shorter):")
    lows = [overhead_clearance(waterway, r.xy) for r in result.routes]
    under = any(low is not None for low in lows)
    charted = waterway.has_depths
    shares = [fairway_share(waterway, r.xy) for r in result.routes]
    lanes = any(v is not None for v in shares)
    depths = [float(np.nanmin(waterway.depth_at(r.xy))) if charted else math.nan
              for r in result.routes]
    rk = result.ranking
    print(f"{'route':>5}  {'mean DWC (m)':>12}  {'min DWC (m)':>11}  {'length (m)':>10}  "
          f"{'taut (m)':>9}  {'SPI':>9}  {'variants':>8}"
          + (f"  {'depth (m)':>9}" if charted else "")
          + (f"  {'under (m)':>9}" if under else "") + (f"  {'fairway':>7}" if lanes else ""))
    for i, r in enumerate(result.routes):
        spi = spi_text(r.spi)
        mark = "*" if result.dominated and result.dominated[i] else " "
        n = result.variants[i] if result.variants else 1
        extra = f"  {depths[i]:>9.1f}" if charted else ""
        if under:
            low = lows[i]
            extra += "  " + ("-" if low is None else "n/c" if not math.isfinite(low[0])
                            else f"{low[0]:.1f}").rjust(9)
        taut = "-" if rk is None or math.isnan(rk.taut_m[i]) else f"{rk.taut_m[i]:.0f}"
        flag = "" if rk is None else ("x" if not rk.fits[i] else "!" if rk.tight[i] else
                                      "+" if rk.beyond(i) else "")
        print(f"{i + 1:>5}  {r.mean_dwc:>12.0f}  {r.min_dwc:>11.0f}  {r.length:>10.0f}  "
              f"{taut:>9}{flag:1} {spi:>9}{mark} {n:>8}{extra}"
              + (f"  {100 * (shares[i] or 0.0):>6.0f}%" if lanes else ""))
    if rk is not None:
        print("taut: the shortest path in the route's channel keeping the ship's need" + (
            f"; x: the ship does not fit; !: narrower than half the ship's PIANC one-way width "
            f"({rk.pianc_xi:.1f} m); +: more than {rk.max_detour:g} x the shortest suitable "
            "route's taut length (ranked after those within it)" if rk.pianc_xi is not None
            else ""))
        why = explain_choice(result.routes, rk, waterway.where)
        if why is not None:
            print(why)
    if charted:
        print("depth: the least charted depth under the route (DRVAL1, plus --tide)")
    if lanes:
        print("fairway: share of the route in charted fairways or along recommended tracks")
    if under:
        print("under: the lowest charted vertical clearance the route passes under (m above "
              "the chart's vertical datum; n/c: not charted)")
    shown = result.routes[:LIMITS_SHOWN]
    for i, r in enumerate(shown):
        limit = route_limit(waterway, r)
        print(f"route {i + 1} is narrowest ({limit.width:.1f} m) at {waterway.where(limit.xy)}: "
              f"{limit.text}")
        locks = waterway.locks_on(r.xy)
        if locks:
            print(f"route {i + 1} passes {len(locks)} lock{'s' if len(locks) > 1 else ''}: "
                  + "; ".join(locks))
        off = waterway.axis_offset(r.xy)
        if off is not None:
            print(f"route {i + 1} keeps {off[0]:.0f} m from the charted waterway axis on "
                  f"average, {off[1]:.0f} m at most")
