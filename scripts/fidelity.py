"""Fidelity of the embedded simulator: identical scenarios on mjsim and on rcssserver3d, side by side.

Scenarios (each on a fresh server per run, both in sync mode):
  * open-loop joint trajectories (``squat``, ``sway``, ``lift``, ``hipswing``, ``fall``): joint
    velocity profiles sent blindly after a beam and 1 s of settling; torso and feet poses are
    recorded from the monitor stream and the joint angles from the perceptions;
  * the paper walks (``walk-forward``, ``walk-sideways``, ``walk-turn``) and omnidirectional walks
    (``omni-0.3``, ``omni-0.5``: 10 s at vx), run with ``nao3d walk ... --json``;
  * the get-ups (``getup-front-T``, ``getup-back-T``), run with ``nao3d getup`` when the agent has it.

    python scripts/fidelity.py [--only NAME[,NAME]] [--group open|walk|getup] [--json]
        [--physics PROFILE] [--record DIR] [--calibrate] [--max-evals N]

``--record DIR`` stores the rcssserver3d open-loop recordings as JSON (the test fixtures in
tests/fixtures/fidelity); ``--from DIR`` reads them instead of running rcssserver3d.
``--calibrate`` identifies the physics parameters of mjsim (contact softness, friction, motor)
minimising the open-loop differences to those recordings (scipy Nelder-Mead, in-process mjsim)
and prints the best profile for config/physics.toml.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from agent.comm.commands import beam, hinge_velocities
from agent.comm.connection import Connection
from agent.comm.rcss_local import LocalRcssServer, find_rcssserver3d
from agent.comm.trainer import Trainer

ROOT = Path(__file__).resolve().parent.parent
FIXTURES = ROOT / "tests" / "fixtures" / "fidelity"
CYCLE = 0.02
SETTLE_CYCLES = 50  # after the beam: the robot drops and comes to rest
HOLD_SECONDS = 1.0  # after the profile: zero velocities, the robot settles (or lies)

Profile = Callable[[float], dict[str, float]]


# ---------------------------------------------------------------------------------- open loop
@dataclass(frozen=True)
class OpenLoop:
    """A blind joint-velocity profile (rad/s per effector as a function of time) of ``seconds``."""

    name: str
    seconds: float
    profile: Profile
    what: str


def _legs(hip: float, knee: float, ankle: float, side: str = "lr") -> dict[str, float]:
    out: dict[str, float] = {}
    for s in side:
        out |= {f"{s}le3": hip, f"{s}le4": knee, f"{s}le5": ankle}
    return out


def _squat(t: float) -> dict[str, float]:
    if t < 0.6:
        return _legs(0.8, -1.6, 0.8)
    if 1.0 <= t < 1.6:
        return _legs(-0.8, 1.6, -0.8)
    return {}


def _roll(v: float) -> dict[str, float]:
    return {"lle2": v, "rle2": v, "lle6": -v, "rle6": -v}


def _sway(t: float) -> dict[str, float]:
    a, f = math.radians(8.0), 1.0
    return _roll(a * 2 * math.pi * f * math.cos(2 * math.pi * f * t)) if t < 2.0 else {}


def _lift(t: float) -> dict[str, float]:
    v = math.radians(12.0) / 0.5
    if t < 0.5:  # shift the weight onto the right foot
        return _roll(-v)
    if 0.7 <= t < 1.1:  # lift the left leg
        return _legs(1.0, -2.0, 1.0, "l")
    if 1.6 <= t < 2.0:  # put it down
        return _legs(-1.0, 2.0, -1.0, "l")
    if 2.2 <= t < 2.7:
        return _roll(v)
    return {}


def _hipswing(t: float) -> dict[str, float]:
    a, f = math.radians(15.0), 1.0
    v = a * 2 * math.pi * f * math.cos(2 * math.pi * f * t) if t < 2.0 else 0.0
    return {"lle1": v, "rle1": v}


def _fall(t: float) -> dict[str, float]:
    return {"lle5": -0.6, "rle5": -0.6} if t < 1.2 else {}


def _replay(name: str) -> Profile:
    """The joint velocities an agent walk sent, cycle by cycle (fixture ``NAME.commands.json``,
    made by ``--capture``), replayed blindly from the zero pose."""
    def profile(t: float) -> dict[str, float]:
        trace = _trace(name)
        k = round(t / CYCLE)
        return dict(zip(_EFFECTORS, trace[k], strict=True)) if k < len(trace) else {}
    return profile


_TRACES: dict[str, list[list[float]]] = {}


def _trace(name: str) -> list[list[float]]:
    if name not in _TRACES:
        _TRACES[name] = json.loads((FIXTURES / f"{name}.commands.json").read_text())["velocities"]
    return _TRACES[name]


#: agent walks whose commands are captured and replayed open loop: name -> nao3d walk arguments
REPLAYS = {"replay-turn": ("turn", 0.0, 0.0), "replay-forward": (None, 0.5, 4.0)}


def _replay_seconds(name: str) -> float:
    p = FIXTURES / f"{name}.commands.json"
    return len(json.loads(p.read_text())["velocities"]) * CYCLE if p.is_file() else 0.0


def capture(name: str) -> Path:
    """Run the agent's walk for replay ``name`` on the embedded simulator (legacy physics) and
    store the hinge velocities it sent each cycle (from the start, beam cycle included)."""
    import re

    from agent.scenarios import walk as wk

    walk, vx, seconds = REPLAYS[name]
    sent: list[list[float]] = []
    rx = re.compile(r"\((\w+) (-?[0-9.eE+-]+)\)")

    class Recording(Connection):
        def end_cycle(self, *commands: str) -> None:
            vel = {m.group(1): float(m.group(2)) for m in rx.finditer("".join(commands))}
            if any(e in vel for e in _EFFECTORS):
                sent.append([round(vel.get(e, 0.0), 5) for e in _EFFECTORS])
            super().end_cycle(*commands)

    spec = wk.WalkSpec(walk, vx, 0.0, 0.0, seconds or 5.0, None, "coupled")
    real = wk.Connection
    wk.Connection = Recording  # type: ignore[misc]
    try:
        with embedded_server("legacy") as (host, port, mport):
            wk.run_walk(spec, host, port, mport, 0, getup=False)
    finally:
        wk.Connection = real  # type: ignore[misc]
    FIXTURES.mkdir(parents=True, exist_ok=True)
    out = FIXTURES / f"{name}.commands.json"
    out.write_text(json.dumps({"walk": walk, "vx": vx, "seconds": seconds, "effectors": _EFFECTORS,
                               "velocities": sent}) + "\n")
    return out


OPEN_LOOP = {s.name: s for s in (
    OpenLoop("squat", 1.6, _squat, "both knees to 55 deg and back"),
    OpenLoop("sway", 2.0, _sway, "hip/ankle roll +-8 deg, 1 Hz"),
    OpenLoop("lift", 2.7, _lift, "weight on the right foot, left leg lifted"),
    OpenLoop("hipswing", 2.0, _hipswing, "hip yaw-pitch +-15 deg, 1 Hz, feet on the ground"),
    OpenLoop("fall", 1.2, _fall, "ankles pitched until the robot falls forward"),
    *(OpenLoop(n, _replay_seconds(n), _replay(n), f"the commands of `nao3d walk {REPLAYS[n]}` replayed")
      for n in REPLAYS if _replay_seconds(n) > 0),
)}

JOINTS = ("hj1", "hj2", "raj1", "raj2", "raj3", "raj4", "laj1", "laj2", "laj3", "laj4",
          "rlj1", "rlj2", "rlj3", "rlj4", "rlj5", "rlj6", "llj1", "llj2", "llj3", "llj4", "llj5", "llj6")


def _mat(m: tuple[float, ...]) -> np.ndarray:
    """Column-major 4x4 tuple -> numpy 4x4."""
    return np.reshape(m, (4, 4)).T


def _parts(trainer: Trainer) -> dict[str, np.ndarray] | None:
    """World 4x4 poses of torso, lfoot, rfoot of the one robot in the trainer's last scene."""
    roots = trainer.parser._roots or []  # the parsed scene graph (private: no public accessor)
    for root in roots:
        if not root.children:
            continue
        found: dict[str, np.ndarray] = {}
        base = _mat(root.slt) if root.slt else np.eye(4)
        for i, part in enumerate(root.children):
            loads = []
            stack = list(part.children)
            while stack:
                n = stack.pop()
                loads.append(n.props.get("load", ("",))[0])
                stack.extend(n.children)
            pose = base @ (_mat(part.slt) if part.slt else np.eye(4))
            if i == 0 and any(x.startswith("models/naobody") for x in loads):
                found["torso"] = pose
            for foot in ("lfoot", "rfoot"):
                if f"models/{foot}.obj" in loads and foot not in found:
                    found[foot] = pose
        if len(found) == 3:
            return found
    return None


