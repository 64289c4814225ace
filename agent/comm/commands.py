"""Effector and control commands (agent → server); each returns the S-expression text of one
command. Bad input (non-finite numbers, bad names) raises ``ValueError``: nothing malformed is sent."""

from __future__ import annotations

import math
import re
from collections.abc import Mapping

from agent.model import check_robot_type, effector_specs

__all__ = ["beam", "hinge", "hinge_velocities", "init", "say", "scene", "syn"]


def _rx(pattern: str) -> re.Pattern[str]:
    return re.compile(pattern, re.ASCII)


_SAY_OK = _rx(r"[\x21-\x27\x2a-\x7e]{1,20}")
_TOKEN_OK = _rx(r"[\x21-\x27\x2a-\x7e]+")


def _num(v: float, what: str) -> str:
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise ValueError(f"{what} must be a number, got {v!r}")
    v = float(v)
    if not math.isfinite(v):
        raise ValueError(f"{what} must be finite, got {v!r}")
    return format(v, ".6g")


def hinge(effector: str, velocity: float, max_speed: float | None = None) -> str:
    """``(<effector> v)``: joint velocity in rad/s, clipped to ±``max_speed`` if given."""
    if _TOKEN_OK.fullmatch(effector) is None:
        raise ValueError(f"bad effector name {effector!r}")
    v = float(_num(velocity, effector))
    if max_speed is not None:
        v = max(-max_speed, min(max_speed, v))
    return f"({effector} {format(v, '.6g')})"


def hinge_velocities(velocities: Mapping[str, float], robot_type: int = 0) -> str:
    """Hinge commands for ``{effector: rad/s}``, each clipped to that joint's max speed.

    Unknown effector names or non-finite values raise ``ValueError`` (nothing is encoded).
    """
    specs = effector_specs(robot_type)
    out = []
    for name, v in velocities.items():
        spec = specs.get(name)
        if spec is None:
            raise ValueError(f"no effector {name!r} on robot type {robot_type}")
        out.append(hinge(name, v, spec.max_speed))
    return "".join(out)


def beam(x: float, y: float, rot_deg: float) -> str:
    """``(beam x y rot)``: team-frame metres and degrees (only acts before kick-off / after goals)."""
    return f"(beam {_num(x, 'beam x')} {_num(y, 'beam y')} {_num(rot_deg, 'beam rot')})"


def say(text: str) -> str:
    """``(say text)``: 1-20 characters of printable ASCII without space or parentheses."""
    if not isinstance(text, str) or _SAY_OK.fullmatch(text) is None:
        raise ValueError(
            "say text must be 1-20 printable ASCII characters without space or parentheses, "
            f"got {text!r}"
        )
    return f"(say {text})"


def scene(robot_type: int = 0) -> str:
    """``(scene rsg/agent/nao/nao_hetero.rsg <type>)`` for robot type 0-4."""
    return f"(scene rsg/agent/nao/nao_hetero.rsg {check_robot_type(robot_type)})"


def init(unum: int, team: str) -> str:
    """``(init (unum N) (teamname T))``; unum 0 lets the server choose, team is one token."""
    if isinstance(unum, bool) or not isinstance(unum, int) or not 0 <= unum <= 11:
        raise ValueError(f"unum must be an int 0-11, got {unum!r}")
    if not isinstance(team, str) or _TOKEN_OK.fullmatch(team) is None:
        raise ValueError(f"team name must be one printable ASCII token, got {team!r}")
    return f"(init (unum {unum}) (teamname {team}))"


def syn() -> str:
    """``(syn)``: end of this cycle's commands in sync mode (ignored otherwise)."""
    return "(syn)"
