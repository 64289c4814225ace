"""Footstep planning: the paper's scripted walks (section 5) and an omnidirectional planner.

A walk is a contiguous list of :class:`Phase` values. In phase i the ZMP reference moves linearly
from phase i-1's target to ``zmp`` during [t0, t1) (double support) and stays there during
[t1, t2); a swing foot, if any, travels from ``swing_from`` to ``swing_to`` during [t1, t2).
The last phase of a finished walk has t2 = inf (standing).

World frame: origin on the ground between the ankles at the start, x forward, y left, z up.
Foot poses are the sole point under the ankle (the paper's D_0 point) and the foot yaw.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Literal

from gait.config import GaitConfig
from gait.errors import GaitError, LimitError
from gait.pose import Pose
from gait.swing import swing_pose

Side = Literal["right", "left"]
PaperWalk = Literal["forward", "sideways", "turn"]
PAPER_WALKS: tuple[str, ...] = ("forward", "sideways", "turn")
INF = math.inf



ORIGIN = Pose(0.0, 0.0, 0.0)


@dataclass(frozen=True, slots=True)
class Footstep:
    """One planned step: ``side`` lifts at ``t_lift`` and lands on ``pose`` at ``t_land``."""

    side: Side
    pose: Pose
    t_lift: float
    t_land: float


@dataclass(frozen=True, slots=True)
class Phase:
    """A ZMP transition + hold, optionally with one foot swinging during the hold."""

    t0: float
    t1: float
    t2: float
    zmp: tuple[float, float]
    swing: Side | None = None
    swing_from: Pose | None = None
    swing_to: Pose | None = None
    height: float = 0.0
    kind: str = "step"  # "stand", "sway", "step", "stop"


@dataclass(frozen=True, slots=True)
class Geometry:
    """Resolved stance geometry: ankle separation and ZMP point ahead of the ankle."""

    separation: float
    zmp_offset_x: float
    zmp_inward: float = 0.0
    sole: tuple[float, float, float] | None = None  # (behind, ahead, width) around the ankle

    def sole_gap(self, a: Pose, b: Pose) -> float:
        """Gap between two sole rectangles (separating-axis test; < 0: they overlap, inf: no
        sole size known)."""
        if self.sole is None:
            return INF
        return _rect_gap(self.sole, (a.x, a.y, a.yaw), (b.x, b.y, b.yaw))

    def zmp_point(self, foot: Pose, side: Side) -> tuple[float, float]:
        """ZMP reference point of a single-support foot (``zmp_inward`` toward the other foot)."""
        return foot.point(self.zmp_offset_x, self.zmp_inward if side == "right" else
                          -self.zmp_inward)

    def centre(self, right: Pose, left: Pose) -> tuple[float, float]:
        """ZMP reference for standing on both feet: midway between the feet's ZMP points."""
        a, b = self.zmp_point(right, "right"), self.zmp_point(left, "left")
        return (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]))

    def feet(self, frame: Pose) -> tuple[Pose, Pose]:
        """Nominal (right, left) foot poses of a walk frame (middle of the ankles)."""
        h = 0.5 * self.separation
        return frame.compose(0.0, -h), frame.compose(0.0, h)


@dataclass(frozen=True, slots=True)
class WalkPlan:
    """A complete scripted walk: start feet, phases (last one standing) and its end time."""

    name: str
    start_right: Pose
    start_left: Pose
    phases: tuple[Phase, ...]
    end_time: float

    @property
    def footsteps(self) -> tuple[Footstep, ...]:
        """The steps of the plan in order."""
        return tuple(Footstep(p.swing, p.swing_to, p.t1, p.t2) for p in self.phases
                     if p.swing is not None and p.swing_to is not None)

    def final_feet(self) -> tuple[Pose, Pose]:
        """(right, left) foot poses after the last step."""
        right, left = self.start_right, self.start_left
        for s in self.footsteps:
            if s.side == "right":
                right = s.pose
            else:
                left = s.pose
        return right, left


