"""Benchmark of walking on the embedded simulator: speed, turn rate and the agent's think time.

Prints: the forward speed reached without falling over (at least) 20 m of omnidirectional walking
(goal ≥ 0.5 m/s; the distance covered over the commanded time, ramps included), the turn rate in
place (goal ≥ 90°/s), and the agent's think time per cycle (parse + gait + solve + encode, goal
≤ 1 ms median). Ground truth from the monitor stream.

The walks run on the embedded simulator and, in the same run, on a reference server when one is
given: ``--server HOST:PORT`` (a running rcssserver3d in sync mode; its monitor port from
``--monitor-port``, default PORT + 100) or ``--rcss`` (a fresh local rcssserver3d per walk, found as
bench_sim.py finds it); ``--no-embedded`` walks on the reference only. The think time is measured
on recorded perceptions, labelled with the machine.

    python scripts/bench_walk.py [--server HOST:PORT | --rcss] [--speeds 0.5,0.6] [--turn-rates 90]
"""

from __future__ import annotations

import argparse
import contextlib
import math
import statistics
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import mjsim
from agent import parse_perception
from agent.comm.rcss_local import LocalRcssServer

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchutil import machine  # noqa: E402

from agent.scenarios.walk import OmniSchedule, WalkSpec, make_generator, run_walk  # noqa: E402
from agent.settings import load_settings  # noqa: E402
from agent.skills.motion import Servo  # noqa: E402
from agent.skills.walk import WalkSession  # noqa: E402
from agent.world import World  # noqa: E402

Target = Callable[[], contextlib.AbstractContextManager[tuple[str, int, int]]]


@contextlib.contextmanager
def embedded() -> Iterator[tuple[str, int, int]]:
    with mjsim.start_server(sync=True, seed=0) as srv:
        yield "127.0.0.1", srv.agent_port, srv.monitor_port


def remote(host: str, port: int, monitor: int) -> Target:
    @contextlib.contextmanager
    def target() -> Iterator[tuple[str, int, int]]:
        yield host, port, monitor
        time.sleep(1.0)  # let the server drop the agent before the next walk
    return target


def local_rcss() -> Target:
    @contextlib.contextmanager
    def target() -> Iterator[tuple[str, int, int]]:
        srv = LocalRcssServer(sync=True).start()
        try:
            yield srv.host, srv.agent_port, srv.monitor_port
        finally:
            srv.stop()
    return target


def _walk(spec: Any, overrides: dict[str, float], max_seconds: float,
          target: Target = embedded) -> tuple[str, float, float, bool]:
    settings = load_settings(0, overrides=overrides)
    with target() as (host, port, mport):
        r = run_walk(spec, host, port, mport, 0, settings, max_seconds=max_seconds)
    if r.measured is None:
        return "fell" if r.fell else "no ground truth", 0.0, 0.0, r.fell
    return "ok", r.measured[0], r.measured[2], r.fell


