"""Every recorded server message parsed; values checked against the message text itself."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from agent.comm.parse import _general, parse_perception
from agent.comm.perception import PLAY_MODES

NUM = r"(-?[0-9.]+|-?nan|-?inf)"


def fl(s: str) -> float:
    return float(s)


def test_every_message_values(recv_messages: list[tuple[str, bytes]]) -> None:
    seen_vision = seen_frp = seen_players = 0
    for where, raw in recv_messages:
        text = raw.decode()
        p = parse_perception(raw)
        # time
        (now,) = re.findall(r"\(time \(now " + NUM + r"\)\)", text)
        assert p.time == fl(now), where
        # game state
        gs = re.search(r"\(GS ((?:\(\w+ [^()\s]+\) ?)*)\)", text)
        assert gs is not None
        items = dict(re.findall(r"\((\w+) ([^()\s]+)\)", gs.group(1)))
        g = p.game_state
        assert g is not None
        assert g.time == fl(items["t"]) and g.play_mode == items["pm"], where
        assert g.score_left == int(items["sl"]) and g.score_right == int(items["sr"])
        assert g.unum == (int(items["unum"]) if "unum" in items else None)
        assert g.side == items.get("team")
        # gyro / accelerometer
        (gyr,) = re.findall(r"\(GYR \(n torso\) \(rt " + " ".join([NUM] * 3) + r"\)\)", text)
        assert p.gyro is not None and p.gyro.deg_s == tuple(map(fl, gyr))
        assert p.gyro.rad_s == pytest.approx(tuple(math.radians(fl(x)) for x in gyr))
        (acc,) = re.findall(r"\(ACC \(n torso\) \(a " + " ".join([NUM] * 3) + r"\)\)", text)
        assert p.accel is not None and p.accel.vector == tuple(map(fl, acc))
        # joints: degrees as sent, radians inside
        hj = re.findall(r"\(HJ \(n (\w+)\) \(ax " + NUM + r"\)\)", text)
        assert len(hj) == 22
        assert dict(p.joints_deg) == {n: fl(v) for n, v in hj}, where
        for n, v in hj:
            assert p.joints[n] == pytest.approx(math.radians(fl(v)), abs=1e-12)
        # foot pressure: present exactly when sent
        frp = re.findall(
            r"\(FRP \(n (\w+)\) \(c " + " ".join([NUM] * 3) + r"\) \(f " + " ".join([NUM] * 3)
            + r"\)\)", text
        )
        assert set(p.feet) == {f[0] for f in frp}
        for n, *vals in frp:
            assert p.feet[n].point + p.feet[n].force == tuple(map(fl, vals))
        seen_frp += bool(frp)
        # vision
        if "(See " not in text:
            assert p.vision is None
            continue
        seen_vision += 1
        v = p.vision
        assert v is not None
        lines = re.findall(r"\(L \(pol " + " ".join([NUM] * 3) + r"\) \(pol "
                           + " ".join([NUM] * 3) + r"\)\)", text)
        assert [(ln.d1, ln.h1, ln.v1, ln.d2, ln.h2, ln.v2) for ln in v.lines] == [
            tuple(map(fl, ln)) for ln in lines
        ]
        ball = re.findall(r"\(B \(pol " + " ".join([NUM] * 3) + r"\)\)", text)
        if ball:
            b = v.ball
            assert b is not None
            assert (b.distance, b.horizontal, b.vertical) == tuple(map(fl, ball[0]))
        else:
            assert v.ball is None
        marks = re.findall(r"\(([FG][12][LR]) \(pol " + " ".join([NUM] * 3) + r"\)\)", text)
        assert {k: (x.distance, x.horizontal, x.vertical) for k, x in v.landmarks.items()} == {
            m[0]: tuple(map(fl, m[1:])) for m in marks
        }
        groups = re.findall(r"\(P \(team (\w+)\) \(id (\d+)\)((?: \(\w+ \(pol [^)]*\)\))+)\)", text)
        assert [(pl.team, pl.unum) for pl in v.players] == [(t, int(i)) for t, i, _ in groups]
        for pl, (_, _, body) in zip(v.players, groups, strict=True):
            parts = re.findall(r"\((\w+) \(pol " + " ".join([NUM] * 3) + r"\)\)", body)
            assert {k: (x.distance, x.horizontal, x.vertical) for k, x in pl.parts.items()} == {
                q[0]: tuple(map(fl, q[1:])) for q in parts
            }
        seen_players += len(groups)
        assert p.unknown == () and v.unknown == ()
    assert seen_vision > 300 and seen_frp > 500 and seen_players > 300


def test_fast_path_equals_general_parser(recv_messages: list[tuple[str, bytes]]) -> None:
    for where, raw in recv_messages:
        assert parse_perception(raw) == _general(raw.decode("latin-1")), where


def test_first_transcript_messages_by_hand(rcss_fixtures: Path) -> None:
    lines = (rcss_fixtures / "transcripts/t1_type0_beam_still_recv.txt").read_text().splitlines()
    msgs = {int(i): parse_perception(m.encode()) for i, m in (ln.split("\t") for ln in lines)}
    p1 = msgs[1]
    assert p1.time == 0.88
    assert p1.game_state.play_mode == "BeforeKickOff" and p1.game_state.unum is None
    assert p1.vision is not None
    assert p1.vision.landmarks["F1L"].distance == 18.66
    assert p1.vision.landmarks["F1L"].horizontal == 54.08
    assert p1.vision.ball.vertical == -58.24
    assert len(p1.vision.lines) == 9
    assert p1.vision.lines[0].start.distance == 1.90 and p1.vision.lines[0].end.vertical == -8.44
    assert p1.vision.players == ()
    assert math.copysign(1.0, p1.joints_deg["hj1"]) == -1.0  # "-0.00" keeps its sign
    p3 = msgs[3]
    assert p3.game_state.unum == 1 and p3.game_state.side == "left"
    assert p3.accel.z == 29.42
    assert msgs[2].vision is None and msgs[4].vision is not None
    assert msgs[4].vision.players[0].team == "Fixture" and msgs[4].vision.players[0].unum == 1
    assert "rlowerarm" in msgs[4].vision.players[0].parts


def test_game_states_of_monitor_run(rcss_fixtures: Path) -> None:
    """The agents' GS lines recorded during the trainer run: every play mode string survives."""
    modes = set()
    for name in ("monitor_agentL_gs.tsv", "monitor_agentR_gs.tsv"):
        rows = (rcss_fixtures / "monitor" / name).read_text().splitlines()[1:]
        for row in rows:
            gs_text = row.split("\t")[3]
            g = parse_perception(gs_text.encode()).game_state
            items = dict(re.findall(r"\((\w+) ([^()\s]+)\)", gs_text))
            assert g.play_mode == items["pm"] and g.time == float(items["t"])
            assert (g.score_left, g.score_right) == (int(items["sl"]), int(items["sr"]))
            modes.add(g.play_mode)
    assert {"BeforeKickOff", "PlayOn", "KickOff_Left"} <= modes
    assert modes <= set(PLAY_MODES)


