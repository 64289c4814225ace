"""Perception messages in rcssserver3d 0.7.3's format (tags, order, 2 decimals, units).

Angles are degrees and rates deg/s on the wire; everything inside is SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from mjsim import robot as rb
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

#: Landmarks (world, m) in the order they appear in See (goals, flags, then the ball).
LANDMARKS: tuple[tuple[str, tuple[float, float, float]], ...] = (
    ("G1L", (-15.0, 1.05, 0.8)),
    ("G2L", (-15.0, -1.05, 0.8)),
    ("G2R", (15.0, -1.05, 0.8)),
    ("G1R", (15.0, 1.05, 0.8)),
    ("F1L", (-15.0, 10.0, 0.0)),
    ("F2L", (-15.0, -10.0, 0.0)),
    ("F1R", (15.0, 10.0, 0.0)),
    ("F2R", (15.0, -10.0, 0.0)),
)


def _field_lines() -> tuple[tuple[tuple[float, float, float], tuple[float, float, float]], ...]:
    lines = [
        ((0.0, -10.0, 0.0), (0.0, 10.0, 0.0)),
        ((-15.0, -10.0, 0.0), (-15.0, 10.0, 0.0)),
        ((15.0, -10.0, 0.0), (15.0, 10.0, 0.0)),
        ((-15.0, 10.0, 0.0), (15.0, 10.0, 0.0)),
        ((-15.0, -10.0, 0.0), (15.0, -10.0, 0.0)),
    ]
    for s in (-1.0, 1.0):
        lines += [
            ((s * 13.2, -3.0, 0.0), (s * 13.2, 3.0, 0.0)),
            ((s * 13.2, 3.0, 0.0), (s * 15.0, 3.0, 0.0)),
            ((s * 13.2, -3.0, 0.0), (s * 15.0, -3.0, 0.0)),
        ]
    pts = [(2.0 * math.cos(math.radians(a)), 2.0 * math.sin(math.radians(a))) for a in
           range(0, 360, 36)]
    for i in range(10):
        (x0, y0), (x1, y1) = pts[i], pts[(i + 1) % 10]
        lines.append(((x0, y0, 0.0), (x1, y1, 0.0)))
    return tuple(lines)


FIELD_LINES = _field_lines()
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


def _polar(local: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distance, horizontal and vertical angle (deg) of head-frame points (n x 3)."""
    d = np.sqrt(np.einsum("ij,ij->i", local, local))
    h = np.degrees(np.arctan2(local[:, 1], local[:, 0])) - 90.0
    h = np.where(h < -180.0, h + 360.0, h)
    v = np.degrees(np.arcsin(_clip(local[:, 2] / np.maximum(d, 1e-12), -1.0, 1.0)))
    return d, h, v


def _noisy(d: np.ndarray, h: np.ndarray, v: np.ndarray,
           rng: np.random.Generator | None) -> list[str]:
    vals_a = np.empty((d.size, 3))
    vals_a[:, 0] = d
    vals_a[:, 1] = h
    vals_a[:, 2] = v
    if rng is not None and d.size:
        z = rng.standard_normal((d.size, 3)) * _SIGMAS
        z[:, 0] *= d / 100.0
        vals_a += z
    n = vals_a.shape[0]
    if n == 0:
        return []
    flat = _finite(vals_a.reshape(-1))
    return (_POL_FMT * n % tuple(flat)).split("\n")[:n]


