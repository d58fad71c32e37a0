"""Rendered frames of a trial: PyBullet's tiny renderer (CPU, works in DIRECT mode, headless).

The camera looks along +y at the finger's mid-plane from 2 m away through a narrow field of view,
so the picture is close to an orthographic side view of the plan's world: x from the wall to the
right, y (PyBullet z) up, and the frame's extent in metres is known (`Camera.extent`, what the
report puts on its axes). Frames are taken at the start, when the measured theta first reaches
each of `count - 2` angles spread evenly between the start angle and the judge's goal, and at the
end of the trial (its verdict), so a pivot that succeeds gives `count` frames and one that fails
gives fewer, the last one showing how it failed.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass

import numpy as np
from PIL import Image

from pivotspec.mechanics import Geometry

from ._quiet import pybullet as p
from .judge import ReplayJudge
from .scene import PartState, Scene

FRAME_SIZE = (320, 240)  # width, height [px]
CAMERA_DISTANCE = 2.0  # from the mid-plane [m]; far, so the view is nearly orthographic
MARGIN = 0.15  # share of the part's length L shown beyond the wall and floor


@dataclass(frozen=True)
class Camera:
    """View and projection matrices, and the plan-world window the frame shows at y = 0:
    (x_min, x_max, y_min, y_max) [m]."""

    view: tuple
    projection: tuple
    extent: tuple[float, float, float, float]


def side_camera(scene: Scene, geom: Geometry, size: tuple[int, int] = FRAME_SIZE) -> Camera:
    """A camera on the -y side, looking at the corner where the part pivots (wall, floor, part)."""
    width, height = size
    span = (1 + 2 * MARGIN) * geom.L  # shown height [m]
    x0, y0 = -MARGIN * geom.L, -MARGIN * geom.L
    half_w = span * width / height / 2
    cx, cz = x0 + half_w, y0 + span / 2
    fov = math.degrees(2 * math.atan(span / 2 / CAMERA_DISTANCE))
    bc, depth = scene.bc, scene.depth
    view = bc.computeViewMatrix([cx, -CAMERA_DISTANCE, cz], [cx, 0.0, cz], [0, 0, 1])
    near = CAMERA_DISTANCE - max(0.3, depth)  # in front of the slabs' visuals and the part
    projection = bc.computeProjectionMatrixFOV(fov, width / height, near, CAMERA_DISTANCE + 0.5)
    return Camera(view, projection, (cx - half_w, cx + half_w, y0, y0 + span))


def render(scene: Scene, camera: Camera, size: tuple[int, int] = FRAME_SIZE) -> np.ndarray:
    """The scene as an RGB image (height x width x 3, uint8)."""
    width, height = size
    img = scene.bc.getCameraImage(
        width,
        height,
        camera.view,
        camera.projection,
        renderer=p.ER_TINY_RENDERER,
        flags=p.ER_NO_SEGMENTATION_MASK,
        lightDirection=[-1.0, -2.0, 3.0],
        shadow=0,
    )
    return np.reshape(np.asarray(img[2], dtype=np.uint8), (height, width, 4))[:, :, :3]


def png_bytes(rgb: np.ndarray) -> bytes:
    """An RGB image as PNG bytes (no metadata: the same pixels give the same bytes)."""
    buf = io.BytesIO()
    Image.fromarray(rgb).save(buf, format="PNG", optimize=False)
    return buf.getvalue()


class FrameCapture:
    """Takes up to `count` frames of one trial (see the module docstring); `frames` holds them as
    {"t": s, "theta_deg": deg, "extent": the camera's window [m], "png": bytes}."""

    def __init__(self, scene: Scene, geom: Geometry, theta_start: float, theta_goal: float, count: int, dt: float):
        self.scene, self.camera, self.dt = scene, side_camera(scene, geom), dt
        steps = max(count - 1, 1)
        # the first angle is -inf: the first frame is the start, whatever angle the engine reports
        self.angles = [-math.inf] + [theta_start + i * (theta_goal - theta_start) / steps for i in range(1, count - 1)]
        self.frames: list[dict] = []
        self.last_t = 0.0

    def _take(self, t: float, theta: float) -> None:
        self.frames.append(
            {
                "t": round(t, 4),
                "theta_deg": round(math.degrees(theta), 3),
                "extent": [round(v, 6) for v in self.camera.extent],
                "png": png_bytes(render(self.scene, self.camera)),
            }
        )

    def log(self, t: float, part: PartState, contacts, planned, target, judge: ReplayJudge) -> None:
        """Called every step (before it is simulated): a frame when theta reaches the next angle."""
        self.last_t = t
        if self.angles and part.theta >= self.angles[0]:
            while self.angles and part.theta >= self.angles[0]:
                self.angles.pop(0)  # a step past several angles gives one frame
            self._take(t, part.theta)

    def close(self, judge: ReplayJudge) -> None:
        """The last frame: the scene as the trial ends (after its last step)."""
        self._take(self.last_t + self.dt, self.scene.part_state().theta)