def test_cartesian_camera_frame() -> None:
    p = parse_perception(b"(See (B (pol 2.00 0.00 0.00)) (F1L (pol 1.00 90.00 0.00))"
                         b" (G1L (pol 3.00 -90.00 0.00)) (F2L (pol 1.00 0.00 90.00)))")
    v = p.vision
    assert v.ball.xyz == pytest.approx((0.0, 2.0, 0.0))  # straight ahead = +y
    assert v.landmarks["F1L"].xyz == pytest.approx((-1.0, 0.0, 0.0), abs=1e-12)  # left = -x
    assert v.landmarks["G1L"].xyz == pytest.approx((3.0, 0.0, 0.0), abs=1e-12)
    assert v.landmarks["F2L"].xyz == pytest.approx((0.0, 0.0, 1.0), abs=1e-12)  # up = +z
    assert set(v.flags) == {"F1L", "F2L"} and set(v.goal_posts) == {"G1L"}


def test_hear_unknown_and_server_number_formats() -> None:
    msg = (b"(time (now 9.02))(GS (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))"
           b"(hear AAA 0.00 self hello_1)(hear AAA 0.00 0.46 hello_1)(hear  0.00 self x)"
           b"(GYR (n torso) (rt nan -0.00 1e-3))(ACC (n torso) (a -inf 2.5E+1 -0.00))"
           b"(mypos 1 2 3)(HJ (n hj1) (ax 12.5) (rt 3))(See (CNR (pol 1 2 3)) (mypos 1 2 3))")
    p = parse_perception(msg)
    assert [(h.team, h.time, h.direction, h.text, h.is_self) for h in p.hear] == [
        ("AAA", 0.0, None, "hello_1", True),
        ("AAA", 0.0, 0.46, "hello_1", False),
        ("", 0.0, None, "x", True),
    ]
    assert math.isnan(p.gyro.x) and math.copysign(1, p.gyro.y) == -1 and p.gyro.z == 0.001
    assert p.accel.x == -math.inf and p.accel.y == 25.0
    assert p.unknown == (("mypos", "1", "2", "3"),)
    assert p.joints_deg == {"hj1": 12.5}
    assert p.vision.landmarks["CNR"].distance == 1.0
    assert p.vision.unknown == (("mypos", "1", "2", "3"),)


def test_empty_see_and_minimal_messages() -> None:
    p = parse_perception(b"(time (now 1.00))(See )")
    assert p.time == 1.0 and p.vision is not None and p.vision.ball is None
    assert p.vision.lines == () and p.game_state is None and p.joints == {}