def _clip_all(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Clip segments a-b (head frame, n x 3) to the view pyramid: (visible, a', b')."""
    return _clip_segments(a, b, a @ _PLANES.T, b @ _PLANES.T)


def _clip_segments(a: np.ndarray, b: np.ndarray, da: np.ndarray,
                   db: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``_clip_all`` given the plane distances ``da``, ``db`` (n x 4) of the ends."""
    na, nb = da < 0, db < 0
    visible = ~_any(na & nb, axis=1)
    cross = na != nb  # da - db cannot be 0 there
    t = np.where(cross, da / np.where(cross, da - db, 1.0), 0.0)
    t0 = _max(np.where(na, t, 0.0), axis=1)
    t1 = _min(np.where(nb, t, 1.0), axis=1)
    visible &= t1 - t0 > 1e-9
    ab = b - a
    return visible, a + t0[:, None] * ab, a + t1[:, None] * ab


_N_LINES = len(FIELD_LINES)
_SIGMAS = np.array([SIGMA_DIST_PERCENT, SIGMA_H, SIGMA_V])
_POL_FMT = "(pol %.2f %.2f %.2f)\n"
_STATIC_PTS = np.concatenate([_LM_POS, _LINE_A, _LINE_B])


def see(world: World, obs: Observer, others: list[Observer], offset: np.ndarray,
        rng: np.random.Generator | None) -> str:
    """The ``(See ...)`` expression for ``obs`` (restricted vision, noise when rng given)."""
    return see_many(world, [(obs, offset, rng)], others)[0]


def _see_geometry(world: World, viewers: list[tuple[Observer, np.ndarray]],
                  groups: list[Observer]) -> list[tuple[np.ndarray, np.ndarray, np.ndarray,
                                                        np.ndarray, int, int]]:
    """Per viewer (observer, offset): distance, angles (deg), indices of the visible points
    (landmarks, ball, parts, then the visible lines' ends), object count, visible line count.

    The same operations as ``see`` on one viewer: the matrix products are done per viewer,
    everything elementwise (and the row-wise reductions) on all viewers' rows at once."""
    xpos, xmat = world.data.xpos, world.data.xmat
    pts = np.concatenate([_STATIC_PTS, xpos[[world.ball_body, *world.body_ids(
        tuple(o.key for o in groups), SEEN_PARTS)]]])
    nl = len(LANDMARKS)
    las, lbs, das, dbs, objs = [], [], [], [], []
    for obs, offset in viewers:
        hb = world.body_id(obs.key, "head")
        local = (pts - xpos[hb]) @ xmat[hb].reshape(3, 3) + offset
        la, lb = local[nl : nl + _N_LINES], local[nl + _N_LINES : nl + 2 * _N_LINES]
        las.append(la)
        lbs.append(lb)
        das.append(la @ _PLANES.T)
        dbs.append(lb @ _PLANES.T)
        objs.append(np.concatenate([local[:nl], local[nl + 2 * _N_LINES :]]))
    ok, ca, cb = _clip_segments(np.concatenate(las), np.concatenate(lbs),
                                np.concatenate(das), np.concatenate(dbs))
    rows, counts, no = [], [], objs[0].shape[0]
    for i, ob in enumerate(objs):
        sl = slice(i * _N_LINES, (i + 1) * _N_LINES)
        k = ok[sl].nonzero()[0] + i * _N_LINES
        rows += [ob, ca[k], cb[k]]
        counts.append(k.size)
    d, h, v = _polar(np.concatenate(rows))
    out = []
    start = 0
    for n in counts:
        end = start + no + 2 * n
        dd, hh, vv = d[start:end], h[start:end], v[start:end]
        vis = np.ones(dd.shape, dtype=bool)
        vis[:no] = ((dd[:no] > MIN_DISTANCE) & (np.abs(hh[:no]) <= VIEW_HALF_ANGLE)
                    & (np.abs(vv[:no]) <= VIEW_HALF_ANGLE))
        idx = vis.nonzero()[0]
        out.append((dd[idx], hh[idx], vv[idx], idx, no, n))
        start = end
    return out


def see_many(world: World, viewers: list[tuple[Observer, np.ndarray, np.random.Generator | None]],
             others: list[Observer]) -> list[str]:
    """``see`` for several observers of the same world state at once (identical texts)."""
    if not viewers:
        return []
    groups = [o for o in others if o.team is not None]
    geo = _see_geometry(world, [(o, off) for o, off, _ in viewers], groups)
    nl = len(LANDMARKS)
    out = []
    for (_, _, rng), (d, h, v, idx, no, n) in zip(viewers, geo, strict=True):
        pol = dict(zip(idx.tolist(), _noisy(d, h, v, rng), strict=True))
        items = [f"({_NAMES[i]} {pol[i]})" for i in range(nl + 1) if i in pol]
        base = nl + 1
        for gi, o in enumerate(groups):
            s0 = base + gi * len(SEEN_PARTS)
            parts = [f"({p} {pol[s0 + j]})" for j, p in enumerate(SEEN_PARTS) if s0 + j in pol]
            if parts:
                items.append(f"(P (team {o.team}) (id {o.unum}) {' '.join(parts)})")
        items += [f"(L {pol[no + i]} {pol[no + n + i]})" for i in range(n)]
        out.append("(See " + " ".join(items) + ")" if items else "(See)")
    return out


_NAMES = [n for n, _ in LANDMARKS] + ["B"]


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
    key = obs.key
    fmt, order, strings = _layout(obs.rtype)
    gs = ""
    if report_unum and obs.team is not None:
        gs = f"(unum {obs.unum}) (team {obs.side}) "
    gs = (f"(GS {gs}(sl {game.score_left}) (sr {game.score_right}) (t {f2(game.game_time)}) "
          f"(pm {game.play_mode}))")
    vals: list[object] = [now if math.isfinite(now) else 0.0, gs, "".join(hears)]
    vals += _finite(world.sensor_values(key)[order])
    frp = {name: _FRP_FMT[name] % tuple(c) for name, c in world.foot_force_values(key)}
    see_text = vision or ""
    for pos, kind, name in strings:
        vals.insert(pos, frp.get(name, "") if kind == 1 else see_text)  # type: ignore[arg-type]
    return fmt % tuple(vals)
