"""The go-to-point controller and the soccer targets (plain math, no server)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from agent.scenarios.walk import WalkSpec, gait_config, make_generator
from agent.settings import load_settings
from agent.soccer import Target, goto_command, keeper_target, lineup_target, soccer_settings
from agent.soccer.control import to_robot
from agent.world.localisation import Pose2D
from gait import Command
from gait.footsteps import command_norm

S = soccer_settings()
CFG = make_generator(WalkSpec(), 0, load_settings(0)).cfg

coord = st.floats(-15, 15)
angle = st.floats(-math.pi, math.pi)


@given(coord, coord, angle, coord, coord)
def test_command_within_the_gait_limits(x: float, y: float, th: float, tx: float, ty: float) -> None:
    vx, vy, om = goto_command(Pose2D(x, y, th), Target(tx, ty), S.speed, S, CFG)
    assert command_norm(CFG, Command(vx, vy, om)) <= 0.95 + 1e-9
    make_generator(WalkSpec(), 0, load_settings(0)).set_command(vx, vy, om)  # accepted by the gait


def test_turns_toward_a_target_on_the_left_and_walks_when_facing_it() -> None:
    _, _, om = goto_command(Pose2D(0, 0, 0), Target(0.0, 3.0), S.speed, S, CFG)
    assert om > 0.5  # left, fast
    vx, vy, om = goto_command(Pose2D(0, 0, 0), Target(3.0, 0.0), S.speed, S, CFG)
    assert vx == pytest.approx(S.speed, rel=0.05) and abs(vy) < 1e-9 and abs(om) < 1e-9


def test_slows_near_the_target_and_stops_on_it() -> None:
    far = goto_command(Pose2D(0, 0, 0), Target(2.0, 0.0), S.speed, S, CFG)[0]
    near = goto_command(Pose2D(0, 0, 0), Target(0.2, 0.0), S.speed, S, CFG)[0]
    assert 0 < near < far
    assert goto_command(Pose2D(0, 0, 0), Target(0.01, 0.0, 0.0), S.speed, S, CFG) == (0.0, 0.0, 0.0)


def test_lineup_is_behind_the_ball_facing_the_goal() -> None:
    t = lineup_target((5.0, 2.0), (15.0, 0.0), 0.3)
    assert t.heading is not None
    fx, fy = to_robot(Pose2D(t.x, t.y, t.heading), 5.0, 2.0)
    assert fx == pytest.approx(0.3) and fy == pytest.approx(0.0, abs=1e-9)
    gx, gy = to_robot(Pose2D(t.x, t.y, t.heading), 15.0, 0.0)
    assert gx > 10 and gy == pytest.approx(0.0, abs=1e-9)


def test_keeper_stays_on_its_line_between_ball_and_goal() -> None:
    t = keeper_target((0.0, 5.0), -14.2, 1.0, (-15.0, 0.0))
    assert t.x == -14.2 and 0 < t.y <= 1.0
    assert keeper_target((-10.0, 30.0), -14.2, 1.0, (-15.0, 0.0)).y == 1.0  # clamped
    assert keeper_target(None, -14.2, 1.0, (-15.0, 0.0)).y == 0.0


def test_formation_is_in_the_own_half() -> None:
    assert all(x < 0 for x, _, _ in S.formation.values())
    assert gait_config(load_settings(0), omni=True).vx_max >= S.speed
