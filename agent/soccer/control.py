"""Where to go and how: targets on the field (line-up behind the ball, the keeper's spot) and the
go-to-point controller that turns them into an omnidirectional walk command each cycle.

Plain math on team-frame poses (x toward the opponents' goal, y left, heading θ in rad); the
command is in the robot frame (vx forward, vy left in m/s, ω counter-clockwise in rad/s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from agent.soccer.settings import SoccerSettings
from agent.world.localisation import Pose2D, wrap
from gait import Command, GaitConfig
from gait.footsteps import command_norm

#: Share of the gait's limit ellipse a command may use (room for rounding).
LIMIT_SHARE = 0.95


@dataclass(frozen=True, slots=True)
class Target:
    """A point to walk to (m) and, if given, the heading to arrive with (rad)."""

    x: float
    y: float
    heading: float | None = None


def to_robot(pose: Pose2D, x: float, y: float) -> tuple[float, float]:
    """Field point (x, y) in the robot frame of ``pose`` (forward, left)."""
    dx, dy = x - pose.x, y - pose.y
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    return c * dx + s * dy, -s * dx + c * dy


def fit_limits(cfg: GaitConfig, vx: float, vy: float, omega: float) -> tuple[float, float, float]:
    """The command scaled into :data:`LIMIT_SHARE` of the gait's limit ellipse (direction kept)."""
    vals = (vx, vy, omega)
    if not all(math.isfinite(v) for v in vals):
        raise ValueError(f"walk command must be finite, got {vals}")
    n = command_norm(cfg, Command(vx, vy, omega))
    k = 1.0 if n <= LIMIT_SHARE else LIMIT_SHARE / n
    return vx * k, vy * k, omega * k


def goto_command(pose: Pose2D, target: Target, speed: float, s: SoccerSettings,
                 cfg: GaitConfig) -> tuple[float, float, float]:
    """(vx, vy, ω) toward ``target``: turn toward it (or, once close, to its heading), walk faster
    the better it is faced, slow down within ``slow_radius``; zero once arrived and turned."""
    fx, fy = to_robot(pose, target.x, target.y)
    dist = math.hypot(fx, fy)
    near = dist < s.slow_radius
    if target.heading is not None and near:
        want = target.heading
    elif dist > s.arrive_radius:
        want = pose.theta + math.atan2(fy, fx)
    else:
        want = pose.theta if target.heading is None else target.heading
    err = wrap(want - pose.theta)
    omega = max(-cfg.omega_max, min(cfg.omega_max, s.turn_gain * err))
    if dist <= s.arrive_radius:
        vx = vy = 0.0
    else:
        v = speed * min(1.0, dist / s.slow_radius)
        if abs(err) > s.walk_heading and not near:
            v *= 0.2  # turn (almost) on the spot first
        vx, vy = v * fx / dist, v * fy / dist
        vy = max(-cfg.vy_max, min(cfg.vy_max, vy))
        vx = max(cfg.vx_min, min(cfg.vx_max, vx))
    if abs(omega) < 0.05 and vx == 0.0 and vy == 0.0:
        omega = 0.0
    return fit_limits(cfg, vx, vy, omega)


def lineup_target(ball: tuple[float, float], goal: tuple[float, float], behind: float) -> Target:
    """The point ``behind`` metres behind the ball on the goal→ball line, facing the goal."""
    gx, gy = goal[0] - ball[0], goal[1] - ball[1]
    d = math.hypot(gx, gy)
    if d < 1e-6:
        return Target(ball[0] - behind, ball[1], 0.0)
    ux, uy = gx / d, gy / d
    return Target(ball[0] - behind * ux, ball[1] - behind * uy, math.atan2(uy, ux))


def keeper_target(ball: tuple[float, float] | None, line_x: float, max_y: float,
                  own_goal: tuple[float, float]) -> Target:
    """The keeper's spot on its line between the ball and the own goal's centre, facing the ball."""
    if ball is None:
        return Target(line_x, 0.0, 0.0)
    bx, by = ball
    gx, gy = own_goal
    if bx - gx > 1e-6:  # where the ball→goal line crosses the keeper's line
        y = gy + (by - gy) * (line_x - gx) / (bx - gx)
    else:
        y = by
    y = max(-max_y, min(max_y, y))
    return Target(line_x, y, math.atan2(by - y, bx - line_x))
