"""The ping trial: connect, do the handshake, hold all joints for some cycles, print one line."""

from __future__ import annotations

from agent.comm.connection import Connection
from agent.runtime import Player
from agent.skills.joints import JointController


def ping(host: str, port: int, *, sync: bool = False, robot_type: int = 0, unum: int = 0,
         team: str = "nao3d", timeout: float = 5.0, retries: int = 3, cycles: int = 50) -> int:
    """Run the trial; prints the summary line and returns the exit status (0)."""
    conn = Connection(host, port, sync_mode=sync, timeout=timeout, retries=retries)
    with conn:
        player = Player(conn)
        player.join(robot_type, unum, team)
        hold = JointController(robot_type).hold_all()
        player.run(lambda _w: hold, cycles)
        p, s = player.perception, conn.stats
        print(
            f"ok: unum {conn.unum} side {conn.side}, server time "
            f"{p.time}, play mode {p.game_state.play_mode if p.game_state else '?'}, "
            f"{s.received} perceptions, {s.lost} lost, {s.late} late"
        )
    return 0
