"""Hypothesis fuzzing: random, mutated, truncated and spliced input raises only ParseError."""

from __future__ import annotations

import os
import struct

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from agent.comm.frames import FrameReader
from agent.comm.parse import _general, parse_perception, parse_sexprs
from agent.comm.perception import Perception
from agent.errors import FrameTooLarge, ParseError

SAMPLES = [
    b"(time (now 0.88))(GS (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))(GYR (n torso) (rt 0.00 -0.00"
    b" 0.00))(ACC (n torso) (a 0.00 0.00 0.00))(HJ (n hj1) (ax -0.00))(HJ (n hj2) (ax -0.00))(See "
    b"(F1L (pol 18.66 54.08 -5.05)) (B (pol 1.89 -0.21 -58.24)) (P (team SyncL) (id 1) (head (pol"
    b" 5.91 -0.00 -0.08)) (rlowerarm (pol 5.79 1.18 -0.78))) (L (pol 1.90 -0.53 -59.88) (pol 11.13"
    b" -0.05 -8.44)))(HJ (n raj1) (ax 0.00))(HJ (n rlj5) (ax 0.00))(FRP (n rf) (c 0.00 -0.01 -0.01)"
    b" (f 0.00 -0.10 106.88))(HJ (n rlj6) (ax 0.00))",
    b"(time (now 0.92))(GS (unum 1) (team left) (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))"
    b"(hear AAA 0.00 self hello_1)(GYR (n torso) (rt -0.00 -0.00 0.00))(ACC (n torso) (a -0.00"
    b" -0.00 29.42))(HJ (n hj1) (ax 0.00))(See )",
]
SAMPLES += [
    # players before and after the static group, ball not last, two balls, a part-less player
    b"(time (now 1.00))(GS (sl 1) (sr 2) (t 3.00) (pm PlayOn))(GYR (n torso) (rt 1 2 3))(ACC (n t"
    b"orso) (a 1 2 3))(See (P (team A) (id 2) (head (pol 1 2 3))) (B (pol 1 1 1)) (G1L (pol 2 2 2))"
    b" (B (pol 3 3 3)) (P (team B) (id 3) (lfoot (pol 4 5 6)) (lfoot (pol 7 8 9))) (P (team C) (i"
    b"d 4)) (L (pol 1 2 3) (pol 4 5 6)))(HJ (n hj1) (ax 1))",
    # no vision, four FRP elements between joints (type 4), hear before GYR
    b"(time (now 2.00))(GS (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))(hear T 1.00 -12.5 hi)(GYR "
    b"(n torso) (rt 0 0 0))(ACC (n torso) (a 0 0 9.81))(HJ (n rlj5) (ax 1))(FRP (n rf) (c 0 0 0) "
    b"(f 1 2 3))(HJ (n rlj6) (ax 1))(FRP (n rf1) (c 0 0 0) (f 4 5 6))(HJ (n rlj7) (ax 2))(FRP (n l"
    b"f) (c 0 0 0) (f 1 2 3))(FRP (n lf1) (c 0 0 0) (f 1 2 3))(FRP (n lf) (c 9 9 9) (f 9 9 9))",
]
SAMPLES.append(SAMPLES[0].replace(b"(head (pol", b"(P (pol"))  # a part named like a group
TOKENS = [b"(P (pol 1 2 3))", b"(", b")", b" ", b"HJ", b"See", b"(pol 1 2 3)", b"nan", b"-0.00", b"1e5", b"_", b"\xff",
          b"(L ", b"(P ", b"(team a)", b"(id 1)", b"(n x)", b"(ax 1)", b"\t", b"B", b"1.5"]


def check(data: bytes) -> None:
    """Only a Perception or a ParseError; a fast-path result equals the general parser's."""
    try:
        p = parse_perception(data)
    except ParseError:
        return
    assert isinstance(p, Perception)
    text = data.decode("latin-1")
    try:
        slow = _general(text)
    except ParseError as e:  # pragma: no cover - would be a fast/general disagreement
        raise AssertionError(f"fast path accepted what the general parser rejects: {e}") from e
    assert p == slow


EXAMPLES = int(os.environ.get("FUZZ_EXAMPLES", "300"))
fuzz = settings(
    max_examples=EXAMPLES, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow]
)


@fuzz
@given(st.binary(max_size=400))
def test_random_bytes(data: bytes) -> None:
    check(data)


@fuzz
@given(st.lists(st.sampled_from(TOKENS), max_size=60))
def test_random_token_soup(toks: list[bytes]) -> None:
    check(b"".join(toks))


@fuzz
@given(st.sampled_from(SAMPLES), st.data())
def test_mutated_real_messages(msg: bytes, data: st.DataObject) -> None:
    b = bytearray(msg)
    for _ in range(data.draw(st.integers(1, 4))):
        op = data.draw(st.sampled_from(["flip", "insert", "delete", "token"]))
        i = data.draw(st.integers(0, max(0, len(b) - 1)))
        if op == "flip" and b:
            b[i] = data.draw(st.integers(0, 255))
        elif op == "insert":
            b[i:i] = data.draw(st.binary(min_size=1, max_size=3))
        elif op == "delete" and b:
            del b[i : i + data.draw(st.integers(1, 5))]
        else:
            b[i:i] = data.draw(st.sampled_from(TOKENS))
    check(bytes(b))


@fuzz
@given(st.sampled_from(SAMPLES), st.integers(0, 2000))
def test_truncated(msg: bytes, n: int) -> None:
    check(msg[: n % (len(msg) + 1)])


@fuzz
@given(st.sampled_from(SAMPLES), st.sampled_from(SAMPLES), st.integers(0, 2000), st.integers(0, 2000))
def test_spliced(a: bytes, b: bytes, i: int, j: int) -> None:
    check(a[: i % (len(a) + 1)] + b[j % (len(b) + 1) :])


@fuzz
@given(st.binary(max_size=300))
def test_sexpr_parser_only_parse_errors(data: bytes) -> None:
    try:
        parse_sexprs(data)
    except ParseError:
        pass


@fuzz
@given(st.lists(st.binary(max_size=50), max_size=8), st.data())
def test_frame_reader_any_chunking(payloads: list[bytes], data: st.DataObject) -> None:
    stream = b"".join(struct.pack(">I", len(p)) + p for p in payloads)
    reader = FrameReader(max_frame=64)
    out: list[bytes] = []
    i = 0
    while i < len(stream):
        n = data.draw(st.integers(1, 20))
        out += reader.feed(stream[i : i + n])
        i += n
    assert out == payloads and not reader.in_frame


@fuzz
@given(st.integers(65, 2**32 - 1), st.binary(max_size=10))
def test_frame_reader_cap(n: int, rest: bytes) -> None:
    reader = FrameReader(max_frame=64)
    try:
        reader.feed(struct.pack(">I", n) + rest)
    except FrameTooLarge as e:
        assert e.length == n and reader.buffered == 0
    else:  # pragma: no cover
        raise AssertionError("over-cap frame accepted")
