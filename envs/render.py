"""Videos of a :class:`~beamloco.envs.beam_env.BeamEnv` run: recorded states, keyframes, MP4, contact sheet.

Everything here is generic over modes: the camera (:class:`~beamloco.envs.view.TrackingCamera`) takes its angles
and framing from the spec's shot (:attr:`~beamloco.envs.modes.ModeSpec.filming`: tracked or world-anchored) and
frames the beam's recorded segment positions, the marks (:class:`~beamloco.envs.view.Marks`: trail, start, scales)
follow the recorded centre of mass, and the contact sheet's keyframes are picked from the run's own events --
take-off, apex, landing, mid-turn -- or gait phases (:func:`pick_keyframes`), so a mode added to the registry is
filmed with no extra code.  Drawing a frame (backend, renderer, camera, marks) is :mod:`beamloco.envs.view`.

A run without video never creates a GL context; a filmed run records states while it steps and draws them afterwards
(:class:`VideoRecorder`), so filming does not change the measured simulation speed.
"""

from __future__ import annotations

import dataclasses
import math
import os
import pathlib
import time
from typing import Any, Callable, Sequence

import imageio.v2 as imageio
import mujoco
import numpy as np

from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.constants import AIRBORNE_CLEARANCE
from beamloco.envs.modes import ModeSpec
from beamloco.envs.rotations import CONJ, quat_mul, quat_rotvec
from beamloco.envs.view import DEFAULT_FPS, beam_bodies, overlay_title

LONGEST_REAL_TIME_VIDEO = 20.0
"""Seconds of simulated time a video shows in real time by default; a longer run plays faster
(:func:`video_playback`)."""


def video_playback(duration: float) -> float:
    """The default speed of a video of a ``duration`` (s) run: real time (1) up to :data:`LONGEST_REAL_TIME_VIDEO`,
    else the smallest whole factor that brings the video within it (a 40 s turn plays in 20 s at 2x, the factor
    burned into every frame).

    Why: a clip of a slow turn or crawl is easier to follow in a talk, and its progress easier to see, at twice the
    speed; and every frame costs as much to draw and encode as a second of a fast mode's simulation
    (``python scripts/frame_cost.py``), so the main job's longest runs draw half the frames."""
    if not (duration >= 0 and math.isfinite(duration)):
        raise ValueError(f"duration={duration!r} must be a finite number of seconds >= 0")
    return float(max(1, math.ceil(duration / LONGEST_REAL_TIME_VIDEO - 1e-9)))


ENCODER_PRESET = "veryfast"
"""libx264's speed preset for the videos.  At the same quality setting it gives files of about the same size and look
as x264's default (``medium``) for less of the encoder's CPU time, which the modes drawing beside each other in
``make reproduce`` share (``python scripts/frame_cost.py --preset medium`` against the default)."""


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
    whole run to widen ahead of a jump or to frame all a fixed view must hold), gives the marks the start and the
    growing trail, draws and encodes.  So filming never competes with the simulation for the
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
        self.playback = float(playback)
        """How many times faster than real time the video plays (shown in every frame where not 1)."""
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
        """Why each of :attr:`keyframes` was picked: ``start``, ``take-off``, ``apex``, ``landing``, ``turn``,
        ``phase``, ``end`` (``time`` for ``keyframe_times``)."""
        self.signals: dict[str, np.ndarray] = {}
        """Per recorded snapshot (filled by :meth:`close`): ``time`` (s), ``com_z`` (m), ``lowest`` (m), ``contacts``,
        ``airborne``, ``turn`` and ``heading`` (rad, :func:`body_turns`)."""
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
            self._bodies, self._radii = beam_bodies(env.model, env.mode, env.all_segment_bodies, env.layout.ds)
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
        height, width = env.render_size
        if self.path is not None and (height % 2 or width % 2):
            raise ValueError(f"video frame size {width}x{height} must be even (H.264 with yuv420p)")
        times = np.array([s.time for s in snapshots])
        self.signals = {
            "time": times,
            "com_z": np.array([s.com[2] for s in snapshots]),
            "lowest": np.array([s.lowest for s in snapshots]),
            "contacts": np.array([s.contacts for s in snapshots]),
            "airborne": np.array([s.airborne for s in snapshots]),
        }
        self.signals["turn"], self.signals["heading"] = body_turns(np.array([s.quats for s in snapshots]))
        if self._by_time:
            picked = [(i, "time") for i, s in enumerate(snapshots) if s.key]
        else:
            picked = pick_keyframes(self.spec, self.signals, self._n_keys, min_gap=max(0.1, 2 * self.frame_dt))
        labels = dict(picked)
        view = env.make_view(height, width)
        writer: Any = None
        partial = None
        model, data = env.model, env.data
        draw = [i for i, s in enumerate(snapshots) if s.repeat or i in labels]
        try:
            tracker, marks = view.tracker, view.marks
            points = np.array([s.points for s in snapshots])
            _restore(model, data, snapshots[0])
            marks.begin(data, snapshots[0].com)
            marks.place_ruler(points)
            lookats, distances = tracker.plan(times, [s.com for s in snapshots], points, self._radii,
                                              extra=marks.frame_points())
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
                    output_params=["-movflags", "+faststart", "-preset", ENCODER_PRESET],
                )
            done = 0
            for i, snap in enumerate(snapshots):
                marks.extend(snap.com)  # the trail grows with every snapshot, drawn or not
                if not (snap.repeat or i in labels):
                    continue
                done += 1
                _restore(model, data, snap)
                tracker.set(lookats[i], distances[i])
                frame = view.draw(data, overlay_title(self.spec, snap.time, self.playback))
                if i in labels:
                    self.keyframes.append((snap.time, frame))
                    self.keyframe_labels.append(labels[i])
                for _ in range(snap.repeat):  # a control step longer than a video frame: hold the picture
                    writer.append_data(frame)
                    self.n_frames += 1
                if progress is not None:
                    progress(done, len(draw))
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


