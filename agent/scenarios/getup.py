"""The get-up trial: after a fall, play the key-frame get-up for the side it lies on and judge it."""

from __future__ import annotations

from collections.abc import Callable

from agent.runtime import Player
from agent.skills.action import Action
from agent.skills.getup import GetUp
from agent.world import World

GETUP_SETTLE_CYCLES = 50  # stand still this long after the motion before judging it
GETUP_RETRIES = 3  # a get-up from the front can end on the back: retry for the side it lies on
GETUP_MAX_SECONDS = 40.0  # the motions, their waits to lie still and the retries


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
