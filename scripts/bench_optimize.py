"""Evaluations per minute of ``nao3d optimize`` with 1, 2 and N workers, on each server.

One evaluation is one walk-speed job (``nao3d walk --vx ... --json`` in its own process, with its
own simulator), the unit an optimisation run spends its budget on. The same ``--jobs`` jobs
(the start point's values, different seeds) run through the optimiser's local pool with each
worker count; the reference is 1 worker in the same run (scaling = rate / rate at 1 worker).
Servers: the embedded simulator (each job starts its own mjsim) and, when rcssserver3d is
installed, a fresh local rcssserver3d per job (started by this script, as an rcssserver3d
evaluator will; the job joins it with ``--server``). ``--ray`` adds rows through a local Ray.

    python scripts/bench_optimize.py [--seconds 4] [--jobs 4] [--workers 1,2,4] [--ray] [--no-rcss]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchutil import machine  # noqa: E402

from agent.optimise import LocalPool, RayPool, ServerSpec, parse_params, run_job  # noqa: E402
from agent.optimise.evaluate import Job, JobResult  # noqa: E402
from agent.optimise.tasks import walk_speed  # noqa: E402

PARAMS = {"omni": {"step_duration": [0.16, 0.26], "trunk_pitch": [4.0, 16.0]}}


def _jobs(server: ServerSpec, seconds: float, n: int) -> list[tuple[Job, str]]:
    space = parse_params(PARAMS, "bench")
    task = walk_speed(space, server, seconds=seconds, runs=1, vx=0.4)
    text = space.toml(space.start_unit())
    return [(task.jobs(space.values(space.start_unit()), 100 + i)[0], text) for i in range(n)]


def rate_local(jobs: list[tuple[Job, str]], workers: int, ray: bool = False) -> tuple[float, int]:
    """(evaluations per minute, failed jobs) of the jobs through the optimiser's pool (Ray's
    start-up is not counted: a run pays it once)."""
    pool = RayPool("local", workers) if ray else LocalPool(workers)
    if ray:
        pool.run(jobs[:1], lambda _i, _r: None)  # warm: Ray's workers are up before the clock starts
    t0 = time.perf_counter()
    try:
        results = pool.run(jobs, lambda _i, _r: None)
    finally:
        pool.close()
    return 60.0 * len(jobs) / (time.perf_counter() - t0), sum(not r.ok for r in results)


def rate_rcss(starter: Any, seconds: float, n: int, workers: int) -> tuple[float, int]:
    """As :func:`rate_local`, each job with a fresh local rcssserver3d (start-up included)."""

    def one(i: int) -> JobResult:
        srv = starter(sync=True).start()
        try:
            spec = ServerSpec("external", srv.host, srv.agent_port, srv.monitor_port)
            job, text = _jobs(spec, seconds, n)[i]
            return run_job(job, text)
        finally:
            srv.stop()

    t0 = time.perf_counter()
    with ThreadPoolExecutor(workers) as ex:
        results = list(ex.map(one, range(n)))
    return 60.0 * n / (time.perf_counter() - t0), sum(not r.ok for r in results)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=4.0, help="walking time of one evaluation (s)")
    ap.add_argument("--jobs", type=int, default=4, help="evaluations per measurement")
    cpus = os.cpu_count() or 1
    ap.add_argument("--workers", default=f"1,2,{max(4, cpus)}", help="worker counts (N: more than the cores)")
    ap.add_argument("--ray", action="store_true", help="also through a local Ray")
    ap.add_argument("--no-rcss", action="store_true", help="skip rcssserver3d")
    ap.add_argument("--rounds", type=int, default=1,
                    help="rounds through the worker counts (alternating, so load hits all alike); best kept")
    ap.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    a = ap.parse_args()
    counts = sorted({int(w) for w in a.workers.split(",")})
    measure: dict[str, Callable[[int], tuple[float, int]]] = {
        "embedded": lambda w: rate_local(_jobs(ServerSpec(), a.seconds, a.jobs), w)}
    if a.ray:
        with contextlib.suppress(ImportError):
            import ray  # noqa: F401

            measure["embedded, Ray local"] = lambda w: rate_local(_jobs(ServerSpec(), a.seconds, a.jobs), w, True)
    skipped = ""
    if not a.no_rcss:
        from bench_sim import rcss_starter

        try:
            starter, how = rcss_starter()
            starter(sync=True)  # finds the binary or raises
            measure[f"rcssserver3d ({how})"] = lambda w: rate_rcss(starter, a.seconds, a.jobs, w)
        except (FileNotFoundError, RuntimeError) as e:
            skipped = f"rcssserver3d: not measured ({e})"
    rows: dict[str, dict[int, tuple[float, int]]] = {name: {} for name in measure}
    for _ in range(a.rounds):
        for name, fn in measure.items():
            for w in counts:
                r, f = fn(w)
                old = rows[name].get(w)
                rows[name][w] = (max(r, old[0]), f + old[1]) if old else (r, f)
    print(machine())
    print(f"evaluations per minute: {a.jobs} walk-speed jobs of {a.seconds:g} s walking each "
          f"(+ settle, stop; own simulator process per job); scaling against 1 worker in the same run")
    head = "".join(f"{f'{w} worker' + ('s' if w > 1 else ''):>22}" for w in counts)
    print(f"{'server':34}{head}")
    for name, figs in rows.items():
        base = figs[counts[0]][0]
        cells = "".join(f"{f'{r:6.1f}/min {r / base:4.2f}x' + (f' {f}F' if f else ''):>22}" for r, f in
                        (figs[w] for w in counts))
        print(f"{name:34}{cells}")
    if skipped:
        print(skipped)
    if a.json:
        Path(a.json).write_text(json.dumps({"machine": machine(), "rows": {n: {str(w): {"per_min": r, "failed": f}
                                for w, (r, f) in figs.items()} for n, figs in rows.items()}}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