@pytest.mark.parametrize(
    "bad",
    [b"", b"(", b")", b"(time (now 1.0)", b"(time (now x))", b"(time (now 1_0))", b"atom",
     b"(HJ (n hj1))", b"(HJ (n hj1) (ax 1 2))", b"(GS (sl 0))", b"(GS (sl x) (t 0) (pm a))",
     b"(See (B (pol 1 2)))", b"(See (P (team a) (id x) (head (pol 1 2 3))))",
     b"(hear a b)", b"(FRP (n rf) (c 1 2 3))", b"(" * 100 + b")" * 100, b"(GYR (n t) (rt 1 2 z))"],
)
def test_malformed_raises_parse_error(bad: bytes) -> None:
    from agent.errors import ParseError

    with pytest.raises(ParseError):
        parse_perception(bad)


def test_payload_type_checked() -> None:
    with pytest.raises(TypeError):
        parse_perception("(time (now 1))")  # type: ignore[arg-type]


def test_monitor_json_untouched(rcss_fixtures: Path) -> None:
    """Sanity check of the recording used for ground truth below (guards the fixture copy)."""
    meta = json.loads((rcss_fixtures / "transcripts/t1_type0_beam_still_meta.json").read_text())
    assert meta["received"] == 251


def test_fast_paths_agree_on_unusual_layouts() -> None:
    """Orders the server may produce (players first, ball not last, 5 FRPs) parse the same way."""
    from test_fuzz import SAMPLES

    for msg in SAMPLES:
        text = msg.decode()
        assert parse_perception(msg) == _general(text)
    p = parse_perception(SAMPLES[2])
    assert p.vision.ball.distance == 3.0  # the last B wins, like the general parser
    assert list(p.vision.landmarks) == ["G1L"]
    assert [(pl.team, pl.unum, pl.part_names) for pl in p.vision.players] == [
        ("A", 2, ("head",)), ("B", 3, ("lfoot", "lfoot")), ("C", 4, ())]
    assert p.vision.players[1].parts["lfoot"].distance == 7.0
    q = parse_perception(SAMPLES[3])
    assert sorted(q.feet) == ["lf", "lf1", "rf", "rf1"] and q.feet["lf"].fx == 9.0
    assert q.hear[0].direction == -12.5 and q.joints_deg == {"rlj5": 1, "rlj6": 1, "rlj7": 2}


def test_canonical_path_variants() -> None:
    """The same unusual layouts in the exact server grammar go through the canonical path."""
    from test_fuzz import SAMPLES

    from agent.comm.parse import _CANONICAL

    a = SAMPLES[2].replace(b" (P (team C) (id 4))", b"")
    b = SAMPLES[3].replace(b"(FRP (n lf) (c 9 9 9) (f 9 9 9))", b"")
    for msg in (a, b, SAMPLES[0], SAMPLES[1]):
        assert _CANONICAL.fullmatch(msg.decode()) is not None
        assert parse_perception(msg) == _general(msg.decode())
    assert parse_perception(a).vision.ball.distance == 3.0
    assert parse_perception(b).feet["lf"].fx == 1.0


def test_fast_constructors_equal_dataclass_init() -> None:
    from agent.comm.perception import (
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
        fast_constructor,
    )

    cases = [
        (Polar, (1.0, -2.0, 3.5)),
        (VisionLine, (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)),
        (GameState, (1.5, "PlayOn", 1, 2, 3, "left", ())),
        (Gyro, ("torso", 1.0, 2.0, 3.0)),
        (Accel, ("torso", 1.0, 2.0, 9.81)),
        (FootPressure, ("rf", 0.0, -0.01, -0.01, 0.0, 0.1, 22.6)),
        (Hear, ("A", 0.0, None, "hi")),
        (SeenPlayer, ("A", 1, ("head",), (1.0, 2.0, 3.0))),
        (Vision, (None, ("F1L",), (1.0, 2.0, 3.0), (), (), ())),
        (Perception, (1.0, None, None, None, {}, {}, {}, None, (), ())),
    ]
    for cls, args in cases:
        fast, slow = fast_constructor(cls)(*args), cls(*args)
        assert fast == slow and repr(fast) == repr(slow), cls
    v = fast_constructor(Vision)(None, ("F1L",), (1.0, 2.0, 3.0), (1.0,) * 6, (), ())
    assert v.landmarks["F1L"] == Polar(1.0, 2.0, 3.0) and v.lines == (VisionLine(*(1.0,) * 6),)
    assert v.lines is v.lines  # built once


def test_part_named_p() -> None:
    from test_fuzz import SAMPLES

    p = parse_perception(SAMPLES[-1])
    assert p == _general(SAMPLES[-1].decode())
    assert p.vision.players[0].part_names == ("P", "rlowerarm")


def test_calibration_recorder_values(rcss_fixtures: Path) -> None:
    """The calibration capture stored each pose's joints and sim time next to its message."""
    calib = json.loads((rcss_fixtures / "calibration_type0.json").read_text())
    for pose in calib["poses"]:
        p = parse_perception(pose["perception"].encode())
        assert p.time == pose["sim_time"]
        assert dict(p.joints_deg) == pose["joints_deg"], pose["id"]
        assert set(p.joints) == set(calib["joints"])
