"""Videos and frames: the MP4s open and show the beam moving, the camera keeps it in view, the overlay is drawn,
the contact sheet holds every mode, and no GL context exists when no video is asked for."""

from __future__ import annotations

import json

import imageio.v3 as iio
import numpy as np
import pytest

from beamloco import cli
from beamloco.envs import render
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.modes import MODES


@pytest.fixture(scope="module")
def gl() -> None:
    try:
        render.probe_backend()
    except render.RenderBackendError as err:  # pragma: no cover - machines without any off-screen OpenGL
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
        titled = render.render_env(env, render.overlay_title(env.mode, 3.2))
    finally:
        env.close()
    assert plain.shape == titled.shape == (120, 160, 3)
    changed = np.abs(plain.astype(int) - titled).sum(axis=2) > 30
    ys, xs = np.nonzero(changed)
    assert changed.sum() > 50 and ys.max() < 60 and xs.min() < 20, "text at the top left, nowhere else"
    assert render.overlay_title(env.mode, 3.2).endswith(f"t = 3.20 s   cycle {3.2 / env.mode.period:.2f}")
    assert env._renderer is None


def test_tracking_camera_follows_with_a_lag():
    spec = MODES["Crawl"]
    cam = render.TrackingCamera(spec, follow_time=1.0, max_lag=10.0)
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
    cam = render.TrackingCamera(spec)
    assert cam.camera.distance > spec.length and -90 < cam.camera.elevation < 0
    assert render.overlay_title(spec, 0.0).startswith(f"{spec.name} ({spec.figure})")
    times = render.keyframe_times(spec, spec.episode_seconds, 4)
    assert times[0] == 0 and times[-1] < spec.episode_seconds and np.all(np.diff(times) > 0)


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

    monkeypatch.setattr(render, "FrameRenderer", refuse)
    run = cli.run_mode(MODES["Crawl"], {}, cycles=0.25)
    assert run.result is not None and run.video is None and not run.keyframes


def test_egl_failure_falls_back_to_osmesa_or_says_what_to_install(monkeypatch, capsys):
    def broken() -> None:
        raise render.RenderBackendError("off-screen rendering through MUJOCO_GL=egl failed: simulated")

    calls = []
    monkeypatch.setattr(render, "probe_backend", broken)
    monkeypatch.setattr(render, "gl_backend", lambda: "egl")
    monkeypatch.delenv("BEAMLOCO_GL_FALLBACK", raising=False)
    monkeypatch.setattr(cli.subprocess, "call", lambda cmd, env: calls.append((cmd, env)) or 0)

    monkeypatch.setattr(render, "osmesa_available", lambda: True)
    assert cli.main(["run", "Crawl", "--video", "x.mp4"]) == 0
    (cmd, env), = calls
    assert cmd[1:] == ["-m", "beamloco", "run", "Crawl", "--video", "x.mp4"]
    assert env["MUJOCO_GL"] == "osmesa" and env["BEAMLOCO_GL_FALLBACK"] == "1"
    assert "falling back to OSMesa" in capsys.readouterr().err

    monkeypatch.setattr(render, "osmesa_available", lambda: False)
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
    with pytest.raises(render.RenderBackendError, match="libegl1.*libosmesa6"):
        env.render()
    env.close()
