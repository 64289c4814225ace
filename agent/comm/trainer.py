"""Monitor/trainer client for port 3200: trainer commands and ground truth from the scene graph.

The monitor stream is ``(<predicates>)(RSG 0 1)(<scene>)`` (full state) or ``… (RDS 0 1) …``
(update: the same tree shape, an ``SLT`` only where a transform changed). SLT = local 4×4
transform, 16 numbers column-major. Agents are top-level nodes whose first child is the torso
(its mesh is ``models/naobody<T>.obj`` with materials ``matNum<N>``, ``matLeft|matRight``).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from agent.comm.connection import FramedSocket, open_socket
from agent.comm.frames import DEFAULT_MAX_FRAME
from agent.comm.parse import parse_sexprs
from agent.comm.perception import PLAY_MODES, SExpr
from agent.errors import ParseError, ProtocolError

log = logging.getLogger(__name__)

Matrix = tuple[float, ...]  # 16 numbers, column-major
_IDENTITY: Matrix = (1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0)
TEAMS = ("Left", "Right", "None")


def _mul(a: Matrix, b: Matrix) -> Matrix:
    """Column-major 4×4 product a·b (column-major a read row by row is aᵀ, and bᵀaᵀ = (ab)ᵀ)."""
    return tuple((np.reshape(b, (4, 4)) @ np.reshape(a, (4, 4))).ravel().tolist())


@dataclass(frozen=True, slots=True)
class AgentPose:
    """Ground-truth torso pose of one robot (world frame, metres)."""

    side: str  # "left" / "right"
    unum: int | None
    robot_type: int | None
    matrix: Matrix  # torso → world, column-major 4×4

    @property
    def position(self) -> tuple[float, float, float]:
        """Torso centre (x, y, z)."""
        m = self.matrix
        return (m[12], m[13], m[14])

    @property
    def heading_deg(self) -> float:
        """World heading of the robot's forward (+y torso) axis, degrees, 0 = world +x."""
        m = self.matrix
        return math.degrees(math.atan2(m[5], m[4]))

    @property
    def up_z(self) -> float:
        """World z component of the torso's up axis (1 = upright)."""
        return self.matrix[10]


@dataclass(frozen=True, slots=True)
class MonitorState:
    """What one monitor message tells (predicates accumulate over messages)."""

    full: bool
    time: float | None
    play_mode: int | None
    score_left: int | None
    score_right: int | None
    team_left: str | None
    team_right: str | None
    half: int | None
    ball: tuple[float, float, float] | None
    agents: tuple[AgentPose, ...]
    predicates: Mapping[str, tuple[str, ...]] = field(default_factory=dict, hash=False)

    @property
    def play_mode_name(self) -> str | None:
        """The play mode's server string."""
        pm = self.play_mode
        return PLAY_MODES[pm] if pm is not None and 0 <= pm < len(PLAY_MODES) else None

    def agent(self, side: str, unum: int) -> AgentPose | None:
        """The pose of robot ``unum`` of ``side`` ('left'/'right'), if present."""
        for a in self.agents:
            if a.side == side.lower() and a.unum == unum:
                return a
        return None


class _Node:
    __slots__ = ("kind", "slt", "props", "children")

    def __init__(self, kind: str | None, slt: Matrix | None, props: dict[str, tuple[str, ...]]):
        self.kind = kind
        self.slt = slt
        self.props = props
        self.children: list[_Node] = []


def _slt(vals: tuple[SExpr, ...]) -> Matrix:
    if len(vals) != 16 or not all(isinstance(v, str) for v in vals):
        raise ParseError("SLT needs 16 numbers")
    try:
        m = tuple(float(v) for v in vals)  # type: ignore[arg-type]
    except ValueError:
        raise ParseError("SLT with a non-number") from None
    return m


def _build(expr: tuple[SExpr, ...]) -> _Node:
    """A node from ``(nd [kind] (prop …)… (nd …)…)``."""
    kind = None
    slt = None
    props: dict[str, tuple[str, ...]] = {}
    kids: list[tuple[SExpr, ...]] = []
    for item in expr[1:]:
        if isinstance(item, str):
            if kind is None:
                kind = item
            continue
        if not item or not isinstance(item[0], str):
            continue
        if item[0] == "nd":
            kids.append(item)
        elif item[0] == "SLT":
            slt = _slt(item[1:])
        else:
            props[item[0]] = tuple(x for x in item[1:] if isinstance(x, str))
    node = _Node(kind, slt, props)
    node.children = [_build(k) for k in kids]
    return node


