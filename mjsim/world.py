"""The physics world: field, goals, ball and any number of NAOs in one MuJoCo model.

Physics choices (rcssserver3d uses ODE with one 0.02 s ``dWorldStep`` per cycle):

* (The values here are the ``legacy`` physics profile, mjsim/physics.py and config/physics.toml;
  ``default`` adds ``stop_release`` (see the joint stops below), ``calibrated`` also softer
  friction, ``impratio`` 0.05, identified against rcssserver3d's recordings.)
* Timestep 5 ms, 4 substeps per 20 ms cycle (10 ms x 2 let loaded feet slide 2 cm in the
  sway test), semi-implicit Euler (no joint damping or actuators, so ``implicitfast`` adds
  nothing but cost), Newton solver, elliptic friction cone (the pyramidal cone lets the feet
  sink at high friction).
* Friction: ODE's contacts have mu = infinity and slip only through force-dependent slip
  (5e-3 m/s/N). We use mu = 1.0 (robot parts and ground), which in practice means no sliding
  of a loaded foot during walking; this matches how walks behave on rcssserver3d (feet stay
  put while loaded) better than a low mu would. Small torsional friction keeps a standing foot
  from spinning. Contact softness: solref 0.01 s / damping ratio 1 (ODE foot-ground: ERP 0.4,
  CFM 1e-4, i.e. stiff and well damped).
* Motors: velocity constraints with bounded force, 10 N m (see robot.py). MuJoCo's constraints
  are soft, so a loaded joint held at 0 rad/s would creep (about 1 deg/s); the world therefore
  integrates the commanded angle and adds ``HOLD_GAIN * (reference - angle)`` to the motor's
  target rate, the reference never leading the joint by more than ``HOLD_SLACK`` (so a blocked
  joint does not wind up). Unloaded joints move exactly at the commanded rate (1 rad/s =
  1.15 deg per cycle, as upstream). Joint stops: MuJoCo limits, slightly elastic (ODE: stop
  ERP 0.8, bounce 1); commands are ignored while a joint is at or beyond a stop, as upstream.
  With ``stop_release`` a motor does not push a joint further out of its stop, so the stop brings
  it back in and the next command is accepted (ODE's bouncing stop does that; without it a joint
  driven into a stop stayed there, every command ignored).
* Unlike ODE, no auto-disable: robots placed by beam/init/trainer do not hover.
* The robots have no self-collision; robots collide with each other, the ball, the goals.
* Ball: radius 0.042 m, mass 0.026 kg, linear drag 0.01 N/(m/s) as in ball.rsg; rolling
  friction 0.006 m fitted to the trainer run upstream ((ball (vel 2 0 0)) rolls 0.54 m in
  0.5 s there, 0.55 m here).
* Collision midphase (BVH) off: the only body with several geoms is the static world (plane,
  goals, walls), where the tree costs more than the bounding-sphere tests it saves. MuJoCo
  sorts the midphase's contacts into the order of the plain pair loop, so the contacts and the
  physics are the same either way (checked bit for bit).
* Every state is checked after stepping; a non-finite value restores the last good state with
  zero velocities (NaN never reaches the wire).

The model is recompiled when a robot joins or leaves; the state of everything else is kept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from mjsim import robot as rb
from mjsim.field import BALL_MASS, BALL_RADIUS, FIELD_LENGTH, GOAL_DEPTH, GOAL_WIDTH
from mjsim.physics import Physics, load

CYCLE = 0.02
NOSLIP = 0
#: Creep correction of the motors (1/s) and the largest reference lead it may act on (rad).
HOLD_GAIN = 40.0
HOLD_SLACK = 0.05
GRAVITY = 9.81
BALL_DRAG = 0.01
MAX_ROBOTS = 30
ALL_BITS = (1 << (MAX_ROBOTS + 1)) - 1


_EFC3 = np.arange(3)
_GRAVITY_UP = np.array([0.0, 0.0, GRAVITY])
_sum = np.add.reduce
_DEG = 180.0 / math.pi  # np.degrees(x) is x * _DEG
_SIDES = np.array([[-1.0], [1.0]])  # sign of a contact force on (geom1, geom2)
#: the ufunc behind np.clip for float arrays with both bounds (without its Python wrappers)
_clip = getattr(getattr(np, "_core", None), "umath", np).clip


@dataclass(frozen=True)
class Pose:
    """A rigid pose: position (m) and 3x3 rotation (columns = body axes in world)."""

    pos: np.ndarray
    rot: np.ndarray


@dataclass(frozen=True)
class FootForce:
    """FRP of one foot/toe: force-weighted contact point and summed force, in the part frame."""

    name: str
    point: np.ndarray
    force: np.ndarray


class _RobotState:
    """Per-robot mutable data that survives model recompiles."""

    def __init__(self, key: int, rtype: int) -> None:
        self.key = key
        self.rtype = rtype
        self.spec = rb.robot_type(rtype)
        n = len(self.spec.joints)
        # targets, qref, prev_vel and acc are views into the World's arrays of every robot
        # (rebound on each model build)
        self.targets = np.zeros(n)
        self.qref = np.zeros(n)  # integrated commanded angle (creep correction)
        self.ref_ok = False  # False: qref restarts from the current angles at the next step
        self.prev_vel = np.zeros(3)
        self.has_prev = False  # False: the first step after creation
        self.acc = np.zeros(3)
        self.saved: tuple[np.ndarray, np.ndarray] | None = None  # (qpos, qvel) across rebuilds
        # filled by World._bind
        self.qadr = np.zeros(n, dtype=int)
        self.dadr = np.zeros(n, dtype=int)
        self.vadr = np.zeros(n, dtype=int)
        self.vqadr = np.zeros(n, dtype=int)
        self.root_q = 0
        self.root_d = 0
        self.body_ids: dict[str, int] = {}
        self.geom_ids: dict[str, int] = {}
        self.frp_geoms: dict[int, tuple[str, int]] = {}  # geom id -> (frp name, body id)
        self.low = np.array([j.low for j in self.spec.joints])
        self.high = np.array([j.high for j in self.spec.joints])
        self.vmax = np.array([j.max_speed for j in self.spec.joints])
        self.index = {j.effector: i for i, j in enumerate(self.spec.joints)}
        self.low_list = self.low.tolist()
        self.high_list = self.high.tolist()
        self.vmax_list = self.vmax.tolist()
        self.qadr_list: list[int] = []
        self.part_ids = np.zeros(0, dtype=int)  # body ids in rsg creation order

    @property
    def prefix(self) -> str:
        return f"r{self.key}_"


def _world_xml(robots: list[_RobotState], ph: Physics) -> str:
    """Complete MJCF of the field with the given robots and physics."""
    bodies, tendons, acts = [], [], []
    for i, r in enumerate(robots):
        b, t, a = rb.mjcf_robot(r.rtype, r.prefix, 1 << (i + 1), ALL_BITS, ph)
        bodies.append(b)
        tendons.append(t)
        acts.append(a)
    hl = FIELD_LENGTH / 2
    statics = []
    for sgn, name in ((-1, "lgoal"), (1, "rgoal")):
        cx = sgn * (hl + GOAL_DEPTH / 2)
        statics += [
            f'<geom name="{name}_side1" type="box" pos="{cx} {GOAL_WIDTH / 2 + 0.02} 0.4" '
            f'size="0.3 0.02 0.4"/>',
            f'<geom name="{name}_side2" type="box" pos="{cx} {-GOAL_WIDTH / 2 - 0.02} 0.4" '
            f'size="0.3 0.02 0.4"/>',
            f'<geom name="{name}_back" type="box" pos="{sgn * 15.58} 0 0.4" '
            f'size="0.02 1.05 0.4"/>',
            f'<geom name="{name}_bar" type="box" pos="{cx} 0 0.82" size="0.3 1.09 0.02"/>',
        ]
    statics += [
        '<geom name="wall_xn" type="box" pos="-24.99 0 0" size="0.5 25.5 0.5"/>',
        '<geom name="wall_xp" type="box" pos="24.99 0 0" size="0.5 25.5 0.5"/>',
        '<geom name="wall_yp" type="box" pos="0 25 0" size="25.49 0.5 0.5"/>',
        '<geom name="wall_yn" type="box" pos="0 -25 0" size="25.49 0.5 0.5"/>',
    ]
    return f"""<mujoco model="mjsim">
  <compiler angle="radian" inertiafromgeom="true" autolimits="true"/>
  <option timestep="{ph.timestep}" gravity="0 0 {-GRAVITY}" integrator="Euler"
          cone="elliptic" impratio="{ph.impratio}" solver="Newton" iterations="50" ls_iterations="20"
          tolerance="1e-8" noslip_iterations="{NOSLIP}">
    <flag energy="disable" midphase="disable"/>
  </option>
  <size memory="{4 + len(robots)}M"/>
  <visual><headlight ambient="0.45 0.45 0.45" diffuse="0.6 0.6 0.6"/></visual>
  <default>
    <geom solref="{rb.floats(ph.contact_solref)}" solimp="{rb.floats(ph.contact_solimp)}"
          contype="{ALL_BITS}" conaffinity="{ALL_BITS}" friction="{ph.friction} 0.005 0.0001"
          condim="3"/>
    <joint solreflimit="{rb.floats(ph.joint_limit_solref)}" solimplimit="0.95 0.99 0.001"/>
  </default>
  <worldbody>
    <geom name="ground" type="plane" size="60 60 0.1" condim="3" rgba="0.2 0.55 0.2 1"/>
    {"".join(statics)}
    <body name="ball" pos="0 0 {BALL_RADIUS}">
      <freejoint name="ball_root"/>
      <geom name="ball" type="sphere" size="{BALL_RADIUS}" mass="{BALL_MASS}" condim="6"
            rgba="1 0.5 0.1 1"
            friction="1.0 0.005 0.006" solref="0.01 0.5"/>
    </body>
{"".join(bodies)}
  </worldbody>
  <tendon>
{"".join(tendons)}
  </tendon>
  <actuator>
{"".join(acts)}
  </actuator>
