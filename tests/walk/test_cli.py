"""The ``nao3d walk`` command line: embedded default, --server, --json, --plot and bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from agent.cli import main
from agent.scenarios.walk import WalkSpec, start_position
from agent.settings import load_settings

from ..servers import ServerUnderTest


def test_embedded_walk_json_last_line(tmp_path: Path) -> None:
    """The main job: no --server starts the embedded simulator, walks, stops it."""
    png = tmp_path / "walk.png"
    out = subprocess.run(
        [sys.executable, "-m", "agent.cli", "walk", "sideways", "--json", "--plot", str(png)],
        capture_output=True, text=True, timeout=300,
    )
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout.strip().splitlines()[-1])
    assert set(doc) == {"planned", "measured", "fell", "seconds", "walk_seconds", "server"}
    assert 0 < doc["walk_seconds"] < doc["seconds"]
    assert doc["server"] == "embedded" and doc["fell"] is False
    assert doc["planned"]["dy"] == pytest.approx(0.1, abs=1e-3)
    assert abs(doc["measured"]["dy"] - doc["planned"]["dy"]) < 0.02
    assert abs(doc["measured"]["dyaw"] - doc["planned"]["dyaw"]) < 3.0
    assert "step 1:" in out.stderr  # progress goes to stderr with --json
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_server_flag_and_prose_output(server: ServerUnderTest, capsys: pytest.CaptureFixture[str]) -> None:
    host, port, mport = server.addr
    rc = main(["walk", "--vx", "0.2", "--seconds", "2", "--server", f"{host}:{port}",
               "--monitor-port", str(mport)])
    text = capsys.readouterr().out
    assert rc == 0, text
    assert "planned :" in text and "measured:" in text and "step 2:" in text
    moved = float(text.split("measured: dx")[1].split()[0])
    assert moved > 0.2  # 2 s at 0.2 m/s plus the ramps


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["walk"], "give a walk"),
        (["walk", "forward", "--vx", "0.1"], "drop the walk name"),
        (["walk", "--vx", "0.1", "--server", "nohost"], "HOST:PORT"),
        (["walk", "--vx", "9"], "vx"),
        (["walk", "forward", "--pitch", "80"], "pitch"),
        (["walk", "forward", "--seconds", "-1"], "--seconds"),
    ],
)
def test_bad_arguments_exit_nonzero_with_one_line(argv: list[str], message: str,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) != 0
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err, err


def test_bad_config_file_names_file_and_key(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cfg = tmp_path / "bad.toml"
    cfg.write_text("[gait]\nstep_height = 1.0\n")
    assert main(["walk", "forward", "--config", str(cfg)]) != 0
    err = capsys.readouterr().err
    assert "bad.toml" in err and "gait.step_height" in err and "[0.0, 0.08]" in err


def test_unreachable_server_is_a_clean_error(capsys: pytest.CaptureFixture[str]) -> None:
    import socket

    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()  # nothing listens there now
    assert main(["walk", "forward", "--server", f"127.0.0.1:{port}", "--monitor-port", str(port)]) != 0
    err = capsys.readouterr().err.strip()
    assert err.startswith("nao3d: error:") and len(err.splitlines()) == 1


def test_start_flag_is_the_beam_pose(capsys: pytest.CaptureFixture[str]) -> None:
    """--start X,Y,YAW beams there; PlayOn only when the walk could reach the centre line's margin."""
    robot = load_settings(0).section("robot")
    assert start_position(WalkSpec(vx=0.5, seconds=4.0, start=(-13.0, 4.0, 0.5)), robot) == (-13.0, 4.0, 0.5, False)
    assert start_position(WalkSpec(vx=0.5, seconds=30.0, start=(-13.0, 4.0, 0.0)), robot)[3] is True
    for bad in ("--start=1,2", "--start=-20,0,0", "--start=a,b,c"):
        with pytest.raises(SystemExit):
            main(["walk", "--vx", "0.2", bad])
        assert "--start" in capsys.readouterr().err
