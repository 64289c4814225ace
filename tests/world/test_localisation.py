"""Localisation: the geometry of a sighting, the pose fit, the filter, and the error against the
monitor's ground truth while walking on both servers (issue #13: ≤ 0.3 m, ≤ 10° median)."""

from __future__ import annotations

import math
import statistics

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from agent.comm.parse import parse_perception
from agent.comm.perception import Polar
from agent.scenarios.truth import Truth
from agent.scenarios.walk import WalkSpec, run_walk
from agent.world import World
from agent.world.field import field
from agent.world.localisation import Localisation, Pose2D, fit_pose, landmarks, local_points, wrap

from ..servers import ServerUnderTest

CAMERA_Z = 0.155  # head centre above the torso centre (PROTOCOL.md §11, zero pose)


def test_straight_ahead_with_the_head_turned_left_is_to_the_left() -> None:
    # hj1 = +90° turns the head to the left: what the camera sees ahead lies on the body's left
    pts = local_points([Polar(1.0, 0.0, 0.0)], math.radians(90.0), 0.0, None)
    np.testing.assert_allclose(pts[0], [0.0, 1.0, CAMERA_Z], atol=1e-12)


def test_a_pitched_torso_is_levelled() -> None:
    # torso leaning 10° forward: the camera sits 0.155 m along the leaning up axis, and a point
    # seen 10° above the camera's axis lies level with the camera
    lean = math.radians(10.0)
    pts = local_points([Polar(10.0, 0.0, 10.0)], 0.0, 0.0, (lean, 0.0))
    want = [CAMERA_Z * math.sin(lean) + 10.0, 0.0, CAMERA_Z * math.cos(lean)]
    np.testing.assert_allclose(pts[0], want, atol=1e-9)


def test_left_of_the_horizontal_angle_is_positive() -> None:
    pts = local_points([Polar(2.0, 30.0, 0.0)], 0.0, 0.0, None)
    assert pts[0][1] == pytest.approx(2.0 * math.sin(math.radians(30.0)))
    assert pts[0][0] == pytest.approx(2.0 * math.cos(math.radians(30.0)))


@settings(max_examples=200, deadline=None)
@given(st.floats(-15, 15), st.floats(-10, 10), st.floats(-math.pi, math.pi))
def test_fit_recovers_a_rigid_transform(x: float, y: float, theta: float) -> None:
    world = np.array([[15.0, 10.0], [15.0, -10.0], [15.0, 1.05], [-15.0, 1.05]])
    c, s = math.cos(theta), math.sin(theta)
    local = (world - [x, y]) @ np.array([[c, -s], [s, c]])  # world = R local + t
    pose, rms = fit_pose(local, world)
    assert (pose.x, pose.y) == pytest.approx((x, y), abs=1e-9)
    assert wrap(pose.theta - theta) == pytest.approx(0.0, abs=1e-9)
    assert rms < 1e-9


def test_fit_needs_two_points() -> None:
    with pytest.raises(ValueError):
        fit_pose(np.zeros((1, 2)), np.zeros((1, 2)))


def test_right_team_sees_the_field_turned() -> None:
    left, right = landmarks(field(), "left"), landmarks(field(), "right")
    np.testing.assert_allclose(right["G1L"][:2], -left["G1L"][:2])
    assert left["G1R"][0] == pytest.approx(field().half_length)


def _see(pose: Pose2D, names: tuple[str, ...], ball: tuple[float, float] | None = None, t: float = 0.0) -> str:
    """A perception message with the landmarks as an upright robot at ``pose`` sees them
    (head straight, camera 0.155 m above a torso centre at 0.385 m; no noise)."""
    cam = np.array([pose.x, pose.y, 0.385 + CAMERA_Z])
    marks = landmarks(field(), "left")
    items = []
    points = [(n, marks[n]) for n in names] + ([("B", np.array([*ball, 0.042]))] if ball else [])
    for n, p in points:
        d = p - cam
        bearing = wrap(math.atan2(d[1], d[0]) - pose.theta)
        dist = float(np.linalg.norm(d))
        elev = math.asin(d[2] / dist)
        items.append(f"({n} (pol {dist:.2f} {math.degrees(bearing):.2f} {math.degrees(elev):.2f}))")
    return (f"(time (now {t:.2f}))(GS (t {t:.2f}) (pm BeforeKickOff))(GYR (n torso) (rt 0.00 0.00 0.00))"
            f"(ACC (n torso) (a 0.00 0.00 9.81))(HJ (n hj1) (ax 0.00))(HJ (n hj2) (ax 0.00))"
            f"(See {' '.join(items)})")


def test_filter_converges_and_follows_a_beam() -> None:
    loc = Localisation(field())
    here = Pose2D(-3.0, 2.0, math.radians(20.0))
    for k in range(5):
        loc.update(parse_perception(_see(here, ("F1R", "F2R", "G1R", "G2R"), t=0.02 * k).encode()))
    est = loc.pose
    assert est is not None
    assert math.hypot(est.x - here.x, est.y - here.y) < 0.1
    assert abs(wrap(est.theta - here.theta)) < math.radians(1.0)
    there = Pose2D(8.0, -5.0, math.radians(-150.0))  # beamed: every fit is far from the estimate
    for k in range(3):
        loc.update(parse_perception(_see(there, ("F1L", "F2L", "G1L", "G2L"), t=1.0 + 0.02 * k).encode()))
    est = loc.pose
    assert est is not None and math.hypot(est.x - there.x, est.y - there.y) < 0.1


def test_ball_in_field_coordinates() -> None:
    loc = Localisation(field())
    here = Pose2D(0.0, 0.0, math.radians(90.0))
    for k in range(4):
        loc.update(parse_perception(_see(here, ("F1R", "F1L", "G1R", "G1L"), ball=(1.0, 3.0), t=0.02 * k).encode()))
    b = loc.ball.position
    assert b is not None and math.hypot(b[0] - 1.0, b[1] - 3.0) < 0.1


def test_localisation_error_while_walking(server: ServerUnderTest) -> None:
    """Walking (0.3 m/s, turning 0.2 rad/s) with the head straight: the estimate against the
    monitor's torso pose at every vision cycle of the walk (goal ≤ 0.3 m and ≤ 10° median)."""
    pos: list[float] = []
    heading: list[float] = []

    def score(world: World, truth: Truth) -> None:
        p, est = world.p, world.localisation.pose
        a = truth.latest.agent(truth.side, truth.unum) if truth.latest is not None else None
        if p.vision is None or est is None or a is None or world.cycles < 120:  # walking by then
            return
        x, y, _ = a.position
        pos.append(math.hypot(est.x - x, est.y - y))
        heading.append(abs(math.degrees(wrap(est.theta - math.radians(a.heading_deg)))))

    r = run_walk(WalkSpec(vx=0.3, omega=0.2, seconds=8.0), *server.addr, observers=[score])
    assert not r.fell
    assert len(pos) > 100
    print(f"\nlocalisation on {server.kind}: position median {statistics.median(pos):.3f} m "
          f"(max {max(pos):.2f}), heading median {statistics.median(heading):.2f}° (max {max(heading):.1f})")
    assert statistics.median(pos) <= 0.3
    assert statistics.median(heading) <= 10.0
