"""Registry-wide environment checks: every mode in MODES is tested the moment it is added."""

import math
import subprocess
import sys
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import beamloco
from beamloco import MODES, make_spec

IDS = [spec.env_id for spec in MODES.values()]
# The only warnings check_env may raise: observation bounds are +-inf (as in Gymnasium's own MuJoCo envs),
# documented in BeamEnv's docstring.
ALLOWED = ("observation space minimum value is -infinity", "observation space maximum value is infinity")


@pytest.mark.parametrize("env_id", IDS)
def test_check_env_clean(env_id):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        env = gymnasium.make(env_id)
        check_env(env.unwrapped)
        env.close()
    bad = [str(w.message) for w in caught if not any(a in str(w.message) for a in ALLOWED)]
    bad = [m for m in bad if "GLFW" not in m]
    assert not bad, bad


@pytest.mark.parametrize("env_id", IDS)
def test_same_seed_same_trajectory(env_id):
    def rollout(seed):
        env = gymnasium.make(env_id)
        obs, _ = env.reset(seed=seed)
        env.action_space.seed(seed)
        out = [obs]
        for _ in range(15):
            obs, r, term, trunc, info = env.step(env.action_space.sample())
            out.append(obs)
            assert math.isclose(r, info["reward_forward"] + info["reward_ctrl"], rel_tol=1e-12, abs_tol=1e-12)
        env.close()
        return np.array(out)

    a, b, c = rollout(3), rollout(3), rollout(4)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c), "a different seed should give a different start"
    assert np.all(np.isfinite(a))


@pytest.mark.parametrize("env_id", IDS)
def test_bad_actions_raise(env_id):
    env = gymnasium.make(env_id)
    env.reset(seed=0)
    n = env.action_space.shape[0]
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(n + 1))
    nan = np.zeros(n)
    nan[1] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        env.step(nan)
    env.close()


@pytest.mark.parametrize(
    "override, name",
    [
        (dict(length=-1.0), "length"),
        (dict(poisson=0.5), "poisson"),
        (dict(poisson=-1.0), "poisson"),
        (dict(poisson=float("nan")), "poisson"),
        (dict(n_segments=2), "n_segments"),
        (dict(timestep=0.0), "timestep"),
        (dict(friction=-0.1), "friction"),
        (dict(young=-5.0), "young"),
        (dict(frame_skip=2.5), "frame_skip"),
        (dict(foot_roll_sink=-1e-5), "foot_roll_sink"),
        (dict(not_a_field=1), "not_a_field"),
    ],
)
@pytest.mark.parametrize("env_id", ["beamloco/Crawl-v0", "beamloco/Slither-v0"])
def test_bad_parameters_name_the_parameter(env_id, override, name):
    with pytest.raises(ValueError, match=name):
        gymnasium.make(env_id, **override)


def test_overrides_reach_the_model():
    env = gymnasium.make("beamloco/Slither-v0", n_segments=12, poisson=0.3, n_waves=3, timestep=0.002, frame_skip=5)
    u = env.unwrapped
    assert u.mode.n_segments == 12 and u.mode.pattern.n_waves == 3 and u.mode.poisson == 0.3
    assert u.model.opt.timestep == 0.002 and u.model.nu == 11
    assert env.action_space.shape == (11,)
    assert u.metadata["render_fps"] == 100
    with pytest.raises(ValueError, match="unknown mode"):
        make_spec("NoSuchMode")


def test_observations_are_fresh_arrays():
    env = gymnasium.make("beamloco/Slither-v0", n_segments=10)
    o1, _ = env.reset(seed=0)
    o2, *_ = env.step(env.action_space.sample())
    assert o1 is not o2 and not np.shares_memory(o1, o2)
    o1_copy = o1.copy()
    env.step(env.action_space.sample())
    np.testing.assert_array_equal(o1, o1_copy)


