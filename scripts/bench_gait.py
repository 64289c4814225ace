"""Benchmark: µs per 20 ms cycle for the gait alone and for gait + coupled solve (goal <= 200 µs).

Runs the paper's three walks at η = 0° and 20° and omnidirectional walks (η = 10°) with a new
random command every second and every cycle, each cycle through ``WalkGenerator.step`` (the online
path). Prints the median and best of several repetitions.

Reference measured in the same run (the same work done the plain way, on two of the walks: the
paper's forward walk at η = 20° and the omni walk with a new command every cycle):
  * the textbook preview step (Kajita 2003): every internal 5 ms step computes the full preview sum
    ``G_d · p_ref[k+1..k+N]`` and ``x = A x + B u`` with numpy matrices, instead of ours (the preview
    sums of a cycle in one correlation, the state update unrolled in scalars). "gait only" rows.
  * that, plus the coupled solve done numerically: ``scipy.optimize.least_squares`` on naohip's
    forward kinematics (bench_hips.py's peer), warm-started from the previous solve, inside the
    same trunk-yaw fixed point. "gait + coupled solve" rows, over the first ``--peer-cycles`` cycles.
Both peers are checked to give the same CoM and joint angles as ours; ratio = peer / ours.
Usage: ``python scripts/bench_gait.py [--model rcss0] [--repeat 5] [--peer-cycles 40]``.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np

import gait
from gait import PreviewController

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_hips import _residuals, _unpitch  # noqa: E402
from benchutil import machine  # noqa: E402


class TextbookPreview(PreviewController):
    """The preview controller as written in the textbook: full preview sum and matrices per step."""

    def advance(self, ref: np.ndarray, n: int) -> None:
        g = self.gains
        N = g.horizon
        A, B, C = g.plant.A, g.plant.B[:, 0], g.plant.C[0]
        gx = np.array(g.gx)
        for axis, st in enumerate((self.x, self.y)):
            x = np.array(st)
            es = self.esum[axis]
            for i in range(n):
                es += float(C @ x) - ref[i, axis]
                u = -g.gi * es - float(gx @ x) - float(g.gd @ ref[i + 1 : i + 1 + N, axis])
                x = A @ x + B * u
            st[0], st[1], st[2] = (float(v) for v in x)
            self.esum[axis] = es


def numeric_solver() -> Callable[..., Any]:
    """A coupled solve by least squares, warm-started from its previous solution."""
    from scipy.optimize import least_squares

    last: list[np.ndarray] = []

    def solve(model: Any, d_r: Any, d_l: Any, phi_s: float, eta: float) -> SimpleNamespace:
        if not last:
            last.append(np.r_[gait_neutral(model)])
        up = _unpitch(eta)
        r = least_squares(_residuals, last[0], args=(model, np.asarray(d_r), np.asarray(d_l), phi_s, up),
                          method="lm", xtol=1e-12, ftol=1e-12, gtol=1e-12)
        last[0] = x = r.x
        from naohip import forward

        W = up @ forward(model, x[:6], "right")[:3, :3]
        return SimpleNamespace(trunk_yaw=math.atan2(W[1, 0], W[0, 0]), right=tuple(x[:6]),
                               left=(x[0], *x[6:]), violations=())

    return solve


def gait_neutral(model: Any) -> np.ndarray:
    from naohip import solve_coupled

    z = -model.sole_height + 0.055
    s = solve_coupled(model, (0.0, -model.Hy, z), (0.0, model.Hy, z), 0.0, 0.0)
    return np.r_[s.right, s.left[1:]]


def _make(kind: str, mode: str, model: str, eta: float) -> gait.WalkGenerator:
    cfg = gait.GaitConfig()
    if kind == "forward":
        plan = gait.paper_plan("forward", cfg, gait.resolve(cfg, model).geo)
        return gait.WalkGenerator(model, cfg, mode, plan, eta, validate=False)  # type: ignore[arg-type]
    return gait.WalkGenerator(model, cfg, mode, trunk_pitch=eta)  # type: ignore[arg-type]


def peer_run(kind: str, mode: str, model: str, cycles: int, peer: str) -> tuple[float, list[Any]]:
    """µs per cycle over the first ``cycles`` cycles of walk ``kind``: ours or a peer's."""
    eta = math.radians(20 if kind == "forward" else 10)
    gen = _make(kind, mode, model, eta)
    if peer != "ours":
        gen.ctrl = TextbookPreview(gen.ctrl.gains, (gen.ctrl.x[0], gen.ctrl.y[0]))
        if mode == "coupled":
            gen._coupled = numeric_solver()
    cfg = gen.cfg
    rng = np.random.default_rng(1)
    cmds = rng.uniform(-0.55, 0.55, size=(cycles + 1, 3))
    frames = []
    t0 = time.perf_counter()
    for n in range(cycles):
        if kind == "forward" and gen.done:
            break
        if kind == "omni":
            c = cmds[n]
            gen.set_command(c[0] * (cfg.vx_max if c[0] > 0 else -cfg.vx_min), c[1] * cfg.vy_max,
                            c[2] * cfg.omega_max)
        frames.append(gen.step())
    return (time.perf_counter() - t0) / len(frames) * 1e6, frames


