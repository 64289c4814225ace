"""Fixtures for end-to-end walks: an embedded simulator per test (``server`` in tests/conftest.py runs
a test on both the embedded simulator and rcssserver3d)."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

import mjsim


@pytest.fixture
def embedded() -> Iterator[tuple[str, int, int]]:
    """(host, agent port, monitor port) of a fresh embedded simulator in sync mode."""
    with mjsim.start_server(sync=True, seed=0) as srv:
        yield "127.0.0.1", srv.agent_port, srv.monitor_port
