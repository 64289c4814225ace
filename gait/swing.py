"""Swing-foot trajectories: smooth lift-off and touch-down, yaw interpolation (issue item 3).

Horizontal position and yaw follow the minimum-jerk profile s(τ) = 10τ³ - 15τ⁴ + 6τ⁵ (zero
velocity and acceleration at both ends); the height follows h(τ) = H · 64 τ³ (1 - τ)³ (peak H at
τ = 1/2, zero velocity and acceleration at lift-off and touch-down).
"""

from __future__ import annotations

import math

from gait.pose import Pose


def min_jerk(tau: float) -> float:
    """s(τ) in [0, 1] with zero first and second derivatives at τ = 0 and τ = 1."""
    if tau <= 0.0:
        return 0.0
    if tau >= 1.0:
        return 1.0
    return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))


def cruise(tau: float, ramp: float) -> float:
    """s(τ) in [0, 1]: velocity rising as (1 − cos) over ``ramp``, constant, then falling.

    Zero velocity and acceleration at both ends like :func:`min_jerk`, but a peak velocity of
    1/(1 − ramp) times the mean instead of 1.875: with ``ramp`` = 0.25 the swing leg's joints need
    29 % less speed, which is what limits the walking speed of the simulated NAO (6.14 rad/s).
    """
    if not 0.0 < ramp <= 0.5:
        raise ValueError(f"ramp must be in (0, 0.5], got {ramp!r}")
    if tau <= 0.0:
        return 0.0
    if tau >= 1.0:
        return 1.0
    if tau > 0.5:
        return 1.0 - cruise(1.0 - tau, ramp)
    v = 1.0 / (1.0 - ramp)
    if tau < ramp:
        return 0.5 * v * (tau - ramp / math.pi * math.sin(math.pi * tau / ramp))
    return v * (0.5 * ramp + tau - ramp)


def lift(tau: float) -> float:
    """Normalised height 64 τ³ (1 - τ)³: 0 at both ends, 1 at τ = 1/2."""
    if tau <= 0.0 or tau >= 1.0:
        return 0.0
    w = tau * (1.0 - tau)
    return 64.0 * w * w * w


def wrap_angle(a: float) -> float:
    """Angle in (-π, π]."""
    return math.atan2(math.sin(a), math.cos(a))


def swing_pose(start: Pose, end: Pose, tau: float, height: float,
               ramp: float = 0.0) -> tuple[float, float, float, float]:
    """Swing foot (x, y, z, yaw) at normalised time τ from ``start`` to ``end`` (world frame).

    The foot follows the rigid motion from ``start`` to ``end`` as a rotation about its fixed
    point (a straight line when the yaw does not change): for the paper's turn steps that is the
    rotation about the centre 1 cm behind the ankles (section 5), which keeps the heels apart.
    In complex numbers, p(s) = a + k(s) (b - a) with k(s) = (1 - e^{isΔ}) / (1 - e^{iΔ})
    = sin(sΔ/2) / sin(Δ/2) e^{i(s-1)Δ/2}, s = s(τ) the minimum-jerk profile, Δ the yaw change
    (the short way round); z is the sole height above the ground. ``ramp`` > 0 uses the
    :func:`cruise` profile instead of the minimum-jerk one.
    """
    s = cruise(tau, ramp) if ramp > 0.0 else min_jerk(tau)
    dyaw = wrap_angle(end.yaw - start.yaw)
    dx, dy = end.x - start.x, end.y - start.y
    if abs(dyaw) < 1e-9:
        kx, ky = s, 0.0
    else:
        m = math.sin(0.5 * s * dyaw) / math.sin(0.5 * dyaw)
        ph = 0.5 * (s - 1.0) * dyaw
        kx, ky = m * math.cos(ph), m * math.sin(ph)
    return (start.x + kx * dx - ky * dy, start.y + kx * dy + ky * dx, height * lift(tau),
            start.yaw + s * dyaw)
