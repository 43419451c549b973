"""Closed-form shortest curves of bounded curvature: Dubins (forward only) and Reeds-Shepp
(forward and astern), as OMPL's ``DubinsStateSpace`` and ``ReedsSheppStateSpace`` define them.

A curve joins pose (x1, y1, yaw1) to pose (x2, y2, yaw2) (state units; yaw in radians,
counter-clockwise from +x) with turning radius ``rho`` (state units). It is a *word* of at
most five segments, each a left turn, a straight run or a right turn, with signed lengths in
units of ``rho`` (negative: astern, Reeds-Shepp only):

* Dubins (Dubins 1957; the closed forms of Shkel and Lumelsky 2001): the six words
  LSL, LSR, RSL, RSR, RLR, LRL, all segments ahead;
* Reeds-Shepp (Reeds and Shepp 1990, their formulas 8.1-8.11 with the time-flip, reflection
  and backwards symmetries): the 18 letter patterns of OMPL's ``ReedsSheppStateSpace``, 48
  words with their directions.

Each word is chosen once per motion (:func:`curve_word`); a point at arc length ``s`` along it
is then a few trigonometric terms (:func:`pose_along`), so the motion checks and the
objective's integral walk along the same curve OMPL's ``interpolate`` draws without asking
OMPL for a state per sample. Ties between words of one length are broken in OMPL's order, so
the curves are OMPL's own (``tests/test_curves.py`` compares them on random pairs).

Every function here is plain Python over floats, written so that numba compiles it
(:mod:`garsa_ompl.field.kernels` compiles them with its own kernels).
"""

from __future__ import annotations

import math

import numpy as np

#: Curve kinds.
DUBINS = 0
REEDS_SHEPP = 1

#: Turn of each segment of each word: +1 left, -1 right, 0 straight, 9 no segment. Dubins
#: words first (OMPL's order: LSL, LSR, RSL, RSR, RLR, LRL), then Reeds-Shepp's 18 patterns
#: in OMPL's order. Five entries per word.
TURNS = (
    1, 0, 1, 9, 9,   1, 0, -1, 9, 9,   -1, 0, 1, 9, 9,   -1, 0, -1, 9, 9,
    -1, 1, -1, 9, 9,   1, -1, 1, 9, 9,
    # Reeds-Shepp
    1, -1, 1, 9, 9,   -1, 1, -1, 9, 9,   1, -1, 1, -1, 9,   -1, 1, -1, 1, 9,
    1, -1, 0, 1, 9,   -1, 1, 0, -1, 9,   1, 0, -1, 1, 9,   -1, 0, 1, -1, 9,
    1, -1, 0, -1, 9,   -1, 1, 0, 1, 9,   -1, 0, -1, 1, 9,   1, 0, 1, -1, 9,
    1, 0, -1, 9, 9,   -1, 0, 1, 9, 9,   1, 0, 1, 9, 9,   -1, 0, -1, 9, 9,
    1, -1, 0, 1, -1,   -1, 1, 0, -1, 1,
)
#: Index of the first Reeds-Shepp word in ``TURNS``.
RS_FIRST = 6

_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi
_DUBINS_EPS = 1e-6
_DUBINS_ZERO = -1e-7
_RS_ZERO = 10.0 * 2.220446049250313e-16


def dubins_mod2pi(x: float) -> float:
    """``x`` (rad) in [0, 2 pi), tiny negatives and values a hair below 2 pi taken as 0."""
    if x < 0.0 and x > _DUBINS_ZERO:
        return 0.0
    xm = x - _TWO_PI * math.floor(x / _TWO_PI)
    if _TWO_PI - xm < 0.5 * _DUBINS_EPS:
        xm = 0.0
    return xm


def rs_mod2pi(x: float) -> float:
    """``x`` (rad) in [-pi, pi]."""
    v = float(np.fmod(x, _TWO_PI))  # C's fmod, exact (numba has no math.fmod)
    if v < -math.pi:
        v += _TWO_PI
    elif v > math.pi:
        v -= _TWO_PI
    return v


