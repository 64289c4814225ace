"""The walk skill: settle into the gait's start pose, walk, stand; one :class:`Action` per cycle.

Data path per cycle: world (perception, IMU, fall state) → :mod:`gait` frame (two cycles ahead,
see :mod:`.motion`) → :mod:`naohip` joint angles (paper convention) → balance corrections →
rcssserver3d joint targets → latency-compensated P law → joint velocities.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Protocol

from agent.model import joint_specs
from agent.skills.action import NOTHING, Action
from agent.skills.balance import Balance
from agent.skills.motion import Servo, smooth_step
from agent.world import World
from gait import GaitFrame, Pose, WalkGenerator
from gait.footsteps import rotate_about
from naohip import paper_to_server, solve_independent

SETTLE_CYCLES = 50  # ramp from the current pose into the gait's start pose (1 s)
HOLD_CYCLES = 25  # then stand still before walking (0.5 s)
END_CYCLES = 40  # stand after the gait ends before measuring (0.8 s)


@dataclass(frozen=True, slots=True)
class CycleRecord:
    """What one cycle planned and sensed, for plots and reports (gait values in its world)."""

    t: float
    phase: str
    com: tuple[float, float, float]
    zmp: tuple[float, float]
    zmp_ref: tuple[float, float]
    right_z: float
    left_z: float
    theta1: float
    trunk_yaw: float
    trunk: tuple[float, float, float, float]
    gyro_yaw: float


class Schedule(Protocol):
    """Changes an omnidirectional gait's command over time and tells when the walk is over."""

    def update(self, gen: WalkGenerator) -> None: ...

    def finished(self, gen: WalkGenerator) -> bool: ...


TRIM_WAIT = 0.2  # s standing (ZMP back at the centre) before the heading is measured


class HeadingTrim:
    """Closed-loop heading of a scripted walk: once the plan stands, the gyro heading is compared
    with the plan's; if it is off by more than ``threshold`` (rad), two steps in place turn both
    feet by the error about their midpoint, then it checks again (at most ``max_trims`` trims).

    Why: on rcssserver3d the stance foot slips back in yaw under each turning step (the 60° turn
    ended 5-7° short); the gyro heading agrees with the ground truth to 0.01°. Re-aiming the
    remaining steps mid-walk did worse: the heading is not observable while the torso still
    lags the plan, and a larger turning step slips more than in proportion."""

    def __init__(self, gen: WalkGenerator, psi0: float, threshold: float, max_trims: int) -> None:
        self.threshold, self.max_trims = threshold, max_trims
        end = gen.nominal_end
        self.goal = end.trunk[3] - psi0 if end is not None else None  # planned turn (rad)
        self.errors: list[float] = []  # heading error (rad) at each check, for reports
        self._over = False

    def update(self, gen: WalkGenerator, yaw: float) -> None:
        """Check once the plan has stood for :data:`TRIM_WAIT`; append the trim steps if needed."""
        since = gen.standing_since
        if (self._over or self.goal is None or since is None or gen.t < since + TRIM_WAIT
                or gen.done or not math.isfinite(yaw)):
            return
        e = math.remainder(self.goal - yaw, 2 * math.pi)
        self.errors.append(e)
        if abs(e) <= self.threshold or len(self.errors) > self.max_trims:
            self._over = True
            return
        right, left = gen.final_feet()
        mid = (0.5 * (right.x + left.x), 0.5 * (right.y + left.y))
        first, second = ("left", "right") if e > 0 else ("right", "left")  # open the turn first
        feet = {"right": rotate_about(right, mid, e), "left": rotate_about(left, mid, e)}
        gen.append_steps([(first, feet[first]), (second, feet[second])])


