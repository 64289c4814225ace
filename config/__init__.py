"""Robot facts and settings shipped with the project: the one source of truth for robot parameters."""

from __future__ import annotations

import json
import tomllib
from functools import cache
from pathlib import Path
from typing import Any

CONFIG_DIR = Path(__file__).resolve().parent


def path(name: str) -> Path:
    """Absolute path of a file shipped in ``config/``."""
    p = CONFIG_DIR / name
    if not p.is_file():
        raise FileNotFoundError(f"no config file {name!r} in {CONFIG_DIR}")
    return p


@cache
def nao_model() -> dict[str, Any]:
    """The rcssserver3d 0.7.3 NAO model (bodies, joints, robot types 0-4), parsed once."""
    with path("nao_model.json").open(encoding="utf-8") as f:
        return json.load(f)


@cache
def field() -> dict[str, Any]:
    """The soccer field (``field.toml``: field, goal, ball, kick-off), parsed once."""
    with path("field.toml").open("rb") as f:
        return tomllib.load(f)


@cache
def soccer() -> dict[str, Any]:
    """The soccer behaviour's settings (``soccer.toml``: formation, go-to, ball, keeper), parsed once."""
    with path("soccer.toml").open("rb") as f:
        return tomllib.load(f)
