"""Off-screen rendering of a :class:`~beamloco.envs.beam_env.BeamEnv`: tracking camera, overlay, MP4, contact sheet.

Everything here is generic over modes: the camera reads the beam's length and plane of motion from the
:class:`~beamloco.envs.modes.ModeSpec` and widens from the beam's recorded segment positions whenever it would not fit
(:class:`TrackingCamera`), and the contact sheet's keyframes are picked from the run's own events -- take-off, apex,
mid-turn -- or gait phases (:func:`pick_keyframes`), so a mode added to the registry is filmed with no extra code.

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
    """A free camera that follows the beam's centre of mass and widens its distance to keep every segment in frame.

    The azimuth is fixed (the beam's initial axis, +x = toward the head, runs left to right in the frame), so the
    floor grid shows the motion.  The look-at point follows the centre of mass with a first-order lag of
    ``follow_time`` (s), but never more than ``max_lag`` (m) behind it: within-cycle wobble of the centre of mass
    does not shake the picture, steady motion shows as the beam running slightly ahead of the frame centre.
    Out-of-plane modes (no in-plane ``yaw`` DOF) are filmed from the side, in-plane modes from higher up so the body's
    shape is visible, a climb (between walls, round a pillar, in a pipe) nearly level.

    Framing: the distance is :attr:`base_distance` (scaled with the body length) unless the beam would not fit, then
    the smallest distance at which every segment (a sphere round its box) lies inside ``fill`` of the field of view
    (``fovy``, degrees, vertical; ``aspect`` = width / height; see :meth:`fit_distance`).  A recorded run is framed
    with look-ahead (:meth:`plan`): the distance starts widening before the beam needs it and narrows back after,
    never faster than a factor e per ``zoom_time`` (s), so it never jumps between frames.  Live rendering
    (:meth:`update` with ``points``) cannot look ahead: it widens at once when needed and narrows back at that rate.
    A mode whose beam always fits keeps the fixed distance.
    """

    def __init__(
        self,
        spec: ModeSpec,
        follow_time: float = 0.3,
        max_lag: float | None = None,
        *,
        fovy: float = 45.0,
        aspect: float = DEFAULT_WIDTH / DEFAULT_HEIGHT,
        fill: float = 0.9,
        top: float | None = None,
        zoom_time: float = 1.0,
    ) -> None:
        self.spec = spec
        self.follow_time = float(follow_time)
        """Time constant (s) of the look-at point's lag behind the centre of mass."""
        self.max_lag = 0.2 * spec.length if max_lag is None else float(max_lag)
        """Largest distance (m) between the look-at point and the centre of mass."""
        top = fill if top is None else top
        if not (0.0 < fovy < 180.0 and aspect > 0 and 0.0 < fill <= 1.0 and 0.0 < top <= 1.0 and zoom_time > 0):
            raise ValueError(
                f"fovy={fovy}, aspect={aspect}, fill={fill}, top={top}, zoom_time={zoom_time}: out of range"
            )
        self.fovy, self.aspect, self.zoom_time = float(fovy), float(aspect), float(zoom_time)
        self.fill = float(fill)
        """Share of the half-width and of the lower half-height (from the frame centre) the beam may use."""
        self.top = float(top)
        """Share of the upper half-height it may use (default ``fill``; less keeps the beam below the title, which
        is drawn half transparent over it)."""
        in_plane = "yaw" in spec.dofs
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.camera.azimuth = 90.0  # looking along +y: world +x is image right
        self.camera.elevation = -50.0 if in_plane else -25.0  # -25: the horizon stays above the frame
        if spec.walls_gap is not None or spec.coiled:  # a climb (walls, pillar, pipe): nearly level, from the side
            self.camera.elevation = -8.0
        self.base_distance = 1.0 * spec.length + 10.0 * spec.height
        """Camera distance (m) whenever the beam fits in the frame."""
        self.camera.distance = self.base_distance
        self._time: float | None = None

    def _follow(self, target: np.ndarray, time: float) -> np.ndarray:
        """Move the look-at point toward ``target`` at ``time`` (s); snaps on the first call or a reset."""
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
        return self.camera.lookat.copy()

    def axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The camera's unit vectors (forward, up, right) in the world, from its azimuth and elevation (as MuJoCo)."""
        az, el = math.radians(self.camera.azimuth), math.radians(self.camera.elevation)
        forward = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
        up = np.array([-math.sin(el) * math.cos(az), -math.sin(el) * math.sin(az), math.cos(el)])
        return forward, up, np.cross(forward, up)

    def fit_distance(
        self, points: np.ndarray, radii: float | np.ndarray = 0.0, lookat: np.ndarray | None = None
    ) -> float:
        """The smallest distance (m) from ``lookat`` (default: the current one) at which every sphere (centres
        ``points`` (n, 3), ``radii``) lies inside the field of view shrunk to ``fill`` (sides and bottom) and
        ``top`` (above the centre); at least :attr:`base_distance`.

        A sphere at depth z with offset x toward a side is inside that side's half-angle of tangent t when
        ``(t z - x) / sqrt(1 + t^2) >= r``; the depth is ``distance + (p - lookat) . forward``."""
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        if points.size == 0:
            return self.base_distance
        forward, up, right = self.axes()
        rel = points - (self.camera.lookat if lookat is None else np.asarray(lookat))
        radii = np.broadcast_to(np.asarray(radii, dtype=np.float64), (len(points),))
        half = math.tan(math.radians(0.5 * self.fovy))
        depth0 = rel @ forward
        need = self.base_distance
        for offset, t in (
            (np.abs(rel @ right), self.fill * self.aspect * half),
            (-(rel @ up), self.fill * half),  # below the centre
            (rel @ up, self.top * half),  # above it
        ):
            need = max(need, float(np.max((offset + radii * math.hypot(1.0, t)) / t - depth0)))
        return need

    def update(
        self, target: np.ndarray, time: float, points: np.ndarray | None = None, radii: float | np.ndarray = 0.0
    ) -> mujoco.MjvCamera:
        """Move toward ``target`` (m, world) at simulation time ``time`` (s); snaps on the first call or a reset.

        With ``points`` (segment centres, m) and ``radii`` (m) the distance widens at once to keep them all in frame
        and narrows back toward :attr:`base_distance` by a factor e per ``zoom_time``."""
        previous = self._time
        self._follow(target, time)
        if points is not None:
            need = self.fit_distance(points, radii)
            if previous is None or time < previous:
                self.camera.distance = need
            else:
                decay = math.exp(-(time - previous) / self.zoom_time)
                relaxed = self.base_distance * (self.camera.distance / self.base_distance) ** decay
                self.camera.distance = max(need, relaxed)
        return self.camera

    def plan(
        self,
        times: np.ndarray,
        targets: np.ndarray,
        points: Sequence[np.ndarray],
        radii: float | np.ndarray = 0.0,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Look-at points (n, 3) and distances (n,) of a recorded run: the lagged look-at of :meth:`update`, and the
        smallest distance that frames every segment at every frame and changes by at most a factor e per
        ``zoom_time`` (the upper envelope of the needed distances under cones of slope 1 / ``zoom_time`` in
        log-distance: a forward and a backward pass)."""
        times = np.asarray(times, dtype=np.float64)
        lookats = np.array([self._follow(c, float(t)) for t, c in zip(times, targets)]).reshape(-1, 3)
        log_d = np.array([
            math.log(self.fit_distance(p, radii, lookat) / self.base_distance) for p, lookat in zip(points, lookats)
        ])
        rate = 1.0 / self.zoom_time
        for i in range(1, len(log_d)):
            log_d[i] = max(log_d[i], log_d[i - 1] - rate * abs(times[i] - times[i - 1]))
        for i in range(len(log_d) - 2, -1, -1):
            log_d[i] = max(log_d[i], log_d[i + 1] - rate * abs(times[i + 1] - times[i]))
        return lookats, self.base_distance * np.exp(log_d)

    def set(self, lookat: np.ndarray, distance: float) -> mujoco.MjvCamera:
        """Place the camera (a frame of :meth:`plan`)."""
        self.camera.lookat[:] = lookat
        self.camera.distance = float(distance)
        return self.camera


def beam_bodies(env: BeamEnv) -> tuple[np.ndarray, np.ndarray]:
    """Body ids of every beam segment (both beams of a sled) and the radius (m) of the sphere round each segment's
    box (what the camera keeps in frame)."""
    m = env.model
    ids = np.asarray(env._all_seg_body, dtype=int)
    radii = np.empty(len(ids))
    fallback = 0.5 * math.sqrt(env.layout.ds**2 + env.mode.width**2 + env.mode.height**2)
    for k, b in enumerate(ids):
        geoms = range(int(m.body_geomadr[b]), int(m.body_geomadr[b] + m.body_geomnum[b]))
        sizes = [float(np.linalg.norm(m.geom_size[g])) for g in geoms if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX]
        radii[k] = max(sizes) if sizes else fallback
    return ids, radii


def overlay_title(spec: ModeSpec, time: float) -> str:
    """The text burned into video frames: ``"Crawl (Fig 1)"`` and, below it, ``"t = 3.20 s   cycle 1.60"``."""
    return f"{spec.name} ({spec.figure})\nt = {time:.2f} s   cycle {time / spec.period:.2f}"


class BeamView:
    """A :class:`FrameRenderer` and a :class:`TrackingCamera` for one environment (what ``BeamEnv.render`` uses)."""

    def __init__(self, env: BeamEnv, height: int = DEFAULT_HEIGHT, width: int = DEFAULT_WIDTH) -> None:
        self.renderer = FrameRenderer(env.model, height, width)
        self.tracker = TrackingCamera(env.mode, fovy=float(env.model.vis.global_.fovy), aspect=width / height)
        self.bodies, self.radii = beam_bodies(env)

    def render(self, env: BeamEnv, title: str | None = None) -> np.ndarray:
        """The current state, the camera moved on (live: no look-ahead)."""
        camera = self.tracker.update(env.com(), float(env.data.time), env.data.xpos[self.bodies], self.radii)
        return self.renderer.render(env.data, camera, title)

    def draw(self, data: mujoco.MjData, title: str | None = None) -> np.ndarray:
        """``data`` from the camera where it is (placed by :meth:`TrackingCamera.set`)."""
        return self.renderer.render(data, self.tracker.camera, title)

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
    """The state needed to draw one frame: time (s), positions, mocap poses; ``repeat`` video frames, ``key``: a
    contact-sheet frame asked for by time; and the cheap signals the keyframes are picked from: centre of mass (m),
    segment centres (m) and orientations (w, x, y, z), lowest point (m), ground contacts, airborne."""

    time: float
    qpos: np.ndarray
    mocap_pos: np.ndarray
    mocap_quat: np.ndarray
    repeat: int
    key: bool
    com: np.ndarray
    points: np.ndarray
    quats: np.ndarray
    lowest: float
    contacts: int
    airborne: bool


@dataclasses.dataclass(frozen=True)
class CameraTrack:
    """Where the camera was for each recorded snapshot (see :meth:`VideoRecorder.close`): times (s), look-at points
    (n, 3), distances (n,), azimuth and elevation (degrees), and the segment centres (n, segments, 3) and radii (m)
    it framed."""

    times: np.ndarray
    lookat: np.ndarray
    distance: np.ndarray
    azimuth: float
    elevation: float
    points: np.ndarray
    radii: np.ndarray


class VideoRecorder:
    """``on_frame`` callback for :func:`~beamloco.envs.runner.run_paper_gait` that films the run.

    Frames are taken at simulation times ``j * playback / fps`` (so the video plays ``playback`` times faster than
    real time, whatever the control step); the overlay shows the mode, the time and the gait cycle.  With ``path``
    None no video is written.  ``keyframes`` (a number) asks for that many contact-sheet frames, picked after the run
    from what happened (:func:`pick_keyframes`: start, take-off, apex, mid-turn, gait phases, end);
    ``keyframe_times`` (s) instead asks for frames at fixed times.  Either lands in :attr:`keyframes`.

    During the run it only *records* the state (``qpos``, mocap poses, time) and a few scalars (centre of mass, lowest
    point, ground contacts, segment positions and orientations) when a frame is due, which costs microseconds;
    :meth:`close` (after the run) picks the keyframes, plans the camera (:meth:`TrackingCamera.plan`, which needs the
    whole run to widen ahead of a jump), draws and encodes.  So filming never competes with the simulation for the
    CPU (on two cores, rendering and encoding alongside the stepping halved the measured simulation speed), and the
    real-time factor of a filmed run is the same as without video.  Pass it with ``frame_every=1``: it is then asked
    every step, and each frame (the last included) is the first step at or after its time.  Everything drawn must
    follow from ``qpos`` (true of the beam and its scenes; the Poisson edge spheres, whose model positions change
    between steps, are invisible).
    """

    def __init__(
        self,
        path: str | os.PathLike[str] | None,
        spec: ModeSpec,
        fps: float = DEFAULT_FPS,
        playback: float = 1.0,
        keyframe_times: Sequence[float] = (),
        keyframes: int = 0,
    ) -> None:
        if not (fps > 0 and math.isfinite(fps)):
            raise ValueError(f"fps={fps!r} must be a positive number")
        if not (playback > 0 and math.isfinite(playback)):
            raise ValueError(f"playback={playback!r} must be a positive number")
        if keyframes < 0:
            raise ValueError(f"keyframes={keyframes!r} must be >= 0")
        self.path = None if path is None else pathlib.Path(path)
        self.spec = spec
        self.fps = float(fps)
        self.frame_dt = playback / self.fps
        """Simulated time (s) between two video frames."""
        self.n_frames = 0
        """Frames written to the video by :meth:`close` (0 before it; counted as they are encoded, so it is what
        the file holds, also when drawing stopped part-way)."""
        self.frames_due = 0
        """Video frames the recorded run asks for (counted while recording)."""
        self.keyframes: list[tuple[float, np.ndarray]] = []
        """``(time, frame)`` of each contact-sheet frame, in time order (filled by :meth:`close`)."""
        self.keyframe_labels: list[str] = []
        """Why each of :attr:`keyframes` was picked: ``start``, ``take-off``, ``apex``, ``turn``, ``phase``, ``end``
        (``time`` for ``keyframe_times``)."""
        self.signals: dict[str, np.ndarray] = {}
        """Per recorded snapshot (filled by :meth:`close`): ``time`` (s), ``com_z`` (m), ``lowest`` (m), ``contacts``,
        ``airborne``, ``turn`` (rad, :func:`body_turn`)."""
        self.track: CameraTrack | None = None
        """The camera of every recorded snapshot (filled by :meth:`close`)."""
        self.render_seconds = 0.0
        """Wall time (s) spent drawing and encoding in :meth:`close`."""
        self._key_times = sorted(float(t) for t in keyframe_times)
        self._by_time = bool(self._key_times)
        self._n_keys = 0 if self._by_time else int(keyframes)
        self._sample = self.path is not None or self._n_keys > 0  # snapshots at the video frame times
        self._snapshots: list[_Snapshot] = []
        self._env: BeamEnv | None = None
        self._bodies: np.ndarray | None = None
        self._radii = np.zeros(0)
        from beamloco.envs.runner import AIRBORNE_CLEARANCE  # here: runner imports the env, which imports this lazily

        self._clearance = AIRBORNE_CLEARANCE

    def _due(self, time: float) -> int:
        return int(math.floor(time / self.frame_dt + 1e-6)) + 1 - self.frames_due

    def __call__(self, env: BeamEnv) -> None:
        t = float(env.data.time)
        due = self._due(t) if self._sample else 0
        tol = 0.5 * self.frame_dt  # a keyframe may come half a video frame early (the run's last step)
        key_due = bool(self._key_times) and t >= self._key_times[0] - tol
        if due <= 0 and not key_due:
            return
        while key_due and self._key_times and t >= self._key_times[0] - tol:
            self._key_times.pop(0)
        if self._bodies is None or env is not self._env:
            self._bodies, self._radii = beam_bodies(env)
        d = env.data
        self._env = env
        lowest, contacts = env.lowest_point(), env.ground_contacts()
        self._snapshots.append(
            _Snapshot(
                t, d.qpos.copy(), d.mocap_pos.copy(), d.mocap_quat.copy(),
                max(due, 0) if self.path is not None else 0, key_due,
                env.com().copy(), d.xpos[self._bodies].copy(), d.xquat[self._bodies].copy(), lowest, contacts,
                contacts == 0 and lowest > self._clearance,
            )
        )
        self.frames_due += max(due, 0)

    def close(self, progress: Callable[[int, int], None] | None = None) -> None:
        """Pick the keyframes, plan the camera, draw the recorded frames, write the MP4 (if ``path``) and fill
        :attr:`keyframes`.  Idempotent.

        The MP4 is encoded to a hidden file beside ``path`` and moved onto ``path`` when closed, so ``path`` is
        either this run's video (:attr:`n_frames` frames) or untouched.  ``progress(done, total)`` is called after
        each drawn frame."""
        env, snapshots = self._env, self._snapshots
        self._snapshots, self._env = [], None
        if env is None or not snapshots:
            return
        t0 = time.perf_counter()
        height, width = getattr(env, "_render_size", (DEFAULT_HEIGHT, DEFAULT_WIDTH))
        if self.path is not None and (height % 2 or width % 2):
            raise ValueError(f"video frame size {width}x{height} must be even (H.264 with yuv420p)")
        times = np.array([s.time for s in snapshots])
        self.signals = {
            "time": times,
            "com_z": np.array([s.com[2] for s in snapshots]),
            "lowest": np.array([s.lowest for s in snapshots]),
            "contacts": np.array([s.contacts for s in snapshots]),
            "airborne": np.array([s.airborne for s in snapshots]),
            "turn": body_turn(np.array([s.quats for s in snapshots])),
        }
        if self._by_time:
            picked = [(i, "time") for i, s in enumerate(snapshots) if s.key]
        else:
            picked = pick_keyframes(self.spec, self.signals, self._n_keys, min_gap=max(0.1, 2 * self.frame_dt))
        labels = dict(picked)
        view = BeamView(env, height, width)
        writer: Any = None
        partial = None
        model, data = env.model, env.data
        draw = [i for i, s in enumerate(snapshots) if s.repeat or i in labels]
        try:
            tracker = view.tracker
            points = np.array([s.points for s in snapshots])
            lookats, distances = tracker.plan(times, [s.com for s in snapshots], points, self._radii)
            self.track = CameraTrack(
                times, lookats, distances, float(tracker.camera.azimuth), float(tracker.camera.elevation), points,
                self._radii.copy(),
            )
            if self.path is not None and any(s.repeat for s in snapshots):
                self.path.parent.mkdir(parents=True, exist_ok=True)
                partial = self.path.with_name(f".{self.path.stem}.partial{self.path.suffix}")
                writer = imageio.get_writer(
                    partial,
                    fps=self.fps,
                    codec="libx264",
                    quality=7,
                    macro_block_size=2,
                    ffmpeg_log_level="error",
                    output_params=["-movflags", "+faststart"],
                )
            for done, i in enumerate(draw):
                snap = snapshots[i]
                data.time = snap.time
                data.qpos[:] = snap.qpos
                data.mocap_pos[:] = snap.mocap_pos
                data.mocap_quat[:] = snap.mocap_quat
                mujoco.mj_fwdPosition(model, data)  # kinematics of the recorded state
                tracker.set(lookats[i], distances[i])
                frame = view.draw(data, overlay_title(self.spec, snap.time))
                if i in labels:
                    self.keyframes.append((snap.time, frame))
                    self.keyframe_labels.append(labels[i])
                for _ in range(snap.repeat):  # a control step longer than a video frame: hold the picture
                    writer.append_data(frame)
                    self.n_frames += 1
                if progress is not None:
                    progress(done + 1, len(draw))
        finally:
            try:
                if writer is not None:
                    writer.close()
                    if self.n_frames > 0:
                        os.replace(partial, self.path)  # type: ignore[arg-type]
            finally:
                if partial is not None and partial.exists():
                    partial.unlink()
                view.close()
                self.render_seconds += time.perf_counter() - t0


RISE_HEIGHTS = 2.0
"""A centre of mass that rose more than this many beam heights above its start has an ``apex`` keyframe."""
TURN_ANGLE = math.radians(90.0)
"""A body that turned (:func:`body_turn`) more than this has a ``turn`` keyframe (mid-turn)."""


def body_turn(quats: np.ndarray) -> np.ndarray:
    """How far (rad) the body has turned about horizontal axes since the first snapshot, per snapshot, from segment
    orientations ``quats`` (snapshots, segments, 4): the rotation of each segment between snapshots, averaged over the
    segments and summed (so bending, which turns the two halves of an arch opposite ways, cancels, and whole turns
    add up: about pi after a turn-over or a roll-over), its horizontal part's length.  Turning in the ground plane
    (yaw) is left out."""
    from beamloco.envs.runner import _quat_mul, _quat_rotvec  # the rotation algebra of MotionTracker

    quats = np.asarray(quats, dtype=np.float64)
    total = np.zeros((len(quats), 3))
    conj = np.array([1.0, -1.0, -1.0, -1.0])
    for i in range(1, len(quats)):
        step = _quat_rotvec(_quat_mul(quats[i], quats[i - 1] * conj)).mean(axis=0)
        total[i] = total[i - 1] + step
    return np.linalg.norm(total[:, :2], axis=1)


def pick_keyframes(
    spec: ModeSpec, signals: dict[str, np.ndarray], n: int, min_gap: float = 0.1
) -> list[tuple[int, str]]:
    """``n`` snapshot indices (time order) with a label each, chosen from a run's recorded ``signals`` (``time``,
    ``com_z``, ``airborne``, ``turn``; see :attr:`VideoRecorder.signals`) with no per-mode code:

    ``start`` and ``end``; then, as far as there are slots and in this order, the mode's own events: ``turn`` (the
    first snapshot turned by half the largest turn, if that exceeds :data:`TURN_ANGLE`: mid-flip of a turn-over, a
    roll-over, a jump end over end), ``take-off`` (the first airborne snapshot), ``apex`` (the highest centre of mass,
    if it rose more than :data:`RISE_HEIGHTS` beam heights: a jump's top, a crawl's or a rise's highest arch); the
    rest ``phase`` frames at distinct gait phases (:func:`keyframe_times`), farthest from those already picked.
    Picks closer than ``min_gap`` (s) to another are skipped."""
    times = np.asarray(signals["time"], dtype=np.float64)
    k = len(times)
    if n <= 0 or k == 0:
        return []
    events: list[tuple[int, str]] = []
    turn = np.asarray(signals["turn"], dtype=np.float64)
    if turn.max() > TURN_ANGLE:
        events.append((int(np.flatnonzero(turn >= 0.5 * turn.max())[0]), "turn"))
    airborne = np.flatnonzero(np.asarray(signals["airborne"], dtype=bool))
    if airborne.size:
        events.append((int(airborne[0]), "take-off"))
    rise = np.asarray(signals["com_z"]) - signals["com_z"][0]
    if rise.max() > RISE_HEIGHTS * spec.height:
        events.append((int(np.argmax(rise)), "apex"))
    chosen: dict[int, str] = {}

    def add(i: int, label: str, gap: float = min_gap) -> None:
        if len(chosen) < n and i not in chosen and all(abs(times[i] - times[j]) >= gap for j in chosen):
            chosen[i] = label

    if n == 1:
        add(*(events[0] if events else (0, "start")))
        return sorted(chosen.items())
    add(0, "start")
    add(k - 1, "end", 0.0)
    for i, label in events:
        add(i, label)
    duration = float(times[-1] - times[0])
    phases = {int(np.argmin(np.abs(times - times[0] - t))) for t in keyframe_times(spec, duration, n)[1:]}

    def gap(i: int) -> float:
        return min(abs(times[i] - times[j]) for j in chosen)

    while len(chosen) < n:
        free = [i for i in sorted(phases) if i not in chosen and gap(i) >= min_gap]
        free = free or [i for i in range(k) if i not in chosen]  # a short run: any snapshot left
        if not free:
            break
        chosen[max(free, key=gap)] = "phase"
    return sorted(chosen.items())


def keyframe_times(spec: ModeSpec, duration: float, n: int = 4) -> list[float]:
    """``n`` times (s) in a run of ``duration`` s at distinct gait phases: frame ``i`` is in whole cycle
    ``floor(i / (n - 1) * (duration - P) / P)`` (spread over the run) at phase ``i / n`` of the period P, so the
    first frame is the start and the last is at least ``P / n`` before the end."""
    if n <= 1:
        return [0.0][:n]
    period = min(spec.period, duration) if duration > 0 else spec.period
    cycles = max(duration - period, 0.0) / period
    return [math.floor(i / (n - 1) * cycles + 1e-9) * period + i / n * period for i in range(n)]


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