def dubins_word(d: float, alpha: float,
                beta: float) -> tuple[float, float, float, float, float, float]:
    """The shortest Dubins word for normalised distance ``d`` and angles ``alpha``, ``beta``
    (rad, from the chord): (word index, t, p, q, 0, 0), lengths in turning radii."""
    if d < _DUBINS_EPS and abs(alpha - beta) < _DUBINS_EPS:
        return 0.0, 0.0, d, 0.0, 0.0, 0.0
    ca = math.cos(alpha)
    sa = math.sin(alpha)
    cb = math.cos(beta)
    sb = math.sin(beta)
    inf = math.inf
    best = inf
    word = -1.0
    bt = bp = bq = 0.0
    cab = ca * cb + sa * sb  # cos(alpha - beta)
    # LSL
    tmp = 2.0 + d * d - 2.0 * (cab - d * (sa - sb))
    if tmp >= _DUBINS_ZERO:
        theta = math.atan2(cb - ca, d + sa - sb)
        t = dubins_mod2pi(-alpha + theta)
        p = math.sqrt(max(tmp, 0.0))
        q = dubins_mod2pi(beta - theta)
        if t + p + q < best:
            best, word, bt, bp, bq = t + p + q, 0.0, t, p, q
    # RSR
    tmp = 2.0 + d * d - 2.0 * (cab - d * (sb - sa))
    if tmp >= _DUBINS_ZERO:
        theta = math.atan2(ca - cb, d - sa + sb)
        t = dubins_mod2pi(alpha - theta)
        p = math.sqrt(max(tmp, 0.0))
        q = dubins_mod2pi(-beta + theta)
        if t + p + q < best:
            best, word, bt, bp, bq = t + p + q, 3.0, t, p, q
    # RSL
    tmp = d * d - 2.0 + 2.0 * (cab - d * (sa + sb))
    if tmp >= _DUBINS_ZERO:
        p = math.sqrt(max(tmp, 0.0))
        theta = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, p)
        t = dubins_mod2pi(alpha - theta)
        q = dubins_mod2pi(beta - theta)
        if t + p + q < best:
            best, word, bt, bp, bq = t + p + q, 2.0, t, p, q
    # LSR
    tmp = -2.0 + d * d + 2.0 * (cab + d * (sa + sb))
    if tmp >= _DUBINS_ZERO:
        p = math.sqrt(max(tmp, 0.0))
        theta = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, p)
        t = dubins_mod2pi(-alpha + theta)
        q = dubins_mod2pi(-beta + theta)
        if t + p + q < best:
            best, word, bt, bp, bq = t + p + q, 1.0, t, p, q
    # RLR
    tmp = 0.125 * (6.0 - d * d + 2.0 * (cab + d * (sa - sb)))
    if abs(tmp) < 1.0:
        p = _TWO_PI - math.acos(tmp)
        theta = math.atan2(ca - cb, d - sa + sb)
        t = dubins_mod2pi(alpha - theta + 0.5 * p)
        q = dubins_mod2pi(alpha - beta - t + p)
        if t + p + q < best:
            best, word, bt, bp, bq = t + p + q, 4.0, t, p, q
    # LRL
    tmp = 0.125 * (6.0 - d * d + 2.0 * (cab + d * (-sa + sb)))
    if abs(tmp) < 1.0:
        p = _TWO_PI - math.acos(tmp)
        theta = math.atan2(-ca + cb, d + sa - sb)
        t = dubins_mod2pi(-alpha + theta + 0.5 * p)
        q = dubins_mod2pi(beta - alpha - t + p)
        if t + p + q < best:
            best, word, bt, bp, bq = t + p + q, 5.0, t, p, q
    return word, bt, bp, bq, 0.0, 0.0


def rs_polar(x: float, y: float) -> tuple[float, float]:
    """(radius, angle) of the vector (x, y)."""
    return math.hypot(x, y), math.atan2(y, x)


def rs_tau_omega(u: float, v: float, xi: float, eta: float,
                 phi: float) -> tuple[float, float]:
    """Reeds and Shepp's (tau, omega) of their formulas 8.7 and 8.8."""
    delta = rs_mod2pi(u - v)
    a = math.sin(u) - math.sin(delta)
    b = math.cos(u) - math.cos(delta) - 1.0
    t1 = math.atan2(eta * a - xi * b, xi * a + eta * b)
    t2 = 2.0 * (math.cos(delta) - math.cos(v) - math.cos(u)) + 3.0
    tau = rs_mod2pi(t1 + math.pi) if t2 < 0.0 else rs_mod2pi(t1)
    omega = rs_mod2pi(tau - u + v - phi)
    return tau, omega