def _same(a: list[Any], b: list[Any]) -> float:
    """Largest difference of CoM (m) and joint angles (rad) between two runs' frames."""
    d = 0.0
    for fa, fb in zip(a, b, strict=True):
        d = max(d, max(abs(x - y) for x, y in zip(fa.com + fa.right + fa.left, fb.com + fb.right + fb.left,
                                                   strict=True)))
    return d


def scripted(name: str, eta: float, mode: str, model: str) -> tuple[float, float]:
    cfg = gait.GaitConfig()
    plan = gait.paper_plan(name, cfg, gait.resolve(cfg, model).geo)
    gen = gait.WalkGenerator(model, cfg, mode, plan, eta, validate=False)  # type: ignore[arg-type]
    n = 0
    iters = 0
    t0 = time.perf_counter()
    while not gen.done:
        iters += gen.step().iterations
        n += 1
    return (time.perf_counter() - t0) / n * 1e6, iters / n


def omni(mode: str, model: str, seconds: float = 6.0, every: int = 1) -> tuple[float, float]:
    """Omnidirectional walk with a new random command every ``every`` cycles."""
    cfg = gait.GaitConfig()
    gen = gait.WalkGenerator(model, cfg, mode, trunk_pitch=math.radians(10))  # type: ignore[arg-type]
    rng = np.random.default_rng(1)
    cmds = rng.uniform(-0.55, 0.55, size=(int(seconds / cfg.cycle) + 1, 3))  # norm <= 0.96
    n = 0
    iters = 0
    t0 = time.perf_counter()
    while gen.t < seconds:
        c = cmds[n - n % every]
        vx = c[0] * (cfg.vx_max if c[0] > 0 else -cfg.vx_min)
        gen.set_command(vx, c[1] * cfg.vy_max, c[2] * cfg.omega_max)  # same command: no-op
        iters += gen.step().iterations
        n += 1
    return (time.perf_counter() - t0) / n * 1e6, iters / n


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default="rcss0")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--peer-cycles", type=int, default=40,
                    help="cycles of the numeric-IK peer per run (about 20-40 ms each)")
    a = ap.parse_args(argv)
    print(f"machine: {machine()}")
    gait.WalkGenerator(a.model)  # warm caches: gains, limit validation
    gait.WalkGenerator(a.model, mode="independent")
    rows = []
    for mode in ("none", "coupled", "independent"):
        for name in gait.PAPER_WALKS:
            for eta in (0.0, 20.0):
                runs = [scripted(name, math.radians(eta), mode, a.model) for _ in range(a.repeat)]
                rows.append((mode, f"{name} η={eta:g}°", statistics.median(r[0] for r in runs),
                             min(r[0] for r in runs), runs[0][1]))
        for every, what in ((50, "omni, new command every 1 s"), (1, "omni, new command every cycle")):
            runs = [omni(mode, a.model, every=every) for _ in range(a.repeat)]
            rows.append((mode, what, statistics.median(r[0] for r in runs), min(r[0] for r in runs),
                         runs[0][1]))
    print(f"model {a.model}, {a.repeat} runs, µs per 20 ms cycle (goal: gait + coupled solve "
          f"<= 200 µs)")
    print(f"{'':<18}{'walk':<30}{'median':>8}{'best':>8}{'solves/cycle':>14}")
    for mode, what, med, best, it in rows:
        label = "gait only" if mode == "none" else f"gait+{mode}"
        print(f"{label:<18}{what:<30}{med:>8.1f}{best:>8.1f}{it:>14.2f}")
    worst = max(med for mode, _, med, _, _ in rows if mode == "coupled")
    print(f"worst gait + coupled solve (median): {worst:.1f} µs per cycle "
          f"({'meets' if worst <= 200 else 'misses'} the 200 µs goal)")
    print()
    print(f"against the plain way (same run; µs per cycle best / median of {a.repeat} runs; "
          f"ratio = peer best / ours best):")
    print(f"{'':<22}{'walk':<32}{'ours':>16}{'peer':>20}{'ratio':>8}{'max diff':>10}")
    for mode, what, peer in (("none", "gait only", "textbook preview"),
                             ("coupled", "gait + coupled solve", "textbook preview + numeric IK")):
        for kind, label in (("forward", "paper forward η=20°"), ("omni", "omni, new command every cycle")):
            cycles = 300 if mode == "none" else a.peer_cycles  # 6 s; the forward walk ends earlier
            reps = a.repeat if mode == "none" else max(1, min(a.repeat, 3))
            ours = [peer_run(kind, mode, a.model, cycles, "ours") for _ in range(reps)]
            theirs = [peer_run(kind, mode, a.model, cycles, peer) for _ in range(reps)]
            diff = _same(ours[0][1], theirs[0][1])
            ob, om = min(r[0] for r in ours), statistics.median(r[0] for r in ours)
            pb, pm = min(r[0] for r in theirs), statistics.median(r[0] for r in theirs)
            print(f"{what:<22}{label:<32}{ob:>7.1f} / {om:<7.1f}{pb:>9.0f} / {pm:<9.0f}{pb / ob:>7.1f}x"
                  f"{diff:>10.1e}   ({peer}, {len(ours[0][1])} cycles)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
