"""What a candidate is scored on: a task turns candidate values into jobs and their answers into a cost.

CMA-ES minimises, so every cost is "lower is better"; each task has a ``penalty`` for a failed
job (crash, hang, no JSON) that is worse than any cost a finished job can give, so a broken
candidate never wins and never stops the run. Tasks run the real trials in their own processes:
``nao3d walk ... --json`` (the walk starts the embedded simulator itself, or joins ``--server``)
and the get-up trials of ``nao3d getup``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from agent.optimise.evaluate import CONFIG_ARG, Job, JobResult
from agent.optimise.params import ParamSpace, current_value
from agent.optimise.with_server import rcss_available
from agent.scenarios.getup import GETUP_MAX_SECONDS


class ServerSpecError(ValueError):
    """``--server`` is neither embedded, rcssserver3d nor HOST:PORT."""


@dataclass(frozen=True, slots=True)
class ServerSpec:
    """Where each evaluation runs: ``embedded`` (one mjsim per job, started by the job),
    ``rcssserver3d`` (one local rcssserver3d per job) or ``external`` (``host:port``, one at a time)."""

    kind: str = "embedded"
    host: str = ""
    port: int = 0
    monitor_port: int | None = None  # external: default from the settings ([server] monitor_port)

    @staticmethod
    def parse(text: str) -> ServerSpec:
        if text in ("embedded", "rcssserver3d"):
            return ServerSpec(text)
        host, sep, port = text.rpartition(":")
        if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
            raise ServerSpecError(f"--server must be embedded, rcssserver3d or HOST:PORT, got {text!r}")
        return ServerSpec("external", host, int(port))

    def walk_args(self) -> list[str]:
        """Arguments of ``nao3d walk`` (and the get-up trial) that pick this server (none for
        rcssserver3d: :meth:`wrap` appends them once its server is up)."""
        if self.kind == "external":
            mon = [] if self.monitor_port is None else ["--monitor-port", str(self.monitor_port)]
            return ["--server", f"{self.host}:{self.port}", *mon]
        return []

    def check(self) -> None:
        """Refuse a server this installation cannot provide, before any run starts."""
        if self.kind == "rcssserver3d" and not rcss_available():
            raise ServerSpecError(
                "--server rcssserver3d starts a local rcssserver3d per evaluation, and none is installed "
                "(RCSS_BIN, PATH, /opt/rcssserver3d: scripts/install-rcssserver3d.sh); or run a server and give "
                "--server HOST:PORT")

    def wrap(self, argv: tuple[str, ...]) -> tuple[str, ...]:
        """A job's command line for this server: rcssserver3d jobs run under
        :mod:`agent.optimise.with_server`, which starts their own server first."""
        if self.kind == "rcssserver3d":
            return ("{python}", "-m", "agent.optimise.with_server", "--", *argv)
        return argv

    @property
    def shared(self) -> bool:
        """One server for every job: jobs must run one at a time."""
        return self.kind == "external"


@dataclass(frozen=True)
class Task:
    """``jobs(values, seed)`` → the runs scoring one candidate; ``score(results)`` → its cost."""

    name: str
    jobs: Callable[[Mapping[str, float], int], list[Job]]
    score: Callable[[Sequence[JobResult]], float]
    penalty: float
    about: str = ""
    options: dict[str, float] = field(default_factory=dict)


def _walk_argv(server: ServerSpec, robot_type: int, *args: str) -> tuple[str, ...]:
    return server.wrap(("{python}", "-m", "agent.cli", "walk", *args, "--type", str(robot_type),
                        "--config", CONFIG_ARG, "--json", *server.walk_args()))


#: walk-speed starts: deep in the own half, on both sides of the ball's line (x, y m; heading deg)
WALK_STARTS = ((-13.0, -4.0, 0.0), (-13.0, 4.0, 0.0), (-12.0, 0.0, 0.0))
WALK_FELL = 1.0  # a fall costs at least this (more the earlier it comes); standing runs cost -speed
WALK_FAILED = 2.0


def walk_speed(space: ParamSpace, server: ServerSpec, seconds: float = 20.0, runs: int = 2,
               vx: float | None = None, timeout: float | None = None) -> Task:
    """Forward distance in ``seconds`` of walking at the candidate's ``omni.vx_max`` (or ``vx``),
    over ``runs`` start positions and simulator seeds; cost = −mean speed (m/s), a fall
    ``1 − fraction of the time walked``, a failed run :data:`WALK_FAILED`."""
    if not 1 <= runs <= len(WALK_STARTS):
        raise ValueError(f"walk-speed runs must be in [1, {len(WALK_STARTS)}], got {runs}")
    from_settings = current_value("omni.vx_max", space.robot_type)
    limit = timeout or 60.0 + 6.0 * seconds

    def jobs(values: Mapping[str, float], seed: int) -> list[Job]:
        speed = vx if vx is not None else float(values.get("omni.vx_max", from_settings))
        return [Job(_walk_argv(server, space.robot_type, "--vx", f"{speed:.6g}", "--seconds", f"{seconds:g}",
                               "--start=" + ",".join(f"{v:g}" for v in WALK_STARTS[i]), "--seed", str(seed + i)),
                    limit, f"walk {speed:.3g} m/s from {WALK_STARTS[i][:2]}") for i in range(runs)]

    def score(results: Sequence[JobResult]) -> float:
        costs = []
        for r in results:
            d = r.data or {}
            m = d.get("measured")
            if not r.ok or "fell" not in d:
                costs.append(WALK_FAILED)
            elif d["fell"] or not isinstance(m, dict):
                costs.append(WALK_FELL + 1.0 - min(1.0, float(d.get("walk_seconds", 0.0)) / seconds))
            else:
                costs.append(-float(m["dx"]) / seconds)
        return sum(costs) / len(costs)

    return Task("walk-speed", jobs, score, WALK_FAILED, "−mean forward speed over the runs (m/s)",
                {"seconds": seconds, "runs": runs})


PAPER_WALKS = tuple((w, p) for p in (0.0, 20.0) for w in ("forward", "sideways", "turn"))
PAPER_FELL = 50.0  # cm + deg equivalent of a fall
PAPER_FAILED = 100.0


def paper_walks(space: ParamSpace, server: ServerSpec, timeout: float = 240.0) -> Task:
    """The paper's six walks (forward, sideways, turn at η = 0° and 20°); cost = mean end-pose error,
    position in cm plus yaw in degrees, a fall :data:`PAPER_FELL`, a failed run :data:`PAPER_FAILED`."""

    def jobs(values: Mapping[str, float], seed: int) -> list[Job]:
        return [Job(_walk_argv(server, space.robot_type, w, "--pitch", f"{p:g}", "--seed", str(seed + i)),
                    timeout, f"{w} at {p:g} deg") for i, (w, p) in enumerate(PAPER_WALKS)]

    def score(results: Sequence[JobResult]) -> float:
        costs = []
        for r in results:
            d = r.data or {}
            if not r.ok or "fell" not in d:
                costs.append(PAPER_FAILED)
            elif d["fell"] or not isinstance(d.get("measured"), dict):
                costs.append(PAPER_FELL)
            else:
                m, p = d["measured"], d["planned"]
                cm = 100.0 * math.hypot(m["dx"] - p["dx"], m["dy"] - p["dy"])
                deg = abs(math.remainder(m["dyaw"] - p["dyaw"], 360.0))
                costs.append(cm + deg)
        return sum(costs) / len(costs)

    return Task("paper-walks", jobs, score, PAPER_FAILED, "mean end-pose error of the six walks (cm + deg)")


GETUP_FAILED = 3.0


def getup(space: ParamSpace, server: ServerSpec, trials: int = 1, timeout: float = 180.0) -> Task:
    """Get up from the front and from the back (``nao3d getup SIDE --trials N``: each trial from
    another fall); cost per trial = time / GETUP_MAX_SECONDS if it stood, 2 if not, 3 if the run failed."""

    def jobs(values: Mapping[str, float], seed: int) -> list[Job]:
        return [Job(server.wrap(("{python}", "-m", "agent.cli", "getup", side, "--trials", str(trials), "--type",
                                 str(space.robot_type), "--config", CONFIG_ARG, "--seed", str(seed + j),
                                 "--json", *server.walk_args())),
                    timeout * trials, f"get up from the {side}")
                for j, side in enumerate(("front", "back"))]

    def score(results: Sequence[JobResult]) -> float:
        costs = []
        for r in results:
            d = r.data or {}
            seconds = d.get("seconds")
            if not r.ok or not isinstance(seconds, list) or len(seconds) != trials:
                costs += [GETUP_FAILED] * trials
            else:
                costs += [2.0 if s is None else float(s) / GETUP_MAX_SECONDS for s in seconds]
        return sum(costs) / len(costs)

    return Task("getup", jobs, score, GETUP_FAILED, "mean get-up time / 40 s, 2 for a failure")


ANALYTIC = Path(__file__).with_name("analytic.py")


def analytic(space: ParamSpace, crash_above: float | None = None, hang_above: float | None = None,
             timeout: float = 30.0) -> Task:
    """A smoke test of the machinery: a quadratic bowl (minimum 0 at 30 % of every range) computed
    in a subprocess from the candidate's file; the first coordinate above ``crash_above``
    aborts the process, above ``hang_above`` it hangs (to test penalties and timeouts)."""
    bowl = ";".join(f"{p.name}={p.lo + 0.3 * (p.hi - p.lo)!r}:{p.hi - p.lo!r}" for p in space.params)
    extra: list[str] = []
    first = space.params[0]
    for flag, u in (("--crash-above", crash_above), ("--hang-above", hang_above)):
        if u is not None:
            extra += [flag, f"{first.name}={first.lo + u * (first.hi - first.lo)!r}"]

    def jobs(values: Mapping[str, float], seed: int) -> list[Job]:
        # run as a file, not with -m: it needs only the standard library, and skipping the package's
        # imports makes a job ~0.1 s instead of ~0.8 s (the tests run dozens)
        return [Job(("{python}", str(ANALYTIC), CONFIG_ARG, bowl, *extra), timeout, "bowl")]

    def score(results: Sequence[JobResult]) -> float:
        r = results[0]
        if not r.ok or not isinstance((r.data or {}).get("value"), int | float):
            return 1e3
        return float(r.data["value"])  # type: ignore[index]

    return Task("analytic", jobs, score, 1e3, "quadratic bowl (machinery test)")


TASKS = ("walk-speed", "paper-walks", "getup", "analytic")


def make_task(name: str, space: ParamSpace, server: ServerSpec, seconds: float | None = None,
              runs: int | None = None) -> Task:
    """The task ``name`` of :data:`TASKS` (``seconds``/``runs``: walk-speed's walk time and runs)."""
    if name == "walk-speed":
        return walk_speed(space, server, seconds if seconds is not None else 20.0, runs if runs is not None else 2)
    if name == "paper-walks":
        return paper_walks(space, server)
    if name == "getup":
        return getup(space, server, runs if runs is not None else 1)
    if name == "analytic":
        return analytic(space)
    raise ValueError(f"unknown task {name!r} (tasks: {', '.join(TASKS)})")