def rs_lpsplp(x: float, y: float, phi: float) -> tuple[bool, float, float, float]:
    """Formula 8.1, L+ S+ L+: (exists, t, u, v)."""
    u, t = rs_polar(x - math.sin(phi), y - 1.0 + math.cos(phi))
    if t >= -_RS_ZERO:
        v = rs_mod2pi(phi - t)
        if v >= -_RS_ZERO:
            return True, t, u, v
    return False, 0.0, 0.0, 0.0


def rs_lpsprp(x: float, y: float, phi: float) -> tuple[bool, float, float, float]:
    """Formula 8.2, L+ S+ R+."""
    u1, t1 = rs_polar(x + math.sin(phi), y - 1.0 - math.cos(phi))
    u1 = u1 * u1
    if u1 >= 4.0:
        u = math.sqrt(u1 - 4.0)
        theta = math.atan2(2.0, u)
        t = rs_mod2pi(t1 + theta)
        v = rs_mod2pi(t - phi)
        if t >= -_RS_ZERO and v >= -_RS_ZERO:
            return True, t, u, v
    return False, 0.0, 0.0, 0.0


def rs_lprml(x: float, y: float, phi: float) -> tuple[bool, float, float, float]:
    """Formula 8.3, L+ R- L."""
    u1, theta = rs_polar(x - math.sin(phi), y - 1.0 + math.cos(phi))
    if u1 <= 4.0:
        u = -2.0 * math.asin(0.25 * u1)
        t = rs_mod2pi(theta + 0.5 * u + math.pi)
        v = rs_mod2pi(phi - t + u)
        if t >= -_RS_ZERO and u <= _RS_ZERO:
            return True, t, u, v
    return False, 0.0, 0.0, 0.0


def rs_lprupluMrm(x: float, y: float, phi: float) -> tuple[bool, float, float, float]:  # noqa: N802
    """Formula 8.7, L+ R+u L-u R-."""
    xi = x + math.sin(phi)
    eta = y - 1.0 - math.cos(phi)
    rho = 0.25 * (2.0 + math.sqrt(xi * xi + eta * eta))
    if rho <= 1.0:
        u = math.acos(rho)
        t, v = rs_tau_omega(u, -u, xi, eta, phi)
        if t >= -_RS_ZERO and v <= _RS_ZERO:
            return True, t, u, v
    return False, 0.0, 0.0, 0.0


def rs_lprumlumrp(x: float, y: float, phi: float) -> tuple[bool, float, float, float]:
    """Formula 8.8, L+ R-u L-u R+."""
    xi = x + math.sin(phi)
    eta = y - 1.0 - math.cos(phi)
    rho = (20.0 - xi * xi - eta * eta) / 16.0
    if 0.0 <= rho <= 1.0:
        u = -math.acos(rho)
        if u >= -_HALF_PI:
            t, v = rs_tau_omega(u, u, xi, eta, phi)
            if t >= -_RS_ZERO and v >= -_RS_ZERO:
                return True, t, u, v
    return False, 0.0, 0.0, 0.0


def rs_lprmsmlm(x: float, y: float, phi: float) -> tuple[bool, float, float, float]:
    """Formula 8.9, L+ R-(pi/2) S- L-."""
    xi = x - math.sin(phi)
    eta = y - 1.0 + math.cos(phi)
    rho, theta = rs_polar(xi, eta)
    if rho >= 2.0:
        r = math.sqrt(rho * rho - 4.0)
        u = 2.0 - r
        t = rs_mod2pi(theta + math.atan2(r, -2.0))
        v = rs_mod2pi(phi - _HALF_PI - t)
        if t >= -_RS_ZERO and u <= _RS_ZERO and v <= _RS_ZERO:
            return True, t, u, v
    return False, 0.0, 0.0, 0.0


def rs_lprmsmrm(x: float, y: float, phi: float) -> tuple[bool, float, float, float]:
    """Formula 8.10, L+ R-(pi/2) S- R-."""
    xi = x + math.sin(phi)
    eta = y - 1.0 - math.cos(phi)
    rho, theta = rs_polar(-eta, xi)
    if rho >= 2.0:
        t = theta
        u = 2.0 - rho
        v = rs_mod2pi(t + _HALF_PI - phi)
        if t >= -_RS_ZERO and u <= _RS_ZERO and v <= _RS_ZERO:
            return True, t, u, v
    return False, 0.0, 0.0, 0.0


