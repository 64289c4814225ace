"""The rules (a subset of rcssserver3d's referee): play modes, game clock, goals and kick-offs
(:class:`Referee`), who may join a team (:func:`type_rule`), where robots start
(:func:`start_spot`), where a beam puts them (:func:`beam_pose`) and who stands where it may not
before a kick-off (:func:`kickoff_offenders`). The server carries the decisions out."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from mjsim.field import (
    BALL_RADIUS,
    CIRCLE_RADIUS,
    FIELD_WIDTH,
    GOAL_HEIGHT,
    GOAL_WIDTH,
    HALF_LENGTH,
    HALF_WIDTH,
)

PLAY_MODES = (
    "BeforeKickOff", "KickOff_Left", "KickOff_Right", "PlayOn", "KickIn_Left", "KickIn_Right",
    "corner_kick_left", "corner_kick_right", "goal_kick_left", "goal_kick_right",
    "offside_left", "offside_right", "GameOver", "Goal_Left", "Goal_Right", "free_kick_left",
    "free_kick_right", "direct_free_kick_left", "direct_free_kick_right", "pass_left",
    "pass_right",
)
HALF_TIME = 300.0
GOAL_PAUSE = 3.0
DROP_BALL_TIME = 15.0
GOAL_X = HALF_LENGTH + BALL_RADIUS  # the whole ball behind the goal line
GOAL_HALF_WIDTH = GOAL_WIDTH / 2
BEAM_MODES = ("BeforeKickOff", "Goal_Left", "Goal_Right")
MAX_ROBOT_TYPE_COUNT = 7
MAX_SUM_TWO_TYPES = 9
MIN_ROBOT_TYPES = 3
BOX_MARGIN = 0.05  # parts' half size: body centres stand in for the bounding box
SPOT_MARGIN = 0.8  # start spots: this far inside the goal line and the side line
SPOT_SPACING = (0.8, 1.2)  # m between columns and rows of start spots
BEAM_HEIGHT = 0.4  # m: the torso's height after init or a beam


@dataclass(frozen=True)
class Event:
    """Something the server must carry out for the referee."""

    kind: str  # "reset_ball" | "ball" (move the ball to pos)
    pos: tuple[float, float, float] = (0.0, 0.0, BALL_RADIUS)


_RESET_BALL = Event("reset_ball")


class Referee:
    """Game state: play mode, clock, half, score; goal detection and kick-offs."""

    def __init__(self) -> None:
        self.play_mode = "BeforeKickOff"
        self.game_time = 0.0
        self.half = 1
        self.score_left = 0
        self.score_right = 0
        self._mode_time = 0.0
        self._kickoff_given = False
        self._last_kickoff: str | None = None

    @property
    def play_mode_index(self) -> int:
        """Index of the play mode in the monitor's list."""
        return PLAY_MODES.index(self.play_mode)

    def set_mode(self, mode: str) -> bool:
        """Set a play mode by name (unknown names are ignored)."""
        if mode not in PLAY_MODES:
            return False
        self.play_mode = mode
        self._mode_time = 0.0
        return True

    def kick_off(self, team: str, rng: np.random.Generator) -> None:
        """Trainer ``kickOff Left|Right|None``."""
        if team == "None":
            if not self._kickoff_given:
                team = "Left" if self.half == 1 else "Right"
            else:
                team = "Left" if rng.random() < 0.5 else "Right"
        if team not in ("Left", "Right"):
            return
        self._kickoff_given = True
        self.set_mode(f"KickOff_{team}")

    def update(self, ball: np.ndarray, ball_touched: bool, agents_connected: bool,
               dt: float) -> list[Event]:
        """Advance one cycle after the physics step; returns actions for the server."""
        events: list[Event] = []
        mode = self.play_mode
        if mode not in ("BeforeKickOff", "GameOver"):
            self.game_time += dt
        self._mode_time += dt
        if mode == "BeforeKickOff" and agents_connected:
            events.append(_RESET_BALL)
        elif mode in ("KickOff_Left", "KickOff_Right"):
            if ball_touched:
                self.set_mode("PlayOn")
            elif self._mode_time >= DROP_BALL_TIME:
                self.set_mode("PlayOn")
        elif mode in ("Goal_Left", "Goal_Right"):
            if self._mode_time >= GOAL_PAUSE:
                events.append(_RESET_BALL)
                self.set_mode("KickOff_Right" if mode == "Goal_Left" else "KickOff_Left")
        if not events and self.play_mode in ("PlayOn", "KickOff_Left", "KickOff_Right") and np.all(
            np.isfinite(ball)
        ):
            x, y, z = (float(v) for v in ball)
            if abs(x) > GOAL_X and abs(y) < GOAL_HALF_WIDTH and z < GOAL_HEIGHT:
                if x > 0:
                    self.score_left += 1
                    self.set_mode("Goal_Left")
                else:
                    self.score_right += 1
                    self.set_mode("Goal_Right")
        if self.half == 1 and self.game_time >= HALF_TIME:
            self.half = 2
            self._kickoff_given = False
            self.set_mode("BeforeKickOff")
        elif self.half == 2 and self.game_time >= 2 * HALF_TIME and mode != "GameOver":
            self.set_mode("GameOver")
        return events

    def drop_ball(self) -> None:
        """Trainer ``dropBall``: play on from where the ball is."""
        self.set_mode("PlayOn")


