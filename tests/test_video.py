"""Videos and frames: the MP4s open and show the beam moving, the camera keeps it in view, the overlay is drawn,
the contact sheet holds every mode, and no GL context exists when no video is asked for."""

from __future__ import annotations

import json

import imageio.v2 as imageio
import imageio.v3 as iio
import mujoco
import numpy as np
import pytest

from beamloco import cli, reproduce
from beamloco.envs import render, view
from beamloco.envs.constants import AIRBORNE_CLEARANCE
from beamloco.envs.model import build_model
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.modes import MODES
from beamloco.envs.runner import run_paper_gait


@pytest.fixture(scope="module")
def gl() -> None:
    try:
        view.probe_backend()
    except view.RenderBackendError as err:  # pragma: no cover - machines without any off-screen OpenGL
        pytest.skip(str(err))


def beam_pixels(frame: np.ndarray) -> tuple[int, int]:
    """Pixels of the paper's colouring: (cyan-ish: the tail, orange-ish: the head).  The floor is grey."""
    r, g, b = (frame[..., i].astype(int) for i in range(3))
    cyan = (b > 120) & (g > 100) & (r < 90)
    orange = (r > 150) & (b < 90) & (r - g > 40)
    return int(cyan.sum()), int(orange.sum())


def test_run_writes_an_mp4_that_shows_the_beam_moving(gl, tmp_path, capsys):
    path = tmp_path / "crawl.mp4"
    seconds, fps, width, height = 1.5, 20, 320, 240
    code = cli.main(["run", "Crawl", "--seconds", str(seconds), "--video", str(path),
                     "--width", str(width), "--height", str(height), "--fps", str(fps)])
    assert code in (0, 1)
    frames = iio.imread(path)  # (n, h, w, 3)
    assert frames.shape == (int(round(seconds * fps)) + 1, height, width, 3)
    assert iio.immeta(path)["fps"] == pytest.approx(fps)
    diffs = [np.abs(frames[i].astype(int) - frames[0]).mean() for i in range(1, len(frames))]
    assert max(diffs) > 2.0, "frames must differ: the beam moves"
    for frame in (frames[0], frames[len(frames) // 2], frames[-1]):
        cyan, orange = beam_pixels(frame)
        assert cyan > 20 and orange > 20, "the tracking camera keeps the cyan-to-orange beam in view"
    assert f"{len(frames)} frames" in capsys.readouterr().out


def test_reproduce_writes_videos_contact_sheet_and_frames(gl, tmp_path):
    out = tmp_path / "results"
    code = cli.main(["reproduce", "--modes", "Crawl", "--out", str(out), "--seconds", "1",
                     "--width", "160", "--height", "120", "--fps", "10", "--no-progress"])
    assert code in (0, 1)
    doc = json.loads((out / "results.json").read_text())
    (entry,) = doc["modes"]
    assert entry["video"] == "Crawl.mp4" and entry["video_frames"] == 11
    assert iio.imread(out / "Crawl.mp4").shape == (11, 120, 160, 3)
    sheet = iio.imread(out / "contact_sheet.png")
    assert sheet.shape[0] > 120 // 2 and sheet.shape[1] >= 4 * 160  # one row of four full-size thumbnails
    assert iio.imread(out / "frames" / "Crawl.png").shape == (120, 160, 3)
    assert len(entry["keyframe_times"]) == 4
    report = (out / "REPORT.md").read_text()
    assert "[Crawl.mp4](Crawl.mp4)" in report and "contact_sheet.png" in report


def test_overlay_text_is_burned_into_the_frame(gl):
    env = BeamEnv("Crawl", render_mode="rgb_array", render_width=160, render_height=120)
    env.reset(seed=0)
    try:
        plain = env.render()
        titled = env.frame(view.overlay_title(env.mode, 3.2))
    finally:
        env.close()
    assert plain.shape == titled.shape == (120, 160, 3)
    changed = np.abs(plain.astype(int) - titled).sum(axis=2) > 30
    ys, xs = np.nonzero(changed)
    assert changed.sum() > 50 and ys.max() < 60 and xs.min() < 20, "text at the top left, nowhere else"
    assert view.overlay_title(env.mode, 3.2).endswith(f"t = 3.20 s   cycle {3.2 / env.mode.period:.2f}")


@pytest.mark.parametrize("name, sky", [("Crawl", False), ("Spin", False), ("Swim", False), ("WallClimb", True)])
def test_the_sky_is_skipped_only_where_the_ground_hides_all_of_it(gl, name, sky):
    """Where every ray of the view meets the ground (a floor, Swim's seabed) the frame without the sky is the same,
    pixel for pixel, as with it; a near-level view of a climb draws it."""
    env = BeamEnv(name, render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(5):
        env.step(np.zeros(env.action_space.shape))
    env.render()  # the first frame starts the marks (a one-point trail)
    frame = env.render()
    renderer = env._view.renderer
    assert renderer.ground is not None
    assert bool(renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SKYBOX]) == sky
    renderer.always_sky = True
    with_sky = env.render()
    np.testing.assert_array_equal(frame, with_sky)  # drawn in both, or hidden in both
    if sky:  # and it is there: the pale sky in the top row, not black
        assert frame[0].mean() > 150
    env.close()


def test_tracking_camera_follows_with_a_lag():
    spec = MODES["Crawl"]
    cam = view.TrackingCamera(spec, follow_time=1.0, max_lag=10.0)
    cam.update(np.zeros(3), 0.0)
    cam.update(np.array([1.0, 0.0, 0.0]), 1.0)
    assert cam.camera.lookat[0] == pytest.approx(1 - np.exp(-1.0))
    cam.max_lag = 0.1
    cam.update(np.array([3.0, 0.0, 0.0]), 1.01)  # a jump: the camera keeps up to within max_lag
    assert cam.camera.lookat[0] == pytest.approx(2.9)
    cam.update(np.array([5.0, 0.0, 0.0]), 0.0)  # time went back: a reset snaps the camera
    assert cam.camera.lookat[0] == 5.0
    assert cam.camera.distance > spec.length


@pytest.mark.parametrize("name", list(MODES))
def test_every_mode_gets_a_camera_and_title(name):
    spec = MODES[name]
    cam = view.TrackingCamera(spec)
    assert cam.camera.distance > spec.length and -90 <= cam.camera.elevation < 0
    assert view.overlay_title(spec, 0.0).startswith(f"{spec.name} ({spec.figure})")
    times = render.keyframe_times(spec, spec.episode_seconds, 4)
    assert times[0] == 0 and times[-1] < spec.episode_seconds and np.all(np.diff(times) > 0)
    phases = np.round(np.mod(times, spec.period) / spec.period * 4).astype(int) % 4
    assert sorted(phases) == [0, 1, 2, 3], "four distinct gait phases"


def test_contact_sheet_layout(tmp_path):
    frame = np.full((120, 160, 3), 10, dtype=np.uint8)
    sheet = render.contact_sheet([[frame] * 3, [frame] * 2], tmp_path / "sheet.png", thumb_width=80)
    assert sheet.shape == (2 * (60 + 4) + 4, 3 * (80 + 4) + 4, 3)
    assert np.array_equal(iio.imread(tmp_path / "sheet.png"), sheet)
    assert (sheet[4 + 64 + 10, 4 + 2 * 84 + 10] == 200).all()  # a missing frame is grey
    assert render.downscale(np.arange(16, dtype=np.uint8).reshape(4, 4, 1), 2)[..., 0].tolist() == [[2, 4], [10, 12]]


def test_no_gl_context_without_video(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("a renderer was created for a run without video")

    monkeypatch.setattr(view, "FrameRenderer", refuse)
    run = reproduce.run_mode(MODES["Crawl"], {}, cycles=0.25)
    assert run.result is not None and run.video is None and not run.keyframes


def test_egl_failure_falls_back_to_osmesa_or_says_what_to_install(monkeypatch, capsys):
    def broken() -> None:
        raise view.RenderBackendError("off-screen rendering through MUJOCO_GL=egl failed: simulated")

    calls = []
    monkeypatch.setattr(view, "probe_backend", broken)
    monkeypatch.setattr(view, "gl_backend", lambda: "egl")
    monkeypatch.delenv("BEAMLOCO_GL_FALLBACK", raising=False)
    monkeypatch.setattr(cli.subprocess, "call", lambda cmd, env: calls.append((cmd, env)) or 0)

    monkeypatch.setattr(view, "osmesa_available", lambda: True)
    assert cli.main(["run", "Crawl", "--video", "x.mp4"]) == 0
    (cmd, env), = calls
    assert cmd[1:] == ["-m", "beamloco", "run", "Crawl", "--video", "x.mp4"]
    assert env["MUJOCO_GL"] == "osmesa" and env["BEAMLOCO_GL_FALLBACK"] == "1"
    assert "falling back to OSMesa" in capsys.readouterr().err

    monkeypatch.setattr(view, "osmesa_available", lambda: False)
    assert cli.main(["reproduce", "--modes", "Crawl"]) == 3
    err = capsys.readouterr().err.strip()
    assert err.startswith("beamloco: error:") and "--no-video" in err and len(calls) == 1


def test_renderer_failure_names_the_packages(monkeypatch):
    from mujoco.rendering.classic import gl_context

    class NoContext:
        def __init__(self, *args):
            raise RuntimeError("simulated: no EGL device")

    monkeypatch.setattr(gl_context, "GLContext", NoContext)
    env = BeamEnv("Crawl", render_mode="rgb_array")
    env.reset(seed=0)
    with pytest.raises(view.RenderBackendError, match="libegl1.*libosmesa6"):
        env.render()
    env.close()


# ----------------------------------------------------------------------------------------- framing the whole beam
def saturated_border_pixels(frame: np.ndarray, border: int = 2) -> int:
    """Pixels of a coloured (beam) surface on the frame's outer ``border`` rows and columns (floor, sky and overlay
    are grey or pale; the trail, magenta, and the start ring, green, are not the beam's cyan to orange)."""
    f = frame.astype(int)
    r, g, b = f[..., 0], f[..., 1], f[..., 2]
    marks = ((r > g + 40) & (b > g + 20)) | ((g > r + 40) & (g > b + 40))
    sat = (f.max(axis=-1) - f.min(axis=-1) > 60) & ~marks
    edge = np.zeros(sat.shape, dtype=bool)
    edge[:border], edge[-border:], edge[:, :border], edge[:, -border:] = True, True, True, True
    return int((sat & edge).sum())


def outside_frustum(model, track, i: int, aspect: float) -> float:
    """How far (m, > 0: outside) the worst segment sphere of frame ``i`` of a :class:`~render.CameraTrack` is outside
    the field of view of MuJoCo's own camera there (``mjv_updateScene``'s GL camera and frustum)."""
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:], cam.distance = track.lookat[i], track.distance[i]
    cam.azimuth, cam.elevation = track.azimuth, track.elevation
    scene = mujoco.MjvScene(model, maxgeom=1000)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    mujoco.mjv_updateScene(model, data, mujoco.MjvOption(), None, cam, mujoco.mjtCatBit.mjCAT_ALL, scene)
    gl = scene.camera[0]
    forward, up = np.array(gl.forward), np.array(gl.up)
    right = np.cross(forward, up)
    rel = track.points[i] - np.array(gl.pos)
    ty = (gl.frustum_top - gl.frustum_bottom) / 2 / gl.frustum_near
    tx = ty * aspect
    assert abs(gl.frustum_top + gl.frustum_bottom) < 1e-9 and gl.frustum_center == 0
    z = rel @ forward
    worst = -np.inf
    for lateral, t in ((rel @ right, tx), (rel @ up, ty)):
        # signed distance of each sphere beyond the frustum's side planes |lateral| = t z
        worst = max(worst, float(np.max((np.abs(lateral) - t * z) / np.hypot(1, t) + track.radii)))
    return worst


def test_camera_keeps_every_segment_in_frame_through_a_jump(gl, tmp_path):
    """JumpBackward's beam stands up and flips end over end (its tail left the top of the frame at 2.1-2.5 s): the
    camera widens ahead of it, smoothly, and every segment stays inside every frame."""
    spec = MODES["JumpBackward"]
    path = tmp_path / "jump.mp4"
    rec = render.VideoRecorder(path, spec, fps=15)
    run_paper_gait(spec.name, on_frame=rec, frame_every=1, render_width=160, render_height=120)
    rec.close()
    frames = iio.imread(path)
    assert len(frames) == rec.n_frames == int(spec.episode_seconds * 15) + 1
    touching = [i for i, f in enumerate(frames) if saturated_border_pixels(f) > 0]
    assert not touching, f"the beam touches the frame's edge at t = {[i / 15 for i in touching]} s"
    track = rec.track
    model = BeamEnv(spec.name).model
    worst = max(outside_frustum(model, track, i, 160 / 120) for i in range(len(track.times)))
    assert worst < 0, f"a segment is {worst:.3f} m outside the field of view"
    base = view.TrackingCamera(spec).base_distance
    assert track.distance.min() == pytest.approx(base) and track.distance.max() > 1.1 * base, "widens for the jump"
    step = np.abs(np.diff(np.log(track.distance)))
    assert np.all(step <= np.diff(track.times) / 1.0 + 1e-9), "never faster than a factor e per zoom_time (1 s)"


def test_camera_plan_keeps_the_fixed_distance_when_the_beam_fits_and_widens_ahead_of_need():
    spec = MODES["Crawl"]
    cam = view.TrackingCamera(spec)
    times = np.arange(0.0, 3.0, 0.05)
    flat = np.stack([np.linspace(-0.5, 0.5, 20), np.zeros(20), np.full(20, 0.025)], axis=1)
    up = np.stack([np.zeros(20), np.zeros(20), np.linspace(0.0, 1.2, 20)], axis=1)  # the beam standing up at 2 s
    points = [up if abs(t - 2.0) < 0.03 else flat for t in times]
    lookats, dist = cam.plan(times, [p.mean(axis=0) for p in points], points, 0.03)
    i_up = int(np.argmin(np.abs(times - 2.0)))
    assert dist[0] == cam.base_distance and dist[-1] == pytest.approx(cam.base_distance, rel=0.2)
    assert dist[i_up] == pytest.approx(cam.fit_distance(up, 0.03, lookats[i_up])) and dist[i_up] > cam.base_distance
    assert cam.base_distance < dist[i_up - 5] < dist[i_up], "widening starts before the beam stands up"
    live = view.TrackingCamera(spec)
    live.update(flat.mean(axis=0), 0.0, flat, 0.03)
    assert live.camera.distance == live.base_distance, "a beam that fits keeps the existing look"


# ---------------------------------------------------------------------------------------------- keyframes
def test_keyframes_are_picked_from_the_runs_events():
    spec = MODES["Crawl"]
    t = np.arange(0.0, 16.0 + 1e-9, 1 / 30)
    flat = {"time": t, "com_z": np.full(t.size, 0.025), "airborne": np.zeros(t.size, bool), "turn": np.zeros(t.size)}
    picked = render.pick_keyframes(spec, flat, 4)
    assert [label for _, label in picked] == ["start", "phase", "phase", "end"]
    phases = {round((t[i] % spec.period) / spec.period * 4) % 4 for i, _ in picked[1:3]}
    assert len(phases) == 2 and 0 not in phases, "steady gait: frames at distinct gait phases"
    jump = dict(flat, com_z=0.025 + 0.5 * np.exp(-((t - 5.5) / 0.3) ** 2), airborne=(t > 5.0) & (t < 6.0))
    labels = dict((label, t[i]) for i, label in render.pick_keyframes(spec, jump, 4))
    assert set(labels) == {"start", "take-off", "apex", "landing"}, "a leap's own events before the end"
    assert labels["take-off"] == pytest.approx(5.0, abs=0.05) and labels["apex"] == pytest.approx(5.5, abs=0.05)
    assert labels["landing"] == pytest.approx(6.0, abs=0.05)
    labels = dict((label, t[i]) for i, label in render.pick_keyframes(spec, jump, 5))
    assert set(labels) == {"start", "take-off", "apex", "landing", "end"}
    flip = dict(flat, turn=np.pi * np.clip((t - 2.0) / 2.0, 0, 1))
    labels = dict((label, t[i]) for i, label in render.pick_keyframes(spec, flip, 4))
    assert labels["turn"] == pytest.approx(3.0, abs=0.05), "mid-turn"
    assert [label for _, label in render.pick_keyframes(spec, jump, 1)] == ["apex"]
    spin = dict(flat, heading=-0.3 * t)
    labels = dict((label, t[i]) for i, label in render.pick_keyframes(spec, spin, 4))
    assert labels["turn"] == pytest.approx(8.0, abs=0.05), "mid-turn of a turn on the ground"


def test_hop_keyframes_show_it_in_the_air(gl):
    """Keyframes only (no video file): one of them is inside the run's measured airborne interval."""
    spec = MODES["Hop"]
    rec = render.VideoRecorder(None, spec, keyframes=4)
    airborne: list[float] = []

    def hook(env):
        rec(env)
        if env.ground_contacts() == 0 and env.lowest_point() > AIRBORNE_CLEARANCE:
            airborne.append(float(env.data.time))

    res = run_paper_gait(spec.name, on_frame=hook, frame_every=1, render_width=160, render_height=120)
    rec.close()
    assert res.metrics["airborne_time"] > 0 and airborne
    times = [t for t, _ in rec.keyframes]
    assert len(times) == 4 and times[0] == 0 and times[-1] == pytest.approx(spec.episode_seconds)
    assert all(f.shape == (120, 160, 3) for _, f in rec.keyframes) and rec.n_frames == 0
    in_air = [t for t in times if min(abs(t - a) for a in airborne) < 0.5 * spec.control_dt]
    assert in_air, f"no keyframe in the air: keyframes at {times}, airborne {airborne[0]:.2f}-{airborne[-1]:.2f} s"
    assert {"apex", "landing"} <= set(rec.keyframe_labels)


# ------------------------------------------------------------------------------------------- frame count
@pytest.mark.parametrize("fps, playback", [(24.0, 1.5), (7.0, 0.5)])
def test_frame_count_printed_is_the_mp4s(gl, tmp_path, capsys, fps, playback):
    """A control step (0.02 s) that does not divide the frame time, playback != 1."""
    path = tmp_path / "crawl.mp4"
    code = cli.main(["run", "Crawl", "--seconds", "2.5", "--video", str(path), "--width", "64", "--height", "48",
                     "--fps", str(fps), "--playback", str(playback), "--no-progress"])
    assert code in (0, 1)
    n = len(iio.imread(path))
    assert n == int(2.5 / (playback / fps) + 1e-6) + 1
    assert f"({n} frames" in capsys.readouterr().out


def test_a_long_run_plays_faster_and_says_so(gl, tmp_path, monkeypatch, capsys):
    """Past LONGEST_REAL_TIME_VIDEO of simulated time a video plays at the smallest whole factor that keeps it within
    that length: half the frames, the factor in the frame's text, in ``run``'s line and in the results."""
    assert [render.video_playback(d) for d in (0.0, 4.0, 20.0, 20.5, 40.0, 41.0)] == [1, 1, 1, 2, 2, 3]
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="duration"):
            render.video_playback(bad)
    assert "2x speed" in view.overlay_title(MODES["Crawl"], 1.0, 2.0)
    assert "speed" not in view.overlay_title(MODES["Crawl"], 1.0)
    monkeypatch.setattr(render, "LONGEST_REAL_TIME_VIDEO", 1.0)
    titles: list[str] = []
    draw = view.BeamView.draw
    monkeypatch.setattr(view.BeamView, "draw", lambda self, data, title=None: titles.append(title) or draw(
        self, data, title))
    path = tmp_path / "crawl.mp4"
    assert cli.main(["run", "Crawl", "--seconds", "1.5", "--video", str(path), "--width", "64", "--height", "48",
                     "--fps", "10", "--no-progress"]) in (0, 1)
    n = len(iio.imread(path))
    assert n == int(1.5 / (2.0 / 10) + 1e-6) + 1  # 2x: a frame every 0.2 s simulated
    assert "2x real time" in capsys.readouterr().out
    assert titles and all("2x speed" in t for t in titles)
    run = reproduce.run_mode(MODES["Crawl"], {}, cycles=0.5, video=tmp_path / "c.mp4", width=64, height=48, fps=10,
                             playback=1.0)  # an explicit speed is kept
    assert run.video_playback == 1.0 and run.video_frames == 11


def test_frame_count_when_drawing_fails_part_way(gl, tmp_path, monkeypatch):
    """The count is what the file holds, not what the run asked for, and an older file at the path is replaced."""
    path = tmp_path / "crawl.mp4"
    with imageio.get_writer(path, fps=10, macro_block_size=2) as old:  # a stale video from an earlier run
        for _ in range(3):
            old.append_data(np.zeros((48, 64, 3), np.uint8))
    render_frame = view.FrameRenderer.render
    drawn = []

    def failing(self, *args, **kwargs):
        if len(drawn) == 5:
            raise RuntimeError("simulated: GL lost")
        drawn.append(1)
        return render_frame(self, *args, **kwargs)

    monkeypatch.setattr(view.FrameRenderer, "render", failing)
    run = reproduce.run_mode(MODES["Crawl"], {}, cycles=1.0, video=path, width=64, height=48, fps=10)
    assert run.error and "GL lost" in run.error
    assert run.video == path and run.video_frames == len(iio.imread(path)) == 5
    assert not list(tmp_path.glob(".*partial*"))


# ---------------------------------------------------------------------------------------------- the sled
def test_sled_cross_link_is_visual_only():
    spec = MODES["SledRollOver"]
    env = BeamEnv(spec.name)
    m = env.model
    g = m.geom("beam2_crosslink").id
    assert m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0 and m.geom_group[g] <= 2
    assert m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE
    # the documented masses: two beams of density rho, section h x d, lengths L and L2
    beams = spec.density * spec.height * spec.width * (spec.length + spec.sled.beam2_length)
    assert m.body_mass.sum() == pytest.approx(beams, rel=1e-12)
    # the same model without the bar: identical masses and inertias, a bit-identical trajectory under load
    mj, _, _ = build_model(spec)
    mj.delete(mj.geom("beam2_crosslink"))
    bare = mj.compile()
    assert bare.ngeom == m.ngeom - 1
    assert np.array_equal(bare.body_mass, m.body_mass) and np.array_equal(bare.body_inertia, m.body_inertia)
    rng = np.random.default_rng(0)
    ctrl = rng.uniform(m.actuator_ctrlrange[:, 0], m.actuator_ctrlrange[:, 1])
    runs = []
    for model in (m, bare):
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        start = data.qpos.copy()
        data.ctrl[:] = ctrl
        mujoco.mj_step(model, data, nstep=300)
        runs.append(data.qpos.copy())
    assert np.abs(runs[0] - start).max() > 1e-3, "the load moved the sled"
    assert np.array_equal(runs[0], runs[1])


def test_sled_cross_link_is_drawn(gl):
    env = BeamEnv("SledRollOver", render_mode="rgb_array", render_width=160, render_height=120)
    env.reset(seed=0)
    try:
        beam_view = env.make_view(120, 160)
        shown = beam_view.render(env.data, env.com())
        beam_view.renderer.option.geomgroup[2] = 0  # hide the bar's group
        hidden = beam_view.draw(env.data)
        beam_view.close()
    finally:
        env.close()
    changed = np.abs(shown.astype(int) - hidden).sum(axis=2) > 60
    assert changed.sum() > 20, "the bar between the beams is in the picture"
    assert shown[changed].max(axis=1).mean() < 100, "drawn dark against the light floor"
