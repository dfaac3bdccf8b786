"""What each family's video shows (issue 27, "videos a viewer understands without the table"): a climb moves the
beam's image up a still frame beside a height ruler; a turn's and a spin's world-anchored view holds the whole path;
a tracked view draws its trail and its start; Swim is seen through a water surface, tinted; every scene has a sky;
a leap casts a shadow and its keyframes show it in the air; a damaged stretch has its own colour.  All drawn at
render time: the model, and so the physics, is the same with or without them (tests/test_rollouts.py)."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from beamloco.envs import render, view
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.model import build_model
from beamloco.envs.modes import MODES, make_spec
from beamloco.envs.modes.config import OVERHEAD, Shot
from beamloco.envs.runner import run_paper_gait
from test_video import gl, outside_frustum  # noqa: F401  (gl: the fixture)

import beamloco


def near(frame: np.ndarray, rgba, tol: int = 45) -> np.ndarray:
    """Pixels within ``tol`` (per channel, 0-255) of the colour ``rgba`` (0-1) shaded between 55 % and 130 %."""
    f = frame.astype(float)
    rgb = np.asarray(rgba[:3], dtype=float) * 255
    scale = (f * rgb).sum(axis=-1) / max((rgb * rgb).sum(), 1e-9)  # the best shading factor per pixel
    ok = (scale > 0.55) & (scale < 1.3)
    return ok & (np.abs(f - scale[..., None] * rgb).max(axis=-1) < tol)


def step_paper_gait(env: BeamEnv, seconds: float, render_every: int) -> list[np.ndarray]:
    """The frames of the paper gait from ``reset(seed=0)`` for ``seconds`` (s), rendered live at the start and
    every ``render_every`` control steps."""
    policy = beamloco.paper_gait(env)
    obs, _ = env.reset(seed=0)
    frames = [env.render()]
    for k in range(int(round(seconds / env.mode.control_dt))):
        obs, *_ = env.step(policy(obs))
        if (k + 1) % render_every == 0:
            frames.append(env.render())
    return frames


# --------------------------------------------------------------------------------------------- the data
def test_every_mode_has_a_shot_and_it_is_not_an_override():
    for name, spec in MODES.items():
        shot = spec.filming
        assert isinstance(shot, Shot) and -math.pi / 2 <= shot.elevation < 0, name
        if spec.structure is not None:
            assert shot.framing == "fixed" and shot.height_scale, f"{name}: a climb is filmed world-anchored"
    for name in ("SlitherTurn", "Spin"):
        assert MODES[name].filming == OVERHEAD
    with pytest.raises(ValueError, match="unknown parameter.*shot"):
        make_spec("Crawl", shot=OVERHEAD)


def test_a_bad_shot_is_refused_naming_the_value():
    with pytest.raises(ValueError, match="framing='orbit'"):
        Shot(framing="orbit")
    with pytest.raises(ValueError, match="elevation=0.5"):
        Shot(elevation=0.5)
    with pytest.raises(ValueError, match="shot='overhead' must be a Shot"):
        dataclasses.replace(MODES["Crawl"], shot="overhead")


def test_round_lengths_and_stretches():
    assert [view.nice_length(x) for x in (0.07, 0.3, 1.0, 4.9)] == [0.05, 0.2, 1.0, 2.0]
    assert [view.metres(x) for x in (0.2, 0.05, 0.002)] == ["0.2 m", "5 cm", "2 mm"]
    assert view.stretch_segments([(0.0, 0.1)], 20).tolist() == [0, 1]
    assert view.stretch_segments([(0.0, 0.1), (0.5, 0.55)], 20).tolist() == [0, 1, 10], "any list of ranges"
    with pytest.raises(ValueError, match="nice_length"):
        view.nice_length(0.0)


def test_every_scene_has_a_sky():
    """A skybox texture in every model (visual only): no view toward the horizon is black."""
    for name, spec in MODES.items():
        if spec.medium == "sand":
            continue  # its scene is built by the same add_lights (envs/model.py), its bed takes a while to load
        model = build_model(spec)[0].compile()
        assert mujoco.mjtTexture.mjTEXTURE_SKYBOX in model.tex_type.tolist(), name


# ------------------------------------------------------------------------------------------ the cameras
@pytest.mark.parametrize("name", ["SlitherTurn", "Spin"])
def test_a_turn_or_a_spin_is_framed_whole_from_above(name):
    """The world-anchored overhead plan keeps every segment of every frame in view (checked against MuJoCo's own
    camera), and does not move: the curve of a turn, a spin's fixed centre, are the picture's."""
    spec = MODES[name]
    cam = view.TrackingCamera(spec, aspect=160 / 120)
    times = np.linspace(0.0, 30.0, 61)
    s = np.linspace(-1.0, 1.0, spec.n_segments)
    radius = 1.5 if name == "SlitherTurn" else 0.0  # a circle of 1.5 m, or a spin in place
    points = []
    for t in times:
        heading = -0.3 * t
        centre = radius * np.array([math.sin(-heading), 1 - math.cos(heading), 0.0]) if radius else np.zeros(3)
        axis = np.array([math.cos(heading), math.sin(heading), 0.0])
        points.append(centre + s[:, None] * axis + [0, 0, 0.025])
    radii = np.full(spec.n_segments, 0.04)
    lookats, distances = cam.plan(times, [p.mean(axis=0) for p in points], points, radii)
    assert np.ptp(lookats, axis=0).max() == 0 and np.ptp(distances) == 0, "one world-anchored view"
    track = render.CameraTrack(times, lookats, distances, cam.camera.azimuth, cam.camera.elevation,
                               np.array(points), radii)
    model = BeamEnv(name).model
    worst = max(outside_frustum(model, track, i, 160 / 120) for i in range(len(times)))
    assert worst < 0, f"a segment is {worst:.3f} m outside the view"
    assert cam.camera.elevation == -90.0


def test_a_tracked_view_follows_over_the_ground_not_in_height():
    """A leap rises in the frame: the look-at point keeps the start's height."""
    cam = view.TrackingCamera(MODES["Hop"], follow_time=0.0)
    cam.update(np.array([0.0, 0.0, 0.025]), 0.0)
    cam.update(np.array([0.3, 0.0, 0.4]), 0.5)
    assert cam.camera.lookat.tolist() == pytest.approx([0.3, 0.0, 0.025])


