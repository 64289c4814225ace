"""Field geometry from ``config/field.toml`` (shared with the embedded simulator)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import config


@dataclass(frozen=True, slots=True)
class Field:
    """Field, goal and ball dimensions (m) and the kick-off rule's x limit."""

    length: float
    width: float
    centre_circle_radius: float
    penalty_area_depth: float
    penalty_area_width: float
    goal_width: float
    goal_depth: float
    goal_height: float
    ball_radius: float
    offside_x: float

    @property
    def half_length(self) -> float:
        return self.length / 2

    @property
    def half_width(self) -> float:
        return self.width / 2


@cache
def field() -> Field:
    """The field of ``config/field.toml``."""
    d = config.field()
    f, g = d["field"], d["goal"]
    return Field(float(f["length"]), float(f["width"]), float(f["centre_circle_radius"]),
                 float(f["penalty_area_depth"]), float(f["penalty_area_width"]), float(g["width"]),
                 float(g["depth"]), float(g["height"]), float(d["ball"]["radius"]),
                 float(d["kickoff"]["offside_x"]))
