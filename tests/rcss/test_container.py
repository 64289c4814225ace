"""The Dockerfile: build the rcssserver3d image with podman, walk an agent against the container.

Marker ``container`` (not in the default run: the first build compiles SimSpark, tens of
minutes; a rerun uses podman's layer cache and takes seconds):

    RCSS_SRC=/path/to/SimSpark python -m pytest -q -m container tests/rcss/test_container.py

Skips with the reason without podman or without a source tree (``RCSS_SRC``: a SimSpark tree
with spark/ and rcssserver3d/, given to the build as the named context ``simspark``).
``RCSS_BUILD_JOBS=N`` is passed as the build argument ``JOBS`` (compile jobs; a build argument is
part of the layer cache key, so pass the same value as an earlier build to reuse its layers).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from agent.comm.rcss_local import free_port

ROOT = Path(__file__).resolve().parents[2]
IMAGE = "localhost/nao3d-rcssserver3d:test"

pytestmark = pytest.mark.container


def _source() -> Path:
    src = os.environ.get("RCSS_SRC")
    if not src:
        pytest.skip("no SimSpark source: set RCSS_SRC to a tree with spark/ and rcssserver3d/")
    p = Path(src)
    if not (p / "spark" / "CMakeLists.txt").is_file() or not (p / "rcssserver3d" / "CMakeLists.txt").is_file():
        pytest.skip(f"RCSS_SRC={src} is not a SimSpark source tree (spark/, rcssserver3d/)")
    return p


def _podman(*args: str, timeout: float = 120.0, check: bool = True) -> subprocess.CompletedProcess[str]:
    out = subprocess.run(["podman", *args], capture_output=True, text=True, timeout=timeout)
    if check and out.returncode != 0:
        raise AssertionError(f"podman {' '.join(args[:2])} failed ({out.returncode}):\n{out.stderr[-3000:]}")
    return out


@pytest.fixture(scope="module")
def image() -> str:
    """The image, built from the local source tree (cached layers after the first build)."""
    if shutil.which("podman") is None:
        pytest.skip("podman is not installed")
    src = _source()
    jobs = os.environ.get("RCSS_BUILD_JOBS")
    _podman("build", "-t", IMAGE, "--build-arg", "SIMSPARK_SOURCE=local",
            *(["--build-arg", f"JOBS={jobs}"] if jobs else []),
            "--build-context", f"simspark={src}", str(ROOT), timeout=4 * 3600)
    return IMAGE


def _wait_ready(cid: str, timeout: float = 60.0) -> str:
    """The container's log once the server listens (it has registered its agent control)."""
    deadline = time.monotonic() + timeout
    logs = ""
    while time.monotonic() < deadline:
        out = _podman("logs", cid, check=False)
        logs = out.stdout + out.stderr
        state = _podman("inspect", "--format", "{{.State.Running}}", cid, check=False).stdout.strip()
        if state != "true":
            raise AssertionError(f"the container stopped during start-up:\n{logs[-3000:]}")
        if "rcss-entrypoint:" in logs and "SimControlNode 'AgentControl' registered" in logs:
            return logs
        time.sleep(0.5)
    raise AssertionError(f"the server did not come up within {timeout:.0f} s:\n{logs[-3000:]}")


def test_walk_against_the_container_and_sigterm_stops_it(image: str) -> None:
    aport, mport = free_port(), free_port()
    run = _podman("run", "-d", "-e", "SYNC=1", "-p", f"127.0.0.1:{aport}:3100", "-p", f"127.0.0.1:{mport}:3200",
                  image)
    cid = run.stdout.strip()
    try:
        logs = _wait_ready(cid)
        assert "sync mode, agents on 0.0.0.0:3100" in logs
        walk = subprocess.run(
            [sys.executable, "-m", "agent.cli", "walk", "forward", "--server", f"127.0.0.1:{aport}",
             "--monitor-port", str(mport), "--json"],
            capture_output=True, text=True, timeout=300, cwd=ROOT,
        )
        assert walk.returncode == 0, walk.stderr[-3000:]
        doc = json.loads(walk.stdout.strip().splitlines()[-1])
        print(f"\nwalk forward against the container: {doc}")
        assert doc["fell"] is False and doc["measured"] is not None
        assert abs(doc["measured"]["dx"] - doc["planned"]["dx"]) < 0.02
        assert abs(doc["measured"]["dy"] - doc["planned"]["dy"]) < 0.02
        # SIGTERM (tini → entrypoint → SIGINT to the server) ends it cleanly with 0, not by
        # podman's SIGKILL after the 10 s grace period (137)
        _podman("stop", "-t", "10", cid, timeout=60)
        code = _podman("inspect", "--format", "{{.State.ExitCode}}", cid).stdout.strip()
        out = _podman("logs", cid, check=False)
        assert code == "0", f"exit code {code} after SIGTERM (137: it ignored SIGTERM and was killed)"
        assert "rcssserver3d exited with 0" in out.stdout + out.stderr
    finally:
        _podman("rm", "-f", cid, check=False)