def test_a_climb_moves_up_a_still_frame(gl):
    """WallClimb's fixed side view: the camera never moves, the head's image rises in the frame, and the height
    ruler stands in it (its near-black pixels)."""
    spec = MODES["WallClimb"]
    seconds = 4.0
    rec = render.VideoRecorder(None, spec, keyframe_times=(0.0, seconds))
    res = run_paper_gait(spec.name, cycles=seconds / spec.period, on_frame=rec, frame_every=1,
                         render_width=320, render_height=240)  # at 160 x 120 the title covers the head
    rec.close()
    assert res.metrics["climb"] > 0
    assert np.ptp(rec.track.lookat, axis=0).max() == 0 and np.ptp(rec.track.distance) == 0
    (_, first), (_, last) = rec.keyframes

    def head_row(frame):  # the topmost row of the orange head end
        r, g, b = (frame[..., i].astype(int) for i in range(3))
        rows = np.flatnonzero(((r > 150) & (b < 90) & (r - g > 40)).any(axis=1))
        return rows.min()

    rise_px = head_row(first) - head_row(last)
    # the head's rise in pixels: the ruler's pixels per metre times the climb, at least
    per_metre = 240 / (2 * rec.track.distance[0] * math.tan(math.radians(22.5)))
    assert rise_px >= 0.5 * per_metre * res.metrics["climb"] and rise_px >= 2, (rise_px, res.metrics["climb"])
    dark = (first.astype(int).max(axis=-1) < 60).sum()
    assert dark > 20, "the height ruler is drawn"
    assert first[:40].mean() > 120, "the upper part is sky, not black"


# --------------------------------------------------------------------------------------------- the marks
def test_a_tracked_view_draws_its_trail_and_start(gl):
    """JumpBackward lands 1.5 m behind its start: the trail from the start ring to it lies in the open."""
    env = BeamEnv("JumpBackward", render_mode="rgb_array", render_width=320, render_height=240)
    try:
        frames = step_paper_gait(env, 4.0, render_every=10)  # live rendering: the view keeps the trail itself
    finally:
        env.close()
    trail = near(frames[-1], view.TRAIL_RGBA).sum()
    start = max(near(f, view.START_RGBA).sum() for f in frames)  # seen once the beam has left it
    assert trail > 15 and start > 15, (trail, start)
    assert near(frames[0], view.TRAIL_RGBA).sum() == 0, "no trail before the beam moved"


def test_swim_is_seen_through_a_water_surface_and_tinted(gl):
    env = BeamEnv("Swim", render_mode="rgb_array", render_width=160, render_height=120)
    env.reset(seed=0)
    try:
        backdrop = env.medium.backdrop(env.mode)
        assert backdrop.surface == 0.0 and backdrop.tint is not None
        wet = env.render()
        names = [env.model.material(int(g.matid)).name for g in env._view.renderer.scene.geoms[
            : env._view.renderer.scene.ngeom] if g.matid >= 0]
        dry_view = view.BeamView(env.model, env.mode, env.all_segment_bodies, env.layout.ds, 120, 160)
        dry = dry_view.render(env.data, env.com())
        dry_view.close()
    finally:
        env.close()
    assert "water_surface" in names, "the surface sheet is in the scene"
    r, g, b = (wet[..., i].astype(float).mean() for i in range(3))
    assert b > r + 40 and g > r + 20, f"the picture is blue-green (mean rgb {r:.0f} {g:.0f} {b:.0f})"
    assert np.abs(wet.astype(int) - dry).mean() > 10, "the surface and the tint change the picture"


