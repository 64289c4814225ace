"""Gait parameters in one frozen value, plus the robot facts the gait reads from ``config``.

Robot geometry comes from ``naohip.LegModel`` presets (hip width, leg length) and from
``config.nao_model()`` (body masses for the CoM offset, sole size for the support polygon).
Everything here is SI: metres, seconds, radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from typing import Literal

import config
from config.ranges import GAIT as RANGES
from gait.errors import GaitError


@dataclass(frozen=True, slots=True)
class GaitConfig:
    """Every tunable of the walk generator (paper section 5 values by default).

    Timing: ``step_duration`` is one whole step (double + single support, 0.24 s in section 5);
    ``double_support_ratio`` is the share of it spent in double support while the ZMP moves to
    the new stance foot. ``sway_duration`` is the ZMP shift from the centre onto the first stance
    foot before the first step and back to the centre after the last one (the "outward-inward hip
    sway" of section 5). ``lead_in`` / ``settle`` are quiet standing before and after.

    Preview control (Kajita 2003): cart-table with CoM height ``com_height`` (None: trunk height
    plus the mass model's CoM offset), internal step ``dt`` (a divisor of ``cycle``), horizon
    ``preview_horizon``, weights ``qe`` (ZMP error) and ``r`` (jerk).

    Geometry: ``trunk_height`` = trunk origin above the ground (None: straight-leg height minus
    ``leg_bend``); ``foot_separation`` = lateral distance of the ankles when standing (None:
    2 H_y of the leg model); ``zmp_offset_x`` = ZMP reference point ahead of the ankle in the foot
    frame (None: centre of the sole from ``config``) and ``zmp_inward`` toward the other foot;
    ``com_model``: ``"mass"`` puts the CoM at the mass-weighted offset of the NAO bodies (upper
    body pitching with η, legs hanging), ``"trunk"`` at the trunk origin.

    Swing: ``step_height`` is the lift; ``swing_ramp`` = 0 moves the foot on a minimum-jerk
    profile, ``swing_ramp`` in (0, 0.5] on :func:`gait.swing.cruise` (lower peak joint speeds).

    Omnidirectional limits: a command needs (vx/vx_lim)² + (vy/vy_max)² + (ω/omega_max)² <= 1
    with vx_lim = ``vx_max`` forward, -``vx_min`` backward; speeds change at most by
    ``accel_x``/``accel_y``/``accel_omega`` per second. Turning steps rotate about
    ``turn_center_x`` (ahead of the middle of the ankles; section 5: 1 cm behind) and swing
    targets move outward until the soles keep ``min_foot_gap`` (heel clearance). A new command or
    a stop takes effect after the step in progress and ``committed_steps`` more (the preview
    controller needs notice). Trunk pitch η must stay in ``[pitch_min, pitch_max]`` (a backward
    lean makes side steps need θ1 > 0, beyond the rcss limit of 1°, hence pitch_min = 0).

    Trunk yaw fixed point (coupled mode, see :mod:`gait.walk`): ``fixed_point_tol`` (rad) and
    ``fixed_point_max_iter``.

    The tunables' ranges are those of :data:`config.ranges.GAIT` (shared with the settings
    loader); the checks here add what a range cannot say (dt divides the cycle, single support
    lasts a cycle, pitch_min <= 0 <= pitch_max, ...).
    """

    cycle: float = 0.02
    dt: float = 0.005
    step_duration: float = 0.24
    double_support_ratio: float = 0.2
    sway_duration: float = 0.24
    lead_in: float = 0.6
    settle: float = 0.8
    step_height: float = 0.02
    swing_ramp: float = 0.0
    trunk_height: float | None = None
    leg_bend: float = 0.04
    com_height: float | None = None
    com_model: Literal["mass", "trunk"] = "mass"
    zmp_offset_x: float | None = None
    zmp_inward: float = 0.0
    foot_separation: float | None = None
    preview_horizon: float = 1.0
    qe: float = 1.0
    r: float = 1e-6
    gravity: float = 9.81
    vx_max: float = 0.3
    vx_min: float = -0.15
    vy_max: float = 0.15
    omega_max: float = math.radians(90.0)
    accel_x: float = 1.0
    accel_y: float = 0.6
    accel_omega: float = math.radians(360.0)
    turn_center_x: float = -0.01
    committed_steps: int = 2
    min_foot_gap: float = 0.005
    pitch_min: float = 0.0
    pitch_max: float = math.radians(20.0)
    fixed_point_tol: float = 1e-12
    fixed_point_max_iter: int = 30

    def __post_init__(self) -> None:
        for name, (lo, hi) in RANGES.items():  # the tunables' ranges (config.ranges, shared)
            v = getattr(self, name)
            if not (math.isfinite(v) and lo <= v <= hi):
                raise GaitError(f"GaitConfig.{name} = {v!r} is out of range [{lo:g}, {hi:g}] (config.ranges)")
        positive = ("cycle", "dt", "step_duration", "sway_duration", "preview_horizon", "qe", "r",
                    "gravity", "accel_x", "accel_y", "accel_omega")
        for name in positive:
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise GaitError(f"GaitConfig.{name} must be a positive number, got {v!r}")
        for name in ("lead_in", "settle", "step_height", "leg_bend", "vx_max", "vy_max",
                     "omega_max", "min_foot_gap"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise GaitError(f"GaitConfig.{name} must be >= 0, got {v!r}")
        if not (isinstance(self.committed_steps, int) and self.committed_steps >= 0):
            raise GaitError(f"GaitConfig.committed_steps must be an int >= 0, got {self.committed_steps!r}")
        if not (self.vx_min <= 0):
            raise GaitError(f"GaitConfig.vx_min must be <= 0, got {self.vx_min!r}")
        n = self.cycle / self.dt
        if abs(n - round(n)) > 1e-9 or round(n) < 1:
            raise GaitError(f"GaitConfig.dt={self.dt} must divide cycle={self.cycle}")
        if not 0.0 < self.double_support_ratio < 1.0:
            raise GaitError("GaitConfig.double_support_ratio must be in (0, 1), "
                            f"got {self.double_support_ratio!r}")
        if (1.0 - self.double_support_ratio) * self.step_duration < self.cycle:
            raise GaitError("GaitConfig: single support must last at least one cycle")
        if not (self.swing_ramp == 0.0 or 0.0 < self.swing_ramp <= 0.5):
            raise GaitError(f"GaitConfig.swing_ramp must be 0 (minimum jerk) or in (0, 0.5], got {self.swing_ramp!r}")
        if self.com_model not in ("mass", "trunk"):
            raise GaitError(f"GaitConfig.com_model must be 'mass' or 'trunk', not {self.com_model!r}")
        if not self.pitch_min <= 0.0 <= self.pitch_max:
            raise GaitError("GaitConfig needs pitch_min <= 0 <= pitch_max")
        for name in ("trunk_height", "com_height", "foot_separation"):
            v = getattr(self, name)
            if v is not None and not (math.isfinite(v) and v > 0):
                raise GaitError(f"GaitConfig.{name} must be None or positive, got {v!r}")

    @property
    def substeps(self) -> int:
        """Internal preview-control steps per cycle."""
        return round(self.cycle / self.dt)

    @property
    def double_support(self) -> float:
        """Double-support time of one step (s)."""
        return self.double_support_ratio * self.step_duration


@dataclass(frozen=True, slots=True)
class SoleGeometry:
    """Sole rectangle around the ankle point, foot frame (x forward), from ``config``."""

    behind: float
    ahead: float
    width: float

    @property
    def centre_x(self) -> float:
        """Sole centre ahead of the ankle."""
        return 0.5 * (self.ahead - self.behind)


def _robot_type(model_name: str) -> int:
    if model_name.startswith("rcss") and model_name[4:].isdigit():
        return int(model_name[4:])
    return 0  # the paper's 3D-SSL leg is rcssserver3d type 0; SPL: same foot and masses


@cache
def sole_geometry(model_name: str) -> SoleGeometry:
    """Sole size of the robot type behind a leg model (type 0 for "3dssl"/"spl")."""
    g = config.nao_model()["types"][str(_robot_type(model_name))]["dhkk_leg_geometry"]
    return SoleGeometry(float(g["sole_behind_ankle"]), float(g["sole_ahead_of_ankle"]),
                        float(g["sole_width"]))


@dataclass(frozen=True, slots=True)
class MassModel:
    """Zero-pose CoM split into the upper body (turns with the trunk) and legs (stay vertical).

    Offsets are in the trunk frame TCF (x forward, y left, z up) from the trunk origin.
    """

    upper_fraction: float
    upper: tuple[float, float, float]
    legs: tuple[float, float, float]

    def offset(self, pitch: float) -> tuple[float, float, float]:
        """CoM minus trunk origin in the trunk's yaw frame for trunk pitch η (forward > 0)."""
        c, s = math.cos(pitch), math.sin(pitch)
        ux, uy, uz = self.upper
        lx, ly, lz = self.legs
        f = self.upper_fraction
        # R_y(η) applied to the upper-body offset (η > 0 tips +x down)
        return (f * (c * ux + s * uz) + (1 - f) * lx, f * uy + (1 - f) * ly,
                f * (-s * ux + c * uz) + (1 - f) * lz)


_LEG_PREFIXES = ("rhip", "lhip", "rthigh", "lthigh", "rshank", "lshank", "rankle", "lankle",
                 "rfoot", "lfoot", "rtoe", "ltoe")


@cache
def mass_model(model_name: str) -> MassModel:
    """Mass model of the robot type behind a leg model, from ``config.nao_model()`` bodies."""
    bodies = config.nao_model()["types"][str(_robot_type(model_name))]["bodies"]
    sums = {"upper": [0.0, 0.0, 0.0, 0.0], "legs": [0.0, 0.0, 0.0, 0.0]}
    for b in bodies:
        key = "legs" if b["name"].startswith(_LEG_PREFIXES) else "upper"
        m = float(b["mass"])
        px, py, pz = (float(v) for v in b["position"])  # server frame: x right, y forward
        acc = sums[key]
        acc[0] += m
        acc[1] += m * py  # TCF x = forward
        acc[2] += -m * px  # TCF y = left
        acc[3] += m * pz
    mu, ml = sums["upper"][0], sums["legs"][0]

    def centre(acc: list[float]) -> tuple[float, float, float]:
        return (acc[1] / acc[0], acc[2] / acc[0], acc[3] / acc[0])

    return MassModel(mu / (mu + ml), centre(sums["upper"]), centre(sums["legs"]))
