"""The one player loop without a server: one encoded action per cycle, the world updated before
the skill reads it, observers told, a skill's None stops it."""

from __future__ import annotations

from agent.comm.perception import Accel, Perception
from agent.runtime import Player
from agent.skills.action import Action
from agent.world import World


class FakeConnection:
    """Records what the loop sends; every receive returns the next perception."""

    def __init__(self) -> None:
        self.sent: list[str] = []
        self.t = 0.0

    def connect(self) -> FakeConnection:
        return self

    def handshake(self, robot_type: int, unum: int, team: str) -> Perception:
        return self._next()

    def end_cycle(self, *commands: str) -> None:
        self.sent.append("".join(commands))

    def receive(self) -> Perception:
        return self._next()

    def _next(self) -> Perception:
        self.t = round(self.t + 0.02, 2)
        return Perception(self.t, accel=Accel("torso", 0.0, 0.0, 9.81))


def test_one_action_per_cycle_until_the_skill_stops() -> None:
    conn = FakeConnection()
    seen: list[float] = []
    player = Player(conn, World(0), observers=[lambda p: seen.append(p.time)])  # type: ignore[arg-type]
    assert player.join().time == 0.02
    times: list[float | None] = []

    def skill(w: World) -> Action | None:
        times.append(w.p.time)  # the world already holds this cycle's perception
        return None if len(times) > 3 else Action({"he1": 0.5}, say="hi" if len(times) == 2 else None)

    assert player.run(skill, 10) == 3
    assert conn.sent == ["(he1 0.5)", "(he1 0.5)(say hi)", "(he1 0.5)"]
    assert times == [0.02, 0.04, 0.06, 0.08] and seen == [0.04, 0.06, 0.08]
    assert player.world.cycles == 4 and player.perception.time == 0.08
    assert player.run(lambda w: Action(), 2) == 2 and conn.sent[-2:] == ["", ""]
