"""Perception messages in rcssserver3d 0.7.3's format (tags, order, 2 decimals, units).

Angles are degrees and rates deg/s on the wire; everything inside is SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from mjsim import robot as rb
from mjsim.field import FIELD_LINES, LANDMARKS
from mjsim.world import World

#: Vision settings of naoneckhead.rsg / RestrictedVisionPerceptor.
VIEW_HALF_ANGLE = 60.0
MIN_DISTANCE = 0.1
SIGMA_DIST_PERCENT = 0.0965
SIGMA_H = 0.1480
SIGMA_V = 0.1225
CALIBRATION_ERROR = 0.005
VISION_INTERVAL = 3
SEEN_PARTS = ("head", "rlowerarm", "llowerarm", "rfoot", "lfoot")

_LM_POS = np.array([p for _, p in LANDMARKS])
_LINE_A = np.array([a for a, _ in FIELD_LINES])
_LINE_B = np.array([b for _, b in FIELD_LINES])
_TAN = math.tan(math.radians(VIEW_HALF_ANGLE))
# frustum planes in the head frame (x right, y forward, z up): n . p >= 0 inside
_PLANES = np.array([[-1.0, _TAN, 0.0], [1.0, _TAN, 0.0], [0.0, _TAN, -1.0], [0.0, _TAN, 1.0]])


@dataclass(frozen=True)
class Observer:
    """What the encoder needs to know about the robot that perceives."""

    key: int
    rtype: int
    team: str | None  # team name, None before a successful init
    side: str | None  # "left" | "right"
    unum: int


@dataclass(frozen=True)
class GameInfo:
    """Game state as the GS perceptor reports it."""

    score_left: int
    score_right: int
    game_time: float
    play_mode: str


def f2(x: float) -> str:
    """Fixed-point with 2 decimals, NaN-safe (never emits nan/inf)."""
    if not math.isfinite(x):
        x = 0.0
    return f"{x:.2f}"


# the reductions behind np.sum, np.any, np.max, np.min (without their Python wrappers)
_sum = np.add.reduce
_any = np.logical_or.reduce
_max = np.maximum.reduce
_min = np.minimum.reduce
#: the ufunc behind np.clip for float arrays with both bounds (without its Python wrappers)
_clip = getattr(getattr(np, "_core", None), "umath", np).clip
#: np.einsum without optimisation is this function (without its Python wrapper)
_einsum = getattr(getattr(np, "_core", None), "multiarray", np).__dict__.get("c_einsum", np.einsum)


def _polar(local: np.ndarray) -> np.ndarray:
    """Distance, horizontal and vertical angle (deg) of head-frame points (n x 3), n x 3."""
    out = np.empty(local.shape)
    d, h = out[:, 0], out[:, 1]
    np.sqrt(_einsum("ij,ij->i", local, local), out=d)
    np.degrees(np.arctan2(local[:, 1], local[:, 0]), out=h)
    h -= 90.0
    np.add(h, 360.0, out=h, where=h < -180.0)
    np.degrees(np.arcsin(_clip(local[:, 2] / np.maximum(d, 1e-12), -1.0, 1.0)), out=out[:, 2])
    return out


def _clip_all(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Clip segments a-b (head frame, n x 3) to the view pyramid: (visible, a', b')."""
    visible, ends = _clip_segments(a, b, a @ _PLANES.T, b @ _PLANES.T)
    return visible, ends[:, 0], ends[:, 1]