def type_rule(others: Mapping[int, int], rtype: int) -> str | None:
    """Upstream's heterogeneous-robot rule: why a robot of ``rtype`` may not join a team whose
    other robots count ``others`` (type → number), or None when it may."""
    mine = others.get(rtype, 0) + 1
    if mine > MAX_ROBOT_TYPE_COUNT:
        return f"more than {MAX_ROBOT_TYPE_COUNT} robots of type {rtype}"
    if any(mine + n > MAX_SUM_TWO_TYPES for t, n in others.items() if t != rtype):
        return f"type {rtype} plus another type above {MAX_SUM_TWO_TYPES}"
    free = 11 - sum(others.values())
    missing = max(0, MIN_ROBOT_TYPES - len(others))
    if rtype in others and free <= missing:
        return f"at least {MIN_ROBOT_TYPES} robot types required"
    return None


def start_spot(side: str, k: int) -> tuple[tuple[float, float, float], float]:
    """Position and heading of the ``k``-th robot of a side after init: columns of spots from the
    own goal line, rows from the left side line."""
    dx, dy = SPOT_SPACING
    col, row = divmod(k, int((FIELD_WIDTH - 2 * SPOT_MARGIN) // dy) + 1)
    edge = HALF_LENGTH - SPOT_MARGIN
    x = -edge + dx * col if side == "left" else edge + dx * col
    return (x, HALF_WIDTH - SPOT_MARGIN - dy * row, BEAM_HEIGHT), 0.0 if side == "left" else math.pi


def beam_pose(side: str, x: float, y: float, rot_deg: float) -> tuple[tuple[float, float, float], float]:
    """Where ``(beam x y rot)`` of a robot of ``side`` puts it (field frame): inside the own
    half, the right team's frame turned by 180°."""
    x = min(max(x, -HALF_LENGTH), 0.0)
    y = min(max(y, -HALF_WIDTH), HALF_WIDTH)
    heading = math.radians(rot_deg)
    if side == "right":
        x, y, heading = -x, -y, heading + math.pi
    return (x, y, BEAM_HEIGHT), heading


def kickoff_offenders(mode: str, parts: np.ndarray, signs: Sequence[float], starts: np.ndarray,
                      part_signs: np.ndarray) -> np.ndarray:
    """Which robots stand where they may not before or at a kick-off: in the opponents' half
    (any part), and at a kick-off the non-kicking team also in the centre circle, while the
    kicking team may be in the circle. ``parts``: the parts' positions (robot after robot, robot i
    from ``starts[i]``); ``signs``: -1 for the left team, +1 for the right (own half: sign·x > 0);
    ``part_signs``: the signs repeated for each part. A bool per robot; none outside those modes."""
    n = len(signs)
    if mode not in ("BeforeKickOff", "KickOff_Left", "KickOff_Right") or n == 0:
        return np.zeros(n, dtype=bool)
    into = part_signs * parts[:, 0] < BOX_MARGIN
    if not into.any():  # the usual case: everybody in the own half
        return np.zeros(n, dtype=bool)
    into_opp = np.logical_or.reduceat(into, starts)
    if mode == "BeforeKickOff":
        return into_opp
    r = np.hypot(parts[:, 0], parts[:, 1])
    inside = np.logical_and.reduceat(r < CIRCLE_RADIUS - BOX_MARGIN, starts)
    near = np.logical_or.reduceat(r < CIRCLE_RADIUS + BOX_MARGIN, starts)
    kicking = -1.0 if mode == "KickOff_Left" else 1.0
    kicks = np.array([s == kicking for s in signs])
    return np.where(kicks, into_opp & ~inside, into_opp | near)
