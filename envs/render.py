"""Off-screen rendering of a :class:`~beamloco.envs.beam_env.BeamEnv`: tracking camera, overlay, MP4, contact sheet.

Everything here is generic over modes: the camera reads the beam's length and plane of motion from the
:class:`~beamloco.envs.modes.ModeSpec`, so a mode added to the registry is filmed with no extra code.

Backend.  ``import beamloco`` sets ``MUJOCO_GL=egl`` unless the user chose one (Mesa's llvmpipe on CPU-only
machines, the GPU driver where there is one).  The GL context is created through ``mujoco``'s own wrappers; when that
fails, :class:`FrameRenderer` raises :class:`RenderBackendError` with the packages to install.  The choice of
backend is made when ``mujoco`` is first imported and cannot be changed in the same process: the command line
(``beamloco.cli``) therefore re-runs itself under ``MUJOCO_GL=osmesa`` when EGL fails (see :func:`probe_backend`).

Cost (Mesa llvmpipe, 2 shared CPU cores, 640x480, no shadows): 20-50 ms per frame to draw, ~2-9 ms to encode.  A run
without video never creates a GL context; a filmed run records states while it steps and draws them afterwards
(:class:`VideoRecorder`), so filming does not change the measured simulation speed.
"""

from __future__ import annotations

import ctypes.util
import dataclasses
import math
import os
import pathlib
import time
from typing import TYPE_CHECKING, Any, Callable, Sequence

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
    what = "no EGL or OSMesa library was found" if backend in ("disable", "disabled", "off", "false", "0") else (
        f"{type(error).__name__}: {error}")
    return (
        f"off-screen rendering through MUJOCO_GL={backend or '(unset)'} failed ({what}). Install Mesa's EGL (Debian: "
        f"apt-get install {DEBIAN_EGL_PACKAGES}) or OSMesa (apt-get install {DEBIAN_OSMESA_PACKAGES}, then set "
        "MUJOCO_GL=osmesa before starting Python), or run without video"
    )


# (font, scale %, height in pixels of a two-line overlay) as measured with MuJoCo 4.0.1; scale 50 draws as 100
_FONTS = (
    (mujoco.mjtFont.mjFONT_NORMAL, 100, 51),
    (mujoco.mjtFont.mjFONT_NORMAL, 150, 71),
    (mujoco.mjtFont.mjFONT_NORMAL, 200, 89),
    (mujoco.mjtFont.mjFONT_BIG, 150, 123),
    (mujoco.mjtFont.mjFONT_BIG, 200, 157),
)


def _overlay_font(height: int) -> tuple[mujoco.mjtFont, int]:
    """The largest overlay font whose two lines take at most 16 % of the frame height (the smallest otherwise)."""
    fitting = [(font, scale) for font, scale, h in _FONTS if h <= 0.16 * height]
    return fitting[-1] if fitting else _FONTS[0][:2]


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
            self._font, scale = _overlay_font(self.height)
            self._con = mujoco.MjrContext(model, scale)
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
                self._font, mujoco.mjtGridPos.mjGRID_TOPLEFT, self._rect, title, "", self._con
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
    ``follow_time`` (s), but never more than ``max_lag`` (m) behind it: within-cycle wobble of the centre of mass
    does not shake the picture, steady motion shows as the beam running slightly ahead of the frame centre, and a
    jump or a fast roll cannot leave the frame.  Out-of-plane modes (no in-plane ``yaw`` DOF) are filmed from the
    side, in-plane modes from higher up so the body's shape is visible, a climb between walls nearly level.
    """

    def __init__(self, spec: ModeSpec, follow_time: float = 0.3, max_lag: float | None = None) -> None:
        self.spec = spec
        self.follow_time = float(follow_time)
        """Time constant (s) of the look-at point's lag behind the centre of mass."""
        self.max_lag = 0.2 * spec.length if max_lag is None else float(max_lag)
        """Largest distance (m) between the look-at point and the centre of mass."""
        in_plane = "yaw" in spec.dofs
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.camera.azimuth = 90.0  # looking along +y: world +x is image right
        self.camera.elevation = -50.0 if in_plane else -25.0  # -25: the horizon stays above the frame
        if spec.walls_gap is not None:  # a climb between walls: nearly level, looking into the slot between them
            self.camera.elevation = -8.0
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
            lookat = self.camera.lookat + alpha * (target - self.camera.lookat)
            lag = target - lookat
            dist = float(np.linalg.norm(lag))
            if dist > self.max_lag:
                lookat = target - lag * (self.max_lag / dist)
            self.camera.lookat[:] = lookat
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


