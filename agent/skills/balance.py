"""Closed-loop corrections on top of the open-loop gait, and fall detection.

Signs in the paper's trunk frame (x forward, y left, z up): rcssserver3d's GYR is about the
torso's server axes (x right, y forward, z up), so the pitch rate about +y_paper is −GYR.x and the
roll rate about +x_paper is GYR.y. Raising θ5 (ankle pitch) leans the shank back, raising θ6
(ankle roll) or the stance hip roll θ2 leans the body to the left; each correction opposes the
measured rate or tilt.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from agent.perception import Perception


@dataclass(frozen=True, slots=True)
class BalanceGains:
    """Gains of :class:`Balance` (rad per rad/s for gyro terms, rad per rad for tilt terms)."""

    gyro_pitch_ankle: float = 0.05
    gyro_roll_ankle: float = 0.04
    gyro_roll_hip: float = 0.02
    tilt_pitch_ankle: float = 0.3
    tilt_roll_hip: float = 0.3
    damp_pitch_ankle: float = 0.0
    damp_roll_ankle: float = 0.0
    damp_roll_hip: float = 0.0
    heading_gain: float = 0.0
    max_correction: float = math.radians(10.0)
    fall_angle: float = math.radians(50.0)

    @staticmethod
    def from_settings(section: Mapping[str, float]) -> BalanceGains:
        return BalanceGains(**{k: float(v) for k, v in section.items()})


def torso_tilt(p: Perception) -> tuple[float, float] | None:
    """(pitch, roll) of the torso from the accelerometer (paper signs: pitch > 0 leans forward)."""
    if p.accel is None:
        return None
    ax, ay, az = p.accel.vector  # server torso frame: x right, y forward; (0, 0, +g) upright
    if not all(math.isfinite(v) for v in (ax, ay, az)) or ax * ax + ay * ay + az * az < 1.0:
        return None
    # leaning forward tips the torso's forward axis (+y) down, so the reading's y turns negative
    return math.atan2(-ay, az), math.atan2(-ax, az)


class Balance:
    """Gyro and tilt feedback to ankle pitch/roll and hip roll targets (paper convention)."""

    def __init__(self, gains: BalanceGains) -> None:
        self.g = gains
        self._pitch0: float | None = None
        self._roll0: float | None = None
        self._tilt_lp: tuple[float, float] | None = None

    def reference(self, p: Perception) -> None:
        """Take the current (filtered) tilt as the upright reference (after standing still)."""
        if self._tilt_lp is not None:
            self._pitch0, self._roll0 = self._tilt_lp

    def observe(self, p: Perception) -> None:
        t = torso_tilt(p)
        if t is None:
            return
        if self._tilt_lp is None:
            self._tilt_lp = t
        else:
            a = 0.2  # low-pass: ACC is a finite difference, noisy on every foot impact
            self._tilt_lp = (self._tilt_lp[0] + a * (t[0] - self._tilt_lp[0]),
                             self._tilt_lp[1] + a * (t[1] - self._tilt_lp[1]))

    def damping(self, p: Perception, support: str) -> tuple[list[float], list[float]]:
        """Additive joint *velocities* dθ1..dθ6/dt (rad/s, paper convention) against the torso's
        rates: applied at the velocity level they skip the P law's lag (only the 2-cycle latency)."""
        g = self.g
        pitch_rate, roll_rate = _rates(p)
        return _legs(g.damp_roll_hip * roll_rate, g.damp_pitch_ankle * pitch_rate,
                     g.damp_roll_ankle * roll_rate, support, 2.0)

    def corrections(self, p: Perception, support: str) -> tuple[list[float], list[float]]:
        """Additive Δθ1..θ6 (rad) for the right and the left leg."""
        g = self.g
        pitch_rate, roll_rate = _rates(p)
        pitch_err = roll_err = 0.0
        if self._tilt_lp is not None and self._pitch0 is not None and self._roll0 is not None:
            pitch_err = self._tilt_lp[0] - self._pitch0
            roll_err = self._tilt_lp[1] - self._roll0
        return _legs(g.gyro_roll_hip * roll_rate + g.tilt_roll_hip * roll_err,
                     g.gyro_pitch_ankle * pitch_rate + g.tilt_pitch_ankle * pitch_err,
                     g.gyro_roll_ankle * roll_rate, support, g.max_correction)


def _rates(p: Perception) -> tuple[float, float]:
    """(pitch rate, roll rate) of the torso in paper signs, 0 without a gyro."""
    if p.gyro is None:
        return 0.0, 0.0
    gx, gy, _ = p.gyro.rad_s
    return -gx, gy


def _legs(hip_roll: float, ankle_pitch: float, ankle_roll: float, support: str,
          limit: float) -> tuple[list[float], list[float]]:
    """Per-leg θ1..θ6 vectors: ankle terms on both legs, the hip roll on the stance leg(s)."""
    h, a5, a6 = (max(-limit, min(limit, v)) for v in (hip_roll, ankle_pitch, ankle_roll))
    out = []
    for leg in ("right", "left"):
        out.append([0.0, h if support in (leg, "double") else 0.0, 0.0, 0.0, a5, a6])
    return out[0], out[1]


class FallDetector:
    """Fallen when the accelerometer's tilt exceeds ``fall_angle`` for several cycles."""

    def __init__(self, fall_angle: float, cycles: int = 5) -> None:
        self.fall_angle = fall_angle
        self.cycles = cycles
        self._count = 0
        self.side: str | None = None  # "front" or "back" once fallen

    @property
    def fallen(self) -> bool:
        return self.side is not None

    def update(self, p: Perception) -> bool:
        t = torso_tilt(p)
        if t is None:
            return self.fallen
        pitch, roll = t
        tilt = math.acos(max(-1.0, min(1.0, math.cos(pitch) * math.cos(roll))))
        self._count = self._count + 1 if tilt > self.fall_angle else 0
        if self._count >= self.cycles:
            self.side = "front" if pitch > 0 else "back"
        elif self._count == 0:
            self.side = None
        return self.fallen
