"""Benchmark of matches: goals, time to the ball, the soccer agent's think time, match speed.

Prints, for each server (the embedded simulator and, in the same run, the reference: a fresh local
rcssserver3d 0.7.3 per match with ``--rcss``, or a running one with ``--server HOST:PORT``; both
in sync mode):
  (a) goals per half of the soccer team (left, kicks off) against an idle team (connects, beams to
      the formation and steps in place) and against a copy of itself; the default halves are
      short (``--half-seconds 60``, not the rules' 300 s): goals per *short* half;
  (b) simulated seconds from kick-off to the first touch of the ball (ground truth from the
      monitor: a torso within 0.25 m of the ball, as ``nao3d match`` counts contacts) and to the
      first ball movement (more than 5 cm from its start);
  (d) simulated seconds per wall second of the 2 v 2 match against the copy (kick-off to the end,
      all four agents' think time included).
And, on recorded perceptions (rcssserver3d transcript, its play mode rewritten to PlayOn so the
agent decides, localises and walks): (c) the think time per cycle of the full soccer agent
(parse + world update incl. localisation + behaviour + encode; goal <= 2 ms median), median and
p95, next to the walk-only think time (parse + world + walk + encode) measured in the same run.
Rounds alternate between the servers; figures are best and median of the rounds. Never asserts.

    python scripts/bench_match.py [--rcss | --server HOST:PORT] [--half-seconds 60] [--rounds 2] [--vs idle,copy]
                                [--quick] [--json]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import statistics
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchutil import best_median, machine  # noqa: E402

from agent import parse_perception  # noqa: E402
from agent.comm.rcss_local import LocalRcssServer  # noqa: E402
from agent.runtime.match import MatchReport, run_match  # noqa: E402
from agent.scenarios.walk import OmniSchedule, WalkSpec, make_generator  # noqa: E402
from agent.settings import load_settings  # noqa: E402
from agent.skills.motion import Servo  # noqa: E402
from agent.skills.walk import WalkSession  # noqa: E402
from agent.soccer import SoccerPlayer  # noqa: E402
from agent.world import World  # noqa: E402

PLAYERS = 2
TRANSCRIPT = (Path(__file__).resolve().parents[1] / "tests/fixtures/rcssserver3d-0.7.3/transcripts"
              / "t1_type0_beam_still_recv.txt")
SKIP = 200  # think-time cycles left out: prepare, beam and land phases, the walk's start

#: yields (host, port, monitor port) of a server for one match, or None for the embedded one
Target = Callable[[], contextlib.AbstractContextManager[tuple[str, int, int] | None]]


class IdlePlayer(SoccerPlayer):
    """The idle opponent: beams to the formation like the soccer player, then steps in place."""

    def decide(self, world: World, mode: str) -> tuple[float, float, float]:
        return (0.0, 0.0, 0.0)


@contextlib.contextmanager
def embedded() -> Iterator[None]:
    yield None  # run_match starts (and stops) the embedded simulator itself


@contextlib.contextmanager
def local_rcss() -> Iterator[tuple[str, int, int]]:
    srv = LocalRcssServer(sync=True).start()
    try:
        yield srv.host, srv.agent_port, srv.monitor_port
    finally:
        srv.stop()


def remote(host: str, port: int, monitor: int) -> Target:
    @contextlib.contextmanager
    def target() -> Iterator[tuple[str, int, int]]:
        yield host, port, monitor
        time.sleep(2.0)  # let the server drop the agents before the next match
    return target


def match(target: Target, seconds: float, idle: bool) -> MatchReport:
    """One 2 v 2 match of ``seconds`` simulated s: soccer (left) against idle or a copy."""
    with target() as where:
        host, port, mport = where if where is not None else (None, 3100, 3200)
        return run_match(PLAYERS, seconds, lambda t, u: SoccerPlayer(t, u), host, port, mport,
                         opponent=(lambda t, u: IdlePlayer(t, u)) if idle else None,
                         wall_timeout=max(600.0, 20 * seconds))


def think_times(cycles: int) -> tuple[list[float], list[float]]:
    """µs per cycle, (full soccer agent, walk only), on the recorded perceptions in PlayOn; the two
    loops alternate in blocks of 100 cycles so that load hits both alike."""
    msgs = [line.split("\t", 1)[1].replace("(pm BeforeKickOff)", "(pm PlayOn)").encode()
            for line in TRANSCRIPT.read_text().splitlines()]
    settings = load_settings(0)
    soccer, sworld = SoccerPlayer(0, 2, settings), World(0, SoccerPlayer(0, 2, settings).fall_angle)
    spec = WalkSpec(vx=0.3, seconds=1e9)
    walk = WalkSession(make_generator(spec, 0, settings), 0, Servo(0), schedule=OmniSchedule(spec, 0.0))
    wworld = World(0)
    full: list[float] = []
    plain: list[float] = []
    for block in range(0, cycles, 100):
        for k in range(block, min(cycles, block + 100)):
            payload = msgs[k % len(msgs)]
            t0 = time.perf_counter()
            sworld.update(parse_perception(payload))
            soccer.act(sworld).encode()
            full.append((time.perf_counter() - t0) * 1e6)
        for k in range(block, min(cycles, block + 100)):
            payload = msgs[k % len(msgs)]
            t0 = time.perf_counter()
            wworld.update(parse_perception(payload))
            walk.act(wworld).encode()
            plain.append((time.perf_counter() - t0) * 1e6)
    return full[SKIP:], plain[SKIP:]


def p95(xs: list[float]) -> float:
    return sorted(xs)[int(0.95 * (len(xs) - 1))]


def _fmt(x: float | None, spec: str = ".1f") -> str:
    return "-" if x is None else format(x, spec)


def _pair(v: tuple[float, float], spec: str) -> str:
    return f"{v[0]:{spec}} / {v[1]:{spec}}"


def _bm(xs: list[float], lower_better: bool = False) -> tuple[float, float] | None:
    if not xs:
        return None
    best, med = best_median(xs) if lower_better else (max(xs), statistics.median(xs))
    return best, med


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--half-seconds", type=float, default=60.0, help="simulated s of one (short) half")
    ap.add_argument("--rounds", type=int, default=2, help="matches of each kind per server")
    ref = ap.add_mutually_exclusive_group()
    ref.add_argument("--rcss", action="store_true", help="also play on a fresh local rcssserver3d per match")
    ref.add_argument("--server", metavar="HOST:PORT", help="also play on this running server (sync mode)")
    ap.add_argument("--monitor-port", type=int, help="the --server's monitor port (default PORT + 100)")
    ap.add_argument("--no-embedded", action="store_true", help="play on the reference server only")
    ap.add_argument("--vs", default="idle,copy", help="opponents to play: idle, copy or both")
    ap.add_argument("--think-cycles", type=int, default=3000, help="cycles of each think-time loop")
    ap.add_argument("--quick", action="store_true", help="20 s halves, 1 round, 1000 think cycles")
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    a = ap.parse_args()
    half, rounds, cycles = (20.0, 1, 1000) if a.quick else (a.half_seconds, a.rounds, a.think_cycles)
    kinds = [k for k in a.vs.split(",") if k]
    if not kinds or set(kinds) - {"idle", "copy"}:
        raise SystemExit(f"--vs takes idle and/or copy, got {a.vs!r}")
    if not (0 < half <= 600 and 1 <= rounds <= 10 and cycles > SKIP):
        raise SystemExit("--half-seconds in (0, 600], --rounds 1..10, --think-cycles > 200")
    say = (lambda _m: None) if a.json else print
    mach = machine()
    say(f"machine: {mach}")
    servers: dict[str, Target] = {} if a.no_embedded else {"embedded": embedded}
    if a.server:
        host, _, port = a.server.rpartition(":")
        servers[f"server {a.server}"] = remote(host or "127.0.0.1", int(port), a.monitor_port or int(port) + 100)
    elif a.rcss:
        servers["rcssserver3d"] = local_rcss
    if not servers:
        raise SystemExit("no server: drop --no-embedded or give --rcss / --server")
    short = " (short halves, the rules' are 300 s)" if half < 300 else ""
    say(f"2 v 2, halves of {half:g} simulated s{short}: goals per {half:g} s half, {rounds} round(s)")
    runs: dict[str, dict[str, list[dict[str, Any]]]] = {s: {"idle": [], "copy": []} for s in servers}
    for r in range(rounds):
        for kind in kinds:
            for label, target in servers.items():
                try:
                    rep = match(target, half, kind == "idle")
                    row = {"score": list(rep.score), "first_touch": rep.first_touch,
                           "first_ball_move": rep.first_ball_move, "seconds": rep.seconds,
                           "wall_seconds": rep.wall_seconds, "speed": rep.seconds / rep.wall_seconds,
                           "falls": sum(x["falls"] for x in rep.agents),
                           "lost": sum(x["lost"] for x in rep.agents)}
                except Exception as e:  # noqa: BLE001 - a failed match is reported, the others go on
                    row = {"error": f"{type(e).__name__}: {e}"}
                runs[label][kind].append(row)
                if "error" in row:
                    say(f"  round {r + 1} {label:12s} vs {kind}: FAILED {row['error']}")
                else:
                    say(f"  round {r + 1} {label:12s} vs {kind}: score {row['score'][0]}:{row['score'][1]}, "
                        f"first touch {_fmt(row['first_touch'])} s, ball moves {_fmt(row['first_ball_move'])} s, "
                        f"{row['speed']:.2f} sim s / wall s, {row['falls']} falls, {row['lost']} lost cycles")
    summary: dict[str, Any] = {}
    for label, kinds in runs.items():
        ok = {k: [x for x in v if "error" not in x] for k, v in kinds.items()}
        both = ok["idle"] + ok["copy"]
        s = {
            "goals_per_half_vs_idle": statistics.mean(x["score"][0] for x in ok["idle"]) if ok["idle"] else None,
            "conceded_per_half_vs_idle": statistics.mean(x["score"][1] for x in ok["idle"]) if ok["idle"] else None,
            "goals_per_half_per_team_vs_copy":
                statistics.mean((x["score"][0] + x["score"][1]) / 2 for x in ok["copy"]) if ok["copy"] else None,
            "first_touch": _bm([x["first_touch"] for x in both if x["first_touch"] is not None], True),
            "first_touch_missing": sum(x["first_touch"] is None for x in both),
            "first_ball_move": _bm([x["first_ball_move"] for x in both if x["first_ball_move"] is not None], True),
            "speed_2v2": _bm([x["speed"] for x in ok["copy"]]),
            "failed": sum(len(v) - len(ok[k]) for k, v in kinds.items()),
        }
        summary[label] = s
        say(f"{label}: goals per {half:g} s half vs idle {_fmt(s['goals_per_half_vs_idle'], '.2f')} "
            f"(conceded {_fmt(s['conceded_per_half_vs_idle'], '.2f')}), vs a copy "
            f"{_fmt(s['goals_per_half_per_team_vs_copy'], '.2f')} per team; first touch best / median "
            f"{'-' if s['first_touch'] is None else _pair(s['first_touch'], '.1f')} s"
            f" (no touch in {s['first_touch_missing']} match(es)), first ball movement "
            f"{'-' if s['first_ball_move'] is None else _pair(s['first_ball_move'], '.1f')} s; "
            f"2 v 2 {'-' if s['speed_2v2'] is None else _pair(s['speed_2v2'], '.2f')} sim s per wall s"
            + (f"; {s['failed']} match(es) failed" if s['failed'] else ""))
    labels = list(summary)
    ratio = None
    if len(labels) == 2 and summary[labels[0]]["speed_2v2"] and summary[labels[1]]["speed_2v2"]:
        ratio = summary[labels[0]]["speed_2v2"][0] / summary[labels[1]]["speed_2v2"][0]
        say(f"2 v 2 match speed {labels[0]} / {labels[1]} (best): {ratio:.2f}")
    full, plain = think_times(cycles)
    tt = {"soccer_median_us": statistics.median(full), "soccer_p95_us": p95(full),
          "walk_median_us": statistics.median(plain), "walk_p95_us": p95(plain)}
    say(f"think time per cycle, full soccer agent (parse + world incl. localisation + behaviour + encode): "
        f"median {tt['soccer_median_us']:.0f} µs, p95 {tt['soccer_p95_us']:.0f} µs (goal <= 2000 µs median); "
        f"walk only (same run): median {tt['walk_median_us']:.0f} µs, p95 {tt['walk_p95_us']:.0f} µs; "
        f"ratio of medians {tt['soccer_median_us'] / tt['walk_median_us']:.2f}")
    if a.json:
        print(json.dumps({"machine": mach, "half_seconds": half, "rounds": rounds, "servers": summary,
                          "runs": runs, "speed_ratio": ratio, "think_time": tt}))


if __name__ == "__main__":
    main()
