"""A headless match: a server (the embedded simulator unless one is given), two teams, kick-off
through the trainer, play for some simulated seconds, stop everything started, report.

Ground truth (ball, robots, score, time) comes from the monitor stream; per-agent counters from
the teams. Ball contacts are counted from ground truth: a robot's torso coming within
:data:`TOUCH_RADIUS` of the ball (horizontal distance), a proxy until the server reports touches.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from agent.comm.embedded import EmbeddedServer
from agent.comm.trainer import MonitorState, Trainer
from agent.errors import AgentError, CycleTimeout, ProtocolError
from agent.runtime.team import BehaviourFactory, PlayerSummary, Team

TOUCH_RADIUS = 0.25  # m, torso centre to ball centre, horizontal
STRIDE = 0.1  # m: walked distance is counted in steps of at least this
JUMP = 1.0  # m between two samples: moved by the server, not walked
BALL_MOVED = 0.05  # m: the ball has moved (not just settled) once this far from its start
PREPARE_CYCLES = 100  # cycles for the players to beam and land before the kick-off
TEAM_NAMES = ("nao3dA", "nao3dB")


@dataclass
class AgentTrack:
    """Ground truth of one robot over the match."""

    path: list[tuple[float, float]] = field(default_factory=list)
    distance: float = 0.0
    min_ball: float = math.inf
    touches: int = 0
    _near: bool = False
    _anchor: tuple[float, float] | None = None

    def add(self, x: float, y: float, ball: tuple[float, float, float] | None) -> None:
        """One ground-truth sample; distance walked counts steps of :data:`STRIDE` (the torso's
        sway would add up otherwise) and skips jumps (a beam, the referee moving the robot)."""
        if self._anchor is None:
            self._anchor = (x, y)
        d = math.hypot(x - self._anchor[0], y - self._anchor[1])
        if d > JUMP:
            self._anchor = (x, y)
        elif d >= STRIDE:
            self.distance += d
            self._anchor = (x, y)
        self.path.append((x, y))
        if ball is not None:
            d = math.hypot(ball[0] - x, ball[1] - y)
            self.min_ball = min(self.min_ball, d)
            near = d < TOUCH_RADIUS
            if near and not self._near:
                self.touches += 1
            self._near = near


@dataclass(frozen=True)
class MatchReport:
    """Score, ball start/end (field frame, m), simulated seconds and every agent's summary."""

    score: tuple[int, int]
    ball_start: tuple[float, float, float] | None
    ball_end: tuple[float, float, float] | None
    seconds: float
    server: str
    agents: tuple[dict[str, Any], ...]
    ball_path: tuple[tuple[float, float], ...] = ()
    tracks: dict[str, tuple[tuple[float, float], ...]] = field(default_factory=dict)
    #: simulated s from kick-off to the first contact (a torso within TOUCH_RADIUS of the ball)
    first_touch: float | None = None
    #: simulated s from kick-off until the ball first lay more than BALL_MOVED from its start
    first_ball_move: float | None = None
    #: wall-clock s of the played part (kick-off to the end), for simulated s per wall s
    wall_seconds: float = 0.0

    @property
    def ball_travel(self) -> float:
        """Farthest the ball got from its start (m, horizontal)."""
        if self.ball_start is None or not self.ball_path:
            return 0.0
        x0, y0 = self.ball_start[0], self.ball_start[1]
        return max(math.hypot(x - x0, y - y0) for x, y in self.ball_path)

    @property
    def ball_moved(self) -> float:
        """Horizontal distance between the ball's start and end (m)."""
        if self.ball_start is None or self.ball_end is None:
            return 0.0
        return math.hypot(self.ball_end[0] - self.ball_start[0], self.ball_end[1] - self.ball_start[1])

    def as_json(self) -> dict[str, Any]:
        def r(v: tuple[float, ...] | None) -> list[float] | None:
            return None if v is None else [round(x, 4) for x in v]

        return {"score": list(self.score), "ball_start": r(self.ball_start), "ball_end": r(self.ball_end),
                "ball_moved": round(self.ball_moved, 4),
                "ball_travel": round(self.ball_travel, 4), "seconds": round(self.seconds, 2),
                "first_touch": None if self.first_touch is None else round(self.first_touch, 2),
                "first_ball_move": None if self.first_ball_move is None else round(self.first_ball_move, 2),
                "wall_seconds": round(self.wall_seconds, 2), "server": self.server, "agents": list(self.agents)}

    def json_line(self) -> str:
        return json.dumps(self.as_json())


def _agent_row(s: PlayerSummary, track: AgentTrack | None) -> dict[str, Any]:
    row = s.as_json()
    row["distance"] = round(track.distance, 3) if track else None
    row["min_ball_distance"] = round(track.min_ball, 3) if track and math.isfinite(track.min_ball) else None
    row["touches"] = track.touches if track else None
    return row


