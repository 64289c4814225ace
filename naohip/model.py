"""Leg models: the paper's offsets (Fig. 3), joint limits, and the DHKK parameters of Table 1."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import config
from naohip.axes import Side, axis_signs, xi


@dataclass(frozen=True, slots=True)
class DHKKRow:
    """One line of Table 1: F_{i-1} -> F_i is D_x(a) R_x(alpha) D_z(d) R_z(theta*) (eq. 1)."""

    name: str
    a: float
    alpha: float
    d: float
    theta_offset: float  # θ*_i = θ_i + theta_offset (θ_i = 0 for the dummy frames s and e)
    joint: int | None  # 0..5 for θ1..θ6, None for the dummy frames


Limits = tuple[tuple[float, float], ...]


@dataclass(frozen=True, slots=True)
class LegModel:
    """NAO leg geometry in the paper's terms (metres) plus joint limits (radians, paper convention).

    ``ankle_offset`` is our extension of the paper: the distance by which the ankle-pitch axis lies
    above the ankle-roll axis (0 in the paper, 5 mm in rcssserver3d). ``Fz`` stays the height of the
    ankle-pitch axis above the sole, so the roll axis is ``Fz - ankle_offset`` above it.
    """

    name: str
    Hz: float  # H_z^o: trunk origin -> hip point, vertical
    Hy: float  # H_y^o: lateral hip offset
    Hx: float  # H_x^o: hip point behind the trunk origin
    Kx: float  # K_x^o: knee axis behind the trunk origin
    Lf: float  # L_f: femur, vertical hip -> knee
    Lt: float  # L_t: tibia, knee -> ankle pitch
    Fz: float  # F_z^h: ankle pitch axis -> sole
    limits_right: Limits
    limits_left: Limits
    ankle_offset: float = 0.0

    def __post_init__(self) -> None:
        for f in ("Hz", "Hy", "Hx", "Kx", "Lf", "Lt", "Fz", "ankle_offset"):
            v = getattr(self, f)
            if not math.isfinite(v):
                raise ValueError(f"LegModel.{f} must be finite, got {v!r}")
        if self.Lf <= 0 or self.Lt <= 0 or self.Fz <= self.ankle_offset or self.ankle_offset < 0:
            raise ValueError("LegModel needs Lf > 0, Lt > 0 and Fz > ankle_offset >= 0")
        for lims in (self.limits_right, self.limits_left):
            if len(lims) != 6 or any(lo > hi for lo, hi in lims):
                raise ValueError("LegModel limits need six (low, high) pairs with low <= high")

    # Table 1 footnotes (a), (b)
    @property
    def r(self) -> float:
        """r = (H_x^o - K_x^o) / L_f: slope of the femur in the reference pose."""
        return (self.Hx - self.Kx) / self.Lf

    @property
    def delta(self) -> float:
        """δ = atan(r): femur inclination in the reference pose."""
        return math.atan(self.r)

    @property
    def femur(self) -> float:
        """Hip-to-knee distance L_f √(1 + r²) (a_4 of Table 1)."""
        return self.Lf * math.sqrt(1.0 + self.r**2)

    @property
    def roll_height(self) -> float:
        """Height of the ankle-roll axis above the sole (= F_z^h in the paper, where e = 0)."""
        return self.Fz - self.ankle_offset

    @property
    def max_reach(self) -> float:
        """Largest hip-to-sole-point distance (stretched knee, ankle pitch in line)."""
        return self.femur + self.Lt + self.Fz

    @property
    def sole_height(self) -> float:
        """Trunk origin above the soles with straight legs (reference pose)."""
        return self.Hz + self.Lf + self.Lt + self.Fz

    def hip(self, side: Side) -> tuple[float, float, float]:
        """Hip point H (all three hip axes meet there) in the trunk frame."""
        return (-self.Hx, -xi(side) * self.Hy, -self.Hz)

    def limits(self, side: Side) -> Limits:
        """Joint limits θ1..θ6 (radians, paper convention) of one leg."""
        return self.limits_right if xi(side) == 1 else self.limits_left

    def dhkk(self, side: Side) -> tuple[DHKKRow, ...]:
        """Table 1 computed from the offsets (plus a_6 = ankle_offset, our extension)."""
        x = xi(side)
        pi = math.pi
        return (
            DHKKRow("s", 0.0, 0.0, -(self.Hz - self.Hy), pi, None),
            DHKKRow("1", self.Hx, pi / 4 * (2 - x), -x * math.sqrt(2) * self.Hy, -pi / 2, 0),
            DHKKRow("2", 0.0, pi / 2, 0.0, x * 3 * pi / 4, 1),
            DHKKRow("3", 0.0, pi / 2, 0.0, pi - self.delta, 2),
            DHKKRow("4", self.femur, 0.0, 0.0, self.delta, 3),
            DHKKRow("5", self.Lt, 0.0, 0.0, 0.0, 4),
            DHKKRow("6", self.ankle_offset, pi / 2, 0.0, -pi / 2, 5),
            DHKKRow("e", 0.0, pi / 2, -self.roll_height, pi / 2, None),
        )

    @staticmethod
    def preset(name: str) -> LegModel:
        """``"3dssl"`` and ``"spl"`` (Fig. 3) or ``"rcss0"`` .. ``"rcss4"`` (rcssserver3d types)."""
        if name in ("3dssl", "spl"):
            return _paper_model(name)
        if name.startswith("rcss") and name[4:] in ("0", "1", "2", "3", "4"):
            return rcss_model(int(name[4:]))
        raise ValueError(f"unknown leg model preset {name!r}; known: {', '.join(PRESETS)}")


PRESETS = ("3dssl", "spl", "rcss0", "rcss1", "rcss2", "rcss3", "rcss4")


def _deg(pairs: tuple[tuple[float, float], ...]) -> Limits:
    return tuple((math.radians(lo), math.radians(hi)) for lo, hi in pairs)


def _server_limits(robot_type: int) -> tuple[Limits, Limits]:
    """rcssserver3d's leg limits expressed in the paper's convention (θ = sign · server angle)."""
    joints = {j["perceptor"]: j for j in config.nao_model()["types"][str(robot_type)]["joints"]}
    out = []
    for prefix, side in (("rlj", "right"), ("llj", "left")):
        signs = axis_signs(side, robot_type)
        lims = []
        for i in range(6):
            lo, hi = (math.radians(v) * signs[i] for v in joints[f"{prefix}{i + 1}"]["limits_deg"])
            lims.append((min(lo, hi), max(lo, hi)))
        out.append(tuple(lims))
    return out[0], out[1]


def rcss_model(robot_type: int) -> LegModel:
    """Leg model of rcssserver3d robot type 0..4, derived from the joint anchors in config."""
    if robot_type not in (0, 1, 2, 3, 4):
        raise ValueError(f"robot type must be 0..4, not {robot_type!r}")
    return _rcss_cache(robot_type)


def _mm(v: float) -> float:
    """Drop the float noise of differences of anchors (config holds 7 decimals, metres)."""
    return round(v, 9)


@cache
def _rcss_cache(robot_type: int) -> LegModel:
    t = config.nao_model()["types"][str(robot_type)]
    a = {j["perceptor"]: j["anchor"] for j in t["joints"]}  # server frame: x right, y fwd
    foot = next(b for b in t["bodies"] if b["name"] == "rfoot")
    sole_z = foot["position"][2] - foot["size"]["z"] / 2
    hip, knee, pitch, roll = a["rlj1"], a["rlj4"], a["rlj5"], a["rlj6"]
    if abs(knee[1] - pitch[1]) > 1e-9:  # (lj6 may slide along its own axis, y)
        raise ValueError("config: the shank must be vertical (knee and ankle at equal y)")
    right, left = _server_limits(robot_type)
    return LegModel(
        name=f"rcss{robot_type}",
        Hz=_mm(-hip[2]),
        Hy=_mm(hip[0]),
        Hx=_mm(-hip[1]),
        Kx=_mm(-knee[1]),
        Lf=_mm(hip[2] - knee[2]),
        Lt=_mm(knee[2] - pitch[2]),
        Fz=_mm(pitch[2] - sole_z),
        limits_right=right,
        limits_left=left,
        ankle_offset=_mm(pitch[2] - roll[2]),
    )


# Fig. 3. The 3D-SSL leg takes rcssserver3d type 0's limits (the robot the paper simulated); the
# SPL leg takes the NAO H25 limits of Aldebaran's documentation, whose joint axes agree with the
# paper's for θ2..θ6 (roll about +x, pitch about +y) and for θ1 (HipYawPitch).
@cache
def _paper_model(name: str) -> LegModel:
    if name == "3dssl":
        r0, l0 = _server_limits(0)
        return LegModel("3dssl", 0.115, 0.055, 0.010, 0.005, 0.120, 0.100, 0.050, r0, l0)
    spl_r = _deg(((-65.62, 42.44), (-45.29, 21.74), (-88.0, 27.73), (-5.29, 121.04),
                  (-68.15, 52.86), (-44.06, 22.80)))
    spl_l = _deg(((-65.62, 42.44), (-21.74, 45.29), (-88.0, 27.73), (-5.29, 121.04),
                  (-68.15, 52.86), (-22.79, 44.06)))
    return LegModel("spl", 0.085, 0.050, 0.0, 0.0, 0.100, 0.103, 0.045, spl_r, spl_l)