Probe = Callable[[], tuple[float, dict[str, np.ndarray]] | None]


def _foot(m: np.ndarray) -> list[float]:
    """x, y, z (m) and heading (deg) of a foot's 4x4 pose."""
    return [*m[:3, 3], _yaw(m[:3, :3])]


def record_open_loop(host: str, port: int, monitor_port: int, scen: OpenLoop,
                     probe: Probe | None = None) -> dict[str, Any]:
    """Run ``scen`` on a sync-mode server with no other agent; the recording as plain lists:
    ``t`` (s from the profile's start, monitor clock), ``torso`` (x y z m, then the 3x3 rotation
    row by row), ``lfoot``/``rfoot`` (x y z m, heading deg), ``joints`` (deg, JOINTS order, every cycle).
    ``probe`` (in-process mjsim only) reads game time and poses from the simulator after every
    cycle instead of the monitor stream (the same values, without parsing the scene graph)."""
    trainer = Trainer(host, monitor_port, timeout=10.0, retries=40, retry_delay=0.25).connect()
    conn = Connection(host, port, sync_mode=True, timeout=20.0, retries=40, retry_delay=0.25)
    samples: dict[int, dict[str, list[float]]] = {}
    joints: list[list[float]] = []
    t0: float | None = None

    def poll() -> None:
        if probe is not None:
            got = probe()
            if got is not None and t0 is not None:
                k = round((got[0] - t0) / CYCLE)
                p = got[1]
                if k >= 0 and k not in samples:
                    samples[k] = {"torso": [*p["torso"][:3, 3], *p["torso"][:3, :3].ravel()],
                                  "lfoot": _foot(p["lfoot"]), "rfoot": _foot(p["rfoot"])}
            return
        while True:
            try:
                s = trainer.receive(timeout=0.0 if t0 is None else 0.001)
            except Exception:  # noqa: BLE001 - CycleTimeout: nothing more queued
                return
            if t0 is None or s.time is None:
                continue
            k = round((s.time - t0) / CYCLE)  # cycles after the first command (monitor clock)
            if k < 0 or k in samples:
                continue
            p = _parts(trainer)
            if p is not None:
                samples[k] = {"torso": [*p["torso"][:3, 3], *p["torso"][:3, :3].ravel()],
                              "lfoot": _foot(p["lfoot"]), "rfoot": _foot(p["rfoot"])}

    try:
        conn.handshake(0, 1, "fidelity")
        p = conn.step(beam(-2.0, 0.0, 0.0))
        trainer.play_mode("PlayOn")
        if probe is not None:
            conn.step()
            trainer.close()
        for _ in range(SETTLE_CYCLES):
            p = conn.step()
            poll()
        trainer.request_full_state()
        t0 = p.game_state.time if p.game_state else None
        if t0 is None:
            raise RuntimeError("no game time in the perception")
        n = round((scen.seconds + HOLD_SECONDS) / CYCLE)
        for k in range(n):
            vel = scen.profile(k * CYCLE)
            cmd = hinge_velocities({e: vel.get(e, 0.0) for e in _EFFECTORS})
            p = conn.step(cmd)
            joints.append([p.joints_deg.get(j, math.nan) for j in JOINTS])
            poll()
        for _ in range(3):
            p = conn.step()
            poll()
    finally:
        conn.close()
        trainer.close()
    ks = sorted(k for k in samples if k * CYCLE <= scen.seconds + HOLD_SECONDS + 1e-9)
    return {"scenario": scen.name, "t": [round(k * CYCLE, 3) for k in ks],
            "torso": [samples[k]["torso"] for k in ks], "lfoot": [samples[k]["lfoot"] for k in ks],
            "rfoot": [samples[k]["rfoot"] for k in ks], "joints": joints}


