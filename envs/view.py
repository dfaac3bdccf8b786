"""Drawing one frame of a beam off-screen: the GL backend, the renderer, the camera, the marks.

The layer below the environment (``BeamEnv.render`` uses :class:`BeamView`); videos, keyframes and contact sheets,
which run an environment, are :mod:`beamloco.envs.render`.

Backend.  ``import beamloco`` sets ``MUJOCO_GL=egl`` unless the user chose one (Mesa's llvmpipe on CPU-only
machines, the GPU driver where there is one).  The GL context is created through ``mujoco``'s own wrappers; when that
fails, :class:`FrameRenderer` raises :class:`RenderBackendError` with the packages to install.  The choice of
backend is made when ``mujoco`` is first imported and cannot be changed in the same process: the command line
(``beamloco.cli``) therefore re-runs itself under ``MUJOCO_GL=osmesa`` when EGL fails (see :func:`probe_backend`).

What is drawn beside the beam (the trail, the start, scales, shadows, a water surface, coloured stretches) is
:class:`Marks`: geoms added to the scene at render time, never to the model.  What a frame costs with and without
them: docs/videos.md (``python scripts/frame_cost.py``).
"""

from __future__ import annotations

import ctypes.util
import dataclasses
import math
import os
from typing import Any, Callable, Sequence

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


def ground_height(model: mujoco.MjModel, option: mujoco.MjvOption) -> float | None:
    """The height (m) of the lowest infinite, level, opaque plane ``option`` draws (a floor, a seabed), or None."""
    heights = []
    for g in np.nonzero(model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE)[0]:
        mat = model.geom_matid[g]
        opaque = model.geom_rgba[g, 3] >= 1.0 and (mat < 0 or model.mat_rgba[mat, 3] >= 1.0)
        level = model.geom_bodyid[g] == 0 and np.allclose(model.geom_quat[g], (1.0, 0.0, 0.0, 0.0))
        shown = option.geomgroup[min(int(model.geom_group[g]), len(option.geomgroup) - 1)]
        if model.geom_size[g, 0] == 0 and model.geom_size[g, 1] == 0 and opaque and level and shown:
            heights.append(float(model.geom_pos[g, 2]))
    return min(heights) if heights else None


