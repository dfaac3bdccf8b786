"""A stretch that has lost its flexibility (Section 4, ``ModeSpec.stiffened``): its joints held at their rest angle
and unexcited while the rest of the beam bends; any mode takes it; bad ranges named; the stretch drawn in its own
colour."""

from __future__ import annotations

import numpy as np
import pytest

import beamloco
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.modes import make_spec
from beamloco.envs.view import STRETCHES


def _joint_angles(env: BeamEnv, names: list[str]) -> np.ndarray:
    m = env.model
    return np.array([env.data.qpos[m.jnt_qposadr[m.joint(n).id]] for n in names])


def test_the_stiffened_stretch_stays_straight_while_the_rest_bends():
    env = BeamEnv("SlitherStiffened")
    try:
        obs, _ = env.reset(seed=0)
        policy = beamloco.paper_gait(env)
        stiff = [f"yaw{k}" for k in range(1, 5)]  # joints at s/L = k / 40 <= 0.1
        free = [f"yaw{k}" for k in range(5, 40)]
        bent = 0.0
        for _ in range(150):
            obs, *_ = env.step(policy(obs))
            assert np.abs(_joint_angles(env, stiff)).max() < 2e-3
            bent = max(bent, float(np.abs(_joint_angles(env, free)).max()))
            assert np.all(env.data.ctrl[:4] == 0.0)  # unexcited
        assert bent > 0.2  # the rest of the beam slithers (its joints bend by tenths of a radian)
        assert env.model.neq == 4 and env.action_space.shape == (39,)  # the action keeps its size
    finally:
        env.close()


def test_any_mode_takes_a_stiffened_stretch_and_bad_ones_are_named():
    for name, kwargs in (("Crawl", {}), ("RingWheel", {}), ("SledTurnLoad", {}), ("Swim", {})):
        env = BeamEnv(name, stiffened=(0.4, 0.6), **kwargs)
        try:
            n_joints = sum(1 for k in range(1, env.mode.joints_per_dof + 1)
                           if 0.4 <= k / env.mode.n_segments <= 0.6)
            m = env.model
            names = [m.equality(i).name for i in range(m.neq) if m.equality(i).name.startswith("stiff_")]
            first = [n for n in names if not n.startswith("stiff_" + "beam2")]
            assert len(first) == n_joints * len(env.mode.dofs), (name, names)
            assert (len(names) > len(first)) == (env.mode.sled is not None)  # a sled's second beam too
            env.reset(seed=0)
            for _ in range(5):
                env.step(np.zeros(env.action_space.shape))
        finally:
            env.close()
    with pytest.raises(ValueError, match=r"stiffened range \(0.6, 0.4\) is empty or inverted"):
        make_spec("Crawl", stiffened=(0.6, 0.4))
    with pytest.raises(ValueError, match=r"stiffened range \(0.51, 0.52\) holds no joint at n_segments=20"):
        make_spec("Crawl", stiffened=(0.51, 0.52))
    assert make_spec("Crawl", stiffened=[0.0, 0.2]).stiffened == ((0.0, 0.2),)  # the CLI's flat pair


def test_a_stiffened_stretch_has_its_colour():
    assert dict(STRETCHES)["stiffened"] != dict(STRETCHES)["disabled"]
