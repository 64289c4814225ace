"""Mapping between the paper's leg angles θ1..θ6 and rcssserver3d's leg joints lj1..lj6.

rcssserver3d reports ``HJ`` angles as the right-hand rotation of the child body about the joint
axis listed in the model (server frame: x right, y forward, z up). The paper's θi is the
right-hand rotation about z_i of Fig. 3 (trunk frame: x forward, y left, z up). Both zero poses are
the straight-leg build pose, so the mapping is a pure sign per joint: θi = sign_i · lj_i, with
sign_i = z_i · axis_i (±1), computed here from the model's axes rather than typed in.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from naohip.axes import PREFIX, Side, axis_signs, paper_axes, server_to_paper_frame


def joint_names(side: Side, kind: str = "perceptor") -> tuple[str, ...]:
    """Server names of a leg's joints 1..6: perceptors ``rlj1``.. or effectors ``rle1``.."""
    tag = {"perceptor": "lj", "effector": "le"}[kind]
    return tuple(f"{PREFIX[side]}{tag}{i}" for i in range(1, 7))


def paper_to_server(
    right: Sequence[float], left: Sequence[float], robot_type: int = 0
) -> dict[str, float]:
    """Paper angles of both legs (radians) → server joint angles by perceptor name (radians)."""
    out: dict[str, float] = {}
    for side, q in (("right", right), ("left", left)):
        if len(q) != 6:
            raise ValueError(f"{side} leg needs 6 angles, got {len(q)}")
        for name, sign, v in zip(joint_names(side), axis_signs(side, robot_type), q, strict=True):
            out[name] = sign * float(v)
    return out


def server_to_paper(
    angles: Mapping[str, float], robot_type: int = 0
) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Server joint angles by perceptor name (radians) → paper θ1..θ6 of (right, left)."""
    legs = []
    for side in ("right", "left"):
        try:
            vals = [angles[n] for n in joint_names(side)]
        except KeyError as e:
            raise ValueError(f"missing server joint angle {e.args[0]!r}") from None
        signs = axis_signs(side, robot_type)
        legs.append(tuple(s * float(v) for s, v in zip(signs, vals, strict=True)))
    return legs[0], legs[1]


__all__ = ["axis_signs", "joint_names", "paper_axes", "paper_to_server", "server_to_paper",
           "server_to_paper_frame"]