def _restore(model: mujoco.MjModel, data: mujoco.MjData, snap: _Snapshot) -> None:
    """Put the recorded state ``snap`` into ``data``, with its kinematics."""
    data.time = snap.time
    data.qpos[:] = snap.qpos
    data.mocap_pos[:] = snap.mocap_pos
    data.mocap_quat[:] = snap.mocap_quat
    mujoco.mj_fwdPosition(model, data)


RISE_HEIGHTS = 2.0
"""A centre of mass that rose more than this many beam heights above its start has an ``apex`` keyframe."""
TURN_ANGLE = math.radians(90.0)
"""A body that turned (:func:`body_turns`) more than this has a ``turn`` keyframe (mid-turn)."""


def body_turns(quats: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """How far (rad) the body has turned since the first snapshot, per snapshot, from segment orientations
    ``quats`` (snapshots, segments, 4): the rotation of each segment between snapshots, averaged over the segments
    and summed (so bending, which turns the two halves of an arch opposite ways, cancels, and whole turns add up:
    about pi after a turn-over or a roll-over).  Returned apart: about horizontal axes (the length of that part: a
    turn-over, a roll, a flip) and about the vertical (signed, + = counter-clockwise seen from above: a turn or a
    spin on the ground)."""

    quats = np.asarray(quats, dtype=np.float64)
    total = np.zeros((len(quats), 3))
    for i in range(1, len(quats)):
        step = quat_rotvec(quat_mul(quats[i], quats[i - 1] * CONJ)).mean(axis=0)
        total[i] = total[i - 1] + step
    return np.linalg.norm(total[:, :2], axis=1), total[:, 2]


def flights(airborne: np.ndarray) -> list[tuple[int, int]]:
    """The runs of consecutive airborne snapshots, as ``(first, after_last)`` index pairs."""
    air = np.concatenate([[False], np.asarray(airborne, dtype=bool), [False]])
    edges = np.flatnonzero(np.diff(air.astype(int)))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist()))


def mode_events(spec: ModeSpec, signals: dict[str, np.ndarray]) -> list[tuple[int, str]]:
    """A run's own events, most telling first, as ``(snapshot index, label)``: of its highest flight (the airborne
    run whose lowest point rose highest) the ``apex`` (the lowest point at its highest), the ``landing`` (the first
    snapshot back on the ground) and the ``take-off`` (the first airborne snapshot); a ``turn`` (the first snapshot
    turned by half the largest turn, about horizontal axes or the vertical, if that exceeds :data:`TURN_ANGLE`:
    mid-flip of a turn-over, a roll-over, a jump end over end, mid-turn of a turn or a spin on the ground); without
    a flight, the ``apex`` of a centre of mass that rose more than :data:`RISE_HEIGHTS` beam heights (a crawl's or a
    rise's highest arch)."""
    times = np.asarray(signals["time"], dtype=np.float64)
    k = len(times)
    events: list[tuple[int, str]] = []
    runs = flights(signals["airborne"])
    clearance = np.asarray(signals.get("lowest", signals["com_z"]), dtype=np.float64)
    if runs:
        first, after = max(runs, key=lambda r: float(clearance[r[0]:r[1]].max()))
        events.append((first + int(np.argmax(clearance[first:after])), "apex"))
        if after < k:
            events.append((after, "landing"))
        events.append((first, "take-off"))
    for turn in (np.asarray(signals["turn"], dtype=np.float64), np.abs(signals.get("heading", np.zeros(k)))):
        if turn.max() > TURN_ANGLE:
            events.append((int(np.flatnonzero(turn >= 0.5 * turn.max())[0]), "turn"))
            break
    rise = np.asarray(signals["com_z"]) - signals["com_z"][0]
    if not runs and rise.max() > RISE_HEIGHTS * spec.height:
        events.append((int(np.argmax(rise)), "apex"))
    return events


def pick_keyframes(
    spec: ModeSpec, signals: dict[str, np.ndarray], n: int, min_gap: float = 0.1
) -> list[tuple[int, str]]:
    """``n`` snapshot indices (time order) with a label each, chosen from a run's recorded ``signals`` (``time``,
    ``com_z``, ``lowest``, ``airborne``, ``turn``, ``heading``; see :attr:`VideoRecorder.signals`) with no per-mode
    code: ``start``; the mode's own events (:func:`mode_events`: a leap's apex, landing and take-off, mid-turn, the
    highest arch), as far as there are slots; ``end``; the rest ``phase`` frames at distinct gait phases
    (:func:`keyframe_times`), farthest from those already picked.  So a hop's four frames are its start, take-off,
    apex and landing, a crawl's its start, two gait phases and its end.  Picks closer than ``min_gap`` (s) to
    another are skipped."""
    times = np.asarray(signals["time"], dtype=np.float64)
    k = len(times)
    if n <= 0 or k == 0:
        return []
    events = mode_events(spec, signals)
    chosen: dict[int, str] = {}

    def add(i: int, label: str, gap: float = min_gap) -> None:
        if len(chosen) < n and i not in chosen and all(abs(times[i] - times[j]) >= gap for j in chosen):
            chosen[i] = label

    if n == 1:
        add(*(events[0] if events else (0, "start")))
        return sorted(chosen.items())
    add(0, "start")
    for i, label in events:
        add(i, label)
    add(k - 1, "end", 0.0)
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