def test_a_leap_casts_a_shadow(gl):
    """Hop in the air: one dark footprint per segment on the ground under it, and darker ground pixels below the
    beam than without them."""
    env = BeamEnv("Hop", render_mode="rgb_array", render_width=160, render_height=120)
    env.reset(seed=0)
    env.data.qpos[2] += 0.15  # lifted (the free joint's z): the marks follow the state, whatever it is
    mujoco.mj_forward(env.model, env.data)
    try:
        shaded = env.render()
        scene = env._view.renderer.scene
        shadows = [float(scene.geoms[i].pos[2]) for i in range(scene.ngeom)  # (read now: the next draw reuses them)
                   if np.allclose(scene.geoms[i].rgba, view.SHADOW_RGBA, atol=1e-6)]
        env._view.marks.backdrop = view.Backdrop(shadows=False)
        bare = env._view.draw(env.data)
    finally:
        env.close()
    assert len(shadows) == env.mode.n_segments
    assert all(abs(z - view.LIFT / 2) < 1e-6 for z in shadows), "on the ground"
    darker = (bare.astype(int).sum(axis=-1) - shaded.astype(int).sum(axis=-1)) > 60
    assert darker.sum() > 30


def test_hop_keyframes_show_take_off_apex_landing_in_the_air(gl):
    spec = MODES["Hop"]
    rec = render.VideoRecorder(None, spec, fps=30, keyframes=4)
    run_paper_gait(spec.name, cycles=2.0, on_frame=rec, frame_every=1, render_width=160, render_height=120)
    rec.close()
    labels = dict(zip(rec.keyframe_labels, (t for t, _ in rec.keyframes)))
    assert {"start", "apex", "landing"} <= set(labels)
    sig = rec.signals
    apex = int(np.argmin(np.abs(sig["time"] - labels["apex"])))
    assert sig["airborne"][apex] and sig["lowest"][apex] > 0.005, "the apex frame has the beam clear of the ground"
    land = int(np.argmin(np.abs(sig["time"] - labels["landing"])))
    assert not sig["airborne"][land] and sig["airborne"][land - 1]


def test_a_damaged_stretch_has_its_colour(gl):
    env = BeamEnv("SlitherDamaged", render_mode="rgb_array", render_width=320, render_height=240)
    env.reset(seed=0)
    try:
        marked = env.render()
        stretch = dict(env._view.marks.stretch_rgba)
        env._view.marks.stretch_rgba = {}
        plain = env._view.draw(env.data)
    finally:
        env.close()
    n = env.mode.n_segments
    assert len(stretch) == len(view.stretch_segments(env.mode.disabled, n)) > 0
    changed = np.abs(marked.astype(int) - plain).sum(axis=-1) > 40
    assert changed.sum() > 20
    assert view.STRETCHES[0][0] == "disabled"
    f = marked.astype(int)
    grey = f.max(axis=-1) - f.min(axis=-1) < 35  # the stretch's colour is a grey, shaded by the lights
    assert (grey & changed).sum() > 0.8 * changed.sum(), "what changed is the beam's cyan turned grey"


def test_a_frame_does_not_depend_on_what_the_scene_held_before(gl):
    """The marks' geoms are appended to MuJoCo's scene, whose slots a new scene takes from whatever memory it is
    given and ``mjv_initGeom`` does not reset (object type and id among them): a frame drawn into slots left as
    another scene's beam geoms must be the frame drawn into clean ones (the main job's parallel runs once differed
    from the serial run by this)."""
    env = BeamEnv("WallClimb", render_mode="rgb_array", render_width=96, render_height=64)
    policy = beamloco.paper_gait(env)
    obs, _ = env.reset(seed=0)
    for _ in range(5):
        obs, *_ = env.step(policy(obs))
    clean, soiled = env.make_view(64, 96), env.make_view(64, 96)
    try:
        scene = soiled.renderer.scene
        for i in range(scene.maxgeom):
            geom = scene.geoms[i]
            geom.objtype, geom.objid, geom.segid, geom.label = mujoco.mjtObj.mjOBJ_GEOM, 3, 7, "soiled"
        frames = [v.render(env.data, env.com()) for v in (clean, soiled)]
    finally:
        clean.close(), soiled.close(), env.close()
    assert np.array_equal(*frames)