def run_match(players: int, seconds: float, behaviour: BehaviourFactory, host: str | None = None,
              port: int = 3100, monitor_port: int = 3200, robot_type: int = 0,
              progress: Callable[[str], None] | None = None, progress_every: float = 10.0,
              wall_timeout: float | None = None, opponent: BehaviourFactory | None = None) -> MatchReport:
    """Play ``seconds`` of simulated time between two teams of ``players``; ``host`` None starts
    the embedded simulator (sync mode) and stops it afterwards. ``opponent`` is the second team's
    behaviour (default: ``behaviour``, a copy of the first team). Raises :class:`AgentError` if a
    player fails or the match stalls (no monitor message for 30 s)."""
    if not (seconds > 0 and math.isfinite(seconds)):
        raise ValueError(f"seconds must be positive, got {seconds}")
    say = progress or (lambda _m: None)
    embedded: EmbeddedServer | None = None
    teams: list[Team] = []
    trainer: Trainer | None = None
    try:
        if host is None:
            embedded = EmbeddedServer(sync=True).start()
            host, port, monitor_port = embedded.host, embedded.port, embedded.monitor_port
        label = f"{'embedded' if embedded else 'server'} {host}:{port}"
        trainer = Trainer(host, monitor_port, timeout=30.0, retries=40, retry_delay=0.25).connect()
        for name, make in zip(TEAM_NAMES, (behaviour, opponent or behaviour), strict=True):
            teams.append(Team(name, players, make, host, port, robot_type).start())
            say(f"{name}: {players} player(s) joined")
        trainer.request_full_state()
        tracks: dict[tuple[str, int], AgentTrack] = {}
        ball_path: list[tuple[float, float]] = []

        def next_state() -> MonitorState:
            for t in teams:
                for m in t.members:
                    if m.error is not None:
                        raise AgentError(f"{m.team} #{m.unum} failed: {m.error}")
            while True:
                try:
                    return trainer.receive(timeout=30.0)
                except CycleTimeout:
                    raise AgentError("the match stalled: no monitor message for 30 s") from None
                except ProtocolError:  # the scene changed (robots joined): start from a full state
                    trainer.request_full_state()

        st = next_state()
        # the game clock stands still before kick-off: count the players' cycles instead
        while min(m.player.cycles for t in teams for m in t.members) < PREPARE_CYCLES:
            st = next_state()
        trainer.kick_off("Left")
        say(f"kick-off at t = {st.time:.2f} s")
        t0 = st.time
        ball_start = st.ball
        last_say = t0
        first_touch = first_move = None
        wall0 = time.monotonic()
        while st.time is None or st.time < t0 + seconds:
            st = next_state()
            now = (st.time or t0) - t0
            if st.ball is not None:
                ball_path.append((st.ball[0], st.ball[1]))
                if first_move is None and ball_start is not None and math.hypot(
                        st.ball[0] - ball_start[0], st.ball[1] - ball_start[1]) > BALL_MOVED:
                    first_move = now
            for a in st.agents:
                if a.unum is None:
                    continue
                x, y, _ = a.position
                tr = tracks.setdefault((a.side, a.unum), AgentTrack())
                tr.add(x, y, st.ball)
                if first_touch is None and tr.touches:
                    first_touch = now
            if st.time is not None and st.time - last_say >= progress_every:
                last_say = st.time
                say(f"t = {st.time - t0:.0f} s, score {st.score_left or 0}:{st.score_right or 0}, "
                    f"{st.play_mode_name}, ball at ({st.ball[0]:.2f}, {st.ball[1]:.2f})" if st.ball else "")
            if wall_timeout is not None and time.monotonic() - wall0 > wall_timeout:
                raise AgentError(f"the match took longer than {wall_timeout:.0f} s of wall time")
        wall = time.monotonic() - wall0
        rows: list[dict[str, Any]] = []
        for t in teams:
            t.stop()
            for s in t.summaries():
                rows.append(_agent_row(s, tracks.get((s.side or "", s.unum))))
        errors = [f"{r['team']} #{r['unum']}: {r['error']}" for r in rows if r["error"]]
        if errors:
            raise AgentError("player(s) failed: " + "; ".join(errors))
        return MatchReport((st.score_left or 0, st.score_right or 0), ball_start, st.ball,
                           (st.time or t0) - t0, label, tuple(rows), tuple(ball_path),
                           {f"{side} {u}": tuple(tr.path) for (side, u), tr in tracks.items()},
                           first_touch, first_move, wall)
    finally:
        for t in teams:
            t.stop()
        if trainer is not None:
            trainer.close()
        if embedded is not None:
            embedded.stop()


__all__ = ["AgentTrack", "MatchReport", "run_match"]
