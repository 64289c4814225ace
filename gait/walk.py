"""Per-cycle walk generator: phases → ZMP reference → preview-controlled CoM → feet → D_0^R,
D_0^L in the trunk frame → ``naohip`` → joint angles (paper section 4.3, Fig. 5).

Trunk yaw in the coupled mode (section 4.3). The trunk's world yaw ψ is an *output* of
``naohip.solve_coupled``: with both feet placed in the world, φ^R (right-foot yaw relative to the
trunk) follows from eq. 23-24, and ψ = yaw_R - φ^R. But D_0^R, D_0^L must be given in the trunk
frame, which depends on ψ (the trunk is placed so that its CoM lies on the planned CoM, and the
feet are rotated by -ψ into it). Each cycle therefore solves the fixed point

    ψ = yaw_R - φ^R(D_0^R(ψ), D_0^L(ψ), φ^s, η)

by iteration, starting from the quadratic extrapolation of the last three cycles' ψ, one plain
step, then secant steps. The dependence of φ^R on ψ is weak (zero for parallel feet and η = 0; a
contraction of about 0.07 at η = 20°), so 1 to 4 solves per cycle reach ``cfg.fixed_point_tol``
(1e-12 rad); the feet then land exactly on the planned footprints in the world, in position and
yaw (φ^L = φ^R + φ^s). :func:`solve_batch` does the same for all cycles of a walk at once.

In the independent mode the trunk yaw is chosen as the bisector of the two foot yaws and each leg
is solved alone (θ1 differs between the legs: what the real NAO cannot do). ``mode="none"``
runs the gait only (bisector yaw, no joint angles).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from functools import cache
from typing import Any, Literal

import numpy as np

import naohip
from gait.config import GaitConfig, MassModel, SoleGeometry, mass_model, sole_geometry
from gait.errors import GaitError, LimitError, UnreachablePlan
from gait.footsteps import (
    INF,
    ORIGIN,
    Command,
    Footstep,
    Geometry,
    OmniPlanner,
    Phase,
    Pose,
    Side,
    WalkPlan,
    check_command,
    paper_plan,
    phases_from_steps,
)
from gait.preview import PreviewController, PreviewGains, preview_gains
from gait.swing import swing_pose

Mode = Literal["coupled", "independent", "none"]
MODES: tuple[str, ...] = ("coupled", "independent", "none")
Support = Literal["double", "right", "left"]
Vec3 = tuple[float, float, float]
Pose4 = tuple[float, float, float, float]
Angles = tuple[float, float, float, float, float, float]
_ZERO6: Angles = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def _leg_model(model: Any) -> Any:
    if isinstance(model, str):
        try:
            return naohip.LegModel.preset(model)
        except ValueError as e:
            raise GaitError(str(e)) from e
    return model


@dataclass(frozen=True, slots=True)
class Resolved:
    """Everything derived once from (GaitConfig, leg model)."""

    cfg: GaitConfig
    model: Any
    geo: Geometry
    sole: SoleGeometry
    mass: MassModel | None
    trunk_height: float
    zc: float
    gains: PreviewGains

    def com_offset(self, pitch: float) -> Vec3:
        """CoM minus trunk origin in the trunk's yaw frame (x forward, y left, z up)."""
        if self.mass is None:
            return (0.0, 0.0, 0.0)
        return self.mass.offset(pitch)


@cache
def resolve(cfg: GaitConfig, model: Any) -> Resolved:
    """Resolve the optional geometry of ``cfg`` against a leg model (cached)."""
    m = _leg_model(model)
    name = str(getattr(m, "name", "3dssl"))
    sole = sole_geometry(name)
    sep = cfg.foot_separation if cfg.foot_separation is not None else 2.0 * float(m.Hy)
    zx = cfg.zmp_offset_x if cfg.zmp_offset_x is not None else sole.centre_x
    geo = Geometry(sep, zx, cfg.zmp_inward, (sole.behind, sole.ahead, sole.width))
    straight = float(m.sole_height)
    th = cfg.trunk_height if cfg.trunk_height is not None else straight - cfg.leg_bend
    if th >= straight:
        raise GaitError(f"trunk height {th:.4f} m must be below the straight-leg height "
                        f"{straight:.4f} m of model {name!r}")
    mass = mass_model(name) if cfg.com_model == "mass" else None
    off_z = mass.offset(0.0)[2] if mass is not None else 0.0
    zc = cfg.com_height if cfg.com_height is not None else th + off_z
    if zc <= 0:
        raise GaitError(f"CoM height {zc:.4f} m must be positive")
    gains = preview_gains(cfg.dt, zc, cfg.gravity, cfg.preview_horizon, cfg.qe, cfg.r)
    return Resolved(cfg, m, geo, sole, mass, th, zc, gains)