def sky_visible(camera: mujoco.MjvGLCamera, aspect: float, ground: float) -> bool:
    """Whether any ray of ``camera``'s view (width / height ``aspect``) misses the level plane at height ``ground``
    (m) before the far clipping plane: then some sky shows.  The rays that hit a plane from above within a distance
    form a convex set, so the four corner rays decide (a ray up or level misses)."""
    if camera.orthographic:
        return True
    f, u, p = np.asarray(camera.forward), np.asarray(camera.up), np.asarray(camera.pos)
    r = np.cross(f, u)
    near, top, bottom, far = camera.frustum_near, camera.frustum_top, camera.frustum_bottom, camera.frustum_far
    # a width of 0: MuJoCo sets it from the frame's aspect
    half = camera.frustum_width / 2 if camera.frustum_width > 0 else 0.5 * (top - bottom) * aspect
    for v in (top, bottom):
        for h in (camera.frustum_center - half, camera.frustum_center + half):
            d = f * near + u * v + r * h
            if d[2] >= 0:
                return True
            depth = (ground - p[2]) / d[2] * near  # along the view axis
            if depth <= 0 or depth > 0.98 * far:
                return True
    return False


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
        self.always_sky = False
        """Draw the sky in every frame, also where the ground hides it (for measuring what skipping it saves)."""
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
        self.ground = ground_height(model, self.option)
        """Height (m) of the lowest opaque infinite level plane drawn (None: none): where it fills the whole view,
        the sky is not drawn (:func:`sky_visible`)."""
        self._rect = mujoco.MjrRect(0, 0, self.width, self.height)
        self._buffer = np.empty((self.height, self.width, 3), dtype=np.uint8)

    def render(
        self,
        data: mujoco.MjData,
        camera: mujoco.MjvCamera,
        title: str | None = None,
        decorate: Callable[[mujoco.MjvScene], None] | None = None,
        footer: str | None = None,
    ) -> np.ndarray:
        """One RGB frame ``(height, width, 3)`` uint8 (a new array), ``title`` drawn at the top left, ``footer`` at
        the bottom left; ``decorate(scene)`` adds geoms to the scene after MuJoCo's own (drawn, not simulated)."""
        if self._con is None:
            raise RuntimeError("render() called after close()")
        self._gl.make_current()
        mujoco.mjv_updateScene(self._model, data, self.option, None, camera, mujoco.mjtCatBit.mjCAT_ALL, self.scene)
        if decorate is not None:
            decorate(self.scene)
        # the sky is drawn over the whole frame before the scene: where the ground fills the view it is all painted
        # over, so leaving it out gives the same pixels for less work (python scripts/frame_cost.py --always-sky)
        self.scene.flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = self.always_sky or self.ground is None or sky_visible(
            self.scene.camera[0], self.width / self.height, self.ground)
        mujoco.mjr_render(self._rect, self.scene, self._con)
        for text, where in ((title, mujoco.mjtGridPos.mjGRID_TOPLEFT), (footer, mujoco.mjtGridPos.mjGRID_BOTTOMLEFT)):
            if text:
                mujoco.mjr_overlay(self._font, where, self._rect, text, "", self._con)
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
    """The free camera of a video, placed by the mode's :class:`~beamloco.envs.modes.config.Shot`
    (:attr:`ModeSpec.filming <beamloco.envs.modes.spec.ModeSpec.filming>`): its azimuth and elevation, and its
    framing.

    ``framing="track"``: the look-at point follows the centre of mass over the ground with a first-order lag of
    ``follow_time`` (s), but never more than ``max_lag`` (m) behind it; its height stays at the start's, so a leap
    rises in the frame (and shows over its shadow) instead of holding still while the ground drops away.
    Within-cycle wobble does not shake the picture, steady motion shows as the beam running slightly ahead of the
    frame centre.  ``framing="fixed"``: the look-at point stays put, world-anchored, and the motion shows as the
    beam's image moving: a recorded run (:meth:`plan`) is framed once on everything it reaches, live rendering
    (:meth:`update`) on the start and widens when the beam would leave the frame.

    Framing: the distance is :attr:`base_distance` (scaled with the body length) unless the beam would not fit, then
    the smallest distance at which every segment (a sphere round its box) lies inside ``fill`` of the field of view
    (``fovy``, degrees, vertical; ``aspect`` = width / height; see :meth:`fit_distance`).  A tracked recorded run is
    framed with look-ahead (:meth:`plan`): the distance starts widening before the beam needs it and narrows back
    after, never faster than a factor e per ``zoom_time`` (s), so it never jumps between frames.  Live rendering
    (:meth:`update` with ``points``) cannot look ahead: it widens at once when needed and narrows back at that rate
    (a fixed camera never narrows).  A mode whose beam always fits keeps the fixed distance.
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
        self.shot = spec.filming
        """The mode's shot (camera angles, framing, what is drawn)."""
        self.fixed = self.shot.framing == "fixed"
        """True for a world-anchored camera (``framing="fixed"``)."""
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
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.camera.azimuth = math.degrees(self.shot.azimuth)
        self.camera.elevation = math.degrees(self.shot.elevation)
        self.base_distance = 1.0 * spec.length + 10.0 * spec.height
        """Camera distance (m) whenever the beam fits in the frame."""
        self.camera.distance = self.base_distance
        self._time: float | None = None
        self._height = 0.0

    def _follow(self, target: np.ndarray, time: float) -> np.ndarray:
        """Move the look-at point toward ``target`` (over the ground; a fixed camera stays) at ``time`` (s); snaps
        on the first call or a reset."""
        target = np.asarray(target, dtype=np.float64).copy()
        if self._time is None or time < self._time:
            self.camera.lookat[:] = target
            self._height = float(target[2])
        elif not self.fixed:
            target[2] = self._height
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
        restart = previous is None or time < previous
        if restart and self.fixed and points is not None:
            target = bounds_centre(points)  # a fixed camera looks at the middle of what it first sees
        self._follow(target, time)
        if points is not None:
            need = self.fit_distance(points, radii)
            if restart:
                self.camera.distance = need
            elif self.fixed:
                self.camera.distance = max(need, self.camera.distance)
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
        extra: np.ndarray = np.zeros((0, 3)),
    ) -> tuple[np.ndarray, np.ndarray]:
        """Look-at points (n, 3) and distances (n,) of a recorded run.  Tracking: the lagged look-at of
        :meth:`update`, and the smallest distance that frames every segment at every frame and changes by at most a
        factor e per ``zoom_time`` (the upper envelope of the needed distances under cones of slope 1 /
        ``zoom_time`` in log-distance: a forward and a backward pass).  Fixed: one look-at point, the middle of
        everything the run reaches and the ``extra`` points (m, what is drawn beside the beam), and the one distance
        that frames it all."""
        times = np.asarray(times, dtype=np.float64)
        if self.fixed:  # one view of everything the run reaches (and ``extra`` points: the marks beside it)
            every = np.concatenate([np.reshape(p, (-1, 3)) for p in points] + [np.reshape(extra, (-1, 3))])
            every_radii = np.concatenate(
                [np.broadcast_to(np.asarray(radii, dtype=np.float64), (len(np.reshape(p, (-1, 3))),)) for p in points]
                + [np.zeros(len(np.reshape(extra, (-1, 3))))]
            )
            lookat = bounds_centre(every)
            distance = self.fit_distance(every, every_radii, lookat)
            self.camera.lookat[:], self.camera.distance = lookat, distance
            self._time = float(times[-1]) if len(times) else None
            return np.tile(lookat, (len(times), 1)), np.full(len(times), distance)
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


