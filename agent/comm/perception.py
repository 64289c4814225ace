"""Immutable values of one server perception (one cycle), as parsed by :mod:`agent.comm.parse`.

Units are the server's where the name says so (``*_deg``, GYR in deg/s, vision angles in degrees);
everything else is SI. Joint angles are kept in radians (``joints``) and as sent (``joints_deg``).
Frames: torso frame x = robot's right, y = forward, z = up; the camera (head) frame has the same
axes rotated by the head joints.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from functools import partial
from types import MappingProxyType
from typing import Any, Union

#: An S-expression as kept for unknown tags: an atom (text) or a tuple of S-expressions.
SExpr = Union[str, tuple["SExpr", ...]]  # noqa: UP007 (recursive alias needs a string forward ref)

#: Play mode names in the server's order; the index is the monitor's ``play_mode`` number.
PLAY_MODES: tuple[str, ...] = (
    "BeforeKickOff",
    "KickOff_Left",
    "KickOff_Right",
    "PlayOn",
    "KickIn_Left",
    "KickIn_Right",
    "corner_kick_left",
    "corner_kick_right",
    "goal_kick_left",
    "goal_kick_right",
    "offside_left",
    "offside_right",
    "GameOver",
    "Goal_Left",
    "Goal_Right",
    "free_kick_left",
    "free_kick_right",
    "direct_free_kick_left",
    "direct_free_kick_right",
    "pass_left",
    "pass_right",
)

#: Landmark names the server reports in ``See`` (flags, then goal posts).
FLAG_NAMES: frozenset[str] = frozenset({"F1L", "F2L", "F1R", "F2R"})
GOAL_POST_NAMES: frozenset[str] = frozenset({"G1L", "G2L", "G1R", "G2R"})

_DEG = math.pi / 180.0
_EMPTY: Mapping[str, Any] = MappingProxyType({})


def _empty() -> Mapping[str, Any]:
    return _EMPTY


@dataclass(frozen=True, slots=True)
class GameState:
    """``GS``: game clock (s), play mode (server string), scores; unum/side only after init."""

    time: float
    play_mode: str
    score_left: int | None = None
    score_right: int | None = None
    unum: int | None = None
    side: str | None = None
    extra: tuple[tuple[str, str], ...] = ()

    @property
    def play_mode_index(self) -> int | None:
        """Index of the play mode in :data:`PLAY_MODES` (the monitor's number), None if unknown."""
        try:
            return PLAY_MODES.index(self.play_mode)
        except ValueError:
            return None


@dataclass(frozen=True, slots=True)
class Gyro:
    """``GYR``: torso angular velocity in the torso frame, deg/s as sent."""

    name: str
    x: float
    y: float
    z: float

    @property
    def deg_s(self) -> tuple[float, float, float]:
        """(x, y, z) in deg/s as sent."""
        return (self.x, self.y, self.z)

    @property
    def rad_s(self) -> tuple[float, float, float]:
        """(x, y, z) in rad/s."""
        return (self.x * _DEG, self.y * _DEG, self.z * _DEG)


@dataclass(frozen=True, slots=True)
class Accel:
    """``ACC``: torso acceleration minus gravity in the torso frame, m/s² (≈ (0, 0, 9.81) at rest)."""

    name: str
    x: float
    y: float
    z: float

    @property
    def vector(self) -> tuple[float, float, float]:
        """(x, y, z) in m/s²."""
        return (self.x, self.y, self.z)


@dataclass(frozen=True, slots=True)
class FootPressure:
    """``FRP``: contact point (m, foot box frame) and summed force (N) of one foot or toe."""

    name: str
    cx: float
    cy: float
    cz: float
    fx: float
    fy: float
    fz: float

    @property
    def point(self) -> tuple[float, float, float]:
        """Point of application (m) in the foot (toe) body frame, relative to its box centre."""
        return (self.cx, self.cy, self.cz)

    @property
    def force(self) -> tuple[float, float, float]:
        """Summed contact force (N) in the same frame."""
        return (self.fx, self.fy, self.fz)


@dataclass(frozen=True, slots=True)
class Polar:
    """``(pol d h v)``: distance (m), horizontal and vertical angle (deg) in the camera frame."""

    distance: float
    horizontal: float
    vertical: float

    @property
    def horizontal_rad(self) -> float:
        """Horizontal angle in radians (0 ahead, positive to the left)."""
        return self.horizontal * _DEG

    @property
    def vertical_rad(self) -> float:
        """Elevation in radians (positive up)."""
        return self.vertical * _DEG

    @property
    def xyz(self) -> tuple[float, float, float]:
        """Cartesian point (m) in the camera frame: x = right, y = forward, z = up."""
        h = self.horizontal * _DEG
        v = self.vertical * _DEG
        r = self.distance * math.cos(v)
        return (-r * math.sin(h), r * math.cos(h), self.distance * math.sin(v))


@dataclass(frozen=True, slots=True)
class VisionLine:
    """``(L (pol d1 h1 v1) (pol d2 h2 v2))``: the visible end points of a field line segment."""

    d1: float
    h1: float
    v1: float
    d2: float
    h2: float
    v2: float

    @property
    def start(self) -> Polar:
        """First end point as sent."""
        return Polar(self.d1, self.h1, self.v1)

    @property
    def end(self) -> Polar:
        """Second end point as sent."""
        return Polar(self.d2, self.h2, self.v2)


def _polar_map(names: tuple[str, ...], values: tuple[float, ...]) -> Mapping[str, Polar]:
    it = iter(values)
    return MappingProxyType(dict(zip(names, map(_make_polar, it, it, it), strict=True)))


@dataclass(frozen=True, slots=True)
class SeenPlayer:
    """``(P (team T) (id N) (<part> (pol …)) …)``: a robot (possibly our own body parts).

    Parts are stored flat as sent (``part_names``, ``part_values`` = d h v per part, all parsed);
    :attr:`parts` maps them to :class:`Polar` values (built on first use; last one wins).
    """

    team: str | None
    unum: int | None
    part_names: tuple[str, ...] = ()
    part_values: tuple[float, ...] = ()
    _parts: Mapping[str, Polar] | None = field(
        default=None, init=False, repr=False, compare=False, hash=False
    )

    @property
    def parts(self) -> Mapping[str, Polar]:
        """{part name: Polar} (``head``, ``rlowerarm``, ``llowerarm``, ``rfoot``, ``lfoot``)."""
        parts = self._parts
        if parts is None:
            parts = _polar_map(self.part_names, self.part_values)
            object.__setattr__(self, "_parts", parts)
        return parts


@dataclass(frozen=True, slots=True)
class Vision:
    """``See``: ball, landmarks (flags, goal posts, any other named point), lines, players.

    Everything is validated when the message is parsed; landmarks and lines are stored flat as sent
    (``landmark_names``/``landmark_values``: d h v each; ``line_values``: d1 h1 v1 d2 h2 v2 each)
    and :attr:`landmarks` / :attr:`lines` give them as values, built on first use. The parser may
    leave ``line_values`` deferred (see :func:`deferrable`): its numbers are then converted on first
    read. Items of an unknown form are kept in ``unknown``.
    """

    ball: Polar | None
    landmark_names: tuple[str, ...] = ()
    landmark_values: tuple[float, ...] = ()
    line_values: tuple[float, ...] = ()
    players: tuple[SeenPlayer, ...] = ()
    unknown: tuple[SExpr, ...] = ()
    _lines: tuple[VisionLine, ...] | None = field(
        default=None, init=False, repr=False, compare=False, hash=False
    )
    _landmarks: Mapping[str, Polar] | None = field(
        default=None, init=False, repr=False, compare=False, hash=False
    )

    @property
    def lines(self) -> tuple[VisionLine, ...]:
        """The field line segments seen, in the order sent."""
        lines = self._lines
        if lines is None:
            it = iter(self.line_values)
            lines = tuple(map(_make_line, it, it, it, it, it, it))
            object.__setattr__(self, "_lines", lines)
        return lines

    @property
    def landmarks(self) -> Mapping[str, Polar]:
        """{name: Polar} of the flags, goal posts (and other named points) seen; not the ball."""
        marks = self._landmarks
        if marks is None:
            marks = _polar_map(self.landmark_names, self.landmark_values)
            object.__setattr__(self, "_landmarks", marks)
        return marks

    @property
    def flags(self) -> dict[str, Polar]:
        """The corner flags seen (F1L, F2L, F1R, F2R)."""
        return {k: p for k, p in self.landmarks.items() if k in FLAG_NAMES}

    @property
    def goal_posts(self) -> dict[str, Polar]:
        """The goal posts seen (G1L, G2L, G1R, G2R)."""
        return {k: p for k, p in self.landmarks.items() if k in GOAL_POST_NAMES}


def deferrable(cls: type, name: str) -> None:
    """Let the field ``name`` of the slots dataclass ``cls`` hold a deferred value.

    A deferred value is a :func:`functools.partial` that produces the real one; the field calls it
    on first read and keeps the result, so every reader, ``==``, ``repr``, hashing and pickling only
    ever see real values. The parser defers numbers that may never be read (vision lines) after
    validating them: the call cannot fail.
    """
    slot = cls.__dict__[name]  # the member descriptor of the slot
    get, put = slot.__get__, slot.__set__

    def read(self: Any) -> Any:
        value = get(self)
        if type(value) is partial:
            value = value()
            put(self, value)
        return value

    setattr(cls, name, property(read, put, doc=f"``{name}`` (computed on first read if deferred)"))


deferrable(Vision, "line_values")


@dataclass(frozen=True, slots=True)
class Hear:
    """``hear``: speaker's team, game time, direction (deg, field frame; None = own message), text."""

    team: str
    time: float
    direction: float | None
    text: str

    @property
    def is_self(self) -> bool:
        """True for the echo of our own ``say``."""
        return self.direction is None


@dataclass(frozen=True, slots=True)
class Perception:
    """One server message: every perceptor of one cycle; absent perceptors are None / empty."""

    time: float | None
    game_state: GameState | None = None
    gyro: Gyro | None = None
    accel: Accel | None = None
    joints: Mapping[str, float] = field(default_factory=_empty, hash=False)
    joints_deg: Mapping[str, float] = field(default_factory=_empty, hash=False)
    feet: Mapping[str, FootPressure] = field(default_factory=_empty, hash=False)
    vision: Vision | None = None
    hear: tuple[Hear, ...] = ()
    unknown: tuple[SExpr, ...] = ()

    def joint(self, name: str) -> float:
        """Angle of the joint ``name`` (perceptor name, e.g. ``'rlj3'``) in radians."""
        return self.joints[name]


def fast_constructor(cls: type) -> Any:
    """A positional constructor for a frozen slots dataclass that skips ``__init__`` (parser hot path).

    The result is equal to ``cls(*args)`` for classes without ``__post_init__`` (all of them here):
    fields that are not ``__init__`` arguments get their plain default. A frozen ``__init__`` sets
    each field with a slow ``object.__setattr__`` call; instead the fields are stored into an instance
    of a plain twin class with the same slots (fast attribute stores), which then becomes a ``cls`` by
    ``__class__`` assignment (allowed between classes of the same layout).
    """
    flds = fields(cls)
    names = [f.name for f in flds if f.init]
    twin = type(f"_{cls.__name__}Slots", (), {"__slots__": cls.__slots__, "__module__": cls.__module__})
    object.__new__(twin).__class__ = cls  # TypeError here (at import) if the layouts differ
    ns: dict[str, Any] = {"_new": object.__new__, "_twin": twin, "_cls": cls}
    body = []
    for i, fl in enumerate(flds):
        if fl.init:
            body.append(f"    o.{fl.name} = {fl.name}\n")
        else:  # not an __init__ argument: its plain default
            ns[f"_d{i}"] = fl.default
            names.append(f"_d{i}=_d{i}")
            body.append(f"    o.{fl.name} = _d{i}\n")
    args = ", ".join([*names, "_new=_new", "_twin=_twin", "_cls=_cls"])
    src = f"def make({args}):\n    o = _new(_twin)\n{''.join(body)}    o.__class__ = _cls\n    return o\n"
    exec(src, ns)  # noqa: S102 - fixed template, names come from the dataclass fields
    make = ns["make"]
    make.__doc__ = f"Fast positional constructor of {cls.__name__}."
    return make


_make_polar = fast_constructor(Polar)
_make_line = fast_constructor(VisionLine)