def _rect_gap(sole: tuple[float, float, float], a: tuple[float, float, float],
              b: tuple[float, float, float]) -> float:
    """Separating-axis gap of two sole rectangles of ankles a, b = (x, y, yaw) (< 0: overlap)."""
    behind, ahead, width = sole
    half_l, half_w, cx = 0.5 * (ahead + behind), 0.5 * width, 0.5 * (ahead - behind)
    ca, sa, cb, sb = math.cos(a[2]), math.sin(a[2]), math.cos(b[2]), math.sin(b[2])
    dx = b[0] + cb * cx - a[0] - ca * cx
    dy = b[1] + sb * cx - a[1] - sa * cx
    c = abs(ca * cb + sa * sb)  # |cos Δ|
    s = abs(ca * sb - sa * cb)  # |sin Δ|
    rl = half_l + half_l * c + half_w * s  # extents along a long axis
    rw = half_w + half_l * s + half_w * c  # along a short axis
    return max(abs(dx * ca + dy * sa) - rl, abs(-dx * sa + dy * ca) - rw,
               abs(dx * cb + dy * sb) - rl, abs(-dx * sb + dy * cb) - rw)


def _other(side: Side) -> Side:
    return "left" if side == "right" else "right"


def phases_from_steps(cfg: GaitConfig, geo: Geometry, right: Pose, left: Pose,
                      steps: list[tuple[Side, Pose]], t_start: float = 0.0) -> list[Phase]:
    """Phases of a walk from standing: lead-in, sway onto the first stance foot, the steps, an
    outward sway onto the last landed foot and back to the centre (section 5), then standing."""
    T, ds = cfg.step_duration, cfg.double_support
    centre = geo.centre(right, left)
    t = t_start + cfg.lead_in
    out = [Phase(t_start, t_start, t, centre, kind="stand")]
    feet = {"right": right, "left": left}
    for i, (side, target) in enumerate(steps):
        stance = feet[_other(side)]
        dsi = cfg.sway_duration if i == 0 else ds
        t1 = t + dsi
        t2 = t1 + T - ds
        out.append(Phase(t, t1, t2, geo.zmp_point(stance, _other(side)), side, feet[side], target,
                         cfg.step_height, "sway" if i == 0 else "step"))
        feet[side] = target
        t = t2
    if steps:
        last = feet[steps[-1][0]]
        out.append(Phase(t, t + ds, t + T, geo.zmp_point(last, steps[-1][0]), kind="stop"))
        t += T
    c = geo.centre(feet["right"], feet["left"])
    out.append(Phase(t, t + cfg.sway_duration, INF, c, kind="stand"))
    return out


def paper_steps(name: str, geo: Geometry) -> tuple[Pose, Pose, list[tuple[Side, Pose]]]:
    """Start feet and steps of the section 5 walks (forward 0.1 m, sideways 0.1 m, turn 60°)."""
    h = 0.5 * geo.separation
    right, left = Pose(0.0, -h, 0.0), Pose(0.0, h, 0.0)
    if name == "forward":
        steps: list[tuple[Side, Pose]] = [("left", Pose(0.05, h, 0.0)),
                                          ("right", Pose(0.10, -h, 0.0)),
                                          ("left", Pose(0.10, h, 0.0))]
    elif name == "sideways":
        steps = [("left", Pose(0.0, h + 0.05, 0.0)), ("right", Pose(0.0, -h + 0.05, 0.0)),
                 ("left", Pose(0.0, h + 0.10, 0.0)), ("right", Pose(0.0, -h + 0.10, 0.0))]
    elif name == "turn":
        c = Pose(-0.01, 0.0, 0.0)  # centre of rotation 1 cm behind the middle of the ankles
        steps = []
        for k in (1, 2):
            a = math.radians(30.0 * k)
            turned = Pose(c.x, c.y, a)
            steps.append(("left", turned.compose(0.01, h)))
            steps.append(("right", turned.compose(0.01, -h)))
    else:
        raise GaitError(f"unknown paper walk {name!r}; known: {', '.join(PAPER_WALKS)}")
    return right, left, steps


