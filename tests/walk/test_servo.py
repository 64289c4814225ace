"""The latency-compensated servo: speed limits joint by joint, or a whole leg slowed as one."""

from __future__ import annotations

import re

import pytest

from agent.model import joint_specs
from agent.skills.motion import CYCLE, Servo

SPECS = dict(joint_specs(2))  # type 2: ankle pitch 8.8, roll 3.5, others 6.14 rad/s


def _sent(cmds: str) -> dict[str, float]:
    by_effector = {s.effector: s.perceptor for s in SPECS.values()}
    return {by_effector[e]: float(v) for e, v in re.findall(r"\((\w+) (\S+)\)", cmds)}


def _demand(servo: Servo, wanted: dict[str, float]) -> dict[str, float]:
    """Velocities sent when each joint at 0 is asked for ``wanted`` rad/s (a target one cycle of that
    velocity away, no feed-forward)."""
    target = {n: 0.0 for n in SPECS}
    target.update({n: v * CYCLE for n, v in wanted.items()})
    return _sent(servo.action({n: 0.0 for n in SPECS}, target, target).encode())


@pytest.mark.parametrize("scale", [False, True])
def test_a_saturated_leg_joint_is_clipped_alone_or_slows_its_leg(scale: bool) -> None:
    wanted = {"rlj3": 2.0 * SPECS["rlj3"].max_speed, "rlj4": -3.0, "rlj6": 1.0, "llj3": 1.0, "raj1": 20.0}
    sent = _demand(Servo(2, gain=1 / CYCLE, feed_forward=False, scale_legs=scale), wanted)
    assert sent["rlj3"] == pytest.approx(SPECS["rlj3"].max_speed, rel=1e-3)
    k = 0.5 if scale else 1.0  # the right leg as one: every joint at half the asked speed
    assert sent["rlj4"] == pytest.approx(-3.0 * k, rel=1e-3)
    assert sent["rlj6"] == pytest.approx(1.0 * k, rel=1e-3)
    assert sent["llj3"] == pytest.approx(1.0, rel=1e-3)  # the other leg is within its limits
    assert sent["raj1"] == pytest.approx(SPECS["raj1"].max_speed, rel=1e-3)  # arms: clipped alone


def test_scaling_uses_each_joints_own_limit() -> None:
    """Type 2's ankle roll saturates first: 5 rad/s asked of a 3.47 rad/s joint slows the leg."""
    roll_max = SPECS["llj6"].max_speed
    sent = _demand(Servo(2, gain=1 / CYCLE, feed_forward=False, scale_legs=True), {"llj6": 5.0, "llj5": 5.0})
    assert sent["llj6"] == pytest.approx(roll_max, rel=1e-3)
    assert sent["llj5"] == pytest.approx(roll_max, rel=1e-3)  # 8.8 rad/s allowed, slowed with the leg
