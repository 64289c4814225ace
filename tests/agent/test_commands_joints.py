"""Command encoders and the joint P controller (values from config.nao_model())."""

from __future__ import annotations

import logging
import math
from pathlib import Path

import pytest

import config
from agent.comm.commands import beam, hinge, hinge_velocities, init, say, scene, syn
from agent.comm.frames import encode_frame
from agent.comm.parse import parse_sexprs
from agent.model import effector_of, joint_specs
from agent.skills.joints import JointController


def test_frame_encoding_big_endian() -> None:
    assert encode_frame("(syn)") == b"\x00\x00\x00\x05(syn)"
    assert encode_frame(b"x" * 300)[:4] == b"\x00\x00\x01\x2c"


def test_commands_match_recorded_sent_messages(rcss_fixtures: Path) -> None:
    sent = (rcss_fixtures / "transcripts/t1_type0_beam_still_sent.txt").read_text().splitlines()
    rec = [ln.split("\t", 1)[1] for ln in sent]
    assert scene(0) == rec[0]
    assert parse_sexprs(init(1, "Fixture")) == parse_sexprs(rec[1])
    assert parse_sexprs(beam(-2, 0, 0)) == parse_sexprs(rec[2])
    zero = hinge_velocities({s.effector: 0.0 for s in joint_specs(0).values()})
    assert parse_sexprs(zero) == parse_sexprs(rec[3])
    assert syn() == "(syn)"


def test_hinge_clipped_to_model_max_speed() -> None:
    model = {j["effector"]: j["max_speed_rad_s"] for j in config.nao_model()["types"]["2"]["joints"]}
    out = parse_sexprs(hinge_velocities({"lle5": 100.0, "lle6": -100.0, "he1": 1.25}, robot_type=2))
    assert out == [("lle5", str(model["lle5"])), ("lle6", str(-model["lle6"])), ("he1", "1.25")]
    assert model["lle5"] == 8.80667 and model["lle6"] == 3.47234
    assert hinge("he2", 9.0, 6.13955) == "(he2 6.13955)"


@pytest.mark.parametrize("v", [math.nan, math.inf, -math.inf, "1", None, True])
def test_hinge_refuses_non_finite(v: object) -> None:
    with pytest.raises(ValueError):
        hinge("he1", v)  # type: ignore[arg-type]
    with pytest.raises(ValueError):
        hinge_velocities({"he1": v})  # type: ignore[dict-item]


def test_unknown_effector_refused() -> None:
    with pytest.raises(ValueError):
        hinge_velocities({"rle7": 1.0}, robot_type=0)  # the toe exists only on type 4
    assert hinge_velocities({"rle7": 1.0}, robot_type=4) == "(rle7 1)"
    with pytest.raises(ValueError):
        hinge("(he1", 1.0)


def test_say_rules() -> None:
    assert say("hello_1") == "(say hello_1)"
    assert say("x" * 20) == f"(say {'x' * 20})"
    for bad in ["", "x" * 21, "a b", "a(b", "a)b", "é", "tab\t", 5]:
        with pytest.raises(ValueError):
            say(bad)  # type: ignore[arg-type]


def test_scene_init_beam_validation() -> None:
    assert [scene(t)[-2] for t in range(5)] == ["0", "1", "2", "3", "4"]
    for bad in (-1, 5, 1.0, True, "0"):
        with pytest.raises(ValueError):
            scene(bad)  # type: ignore[arg-type]
    assert init(7, "Alpha") == "(init (unum 7) (teamname Alpha))"
    for unum, team in ((12, "A"), (-1, "A"), (1, "two words"), (1, ""), (True, "A")):
        with pytest.raises(ValueError):
            init(unum, team)  # type: ignore[arg-type]
    assert beam(-3.0, 0.5, 90) == "(beam -3 0.5 90)"
    with pytest.raises(ValueError):
        beam(math.nan, 0, 0)


def test_joint_specs_from_model() -> None:
    specs = joint_specs(4)
    assert len(specs) == 24 and specs["rlj7"].effector == "rle7"
    assert specs["rlj4"].low == pytest.approx(math.radians(-130))
    assert specs["raj2"].high == pytest.approx(math.radians(1))
    assert effector_of("llj3") == "lle3"
    with pytest.raises(ValueError):
        effector_of("rlj7", 0)


def test_p_law_limits_and_speed() -> None:
    jc = JointController(robot_type=0, gain=2.0)
    v = jc.velocities({"rlj3": 0.5, "hj1": 0.0, "rlj4": -5.0}, {"rlj3": 0.4, "hj1": -1.0, "rlj4": 0.0})
    assert v["rle3"] == pytest.approx(0.2)
    assert v["he1"] == pytest.approx(2.0)
    # target -5 rad is clipped to the -130 deg stop first
    assert v["rle4"] == pytest.approx(2.0 * math.radians(-130))
    v = JointController(gain=50.0).velocities({"rlj5": 1.0, "rlj4": -1.0}, {"rlj5": 0.0, "rlj4": 0.0})
    assert v == {"rle5": 6.1395, "rle4": -6.13955}  # the model's max speeds
    v = jc.velocities({"hj1": 0.1}, {"hj1": 0.0}, gains={"hj1": 10.0})
    assert v["he1"] == pytest.approx(1.0)
    text = jc.action({"hj2": 0.0}, {"hj2": 0.5}).encode()
    assert parse_sexprs(text) == [("he2", "-1")]
    assert len(parse_sexprs(jc.hold_all().encode())) == 22


@pytest.mark.parametrize("bad", [math.nan, math.inf, None])
def test_nan_guard_holds_and_logs(bad: object, caplog: pytest.LogCaptureFixture) -> None:
    jc = JointController()
    with caplog.at_level(logging.WARNING):
        v = jc.velocities({"rlj1": bad, "rlj2": 0.1}, {"rlj1": 0.0, "rlj2": 0.0})  # type: ignore[dict-item]
        w = jc.velocities({"rlj1": 0.1}, {"rlj1": math.nan})
    assert v["rle1"] == 0.0 and w["rle1"] == 0.0 and v["rle2"] == pytest.approx(0.5)
    assert jc.held == 2 and "holding rlj1" in caplog.text
    assert "nan" not in jc.action({"rlj1": bad}, {"rlj1": 0.0}).encode()  # type: ignore[dict-item]


def test_controller_rejects_bad_gain_and_joint() -> None:
    with pytest.raises(ValueError):
        JointController(gain=math.nan)
    with pytest.raises(ValueError):
        JointController(gain=-1)
    with pytest.raises(ValueError):
        JointController().velocities({"nope": 0.0}, {})