_EFFECTORS = ("he1", "he2", "rae1", "rae2", "rae3", "rae4", "lae1", "lae2", "lae3", "lae4",
              "rle1", "rle2", "rle3", "rle4", "rle5", "rle6", "lle1", "lle2", "lle3", "lle4", "lle5", "lle6")


@dataclass(frozen=True)
class OpenLoopDiff:
    """Differences of two recordings of one open-loop scenario (embedded minus reference)."""

    torso_cm: float  # RMS over time of the torso position error
    torso_end_cm: float  # at the end
    tilt_deg: float  # RMS of the angle between the torso up axes
    yaw_end_deg: float  # torso heading difference at the end
    feet_cm: float  # RMS of the foot position errors (both feet)
    joints_deg: float  # RMS over time and joints of the measured joint angles
    up_ref: float  # torso up z at the end on the reference (1 upright, 0 lying)
    up_emb: float

    def cost(self) -> float:
        """The system identification's objective: errors in cm and deg, summed."""
        return self.torso_cm + self.feet_cm + self.tilt_deg + 0.5 * self.joints_deg


def _yaw(rot: np.ndarray) -> float:
    return math.degrees(math.atan2(rot[1, 1], rot[0, 1]))


def relative(rec: dict[str, Any]) -> dict[str, Any]:
    """The recording in the frame of its first torso pose on the ground (x, y, heading): the
    real server's beam is noisy (a few cm, several degrees), the embedded one is run without."""
    tor = np.array(rec["torso"], dtype=float)
    yaw = math.radians(_yaw(tor[0, 3:].reshape(3, 3)))
    c, s = math.cos(yaw), math.sin(yaw)
    rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])  # heading 0 -> yaw
    o = np.array([tor[0, 0], tor[0, 1], 0.0])
    out = dict(rec)
    rot = tor[:, 3:].reshape(-1, 3, 3)
    out["torso"] = np.concatenate([(tor[:, :3] - o) @ rz, (rz.T @ rot).reshape(-1, 9)], axis=1).tolist()
    for f in ("lfoot", "rfoot"):
        v = np.array(rec[f], dtype=float)
        pos = (v[:, :3] - o) @ rz
        out[f] = np.concatenate([pos, v[:, 3:] - math.degrees(yaw)], axis=1).tolist()
    return out


