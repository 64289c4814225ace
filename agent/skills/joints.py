"""Joint position control: target angles → clipped hinge velocities (the server has no servo)."""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping

from agent.model import JointSpec, joint_specs
from agent.skills.action import Action

log = logging.getLogger(__name__)


def p_velocity(spec: JointSpec, target: float, angle: float, gain: float) -> float:
    """The P law of every joint command: ``gain * (clip(target) - angle)`` (rad/s, unclipped)."""
    return gain * (spec.clip_angle(target) - angle)


class JointController:
    """P law ``v = gain * (clip(target) - angle)``, clipped to each joint's max speed.

    Targets and angles are radians keyed by perceptor name (``'rlj3'``); the result is keyed by
    effector name (``'rle3'``) in rad/s. A non-finite target, angle or gain never reaches the
    socket: that joint gets 0 rad/s (it holds where it is) and a warning is logged.
    """

    def __init__(self, robot_type: int = 0, gain: float = 5.0) -> None:
        self.specs: Mapping[str, JointSpec] = joint_specs(robot_type)
        self.robot_type = robot_type
        self.gain = gain
        self.held = 0  # how many times a joint was held because of a non-finite value

    @property
    def gain(self) -> float:
        """Proportional gain in 1/s."""
        return self._gain

    @gain.setter
    def gain(self, value: float) -> None:
        value = float(value)
        if not math.isfinite(value) or value < 0:
            raise ValueError(f"gain must be finite and >= 0, got {value!r}")
        self._gain = value

    def velocities(
        self,
        targets: Mapping[str, float],
        angles: Mapping[str, float],
        gains: Mapping[str, float] | None = None,
    ) -> dict[str, float]:
        """{effector: rad/s} for every joint in ``targets`` (``gains`` overrides per joint)."""
        out: dict[str, float] = {}
        specs = self.specs
        for name, target in targets.items():
            spec = specs.get(name)
            if spec is None:
                raise ValueError(f"no joint {name!r} on robot type {self.robot_type}")
            angle = angles.get(name)
            k = self._gain if gains is None else gains.get(name, self._gain)
            try:
                ok = math.isfinite(target) and angle is not None and math.isfinite(angle)
                ok = ok and math.isfinite(k)
            except TypeError:
                ok = False
            if not ok:
                self.held += 1
                log.warning(
                    "holding %s: target %r, angle %r, gain %r (not finite)", name, target, angle, k
                )
                out[spec.effector] = 0.0
                continue
            out[spec.effector] = spec.clip_speed(p_velocity(spec, target, angle, k))  # type: ignore[arg-type]
        return out

    def action(
        self,
        targets: Mapping[str, float],
        angles: Mapping[str, float],
        gains: Mapping[str, float] | None = None,
    ) -> Action:
        """:meth:`velocities` as an :class:`Action`."""
        return Action(self.velocities(targets, angles, gains))

    def hold_all(self) -> Action:
        """Zero velocity for every joint (velocities persist on the server until replaced)."""
        return Action({s.effector: 0.0 for s in self.specs.values()})
