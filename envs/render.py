"""Off-screen rendering of a :class:`~beamloco.envs.beam_env.BeamEnv`: tracking camera, text overlay, MP4, contact sheet.

Everything here is generic over modes: the camera reads the beam's length and plane of motion from the
:class:`~beamloco.envs.modes.ModeSpec`, so a mode added to the registry is filmed with no extra code.

Backend.  ``import beamloco`` sets ``MUJOCO_GL=egl`` unless the user chose one (Mesa's llvmpipe on CPU-only
machines, the GPU driver where there is one).  The GL context is created through ``mujoco``'s own wrappers; when that
fails, :class:`FrameRenderer` raises :class:`RenderBackendError` with the packages to install.  The choice of
backend is made when ``mujoco`` is first imported and cannot be changed in the same process: the command line
(``beamloco.cli``) therefore re-runs itself under ``MUJOCO_GL=osmesa`` when EGL fails (see :func:`probe_backend`).

Cost (Mesa llvmpipe, 2 CPU cores, 640x480, no shadows): ~50 frames/s to render, ~9 ms/frame to encode.  Nothing here
runs unless a frame is asked for: a run without video never creates a GL context.
"""

from __future__ import annotations

import ctypes.util
import math
import os
import pathlib
from typing import TYPE_CHECKING, Any, Sequence

import imageio.v2 as imageio
import mujoco
import numpy as np

from beamloco.envs.modes import ModeSpec

if TYPE_CHECKING:  # pragma: no cover
    from beamloco.envs.beam_env import BeamEnv

DEFAULT_WIDTH = 640
"""Default frame width (pixels)."""
DEFAULT_HEIGHT = 480
"""Default frame height (pixels)."""
DEFAULT_FPS = 30.0
"""Default video frame rate (frames per second of video)."""

DEBIAN_EGL_PACKAGES = "libegl1 libegl-mesa0 libgl1-mesa-dri"
"""Debian/Ubuntu packages that provide EGL off-screen rendering on any machine (Mesa llvmpipe on the CPU)."""
DEBIAN_OSMESA_PACKAGES = "libosmesa6"
"""Debian/Ubuntu package of the OSMesa fallback."""


class RenderBackendError(RuntimeError):
    """No OpenGL context could be created for off-screen rendering (message says what to install)."""


def gl_backend() -> str:
    """The OpenGL backend ``mujoco`` uses in this process (``MUJOCO_GL``, lower case; ``""`` = MuJoCo's default)."""
    return os.environ.get("MUJOCO_GL", "").strip().lower()


def osmesa_available() -> bool:
    """Whether the OSMesa library (software OpenGL, the fallback for EGL) can be found."""
    return ctypes.util.find_library("OSMesa") is not None


def _backend_help(backend: str, error: BaseException) -> str:
    return (
        f"off-screen rendering through MUJOCO_GL={backend or '(unset)'} failed: {type(error).__name__}: {error}. "
        f"Install Mesa's EGL (Debian: apt-get install {DEBIAN_EGL_PACKAGES}) or OSMesa (apt-get install "
        f"{DEBIAN_OSMESA_PACKAGES}, then set MUJOCO_GL=osmesa before starting Python), or run without video"
    )


def _font_scale(height: int) -> int:
    """MuJoCo font scale (percent) for ``mjFONT_BIG`` text ~1/20 of the frame height (100 at 480 pixels)."""
    return int(np.clip(50 * round(height / 240.0), 50, 300))


