"""Own pose on the field from the flags and goal posts seen, and the ball in field coordinates.

rcssserver3d reports each landmark as ``(pol d h v)`` in the head frame (PROTOCOL.md §8: h = 0
straight ahead, positive to the left; v the elevation), every 3rd cycle, with noise. A sighting is
carried through the neck (hj1, hj2; geometry from ``config/nao_model.json``) into the torso frame,
levelled with the accelerometer's tilt, and matched to the landmarks' field positions by a 2-D
least-squares rigid fit; a Kalman filter over (x, y, θ) folds the fits in, with the gyro's yaw
rate (and, when given, the gait's odometry) between views. The ball gets a constant-velocity
Kalman filter in field coordinates.

Frames: field x toward the opponents' goal, y to the left (the team's own frame: the right team
sees the field turned by 180°); θ is the heading of the torso's forward axis; SI units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache, lru_cache

import numpy as np
from scipy.spatial.transform import Rotation

import config
from agent.comm.perception import Perception, Polar
from agent.world.field import Field
from agent.world.imu import body_rates, torso_tilt

CYCLE = 0.02
#: Vision noise of rcssserver3d (naoneckhead.rsg): σ of the angles (rad), of d (fraction of d),
#: plus the fixed calibration offset of up to 5 mm per axis.
SIGMA_ANGLE = math.radians(0.15)
SIGMA_DIST = 0.000965
#: Process noise per cycle of the pose filter: position (m) and heading (rad), walking.
Q_POS = 0.01
Q_HEADING = math.radians(0.5)
#: Complementary tilt filter: per cycle, the share of the accelerometer's tilt (the gyro carries the
#: rest). While walking the ACC tilt swings by ±6° around the true one (foot impacts, sway); the
#: projection of a landmark 28 m away is off by d·(1 − cos δ), 0.4 m at δ = 10°.
TILT_ACC_SHARE = 0.03
#: Least landmarks for a pose fit (two fix position and heading in the plane).
MIN_LANDMARKS = 2
#: A fit this far (Mahalanobis distance) from the estimate is an outlier, or the robot was moved
#: (beam, referee, a fall): after :data:`JUMP_FITS` such fits in a row the filter restarts from the fit.
GATE = 5.0
JUMP_FITS = 2


_Q = np.diag([Q_POS ** 2, Q_POS ** 2, Q_HEADING ** 2])


@dataclass(frozen=True, slots=True)
class Pose2D:
    """Position (m) and heading (rad, in (−π, π]) on the field."""

    x: float
    y: float
    theta: float


def wrap(a: float) -> float:
    """Angle in (−π, π]."""
    return math.atan2(math.sin(a), math.cos(a))


def landmarks(f: Field, side: str = "left") -> dict[str, np.ndarray]:
    """Field positions (x, y, z) of the goal posts and corner flags in ``side``'s team frame."""
    hl, hw, hg = f.half_length, f.half_width, f.goal_width / 2
    pts = {"G1L": (-hl, hg, f.goal_height), "G2L": (-hl, -hg, f.goal_height),
           "G1R": (hl, hg, f.goal_height), "G2R": (hl, -hg, f.goal_height),
           "F1L": (-hl, hw, 0.0), "F2L": (-hl, -hw, 0.0), "F1R": (hl, hw, 0.0), "F2R": (hl, -hw, 0.0)}
    flip = np.array([-1.0, -1.0, 1.0]) if side == "right" else np.ones(3)
    return {k: np.array(v) * flip for k, v in pts.items()}


@dataclass(frozen=True, eq=False)
class Neck:
    """The neck chain of the NAO model (server torso axes: x right, y forward, z up)."""

    yaw_anchor: np.ndarray  # hj1
    yaw_axis: np.ndarray
    pitch_anchor: np.ndarray  # hj2
    pitch_axis: np.ndarray
    camera: np.ndarray  # head centre in the zero pose

    def camera_pose(self, hj1: float, hj2: float) -> tuple[np.ndarray, np.ndarray]:
        """(rotation head → torso, camera position in the torso frame) at these head angles (rad)."""
        return _camera_pose(self, hj1, hj2)


@lru_cache(maxsize=256)  # the head mostly holds still: the same angles every cycle
def _camera_pose(n: Neck, hj1: float, hj2: float) -> tuple[np.ndarray, np.ndarray]:
    r1 = Rotation.from_rotvec(hj1 * n.yaw_axis).as_matrix()
    r2 = Rotation.from_rotvec(hj2 * n.pitch_axis).as_matrix()
    camera = n.yaw_anchor + r1 @ (n.pitch_anchor - n.yaw_anchor + r2 @ (n.camera - n.pitch_anchor))
    return r1 @ r2, camera


@cache
def neck() -> Neck:
    """The neck of ``config/nao_model.json`` (the same for robot types 0–4)."""
    m = config.nao_model()
    joints = {j["perceptor"]: j for j in m["joints"]}
    head = next(b for b in m["bodies"] if b["name"] == "head")
    return Neck(np.array(joints["hj1"]["anchor"], float), np.array(joints["hj1"]["axis"], float),
                np.array(joints["hj2"]["anchor"], float), np.array(joints["hj2"]["axis"], float),
                np.array(head["position"], float))