class WalkSession:
    """Drives one robot through a walk of a :class:`gait.WalkGenerator`, cycle by cycle.

    The request is the generator (a scripted plan, or omnidirectional commands set by the
    ``schedule`` before every gait step); :meth:`act` reads the world and returns the cycle's
    :class:`Action`. The walk ends (``phase`` "fallen") as soon as the world reports a fall."""

    def __init__(self, gen: WalkGenerator, robot_type: int = 0, servo: Servo | None = None,
                 balance: Balance | None = None, schedule: Schedule | None = None) -> None:
        self.gen = gen
        self.schedule = schedule  # called before every gait step (omnidirectional commands)
        self.robot_type = robot_type
        self.servo = servo or Servo(robot_type)
        self.balance = balance
        self.joints = tuple(joint_specs(robot_type))
        self.phase = "settle"
        self.k = 0
        self.records: list[CycleRecord] = []
        self._queue: deque[tuple[dict[str, float], GaitFrame | None]] = deque()
        self._start_pose: dict[str, float] | None = None
        self._first: GaitFrame = gen.step()  # the gait's first frame: the pose to settle into
        self._first_targets = self._targets(self._first)
        self._last: tuple[dict[str, float], GaitFrame | None] = (self._first_targets, self._first)
        self._end = 0
        self._world: World | None = None
        g = balance.g if balance is not None else None
        self.trim = (HeadingTrim(gen, self._first.trunk[3], g.trim_threshold, int(g.trim_max))
                     if g is not None and g.trim_max > 0 and schedule is None and gen.plan is not None
                     else None)
        self.walk_started_at: int | None = None
        self.gait_ended_at: int | None = None

    @property
    def start_targets(self) -> dict[str, float]:
        """Server joint targets of the gait's first frame (the pose the walk starts from)."""
        return dict(self._first_targets)

    def crouch_targets(self) -> dict[str, float]:
        """Upright trunk, feet flat under the hips at the gait's trunk height (for the beam)."""
        m = self.gen.model
        z = -self.gen.res.trunk_height
        sol = solve_independent(m, (-m.Kx, -m.Hy, z), (-m.Kx, m.Hy, z), 0.0, 0.0, 0.0)
        t = {name: 0.0 for name in self.joints}
        t.update(paper_to_server(sol.right, sol.left, self.robot_type))
        return t

    # ---------------------------------------------------------------- targets

    def _targets(self, f: GaitFrame, dr: list[float] | None = None,
                 dl: list[float] | None = None) -> dict[str, float]:
        right = f.right if dr is None else tuple(a + b for a, b in zip(f.right, dr, strict=True))
        left = f.left if dl is None else tuple(a + b for a, b in zip(f.left, dl, strict=True))
        t = {name: 0.0 for name in self.joints}  # head and arms in the build pose (= gait's mass model)
        t.update(paper_to_server(right, left, self.robot_type))
        return t

    def _next(self) -> tuple[dict[str, float], GaitFrame | None]:
        """Targets (and gait frame) of the next cycle to be queued."""
        n = self.k + len(self._queue)
        if n < SETTLE_CYCLES + HOLD_CYCLES:
            assert self._start_pose is not None
            s = smooth_step((n + 1) / SETTLE_CYCLES)
            tgt = {j: self._start_pose.get(j, 0.0) * (1 - s) + self._first_targets[j] * s
                   for j in self._first_targets}
            return tgt, None
        if self.schedule is not None:
            self.schedule.update(self.gen)
        w = self._world
        if self.trim is not None and w is not None and self.walk_started_at is not None:
            self.trim.update(self.gen, w.imu.heading)
        if not self._gait_over():
            f = self.gen.step()
            self._last = (self._targets(f), f)
            return self._last
        return self._last[0], None

    @property
    def support(self) -> str:
        """Support phase of the next cycle in the queue ("double", "right" or "left")."""
        f = self._queue[0][1] if self._queue else None
        return f.support if f is not None else "double"

    def _gait_over(self) -> bool:
        return self.gen.done if self.schedule is None else self.schedule.finished(self.gen)

    # ---------------------------------------------------------------- per cycle

    @property
    def done(self) -> bool:
        return self.phase in ("done", "fallen")

    def act(self, world: World) -> Action:
        """Joint velocities for this cycle (nothing once fallen)."""
        p = world.p
        self._world = world
        if self._start_pose is None:
            self._start_pose = dict(p.joints)
        if world.fall.fallen:
            self.phase = "fallen"
            self.servo.reset()
            return NOTHING
        while len(self._queue) < 2:
            self._queue.append(self._next())
        t1, (t2, f2) = self._queue[0][0], self._queue[1]
        walking = self.k >= SETTLE_CYCLES + HOLD_CYCLES
        if walking and self.walk_started_at is None:
            self.walk_started_at = self.k
            self.phase = "walk"
            world.imu.zero_heading(p)  # the walk's heading is 0 from here on
            if self.balance is not None:
                self.balance.reference(world)
        target = t2
        extra = None
        if self.balance is not None and walking and f2 is not None:
            dr, dl = self.balance.corrections(world, f2.support)
            target = self._targets(f2, dr, dl)
            vr, vl = self.balance.damping(world, f2.support)
            extra = paper_to_server(vr, vl, self.robot_type)
        action = self.servo.action(p.joints, target, t1, extra)
        if walking and self._gait_over() and self.phase == "walk":
            self.phase = "stand"
            self.gait_ended_at = self.k
        if self.phase == "stand":
            self._end += 1
            if self._end >= END_CYCLES:
                self.phase = "done"
        f = f2 or self._last[1]
        if f is not None:
            self.records.append(CycleRecord(
                self.k * 0.02, self.phase, f.com, f.zmp, f.zmp_ref, f.right_foot[2], f.left_foot[2],
                f.right[0], f.trunk_yaw, f.trunk, world.imu.yaw if walking else 0.0))
        self._queue.popleft()
        self.k += 1
        return action

    # ---------------------------------------------------------------- plan

    def planned_displacement(self) -> tuple[float, float, float]:
        """(dx, dy, dyaw) of the trunk from the gait's first to its last frame, in the start frame."""
        x0, y0, _, a0 = self._first.trunk
        end = self.gen.nominal_end or self._last[1]  # the plan as given, before any heading trim
        x1, y1, _, a1 = end.trunk if end is not None else self._first.trunk
        d = Pose(x0, y0, a0).relative(Pose(x1, y1, a1))
        return d.x, d.y, d.yaw