class FrameRenderer:
    """An off-screen MuJoCo renderer that draws a text overlay into the frame (``mjr_overlay``, MuJoCo's own font).

    ``mujoco.Renderer`` has no text; this is the same pipeline (``mjv_updateScene`` -> ``mjr_render`` ->
    ``mjr_readPixels``) with one ``mjr_overlay`` call before the read-back.  Use as a context manager or call
    :meth:`close`.
    """

    def __init__(self, model: mujoco.MjModel, height: int = DEFAULT_HEIGHT, width: int = DEFAULT_WIDTH) -> None:
        if height < 16 or width < 16:
            raise ValueError(f"frame size {width}x{height} must be at least 16x16 pixels")
        self.height, self.width = int(height), int(width)
        self._model = model
        # the off-screen framebuffer is allocated from the model's <visual><global offwidth offheight>
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, self.width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, self.height)
        self._gl: Any = None
        self._con: mujoco.MjrContext | None = None
        backend = gl_backend()
        try:
            from mujoco.rendering.classic import gl_context

            self._gl = gl_context.GLContext(self.width, self.height)
            self._gl.make_current()
            self._con = mujoco.MjrContext(model, _font_scale(self.height))
        except Exception as err:  # noqa: BLE001 - any failure here means "no usable GL", reported with a fix
            self.close()
            raise RenderBackendError(_backend_help(backend, err)) from err
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._con)
        self.scene = mujoco.MjvScene(model, maxgeom=10_000)
        self.option = mujoco.MjvOption()
        self._rect = mujoco.MjrRect(0, 0, self.width, self.height)
        self._buffer = np.empty((self.height, self.width, 3), dtype=np.uint8)

    def render(self, data: mujoco.MjData, camera: mujoco.MjvCamera, title: str | None = None) -> np.ndarray:
        """One RGB frame ``(height, width, 3)`` uint8 (a new array), ``title`` drawn at the top left."""
        if self._con is None:
            raise RuntimeError("render() called after close()")
        self._gl.make_current()
        mujoco.mjv_updateScene(self._model, data, self.option, None, camera, mujoco.mjtCatBit.mjCAT_ALL, self.scene)
        mujoco.mjr_render(self._rect, self.scene, self._con)
        if title:
            mujoco.mjr_overlay(
                mujoco.mjtFont.mjFONT_BIG, mujoco.mjtGridPos.mjGRID_TOPLEFT, self._rect, title, "", self._con
            )
        mujoco.mjr_readPixels(self._buffer, None, self._rect, self._con)
        return np.flipud(self._buffer).copy()  # OpenGL rows run bottom to top

    def close(self) -> None:
        if self._con is not None:
            if self._gl is not None:
                self._gl.make_current()
            self._con.free()
            self._con = None
        if self._gl is not None:
            self._gl.free()
            self._gl = None

    def __enter__(self) -> FrameRenderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # noqa: BLE001 - never raise from a finaliser
            pass


def probe_backend() -> None:
    """Create (and free) a tiny GL context; raises :class:`RenderBackendError` if rendering cannot work here."""
    model = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='1'/></worldbody></mujoco>")
    with FrameRenderer(model, 16, 16):
        pass


class TrackingCamera:
    """A free camera that follows the beam's centre of mass, at a distance scaled with the body length.

    The azimuth is fixed (the beam's initial axis, +x = toward the head, runs left to right in the frame), so the
    floor grid shows the motion.  The look-at point follows the centre of mass with a first-order lag of
    ``follow_time`` (s): steady motion shows as the beam drifting ahead of the frame centre by ``speed *
    follow_time``, while within-cycle wobble of the centre of mass does not shake the picture.  Out-of-plane modes
    (no in-plane ``yaw`` DOF) are filmed from the side, in-plane modes from higher up so the body's shape is visible.
    """

    def __init__(self, spec: ModeSpec, follow_time: float | None = None) -> None:
        self.spec = spec
        self.follow_time = float(np.clip(spec.period, 0.2, 2.0)) if follow_time is None else float(follow_time)
        """Time constant (s) of the look-at point's lag behind the centre of mass."""
        in_plane = "yaw" in spec.dofs
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.camera.azimuth = 90.0  # looking along +y: world +x is image right
        self.camera.elevation = -50.0 if in_plane else -20.0
        self.camera.distance = 1.0 * spec.length + 10.0 * spec.height
        self._time: float | None = None

    def update(self, target: np.ndarray, time: float) -> mujoco.MjvCamera:
        """Move toward ``target`` (m, world) at simulation time ``time`` (s); snaps on the first call or a reset."""
        target = np.asarray(target, dtype=np.float64)
        if self._time is None or time < self._time:
            self.camera.lookat[:] = target
        else:
            dt = time - self._time
            alpha = 1.0 - math.exp(-dt / self.follow_time) if self.follow_time > 0 else 1.0
            self.camera.lookat[:] += alpha * (target - self.camera.lookat)
        self._time = time
        return self.camera


