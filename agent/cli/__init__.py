"""``nao3d`` command line: the subcommands are listed in :data:`COMMANDS`."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

from agent.cli import getup, match, optimize, ping, team, walk
from agent.errors import AgentError

#: name → (configure parser, run); ``run(args)`` returns the exit status.
COMMANDS: dict[str, tuple[Callable[[argparse.ArgumentParser], None],
                          Callable[[argparse.Namespace], int]]] = {
    "ping": (ping.configure, ping.run),
    "walk": (walk.configure, walk.run),
    "getup": (getup.configure, getup.run),
    "team": (team.configure, team.run),
    "match": (match.configure, match.run),
    "optimize": (optimize.configure, optimize.run),
}


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand of :data:`COMMANDS`."""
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