def compare_open_loop(emb: dict[str, Any], ref: dict[str, Any]) -> OpenLoopDiff:
    """Compare at the reference's sample times (relative to the profile's start; the embedded
    recording linearly interpolated: the two monitors sample on different 40 ms phases), both
    relative to their first pose."""
    emb, ref = relative(emb), relative(ref)
    te, tr = np.array(emb["t"], dtype=float), np.array(ref["t"], dtype=float)
    ok = (tr >= te[0]) & (tr <= te[-1])
    if ok.sum() < 3:
        raise ValueError(f"{ref['scenario']}: only {int(ok.sum())} common samples")
    tr = tr[ok]

    def at(key: str) -> np.ndarray:
        v = np.array(emb[key], dtype=float)
        return np.stack([np.interp(tr, te, v[:, c]) for c in range(v.shape[1])], axis=1)

    ir = np.nonzero(ok)[0]
    tor_e, tor_r = at("torso"), np.array(ref["torso"], dtype=float)[ir]
    dp = np.linalg.norm(tor_e[:, :3] - tor_r[:, :3], axis=1) * 100
    up_e, up_r = tor_e[:, 3:].reshape(-1, 3, 3)[:, :, 2], tor_r[:, 3:].reshape(-1, 3, 3)[:, :, 2]
    up_e = up_e / np.linalg.norm(up_e, axis=1, keepdims=True)  # (interpolated rotations)
    tilt = np.degrees(np.arccos(np.clip(np.sum(up_e * up_r, axis=1), -1, 1)))
    feet = [np.linalg.norm(at(f)[:, :3] - np.array(ref[f], dtype=float)[ir, :3], axis=1)
            for f in ("lfoot", "rfoot")]
    fe = np.concatenate(feet) * 100
    n = min(len(emb["joints"]), len(ref["joints"]))
    dj = np.array(emb["joints"][:n], dtype=float) - np.array(ref["joints"][:n], dtype=float)
    dj = dj[np.isfinite(dj)]
    re_, rr = tor_e[-1, 3:].reshape(3, 3), tor_r[-1, 3:].reshape(3, 3)
    # heading of the right (x) axis: defined for a robot lying on its front or back too
    dyaw = (math.degrees(math.atan2(re_[1, 0], re_[0, 0]) - math.atan2(rr[1, 0], rr[0, 0])) + 180) % 360 - 180
    rms = lambda x: float(np.sqrt(np.mean(np.square(x))))  # noqa: E731
    return OpenLoopDiff(rms(dp), float(dp[-1]), rms(tilt), float(dyaw), rms(fe), rms(dj),
                        float(rr[2, 2]), float(re_[2, 2]))