@dataclass(frozen=True, slots=True)
class GaitFrame:
    """Everything about one 20 ms cycle (world frame: x forward, y left, z up at the start).

    ``right_ankle``/``left_ankle`` = D_0^R, D_0^L (TCF, m), ``step_angle`` = φ^s, ``trunk_pitch``
    = η, ``trunk_yaw`` = φ^R (right-foot yaw relative to the trunk), ``right``/``left`` = θ1..θ6
    (paper convention, zeros in mode "none"); ``com`` (x, y, z), ``com_vel``, ``zmp`` (cart-table
    ZMP of the planned CoM) and ``zmp_ref`` in the world; feet and trunk poses (x, y, z, yaw) in
    the world; ``support`` = "double" or the stance foot; ``limit_violations`` = naohip's
    (side, joint index 0..5) outside the model's limits (nothing is clipped); ``iterations`` =
    coupled solves spent on the trunk-yaw fixed point this cycle.
    """

    t: float
    right_ankle: Vec3
    left_ankle: Vec3
    step_angle: float
    trunk_pitch: float
    support: Support
    com: Vec3
    com_vel: tuple[float, float]
    zmp: tuple[float, float]
    zmp_ref: tuple[float, float]
    right_foot: Pose4
    left_foot: Pose4
    trunk: Pose4
    trunk_yaw: float
    right: Angles
    left: Angles
    limit_violations: tuple[Any, ...] = ()
    iterations: int = 0


class _Scripted:
    """Phase source of a :class:`WalkPlan` (steps may be appended once it stands)."""

    def __init__(self, plan: WalkPlan) -> None:
        self._start = (plan.start_right, plan.start_left)
        self.version = -1
        self.set(list(plan.phases))

    def set(self, phases: list[Phase]) -> None:
        """Take ``phases`` as the plan (the feet after each phase follow)."""
        self.phases: list[Phase] = phases
        feet = []
        right, left = self._start
        for p in self.phases:
            if p.swing == "right" and p.swing_to is not None:
                right = p.swing_to
            elif p.swing == "left" and p.swing_to is not None:
                left = p.swing_to
            feet.append((right, left))
        self._feet = feet
        self.version += 1

    def feet_before(self, i: int) -> tuple[Pose, Pose]:
        return self._feet[i - 1] if i > 0 else self._start

    def extend(self, now: float, until: float) -> None:
        return None


class _Omni:
    """Phase source wrapping :class:`OmniPlanner`."""

    def __init__(self, planner: OmniPlanner) -> None:
        self.planner = planner
        self.phases = planner.phases

    @property
    def version(self) -> int:
        return self.planner.version

    def feet_before(self, i: int) -> tuple[Pose, Pose]:
        st = self.planner._states[i - 1] if i > 0 else self.planner.base
        return st.right, st.left

    def extend(self, now: float, until: float) -> None:
        self.planner.extend(now, until)

    def take_dirty(self) -> float:
        return self.planner.take_dirty()


def _solver(mode: str) -> tuple[Callable[..., Any], Callable[..., Any], type[Exception]]:
    return naohip.solve_coupled, naohip.solve_independent, naohip.SolverError


