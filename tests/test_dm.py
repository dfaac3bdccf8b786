"""The dm_control interface (beamloco.dm): dm_env's contract, and the same trajectory as the Gymnasium env."""

import collections
import math
import unittest

import gymnasium
import numpy as np
import pytest

pytest.importorskip("dm_control")

import dm_env  # noqa: E402  (after the skip: dm_env comes with dm_control)
from dm_control import suite  # noqa: E402
from dm_control.rl import control  # noqa: E402
from dm_env import test_utils  # noqa: E402

from beamloco import MODES, dm  # noqa: E402


def _flat(observation: collections.OrderedDict) -> np.ndarray:
    return np.concatenate(list(observation.values()))


class _ShortEpisodes(test_utils.EnvironmentTestMixin):
    """dm_env's interface checks on a mode, with 4-step episodes so that 10 random actions cross an episode end."""

    mode = ""

    def make_object_under_test(self) -> control.Environment:
        control_dt = MODES[self.mode].control_dt
        return dm.load(self.mode, task_kwargs={"random": 0}, environment_kwargs={"time_limit": 4 * control_dt})

    def make_action_sequence(self):
        spec = self.environment.action_spec()
        rng = np.random.default_rng(0)
        for _ in range(10):
            yield rng.uniform(-1.0, 1.0, spec.shape).astype(spec.dtype)


class CrawlEnvironmentTest(_ShortEpisodes, unittest.TestCase):
    mode = "Crawl"


class SlitherEnvironmentTest(_ShortEpisodes, unittest.TestCase):
    mode = "Slither"


@pytest.mark.parametrize(
    "mode, steps, overrides",
    [("Crawl", 100, {}), ("Slither", 50, {}), ("Crawl", 30, {"action_mode": "gait"})],
)
def test_dm_rollout_is_the_gymnasium_rollout(mode: str, steps: int, overrides: dict) -> None:
    """Same seed, same random actions (bang-bang enough to trigger the step refinement): the same trajectory, bit for
    bit, in states, observations and rewards; a second episode continues the same random stream."""
    seed = 7
    env = dm.load(mode, task_kwargs={"random": seed}, **overrides)
    gym_env = gymnasium.make(MODES[mode].env_id, **overrides)
    physics, gym_data = env.physics, gym_env.unwrapped.data
    timestep = env.reset()
    gym_obs, _ = gym_env.reset(seed=seed)
    np.testing.assert_array_equal(physics.data.qpos, gym_data.qpos)
    np.testing.assert_array_equal(_flat(timestep.observation), gym_obs)
    rng = np.random.default_rng(seed)
    substeps = set()
    for i in range(steps):
        action = rng.uniform(-1.0, 1.0, gym_env.action_space.shape).astype(np.float32)
        timestep = env.step(action)
        gym_obs, gym_reward, terminated, truncated, info = gym_env.step(action)
        substeps.add(info["substeps"])
        assert timestep.mid() and not (terminated or truncated), i
        np.testing.assert_array_equal(physics.data.qpos, gym_data.qpos, err_msg=f"qpos at step {i}")
        np.testing.assert_array_equal(physics.data.qvel, gym_data.qvel, err_msg=f"qvel at step {i}")
        np.testing.assert_array_equal(_flat(timestep.observation), gym_obs, err_msg=f"observation at step {i}")
        assert timestep.reward == gym_reward, i
    assert physics.time() == gym_data.time
    assert max(substeps) > 1, "the actions should have triggered the step refinement"
    env.reset()
    gym_env.reset()
    np.testing.assert_array_equal(physics.data.qpos, gym_data.qpos)


def test_physics_and_env_share_one_mjdata() -> None:
    env = dm.load("Slither")
    beam = env.task.env
    assert env.physics.data.ptr is beam.data and env.physics.model.ptr is beam.model
    assert np.shares_memory(env.physics.data.qpos, beam.data.qpos)
    env.physics.data.qvel[-1] = 0.25
    assert beam.data.qvel[-1] == 0.25 and np.shares_memory(env.physics.data.qvel, beam.data.qvel)


