"""The simulator server: agent port and monitor port on 127.0.0.1, rcssserver3d's protocol.

One thread runs the loop below, as upstream's single-threaded server does:

1. read every socket; commands act at once (hinge velocities, say, syn) or are stored for the
   next physics step (scene, init, beam); in sync mode keep reading until every agent has sent
   ``(syn)`` (an agent silent for ``sync_timeout`` seconds is dropped);
2. send every agent the perception built at the end of the previous cycle;
3. physics step (pending scene/init/beam first), referee;
4. real-time mode: wait for the 20 ms tick;
5. build the perceptions; every 2nd cycle a monitor message.

So a command sent in reply to perception N first shows in perception N+2, as measured on
rcssserver3d 0.7.3. The sockets live in :mod:`mjsim.transport`, the agents' usual command frame
is split by :mod:`mjsim.commands`, the rules are decided by :mod:`mjsim.referee`; the server
dispatches commands, carries out the referee's decisions and sends percepts and monitor data.
"""

from __future__ import annotations

import logging
import math
import socket
import struct
import threading
import time
from dataclasses import dataclass

import numpy as np

from mjsim import monitor as mon
from mjsim import perceptors as pc
from mjsim.commands import flat_commands
from mjsim.field import BALL_RADIUS, OFFSIDE_X
from mjsim.physics import Physics
from mjsim.referee import BEAM_MODES, Referee, beam_pose, kickoff_offenders, start_spot, type_rule
from mjsim.render import FrameWriter
from mjsim.sexp import MAX_FRAME, FrameError, Sexp, atof, find, finite, parse, unframe
from mjsim.transport import Client, Poller
from mjsim.world import CYCLE, Pose, World

log = logging.getLogger("mjsim")

BEAM_NOISE_XY = 0.05
BEAM_NOISE_ANGLE = 10.0
MAX_OUTBUF = 4 * 1024 * 1024
SCENE_FILES = ("rsg/agent/nao/nao_hetero.rsg", "rsg/agent/nao/nao.rsg")
#: Upstream exempts an agent's first cycles from (syn); with that grace the cycle in which a
#: second agent joins would depend on wall-clock timing, so in sync mode we wait from the
#: first perception on (determinism).
SYNC_GRACE_PERCEPTS = 1
MONITOR_INTERVAL = 2
_KICKOFF_MODES = ("KickOff_Left", "KickOff_Right")


@dataclass(frozen=True)
class RobotTruth:
    """Ground truth of one robot."""

    team: str | None
    side: str | None
    unum: int
    rtype: int
    torso_pos: tuple[float, float, float]
    torso_rot: tuple[tuple[float, float, float], ...]  # rows of the 3x3 rotation
    joints_deg: dict[str, float]

    @property
    def heading_deg(self) -> float:
        """World heading of the robot's forward axis (torso +y), degrees, 0 = +x, CCW."""
        r = self.torso_rot
        return math.degrees(math.atan2(r[1][1], r[0][1]))


@dataclass(frozen=True)
class Snapshot:
    """Ground truth of the whole world at one cycle."""

    time: float
    game_time: float
    play_mode: str
    score: tuple[int, int]
    ball_pos: tuple[float, float, float]
    robots: tuple[RobotTruth, ...]


class _Agent(Client):
    """An agent connection and its robot."""

    def __init__(self, sock: socket.socket, index: int, seed: int) -> None:
        super().__init__(sock, index)
        self.rng = np.random.default_rng([seed, index, 1])
        self.key: int | None = None
        self.rtype = 0
        self.pending_scene: int | None = None
        self.pending_init: tuple[int, str] | None = None
        self.pending_beam: tuple[float, float, float] | None = None
        self.team: str | None = None
        self.side: str | None = None
        self.unum = 0
        self.report_unum = False
        self.synced = False
        self.percepts_sent = 0
        self.percept: str | None = None
        self.hears: list[str] = []
        self.credits = {"team": 2, "opp": 2}
        self.offset = np.zeros(3)
        self.wait_since: float | None = None
        self.effectors: frozenset[str] = frozenset()
        self.effector_index: dict[str, int] = {}  # effector -> joint index (robot type order)
        self.observer: pc.Observer | None = None


