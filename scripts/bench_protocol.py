"""Benchmark: µs per ``agent.comm.parse.parse_perception`` of real vision-cycle messages.

Messages come from the recordings in tests/fixtures/rcssserver3d-0.7.3:
  * ``largest-real``: the largest recorded message (a vision cycle seeing two robots, 17 lines);
  * ``2.6KB``: that message made type-4-like and busier with real fragments (about 2.6 KB): the
    hear examples of PROTOCOL.md §7.7, one of its player groups once more, three lines of another
    recorded message, toe FRP/HJ elements (§7.1);
  * ``no-vision``: a typical non-vision cycle.
Each figure is the best of several timing rounds (least disturbed by other processes). The parse
validates everything and converts every number but those of the vision lines (converted on first
read of ``line_values``); lines, landmarks and player parts are kept flat and their value objects
are built on first use: "+views" also converts and builds all of them.

    python scripts/bench_protocol.py [--rounds 7] [--number 5000]
"""

from __future__ import annotations

import argparse
import re
import sys
import timeit
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from agent.comm.parse import _general, parse_perception  # noqa: E402

FIXTURES = ROOT / "tests" / "fixtures" / "rcssserver3d-0.7.3"


def recorded() -> list[bytes]:
    """Every perception of the transcripts and sync recordings."""
    out = []
    for f in sorted(FIXTURES.glob("**/*_recv.txt")):
        for line in f.read_text(encoding="latin-1").splitlines():
            if line:
                out.append(line.partition("\t")[2].encode("latin-1"))
    return out


def messages() -> dict[str, bytes]:
    """The benchmark messages by name."""
    msgs = recorded()
    big = max(msgs, key=len)
    no_vision = next(m for m in msgs if b"(See" not in m and b"(FRP" in m)
    groups = re.findall(rb"\(P \(team \w+\) \(id \d+\)(?: \(\w+ \(pol [^)]*\)\))+\)", big)
    hear = b"(hear AAA 0.00 self hello_1)(hear AAA 0.00 0.46 hello_1)"
    composed = big.replace(b"(GYR", hear + b"(GYR", 1)
    composed = composed.replace(b") (L ", b") " + groups[0] + b" (L ", 1)
    composed = composed.replace(
        b"(HJ (n rlj6) (ax -0.00))",
        b"(HJ (n rlj6) (ax -0.00))(FRP (n rf1) (c 0.00 0.00 -0.01) (f 0.00 -0.00 6.09))"
        b"(HJ (n rlj7) (ax 0.00))",
    )
    composed += b"(FRP (n lf1) (c 0.00 0.00 -0.01) (f 0.00 -0.00 6.09))(HJ (n llj7) (ax 0.00))"
    other = next(m for m in msgs if m != big and m.count(b"(L ") >= 3)
    extra = b" ".join(re.findall(rb"\(L \(pol [^)]*\) \(pol [^)]*\)\)", other)[:3])
    composed = composed.replace(b")))(HJ (n raj1)", b")) " + extra + b")(HJ (n raj1)", 1)
    return {"largest-real": big, "2.6KB": composed, "no-vision": no_vision}


def _touch(p: object) -> None:
    """Build every lazily made view of a perception (lines, landmarks, player parts)."""
    v = p.vision  # type: ignore[attr-defined]
    if v is not None:
        v.lines, v.landmarks  # noqa: B018
        for pl in v.players:
            pl.parts  # noqa: B018


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--number", type=int, default=5000)
    args = ap.parse_args()
    for name, msg in messages().items():
        p = parse_perception(msg)
        assert p == _general(msg.decode("latin-1")), name  # fast path == general parser
        best = min(
            timeit.repeat(lambda m=msg: parse_perception(m), number=args.number, repeat=args.rounds)
        )
        nv = len(p.vision.lines) if p.vision else 0
        views = min(
            timeit.repeat(lambda m=msg: _touch(parse_perception(m)), number=args.number,
                          repeat=args.rounds)
        )
        print(
            f"{name:13s} {len(msg):5d} B  {best / args.number * 1e6:6.1f} us/parse"
            f"  ({len(p.joints)} joints, {len(p.feet)} FRP, {nv} lines, "
            f"{len(p.vision.players) if p.vision else 0} players, {len(p.hear)} hear);"
            f"  +views {views / args.number * 1e6:5.1f} us"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
