"""Plot of a walk: CoM and ZMP, foot heights, θ1 and φ^R over time (matplotlib, no display)."""

from __future__ import annotations

import math
from pathlib import Path

from agent.scenarios.walk import WalkReport


def plot_walk(report: WalkReport, path: str | Path, title: str = "") -> Path:
    """Write a PNG of the walk's planned CoM/ZMP, foot heights, θ1 and φ^R."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rec = [r for r in report.records if r.phase in ("walk", "stand")]
    if not rec:
        raise ValueError("nothing to plot: the walk never started")
    t = [r.t - rec[0].t for r in rec]
    fig, ax = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    ax[0].plot(t, [r.com[0] for r in rec], label="CoM x")
    ax[0].plot(t, [r.zmp[0] for r in rec], label="ZMP x", lw=0.8)
    ax[0].plot(t, [r.zmp_ref[0] for r in rec], "--", label="ZMP ref x", lw=0.8)
    ax[0].set_ylabel("x (m)")
    ax[1].plot(t, [r.com[1] for r in rec], label="CoM y")
    ax[1].plot(t, [r.zmp[1] for r in rec], label="ZMP y", lw=0.8)
    ax[1].plot(t, [r.zmp_ref[1] for r in rec], "--", label="ZMP ref y", lw=0.8)
    ax[1].set_ylabel("y (m)")
    ax[2].plot(t, [r.right_z * 100 for r in rec], label="right foot")
    ax[2].plot(t, [r.left_z * 100 for r in rec], label="left foot")
    ax[2].set_ylabel("height (cm)")
    ax[3].plot(t, [math.degrees(r.theta1) for r in rec], label="θ1 (hip yaw-pitch)")
    ax[3].plot(t, [math.degrees(r.trunk_yaw) for r in rec], label="φ^R (trunk yaw)")
    ax[3].plot(t, [math.degrees(r.gyro_yaw) for r in rec], ":", label="torso yaw (gyro)")
    ax[3].set_ylabel("deg")
    ax[3].set_xlabel("time since the walk began (s)")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(loc="best", fontsize=8)
    j = report.as_json()
    m = j["measured"]
    sub = (f"planned dx {j['planned']['dx']:.3f} m dy {j['planned']['dy']:.3f} m dyaw "
           f"{j['planned']['dyaw']:.1f}°")
    if m is not None:
        sub += f" | measured dx {m['dx']:.3f} m dy {m['dy']:.3f} m dyaw {m['dyaw']:.1f}°"
    fig.suptitle((title + "\n" if title else "") + sub, fontsize=10)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