class Server:
    """The simulator. Create, then call ``run()`` (blocks) or use ``start_server``."""

    def __init__(self, *, sync: bool = False, agent_port: int = 3100, monitor_port: int = 3200,
                 realtime: bool | None = None, seed: int = 0, host: str = "127.0.0.1",
                 sync_timeout: float = 10.0, noise: bool = True,
                 render_dir: str | None = None, render_every: int = 25,
                 physics: Physics | None = None) -> None:
        self.sync = sync
        self.realtime = (not sync) if realtime is None else realtime
        self.seed = seed
        self.sync_timeout = sync_timeout
        self.noise = noise
        self.rng = np.random.default_rng([seed, 0])
        self.world = World(physics)
        self.referee = Referee()
        self.lock = threading.RLock()
        self._stop = threading.Event()
        self._sel = Poller()
        self._agents: list[_Agent] = []
        self._monitors: list[Client] = []
        self._conn_index = 0
        self._cycle = 0
        self._teams: list[str] = []
        self._spots = {"left": 0, "right": 0}
        self._full_requested = False
        self._structure_changed = False
        self._prev_header: dict[str, object] = {}
        self._encoders: dict[int, mon.SceneEncoder] = {}
        self._touch_ball = False
        self._pending = False  # some agent has a pending scene, init or beam
        #: bumped whenever an agent's robot or side changes (and the world's body ids with it)
        self._roster = 0
        self._sides: tuple[int, list[_Agent], list[float], np.ndarray, np.ndarray, np.ndarray] | None = None
        self._killed = False
        self._frames = None
        if render_dir:
            self._frames = FrameWriter(render_dir, render_every)
        self.agent_sock = self._listen(host, agent_port, "agent")
        try:
            self.monitor_sock = self._listen(host, monitor_port, "monitor")
        except OSError:
            self.agent_sock.close()
            raise
        self.agent_port = self.agent_sock.getsockname()[1]
        self.monitor_port = self.monitor_sock.getsockname()[1]
        self._sel.register(self.agent_sock, "agent_listen")
        self._sel.register(self.monitor_sock, "monitor_listen")

    # ------------------------------------------------------------------ sockets
    @staticmethod
    def _listen(host: str, port: int, what: str) -> socket.socket:
        s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind((host, port))
        except OSError as e:
            s.close()
            raise OSError(e.errno, f"cannot listen on {host}:{port} ({what} port): "
                                   f"{e.strerror}") from e
        s.listen(socket.SOMAXCONN)
        s.setblocking(False)
        return s

    def _accept(self, lsock: socket.socket, kind: str) -> None:
        while True:
            try:
                sock, addr = lsock.accept()
            except (BlockingIOError, InterruptedError):
                return
            except OSError:
                return
            sock.setblocking(False)
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            self._conn_index += 1
            if kind == "agent":
                c: Client = _Agent(sock, self._conn_index, self.seed)
                self._agents.append(c)  # type: ignore[arg-type]
                log.info("agent %d connected from %s", c.index, addr)
            else:
                c = Client(sock, self._conn_index)
                self._monitors.append(c)
                self._encoders[c.index] = mon.SceneEncoder()
                self._send_monitor_initial(c)
                log.info("monitor %d connected from %s", c.index, addr)
            self._sel.register(sock, c)

    def _poll(self, timeout: float) -> None:
        """Accept and read whatever is ready (waits at most ``timeout``)."""
        for data in self._sel.ready(timeout):
            if data == "agent_listen":
                self._accept(self.agent_sock, "agent")
            elif data == "monitor_listen":
                self._accept(self.monitor_sock, "monitor")
            else:
                self._read(data)

    def _read(self, c: Client) -> None:
        if c.closed:
            return
        try:
            chunk = c.sock.recv(65536)
        except (BlockingIOError, InterruptedError):
            return
        except OSError:
            chunk = b""
        if not chunk:
            c.closed = True
            return
        n = len(chunk)
        if not c.inbuf and n >= 4 and struct.unpack_from(">I", chunk)[0] == n - 4 <= MAX_FRAME:
            frames = [chunk[4:]]  # exactly one complete frame (the usual case; saves 59 % of unframe)
        else:
            c.inbuf += chunk
            try:
                frames = unframe(c.inbuf)
            except FrameError as e:
                log.warning("connection %d: %s; dropping it", c.index, e)
                c.closed = True
                return
        for f in frames:
            text = f.decode("latin-1")
            if isinstance(c, _Agent) and c.key is not None and self._flat_frame(c, text):
                continue
            try:
                exprs = parse(text)
            except ValueError as e:
                log.warning("connection %d: malformed message (%s): %.80r", c.index, e, text)
                continue
            with self.lock:
                for e in exprs:
                    if not isinstance(e, list) or not e or not isinstance(e[0], str):
                        continue
                    try:
                        if isinstance(c, _Agent):
                            self._agent_command(c, e)
                        else:
                            self._trainer_command(e)
                    except Exception:  # noqa: BLE001 - never let one client crash the server
                        log.exception("connection %d: command %.80r failed", c.index, e)

    def _flat_frame(self, a: _Agent, text: str) -> bool:
        """Carry out a frame made only of flat commands ``(name [arg])``, the usual per-cycle
        message; False (and nothing done) for any other frame."""
        cmds = flat_commands(text, a.effector_index)
        if cmds is None:
            return False
        self._flat_apply(a, *cmds)
        return True

    def _flat_apply(self, a: _Agent, vels: list[tuple[int, float]],
                    others: list[tuple[str, str]], syn: bool) -> None:
        """The other commands in order, then the frame's hinge commands together (only
        set_velocity touches the targets and no command moves a joint, so that is the same as
        one by one)."""
        with self.lock:
            if syn:
                a.synced = True
            for name, arg in others:
                try:
                    self._agent_command(a, [name, arg] if arg else [name])
                except Exception:  # noqa: BLE001 - never let one client crash the server
                    log.exception("connection %d: command %.80r failed", a.index, name)
            if vels:
                self.world.set_velocities_at(a.key, vels)  # type: ignore[arg-type]

    def _remove_closed(self) -> None:
        for c in [a for a in self._agents if a.closed]:
            self._drop_agent(c, "disconnected")
        for m in [m for m in self._monitors if m.closed]:
            self._close(m)
            self._monitors.remove(m)
            self._encoders.pop(m.index, None)

    def _close(self, c: Client) -> None:
        try:
            self._sel.unregister(c.sock)
        except (KeyError, ValueError):
            pass
        try:
            c.sock.close()
        except OSError:
            pass
        c.closed = True

    def _drop_agent(self, a: _Agent, why: str) -> None:
        log.info("agent %d (%s %s) removed: %s", a.index, a.team, a.unum, why)
        self._close(a)
        if a in self._agents:
            self._agents.remove(a)
        if a.key is not None:
            with self.lock:
                self.world.remove_robot(a.key)
            a.key = None
            self._structure_changed = True
            self._roster += 1

    # ------------------------------------------------------------------ agent commands
    def _agent_command(self, a: _Agent, e: list[Sexp]) -> None:
        head = e[0]
        if a.key is not None and len(e) == 2 and head in a.effectors:
            arg = e[1]
            try:
                v = float(arg)  # type: ignore[arg-type]
            except (TypeError, ValueError):
                v = atof(arg)
            if math.isfinite(v):
                self.world.set_velocity(a.key, head, v)
            return
        if head == "syn":
            a.synced = True
        elif head == "scene":
            if a.key is not None or a.pending_scene is not None:
                return
            path = e[1] if len(e) > 1 and isinstance(e[1], str) else ""
            if path not in SCENE_FILES:
                log.warning("agent %d: unknown scene %r", a.index, path)
                return
            t = atof(e[2]) if len(e) > 2 else 0.0
            rtype = int(t) if math.isfinite(t) else -1
            if path.endswith("nao.rsg"):
                rtype = 0
            if rtype not in range(5):
                log.warning("agent %d: bad robot type %r, using 0", a.index, rtype)
                rtype = 0
            a.pending_scene = rtype
            self._pending = True
        elif a.key is None:
            return  # only the scene effector exists before the robot
        elif head == "init":
            un = find(e, "unum")
            tn = find(e, "teamname")
            unum = int(atof(un[1])) if un and len(un) > 1 and finite(atof(un[1])) else 0
            team = tn[1] if tn and len(tn) > 1 and isinstance(tn[1], str) else ""
            a.pending_init = (unum, team)
            self._pending = True
        elif head == "beam":
            if len(e) >= 4:
                x, y, r = atof(e[1]), atof(e[2]), atof(e[3])
                a.pending_beam = (x, y, r)
                self._pending = True
        elif head == "say":
            if len(e) > 1 and isinstance(e[1], str):
                self._say(a, e[1])

    def _say(self, a: _Agent, msg: str) -> None:
        if len(msg) > 20 or any(not (0x21 <= ord(ch) <= 0x7E) or ch in "()" for ch in msg):
            log.info("agent %d: say message discarded", a.index)
            return
        if a.key is None:
            return
        sp = self.world.torso_pose(a.key).pos
        gt = self.referee.game_time
        for b in self._agents:
            if b.key is None:
                continue
            if b is a or (b.unum == a.unum and b.team == a.team):
                b.hears = [h for h in b.hears if " self " not in h]
                b.hears.append(pc.hear_text(a.team or "", gt, None, msg))
                continue
            lp = self.world.torso_pose(b.key).pos
            d = sp - lp
            if float(np.hypot(d[0], d[1])) > 50.0:
                continue
            chan = "team" if (a.team is not None and a.team == b.team) else "opp"
            if b.credits[chan] < 2:
                continue
            b.credits[chan] -= 2
            if b.side == "right":
                d = -d
            ang = math.degrees(math.atan2(d[1], d[0]))
            b.hears.append(pc.hear_text(a.team or "", gt, ang, msg))

    # ------------------------------------------------------------------ trainer
    def _find(self, e: list[Sexp]) -> _Agent | None:
        un, tm = find(e, "unum"), find(e, "team")
        if not un or not tm or len(un) < 2 or len(tm) < 2:
            return None
        unum = int(atof(un[1])) if finite(atof(un[1])) else -1
        side = {"Left": "left", "Right": "right"}.get(str(tm[1]))
        for a in self._agents:
            if a.key is not None and a.unum == unum and a.side == side and side:
                return a
        return None

    def _trainer_command(self, e: list[Sexp]) -> None:
        head = e[0]
        w, ref = self.world, self.referee
        if head == "playMode" and len(e) > 1 and isinstance(e[1], str):
            if ref.set_mode(e[1]) and e[1] == "BeforeKickOff":
                w.set_ball((0.0, 0.0, BALL_RADIUS), (0.0, 0.0, 0.0))
        elif head == "kickOff" and len(e) > 1:
            ref.kick_off(str(e[1]), self.rng)
        elif head == "dropBall":
            log.info("Dropping ball.")
            ref.drop_ball()
        elif head == "ball":
            pos, vel = find(e, "pos"), find(e, "vel")
            with self.lock:
                if pos and len(pos) >= 4:
                    p = tuple(atof(v) for v in pos[1:4])
                    if finite(*p):
                        w.set_ball(pos=p)  # type: ignore[arg-type]
                if vel and len(vel) >= 4:
                    v = tuple(atof(x) for x in vel[1:4])
                    if finite(*v):
                        w.set_ball(vel=v)  # type: ignore[arg-type]
        elif head == "agent":
            a = self._find(e)
            if a is None or a.key is None:
                return
            pos, move = find(e, "pos"), find(e, "move")
            with self.lock:
                if pos and len(pos) >= 4:
                    p = tuple(atof(v) for v in pos[1:4])
                    if finite(*p):
                        w.place(a.key, p, None)  # type: ignore[arg-type]
                if move and len(move) >= 5:
                    p = tuple(atof(v) for v in move[1:4])
                    yaw = atof(move[4])
                    if finite(*p, yaw):
                        # move-angle = robot heading - 90 deg
                        w.place(a.key, p, math.radians(yaw + 90.0))  # type: ignore[arg-type]
        elif head == "time" and len(e) > 1:
            t = atof(e[1])
            if finite(t) and t >= 0:
                ref.game_time = t
        elif head == "score":
            le, ri = find(e, "left"), find(e, "right")
            if le and len(le) > 1:
                ref.score_left = int(atof(le[1]))
            if ri and len(ri) > 1:
                ref.score_right = int(atof(ri[1]))
        elif head == "reqfullstate":
            self._full_requested = True
        elif head == "kill":
            a = self._find(e)
            if a is not None:
                self._drop_agent(a, "killed by trainer")
        elif head == "repos":
            a = self._find(e)
            if a is not None and a.key is not None:
                bx = float(w.ball_pos()[0])
                x = -0.6 * (7 - a.unum) if a.side == "left" else 0.6 * (7 - a.unum)
                y = -10.5 if bx >= 0 else 10.5
                with self.lock:
                    w.place(a.key, (x, y, 1.0), None)
        elif head == "killsim":
            log.info("killsim received")
            self._killed = True
            self._stop.set()

    # ------------------------------------------------------------------ physics-step actions
    def _apply_pending(self) -> None:
        if not self._pending:
            return
        self._pending = False
        w = self.world
        for a in self._agents:
            if a.pending_scene is not None and a.key is None:
                a.rtype = a.pending_scene
                # upstream builds every robot at (0, -1, 1.5); overlapping robots would blow
                # up MuJoCo's contacts, so a robot built while that spot is taken moves on
                a.key = w.add_robot(a.rtype, w.free_spot((0.0, -1.0, 1.5)), math.pi / 2)
                self._roster += 1
                a.effectors = frozenset(j.effector for j in w.joints(a.key))
                a.effector_index = {j.effector: i for i, j in enumerate(w.joints(a.key))}
                lim = pc.CALIBRATION_ERROR
                a.offset = a.rng.uniform(-lim, lim, 3) if self.noise else np.zeros(3)
                self._structure_changed = True
            a.pending_scene = None
            if a.pending_init is not None and a.key is not None:
                self._init(a, *a.pending_init)
            a.pending_init = None
            if a.pending_beam is not None and a.key is not None and a.team is not None:
                self._beam(a, *a.pending_beam)
            a.pending_beam = None

    def _init(self, a: _Agent, unum: int, team: str) -> None:
        if a.team is not None:
            return
        w = self.world

        def refuse(why: str) -> None:
            log.warning("agent %d: init refused (%s): unum %r team %r", a.index, why, unum, team)
            w.place(a.key, (0.0, 0.0, 10.0), None)  # type: ignore[arg-type]

        if not team or any(not (0x21 <= ord(c) <= 0x7E) or c in "()" for c in team):
            return refuse("bad team name")
        if team not in self._teams:
            if len(self._teams) >= 2:
                return refuse("two teams already registered")
            self._teams.append(team)
        side = "left" if self._teams[0] == team else "right"
        taken = {b.unum for b in self._agents if b.team == team and b is not a}
        if unum == 0:
            free = [n for n in range(1, 12) if n not in taken]
            if not free:
                return refuse("team full")
            unum = free[0]
        if unum not in range(1, 12):
            return refuse("uniform number out of 1..11")
        if unum in taken:
            return refuse("uniform number taken")
        others: dict[int, int] = {}
        for b in self._agents:
            if b.team == team and b is not a:
                others[b.rtype] = others.get(b.rtype, 0) + 1
        why = type_rule(others, a.rtype)
        if why:
            return refuse(why)
        a.team, a.side, a.unum, a.report_unum = team, side, unum, True
        self._roster += 1
        pos, heading = start_spot(side, self._spots[side])
        self._spots[side] += 1
        w.place(a.key, pos, heading)  # type: ignore[arg-type]
        self._structure_changed = True
        log.info("agent %d is %s %d (%s)", a.index, team, unum, side)

    def _beam(self, a: _Agent, x: float, y: float, rot: float) -> None:
        if self.referee.play_mode not in BEAM_MODES or not finite(x, y, rot):
            return
        if self.noise:
            x += self.rng.uniform(-BEAM_NOISE_XY, BEAM_NOISE_XY)
            y += self.rng.uniform(-BEAM_NOISE_XY, BEAM_NOISE_XY)
            rot += self.rng.uniform(-BEAM_NOISE_ANGLE, BEAM_NOISE_ANGLE)
        pos, heading = beam_pose(a.side or "left", x, y, rot)
        self.world.place(a.key, pos, heading)  # type: ignore[arg-type]

    def _ball_touched(self) -> bool:
        return self.world.ball_touched()

    def _enforce_positions(self) -> None:
        """Carry out the kick-off position rule (:func:`referee.kickoff_offenders`): offenders go
        to x = -/+OFFSIDE_X, y kept."""
        mode = self.referee.play_mode
        if mode not in ("BeforeKickOff", "KickOff_Left", "KickOff_Right"):
            return
        agents, signs, ids, starts, rep = self._roster_parts()
        if not agents:
            return
        w = self.world
        bad = kickoff_offenders(mode, w.data.xpos[ids], signs, starts, rep)
        if not bad.any():
            return
        for a, sign, off in zip(agents, signs, bad, strict=True):
            if off:
                t = w.torso_pose(a.key).pos
                w.place(a.key, (sign * OFFSIDE_X, float(t[1]), float(t[2])), None)

    def _roster_parts(self) -> tuple[list[_Agent], list[float], np.ndarray, np.ndarray, np.ndarray]:
        """Robots on a team, their side signs (-1 left, +1 right), their parts' body ids, each
        robot's first part and the signs per part; cached per roster."""
        cached = self._sides
        if cached is None or cached[0] != self._roster:
            agents = [a for a in self._agents if a.key is not None and a.side is not None]
            signs = [-1.0 if a.side == "left" else 1.0 for a in agents]
            if agents:
                ids, counts, starts = self.world.parts_of(tuple(a.key for a in agents))  # type: ignore[misc]
                rep = np.repeat(signs, counts)
            else:
                ids, starts, rep = np.zeros(0, dtype=int), np.zeros(0, dtype=int), np.zeros(0)
            cached = self._sides = (self._roster, agents, signs, ids, starts, rep)
        return cached[1:]  # type: ignore[return-value]

    # ------------------------------------------------------------------ the cycle
    @staticmethod
    def _observer(a: _Agent) -> pc.Observer:
        """``a`` as a perceptor Observer (reused while key, type, team, side, unum hold)."""
        o = a.observer
        if (o is None or o.key != a.key or o.rtype != a.rtype or o.team != a.team
                or o.side != a.side or o.unum != a.unum):
            o = a.observer = pc.Observer(a.key, a.rtype, a.team, a.side, a.unum)  # type: ignore[arg-type]
        return o

    def _observers(self) -> list[pc.Observer]:
        return [self._observer(a) for a in self._agents if a.key is not None]

    def _build_percepts(self) -> None:
        ref = self.referee
        game = pc.GameInfo(ref.score_left, ref.score_right, ref.game_time, ref.play_mode)
        active = [a for a in self._agents if a.key is not None]
        obs_all = [self._observer(a) for a in active]
        # every vision of this cycle at once (each agent's rng is its own, so the order of
        # the draws per rng is unchanged)
        seeing = [(a, o) for a, o in zip(active, obs_all, strict=True)
                  if a.percepts_sent % pc.VISION_INTERVAL == 0]
        visions = dict(zip(
            [id(a) for a, _ in seeing],
            pc.see_many(self.world, [(o, a.offset, a.rng if self.noise else None)
                                     for a, o in seeing], obs_all), strict=True))
        texts = pc.percepts(self.world, [(o, a.report_unum, a.hears, visions.get(id(a)))
                                         for a, o in zip(active, obs_all, strict=True)],
                            game, self.world.time)
        for a in self._agents:
            a.percept = None
        for a, text in zip(active, texts, strict=True):
            a.percept = text
            a.report_unum = False
            a.hears = []
            cr = a.credits
            cr["team"] = min(2, cr["team"] + 1)
            cr["opp"] = min(2, cr["opp"] + 1)

    def _send_percepts(self) -> None:
        for a in self._agents:
            if a.percept is not None:
                a.queue(a.percept, skip_if_busy=not self.sync)
                a.percept = None
                a.percepts_sent += 1
                a.synced = False
                a.wait_since = None
            a.flush()
            if len(a.outbuf) > MAX_OUTBUF:
                a.closed = True

    def _needs_sync(self, a: _Agent) -> bool:
        if a.key is None:
            # deterministic start: wait for the scene of a fresh connection
            return a.pending_scene is None
        return a.percepts_sent >= SYNC_GRACE_PERCEPTS and not a.synced

    def _wait_for_sync(self) -> None:
        while not self._stop.is_set():
            self._remove_closed()
            waiting = [a for a in self._agents if self._needs_sync(a)]
            if not waiting:
                return
            now = time.monotonic()
            for a in waiting:
                if a.wait_since is None:
                    a.wait_since = now
                elif now - a.wait_since > self.sync_timeout:
                    a.closed = True
                    log.warning("agent %d (%s %s) sent no (syn) for %.1f s; dropping it",
                                a.index, a.team, a.unum, self.sync_timeout)
            pending = False
            for c in [*self._agents, *self._monitors]:
                c.flush()
                pending = pending or bool(c.outbuf)
            self._poll(0.001 if pending else 0.05)

    def _monitor_message(self) -> None:
        if not self._monitors:
            return
        ref = self.referee
        hdr = self._header_values()
        changed = "".join(f"({k} {v})" for k, v in hdr.items() if self._prev_header.get(k) != v)
        self._prev_header = hdr
        pred = f"((time {mon._g(round(ref.game_time, 2))}){changed})"
        full = self._full_requested or self._structure_changed
        ball, robots = self._views()
        for m in self._monitors:
            enc = self._encoders[m.index]
            scene = enc.full(ball, robots) if full else enc.update(ball, robots)
            m.queue(pred + scene)
            m.flush()
        self._full_requested = False
        self._structure_changed = False

    def _header_values(self) -> dict[str, object]:
        ref = self.referee
        hdr: dict[str, object] = {}
        if len(self._teams) > 0:
            hdr["team_left"] = self._teams[0]
        if len(self._teams) > 1:
            hdr["team_right"] = self._teams[1]
        hdr.update(half=ref.half, score_left=ref.score_left, score_right=ref.score_right,
                   play_mode=ref.play_mode_index)
        return hdr

    def _views(self) -> tuple[object, list[mon.RobotView]]:
        w = self.world
        ball = Pose(w.ball_pos(), np.eye(3))
        robots = [mon.RobotView(a.key, a.rtype, a.side, a.unum, w.body_poses(a.key))
                  for a in self._agents if a.key is not None]
        return ball, robots

    def _send_monitor_initial(self, m: Client) -> None:
        ref = self.referee
        t = self._teams
        hdr = mon.header(ref.game_time, t[0] if t else None, t[1] if len(t) > 1 else None,
                         ref.half, ref.score_left, ref.score_right, ref.play_mode_index)
        ball, robots = self._views()
        m.queue(hdr + self._encoders[m.index].full(ball, robots))
        m.flush()
        self._prev_header = self._header_values()

    def step_cycle(self) -> None:
        """Run one complete cycle (public for tests and benchmarks)."""
        self._poll(0.0)
        if self.sync:
            self._wait_for_sync()  # returns with the closed connections removed, unless stopped
        if not self.sync or self._stop.is_set():
            self._remove_closed()
        self._send_percepts()
        with self.lock:
            self._apply_pending()
            self.world.step()
            # the referee looks at touches only at a kick-off and at the ball only when it
            # plays (it keeps neither)
            ref = self.referee
            self._touch_ball = ref.play_mode in _KICKOFF_MODES and self._ball_touched()
            events = ref.update(self.world.ball_view(), self._touch_ball,
                                         any(a.key is not None for a in self._agents), CYCLE)
            for ev in events:
                if ev.kind == "reset_ball":
                    self.world.set_ball(ev.pos, (0.0, 0.0, 0.0))
            self._enforce_positions()
            if self._frames is not None:
                self._frames(self.world)
        self._build_percepts()
        self._cycle += 1
        if self._cycle % MONITOR_INTERVAL == 0 or self._structure_changed:
            self._monitor_message()

    def run(self) -> None:
        """Serve until ``stop()`` (or a trainer ``killsim``)."""
        next_tick = time.monotonic()
        try:
            while not self._stop.is_set():
                if self.sync and not self._agents:
                    self._poll(0.05)
                    for m in self._monitors:
                        m.flush()
                    self._remove_closed()
                    continue
                try:
                    self.step_cycle()
                except Exception:  # noqa: BLE001 - keep serving the other clients
                    log.exception("cycle %d failed", self._cycle)
                if self.realtime:
                    next_tick += CYCLE
                    while not self._stop.is_set():
                        delay = next_tick - time.monotonic()
                        if delay <= 0:
                            break
                        self._poll(min(delay, 0.005))
                    if time.monotonic() - next_tick > CYCLE:
                        next_tick = time.monotonic()  # overrun: run slower, never catch up
        finally:
            self.close()

    def stop(self) -> None:
        """Ask the loop to end (thread-safe)."""
        self._stop.set()

    def close(self) -> None:
        """Close every socket."""
        for c in [*self._agents, *self._monitors]:
            self._close(c)
        for s in (self.agent_sock, self.monitor_sock):
            try:
                self._sel.unregister(s)
            except (KeyError, ValueError):
                pass
            s.close()
        self._sel.close()
        self._agents.clear()
        self._monitors.clear()

    # ------------------------------------------------------------------ ground truth
    def snapshot(self) -> Snapshot:
        """Ground truth (thread-safe)."""
        with self.lock:
            w, ref = self.world, self.referee
            robots = []
            for a in list(self._agents):
                if a.key is None:
                    continue
                t = w.torso_pose(a.key)
                ang = np.degrees(w.joint_angles(a.key))
                robots.append(RobotTruth(
                    a.team, a.side, a.unum, a.rtype,
                    tuple(float(v) for v in t.pos),  # type: ignore[arg-type]
                    tuple(tuple(float(v) for v in row) for row in t.rot),
                    dict(zip(w.joint_names(a.key), (float(v) for v in ang), strict=True)),
                ))
            return Snapshot(w.time, ref.game_time, ref.play_mode,
                            (ref.score_left, ref.score_right),
                            tuple(float(v) for v in w.ball_pos()),  # type: ignore[arg-type]
                            tuple(robots))