# ---------------------------------------------------------------------------------- servers
@contextmanager
def rcss_server() -> Iterator[tuple[str, int, int]]:
    """A fresh local rcssserver3d in sync mode: (host, agent port, monitor port)."""
    with LocalRcssServer(sync=True) as srv:
        yield srv.host, srv.agent_port, srv.monitor_port


@contextmanager
def embedded_handle(physics: Any = None) -> Iterator[Any]:
    """A fresh in-process mjsim in sync mode (``physics``: a mjsim.physics.Physics or a name)."""
    import mjsim  # only the script and the calibration use the simulator directly
    from mjsim.physics import Physics, load

    ph = physics if isinstance(physics, Physics) else load(physics)
    with mjsim.start_server(sync=True, noise=False, physics=ph) as h:
        yield h


@contextmanager
def embedded_server(physics: Any = None) -> Iterator[tuple[str, int, int]]:
    """:func:`embedded_handle` as (host, agent port, monitor port)."""
    with embedded_handle(physics) as h:
        yield "127.0.0.1", h.agent_port, h.monitor_port


def _probe(handle: Any) -> Probe:
    """Game time and torso/feet poses of the one robot, read from the in-process simulator."""
    srv = handle.server

    def probe() -> tuple[float, dict[str, np.ndarray]] | None:
        with srv.lock:
            keys = srv.world.robot_keys()
            if not keys:
                return None
            out = {}
            for part in ("torso", "lfoot", "rfoot"):
                p = srv.world.body_pose(keys[0], part)
                m = np.eye(4)
                m[:3, :3], m[:3, 3] = p.rot, p.pos
                out[part] = m
            return float(srv.referee.game_time), out
    return probe


def run_open(name: str, server: str, physics: Any = None, fast: bool = True) -> dict[str, Any]:
    """One open-loop recording on ``server`` ('embedded' or 'rcssserver3d'); ``fast``: the
    embedded poses come from the simulator itself instead of its monitor stream."""
    if server == "rcssserver3d":
        with rcss_server() as (host, port, mport):
            return record_open_loop(host, port, mport, OPEN_LOOP[name])
    with embedded_handle(physics) as h:
        return record_open_loop("127.0.0.1", h.agent_port, h.monitor_port, OPEN_LOOP[name],
                                _probe(h) if fast else None)


# ---------------------------------------------------------------------------------- agent runs
WALKS: dict[str, list[str]] = {
    "walk-forward": ["walk", "forward"],
    "walk-sideways": ["walk", "sideways"],
    "walk-turn": ["walk", "turn"],
    "omni-0.3": ["walk", "--vx", "0.3", "--seconds", "10"],
    "omni-0.5": ["walk", "--vx", "0.5", "--seconds", "10"],
}
GETUPS = {f"getup-{side}-{t}": ["getup", side, "--type", str(t), "--trials", "1"]
          for t in range(5) for side in ("front", "back")}


