"""Benchmark: µs per ``parse_perception`` against peers' parsers, measured in the same run.

Messages come from the recordings in tests/fixtures/rcssserver3d-0.7.3:
  * ``recorded``: every recorded perception (transcripts and sync recordings), parsed in turn;
  * ``largest-real``: the largest recorded message (a vision cycle seeing two robots, 17 lines);
  * ``2.6KB``: that message made type-4-like and busier with real fragments (about 2.6 KB): the
    hear examples of PROTOCOL.md §7.7, one of its player groups once more, three lines of another
    recorded message, toe FRP/HJ elements (§7.1);
  * ``no-vision``: a typical non-vision cycle.

Parsers timed on the same messages, same process, interleaved rounds:
  * ``ours``: ``agent.parse_perception`` (vision numbers converted on first use), and ``ours+views``
    (every number converted, every view object built: the fair figure against the peers);
  * ``general``: our general parser (``parse_sexprs`` + field extraction), which the fast path
    replaces for the canonical message layout: "fast path saves" = 1 - ours / general;
  * ``naive``: a straightforward S-expression parser written here (regex tokenizer, nested lists,
    then the same fields extracted into dicts, every number converted); always available, and
    checked to give the same values as ours;
  * ``fcp``: FCPCodebase's ``World_Parser.parse`` (github.com/m-abr/FCPCodebase, used from a checkout
    outside this project given by ``--fcp DIR`` or env ``FCP_DIR``; skipped, with the reason printed,
    when absent). It converts every number it reads. It is fed ``bytearray`` slices as its
    ``Server_Comm`` does, into its own ``World``; its C++ extensions (ball predictor, localization)
    are not used by the parser and are stubbed when not built. Issue #11 asks >= 5x FCP's on the
    recorded messages: both ratios are printed.
Each figure is the best and the median of several rounds; ratios come from the same run.

    python scripts/bench_protocol.py [--rounds 7] [--number 2000] [--fcp DIR] [--quick] [--json]
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import os
import re
import statistics
import sys
import time
import types
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

from benchutil import machine  # noqa: E402

import agent  # noqa: E402
from agent import parse_perception  # noqa: E402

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
    """The single benchmark messages by name."""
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


# --- ours -------------------------------------------------------------------------------------


def _touch(p: Any) -> None:
    """Build every lazily made view of a perception (lines, landmarks, player parts)."""
    v = p.vision
    if v is not None:
        v.lines, v.landmarks  # noqa: B018
        for pl in v.players:
            pl.parts  # noqa: B018


def ours_views(msg: bytes) -> None:
    _touch(parse_perception(msg))


# --- the straightforward reference ------------------------------------------------------------

_TOKEN = re.compile(rb"\(|\)|[^\s()]+")


def naive_tree(msg: bytes) -> list[Any]:
    """Tokenize and build nested lists of str atoms (the textbook S-expression reader)."""
    stack: list[list[Any]] = [[]]
    for tok in _TOKEN.findall(msg):
        if tok == b"(":
            stack.append([])
        elif tok == b")":
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(tok.decode("latin-1"))
    return stack[0]


def _kv(items: list[Any]) -> dict[str, list[Any]]:
    return {it[0]: it[1:] for it in items if isinstance(it, list) and it}


def _f(xs: list[Any]) -> tuple[float, ...]:
    return tuple(float(x) for x in xs)


def naive_parse(msg: bytes) -> dict[str, Any]:
    """The same fields as ``parse_perception`` into plain dicts, every number converted."""
    out: dict[str, Any] = {"joints": {}, "feet": {}, "hear": [], "vision": None}
    for e in naive_tree(msg):
        tag, rest = e[0], e[1:]
        if tag == "time":
            out["time"] = float(_kv(rest)["now"][0])
        elif tag == "GS":
            kv = _kv(rest)
            out["gs"] = {k: (v[0] if k in ("pm", "team") else float(v[0])) for k, v in kv.items()}
        elif tag in ("GYR", "ACC"):
            kv = _kv(rest)
            out[tag] = (kv["n"][0], _f(kv["rt" if tag == "GYR" else "a"]))
        elif tag == "HJ":
            kv = _kv(rest)
            out["joints"][kv["n"][0]] = float(kv["ax"][0])
        elif tag == "FRP":
            kv = _kv(rest)
            out["feet"][kv["n"][0]] = _f(kv["c"]) + _f(kv["f"])
        elif tag == "hear":
            d = None if rest[2] == "self" else float(rest[2])
            out["hear"].append((rest[0], float(rest[1]), d, " ".join(rest[3:])))
        elif tag == "See":
            vis: dict[str, Any] = {"landmarks": {}, "ball": None, "lines": [], "players": []}
            for it in rest:
                name = it[0]
                if name == "L":
                    vis["lines"].append(_f(it[1][1:]) + _f(it[2][1:]))
                elif name == "P":
                    kv = _kv(it[1:])
                    parts = {k: _f(v[0][1:]) for k, v in kv.items() if k not in ("team", "id")}
                    vis["players"].append((kv.get("team", [None])[0],
                                           int(kv["id"][0]) if "id" in kv else None, parts))
                elif name == "B":
                    vis["ball"] = _f(it[1][1:])
                else:
                    vis["landmarks"][name] = _f(it[1][1:])
            out["vision"] = vis
    return out


def check_naive(msg: bytes) -> None:
    """The reference extracts the same values as ours (so both do the same work)."""
    p, n = parse_perception(msg), naive_parse(msg)
    assert p.time == n["time"], "time"
    assert dict(p.joints_deg) == n["joints"], "joints"
    assert {k: (f.cx, f.cy, f.cz, f.fx, f.fy, f.fz) for k, f in p.feet.items()} == n["feet"], "feet"
    assert len(p.hear) == len(n["hear"]), "hear"
    if p.vision is None:
        assert n["vision"] is None, "vision"
        return
    v, nv = p.vision, n["vision"]
    assert len(v.lines) == len(nv["lines"]) and len(v.players) == len(nv["players"]), "vision"
    flat = tuple(x for ln in nv["lines"] for x in ln)
    assert all(math.isclose(a, b, abs_tol=1e-9) for a, b in zip(v.line_values, flat, strict=True))
    assert set(v.landmarks) == set(nv["landmarks"]), "landmarks"


# --- FCPCodebase ------------------------------------------------------------------------------


class Fcp:
    """FCPCodebase's ``World_Parser`` on its own ``World``, imported from a checkout at ``path``."""

    def __init__(self, path: Path) -> None:
        if not (path / "communication" / "World_Parser.py").is_file():
            raise FileNotFoundError(f"{path}: no communication/World_Parser.py (not an FCPCodebase checkout)")
        sys.path.insert(0, str(path))
        for mod, name in (("cpp.ball_predictor", "ball_predictor"), ("cpp.localization", "localization")):
            try:
                getattr(importlib.import_module(mod), name)
            except (ImportError, AttributeError):  # C++ extension not built: the parser never calls it
                stub = types.ModuleType(mod)
                setattr(stub, name, None)
                sys.modules[mod] = stub
        mo = importlib.import_module("math_ops.Math_Ops")
        mo.GLOBAL_DIR = str(path)  # type: ignore[attr-defined]  # robot XML files are found from it
        self._World = importlib.import_module("world.World").World
        self._Parser = importlib.import_module("communication.World_Parser").World_Parser
        self._Logger = importlib.import_module("logs.Logger").Logger
        self.commit = _git_head(path)
        self.parsers: dict[tuple[int, str], Any] = {}

    def parser(self, robot_type: int, team: str) -> Any:
        """One parser (and world) per robot type and team, built once."""
        key = (robot_type, team)
        if key not in self.parsers:
            world = self._World(robot_type, team, 1, False, False, self._Logger(False, "bench"), "localhost")
            self.parsers[key] = self._Parser(world, lambda *_: None)
        return self.parsers[key]

    def feed(self, msgs: list[bytes]) -> list[tuple[Any, bytearray]]:
        """(parser, message as the bytearray its Server_Comm hands over) for each message."""
        out = []
        for m in msgs:
            team = re.search(rb"\(team (\w+)\)", m)
            rtype = 4 if b"lj7" in m else 0
            out.append((self.parser(rtype, team.group(1).decode() if team else "AAA"), bytearray(m)))
        return out

    def check(self, msg: bytes) -> None:
        """FCP reads the same joint angles and vision lines as ours from ``msg``."""
        (pr, buf), = self.feed([msg])
        pr.parse(buf)
        p, w = parse_perception(msg), pr.world
        fix = {"rlj2", "rlj6", "raj2", "laj3", "laj4"}  # FCP flips these (its symmetry fix)
        for name, deg in p.joints_deg.items():
            got = w.robot.joints_position[w.robot.MAP_PERCEPTOR_TO_INDEX[name]]
            assert math.isclose(got, -deg if name in fix else deg, abs_tol=1e-12), name
        if p.vision is not None:
            assert w.line_count == len(p.vision.lines), "lines"