def bounds_centre(points: np.ndarray) -> np.ndarray:
    """The centre (m) of the axis-aligned box round ``points`` (n, 3)."""
    points = np.reshape(np.asarray(points, dtype=np.float64), (-1, 3))
    return 0.5 * (points.min(axis=0) + points.max(axis=0))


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


def overlay_title(spec: ModeSpec, time: float, playback: float = 1.0) -> str:
    """The text burned into video frames: ``"Crawl (Fig 1)"`` and, below it, ``"t = 3.20 s   cycle 1.60"``, with
    ``"   2x speed"`` after it for a video that plays ``playback`` = 2 times faster than real time."""
    speed = f"   {playback:g}x speed" if playback != 1 else ""
    return f"{spec.name} ({spec.figure})\nt = {time:.2f} s   cycle {time / spec.period:.2f}{speed}"


# ------------------------------------------------------------------------------------------------ the marks
@dataclasses.dataclass(frozen=True)
class Backdrop:
    """What a medium shows around the beam in a picture (:meth:`beamloco.envs.media.base.Medium.backdrop`), drawn
    at render time."""

    ground: float = 0.0
    """Height (m) of the surface the beam moves over: the trail, the start ring, the scale bar and the shadows lie
    on it."""
    surface: float | None = None
    """Height (m) of a water surface drawn as a translucent sheet; None = none."""
    tint: tuple[float, float, float] | None = None
    """The medium's colour (RGB, 0-1), mixed into the picture with distance (OpenGL fog); None = clear air."""
    shadows: bool = True
    """Draw a dark footprint on the ground under each segment, so a leap shows as the beam over its shadow."""
    cull: Callable[[mujoco.MjModel, mujoco.MjData, np.ndarray], None] | None = None
    """Called before each frame with the model, the state and the beam's segment centres (m, (n, 3)): moves the
    geoms no viewer could see in this frame into :data:`~beamloco.envs.constants.HIDDEN_GROUP` (and back), so they
    cost nothing to draw (the grains buried away from the beam); None = draw everything."""


