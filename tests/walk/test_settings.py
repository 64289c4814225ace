"""TOML settings: shipped defaults, per-type overrides, user files and flags, typed errors."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from agent.settings import SettingsError, load_settings


def test_defaults_come_from_the_shipped_files() -> None:
    s = load_settings()
    assert s["server.port"] == 3100 and s["server.monitor_port"] == 3200
    assert s["gait.step_duration"] == 0.24  # paper section 5
    assert s["balance.fall_angle"] == pytest.approx(math.radians(50.0))
    assert s.sources["server.port"].endswith("server.toml")


def test_robot_type_overrides_then_user_file_then_flags(tmp_path: Path) -> None:
    base = load_settings(0)["gait.leg_bend"]
    assert load_settings(3)["gait.leg_bend"] != base
    user = tmp_path / "mine.toml"
    user.write_text("[gait]\nleg_bend = 0.05\n[server]\nport = 3101\n")
    s = load_settings(3, user, {"server.port": 3105})
    assert s["gait.leg_bend"] == 0.05 and s["server.port"] == 3105
    assert s.sources["server.port"] == "command line (server.port)"


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("[gait]\nstep_height = 0.5\n", r"mine\.toml: gait\.step_height = 0\.5 is out of range.*\[0\.0, 0\.08\]"),
        ("[gait]\nstep_hieght = 0.02\n", r"unknown key gait\.step_hieght"),
        ("[servers]\nport = 1\n", r"unknown section \[servers\]"),
        ("[server]\nport = \"x\"\n", r"server\.port = 'x' must be a int"),
        ("[server]\nport = 70000\n", r"server\.port = 70000 is out of range"),
        ("[robot]\nteam = \"\"\n", r"robot\.team = '' is out of range: length"),
        ("[gait\n", r"not valid TOML"),
        ("[omni]\ntrunk_pitch = 30.0\n", r"omni\.trunk_pitch = 30\.0 is out of range.*\[0\.0, 20\.0\]"),
        ("[omni]\nswing_ramp = 0.7\n", r"omni\.swing_ramp = 0\.7 is out of range"),
    ],
)
def test_bad_values_name_file_key_and_range(tmp_path: Path, text: str, match: str) -> None:
    user = tmp_path / "mine.toml"
    user.write_text(text)
    with pytest.raises(SettingsError, match=match):
        load_settings(0, user)


def test_bad_flag_and_missing_file(tmp_path: Path) -> None:
    with pytest.raises(SettingsError, match=r"command line \(balance\.fall_angle\)"):
        load_settings(0, overrides={"balance.fall_angle": 5.0})
    with pytest.raises(SettingsError, match="cannot read"):
        load_settings(0, tmp_path / "nope.toml")


def test_omni_section_applies_to_omnidirectional_walks_only(tmp_path: Path) -> None:
    """[omni] overrides [gait] for omnidirectional walks; the paper's walks keep [gait]; the lean
    is [omni] trunk_pitch unless the walk gives its own."""
    from agent.scenarios.walk import WalkSpec, gait_config, trunk_pitch

    user = tmp_path / "mine.toml"
    user.write_text("[gait]\nstep_duration = 0.3\npreview_horizon = 1.5\n"
                    "[omni]\nstep_duration = 0.22\ntrunk_pitch = 7.0\n")
    s = load_settings(0, user)
    paper, omni = gait_config(s), gait_config(s, omni=True)
    assert paper.step_duration == 0.3 and omni.step_duration == 0.22
    assert omni.preview_horizon == 1.5  # not in [omni]: the [gait] value
    assert trunk_pitch(WalkSpec(vx=0.3, seconds=1.0), s) == pytest.approx(math.radians(7.0))
    assert trunk_pitch(WalkSpec(name="forward"), s) == 0.0
    assert trunk_pitch(WalkSpec(vx=0.3, seconds=1.0, trunk_pitch=0.1), s) == 0.1