def think_time(cycles: int) -> list[float]:
    """µs per cycle of parse + gait + solve + encode on recorded perceptions, walking at 0.3 m/s."""
    from pathlib import Path

    fx = Path(__file__).resolve().parents[1] / "tests/fixtures/rcssserver3d-0.7.3/transcripts"
    msgs = [line.split("\t", 1)[1].encode() for line in (fx / "t1_type0_beam_still_recv.txt").read_text().splitlines()]
    settings = load_settings(0)
    spec = WalkSpec(vx=0.3, seconds=1e9)
    gen = make_generator(spec, 0, settings)
    session = WalkSession(gen, 0, Servo(0), schedule=OmniSchedule(spec, 0.0))
    world = World(0)
    out = []
    for k in range(cycles):
        payload = msgs[k % len(msgs)]
        t0 = time.perf_counter()
        p = parse_perception(payload)
        world.update(p)
        session.act(world).encode()
        out.append((time.perf_counter() - t0) * 1e6)
    return out[200:]  # after the settle phase: walking cycles


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--distance", type=float, default=20.0, help="m of forward walking per speed")
    ap.add_argument("--speeds", default="0.5,0.55,0.6,0.65", help="commanded forward speeds (m/s)")
    ap.add_argument("--turn-rates", default="60,90,120", help="commanded turn rates (deg/s)")
    ref = ap.add_mutually_exclusive_group()
    ref.add_argument("--server", metavar="HOST:PORT", help="also walk on this running server (sync mode)")
    ref.add_argument("--rcss", action="store_true", help="also walk on a local rcssserver3d")
    ap.add_argument("--monitor-port", type=int, help="the --server's monitor port (default PORT + 100)")
    ap.add_argument("--no-embedded", action="store_true", help="walk on the reference server only")
    a = ap.parse_args()
    print(f"machine: {machine()}")
    servers: dict[str, Target] = {} if a.no_embedded else {"embedded simulator": embedded}
    if a.server:
        host, _, port = a.server.rpartition(":")
        servers[f"server {a.server}"] = remote(host or "127.0.0.1", int(port),
                                               a.monitor_port or int(port) + 100)
    elif a.rcss:
        servers[f"local rcssserver3d ({LocalRcssServer(sync=True).binary})"] = local_rcss()
    got = {label: walk_on(label, target, a) for label, target in servers.items()}
    if len(got) == 2:
        (ea, (es, eany, et)), (ra, (rs, rany, rt)) = got.items()
        print(f"{ra} / {ea}: fastest walk without falling {rany:.3f} / {eany:.3f} m/s "
              f"= {rany / eany if eany else float('nan'):.2f}; turn rate {rt:.1f} / {et:.1f} deg/s "
              f"= {rt / et if et else float('nan'):.2f}")
    tt = think_time(1500)
    print(f"think time per cycle (parse + gait + solve + encode): median {statistics.median(tt):.0f} µs, "
          f"p95 {sorted(tt)[int(0.95 * len(tt))]:.0f} µs (goal <= 1000 µs median)")


def walk_on(server: str, target: Target, a: argparse.Namespace) -> tuple[float, float, float]:
    """(speed over the distance, fastest speed without falling at any distance, turn rate) on a server."""
    print(f"forward speed over at least {a.distance:g} m ({server}, robot type 0, coupled hips):")
    best = best_any = 0.0
    for v in (float(s) for s in a.speeds.split(",")):
        secs = 1.2 * a.distance / v  # the robot covers a little less than commanded: walk long enough
        over = {"omni.vx_max": max(v, 0.65)}
        status, dx, dyaw, fell = _walk(WalkSpec(vx=v, seconds=secs), over, secs + 30, target)
        speed = dx / secs if not fell else 0.0
        enough = dx >= a.distance
        print(f"  command {v:.2f} m/s for {secs:5.1f} s: {status:4s} {dx:7.2f} m, "
              f"heading {math.degrees(dyaw):+6.1f} deg -> {speed:.3f} m/s"
              f"{'' if enough or fell else f' (short of {a.distance:g} m: not counted)'}")
        if not fell:
            best_any = max(best_any, speed)
        if not fell and enough:
            best = max(best, speed)
    print(f"forward speed reached without falling over {a.distance:g} m ({server}): {best:.3f} m/s "
          f"(goal >= 0.5); fastest walk without falling {best_any:.3f} m/s")
    best_turn = 0.0
    print("turn in place for 4 s:")
    for w in (float(s) for s in a.turn_rates.split(",")):
        over = {"gait.omega_max": max(w, 90.0)}
        status, _, dyaw, fell = _walk(WalkSpec(omega=math.radians(w), seconds=4.0), over, 40, target)
        # the gait ramps up and down: measured rotation over the commanded time, unwrapped by the command
        turns = round((math.radians(w) * 4.0 - dyaw) / (2 * math.pi))
        total = math.degrees(dyaw + 2 * math.pi * turns)
        rate = total / 4.0 if not fell else 0.0
        print(f"  command {w:5.1f} deg/s: {status:4s} turned {total:7.1f} deg -> {rate:.1f} deg/s")
        if not fell:
            best_turn = max(best_turn, rate)
    print(f"turn rate in place ({server}): {best_turn:.1f} deg/s (goal >= 90)")
    return best, best_any, best_turn


if __name__ == "__main__":
    main()