def _preorder(nodes: list[_Node]) -> list[_Node]:
    out: list[_Node] = []
    stack = list(reversed(nodes))
    while stack:
        n = stack.pop()
        out.append(n)
        stack.extend(reversed(n.children))
    return out


def _nd_list(scene: SExpr) -> list[tuple[SExpr, ...]]:
    if not isinstance(scene, tuple):
        raise ParseError("monitor scene is not a list")
    out = []
    for x in scene:
        if not (isinstance(x, tuple) and x and x[0] == "nd"):
            raise ParseError("monitor scene contains a non-node")
        out.append(x)
    return out


class MonitorParser:
    """Sans-IO monitor stream reader: ``feed(payload) -> MonitorState``."""

    def __init__(self) -> None:
        self.predicates: dict[str, tuple[str, ...]] = {}
        self._roots: list[_Node] | None = None
        self._flat: list[_Node] = []

    def feed(self, payload: bytes | str) -> MonitorState:
        """Parse one monitor message (a full state or an update)."""
        exprs = parse_sexprs(payload)
        if not exprs:
            raise ParseError("empty monitor message")
        head = exprs[0]
        for pred in head:
            if isinstance(pred, tuple) and pred and isinstance(pred[0], str):
                self.predicates[pred[0]] = tuple(x for x in pred[1:] if isinstance(x, str))
        full = False
        if len(exprs) >= 3 and isinstance(exprs[1], tuple) and exprs[1]:
            tag = exprs[1][0]
            nds = _nd_list(exprs[2])
            if tag == "RSG":
                full = True
                self._roots = [_build(n) for n in nds]
                self._flat = _preorder(self._roots)
            elif tag == "RDS":
                self._update(nds)
        return self._state(full)

    def _update(self, nds: list[tuple[SExpr, ...]]) -> None:
        if self._roots is None:
            return  # no full state yet: nothing to apply the update to
        flat = _preorder([_build(n) for n in nds])
        if len(flat) != len(self._flat):
            raise ProtocolError(
                f"monitor update has {len(flat)} nodes, the scene {len(self._flat)}: "
                "request a full state"
            )
        for old, new in zip(self._flat, flat, strict=True):
            if new.slt is not None:
                old.slt = new.slt

    def _int(self, key: str) -> int | None:
        v = self.predicates.get(key)
        try:
            return int(v[0]) if v else None
        except ValueError:
            raise ParseError(f"monitor predicate {key} is not an integer") from None

    def _state(self, full: bool) -> MonitorState:
        ball = None
        agents: list[AgentPose] = []
        for root in self._roots or ():
            meshes = [c.props.get("load", ("",))[0] for c in root.children]
            if "models/soccerball.obj" in meshes:
                m = root.slt or _IDENTITY
                ball = (m[12], m[13], m[14])
                continue
            if not root.children:
                continue
            torso = root.children[0]
            info = self._agent_info(torso)
            if info is None:
                continue
            side, unum, rtype = info
            mat = _mul(root.slt or _IDENTITY, torso.slt or _IDENTITY)
            agents.append(AgentPose(side, unum, rtype, mat))
        t = self.predicates.get("time")
        team_l = self.predicates.get("team_left")
        team_r = self.predicates.get("team_right")
        try:
            time = float(t[0]) if t else None
        except ValueError:
            raise ParseError("monitor time is not a number") from None
        return MonitorState(
            full,
            time,
            self._int("play_mode"),
            self._int("score_left"),
            self._int("score_right"),
            team_l[0] if team_l else None,
            team_r[0] if team_r else None,
            self._int("half"),
            ball,
            tuple(agents),
            MappingProxyType(dict(self.predicates)),
        )

    @staticmethod
    def _agent_info(torso: _Node) -> tuple[str, int | None, int | None] | None:
        for n in _preorder(torso.children):
            load = n.props.get("load", ("",))[0]
            if load.startswith("models/naobody") and load.endswith(".obj"):
                mats = n.props.get("resetMaterials", ())
                side = "left" if "matLeft" in mats else "right" if "matRight" in mats else "none"
                unum = rtype = None
                for mat in mats:
                    if mat.startswith("matNum") and mat[6:].isdigit():
                        unum = int(mat[6:])
                    elif mat.startswith("matType") and mat[7:].isdigit():
                        rtype = int(mat[7:])
                if rtype is None and load[14:-4].isdigit():
                    rtype = int(load[14:-4])
                return side, unum, rtype
        return None


def _num(v: float) -> str:
    v = float(v)
    if not math.isfinite(v):
        raise ValueError(f"trainer command needs finite numbers, got {v!r}")
    return format(v, ".6g")


def _team(team: str) -> str:
    t = team.capitalize()
    if t not in TEAMS:
        raise ValueError(f"team must be Left, Right or None, got {team!r}")
    return t


