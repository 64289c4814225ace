"""The harness's local rcssserver3d in its two modes: sync (the default) and real-time (on request)."""

from __future__ import annotations

import math
from collections.abc import Callable

import pytest

from agent.scenarios.walk import WalkSpec, run_walk

from ..servers import ServerUnderTest

pytestmark = pytest.mark.rcss


def test_default_server_is_in_sync_mode_with_the_project_settings(rcss_server: ServerUnderTest) -> None:
    if rcss_server.local is None:
        pytest.skip("RCSS_SERVER: an external server, its settings are not ours")
    assert "(AgentControl) Running in sync mode." in rcss_server.local.log_tail(1000)
    dot = rcss_server.local.workdir / "home" / ".simspark"
    spark, rcss = (dot / "spark.rb").read_text(), (dot / "rcssserver3d.rb").read_text()
    for line in ("$agentSyncMode = true", "$serverMultiThreadedMode = false", "$threadedAgentControl = false"):
        assert f"\n{line}\n" in spark
    assert "\n$enableRealTimeMode = false\n" in rcss


def test_forward_walk_in_real_time_mode(start_rcss: Callable[..., ServerUnderTest]) -> None:
    """The paper's forward walk against a server that does not wait for the agent."""
    srv = start_rcss(sync=False)
    if srv.local is not None:  # the server says so in sync mode only
        assert "(AgentControl) Running in sync mode" not in srv.local.log_tail(1000)
    r = run_walk(WalkSpec(name="forward"), *srv.addr)
    assert not r.fell, f"fell on its {r.fall_side}"
    assert r.measured is not None, "no ground truth"
    (px, py, pa), (mx, my, ma) = r.planned, r.measured
    err = math.hypot(mx - px, my - py)
    print(f"\nforward walk, real-time mode: measured {r.as_json()['measured']}, error {err * 100:.2f} cm")
    assert err <= 0.02 and abs(math.degrees(ma - pa)) <= 3.0