class WalkGenerator:
    """Online walk generator: call :meth:`step` once per cycle (20 ms) for the next frame.

    Scripted: ``WalkGenerator(model, plan=paper_plan(...))`` (or :func:`paper_generator`), done
    when :attr:`done`. Omnidirectional (``plan=None``): the robot stands at ``start`` until
    :meth:`set_command` (validated against the limits; takes effect after the step in progress and
    ``cfg.committed_steps`` more) and stops cleanly on :meth:`stop` (then :attr:`standing`).
    ``trunk_pitch`` η (rad) is held between calls and may be changed per cycle through
    ``step(trunk_pitch=...)``. Online use::

        gen = gait.WalkGenerator("rcss0", cfg)   # checks the limit ellipse once (~0.4 s, cached)
        gen.set_command(0.2, 0.0, 0.0)           # vx, vy (m/s), omega (rad/s); LimitError if beyond
        while running:
            f = gen.step()                       # one 20 ms cycle: f.right, f.left (θ1..θ6), ...
            send(naohip.paper_to_server(f.right, f.left, robot_type))
            gen.set_command(vx, vy, omega)       # whenever the command changes (same one: no-op)
        gen.stop()                               # step until gen.standing

    With ``validate=True`` a scripted plan is run once in full (raising :class:`UnreachablePlan`
    before any motion if the legs cannot follow it, or with ``strict_limits`` (default: in the
    coupled mode) leave the joint limits) and, for omnidirectional walking, the limit ellipse of
    the commands is walked once per (config, model, mode) at η = pitch_min, 0, pitch_max.
    :meth:`step` itself only reports joint limit violations in :attr:`GaitFrame.limit_violations`;
    it raises :class:`UnreachablePlan` only if the legs cannot reach (e.g. with a trunk pitch
    varied beyond what was validated, or a large ``trunk_shift``).
    """

    def __init__(self, model: Any = "3dssl", cfg: GaitConfig | None = None,
                 mode: Mode = "coupled", plan: WalkPlan | None = None, trunk_pitch: float = 0.0,
                 start: Pose = ORIGIN, validate: bool = True,
                 strict_limits: bool | None = None) -> None:
        if mode not in MODES:
            raise GaitError(f"mode must be one of {MODES}, not {mode!r}")
        self.cfg = cfg if cfg is not None else GaitConfig()
        self.res = resolve(self.cfg, model)
        self.model = self.res.model
        self.mode = mode
        self.plan = plan
        if strict_limits is None:
            strict_limits = mode == "coupled"
        self.strict_limits = strict_limits
        self._check_pitch(trunk_pitch)
        self.pitch = float(trunk_pitch)
        #: the last frame of the scripted plan as validated (before any :meth:`retarget`)
        self.nominal_end: GaitFrame | None = None
        if plan is not None:
            if validate and mode != "none":
                self.nominal_end = _dry_run(self.res, mode, plan, trunk_pitch, strict_limits)
            self._src: _Scripted | _Omni = _Scripted(plan)
            self._planner: OmniPlanner | None = None
        else:
            if validate and mode != "none":
                _validate_envelope(self.res, mode, strict_limits)
            self._planner = OmniPlanner(self.cfg, self.res.geo, start)
            self._src = _Omni(self._planner)
        if mode != "none":
            self._coupled, self._independent, self._err = _solver(mode)
        r0, l0 = self._src.feet_before(0)
        cx, cy = self.res.geo.centre(r0, l0)
        self.ctrl = PreviewController(self.res.gains, (cx, cy))
        self.k = 0
        self._n = self.cfg.substeps
        self._N = self.res.gains.horizon
        # reference samples planned beyond the preview window: amortises sampling of fixed
        # plans; online plans change with every new command, so plan little ahead
        self._chunk = 40 if plan is not None else 8
        self._ref: np.ndarray | None = None
        self._ref_j0 = 0
        self._ref_version = -1
        self._phase_i = 0
        self._psi = r0.yaw + 0.5 * math.atan2(math.sin(l0.yaw - r0.yaw), math.cos(l0.yaw - r0.yaw))
        self._psi_prev = self._psi
        self._psi_prev2 = self._psi
        self._off_pitch = math.nan
        self._off: Vec3 = (0.0, 0.0, 0.0)

    # ---------------------------------------------------------------- commands

    @property
    def t(self) -> float:
        """Time of the frame the next :meth:`step` returns."""
        return self.k * self.cfg.cycle

    def set_command(self, vx: float, vy: float = 0.0, omega: float = 0.0) -> None:
        """New omnidirectional command (m/s, m/s, rad/s in the walk frame); raises
        :class:`LimitError` if beyond the limit ellipse, before it takes effect. A standing robot
        starts after ``cfg.lead_in``; a zero command while walking steps in place (use
        :meth:`stop` to stand); a zero command or a stop during the lead-in calls the start off."""
        if self._planner is None:
            raise GaitError("set_command needs an omnidirectional generator (plan=None)")
        cmd = Command(float(vx), float(vy), float(omega))
        check_command(self.cfg, cmd)
        self._planner.set_command(cmd, self.t)

    def stop(self) -> None:
        """Stop cleanly: ramp down, feet side by side, sway to the centre, stand."""
        if self._planner is None:
            raise GaitError("stop needs an omnidirectional generator (plan=None)")
        self._planner.stop(self.t)

    @property
    def standing(self) -> bool:
        """No step planned or in progress and the ZMP reference back at the centre."""
        ph = self._src.phases
        last = ph[-1]
        return last.t2 == INF and self._phase_i >= len(ph) - 1 and self.t >= last.t1

    @property
    def done(self) -> bool:
        """Scripted: past the plan's end time. Omnidirectional: standing."""
        if self.plan is not None:
            return self.t > self.plan.end_time + 1e-9
        return self.standing

    @property
    def pending_steps(self) -> tuple[Footstep, ...]:
        """Scripted plans: the steps whose swing starts after the next frame (re-aimable)."""
        if not isinstance(self._src, _Scripted):
            return ()
        return tuple(Footstep(p.swing, p.swing_to, p.t1, p.t2) for p in self._src.phases
                     if p.swing is not None and p.swing_to is not None and p.t1 > self.t + 1e-9)

    def final_feet(self) -> tuple[Pose, Pose]:
        """(right, left) footprints after every step planned so far."""
        return self._src.feet_before(len(self._src.phases))

    @property
    def standing_since(self) -> float | None:
        """Time the ZMP is back at the centre for good (None while steps are still planned)."""
        last = self._src.phases[-1]
        return last.t1 if last.t2 == INF else None

    def append_steps(self, steps: Sequence[tuple[Side, Pose]], lead_in: float = 0.1) -> None:
        """Scripted plans, once standing: walk ``steps`` (alternating sides) from the next frame
        on, e.g. a closed-loop heading trim; the plan's end moves accordingly."""
        src, plan = self._src, self.plan
        since = self.standing_since
        if not isinstance(src, _Scripted) or plan is None:
            raise GaitError("append_steps needs a scripted generator (a plan)")
        if since is None or self.t < since - 1e-9:
            raise GaitError("append_steps: the plan must be standing (past its last sway)")
        for a, b in zip(steps, steps[1:], strict=False):
            if a[0] == b[0]:
                raise GaitError("footstep sides must alternate")
        for _, p in steps:
            if not all(math.isfinite(v) for v in (p.x, p.y, p.yaw)):
                raise GaitError(f"append_steps: non-finite pose {p!r}")
        right, left = src.feet_before(len(src.phases))
        cfg = replace(self.cfg, lead_in=lead_in)
        fresh = phases_from_steps(cfg, self.res.geo, right, left, list(steps), self.t)
        phases = src.phases[:-1] + [replace(src.phases[-1], t2=self.t)] + fresh
        src.set(phases)
        self.plan = replace(plan, phases=tuple(phases), end_time=phases[-1].t1 + self.cfg.settle)

    def _check_pitch(self, pitch: float) -> None:
        c = self.cfg
        if not (math.isfinite(pitch) and c.pitch_min - 1e-12 <= pitch <= c.pitch_max + 1e-12):
            raise LimitError(f"trunk pitch {math.degrees(pitch):.3f} deg outside "
                             f"[{math.degrees(c.pitch_min):.3f}, {math.degrees(c.pitch_max):.3f}]")

    # ---------------------------------------------------------------- internals

    def _reference(self, j: int) -> np.ndarray:
        """ZMP reference at samples j .. j+n+N-1, resampled only where the phases changed."""
        need = self._n + self._N
        src = self._src
        dt = self.cfg.dt
        src.extend(self.t, (j + need + self._chunk) * dt)
        ref = self._ref
        if ref is None or j < self._ref_j0:
            keep = 0
        else:
            keep = self._ref_j0 + ref.shape[0] - j  # samples of the buffer still ahead
            if self._ref_version != src.version:
                if isinstance(src, _Omni):
                    keep = min(keep, max(0, math.floor(src.take_dirty() / dt + 1e-9) - j))
                else:  # a retargeted plan: sample it afresh
                    keep = 0
        if keep < need:
            total = need + self._chunk
            fresh = sample_zmp(src.phases, (j + keep + np.arange(total - keep)) * dt)
            if keep > 0 and ref is not None:
                a = j - self._ref_j0
                self._ref = np.concatenate([ref[a : a + keep], fresh])
            else:
                self._ref = fresh
            self._ref_j0 = j
        self._ref_version = src.version
        a = j - self._ref_j0
        return self._ref[a : a + need]  # type: ignore[index]

    def _feet(self, t: float) -> tuple[Pose4, Pose4, Support]:
        ph = self._src.phases
        i = self._phase_i
        if i >= len(ph):
            i = len(ph) - 1
        while i + 1 < len(ph) and t >= ph[i].t2 - 1e-12:
            i += 1
        self._phase_i = i
        p = ph[i]
        right, left = self._src.feet_before(i)
        rf: Pose4 = (right.x, right.y, 0.0, right.yaw)
        lf: Pose4 = (left.x, left.y, 0.0, left.yaw)
        support: Support = "double"
        if p.swing is not None and p.swing_from is not None and p.swing_to is not None \
                and t >= p.t1 - 1e-12:
            tau = (t - p.t1) / (p.t2 - p.t1)
            if tau >= 1.0 - 1e-12:
                to = p.swing_to
                sw: Pose4 = (to.x, to.y, 0.0, to.yaw)
            else:
                sw = swing_pose(p.swing_from, p.swing_to, tau, p.height, self.cfg.swing_ramp)
                support = "left" if p.swing == "right" else "right"
            if p.swing == "right":
                rf = sw
            else:
                lf = sw
        return rf, lf, support

    def _tcf(self, psi: float, com: tuple[float, float], foot: Pose4,
             cp: float, sp: float) -> tuple[Vec3, float, float]:
        ox, oy, _ = self._off
        c, s = math.cos(psi), math.sin(psi)
        tx = com[0] - (c * ox - s * oy)
        ty = com[1] - (s * ox + c * oy)
        dx, dy, dz = foot[0] - tx, foot[1] - ty, foot[2] - self.res.trunk_height
        x = c * dx + s * dy
        y = -s * dx + c * dy
        # R_y(η)^T: the trunk is pitched forward by η (R_0 = R_y(-η) R_z(φ), eq. 19)
        return (cp * x - sp * dz, y, sp * x + cp * dz), tx, ty

    # ---------------------------------------------------------------- the cycle

    def step(self, trunk_pitch: float | None = None,
             trunk_shift: tuple[float, float] | None = None) -> GaitFrame:
        """Frame at time :attr:`t`, then advance the CoM to the next cycle.

        ``trunk_pitch`` η (rad) replaces the held pitch from this cycle on. ``trunk_shift``
        (dx, dy) (m, world) moves the trunk for this cycle only, e.g. a balance correction; the
        feet stay on their planned footprints (the coupled fixed point includes the shift), the
        reported ``com``/``zmp`` stay those of the plan.
        """
        if trunk_pitch is not None:
            self._check_pitch(trunk_pitch)
            self.pitch = float(trunk_pitch)
        eta = self.pitch
        t = self.t
        n = self._n
        j = self.k * n
        ref = self._reference(j)
        rf, lf, support = self._feet(t)
        if self._planner is not None and self._phase_i > 12:  # forget finished phases
            drop = self._phase_i - 2
            self._planner.forget(drop)
            self._phase_i -= drop
        if eta != self._off_pitch:
            self._off = self.res.com_offset(eta)
            self._off_pitch = eta
        ctrl = self.ctrl
        com_xy = (ctrl.x[0], ctrl.y[0])
        place = com_xy
        if trunk_shift is not None:
            sx, sy = float(trunk_shift[0]), float(trunk_shift[1])
            if not (math.isfinite(sx) and math.isfinite(sy)):
                raise GaitError(f"trunk_shift must be finite, got {trunk_shift!r}")
            place = (com_xy[0] + sx, com_xy[1] + sy)
        cp, sp = math.cos(eta), math.sin(eta)
        yaw_r, yaw_l = rf[3], lf[3]
        phi_s = math.atan2(math.sin(yaw_l - yaw_r), math.cos(yaw_l - yaw_r))
        iters = 0
        viol: tuple[Any, ...] = ()
        right: Angles = _ZERO6
        left: Angles = _ZERO6
        if self.mode == "coupled":
            # fixed point ψ = yaw_R - φ^R(ψ): start from the extrapolation of the last cycles,
            # one plain step, then secant steps on the residual (module docstring)
            if self.k >= 3:  # quadratic extrapolation of the last three cycles
                psi = 3.0 * (self._psi - self._psi_prev) + self._psi_prev2
            else:
                psi = self._psi
            tol = self.cfg.fixed_point_tol
            p_old = r_old = math.nan
            d = math.nan
            for iters in range(1, self.cfg.fixed_point_max_iter + 1):  # noqa: B007
                d_r, tx, ty = self._tcf(psi, place, rf, cp, sp)
                d_l, _, _ = self._tcf(psi, place, lf, cp, sp)
                try:
                    sol = self._coupled(self.model, d_r, d_l, phi_s, eta)
                except self._err as e:
                    raise UnreachablePlan(f"t = {t:.3f} s: {e}", t) from e
                d = yaw_r - sol.trunk_yaw - psi
                d = math.atan2(math.sin(d), math.cos(d))
                if abs(d) <= tol:
                    break
                step = d
                if iters > 1 and r_old != d:
                    step = -d * (psi - p_old) / (d - r_old)
                    if not abs(step) <= 4.0 * abs(d):  # secant gone astray: plain step
                        step = d
                p_old, r_old = psi, d
                psi += step
            else:
                raise UnreachablePlan(f"t = {t:.3f} s: trunk yaw fixed point did not converge "
                                      f"(last change {d:.3g} rad)", t)
            self._psi_prev2 = self._psi_prev
            self._psi_prev = self._psi
            self._psi = psi
            phi_r = float(sol.trunk_yaw)
            right, left = tuple(sol.right), tuple(sol.left)  # type: ignore[assignment]
            viol = tuple(sol.violations)
        else:
            psi = yaw_r + 0.5 * phi_s
            d_r, tx, ty = self._tcf(psi, place, rf, cp, sp)
            d_l, _, _ = self._tcf(psi, place, lf, cp, sp)
            self._psi_prev2 = self._psi_prev
            self._psi_prev = self._psi
            self._psi = psi
            phi_r = math.atan2(math.sin(yaw_r - psi), math.cos(yaw_r - psi))
            if self.mode == "independent":
                try:
                    sol = self._independent(self.model, d_r, d_l, phi_r, phi_r + phi_s, eta)
                except self._err as e:
                    raise UnreachablePlan(f"t = {t:.3f} s: {e}", t) from e
                right, left = tuple(sol.right), tuple(sol.left)  # type: ignore[assignment]
                viol = tuple(sol.violations)
        kz = ctrl._kz
        zmp = (ctrl.x[0] - kz * ctrl.x[2], ctrl.y[0] - kz * ctrl.y[2])
        frame = GaitFrame(
            t, d_r, d_l, phi_s, eta, support,
            (com_xy[0], com_xy[1], self.res.trunk_height + self._off[2]),
            (ctrl.x[1], ctrl.y[1]), zmp, (float(ref[0, 0]), float(ref[0, 1])),
            rf, lf, (tx, ty, self.res.trunk_height, psi), phi_r, right, left, viol, iters)
        ctrl.advance(ref, n)
        self.k += 1
        return frame