def head_point(pol: Polar) -> np.ndarray:
    """A sighting as a point in the head frame (x right, y forward, z up), m."""
    h, v = pol.horizontal_rad, pol.vertical_rad
    return pol.distance * np.array([-math.cos(v) * math.sin(h), math.cos(v) * math.cos(h), math.sin(v)])


def level_frame(tilt: tuple[float, float] | None) -> np.ndarray:
    """Rows: the level forward, left and up axes in server torso coordinates, from the torso's
    (pitch, roll) in paper signs (:func:`agent.world.imu.torso_tilt`); upright when unknown."""
    pitch, roll = tilt if tilt is not None else (0.0, 0.0)
    ux, uy, uz = -math.tan(roll), -math.tan(pitch), 1.0  # ACC direction: (ax, ay, az) ∝ this
    n = math.sqrt(ux * ux + uy * uy + uz * uz)
    ux, uy, uz = ux / n, uy / n, uz / n
    fx, fy, fz = -uy * ux, 1.0 - uy * uy, -uy * uz  # torso forward (0, 1, 0) less its up part
    n = math.sqrt(fx * fx + fy * fy + fz * fz)
    fx, fy, fz = fx / n, fy / n, fz / n
    return np.array([[fx, fy, fz], [uy * fz - uz * fy, uz * fx - ux * fz, ux * fy - uy * fx], [ux, uy, uz]])


def local_points(pols: list[Polar], hj1: float, hj2: float,
                 tilt: tuple[float, float] | None) -> np.ndarray:
    """Sightings as level body-frame points (forward, left, up from the torso centre), n × 3."""
    rot, cam = neck().camera_pose(hj1, hj2)
    torso = np.array([head_point(p) for p in pols]) @ rot.T + cam
    return torso @ level_frame(tilt).T


def fit_pose(local_xy: np.ndarray, field_xy: np.ndarray) -> tuple[Pose2D, float]:
    """The rigid 2-D transform taking ``local_xy`` onto ``field_xy`` (n × 2 each, n ≥ 2) in the
    least-squares sense (Procrustes), and the rms residual (m)."""
    if len(local_xy) < MIN_LANDMARKS:
        raise ValueError(f"a pose fit needs {MIN_LANDMARKS} points, got {len(local_xy)}")
    lc, fc = local_xy.mean(axis=0), field_xy.mean(axis=0)
    a, b = local_xy - lc, field_xy - fc
    theta = math.atan2(float(np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])),
                       float(np.sum(a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1])))
    c, s = math.cos(theta), math.sin(theta)
    rot = np.array([[c, -s], [s, c]])
    t = fc - rot @ lc
    rms = float(np.sqrt(np.mean(np.sum((local_xy @ rot.T + t - field_xy) ** 2, axis=1))))
    return Pose2D(float(t[0]), float(t[1]), theta), rms


def _head_angles(p: Perception) -> tuple[float, float]:
    return p.joints.get("hj1", 0.0), p.joints.get("hj2", 0.0)


@lru_cache(maxsize=8)
def _ball_model(dt: float, decay: float, q_acc: float) -> tuple[np.ndarray, np.ndarray]:
    """Transition matrix and process noise of the ball over ``dt`` (constant velocity, decaying)."""
    F = np.array([[1, 0, dt, 0], [0, 1, 0, dt], [0, 0, decay, 0], [0, 0, 0, decay]])
    G = np.array([[dt * dt / 2, 0], [0, dt * dt / 2], [dt, 0], [0, dt]])
    return F, q_acc ** 2 * (G @ G.T)


class BallFilter:
    """Constant-velocity Kalman filter of the ball on the field (x, y, vx, vy)."""

    ROLL_DECAY = 0.98  # per cycle: the rolling ball slows down
    Q_ACC = 0.5  # m/s² of unmodelled acceleration (kicks, bounces)

    def __init__(self) -> None:
        self.x: np.ndarray | None = None
        self.P = np.eye(4)
        self.last_seen: float | None = None  # server time of the last sighting

    def predict(self, dt: float = CYCLE) -> None:
        if self.x is None:
            return
        F, Q = _ball_model(dt, self.ROLL_DECAY, self.Q_ACC)
        self.x = F @ self.x
        self.P = F @ self.P @ F.T + Q

    def correct(self, xy: np.ndarray, sigma: float, time: float | None) -> None:
        if self.x is None:
            self.x = np.array([xy[0], xy[1], 0.0, 0.0])
            self.P = np.diag([sigma ** 2, sigma ** 2, 1.0, 1.0])
        else:
            H = np.hstack([np.eye(2), np.zeros((2, 2))])
            S = H @ self.P @ H.T + sigma ** 2 * np.eye(2)
            K = self.P @ H.T @ np.linalg.inv(S)
            self.x = self.x + K @ (xy - H @ self.x)
            self.P = (np.eye(4) - K @ H) @ self.P
        self.last_seen = time

    @property
    def position(self) -> tuple[float, float] | None:
        return None if self.x is None else (float(self.x[0]), float(self.x[1]))