def rs_lprmslmrp(x: float, y: float, phi: float) -> tuple[bool, float, float, float]:
    """Formula 8.11, L+ R-(pi/2) S- L-(pi/2) R+."""
    xi = x + math.sin(phi)
    eta = y - 1.0 - math.cos(phi)
    rho, _ = rs_polar(xi, eta)
    if rho >= 2.0:
        u = 4.0 - math.sqrt(rho * rho - 4.0)
        if u <= _RS_ZERO:
            t = rs_mod2pi(math.atan2((4.0 - u) * xi - 2.0 * eta, -2.0 * xi + (u - 4.0) * eta))
            v = rs_mod2pi(t - phi)
            if t >= -_RS_ZERO and v >= -_RS_ZERO:
                return True, t, u, v
    return False, 0.0, 0.0, 0.0


def rs_formula(k: int, x: float, y: float, phi: float) -> tuple[bool, float, float, float]:
    """Reeds and Shepp's formula number ``k`` (0: 8.1, 1: 8.2, 2: 8.3, 3: 8.7, 4: 8.8,
    5: 8.9, 6: 8.10, 7: 8.11)."""
    if k == 0:
        return rs_lpsplp(x, y, phi)
    if k == 1:
        return rs_lpsprp(x, y, phi)
    if k == 2:
        return rs_lprml(x, y, phi)
    if k == 3:
        return rs_lprupluMrm(x, y, phi)
    if k == 4:
        return rs_lprumlumrp(x, y, phi)
    if k == 5:
        return rs_lprmsmlm(x, y, phi)
    if k == 6:
        return rs_lprmsmrm(x, y, phi)
    return rs_lprmslmrp(x, y, phi)


#: The Reeds-Shepp candidates in OMPL's order of trial: (formula, symmetry, word, backwards)
#: with symmetry 0 none, 1 time-flip, 2 reflection, 3 both; ``backwards`` solves the
#: reversed problem and reads its word backwards. Flattened, four entries a candidate.
RS_CANDIDATES = (
    # CSC
    0, 0, 14, 0,  0, 1, 14, 0,  0, 2, 15, 0,  0, 3, 15, 0,
    1, 0, 12, 0,  1, 1, 12, 0,  1, 2, 13, 0,  1, 3, 13, 0,
    # CCC
    2, 0, 0, 0,  2, 1, 0, 0,  2, 2, 1, 0,  2, 3, 1, 0,
    2, 0, 0, 1,  2, 1, 0, 1,  2, 2, 1, 1,  2, 3, 1, 1,
    # CCCC
    3, 0, 2, 0,  3, 1, 2, 0,  3, 2, 3, 0,  3, 3, 3, 0,
    4, 0, 2, 0,  4, 1, 2, 0,  4, 2, 3, 0,  4, 3, 3, 0,
    # CCSC
    5, 0, 4, 0,  5, 1, 4, 0,  5, 2, 5, 0,  5, 3, 5, 0,
    6, 0, 8, 0,  6, 1, 8, 0,  6, 2, 9, 0,  6, 3, 9, 0,
    5, 0, 6, 1,  5, 1, 6, 1,  5, 2, 7, 1,  5, 3, 7, 1,
    6, 0, 10, 1,  6, 1, 10, 1,  6, 2, 11, 1,  6, 3, 11, 1,
    # CCSCC
    7, 0, 16, 0,  7, 1, 16, 0,  7, 2, 17, 0,  7, 3, 17, 0,
)


def rs_lengths(k: int, t: float, u: float,
               v: float) -> tuple[float, float, float, float, float, int]:
    """The segment lengths of formula ``k``'s solution (t, u, v), before symmetries, and
    how many segments there are."""
    if k <= 2:
        return t, u, v, 0.0, 0.0, 3
    if k == 3:
        return t, u, -u, v, 0.0, 4
    if k == 4:
        return t, u, u, v, 0.0, 4
    if k <= 6:
        return t, -_HALF_PI, u, v, 0.0, 4
    return t, -_HALF_PI, u, -_HALF_PI, v, 5