def overlay_title(spec: ModeSpec, time: float) -> str:
    """The text burned into video frames: ``"Crawl (Fig 1)"`` and, below it, ``"t = 3.20 s   cycle 1.60"``."""
    return f"{spec.name} ({spec.figure})\nt = {time:.2f} s   cycle {time / spec.period:.2f}"


class BeamView:
    """A :class:`FrameRenderer` and a :class:`TrackingCamera` for one environment (what ``BeamEnv.render`` uses)."""

    def __init__(self, env: BeamEnv, height: int = DEFAULT_HEIGHT, width: int = DEFAULT_WIDTH) -> None:
        self.renderer = FrameRenderer(env.model, height, width)
        self.tracker = TrackingCamera(env.mode)

    def render(self, env: BeamEnv, title: str | None = None) -> np.ndarray:
        camera = self.tracker.update(env.com(), float(env.data.time))
        return self.renderer.render(env.data, camera, title)

    def close(self) -> None:
        self.renderer.close()


def render_env(env: BeamEnv, title: str | None = None) -> np.ndarray:
    """Render ``env`` through its (lazily created) :class:`BeamView`, at the env's ``render_width/height``."""
    view = getattr(env, "_renderer", None)
    if not isinstance(view, BeamView):
        height, width = getattr(env, "_render_size", (DEFAULT_HEIGHT, DEFAULT_WIDTH))
        view = BeamView(env, height, width)
        env._renderer = view  # closed by BeamEnv.close()
    return view.render(env, title)


class VideoRecorder:
    """``on_frame`` callback for :func:`~beamloco.envs.runner.run_paper_gait` that films the run.

    Frames are taken at simulation times ``j * playback / fps`` (so the video plays ``playback`` times faster than
    real time, whatever the control step), the overlay shows the mode, the time and the gait cycle.  With ``path``
    None no video is written; ``keyframe_times`` (s) picks the frames kept in :attr:`keyframes` for a contact sheet.
    Call :meth:`close` to finish the file.
    """

    def __init__(
        self,
        path: str | os.PathLike[str] | None,
        spec: ModeSpec,
        fps: float = DEFAULT_FPS,
        playback: float = 1.0,
        keyframe_times: Sequence[float] = (),
    ) -> None:
        if not (fps > 0 and math.isfinite(fps)):
            raise ValueError(f"fps={fps!r} must be a positive number")
        if not (playback > 0 and math.isfinite(playback)):
            raise ValueError(f"playback={playback!r} must be a positive number")
        self.path = None if path is None else pathlib.Path(path)
        self.spec = spec
        self.fps = float(fps)
        self.frame_dt = playback / self.fps
        """Simulated time (s) between two video frames."""
        self.n_frames = 0
        """Frames written to the video so far."""
        self.keyframes: list[tuple[float, np.ndarray]] = []
        """``(time, frame)`` for each of ``keyframe_times`` reached so far."""
        self._key_times = sorted(float(t) for t in keyframe_times)
        self._writer: Any = None
        self.frame_shape: tuple[int, ...] | None = None

    def frame_every(self, control_dt: float) -> int:
        """How many environment steps of ``control_dt`` (s) may pass between two calls without missing a frame."""
        return max(1, int(math.floor(self.frame_dt / control_dt + 1e-9)))

    def _due(self, time: float) -> int:
        return int(math.floor(time / self.frame_dt + 1e-6)) + 1 - self.n_frames

    def __call__(self, env: BeamEnv) -> None:
        time = float(env.data.time)
        due = self._due(time) if self.path is not None else 0
        tol = 0.5 * self.frame_dt  # a keyframe may come half a video frame early (the run's last step)
        key_due = bool(self._key_times) and time >= self._key_times[0] - tol
        if due <= 0 and not key_due:
            return
        frame = render_env(env, overlay_title(self.spec, time))
        if key_due:
            while self._key_times and time >= self._key_times[0] - tol:
                self._key_times.pop(0)
            self.keyframes.append((time, frame))
        if due > 0:
            self._write(frame, due)

    def _write(self, frame: np.ndarray, repeat: int) -> None:
        if self._writer is None:
            h, w = frame.shape[:2]
            if h % 2 or w % 2:
                raise ValueError(f"video frame size {w}x{h} must be even (H.264 with yuv420p)")
            assert self.path is not None
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._writer = imageio.get_writer(
                self.path,
                fps=self.fps,
                codec="libx264",
                quality=7,
                macro_block_size=2,
                ffmpeg_log_level="error",
                output_params=["-movflags", "+faststart"],
            )
            self.frame_shape = frame.shape
        for _ in range(repeat):  # a control step longer than a video frame: hold the picture
            self._writer.append_data(frame)
            self.n_frames += 1

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None