def _clip_segments(a: np.ndarray, b: np.ndarray, da: np.ndarray,
                   db: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``_clip_all`` given the plane distances ``da``, ``db`` (n x 4) of the ends, with the
    clipped ends as one n x 2 x 3 array (a', b').

    A segment is visible when what is left of it after every plane is longer than 1e-9 (of
    its length). Both ends outside one plane leave nothing: that plane's t is 0, so t1 <= 0
    <= t0."""
    na, nb = da < 0, db < 0
    cross = na != nb  # da - db cannot be 0 there
    t = np.divide(da, da - db, out=np.zeros(da.shape), where=cross)
    ts = np.empty((a.shape[0], 2, 1))
    t0, t1 = ts[:, 0, 0], ts[:, 1, 0]
    _max(np.where(na, t, 0.0), axis=1, out=t0)
    _min(np.where(nb, t, 1.0), axis=1, out=t1)
    return t1 - t0 > 1e-9, a[:, None, :] + ts * (b - a)[:, None, :]


_N_LINES = len(FIELD_LINES)
_SIGMAS = np.array([SIGMA_DIST_PERCENT, SIGMA_H, SIGMA_V])
_LINE_ENDS = np.concatenate([_LINE_A, _LINE_B])
_NAMES = [n for n, _ in LANDMARKS] + ["B"]
#: format strings of one seen landmark/ball (by index), one seen part, n lines
_POL = "(pol %.2f %.2f %.2f)"
_OBJ_FMT = [f"({n} {_POL})" for n in _NAMES]
_PART_FMT = [f"({p} {_POL})" for p in SEEN_PARTS]
_LINES_FMT = [" ".join([f"(L {_POL} {_POL})"] * n) for n in range(_N_LINES + 1)]


def see(world: World, obs: Observer, others: list[Observer], offset: np.ndarray,
        rng: np.random.Generator | None) -> str:
    """The ``(See ...)`` expression for ``obs`` (restricted vision, noise when rng given)."""
    return see_many(world, [(obs, offset, rng)], others)[0]


def _see_values(world: World, viewers: list[tuple[Observer, np.ndarray, np.random.Generator | None]],
                groups: list[Observer]) -> tuple[list[float], list[tuple[int, list[int], int]]]:
    """Every viewer's seen values (distance, horizontal, vertical angle; noisy and finite)
    in message order, and per viewer (first row, visible objects, visible lines). Objects are
    numbered landmarks, ball, then ``SEEN_PARTS`` of each of ``groups``.

    The arithmetic is that of one viewer at a time: the matrix products are done per viewer
    (stacked), everything else elementwise or row-wise; each viewer's noise is drawn from its
    own generator, row after row in the order objects, lines' first ends, lines' second ends."""
    xpos, xmat = world.data.xpos, world.data.xmat
    ball = world.ball_body
    # points: landmarks, ball, the groups' parts (the objects), then the lines' first and
    # second ends (each point's head-frame coordinates do not depend on its row)
    pts = np.concatenate([_LM_POS, xpos[ball : ball + 1],
                          xpos[world.body_index(tuple(o.key for o in groups), SEEN_PARTS)],
                          _LINE_ENDS])
    nv, m = len(viewers), pts.shape[0]
    no = m - 2 * _N_LINES  # objects per viewer
    heads = world.body_index(tuple(o.key for o, _, _ in viewers), ("head",))
    offsets = np.array([off for _, off, _ in viewers], dtype=float)
    local = ((pts - xpos[heads][:, None, :]) @ xmat[heads].reshape(nv, 3, 3)
             + offsets[:, None, :])
    ends = local[:, no:]
    dist = ends @ _PLANES.T
    ok, clipped = _clip_segments(ends[:, :_N_LINES].reshape(-1, 3),
                                 ends[:, _N_LINES:].reshape(-1, 3),
                                 dist[:, :_N_LINES].reshape(-1, 4), dist[:, _N_LINES:].reshape(-1, 4))
    kk = ok.nonzero()[0].tolist()  # visible lines, viewer after viewer
    # rows: every viewer's objects, then the visible lines' clipped ends (first, second, ...)
    nobj = nv * no
    pol = _polar(np.concatenate([local[:, :no].reshape(-1, 3), clipped[kk].reshape(-1, 3)]))
    lines = [0] * nv
    for k in kk:
        lines[k // _N_LINES] += 1
    per_viewer: list[list[int]] = [[] for _ in range(nv)]
    half = VIEW_HALF_ANGLE
    for r, (dd, hh, vv) in enumerate(pol[:nobj].tolist()):
        if dd > MIN_DISTANCE and -half <= hh <= half and -half <= vv <= half:  # |angle| <= half
            per_viewer[r // no].append(r)
    order: list[int] = []  # rows in message order
    noise: list[int] = []  # for each, its row in the viewers' noise draws
    layout = []
    counts = []  # rows per viewer
    first, line_row = 0, nobj
    for vi in range(nv):
        rows = per_viewer[vi]
        n = lines[vi]
        c = len(rows)
        order += rows
        order += range(line_row, line_row + 2 * n)
        noise += range(first, first + c)
        for j in range(first + c, first + c + n):
            noise += (j, j + n)
        layout.append((first, [r - vi * no for r in rows], n))
        counts.append(c + 2 * n)
        first += c + 2 * n
        line_row += 2 * n
    vals = pol[np.array(order, dtype=int)]
    rngs = [rng for _, _, rng in viewers]
    noisy = [g is not None for g in rngs]
    if first and True in noisy:
        draws = [g.standard_normal((cnt, 3)) if g is not None and cnt else np.zeros((cnt, 3))
                 for g, cnt in zip(rngs, counts, strict=True)]
        z = draws[0] if nv == 1 else np.concatenate(draws)
        perm = np.array(noise, dtype=int)
        z = z[perm] * _SIGMAS
        z[:, 0] *= vals[:, 0] / 100.0
        if False not in noisy:
            vals += z
        else:
            np.add(vals, z, out=vals, where=np.repeat(noisy, counts)[perm][:, None])
    return _finite(vals.reshape(-1)), layout


def see_many(world: World, viewers: list[tuple[Observer, np.ndarray, np.random.Generator | None]],
             others: list[Observer]) -> list[str]:
    """``see`` for several observers of the same world state at once (identical texts)."""
    if not viewers:
        return []
    groups = [o for o in others if o.team is not None]
    flat, layout = _see_values(world, viewers, groups)
    nb = len(_NAMES)
    heads = [f"(P (team {o.team}) (id {o.unum}) " for o in groups]
    out = []
    end = len(flat) // 3
    for first, objs, n in reversed(layout):
        items = []
        group = -1
        for i in objs:
            if i < nb:
                items.append(_OBJ_FMT[i])
                continue
            gi, j = divmod(i - nb, len(SEEN_PARTS))
            if gi != group:
                if group >= 0:
                    items[-1] += ")"
                items.append(heads[gi] + _PART_FMT[j])
                group = gi
            else:
                items[-1] += " " + _PART_FMT[j]
        if group >= 0:
            items[-1] += ")"
        if n:
            items.append(_LINES_FMT[n])
        out.append(("(See " + " ".join(items) + ")") % tuple(flat[3 * first : 3 * end])
                   if items else "(See)")
        end = first
    out.reverse()
    return out


def hear_text(team: str, game_time: float, direction: float | None, msg: str) -> str:
    """One hear perceptor: ``direction`` None for the robot's own message."""
    d = "self" if direction is None else f2(direction)
    return f"(hear {team} {f2(game_time)} {d} {msg})"


@cache
def _template(rtype: int) -> tuple[str, tuple[tuple[int, object], ...]]:
    """Format string of a perception for one robot type and its slots.

    Slots: (0, joint index) for HJ, (1, name) for FRP, (2, None) for See.
    """
    fmt = ["(time (now %.2f))%s%s(GYR (n torso) (rt %.2f %.2f %.2f))"
           "(ACC (n torso) (a %.2f %.2f %.2f))"]
    index = {j.perceptor: i for i, j in enumerate(rb.robot_type(rtype).joints)}
    slots: list[tuple[int, object]] = []
    for item in rb.perceptor_order(rtype):
        kind, _, rest = item.partition(" ")
        if kind == "HJ":
            fmt.append(f"(HJ (n {rest}) (ax %.2f))")
            slots.append((0, index[rest]))
        elif kind == "FRP":
            fmt.append("%s")
            slots.append((1, rest.split()[0]))
        elif kind == "See":
            fmt.append("%s")
            slots.append((2, None))
    return "".join(fmt), tuple(slots)


@cache
def _layout(rtype: int) -> tuple[str, np.ndarray, tuple[tuple[int, int, str | None], ...]]:
    """``_template`` rearranged for one gather: the format string, the order in which
    ``World.sensor_values`` entries fill its numeric slots (after time, GS and hear), and the
    string slots as (position in the value list, kind, FRP name), in increasing position."""
    fmt, slots = _template(rtype)
    order = list(range(6))
    strings = []
    for pos, (kind, x) in enumerate(slots):
        if kind == 0:
            order.append(6 + x)  # type: ignore[operator]
        else:
            strings.append((9 + pos, kind, x))
    return fmt, np.array(order, dtype=np.intp), tuple(strings)  # type: ignore[arg-type]


class _FrpFormats(dict):
    """FRP format string per foot/toe name."""

    def __missing__(self, name: str) -> str:
        f = self[name] = f"(FRP (n {name}) (c %.2f %.2f %.2f) (f %.2f %.2f %.2f))"
        return f


_FRP_FMT = _FrpFormats()


def _finite(a: np.ndarray) -> list[float]:
    # a finite sum means every value is finite; an overflowing sum of finite values only
    # costs the no-op below
    if not math.isfinite(_sum(a)):
        a = np.nan_to_num(a, nan=0.0, posinf=0.0, neginf=0.0)
    return a.tolist()


def percept(world: World, obs: Observer, game: GameInfo, now: float, *, report_unum: bool,
            hears: list[str], vision: str | None) -> str:
    """The complete perception message of one robot in the server's perceptor order."""
    return percepts(world, [(obs, report_unum, hears, vision)], game, now)[0]


def percepts(world: World, robots: list[tuple[Observer, bool, list[str], str | None]],
             game: GameInfo, now: float) -> list[str]:
    """``percept`` for several robots (observer, report_unum, hears, vision) at once."""
    if not robots:
        return []
    tail = (f"(sl {game.score_left}) (sr {game.score_right}) (t {f2(game.game_time)}) "
            f"(pm {game.play_mode}))")
    plain = "(GS " + tail
    layouts = [_layout(o.rtype) for o, _, _, _ in robots]
    sensors = world.sensor_lists(tuple(o.key for o, _, _, _ in robots),
                                 tuple(ly[1] for ly in layouts))
    t = now if math.isfinite(now) else 0.0
    out = []
    for (obs, report, hears, vision), (fmt, _, strings), vals in zip(robots, layouts, sensors,
                                                                    strict=True):
        gs = (f"(GS (unum {obs.unum}) (team {obs.side}) " + tail
              if report and obs.team is not None else plain)
        vals[0:0] = (t, gs, "".join(hears))
        frp = {name: _FRP_FMT[name] % tuple(c) for name, c in world.foot_force_values(obs.key)}
        see_text = vision or ""
        for pos, kind, name in strings:
            vals.insert(pos, frp.get(name, "") if kind == 1 else see_text)  # type: ignore[arg-type]
        out.append(fmt % tuple(vals))
    return out
