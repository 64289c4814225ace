"""Unit tests of the skills and the world without a simulator: Balance, the IMU and fall state,
the walk skill (WalkSession) and the omnidirectional schedule (OmniSchedule)."""

from __future__ import annotations

import math

import pytest

from agent.comm.perception import Accel, Gyro, Perception
from agent.model import effector_specs, joint_specs
from agent.scenarios.walk import OmniSchedule, WalkSpec, make_generator
from agent.settings import load_settings
from agent.skills.action import NOTHING, Action
from agent.skills.balance import Balance, BalanceGains
from agent.skills.motion import Servo
from agent.skills.walk import END_CYCLES, HOLD_CYCLES, SETTLE_CYCLES, WalkSession
from agent.world import World
from agent.world.fall import FallDetector
from agent.world.imu import torso_tilt
from gait import GaitConfig, WalkGenerator
from gait.footsteps import Command, command_norm

G = 9.81
JOINTS = {n: 0.0 for n in joint_specs(0)}


def _p(pitch: float = 0.0, roll: float = 0.0, gyro_deg: tuple[float, float, float] = (0.0, 0.0, 0.0),
       t: float = 0.0, joints: dict[str, float] | None = None) -> Perception:
    """A perception of a torso tilted by (pitch, roll) (paper signs) and turning at ``gyro_deg``."""
    # gravity's reaction in the server torso frame (x right, y forward): forward pitch turns +y down
    ax = -G * math.cos(pitch) * math.sin(roll)
    ay = -G * math.sin(pitch)
    az = G * math.cos(pitch) * math.cos(roll)
    return Perception(t, gyro=Gyro("torso", *gyro_deg), accel=Accel("torso", ax, ay, az),
                      joints=JOINTS if joints is None else joints)


def _world(*ps: Perception) -> World:
    w = World(0)
    for p in ps:
        w.update(p)
    return w


# ------------------------------------------------------------------ world: IMU, fall state


def test_torso_tilt_signs() -> None:
    assert torso_tilt(_p(0.3, 0.0)) == pytest.approx((0.3, 0.0))
    assert torso_tilt(_p(0.0, -0.2)) == pytest.approx((0.0, -0.2))
    assert torso_tilt(Perception(0.0)) is None
    assert torso_tilt(Perception(0.0, accel=Accel("a", math.nan, 0.0, G))) is None


def test_tilt_low_pass_and_heading() -> None:
    w = _world(_p(0.0), _p(0.1))
    assert w.imu.tilt_lp == pytest.approx((0.2 * 0.1, 0.0))  # one step of the 0.2 low-pass
    w.imu.zero_heading(_p(gyro_deg=(0.0, 0.0, 10.0)))
    for _ in range(9):
        w.update(_p(gyro_deg=(0.0, 0.0, 10.0)))
    assert w.imu.yaw == pytest.approx(10 * math.radians(10.0) * 0.02)
    # the mean over the window lags the yaw; before this cycle's sample it lags by one more
    assert w.imu.mean_yaw == pytest.approx(math.radians(10.0) * 0.02 * 5.5)
    assert w.imu.mean_yaw_before == pytest.approx(math.radians(10.0) * 0.02 * 5.0)


@pytest.mark.parametrize("eta_deg", [0.0, 20.0, -10.0])
def test_heading_is_about_the_world_vertical(eta_deg: float) -> None:
    """A torso pitched by η turning at ω about the world vertical sees (0, -ω sin η, ω cos η) on
    its gyro (server axes); the heading must still advance at ω."""
    eta, omega = math.radians(eta_deg), 30.0
    gyro = (0.0, -omega * math.sin(eta), omega * math.cos(eta))
    w = _world(*[_p(eta) for _ in range(60)])  # the ACC direction settles
    w.imu.zero_heading(_p(eta, gyro_deg=gyro))
    for _ in range(49):
        w.update(_p(eta, gyro_deg=gyro))
    assert math.degrees(w.imu.heading) == pytest.approx(omega * 50 * 0.02, rel=1e-3)
    # the torso-z yaw (the omnidirectional heading hold's) is cos η of it
    assert math.degrees(w.imu.yaw) == pytest.approx(omega * 50 * 0.02 * math.cos(eta), rel=1e-3)


def test_fall_detector_needs_five_cycles_and_tells_the_side() -> None:
    f = FallDetector(math.radians(50.0))
    for _ in range(4):
        assert not f.update((math.radians(60.0), 0.0))
    assert f.update((math.radians(60.0), 0.0)) and f.side == "front"
    assert not f.update((0.0, 0.0))  # upright again
    for _ in range(5):
        f.update((math.radians(-80.0), 0.0))
    assert f.side == "back"
    assert f.update(None)  # no reading: the state stays


def test_world_lying_on() -> None:
    assert _world(*[_p(math.radians(85.0))] * 10).imu.lying_on(math.radians(60.0)) == "front"
    assert _world(*[_p(math.radians(-85.0))] * 10).imu.lying_on(math.radians(60.0)) == "back"
    assert _world(*[_p(0.0)] * 10).imu.lying_on(math.radians(60.0)) is None