def _nao3d(args: list[str], server: str, physics: str | None, timeout: float = 300) -> dict[str, Any]:
    """Run ``nao3d ARGS --json`` on a fresh server; its last JSON line (or {'error': ...})."""
    env = dict(os.environ)
    if physics:
        env["MJSIM_PHYSICS"] = physics
    cmd = [sys.executable, "-m", "agent.cli", *args, "--json"]

    def run(extra: list[str]) -> dict[str, Any]:
        try:
            out = subprocess.run(cmd + extra, capture_output=True, text=True, timeout=timeout, env=env, cwd=ROOT)
        except subprocess.TimeoutExpired:
            return {"error": "timeout"}
        lines = [ln for ln in out.stdout.splitlines() if ln.startswith("{")]
        if not lines:
            tail = (out.stderr.strip().splitlines() or ["no output"])[-1]
            return {"error": tail[:200]}
        return json.loads(lines[-1])

    if server == "rcssserver3d":
        with rcss_server() as (host, port, mport):
            return run(["--server", f"{host}:{port}", "--monitor-port", str(mport)])
    return run([])


def _has_getup() -> bool:
    from agent.cli import COMMANDS

    return "getup" in COMMANDS


def _measured(r: dict[str, Any]) -> tuple[float, float, float] | None:
    """(dx m, dy m, dyaw deg) of a ``nao3d walk --json`` report (None: no ground truth)."""
    m = r.get("measured")
    if not isinstance(m, dict) or m.get("dx") is None:
        return None
    return float(m["dx"]), float(m["dy"]), float(m["dyaw"])


def summarize_agent(name: str, r: dict[str, Any]) -> str:
    """One cell: distance/heading of a walk, stood/fell of a get-up."""
    if "error" in r:
        return f"error: {r['error']}"
    if name.startswith("getup"):
        return f"stood {r.get('stood')}/{r.get('trials')}"
    m = _measured(r)
    fell = r.get("fell")
    if m is None:
        return "fell" if fell else "no pose"
    x, y, yaw = m
    s = f"{math.hypot(x, y):.2f} m, {yaw:+.1f} deg"
    return s + (" (fell)" if fell else "")


def agent_metric(name: str, r: dict[str, Any]) -> float | None:
    """The number the issue's targets are about: distance (m), turn (deg) or stood trials."""
    if "error" in r:
        return None
    if name.startswith("getup"):
        return float(r.get("stood", 0))
    m = _measured(r)
    if m is None:
        return None
    x, y, yaw = m
    return abs(yaw) if name == "walk-turn" else math.hypot(x, y)


# ---------------------------------------------------------------------------------- calibration
#: The identified parameters: (name, physics field, index or None, lower, upper, log scale)
PARAMS: tuple[tuple[str, str, int | None, float, float, bool], ...] = (
    ("contact_tc", "contact_solref", 0, 0.004, 0.08, True),
    ("contact_dr", "contact_solref", 1, 0.3, 3.0, True),
    ("impratio", "impratio", None, 0.02, 2.0, True),
    ("friction", "friction", None, 0.3, 2.0, True),
    ("motor_tc", "motor_solref", 0, 0.004, 0.05, True),
)


def physics_from(x: np.ndarray, base: Any) -> Any:
    """The physics of parameter vector ``x`` (log or linear units of PARAMS) on top of ``base``."""
    vals: dict[str, Any] = {}
    for (_, fld, idx, lo, hi, log), xi in zip(PARAMS, x, strict=True):
        v = float(np.clip(math.exp(xi) if log else xi, lo, hi))
        if idx is None:
            vals[fld] = v
        else:
            cur = list(vals.get(fld, getattr(base, fld)))
            cur[idx] = v
            vals[fld] = cur
    return base.with_values(**vals)


def vector_of(ph: Any) -> np.ndarray:
    """PARAMS of a physics as the optimiser's vector."""
    out = []
    for _, fld, idx, _lo, _hi, log in PARAMS:
        v = getattr(ph, fld) if idx is None else getattr(ph, fld)[idx]
        out.append(math.log(v) if log else v)
    return np.array(out)


