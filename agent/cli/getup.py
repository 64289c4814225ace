"""``nao3d getup``: tip the robot over on a side, get it up, and report whether it stood."""

from __future__ import annotations

import argparse
import sys

from agent.cli.walk import _server
from agent.comm.embedded import EmbeddedServer
from agent.scenarios.getup import STAND_SECONDS, GetupReport, run_getup, trial_setups
from agent.settings import load_settings

EXIT_LYING = 3  # some trial did not stand


def configure(p: argparse.ArgumentParser) -> None:
    """The get-up check's arguments."""
    p.add_argument("side", choices=("front", "back"), help="the side the robot is tipped over on")
    p.add_argument("--type", type=int, default=0, choices=range(5), metavar="0..4", help="robot type")
    p.add_argument("--trials", type=int, default=1,
                   help="falls to get up from (each from another beam pose and tip angle), 1..100")
    p.add_argument("--server", metavar="HOST:PORT",
                   help="a running rcssserver3d or mjsim (default: start the embedded simulator)")
    p.add_argument("--monitor-port", type=int, help="monitor port of --server (default from config)")
    p.add_argument("--config", metavar="FILE.toml", help="settings overriding config/*.toml")
    p.add_argument("--json", action="store_true", help="print one JSON object as the last line")
    p.add_argument("--seed", type=int, default=0, help="seed of the trials' beam poses and tip angles "
                   "(and of the embedded simulator)")


def run(args: argparse.Namespace) -> int:
    """Tip the robot over on its front or back, get it up; report per trial whether it stood."""
    trial_setups(args.side, args.trials, args.seed)  # bad side / trials → ValueError before connecting
    settings = load_settings(args.type, args.config)
    say = (lambda m: print(m, file=sys.stderr)) if args.json else print
    if args.server:
        host, port = _server(args.server)
        mport = args.monitor_port or int(settings["server.monitor_port"])
        say(f"get-up from the {args.side}, type {args.type}, {args.trials} trial(s) on {host}:{port}")
        report = run_getup(args.side, host, port, mport, args.type, args.trials, settings,
                           f"{host}:{port}", say, args.seed)
    else:
        say(f"get-up from the {args.side}, type {args.type}, {args.trials} trial(s): "
            "starting the embedded simulator")
        with EmbeddedServer(sync=True, seed=args.seed) as srv:
            report = run_getup(args.side, srv.host, srv.port, srv.monitor_port, args.type, args.trials,
                               settings, "embedded", say, args.seed)
    _summary(report, say)
    if args.json:
        print(report.json_line())
    return 0 if report.stood == len(report.results) else EXIT_LYING


def _summary(r: GetupReport, say: object) -> None:
    out = say if callable(say) else print
    times = [x.seconds for x in r.results if x.seconds is not None]
    took = f"; began standing {min(times):.2f}–{max(times):.2f} s after the fall" if times else ""
    out(f"stood (upright and still for {STAND_SECONDS:g} s) in {r.stood} of {len(r.results)} trial(s) "
        f"from the {r.side}, type {r.robot_type}, on {r.server}{took}; "
        f"{r.lost_cycles} cycle(s) lost, {r.late_cycles} late")
