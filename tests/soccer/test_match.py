"""Headless 2 v 2 match smoke test through ``nao3d match`` on both servers (sync mode)."""

from __future__ import annotations

import json

import pytest

from agent.cli import main
from tests.servers import ServerUnderTest

SECONDS = 30.0
CYCLE = 0.02


def test_two_v_two_match(server: ServerUnderTest, capsys: pytest.CaptureFixture[str]) -> None:
    """Every agent connects and keeps its cycle, nobody fails, one reaches the ball, the ball moves."""
    argv = ["match", "--players", "2", "--seconds", str(SECONDS), "--json",
            "--server", f"{server.host}:{server.agent_port}", "--monitor-port", str(server.monitor_port)]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert out["seconds"] >= SECONDS
    agents = out["agents"]
    assert len(agents) == 4 and {a["side"] for a in agents} == {"left", "right"}
    for a in agents:
        assert a["error"] is None
        assert a["cycles"] >= SECONDS / CYCLE  # stepped through the whole match
        assert a["lost"] == 0  # sync mode: no cycle skipped
    assert min(a["min_ball_distance"] for a in agents) < 0.3  # somebody reached the ball
    # a contact (torso within 0.25 m) was counted, so the first one has a time within the match
    assert sum(a["touches"] for a in agents) >= 1
    assert out["first_touch"] is not None and 0.0 < out["first_touch"] <= out["seconds"]
    assert out["first_ball_move"] is not None and 0.0 < out["first_ball_move"] <= out["seconds"]
    assert out["wall_seconds"] > 0.0
    assert out["ball_travel"] > 0.02  # the ball at rest does not move: somebody moved it
    assert len(out["ball_start"]) == 3 and len(out["ball_end"]) == 3
    assert len(out["score"]) == 2