TRAIL_RGBA = (0.85, 0.1, 0.55, 1.0)
"""The trail's colour: magenta, apart from the beam's cyan-to-orange and the grey floor."""
START_RGBA = (0.1, 0.6, 0.2, 0.9)
"""The start ring's colour (green)."""
GHOST_RGBA = (0.25, 0.3, 0.45, 0.3)
"""The start pose's ghost (translucent slate)."""
GHOST_SHRINK = 0.94
"""The ghost's boxes are the beam's, scaled by this."""
SHADOW_RGBA = (0.0, 0.0, 0.0, 0.3)
"""A segment's shadow on the ground (translucent black)."""
SHADOW_CLEARANCE = 2e-3
"""A box whose lowest corner is less than this (m) above the ground casts no drawn shadow (it would be hidden)."""
SCALE_RGBA = (0.1, 0.1, 0.12, 1.0)
"""Scale bars and rulers (near black)."""
SURFACE_RGBA = (0.3, 0.55, 0.85, 0.35)
"""A water surface (translucent blue)."""
STRETCHES: tuple[tuple[str, tuple[float, float, float, float]], ...] = (
    ("disabled", (0.42, 0.42, 0.46, 1.0)),
    ("stiffened", (0.35, 0.22, 0.12, 1.0)),
)
"""Stretches of the beam drawn in a colour of their own: the :class:`ModeSpec` field holding their ``(s0, s1)``
ranges (fractions of the length, tail 0, head 1) and the colour (``disabled``: grey, the unexcited stretch of a
damaged beam; ``stiffened``: dark brown, a stretch held rigid).  A field the spec lacks is skipped, so a new kind of stretch is one line here."""
TICK = 0.004
"""Size unit of the marks (m per m of camera distance): ticks are 4 of it long, so they look the same at any
zoom."""
LINE_PIXELS = 1 / 120
"""Width of the drawn lines (trail, scales) per pixel of frame height: 4 px at 640 x 480, at least 2."""
TITLE_CLEAR = 0.65
"""Share of the upper half-height a fixed view may fill: the title's two lines take the top ~16 % of the frame."""
LIFT = 1e-3
"""Height (m) above the ground at which marks on it are drawn (above the floor's plane, so they are not lost in
it)."""


def nice_length(x: float) -> float:
    """The largest 1, 2 or 5 times a power of ten not above ``x`` (m; > 0)."""
    if not (x > 0 and math.isfinite(x)):
        raise ValueError(f"nice_length({x!r}): needs a positive finite length")
    power = 10.0 ** math.floor(math.log10(x))
    return max(m * power for m in (1.0, 2.0, 5.0) if m * power <= x * (1 + 1e-9))


def metres(x: float) -> str:
    """A length for a label: ``"0.2 m"``, ``"5 cm"``, ``"2 mm"``."""
    if x >= 0.1:
        return f"{x:g} m"
    return f"{x * 100:g} cm" if x >= 0.01 else f"{x * 1000:g} mm"


def stretch_segments(ranges: Sequence[tuple[float, float]], n: int) -> np.ndarray:
    """Indices of the ``n`` segments (tail to head) that overlap any of ``ranges`` (``(s0, s1)``, fractions of
    the length): segment ``i`` spans ``[i / n, (i + 1) / n]``."""
    out = [i for i in range(n) if any(max(s0, i / n) < min(s1, (i + 1) / n) for s0, s1 in ranges)]
    return np.array(out, dtype=int)


