"""Latency-compensated joint servo.

rcssserver3d applies a velocity sent in reply to perception N during the physics step that
perception N+2 reports (fixtures, measurements/latency_*.json). So the command for this cycle
must bring the joint from where it *will be* after the already-sent command to the target two
cycles ahead: a P law on the predicted error plus the target's own velocity (feed-forward),
v = g (T − q̂) + (1 − gΔ)(T − T⁻)/Δ, with q̂ = q + v_sent Δ; at g = 1/Δ this is dead-beat.
Limits, max speeds and the NaN guard are those of :mod:`agent.skills.joints`.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping

from agent.skills.action import Action
from agent.skills.joints import JointController, p_velocity

CYCLE = 0.02
log = logging.getLogger(__name__)


def smooth_step(s: float) -> float:
    """0 → 1 over s in [0, 1] with zero slope at both ends (cosine), clamped outside."""
    s = min(1.0, max(0.0, s))
    return 0.5 - 0.5 * math.cos(math.pi * s)


LEGS = ("rlj", "llj")  # perceptor prefixes of the two legs' joints


class Servo:
    """Target angles two cycles ahead → joint velocities; remembers the velocity already sent.

    A velocity beyond a joint's max speed is clipped joint by joint, or, with ``scale_legs``, the
    whole leg is slowed by the same factor so that its joint-space direction (and so the foot's
    orientation along the path) is kept when one joint saturates: robot types whose leg joints
    have different max speeds (type 2: ankle pitch 8.8, roll 3.5 rad/s) walk faster that way."""

    def __init__(self, robot_type: int = 0, gain: float = 7.5, feed_forward: bool = True,
                 scale_legs: bool = False) -> None:
        self.ctrl = JointController(robot_type, gain)  # gain (1/s), joint specs, hold-all
        self.feed_forward = feed_forward
        self.scale_legs = scale_legs
        self._legs = tuple(tuple(n for n in self.ctrl.specs if n.startswith(p)) for p in LEGS)
        self._sent: dict[str, float] = {}  # perceptor → rad/s sent last cycle
        self.held = 0

    def reset(self) -> None:
        """Forget the last command (e.g. after a stop or a fall)."""
        self._sent.clear()

    def action(self, angles: Mapping[str, float], target: Mapping[str, float],
               target_before: Mapping[str, float] | None = None,
               extra: Mapping[str, float] | None = None) -> Action:
        """Joint velocities driving each joint to ``target`` (at N+2; ``target_before`` at N+1).

        ``extra`` adds velocities (rad/s) by perceptor name, e.g. balance damping."""
        g = self.ctrl.gain
        k_ff = max(0.0, 1.0 - g * CYCLE) / CYCLE if self.feed_forward else 0.0
        specs = self.ctrl.specs
        wanted: dict[str, float] = {}
        for name, t in target.items():
            spec = specs[name]
            q = angles.get(name)
            t0 = target_before.get(name, t) if target_before is not None else t
            if not (math.isfinite(t) and math.isfinite(t0) and q is not None and math.isfinite(q)):
                self.held += 1
                log.warning("holding %s: target %r, angle %r (not finite)", name, t, q)
                v = 0.0
            else:
                predicted = q + self._sent.get(name, 0.0) * CYCLE
                v = p_velocity(spec, t, predicted, g) + k_ff * (spec.clip_angle(t) - spec.clip_angle(t0))
                if extra is not None:
                    dv = extra.get(name, 0.0)
                    v += dv if math.isfinite(dv) else 0.0
            wanted[name] = v
        if self.scale_legs:
            for leg in self._legs:
                over = max((abs(wanted[n]) / specs[n].max_speed for n in leg if n in wanted), default=0.0)
                if over > 1.0:
                    for n in leg:
                        if n in wanted:
                            wanted[n] /= over
        out: dict[str, float] = {}
        sent: dict[str, float] = {}
        for name, v in wanted.items():
            spec = specs[name]
            v = spec.clip_speed(v)
            sent[name] = v
            out[spec.effector] = v
        self._sent = sent
        return Action(out)
