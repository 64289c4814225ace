"""Per-cycle features: internal step, time-varying pitch, trunk shift, the paper generator."""

from __future__ import annotations

import math

import numpy as np
import pytest

import gait
import naohip
from gait import GaitConfig, WalkGenerator, paper_plan, resolve
from gait.errors import GaitError
from gait.footsteps import rotate_about
from tests.gait.helpers import fk_feet_world, max_abs_diff_angle, zmp_margins
from tests.gait.test_paper_walks import check_com_continuity


def _feet_exact(model: str, frames: list[gait.GaitFrame] | tuple[gait.GaitFrame, ...]) -> None:
    leg = naohip.LegModel.preset(model)
    for f in frames:
        fr, fl = fk_feet_world(leg, f)
        assert np.max(np.abs(fr[:3] - f.right_foot[:3])) <= 1e-9
        assert np.max(np.abs(fl[:3] - f.left_foot[:3])) <= 1e-9
        assert max_abs_diff_angle(fr[3], f.right_foot[3]) <= 1e-9
        assert max_abs_diff_angle(fl[3], f.left_foot[3]) <= 1e-9


def test_internal_step_finer_than_the_cycle_tracks_the_zmp_better() -> None:
    rms = {}
    for dt in (0.005, 0.02):
        cfg = gait.GaitConfig(dt=dt)
        errs = []
        for name in gait.PAPER_WALKS:
            r = gait.paper_walk(name, cfg=cfg)
            errs.append(np.linalg.norm(r.zmp - r.zmp_ref, axis=1))
        rms[dt] = float(np.sqrt(np.mean(np.concatenate(errs) ** 2)))
    print(f"\nZMP tracking RMS: {1000 * rms[0.005]:.2f} mm at 5 ms, {1000 * rms[0.02]:.2f} mm at 20 ms")
    assert rms[0.005] < 0.7 * rms[0.02]


def test_scripted_walk_with_time_varying_pitch() -> None:
    def eta(t: float) -> float:  # lean forward to 20° during the walk, back up at the end
        return math.radians(20.0) * math.sin(math.pi * min(1.0, t / 2.4)) ** 2

    res = gait.resolve(gait.GaitConfig(), "rcss0")
    plan = gait.paper_plan("turn", res.cfg, res.geo)
    r = gait.run_walk(plan, "rcss0", trunk_pitch=eta)
    assert np.ptp(r.trunk_pitch) == pytest.approx(math.radians(20.0), rel=1e-3)
    _feet_exact("rcss0", r.frames)
    check_com_continuity(r, res.zc)
    assert zmp_margins(r, res.sole).min() >= 0.010


def test_pitch_per_cycle_sequence_equals_callable() -> None:
    res = gait.resolve(gait.GaitConfig(), "3dssl")
    plan = gait.paper_plan("forward", res.cfg, res.geo)
    a = gait.run_walk(plan, trunk_pitch=lambda t: 0.1 * min(1.0, t))
    b = gait.run_walk(plan, trunk_pitch=[0.1 * min(1.0, k * 0.02) for k in range(len(a.t))])
    assert np.array_equal(a.right, b.right) and np.array_equal(a.trunk_yaw, b.trunk_yaw)


def test_trunk_shift_moves_the_trunk_and_keeps_the_footprints() -> None:
    rng = np.random.default_rng(3)
    a, b = gait.WalkGenerator("rcss0"), gait.WalkGenerator("rcss0")
    a.set_command(0.15, 0.0, math.radians(20))
    b.set_command(0.15, 0.0, math.radians(20))
    fa, fb = [], []
    for _ in range(150):
        shift = tuple(rng.uniform(-0.01, 0.01, size=2))
        fa.append(a.step())
        fb.append(b.step(trunk_shift=shift))
        assert fb[-1].trunk[:2] == pytest.approx(np.add(fa[-1].trunk[:2], shift), abs=2e-4)
        assert fb[-1].com == fa[-1].com and fb[-1].right_foot == fa[-1].right_foot
    _feet_exact("rcss0", fb)
    with pytest.raises(gait.GaitError):
        b.step(trunk_shift=(math.inf, 0.0))


def test_paper_generator_is_the_per_cycle_form_of_paper_walk() -> None:
    gen = gait.paper_generator("sideways", math.radians(20.0), model="rcss0")
    frames = []
    while not gen.done:
        frames.append(gen.step())
    r = gait.paper_walk("sideways", math.radians(20.0), model="rcss0")
    assert tuple(frames) == r.frames


def test_append_steps_walks_a_trim_after_the_plan_stands() -> None:
    """A scripted plan, once standing, takes two more steps (a heading trim) and ends there;
    before it stands, or with sides not alternating, it refuses with a typed error."""
    cfg = GaitConfig()
    gen = WalkGenerator("rcss0", cfg, plan=paper_plan("forward", cfg, resolve(cfg, "rcss0").geo))
    right, left = gen.final_feet()
    with pytest.raises(GaitError):
        gen.append_steps([("left", left)])
    while gen.standing_since is None or gen.t < gen.standing_since:
        gen.step()
    mid = (0.5 * (right.x + left.x), 0.5 * (right.y + left.y))
    turn = math.radians(5.0)
    r2, l2 = rotate_about(right, mid, turn), rotate_about(left, mid, turn)
    with pytest.raises(GaitError):
        gen.append_steps([("left", l2), ("left", l2)])
    end0 = gen.plan.end_time
    gen.append_steps([("left", l2), ("right", r2)])
    assert gen.plan.end_time > end0 and not gen.done
    f = gen.step()
    while not gen.done:
        f = gen.step()
    assert f.right_foot[3] == pytest.approx(turn) and f.left_foot[3] == pytest.approx(turn)
    assert f.trunk[3] == pytest.approx(turn, abs=1e-3)