def merged_boxes(pos: np.ndarray, mat: np.ndarray, size: np.ndarray) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Boxes (centres (n, 3), rotation matrices (n, 9), half sizes (n, 3), in chain order) with runs of neighbours
    that continue each other end to end (the same section, orientations within ~0.01 rad, touching along their x
    axis to within 5 % of a box's length) merged into one box each, as ``(centre, matrix, half size)``: a straight
    beam's start pose is one box to draw (and to depth-sort, being translucent), not N."""
    out: list[list[np.ndarray]] = []
    for p, m, h in zip(np.asarray(pos, dtype=np.float64), np.asarray(mat, dtype=np.float64),
                       np.asarray(size, dtype=np.float64)):
        if out:
            p0, m0, h0 = out[-1]
            axis = m0.reshape(3, 3)[:, 0]
            # within what a picture can tell: reset noise bends a straight start by ~1e-3 rad per joint
            if (np.allclose(m, m0, atol=0.01) and np.allclose(h[1:], h0[1:])
                    and np.allclose(p - p0, (h0[0] + h[0]) * axis, atol=0.05 * h[0])):
                out[-1] = [p0 + h[0] * axis, m0, np.array([h0[0] + h[0], *h0[1:]])]
                continue
        out.append([p.copy(), m.copy(), h.copy()])
    return [(p, m, h) for p, m, h in out]


def _add_geom(scene: mujoco.MjvScene, kind: int, size: Sequence[float], pos: Sequence[float],
              mat: np.ndarray | None = None, rgba: Sequence[float] = SCALE_RGBA, label: str = "") -> Any:
    """Append one decorative geom to ``scene`` (None when the scene is full)."""
    if scene.ngeom >= scene.maxgeom:
        return None
    geom = scene.geoms[scene.ngeom]
    mat = np.eye(3) if mat is None else np.asarray(mat, dtype=np.float64)
    mujoco.mjv_initGeom(geom, kind, np.asarray(size, dtype=np.float64), np.asarray(pos, dtype=np.float64),
                        mat.reshape(9), np.asarray(rgba, dtype=np.float32))
    # mjv_initGeom leaves these as the slot held them, and a new MjvScene's slots hold whatever memory it was given:
    # left alone, a frame depended on what the process had drawn before (tests/test_views.py)
    geom.category = mujoco.mjtCatBit.mjCAT_DECOR
    geom.objtype, geom.objid, geom.segid = mujoco.mjtObj.mjOBJ_UNKNOWN, -1, -1
    geom.label = label
    scene.ngeom += 1
    return geom


def _add_line(scene: mujoco.MjvScene, a: np.ndarray, b: np.ndarray, pixels: float,
              rgba: Sequence[float] = SCALE_RGBA, label: str = "") -> None:
    """A line ``pixels`` wide from ``a`` to ``b`` (m).  An OpenGL line, not a capsule: a hundred capsules doubled
    the cost of a frame under llvmpipe, lines cost nothing measurable (docs/videos.md)."""
    geom = _add_geom(scene, mujoco.mjtGeom.mjGEOM_LINE, (pixels, 0, 0), a, rgba=rgba, label=label)
    if geom is not None:
        mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_LINE, pixels, np.asarray(a, dtype=np.float64),
                             np.asarray(b, dtype=np.float64))


