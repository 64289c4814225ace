"""A planar pose on the ground (x, y, yaw): footsteps, swing targets and the trunk's start frame."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Pose:
    """Planar pose on the ground: x, y (m) and yaw (rad), world frame."""

    x: float
    y: float
    yaw: float

    def compose(self, dx: float, dy: float, dyaw: float = 0.0) -> Pose:
        """This pose moved by (dx, dy) expressed in its own frame, then turned by dyaw."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return Pose(self.x + c * dx - s * dy, self.y + s * dx + c * dy, self.yaw + dyaw)

    def point(self, dx: float, dy: float) -> tuple[float, float]:
        """World coordinates of a point (dx, dy) given in this pose's frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (self.x + c * dx - s * dy, self.y + s * dx + c * dy)

    def relative(self, other: Pose) -> Pose:
        """``other`` expressed in this pose's frame (yaw difference wrapped to (-π, π])."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        dx, dy = other.x - self.x, other.y - self.y
        d = other.yaw - self.yaw
        return Pose(c * dx + s * dy, -s * dx + c * dy, math.atan2(math.sin(d), math.cos(d)))
