"""Settings from the TOML files in ``config/`` (read with tomllib), overridable by flags.

Every key has a type and an allowed range; a bad value raises :class:`SettingsError` naming the
file, the key and what is allowed. Angles are degrees in the files and radians in the values.
The ranges of the gait, servo and balance parameters come from :mod:`config.ranges` (the one
source, shared with ``gait.GaitConfig``); the server and robot keys have theirs here.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import config
from config.ranges import BY_SECTION

FILES = ("server.toml", "gait.toml", "balance.toml")


class SettingsError(ValueError):
    """A settings file or flag holds an unknown key or a value out of its allowed range."""


@dataclass(frozen=True, slots=True)
class Spec:
    """Type and allowed range of one key (``lo``/``hi`` in SI units: radians for ``deg`` keys,
    whose file values are degrees and are converted before the check)."""

    kind: type
    lo: float | None = None
    hi: float | None = None
    deg: bool = False

    def check(self, where: str, key: str, value: Any) -> Any:
        if self.kind is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, self.kind) or (self.kind is int and isinstance(value, bool)):
            raise SettingsError(f"{where}: {key} = {value!r} must be a {self.kind.__name__}")
        if self.kind is float and not math.isfinite(value):
            raise SettingsError(f"{where}: {key} = {value!r} must be finite")
        size = len(value) if isinstance(value, str) else math.radians(value) if self.deg else value
        if (self.lo is not None and size < self.lo) or (self.hi is not None and size > self.hi):
            what = "length" if isinstance(value, str) else "value"
            raise SettingsError(f"{where}: {key} = {value!r} is out of range: {what} must be in "
                                f"[{self._show(self.lo)}, {self._show(self.hi)}]")
        return math.radians(value) if self.deg else value

    def _show(self, bound: float | None) -> float | None:
        """A bound in the file's units (degrees for ``deg`` keys)."""
        return None if bound is None else round(math.degrees(bound), 9) if self.deg else bound


#: Settings keys measured in degrees in the files.
_DEG_KEYS = {"omega_max", "pitch_min", "pitch_max", "accel_omega", "trunk_pitch", "max_correction",
             "fall_angle", "trim_threshold"}


def _ranged(section: str) -> dict[str, Spec]:
    """Float specs of a section whose ranges are in :mod:`config.ranges`."""
    return {k: Spec(float, lo, hi, deg=k in _DEG_KEYS) for k, (lo, hi) in BY_SECTION[section].items()}


SCHEMA: dict[str, dict[str, Spec]] = {
    "server": {
        "host": Spec(str, 1, 255), "port": Spec(int, 1, 65535), "monitor_port": Spec(int, 1, 65535),
        "connect_timeout": Spec(float, 0.1, 120.0), "connect_retries": Spec(int, 1, 1000),
        "sync": Spec(bool),
    },
    "robot": {
        "team": Spec(str, 1, 15), "unum": Spec(int, 1, 11), "type": Spec(int, 0, 4),
        "beam_x": Spec(float, -15.0, 0.0), "beam_y": Spec(float, -10.0, 10.0),
        "beam_angle": Spec(float, -math.pi, math.pi, deg=True),
    },
    "gait": _ranged("gait"),
    "control": {**_ranged("control"), "feed_forward": Spec(bool), "scale_legs": Spec(bool)},
    "balance": _ranged("balance"),
    "omni": _ranged("omni"),  # omnidirectional walking: [gait] keys that differ, and the lean
}
_PER_TYPE = ("gait", "balance", "control")  # sections robot_types.toml may override


@dataclass(frozen=True, slots=True)
class Settings:
    """All sections as mappings key → value (SI units), and where each value came from."""

    values: Mapping[str, Mapping[str, Any]]
    sources: Mapping[str, str] = field(default_factory=dict)

    def section(self, name: str) -> Mapping[str, Any]:
        return self.values[name]

    def __getitem__(self, dotted: str) -> Any:
        section, key = dotted.split(".", 1)
        return self.values[section][key]


def _read(path: Path) -> dict[str, Any]:
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise SettingsError(f"{path}: not valid TOML: {e}") from None
    except OSError as e:
        raise SettingsError(f"{path}: cannot read: {e.strerror}") from None


def _merge(into: dict[str, dict[str, Any]], sources: dict[str, str], data: Mapping[str, Any],
           where: str, only: tuple[str, ...] | None = None) -> None:
    for section, table in data.items():
        if section not in SCHEMA or (only is not None and section not in only):
            allowed = ", ".join(only or tuple(SCHEMA))
            raise SettingsError(f"{where}: unknown section [{section}] (allowed: {allowed})")
        if not isinstance(table, Mapping):
            raise SettingsError(f"{where}: [{section}] must be a table")
        for key, value in table.items():
            spec = SCHEMA[section].get(key)
            if spec is None:
                raise SettingsError(f"{where}: unknown key {section}.{key} "
                                    f"(allowed: {', '.join(SCHEMA[section])})")
            into.setdefault(section, {})[key] = spec.check(where, f"{section}.{key}", value)
            sources[f"{section}.{key}"] = where


def load_settings(robot_type: int = 0, user_file: str | Path | None = None,
                  overrides: Mapping[str, Any] | None = None) -> Settings:
    """Shipped files, then the robot type's overrides, then ``user_file``, then flag overrides.

    ``overrides`` maps ``"section.key"`` to a value in the files' units (degrees for angles).
    """
    values: dict[str, dict[str, Any]] = {}
    sources: dict[str, str] = {}
    for name in FILES:
        _merge(values, sources, _read(config.path(name)), str(config.path(name)))
    types_path = config.path("robot_types.toml")
    per_type = _read(types_path).get("type", {}).get(str(robot_type), {})
    _merge(values, sources, _regroup(per_type), f"{types_path} [type.{robot_type}]", _PER_TYPE)
    values.setdefault("robot", {})["type"] = robot_type
    values.setdefault("omni", {})
    if user_file is not None:
        _merge(values, sources, _read(Path(user_file)), str(user_file))
    for dotted, value in (overrides or {}).items():
        section, _, key = dotted.partition(".")
        _merge(values, sources, {section: {key: value}}, f"command line ({dotted})")
    return Settings(values, sources)


def _regroup(flat: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """robot_types.toml lists gait, balance and control keys flat; put each under its section."""
    out: dict[str, dict[str, Any]] = {}
    for key, value in flat.items():
        section = next((s for s in _PER_TYPE if key in SCHEMA[s]), None)
        if section is None:
            raise SettingsError(f"robot_types.toml: unknown key {key!r} (allowed: gait, balance and control keys)")
        out.setdefault(section, {})[key] = value
    return out
