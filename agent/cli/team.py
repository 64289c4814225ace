"""``nao3d team``: a team of soccer players on a running server, one thread per player in this process."""

from __future__ import annotations

import argparse
import json
import time

from agent.cli.match import interruptible
from agent.cli.walk import _server
from agent.runtime.team import PlayerSummary, Team
from agent.settings import load_settings
from agent.soccer import SoccerPlayer


def configure(p: argparse.ArgumentParser) -> None:
    """The team's arguments."""
    p.add_argument("--name", required=True, help="team name")
    p.add_argument("--players", type=int, default=2, help="players (unums 1..N; 1 is the goalkeeper)")
    p.add_argument("--server", metavar="HOST:PORT", help="rcssserver3d or mjsim (default from config)")
    p.add_argument("--type", type=int, default=0, choices=range(5), metavar="0..4", help="robot type")
    p.add_argument("--seconds", type=float, default=None,
                   help="stop after this much wall time (default: until Ctrl-C or the server closes)")
    p.add_argument("--json", action="store_true", help="print one JSON object as the last line")


def print_summaries(rows: list[PlayerSummary]) -> None:
    """One line per player."""
    for s in rows:
        err = f", error {s.error}" if s.error else ""
        print(f"{s.team} #{s.unum} ({s.side}): {s.cycles} cycles, {s.lost} lost, {s.falls} falls, "
              f"{s.getups} get-ups{err}")


def run(args: argparse.Namespace) -> int:
    """Start a team of soccer players (one process, one thread and connection per player)."""
    srv = load_settings(args.type).section("server")
    host, port = _server(args.server) if args.server else (str(srv["host"]), int(srv["port"]))
    team = Team(args.name, args.players, lambda t, u: SoccerPlayer(t, u), host, port, args.type,
                sync=bool(srv["sync"]))
    try:
        with interruptible():
            team.start()
            print(f"{args.name}: {args.players} player(s) on {host}:{port}; Ctrl-C stops")
            t0 = time.monotonic()
            while team.running and (args.seconds is None or time.monotonic() - t0 < args.seconds):
                time.sleep(0.2)
    except KeyboardInterrupt:
        print(f"{args.name}: interrupted")
    finally:
        team.stop()
    rows = team.summaries()
    print_summaries(rows)
    if args.json:
        print(json.dumps({"team": args.name, "agents": [s.as_json() for s in rows]}))
    return 1 if any(s.error for s in rows) else 0
