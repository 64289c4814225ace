"""The simulated NAO as MJCF, generated from ``config.nao_model()`` (robot types 0-4).

Frames: every body frame is axis-aligned with the torso frame in the zero pose (x = robot's
right, y = forward, z = up), origin at the body centre, exactly like the rsg files build it.
A joint's HJ angle is then the MuJoCo hinge angle about the same axis.

Motors (like ODE's hinge motor: a velocity constraint whose force is bounded): each hinge is
coupled by a fixed tendon ``q_real - q_virtual`` to a virtual slide joint on a separate,
collision-free body; the tendon's ``frictionloss`` equals the maximum motor torque (10 N m).
The solver drives the tendon velocity, i.e. ``qdot_real - v_target``, towards zero with at most
that force, where ``v_target`` is the virtual joint's velocity, which the world holds at the
commanded rate (its huge armature makes the reaction negligible).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

import config
from mjsim.physics import DEFAULT, Physics

#: Maximum motor torque of every hinge upstream (N m), ``setMaxMotorForce 0 10``.
MAX_MOTOR_FORCE = 10.0
#: Armature of the virtual motor joints: makes the target velocity immune to the reaction.
VIRTUAL_ARMATURE = 1.0e6
#: Motor softness, force bound, friction etc. come from the physics profile (mjsim.physics).


@dataclass(frozen=True)
class Body:
    """One rigid part of the NAO (torso-frame zero-pose centre, SI units)."""

    name: str
    shape: str  # "box" | "sphere" | "capsule"
    size: tuple[float, ...]  # box: full x,y,z; sphere: (r,); capsule: (r, cylinder length)
    mass: float
    position: tuple[float, float, float]
    collider: bool
    parent: str | None
    parent_joint: str | None
    frp: str | None


@dataclass(frozen=True)
class Joint:
    """One hinge (torso-frame anchor and axis at the zero pose; limits in radians)."""

    perceptor: str
    effector: str
    parent: str
    child: str
    anchor: tuple[float, float, float]
    axis: tuple[float, float, float]
    low: float
    high: float
    max_speed: float


@dataclass(frozen=True)
class RobotType:
    """The complete description of one robot type."""

    index: int
    bodies: tuple[Body, ...]
    joints: tuple[Joint, ...]

    def body(self, name: str) -> Body:
        """The body called ``name``."""
        for b in self.bodies:
            if b.name == name:
                return b
        raise KeyError(name)

    @property
    def total_mass(self) -> float:
        """Sum of the body masses (kg)."""
        return sum(b.mass for b in self.bodies)


@cache
def robot_type(index: int) -> RobotType:
    """Robot type ``index`` (0-4) parsed from the project's NAO model."""
    if index not in range(5):
        raise ValueError(f"robot type must be 0..4, got {index!r}")
    t = config.nao_model()["types"][str(index)]
    bodies = []
    for b in t["bodies"]:
        s = b["size"]
        if b["shape"] == "box":
            size: tuple[float, ...] = (s["x"], s["y"], s["z"])
        elif b["shape"] == "sphere":
            size = (s["radius"],)
        elif b["shape"] == "capsule":
            size = (s["radius"], s["length"])
        else:
            raise ValueError(f"unknown shape {b['shape']!r}")
        bodies.append(
            Body(
                name=b["name"],
                shape=b["shape"],
                size=size,
                mass=float(b["mass"]),
                position=tuple(float(v) for v in b["position"]),  # type: ignore[arg-type]
                collider=bool(b["collider"].get("present")),
                parent=b.get("parent"),
                parent_joint=b.get("parent_joint"),
                frp=b.get("frp"),
            )
        )
    joints = []
    for j in t["joints"]:
        ax = np.asarray(j["axis"], dtype=float)
        ax = ax / np.linalg.norm(ax)
        joints.append(
            Joint(
                perceptor=j["perceptor"],
                effector=j["effector"],
                parent=j["parent"],
                child=j["child"],
                anchor=tuple(float(v) for v in j["anchor"]),  # type: ignore[arg-type]
                axis=tuple(float(v) for v in ax),  # type: ignore[arg-type]
                low=float(np.radians(j["limits_deg"][0])),
                high=float(np.radians(j["limits_deg"][1])),
                max_speed=float(j["max_speed_rad_s"]),
            )
        )
    return RobotType(index=index, bodies=tuple(bodies), joints=tuple(joints))


def perceptor_order(index: int) -> tuple[str, ...]:
    """The server's perceptor order for one robot type (``HJ x``, ``FRP x``, ``See`` ...)."""
    key = "perceptor_order_type4" if index == 4 else "perceptor_order_type0"
    return tuple(config.nao_model()[key])


