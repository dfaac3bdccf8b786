"""Crawl (Fig 1): stage I kinematics and the net motion toward the high-friction end."""

import math

import numpy as np

from beamloco import BeamEnv, paper_gait
from beamloco.envs.runner import run_paper_gait


def test_stage_one_matches_arc_kinematics():
    """Stage I (0 < t_bar < 0.5, quasi-static P = 8 s): the head end B is stuck and the centre of mass sits at
    x = x_B - R sin(theta / 2), R = L / theta (Fig 1c), x from the tail's initial position.

    theta is the beam's actual central angle (sum of joint angles); x_B the head's centre-line end, which moves by the
    rotation of the end face about its ground corner (h/2 sin(theta/2) <= 2.5 cm), not by slip.
    """
    L, P = 1.0, 8.0
    env = BeamEnv("Crawl", period=P, reset_noise_scale=0.0)
    obs, _ = env.reset(seed=0)
    policy = paper_gait(env)
    x_a0 = env.tail()[0]
    corner0 = env.head()[0]
    errors, thetas = [], []
    while env.data.time < 0.5 * P - 1e-9:
        obs, *_ = env.step(policy(obs))
        t_bar = env.data.time / P
        theta = float(env.data.qpos[env.joint_qpos].sum())
        if t_bar >= 0.25:
            x_pred = env.head()[0] - (L / theta) * math.sin(theta / 2) - x_a0
            errors.append(abs(env.com()[0] - x_a0 - x_pred) / x_pred)
            thetas.append(theta)
        # B's ground contact (the end face's lower corner) does not slide back or forward
        phi = theta / 2
        corner = env.head()[0] - 0.5 * env.mode.height * math.sin(phi)
        assert abs(corner - corner0) < 0.01
    assert max(errors) < 0.05, max(errors)
    # the arch holds at theta_max = pi, with 10-15 % gravity sag at E = 1e7 Pa (2.82 rad at N = 20, 2.66 at N = 10)
    assert 0.8 * math.pi < thetas[-1] < 1.01 * math.pi


def test_quasi_static_crawl_gives_no_net_motion():
    r = run_paper_gait("Crawl", cycles=3, period=8.0)
    assert r.metrics["efficiency"] < 0.02


def test_default_period_crawls_toward_high_friction_end():
    r = run_paper_gait("Crawl")
    assert not r.warnings
    assert r.metrics["displacement"] > 0  # toward the head = the mu_2 end
    eta = r.metrics["efficiency"]
    print(f"Crawl eta = {eta:.3f} at P = {r.spec.period} s (paper ~0.2)")
    assert 0.1 < eta < 0.3
    assert np.all(np.isfinite(r.trajectory))
