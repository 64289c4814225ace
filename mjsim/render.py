"""Optional offscreen rendering of the world to PNG files (needs a GL backend, e.g.
``MUJOCO_GL=egl``); failures disable rendering with one log line instead of stopping."""

from __future__ import annotations

import logging
import os
from pathlib import Path

import mujoco
import numpy as np

from mjsim.world import World

log = logging.getLogger("mjsim")


def write_png(path: Path, rgb: np.ndarray) -> None:
    """Write an 8-bit RGB image (h x w x 3) as PNG (matplotlib; imported here because it takes
    0.7 s, which every simulator start would pay for frames that are rarely wanted)."""
    import matplotlib.image

    matplotlib.image.imsave(path, rgb, format="png")


class FrameWriter:
    """Renders every ``every``-th call to ``directory/frame_NNNNNN.png``."""

    def __init__(self, directory: str | os.PathLike[str], every: int = 25,
                 size: tuple[int, int] = (480, 640)) -> None:
        self.dir = Path(directory)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.every = max(1, every)
        self.size = size
        self._renderer: mujoco.Renderer | None = None
        self._model: mujoco.MjModel | None = None
        self._count = 0
        self._frame = 0
        self.enabled = True

    def __call__(self, world: World) -> None:
        """Maybe render the current state."""
        if not self.enabled:
            return
        self._count += 1
        if (self._count - 1) % self.every:
            return
        try:
            if self._model is not world.model:
                if self._renderer is not None:
                    self._renderer.close()
                h, w = self.size
                self._renderer = mujoco.Renderer(world.model, h, w)
                self._model = world.model
            cam = mujoco.MjvCamera()
            keys = world.robot_keys()
            cam.lookat[:] = world.torso_pose(keys[0]).pos if keys else world.ball_pos()
            cam.distance, cam.elevation, cam.azimuth = 3.0, -20.0, 135.0
            assert self._renderer is not None
            self._renderer.update_scene(world.data, camera=cam)
            write_png(self.dir / f"frame_{self._frame:06d}.png", self._renderer.render())
            self._frame += 1
        except Exception as e:  # noqa: BLE001 - no GL backend: keep simulating
            log.warning("rendering disabled: %s", e)
            self.enabled = False