def paper_plan(name: str, cfg: GaitConfig, geo: Geometry) -> WalkPlan:
    """The scripted walk ``name`` of section 5 as a :class:`WalkPlan`."""
    right, left, steps = paper_steps(name, geo)
    phases = tuple(phases_from_steps(cfg, geo, right, left, steps))
    return WalkPlan(name, right, left, phases, phases[-1].t1 + cfg.settle)


def rotate_about(pose: Pose, pivot: tuple[float, float], angle: float) -> Pose:
    """``pose`` turned by ``angle`` (rad) about the ground point ``pivot`` (e.g. a footstep
    re-aimed when the robot turned less than planned)."""
    c, s = math.cos(angle), math.sin(angle)
    dx, dy = pose.x - pivot[0], pose.y - pivot[1]
    return Pose(pivot[0] + c * dx - s * dy, pivot[1] + s * dx + c * dy, pose.yaw + angle)


def plan_from_steps(name: str, cfg: GaitConfig, geo: Geometry, right: Pose, left: Pose,
                    steps: list[tuple[Side, Pose]]) -> WalkPlan:
    """A scripted walk from any list of (side, target pose); sides must alternate."""
    for a, b in zip(steps, steps[1:], strict=False):
        if a[0] == b[0]:
            raise GaitError("footstep sides must alternate")
    phases = tuple(phases_from_steps(cfg, geo, right, left, steps))
    return WalkPlan(name, right, left, phases, phases[-1].t1 + cfg.settle)


# --------------------------------------------------------------------------- omnidirectional


@dataclass(frozen=True, slots=True)
class Command:
    """Omnidirectional walk command in the walk frame: vx, vy (m/s), omega (rad/s)."""

    vx: float = 0.0
    vy: float = 0.0
    omega: float = 0.0

    @property
    def is_zero(self) -> bool:
        return self.vx == 0.0 and self.vy == 0.0 and self.omega == 0.0


def command_norm(cfg: GaitConfig, cmd: Command) -> float:
    """Elliptic norm of a command: √((vx/vx_lim)² + (vy/vy_max)² + (ω/ω_max)²), where vx_lim is
    vx_max forward and -vx_min backward; commands need norm <= 1 (combined motions share it)."""
    vx_lim = cfg.vx_max if cmd.vx >= 0 else -cfg.vx_min

    def q(v: float, lim: float) -> float:
        if v == 0.0:
            return 0.0
        return math.inf if lim <= 0 else (v / lim) ** 2

    return math.sqrt(q(cmd.vx, vx_lim) + q(cmd.vy, cfg.vy_max) + q(cmd.omega, cfg.omega_max))


def check_command(cfg: GaitConfig, cmd: Command) -> None:
    """Raise :class:`LimitError` if ``cmd`` is outside the configured speed limits."""
    for name, v in (("vx", cmd.vx), ("vy", cmd.vy), ("omega", cmd.omega)):
        if not math.isfinite(v):
            raise LimitError(f"walk command {name} must be finite, got {v!r}")
    n = command_norm(cfg, cmd)
    if n > 1.0 + 1e-9:
        raise LimitError(
            f"walk command (vx={cmd.vx:.4g} m/s, vy={cmd.vy:.4g} m/s, "
            f"omega={math.degrees(cmd.omega):.4g} deg/s) beyond the limits: "
            f"(vx/{cfg.vx_max if cmd.vx >= 0 else -cfg.vx_min:.4g})² + (vy/{cfg.vy_max:.4g})² + "
            f"(omega/{math.degrees(cfg.omega_max):.4g} deg/s)² = {n * n:.4g} > 1")


@dataclass(frozen=True, slots=True)
class _PlanState:
    """Planner state after a phase: feet, walk frame, speed reached, next swing side."""

    right: Pose
    left: Pose
    frame: Pose
    v: Command
    next_side: Side
    walking: bool


def _ramp(v: float, target: float, dv: float) -> float:
    if target > v + dv:
        return v + dv
    if target < v - dv:
        return v - dv
    return target


def _same(a: Pose, b: Pose) -> bool:
    return abs(a.x - b.x) < 1e-12 and abs(a.y - b.y) < 1e-12 and abs(a.yaw - b.yaw) < 1e-12


