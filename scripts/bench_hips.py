"""Benchmark of naohip: µs per coupled solve, batch throughput, and the approximations it replaces.

Prints a table. Approximations, on the paper's walking trajectories (gait.paper_walk):
  (a) B-Human style: each leg solved on its own with the trunk on the bisector of the feet
      (φ^R = −φ^s/2), then the shared joint set to the mean of both legs' hip yaw-pitch;
  (b) the shared joint held at a fixed value (0) with the other joints of (a).
Errors are the largest foot-position error (mm) and foot-yaw error (step angle between the feet, deg)
of the resulting joint angles, through forward kinematics, against the exact solution (which is exact).

Reference measured in the same run: the numeric solution of the same coupled problem, what one
writes without the closed form: ``scipy.optimize.least_squares`` (Levenberg-Marquardt) on naohip's
forward kinematics, 11 unknowns (the shared θ1 and θ2..θ6 of each leg), 11 residuals (both sole
positions, both soles flat in the unpitched trunk frame, the step angle between them), started from
the neutral standing pose, tolerances 1e-12, Jacobian by finite differences (each residual is two
``forward`` calls: most of its time). It is checked to reach the same joint angles; the
speed-up is numeric µs / exact µs, both best of several rounds.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from naohip import LegModel, forward, solve_coupled, solve_coupled_batch, solve_independent_batch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchutil import machine  # noqa: E402


def _trajectories(model_name: str) -> list[tuple[str, np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    import gait

    out = []
    for name in ("forward", "sideways", "turn"):
        for pitch in (0.0, 20.0):
            w = gait.paper_walk(name, trunk_pitch=math.radians(pitch), model=model_name)
            eta = np.full(len(w.t), math.radians(pitch))
            out.append((f"{name} η={pitch:.0f}°", np.asarray(w.right_ankle), np.asarray(w.left_ankle),
                        np.asarray(w.step_angle), eta))
    return out


def _foot_errors(model: LegModel, right: np.ndarray, left: np.ndarray, R: np.ndarray, L: np.ndarray,
                 phis: np.ndarray, eta: np.ndarray) -> tuple[float, float]:
    pos = yaw = 0.0
    for i in range(len(R)):
        ce, se = math.cos(eta[i]), math.sin(eta[i])
        unpitch = np.array([[ce, 0, se], [0, 1, 0], [-se, 0, ce]])
        yaws = []
        for side, q, D in (("right", right[i], R[i]), ("left", left[i], L[i])):
            T = forward(model, q, side)
            pos = max(pos, float(np.linalg.norm(T[:3, 3] - D)))
            W = unpitch @ T[:3, :3]
            yaws.append(math.atan2(W[1, 0], W[0, 0]))
        yaw = max(yaw, abs(math.remainder(yaws[1] - yaws[0] - phis[i], 2 * math.pi)))
    return pos * 1000.0, math.degrees(yaw)


def _unpitch(eta: float) -> np.ndarray:
    ce, se = math.cos(eta), math.sin(eta)
    return np.array([[ce, 0, se], [0, 1, 0], [-se, 0, ce]])


def _residuals(x: np.ndarray, model: LegModel, R: np.ndarray, L: np.ndarray, phis: float,
               unpitch: np.ndarray) -> np.ndarray:
    """Sole positions, flatness and step angle of joint vector x = (θ1, θ2..θ6 right, θ2..θ6 left)."""
    out = np.empty(11)
    yaws = []
    for k, (side, q, D) in enumerate((("right", x[:6], R), ("left", np.r_[x[0], x[6:]], L))):
        T = forward(model, q, side)
        W = unpitch @ T[:3, :3]
        out[5 * k : 5 * k + 3] = T[:3, 3] - D
        out[5 * k + 3 : 5 * k + 5] = W[2, :2]  # sole z axis vertical: flat on the ground
        yaws.append(math.atan2(W[1, 0], W[0, 0]))
    out[10] = math.remainder(yaws[1] - yaws[0] - phis, 2 * math.pi)
    return out


def numeric_coupled(model: LegModel, R: np.ndarray, L: np.ndarray, phis: float, eta: float,
                    x0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The peer: (right θ1..θ6, left θ1..θ6) by least squares from ``x0``."""
    from scipy.optimize import least_squares

    r = least_squares(_residuals, x0, args=(model, R, L, phis, _unpitch(eta)), method="lm",
                      xtol=1e-12, ftol=1e-12, gtol=1e-12)
    x = r.x
    return x[:6], np.r_[x[0], x[6:]]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", default="rcss0")
    ap.add_argument("--calls", type=int, default=20000)
    ap.add_argument("--batch", type=int, default=200000)
    ap.add_argument("--peer-calls", type=int, default=100, help="problems solved by the numeric peer")
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    model = LegModel.preset(a.model)
    rng = np.random.default_rng(0)
    n = a.batch
    R = np.column_stack([rng.uniform(-0.04, 0.04, n), -model.Hy + rng.uniform(-0.02, 0.02, n),
                         -model.sole_height + rng.uniform(0.04, 0.07, n)])
    L = R * [1, -1, 1] + rng.uniform(-0.01, 0.01, (n, 3))
    ps, et = rng.uniform(-0.5, 0.5, n), rng.uniform(-0.17, 0.5, n)
    args = [(tuple(R[i]), tuple(L[i]), float(ps[i]), float(et[i])) for i in range(a.calls)]
    # the peer: numeric least squares from the neutral standing pose, on the first problems
    z = -model.sole_height + 0.055
    neutral = solve_coupled(model, (0.0, -model.Hy, z), (0.0, model.Hy, z), 0.0, 0.0)
    x0 = np.r_[neutral.right, neutral.left[1:]]
    npeer = min(a.peer_calls, a.calls)
    exact_runs, peer_runs, worst, agree = [], [], 0.0, 0
    for rnd in range(a.rounds):  # interleaved: load changes hit both alike
        t0 = time.perf_counter()
        for r, lft, p, e in args:
            solve_coupled(model, r, lft, p, e)
        exact_runs.append((time.perf_counter() - t0) / a.calls)
        t0 = time.perf_counter()
        sols = [numeric_coupled(model, np.asarray(r), np.asarray(lft), p, e, x0)
                for r, lft, p, e in args[:npeer]]
        peer_runs.append((time.perf_counter() - t0) / npeer)
        if rnd == 0:
            for (r, lft, p, e), (qr, ql) in zip(args[:npeer], sols, strict=True):
                ex = solve_coupled(model, r, lft, p, e)
                d = max(float(np.max(np.abs(qr - ex.right))), float(np.max(np.abs(ql - ex.left))))
                worst = max(worst, d)
                agree += d < 1e-6
    best, med = min(exact_runs), statistics.median(exact_runs)
    pbest, pmed = min(peer_runs), statistics.median(peer_runs)
    bbest = math.inf
    for _ in range(a.rounds):
        t0 = time.perf_counter()
        solve_coupled_batch(model, R, L, ps, et)
        bbest = min(bbest, time.perf_counter() - t0)
    print(f"machine: {machine()}")
    print(f"model {model.name}; {a.rounds} rounds, µs per solve best / median")
    print(f"{'solve_coupled (one call)':34s} {best * 1e6:8.2f} / {med * 1e6:<8.2f} µs   (goal ≤ 20 µs)")
    print(f"{'numeric peer (scipy least_squares)':34s} {pbest * 1e6:8.0f} / {pmed * 1e6:<8.0f} µs   "
          f"({npeer} problems; {agree} reach the exact angles within 1e-6 rad, worst {worst:.1e} rad)")
    print(f"{'speed-up exact / numeric':34s} {pbest / best:8.0f} x (same run, best / best)")
    print(f"{'solve_coupled_batch':34s} {n / bbest / 1e6:8.2f} M solutions/s (goal ≥ 1 M/s, N = {n})")
    print(f"{'batch / one call at a time':34s} {best * n / bbest:8.1f} x (same run)")
    print()
    print(f"{'trajectory':18s} {'cycles':>6s} | {'(a) mean θ1: pos mm':>20s} {'yaw °':>7s} | "
          f"{'(b) θ1 = 0: pos mm':>19s} {'yaw °':>7s} | {'exact: pos mm':>13s} {'yaw °':>8s}")
    for label, DR, DL, phis, eta in _trajectories(model.name):
        exact = solve_coupled_batch(model, DR, DL, phis, eta)
        sym = solve_independent_batch(model, DR, DL, -phis / 2, phis / 2, eta)
        mean = 0.5 * (sym.right[:, 0] + sym.left[:, 0])
        qa_r, qa_l = sym.right.copy(), sym.left.copy()
        qa_r[:, 0] = qa_l[:, 0] = mean
        qb_r, qb_l = sym.right.copy(), sym.left.copy()
        qb_r[:, 0] = qb_l[:, 0] = 0.0
        ea = _foot_errors(model, qa_r, qa_l, DR, DL, phis, eta)
        eb = _foot_errors(model, qb_r, qb_l, DR, DL, phis, eta)
        ex = _foot_errors(model, exact.right, exact.left, DR, DL, phis, eta)
        print(f"{label:18s} {len(DR):6d} | {ea[0]:20.3f} {ea[1]:7.3f} | {eb[0]:19.3f} {eb[1]:7.3f} | "
              f"{ex[0]:13.2e} {ex[1]:8.1e}")


if __name__ == "__main__":
    main()
