"""Fall state: fallen once the accelerometer's tilt exceeds an angle for several cycles."""

from __future__ import annotations

import math


class FallDetector:
    """Fallen when the tilt exceeds ``fall_angle`` (rad) for ``cycles`` cycles in a row."""

    def __init__(self, fall_angle: float = math.radians(50.0), cycles: int = 5) -> None:
        self.fall_angle = fall_angle
        self.cycles = cycles
        self._count = 0
        self.side: str | None = None  # "front" or "back" once fallen

    @property
    def fallen(self) -> bool:
        return self.side is not None

    def update(self, tilt: tuple[float, float] | None) -> bool:
        """Fold in this cycle's (pitch, roll) tilt (None: unknown, the state is kept)."""
        if tilt is None:
            return self.fallen
        pitch, roll = tilt
        t = math.acos(max(-1.0, min(1.0, math.cos(pitch) * math.cos(roll))))
        self._count = self._count + 1 if t > self.fall_angle else 0
        if self._count >= self.cycles:
            self.side = "front" if pitch > 0 else "back"
        elif self._count == 0:
            self.side = None
        return self.fallen