def _f(v: float) -> str:
    return repr(float(v))


def _v(vs: tuple[float, ...] | np.ndarray) -> str:
    return " ".join(_f(v) for v in vs)


#: Contact parameters of robot parts (see world.py for the reasoning).
ROBOT_FRICTION = "1.0 0.005 0.0001"


def floats(vs: tuple[float, ...]) -> str:
    """Numbers as an MJCF attribute value."""
    return _v(vs)


def mjcf_robot(
    index: int, prefix: str, collision_bit: int, all_bits: int, ph: Physics = DEFAULT
) -> tuple[str, str, str]:
    """MJCF ``(worldbody, tendon, actuator fragments)`` of one robot with names ``prefix+part``.

    Collisions: contype = this robot's bit, conaffinity = every bit except it, so a robot's
    own parts never collide (SimSpark disables inner collision) but robots collide with each
    other and with the world (whose geoms use every bit).
    """
    rt = robot_type(index)
    children: dict[str | None, list[Body]] = {}
    for b in rt.bodies:
        children.setdefault(b.parent, []).append(b)
    joint_of = {j.child: j for j in rt.joints}
    contype, conaff = collision_bit, all_bits & ~collision_bit

    def geom(b: Body) -> str:
        if b.shape == "box":
            g = f'type="box" size="{_v(tuple(s / 2 for s in b.size))}"'
        elif b.shape == "sphere":
            g = f'type="sphere" size="{_f(b.size[0])}"'
        else:
            g = f'type="capsule" size="{_f(b.size[0])} {_f(b.size[1] / 2)}"'
        if b.collider:
            col = (
                f'contype="{contype}" conaffinity="{conaff}" condim="3" '
                f'friction="{ph.friction} {ROBOT_FRICTION.split(maxsplit=1)[1]}" rgba="0.85 0.85 0.9 1"'
            )
        else:
            col = 'contype="0" conaffinity="0" group="3"'
        return f'<geom name="{prefix}{b.name}" {g} mass="{_f(b.mass)}" {col}/>'

    def body(b: Body, parent_pos: np.ndarray, depth: int) -> str:
        pos = np.asarray(b.position) - parent_pos
        ind = "  " * depth
        lines = [f'{ind}<body name="{prefix}{b.name}" pos="{_v(pos)}">']
        if b.parent is None:
            lines.append(f'{ind}  <freejoint name="{prefix}root"/>')
        else:
            j = joint_of[b.name]
            jpos = np.asarray(j.anchor) - np.asarray(b.position)
            lines.append(
                f'{ind}  <joint name="{prefix}{j.perceptor}" type="hinge" pos="{_v(jpos)}" '
                f'axis="{_v(j.axis)}" range="{_f(j.low)} {_f(j.high)}" limited="true"'
                f' damping="{_f(ph.joint_damping)}" armature="{_f(ph.armature)}"/>'
            )
        lines.append(f"{ind}  {geom(b)}")
        if b.name == "head":
            lines.append(f'{ind}  <site name="{prefix}camera" pos="0 0 0" size="0.005"/>')
        for c in children.get(b.name, []):
            lines.append(body(c, np.asarray(b.position), depth + 1))
        lines.append(f"{ind}</body>")
        return "\n".join(lines)

    (root,) = children[None]
    tree = body(root, np.zeros(3), 1)
    # Virtual motor joints: collision-free bodies far below the field carrying up to 6 slide
    # joints each along x (gravity does not act along them; the huge armature decouples them).
    virt = []
    js = list(rt.joints)
    for b in range(0, len(js), 6):
        virt.append(
            f'  <body name="{prefix}motors{b // 6}" pos="0 0 -50">'
            '<inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/>'
        )
        for j in js[b : b + 6]:
            virt.append(
                f'    <joint name="{prefix}v_{j.perceptor}" type="slide" axis="1 0 0" '
                f'armature="{_f(VIRTUAL_ARMATURE)}" limited="false"/>'
            )
        virt.append("  </body>")
    tendons = [
        f'  <fixed name="{prefix}m_{j.perceptor}" frictionloss="{_f(ph.motor_force)}" '
        f'solreffriction="{_v(ph.motor_solref)}" solimpfriction="{_v(ph.motor_solimp)}">'
        f'<joint joint="{prefix}{j.perceptor}" coef="1"/>'
        f'<joint joint="{prefix}v_{j.perceptor}" coef="-1"/></fixed>'
        for j in rt.joints
    ]
    return tree + "\n" + "\n".join(virt), "\n".join(tendons), ""