def sample_zmp(phases: Sequence[Phase], times: np.ndarray) -> np.ndarray:
    """ZMP reference (len(times), 2) of a phase list: linear transitions, then holds."""
    n = len(phases)
    t0 = np.fromiter((p.t0 for p in phases), float, n)
    t1 = np.fromiter((p.t1 for p in phases), float, n)
    to = np.array([p.zmp for p in phases])
    i = np.searchsorted(t0, times + 1e-12, side="right") - 1
    np.maximum(i, 0, out=i)
    start = t0[i]
    span = t1[i] - start
    with np.errstate(divide="ignore", invalid="ignore"):
        a = (times - start) / span
    a[~(span > 0)] = 1.0
    np.minimum(a, 1.0, out=a)
    np.maximum(a, 0.0, out=a)
    prev = to[np.maximum(i - 1, 0)]
    return prev + a[:, None] * (to[i] - prev)


# ------------------------------------------------------------------------- whole walks


@dataclass(frozen=True, slots=True, eq=False)
class WalkResult:
    """Per-cycle arrays of a whole walk (issue item 6): ``t`` (N,), ``trunk_yaw`` φ^R (N,),
    ``right``/``left`` θ1..θ6 (N, 6), ``right_ankle``/``left_ankle`` D_0 in TCF (N, 3),
    ``step_angle`` φ^s, ``trunk_pitch`` η, ``com`` (N, 3), ``com_vel``, ``zmp``, ``zmp_ref``
    (N, 2), feet and trunk world poses (N, 4: x, y, z, yaw), ``support`` (N,) strings."""

    name: str
    mode: str
    model: str
    t: np.ndarray
    trunk_yaw: np.ndarray
    right: np.ndarray
    left: np.ndarray
    right_ankle: np.ndarray
    left_ankle: np.ndarray
    step_angle: np.ndarray
    trunk_pitch: np.ndarray
    com: np.ndarray
    com_vel: np.ndarray
    zmp: np.ndarray
    zmp_ref: np.ndarray
    right_foot: np.ndarray
    left_foot: np.ndarray
    trunk: np.ndarray
    support: np.ndarray
    plan: WalkPlan | None = None
    frames: tuple[GaitFrame, ...] = field(default=(), repr=False)

    @property
    def right_height(self) -> np.ndarray:
        """Right sole height above the ground (m)."""
        return self.right_foot[:, 2]

    @property
    def left_height(self) -> np.ndarray:
        """Left sole height above the ground (m)."""
        return self.left_foot[:, 2]

    @property
    def theta1(self) -> np.ndarray:
        """Coupled hip yaw-pitch θ1 (right leg's; equal to the left's in the coupled mode)."""
        return self.right[:, 0]


