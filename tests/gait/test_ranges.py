"""One source of parameter ranges: GaitConfig and the settings loader accept and refuse alike."""

from __future__ import annotations

import math

import pytest

from agent.settings import SCHEMA, SettingsError, load_settings
from config.ranges import BY_SECTION, GAIT
from gait import GaitConfig, GaitError

_DEG = {"omega_max", "pitch_min", "pitch_max", "accel_omega"}


def _file_units(key: str, v: float) -> float:
    return round(math.degrees(v), 9) if key in _DEG else v


@pytest.mark.parametrize("key", sorted(GAIT))
def test_gait_config_and_settings_share_the_range(key: str) -> None:
    lo, hi = GAIT[key]
    for v in (lo, hi):  # both ends are allowed by both
        GaitConfig(**{key: v})
        assert load_settings(0, overrides={f"gait.{key}": _file_units(key, v)})[f"gait.{key}"] == pytest.approx(v)
    for v in (lo - 0.01 - 0.01 * abs(lo), hi + 0.01 + 0.01 * abs(hi)):  # just outside: refused by both
        with pytest.raises(GaitError, match=key):
            GaitConfig(**{key: v})
        with pytest.raises(SettingsError, match=f"gait.{key}"):
            load_settings(0, overrides={f"gait.{key}": _file_units(key, v)})


def test_the_settings_schema_takes_every_range_from_the_table() -> None:
    for section, table in BY_SECTION.items():
        for key, (lo, hi) in table.items():
            spec = SCHEMA[section][key]
            assert (spec.lo, spec.hi) == (lo, hi), f"{section}.{key}"
