"""The get-up trial: after a fall, play the key-frame get-up for the side it lies on and judge it.

:func:`get_up` is what a player does after falling (the walk uses it); :func:`run_getup` is the
check behind ``nao3d getup``: on one connection it crouches, beams, tips the robot over on a side
by its ankle pitch joints, gets it up and judges from the monitor's ground truth whether it stood,
``trials`` times with a different beam pose and tip angle each time.
"""

from __future__ import annotations

import json
import math
import random
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from agent.comm.connection import Connection
from agent.comm.trainer import Trainer
from agent.errors import AgentError
from agent.runtime import Player
from agent.scenarios.truth import Truth
from agent.settings import Settings, load_settings
from agent.skills.action import Action
from agent.skills.getup import GetUp, crouch_pose
from agent.skills.motion import CYCLE, Servo
from agent.world import World

GETUP_SETTLE_CYCLES = 50  # stand still this long after the motion before judging it
GETUP_RETRIES = 3  # a get-up from the front can end on the back: retry for the side it lies on
GETUP_MAX_SECONDS = 40.0  # the motions, their waits to lie still and the retries

STAND_UP_Z = 0.9  # world z of the torso's up axis that counts as upright
STAND_SECONDS = 1.0  # upright and still this long counts as standing
#: m the torso may move (horizontally, and in height) within that second and still count as
#: still: the long-legged types rock a few cm after the push up (tests/walk/test_getup.py).
STAND_STILL = 0.10
TRIAL_SECONDS = 20.0  # from the fall's detection: the motion, its retries and the standing second
PREPOSE_CYCLES = 40  # crouch before the beam (the server beams the torso to a fixed height)
BEAM_WAIT_CYCLES = 25  # land after the beam
TIP_MAX_CYCLES = 100  # drive the ankles this long at most to tip the robot over
TIP_DEG = {"front": (65.0, 80.0), "back": (-50.0, -40.0)}  # ankle pitch target range per side


def get_up(player: Player, robot_type: int, side: str, leg_bend: float,
           say: Callable[[str], None]) -> bool:
    """Play the get-up for ``side``, then hold the crouch; upright at the end (the world's fall
    state) → True. ``leg_bend`` is the gait's (m), for the final crouch."""
    motion = GetUp(robot_type, side, retries=GETUP_RETRIES, leg_bend=leg_bend)
    say(f"getting up from the {side} ({motion.duration:.1f} s motion)")

    def play(w: World) -> Action | None:
        return None if motion.done else motion.act(w)

    player.run(play, int(GETUP_MAX_SECONDS / 0.02))  # the motion waits for the robot to lie still
    player.run(motion.act, GETUP_SETTLE_CYCLES)
    fall = player.world.fall
    ok = not fall.fallen
    say("standing again" if ok else f"get-up failed: still lying on its {fall.side}")
    return ok


@dataclass(frozen=True, slots=True)
class TrialSetup:
    """Where one trial beams the robot (field frame, m and degrees) and how far it tips the ankles."""

    x: float
    y: float
    heading_deg: float
    tip_deg: float


def trial_setups(side: str, trials: int, seed: int = 0) -> tuple[TrialSetup, ...]:
    """``trials`` different beam poses in the own half and ankle tip angles for ``side``."""
    if side not in TIP_DEG:
        raise ValueError(f"side must be 'front' or 'back', not {side!r}")
    if not 1 <= trials <= 100:
        raise ValueError(f"--trials must be in 1..100, got {trials}")
    rng = random.Random(f"getup-{side}-{seed}")
    lo, hi = TIP_DEG[side]
    return tuple(TrialSetup(rng.uniform(-8.0, -1.5), rng.uniform(-5.0, 5.0), rng.uniform(-180.0, 180.0),
                            rng.uniform(lo, hi)) for _ in range(trials))


@dataclass(frozen=True, slots=True)
class TrialResult:
    """One trial: stood (upright and still for :data:`STAND_SECONDS`), and when it began to stand
    (seconds of simulated time after the fall was detected; None if it did not)."""

    setup: TrialSetup
    stood: bool
    seconds: float | None
    attempts: int
    up_z: float  # the torso's up-z at the end of the trial (ground truth)
    landed_on: str | None  # the side the fall detector reported after tipping


@dataclass(frozen=True, slots=True)
class GetupReport:
    """All trials of one ``nao3d getup`` run."""

    side: str
    robot_type: int
    server: str
    results: tuple[TrialResult, ...]
    lost_cycles: int = 0  # server cycles the connection saw missing (real-time mode: the agent was late)
    late_cycles: int = 0  # perceptions that piled up and were skipped

    @property
    def stood(self) -> int:
        return sum(r.stood for r in self.results)

    def as_json(self) -> dict[str, Any]:
        return {"side": self.side, "type": self.robot_type, "trials": len(self.results),
                "stood": self.stood,
                "seconds": [None if r.seconds is None else round(r.seconds, 2) for r in self.results]}

    def json_line(self) -> str:
        return json.dumps(self.as_json())


