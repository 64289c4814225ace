"""The NAO agent for rcssserver3d 0.7.3, in layers that import downward only:

``comm`` (framing, parsing, commands, connection, monitor/trainer) → ``world`` (IMU, fall state,
field) → ``skills`` (walk, balance, get-up; each returns an :class:`Action`) → ``runtime`` (the
one player loop) → ``scenarios`` (ping, walk and get-up trials) → ``cli`` (``nao3d``).

Public API (import from ``agent``): :func:`parse_perception`, the command encoders, the
:class:`Connection` to the agent port, :class:`JointController`, the monitor :class:`Trainer`,
the perception value types, :class:`World`, :class:`Action` and :class:`Player`. ``agent`` never
imports ``mjsim``.
"""

from agent.comm.commands import beam, hinge, hinge_velocities, init, say, scene, syn
from agent.comm.connection import CYCLE, Connection, CycleStats
from agent.comm.frames import DEFAULT_MAX_FRAME, FrameReader, encode_frame
from agent.comm.parse import parse_perception, parse_sexprs
from agent.comm.perception import (
    PLAY_MODES,
    Accel,
    FootPressure,
    GameState,
    Gyro,
    Hear,
    Perception,
    Polar,
    SeenPlayer,
    Vision,
    VisionLine,
)
from agent.comm.trainer import AgentPose, MonitorParser, MonitorState, Trainer
from agent.errors import (
    AgentError,
    ConnectError,
    CycleTimeout,
    FrameTooLarge,
    HandshakeError,
    ParseError,
    ProtocolError,
    ServerClosed,
)
from agent.model import JointSpec, effector_of, effector_specs, joint_specs
from agent.runtime import Player
from agent.skills.action import Action
from agent.skills.joints import JointController
from agent.world import World

__all__ = [
    "CYCLE",
    "DEFAULT_MAX_FRAME",
    "PLAY_MODES",
    "Accel",
    "Action",
    "AgentError",
    "AgentPose",
    "ConnectError",
    "Connection",
    "CycleStats",
    "CycleTimeout",
    "FootPressure",
    "FrameReader",
    "FrameTooLarge",
    "GameState",
    "Gyro",
    "HandshakeError",
    "Hear",
    "JointController",
    "JointSpec",
    "MonitorParser",
    "MonitorState",
    "ParseError",
    "Perception",
    "Player",
    "Polar",
    "ProtocolError",
    "SeenPlayer",
    "ServerClosed",
    "Trainer",
    "Vision",
    "VisionLine",
    "World",
    "beam",
    "effector_of",
    "effector_specs",
    "encode_frame",
    "hinge",
    "hinge_velocities",
    "init",
    "joint_specs",
    "parse_perception",
    "parse_sexprs",
    "say",
    "scene",
    "syn",
]
