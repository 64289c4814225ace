"""The one cycle loop of a player: send the cycle's action, receive, update the world, observe.

Every scenario and command runs through :class:`Player`: a skill is called with the world and
returns an :class:`~agent.skills.action.Action` (or None to stop), which is encoded once and sent
with the cycle's ``(syn)``; the next perception updates the :class:`~agent.world.World` before
anything else reads it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

from agent.comm.connection import Connection
from agent.comm.perception import Perception
from agent.skills.action import Action
from agent.world import World

#: A skill as the loop sees it: the world in, this cycle's action out (None: stop).
Skill = Callable[[World], Action | None]


class Player:
    """One robot on one connection: handshake, then cycles of action → perception → world.

    ``observers`` are called with every new perception after the world is updated (e.g. to read
    the monitor stream in step with the cycle)."""

    def __init__(self, conn: Connection, world: World | None = None,
                 observers: Iterable[Callable[[Perception], None]] = ()) -> None:
        self.conn = conn
        self.world = world or World()
        self.observers = list(observers)
        self.cycles = 0

    def join(self, robot_type: int = 0, unum: int = 0, team: str = "nao3d") -> Perception:
        """Connect, send scene and init, wait for the server's confirmation (see
        :meth:`Connection.handshake`); the last perception updates the world."""
        self.conn.connect()
        p = self.conn.handshake(robot_type, unum, team)
        self.world.update(p)
        return p

    @property
    def perception(self) -> Perception:
        """The latest perception."""
        return self.world.p

    def step(self, action: Action) -> Perception:
        """Send ``action`` (plus ``(syn)`` in sync mode), receive the next perception, update the
        world and tell the observers."""
        self.conn.end_cycle(action.encode())
        p = self.conn.receive()
        self.world.update(p)
        for observe in self.observers:
            observe(p)
        self.cycles += 1
        return p

    def run(self, skill: Skill, max_cycles: int) -> int:
        """Step with ``skill``'s actions until it returns None or ``max_cycles`` cycles ran;
        returns the number of cycles run."""
        for n in range(max_cycles):
            action = skill(self.world)
            if action is None:
                return n
            self.step(action)
        return max_cycles
