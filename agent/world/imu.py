"""Torso state from the inertial sensors: tilt (accelerometer), its low-pass, heading (gyro).

Signs in the paper's trunk frame (x forward, y left, z up): rcssserver3d's ACC and GYR are about
the torso's server axes (x right, y forward, z up). Leaning forward tips the forward axis (+y)
down, so the accelerometer's y reading turns negative.
"""

from __future__ import annotations

import math
from collections import deque

from agent.comm.perception import Perception

CYCLE = 0.02
TILT_LOW_PASS = 0.2  # per cycle: ACC is a finite difference, noisy on every foot impact
#: per cycle, for the world's vertical in :attr:`Imu.heading`: slow (~1 s), so the sway
#: accelerations of walking (in step with the roll and pitch rates) do not leak in as a drift
UP_LOW_PASS = 0.02
HEADING_WINDOW = 24  # cycles (two steps): the yaw swings within each step
ACC_WINDOW = 10  # cycles of ACC readings kept for "which side does it lie on"


def torso_tilt(p: Perception) -> tuple[float, float] | None:
    """(pitch, roll) of the torso from the accelerometer (paper signs: pitch > 0 leans forward)."""
    if p.accel is None:
        return None
    ax, ay, az = p.accel.vector  # server torso frame: x right, y forward; (0, 0, +g) upright
    if not all(math.isfinite(v) for v in (ax, ay, az)) or ax * ax + ay * ay + az * az < 1.0:
        return None
    return math.atan2(-ay, az), math.atan2(-ax, az)


def body_rates(p: Perception) -> tuple[float, float]:
    """(pitch rate, roll rate) of the torso in paper signs, 0 without a gyro."""
    if p.gyro is None:
        return 0.0, 0.0
    gx, gy, _ = p.gyro.rad_s
    return -gx, gy


def lying_on(acc: deque[tuple[float, float, float]] | tuple[tuple[float, float, float], ...],
             min_tilt: float) -> str | None:
    """'front' or 'back' if the mean of the ACC readings tilts more than ``min_tilt`` (rad)."""
    if not acc:
        return None
    ax, ay, az = (sum(v[i] for v in acc) / len(acc) for i in range(3))
    g = math.sqrt(ax * ax + ay * ay + az * az)
    if not math.isfinite(g) or g < 1.0 or az / g > math.cos(min_tilt):
        return None
    return "front" if ay < 0 else "back"  # lying on the front turns the forward axis (+y) down


class Imu:
    """Filtered torso tilt, the gyro heading since :meth:`zero_heading`, the last ACC readings."""

    def __init__(self) -> None:
        self.tilt: tuple[float, float] | None = None  # this cycle's (pitch, roll), None if unknown
        self.tilt_lp: tuple[float, float] | None = None  # low-passed (pitch, roll)
        self.yaw = 0.0  # torso yaw integrated from the gyro since zero_heading (rad)
        #: the same about the world vertical (the torso's z rate alone is cos η short when the
        #: trunk is pitched by η): what a scripted walk's heading trim compares with its plan
        self.heading = 0.0
        self._up: tuple[float, float, float] | None = None  # slow ACC direction: world up, torso axes
        self._yaws: deque[float] = deque(maxlen=HEADING_WINDOW)
        self.acc: deque[tuple[float, float, float]] = deque(maxlen=ACC_WINDOW)
        #: :attr:`mean_yaw` before this cycle's gyro reading (what the heading hold acts on: it
        #: is read when the walk queues its next gait frame, ahead of this cycle's sample)
        self.mean_yaw_before = 0.0

    def update(self, p: Perception) -> None:
        """Fold in one perception (called once per cycle by the world)."""
        if p.accel is not None:
            self.acc.append(p.accel.vector)
            self._fold_up(p.accel.vector)
        t = self.tilt = torso_tilt(p)
        if t is not None:
            lp = self.tilt_lp
            a = TILT_LOW_PASS
            self.tilt_lp = t if lp is None else (lp[0] + a * (t[0] - lp[0]), lp[1] + a * (t[1] - lp[1]))
        self.mean_yaw_before = self.mean_yaw
        self._integrate(p)

    def _fold_up(self, v: tuple[float, float, float]) -> None:
        n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
        if not math.isfinite(n) or n < 1.0:
            return
        u = (v[0] / n, v[1] / n, v[2] / n)
        lp, a = self._up, UP_LOW_PASS
        self._up = u if lp is None else (lp[0] + a * (u[0] - lp[0]), lp[1] + a * (u[1] - lp[1]),
                                         lp[2] + a * (u[2] - lp[2]))

    def _integrate(self, p: Perception) -> None:
        if p.gyro is not None:
            g = p.gyro.rad_s
            self.yaw += g[2] * CYCLE
            self._yaws.append(self.yaw)
            u = self._up
            n = math.sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) if u is not None else 0.0
            rate = (g[0] * u[0] + g[1] * u[1] + g[2] * u[2]) / n if u is not None and n > 0.5 else g[2]
            self.heading += rate * CYCLE

    def zero_heading(self, p: Perception) -> None:
        """Start the heading at 0 with this cycle's gyro reading (the yaw of a walk)."""
        self.yaw = self.mean_yaw_before = self.heading = 0.0
        self._yaws.clear()
        self._integrate(p)

    @property
    def mean_yaw(self) -> float:
        """Gyro yaw averaged over the last two steps (0.48 s), free of the per-step swing."""
        return sum(self._yaws) / len(self._yaws) if self._yaws else self.yaw

    def lying_on(self, min_tilt: float) -> str | None:
        """'front' or 'back' if the last ACC readings' mean tilts more than ``min_tilt``."""
        return lying_on(self.acc, min_tilt)