class _Judge:
    """Watches the ground truth each cycle: standing once upright and still for a whole window."""

    def __init__(self, truth: Truth) -> None:
        self.truth = truth
        self.window: list[tuple[float, float, float, float, float]] = []  # (t, up_z, x, y, z)
        self.up_z = 0.0

    def observe(self, t: float) -> bool:
        """Record this cycle's torso; True once the last :data:`STAND_SECONDS` were standing."""
        s = self.truth.latest
        a = s.agent(self.truth.side, self.truth.unum) if s is not None else None
        if a is None:
            self.window.clear()
            return False
        self.up_z = a.up_z
        if a.up_z < STAND_UP_Z:
            self.window.clear()
            return False
        self.window.append((t, a.up_z, *a.position))
        _, _, x1, y1, z1 = self.window[-1]
        # the window starts at the oldest sample from which on the torso stayed close to now
        while any(math.hypot(x - x1, y - y1) > STAND_STILL or abs(z - z1) > STAND_STILL
                  for _, _, x, y, z in self.window):
            self.window.pop(0)
        return self.window[-1][0] - self.window[0][0] >= STAND_SECONDS - 1e-6

    @property
    def since(self) -> float | None:
        return self.window[0][0] if self.window else None


def tip_over(player: Player, robot_type: int, leg_bend: float, beam: tuple[float, float, float],
             tip_deg: float) -> None:
    """Crouch, beam to ``beam`` (x, y in m, heading in degrees), tip over by driving the ankle
    pitch to ``tip_deg`` until the fall detector reports the fall (still falling then, as after a
    fall while walking)."""
    servo = Servo(robot_type)
    pose = crouch_pose(robot_type, leg_bend)

    def hold(w: World) -> Action:
        return servo.action(w.p.joints, pose, pose)

    player.run(hold, PREPOSE_CYCLES)
    player.step(Action(hold(player.world).joints, beam=beam))
    player.run(hold, BEAM_WAIT_CYCLES)
    tip = dict(pose)
    tip["rlj5"] = tip["llj5"] = math.radians(tip_deg)
    player.run(lambda w: None if w.fall.fallen else servo.action(w.p.joints, tip, tip), TIP_MAX_CYCLES)
    if not player.world.fall.fallen:
        raise AgentError(f"tipping the ankles to {tip_deg:.0f}° did not make the robot fall")


def _trial(player: Player, truth: Truth, robot_type: int, side: str, setup: TrialSetup,
           leg_bend: float) -> TrialResult:
    """Crouch, beam, tip over on ``side``, get up, and judge from the ground truth."""
    world = player.world
    tip_over(player, robot_type, leg_bend, (setup.x, setup.y, setup.heading_deg), setup.tip_deg)
    landed = world.fall.side
    motion = GetUp(robot_type, landed or side, retries=GETUP_RETRIES, leg_bend=leg_bend)
    judge = _Judge(truth)
    t0 = player.perception.time or 0.0
    stood = False
    for _ in range(round(TRIAL_SECONDS / CYCLE)):
        player.step(motion.act(world))
        t = (player.perception.time or 0.0) - t0
        if motion.done and judge.observe(t):
            stood = True
            break
        if not motion.done:
            judge.window.clear()
    since = judge.since if stood else None
    return TrialResult(setup, stood, since, motion.attempts, judge.up_z, landed)


def run_getup(side: str, host: str, port: int, monitor_port: int, robot_type: int = 0,
              trials: int = 1, settings: Settings | None = None, server_label: str | None = None,
              progress: Callable[[str], None] | None = None, seed: int = 0) -> GetupReport:
    """Connect once and run ``trials`` get-ups from ``side`` (see :func:`trial_setups`)."""
    setups = trial_setups(side, trials, seed)
    settings = settings or load_settings(robot_type)
    say = progress or (lambda _m: None)
    srv = settings.section("server")
    rob = settings.section("robot")
    leg_bend = float(settings["gait.leg_bend"])
    trainer = Trainer(host, monitor_port, timeout=float(srv["connect_timeout"]),
                      retries=int(srv["connect_retries"]), retry_delay=0.25).connect()
    conn = Connection(host, port, sync_mode=bool(srv["sync"]), timeout=float(srv["connect_timeout"]),
                      retries=int(srv["connect_retries"]), retry_delay=0.25)
    label = server_label or f"{host}:{port}"
    results: list[TrialResult] = []
    try:
        player = Player(conn, World(robot_type))
        p = player.join(robot_type, int(rob["unum"]), str(rob["team"]))
        team_side = (p.game_state.side if p.game_state else None) or "left"
        unum = (p.game_state.unum if p.game_state else None) or int(rob["unum"])
        truth = Truth(trainer, team_side, unum)
        player.observers.append(lambda _p: truth.poll())
        say(f"connected to {label} as {team_side} #{unum}, robot type {robot_type}")
        for i, setup in enumerate(setups, start=1):
            r = _trial(player, truth, robot_type, side, setup, leg_bend)
            results.append(r)
            how = (f"stood after {r.seconds:.2f} s" if r.stood else f"did not stand (up-z {r.up_z:.2f})")
            say(f"trial {i}/{trials}: beamed to ({setup.x:.1f}, {setup.y:.1f}, {setup.heading_deg:.0f}°), "
                f"ankles tipped to {setup.tip_deg:.0f}°, fell on its {r.landed_on}: {how}, "
                f"{r.attempts} attempt(s)")
        stats = conn.stats
    finally:
        conn.close()
        trainer.close()
    return GetupReport(side, robot_type, label, tuple(results), stats.lost, stats.late)
