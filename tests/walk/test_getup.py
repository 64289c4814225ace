"""The NAO gets up from its front and from its back on the embedded simulator.

The robot crouches, is beamed, and is tipped over by its ankle pitch joints; as soon as the fall
detector reports the fall, :class:`GetUp` takes over for that side (it waits until the robot lies
still, then plays the key frames). Success: for one second after the motion the torso stays
upright (up-z ≥ 0.9 from the ground truth, the fall detector not fallen) and still, all within
5 s of simulated time from the detection.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

import mjsim
from agent import CycleTimeout, Trainer
from agent.cli import main
from agent.comm.connection import Connection
from agent.comm.perception import Perception
from agent.comm.trainer import AgentPose, MonitorState
from agent.errors import AgentError
from agent.model import joint_specs
from agent.runtime import Player
from agent.scenarios.getup import _Judge, tip_over, trial_setups
from agent.settings import load_settings
from agent.skills.getup import GetUp, KeyFrame, crouch_pose, sequence
from agent.skills.motion import CYCLE
from agent.world import World

from ..servers import ServerUnderTest, xfail_on_rcss

UPRIGHT = 0.9  # world z of the torso's up axis
# Tolerances are at least twice the worst value measured on mujoco 4.0.1 and 4.1.0 over 18 falls
# per type and side (3 beam seeds, 3 tip angles, 2 headings): up-z ≥ 0.983 (0.9 allows 2.5x that
# tilt); torso moved in the second after the motion ≤ 1.1 cm for most (STILL), 3.7 cm for type 1
# from the back, 8.0 cm for type 3 (long legs: it sways, upright and decaying, for about 2 s).
STILL = 0.03  # m the torso may move while standing (it rocks a little after the push up)
STILL_BY = {(1, "back"): 0.075, (3, "front"): 0.17, (3, "back"): 0.17}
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


def _leg_bend(robot_type: int) -> float:
    return float(load_settings(robot_type)["gait.leg_bend"])


def _fall(player: Player, robot_type: int, side: str) -> None:
    """Crouch, beam, tip over on ``side`` until the fall detector reports the fall."""
    try:
        tip_over(player, robot_type, _leg_bend(robot_type), (-1.0, 0.0, 0.0), 75.0 if side == "front" else -45.0)
    except AgentError as e:
        raise AssertionError(str(e)) from None


def _get_up(server: ServerUnderTest, robot_type: int, side: str,
            frames: tuple[KeyFrame, ...] | None = None, attempts: int = 1) -> None:
    srv = _Truth(server)
    conn = _PollingConnection(server, srv)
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
        start = srv.torso()[1]
        worst = 1.0
        for _ in range(round(STAND / CYCLE)):
            player.step(gu.act(player.world))  # holds the final crouch pose
            worst = min(worst, _up_z(srv))
            assert not fall.fallen, f"fell on its {fall.side} after getting up"
        end = srv.torso()[1]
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
        srv.close()


class _PollingConnection(Connection):
    """The agent's connection, reading the ground truth after every cycle."""

    def __init__(self, server: ServerUnderTest, truth: _Truth) -> None:
        super().__init__(server.host, server.agent_port, sync_mode=True)
        self.truth = truth

    def receive(self, timeout: float | None = None) -> Perception:
        p = super().receive(timeout=timeout)
        self.truth.poll()
        return p


FRONT_TYPES = [0, 1, 2, 3, 4]
BACK_TYPES = [0, 1, 2, 4]

#: get-ups known to fail on rcssserver3d 0.7.3 (sync mode), as measured with the motions as they
#: are (the robot still lies after 2 attempts; up-z = the torso's up axis from the monitor);
#: re-measured with ``nao3d getup`` (10 falls each): 0 of 10 stood for each of these. Why: see
#: agent/skills/getup.py (ODE's sticking contacts stall the sliding phases).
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
    """Type 3 has its own back get-up; it sways (several cm) in the second after the motion."""
    _known_on_rcss(request, server, "back", 3)
    _get_up(server, 3, "back")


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
        GetUp(0, "left", leg_bend=0.04)


# --- the `nao3d getup` command -------------------------------------------------------------------


def test_cli_embedded_json_last_line() -> None:
    """No --server starts the embedded simulator; two different falls, both stood, one JSON line."""
    out = subprocess.run([sys.executable, "-m", "agent.cli", "getup", "front", "--trials", "2", "--json"],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout.strip().splitlines()[-1])
    assert set(doc) == {"side", "type", "trials", "stood", "seconds"}
    assert (doc["side"], doc["type"], doc["trials"], doc["stood"]) == ("front", 0, 2, 2)
    assert len(doc["seconds"]) == 2 and all(1.0 < s < LIMIT for s in doc["seconds"])
    assert "trial 2/2" in out.stderr  # progress goes to stderr with --json


def test_cli_trials_differ() -> None:
    setups = trial_setups("back", 10)
    assert len({(s.x, s.y, s.heading_deg, s.tip_deg) for s in setups}) == 10
    assert all(s.x < 0 and -50 <= s.tip_deg <= -40 for s in setups)  # own half; tipping backwards
    assert setups == trial_setups("back", 10) != trial_setups("back", 10, seed=1)


@pytest.mark.parametrize(("side", "robot_type"), [("back", 0), ("front", 0)])
def test_cli_on_server(request: pytest.FixtureRequest, server: ServerUnderTest, capsys: pytest.CaptureFixture[str],
                       side: str, robot_type: int) -> None:
    _known_on_rcss(request, server, side, robot_type)
    host, port, mport = server.addr
    rc = main(["getup", side, "--type", str(robot_type), "--trials", "2", "--server", f"{host}:{port}",
               "--monitor-port", str(mport)])
    text = capsys.readouterr().out
    assert "stood (upright and still for 1 s) in 2 of 2 trial(s)" in text, text
    assert rc == 0


class _FakeTruth:
    """A monitor stream of one robot whose torso follows a given path."""

    side, unum = "left", 1

    def __init__(self) -> None:
        self.latest: object = None

    def put(self, up_z: float, x: float) -> None:
        m = [1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, up_z, 0, x, 0.0, 0.3, 1.0]
        self.latest = MonitorState(False, None, None, None, None, None, None, None, None,
                                   (AgentPose("left", 1, 0, tuple(m)),))


def test_judge_wants_upright_and_still_for_a_second() -> None:
    truth = _FakeTruth()
    judge = _Judge(truth)  # type: ignore[arg-type]
    t = 0.0
    for _ in range(60):  # upright but sliding 1 cm per cycle: never still for a second
        truth.put(1.0, t / 2)
        t += CYCLE
        assert not judge.observe(t)
    for _ in range(40):  # still, but lying
        truth.put(0.2, 0.3)
        t += CYCLE
        assert not judge.observe(t)
    stood = []
    for _ in range(60):  # upright and still
        truth.put(0.99, 0.3)
        t += CYCLE
        stood.append(judge.observe(t))
    assert stood.index(True) == 50 and judge.since == pytest.approx(t - 59 * CYCLE)


@pytest.mark.parametrize(("argv", "message"), [
    (["getup", "front", "--trials", "0"], "--trials"),
    (["getup", "back", "--server", "nohost"], "HOST:PORT"),
])
def test_cli_bad_arguments(argv: list[str], message: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err
