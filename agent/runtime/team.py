"""A team in one process: one thread per player, each a :class:`Player` on its own connection.

In sync mode the server waits every cycle for the ``(syn)`` of all connected agents, so each
thread simply runs its own loop; a player that fails ends its loop (its error is kept) and closes
its connection, so the server goes on with the others.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

from agent.comm.connection import Connection
from agent.errors import AgentError
from agent.runtime.player import Player
from agent.skills.action import Action
from agent.world import World


class Behaviour(Protocol):
    """What a team's player runs every cycle (e.g. :class:`agent.soccer.SoccerPlayer`)."""

    falls: int
    getups: int
    fall_angle: float

    def act(self, world: World) -> Action: ...


#: (robot type, unum) → a fresh behaviour for that player.
BehaviourFactory = Callable[[int, int], Behaviour]


@dataclass(frozen=True, slots=True)
class PlayerSummary:
    """What one player did: cycles run, cycles lost, falls, get-ups, and its error if it failed."""

    team: str
    side: str | None
    unum: int
    cycles: int
    lost: int
    falls: int
    getups: int
    error: str | None = None

    def as_json(self) -> dict[str, Any]:
        return {"team": self.team, "side": self.side, "unum": self.unum, "cycles": self.cycles,
                "lost": self.lost, "falls": self.falls, "getups": self.getups, "error": self.error}


class TeamPlayer:
    """One player's thread: join, then act every cycle until the team stops or the server closes."""

    def __init__(self, team: str, unum: int, robot_type: int, behaviour: Behaviour, conn: Connection) -> None:
        self.team, self.unum, self.robot_type = team, unum, robot_type
        self.behaviour = behaviour
        self.player = Player(conn, World(robot_type, behaviour.fall_angle))
        self.joined = threading.Event()
        self.error: str | None = None
        self.thread = threading.Thread(target=self._run, name=f"{team}-{unum}", daemon=True)
        self._stop: threading.Event | None = None

    def start(self, stop: threading.Event) -> None:
        self._stop = stop
        self.thread.start()

    def _run(self) -> None:
        assert self._stop is not None
        conn = self.player.conn
        try:
            self.player.join(self.robot_type, self.unum, self.team)
            self.joined.set()
            while not self._stop.is_set():
                self.player.step(self.behaviour.act(self.player.world))
        except Exception as e:  # noqa: BLE001 - any failure ends this player only, kept for the report
            if not self._stop.is_set() or not isinstance(e, (AgentError, OSError)):
                self.error = f"{type(e).__name__}: {e}"
        finally:
            self.joined.set()  # (also on failure: nobody waits forever)
            conn.close()

    def summary(self) -> PlayerSummary:
        return PlayerSummary(self.team, self.player.world.side, self.unum, self.player.cycles,
                             self.player.conn.stats.lost, self.behaviour.falls, self.behaviour.getups,
                             self.error)


class Team:
    """``players`` robots of team ``name`` (unums 1..N) on ``host:port``, one thread each."""

    def __init__(self, name: str, players: int, behaviour: BehaviourFactory, host: str = "127.0.0.1",
                 port: int = 3100, robot_type: int = 0, sync: bool = True, timeout: float = 10.0) -> None:
        if not 1 <= players <= 11:
            raise ValueError(f"a team has 1 to 11 players, got {players}")
        self.name = name
        self.stop_event = threading.Event()
        self.members = [
            TeamPlayer(name, u, robot_type, behaviour(robot_type, u),
                       Connection(host, port, sync_mode=sync, timeout=timeout, retries=20, retry_delay=0.25))
            for u in range(1, players + 1)]

    def start(self, join_timeout: float = 60.0) -> Team:
        """Start the players one after the other (each joined before the next connects)."""
        for m in self.members:
            m.start(self.stop_event)
            if not m.joined.wait(join_timeout):
                raise AgentError(f"{self.name} #{m.unum} did not join within {join_timeout:.0f} s")
            if m.error is not None:
                raise AgentError(f"{self.name} #{m.unum} failed to join: {m.error}")
        return self

    @property
    def running(self) -> bool:
        return any(m.thread.is_alive() for m in self.members)

    def stop(self, timeout: float = 10.0) -> None:
        """Stop every player's loop and close its connection."""
        self.stop_event.set()
        for m in self.members:
            if m.thread.is_alive():
                m.thread.join(timeout)
            m.player.conn.close()

    def summaries(self) -> list[PlayerSummary]:
        return [m.summary() for m in self.members]


__all__ = ["Behaviour", "BehaviourFactory", "PlayerSummary", "Team", "TeamPlayer"]
