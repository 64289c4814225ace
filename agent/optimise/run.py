"""The CMA-ES loop: ask a generation, evaluate its jobs in parallel, tell, checkpoint.

Everything a run needs to continue sits in ``out``: ``meta.json`` (task, params, seed: checked
on ``--resume``), ``state.pkl`` (the pickled ``cma`` strategy, numpy's global random state, which
``cma`` samples from, and the history), ``evaluations.jsonl`` (one line per candidate with every
job's answer), ``best.toml`` (the best parameters so far, a settings file ``nao3d walk --config``
reads) and, at the end, ``progress.png`` (best and mean cost per generation). A resumed run
draws the same candidates as an uninterrupted one and so ends with the same result.
"""

from __future__ import annotations

import json
import math
import os
import pickle
import sys
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from agent.errors import AgentError
from agent.optimise.evaluate import Job, JobResult, OptimiseDependencyError
from agent.optimise.params import ParamSpace
from agent.optimise.tasks import Task

STATE, META, EVALS, BEST, PLOT = "state.pkl", "meta.json", "evaluations.jsonl", "best.toml", "progress.png"


class ResumeError(AgentError):
    """``--resume`` names a directory without a checkpoint, or one of a different run."""


class Pool(Protocol):
    """Runs jobs (:class:`~agent.optimise.evaluate.LocalPool` or ``RayPool``)."""

    workers: int

    def run(self, jobs: Sequence[tuple[Job, str]], done: Callable[[int, JobResult], None]) -> list[JobResult]: ...

    def close(self) -> None: ...

    def cancel(self) -> None: ...


@dataclass(frozen=True, slots=True)
class Generation:
    """One generation's figures: best and mean cost of its candidates, best so far."""

    gen: int
    best: float
    mean: float
    best_so_far: float
    failed: int  # jobs that crashed, hung or gave no JSON


@dataclass(frozen=True, slots=True)
class Result:
    """The end of a run: best point (unit cube and values), its cost, the history, the files."""

    best_unit: tuple[float, ...]
    best_values: dict[str, float]
    best_cost: float
    evaluations: int
    history: tuple[Generation, ...]
    out: Path


def _cma() -> Any:
    try:
        import cma
    except ImportError as e:
        raise OptimiseDependencyError("nao3d optimize needs cma: pip install -e '.[optimize]'") from e
    return cma


def _atomic_write(path: Path, data: bytes) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _meta(task: Task, space: ParamSpace, seed: int, popsize: int, sigma0: float, budget: int) -> dict[str, Any]:
    return {"task": task.name, "options": task.options, "robot_type": space.robot_type,
            "params": [asdict(p) for p in space.params], "seed": seed, "popsize": popsize, "sigma0": sigma0,
            "budget": budget}


