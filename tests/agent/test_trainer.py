"""Monitor stream ground truth from the recorded run, and trainer commands on the wire."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from agent_loopback import LoopbackServer, Peer, frame, load_tsv

from agent.comm.parse import parse_sexprs
from agent.comm.trainer import MonitorParser, Trainer
from agent.errors import ParseError, ProtocolError


@pytest.fixture(scope="module")
def monitor(rcss_fixtures: Path) -> tuple[list[bytes], list[dict]]:
    msgs = [m for _, m in load_tsv(rcss_fixtures / "monitor/monitor_first_full_plus_10.txt")]
    trace = [json.loads(ln) for ln in (rcss_fixtures / "monitor/monitor_trainer_trace.tsv")
             .read_text().splitlines()]
    return msgs, trace


def test_full_state_and_updates_match_trace(monitor: tuple[list[bytes], list[dict]]) -> None:
    msgs, trace = monitor
    mp = MonitorParser()
    for i, raw in enumerate(msgs):
        s = mp.feed(raw)
        tr = trace[i]
        assert s.full == (tr["kind"] == "full")
        assert s.ball == pytest.approx(tuple(tr["ball_pos"]), abs=6e-5)
        left, right = s.agent("left", 1), s.agent("right", 1)
        assert left is not None and right is not None
        assert left.position == pytest.approx(tuple(tr["L_torso_pos"]), abs=6e-5)
        assert right.position == pytest.approx(tuple(tr["R_torso_pos"]), abs=6e-5)
        assert left.heading_deg == pytest.approx(tr["L_torso_heading_deg"], abs=0.01)
        assert right.heading_deg == pytest.approx(tr["R_torso_heading_deg"], abs=0.01)
        assert left.up_z == pytest.approx(1.0, abs=1e-3)
        assert (left.robot_type, right.robot_type) == (0, 4)
        assert s.team_left == "MonL" and s.team_right == "MonR"
        assert s.play_mode == 0 and s.play_mode_name == "BeforeKickOff" and s.time == 0.0


def test_full_state_numbers_from_text(monitor: tuple[list[bytes], list[dict]]) -> None:
    msgs, _ = monitor
    s = MonitorParser().feed(msgs[0])
    assert s.ball == (0.0, 0.0, 0.0417605)  # "(SLT 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0.0417605 1)"
    left = s.agent("left", 1)
    assert left.position == (-1.96131, -0.0089726, 0.383873)
    assert left.matrix[4:7] == (0.99984, -0.0178894, 3.74134e-05)  # torso +y axis = forward
    assert math.isclose(left.heading_deg, math.degrees(math.atan2(-0.0178894, 0.99984)))
    assert s.score_left == 0 and s.half == 1
    assert s.predicates["FieldLength"] == ("30",)


def test_update_with_other_shape_is_refused(monitor: tuple[list[bytes], list[dict]]) -> None:
    msgs, _ = monitor
    mp = MonitorParser()
    mp.feed(msgs[0])
    with pytest.raises(ProtocolError):
        mp.feed(b"((time 1))(RDS 0 1)((nd)(nd))")
    with pytest.raises(ParseError):
        mp.feed(b"((time 1))(RSG 0 1)((nd TRF (SLT 1 2)))")
    with pytest.raises(ParseError):
        mp.feed(b"((time 1)")


def test_trainer_commands_on_the_wire(rcss_fixtures: Path) -> None:
    recorded = [ln.split("\t", 1)[1] for ln in
                (rcss_fixtures / "monitor/monitor_trainer_sent.txt").read_text().splitlines()]
    got: list[bytes] = []
    full = load_tsv(rcss_fixtures / "monitor/monitor_first_full_plus_10.txt")[0][1]

    def script(peer: Peer) -> None:
        for _ in range(11):
            got.append(peer.read_frame())
        peer.send(frame(b"((time 0))(RDS 0 1)()") + frame(full))

    srv = LoopbackServer(script)
    with Trainer("127.0.0.1", srv.port, retries=0) as tr:
        tr.play_mode("PlayOn")
        tr.ball_pos(1, 1, 0.042)
        tr.ball_vel(2, 0, 0)
        tr.move_agent(1, "Left", -1, 1, 0.5)
        tr.move_agent(1, "Right", 3, -1, 0.4, 90)
        tr.play_mode("BeforeKickOff")
        tr.kick_off("Left")
        tr.drop_ball()
        tr.set_time(100)
        tr.set_score(2, 1)
        state = tr.wait_full_state()
        with pytest.raises(ValueError):
            tr.play_mode("NoSuchMode")
        with pytest.raises(ValueError):
            tr.kick_off("Blue")
        with pytest.raises(ValueError):
            tr.ball_pos(math.nan, 0)
    srv.join()
    expected = recorded[:3] + recorded[4:6] + recorded[7:12] + ["(reqfullstate)"]
    assert [parse_sexprs(g) for g in got] == [parse_sexprs(e) for e in expected]
    assert state.full and state.agent("right", 1) is not None
