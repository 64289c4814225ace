"""Key-frame get-up motions of the simulated NAO, from lying on the front or on the back.

A :class:`KeyFrame` is a symmetric pose in server angles (degrees, right side; the left side is
mirrored) reached in ``duration`` seconds by smooth (cosine) interpolation from the previous one,
then held for ``hold`` seconds. :class:`GetUp` waits until the fallen robot lies still, plays the
sequence for the side (:func:`sequence`: :data:`GETUP_FRONT`, :data:`GETUP_BACK`) from the
joints' angles of then, and ends in the walk's standing crouch (:func:`crouch_pose`), so that a
:class:`~agent.skills.walk.WalkSession` can start from it.

Both motions lean on the hip yaw-pitch joints (lj1 near -90°): with the legs opened like a frog's
the trunk can lean over the feet although the hip pitch stops at 100°. The key frames were
designed by hand on the embedded simulator (mjsim) and their angles and timings then tuned there
by a CMA-ES search over falls of several kinds and all robot types (the last, quick push up into
the squat is a little dynamic). They rely on there being no self-collision (as in rcssserver3d
before kick-off; in play rcssserver3d freezes joints whose boxes sink into each other > 4 cm).

On rcssserver3d 0.7.3 (ODE) the front get-up fails for every type and the back one for types
1-3 (issue #12; ``nao3d getup SIDE --server ...`` measures it). Watched from the monitor: ODE's
contacts have mu = infinity and slide only by force-dependent slip (5e-3 m/s per N), so the
phases that drag a loaded contact over the ground stall the 10 N m motors - the frog's knees
(lj1 at -19° of -89° at the end of its frame), the push (knee at -95° of -48°), the closing of
the frog legs in the squat. From the back the legs close only after the squat, and closing lj1
with the feet stuck pitches the pelvis back: types 1-3 end the squat leaning back 20° with the
mass behind the heels and fall on their backs (types 0 and 4 stay over their feet). The embedded
simulator's mu = 1 lets those contacts slide, which is why the motions pass there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from agent.comm.perception import Perception
from agent.model import joint_specs
from agent.skills.action import Action
from agent.skills.motion import CYCLE, Servo, smooth_step
from agent.world import World
from naohip import LegModel, paper_to_server, solve_independent

#: Mirror signs right → left: the y- and z-axis joints change sign, the x-axis joints (and lj1) not.
ARM_MIRROR = (1.0, -1.0, -1.0, -1.0)
LEG_MIRROR = (1.0, -1.0, 1.0, 1.0, 1.0, -1.0)
GETUP_GAIN = 20.0  # servo gain (1/s): stiffer than walking, the motions carry the whole body
HOLD_GAIN = 7.5  # servo gain from the final crouch's hold on (the walk's; a stiff servo sways)
SETTLE_RATE = 0.5  # rad/s: the trunk lies still once the gyro stays below this for SETTLE_CYCLES
SETTLE_CYCLES = 3
SETTLE_MAX = 1.0  # s: start the motion after this long even if the robot still moves
RETRY_TILT = math.radians(60.0)  # trunk tilt at the end of the motion that means it failed
#: From the final crouch on, gyro damping on the ankle pitch (rad/s of ankle pitch velocity per
#: rad/s of trunk pitch rate, as the walk's ``damp_pitch_ankle``): the momentum left from the push
#: up otherwise rocks the robot heel to toe on the soft holding servo for seconds.
CROUCH_DAMP = 0.5


@dataclass(frozen=True, slots=True)
class KeyFrame:
    """A symmetric pose (right-side server angles in degrees), reached in ``duration`` s."""

    duration: float
    arm: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)  # aj1..aj4
    leg: tuple[float, float, float, float, float, float] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # lj1..lj6
    head: tuple[float, float] = (0.0, 0.0)  # hj1, hj2
    hold: float = 0.0  # s to stay in the pose after reaching it
    name: str = ""
    crouch: bool = False  # the pose is the walk's standing crouch (:func:`crouch_pose`)

    def targets(self) -> dict[str, float]:
        """Server targets in radians for both sides, by perceptor name."""
        t = {"hj1": math.radians(self.head[0]), "hj2": math.radians(self.head[1])}
        for i, (a, s) in enumerate(zip(self.arm, ARM_MIRROR, strict=True), start=1):
            t[f"raj{i}"] = math.radians(a)
            t[f"laj{i}"] = math.radians(s * a)
        for i, (a, s) in enumerate(zip(self.leg, LEG_MIRROR, strict=True), start=1):
            t[f"rlj{i}"] = math.radians(a)
            t[f"llj{i}"] = math.radians(s * a)
        return t


# fmt: off
#: From the front: knees under the hips with the hands ahead of the head; the hip yaw-pitch joints
#: open the legs (frog) while the arms sweep back, so that the hips drop between the feet; arms
#: forward to bring the mass over the feet, a quick push up into a squat, then the crouch.
GETUP_FRONT: tuple[KeyFrame, ...] = (
    KeyFrame(0.33, arm=(64, -9, 0, 0), leg=(0, 0, 76, -113, 74, 0), name="tuck"),
    KeyFrame(0.4, arm=(20, -26, 0, 27), leg=(-89, 0, 75, -108, 71, 0), name="frog"),
    KeyFrame(0.44, arm=(83, -18, 0, 29), leg=(-89, 0, 99, -124, 74, 0), name="arms forward"),
    KeyFrame(0.29, arm=(70, -13, 0, 18), leg=(-89, 0, 99, -44, 74, 0), name="push"),
    KeyFrame(0.1, arm=(9, -12, 0, 0), leg=(-73, 0, 26, -129, 57, 0), name="up"),
    KeyFrame(0.51, arm=(43, -13, 0, 7), leg=(-20, 0, 5, -55, 36, 0), name="squat"),
    KeyFrame(0.42, hold=0.2, crouch=True, name="crouch"),
)

#: From the back: jack-knife (legs up and down) to sit up with the hands behind, knees folded with
#: the hip yaw-pitch joints near -90 (frog legs, which lets the trunk lean over the feet), arms
#: swung forward around the knees (wide, so that no arm box sinks into a leg by more than the
#: 4 cm rcssserver3d's self-collision rule allows), then the same kind of push up into the squat.
GETUP_BACK: tuple[KeyFrame, ...] = (
    KeyFrame(0.25, arm=(-118, -20, 0, 0), name="hands back"),
    KeyFrame(0.25, arm=(-118, -20, 0, 0), leg=(0, 0, 98, 0, 0, 0), name="legs up"),
    KeyFrame(0.2, arm=(-118, -20, 0, 0), name="legs down"),
    KeyFrame(0.4, arm=(-118, -20, 0, 0), leg=(0, 0, 98, -60, 0, 0), name="sit up"),
    KeyFrame(0.47, arm=(-119, -90, 0, 26), leg=(-76, 0, 94, -82, 51, 0), name="fold"),
    KeyFrame(0.46, arm=(28, -60, 0, 0), leg=(-89, 0, 86, -90, 70, 0), name="arms forward"),
    KeyFrame(0.1, arm=(97, -8, 0, 4), leg=(-89, 0, 97, -77, 6, 0), name="push"),
    KeyFrame(0.18, arm=(34, -45, 0, 21), leg=(-56, 0, -6, -129, 33, 0), name="up"),
    KeyFrame(0.19, arm=(115, -19, 0, 49), leg=(-28, 0, 26, -65, 34, 0), name="squat"),
    KeyFrame(0.8, hold=0.2, crouch=True, name="crouch"),
)
#: From the back for type 3 (longest legs, widest hips): the same phases, a slower jack-knife. The
#: old last four frames left the mass behind the heels on mujoco 4.1 (it fell back after standing):
#: re-tuned by a random search over 8 falls (tip angles, headings, seeds) on 4.1, then checked on
#: 4.0.1 and 4.1.0 with falls not searched; the crouch comes slowly (0.7 s), without a hold (5 s).
GETUP_BACK_TYPE3: tuple[KeyFrame, ...] = (
    KeyFrame(0.25, arm=(-118, -20, 0, 0), name="hands back"),
    KeyFrame(0.35, arm=(-118, -20, 0, 0), leg=(0, 0, 98, 0, 0, 0), name="legs up"),
    KeyFrame(0.3, arm=(-118, -20, 0, 0), name="legs down"),
    KeyFrame(0.4, arm=(-118, -20, 0, 0), leg=(0, 0, 98, -60, 0, 0), name="sit up"),
    KeyFrame(0.56, arm=(-108, -73, 0, 0), leg=(-63, 0, 91, -96, 59, 0), name="fold"),
    KeyFrame(0.44, arm=(6, -48, 0, 17), leg=(-84, 0, 92, -94, 58, 0), name="arms forward"),
    KeyFrame(0.18, arm=(74, -32, 0, 36), leg=(-79, 0, 99, -65, 45, 0), name="push"),
    KeyFrame(0.1, arm=(10, -1, 0, 44), leg=(-75, 0, 24, -99, 63, 0), name="up"),
    KeyFrame(0.24, arm=(100, -21, 0, 11), leg=(-72, 0, 27, -57, 11, 0), name="squat"),
    KeyFrame(0.7, crouch=True, name="crouch"),
)
# fmt: on

SEQUENCES = {"front": GETUP_FRONT, "back": GETUP_BACK}
#: Robot types that need their own sequence for a side.
TYPE_SEQUENCES: dict[tuple[str, int], tuple[KeyFrame, ...]] = {("back", 3): GETUP_BACK_TYPE3}


def sequence(side: str, robot_type: int = 0) -> tuple[KeyFrame, ...]:
    """The key frames GetUp plays for ``side`` ('front' or 'back') and ``robot_type``."""
    if side not in SEQUENCES:
        raise ValueError(f"side must be 'front' or 'back', not {side!r}")
    return TYPE_SEQUENCES.get((side, robot_type), SEQUENCES[side])


def crouch_pose(robot_type: int, leg_bend: float) -> dict[str, float]:
    """The walk's standing crouch (server targets, radians): feet flat under the hips, upright.

    ``leg_bend`` (m) is how far the trunk is lowered below straight legs (the gait's
    ``leg_bend`` of ``robot_type``, as in :meth:`WalkSession.crouch_targets`).
    """
    m = LegModel.preset(f"rcss{robot_type}")
    z = -(float(m.sole_height) - leg_bend)
    sol = solve_independent(m, (-m.Kx, -m.Hy, z), (-m.Kx, m.Hy, z), 0.0, 0.0, 0.0)
    t = {name: 0.0 for name in joint_specs(robot_type)}
    t.update(paper_to_server(sol.right, sol.left, robot_type))
    return t


class GetUp:
    """Plays the get-up of ``side`` ('front' or 'back') cycle by cycle; ``done`` once standing.

    The motion starts from the joints' angles in the first perception and ends in the walk's
    crouch (:attr:`final`, appended if the sequence does not end with a ``crouch`` frame). From
    that frame's hold on the servo gain drops to :data:`HOLD_GAIN`, and from its start the ankle
    pitch is gyro-damped (:data:`CROUCH_DAMP`); after ``done``, :meth:`cycle` keeps holding the pose.
    If the trunk still lies (mean accelerometer of the last 10 cycles tilted over
    :data:`RETRY_TILT`) when the motion ends, it starts again for the side it lies on, up to
    ``retries`` times.
    """

    def __init__(self, robot_type: int, side: str, servo: Servo | None = None,
                 frames: tuple[KeyFrame, ...] | None = None, retries: int = 1, *,
                 leg_bend: float) -> None:
        """``servo`` defaults to one of gain :data:`GETUP_GAIN` (its gain is changed while holding);
        ``frames`` replaces the sequence of :func:`sequence` (for the first attempt); ``leg_bend``
        is the gait's (m), for the final crouch (:func:`crouch_pose`)."""
        seq = sequence(side, robot_type)  # (checks the side)
        self.robot_type = robot_type
        self.servo = servo or Servo(robot_type, GETUP_GAIN)
        self._gain = self.servo.ctrl.gain
        self.final = crouch_pose(robot_type, leg_bend)
        self.retries = retries
        self.attempts = 0
        self.settle_cycles = 0  # cycles spent waiting for the robot to lie still (all attempts)
        self._begin(side, seq if frames is None else frames)

    def _begin(self, side: str, seq: tuple[KeyFrame, ...]) -> None:
        self.side = side
        self.attempts += 1
        if not seq or not seq[-1].crouch:
            seq = (*seq, KeyFrame(0.6, hold=0.2, crouch=True, name="crouch"))
        # (motion time, hold time, targets) of every key frame; joints a frame leaves out go to 0
        self._segments: list[tuple[float, float, dict[str, float]]] = []
        for f in seq:
            if f.crouch:
                tg = dict(self.final)
            else:
                tg = {n: 0.0 for n in self.final}
                tg.update({n: v for n, v in f.targets().items() if n in tg})
            self._segments.append((f.duration, f.hold, tg))
        self.duration = sum(d + h for d, h, _ in self._segments)
        self._hold_from = self.duration - self._segments[-1][1]
        self._damp_from = self.duration - sum(self._segments[-1][:2])  # the final crouch's start
        self._start: dict[str, float] | None = None
        self._still = 0
        self.servo.ctrl.gain = self._gain
        self.k = 0

    @property
    def done(self) -> bool:
        """True once the whole sequence, ending in the crouch pose, has been played (``duration``
        seconds after the robot was found lying still) and no retry follows."""
        return self.k * CYCLE >= self.duration - 1e-9

    def targets_at(self, t: float) -> dict[str, float]:
        """Interpolated server targets (radians) ``t`` seconds after the start."""
        prev = self._start if self._start is not None else self.final
        for dur, hold, tg in self._segments:
            if t < dur:
                s = smooth_step(t / dur)
                return {n: prev.get(n, v) + (v - prev.get(n, v)) * s for n, v in tg.items()}
            t -= dur
            if t < hold:
                return dict(tg)
            t -= hold
            prev = tg
        return dict(self.final)

    def act(self, world: World) -> Action:
        """Joint velocities for this cycle (targets two cycles ahead, see :class:`Servo`).

        Until the robot lies still (gyro, at most :data:`SETTLE_MAX`) the joints go to the zero
        pose (arms forward, legs straight); then the key frames start from the angles of then.
        """
        p = world.p
        if self._start is not None and (self.k + 1) * CYCLE >= self.duration - 1e-9 \
                and self.attempts <= self.retries:
            lying = world.imu.lying_on(RETRY_TILT)  # mean of the last 10 ACC readings
            if lying is not None:
                self._begin(lying, sequence(lying, self.robot_type))
        if self._start is None:
            rate = math.hypot(*p.gyro.rad_s) if p.gyro is not None else 0.0
            self._still = self._still + 1 if rate < SETTLE_RATE else 0
            if self._still < SETTLE_CYCLES and self.settle_cycles * CYCLE < SETTLE_MAX * self.attempts:
                self.settle_cycles += 1
                zero = {n: 0.0 for n in self.final}
                return self.servo.action(p.joints, zero, zero)
            self._start = {n: p.joints.get(n, 0.0) for n in self.final}
            self.servo.reset()
        t = self.k * CYCLE
        t1, t2 = self.targets_at(t + CYCLE), self.targets_at(t + 2 * CYCLE)
        if t >= self._hold_from - 1e-9:
            self.servo.ctrl.gain = HOLD_GAIN
        self.k += 1
        extra = _ankle_damping(p) if t >= self._damp_from - 1e-9 else None
        return self.servo.action(p.joints, t2, t1, extra)


def _ankle_damping(p: Perception) -> dict[str, float] | None:
    """Ankle pitch velocities (rad/s, server signs) opposing the trunk's pitch rate: a forward
    rate (paper signs, -GYR.x) leans the shanks back, which is a lower lj5."""
    if p.gyro is None or not math.isfinite(p.gyro.rad_s[0]):
        return None
    v = CROUCH_DAMP * p.gyro.rad_s[0]  # = -CROUCH_DAMP * (forward pitch rate)
    return {"rlj5": v, "llj5": v}