def calibrate(refs: dict[str, dict[str, Any]], base: Any, max_evals: int,
              say: Callable[[str], None]) -> tuple[Any, float, float]:
    """Nelder-Mead over PARAMS minimising the summed open-loop cost; (best physics, cost before, after)."""
    from scipy.optimize import minimize

    def cost(x: np.ndarray) -> float:
        ph = physics_from(x, base)
        total = 0.0
        for name, ref in refs.items():
            try:
                total += compare_open_loop(run_open(name, "embedded", ph), ref).cost()
            except Exception as e:  # noqa: BLE001 - an unstable parameter set is just bad
                say(f"  {name}: {type(e).__name__}: {e}")
                total += 1e3
        say(f"  cost {total:8.2f}  " + " ".join(f"{p[0]}={v:.4g}" for p, v in
                                                zip(PARAMS, [math.exp(v) for v in x], strict=True)))
        return total

    x0 = vector_of(base)
    c0 = cost(x0)
    res = minimize(cost, x0, method="Nelder-Mead",
                   options={"maxfev": max_evals, "xatol": 0.02, "fatol": 0.05, "initial_simplex":
                            np.vstack([x0] + [x0 + 0.5 * np.eye(len(x0))[i] for i in range(len(x0))])})
    return physics_from(res.x, base), c0, float(res.fun)


def profile_toml(ph: Any, name: str) -> str:
    """A [name] table of config/physics.toml for ``ph``."""
    lines = [f"[{name}]"]
    for k, v in ph.__dict__.items():
        if isinstance(v, bool):
            lines.append(f"{k} = {str(v).lower()}")
        elif isinstance(v, tuple):
            lines.append(f"{k} = [{', '.join(f'{x:.6g}' for x in v)}]")
        elif isinstance(v, int):
            lines.append(f"{k} = {v}")
        else:
            lines.append(f"{k} = {v:.6g}")
    return "\n".join(lines)


# ---------------------------------------------------------------------------------- main
def _load_refs(d: Path, names: list[str]) -> dict[str, dict[str, Any]]:
    out = {}
    for n in names:
        p = d / f"{n}.json"
        if p.is_file():
            out[n] = json.loads(p.read_text())
    return out


