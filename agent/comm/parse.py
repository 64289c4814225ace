"""Parsing of rcssserver3d's perception messages (S-expressions) into :class:`Perception` values.

``parse_perception(payload)`` turns one server message (bytes) into a :class:`Perception`. A fast
path validates the whole message against the exact grammar the server prints with one regular
expression and then cuts the values out with str methods; anything else (other spacing, order,
unknown tags, extra fields) goes through a general S-expression parser that keeps unknown tags.
Both paths give equal results; malformed input raises :class:`ParseError` and nothing else. The
canonical path leaves the numbers of the vision lines as validated text, converted on first read.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from functools import partial
from types import MappingProxyType
from typing import Any

from agent.comm.perception import (
    Accel,
    FootPressure,
    GameState,
    Gyro,
    Hear,
    Perception,
    Polar,
    SeenPlayer,
    SExpr,
    Vision,
    fast_constructor,
)
from agent.errors import ParseError

__all__ = ["MAX_DEPTH", "parse_perception", "parse_sexprs"]

#: Deepest S-expression nesting accepted by the general parser.
MAX_DEPTH = 64
_DEG = math.pi / 180.0

# --------------------------------------------------------------------------------------------
# Fast path: exact grammar of the server's output.
# Patterns work on the payload decoded as latin-1 (one C-level decode; groups come out as str).

def _rx(pattern: str) -> re.Pattern[str]:
    """Compile with ASCII classes: \\s is the ASCII whitespace set (faster, same in every path)."""
    return re.compile(pattern, re.ASCII)


#: One character of a name: ``[^\s()]`` (ASCII \s) spelled as ranges, which re compiles to a bitmap.
_C = r"[\x00-\x08\x0e-\x1f!-'*-\U0010ffff]"
_T = r"[-+.0-9A-Za-z]++"  # number token; float() decides (no "_", unlike float's own syntax)
_TC = r"(" + _T + r")"
_NM = _C + "++"
_NMC = r"(" + _NM + r")"
_POL = r"\(pol " + _T + r" " + _T + r" " + _T + r"\)"
_HJ = r"\(HJ \(n " + _NM + r"\) \(ax " + _T + r"\)\)"
_GYR = r"\(GYR \(n " + _NMC + r"\) \(rt " + _TC + r" " + _TC + r" " + _TC + r"\)\)"
_ACC = r"\(ACC \(n " + _NMC + r"\) \(a " + _TC + r" " + _TC + r" " + _TC + r"\)\)"
_OBJ = r"\(" + _NM + r" " + _POL + r"\)"
# (a part named "P" would look like the start of a player group to the splitting below)
_PG = r"\(P \(team " + _NM + r"\) \(id [0-9]+\)(?: (?!\(P )" + _OBJ + r")++\)"
#: A number float() always accepts; the numbers of canonical lines have this form, so converting
#: them can wait until the lines are read (nan, exponents, ".5" etc. take the general path).
_NUM = r"[-+]?+[0-9]++\.?+[0-9]*+"
_POLN = r"\(pol " + _NUM + r" " + _NUM + r" " + _NUM + r"\)"
_LINE = r"\(L " + _POLN + r" " + _POLN + r"\)"


def _js(p: str) -> str:
    """An HJ run ``<p>``, then up to 4 times an FRP element (``<p>f<i>``: name, c xyz, f xyz) and
    the HJ run after it (``<p>h<i>``); type 4 has 4 feet and toes."""
    out = r"(?P<" + p + r">(?:" + _HJ + r")*+)"
    for i in range(4):
        out += (r"(?:\(FRP \(n (?P<" + p + f"f{i}" + r">" + _NM + r")\) \(c " + _TC + r" " + _TC + r" "
                + _TC + r"\) \(f " + _TC + r" " + _TC + r" " + _TC + r"\)\)(?P<" + p + f"h{i}" + r">(?:"
                + _HJ + r")*+))?")
    return out


_I = r"([0-9]+)"
#: The message exactly as the server writes it: perceptor order of nao_model.json, GS items in
#: the server's order, in See player groups, the static group (flags, goals, ball), more player
#: groups, then the lines; single spaces everywhere. Values are cut out of it with str methods.
#: rcssserver3d and mjsim write their messages this way (all 954 recorded ones); anything else
#: takes the general parser.
_CANONICAL = _rx(
    r"\(time \(now (?P<now>" + _T + r")\)\)"
    r"\(GS (?:\(unum " + _I + r"\) \(team " + _NMC + r"\) )?"
    r"\(sl " + _I + r"\) \(sr " + _I + r"\) \(t " + _TC + r"\) \(pm " + _NMC + r"\)\)"
    r"((?:\(hear " + _C + r"* " + _T + r" " + _T + r" " + _NM + r"\))*+)"
    + _GYR + _ACC + _js("js1")
    + r"(?:(?P<see>\(See )"
    r"(?P<pa>" + _PG + r"(?: " + _PG + r")*+)?"
    r"(?:(?(pa) )(?P<st>" + _OBJ + r"(?: " + _OBJ + r")*+))?"
    r"(?:(?(st) |(?(pa) ))(?P<pb>" + _PG + r"(?: " + _PG + r")*+))?"
    r"(?:(?(pb) |(?(st) |(?(pa) )))(?P<ln>" + _LINE + r"(?: " + _LINE + r")*+))?"
    r"\))?"
    + _js("js2")
)
_G = {k: v - 1 for k, v in _CANONICAL.groupindex.items()}  # group name → index in m.groups()
#: Where each HJ/FRP span starts (its HJ run; the FRP blocks follow, 8 groups each).
_RUNS = (_G["js1"], _G["js2"])
_SEE_AT = _G["see"]  # "(See " (None: no vision), then the groups pa, st, pb, ln
assert _G["js1"] == 16 and _G["js2"] - _G["js1"] == 38 and _G["js1f0"] == 17 and _G["js1h0"] == 24  # noqa: S101
assert [_G[k] for k in ("pa", "st", "pb", "ln")] == [_SEE_AT + i for i in (1, 2, 3, 4)]  # noqa: S101
_hear_make = fast_constructor(Hear)
_INT = _rx(r"[-+]?[0-9]+")
_NUM_TOKEN = _rx(_T)

# Positional constructors that skip the frozen dataclass __init__ (fast_constructor): on the 954
# recorded messages they save 42-64 % of the construction work they replace (Polar: 475 vs
# 812 ns) and 12-16 % of the whole parse; kept.
_polar = fast_constructor(Polar)
_player = fast_constructor(SeenPlayer)
_foot = fast_constructor(FootPressure)
_gs = fast_constructor(GameState)

_gyro = fast_constructor(Gyro)
_accel = fast_constructor(Accel)
_vision_make = fast_constructor(Vision)
_perception = fast_constructor(Perception)


def _int(tok: str) -> int:
    if _INT.fullmatch(tok) is None:
        raise ParseError(f"not an integer: {tok[:40]!r}")
    return int(tok)


def _float_s(tok: str) -> float:
    if _NUM_TOKEN.fullmatch(tok) is None:
        raise ParseError(f"not a number: {tok[:40]!r}")
    return float(tok)  # ValueError -> ParseError in parse_perception


def _game_state(items: Iterable[tuple[str, str]], extra: tuple[SExpr, ...] = ()) -> GameState:
    unum = side = pm = t = sl = sr = None
    for k, v in items:
        if k == "t":
            t = _float_s(v)
        elif k == "pm":
            pm = v
        elif k == "sl":
            sl = _int(v)
        elif k == "sr":
            sr = _int(v)
        elif k == "unum":
            unum = _int(v)
        elif k == "team":
            side = v
    if t is None or pm is None:
        raise ParseError("GS without (t …) or (pm …)")
    return GameState(t, pm, sl, sr, unum, side, extra)


def _hear(atoms: list[str] | tuple[str, ...]) -> Hear:
    if len(atoms) == 3:  # teamless speaker: empty team label
        atoms = ("", *atoms)
    if len(atoms) != 4:
        raise ParseError(f"hear needs 3 or 4 fields, got {len(atoms)}")
    team, t, d, text = atoms
    return Hear(team, _float_s(t), None if d == "self" else _float_s(d), text)


def _hears(text: str) -> tuple[Hear, ...]:
    """The hear run of a canonical message: "(hear team time direction text)…", single spaces."""
    f = float
    out = []
    for h in text[6:-1].split(")(hear "):
        team, t, d, msg = h.split(" ")
        out.append(_hear_make(team, f(t), None if d == "self" else f(d), msg))
    return tuple(out)


def _canonical(m: re.Match[str]) -> Perception:
    """Values of a message that matched ``_CANONICAL`` as a whole (plain str ops, no rescans)."""
    f = float
    g = m.groups()
    (t, unum, side, sl, sr, gt, pm, hear_s, gn, gx, gy, gz, an, ax, ay, az) = g[:16]
    feet: dict[str, FootPressure] = {}
    js = ""
    for run in _RUNS:  # the two HJ/FRP spans: an HJ run, then up to 4 times FRP + HJ run
        js += g[run]
        for b in range(run + 1, run + 33, 8):  # an absent FRP group means no later one either
            n = g[b]
            if n is None:
                break
            feet[n] = _foot(n, f(g[b + 1]), f(g[b + 2]), f(g[b + 3]), f(g[b + 4]), f(g[b + 5]), f(g[b + 6]))
            js += g[b + 7]
    if js:
        toks = js[7:-2].replace(") (ax ", " ").replace("))(HJ (n ", " ").split(" ")
        deg = dict(zip(toks[0::2], map(f, toks[1::2]), strict=True))
        rad = {k: v * _DEG for k, v in deg.items()}
    else:
        deg, rad = {}, {}
    return _perception(
        f(t),
        _gs(f(gt), pm, int(sl), int(sr), None if unum is None else int(unum), side, ()),
        _gyro(gn, f(gx), f(gy), f(gz)),
        _accel(an, f(ax), f(ay), f(az)),
        MappingProxyType(rad),
        MappingProxyType(deg),
        MappingProxyType(feet),
        None if g[_SEE_AT] is None else _vision_canonical(*g[_SEE_AT + 1 : _SEE_AT + 5]),
        _hears(hear_s) if hear_s else (),
        (),
    )


def _line_values(ln: str) -> tuple[float, ...]:
    """d1 h1 v1 d2 h2 v2 of each line of a canonical See line run (``_NUM`` numbers)."""
    return tuple(map(float, ln[8:-2].replace(") (pol ", " ").replace(")) (L (pol ", " ").split(" ")))


def _vision_canonical(pa: str | None, st: str | None, pb: str | None, ln: str | None) -> Vision:
    f = float
    # converted on first read (always valid): saves 17-31 % of the parse while nobody reads the
    # lines (today; ~100 % of the conversion it defers), nothing once they are read; kept for now
    lines = partial(_line_values, ln) if ln else ()
    ball = None
    names: tuple[str, ...] = ()
    vals: tuple[float, ...] = ()
    if st:
        t = st[1:-2].replace(" (pol ", " ").replace(")) (", " ").split(" ")
        names = tuple(t[0::4])
        del t[0::4]
        vals = tuple(map(f, t))
        if "B" in names:
            if names[-1] == "B" and "B" not in names[:-1]:  # the usual order: goals, flags, ball
                ball = _polar(*vals[-3:])
                names = names[:-1]
                vals = vals[:-3]
            else:
                i = len(names) - 1 - names[::-1].index("B")
                ball = _polar(*vals[3 * i : 3 * i + 3])
                keep = [k for k, n in enumerate(names) if n != "B"]
                names = tuple(names[k] for k in keep)
                vals = tuple(v for k in keep for v in vals[3 * k : 3 * k + 3])
    players: list[SeenPlayer] = []
    for text in (pa, pb):
        if text:
            for piece in text.split("(P (team ")[1:]:  # "T) (id N) (part (pol d h v)) …)" + " "
                team, _, rest = piece.partition(") (id ")
                unum, _, body = rest.partition(") (")
                q = body.rstrip(") ").replace(" (pol ", " ").replace(")) (", " ").split(" ")
                pnames = tuple(q[0::4])
                del q[0::4]
                players.append(_player(team, int(unum), pnames, tuple(map(f, q))))
    return _vision_make(ball, names, vals, lines, tuple(players), ())


# --------------------------------------------------------------------------------------------
# General path: any S-expressions

_TOKEN = _rx(r"\(|\)|" + _C + r"+")


def parse_sexprs(payload: bytes | str, max_depth: int = MAX_DEPTH) -> list[SExpr]:
    """Parse back-to-back S-expressions; atoms become str (bytes are read as latin-1)."""
    if not isinstance(payload, str):
        payload = bytes(payload).decode("latin-1")
    stack: list[list[Any]] = [[]]
    for m in _TOKEN.finditer(payload):
        tok = m.group()
        if tok == "(":
            if len(stack) > max_depth:
                raise ParseError(f"nesting deeper than {max_depth}", m.start())
            stack.append([])
        elif tok == ")":
            if len(stack) == 1:
                raise ParseError("unbalanced ')'", m.start())
            done = tuple(stack.pop())
            stack[-1].append(done)
        else:
            if len(stack) == 1:
                raise ParseError("atom outside parentheses", m.start())
            stack[-1].append(tok)
    if len(stack) != 1:
        raise ParseError("message ends inside an expression", len(payload))
    return stack[0]


def _sub(expr: tuple[SExpr, ...]) -> dict[str, tuple[SExpr, ...]]:
    """Sub-lists of ``expr`` keyed by their first atom (last one wins)."""
    out: dict[str, tuple[SExpr, ...]] = {}
    for item in expr[1:]:
        if isinstance(item, tuple) and item and isinstance(item[0], str):
            out[item[0]] = item[1:]
    return out


def _atom(x: SExpr, what: str) -> str:
    if not isinstance(x, str):
        raise ParseError(f"{what}: expected an atom")
    return x


def _nums(sub: dict[str, tuple[SExpr, ...]], key: str, n: int, tag: str) -> list[float]:
    vals = sub.get(key)
    if vals is None or len(vals) != n:
        raise ParseError(f"{tag}: ({key} …) needs {n} numbers")
    return [_float_s(_atom(v, tag)) for v in vals]


def _name(sub: dict[str, tuple[SExpr, ...]], tag: str) -> str:
    vals = sub.get("n")
    if vals is None or len(vals) != 1:
        raise ParseError(f"{tag}: missing (n <name>)")
    return _atom(vals[0], tag)


def _polar_of(vals: tuple[SExpr, ...], what: str) -> Polar:
    if len(vals) != 3:
        raise ParseError(f"{what}: (pol …) needs 3 numbers")
    return _polar(*(_float_s(_atom(v, what)) for v in vals))


def _is_pol(x: SExpr) -> bool:
    return isinstance(x, tuple) and len(x) >= 1 and x[0] == "pol"


def _vision(expr: tuple[SExpr, ...]) -> Vision:
    ball = None
    names: list[str] = []
    vals: list[float] = []
    lines: list[float] = []
    players: list[SeenPlayer] = []
    unknown: list[SExpr] = []
    for item in expr[1:]:
        if not (isinstance(item, tuple) and item and isinstance(item[0], str)):
            unknown.append(item)
            continue
        tag = item[0]
        if tag == "L" and len(item) == 3 and _is_pol(item[1]) and _is_pol(item[2]):
            a, b = _polar_of(item[1][1:], "L"), _polar_of(item[2][1:], "L")
            lines += (a.distance, a.horizontal, a.vertical, b.distance, b.horizontal, b.vertical)
        elif tag == "P":
            team = unum = None
            pn: list[str] = []
            pv: list[float] = []
            for sub in item[1:]:
                if not (isinstance(sub, tuple) and len(sub) >= 1 and isinstance(sub[0], str)):
                    continue
                if sub[0] == "team" and len(sub) == 2:
                    team = _atom(sub[1], "P team")
                elif sub[0] == "team" and len(sub) == 1:
                    team = ""
                elif sub[0] == "id" and len(sub) == 2:
                    unum = _int(_atom(sub[1], "P id"))
                elif len(sub) == 2 and _is_pol(sub[1]):
                    p = _polar_of(sub[1][1:], "P part")
                    pn.append(sub[0])
                    pv += (p.distance, p.horizontal, p.vertical)
            players.append(SeenPlayer(team, unum, tuple(pn), tuple(pv)))
        elif len(item) == 2 and _is_pol(item[1]):
            pol = _polar_of(item[1][1:], tag)
            if tag == "B":
                ball = pol
            else:
                names.append(tag)
                vals += (pol.distance, pol.horizontal, pol.vertical)
        else:
            unknown.append(item)
    return Vision(ball, tuple(names), tuple(vals), tuple(lines), tuple(players), tuple(unknown))


def _general(payload: str) -> Perception:
    time = gs = gyro = accel = vision = None
    deg: dict[str, float] = {}
    feet: dict[str, FootPressure] = {}
    hear: list[Hear] = []
    unknown: list[SExpr] = []
    exprs = parse_sexprs(payload)
    if not exprs:
        raise ParseError("empty message")
    for expr in exprs:
        assert isinstance(expr, tuple)
        tag = expr[0] if expr and isinstance(expr[0], str) else None
        if tag == "HJ":
            sub = _sub(expr)
            deg[_name(sub, tag)] = _nums(sub, "ax", 1, tag)[0]
        elif tag == "See":
            vision = _vision(expr)
        elif tag == "time":
            time = _nums(_sub(expr), "now", 1, tag)[0]
        elif tag == "GS":
            items: list[tuple[str, str]] = []
            extra: list[SExpr] = []
            for item in expr[1:]:
                if (
                    isinstance(item, tuple)
                    and len(item) == 2
                    and isinstance(item[0], str)
                    and isinstance(item[1], str)
                    and item[0] in ("unum", "team", "sl", "sr", "t", "pm")
                ):
                    items.append((item[0], item[1]))
                else:
                    extra.append(item)
            gs = _game_state(items, tuple(extra))
        elif tag == "GYR":
            sub = _sub(expr)
            gyro = Gyro(_name(sub, tag), *_nums(sub, "rt", 3, tag))
        elif tag == "ACC":
            sub = _sub(expr)
            accel = Accel(_name(sub, tag), *_nums(sub, "a", 3, tag))
        elif tag == "FRP":
            sub = _sub(expr)
            n = _name(sub, tag)
            feet[n] = FootPressure(n, *_nums(sub, "c", 3, tag), *_nums(sub, "f", 3, tag))
        elif tag == "hear":
            hear.append(_hear([_atom(a, "hear") for a in expr[1:]]))
        else:
            unknown.append(expr)
    rad = {k: v * _DEG for k, v in deg.items()}
    return Perception(
        time,
        gs,
        gyro,
        accel,
        MappingProxyType(rad),
        MappingProxyType(deg),
        MappingProxyType(feet),
        vision,
        tuple(hear),
        tuple(unknown),
    )


def parse_perception(payload: bytes) -> Perception:
    """Parse one server message (without its length prefix) into a :class:`Perception`.

    Raises :class:`ParseError` (a :class:`ProtocolError`) for anything malformed.
    """
    if not isinstance(payload, bytes | bytearray | memoryview):
        raise TypeError(f"payload must be bytes, not {type(payload).__name__}")
    text = bytes(payload).decode("latin-1")
    try:
        m = _CANONICAL.fullmatch(text)
        if m is not None:  # saves 78-91 % of the general parser's time (scripts/bench_protocol.py)
            return _canonical(m)
        return _general(text)
    except ParseError:
        raise
    except (ValueError, TypeError, UnicodeError) as e:  # float()/int() on a malformed token
        raise ParseError(f"malformed value: {e}") from None