class Localisation:
    """Kalman filter of the own pose (x, y, θ) from landmark fits, gyro yaw and odometry; the ball.

    Call :meth:`update` once per cycle with the perception; :attr:`pose` is None until the first
    fit (or a :meth:`reset` to a known pose, e.g. the beam)."""

    def __init__(self, f: Field, side: str = "left") -> None:
        self.marks = landmarks(f, side)
        self.x: np.ndarray | None = None
        self.P = np.eye(3)
        self.ball = BallFilter()
        self.fits = 0  # pose fits folded in
        self.last_fit: Pose2D | None = None
        self._far = 0  # fits in a row beyond the gate
        self.tilt: tuple[float, float] | None = None  # (pitch, roll), gyro + accelerometer

    def reset(self, pose: Pose2D, sigma_pos: float = 0.1, sigma_heading: float = math.radians(5)) -> None:
        """Start from a known pose (e.g. where the robot was beamed)."""
        self.x = np.array([pose.x, pose.y, pose.theta])
        self.P = np.diag([sigma_pos ** 2, sigma_pos ** 2, sigma_heading ** 2])

    def set_side(self, side: str, f: Field) -> None:
        """The team frame of ``side`` (known after the handshake)."""
        self.marks = landmarks(f, side)

    @property
    def pose(self) -> Pose2D | None:
        return None if self.x is None else Pose2D(float(self.x[0]), float(self.x[1]), wrap(float(self.x[2])))

    def predict(self, yaw_rate: float, odometry: tuple[float, float] = (0.0, 0.0), dt: float = CYCLE) -> None:
        """Move the estimate by the gyro yaw rate (rad/s) and a body-frame displacement (m)."""
        self.ball.predict(dt)
        if self.x is None:
            return
        th = self.x[2]
        c, s = math.cos(th), math.sin(th)
        dx, dy = odometry
        self.x = self.x + np.array([c * dx - s * dy, s * dx + c * dy, yaw_rate * dt])
        self.P += _Q

    def _update_tilt(self, p: Perception) -> tuple[float, float] | None:
        acc = torso_tilt(p)
        t = self.tilt
        if t is None:
            self.tilt = acc
            return acc
        rp, rr = body_rates(p)
        t = (t[0] + rp * CYCLE, t[1] + rr * CYCLE)
        if acc is not None:
            k = TILT_ACC_SHARE
            t = (t[0] + k * (acc[0] - t[0]), t[1] + k * (acc[1] - t[1]))
        self.tilt = t
        return t

    def update(self, p: Perception, odometry: tuple[float, float] = (0.0, 0.0)) -> Pose2D | None:
        """One cycle: predict with the gyro (and ``odometry``), then fold in what vision saw."""
        tilt = self._update_tilt(p)
        self.predict(p.gyro.rad_s[2] if p.gyro is not None else 0.0, odometry)
        v = p.vision
        if v is None:
            return self.pose
        hj1, hj2 = _head_angles(p)
        seen = [(n, pol) for n, pol in v.landmarks.items() if n in self.marks]
        if len(seen) >= MIN_LANDMARKS:
            local = local_points([pol for _, pol in seen], hj1, hj2, tilt)
            field_xy = np.array([self.marks[n][:2] for n, _ in seen])
            fit, rms = fit_pose(local[:, :2], field_xy)
            self._correct(fit, rms, float(np.mean([pol.distance for _, pol in seen])), len(seen))
        if v.ball is not None and self.x is not None:
            b = local_points([v.ball], hj1, hj2, tilt)[0]
            th = self.x[2]
            c, s = math.cos(th), math.sin(th)
            xy = self.x[:2] + np.array([c * b[0] - s * b[1], s * b[0] + c * b[1]])
            sigma = 0.05 + 0.02 * v.ball.distance + 0.5 * math.sqrt(self.P[0, 0] + self.P[1, 1])
            self.ball.correct(xy, sigma, p.time)
        return self.pose

    def _correct(self, fit: Pose2D, rms: float, mean_distance: float, n: int) -> None:
        self.last_fit = fit
        self.fits += 1
        z = np.array([fit.x, fit.y, fit.theta])
        # a fit is as good as its residual and the angles' lever arm; few landmarks: worse heading
        sp = max(rms, 0.05 + mean_distance * (SIGMA_ANGLE + SIGMA_DIST)) * math.sqrt(4.0 / n)
        sh = max(math.radians(2.0), sp / max(mean_distance, 1.0))
        R = np.diag([sp ** 2, sp ** 2, sh ** 2])
        if self.x is None:
            self.x, self.P = z, R
            return
        innov = z - self.x
        innov[2] = wrap(innov[2])
        S = self.P + R
        if float(innov @ np.linalg.solve(S, innov)) > GATE ** 2:
            self._far += 1
            if self._far >= JUMP_FITS:  # moved: start again from the fit
                self.x, self.P, self._far = z, R, 0
            return
        self._far = 0
        K = self.P @ np.linalg.inv(S)
        self.x = self.x + K @ innov
        self.x[2] = wrap(self.x[2])
        self.P = (np.eye(3) - K) @ self.P
