"""A NAO really walks: the paper's walks and omnidirectional walking, on the embedded simulator
and on rcssserver3d (the ``server`` fixture runs each test on both).

Displacement and rotation are the torso's, from the monitor stream's ground truth, in the frame
of the robot's start pose, against the gait's plan.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import pytest

from agent.scenarios.walk import WalkReport, WalkSpec, run_walk
from agent.settings import load_settings

from ..servers import ServerUnderTest, xfail_on_rcss

# At least twice the worst error measured on mujoco 4.0.1 and 4.1.0 (seeds 0-2): 1.40 cm (turn at
# η = 20°) and 1.95° (sideways); the independent-hip turn 2.74°.
POS_TOL = 0.03  # m
YAW_TOL = 4.0  # deg
YAW_TOL_INDEPENDENT = 6.0  # deg


def _errors(r: WalkReport) -> tuple[float, float]:
    assert r.measured is not None, "no ground truth"
    p, m = r.planned, r.measured
    return math.hypot(m[0] - p[0], m[1] - p[1]), abs(math.degrees(math.remainder(m[2] - p[2], 2 * math.pi)))


def _check_scripted(r: WalkReport, label: str, yaw_tol: float = YAW_TOL) -> None:
    assert not r.fell, f"{label}: fell on its {r.fall_side}"
    pos, yaw = _errors(r)
    print(f"\n{label}: planned {r.as_json()['planned']} measured {r.as_json()['measured']} "
          f"-> error {pos * 100:.2f} cm, {yaw:.2f} deg")
    assert pos <= POS_TOL and yaw <= yaw_tol


PLANNED = {"forward": (0.1, 0.0, 0.0), "sideways": (0.0, 0.1, 0.0), "turn": (None, None, 60.0)}


@pytest.mark.parametrize("pitch", [0.0, 20.0])
@pytest.mark.parametrize("name", ["forward", "sideways", "turn"])
def test_paper_walk_type0_coupled(request: pytest.FixtureRequest, server: ServerUnderTest, name: str,
                                  pitch: float) -> None:
    # the turn: on rcssserver3d the stance foot slips back in yaw (54.6° / 53.1° of 60° open
    # loop); the walk's closed-loop heading trim (gyro, [balance] trim_*) brings it within 1°
    r = run_walk(WalkSpec(name=name, trunk_pitch=math.radians(pitch)), *server.addr, robot_type=0)
    dx, dy, dyaw = PLANNED[name]  # the plan itself is the paper's walk (section 5)
    if dx is not None:
        assert r.planned[0] == pytest.approx(dx, abs=1e-3) and r.planned[1] == pytest.approx(dy, abs=1e-3)
    assert math.degrees(r.planned[2]) == pytest.approx(dyaw, abs=0.1)
    _check_scripted(r, f"{name} η={pitch:.0f}° type 0 on {server.kind}")


@pytest.mark.parametrize("robot_type", [1, 2, 3, 4])
def test_other_types_walk_forward(server: ServerUnderTest, robot_type: int) -> None:
    r = run_walk(WalkSpec(name="forward"), *server.addr, robot_type=robot_type)
    assert not r.fell, f"type {robot_type} fell on its {r.fall_side}"
    assert r.measured is not None
    pos, yaw = _errors(r)
    print(f"\nforward type {robot_type}: measured {r.as_json()['measured']}, error {pos * 100:.2f} cm {yaw:.2f} deg")
    assert r.measured[0] > 0.05  # it walked forward, at least half of the 0.1 m


@pytest.mark.parametrize("robot_type", [2, 3])
def test_other_types_walk_omnidirectionally_at_speed(request: pytest.FixtureRequest, server: ServerUnderTest,
                                                     robot_type: int) -> None:
    """Type 2 (ankle roll 3.47 rad/s) needs its leg slowed as one (scale_legs in robot_types.toml)
    to walk 0.5 m/s; type 3 (longer legs) shares it."""
    if robot_type == 2:
        xfail_on_rcss(request, server, "issue #12: type 2 at 0.5 m/s falls on its front on rcssserver3d "
                      "in some runs (1 of 2 here)")
    r = run_walk(WalkSpec(vx=0.5, seconds=10.0), *server.addr, robot_type=robot_type, max_seconds=60)
    assert not r.fell, f"type {robot_type} fell on its {r.fall_side}"
    assert r.measured is not None
    print(f"\nomnidirectional type {robot_type}: {r.measured[0]:.2f} m in 10 s at 0.5 m/s commanded")
    assert r.measured[0] >= 3.0


def test_independent_mode_walks(server: ServerUnderTest) -> None:
    """Each hip free. (At η = 20° this mode needs θ1 up to +5°, beyond the server's +1° stop, which
    is why the coupled solution is the default: it keeps the shared joint inside its range.)"""
    r = run_walk(WalkSpec(name="turn", mode="independent"), *server.addr)
    _check_scripted(r, "turn η=0° independent hips", YAW_TOL_INDEPENDENT)


def test_omnidirectional_3m_forward(request: pytest.FixtureRequest, server: ServerUnderTest) -> None:
    xfail_on_rcss(request, server, "issue #12: at 0.5 m/s type 0 falls on rcssserver3d in some runs (after 10.6 s "
                  "and 12.6 s of walking in 2 of about 8 runs; 3.4-3.9 m in 10 s otherwise)")
    r = run_walk(WalkSpec(vx=0.5, seconds=10.0), *server.addr, max_seconds=60)
    assert not r.fell, f"fell on its {r.fall_side}"
    assert r.measured is not None
    dx, dy, dyaw = r.measured
    speed = dx / r.walk_seconds
    print(f"\nomnidirectional: {dx:.3f} m forward, {dy:+.3f} m sideways, {math.degrees(dyaw):+.2f} deg "
          f"in {r.walk_seconds:.1f} s of walking: {speed:.3f} m/s")
    assert dx >= 3.0


def test_fall_is_detected_and_the_robot_gets_up(request: pytest.FixtureRequest, server: ServerUnderTest) -> None:
    """A walk the robot cannot keep up: 0.5 m/s with the paper's section-5 swing (minimum-jerk,
    1.5 cm lift, upright trunk; the tuned [omni] swing walks it, bench_walk.py). It falls on its
    front; the runner reports the side, and the get-up (this fall needs a retry: the front motion
    leaves it on its back) brings it back upright."""
    xfail_on_rcss(request, server, "issue #12: on rcssserver3d the fall is detected but the front get-up "
                  "fails (still lying on its front)")
    paper_swing = {"omni.step_duration": 0.24, "omni.double_support_ratio": 0.1, "omni.swing_ramp": 0.0,
                   "omni.step_height": 0.015, "omni.trunk_pitch": 0.0, "omni.accel_x": 1.0}
    settings = load_settings(0, overrides=paper_swing)
    lines: list[str] = []
    r = run_walk(WalkSpec(vx=0.5, seconds=6.0), *server.addr, settings=settings, progress=lines.append)
    print("\n" + "\n".join(line for line in lines if not line.startswith("step")))
    assert r.fell and r.fall_side in ("front", "back")
    assert any(f"fell on its {r.fall_side}" in line for line in lines)
    assert r.got_up is True


@pytest.mark.rcss
@pytest.mark.parametrize("name", ["forward", "turn"])
def test_paper_walk_in_real_time_mode_on_rcss(start_rcss: Callable[..., ServerUnderTest], name: str) -> None:
    """The competition setting: rcssserver3d in real-time mode, the agent without (syn). The walk
    holds its tolerances and the connection loses no cycle (server time gaps)."""
    srv = start_rcss(sync=False)
    settings = load_settings(0, overrides={"server.sync": False})
    r = run_walk(WalkSpec(name=name), *srv.addr, robot_type=0, settings=settings)
    _check_scripted(r, f"{name} η=0° type 0 on rcssserver3d, real-time mode")
    assert r.stats is not None
    print(f"connection: {r.stats}")
    assert r.stats.lost == 0
