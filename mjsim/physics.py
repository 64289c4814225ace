"""Physical parameters of the embedded simulator, in named profiles (``config/physics.toml``).

``calibrated`` follows rcssserver3d's open-loop recordings (``scripts/fidelity.py``); ``default``
(used unless told otherwise) is its part the whole suite passes with (``stop_release``); ``legacy``
is the physics before the calibration. A profile is picked by ``mjsim --physics NAME`` or
``MJSIM_PHYSICS=NAME``.
"""

from __future__ import annotations

import os
import tomllib
from dataclasses import dataclass, fields, replace
from functools import cache
from typing import Any

import config

#: Environment variable naming the profile when no ``--physics`` is given.
ENV = "MJSIM_PHYSICS"
#: The profile used when neither names one.
DEFAULT_PROFILE = "default"


class PhysicsError(ValueError):
    """An unknown profile or a bad value in one."""


@dataclass(frozen=True)
class Physics:
    """One set of physical parameters (SI units)."""

    timestep: float = 0.005  # s, MuJoCo step; substeps * timestep must be the 20 ms cycle
    substeps: int = 4
    contact_solref: tuple[float, float] = (0.01, 1.0)  # time constant (s), damping ratio
    contact_solimp: tuple[float, float, float] = (0.95, 0.99, 0.001)
    friction: float = 1.0  # sliding friction coefficient of robot parts and ground
    impratio: float = 1.0  # frictional / normal impedance (< 1: softer friction, feet creep)
    motor_force: float = 10.0  # N m, bound of every hinge motor (setMaxMotorForce)
    motor_solref: tuple[float, float] = (0.01, 1.0)  # softness of the velocity servo
    motor_solimp: tuple[float, float, float] = (0.99, 0.99, 0.001)
    joint_damping: float = 0.0  # N m s/rad on every hinge
    armature: float = 0.0  # kg m^2 added to every hinge
    #: a motor never pushes a joint further beyond its stop (so the stop brings it back and the
    #: next command is accepted, as the bouncing ODE stop does); False: it holds it out there
    stop_release: bool = True
    joint_limit_solref: tuple[float, float] = (0.01, 0.6)  # joint stops (ODE: stop ERP 0.8, bounce 1)

    def __post_init__(self) -> None:
        if self.substeps < 1 or abs(self.timestep * self.substeps - 0.02) > 1e-9:
            raise PhysicsError(f"timestep {self.timestep} x substeps {self.substeps} is not 0.02 s")
        for name in ("friction", "impratio", "motor_force"):
            if not getattr(self, name) > 0:
                raise PhysicsError(f"{name} must be > 0, got {getattr(self, name)!r}")
        for name in ("joint_damping", "armature"):
            if not getattr(self, name) >= 0:
                raise PhysicsError(f"{name} must be >= 0, got {getattr(self, name)!r}")
        if not (self.contact_solref[0] > 0 and self.motor_solref[0] > 0):
            raise PhysicsError("solref time constants must be > 0")
        for imp in (self.contact_solimp, self.motor_solimp):
            if not 0 < imp[0] <= imp[1] < 1 or imp[2] <= 0:
                raise PhysicsError(f"bad solimp {imp!r}")

    def with_values(self, **values: Any) -> Physics:
        """A copy with some fields replaced (lists become tuples)."""
        return replace(self, **_coerce(values))


def _coerce(values: dict[str, Any]) -> dict[str, Any]:
    known = {f.name for f in fields(Physics)}
    bad = set(values) - known
    if bad:
        raise PhysicsError(f"unknown physics field(s): {', '.join(sorted(bad))}")
    out: dict[str, Any] = {}
    for k, v in values.items():
        if isinstance(v, list):
            out[k] = tuple(float(x) for x in v)
        elif k == "substeps":
            out[k] = int(v)
        elif k == "stop_release":
            out[k] = bool(v)
        else:
            out[k] = float(v)
    return out


@cache
def profiles() -> dict[str, dict[str, Any]]:
    """The profiles of ``config/physics.toml`` (name -> values)."""
    with config.path("physics.toml").open("rb") as f:
        return tomllib.load(f)


def load(name: str | None = None) -> Physics:
    """The profile ``name`` (None: ``$MJSIM_PHYSICS`` or :data:`DEFAULT_PROFILE`)."""
    name = name or os.environ.get(ENV) or DEFAULT_PROFILE
    table = profiles()
    if name not in table:
        raise PhysicsError(f"no physics profile {name!r} (have: {', '.join(table)})")
    return Physics().with_values(**table[name])


#: The default physics (the dataclass defaults; config/physics.toml's ``default`` repeats them).
DEFAULT = Physics()