def collect(frames: Sequence[GaitFrame], name: str = "", mode: str = "", model: str = "",
            plan: WalkPlan | None = None) -> WalkResult:
    """Stack frames into a :class:`WalkResult`."""

    def arr(attr: str) -> np.ndarray:
        return np.array([getattr(f, attr) for f in frames], dtype=float)

    return WalkResult(name, mode, model, arr("t"), arr("trunk_yaw"), arr("right"), arr("left"),
                      arr("right_ankle"), arr("left_ankle"), arr("step_angle"),
                      arr("trunk_pitch"), arr("com"), arr("com_vel"), arr("zmp"), arr("zmp_ref"),
                      arr("right_foot"), arr("left_foot"), arr("trunk"),
                      np.array([f.support for f in frames]), plan, tuple(frames))


PitchInput = float | Callable[[float], float] | Sequence[float] | np.ndarray


def _pitch_at(trunk_pitch: PitchInput, k: int, t: float) -> float:
    if callable(trunk_pitch):
        return float(trunk_pitch(t))
    if isinstance(trunk_pitch, (int, float)):
        return float(trunk_pitch)
    seq = trunk_pitch
    return float(seq[min(k, len(seq) - 1)])


def _run(res: Resolved, mode: str, plan: WalkPlan, trunk_pitch: PitchInput,
         strict_limits: bool) -> list[GaitFrame]:
    gen = WalkGenerator(res.model, res.cfg, mode, plan, _pitch_at(trunk_pitch, 0, 0.0),  # type: ignore[arg-type]
                        validate=False)
    frames = []
    while not gen.done:
        f = gen.step(_pitch_at(trunk_pitch, gen.k, gen.t))
        if strict_limits and f.limit_violations:
            raise UnreachablePlan(f"t = {f.t:.3f} s: joint limits violated (side, joint index "
                                  f"0..5): {f.limit_violations}", f.t)
        frames.append(f)
    return frames