def _git_head(path: Path) -> str:
    head = path / ".git" / "HEAD"
    try:
        ref = head.read_text().strip()
        if ref.startswith("ref: "):
            return (path / ".git" / ref[5:]).read_text().strip()[:10]
        return ref[:10]
    except OSError:
        return "unknown commit"


# --- timing -----------------------------------------------------------------------------------


def _rounds(fn: Callable[[], None], per: int, number: int, rounds: int) -> tuple[float, float]:
    """(best, median) µs per item over ``rounds`` rounds of ``number`` calls of ``fn`` (``per`` items each)."""
    out = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        out.append((time.perf_counter() - t0) / (number * per) * 1e6)
    return min(out), statistics.median(out)


def _loop(parse: Callable[[Any], Any], items: list[Any]) -> Callable[[], None]:
    def run() -> None:
        for m in items:
            parse(m)
    return run


def _loop_fcp(items: list[tuple[Any, bytearray]]) -> Callable[[], None]:
    def run() -> None:
        for pr, buf in items:
            pr.parse(buf)
    return run


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--number", type=int, default=2000, help="parses per round of a single message")
    ap.add_argument("--fcp", default=os.environ.get("FCP_DIR"),
                    help="FCPCodebase checkout (default: env FCP_DIR); omitted: no FCP figures")
    ap.add_argument("--quick", action="store_true", help="3 rounds, 10x fewer parses")
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    a = ap.parse_args(argv)
    rounds, number = (3, max(1, a.number // 10)) if a.quick else (a.rounds, a.number)

    fcp: Fcp | None = None
    fcp_note = "FCPCodebase: not given (--fcp DIR or FCP_DIR): no FCP figures"
    if a.fcp:
        try:
            fcp = Fcp(Path(a.fcp))
            fcp_note = f"FCPCodebase: {a.fcp} at {fcp.commit}"
        except (OSError, ImportError) as e:
            fcp_note = f"FCPCodebase: could not be used ({type(e).__name__}: {e}): no FCP figures"

    general = getattr(sys.modules[parse_perception.__module__], "_general", None)
    sets: dict[str, list[bytes]] = {"recorded": recorded()}
    sets.update({k: [v] for k, v in messages().items()})
    for msgs in sets.values():
        for m in msgs:
            if general is not None:  # the fast path == the general parser
                assert parse_perception(m) == general(m.decode("latin-1"))
            check_naive(m)
            if fcp is not None:
                fcp.check(m)

    results: dict[str, dict[str, Any]] = {}
    for name, msgs in sets.items():
        n = max(1, number // len(msgs))
        cands: dict[str, Callable[[], None]] = {
            "ours": _loop(parse_perception, msgs),
            "ours+views": _loop(ours_views, msgs),
            "naive": _loop(naive_parse, msgs),
        }
        if general is not None:  # what the fast path saves (issue #11 item 4: keep it if >= 20 %)
            cands["general"] = _loop(lambda m: general(m.decode("latin-1")), msgs)
        if fcp is not None:
            cands["fcp"] = _loop_fcp(fcp.feed(msgs))
        per: dict[str, list[float]] = {k: [] for k in cands}
        for _ in range(rounds):  # interleaved: load changes hit every parser alike
            for k, fn in cands.items():
                per[k].append(_rounds(fn, len(msgs), n, 1)[0])
        row: dict[str, Any] = {"bytes": round(statistics.mean(len(m) for m in msgs)), "messages": len(msgs)}
        for k, v in per.items():
            row[k] = {"best_us": min(v), "median_us": statistics.median(v)}
        if "general" in row:
            row["fast path saves"] = 1.0 - row["ours"]["best_us"] / row["general"]["best_us"]
        for peer in ("naive", "fcp"):
            if peer in row:
                row[f"{peer}/ours+views"] = row[peer]["best_us"] / row["ours+views"]["best_us"]
                row[f"{peer}/ours"] = row[peer]["best_us"] / row["ours"]["best_us"]
        results[name] = row

    if a.json:
        print(json.dumps({"machine": machine(), "fcp": fcp_note, "rounds": rounds, "number": number,
                          "results": results}, indent=1))
        return 0
    print(f"machine: {machine()}")
    print(fcp_note)
    print(f"{rounds} rounds; µs per message, best / median; ratio = peer best / ours best")
    cols = ["ours", "ours+views", "naive"] + (["fcp"] if fcp else [])
    print(f"{'message':13s} {'bytes':>5s} " + " ".join(f"{c:>15s}" for c in cols)
          + "   naive/ours+v" + ("   fcp/ours+v   fcp/ours" if fcp else ""))
    for name, row in results.items():
        figs = " ".join(f"{row[c]['best_us']:7.1f}/{row[c]['median_us']:<7.1f}" for c in cols)
        ratios = f"   {row['naive/ours+views']:12.1f}x"
        if fcp:
            ratios += f"   {row['fcp/ours+views']:10.1f}x {row['fcp/ours']:9.1f}x"
        if "fast path saves" in row:
            ratios += f"   fast path saves {row['fast path saves']:4.0%} of the general parser's time"
        print(f"{name:13s} {row['bytes']:5d} {figs}{ratios}")
    if fcp:
        rec = results["recorded"]
        r, rv = rec["fcp/ours"], rec["fcp/ours+views"]
        print(f"issue #11 (>= 5x FCPCodebase's parser on the {rec['messages']} recorded messages): "
              f"parse_perception as the agent calls it {r:.1f}x ({'meets' if r >= 5 else 'misses'}); "
              f"with every number converted and every view built {rv:.1f}x ({'meets' if rv >= 5 else 'misses'})")
    print(f"(agent {agent.__file__})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