</mujoco>
"""


class World:
    """The simulated field. Not thread-safe: one owner (the server loop) calls it."""

    def __init__(self, physics: Physics | None = None) -> None:
        #: the physical parameters (``None``: the profile of ``mjsim.physics.load()``)
        self.physics = load() if physics is None else physics
        self._robots: dict[int, _RobotState] = {}
        self._next_key = 1
        self._time = 0.0
        self._ball_saved: tuple[np.ndarray, np.ndarray] | None = None
        self._frp_cache: dict[int, list[tuple[str, list[float]]]] | None = None
        self._frp_arrays: list[tuple[int, list[float]]] = []
        self._build()

    # ------------------------------------------------------------------ model management
    def _save(self) -> None:
        d = self.data
        for r in self._robots.values():
            if r.key in self._bound:
                qa = np.concatenate([np.arange(r.root_q, r.root_q + 7), r.qadr])
                da = np.concatenate([np.arange(r.root_d, r.root_d + 6), r.dadr])
                r.saved = (d.qpos[qa].copy(), d.qvel[da].copy())
        self._ball_saved = (d.qpos[self._ball_q : self._ball_q + 7].copy(),
                            d.qvel[self._ball_d : self._ball_d + 6].copy())

    def _build(self) -> None:
        robots = list(self._robots.values())
        self.model = mujoco.MjModel.from_xml_string(_world_xml(robots, self.physics))
        self.data = mujoco.MjData(self.model)
        m, d = self.model, self.data
        self._ball_body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "ball")
        j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "ball_root")
        self._ball_q, self._ball_d = int(m.jnt_qposadr[j]), int(m.jnt_dofadr[j])
        self.ball_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "ball")
        self._bound: set[int] = set()
        self._ids_cache: dict[tuple[tuple[int, ...], tuple[str, ...]], list[int]] = {}
        self._index_cache: dict[tuple[tuple[int, ...], tuple[str, ...]], np.ndarray] = {}
        self._sensor_cache: dict[tuple[tuple[int, ...], tuple[int, ...]],
                                 tuple[np.ndarray, np.ndarray, list[int]]] = {}
        self._parts_cache: dict[tuple[int, ...], tuple[np.ndarray, list[int], np.ndarray]] = {}
        self._robot_geom = np.zeros(m.ngeom, dtype=bool)
        self._frp_owner: dict[int, tuple[int, str, int]] = {}
        self._frp_order: list[int] = []
        for r in robots:
            self._bind(r)
            self._robot_geom[list(r.geom_ids.values())] = True
            for g, (name, bid) in r.frp_geoms.items():
                self._frp_owner[g] = (r.key, name, bid)
                self._frp_order.append(g)
        self._robot_geom_set = {g for r in robots for g in r.geom_ids.values()}
        # FRP slot of every geom (index into _frp_order; len(_frp_order): not a foot/toe) and
        # the slots' owners (robot key, FRP name, body id)
        self._frp_slot = np.full(m.ngeom, len(self._frp_order), dtype=int)
        self._frp_slot[self._frp_order] = np.arange(len(self._frp_order))
        self._frp_slot_of = {g: i for i, g in enumerate(self._frp_order)}
        self._frp_info = [self._frp_owner[g] for g in self._frp_order]
        self._frp_bids = np.array([i[2] for i in self._frp_info], dtype=int)
        # per slot: views of its body's rotation (transposed) and position in the data
        self._frp_frames = [(d.xmat[i[2]].reshape(3, 3).T, d.xpos[i[2]]) for i in self._frp_info]
        if self._ball_saved is not None:
            d.qpos[self._ball_q : self._ball_q + 7] = self._ball_saved[0]
            d.qvel[self._ball_d : self._ball_d + 6] = self._ball_saved[1]
        for r in robots:
            if r.saved is not None:
                qa = np.concatenate([np.arange(r.root_q, r.root_q + 7), r.qadr])
                da = np.concatenate([np.arange(r.root_d, r.root_d + 6), r.dadr])
                d.qpos[qa], d.qvel[da] = r.saved
        d.time = self._time
        self._frp_cache = None
        self._geoms: list[int] | None = None
        self._bind_all(robots)
        self._apply_targets()
        mujoco.mj_forward(m, d)
        self._good = (d.qpos.copy(), d.qvel.copy())

    def _bind_all(self, robots: list[_RobotState]) -> None:
        """Arrays over every robot (robot after robot) for the per-cycle motor and ACC work;
        each robot's targets, qref, prev_vel and acc become views into them."""
        d = self.data
        self._bad_qacc = d.warning[mujoco.mjtWarning.mjWARN_BADQACC]
        self._ball_xfrc = d.xfrc_applied[self._ball_body, :3]
        self._ball_v = d.qvel[self._ball_d : self._ball_d + 3]
        self._ball_spin = d.qvel[self._ball_d + 3 : self._ball_d + 6]
        self._ball_pos_q = d.qpos[self._ball_q : self._ball_q + 3]
        ends = np.cumsum([len(r.qadr) for r in robots], dtype=int)
        total = int(ends[-1]) if robots else 0
        self._qadr = np.concatenate([r.qadr for r in robots]) if robots else np.zeros(0, int)
        self._vadr = np.concatenate([r.vadr for r in robots]) if robots else np.zeros(0, int)
        self._vqadr = np.concatenate([r.vqadr for r in robots]) if robots else np.zeros(0, int)
        self._low = np.concatenate([r.low for r in robots]) if robots else np.zeros(0)
        self._high = np.concatenate([r.high for r in robots]) if robots else np.zeros(0)
        self._targets = np.zeros(total)
        self._qref = np.zeros(total)
        self._prev = np.zeros((len(robots), 3))
        self._acc = np.zeros((len(robots), 3))
        for k, r in enumerate(robots):
            sl = slice(int(ends[k]) - len(r.qadr), int(ends[k]))
            self._targets[sl] = r.targets
            r.targets = self._targets[sl]
            self._qref[sl] = r.qref
            r.qref = self._qref[sl]
            self._prev[k] = r.prev_vel
            r.prev_vel = self._prev[k]
            self._acc[k] = r.acc
            r.acc = self._acc[k]
        self._root_v = np.array([[r.root_d, r.root_d + 1, r.root_d + 2] for r in robots],
                                dtype=int).reshape(-1, 3)
        self._torso = np.array([r.body_ids["torso"] for r in robots], dtype=int)
        # (strided views instead of the gathers below, for robots laid out alike, saved 2-30 % of
        # that work and at most 3 % of a step when measured for issue #11: not kept)
        self._acc3 = self._acc[:, :, None]
        self._ref_reset = not all(r.ref_ok for r in robots)
        self._all_prev = all(r.has_prev for r in robots)

    def _restart_ref(self, r: _RobotState) -> None:
        """The motor reference of ``r`` restarts from its angles at the next step."""
        r.ref_ok = False
        self._ref_reset = True

    def _bind(self, r: _RobotState) -> None:
        m, p = self.model, r.prefix
        jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, p + "root")
        r.root_q, r.root_d = int(m.jnt_qposadr[jid]), int(m.jnt_dofadr[jid])
        for i, j in enumerate(r.spec.joints):
            a = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, p + j.perceptor)
            r.qadr[i], r.dadr[i] = m.jnt_qposadr[a], m.jnt_dofadr[a]
            v = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, p + "v_" + j.perceptor)
            r.vqadr[i], r.vadr[i] = m.jnt_qposadr[v], m.jnt_dofadr[v]
        r.qadr_list = [int(v) for v in r.qadr]
        r.body_ids = {
            b.name: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, p + b.name)
            for b in r.spec.bodies
        }
        r.part_ids = np.array([r.body_ids[b.name] for b in r.spec.bodies], dtype=int)
        r.geom_ids = {
            b.name: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, p + b.name)
            for b in r.spec.bodies
        }
        r.frp_geoms = {
            r.geom_ids[b.name]: (b.frp, r.body_ids[b.name]) for b in r.spec.bodies if b.frp
        }
        self._bound.add(r.key)

    def add_robot(self, rtype: int, pos: tuple[float, float, float] = (0.0, -1.0, 1.5),
                  yaw: float = 0.0) -> int:
        """Create a robot in the zero pose with its torso at ``pos``; returns its key."""
        if len(self._robots) >= MAX_ROBOTS:
            raise RuntimeError("too many robots")
        self._save()
        key = self._next_key
        self._next_key += 1
        r = _RobotState(key, rtype)
        self._robots[key] = r
        self._build()
        self.place(key, pos, yaw)
        return key

    def free_spot(self, pos: tuple[float, float, float]) -> tuple[float, float, float]:
        """``pos``, or the first point 0.6 m further in -y not within 0.5 m of a torso."""
        x, y, z = pos
        others = [self.torso_pose(k).pos for k in self._robots]
        for _ in range(100):
            if all(np.hypot(o[0] - x, o[1] - y) > 0.5 or abs(o[2] - z) > 0.6 for o in others):
                break
            y -= 0.6
        return (x, y, z)

    def remove_robot(self, key: int) -> None:
        """Remove a robot from the world."""
        if key in self._robots:
            self._save()
            del self._robots[key]
            self._build()

    def ball_touched(self) -> bool:
        """True when a robot part touches the ball (last substep's contacts)."""
        d = self.data
        n = d.ncon
        if n == 0:
            return False
        bg, rg = self.ball_geom, self._robot_geom_set
        flat = self._contact_geoms()
        i = -1
        while True:
            try:
                i = flat.index(bg, i + 1)
            except ValueError:
                return False
            if flat[i ^ 1] in rg:  # the other geom of that contact
                return True

    def _contact_geoms(self) -> list[int]:
        """geom1, geom2 of every contact of the last substep, flat (cached until the next
        step)."""
        g = self._geoms
        if g is None:
            d = self.data
            g = self._geoms = d.contact.geom[: d.ncon].reshape(-1).tolist()
        return g

    def is_robot_geom(self, geoms: np.ndarray) -> np.ndarray:
        """Which of the geom ids belong to a robot."""
        return self._robot_geom[geoms]

    def robot_keys(self) -> list[int]:
        """Keys of the robots in the world, in creation order."""
        return list(self._robots)

    def robot_type(self, key: int) -> int:
        """Robot type of robot ``key``."""
        return self._robots[key].rtype

    # ------------------------------------------------------------------ effectors, placement
    def set_velocity(self, key: int, effector: str, value: float) -> bool:
        """Hinge effector: target rate (rad/s), clipped; ignored at/outside a stop."""
        r = self._robots.get(key)
        if r is None:
            return False
        i = r.index.get(effector)
        if i is None or not math.isfinite(value):
            return False
        q = self.data.qpos[r.qadr_list[i]]
        if not (r.low_list[i] < q < r.high_list[i]):
            return False
        vmax = r.vmax_list[i]
        r.targets[i] = vmax if value > vmax else -vmax if value < -vmax else value
        return True

    def set_velocities(self, key: int, commands: list[tuple[str, float]]) -> None:
        """``set_velocity`` for several (effector, finite value) pairs, in order."""
        r = self._robots.get(key)
        if r is None:
            return
        index, low, high, vmax_l = r.index, r.low_list, r.high_list, r.vmax_list
        q = self.data.qpos[r.qadr].tolist()
        targets = r.targets.tolist()
        for effector, value in commands:
            i = index.get(effector)
            if i is None:
                continue
            if not (low[i] < q[i] < high[i]):
                continue
            vmax = vmax_l[i]
            targets[i] = vmax if value > vmax else -vmax if value < -vmax else value
        r.targets[:] = targets

    def set_velocities_at(self, key: int, commands: list[tuple[int, float]]) -> None:
        """``set_velocities`` with joint indices (robot type order) instead of effector names."""
        r = self._robots.get(key)
        if r is None:
            return
        low, high, vmax_l = r.low_list, r.high_list, r.vmax_list
        q = self.data.qpos[r.qadr].tolist()
        targets = r.targets.tolist()
        for i, value in commands:
            if low[i] < q[i] < high[i]:
                vmax = vmax_l[i]
                targets[i] = vmax if value > vmax else -vmax if value < -vmax else value
        r.targets[:] = targets

    def place(self, key: int, pos: tuple[float, float, float], yaw: float | None) -> None:
        """Teleport a torso to ``pos`` (world, m); upright with heading ``yaw`` (rad, the
        world angle of the robot's forward axis; None keeps the orientation). Velocities are
        zeroed; joint angles are kept."""
        r = self._robots[key]
        m, d = self.model, self.data
        if not all(np.isfinite(pos)):
            return
        old = d.qpos[r.root_q : r.root_q + 7].copy()
        qold = old[3:7]
        if yaw is None:
            qnew = qold
        else:
            a = yaw - np.pi / 2  # model +y forward: yaw of the torso frame = heading - 90 deg
            qnew = np.array([np.cos(a / 2), 0.0, 0.0, np.sin(a / 2)])
        # move all bodies rigidly: only the root changes (joint angles kept)
        d.qpos[r.root_q : r.root_q + 3] = pos
        d.qpos[r.root_q + 3 : r.root_q + 7] = qnew
        d.qvel[r.root_d : r.root_d + 6] = 0.0
        d.qvel[r.dadr] = 0.0
        self._restart_ref(r)
        self._frp_cache = None
        mujoco.mj_kinematics(m, d)
        # a robot placed with parts below the ground (types 1 and 3 after a beam: soles 2.2 /
        # 4.1 cm under it) would be shot up by MuJoCo's stiff contacts; lift it onto the ground
        low = self._lowest_point(r)
        if low < 0.0:
            d.qpos[r.root_q + 2] -= low
            mujoco.mj_kinematics(m, d)
        self._good = (d.qpos.copy(), d.qvel.copy())

    def _lowest_point(self, r: _RobotState) -> float:
        """Lowest z of the robot's box collision geoms (world)."""
        m, d = self.model, self.data
        ids = [g for n, g in r.geom_ids.items() if r.spec.body(n).collider
               and r.spec.body(n).shape == "box"]
        z = d.geom_xpos[ids, 2]
        rz = np.abs(d.geom_xmat[ids].reshape(-1, 3, 3)[:, 2, :])
        return float(np.min(z - np.einsum("ij,ij->i", rz, m.geom_size[ids])))

    def set_joint_angles(self, key: int, angles: dict[str, float]) -> None:
        """Set joint angles directly (radians, by perceptor name), for tests and tools."""
        r = self._robots[key]
        for i, j in enumerate(r.spec.joints):
            if j.perceptor in angles:
                self.data.qpos[r.qadr[i]] = angles[j.perceptor]
        self._restart_ref(r)
        mujoco.mj_kinematics(self.model, self.data)

    def set_ball(self, pos: tuple[float, float, float] | None = None,
                 vel: tuple[float, float, float] | None = None) -> None:
        """Teleport the ball and/or set its velocity (spin zeroed with a velocity)."""
        isfinite = math.isfinite
        if pos is not None and all(isfinite(v) for v in pos):
            self._ball_pos_q[:] = pos
        if vel is not None and all(isfinite(v) for v in vel):
            self._ball_v[:] = vel
            self._ball_spin[:] = 0.0
        mujoco.mj_kinematics(self.model, self.data)

    # ------------------------------------------------------------------ stepping
    def _apply_targets(self) -> None:
        # every robot at once: the same elementwise operations as robot by robot
        qpos = self.data.qpos
        if self._ref_reset:
            for r in self._robots.values():
                if not r.ref_ok:
                    r.qref[:] = qpos[r.qadr]
                    r.ref_ok = True
            self._ref_reset = False
        q = qpos[self._qadr]
        t = self._targets
        if self.physics.stop_release:  # no push further out of a stop
            t = np.where(((q >= self._high) & (t > 0)) | ((q <= self._low) & (t < 0)), 0.0, t)
        self.data.qvel[self._vadr] = t + HOLD_GAIN * (self._qref - q)
        qpos[self._vqadr] = 0.0

    def _advance_refs(self) -> None:
        q = self.data.qpos[self._qadr]
        ref = self._qref + self._targets * CYCLE
        _clip(_clip(ref, q - HOLD_SLACK, q + HOLD_SLACK), self._low, self._high, out=self._qref)

    def _update_acc(self) -> None:
        """ACC of every robot from the velocity change of the previous step (one 3x3
        matrix-vector product per robot, as before)."""
        if not self._robots:
            return
        d = self.data
        v = d.qvel[self._root_v]
        a = (v - self._prev) / CYCLE + _GRAVITY_UP
        rot_t = d.xmat[self._torso].reshape(-1, 3, 3).transpose(0, 2, 1)
        np.matmul(rot_t, a[:, :, None], out=self._acc3)
        if not self._all_prev:
            for k, r in enumerate(self._robots.values()):
                if not r.has_prev:
                    self._acc[k] = 0.0  # created in free fall
                    r.has_prev = True
            self._all_prev = True
        self._prev[:] = v

    def step(self) -> None:
        """Advance one 20 ms cycle (several substeps)."""
        m, d = self.model, self.data
        # ACC is computed before the step from the velocity change of the previous step
        self._update_acc()
        np.multiply(self._ball_v, -BALL_DRAG, out=self._ball_xfrc)
        self._apply_targets()
        bad_before = self._bad_qacc.number
        mujoco.mj_step(m, d, nstep=self.physics.substeps)
        self._frp_cache = None
        self._geoms = None
        self._time += CYCLE
        self._advance_refs()
        qpos, qvel = d.qpos, d.qvel
        # a finite sum means every value is finite (an overflowing sum only costs the full check)
        reset = self._bad_qacc.number != bad_before or (
            not math.isfinite(_sum(qpos) + _sum(qvel))
            and not (np.isfinite(qpos).all() and np.isfinite(qvel).all()))
        if reset:
            qpos[:] = self._good[0]
            qvel[:] = 0.0
            d.qacc_warmstart[:] = 0.0
            mujoco.mj_forward(m, d)
        else:
            self._good = (qpos.copy(), qvel.copy())
        d.time = self._time

    @property
    def time(self) -> float:
        """Simulated time (s)."""
        return self._time

    # ------------------------------------------------------------------ sensing
    def joint_angles(self, key: int) -> np.ndarray:
        """Hinge angles (rad) in the order of the robot type's joints."""
        r = self._robots[key]
        return self.data.qpos[r.qadr].copy()

    def joints(self, key: int) -> tuple[rb.Joint, ...]:
        """The joints of a robot (robot-type order)."""
        return self._robots[key].spec.joints

    def joint_names(self, key: int) -> list[str]:
        """Perceptor names of the robot's joints."""
        return [j.perceptor for j in self._robots[key].spec.joints]

    def gyro(self, key: int) -> np.ndarray:
        """Torso angular velocity in the torso frame (rad/s)."""
        r = self._robots[key]
        return self.data.qvel[r.root_d + 3 : r.root_d + 6].copy()

    def acc(self, key: int) -> np.ndarray:
        """Accelerometer (m/s^2, torso frame), one step behind like upstream."""
        return self._robots[key].acc.copy()

    def body_pose(self, key: int, part: str) -> Pose:
        """World pose of one part of a robot."""
        r = self._robots[key]
        b = r.body_ids[part]
        return Pose(self.data.xpos[b].copy(), self.data.xmat[b].reshape(3, 3).copy())

    def body_poses(self, key: int) -> dict[str, Pose]:
        """World poses of every part of a robot."""
        r = self._robots[key]
        xp, xm = self.data.xpos, self.data.xmat
        return {n: Pose(xp[b].copy(), xm[b].reshape(3, 3).copy()) for n, b in r.body_ids.items()}

    def body_id(self, key: int, part: str) -> int:
        """MuJoCo body id of one part (index into ``data.xpos``)."""
        return self._robots[key].body_ids[part]

    def part_names(self, key: int) -> list[str]:
        """Body names of a robot in rsg creation order."""
        return [b.name for b in self._robots[key].spec.bodies]

    @property
    def ball_body(self) -> int:
        """MuJoCo body id of the ball."""
        return self._ball_body

    def body_ids(self, keys: tuple[int, ...], parts: tuple[str, ...]) -> list[int]:
        """Body ids of ``parts`` of every robot in ``keys`` (robot-major), cached."""
        ck = (keys, parts)
        ids = self._ids_cache.get(ck)
        if ids is None:
            ids = [self._robots[k].body_ids[p] for k in keys for p in parts]
            self._ids_cache[ck] = ids
        return ids

    def body_index(self, keys: tuple[int, ...], parts: tuple[str, ...]) -> np.ndarray:
        """``body_ids`` as an index array, cached (do not modify)."""
        ck = (keys, parts)
        ids = self._index_cache.get(ck)
        if ids is None:
            ids = self._index_cache[ck] = np.array(self.body_ids(keys, parts), dtype=int)
        return ids

    def parts_of(self, keys: tuple[int, ...]) -> tuple[np.ndarray, list[int], np.ndarray]:
        """All parts of the robots ``keys``: body ids (robot after robot, rsg order), parts
        per robot and each robot's first index, cached (do not modify)."""
        hit = self._parts_cache.get(keys)
        if hit is None:
            ids = [self._robots[k].part_ids for k in keys]
            counts = [len(i) for i in ids]
            hit = (np.concatenate(ids), counts, np.cumsum([0, *counts[:-1]]))
            self._parts_cache[keys] = hit
        return hit

    def part_ids(self, key: int) -> np.ndarray:
        """MuJoCo body ids of a robot's parts in rsg creation order (do not modify)."""
        return self._robots[key].part_ids

    def sensor_values(self, key: int) -> np.ndarray:
        """Gyro (deg/s), accelerometer (m/s^2) and hinge angles (deg) in one array."""
        r = self._robots[key]
        d = self.data
        n = len(r.qadr_list)
        out = np.empty(6 + n)
        np.degrees(d.qvel[r.root_d + 3 : r.root_d + 6], out=out[:3])
        out[3:6] = r.acc
        np.degrees(d.qpos[r.qadr], out=out[6:])
        return out

    def sensor_lists(self, keys: tuple[int, ...],
                     orders: tuple[np.ndarray, ...]) -> list[list[float]]:
        """``sensor_values(k)[order]`` of every robot ``k`` in ``keys`` (with its ``order``,
        an index array that must stay alive and unchanged) as lists, non-finite values as 0;
        one gather for all. Degrees are ``x * (180 / pi)``, exactly what ``np.degrees`` does."""
        ck = (keys, tuple(id(o) for o in orders))
        hit = self._sensor_cache.get(ck)
        if hit is None:
            nv, nq = self.model.nv, self.model.nq
            row = {k: i for i, k in enumerate(self._robots)}
            idx, scale, ends = [], [], [0]
            for key, order in zip(keys, orders, strict=True):
                r = self._robots[key]
                n = len(r.qadr)
                src = np.concatenate([np.arange(r.root_d + 3, r.root_d + 6),  # gyro in qvel
                                      nv + nq + 3 * row[key] + np.arange(3),  # acc
                                      nv + r.qadr])  # hinge angles in qpos
                sc = np.concatenate([np.full(3, _DEG), np.ones(3), np.full(n, _DEG)])
                idx.append(src[order])
                scale.append(sc[order])
                ends.append(ends[-1] + len(order))
            hit = self._sensor_cache[ck] = (np.concatenate(idx), np.concatenate(scale), ends)
        idx, scale, ends = hit
        d = self.data
        vals = np.concatenate([d.qvel, d.qpos, self._acc.reshape(-1)])[idx] * scale
        if not math.isfinite(_sum(vals)):  # a finite sum means every value is finite
            vals = np.nan_to_num(vals, nan=0.0, posinf=0.0, neginf=0.0)
        flat = vals.tolist()
        return [flat[ends[i] : ends[i + 1]] for i in range(len(keys))]

    def torso_pose(self, key: int) -> Pose:
        """World pose of the torso."""
        return self.body_pose(key, "torso")

    def ball_pos(self) -> np.ndarray:
        """Ball centre (world, m)."""
        return self.data.xpos[self._ball_body].copy()

    def ball_view(self) -> np.ndarray:
        """``ball_pos`` without the copy (a view into the data: read it, do not keep it)."""
        return self.data.xpos[self._ball_body]

    def ball_vel(self) -> np.ndarray:
        """Ball linear velocity (world, m/s)."""
        return self.data.qvel[self._ball_d : self._ball_d + 3].copy()

    def foot_forces(self, key: int) -> list[FootForce]:
        """FRP of every foot/toe in contact, in the order of the robot's bodies."""
        self._foot_cache()
        info = self._frp_info
        return [FootForce(info[sl][1], np.array(v[0:3]), np.array(v[3:6]))
                for sl, v in self._frp_arrays if info[sl][0] == key]

    def foot_force_values(self, key: int) -> list[tuple[str, list[float]]]:
        """``foot_forces`` as (name, [point x y z, force x y z]) with non-finite values as 0
        (for the wire; cached until the next step or placement)."""
        return self._foot_cache().get(key, [])

    def _foot_cache(self) -> dict[int, list[tuple[str, list[float]]]]:
        c = self._frp_cache
        if c is None:
            self._frp_arrays = feet = self._all_foot_forces()
            c = {}
            info = self._frp_info
            isfinite = math.isfinite
            for sl, v in feet:
                if not isfinite(sum(v)):
                    v = [x if isfinite(x) else 0.0 for x in v]
                key, name, _ = info[sl]
                lst = c.get(key)
                if lst is None:
                    lst = c[key] = []
                lst.append((name, v))
            self._frp_cache = c
        return c

    def _foot_sums_scalar(self, n: int) -> dict[int, list[float]]:
        """Per FRP slot in contact: summed force (3), force-weighted point sums (3), weight,
        contact after contact (plain loop)."""
        slot_of = self._frp_slot_of
        con = self.data.contact
        geoms = self._contact_geoms()
        adrs = con.efc_address[:n].tolist()
        sel = []
        for c in range(n):
            s1, s2 = slot_of.get(geoms[2 * c]), slot_of.get(geoms[2 * c + 1])
            if (s1 is not None or s2 is not None) and adrs[c] >= 0:
                sel.append((c, s1, s2))
        sums: dict[int, list[float]] = {}
        if not sel:
            return sums
        ef = self.data.efc_force.tolist()  # few rows with few contacts
        frames, pos = con.frame[:n].tolist(), con.pos[:n].tolist()
        sqrt = math.sqrt
        for c, s1, s2 in sel:
            a = adrs[c]
            fn, t1, t2 = ef[a], ef[a + 1], ef[a + 2]
            f0, f1, f2, f3, f4, f5, f6, f7, f8 = frames[c]
            # force of geom1 on geom2 (world)
            x = f0 * fn + f3 * t1 + f6 * t2
            y = f1 * fn + f4 * t1 + f7 * t2
            z = f2 * fn + f5 * t1 + f8 * t2
            mag = sqrt(x * x + y * y + z * z)
            px, py, pz = pos[c]
            mx, my, mz = mag * px, mag * py, mag * pz
            if s1 is not None:  # the force on geom1 is minus that (a - x == a + (-x))
                acc = sums.get(s1)
                if acc is None:
                    acc = sums[s1] = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
                acc[0] -= x
                acc[1] -= y
                acc[2] -= z
                acc[3] += mx
                acc[4] += my
                acc[5] += mz
                acc[6] += mag
            if s2 is not None:
                acc = sums.get(s2)
                if acc is None:
                    acc = sums[s2] = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
                acc[0] += x
                acc[1] += y
                acc[2] += z
                acc[3] += mx
                acc[4] += my
                acc[5] += mz
                acc[6] += mag
        return sums

    def _foot_sums_numpy(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """``_foot_sums_scalar`` in numpy: (slots in contact, increasing; their sums). The
        per-contact arithmetic is elementwise (the same roundings) and ``np.add.at`` adds in
        index order, contact after contact, like the loop."""
        d = self.data
        con = d.contact
        nslot = len(self._frp_order)
        idx = self._frp_slot[con.geom[:n]]  # (n, 2); nslot: not a foot/toe
        adr = con.efc_address[:n]
        if adr.min() < 0:  # contacts without constraint rows: no force
            bad = adr < 0
            if bad.all():
                return np.zeros(0, dtype=int), np.zeros((0, 7))
            idx[bad] = nslot
            adr = np.where(bad, adr.max(), adr)
        # contacts of no foot are computed too (and added to the spare row nslot)
        e = d.efc_force[adr[:, None] + _EFC3]  # normal, tangent 1, tangent 2
        p = con.frame[:n].reshape(n, 3, 3) * e[:, :, None]
        fw = p[:, 0] + p[:, 1] + p[:, 2]  # force of geom1 on geom2, world
        sq = fw * fw
        mag = np.sqrt(sq[:, 0] + sq[:, 1] + sq[:, 2])[:, None]
        rows = np.empty((n, 2, 7))  # per contact: the rows of geom1, geom2
        np.multiply(fw[:, None, :], _SIDES, out=rows[:, :, 0:3])  # on geom1: minus
        rows[:, :, 3:6] = (mag * con.pos[:n])[:, None, :]
        rows[:, :, 6:7] = mag[:, None, :]
        sums = np.zeros((nslot + 1, 7))
        flat = idx.reshape(-1)
        np.add.at(sums, flat, rows.reshape(-1, 7))
        hit = np.zeros(nslot + 1, dtype=bool)
        hit[flat] = True
        present = hit[:nslot].nonzero()[0]
        return present, sums[present]

    def _all_foot_forces(self) -> list[tuple[int, list[float]]]:
        """(FRP slot, [force-weighted contact point, summed force]) of every foot/toe in
        contact, in the part frame, slots increasing (robot by robot, body order)."""
        d = self.data
        n = d.ncon
        if n == 0 or not self._frp_order:
            return []
        # both ways give bit-identical results; numpy pays off from about 20 contacts / 4 feet
        if n < 20:
            sums = self._foot_sums_scalar(n)
            if not sums:
                return []
            present_l = sorted(sums)
            if len(present_l) < 4:
                out = []
                for sl in present_l:
                    acc = sums[sl]
                    v = np.array(acc)
                    rot_t, body = self._frp_frames[sl]
                    pw = v[3:6] / acc[6] if acc[6] > 1e-12 else body
                    out.append((sl, (rot_t @ (pw - body)).tolist() + (rot_t @ v[0:3]).tolist()))
                return out
            present = np.array(present_l, dtype=int)
            accs = np.array([sums[sl] for sl in present_l])
        else:
            present, accs = self._foot_sums_numpy(n)
            if not present.size:
                return []
        # every foot at once: the same elementwise operations and one 3x3 matrix-vector
        # product per foot
        bids = self._frp_bids[present]
        rot_t = d.xmat[bids].reshape(-1, 3, 3).transpose(0, 2, 1)
        body = d.xpos[bids]
        weight = accs[:, 6]
        ok = weight > 1e-12
        pw = accs[:, 3:6] / np.where(ok, weight, 1.0)[:, None]
        if not ok.all():
            pw[~ok] = body[~ok]
        vals = np.empty((len(present), 6))
        vals[:, 0:3] = (rot_t @ (pw - body)[:, :, None])[:, :, 0]  # points
        vals[:, 3:6] = (rot_t @ accs[:, 0:3, None])[:, :, 0]  # forces
        return list(zip(present.tolist(), vals.tolist(), strict=True))
