"""Where a walk starts: the configured beam pose, deep in the own half, or a given ``--start``."""

from __future__ import annotations

import argparse
import math

import pytest

from agent.cli.walk import _start
from agent.errors import AgentError
from agent.scenarios.walk import WalkSpec, start_position
from agent.settings import load_settings


def _robot() -> object:
    return load_settings(0).section("robot")


def test_given_start_is_used_and_play_on_when_it_would_cross_the_centre() -> None:
    x, y, a, play_on = start_position(WalkSpec(vx=0.5, seconds=40.0, start=(-13.0, 3.0, 0.0)), _robot())
    assert (x, y, a) == (-13.0, 3.0, 0.0) and play_on  # 20 m from x = -13 reaches the other half
    *_, play_on = start_position(WalkSpec(vx=0.3, seconds=5.0, start=(-13.0, 3.0, 0.5)), _robot())
    assert not play_on


@pytest.mark.parametrize("bad", [(math.nan, 0.0, 0.0), (-20.0, 0.0, 0.0), (0.0, 0.0, 4.0)])
def test_bad_start_is_a_typed_error(bad: tuple[float, float, float]) -> None:
    with pytest.raises(AgentError):
        start_position(WalkSpec(vx=0.5, seconds=10.0, start=bad), _robot())


def test_cli_start_parses_degrees_and_rejects_junk() -> None:
    assert _start("-13,2.5,90") == pytest.approx((-13.0, 2.5, math.pi / 2))
    for junk in ("1,2", "a,b,c", "1,2,inf"):
        with pytest.raises(argparse.ArgumentTypeError):
            _start(junk)
