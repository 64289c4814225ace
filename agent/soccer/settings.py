"""The soccer behaviour's settings from ``config/soccer.toml`` (SI units: degrees become radians)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import config


@dataclass(frozen=True, slots=True)
class SoccerSettings:
    """Formation (unum → x, y, heading rad, team frame), go-to gains, ball and keeper settings."""

    formation: dict[int, tuple[float, float, float]]
    turn_gain: float
    slow_radius: float
    walk_heading: float
    arrive_radius: float
    speed: float
    lost_after: float
    behind: float
    aligned: float
    dribble_speed: float
    reach: float
    keeper_x: float
    keeper_max_y: float

    def beam_pose(self, unum: int) -> tuple[float, float, float]:
        """Formation pose of ``unum`` (x, y in m, heading in rad); unknown numbers stand deep."""
        return self.formation.get(unum, (-6.0, 0.0, 0.0))


@cache
def soccer_settings() -> SoccerSettings:
    """The settings of ``config/soccer.toml``."""
    d = config.soccer()
    form = {int(k): (float(v[0]), float(v[1]), math.radians(float(v[2]))) for k, v in d["formation"].items()}
    for unum, (x, _, _) in form.items():
        if x >= 0:
            raise ValueError(f"soccer.toml: formation {unum} must be in the own half (x < 0), got {x}")
    g, b, k = d["goto"], d["ball"], d["keeper"]
    return SoccerSettings(form, float(g["turn_gain"]), float(g["slow_radius"]),
                          math.radians(float(g["walk_heading"])), float(g["arrive_radius"]), float(g["speed"]),
                          float(b["lost_after"]), float(b["behind"]), math.radians(float(b["aligned"])),
                          float(b["dribble_speed"]), float(b["reach"]), float(k["line_x"]), float(k["max_y"]))
