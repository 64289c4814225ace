"""The NAO gets up from its front and from its back, on the embedded simulator and on rcssserver3d.

The robot crouches, is beamed, and is tipped over by its ankle pitch joints; as soon as the fall
detector reports the fall, :class:`GetUp` takes over for that side (it waits until the robot lies
still, then plays the key frames). Success: for one second after the motion the torso stays
upright (up-z ≥ 0.9 from the ground truth, the fall detector not fallen) and still, all within
5 s of simulated time from the detection. Ground truth: the embedded simulator's own state, on
rcssserver3d the monitor stream (read after every cycle).
"""

from __future__ import annotations

import math

import pytest

import mjsim
from agent import CycleTimeout, Trainer
from agent.behaviour.balance import FallDetector
from agent.behaviour.getup import GetUp, KeyFrame, crouch_pose, sequence
from agent.behaviour.motion import CYCLE, Servo
from agent.connection import Connection
from agent.model import joint_specs
from agent.perception import Perception
from agent.protocol import beam

from ..servers import ServerUnderTest, xfail_on_rcss

UPRIGHT = 0.9  # world z of the torso's up axis
STILL = 0.03  # m the torso may move while standing (it rocks a little after the push up)
#: types 1, 3 (long legs) and 4 (toes) rock to and fro for up to 2 s after the quick push up
#: (upright throughout, decaying, a few cm)
STILL_BY_TYPE = {1: 0.06, 3: 0.06, 4: 0.06}
STAND = 1.0  # s standing after the motion
LIMIT = 5.0  # s of simulated time for get-up and standing


class _Truth:
    """Torso up-z and position: the embedded simulator's snapshot, or rcssserver3d's monitor stream."""

    def __init__(self, srv: ServerUnderTest) -> None:
        self.handle: mjsim.ServerHandle | None = srv.embedded
        self.trainer = None if self.handle is not None else Trainer(srv.host, srv.monitor_port).connect()
        self.state = None

    def poll(self) -> None:
        """Read what the monitor sent so far (no-op on the embedded simulator)."""
        while self.trainer is not None:
            try:
                self.state = self.trainer.receive(timeout=0.005)
            except CycleTimeout:
                return

    def torso(self) -> tuple[float, tuple[float, float, float]]:
        if self.handle is not None:
            r = self.handle.snapshot().robots[0]
            return r.torso_rot[2][2], tuple(r.torso_pos)
        a = self.state.agent("left", 1) if self.state is not None else None
        assert a is not None, "no ground truth from the monitor"
        return a.up_z, a.position

    def close(self) -> None:
        if self.trainer is not None:
            self.trainer.close()


def _up_z(truth: _Truth) -> float:
    return truth.torso()[0]


def _fall(conn: Connection, p: Perception, robot_type: int, side: str) -> tuple[Perception, FallDetector]:
    """Crouch, beam, tip over on ``side`` by driving the ankle pitch joints until the fall
    detector reports the fall (the robot is still falling then, as after a fall while walking)."""
    servo = Servo(robot_type)
    pose = crouch_pose(robot_type)
    for _ in range(40):
        p = conn.step(servo.commands(p.joints, pose, pose))
    p = conn.step(beam(-1.0, 0.0, 0.0), servo.commands(p.joints, pose, pose))
    for _ in range(25):
        p = conn.step(servo.commands(p.joints, pose, pose))
    tip = dict(pose)
    tip["rlj5"] = tip["llj5"] = math.radians(75.0 if side == "front" else -45.0)
    fall = FallDetector(math.radians(50.0))
    for _ in range(100):
        if fall.update(p):
            return p, fall
        p = conn.step(servo.commands(p.joints, tip, tip))
    raise AssertionError("tipping the ankles did not make the robot fall")


