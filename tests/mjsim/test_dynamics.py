"""Physics behaviour that walking relies on: P-controlled crouch and sway over the protocol."""

from __future__ import annotations

import math

import numpy as np
from rawclient import Agent, hj

# perceptor -> effector
EFF = {f"{s}lj{i}": f"{s}le{i}" for s in "rl" for i in range(1, 7)}


def feet(srv) -> np.ndarray:
    """World xy of both feet (from the server's world, for diagnostics)."""
    w = srv.server.world
    with srv.server.lock:
        key = w.robot_keys()[0]
        return np.array([w.body_pose(key, p).pos[:2] for p in ("rfoot", "lfoot")])


def command(angles: dict[str, float], targets: dict[str, float], gain: float = 15.0) -> str:
    """v = gain * (target - angle) on the leg joints (rad/s)."""
    out = []
    for j, e in EFF.items():
        v = gain * math.radians(targets.get(j, 0.0) - angles[j])
        out.append(f"({e} {v:.4f})")
    return "".join(out)


def test_crouch_and_sway_stay_upright_without_sliding(sync_server) -> None:
    a = Agent(sync_server.agent_port, "Dyn")
    a.cycle()
    a.cycle()
    msg = a.cycle()
    start = np.zeros(3)
    worst_err = 0.0
    for i in range(450):  # 9 s
        t = i * 0.02
        c = min(t / 2.0, 1.0)  # crouch over 2 s
        roll = 4.0 * math.sin(2 * math.pi * 1.0 * (t - 3.0)) if t > 3.0 else 0.0
        tg = {}
        for s in "rl":
            tg[f"{s}lj3"] = 30.0 * c
            tg[f"{s}lj4"] = -60.0 * c
            tg[f"{s}lj5"] = 30.0 * c
            tg[f"{s}lj2"] = roll  # lj2/lj6 axes are both +y: same angle = parallel legs
            tg[f"{s}lj6"] = -roll
        angles = hj(msg)
        if i == 150:  # crouched, before the sway
            start = np.array(sync_server.snapshot().robots[0].torso_pos)
            feet0 = feet(sync_server)
        if t > 2.5:
            worst_err = max(worst_err, max(abs(tg[j] - angles[j]) for j in tg))
        msg = a.cycle(command(angles, tg))
    slide = float(np.max(np.linalg.norm(feet(sync_server) - feet0, axis=1)))
    snap = sync_server.snapshot().robots[0]
    end = np.array(snap.torso_pos)
    up = np.array(snap.torso_rot)[:, 2]
    print(f"\ncrouch+sway: torso drift {np.hypot(*(end - start)[:2]) * 100:.2f} cm, height "
          f"{end[2]:.3f} m, feet slid {slide * 1000:.1f} mm, worst tracking error "
          f"{worst_err:.2f} deg")
    assert slide < 0.005
    assert end[2] > 0.3  # crouched, not fallen
    assert up[2] > 0.98
    assert np.hypot(*(end - start)[:2]) < 0.03  # both feet stayed where they were
    assert worst_err < 4.0  # 1.97° on mujoco 4.0.1 and 4.1.0: twice that and some
    assert "(FRP (n lf)" in msg and "(FRP (n rf)" in msg