class ServerHandle:
    """A server running in a background thread."""

    def __init__(self, server: Server) -> None:
        self.server = server
        self.agent_port = server.agent_port
        self.monitor_port = server.monitor_port
        self._thread = threading.Thread(target=server.run, name="mjsim", daemon=True)
        self._thread.start()

    def snapshot(self) -> Snapshot:
        """Ground truth of the world now."""
        return self.server.snapshot()

    @property
    def running(self) -> bool:
        """True while the server thread is alive."""
        return self._thread.is_alive()

    def stop(self, timeout: float = 5.0) -> None:
        """Stop the server and wait for its thread."""
        self.server.stop()
        self._thread.join(timeout)

    def __enter__(self) -> ServerHandle:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()


def start_server(*, sync: bool = True, agent_port: int = 0, monitor_port: int = 0,
                 seed: int = 0, realtime: bool | None = None, sync_timeout: float = 10.0,
                 noise: bool = True, host: str = "127.0.0.1",
                 physics: Physics | None = None) -> ServerHandle:
    """Start a server in a background thread; port 0 picks a free port.

    Returns a handle with ``.agent_port``, ``.monitor_port``, ``.snapshot()`` and ``.stop()``.
    """
    srv = Server(sync=sync, agent_port=agent_port, monitor_port=monitor_port, seed=seed,
                 realtime=realtime, sync_timeout=sync_timeout, noise=noise, host=host,
                 physics=physics)
    return ServerHandle(srv)
