"""What the agent knows: the last perception, the torso's IMU state, the fall state, the field,
its own pose on the field and the ball (localisation).

The runtime updates one :class:`World` per cycle before any skill runs; skills read it. Later:
the other players.
"""

from __future__ import annotations

import math

from agent.comm.perception import Perception
from agent.world.fall import FallDetector
from agent.world.field import Field, field
from agent.world.imu import Imu, body_rates, lying_on, torso_tilt
from agent.world.localisation import Localisation, Pose2D


class World:
    """State estimates of one robot, updated once per cycle from its perception."""

    def __init__(self, robot_type: int = 0, fall_angle: float = math.radians(50.0)) -> None:
        self.robot_type = robot_type
        self.perception: Perception | None = None
        self.imu = Imu()
        self.fall = FallDetector(fall_angle)
        self.field: Field = field()
        self.localisation = Localisation(self.field)
        self.side: str | None = None  # "left" / "right" once the server said so
        self.cycles = 0

    def update(self, p: Perception) -> None:
        """Fold in this cycle's perception."""
        self.perception = p
        self.imu.update(p)
        self.fall.update(self.imu.tilt)
        side = p.game_state.side if p.game_state is not None else None
        if side is not None and side != self.side:
            self.side = side
            self.localisation.set_side(side, self.field)
        self.localisation.update(p)
        self.cycles += 1

    @property
    def p(self) -> Perception:
        """This cycle's perception (the world must have been updated once)."""
        if self.perception is None:
            raise RuntimeError("the world has seen no perception yet")
        return self.perception


__all__ = ["FallDetector", "Field", "Imu", "Localisation", "Pose2D", "World", "body_rates", "field", "lying_on",
           "torso_tilt"]
