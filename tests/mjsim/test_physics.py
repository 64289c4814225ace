"""Physics profiles: loading, validation, and what ``stop_release`` changes at a joint stop."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest

from mjsim.physics import DEFAULT, Physics, PhysicsError, load, profiles
from mjsim.world import World


def test_profiles_load() -> None:
    assert {"legacy", "default", "calibrated"} <= set(profiles())
    assert load("default") == DEFAULT and DEFAULT.stop_release
    legacy, cal = load("legacy"), load("calibrated")
    assert not legacy.stop_release and legacy.with_values(stop_release=True) == DEFAULT
    assert cal.impratio < DEFAULT.impratio and cal.with_values(impratio=DEFAULT.impratio) == DEFAULT


def test_env_picks_the_profile(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MJSIM_PHYSICS", "legacy")
    assert load() == load("legacy")
    monkeypatch.delenv("MJSIM_PHYSICS")
    assert load() == DEFAULT


@pytest.mark.parametrize("bad", [{"timestep": 0.01}, {"friction": 0.0}, {"impratio": -1.0},
                                 {"contact_solimp": [0.99, 0.9, 0.001]}, {"no_such": 1.0},
                                 {"joint_damping": math.nan}])
def test_bad_values_are_typed_errors(bad: dict) -> None:
    with pytest.raises(PhysicsError):
        Physics().with_values(**bad)


def test_unknown_profile() -> None:
    with pytest.raises(PhysicsError, match="no physics profile"):
        load("nope")
    out = subprocess.run([sys.executable, "-m", "mjsim", "--physics", "nope"], capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 2 and "no physics profile" in out.stderr


def _stop_and_back(ph: Physics) -> float:
    """Drive the left hip yaw-pitch (range -90..1 deg) into its upper stop, then command it back:
    the angle (deg) after 0.5 s of the return command."""
    w = World(ph)
    key = w.add_robot(0, (0.0, 0.0, 0.5))
    for _ in range(15):
        w.set_velocity(key, "lle1", 1.0)
        w.step()
    for _ in range(25):
        w.set_velocity(key, "lle1", -1.0)
        w.step()
    i = [j.effector for j in w.joints(key)].index("lle1")
    return math.degrees(float(w.joint_angles(key)[i]))


def test_stop_release_lets_a_joint_leave_its_stop() -> None:
    # upstream ignores commands while a joint is beyond its stop; ODE's bouncing stop brings it
    # back, so the next command moves it (rcssserver3d's hipswing recording: -28 deg)
    assert _stop_and_back(load("legacy")) > 0.5  # stuck beyond the stop: every command ignored
    assert _stop_and_back(DEFAULT) < -15.0