class Marks:
    """What a video draws beside the beam so that a viewer sees the outcome (the mode's
    :class:`~beamloco.envs.modes.config.Shot` says which): the trail of the centre of mass on the ground, the start
    (a ring and a translucent ghost of the start pose), a ground scale bar, a height ruler, shadows under the
    segments, a water surface, and stretches of the beam in their own colour (:data:`STRETCHES`).

    All of it is decorative geoms added to the scene after ``mjv_updateScene`` (:meth:`add`) and colours of the
    beam's geoms in the scene, never the model: the physics cannot see them.  Everything follows from the recorded
    states: :meth:`begin` takes the start from a state, :meth:`extend` adds a centre of mass to the trail."""

    def __init__(self, model: mujoco.MjModel, spec: ModeSpec, bodies: np.ndarray, backdrop: Backdrop,
                 height: int = DEFAULT_HEIGHT) -> None:
        self.spec, self.shot, self.backdrop = spec, spec.filming, backdrop
        self._pixels = max(2.0, round(LINE_PIXELS * height))
        bodies = np.asarray(bodies, dtype=int)
        boxes = [[g for g in range(int(model.body_geomadr[b]), int(model.body_geomadr[b] + model.body_geomnum[b]))
                  if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX] for b in bodies]
        self._boxes = np.array([g for gs in boxes for g in gs], dtype=int)
        """The beam's box geoms (what its ghost and its shadows are made of)."""
        self._sizes = model.geom_size[self._boxes].copy()
        beams = [bodies[: spec.n_segments]] + ([bodies[spec.n_segments:]] if len(bodies) > spec.n_segments else [])
        self.stretch_rgba: dict[int, tuple[float, ...]] = {}
        """Box geom id -> its colour, for every segment in a :data:`STRETCHES` range."""
        body_boxes = dict(zip(bodies.tolist(), boxes))
        for field, rgba in STRETCHES:
            ranges = getattr(spec, field, ()) or ()
            for beam in beams:
                for i in stretch_segments(ranges, len(beam)):
                    for g in body_boxes[int(beam[i])]:
                        self.stretch_rgba[g] = rgba
        self._material = int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_MATERIAL, "water_surface"))
        self.start_com: np.ndarray | None = None
        self._ghost: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        self.path: list[np.ndarray] = []
        """The trail so far: centres of mass (m), one each ``length / 200`` travelled."""
        self.com: np.ndarray | None = None
        """The latest centre of mass given (m)."""
        self.ruler: tuple[np.ndarray, float] | None = None
        """Where the height ruler stands (foot, m) and its height (m); placed by :meth:`place_ruler`."""

    def begin(self, data: mujoco.MjData, com: np.ndarray) -> None:
        """Take the start from ``data`` (kinematics done) with centre of mass ``com`` (m); the trail restarts."""
        self.start_com = np.array(com, dtype=np.float64)
        self.com = self.start_com.copy()
        self.path = [self.start_com.copy()]
        self._ghost = merged_boxes(data.geom_xpos[self._boxes], data.geom_xmat[self._boxes], self._sizes)

    def extend(self, com: np.ndarray) -> None:
        """The centre of mass ``com`` (m) of the next state drawn: the trail grows once it moved on."""
        com = np.array(com, dtype=np.float64)
        self.com = com
        if not self.path:
            self.path = [com.copy()]
        elif np.linalg.norm(com[:2] - self.path[-1][:2]) >= self.spec.length / 200:
            self.path.append(com.copy())

    def place_ruler(self, points: np.ndarray) -> None:
        """Stand the height ruler (``Shot.height_scale``) left of everything in ``points`` (m, (n, 3): what the
        camera frames), on the ground, a round height above the highest point."""
        if not self.shot.height_scale:
            return
        points = np.reshape(np.asarray(points, dtype=np.float64), (-1, 3))
        ground = self.backdrop.ground
        high = float(points[:, 2].max()) - ground
        step = nice_length(max(high, 1e-3) / 4)
        top = step * math.ceil(high / step + 1e-9)
        margin = 0.15 * top + 0.05 * self.spec.length
        foot = np.array([points[:, 0].min() - margin, float(np.median(points[:, 1])), ground])
        self.ruler = (foot, top)

    def frame_points(self) -> np.ndarray:
        """Points (m) of the marks a fixed camera must keep in frame (the ruler's ends, the start ring)."""
        out = []
        if self.ruler is not None:
            foot, top = self.ruler
            out += [foot, foot + [0.0, 0.0, top]]
        if self.start_com is not None and self.shot.start:
            out.append(self._on_ground(self.start_com))
        return np.array(out).reshape(-1, 3)

    def footer(self) -> str:
        """The progress, for the frame's bottom line: the centre of mass's rise for a climb, else its distance
        over the ground from the start."""
        if self.start_com is None or self.com is None:
            return ""
        if self.shot.height_scale:
            return f"centre of mass {self.com[2] - self.start_com[2]:+.3f} m up from the start"
        return f"centre of mass {np.linalg.norm(self.com[:2] - self.start_com[:2]):.3f} m from the start"

    def _on_ground(self, p: np.ndarray) -> np.ndarray:
        return np.array([p[0], p[1], self.backdrop.ground + LIFT])

    def add(self, scene: mujoco.MjvScene, data: mujoco.MjData, camera: TrackingCamera) -> None:
        """Add the marks to ``scene`` (after ``mjv_updateScene`` of ``data``, viewed by ``camera``)."""
        self._colour_stretches(scene)
        width = TICK * camera.camera.distance
        shot = self.shot
        if self.backdrop.shadows:
            self._add_shadows(scene, data)
        if shot.start:
            # a little smaller than the beam: where the beam still lies over its ghost the ghost is inside it,
            # hidden, and the two never fight for the same pixels
            for pos, mat, size in self._ghost:
                _add_geom(scene, mujoco.mjtGeom.mjGEOM_BOX, GHOST_SHRINK * size, pos, mat, GHOST_RGBA)
        if shot.start and self.start_com is not None:
            ring = max(0.04 * self.spec.length, 3 * width)
            _add_geom(scene, mujoco.mjtGeom.mjGEOM_CYLINDER, (ring, LIFT / 2, 0), self._on_ground(self.start_com),
                      rgba=START_RGBA)
        if shot.trail and len(self.path) > 0:
            pts = [self._on_ground(p) for p in self.path] + ([self._on_ground(self.com)] if self.com is not None else [])
            for a, b in zip(pts[:-1], pts[1:]):
                if np.linalg.norm(b - a) > 1e-9:
                    _add_line(scene, a, b, self._pixels, TRAIL_RGBA)
        if shot.ground_scale:
            self._add_ground_scale(scene, camera, width)
        if self.ruler is not None:
            self._add_ruler(scene, width)
        if self.backdrop.surface is not None:
            geom = _add_geom(scene, mujoco.mjtGeom.mjGEOM_BOX, (50.0, 50.0, 1e-4),
                             (camera.camera.lookat[0], camera.camera.lookat[1], self.backdrop.surface),
                             rgba=SURFACE_RGBA)
            if geom is not None and self._material >= 0:
                geom.matid = self._material

    def _colour_stretches(self, scene: mujoco.MjvScene) -> None:
        if not self.stretch_rgba:
            return
        for i in range(scene.ngeom):
            geom = scene.geoms[i]
            if geom.objtype == mujoco.mjtObj.mjOBJ_GEOM and geom.objid in self.stretch_rgba:
                geom.rgba[:] = self.stretch_rgba[geom.objid]

    def _add_shadows(self, scene: mujoco.MjvScene, data: mujoco.MjData) -> None:
        """Each box's footprint on the ground (the rectangle round its vertical projection), drawn dark."""
        for g, half in zip(self._boxes, self._sizes):
            mat = data.geom_xmat[g].reshape(3, 3)
            if data.geom_xpos[g][2] - np.abs(mat[2]) @ half < self.backdrop.ground + SHADOW_CLEARANCE:
                continue  # on the ground: its shadow would be under it, hidden (and cost a translucent geom)
            axis = mat[:2, 0]
            norm = float(np.linalg.norm(axis))
            u = axis / norm if norm > 1e-9 else np.array([1.0, 0.0])
            v = np.array([-u[1], u[0]])
            hu = float(np.abs(u @ mat[:2]) @ half)
            hv = float(np.abs(v @ mat[:2]) @ half)
            rot = np.array([[u[0], v[0], 0.0], [u[1], v[1], 0.0], [0.0, 0.0, 1.0]])
            pos = self._on_ground(data.geom_xpos[g])
            pos[2] -= LIFT / 2  # under the trail
            _add_geom(scene, mujoco.mjtGeom.mjGEOM_BOX, (hu, hv, 1e-5), pos, rot, SHADOW_RGBA)

    def _add_ground_scale(self, scene: mujoco.MjvScene, camera: TrackingCamera, width: float) -> None:
        """A round length on the ground at the frame's lower right, along the frame's horizontal."""
        forward, up, right = camera.axes()
        half = math.tan(math.radians(0.5 * camera.fovy))
        eye = camera.camera.lookat - camera.camera.distance * forward
        ray = forward + 0.45 * camera.aspect * half * right - 0.8 * half * up
        if ray[2] >= -1e-6 or eye[2] <= self.backdrop.ground:
            return  # the ground is not under that part of the frame
        hit = eye + ray * (self.backdrop.ground - eye[2]) / ray[2]
        along = np.array([right[0], right[1], 0.0])
        along /= np.linalg.norm(along)
        view_width = 2.0 * float(np.linalg.norm(hit - eye)) * camera.aspect * half
        bar = nice_length(0.2 * view_width)
        a, b = self._on_ground(hit), self._on_ground(hit + bar * along)
        _add_line(scene, a, b, self._pixels)
        tick = np.array([0.0, 0.0, 4 * width])
        for end in (a, b):
            _add_line(scene, end, end + tick, self._pixels)
        # the label (drawn from its point rightward) over the bar's left half, raised in the frame
        lift = 0.06 * float(np.linalg.norm(hit - eye)) * half * up
        _add_geom(scene, mujoco.mjtGeom.mjGEOM_SPHERE, (width, 0, 0), 0.75 * a + 0.25 * b + lift, rgba=(0, 0, 0, 0),
                  label=metres(bar))

    def _add_ruler(self, scene: mujoco.MjvScene, width: float) -> None:
        """The height ruler: a post from the ground, a tick and a label at every round height."""
        foot, top = self.ruler
        _add_line(scene, foot, foot + [0.0, 0.0, top], self._pixels)
        step, labelled = nice_length(top / 4), nice_length(top / 2)
        for k in range(int(round(top / step)) + 1):
            z = foot + [0.0, 0.0, k * step]
            label = k > 0 and abs(k * step / labelled - round(k * step / labelled)) < 1e-6
            _add_line(scene, z, z + [4 * width, 0.0, 0.0], self._pixels, label=metres(k * step) if label else "")
        if self.start_com is not None and self.com is not None:  # the centre of mass's height, start and now
            for p, rgba in ((self.start_com, START_RGBA), (self.com, TRAIL_RGBA)):
                z = np.array([foot[0], foot[1], p[2]])
                _add_line(scene, z - [3 * width, 0.0, 0.0], z + [3 * width, 0.0, 0.0], 2 * self._pixels, rgba)