def main(argv: list[str] | None = None) -> int:
    """Run the chosen scenarios on both servers and print the table (or JSON)."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", help="comma-separated scenario names")
    ap.add_argument("--group", choices=("open", "walk", "getup"), action="append",
                    help="scenario groups (default: all)")
    ap.add_argument("--physics", help="mjsim physics profile (default: $MJSIM_PHYSICS or 'default')")
    ap.add_argument("--record", type=Path, help="store the rcssserver3d open-loop recordings here")
    ap.add_argument("--from", dest="from_dir", type=Path,
                    help="read the reference open-loop recordings from DIR (no rcssserver3d needed)")
    ap.add_argument("--calibrate", action="store_true", help="identify mjsim's physics (see above)")
    ap.add_argument("--max-evals", type=int, default=60, help="calibration: objective evaluations")
    ap.add_argument("--capture", choices=tuple(REPLAYS),
                    help="record an agent walk's commands for replay (a fixture), then exit")
    ap.add_argument("--json", action="store_true", help="one JSON object as the last line")
    a = ap.parse_args(argv)
    say = (lambda m: print(m, file=sys.stderr, flush=True)) if a.json else (lambda m: print(m, flush=True))
    if a.capture:
        say(f"wrote {capture(a.capture)}")
        return 0
    groups = a.group or ["open", "walk", "getup"]
    names: list[str] = []
    if "open" in groups:
        names += list(OPEN_LOOP)
    if "walk" in groups:
        names += list(WALKS)
    if "getup" in groups:
        names += list(GETUPS)
    if a.only:
        want = a.only.split(",")
        unknown = [w for w in want if w not in OPEN_LOOP and w not in WALKS and w not in GETUPS]
        if unknown:
            ap.error(f"unknown scenario(s) {', '.join(unknown)}; have: "
                     f"{', '.join([*OPEN_LOOP, *WALKS, *GETUPS])}")
        names = want
    have_rcss = find_rcssserver3d().path is not None
    if not have_rcss and a.from_dir is None:
        ap.error("no rcssserver3d found (" + find_rcssserver3d().reason + "); use --from DIR for open loop")
    result: dict[str, Any] = {"physics": a.physics or os.environ.get("MJSIM_PHYSICS") or "default",
                              "open_loop": {}, "agent": {}}
    refs: dict[str, dict[str, Any]] = {}
    open_names = [n for n in names if n in OPEN_LOOP]
    if a.from_dir is not None:
        refs = _load_refs(a.from_dir, open_names)
    for n in open_names:
        if n not in refs:
            say(f"{n}: rcssserver3d ...")
            refs[n] = run_open(n, "rcssserver3d")
            if a.record:
                a.record.mkdir(parents=True, exist_ok=True)
                (a.record / f"{n}.json").write_text(json.dumps(_rounded(refs[n])) + "\n")
    if a.calibrate:
        from mjsim.physics import load

        base = load(a.physics)
        ph, c0, c1 = calibrate({n: refs[n] for n in open_names}, base, a.max_evals, say)
        result["calibration"] = {"cost_before": c0, "cost_after": c1, "profile": profile_toml(ph, "calibrated")}
        say(f"cost {c0:.2f} -> {c1:.2f}\n" + profile_toml(ph, "calibrated"))
        return 0
    rows = []
    for n in open_names:
        say(f"{n}: embedded ...")
        d = compare_open_loop(run_open(n, "embedded", a.physics), refs[n])
        result["open_loop"][n] = d.__dict__
        rows.append((n, d))
    agent_rows = []
    for n in names:
        if n in WALKS or n in GETUPS:
            if n in GETUPS and not _has_getup():
                result["agent"][n] = {"skipped": "no `nao3d getup` command in this agent yet"}
                agent_rows.append((n, "-", "-", "no `nao3d getup` yet"))
                continue
            args = WALKS.get(n) or GETUPS[n]
            say(f"{n}: embedded ...")
            e = _nao3d(args, "embedded", a.physics)
            say(f"{n}: rcssserver3d ...")
            r = _nao3d(args, "rcssserver3d", None)
            me, mr = agent_metric(n, e), agent_metric(n, r)
            diff = ""
            if me is not None and mr is not None:
                if n == "walk-turn":
                    diff = f"{me - mr:+.1f} deg"
                elif n.startswith("getup"):
                    diff = "same" if me == mr else "DIFFERENT"
                else:
                    diff = f"{100 * (me - mr) / mr:+.0f} %" if mr > 1e-6 else ""
            result["agent"][n] = {"embedded": e, "rcssserver3d": r, "embedded_metric": me,
                                  "rcssserver3d_metric": mr}
            agent_rows.append((n, summarize_agent(n, e), summarize_agent(n, r), diff))
    if a.json:
        print(json.dumps(result))
        return 0
    print(f"\nphysics profile of the embedded simulator: {result['physics']}")
    if rows:
        print("\n| open loop | torso RMS cm | torso end cm | tilt RMS deg | yaw end deg | feet RMS cm |"
              " joints RMS deg | up z end (rcss / emb) |")
        print("|---|---|---|---|---|---|---|---|")
        for n, d in rows:
            print(f"| {n} | {d.torso_cm:.1f} | {d.torso_end_cm:.1f} | {d.tilt_deg:.1f} | {d.yaw_end_deg:+.1f} |"
                  f" {d.feet_cm:.1f} | {d.joints_deg:.2f} | {d.up_ref:.2f} / {d.up_emb:.2f} |")
    if agent_rows:
        print("\n| agent run | embedded | rcssserver3d | difference |")
        print("|---|---|---|---|")
        for row in agent_rows:
            print("| " + " | ".join(row) + " |")
    return 0


def _rounded(rec: dict[str, Any]) -> dict[str, Any]:
    """A recording with 5 decimals (small fixtures)."""
    def r(v: Any) -> Any:
        if isinstance(v, float):
            return round(v, 5) if math.isfinite(v) else None
        if isinstance(v, list):
            return [r(x) for x in v]
        return v
    return {k: r(v) for k, v in rec.items()}


if __name__ == "__main__":
    t_start = time.monotonic()
    rc = main()
    print(f"({time.monotonic() - t_start:.0f} s)", file=sys.stderr)
    raise SystemExit(rc)
