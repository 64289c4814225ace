"""The per-cycle soccer behaviour of one player: a skill, the world in and an Action out.

Phases: ``prepare`` (crouch into the walk's start pose, beam to the formation, land: before
kick-off and after goals), ``walk`` (an omnidirectional walk whose command is set every cycle
from the localised pose and ball) and ``getup`` (after a fall; then a fresh walk). What to walk to:
the goalkeeper (unum 1) keeps to its line between ball and own goal; the striker (unum 2) finds the
ball (body turn), lines up behind it facing the opponents' goal and dribbles through it; the others
follow the ball two metres behind it. At the opponents' kick-off or set pieces, and before
kick-off, everybody steps in place.
"""

from __future__ import annotations

import math

from agent.scenarios.walk import WalkSpec, make_generator
from agent.settings import Settings, load_settings
from agent.skills.action import Action
from agent.skills.balance import Balance, BalanceGains
from agent.skills.getup import GetUp
from agent.skills.motion import Servo
from agent.skills.walk import WalkSession
from agent.soccer.control import Target, fit_limits, goto_command, keeper_target, lineup_target, to_robot
from agent.soccer.settings import SoccerSettings, soccer_settings
from agent.world import World
from agent.world.localisation import Pose2D, wrap
from gait import WalkGenerator

CYCLE = 0.02
BEAM_MODES = ("BeforeKickOff", "Goal_Left", "Goal_Right")
PREPOSE_CYCLES = 40  # crouch before the first beam (straight legs would reach below the ground)
LAND_CYCLES = 25  # after a beam: drop and land
GETUP_RETRIES = 3
HEAD_PITCH = math.radians(-30.0)  # look down: the ball at the feet and the flags both in view
HEAD_GAIN = 5.0  # 1/s
HEAD_MAX = 3.0  # rad/s
SEARCH_TURN = 0.5  # share of the gait's ω limit when turning to find the ball
SUPPORT_BEHIND = 2.0  # m: supporters stay this far behind the ball
DRIBBLE_LOST_X = (0.02, 0.7)  # m: the ball in front of the robot within this range keeps a dribble
DRIBBLE_LOST_Y = 0.25  # m
LINEUP_REACHED = 0.15  # m
#: rcssserver3d punishes a set piece's taker who touches the ball again before anyone else
#: (SoccerRuleAspect::CheckFreeKickTakerFoul): after taking one, keep this far off the ball ...
TAKER_OFF = 0.7  # m
TAKER_WAIT = 8.0  # s ... for this long (nobody tells us when another robot touched it)


class CommandSchedule:
    """A :class:`~agent.skills.walk.Schedule` that hands the gait the latest command every cycle."""

    def __init__(self) -> None:
        self.command: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self._sent: tuple[float, float, float] | None = None

    def update(self, gen: WalkGenerator) -> None:
        if self.command != self._sent:
            gen.set_command(*self.command)
            self._sent = self.command

    def finished(self, gen: WalkGenerator) -> bool:
        return False


