"""Play modes, game clock, goals and kick-offs (a subset of rcssserver3d's referee)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mjsim.field import BALL_RADIUS, GOAL_HEIGHT, GOAL_WIDTH, HALF_LENGTH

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
