"""``nao3d`` command line. Subcommands register in :data:`COMMANDS` (others may add theirs)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

from agent.connection import Connection
from agent.errors import AgentError
from agent.joints import JointController

#: name → (configure parser, run); ``run(args)`` returns the exit status.
COMMANDS: dict[str, tuple[Callable[[argparse.ArgumentParser], None],
                          Callable[[argparse.Namespace], int]]] = {}


def command(name: str, configure: Callable[[argparse.ArgumentParser], None]):  # type: ignore[no-untyped-def]
    """Decorator registering ``run`` as subcommand ``name``."""

    def deco(run: Callable[[argparse.Namespace], int]) -> Callable[[argparse.Namespace], int]:
        COMMANDS[name] = (configure, run)
        return run

    return deco


def add_server_args(p: argparse.ArgumentParser) -> None:
    """--host/--port/--sync/--type/--unum/--team/--timeout, shared by agent subcommands."""
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--port", type=int, default=3100)
    p.add_argument("--sync", action="store_true", help="server runs in sync mode: send (syn)")
    p.add_argument("--type", type=int, default=0, choices=range(5), help="robot type 0-4")
    p.add_argument("--unum", type=int, default=0, help="uniform number (0 = server picks)")
    p.add_argument("--team", default="nao3d")
    p.add_argument("--timeout", type=float, default=5.0, help="seconds to wait per perception")
    p.add_argument("--retries", type=int, default=3, help="connection attempts after the first")


def _ping_args(p: argparse.ArgumentParser) -> None:
    add_server_args(p)
    p.add_argument("--cycles", type=int, default=50, help="cycles to run after init")


@command("ping", _ping_args)
def ping(args: argparse.Namespace) -> int:
    """Connect, do the handshake, hold all joints for some cycles, print one summary line."""
    conn = Connection(args.host, args.port, sync_mode=args.sync, timeout=args.timeout,
                      retries=args.retries)
    with conn:
        p = conn.handshake(args.type, args.unum, args.team)
        hold = JointController(args.type).hold_all()
        for _ in range(args.cycles):
            p = conn.step(hold)
        s = conn.stats
        print(
            f"ok: unum {conn.unum} side {conn.side}, server time "
            f"{p.time}, play mode {p.game_state.play_mode if p.game_state else '?'}, "
            f"{s.received} perceptions, {s.lost} lost, {s.late} late"
        )
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every registered subcommand."""
    parser = argparse.ArgumentParser(prog="nao3d", description="NAO agent for rcssserver3d")
    sub = parser.add_subparsers(dest="command", required=True)
    for name, (configure, run) in COMMANDS.items():
        p = sub.add_parser(name, help=(run.__doc__ or "").strip().splitlines()[0])
        configure(p)
        p.set_defaults(_run=run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point: exit status 0 on success, 1 with a one-line reason on failure."""
    args = build_parser().parse_args(argv)
    try:
        return int(args._run(args))
    except (AgentError, OSError, ValueError) as e:
        print(f"nao3d: error: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("nao3d: interrupted", file=sys.stderr)
        return 130


from agent import walkcli as _walkcli  # noqa: E402,F401  (registers the "walk" subcommand)

if __name__ == "__main__":  # `python -m agent.cli`: run the imported module, where commands register
    from agent.cli import main as _main

    sys.exit(_main())
