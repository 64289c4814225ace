"""Run evaluation jobs: each one a subprocess given a candidate settings file, answering one JSON line.

A job never raises: a crash, a hang past its timeout, a non-zero exit without JSON or a last line
that is not a JSON object gives :class:`JobResult` with ``ok`` False and the reason, and the task
gives that candidate its penalty. Jobs run in a local thread pool (each waits on its own
simulator process) or, with Ray, as remote tasks on a cluster; the settings file travels as text
so that cluster machines need no shared disk.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass
from typing import Any

from agent.errors import AgentError

CONFIG_ARG = "{config}"  # placeholder in a job's argv for the candidate settings file
DEFAULT_TIMEOUT = 300.0
_LIVE: set[subprocess.Popen[str]] = set()  # running jobs of this process, for kill_running()
_LIVE_LOCK = threading.Lock()


@dataclass(frozen=True, slots=True)
class Job:
    """One evaluation run: ``argv`` (``{config}`` stands for the candidate's file) and its timeout."""

    argv: tuple[str, ...]
    timeout: float = DEFAULT_TIMEOUT
    label: str = ""


@dataclass(frozen=True, slots=True)
class JobResult:
    """What a job answered: its last stdout line as a JSON object, or why there is none."""

    ok: bool
    data: dict[str, Any] | None
    error: str | None
    seconds: float
    exit_code: int | None = None


def _last_json(stdout: str) -> dict[str, Any] | None:
    for line in reversed(stdout.strip().splitlines()):
        line = line.strip()
        if line:
            try:
                v = json.loads(line)
            except json.JSONDecodeError:
                return None
            return v if isinstance(v, dict) else None
    return None


def run_job(job: Job, config_text: str) -> JobResult:
    """Write the candidate's settings to a temporary file and run the job on it (never raises).

    The job runs in its own process group, so that a timeout also ends the simulator it started."""
    t0 = time.monotonic()
    fd, path = tempfile.mkstemp(prefix="nao3d-candidate-", suffix=".toml")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(config_text)
        argv = [sys.executable if a == "{python}" else path if a == CONFIG_ARG else a for a in job.argv]
        try:
            proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                    start_new_session=True)
        except OSError as e:
            return JobResult(False, None, f"cannot start {argv[0]}: {e}", time.monotonic() - t0)
        with _LIVE_LOCK:
            _LIVE.add(proc)
        try:
            out, err = proc.communicate(timeout=job.timeout)
        except subprocess.TimeoutExpired:
            _kill_group(proc)
            return JobResult(False, None, f"timed out after {job.timeout:g} s", time.monotonic() - t0)
        finally:
            with _LIVE_LOCK:
                _LIVE.discard(proc)
        data = _last_json(out)
        if data is None:
            tail = (err.strip().splitlines() or ["no output"])[-1][:300]
            return JobResult(False, None, f"exit {proc.returncode}, no JSON answer: {tail}",
                             time.monotonic() - t0, proc.returncode)
        return JobResult(True, data, None, time.monotonic() - t0, proc.returncode)
    finally:
        os.unlink(path)


def _end_group(proc: subprocess.Popen[str]) -> None:
    """End a job and everything it started (its process group): TERM, then KILL."""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            break
        try:
            proc.wait(timeout=5)
            break
        except subprocess.TimeoutExpired:
            continue


def _kill_group(proc: subprocess.Popen[str]) -> None:
    """End a hung job's process group and collect what it printed."""
    _end_group(proc)
    proc.communicate()


def kill_running() -> None:
    """End every job this process is running (and their simulators): on Ctrl-C or an error."""
    with _LIVE_LOCK:
        procs = list(_LIVE)
    for proc in procs:
        _end_group(proc)


Runner = Callable[[Sequence[tuple[Job, str]], Callable[[int, JobResult], None]], list[JobResult]]


class LocalPool:
    """Up to ``workers`` jobs at a time on this machine (threads, each waiting on its subprocess)."""

    def __init__(self, workers: int) -> None:
        if workers < 1:
            raise ValueError(f"--workers must be at least 1, got {workers}")
        self.workers = workers
        self._pool = ThreadPoolExecutor(max_workers=workers)

    def run(self, jobs: Sequence[tuple[Job, str]], done: Callable[[int, JobResult], None]) -> list[JobResult]:
        """Run every (job, settings text); ``done(i, result)`` as each finishes; results in order."""
        futures = {self._pool.submit(run_job, j, text): i for i, (j, text) in enumerate(jobs)}
        results: list[JobResult | None] = [None] * len(jobs)
        for fut in as_completed(futures):
            i = futures[fut]
            results[i] = fut.result()
            done(i, results[i])  # type: ignore[arg-type]
        return results  # type: ignore[return-value]

    def close(self) -> None:
        self._pool.shutdown(wait=True)

    def cancel(self) -> None:
        """Stop now: end the running jobs, drop the queued ones."""
        self._pool.shutdown(wait=False, cancel_futures=True)
        kill_running()


class RayPool:
    """The jobs as Ray tasks (``address``: a cluster's, ``"auto"``, or ``"local"`` to start a
    private one-machine Ray with ``workers`` CPUs); Ray schedules them on the cluster's CPUs."""

    def __init__(self, address: str, workers: int) -> None:
        try:
            import ray
        except ImportError as e:
            raise OptimiseDependencyError("--ray needs Ray: pip install -e '.[optimize]'") from e
        self.ray = ray
        if not ray.is_initialized():
            if address == "local":
                ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False,
                         configure_logging=False)
            else:
                ray.init(address=address, log_to_driver=False)
        self._remote = ray.remote(num_cpus=1, max_retries=0)(run_job)
        self.workers = workers

    def run(self, jobs: Sequence[tuple[Job, str]], done: Callable[[int, JobResult], None]) -> list[JobResult]:
        """As :meth:`LocalPool.run`; a task lost with its node counts as a failed job."""
        ray = self.ray
        refs = {self._remote.remote(j, text): i for i, (j, text) in enumerate(jobs)}
        results: list[JobResult | None] = [None] * len(jobs)
        pending = list(refs)
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            for ref in ready:
                i = refs[ref]
                try:
                    results[i] = ray.get(ref)
                except Exception as e:  # noqa: BLE001 - a lost worker must not end the run
                    results[i] = JobResult(False, None, f"ray task failed: {type(e).__name__}: {e}", 0.0)
                done(i, results[i])  # type: ignore[arg-type]
        return results  # type: ignore[return-value]

    def close(self) -> None:
        """Leave a cluster we joined running; shut down the private local one."""
        self.ray.shutdown()

    def cancel(self) -> None:
        """Stop now: Ray ends this driver's tasks (and their processes) when it disconnects."""
        self.ray.shutdown()


class OptimiseDependencyError(AgentError, ImportError):
    """An optional dependency of ``nao3d optimize`` (cma, ray) is not installed."""