def keyframe_times(spec: ModeSpec, duration: float, n: int = 4) -> list[float]:
    """``n`` times (s) spread over a run of ``duration`` s, at different gait phases: frame ``i`` is at
    ``i / (n - 1)`` of the run's first ``duration - P`` seconds plus ``i / n`` of a period P, so the first frame is
    the start and the last is one ``P / n`` before the end."""
    if n <= 1:
        return [0.0][:n]
    period = min(spec.period, duration)
    return [i / (n - 1) * (duration - period) + i / n * period for i in range(n)]


def downscale(frame: np.ndarray, factor: int) -> np.ndarray:
    """Shrink an RGB frame by an integer ``factor`` (mean over ``factor x factor`` blocks)."""
    if factor <= 1:
        return frame
    h, w = (frame.shape[0] // factor) * factor, (frame.shape[1] // factor) * factor
    blocks = frame[:h, :w].reshape(h // factor, factor, w // factor, factor, -1).astype(np.float32)
    return blocks.mean(axis=(1, 3)).round().astype(np.uint8)


def contact_sheet(
    rows: Sequence[Sequence[np.ndarray]], path: str | os.PathLike[str] | None = None, thumb_width: int = 320
) -> np.ndarray:
    """A grid image: one row per mode, its frames left to right (each already labelled by its overlay).

    Frames are shrunk by an integer factor to about ``thumb_width`` pixels; rows with fewer frames are padded grey.
    Writes a PNG to ``path`` if given; returns the image.
    """
    frames = [f for row in rows for f in row]
    if not frames:
        raise ValueError("contact sheet needs at least one frame")
    h0, w0 = frames[0].shape[:2]
    factor = max(1, int(round(w0 / thumb_width)))
    th, tw = h0 // factor, w0 // factor
    ncol = max(len(row) for row in rows)
    gap = 4
    sheet = np.full((len(rows) * (th + gap) + gap, ncol * (tw + gap) + gap, 3), 255, dtype=np.uint8)
    for r, row in enumerate(rows):
        for c in range(ncol):
            y, x = gap + r * (th + gap), gap + c * (tw + gap)
            if c < len(row):
                thumb = downscale(np.asarray(row[c])[:h0, :w0], factor)[:th, :tw]
                sheet[y : y + thumb.shape[0], x : x + thumb.shape[1]] = thumb
            else:
                sheet[y : y + th, x : x + tw] = 200
    if path is not None:
        write_png(path, sheet)
    return sheet


def write_png(path: str | os.PathLike[str], image: np.ndarray) -> None:
    """Write an RGB uint8 image as PNG (creating the folder)."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    imageio.imwrite(path, image, format="png")  # type: ignore[arg-type]
