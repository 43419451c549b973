"""Which route a navigator takes: SPI, the ship's own channel width, and the detour.

The paper ranks routes by SPI (eq. 9) alone, and a route that keeps xi everywhere beats any
route with one narrower stretch, however long the detour. A pilot weighs both. The rule here,
applied when the ship is known:

1. **Fit.** A route whose narrowest DWC is below the ship's clearance need (half beam +
   margin) cannot be sailed; it ranks last.
2. **Tight.** A route narrower somewhere than half the ship's PIANC one-way channel width
   (:meth:`garsa_ompl.ship.ShipProfile.pianc_xi`: the width PIANC WG 121 asks of a channel
   for this ship, halved as a DWC is a radius) ranks after every route that is not.
3. **Detour.** Among the routes that fit and are not tight, the *reference* is the one with
   the shortest taut string (the shortest path homotopic to the route in its channel that
   keeps the ship's need, :func:`garsa_ompl.network.taut.route_taut_length`). A route whose
   taut string is more than ``max_detour`` times the reference's (default 1.25) ranks after
   every route within it: SPI does not buy an unbounded detour.
4. Within each class, SPI ranks (infinite first, then larger), ties by the taut length.

So a narrow shortcut narrower than the ship's channel width is avoided (the harbour's 30 m
canal for a 12 m beam), while a direct passage with one stretch under the paper's xi (70 m)
but wide enough for the ship beats a detour of 1.4 times its length (Kachemak Bay). The table
says, for the chosen route, how much longer it is than the shortest candidate and what of the
shorter one it avoids (:func:`explain_choice`). Without a ship, SPI and the taut length rank.

Taut strings are computed for the routes that can matter (the best few by SPI and the
shortest few by ridge length, ``TAUT_ROUTES`` in all); the others keep their ridge length,
an upper bound of theirs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..ship import ShipProfile
from ..validate import is_number
from .graph import RouteNetwork
from .taut import route_taut_length

#: Default largest ratio of a route's taut length to the reference's (see the module doc).
MAX_DETOUR = 1.25
#: Routes whose taut string is computed, at most.
TAUT_ROUTES = 10


def check_max_detour(value: object) -> float:
    """``value`` as a detour factor (a number from 1 to 100), or a ParameterError."""
    if not (is_number(value) and math.isfinite(float(value))  # type: ignore[arg-type]
            and 1.0 <= float(value) <= 100.0):  # type: ignore[arg-type]
        raise ParameterError(f"max_detour must be a number from 1 to 100, got {value!r}",
                             field="max_detour", subject="max_detour")
    return float(value)  # type: ignore[arg-type]


@dataclass(frozen=True)
class Ranking:
    """Per route (in the assessment's order): its taut length (m; NaN where not computed),
    whether the ship fits it and whether it is tight, its detour (taut or ridge length over
    the reference's); the reference's index (None: no route fits and is not tight), the
    factor and the ship's PIANC half-width (m; None without a ship)."""

    taut_m: tuple[float, ...]
    fits: tuple[bool, ...]
    tight: tuple[bool, ...]
    detour: tuple[float, ...]
    reference: int | None
    max_detour: float
    pianc_xi: float | None

    def beyond(self, k: int) -> bool:
        """Whether route ``k``'s detour exceeds the factor."""
        return self.detour[k] > self.max_detour + 1e-9

    def length(self, k: int, ridge_m: float) -> float:
        """Route ``k``'s taut length where computed, else its ridge length ``ridge_m``."""
        t = self.taut_m[k]
        return ridge_m if math.isnan(t) else t


def rank(network: RouteNetwork, routes: list, ship: ShipProfile | None,
         max_detour: float = MAX_DETOUR) -> tuple[list[int], Ranking]:
    """The order of ``routes`` (Route objects, in their SPI order) under the rule of the
    module doc, and the ranking in that new order (``max_detour`` inf: no detour rule)."""
    if max_detour != math.inf:
        max_detour = check_max_detour(max_detour)
    n = len(routes)
    if n == 0:
        return [], Ranking((), (), (), (), None, max_detour, None)
    need = ship.min_clearance if ship is not None else 0.0
    half = 0.5 * ship.beam if ship is not None else 0.0
    pianc = ship.pianc_xi() if ship is not None else None
    ridge = np.array([r.length for r in routes])
    chosen = list(dict.fromkeys(list(range(min(n, TAUT_ROUTES // 2)))
                                + np.argsort(ridge, kind="stable").tolist()))[:TAUT_ROUTES]
    water = network.waterway.water
    taut = np.full(n, math.nan)
    for k in chosen:
        taut[k] = route_taut_length(water, routes[k].xy, routes[k].width, need, half,
                                    spacing=max(network.ds, 1.0))
    length = np.where(np.isnan(taut), ridge, taut)
    fits = np.array([r.min_dwc >= need for r in routes])
    tight = np.array([pianc is not None and r.min_dwc < pianc for r in routes])
    pool = np.flatnonzero(fits & ~tight)
    if len(pool) == 0:
        pool = np.flatnonzero(fits)
    ref = int(pool[np.argmin(length[pool])]) if len(pool) else None
    detour = length / length[ref] if ref is not None else np.ones(n)

    def key(k: int) -> tuple:
        r = routes[k]
        spi = r.spi
        return (not fits[k], bool(tight[k]), bool(detour[k] > max_detour + 1e-9),
                0 if math.isinf(spi) else 1, -spi if math.isfinite(spi) else 0.0,
                float(length[k]))

    order = sorted(range(n), key=key)
    where = {k: i for i, k in enumerate(order)}
    return order, Ranking(tuple(float(taut[k]) for k in order),
                          tuple(bool(fits[k]) for k in order),
                          tuple(bool(tight[k]) for k in order),
                          tuple(float(detour[k]) for k in order),
                          None if ref is None else where[ref], max_detour, pianc)


def avoided(shorter, chosen) -> tuple[tuple[float, float], float]:
    """Where the ``shorter`` route is narrowest (local m) and its DWC there (m), among its
    samples the ``chosen`` route does not pass (further from it than twice their own DWC;
    all of them where none is)."""
    from scipy.spatial import cKDTree

    from ..polyline import densify

    dense, _ = densify(chosen.xy, 1.0)
    d, _ = cKDTree(dense).query(shorter.xy)  # within half a metre of the distance to it
    own = d > 2.0 * np.asarray(shorter.width)
    w = np.where(own, shorter.width, np.inf) if own.any() else np.asarray(shorter.width)
    k = int(np.argmin(w))
    return (float(shorter.xy[k, 0]), float(shorter.xy[k, 1])), float(shorter.width[k])


def explain_choice(routes: list, ranking: Ranking, where_of) -> str | None:
    """Why the first route was chosen over a shorter candidate, in one sentence: how much
    longer it is than the shortest route the ship fits, and what of that route it avoids
    (its narrowest stretch the first does not share, where and how wide, and which rule);
    None where the first route is the shortest. ``where_of(xy)`` writes a local point as the
    map's coordinates."""
    if not routes:
        return None
    lengths = [ranking.length(k, r.length) for k, r in enumerate(routes)]
    fit = [k for k in range(len(routes)) if ranking.fits[k]]
    if not fit:
        return None
    shortest = min(fit, key=lambda k: lengths[k])
    if shortest == 0 or lengths[0] <= lengths[shortest] * (1.0 + 1e-6):
        return None
    more = 100.0 * (lengths[0] / lengths[shortest] - 1.0)
    xy, width = avoided(routes[shortest], routes[0])
    where = where_of(xy)
    if ranking.tight[shortest] and ranking.pianc_xi is not None:
        why = (f"narrower than half the ship's PIANC one-way channel width "
               f"({ranking.pianc_xi:.1f} m)")
    elif ranking.beyond(0):
        why = "no shorter route is within the detour factor"
    else:
        why = (f"its SPI is {_spi(routes[shortest].spi)} against {_spi(routes[0].spi)} (more "
               f"of it narrower than xi, {routes[0].xi:g} m)")
    return (f"route 1 is {more:.0f}% longer than route {shortest + 1} (the shortest the ship "
            f"fits, {lengths[shortest]:.0f} m against {lengths[0]:.0f} m taut), which it "
            f"avoids for its stretch of {width:.1f} m DWC at {where}: {why}")


def _spi(value: float) -> str:
    return "inf" if math.isinf(value) else f"{value:.2f}"
