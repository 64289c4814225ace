"""compose.yaml: a headless 2 v 2 match of the agent image against the rcssserver3d image.

Marker ``container`` (not in the default run; a 20 s match takes about a minute of wall time):

    python -m pytest -q -m container tests/rcss/test_compose.py

Needs podman, podman-compose (``pip install "podman-compose==1.6.*"``) and both images, built
as the README says (``localhost/rcssserver3d:0.7.3`` from the Dockerfile, ``localhost/nao3d:latest``
from docker/agent.Dockerfile); skips with the reason otherwise. The services use host
networking, so the test picks free ports (NAO3D_AGENT_PORT / NAO3D_MONITOR_PORT).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path
from typing import Any

import pytest

from agent.comm.rcss_local import free_port

ROOT = Path(__file__).resolve().parents[2]
IMAGES = ("localhost/rcssserver3d:0.7.3", "localhost/nao3d:latest")
SECONDS = 20
PLAYERS = 2

pytestmark = pytest.mark.container


def _compose() -> list[str]:
    if shutil.which("podman") is None:
        pytest.skip("podman is not installed")
    exe = shutil.which("podman-compose")
    if exe is None:
        pytest.skip('podman-compose is not installed (pip install "podman-compose==1.6.*")')
    for image in IMAGES:
        if subprocess.run(["podman", "image", "exists", image], timeout=60).returncode != 0:
            pytest.skip(f"no image {image}: build it as the README's 'In containers' says")
    return [exe, "-f", str(ROOT / "compose.yaml"), "-p", f"nao3d-test-{os.getpid()}"]


def _result(stdout: str) -> dict[str, Any]:
    """The match's JSON line (podman-compose prefixes each log line with the service's name)."""
    for line in reversed(stdout.splitlines()):
        i = line.find('{"score"')
        if i >= 0:
            return json.loads(line[i:])
    raise AssertionError(f"no JSON result in the output:\n{stdout[-3000:]}")


def test_compose_match_against_rcssserver3d() -> None:
    compose = _compose()
    env = {**os.environ, "NAO3D_AGENT_PORT": str(free_port()), "NAO3D_MONITOR_PORT": str(free_port()),
           "NAO3D_SECONDS": str(SECONDS), "NAO3D_PLAYERS": str(PLAYERS)}
    try:
        up = subprocess.run([*compose, "up", "--abort-on-container-exit", "--exit-code-from", "match"],
                            capture_output=True, text=True, timeout=600, env=env, cwd=ROOT)
        out = up.stdout + up.stderr
        assert up.returncode == 0, f"compose up exited with {up.returncode}:\n{out[-4000:]}"
        doc = _result(up.stdout)
        print(f"\ncompose match: score {doc['score']}, ball moved {doc['ball_moved']} m "
              f"(farthest {doc['ball_travel']} m), {doc['seconds']} s on {doc['server']}")
        assert doc["seconds"] >= SECONDS - 0.5
        assert doc["server"].startswith("server 127.0.0.1:")
        assert len(doc["score"]) == 2 and all(isinstance(g, int) and g >= 0 for g in doc["score"])
        assert len(doc["agents"]) == 2 * PLAYERS
        for a in doc["agents"]:
            assert a["error"] is None, a
            assert a["cycles"] > SECONDS / 0.02 * 0.9, a  # 50 cycles per simulated second
        assert doc["ball_travel"] > 0.05, "nobody moved the ball"
        # the server container ended with the match (--abort-on-container-exit)
        assert "rcssserver3d exited with" in out or "exited with code" in out, out[-2000:]
    finally:
        subprocess.run([*compose, "down", "-t", "10"], capture_output=True, timeout=120, env=env, cwd=ROOT)
