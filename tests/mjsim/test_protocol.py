"""Protocol parity with the rcssserver3d 0.7.3 recordings: tags, order, formats, latency.

Each test runs on the embedded simulator and on a live rcssserver3d (``proto_server``): the
recordings must describe both.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
from rawclient import ZERO, Agent, hj, now, tags

import mjsim
from agent import CycleTimeout, Trainer

from ..servers import EMBEDDED, RCSS, ServerUnderTest

NUM = re.compile(r"(?<![\w.])-?\d+\.\d+(?![\w.])")


def recorded(fixtures: Path, name: str) -> list[str]:
    with (fixtures / "transcripts" / name).open(encoding="utf-8") as f:
        return [line.rstrip("\n").split("\t", 1)[1] for line in f]


def decimals(msg: str) -> set[int]:
    """Number of decimals of every number in a perception (outside See and names)."""
    body = re.sub(r"\(See .*?\)\)\)(?=\(HJ)", "", msg)
    return {len(m.split(".")[1]) for m in NUM.findall(body)}


def normalise(tag_list: list[str]) -> list[str]:
    return [t for t in tag_list if not t.startswith("hear")]


@pytest.fixture(params=[EMBEDDED, pytest.param(RCSS, marks=pytest.mark.rcss)])
def proto_server(request: pytest.FixtureRequest,
                 start_rcss: Callable[..., ServerUnderTest]) -> Iterator[ServerUnderTest]:
    """A fresh sync-mode server: the embedded one (seed 1, short sync timeout), or rcssserver3d."""
    if request.param == EMBEDDED:
        srv = mjsim.start_server(sync=True, seed=1, sync_timeout=1.0)
        try:
            yield ServerUnderTest(EMBEDDED, "127.0.0.1", srv.agent_port, srv.monitor_port, embedded=srv)
        finally:
            srv.stop()
    else:
        yield start_rcss(sync=True)


def test_perception_tags_order_and_format_match_recording(proto_server, rcss_fixtures) -> None:
    rec = recorded(rcss_fixtures, "t1_type0_beam_still_recv.txt")
    a = Agent(proto_server.agent_port, "Fixture")
    for _ in range(150):
        a.cycle(ZERO)
    mine = a.msgs
    # rx 1: first perception with a See and no unum; rx 3: unum/team once
    assert normalise(tags(mine[0])) == normalise(tags(rec[0])), (tags(mine[0]), tags(rec[0]))
    assert "(GS (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))" in mine[0]
    assert "(GS (unum 1) (team left) (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))" in mine[2]
    assert "unum" not in mine[3] and "unum" not in mine[1]
    # standing: both FRP present at the same places as on the real server
    standing_rec = [m for m in rec[20:] if "FRP (n lf)" in m and "FRP (n rf)" in m]
    standing = [m for m in mine[20:] if "FRP (n lf)" in m and "FRP (n rf)" in m]
    assert standing and standing_rec
    no_see = [m for m in standing if "(See" not in m]
    no_see_rec = [m for m in standing_rec if "(See" not in m]
    assert tags(no_see[0]) == tags(no_see_rec[0])
    see = [m for m in standing if "(See" in m]
    see_rec = [m for m in standing_rec if "(See" in m]
    assert tags(see[0]) == tags(see_rec[0])
    # vision every 3rd perception, starting with the first
    assert [i for i, m in enumerate(mine[:30]) if "(See" in m] == list(range(0, 30, 3))
    assert [i for i, m in enumerate(rec[:30]) if "(See" in m] == list(range(0, 30, 3))
    # 2 decimals everywhere, 0.02 s steps
    for m in mine:
        assert decimals(m) == {2}, m[:200]
        assert "nan" not in m and "inf" not in m
    times = [now(m) for m in mine]
    assert all(abs(t1 - t0 - 0.02) < 1e-6 for t0, t1 in zip(times, times[1:], strict=False))
    # standing values close to the recording: FRP ~22.6 N per foot, ACC ~9.81
    last = mine[-1]
    fz = [float(x) for x in re.findall(r"\(FRP \(n [lr]f\) \(c [^)]*\) \(f \S+ \S+ ([-\d.]+)\)", last)]
    assert len(fz) == 2 and abs(sum(fz) - 45.2) < 1.0 and all(abs(f - 22.6) < 4 for f in fz), fz
    acc = re.search(r"\(ACC \(n torso\) \(a (\S+) (\S+) (\S+)\)\)", last)
    assert acc and abs(float(acc.group(3)) - 9.81) < 0.3


def test_see_format(proto_server) -> None:
    a = Agent(proto_server.agent_port, "Fixture")
    for _ in range(10):
        a.cycle(ZERO)
    see = [m for m in a.msgs[3:] if "(See" in m][0]
    body = see[see.index("(See ") :]
    pol = r"\(pol -?\d+\.\d\d -?\d+\.\d\d -?\d+\.\d\d\)"
    assert re.search(rf"\(B {pol}\)", body)
    assert re.search(rf"\(G[12]R {pol}\)", body)
    assert re.search(rf"\(P \(team Fixture\) \(id 1\) \(rlowerarm {pol}\)", body)
    assert re.search(rf"\(L {pol} {pol}\)", body)
    # ball at the centre, robot beamed to (-2, 0) facing it: about 2 m straight ahead
    d, h, v = (float(x) for x in re.search(r"\(B \(pol (\S+) (\S+) (\S+)\)\)", body).groups())
    assert 1.9 < d < 2.2 and abs(h) < 12 and -20 < v < -10


@pytest.mark.parametrize("after", [23])
def test_latency_is_two_perceptions(proto_server, after: int) -> None:
    """(he1 1.0) sent after rx N first shows in rx N+2 as one full 0.02 s step (1.15 deg)."""
    a = Agent(proto_server.agent_port, "Lat")
    while len(a.msgs) < after:
        a.cycle(ZERO)
    a.send("(he1 1.0)(syn)")  # reply to rx `after`
    seq = []
    for _ in range(4):
        msg = a.recv()
        a.msgs.append(msg)
        seq.append(hj(msg)["hj1"])
        a.send("(syn)")
    # rx after+1 unchanged, rx after+2 moved by 1.15 deg, then +1.15 per message
    assert abs(seq[0]) < 0.02
    assert seq[1] == pytest.approx(1.15, abs=0.02)
    assert seq[2] - seq[1] == pytest.approx(1.146, abs=0.02)


def test_legvel_dynamic_parity(proto_server, rcss_fixtures) -> None:
    """Constant leg velocities: the joints move per cycle as in the recorded transcript."""
    rec = recorded(rcss_fixtures, "t1_type0_legvel_recv.txt")
    cmd = "(lle1 0.5)(rle1 -0.5)(lle3 1.0)(rle4 -1.0)"
    a = Agent(proto_server.agent_port, "Fixture")
    a.cycle()  # rx 1 -> init
    a.cycle()  # rx 2 -> beam; from rx 3 on the leg velocities
    for _ in range(40):
        a.cycle(cmd)
    worst = 0.0
    for i in range(2, 12):  # rx 3 .. rx 12
        mine, theirs = hj(a.msgs[i]), hj(rec[i])
        # the first moving perception (robot still in the air) matches closely; after the
        # landing impact (one cycle apart between the engines) within about a degree
        tol = 0.1 if i <= 4 else 1.05
        for j in ("rlj4", "llj3", "rlj1"):
            worst = max(worst, abs(mine[j] - theirs[j]))
            assert mine[j] == pytest.approx(theirs[j], abs=tol), (i + 1, j, mine[j], theirs[j])
        # llj1 runs into its +1 deg stop at once and stays within about a degree of it
        assert -0.1 <= mine["llj1"] <= 2.5
    print(f"\nlegvel parity: largest joint difference {worst:.3f} deg over rx 3..12")
    # nothing moved before rx 5 (latency 2 perceptions)
    assert all(abs(v) < 0.05 for v in hj(a.msgs[3]).values())
    # the stops hold the joints within about a degree of their limits later on
    last = hj(a.msgs[-1])
    assert -91.5 < last["rlj1"] < -1.0
    assert last["llj1"] < 2.5


def test_say_and_hear(proto_server) -> None:
    a = Agent(proto_server.agent_port, "Talk", beam=(-2.0, 0.0, 0.0), start=False)
    b = Agent(proto_server.agent_port, "Listen", beam=(-2.0, 1.0, 0.0), start=False)  # right
    a.start()
    b.start()
    for _ in range(5):
        a.cycle(ZERO)
        b.cycle(ZERO)
    a.cycle(ZERO + "(say hello_1)")
    b.cycle(ZERO)
    for _ in range(3):
        a.cycle(ZERO)
        b.cycle(ZERO)
    mine = [m for m in a.msgs if "(hear " in m]
    theirs = [m for m in b.msgs if "(hear " in m]
    assert len(mine) == 1 and "(hear Talk 0.00 self hello_1)" in mine[0]
    assert len(theirs) == 1
    h = re.search(r"\(hear Talk 0\.00 (-?\d+\.\d\d) hello_1\)", theirs[0])
    assert h, theirs[0]
    # speaker at (-2, 0), listener (right team) at (2, -1): speaker - listener = (-4, 1),
    # in the listener's team frame (x, y negated) (4, -1)
    assert float(h.group(1)) == pytest.approx(np.degrees(np.arctan2(-1.0, 4.0)), abs=3.0)
    # hear comes right after GS
    assert tags(mine[0])[:3] == ["time", "GS", "hear"]
    # a message with a space-free but too long or bad token is discarded
    a.cycle(ZERO + "(say " + "x" * 21 + ")")
    b.cycle(ZERO)
    for _ in range(3):
        a.cycle(ZERO)
        b.cycle(ZERO)
    assert sum("(hear " in m for m in b.msgs) == 1


@pytest.mark.parametrize("rtype", range(5))
def test_every_robot_type_stands_with_the_server_perceptor_order(proto_server, rtype) -> None:
    import config

    monitor = None if proto_server.embedded else Trainer("127.0.0.1", proto_server.monitor_port).connect()
    state = None
    a = Agent(proto_server.agent_port, f"Type{rtype}", rtype=rtype)
    effs = [j["effector"] for j in config.nao_model()["types"][str(rtype)]["joints"]]
    zero = "".join(f"({e} 0)" for e in effs)
    for _ in range(80):
        a.cycle(zero)
        while monitor is not None:  # rcssserver3d: ground truth from the monitor stream
            try:
                state = monitor.receive(timeout=0.005)
            except CycleTimeout:
                break
    last = a.msgs[-1]
    key = "perceptor_order_type4" if rtype == 4 else "perceptor_order_type0"
    expected = []
    for item in config.nao_model()[key]:
        kind, _, rest = item.partition(" ")
        name = rest.split()[0] if rest else ""
        if kind in ("HJ", "FRP", "GYR", "ACC"):
            expected.append(f"{kind} {name}")
        elif kind in ("time", "GS"):
            expected.append(kind)
    assert tags(last) == expected  # standing: every FRP present, no See in this cycle
    if proto_server.embedded is not None:
        snap = proto_server.embedded.snapshot().robots[0]
        up_z, z = np.array(snap.torso_rot)[2, 2], snap.torso_pos[2]
    else:
        assert monitor is not None
        monitor.close()
        pose = state.agent("left", 1) if state is not None else None
        assert pose is not None, "no ground truth from the monitor"
        up_z, z = pose.up_z, pose.position[2]
    assert up_z > 0.99
    height = config.nao_model()["types"][str(rtype)]["torso_centre_height_when_standing_straight"]
    assert abs(z - height) < 0.01
