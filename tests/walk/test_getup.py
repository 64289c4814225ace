"""The NAO gets up from its front and from its back on the embedded simulator.

The robot crouches, is beamed, and is tipped over by its ankle pitch joints; as soon as the fall
detector reports the fall, :class:`GetUp` takes over for that side (it waits until the robot lies
still, then plays the key frames). Success: for one second after the motion the torso stays
upright (up-z ≥ 0.9 from the ground truth, the fall detector not fallen) and still, all within
5 s of simulated time from the detection.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import pytest

import mjsim
from agent.comm.connection import Connection
from agent.model import joint_specs
from agent.runtime import Player
from agent.settings import load_settings
from agent.skills.action import Action
from agent.skills.getup import GetUp, KeyFrame, crouch_pose, sequence
from agent.skills.motion import CYCLE, Servo
from agent.world import World

UPRIGHT = 0.9  # world z of the torso's up axis
# Tolerances are at least twice the worst value measured on mujoco 4.0.1 and 4.1.0 over 18 falls
# per type and side (3 beam seeds, 3 tip angles, 2 headings): up-z ≥ 0.983 (0.9 allows 2.5x that
# tilt); torso moved in the second after the motion ≤ 1.1 cm for most (STILL), 3.7 cm for type 1
# from the back, 8.0 cm for type 3 (long legs: it sways, upright and decaying, for about 2 s).
STILL = 0.03  # m the torso may move while standing (it rocks a little after the push up)
STILL_BY = {(1, "back"): 0.075, (3, "front"): 0.17, (3, "back"): 0.17}
STAND = 1.0  # s standing after the motion
LIMIT = 5.0  # s of simulated time for get-up and standing


def _up_z(srv: mjsim.ServerHandle) -> float:
    return srv.snapshot().robots[0].torso_rot[2][2]


def _leg_bend(robot_type: int) -> float:
    return float(load_settings(robot_type)["gait.leg_bend"])


def _fall(player: Player, robot_type: int, side: str) -> None:
    """Crouch, beam, tip over on ``side`` by driving the ankle pitch joints until the fall
    detector reports the fall (the robot is still falling then, as after a fall while walking)."""
    servo = Servo(robot_type)
    pose = crouch_pose(robot_type, _leg_bend(robot_type))

    def hold(w: World) -> Action:
        return servo.action(w.p.joints, pose, pose)

    player.run(hold, 40)
    player.step(Action(hold(player.world).joints, beam=(-1.0, 0.0, 0.0)))
    player.run(hold, 25)
    tip = dict(pose)
    tip["rlj5"] = tip["llj5"] = math.radians(75.0 if side == "front" else -45.0)
    player.run(lambda w: None if w.fall.fallen else servo.action(w.p.joints, tip, tip), 100)
    if not player.world.fall.fallen:
        raise AssertionError("tipping the ankles did not make the robot fall")


def _get_up(port: int, srv: mjsim.ServerHandle, robot_type: int, side: str,
            frames: tuple[KeyFrame, ...] | None = None, attempts: int = 1) -> None:
    conn = Connection("127.0.0.1", port, sync_mode=True)
    try:
        player = Player(conn, World(robot_type))
        player.join(robot_type, 1, "getup")
        _fall(player, robot_type, side)
        fall = player.world.fall
        assert fall.side == side, f"tipping over left the robot on its {fall.side}, not its {side}"
        assert _up_z(srv) < 0.7, "the robot does not fall"
        gu = GetUp(robot_type, side, frames=frames, leg_bend=_leg_bend(robot_type))
        t0 = player.perception.time or 0.0
        cycles = 0
        while not gu.done:
            player.step(gu.act(player.world))
            cycles += 1
            assert cycles * CYCLE <= LIMIT, "the motion does not end"
        start = srv.snapshot().robots[0].torso_pos
        worst = 1.0
        for _ in range(round(STAND / CYCLE)):
            player.step(gu.act(player.world))  # holds the final crouch pose
            worst = min(worst, _up_z(srv))
            assert not fall.fallen, f"fell on its {fall.side} after getting up"
        end = srv.snapshot().robots[0].torso_pos
        moved = math.dist(start[:2], end[:2])
        total = (player.perception.time or 0.0) - t0
        print(f"\nget-up from the {side}, type {robot_type}: {gu.settle_cycles * CYCLE:.2f} s to lie still, "
              f"motion {gu.duration:.2f} s, upright and standing {total:.2f} s after the fall was detected "
              f"(up-z ≥ {worst:.3f}, moved {moved * 100:.1f} cm)")
        assert worst >= UPRIGHT, f"torso not upright while standing: up-z {worst:.3f}"
        tol = STILL_BY.get((robot_type, side), STILL)
        assert moved <= tol, f"not standing still: the torso moved {moved * 100:.1f} cm"
        assert total <= LIMIT + 1e-6, f"took {total:.2f} s of simulated time"
        assert gu.final == pytest.approx(crouch_pose(robot_type, _leg_bend(robot_type)))
        assert gu.attempts == attempts
    finally:
        conn.close()


@pytest.fixture
def server() -> Iterator[mjsim.ServerHandle]:
    with mjsim.start_server(sync=True, seed=0) as srv:
        yield srv


FRONT_TYPES = [0, 1, 2, 3, 4]
BACK_TYPES = [0, 1, 2, 4]


@pytest.mark.parametrize("robot_type", FRONT_TYPES)
def test_get_up_from_front(server: mjsim.ServerHandle, robot_type: int) -> None:
    _get_up(server.agent_port, server, robot_type, "front")


@pytest.mark.parametrize("robot_type", BACK_TYPES)
def test_get_up_from_back(server: mjsim.ServerHandle, robot_type: int) -> None:
    _get_up(server.agent_port, server, robot_type, "back")


def test_type3_gets_up_from_back(server: mjsim.ServerHandle) -> None:
    """Type 3 has its own back get-up; it sways (several cm) in the second after the motion."""
    _get_up(server.agent_port, server, 3, "back")


def test_retry_after_a_failed_attempt(server: mjsim.ServerHandle) -> None:
    """A first attempt that only crouches leaves the robot lying: GetUp starts again for the side
    the accelerometer reports and then stands up."""
    _get_up(server.agent_port, server, 0, "front", frames=(KeyFrame(0.2, crouch=True),), attempts=2)


def test_sequences_are_well_formed() -> None:
    """Positive durations, the crouch at the end, every target strictly inside the joint limits
    (a joint at or beyond its stop ignores new velocities, PROTOCOL.md §6.1)."""
    for robot_type in range(5):
        specs = joint_specs(robot_type)
        for side in ("front", "back"):
            seq = sequence(side, robot_type)
            assert seq[-1].crouch and all(f.duration > 0 and f.hold >= 0 for f in seq)
            for f in seq[:-1]:
                for name, v in f.targets().items():
                    spec = specs[name]
                    assert spec.low < v < spec.high, f"{side} {f.name}: {name} {math.degrees(v):.0f}°"
    with pytest.raises(ValueError):
        GetUp(0, "left", leg_bend=0.04)
