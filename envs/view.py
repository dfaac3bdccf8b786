"""Drawing one frame of a beam off-screen: the GL backend, the renderer, the tracking camera.

The layer below the environment (``BeamEnv.render`` uses :class:`BeamView`); videos, keyframes and contact sheets,
which run an environment, are :mod:`beamloco.envs.render`.

Backend.  ``import beamloco`` sets ``MUJOCO_GL=egl`` unless the user chose one (Mesa's llvmpipe on CPU-only
machines, the GPU driver where there is one).  The GL context is created through ``mujoco``'s own wrappers; when that
fails, :class:`FrameRenderer` raises :class:`RenderBackendError` with the packages to install.  The choice of
backend is made when ``mujoco`` is first imported and cannot be changed in the same process: the command line
(``beamloco.cli``) therefore re-runs itself under ``MUJOCO_GL=osmesa`` when EGL fails (see :func:`probe_backend`).

Cost (Mesa llvmpipe, 2 shared CPU cores, 640x480, no shadows): 20-50 ms per frame to draw, ~2-9 ms to encode.
"""

from __future__ import annotations

import ctypes.util
import math
import os
from typing import Any, Sequence

import mujoco
import numpy as np

from beamloco.envs.modes import ModeSpec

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
        if spec.structure is not None:  # a climb (walls, pillar, pipe): nearly level, from the side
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


def beam_bodies(m: mujoco.MjModel, spec: ModeSpec, bodies: np.ndarray, ds: float) -> tuple[np.ndarray, np.ndarray]:
    """Body ids of every beam segment (``bodies``: both beams of a sled) and the radius (m) of the sphere round each
    segment's box (what the camera keeps in frame)."""
    ids = np.asarray(bodies, dtype=int)
    radii = np.empty(len(ids))
    fallback = 0.5 * math.sqrt(ds**2 + spec.width**2 + spec.height**2)
    for k, b in enumerate(ids):
        geoms = range(int(m.body_geomadr[b]), int(m.body_geomadr[b] + m.body_geomnum[b]))
        sizes = [float(np.linalg.norm(m.geom_size[g])) for g in geoms if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX]
        radii[k] = max(sizes) if sizes else fallback
    return ids, radii


def overlay_title(spec: ModeSpec, time: float) -> str:
    """The text burned into video frames: ``"Crawl (Fig 1)"`` and, below it, ``"t = 3.20 s   cycle 1.60"``."""
    return f"{spec.name} ({spec.figure})\nt = {time:.2f} s   cycle {time / spec.period:.2f}"


class BeamView:
    """A :class:`FrameRenderer` and a :class:`TrackingCamera` for one environment's model (what ``BeamEnv.render``
    and the videos use): ``bodies`` are its segment bodies (both beams of a sled), ``ds`` its segment length (m)."""

    def __init__(self, model: mujoco.MjModel, spec: ModeSpec, bodies: np.ndarray, ds: float,
                 height: int = DEFAULT_HEIGHT, width: int = DEFAULT_WIDTH) -> None:
        self.renderer = FrameRenderer(model, height, width)
        self.tracker = TrackingCamera(spec, fovy=float(model.vis.global_.fovy), aspect=width / height)
        self.bodies, self.radii = beam_bodies(model, spec, bodies, ds)

    def render(self, data: mujoco.MjData, com: np.ndarray, title: str | None = None) -> np.ndarray:
        """The state ``data`` (centre of mass ``com``, m), the camera moved on (live: no look-ahead)."""
        camera = self.tracker.update(com, float(data.time), data.xpos[self.bodies], self.radii)
        return self.renderer.render(data, camera, title)

    def draw(self, data: mujoco.MjData, title: str | None = None) -> np.ndarray:
        """``data`` from the camera where it is (placed by :meth:`TrackingCamera.set`)."""
        return self.renderer.render(data, self.tracker.camera, title)

    def close(self) -> None:
        self.renderer.close()