def reeds_shepp_word(x: float, y: float,
                     phi: float) -> tuple[float, float, float, float, float, float]:
    """The shortest Reeds-Shepp word to the normalised pose (x, y, phi) from the origin
    heading +x: (word index, five signed lengths in turning radii)."""
    cphi = math.cos(phi)
    sphi = math.sin(phi)
    xb = x * cphi + y * sphi
    yb = x * sphi - y * cphi
    best = math.inf
    word = -1.0
    l0 = l1 = l2 = l3 = l4 = 0.0
    n = len(RS_CANDIDATES) // 4
    for c in range(n):
        k = RS_CANDIDATES[4 * c]
        sym = RS_CANDIDATES[4 * c + 1]
        w = RS_CANDIDATES[4 * c + 2]
        back = RS_CANDIDATES[4 * c + 3]
        px = xb if back == 1 else x
        py = yb if back == 1 else y
        pphi = phi
        if sym == 1:
            px, pphi = -px, -pphi
        elif sym == 2:
            py, pphi = -py, -pphi
        elif sym == 3:
            px, py = -px, -py
        ok, t, u, v = rs_formula(k, px, py, pphi)
        if not ok:
            continue
        a0, a1, a2, a3, a4, m = rs_lengths(k, t, u, v)
        total = abs(a0) + abs(a1) + abs(a2) + abs(a3) + abs(a4)
        if not total < best:
            continue
        if back == 1:  # read backwards
            if m == 3:
                a0, a2 = a2, a0
            else:
                a0, a1, a2, a3 = a3, a2, a1, a0
        if sym == 1 or sym == 3:
            a0, a1, a2, a3, a4 = -a0, -a1, -a2, -a3, -a4
        best = total
        word = float(RS_FIRST + w)
        l0, l1, l2, l3, l4 = a0, a1, a2, a3, a4
    return word, l0, l1, l2, l3, l4


def curve_word(kind: int, x1: float, y1: float, yaw1: float, x2: float, y2: float, yaw2: float,
               rho: float) -> tuple[float, float, float, float, float, float]:
    """The shortest word (``DUBINS`` or ``REEDS_SHEPP``) from pose 1 to pose 2 with turning
    radius ``rho`` (state units): (word index into ``TURNS``, five signed segment lengths in
    turning radii)."""
    dx = x2 - x1
    dy = y2 - y1
    if kind == DUBINS:
        d = math.hypot(dx, dy) / rho
        th = math.atan2(dy, dx)
        return dubins_word(d, dubins_mod2pi(yaw1 - th), dubins_mod2pi(yaw2 - th))
    c = math.cos(yaw1)
    s = math.sin(yaw1)
    return reeds_shepp_word((dx * c + dy * s) / rho, (-dx * s + dy * c) / rho, yaw2 - yaw1)


def word_length(l0: float, l1: float, l2: float, l3: float, l4: float) -> float:
    """A word's length in turning radii."""
    return abs(l0) + abs(l1) + abs(l2) + abs(l3) + abs(l4)


def pose_along(word: float, l0: float, l1: float, l2: float, l3: float, l4: float,
               x1: float, y1: float, yaw1: float, rho: float,
               s: float) -> tuple[float, float, float]:
    """The pose (x, y, yaw) at arc length ``s`` (state units, clipped to the curve) along
    the word from pose 1 (OMPL's ``interpolate`` at ``s`` over the curve's length)."""
    seg = s / rho
    x = 0.0
    y = 0.0
    phi = yaw1
    base = 5 * int(word)
    for i in range(5):
        if seg <= 0.0:
            break
        length = l0 if i == 0 else l1 if i == 1 else l2 if i == 2 else l3 if i == 3 else l4
        turn = TURNS[base + i]
        if turn == 9:
            break
        if length < 0.0:
            v = -seg if -seg > length else length
            seg += v
        else:
            v = seg if seg < length else length
            seg -= v
        if turn == 1:
            x += math.sin(phi + v) - math.sin(phi)
            y += -math.cos(phi + v) + math.cos(phi)
            phi += v
        elif turn == -1:
            x += -math.sin(phi - v) + math.sin(phi)
            y += math.cos(phi - v) - math.cos(phi)
            phi -= v
        else:
            x += v * math.cos(phi)
            y += v * math.sin(phi)
    return x1 + x * rho, y1 + y * rho, phi


def segment(word: float, l0: float, l1: float, l2: float, l3: float, l4: float,
            i: int) -> tuple[int, float]:
    """Segment ``i`` of a word: its turn (+1 left, -1 right, 0 straight, 9 none) and signed
    length (turning radii)."""
    turn = TURNS[5 * int(word) + i] if i < 5 else 9
    length = l0 if i == 0 else l1 if i == 1 else l2 if i == 2 else l3 if i == 3 else l4
    return turn, length