# ------------------------------------------------------------------ Balance

GAINS = BalanceGains(gyro_pitch_ankle=0.05, gyro_roll_ankle=0.04, gyro_roll_hip=0.02,
                     tilt_pitch_ankle=0.3, tilt_roll_hip=0.2, damp_pitch_ankle=0.5,
                     damp_roll_ankle=0.7, damp_roll_hip=0.1, max_correction=math.radians(10.0))


def test_damping_opposes_the_rates_and_acts_on_the_stance_hip_only() -> None:
    # pitching forward at 1 rad/s is GYR.x = -1 rad/s; rolling left at 0.5 rad/s is GYR.y = +0.5
    w = _world(_p(gyro_deg=(-math.degrees(1.0), math.degrees(0.5), 0.0)))
    right, left = Balance(GAINS).damping(w, "right")
    assert right == pytest.approx([0.0, 0.1 * 0.5, 0.0, 0.0, 0.5 * 1.0, 0.7 * 0.5])
    assert left == pytest.approx([0.0, 0.0, 0.0, 0.0, 0.5 * 1.0, 0.7 * 0.5])
    right, left = Balance(GAINS).damping(w, "double")
    assert right[1] == left[1] == pytest.approx(0.05)


def test_damping_is_clipped_and_zero_without_a_gyro() -> None:
    w = _world(_p(gyro_deg=(-math.degrees(20.0), 0.0, 0.0)))
    right, _ = Balance(GAINS).damping(w, "double")
    assert right[4] == pytest.approx(2.0)  # 0.5 * 20 rad/s, clipped at 2 rad/s
    bare = _world(Perception(0.0, accel=Accel("a", 0.0, 0.0, G)))
    assert Balance(GAINS).damping(bare, "left") == ([0.0] * 6, [0.0] * 6)


def test_corrections_hold_the_reference_tilt() -> None:
    b = Balance(GAINS)
    w = _world(*[_p(0.05)] * 60)  # stands leaning 0.05 rad forward: that is upright for it
    b.reference(w)
    for leg in b.corrections(w, "double"):
        assert leg == pytest.approx([0.0] * 6, abs=1e-9)
    for _ in range(120):  # the low-pass settles (0.8^120 ≈ 2e-12)
        w.update(_p(0.05 + 0.02, -0.01))  # leans 0.02 further forward, rolls by -0.01
    right, left = b.corrections(w, "left")
    pitch, roll = torso_tilt(_p(0.05 + 0.02, -0.01))  # (0.07, -0.01) up to the roll's cos
    assert right == pytest.approx([0.0, 0.0, 0.0, 0.0, 0.3 * (pitch - 0.05), 0.0], abs=1e-9)
    assert left == pytest.approx([0.0, 0.2 * roll, 0.0, 0.0, 0.3 * (pitch - 0.05), 0.0], abs=1e-9)
    assert pitch - 0.05 == pytest.approx(0.02, abs=1e-5) and roll == pytest.approx(-0.01)
    for _ in range(60):
        w.update(_p(0.05 + 1.0))
    assert b.corrections(w, "double")[0][4] == pytest.approx(math.radians(10.0))  # max_correction


# ------------------------------------------------------------------ the walk skill

SETTINGS = load_settings(0)


def _session(spec: WalkSpec) -> tuple[WalkSession, OmniSchedule | None]:
    gen = make_generator(spec, 0, SETTINGS)
    sched = OmniSchedule(spec, gen.cfg.lead_in) if spec.name is None else None
    return WalkSession(gen, 0, Servo(0, 19.0), Balance(BalanceGains()), sched), sched


def test_walk_session_phases_and_actions() -> None:
    s, _ = _session(WalkSpec("forward"))
    w = World(0)
    specs = effector_specs(0)
    phases = []
    for k in range(2000):
        w.update(_p(t=0.02 * k))
        a = s.act(w)
        phases.append(s.phase)
        assert set(a.joints) == {sp.effector for sp in joint_specs(0).values()}
        assert all(math.isfinite(v) and abs(v) <= specs[e].max_speed for e, v in a.joints.items())
        if s.done:
            break
    assert phases[: SETTLE_CYCLES + HOLD_CYCLES] == ["settle"] * (SETTLE_CYCLES + HOLD_CYCLES)
    assert phases[SETTLE_CYCLES + HOLD_CYCLES] == "walk" and s.walk_started_at == SETTLE_CYCLES + HOLD_CYCLES
    assert phases[-1] == "done" and phases.count("stand") == END_CYCLES - 1
    assert s.gait_ended_at is not None and len(s.records) == len(phases)
    dx, dy, dyaw = s.planned_displacement()
    assert dx == pytest.approx(0.1, abs=2e-3) and abs(dy) < 2e-3 and abs(dyaw) < 1e-3  # the paper's 0.1 m


