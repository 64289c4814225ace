"""``nao3d match``: two soccer teams headless on the embedded simulator (or a given server)."""

from __future__ import annotations

import argparse
import math
import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

from agent.cli.walk import _server
from agent.runtime.match import MatchReport, run_match
from agent.settings import load_settings
from agent.soccer import SoccerPlayer
from agent.world.field import field


def configure(p: argparse.ArgumentParser) -> None:
    """The match's arguments."""
    p.add_argument("--players", type=int, default=2, help="players per team (1..11)")
    p.add_argument("--seconds", type=float, default=60.0, help="simulated seconds to play after kick-off")
    p.add_argument("--server", metavar="HOST:PORT",
                   help="a running rcssserver3d or mjsim in sync mode (default: start the embedded simulator)")
    p.add_argument("--monitor-port", type=int, help="monitor port of --server (default from config)")
    p.add_argument("--type", type=int, default=0, choices=range(5), metavar="0..4", help="robot type")
    p.add_argument("--plot", metavar="FILE.png", help="draw the field with the ball's and each robot's track")
    p.add_argument("--json", action="store_true", help="print one JSON object as the last line")


def print_report(r: MatchReport) -> None:
    """Score, ball and one line per agent."""
    print(f"score {r.score[0]}:{r.score[1]} after {r.seconds:.1f} s on {r.server}; ball moved "
          f"{r.ball_moved:.2f} m {r.ball_start} -> {r.ball_end} (at most {r.ball_travel:.2f} m from its start)")
    for a in r.agents:
        mb = a["min_ball_distance"]
        print(f"  {a['team']} #{a['unum']} ({a['side']}): {a['cycles']} cycles, {a['lost']} lost, "
              f"{a['falls']} falls, {a['getups']} get-ups, walked {a['distance']} m, closest to the ball "
              f"{mb} m, {a['touches']} contacts")


def plot_match(r: MatchReport, path: str) -> None:
    """The field with the ball's and every robot's ground-truth track."""
    import matplotlib  # only for --plot

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    f = field()
    fig, ax = plt.subplots(figsize=(9, 6))
    ax.add_patch(plt.Rectangle((-f.half_length, -f.half_width), f.length, f.width, fill=False))
    ax.plot([0, 0], [-f.half_width, f.half_width], "k-", lw=0.5)
    for name, track in r.tracks.items():
        if track:
            xs, ys = zip(*track, strict=True)
            ax.plot(xs, ys, lw=1, label=name)
    if r.ball_path:
        xs, ys = zip(*r.ball_path, strict=True)
        ax.plot(xs, ys, "k-", lw=2, label="ball")
    ax.set_aspect("equal")
    ax.set_title(f"score {r.score[0]}:{r.score[1]}, {r.seconds:.0f} s")
    ax.legend(fontsize=7, loc="upper right")
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _interrupt(signum: int, _frame: FrameType | None) -> None:
    raise KeyboardInterrupt(f"signal {signum}")


@contextmanager
def interruptible() -> Iterator[None]:
    """SIGTERM and SIGINT (even where a shell ignores it) raise KeyboardInterrupt, so that the
    match's cleanup stops the teams and the server it started."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {s: signal.signal(s, _interrupt) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def run(args: argparse.Namespace) -> int:
    """Play a headless match between two teams of this agent; print the score and a per-agent summary."""
    if not (math.isfinite(args.seconds) and 0 < args.seconds <= 1200):
        raise ValueError(f"--seconds must be in (0, 1200], got {args.seconds}")
    if not 1 <= args.players <= 11:
        raise ValueError(f"--players must be 1..11, got {args.players}")
    srv = load_settings(args.type).section("server")
    host: str | None = None
    port, mport = int(srv["port"]), int(srv["monitor_port"])
    if args.server:
        host, port = _server(args.server)
    if args.monitor_port is not None:
        mport = args.monitor_port
    say = (lambda m: print(m, file=sys.stderr)) if args.json else print
    with interruptible():
        report = run_match(args.players, args.seconds, lambda t, u: SoccerPlayer(t, u), host, port, mport,
                           args.type, progress=say)
    if args.plot:
        plot_match(report, args.plot)
    if args.json:
        print(report.json_line())
    else:
        print_report(report)
    return 0