class BeamView:
    """A :class:`FrameRenderer`, a :class:`TrackingCamera` and the :class:`Marks` for one environment's model (what
    ``BeamEnv.render`` and the videos use): ``bodies`` are its segment bodies (both beams of a sled), ``ds`` its
    segment length (m), ``backdrop`` what its medium shows (a water surface, a tint).

    A ``backdrop.tint`` is set as the model's fog (``model.vis``, visual only) before the renderer is made, since
    MuJoCo reads it into the GL context."""

    def __init__(self, model: mujoco.MjModel, spec: ModeSpec, bodies: np.ndarray, ds: float,
                 height: int = DEFAULT_HEIGHT, width: int = DEFAULT_WIDTH, backdrop: Backdrop = Backdrop()) -> None:
        # a fixed view keeps what it frames below the title (the top lines, drawn half transparent over it)
        top = TITLE_CLEAR if spec.filming.framing == "fixed" else None
        self.tracker = TrackingCamera(spec, fovy=float(model.vis.global_.fovy), aspect=width / height, top=top)
        if backdrop.tint is not None:
            extent = max(float(model.stat.extent), 1e-6)
            model.vis.rgba.fog[:] = (*backdrop.tint, 1.0)
            model.vis.map.fogstart = 0.6 * self.tracker.base_distance / extent
            model.vis.map.fogend = 4.0 * self.tracker.base_distance / extent
        self.model = model
        self.renderer = FrameRenderer(model, height, width)
        if backdrop.tint is not None:
            self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_FOG] = True
        self.bodies, self.radii = beam_bodies(model, spec, bodies, ds)
        self.marks = Marks(model, spec, bodies, backdrop, height)
        self._time: float | None = None

    def render(self, data: mujoco.MjData, com: np.ndarray, title: str | None = None) -> np.ndarray:
        """The state ``data`` (centre of mass ``com``, m), the camera moved on and the trail extended (live: no
        look-ahead; a reset, time going back, restarts the marks)."""
        time = float(data.time)
        if self._time is None or time < self._time:
            self.marks.begin(data, com)
            self.marks.place_ruler(data.xpos[self.bodies])
        self._time = time
        self.marks.extend(com)
        points = np.concatenate([data.xpos[self.bodies], self.marks.frame_points()])
        radii = np.concatenate([self.radii, np.zeros(len(points) - len(self.radii))])
        camera = self.tracker.update(com, time, points, radii)
        return self._draw(data, camera, title)

    def draw(self, data: mujoco.MjData, title: str | None = None) -> np.ndarray:
        """``data`` from the camera where it is (placed by :meth:`TrackingCamera.set`), the marks as they are (the
        caller gave them the start and the trail: :meth:`Marks.begin`, :meth:`Marks.extend`)."""
        return self._draw(data, self.tracker.camera, title)

    def _draw(self, data: mujoco.MjData, camera: mujoco.MjvCamera, title: str | None) -> np.ndarray:
        if self.marks.backdrop.cull is not None:
            self.marks.backdrop.cull(self.model, data, data.xpos[self.bodies])
        return self.renderer.render(data, camera, title, lambda scene: self.marks.add(scene, data, self.tracker),
                                    self.marks.footer())

    def close(self) -> None:
        self.renderer.close()