def optimise(task: Task, space: ParamSpace, out: str | Path, pool: Pool, budget: int, seed: int = 1,
             popsize: int | None = None, sigma0: float = 0.25, resume: bool = False,
             progress: Callable[[str], None] | None = None) -> Result:
    """CMA-ES over ``space`` (unit cube, start at the current values) minimising ``task``'s cost
    with at most ``budget`` candidate evaluations; checkpoints in ``out`` every generation."""
    cma = _cma()
    out = Path(out)
    say = progress or (lambda m: print(m, file=sys.stderr))
    pop = popsize or 4 + int(3 * math.log(space.dim))
    if pop < 2:
        raise ValueError(f"--popsize must be at least 2, got {pop}")
    if budget < pop:
        raise ValueError(f"--budget {budget} is smaller than one generation ({pop} candidates)")
    if not 0 < sigma0 <= 1:
        raise ValueError(f"--sigma0 must be in (0, 1] (unit-cube coordinates), got {sigma0}")
    meta = _meta(task, space, seed, pop, sigma0, budget)
    evals_path = out / EVALS
    if resume:
        if not (out / STATE).exists() or not (out / META).exists():
            raise ResumeError(f"{out}: no checkpoint to resume ({STATE}, {META})")
        old = json.loads((out / META).read_text())
        diff = [k for k in meta if k != "budget" and old.get(k) != meta[k]]
        if diff:
            raise ResumeError(f"{out}: checkpoint is of a different run ({', '.join(diff)} differ)")
        with (out / STATE).open("rb") as f:
            state = pickle.load(f)
        es = state["es"]
        np.random.set_state(state["np_random"])
        # keep the evaluations of finished generations only; a half-done one is drawn again
        kept = [ln for ln in evals_path.read_text().splitlines() if ln and json.loads(ln)["gen"] <= state["gen"]]
        evals_path.write_text("".join(k + "\n" for k in kept))
        say(f"resuming {out} after generation {state['gen']} ({state['evaluations']} evaluations, "
            f"best {state['best_cost']:.6g})")
    else:
        out.mkdir(parents=True, exist_ok=True)
        if (out / STATE).exists():
            raise ResumeError(f"{out} holds a run already: --resume {out}, or another --out")
        es = cma.CMAEvolutionStrategy(space.start_unit(), sigma0,
                                      {"bounds": [0.0, 1.0], "popsize": pop, "seed": seed, "verbose": -9})
        state = {"gen": 0, "evaluations": 0, "best_cost": math.inf, "best_unit": tuple(space.start_unit()),
                 "history": []}
        (out / META).write_text(json.dumps(meta, indent=1) + "\n")
        evals_path.write_text("")
    tty = sys.stderr.isatty()
    finished_ok = False
    try:
        while state["evaluations"] + pop <= budget and not es.stop():
            gen = state["gen"] + 1
            xs = es.ask()
            cands = [space.values(x) for x in xs]
            texts = [space.toml(x, f"candidate {i} of generation {gen}, task {task.name}") for i, x in enumerate(xs)]
            jobs_of = [task.jobs(v, seed + 1000 * gen) for v in cands]
            flat = [(j, texts[i]) for i, js in enumerate(jobs_of) for j in js]
            def done(_i: int, _r: JobResult, gen: int = gen, n: int = len(flat), finished: list[int] = [0]) -> None:  # noqa: B006
                finished[0] += 1
                if tty:
                    print(f"\rgen {gen}  jobs {finished[0]}/{n}  evaluations {state['evaluations']}/{budget}  "
                          f"best {state['best_cost']:.6g}   ", end="", file=sys.stderr, flush=True)

            results = pool.run(flat, done)
            if tty:
                print(file=sys.stderr)
            costs, k, lines, failed = [], 0, [], 0
            for i, js in enumerate(jobs_of):
                rs = results[k:k + len(js)]
                k += len(js)
                failed += sum(not r.ok for r in rs)
                c = task.score(rs)  # each task scores a failed job with its penalty
                c = c if math.isfinite(c) else task.penalty
                costs.append(c)
                lines.append(json.dumps({"gen": gen, "i": i, "unit": [float(u) for u in xs[i]], "values": cands[i],
                                         "cost": c, "jobs": [{"label": j.label, "ok": r.ok, "error": r.error,
                                                              "seconds": round(r.seconds, 3), "data": r.data}
                                                             for j, r in zip(js, rs, strict=True)]}))
            es.tell(xs, costs)
            b = int(np.argmin(costs))
            if costs[b] < state["best_cost"]:
                state["best_cost"], state["best_unit"] = float(costs[b]), tuple(float(u) for u in xs[b])
            state["gen"], state["evaluations"] = gen, state["evaluations"] + len(xs)
            state["history"].append(Generation(gen, float(costs[b]), float(np.mean(costs)), state["best_cost"],
                                               failed))
            with evals_path.open("a") as f:
                f.write("".join(ln + "\n" for ln in lines))
            state["es"], state["np_random"] = es, np.random.get_state()
            _atomic_write(out / STATE, pickle.dumps(state))
            _write_best(out, space, task, state)
            say(f"generation {gen}: best {costs[b]:.6g}, mean {np.mean(costs):.6g}, best so far "
                f"{state['best_cost']:.6g} ({state['evaluations']}/{budget} evaluations"
                f"{f', {failed} failed jobs' if failed else ''})")
        finished_ok = True
    finally:
        if finished_ok:
            pool.close()
        else:  # Ctrl-C or an error: the jobs of the half-done generation are drawn again on --resume
            pool.cancel()
    if state["gen"] == 0:
        raise ValueError("no generation ran (budget too small?)")
    _write_best(out, space, task, state)
    plot_progress(state["history"], out / PLOT, f"{task.name}: {', '.join(p.name for p in space.params)}")
    return Result(state["best_unit"], space.values(state["best_unit"]), state["best_cost"], state["evaluations"],
                  tuple(state["history"]), out)


def _write_best(out: Path, space: ParamSpace, task: Task, state: dict[str, Any]) -> None:
    head = (f"best of nao3d optimize {task.name}: cost {state['best_cost']:.6g} ({task.about})\n"
            f"after {state['gen']} generations, {state['evaluations']} evaluations")
    _atomic_write(out / BEST, space.toml(state["best_unit"], head).encode())


def plot_progress(history: Sequence[Generation], path: Path, title: str) -> Path:
    """Best and mean cost per generation, and the best so far, as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    g = [h.gen for h in history]
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(g, [h.mean for h in history], "o-", label="mean of the generation")
    ax.plot(g, [h.best for h in history], "s-", label="best of the generation")
    ax.plot(g, [h.best_so_far for h in history], "k--", label="best so far")
    ax.set_xlabel("generation")
    ax.set_ylabel("cost (lower is better)")
    ax.set_title(title, fontsize=9)
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
