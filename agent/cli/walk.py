"""``nao3d walk``: the paper's scripted walks or omnidirectional walking, measured against the plan."""

from __future__ import annotations

import argparse
import math
import sys

from agent.cli.plot import plot_walk
from agent.comm.embedded import EmbeddedServer
from agent.scenarios.walk import WalkReport, WalkSpec, run_walk, trunk_pitch
from agent.settings import load_settings
from agent.world.field import field

EXIT_FELL = 3


def configure(p: argparse.ArgumentParser) -> None:
    """The walk's arguments."""
    p.add_argument("walk", nargs="?", choices=("forward", "sideways", "turn"),
                   help="a scripted walk of the paper's section 5; omit for omnidirectional walking")
    p.add_argument("--pitch", type=float, default=None,
                   help="trunk pitch η in degrees (default: 0 for the paper's walks, [gait] omni_pitch otherwise)")
    p.add_argument("--type", type=int, default=0, choices=range(5), metavar="0..4", help="robot type")
    p.add_argument("--mode", choices=("coupled", "independent"), default="coupled",
                   help="hip yaw-pitch: one shared angle (the real NAO) or each hip free")
    p.add_argument("--server", metavar="HOST:PORT",
                   help="a running rcssserver3d or mjsim (default: start the embedded simulator)")
    p.add_argument("--monitor-port", type=int, help="monitor port of --server (default from config)")
    p.add_argument("--vx", type=float, default=0.0, help="omnidirectional: forward speed, m/s")
    p.add_argument("--vy", type=float, default=0.0, help="omnidirectional: leftward speed, m/s")
    p.add_argument("--omega", type=float, default=0.0, help="omnidirectional: turn rate, deg/s")
    p.add_argument("--seconds", type=float, default=5.0, help="omnidirectional: walking time, s")
    p.add_argument("--config", metavar="FILE.toml", help="settings overriding config/*.toml")
    p.add_argument("--plot", metavar="FILE.png", help="write CoM/ZMP/feet/θ1/φ^R over time")
    p.add_argument("--json", action="store_true", help="print one JSON object as the last line")
    p.add_argument("--seed", type=int, default=0, help="embedded simulator seed")
    p.add_argument("--start", metavar="X,Y,YAW", type=_start,
                   help="beam pose: x, y in m, heading in deg, e.g. --start=-13,-4,0 (default: [robot] beam "
                        "pose, or deep in the own half for long walks)")


def _start(text: str) -> tuple[float, float, float]:
    """``X,Y,YAW`` (m, m, deg) → beam pose (m, m, rad) inside the field."""
    parts = text.split(",")
    try:
        x, y, yaw = (float(v) for v in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--start must be X,Y,YAW (m, m, deg), got {text!r}") from None
    f = field()
    if not all(math.isfinite(v) for v in (x, y, yaw)) or abs(x) > f.half_length or abs(y) > f.half_width:
        raise argparse.ArgumentTypeError(f"--start {text!r}: x must be in ±{f.half_length:g}, "
                                         f"y in ±{f.half_width:g} m, finite")
    return x, y, math.radians(yaw)


def _server(text: str) -> tuple[str, int]:
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError(f"--server must be HOST:PORT, got {text!r}")
    return host, int(port)


def run(args: argparse.Namespace) -> int:
    """Walk a scripted or omnidirectional walk; report displacement and rotation against the plan."""
    omni = args.walk is None
    if not omni and (args.vx or args.vy or args.omega):
        raise ValueError("--vx/--vy/--omega are for omnidirectional walking; drop the walk name")
    if omni and not (args.vx or args.vy or args.omega):
        raise ValueError("give a walk (forward, sideways, turn) or --vx/--vy/--omega")
    if not (math.isfinite(args.seconds) and 0 < args.seconds <= 600):
        raise ValueError(f"--seconds must be in (0, 600], got {args.seconds}")
    settings = load_settings(args.type, args.config)
    spec = WalkSpec(None if omni else args.walk, args.vx, args.vy, math.radians(args.omega),
                    args.seconds, None if args.pitch is None else math.radians(args.pitch), args.mode,
                    args.start)
    quiet = args.json
    say = (lambda m: print(m, file=sys.stderr)) if quiet else print
    what = args.walk or f"omnidirectional vx {args.vx} m/s vy {args.vy} m/s omega {args.omega} deg/s"
    if args.server:
        host, port = _server(args.server)
        mport = args.monitor_port or int(settings["server.monitor_port"])
        say(f"walk {what} on {host}:{port}")
        report = run_walk(spec, host, port, mport, args.type, settings, f"{host}:{port}", say)
    else:
        say(f"walk {what}: starting the embedded simulator")
        with EmbeddedServer(sync=True, seed=args.seed) as srv:
            report = run_walk(spec, srv.host, srv.port, srv.monitor_port, args.type, settings,
                              "embedded", say)
    _summary(report, say)
    if args.plot:
        eta = math.degrees(trunk_pitch(spec, settings))
        say(f"plot written to {plot_walk(report, args.plot, f'{what}, η = {eta:g}°, type {args.type}')}")
    if args.json:
        print(report.json_line())
    return EXIT_FELL if report.fell else 0


def _summary(r: WalkReport, say: object) -> None:
    out = say if callable(say) else print
    p = r.planned
    out(f"planned : dx {p[0]:+.4f} m  dy {p[1]:+.4f} m  dyaw {math.degrees(p[2]):+.2f} deg")
    if r.fell:
        after = {None: "", True: "; it got up again", False: "; the get-up failed"}[r.got_up]
        out(f"FELL on its {r.fall_side or '?'} after {r.seconds:.2f} s{after}")
    elif r.measured is not None:
        m = r.measured
        out(f"measured: dx {m[0]:+.4f} m  dy {m[1]:+.4f} m  dyaw {math.degrees(m[2]):+.2f} deg "
            f"(error {100 * math.hypot(m[0] - p[0], m[1] - p[1]):.2f} cm, "
            f"{abs(math.degrees(math.remainder(m[2] - p[2], 2 * math.pi))):.2f} deg; "
            f"{r.seconds:.2f} s simulated on {r.server})")
    else:
        out("measured: no ground truth from the monitor stream")

