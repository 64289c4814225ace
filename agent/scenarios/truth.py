"""Ground truth from the monitor stream, read in step with the agent's cycle."""

from __future__ import annotations

import math

from agent.comm.trainer import MonitorState, Trainer
from agent.errors import CycleTimeout


class Truth:
    """Full states of the monitor stream, read without blocking the agent's cycle."""

    def __init__(self, trainer: Trainer, side: str, unum: int) -> None:
        self.trainer, self.side, self.unum = trainer, side, unum
        self.latest: MonitorState | None = None
        self._want = False
        self.full: MonitorState | None = None

    @property
    def pending(self) -> bool:
        """A full state was requested and has not arrived yet."""
        return self._want

    def request(self) -> None:
        self.full = None
        self._want = True
        self.trainer.request_full_state()

    def poll(self) -> None:
        while True:
            try:
                s = self.trainer.receive(timeout=0.002)
            except CycleTimeout:
                return
            self.latest = s
            if self._want and s.full:
                self.full, self._want = s, False

    def pose(self) -> tuple[float, float, float] | None:
        """(x, y, heading) of our torso in the last requested full state."""
        if self.full is None:
            return None
        a = self.full.agent(self.side, self.unum)
        if a is None:
            return None
        x, y, _ = a.position
        return x, y, math.radians(a.heading_deg)