def test_walk_session_stops_on_a_fall_and_zeroes_the_heading_at_the_start() -> None:
    s, _ = _session(WalkSpec("forward"))
    w = World(0)
    for k in range(SETTLE_CYCLES + HOLD_CYCLES + 1):
        w.update(_p(t=0.02 * k, gyro_deg=(0.0, 0.0, 5.0)))
        s.act(w)
    assert s.phase == "walk"
    assert w.imu.yaw == pytest.approx(math.radians(5.0) * 0.02)  # counted from the walk's first cycle
    for _ in range(5):
        w.update(_p(math.radians(70.0)))
        a = s.act(w)
    assert s.phase == "fallen" and s.done and a is NOTHING


def test_actions_combine_and_encode_once() -> None:
    walk = Action({"he1": 0.0, "rle1": 0.5})
    head = Action({"he1": 1.0}, say="hi")
    both = walk | head
    assert both.joints == {"he1": 1.0, "rle1": 0.5} and both.say == "hi"
    assert (Action(beam=(-1.0, 0.0, 90.0)) | both).encode() == "(beam -1 0 90)(he1 1)(rle1 0.5)(say hi)"
    with pytest.raises(ValueError):
        Action({"he1": math.nan}).encode()  # no NaN reaches an effector


# ------------------------------------------------------------------ the omni schedule


class _Gen:
    """The part of WalkGenerator the schedule uses: time, config, commands, stop, standing."""

    def __init__(self, cfg: GaitConfig) -> None:
        self.cfg, self.t, self.standing = cfg, 0.0, False
        self.commands: list[tuple[float, float, float, float]] = []
        self.stopped_at: float | None = None

    def set_command(self, vx: float, vy: float = 0.0, omega: float = 0.0) -> None:
        self.commands.append((self.t, vx, vy, omega))

    def stop(self) -> None:
        self.stopped_at = self.t


def _run(sched: OmniSchedule, gen: _Gen, until: float) -> None:
    while gen.t < until - 1e-9:
        sched.update(gen)  # type: ignore[arg-type]
        gen.t = round(gen.t + 0.02, 10)


def test_omni_schedule_starts_and_stops_on_time() -> None:
    gen = _Gen(GaitConfig(vx_max=0.6))
    sched = OmniSchedule(WalkSpec(vx=0.4, seconds=2.0), start=0.6)
    _run(sched, gen, 4.0)
    assert gen.commands == [(0.6, 0.4, 0.0, 0.0)] and gen.stopped_at == pytest.approx(2.6)
    assert not sched.finished(gen)  # type: ignore[arg-type]
    gen.standing = True
    assert sched.finished(gen)  # type: ignore[arg-type]


def test_omni_schedule_heading_hold() -> None:
    cfg = GaitConfig(vx_max=0.6)
    gen = _Gen(cfg)
    heading = {"yaw": 0.1}
    sched = OmniSchedule(WalkSpec(vx=0.6, seconds=3.0), start=0.6, heading_gain=0.5,
                         heading=lambda: heading["yaw"])
    _run(sched, gen, 2.0)
    first, rest = gen.commands[0], gen.commands[1:]
    assert first == (0.6, 0.6, 0.0, 0.0)
    # once per step after the start: ω = -k·yaw, and the command stays inside the limit ellipsoid
    times = [c[0] for c in rest]
    assert times[0] == pytest.approx(0.6 + cfg.step_duration, abs=0.02)
    assert all(b - a == pytest.approx(cfg.step_duration, abs=0.021) for a, b in zip(times, times[1:], strict=False))
    for _, vx, vy, om in rest:
        assert om == pytest.approx(-0.05)
        assert command_norm(cfg, Command(vx, vy, om)) <= 1.0 and vx < 0.6
    heading["yaw"] = 10.0  # a large error is clipped at 0.3 omega_max
    _run(sched, gen, 2.5)
    assert gen.commands[-1][3] == pytest.approx(-0.3 * cfg.omega_max)


def test_omni_schedule_no_heading_hold_while_turning() -> None:
    gen = _Gen(GaitConfig())
    sched = OmniSchedule(WalkSpec(vx=0.1, omega=0.3, seconds=2.0), start=0.0, heading_gain=1.0,
                         heading=lambda: 0.5)
    _run(sched, gen, 1.5)
    assert gen.commands == [(0.0, 0.1, 0.0, 0.3)]


def test_walk_generator_is_driven_by_the_schedule() -> None:
    """The real pairing: the schedule's command reaches the gait, which walks and then stands."""
    spec = WalkSpec(vx=0.2, seconds=1.0)
    gen = make_generator(spec, 0, SETTINGS)
    assert isinstance(gen, WalkGenerator)
    sched = OmniSchedule(spec, gen.cfg.lead_in)
    for _ in range(1000):
        sched.update(gen)
        if sched.finished(gen):
            break
        gen.step()
    assert sched.started and sched.stopped and gen.standing
