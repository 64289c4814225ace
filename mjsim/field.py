"""The soccer field, from ``config/field.toml`` (the same file the agent reads): sizes, the
landmarks seen by vision and the field lines."""

from __future__ import annotations

import math

import config

_F = config.field()
FIELD_LENGTH: float = float(_F["field"]["length"])
FIELD_WIDTH: float = float(_F["field"]["width"])
HALF_LENGTH = FIELD_LENGTH / 2
HALF_WIDTH = FIELD_WIDTH / 2
CIRCLE_RADIUS: float = float(_F["field"]["centre_circle_radius"])
PENALTY_DEPTH: float = float(_F["field"]["penalty_area_depth"])
PENALTY_WIDTH: float = float(_F["field"]["penalty_area_width"])
GOAL_WIDTH: float = float(_F["goal"]["width"])
GOAL_DEPTH: float = float(_F["goal"]["depth"])
GOAL_HEIGHT: float = float(_F["goal"]["height"])
BALL_RADIUS: float = float(_F["ball"]["radius"])
BALL_MASS: float = float(_F["ball"]["mass"])
OFFSIDE_X: float = float(_F["kickoff"]["offside_x"])

_L, _W, _G = HALF_LENGTH, HALF_WIDTH, GOAL_WIDTH / 2
#: Landmarks (world, m) in the order they appear in See (goal posts, corner flags; then the ball).
LANDMARKS: tuple[tuple[str, tuple[float, float, float]], ...] = (
    ("G1L", (-_L, _G, GOAL_HEIGHT)),
    ("G2L", (-_L, -_G, GOAL_HEIGHT)),
    ("G2R", (_L, -_G, GOAL_HEIGHT)),
    ("G1R", (_L, _G, GOAL_HEIGHT)),
    ("F1L", (-_L, _W, 0.0)),
    ("F2L", (-_L, -_W, 0.0)),
    ("F1R", (_L, _W, 0.0)),
    ("F2R", (_L, -_W, 0.0)),
)


def _field_lines() -> tuple[tuple[tuple[float, float, float], tuple[float, float, float]], ...]:
    """Centre line, goal lines, side lines, penalty areas, the centre circle as 10 segments."""
    lines = [
        ((0.0, -_W, 0.0), (0.0, _W, 0.0)),
        ((-_L, -_W, 0.0), (-_L, _W, 0.0)),
        ((_L, -_W, 0.0), (_L, _W, 0.0)),
        ((-_L, _W, 0.0), (_L, _W, 0.0)),
        ((-_L, -_W, 0.0), (_L, -_W, 0.0)),
    ]
    px, py = _L - PENALTY_DEPTH, PENALTY_WIDTH / 2
    for s in (-1.0, 1.0):
        lines += [
            ((s * px, -py, 0.0), (s * px, py, 0.0)),
            ((s * px, py, 0.0), (s * _L, py, 0.0)),
            ((s * px, -py, 0.0), (s * _L, -py, 0.0)),
        ]
    r = CIRCLE_RADIUS
    pts = [(r * math.cos(math.radians(a)), r * math.sin(math.radians(a))) for a in range(0, 360, 36)]
    for i in range(10):
        (x0, y0), (x1, y1) = pts[i], pts[(i + 1) % 10]
        lines.append(((x0, y0, 0.0), (x1, y1, 0.0)))
    return tuple(lines)


FIELD_LINES = _field_lines()
