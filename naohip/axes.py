"""Sides and joint axes: ξ of Table 1, the axes z_1..z_6 of Fig. 3, and the sign that maps each
rcssserver3d leg joint onto the paper's angle, derived from the axes in ``config/nao_model.json``.

rcssserver3d reports ``HJ`` angles as the right-hand rotation of the child body about the joint
axis listed in the model (server frame: x right, y forward, z up); the paper's θi is the
right-hand rotation about z_i (trunk frame: x forward, y left, z up). Both zero poses are the
straight-leg build pose, so θi = sign_i · lj_i with sign_i = z_i · axis_i (±1).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cache
from typing import Literal

import config

PREFIX = {"right": "r", "left": "l"}


Side = Literal["right", "left"]

def xi(side: Side) -> int:
    """ξ of Table 1: +1 for the right leg, -1 for the left leg."""
    if side == "right":
        return 1
    if side == "left":
        return -1
    raise ValueError(f"side must be 'right' or 'left', not {side!r}")


def server_to_paper_frame(v: Sequence[float]) -> tuple[float, float, float]:
    """A vector in the server's torso frame (x right, y forward) in the paper's TCF (x forward)."""
    return (float(v[1]), -float(v[0]), float(v[2]))


def paper_axes(side: Side) -> tuple[tuple[float, float, float], ...]:
    """Joint axes z_1..z_6 of Fig. 3 in the reference pose (TCF)."""
    s = math.sqrt(0.5)
    x, y = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)
    return ((0.0, s, xi(side) * s), x, y, y, y, x)


@cache
def axis_signs(side: Side, robot_type: int = 0) -> tuple[int, ...]:
    """sign_i with θi = sign_i · (server angle of lj_i), from the axes in config/nao_model.json."""
    joints = {j["perceptor"]: j for j in config.nao_model()["types"][str(robot_type)]["joints"]}
    signs = []
    for i, z in enumerate(paper_axes(side)):
        a = server_to_paper_frame(joints[f"{PREFIX[side]}lj{i + 1}"]["axis"])
        dot = sum(p * q for p, q in zip(z, a, strict=True)) / math.sqrt(sum(q * q for q in a))
        if abs(abs(dot) - 1.0) > 1e-3:
            raise ValueError(f"server axis of {PREFIX[side]}lj{i + 1} is not ±z_{i + 1} of Fig. 3")
        signs.append(1 if dot > 0 else -1)
    return tuple(signs)
