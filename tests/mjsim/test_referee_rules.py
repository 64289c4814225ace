"""The referee's rules as plain functions: kick-off positions, beam poses, start spots, robot types."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mjsim.referee import beam_pose, kickoff_offenders, start_spot, type_rule


def _robots(*parts_per_robot: list[tuple[float, float]]) -> tuple[np.ndarray, np.ndarray, list[int]]:
    pts = np.array([(x, y, 0.3) for parts in parts_per_robot for x, y in parts])
    counts = [len(p) for p in parts_per_robot]
    return pts, np.cumsum([0, *counts[:-1]]), counts


def test_kickoff_offenders() -> None:
    # left robot with a hand just across the centre line; left robot in its own circle half;
    # right robot deep in its half
    pts, starts, counts = _robots([(-1.0, 0.0), (0.02, 0.0)], [(-1.0, 0.5), (-0.5, 0.2)], [(5.0, 0.0)])
    signs = [-1.0, -1.0, 1.0]
    rep = np.repeat(signs, counts)
    assert kickoff_offenders("BeforeKickOff", pts, signs, starts, rep).tolist() == [True, False, False]
    # the kicking (left) team may stand in the circle but not across the line outside it
    assert kickoff_offenders("KickOff_Left", pts, signs, starts, rep).tolist() == [False, False, False]
    # the right team kicks off: the left robots in the circle must leave it
    assert kickoff_offenders("KickOff_Right", pts, signs, starts, rep).tolist() == [True, True, False]
    assert not kickoff_offenders("PlayOn", pts, signs, starts, rep).any()


def test_beam_pose_stays_in_the_own_half_and_mirrors_the_right_team() -> None:
    assert beam_pose("left", 3.0, 12.0, 90.0) == ((0.0, 10.0, 0.4), pytest.approx(math.pi / 2))
    (x, y, z), h = beam_pose("right", -2.0, 1.0, 0.0)
    assert (x, y, z) == (2.0, -1.0, 0.4) and h == pytest.approx(math.pi)


def test_start_spots() -> None:
    assert start_spot("left", 0) == ((-14.2, 9.2, 0.4), 0.0)
    assert start_spot("right", 1)[0] == pytest.approx((14.2, 8.0, 0.4))
    assert start_spot("left", 16)[0] == pytest.approx((-13.4, 9.2, 0.4))  # 16 rows, then a new column


def test_type_rule() -> None:
    assert type_rule({}, 0) is None
    assert "more than 7" in (type_rule({0: 7}, 0) or "")
    assert "above 9" in (type_rule({0: 5, 1: 4}, 0) or "")
