"""Benchmark: what each kept fast path saves of the work it replaces (issue #11 keeps one only
where that is at least 20 %), measured in the same run against the plain path it stands in for.

* parser (agent.comm.parse), on every recorded message of tests/fixtures: the canonical path
  against the general parser; fast constructors against the dataclasses' ``__init__``; deferred
  vision-line numbers against converting them at once (lines not read);
* server (mjsim): the flat command frame (22 hinges + syn) against S-expression parsing and
  per-command dispatch; its str split against its regex split; the one-frame read against
  ``unframe``.

Each figure is the best of several interleaved rounds (least disturbed by other processes).

    python scripts/bench_fastpaths.py [--rounds 9]
"""

from __future__ import annotations

import argparse
import socket
import struct
import sys
import timeit
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import agent.comm.parse as P  # noqa: E402
import agent.comm.perception as PC  # noqa: E402
from mjsim import server as S  # noqa: E402
from mjsim.sexp import MAX_FRAME, parse, unframe  # noqa: E402

CTORS = {"_polar": PC.Polar, "_player": PC.SeenPlayer, "_foot": PC.FootPressure, "_gs": PC.GameState,
         "_gyro": PC.Gyro, "_accel": PC.Accel, "_vision_make": PC.Vision, "_perception": PC.Perception,
         "_hear_make": PC.Hear}


def recorded() -> list[bytes]:
    out = []
    for f in sorted((ROOT / "tests/fixtures/rcssserver3d-0.7.3").glob("**/*_recv.txt")):
        for line in f.read_text(encoding="latin-1").splitlines():
            if line:
                out.append(line.partition("\t")[2].encode("latin-1"))
    return out


def best(variants: dict[str, Callable[[], object]], rounds: int, number: int) -> dict[str, float]:
    """µs per call of each variant, best of ``rounds`` interleaved rounds."""
    out = {k: float("inf") for k in variants}
    for _ in range(rounds):
        for k, fn in variants.items():
            out[k] = min(out[k], timeit.timeit(fn, number=number) / number * 1e6)
    return out


def line(what: str, fast: float, slow: float, unit: str = "µs", verdict: bool = True) -> None:
    """One figure; ``verdict``: this is the work the fast path replaces (keep at >= 20 %)."""
    saved = 1 - fast / slow
    tail = f" ({'keep' if saved >= 0.2 else 'below 20 %'})" if verdict else ""
    print(f"  {what:58s} {fast:8.2f} vs {slow:8.2f} {unit}: saves {100 * saved:3.0f} %{tail}")


def parser(rounds: int) -> None:
    msgs = recorded()
    texts = [m.decode("latin-1") for m in msgs]
    fast_ctors = {k: getattr(P, k) for k in CTORS}
    partial = P.partial

    def canonical() -> None:
        for m in msgs:
            P.parse_perception(m)

    def general() -> None:
        for t in texts:
            P._general(t)

    def plain_ctors() -> None:
        for k, v in CTORS.items():
            setattr(P, k, v)
        try:
            canonical()
        finally:
            for k, v in fast_ctors.items():
                setattr(P, k, v)

    def eager_lines() -> None:
        P.partial = lambda f, *a: f(*a)  # type: ignore[assignment]
        try:
            canonical()
        finally:
            P.partial = partial

    n = len(msgs)
    b = best({"canonical": canonical, "general": general, "plain": plain_ctors, "eager": eager_lines}, rounds, 3)
    print(f"parser, {n} recorded messages (µs per message):")
    line("canonical path vs general parser", b["canonical"] / n, b["general"] / n)
    line("fast constructors vs dataclass __init__ (whole parse)", b["canonical"] / n, b["plain"] / n,
         verdict=False)

    def ctor(make: Callable[..., object]) -> Callable[[], None]:
        return lambda: [make(1.0, 2.0, 3.0) for _ in range(100)] and None

    c = best({"fast": ctor(P._polar), "plain": ctor(PC.Polar)}, rounds, 200)
    line("  the construction they replace (Polar, ns)", c["fast"] * 10, c["plain"] * 10, "ns")
    line("deferred vs eager vision-line numbers (lines not read)", b["canonical"] / n, b["eager"] / n)


def server(rounds: int) -> None:
    srv = S.Server(sync=True, agent_port=0, monitor_port=0, seed=0)
    a_sock, b_sock = socket.socketpair()
    try:
        a = S._Agent(a_sock, 1, 0)
        a.key = srv.world.add_robot(0, (-2.0, 0.0, 0.4), 0.0)
        eff = [j.effector for j in srv.world.joints(a.key)]
        a.effectors = frozenset(eff)
        a.effector_index = {e: i for i, e in enumerate(eff)}
        text = "".join(f"({e} {0.123456 * (i - 10):.6g})" for i, e in enumerate(eff)) + "(syn)"
        spaced = text.replace(")(", ") (")  # same commands, not the canonical form: the regex split

        def general() -> None:
            exprs = parse(text)
            with srv.lock:
                for e in exprs:
                    srv._agent_command(a, e)  # type: ignore[arg-type]

        b = best({"flat": lambda: srv._flat_frame(a, text), "regex": lambda: srv._flat_frame(a, spaced),
                  "general": general}, rounds, 300)
        print(f"server, a frame of {len(eff)} hinges + syn (µs per frame):")
        line("flat command frame vs parse + dispatch", b["flat"], b["general"])
        line("its str split vs its regex split", b["flat"], b["regex"])
        chunk = struct.pack(">I", len(text)) + text.encode()

        def one_frame() -> object:
            n = len(chunk)
            if n >= 4 and struct.unpack_from(">I", chunk)[0] == n - 4 <= MAX_FRAME:
                return [chunk[4:]]
            return None

        def by_unframe() -> object:
            buf = bytearray()
            buf += chunk
            return unframe(buf)

        f = best({"one": one_frame, "unframe": by_unframe}, rounds, 5000)
        line("one-frame read vs unframe", f["one"], f["unframe"])
    finally:
        a_sock.close()
        b_sock.close()
        srv.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rounds", type=int, default=9)
    a = ap.parse_args()
    parser(a.rounds)
    server(a.rounds)


if __name__ == "__main__":
    main()
