"""The walk trial: run a walk on a server (embedded or real) and measure it against the plan.

Ground truth comes from the monitor stream (port 3200), which rcssserver3d and mjsim both send:
full states requested at the start and at the end of the walk give the torso's displacement and
rotation in the frame of its start pose.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from agent.comm.connection import Connection, CycleStats
from agent.comm.perception import Perception
from agent.comm.trainer import Trainer
from agent.errors import AgentError
from agent.runtime import Player
from agent.scenarios.getup import get_up
from agent.scenarios.truth import Truth
from agent.settings import Settings, load_settings
from agent.skills.action import Action
from agent.skills.balance import Balance, BalanceGains
from agent.skills.motion import Servo
from agent.skills.walk import CycleRecord, WalkSession
from agent.world import World
from agent.world.field import field as field_geometry
from gait import Command, GaitConfig, Pose, WalkGenerator, paper_plan, resolve
from gait.footsteps import command_norm

BEAM_WAIT_CYCLES = 25  # the robot drops a few cm after the beam and lands (fixtures: rx 7)
PREPOSE_CYCLES = 40  # move into the gait's start pose before the beam


@dataclass(frozen=True, slots=True)
class WalkSpec:
    """What to walk: a paper walk by name, or an omnidirectional command for some seconds."""

    name: str | None = None  # "forward", "sideways", "turn"
    vx: float = 0.0  # m/s
    vy: float = 0.0  # m/s
    omega: float = 0.0  # rad/s
    seconds: float = 0.0
    trunk_pitch: float | None = None  # rad; None: 0 for the paper's walks, [gait] omni_pitch otherwise
    mode: str = "coupled"
    start: tuple[float, float, float] | None = None  # beam pose (x, y in m, heading in rad); None: default


@dataclass(frozen=True, slots=True)
class WalkReport:
    """Planned and measured (ground-truth) displacement of the torso, in its start frame."""

    planned: tuple[float, float, float]  # dx, dy (m), dyaw (rad)
    measured: tuple[float, float, float] | None
    fell: bool
    seconds: float  # simulated seconds of the whole run
    server: str
    fall_side: str | None = None
    walk_seconds: float = 0.0
    records: tuple[CycleRecord, ...] = field(default=(), repr=False)
    got_up: bool | None = None  # after a fall: did the get-up motion bring it back upright?
    stats: CycleStats | None = None  # the connection's counters (lost / late cycles) at the end

    def as_json(self) -> dict[str, Any]:
        def d(v: tuple[float, float, float] | None) -> dict[str, float] | None:
            if v is None:
                return None
            return {"dx": round(v[0], 5), "dy": round(v[1], 5), "dyaw": round(math.degrees(v[2]), 3)}

        return {"planned": d(self.planned), "measured": d(self.measured), "fell": self.fell,
                "seconds": round(self.seconds, 2), "walk_seconds": round(self.walk_seconds, 2),
                "server": self.server}

    def json_line(self) -> str:
        return json.dumps(self.as_json())


def gait_config(settings: Settings, omni: bool = False) -> GaitConfig:
    """GaitConfig from the [gait] settings (TOML keys are GaitConfig fields); ``omni`` applies the
    [omni] overrides of omnidirectional walking on top."""
    keys = dict(settings.section("gait"))
    if omni:
        keys.update((k, v) for k, v in settings.section("omni").items() if k != "trunk_pitch")
    return GaitConfig(**keys)


def trunk_pitch(spec: WalkSpec, settings: Settings) -> float:
    """η of the walk: the spec's, else 0 for the paper's walks and ``omni.trunk_pitch`` otherwise."""
    if spec.trunk_pitch is not None:
        return spec.trunk_pitch
    return 0.0 if spec.name is not None else float(settings.section("omni").get("trunk_pitch", 0.0))


def make_generator(spec: WalkSpec, robot_type: int, settings: Settings) -> WalkGenerator:
    """The gait for ``spec``; plans are validated before any motion (typed gait errors).

    An omnidirectional walk holds its η, so its command envelope is validated at that η only
    (after checking η against the configured ``[pitch_min, pitch_max]``)."""
    cfg = gait_config(settings, omni=spec.name is None)
    model = f"rcss{robot_type}"
    eta = trunk_pitch(spec, settings)
    if spec.name is not None:
        plan = paper_plan(spec.name, cfg, resolve(cfg, model).geo)
        return WalkGenerator(model, cfg, spec.mode, plan, eta)  # type: ignore[arg-type]
    check = WalkGenerator(model, cfg, spec.mode, None, eta, validate=False)  # type: ignore[arg-type]
    check.set_command(spec.vx, spec.vy, spec.omega)  # η or command out of range → typed error, no motion
    cfg = replace(cfg, pitch_min=min(0.0, eta), pitch_max=max(0.0, eta))
    return WalkGenerator(model, cfg, spec.mode, None, eta)  # type: ignore[arg-type]


class OmniSchedule:
    """Set the command at gait time ``start``, stop ``spec.seconds`` later; over once standing.

    Heading hold (closed loop): while the command has no turn, the torso yaw integrated from
    the gyro is fed back into the turn rate once per step, ω = −k_h · yaw, so that the slips of
    the feet do not add up to a drift in direction over a long walk.
    """

    def __init__(self, spec: WalkSpec, start: float, heading_gain: float = 0.0,
                 heading: Callable[[], float] | None = None) -> None:
        self.spec, self.start = spec, start
        self.started = self.stopped = False
        self.heading_gain = heading_gain
        self.heading = heading  # measured yaw since the walk began (rad)
        self._next_update = math.inf

    def update(self, gen: WalkGenerator) -> None:
        spec = self.spec
        if not self.started and gen.t >= self.start:
            gen.set_command(spec.vx, spec.vy, spec.omega)
            self.started = True
            self._next_update = gen.t + gen.cfg.step_duration
        elif self.started and not self.stopped and gen.t >= self.start + spec.seconds:
            gen.stop()
            self.stopped = True
        elif (self.started and not self.stopped and gen.t >= self._next_update
              and spec.omega == 0.0 and self.heading is not None and self.heading_gain > 0):
            cfg = gen.cfg
            lim = 0.3 * cfg.omega_max
            omega = max(-lim, min(lim, -self.heading_gain * self.heading()))
            # keep inside the limit ellipsoid: trade a little translation for the correction
            room = 1.0 - (omega / cfg.omega_max) ** 2
            used = command_norm(cfg, Command(spec.vx, spec.vy, 0.0)) ** 2
            k = 1.0 if used <= room else math.sqrt(room / used) * (1.0 - 1e-9)
            gen.set_command(k * spec.vx, k * spec.vy, omega)
            self._next_update = gen.t + gen.cfg.step_duration

    def finished(self, gen: WalkGenerator) -> bool:
        return self.stopped and gen.standing


def run_walk(spec: WalkSpec, host: str, port: int, monitor_port: int, robot_type: int = 0,
             settings: Settings | None = None, server_label: str | None = None,
             progress: Callable[[str], None] | None = None, max_seconds: float = 120.0,
             getup: bool = True, observers: Sequence[Callable[[World, Truth], None]] = ()) -> WalkReport:
    """Connect, beam, settle, walk ``spec``, stand, and report plan against ground truth.

    If the robot falls the walk ends; with ``getup`` it then plays the get-up motion for the side
    it lies on and reports whether it stands again. ``observers`` see the world and the ground
    truth after every cycle (e.g. to score the localisation)."""
    settings = settings or load_settings(robot_type)
    say = progress or (lambda _m: None)
    gen = make_generator(spec, robot_type, settings)
    sched = (OmniSchedule(spec, gen.cfg.lead_in, float(settings["balance.heading_gain"]))
             if spec.name is None else None)
    ctl = settings.section("control")
    servo = Servo(robot_type, float(ctl["p_gain"]), bool(ctl["feed_forward"]), bool(ctl["scale_legs"]))
    gains = BalanceGains.from_settings(settings.section("balance"))
    session = WalkSession(gen, robot_type, servo, Balance(gains), sched)
    world = World(robot_type, gains.fall_angle)
    if sched is not None:
        sched.heading = lambda: world.imu.mean_yaw_before
    srv = settings.section("server")
    rob = settings.section("robot")
    trainer = Trainer(host, monitor_port, timeout=float(srv["connect_timeout"]),
                      retries=int(srv["connect_retries"]), retry_delay=0.25).connect()
    conn = Connection(host, port, sync_mode=bool(srv["sync"]), timeout=float(srv["connect_timeout"]),
                      retries=int(srv["connect_retries"]), retry_delay=0.25)
    label = server_label or f"{host}:{port}"
    try:
        player = Player(conn, world)
        p = player.join(robot_type, int(rob["unum"]), str(rob["team"]))
        side = (p.game_state.side if p.game_state else None) or "left"
        unum = (p.game_state.unum if p.game_state else None) or int(rob["unum"])
        truth = Truth(trainer, side, unum)

        def observe(_p: Perception) -> None:
            truth.poll()
            for o in observers:
                o(world, truth)

        player.observers.append(observe)
        # crouch into the gait's start pose first: the server beams the torso to z = 0.4 with the
        # legs as they are, and straight legs of types 1 and 3 would reach below the ground
        t0 = p.time or 0.0
        pose = session.crouch_targets()

        def crouch(w: World) -> Action:
            return session.servo.action(w.p.joints, pose, pose)

        player.run(crouch, PREPOSE_CYCLES)
        bx, by, ba, play_on = start_position(spec, rob)
        player.step(Action(crouch(world).joints, beam=(bx, by, math.degrees(ba))))
        player.run(crouch, BEAM_WAIT_CYCLES)
        if play_on:  # a walk longer than the own half: the referee would pull it back before kick-off
            trainer.play_mode("PlayOn")
        say(f"connected to {label} as {side} #{unum}, robot type {robot_type}; beamed to ({bx:.1f}, {by:.1f})"
            f"{', play mode PlayOn' if play_on else ''}; settling")
        start_pose: tuple[float, float, float] | None = None
        end_pose: tuple[float, float, float] | None = None
        steps_seen = 0
        last_support = "double"

        def walk(w: World) -> Action | None:
            nonlocal start_pose, steps_seen, last_support
            if session.walk_started_at is not None and start_pose is None:
                if truth.full is None and not truth.pending:
                    truth.request()
                start_pose = truth.pose()
            action = session.act(w)
            rec = session.records[-1] if session.records else None
            if rec is not None and session.phase == "walk":
                sup = session.support
                if sup != last_support and sup != "double":
                    steps_seen += 1
                    say(f"step {steps_seen}: {sup} foot stance at t = {rec.t:.2f} s")
                last_support = sup
            return None if session.done else action

        player.run(walk, int(max_seconds / 0.02))
        fell = session.phase == "fallen"
        got_up: bool | None = None
        fall_side = world.fall.side if fell else None
        if fell:
            say(f"fell on its {fall_side} at t = {0.02 * session.k:.2f} s")
            if getup:
                got_up = get_up(player, robot_type, fall_side or "front",
                                float(settings["gait.leg_bend"]), say)
        if not fell:
            truth.request()
            for _ in range(50):
                player.step(Action())
                if truth.full is not None:
                    break
            end_pose = truth.pose()
        measured = None
        if start_pose and end_pose:
            d = Pose(*start_pose).relative(Pose(*end_pose))
            measured = (d.x, d.y, d.yaw)
        seconds = (player.perception.time or t0) - t0
        walk_s = 0.02 * ((session.gait_ended_at or session.k) - (session.walk_started_at or 0))
        return WalkReport(session.planned_displacement(), measured, fell, seconds, label,
                          fall_side, walk_s, tuple(session.records), got_up, conn.stats)
    finally:
        conn.close()
        trainer.close()


START_MARGIN = 2.0  # m: long walks start this far in front of the own goal line
CENTRE_MARGIN = 2.0  # m: and must end this far short of the centre line before kick-off
START_LANE_Y = -4.0  # m: off the ball's line


def start_position(spec: WalkSpec, robot: Any) -> tuple[float, float, float, bool]:
    """Beam pose (x, y, heading) and whether to switch to PlayOn for the walk.

    Before kick-off rcssserver3d moves any robot reaching into the opponents' half back to
    x = −2.5 (PROTOCOL §14); a ``spec.start`` is taken as given (PlayOn if the walk could leave
    the own half); else the configured beam pose serves for short walks, long
    omnidirectional walks start deep in the own half, off the ball's line, and those that do not
    fit there run in PlayOn.
    """
    if spec.start is not None:
        x, y, a = spec.start
        half = field_geometry().half_length
        if not (all(math.isfinite(v) for v in spec.start) and abs(x) <= half and abs(a) <= math.pi):
            raise AgentError(f"start pose {spec.start!r} must be finite, on the field (|x| <= {half} m), "
                             "heading within ±180°")
        reach = math.hypot(spec.vx, spec.vy) * spec.seconds
        # leaving the own half (beyond the centre margin) before kick-off gets it pulled back
        return x, y, a, x + reach > -CENTRE_MARGIN
    x, y, a = float(robot["beam_x"]), float(robot["beam_y"]), float(robot["beam_angle"])
    if spec.name is not None:
        return x, y, a, False
    reach = math.hypot(spec.vx, spec.vy) * spec.seconds
    if reach <= 1.0:
        return x, y, a, False
    half = field_geometry().half_length
    return -half + START_MARGIN, START_LANE_Y, 0.0, reach > half - START_MARGIN - CENTRE_MARGIN


__all__ = ["AgentError", "WalkReport", "WalkSpec", "make_generator", "run_walk"]