def _dry_run(res: Resolved, mode: str, plan: WalkPlan, trunk_pitch: PitchInput,
             strict_limits: bool) -> GaitFrame | None:
    frames = _run(res, mode, plan, trunk_pitch, strict_limits)
    return frames[-1] if frames else None


def run_walk(plan: WalkPlan, model: Any = "3dssl", mode: Mode = "coupled",
             trunk_pitch: PitchInput = 0.0, cfg: GaitConfig | None = None,
             strict_limits: bool = True) -> WalkResult:
    """Run a whole scripted walk through ``naohip`` (all cycles computed before returning, so an
    unreachable plan raises :class:`UnreachablePlan` before any motion; with ``strict_limits``
    also a plan outside the joint limits). ``trunk_pitch`` η (rad) is a constant, a function of
    time or one value per cycle."""
    if mode not in MODES:
        raise GaitError(f"mode must be one of {MODES}, not {mode!r}")
    res = resolve(cfg if cfg is not None else GaitConfig(), model)
    frames = _run(res, mode, plan, trunk_pitch, strict_limits)
    return collect(frames, plan.name, mode, str(getattr(res.model, "name", model)), plan)


def paper_walk(name: str, trunk_pitch: float = 0.0, model: Any = "3dssl",
               mode: Mode = "coupled", cfg: GaitConfig | None = None,
               strict_limits: bool | None = None) -> WalkResult:
    """One of the three walks of section 5 ("forward", "sideways", "turn") at trunk pitch η
    (radians), solved per cycle in the coupled (default) or independent mode. Joint limits are
    enforced (:class:`UnreachablePlan`) in the coupled mode only, unless ``strict_limits`` says
    otherwise: the independent mode is the comparison the real NAO cannot do, its θ1 may leave
    the limits (see ``GaitFrame.limit_violations``)."""
    c = cfg if cfg is not None else GaitConfig()
    res = resolve(c, model)
    plan = paper_plan(name, c, res.geo)
    strict = (mode == "coupled") if strict_limits is None else strict_limits
    return run_walk(plan, res.model, mode, trunk_pitch, c, strict)


