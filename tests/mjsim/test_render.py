"""Optional offscreen PNG frames (skipped without a GL backend)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

from mjsim.render import write_png

SCRIPT = """
import sys
from mjsim.render import FrameWriter
from mjsim.world import World
w = World()
w.add_robot(0, (-2.0, 0.0, 0.4), 0.0)
fw = FrameWriter(sys.argv[1], every=5, size=(60, 80))
for _ in range(12):
    w.step()
    fw(w)
print("enabled" if fw.enabled else "disabled")
"""


def test_frames_are_written_as_png(tmp_path: Path) -> None:
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    out = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path)], capture_output=True,
                         text=True, env=env, timeout=120)
    if "enabled" not in out.stdout:
        pytest.skip(f"no GL backend for offscreen rendering: {out.stderr[-300:]}")
    files = sorted(tmp_path.glob("frame_*.png"))
    assert [f.name for f in files] == ["frame_000000.png", "frame_000001.png", "frame_000002.png"]
    assert files[0].read_bytes().startswith(b"\x89PNG\r\n\x1a\n")


def test_write_png_round_trip(tmp_path: Path) -> None:
    """The PNG writer (no GL needed): the pixels read back are the ones written."""
    rgb = np.arange(4 * 6 * 3, dtype=np.uint8).reshape(4, 6, 3) * 3
    write_png(tmp_path / "x.png", rgb)
    assert (tmp_path / "x.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    back = matplotlib.image.imread(tmp_path / "x.png")
    assert back.shape[:2] == (4, 6)
    np.testing.assert_array_equal(np.round(back[..., :3] * 255).astype(np.uint8), rgb)
