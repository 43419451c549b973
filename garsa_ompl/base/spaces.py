"""What the motions of an OMPL state space look like, for the compiled kernels.

A RealVector(2) or SE2 motion is a straight segment in (x, y) (SE2 turns its yaw on the way);
a Dubins or Reeds-Shepp motion is that space's shortest curve of its turning radius, which
:mod:`garsa_ompl.field.curves` computes in closed form. :class:`Motions` reads the one from
the space once, so that the validator, the objective and the path's samples walk the same
curve, OMPL's own, without calling ``space.interpolate`` per sample.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from ompl import base as ob

from ..errors import ParameterError
from ..field import curves, kernels


@dataclass(frozen=True)
class Motions:
    """How a space's motions run: ``kind`` is None for straight motions, else
    ``curves.DUBINS`` or ``curves.REEDS_SHEPP`` with turning radius ``rho`` (state units)."""

    kind: int | None
    rho: float = 0.0

    @classmethod
    def of(cls, space: Any) -> Motions:
        """The motions of ``space`` (RealVector, SE2, Dubins or Reeds-Shepp). The turning
        radius is read off the space itself: its curves scale with it, so the distance
        between two poses at the origin divided by the same distance at radius 1 is it."""
        if isinstance(space, ob.DubinsStateSpace):
            kind = curves.DUBINS
        elif isinstance(space, ob.ReedsSheppStateSpace):
            kind = curves.REEDS_SHEPP
        else:
            return cls(None)
        a, b = space.allocState(), space.allocState()  # Python owns them: never freed here
        a.setXY(0.0, 0.0)
        a.setYaw(0.0)
        b.setXY(0.0, 0.0)
        b.setYaw(0.5 * math.pi)  # a quarter turn on the spot: a few turning radii long
        unit_length = curves.curve_length(kind, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5 * math.pi, 1.0)
        rho = float(space.distance(a, b)) / unit_length
        del a, b
        if not (rho > 0.0 and math.isfinite(rho)):
            raise ParameterError(f"the space's turning radius must be positive, got {rho!r}")
        return cls(kind, rho)

    @property
    def curved(self) -> bool:
        """Whether motions are curves (Dubins, Reeds-Shepp) rather than straight segments."""
        return self.kind is not None

    def pose(self, p1: tuple[float, float, float], p2: tuple[float, float, float],
             t: float) -> tuple[float, float, float]:
        """The pose (x, y, yaw; state units, rad) at fraction ``t`` of the motion."""
        if self.kind is None:
            return (p1[0] + (p2[0] - p1[0]) * t, p1[1] + (p2[1] - p1[1]) * t,
                    p1[2] + math.remainder(p2[2] - p1[2], 2 * math.pi) * t)
        return kernels.fast.curve_pose(self.kind, *p1, *p2, self.rho, float(t))

    def length(self, p1: tuple[float, float, float], p2: tuple[float, float, float]) -> float:
        """The motion's length in (x, y) (state units)."""
        if self.kind is None:
            return math.hypot(p2[0] - p1[0], p2[1] - p1[1])
        return float(kernels.fast.curve_length(self.kind, *p1, *p2, self.rho))

    def sample(self, poses: np.ndarray, step: float) -> np.ndarray:
        """Points (n, 2) along the motions between consecutive ``poses`` (m, 3: x, y, yaw)
        at most ``step`` apart along each, every pose included (state units)."""
        poses = np.asarray(poses, float)
        out = [poses[:1, :2]]
        for p1, p2 in zip(poses[:-1], poses[1:], strict=True):
            a = (float(p1[0]), float(p1[1]), float(p1[2]))
            b = (float(p2[0]), float(p2[1]), float(p2[2]))
            n = max(1, math.ceil(self.length(a, b) / step))
            pts = [self.pose(a, b, i / n)[:2] for i in range(1, n)]
            pts.append((b[0], b[1]))
            out.append(np.asarray(pts, float).reshape(-1, 2))
        return np.concatenate(out)


def pose_of(state: Any) -> tuple[float, float, float]:
    """(x, y, yaw) of an SE2-like state (state units, rad)."""
    return state.getX(), state.getY(), state.getYaw()


def set_pose(state: Any, x: float, y: float, yaw: float) -> None:
    """Write (x, y, yaw) into an SE2-like state, the yaw wrapped into OMPL's [-pi, pi)."""
    state.setXY(float(x), float(y))
    state.setYaw(float((yaw + math.pi) % (2.0 * math.pi) - math.pi))
