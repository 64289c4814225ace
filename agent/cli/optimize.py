"""``nao3d optimize``: CMA-ES over declared settings keys, each candidate scored by real trials."""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path

from agent.optimise import TASKS, LocalPool, RayPool, ServerSpec, load_params, make_task, optimise


def configure(p: argparse.ArgumentParser) -> None:
    """The optimiser's arguments."""
    p.add_argument("task", choices=TASKS, help="what a candidate is scored on (analytic: a machinery test)")
    p.add_argument("--params", metavar="FILE.toml", required=True,
                   help="searched keys and ranges, e.g. [omni] step_duration = [0.16, 0.26]")
    p.add_argument("--workers", type=int, default=max(1, (os.cpu_count() or 2) // 2),
                   help="evaluations at a time (local processes, or Ray CPUs with --ray local)")
    p.add_argument("--ray", metavar="ADDRESS|auto|local",
                   help="run the evaluations as Ray tasks on this cluster (local: a private one-machine Ray)")
    p.add_argument("--server", default="embedded", metavar="embedded|rcssserver3d|HOST:PORT",
                   help="where candidates walk (default: an embedded simulator per evaluation)")
    p.add_argument("--budget", type=int, default=200, help="candidate evaluations at most")
    p.add_argument("--popsize", type=int, help="candidates per generation (default: CMA-ES's 4 + 3 ln n)")
    p.add_argument("--sigma0", type=float, default=0.25, help="initial step, in units of each range")
    p.add_argument("--seed", type=int, default=1, help="CMA-ES and simulator seeds")
    p.add_argument("--type", type=int, default=0, choices=range(5), metavar="0..4", help="robot type")
    p.add_argument("--seconds", type=float, help="walk-speed: walking time per run, s (default 20)")
    p.add_argument("--runs", type=int, help="walk-speed: start positions (1..3, default 2); getup: trials per side")
    p.add_argument("--out", metavar="DIR", help="checkpoints and results (default: optimize-TASK)")
    p.add_argument("--resume", metavar="DIR", help="continue the run checkpointed in DIR")


def run(args: argparse.Namespace) -> int:
    """Optimise the declared parameters for a task; write best.toml and progress.png to --out."""
    if args.resume and args.out and Path(args.out) != Path(args.resume):
        raise ValueError("--resume DIR continues in DIR: drop --out or give the same directory")
    if args.seconds is not None and not (math.isfinite(args.seconds) and 0 < args.seconds <= 600):
        raise ValueError(f"--seconds must be in (0, 600], got {args.seconds}")
    server = ServerSpec.parse(args.server)
    server.check()  # a server this installation cannot provide fails here, before any run starts
    if server.shared and args.workers != 1:
        raise ValueError(f"--server {args.server} is one server: evaluations take turns, give --workers 1")
    space = load_params(args.params, args.type)
    task = make_task(args.task, space, server, args.seconds, args.runs)
    out = Path(args.resume or args.out or f"optimize-{args.task}")
    pool = RayPool(args.ray, args.workers) if args.ray else LocalPool(args.workers)
    result = optimise(task, space, out, pool, args.budget, args.seed, args.popsize, args.sigma0,
                      resume=bool(args.resume))
    print(f"best cost {result.best_cost:.6g} ({task.about}) after {result.evaluations} evaluations")
    for name, v in result.best_values.items():
        print(f"  {name} = {v:.6g}")
    print(f"written: {out / 'best.toml'} (nao3d walk --config), {out / 'progress.png'}, "
          f"{out / 'evaluations.jsonl'}, checkpoint {out / 'state.pkl'}")
    return 0
