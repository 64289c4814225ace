"""The declared parameter set of an optimisation: existing settings keys with a search range each.

A params file is TOML in the settings files' units (degrees for angles), e.g.
``[omni] step_duration = [0.16, 0.26]``. Every key must be a ranged key of the settings schema,
and its range must lie inside the allowed one of :mod:`config.ranges`; the search runs in
normalised [0, 1] coordinates of these ranges, starting at the current settings values.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from agent.settings import SCHEMA, Settings, SettingsError, load_settings


class ParamsError(SettingsError):
    """A params file names an unknown key, or gives a range that is malformed or not allowed."""


@dataclass(frozen=True, slots=True)
class Param:
    """One searched key: ``section.key`` and its range in the files' units (degrees for angles)."""

    section: str
    key: str
    lo: float
    hi: float
    start: float  # the current settings value, in the files' units, clipped into [lo, hi]

    @property
    def name(self) -> str:
        return f"{self.section}.{self.key}"


@dataclass(frozen=True, slots=True)
class ParamSpace:
    """The searched keys, in file order; maps unit-cube points to settings values and back."""

    params: tuple[Param, ...]
    robot_type: int = 0

    @property
    def dim(self) -> int:
        return len(self.params)

    def start_unit(self) -> list[float]:
        """The current settings values in [0, 1] coordinates (CMA-ES's start point)."""
        return [(p.start - p.lo) / (p.hi - p.lo) for p in self.params]

    def values(self, unit: Sequence[float]) -> dict[str, float]:
        """``section.key`` → value in the files' units for a point of the unit cube (clipped into it)."""
        if len(unit) != self.dim:
            raise ValueError(f"point has {len(unit)} coordinates, the space {self.dim}")
        out = {}
        for p, u in zip(self.params, unit, strict=True):
            u = float(u)
            if not math.isfinite(u):
                raise ValueError(f"{p.name}: coordinate {u!r} is not finite")
            out[p.name] = p.lo + min(1.0, max(0.0, u)) * (p.hi - p.lo)
        return out

    def toml(self, unit: Sequence[float], header: str = "") -> str:
        """A settings file (``nao3d walk --config`` reads it) holding the values of ``unit``."""
        by_section: dict[str, list[str]] = {}
        for name, v in self.values(unit).items():
            section, key = name.split(".", 1)
            by_section.setdefault(section, []).append(f"{key} = {v!r}")
        lines = [f"# {h}" for h in header.splitlines()]
        for section, rows in by_section.items():
            lines += ["", f"[{section}]", *rows]
        return "\n".join(lines).lstrip("\n") + "\n"


def _current(settings: Settings, section: str, key: str) -> float:
    """The value in effect, in the files' units ([omni] keys fall back to [gait], as the walk does)."""
    values = settings.section(section)
    if section == "omni" and key not in values:
        values = settings.section("gait") if key in settings.section("gait") else {}
    spec = SCHEMA[section][key]
    v = float(values.get(key, spec.lo if spec.lo is not None else 0.0))
    return math.degrees(v) if spec.deg else v


def current_value(name: str, robot_type: int = 0, base_config: str | Path | None = None) -> float:
    """The value of ``section.key`` in effect (files' units) with the shipped settings and ``base_config``."""
    section, _, key = name.partition(".")
    if key not in SCHEMA.get(section, {}):
        raise ParamsError(f"unknown key {name}")
    return _current(load_settings(robot_type, base_config), section, key)


def parse_params(data: Mapping[str, object], where: str, robot_type: int = 0,
                 base_config: str | Path | None = None) -> ParamSpace:
    """The space declared by ``data`` (a params file's tables), checked against the schema and
    :mod:`config.ranges`; ``where`` names the file in errors."""
    settings = load_settings(robot_type, base_config)
    params: list[Param] = []
    for section, table in data.items():
        if section not in SCHEMA:
            raise ParamsError(f"{where}: unknown section [{section}] (allowed: {', '.join(SCHEMA)})")
        if not isinstance(table, Mapping):
            raise ParamsError(f"{where}: [{section}] must be a table of key = [lo, hi]")
        for key, rng in table.items():
            name = f"{section}.{key}"
            spec = SCHEMA[section].get(key)
            if spec is None:
                raise ParamsError(f"{where}: unknown key {name} (allowed: {', '.join(SCHEMA[section])})")
            if spec.kind is not float or spec.lo is None or spec.hi is None:
                raise ParamsError(f"{where}: {name} is not a ranged number and cannot be searched")
            if (not isinstance(rng, list) or len(rng) != 2
                    or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in rng)):
                raise ParamsError(f"{where}: {name} = {rng!r} must be a range [lo, hi] of two numbers")
            lo, hi = float(rng[0]), float(rng[1])
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise ParamsError(f"{where}: {name} = [{lo}, {hi}] must be finite with lo < hi")
            alo, ahi = spec._show(spec.lo), spec._show(spec.hi)
            assert alo is not None and ahi is not None
            if lo < alo or hi > ahi:
                raise ParamsError(f"{where}: {name} = [{lo}, {hi}] is outside the allowed range "
                                  f"[{alo}, {ahi}] (config/ranges.py)")
            start = min(hi, max(lo, _current(settings, section, key)))
            params.append(Param(section, key, lo, hi, start))
    if not params:
        raise ParamsError(f"{where}: declares no parameters (e.g. [omni] step_duration = [0.16, 0.26])")
    return ParamSpace(tuple(params), robot_type)


def load_params(path: str | Path, robot_type: int = 0, base_config: str | Path | None = None) -> ParamSpace:
    """Read and check a params file (see :func:`parse_params`)."""
    path = Path(path)
    try:
        with path.open("rb") as f:
            data = tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise ParamsError(f"{path}: not valid TOML: {e}") from None
    except OSError as e:
        raise ParamsError(f"{path}: cannot read: {e.strerror}") from None
    return parse_params(data, str(path), robot_type, base_config)
