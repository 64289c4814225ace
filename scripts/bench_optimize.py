"""Evaluations per minute of ``nao3d optimize`` with 1, 2 and N workers, on each server.

One evaluation is one walk-speed job (``nao3d walk --vx ... --json`` in its own process, with its
own simulator), the unit an optimisation run spends its budget on. The same ``--jobs`` jobs
(the start point's values, different seeds) run through the optimiser's local pool with each
worker count; the reference is 1 worker in the same run (scaling = rate / rate at 1 worker).
Servers: the embedded simulator (each job starts its own mjsim) and, when rcssserver3d is
installed, ``--server rcssserver3d`` (each job a fresh local rcssserver3d, through
``agent.optimise.with_server``; its starter is the project's if installed, else bench_sim's).
``--ray`` adds rows through a local Ray.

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
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchutil import machine  # noqa: E402

from agent.optimise import LocalPool, RayPool, ServerSpec, parse_params  # noqa: E402
from agent.optimise.evaluate import Job  # noqa: E402
from agent.optimise.tasks import walk_speed  # noqa: E402
from agent.optimise.with_server import STARTER_ENV, rcss_available  # noqa: E402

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


def rcss_spec() -> tuple[ServerSpec, str]:
    """``--server rcssserver3d`` as the optimiser runs it: the project's local-server starter if
    installed, else this directory's (bench_sim's), named in ``NAO3D_RCSS_STARTER`` for the jobs."""
    if not rcss_available():
        here = str(Path(__file__).resolve().parent)
        os.environ[STARTER_ENV] = "bench_sim:_MiniRcss"
        os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (here, os.environ.get("PYTHONPATH")) if p)
    from bench_sim import _MiniRcss

    _MiniRcss(sync=True)  # finds the binary or raises FileNotFoundError
    return ServerSpec("rcssserver3d"), os.environ.get(STARTER_ENV) or "the project's starter"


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
        try:
            spec, how = rcss_spec()
            measure[f"rcssserver3d ({how.partition(':')[0]})"] = lambda w: rate_local(
                _jobs(spec, a.seconds, a.jobs), w)
        except FileNotFoundError as e:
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
