"""``nao3d ping``: connect, do the handshake, hold all joints for some cycles, print one line."""

from __future__ import annotations

import argparse

from agent.scenarios.ping import ping


def configure(p: argparse.ArgumentParser) -> None:
    """--host/--port/--sync/--type/--unum/--team/--timeout/--retries and --cycles."""
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--port", type=int, default=3100)
    p.add_argument("--sync", action="store_true", help="server runs in sync mode: send (syn)")
    p.add_argument("--type", type=int, default=0, choices=range(5), help="robot type 0-4")
    p.add_argument("--unum", type=int, default=0, help="uniform number (0 = server picks)")
    p.add_argument("--team", default="nao3d")
    p.add_argument("--timeout", type=float, default=5.0, help="seconds to wait per perception")
    p.add_argument("--retries", type=int, default=3, help="connection attempts after the first")
    p.add_argument("--cycles", type=int, default=50, help="cycles to run after init")


def run(args: argparse.Namespace) -> int:
    """Connect, do the handshake, hold all joints for some cycles, print one summary line."""
    return ping(args.host, args.port, sync=args.sync, robot_type=args.type, unum=args.unum,
                team=args.team, timeout=args.timeout, retries=args.retries, cycles=args.cycles)
