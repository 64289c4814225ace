"""Closed-loop corrections on top of the open-loop gait (the torso state comes from the world).

Signs in the paper's trunk frame (x forward, y left, z up): rcssserver3d's GYR is about the
torso's server axes (x right, y forward, z up), so the pitch rate about +y_paper is −GYR.x and the
roll rate about +x_paper is GYR.y (:func:`agent.world.imu.body_rates`). Raising θ5 (ankle pitch)
leans the shank back, raising θ6 (ankle roll) or the stance hip roll θ2 leans the body to the left;
each correction opposes the measured rate or tilt.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from agent.world import World
from agent.world.imu import body_rates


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
    trim_threshold: float = math.radians(2.0)  # scripted walks: heading error that gets trimmed
    trim_max: float = 0.0  # trims (pairs of steps in place) at most; 0: none
    max_correction: float = math.radians(10.0)
    fall_angle: float = math.radians(50.0)

    @staticmethod
    def from_settings(section: Mapping[str, float]) -> BalanceGains:
        return BalanceGains(**{k: float(v) for k, v in section.items()})


class Balance:
    """Gyro and tilt feedback to ankle pitch/roll and hip roll targets (paper convention)."""

    def __init__(self, gains: BalanceGains) -> None:
        self.g = gains
        self._pitch0: float | None = None
        self._roll0: float | None = None

    def reference(self, world: World) -> None:
        """Take the world's filtered tilt as the upright reference (after standing still)."""
        if world.imu.tilt_lp is not None:
            self._pitch0, self._roll0 = world.imu.tilt_lp

    def damping(self, world: World, support: str) -> tuple[list[float], list[float]]:
        """Additive joint *velocities* dθ1..dθ6/dt (rad/s, paper convention) against the torso's
        rates: applied at the velocity level they skip the P law's lag (only the 2-cycle latency)."""
        g = self.g
        pitch_rate, roll_rate = body_rates(world.p)
        return _legs(g.damp_roll_hip * roll_rate, g.damp_pitch_ankle * pitch_rate,
                     g.damp_roll_ankle * roll_rate, support, 2.0)

    def corrections(self, world: World, support: str) -> tuple[list[float], list[float]]:
        """Additive Δθ1..θ6 (rad) for the right and the left leg."""
        g = self.g
        pitch_rate, roll_rate = body_rates(world.p)
        pitch_err = roll_err = 0.0
        lp = world.imu.tilt_lp
        if lp is not None and self._pitch0 is not None and self._roll0 is not None:
            pitch_err = lp[0] - self._pitch0
            roll_err = lp[1] - self._roll0
        return _legs(g.gyro_roll_hip * roll_rate + g.tilt_roll_hip * roll_err,
                     g.gyro_pitch_ankle * pitch_rate + g.tilt_pitch_ankle * pitch_err,
                     g.gyro_roll_ankle * roll_rate, support, g.max_correction)


def _legs(hip_roll: float, ankle_pitch: float, ankle_roll: float, support: str,
          limit: float) -> tuple[list[float], list[float]]:
    """Per-leg θ1..θ6 vectors: ankle terms on both legs, the hip roll on the stance leg(s)."""
    h, a5, a6 = (max(-limit, min(limit, v)) for v in (hip_roll, ankle_pitch, ankle_roll))
    out = []
    for leg in ("right", "left"):
        out.append([0.0, h if support in (leg, "double") else 0.0, 0.0, 0.0, a5, a6])
    return out[0], out[1]