class Trainer:
    """Client of the monitor port: trainer commands out, :class:`MonitorState` in."""

    def __init__(
        self,
        host: str = "127.0.0.1",
        port: int = 3200,
        *,
        timeout: float = 5.0,
        retries: int = 5,
        retry_delay: float = 0.5,
        max_frame: int = 16 * DEFAULT_MAX_FRAME,
    ) -> None:
        self.host, self.port, self.timeout = host, port, timeout
        self.retries, self.retry_delay, self.max_frame = retries, retry_delay, max_frame
        self.parser = MonitorParser()
        self._io: FramedSocket | None = None
        self.state: MonitorState | None = None

    def connect(self) -> Trainer:
        """Open the connection (bounded retries)."""
        if self._io is None:
            sock = open_socket(self.host, self.port, retries=self.retries,
                               retry_delay=self.retry_delay)
            self._io = FramedSocket(sock, self.max_frame)
        return self

    def close(self) -> None:
        """Close the connection (idempotent)."""
        if self._io is not None:
            self._io.close()
            self._io = None

    def __enter__(self) -> Trainer:
        return self.connect()

    def __exit__(self, *exc: object) -> None:
        self.close()

    def receive(self, timeout: float | None = None) -> MonitorState:
        """Read and parse the next monitor message."""
        if self._io is None:
            self.connect()
        assert self._io is not None
        self.state = self.parser.feed(self._io.recv(self.timeout if timeout is None else timeout))
        return self.state

    def wait_full_state(self, max_messages: int = 10) -> MonitorState:
        """Request a full state and return it (exact poses, not thresholded updates)."""
        self.request_full_state()
        for _ in range(max_messages):
            s = self.receive()
            if s.full:
                return s
        raise ProtocolError(f"no full state within {max_messages} monitor messages")

    def send(self, command: str) -> None:
        """Send one raw trainer command."""
        if self._io is None:
            self.connect()
        assert self._io is not None
        self._io.send(command)

    # trainer commands (PROTOCOL.md §10.2)
    def play_mode(self, mode: str) -> None:
        """``(playMode <mode>)`` with one of the server's play mode strings."""
        if mode not in PLAY_MODES:
            raise ValueError(f"unknown play mode {mode!r}")
        self.send(f"(playMode {mode})")

    def kick_off(self, team: str = "Left") -> None:
        """``(kickOff Left|Right|None)``."""
        self.send(f"(kickOff {_team(team)})")

    def move_agent(
        self, unum: int, team: str, x: float, y: float, z: float, yaw_deg: float | None = None
    ) -> None:
        """Move a robot's torso to (x, y, z); with ``yaw_deg`` also set it upright (``move``).

        ``yaw_deg`` is the server's move angle: 0 = robot faces world +y, −90 = faces +x.
        """
        where = f"(pos {_num(x)} {_num(y)} {_num(z)})" if yaw_deg is None else (
            f"(move {_num(x)} {_num(y)} {_num(z)} {_num(yaw_deg)})"
        )
        self.send(f"(agent (unum {int(unum)}) (team {_team(team)}) {where})")

    def ball_pos(self, x: float, y: float, z: float = 0.042) -> None:
        """``(ball (pos x y z))``."""
        self.send(f"(ball (pos {_num(x)} {_num(y)} {_num(z)}))")

    def ball_vel(self, vx: float, vy: float, vz: float = 0.0) -> None:
        """``(ball (vel vx vy vz))``."""
        self.send(f"(ball (vel {_num(vx)} {_num(vy)} {_num(vz)}))")

    def drop_ball(self) -> None:
        """``(dropBall)``."""
        self.send("(dropBall)")

    def request_full_state(self) -> None:
        """``(reqfullstate)``: a full scene follows a couple of messages later."""
        self.send("(reqfullstate)")

    def set_time(self, t: float) -> None:
        """``(time t)``: set the game clock."""
        self.send(f"(time {_num(t)})")

    def set_score(self, left: int, right: int) -> None:
        """``(score (left n) (right m))``."""
        self.send(f"(score (left {int(left)}) (right {int(right)}))")

    def kill_sim(self) -> None:
        """``(killsim)``: stop the server."""
        self.send("(killsim)")


def ground_truth(payloads: list[bytes]) -> list[MonitorState]:
    """Parse a recorded monitor stream (helper for tests and scripts)."""
    parser = MonitorParser()
    return [parser.feed(p) for p in payloads]


__all__: list[Any] = [
    "AgentPose",
    "MonitorParser",
    "MonitorState",
    "Trainer",
    "ground_truth",
]