def test_make_without_importing_beamloco_first():
    """``gymnasium.make("beamloco:beamloco/Crawl-v0")`` imports the package itself (Gymnasium's module:id form), in a
    fresh interpreter that never imported beamloco; the bare id there fails with Gymnasium's own error."""
    code = (
        "import gymnasium, sys\n"
        "env = gymnasium.make('beamloco:beamloco/Crawl-v0')\n"
        "env.reset(seed=0)\n"
        "print(env.spec.id, env.spec.max_episode_steps, env.unwrapped.dt)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    spec = MODES["Crawl"]
    assert out.stdout.split() == ["beamloco/Crawl-v0", str(math.ceil(spec.episode_seconds / spec.control_dt)),
                                  repr(spec.control_dt)]


def test_dt_is_the_control_period():
    """``env.unwrapped.dt`` is the simulated time per step (as in Gymnasium's MuJoCo envs): timestep * frame_skip."""
    env = gymnasium.make("beamloco/Slither-v0", n_segments=10, timestep=0.0005, frame_skip=8)
    env.reset(seed=0)
    t0 = env.unwrapped.data.time
    env.step(env.action_space.sample())
    assert env.unwrapped.dt == pytest.approx(0.004) == env.unwrapped.data.time - t0


def test_vector_env():
    envs = gymnasium.make_vec("beamloco/Crawl-v0", num_envs=2, vectorization_mode="sync")
    obs, _ = envs.reset(seed=[0, 1])
    assert obs.shape == (2,) + envs.single_observation_space.shape
    obs, rew, term, trunc, info = envs.step(envs.action_space.sample())
    assert rew.shape == (2,) and np.all(np.isfinite(obs))
    envs.close()


def test_gait_action_mode_zero_is_paper_gait():
    """action_mode="gait" with the zero action drives the same actuator targets as the paper gait."""
    a = gymnasium.make("beamloco/Slither-v0", action_mode="gait", n_segments=10)
    b = gymnasium.make("beamloco/Slither-v0", n_segments=10)
    a.reset(seed=0)
    b.reset(seed=0)
    pa, pb = beamloco.paper_gait(a), beamloco.paper_gait(b)
    for _ in range(30):
        a.step(pa(None))
        b.step(pb(None))
    # the gait mode evaluates the pattern at the end of each interval, the policy at its middle: close, not equal
    ua, ub = a.unwrapped, b.unwrapped
    np.testing.assert_allclose(ua.data.ctrl, ub.data.ctrl, atol=0.06 * ua.ctrl_limit.max())
    assert np.abs(ua.data.ctrl).max() > 0.1 * ua.ctrl_limit.max()


def test_measurements_keys_and_units():
    env = gymnasium.make("beamloco/Crawl-v0")
    env.reset(seed=0)
    m = env.unwrapped.measurements()
    for key in ("time", "com", "head", "heading", "displacement", "cycles", "efficiency"):
        assert key in m
    assert m["com"].shape == (3,) and m["head"].shape == (3,)
    # straight beam along +x with the head in front: head at x = +L/2, heading 0
    assert m["head"][0] == pytest.approx(0.5, abs=0.01)
    assert abs(m["heading"]) < 0.01
    assert m["com"][2] == pytest.approx(0.025, abs=0.002)


def test_runaway_velocity_truncates_with_named_warning():
    """A diverging solution that MuJoCo's own 1e10 check misses still ends the episode, with a clear reason."""
    env = gymnasium.make("beamloco/Crawl-v0", solver="CG")  # Newton lets MuJoCo catch this one itself (BADQACC)
    env.reset(seed=0)
    env.unwrapped.data.qvel[2] = 5e3  # m/s upward: far beyond anything physical here
    obs, reward, terminated, truncated, info = env.step(np.zeros(env.action_space.shape))
    assert truncated and not terminated
    assert any("velocity above" in w for w in info["physics_warning"])
    assert np.all(np.isfinite(obs)) and reward == info["reward_forward"] + info["reward_ctrl"]


@pytest.mark.parametrize("env_id", IDS)
def test_render_rgb_array_returns_frames(env_id):
    """``render_mode="rgb_array"``: ``env.render()`` returns an RGB frame of the requested size showing the beam."""
    from beamloco.envs import view

    try:
        view.probe_backend()
    except view.RenderBackendError as err:  # pragma: no cover - machines without any off-screen OpenGL
        pytest.skip(str(err))
    env = gymnasium.make(env_id, render_mode="rgb_array", render_width=96, render_height=64)
    env.reset(seed=0)
    env.step(env.action_space.sample())
    frame = env.render()
    env.close()
    assert frame.shape == (64, 96, 3) and frame.dtype == np.uint8
    assert frame.std() > 5.0  # not a blank image


def test_episode_ends_at_max_episode_steps():
    """Every id carries ``max_episode_steps`` = the paper run's length; the time limit truncates there."""
    for spec in MODES.values():
        assert gymnasium.spec(spec.env_id).max_episode_steps == math.ceil(spec.episode_seconds / spec.control_dt)
    env = gymnasium.make("beamloco/Hop-v0", max_episode_steps=3)
    env.reset(seed=0)
    flags = [env.step(env.action_space.sample())[3] for _ in range(3)]
    assert flags == [False, False, True]


def test_async_vector_env():
    """``gymnasium.make_vec(..., vectorization_mode="async")``: subprocess workers, seeded like the sync one."""
    sync = gymnasium.make_vec("beamloco/Crawl-v0", num_envs=2, vectorization_mode="sync")
    asy = gymnasium.make_vec("beamloco/Crawl-v0", num_envs=2, vectorization_mode="async")
    try:
        o1, _ = sync.reset(seed=[0, 1])
        o2, _ = asy.reset(seed=[0, 1])
        np.testing.assert_array_equal(o1, o2)
        action = np.zeros(sync.action_space.shape, dtype=sync.action_space.dtype)
        for _ in range(3):
            s1, s2 = sync.step(action), asy.step(action)
        np.testing.assert_array_equal(s1[0], s2[0])
    finally:
        sync.close()
        asy.close()
