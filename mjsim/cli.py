"""Command line: ``mjsim [--sync] [--agent-port N] [--monitor-port N] [--seed N] ...``."""

from __future__ import annotations

import argparse
import logging
import signal
import sys

from mjsim.physics import ENV, PhysicsError, load
from mjsim.server import Server


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``mjsim``."""
    p = argparse.ArgumentParser(
        prog="mjsim",
        description="MuJoCo simulator speaking the rcssserver3d 0.7.3 protocol (127.0.0.1).",
    )
    p.add_argument("--sync", action="store_true",
                   help="sync mode: step once every agent has sent (syn)")
    p.add_argument("--agent-port", type=int, default=3100, help="agent port (default 3100)")
    p.add_argument("--monitor-port", type=int, default=3200,
                   help="monitor/trainer port (default 3200)")
    p.add_argument("--realtime", action=argparse.BooleanOptionalAction, default=None,
                   help="wait for a 20 ms tick per cycle (default: on, off with --sync)")
    p.add_argument("--seed", type=int, default=0, help="seed of beam and vision noise")
    p.add_argument("--sync-timeout", type=float, default=10.0,
                   help="sync mode: drop an agent silent for this many seconds (default 10)")
    p.add_argument("--no-noise", action="store_true", help="no beam/vision noise")
    p.add_argument("--png", metavar="DIR",
                   help="write offscreen frames to DIR as PNG (needs GL, e.g. MUJOCO_GL=egl)")
    p.add_argument("--png-every", type=int, default=25, metavar="N",
                   help="render every N-th cycle (default 25 = 2 frames per simulated s)")
    p.add_argument("--physics", metavar="NAME", default=None,
                   help=f"physics profile of config/physics.toml (default: ${ENV} or 'default'; "
                        "'calibrated' follows rcssserver3d closest, 'legacy': before it)")
    p.add_argument("-v", "--verbose", action="store_true", help="log every connection")
    return p


def main(argv: list[str] | None = None) -> int:
    """Run the server until SIGINT/SIGTERM; returns the exit status."""
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="mjsim: %(message)s")
    for port in (args.agent_port, args.monitor_port):
        if not 0 <= port <= 65535:
            print(f"mjsim: port {port} out of range 0..65535", file=sys.stderr)
            return 2
    try:
        physics = load(args.physics)
    except PhysicsError as e:
        print(f"mjsim: {e}", file=sys.stderr)
        return 2
    try:
        srv = Server(sync=args.sync, agent_port=args.agent_port, monitor_port=args.monitor_port,
                     realtime=args.realtime, seed=args.seed, sync_timeout=args.sync_timeout,
                     noise=not args.no_noise, render_dir=args.png,
                     render_every=args.png_every, physics=physics)
    except OSError as e:
        print(f"mjsim: {e.strerror or e}", file=sys.stderr)
        return 1

    def _stop(signum: int, _frame: object) -> None:
        srv.stop()

    signal.signal(signal.SIGINT, _stop)
    signal.signal(signal.SIGTERM, _stop)
    mode = "sync" if srv.sync else "async"
    rt = "real-time" if srv.realtime else "as fast as possible"
    print(f"mjsim: agents on 127.0.0.1:{srv.agent_port}, monitor on 127.0.0.1:"
          f"{srv.monitor_port} ({mode}, {rt}, seed {args.seed})", file=sys.stderr, flush=True)
    srv.run()
    print("mjsim: stopped", file=sys.stderr)
    return 0
