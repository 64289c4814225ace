"""The servers tests run against: what the ``server`` fixture yields, and helpers for its tests."""

from __future__ import annotations

import os
from dataclasses import dataclass

import pytest

import mjsim
from agent.comm.rcss_local import LocalRcssServer, find_rcssserver3d

EMBEDDED, RCSS = "embedded", "rcssserver3d"


@dataclass(frozen=True)
class ServerUnderTest:
    """One server a test runs against: ``kind`` is "embedded" or "rcssserver3d"."""

    kind: str
    host: str
    agent_port: int
    monitor_port: int
    embedded: mjsim.ServerHandle | None = None  # the embedded simulator's ground truth, if that one
    local: LocalRcssServer | None = None  # a local rcssserver3d started for this test

    @property
    def addr(self) -> tuple[str, int, int]:
        """(host, agent port, monitor port), as ``run_walk`` takes them."""
        return self.host, self.agent_port, self.monitor_port

    @property
    def is_rcss(self) -> bool:
        return self.kind == RCSS


def rcss_status() -> tuple[bool, str]:
    """Whether the rcssserver3d tests can run here, and one line saying with what or why not."""
    addr = os.environ.get("RCSS_SERVER")
    if addr:
        return True, f"external server RCSS_SERVER={addr}"
    found = find_rcssserver3d()
    if found.path is None:
        return False, found.reason
    return True, f"local {found.path} ({found.reason}), a fresh server per test"


def xfail_on_rcss(request: pytest.FixtureRequest, srv: ServerUnderTest, reason: str) -> None:
    """Mark this run as a known failure on rcssserver3d (non-strict: it may pass); no-op on embedded."""
    if srv.is_rcss:
        request.applymarker(pytest.mark.xfail(strict=False, reason=reason))


if __name__ == "__main__":  # `python -m tests.servers`: the one line .ci/run prints
    ok, why = rcss_status()
    print(f"rcssserver3d tests {'RUN' if ok else 'SKIPPED'}: {why}")