def test_suite_holds_every_mode() -> None:
    assert list(dm.SUITE) == list(MODES)
    assert dm.ALL_TASKS == tuple(("beamloco", name) for name in MODES)
    env = dm.SUITE["Crawl"](random=0, n_segments=10)
    assert isinstance(env, control.Environment) and env.task.env.mode.n_segments == 10


def test_dm_control_suite_loads_the_module_as_a_domain(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(suite._DOMAINS, dm.DOMAIN, dm)
    env = suite.load(dm.DOMAIN, "Crawl", task_kwargs={"random": 1})
    assert env.task.env.mode.name == "Crawl"


def test_bad_settings_raise_value_errors_naming_them() -> None:
    with pytest.raises(ValueError, match="NoSuchMode"):
        dm.load("NoSuchMode")
    with pytest.raises(ValueError, match="n_segments"):
        dm.load("Crawl", n_segments=401)
    with pytest.raises(ValueError, match="action_mode"):
        dm.load("Crawl", action_mode="torque")
    with pytest.raises(ValueError, match="n_sub_steps"):
        dm.load("Crawl", environment_kwargs={"n_sub_steps": 1})
    with pytest.raises(ValueError, match="visualize_reward"):
        dm.load("Crawl").task.visualize_reward = True


def test_specs_and_observation_layout() -> None:
    env = dm.load("Slither", task_kwargs={"random": 0})
    beam = env.task.env
    n_act = beam.action_space.shape[0]
    action = env.action_spec()
    assert action.shape == beam.action_space.shape and action.dtype == np.float32
    assert np.all(action.minimum == -1.0) and np.all(action.maximum == 1.0)
    observation = env.reset().observation
    assert isinstance(observation, collections.OrderedDict)
    assert tuple(observation) == dm.OBSERVATION_KEYS
    sizes = {key: value.shape for key, value in observation.items()}
    assert sizes == {"joint_curvature": (n_act,), "joint_rate": (n_act,), "com_velocity": (3,), "yaw_rate": (1,),
                     "com_height": (1,), "tail_vertical": (3,), "gait_phase": (2,)}
    assert {key: spec.shape for key, spec in env.observation_spec().items()} == sizes
    assert observation["com_height"][0] == pytest.approx(beam.com()[2])
    np.testing.assert_allclose(observation["tail_vertical"], [0.0, 0.0, 1.0], atol=0.01)  # lying flat
    np.testing.assert_array_equal(observation["gait_phase"], [0.0, 1.0])  # t = 0
    flat = dm.load("Slither", {"random": 0}, {"flat_observation": True}).reset().observation
    np.testing.assert_array_equal(flat[control.FLAT_OBSERVATION_KEY], _flat(observation))


def test_time_limit_is_the_gymnasium_episode() -> None:
    env = dm.load("Crawl")
    spec = MODES["Crawl"]
    assert env.control_timestep() == spec.control_dt
    assert math.ceil(env._step_limit) == gymnasium.spec(spec.env_id).max_episode_steps


def test_bad_actions_raise_value_errors_naming_them() -> None:
    env = dm.load("Crawl")
    env.reset()
    n = env.action_spec().shape[0]
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(n + 1))
    action = np.zeros(n)
    action[3] = np.nan
    with pytest.raises(ValueError, match=r"non-finite values at indices \[3\]"):
        env.step(action)


def test_broken_physics_ends_the_episode_as_a_truncation() -> None:
    """A diverged state ends the episode (LAST, discount 1 as Gymnasium's truncated=True), named, with clean output
    and the Gymnasium env's reward; the next step starts a new episode."""
    env = dm.load("Crawl", task_kwargs={"random": 0})
    gym_env = gymnasium.make("beamloco/Crawl-v0")
    env.reset()
    gym_env.reset(seed=0)
    env.physics.data.qvel[-1] = gym_env.unwrapped.data.qvel[-1] = 1e12
    action = np.zeros(env.action_spec().shape, np.float32)
    timestep = env.step(action)
    _, gym_reward, _, truncated, info = gym_env.step(action)
    assert truncated and timestep.last() and timestep.discount == 1.0
    assert env.task.physics_warning == info["physics_warning"]
    assert timestep.reward == gym_reward
    assert np.all(np.isfinite(_flat(timestep.observation)))
    assert env.step(action).step_type == dm_env.StepType.FIRST