class SoccerPlayer:
    """One player's behaviour (stateful): call :meth:`act` once per cycle with the world."""

    def __init__(self, robot_type: int = 0, unum: int = 2, settings: Settings | None = None,
                 soccer: SoccerSettings | None = None) -> None:
        self.robot_type, self.unum = robot_type, unum
        self.settings = settings or load_settings(robot_type)
        self.soccer = soccer or soccer_settings()
        ctl = self.settings.section("control")
        self._servo_args = (float(ctl["p_gain"]), bool(ctl["feed_forward"]), bool(ctl["scale_legs"]))
        self.gains = BalanceGains.from_settings(self.settings.section("balance"))
        self.phase = "prepare"
        self.k = 0  # cycles in the phase
        self._beam_at = PREPOSE_CYCLES
        self._mode_seen: str | None = None
        self.sched = CommandSchedule()
        self.session = self._new_session()
        self.getup: GetUp | None = None
        self.dribbling = False
        self._taker_until = -1.0  # server time until which we keep off the ball (set piece taken)
        self._own_set_piece = False
        self.falls = self.getups = self.beams = 0
        self.role = "keeper" if unum == 1 else "striker" if unum == 2 else "support"

    @property
    def fall_angle(self) -> float:
        """Torso tilt that counts as a fall (rad), for the player's :class:`World`."""
        return self.gains.fall_angle

    def _new_session(self) -> WalkSession:
        gen = make_generator(WalkSpec(), self.robot_type, self.settings)
        self.sched = CommandSchedule()
        servo = Servo(self.robot_type, *self._servo_args)
        return WalkSession(gen, self.robot_type, servo, Balance(self.gains), self.sched)

    # ---------------------------------------------------------------- per cycle

    def act(self, world: World) -> Action:
        """This cycle's action."""
        gs = world.p.game_state
        mode = gs.play_mode if gs is not None else (self._mode_seen or "BeforeKickOff")
        entered = mode != self._mode_seen
        self._mode_seen = mode
        if entered and mode in BEAM_MODES and self.phase != "getup":
            self._start_prepare(first=self.beams == 0)
        if world.fall.fallen and self.phase != "getup":
            self.falls += 1
            self.phase, self.k = "getup", 0
            self.getup = GetUp(self.robot_type, world.fall.side or "front", retries=GETUP_RETRIES,
                               leg_bend=float(self.settings["gait.leg_bend"]))
        self.k += 1
        if self.phase == "getup":
            assert self.getup is not None
            action = self.getup.act(world)
            if self.getup.done:
                self.getups += 1
                if mode in BEAM_MODES:
                    self._start_prepare(first=False)
                else:
                    self.phase, self.k = "walk", 0
                    self.session = self._new_session()
            return action
        if self.phase == "prepare":
            return self._prepare(world, mode)
        self.sched.command = self.decide(world, mode)
        return self.session.act(world) | self._head(world)

    def _start_prepare(self, first: bool) -> None:
        self.phase, self.k = "prepare", 0
        self._beam_at = PREPOSE_CYCLES if first else 1
        self.session = self._new_session()

    def _prepare(self, world: World, mode: str) -> Action:
        pose = self.session.crouch_targets()
        action = self.session.servo.action(world.p.joints, pose, pose)
        if self.k == self._beam_at:
            x, y, th = self.soccer.beam_pose(self.unum)
            self.beams += 1
            world.localisation.reset(Pose2D(x, y, th))
            return Action(action.joints, beam=(x, y, math.degrees(th)))
        if self.k >= self._beam_at + LAND_CYCLES:  # landed: walk (stepping in place until play)
            self.phase, self.k = "walk", 0
            self.session = self._new_session()
        return action

    def _head(self, world: World) -> Action:
        j = world.p.joints

        def v(name: str, target: float) -> float:
            return max(-HEAD_MAX, min(HEAD_MAX, HEAD_GAIN * (target - j.get(name, 0.0))))

        return Action({"he1": v("hj1", 0.0), "he2": v("hj2", HEAD_PITCH)})

    # ---------------------------------------------------------------- decisions

    def _holding(self, mode: str, side: str | None) -> bool:
        """True when our team may not play the ball now (before kick-off, their set pieces)."""
        if mode in ("PlayOn",):
            return False
        if mode in BEAM_MODES or mode == "GameOver":
            return True
        own = (side or "left").lower()
        return not mode.lower().endswith("_" + own)

    def decide(self, world: World, mode: str) -> tuple[float, float, float]:
        """The walk command (vx, vy, ω) of this cycle."""
        cfg = self.session.gen.cfg
        loc = world.localisation
        pose = loc.pose
        t = world.p.time or 0.0
        own_piece = mode not in ("PlayOn", "GameOver", *BEAM_MODES) and not self._holding(mode, world.side)
        if self._own_set_piece and mode == "PlayOn" and self.role == "striker":
            self._taker_until = t + TAKER_WAIT  # we took it: no second touch for a while
            self.dribbling = False
        self._own_set_piece = own_piece
        if self._holding(mode, world.side):
            return (0.0, 0.0, 0.0)
        search = fit_limits(cfg, 0.0, 0.0, SEARCH_TURN * cfg.omega_max)
        if pose is None:
            return search
        s = self.soccer
        seen = loc.ball.last_seen
        ball = loc.ball.position if seen is not None and t - seen <= s.lost_after else None
        half = world.field.half_length
        if self.role == "keeper":
            return goto_command(pose, keeper_target(ball, s.keeper_x, s.keeper_max_y, (-half, 0.0)),
                                s.speed, s, cfg)
        if ball is None:
            self.dribbling = False
            return search
        if self.role == "support":
            x = max(-half + 1.0, ball[0] - SUPPORT_BEHIND)
            y = s.beam_pose(self.unum)[1]
            return goto_command(pose, Target(x, y, math.atan2(ball[1] - y, ball[0] - x)), s.speed, s, cfg)
        if t < self._taker_until:
            return goto_command(pose, lineup_target(ball, (half, 0.0), TAKER_OFF), s.speed, s, cfg)
        return self._striker(pose, ball, (half, 0.0))

    def _striker(self, pose: Pose2D, ball: tuple[float, float],
                 goal: tuple[float, float]) -> tuple[float, float, float]:
        s = self.soccer
        cfg = self.session.gen.cfg
        lu = lineup_target(ball, goal, s.behind)
        fx, fy = to_robot(pose, *ball)
        if self.dribbling:
            if not (DRIBBLE_LOST_X[0] < fx < DRIBBLE_LOST_X[1] and abs(fy) < DRIBBLE_LOST_Y):
                self.dribbling = False
        else:
            assert lu.heading is not None
            close = math.hypot(pose.x - lu.x, pose.y - lu.y) < LINEUP_REACHED
            self.dribbling = close and abs(wrap(pose.theta - lu.heading)) < s.aligned
        if self.dribbling:
            assert lu.heading is not None
            through = Target(ball[0] + math.cos(lu.heading), ball[1] + math.sin(lu.heading))
            return goto_command(pose, through, s.dribble_speed, s, cfg)
        return goto_command(pose, lu, s.speed, s, cfg)


__all__ = ["CommandSchedule", "SoccerPlayer"]