def paper_generator(name: str, trunk_pitch: float = 0.0, model: Any = "3dssl",
                    mode: Mode = "coupled", cfg: GaitConfig | None = None) -> WalkGenerator:
    """A :class:`WalkGenerator` for a section 5 walk, to be driven one cycle at a time
    (validated in full before the first cycle)."""
    c = cfg if cfg is not None else GaitConfig()
    plan = paper_plan(name, c, resolve(c, model).geo)
    return WalkGenerator(model, c, mode, plan, trunk_pitch)


def envelope_commands(cfg: GaitConfig) -> list[Command]:
    """Commands on the limit ellipsoid (axis ends and diagonals) used for validation."""
    out = [Command(cfg.vx_max), Command(cfg.vx_min), Command(0.0, cfg.vy_max),
           Command(0.0, -cfg.vy_max), Command(0.0, 0.0, cfg.omega_max),
           Command(0.0, 0.0, -cfg.omega_max)]
    r2, r3 = math.sqrt(0.5), math.sqrt(1.0 / 3.0)
    for vx in (cfg.vx_min, cfg.vx_max):
        for sy in (-1.0, 1.0):
            for sw in (-1.0, 1.0):
                out.append(Command(r3 * vx, sy * r3 * cfg.vy_max, sw * r3 * cfg.omega_max))
            out.append(Command(r2 * vx, sy * r2 * cfg.vy_max, 0.0))
            out.append(Command(r2 * vx, 0.0, sy * r2 * cfg.omega_max))
    for sy in (-1.0, 1.0):
        for sw in (-1.0, 1.0):
            out.append(Command(0.0, sy * r2 * cfg.vy_max, sw * r2 * cfg.omega_max))
    return out