class OmniPlanner:
    """Continuous footstep planner for an omnidirectional command (vx, vy, ω).

    A walk frame F (middle of the ankles) advances each step by vx·T forward; lateral motion and
    turning are taken by the leading foot (left for vy > 0 or ω > 0) with 2·vy·T and 2·ω·T and the
    other foot joins, like the paper's sideways and turn walks, so the feet never cross. Turns
    rotate about ``cfg.turn_center_x``. Speeds ramp toward the command within the acceleration
    limits. When the command changes, the phases after the step in progress and
    ``cfg.committed_steps`` more are planned again (the preview controller needs notice);
    :meth:`stop` ramps down, joins the feet and ends with the outward-inward sway of section 5.
    """

    def __init__(self, cfg: GaitConfig, geo: Geometry, start: Pose = ORIGIN) -> None:
        self.cfg = cfg
        self.geo = geo
        right, left = geo.feet(start)
        self.command = Command()
        self.stopping = False
        st = _PlanState(right, left, start, Command(), "left", False)
        self.phases: list[Phase] = [Phase(0.0, 0.0, INF, geo.centre(right, left), kind="stand")]
        self._states: list[_PlanState] = [st]
        self.version = 0
        self.dirty = INF
        self.base = st  # state before phases[0] (phases long finished are forgotten)

    # ---------------------------------------------------------------- commands

    def set_command(self, cmd: Command, now: float) -> None:
        """Validate and apply a new command; phases after ``now`` are re-planned."""
        check_command(self.cfg, cmd)
        if cmd == self.command and not self.stopping:
            return
        self.command = cmd
        self.stopping = False
        self._replan(now)

    def stop(self, now: float) -> None:
        """Come to a clean stop: ramp down, join the feet, sway to the centre, stand."""
        if self.stopping:
            return
        self.stopping = True
        self._replan(now)

    @property
    def standing(self) -> bool:
        """True when the last planned phase is an endless stand."""
        return self.phases[-1].t2 == INF and not self._states[-1].walking

    # ---------------------------------------------------------------- planning

    def _replan(self, now: float) -> None:
        # keep phases that have started; later ones are dropped and planned again
        keep = 1
        while keep < len(self.phases) and self.phases[keep].t0 <= now + 1e-9:
            keep += 1
        # the next committed_steps steps stay as planned: the preview needs notice of changes
        # (a start not yet begun is called off at once by a stop or a zero command)
        extra = 0
        calling_off = self.stopping or self.command.is_zero
        while (keep < len(self.phases) and extra < self.cfg.committed_steps
               and self.phases[keep].kind in ("sway", "step")
               and not (self.phases[keep].kind == "sway" and calling_off)):
            keep += 1
            extra += 1
        if keep < len(self.phases):
            self._touch(self.phases[keep].t0)
            del self.phases[keep:]
            del self._states[keep:]
        last = self.phases[-1]
        if (last.kind == "stand" and last.t2 != INF and last.t2 > now
                and (self.stopping or self.command.is_zero)):
            self._touch(last.t2)
            self.phases[-1] = replace(last, t2=INF)  # start called off before the first sway

    def forget(self, n: int) -> None:
        """Drop the first n (finished) phases; the walk keeps constant memory and cost."""
        if not 0 < n < len(self.phases):
            return
        self.base = self._states[n - 1]
        del self.phases[:n]
        del self._states[:n]

    def _touch(self, t: float) -> None:
        """Record that phases from time t on have changed."""
        self.version += 1
        self.dirty = min(self.dirty, t)

    def take_dirty(self) -> float:
        """Earliest time whose ZMP reference changed since the last call (inf: none)."""
        d, self.dirty = self.dirty, INF
        return d

    def extend(self, now: float, until: float) -> None:
        """Plan phases so that they cover [now, until]."""
        while True:
            last, st = self.phases[-1], self._states[-1]
            if last.t2 == INF:
                if st.walking or self.stopping or self.command.is_zero:
                    return  # standing, nothing requested
                # start walking after a quiet lead-in (the preview sees the sway coming), and
                # not before the ZMP reference has come back to the centre
                t_cut = max(last.t1, now + self.cfg.lead_in)
                self.phases[-1] = replace(last, t2=t_cut)
                self._touch(t_cut)
                continue
            if last.t2 > until:
                return
            self._append(last, st)

    def _clear(self, start: Pose, target: Pose, stance: Pose, outward: float) -> Pose:
        """Move a swing target outward until the soles keep ``cfg.min_foot_gap`` from the stance
        sole half-way and at the target (turning steps bring the heels together; the swing turns
        about the fixed point of its motion, see :func:`gait.swing.swing_pose`). Steps with all
        three yaws equal keep at least the nominal gap and are not checked."""
        geo = self.geo
        if geo.sole is None or (start.yaw == stance.yaw and target.yaw == stance.yaw):
            return target
        need = self.cfg.min_foot_gap
        sole = geo.sole
        st = (stance.x, stance.y, stance.yaw)
        for _ in range(4):
            gap = INF
            for tau in (0.5, 1.0):
                x, y, _, yaw = swing_pose(start, target, tau, 0.0)
                gap = min(gap, _rect_gap(sole, (x, y, yaw), st))
            if gap >= need - 1e-12:
                return target
            target = target.compose(0.0, outward * (need - gap + 1e-4))
        return target

    def _append(self, last: Phase, st: _PlanState) -> None:
        cfg, geo = self.cfg, self.geo
        T, ds = cfg.step_duration, cfg.double_support
        t = last.t2
        target = Command() if self.stopping else self.command
        if not st.walking:
            side: Side
            if target.vy != 0.0:
                side = "left" if target.vy > 0 else "right"
            elif target.omega != 0.0:
                side = "left" if target.omega > 0 else "right"
            else:
                side = "left"
            st = replace(st, next_side=side, walking=True)
            dsi = cfg.sway_duration
            kind = "sway"
        else:
            dsi = ds
            kind = "step"
        v = Command(_ramp(st.v.vx, target.vx, cfg.accel_x * T),
                    _ramp(st.v.vy, target.vy, cfg.accel_y * T),
                    _ramp(st.v.omega, target.omega, cfg.accel_omega * T))
        side = st.next_side
        if (self.stopping and v.is_zero and kind == "step"
                and all(_same(a, b) for a, b in zip(geo.feet(st.frame), (st.right, st.left),
                                                    strict=True))):
            # feet joined: outward sway onto the last landed foot, then back to the centre
            landed = st.left if side == "right" else st.right
            self.phases.append(Phase(t, t + ds, t + T, geo.zmp_point(landed, _other(side)),
                                     kind="stop"))
            self._states.append(replace(st, v=Command()))
            t += T
            self.phases.append(Phase(t, t + cfg.sway_duration, INF,
                                     geo.centre(st.right, st.left), kind="stand"))
            self._states.append(replace(st, v=Command(), walking=False))
            return
        lead = 1.0 if side == "left" else -1.0
        dx = v.vx * T
        dy = 2.0 * v.vy * T if v.vy * lead > 0 else 0.0
        dth = 2.0 * v.omega * T if v.omega * lead > 0 else 0.0
        cx = cfg.turn_center_x
        # translate in F, then rotate by dth about (cx, 0) of the translated frame
        moved = st.frame.compose(dx, dy)
        c, s = math.cos(dth), math.sin(dth)
        frame = moved.compose(cx - (c * cx), -(s * cx), dth)
        r_nom, l_nom = geo.feet(frame)
        swing_to = l_nom if side == "left" else r_nom
        stance = st.right if side == "left" else st.left
        swing_from = st.left if side == "left" else st.right
        swing_to = self._clear(swing_from, swing_to, stance, lead)
        t1 = t + dsi
        t2 = t1 + T - ds
        self.phases.append(Phase(t, t1, t2, geo.zmp_point(stance, _other(side)), side, swing_from,
                                 swing_to, cfg.step_height, kind))
        right = swing_to if side == "right" else st.right
        left = swing_to if side == "left" else st.left
        self._states.append(_PlanState(right, left, frame, v, "right" if side == "left" else "left",
                                       True))
