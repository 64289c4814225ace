"""``python -m agent.optimise.getup_trial front|back [--config FILE] [--server HOST:PORT]``: one get-up trial.

The robot crouches, is beamed and is tipped over by its ankle pitch joints (as in
tests/walk/test_getup.py); once the fall detector reports the fall, the get-up motion of
:func:`agent.scenarios.getup.get_up` plays. Prints one JSON line: ``ok`` (upright at the end),
``side`` (the side it fell on) and ``seconds`` (simulated, from the detection to standing,
without the judging pause). Stands in for a ``nao3d getup`` command until one exists.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from contextlib import ExitStack

from agent.comm.connection import Connection
from agent.comm.embedded import EmbeddedServer
from agent.runtime import Player
from agent.scenarios.getup import GETUP_SETTLE_CYCLES, get_up
from agent.settings import load_settings
from agent.skills.action import Action
from agent.skills.getup import crouch_pose
from agent.skills.motion import CYCLE, Servo
from agent.world import World

TIP_DEG = {"front": 75.0, "back": -45.0}  # ankle pitch that tips the crouching robot over


def trial(host: str, port: int, robot_type: int, side: str, config: str | None) -> dict[str, object]:
    """Tip the robot over on ``side`` and get it up; the JSON-ready result."""
    settings = load_settings(robot_type, config)
    ctl = settings.section("control")
    servo = Servo(robot_type, float(ctl["p_gain"]), bool(ctl["feed_forward"]), bool(ctl["scale_legs"]))
    leg_bend = float(settings["gait.leg_bend"])
    conn = Connection(host, port, sync_mode=bool(settings["server.sync"]),
                      timeout=float(settings["server.connect_timeout"]),
                      retries=int(settings["server.connect_retries"]), retry_delay=0.25)
    try:
        player = Player(conn, World(robot_type, float(settings["balance.fall_angle"])))
        player.join(robot_type, 1, "getup")
        pose = crouch_pose(robot_type, leg_bend)

        def hold(w: World) -> Action:
            return servo.action(w.p.joints, pose, pose)

        player.run(hold, 40)
        player.step(Action(hold(player.world).joints, beam=(-1.0, 0.0, 0.0)))
        player.run(hold, 25)
        tip = dict(pose)
        tip["rlj5"] = tip["llj5"] = math.radians(TIP_DEG[side])
        player.run(lambda w: None if w.fall.fallen else servo.action(w.p.joints, tip, tip), 100)
        if not player.world.fall.fallen:
            return {"ok": False, "side": None, "seconds": 0.0, "error": "did not fall"}
        lying = player.world.fall.side or side
        t0 = player.perception.time or 0.0
        ok = get_up(player, robot_type, lying, leg_bend, lambda m: print(m, file=sys.stderr))
        seconds = (player.perception.time or t0) - t0 - GETUP_SETTLE_CYCLES * CYCLE
        return {"ok": bool(ok), "side": lying, "seconds": round(max(0.0, seconds), 3)}
    finally:
        conn.close()


def main(argv: list[str] | None = None) -> int:
    """Run one trial on the embedded simulator (or ``--server``); print its JSON line."""
    ap = argparse.ArgumentParser(prog="python -m agent.optimise.getup_trial")
    ap.add_argument("side", choices=("front", "back"))
    ap.add_argument("--type", type=int, default=0, choices=range(5))
    ap.add_argument("--config", metavar="FILE.toml")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--server", metavar="HOST:PORT")
    ap.add_argument("--monitor-port", type=int, help="accepted like nao3d walk's; the trial needs no monitor")
    args = ap.parse_args(argv)
    with ExitStack() as stack:
        if args.server:
            host, _, port = args.server.rpartition(":")
            addr = (host, int(port))
        else:
            srv = stack.enter_context(EmbeddedServer(sync=True, seed=args.seed))
            addr = (srv.host, srv.port)
        print(json.dumps(trial(*addr, args.type, args.side, args.config)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