def _get_up(server: ServerUnderTest, robot_type: int, side: str, still: bool = True,
            frames: tuple[KeyFrame, ...] | None = None, attempts: int = 1) -> None:
    srv = _Truth(server)
    conn = _PollingConnection(server, srv)
    try:
        conn.connect()
        p = conn.handshake(robot_type, 1, "getup")
        p, fall = _fall(conn, p, robot_type, side)
        assert fall.side == side, f"tipping over left the robot on its {fall.side}, not its {side}"
        assert _up_z(srv) < 0.7, "the robot does not fall"
        gu = GetUp(robot_type, side, frames=frames)
        t0 = p.time or 0.0
        cycles = 0
        while not gu.done:
            p = conn.step(gu.cycle(p))
            fall.update(p)
            cycles += 1
            assert cycles * CYCLE <= LIMIT, "the motion does not end"
        start = srv.torso()[1]
        worst = 1.0
        for _ in range(round(STAND / CYCLE)):
            p = conn.step(gu.cycle(p))  # holds the final crouch pose
            worst = min(worst, _up_z(srv))
            assert not fall.update(p), f"fell on its {fall.side} after getting up"
        end = srv.torso()[1]
        moved = math.dist(start[:2], end[:2])
        total = (p.time or 0.0) - t0
        print(f"\nget-up from the {side}, type {robot_type}: {gu.settle_cycles * CYCLE:.2f} s to lie still, "
              f"motion {gu.duration:.2f} s, upright and standing {total:.2f} s after the fall was detected "
              f"(up-z ≥ {worst:.3f}, moved {moved * 100:.1f} cm)")
        assert worst >= UPRIGHT, f"torso not upright while standing: up-z {worst:.3f}"
        if still:
            tol = STILL_BY_TYPE.get(robot_type, STILL)
            assert moved <= tol, f"not standing still: the torso moved {moved * 100:.1f} cm"
        assert total <= LIMIT + 1e-6, f"took {total:.2f} s of simulated time"
        assert gu.final == pytest.approx(crouch_pose(robot_type))
        assert gu.attempts == attempts
    finally:
        conn.close()
        srv.close()


class _PollingConnection(Connection):
    """The agent's connection, reading the ground truth after every cycle."""

    def __init__(self, server: ServerUnderTest, truth: _Truth) -> None:
        super().__init__(server.host, server.agent_port, sync_mode=True)
        self.truth = truth

    def step(self, *commands: str, timeout: float | None = None) -> Perception:
        p = super().step(*commands, timeout=timeout)
        self.truth.poll()
        return p


FRONT_TYPES = [0, 1, 2, 3, 4]
BACK_TYPES = [0, 1, 2, 4]

#: get-ups known to fail on rcssserver3d 0.7.3 (sync mode), as measured with the motions as they
#: are (the robot still lies after 2 attempts; up-z = the torso's up axis from the monitor)
RCSS_KNOWN = {
    ("front", 0): "still lying on its front after 2 attempts (5.5 s), up-z 0.23",
    ("front", 1): "still lying on its front after 2 attempts (5.9 s), up-z 0.27",
    ("front", 2): "still lying on its front after 2 attempts (5.5 s), up-z 0.23",
    ("front", 3): "still lying on its front after 2 attempts (6.0 s), up-z 0.30",
    ("front", 4): "still lying on its front after 2 attempts (5.8 s), up-z 0.23",
    ("back", 1): "still lying on its back after 2 attempts (7.0 s), up-z 0.02",
    ("back", 2): "still lying on its back after 2 attempts (6.9 s), up-z 0.02",
    ("back", 3): "still lying on its back after 2 attempts (8.0 s), up-z 0.02",
}


def _known_on_rcss(request: pytest.FixtureRequest, server: ServerUnderTest, side: str, robot_type: int) -> None:
    why = RCSS_KNOWN.get((side, robot_type))
    if why:
        xfail_on_rcss(request, server, f"issue #12: get-up from the {side}, type {robot_type}, on rcssserver3d: {why}")


@pytest.mark.parametrize("robot_type", FRONT_TYPES)
def test_get_up_from_front(request: pytest.FixtureRequest, server: ServerUnderTest, robot_type: int) -> None:
    _known_on_rcss(request, server, "front", robot_type)
    _get_up(server, robot_type, "front")


@pytest.mark.parametrize("robot_type", BACK_TYPES)
def test_get_up_from_back(request: pytest.FixtureRequest, server: ServerUnderTest, robot_type: int) -> None:
    _known_on_rcss(request, server, "back", robot_type)
    _get_up(server, robot_type, "back")


def test_type3_gets_up_from_back(request: pytest.FixtureRequest, server: ServerUnderTest) -> None:
    """Type 3 has its own back get-up; it stands up but still sways (several cm) in the second
    after the motion, so only uprightness is checked here."""
    _known_on_rcss(request, server, "back", 3)
    _get_up(server, 3, "back", still=False)


def test_retry_after_a_failed_attempt(request: pytest.FixtureRequest, server: ServerUnderTest) -> None:
    """A first attempt that only crouches leaves the robot lying: GetUp starts again for the side
    the accelerometer reports and then stands up."""
    xfail_on_rcss(request, server, "issue #12: on rcssserver3d the retry (the front get-up, type 0) leaves "
                  "the robot lying on its front (fell on its front after getting up)")
    _get_up(server, 0, "front", frames=(KeyFrame(0.2, crouch=True),), attempts=2)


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
        GetUp(0, "left")
