"""What the robot does in one cycle: joint velocities, a beam, a say; encoded once per cycle.

Skills return an :class:`Action`; actions of several skills combine with ``|`` (the right one's
joints replace the left one's, e.g. a head scan over a walk), and the runtime encodes the result
into one command string (:meth:`Action.encode`), the only place effector commands are written.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from agent.comm.commands import beam as beam_cmd
from agent.comm.commands import hinge
from agent.comm.commands import say as say_cmd

_EMPTY: Mapping[str, float] = MappingProxyType({})


@dataclass(frozen=True, slots=True)
class Action:
    """Joint velocities (rad/s by effector name, in command order), an optional beam
    (x, y in m, heading in degrees, team frame) and an optional say message."""

    joints: Mapping[str, float] = field(default_factory=lambda: _EMPTY)
    beam: tuple[float, float, float] | None = None
    say: str | None = None

    def __or__(self, other: Action) -> Action:
        """This action with ``other`` on top: its joints replace ours, its beam/say if set."""
        joints = dict(self.joints)
        joints.update(other.joints)
        return Action(joints, other.beam if other.beam is not None else self.beam,
                      other.say if other.say is not None else self.say)

    def encode(self) -> str:
        """The effector commands: beam, hinges, say (non-finite values raise ``ValueError``)."""
        out = [] if self.beam is None else [beam_cmd(*self.beam)]
        out.extend(hinge(e, v) for e, v in self.joints.items())
        if self.say is not None:
            out.append(say_cmd(self.say))
        return "".join(out)


#: No command: every joint keeps the velocity it was last sent.
NOTHING = Action()