def tcf_batch(res: Resolved, r: WalkResult, psi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """D_0^R, D_0^L (N, 3) of a walk for trunk world yaws ``psi`` (vectorised ``_tcf``)."""
    eta = r.trunk_pitch
    if res.mass is None:
        off = np.zeros((len(eta), 3))
    else:
        off = np.array([res.mass.offset(float(e)) for e in np.unique(eta)])
        off = off[np.searchsorted(np.unique(eta), eta)]
    c, s = np.cos(psi), np.sin(psi)
    tx = r.com[:, 0] - (c * off[:, 0] - s * off[:, 1])
    ty = r.com[:, 1] - (s * off[:, 0] + c * off[:, 1])
    ce, se = np.cos(eta), np.sin(eta)
    out = []
    for foot in (r.right_foot, r.left_foot):
        dx, dy, dz = foot[:, 0] - tx, foot[:, 1] - ty, foot[:, 2] - res.trunk_height
        x = c * dx + s * dy
        y = -s * dx + c * dy
        out.append(np.column_stack([ce * x - se * dz, y, se * x + ce * dz]))
    return out[0], out[1]


def solve_batch(res: Resolved, r: WalkResult, mode: str) -> Any:
    """Solve a gait-only walk (mode "none") for all cycles at once with naohip's batch solvers;
    coupled: the trunk-yaw fixed point of the module docstring, iterated on all cycles."""
    yaw_r = r.right_foot[:, 3]
    phi_s = np.arctan2(np.sin(r.left_foot[:, 3] - yaw_r), np.cos(r.left_foot[:, 3] - yaw_r))
    psi = yaw_r + 0.5 * phi_s
    d_r, d_l = tcf_batch(res, r, psi)
    if mode == "independent":
        return naohip.solve_independent_batch(res.model, d_r, d_l, yaw_r - psi,
                                              yaw_r - psi + phi_s, r.trunk_pitch)
    p_old = r_old = None
    for _ in range(res.cfg.fixed_point_max_iter):
        sol = naohip.solve_coupled_batch(res.model, d_r, d_l, phi_s, r.trunk_pitch)
        d = yaw_r - sol.trunk_yaw - psi
        d = np.arctan2(np.sin(d), np.cos(d))
        if np.max(np.abs(d)) <= res.cfg.fixed_point_tol:
            return sol
        step = d
        if p_old is not None and r_old is not None:
            den = d - r_old
            with np.errstate(divide="ignore", invalid="ignore"):
                sec = np.where(den != 0, -d * (psi - p_old) / np.where(den != 0, den, 1.0), d)
            step = np.where(np.abs(sec) <= 4.0 * np.abs(d), sec, d)
        p_old, r_old = psi, d
        psi = psi + step
        d_r, d_l = tcf_batch(res, r, psi)
    raise UnreachablePlan("trunk yaw fixed point did not converge")


@cache
def _validate_envelope(res: Resolved, mode: str, strict_limits: bool) -> None:
    """Walk every envelope command (gait only), then solve all cycles in one batch."""
    cfg = replace(res.cfg, lead_in=0.0)  # same steps, no quiet standing first
    for eta in sorted({cfg.pitch_min, 0.0, cfg.pitch_max}):
        for cmd in envelope_commands(cfg):
            gen = WalkGenerator(res.model, cfg, "none", None, eta, validate=False)
            gen._planner.set_command(cmd, 0.0)  # type: ignore[union-attr]
            frames = [gen.step() for _ in range(round(1.45 / cfg.cycle))]
            gen.stop()
            for _ in range(round(3.0 / cfg.cycle)):
                frames.append(gen.step())
                if gen.standing:
                    break
            r = collect(frames)
            try:
                sol = solve_batch(res, r, mode)
            except (naohip.SolverError, UnreachablePlan) as e:
                raise UnreachablePlan(
                    f"limits not reachable by model {getattr(res.model, 'name', '?')!r} at "
                    f"pitch {math.degrees(eta):.1f} deg, command (vx={cmd.vx:.3f} m/s, "
                    f"vy={cmd.vy:.3f} m/s, omega={math.degrees(cmd.omega):.1f} deg/s): {e}"
                ) from e
            if strict_limits and bool(sol.violations.any()):
                raise UnreachablePlan(
                    f"joint limits violated at pitch {math.degrees(eta):.1f} deg by command "
                    f"(vx={cmd.vx:.3f}, vy={cmd.vy:.3f}, omega={math.degrees(cmd.omega):.1f} deg/s)")