@dataclasses.dataclass(frozen=True)
class _Snapshot:
    """The state needed to draw one frame: time (s), positions, mocap poses; ``repeat`` video frames, ``key``: also
    a contact-sheet frame."""

    time: float
    qpos: np.ndarray
    mocap_pos: np.ndarray
    mocap_quat: np.ndarray
    repeat: int
    key: bool


class VideoRecorder:
    """``on_frame`` callback for :func:`~beamloco.envs.runner.run_paper_gait` that films the run.

    Frames are taken at simulation times ``j * playback / fps`` (so the video plays ``playback`` times faster than
    real time, whatever the control step); the overlay shows the mode, the time and the gait cycle.  With ``path``
    None no video is written; ``keyframe_times`` (s) picks the frames kept in :attr:`keyframes` for a contact sheet.

    During the run it only *records* the state (``qpos``, mocap poses, time) when a frame is due, which costs
    microseconds; :meth:`close` (after the run) draws and encodes the frames from those states.  So filming never
    competes with the simulation for the CPU (on two cores, rendering and encoding alongside the stepping halved the
    measured simulation speed), and the real-time factor of a filmed run is the same as without video.  Pass it with
    ``frame_every=1``: it is then asked every step, and each frame (the last included) is the first step at or after
    its time.  Everything drawn must follow from ``qpos`` (true of the beam and its scenes; the Poisson edge
    spheres, whose model positions change between steps, are invisible).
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
        """Frames in the video (counted while recording; written by :meth:`close`)."""
        self.keyframes: list[tuple[float, np.ndarray]] = []
        """``(time, frame)`` for each of ``keyframe_times`` reached (filled by :meth:`close`)."""
        self.render_seconds = 0.0
        """Wall time (s) spent drawing and encoding in :meth:`close`."""
        self._key_times = sorted(float(t) for t in keyframe_times)
        self._snapshots: list[_Snapshot] = []
        self._env: BeamEnv | None = None

    def _due(self, time: float) -> int:
        return int(math.floor(time / self.frame_dt + 1e-6)) + 1 - self.n_frames

    def __call__(self, env: BeamEnv) -> None:
        t = float(env.data.time)
        due = self._due(t) if self.path is not None else 0
        tol = 0.5 * self.frame_dt  # a keyframe may come half a video frame early (the run's last step)
        key_due = bool(self._key_times) and t >= self._key_times[0] - tol
        if due <= 0 and not key_due:
            return
        while key_due and self._key_times and t >= self._key_times[0] - tol:
            self._key_times.pop(0)
        d = env.data
        self._env = env
        self._snapshots.append(
            _Snapshot(t, d.qpos.copy(), d.mocap_pos.copy(), d.mocap_quat.copy(), max(due, 0), key_due)
        )
        self.n_frames += max(due, 0)

    def close(self, progress: Callable[[int, int], None] | None = None) -> None:
        """Draw the recorded frames, write the MP4 (if ``path``) and fill :attr:`keyframes`.  Idempotent.

        ``progress(done, total)`` is called after each drawn frame."""
        env, snapshots = self._env, self._snapshots
        self._snapshots, self._env = [], None
        if env is None or not snapshots:
            return
        t0 = time.perf_counter()
        height, width = getattr(env, "_render_size", (DEFAULT_HEIGHT, DEFAULT_WIDTH))
        if self.path is not None and (height % 2 or width % 2):
            raise ValueError(f"video frame size {width}x{height} must be even (H.264 with yuv420p)")
        view = BeamView(env, height, width)
        writer: Any = None
        model, data = env.model, env.data
        try:
            if self.path is not None and any(s.repeat for s in snapshots):
                self.path.parent.mkdir(parents=True, exist_ok=True)
                writer = imageio.get_writer(
                    self.path,
                    fps=self.fps,
                    codec="libx264",
                    quality=7,
                    macro_block_size=2,
                    ffmpeg_log_level="error",
                    output_params=["-movflags", "+faststart"],
                )
            for i, snap in enumerate(snapshots):
                data.time = snap.time
                data.qpos[:] = snap.qpos
                data.mocap_pos[:] = snap.mocap_pos
                data.mocap_quat[:] = snap.mocap_quat
                mujoco.mj_fwdPosition(model, data)  # kinematics and centre of mass of the recorded state
                frame = view.render(env, overlay_title(self.spec, snap.time))
                if snap.key:
                    self.keyframes.append((snap.time, frame))
                for _ in range(snap.repeat):  # a control step longer than a video frame: hold the picture
                    writer.append_data(frame)
                if progress is not None:
                    progress(i + 1, len(snapshots))
        finally:
            if writer is not None:
                writer.close()
            view.close()
            self.render_seconds += time.perf_counter() - t0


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