def point_on(turn: int, length: float, xs: float, ys: float, phs: float, rho: float,
             a: float) -> tuple[float, float, float]:
    """The pose at arc length ``a`` (state units, 0 <= a <= |length| rho) along one segment
    of ``turn`` and signed ``length`` (turning radii) that starts at pose (xs, ys, phs)."""
    if turn == 9:
        return xs, ys, phs
    v = a / rho if length >= 0.0 else -a / rho
    if turn == 0:
        return xs + v * rho * math.cos(phs), ys + v * rho * math.sin(phs), phs
    if turn == 1:
        phi = phs + v
        return (xs + rho * (math.sin(phi) - math.sin(phs)),
                ys + rho * (math.cos(phs) - math.cos(phi)), phi)
    phi = phs - v
    return (xs + rho * (math.sin(phs) - math.sin(phi)),
            ys + rho * (math.cos(phi) - math.cos(phs)), phi)


def curve_pose(kind: int, x1: float, y1: float, yaw1: float, x2: float, y2: float,
               yaw2: float, rho: float, t: float) -> tuple[float, float, float]:
    """The pose at fraction ``t`` in [0, 1] of the curve from pose 1 to pose 2 (what OMPL's
    ``interpolate`` gives, yaw not wrapped)."""
    word, l0, l1, l2, l3, l4 = curve_word(kind, x1, y1, yaw1, x2, y2, yaw2, rho)
    total = word_length(l0, l1, l2, l3, l4) * rho
    return pose_along(word, l0, l1, l2, l3, l4, x1, y1, yaw1, rho, t * total)


def curve_length(kind: int, x1: float, y1: float, yaw1: float, x2: float, y2: float,
                 yaw2: float, rho: float) -> float:
    """The curve's length (state units): OMPL's ``distance`` in these spaces."""
    _, l0, l1, l2, l3, l4 = curve_word(kind, x1, y1, yaw1, x2, y2, yaw2, rho)
    return word_length(l0, l1, l2, l3, l4) * rho


#: numba signatures of the functions above, by name (compiled with the kernels).
SIGNATURES = {
    "dubins_mod2pi": "f8(f8)",
    "rs_mod2pi": "f8(f8)",
    "dubins_word": "UniTuple(f8, 6)(f8, f8, f8)",
    "rs_polar": "UniTuple(f8, 2)(f8, f8)",
    "rs_tau_omega": "UniTuple(f8, 2)(f8, f8, f8, f8, f8)",
    "rs_lpsplp": "Tuple((b1, f8, f8, f8))(f8, f8, f8)",
    "rs_lpsprp": "Tuple((b1, f8, f8, f8))(f8, f8, f8)",
    "rs_lprml": "Tuple((b1, f8, f8, f8))(f8, f8, f8)",
    "rs_lprupluMrm": "Tuple((b1, f8, f8, f8))(f8, f8, f8)",
    "rs_lprumlumrp": "Tuple((b1, f8, f8, f8))(f8, f8, f8)",
    "rs_lprmsmlm": "Tuple((b1, f8, f8, f8))(f8, f8, f8)",
    "rs_lprmsmrm": "Tuple((b1, f8, f8, f8))(f8, f8, f8)",
    "rs_lprmslmrp": "Tuple((b1, f8, f8, f8))(f8, f8, f8)",
    "rs_formula": "Tuple((b1, f8, f8, f8))(i8, f8, f8, f8)",
    "rs_lengths": "Tuple((f8, f8, f8, f8, f8, i8))(i8, f8, f8, f8)",
    "reeds_shepp_word": "UniTuple(f8, 6)(f8, f8, f8)",
    "curve_word": "UniTuple(f8, 6)(i8, f8, f8, f8, f8, f8, f8, f8)",
    "word_length": "f8(f8, f8, f8, f8, f8)",
    "pose_along": "UniTuple(f8, 3)(f8, f8, f8, f8, f8, f8, f8, f8, f8, f8, f8)",
    "segment": "Tuple((i8, f8))(f8, f8, f8, f8, f8, f8, i8)",
    "point_on": "UniTuple(f8, 3)(i8, f8, f8, f8, f8, f8, f8)",
    "curve_pose": "UniTuple(f8, 3)(i8, f8, f8, f8, f8, f8, f8, f8, f8)",
    "curve_length": "f8(i8, f8, f8, f8, f8, f8, f8, f8)",
}
