"""Differential excitation (Fig 6a: the second lateral face at -alpha T, its mean axial strain on the axial DOF, each
edge's Poisson offset from its own fibre strain) and damaged stretches (Fig 12, ``ModeSpec.disabled``)."""

import mujoco
import numpy as np
import pytest

from beamloco.actuation import TravellingWave, excitation_mask
from beamloco.envs.beam import edge_offsets
from beamloco.envs.beam_env import BeamEnv, joint_to_segment
from beamloco.envs.gait import gait_targets, paper_gait
from beamloco.envs.modes import MODES, make_spec

SLITHER_NUMERICS = dict(n_segments=20, timestep=0.001, frame_skip=20, solver="CG", solver_iterations=20)
"""Slither's numerics at the time the golden trajectory below was recorded (so a later change of its defaults does
not hide a change of the physics)."""


def _run(mode, steps, seed=3, **overrides):
    env = BeamEnv(mode, **overrides)
    policy = paper_gait(env)
    obs, _ = env.reset(seed=seed)
    for _ in range(steps):
        obs, *_ = env.step(policy(obs))
    return env, obs


GOLDEN_MUJOCO = "4.1.0"
"""The MuJoCo version that printed the golden trajectory: the lock's (asserted below, so the test runs to the digit
under the lock and never skips there)."""
OTHER_VERSION_ATOL = 1e-4
"""Agreement (m, quaternion units) of the root pose under another MuJoCo release.  These numerics cap CG at 20
iterations, where it stops short of convergence on most steps, so the answer depends on the solver's internals:
MuJoCo 4.2.0's reworked CG leaves 4.1.0's trajectory after 706 physics steps and ends 2e-5 away."""


def test_golden_mujoco_is_the_locks() -> None:
    from beamloco import versions

    assert versions.lock_pins(versions.LOCK)["mujoco"] == GOLDEN_MUJOCO


def test_slither_at_alpha_one_is_unchanged_to_every_digit():
    """The golden numbers (100 control steps, seed 3: the root's pose and the observation's sum) pin Slither's
    physics.  They were first printed by the code before differential excitation existed (alpha = 1 adds no DOF and
    no strain, so they did not move), and printed again once, when the edge spheres lowered below their compiled
    bounding box started to collide (``envs/options.py`` ``configure_options``: the midphase is off for edge contact;
    before, the root's x moved 0.5 mm less in these 100 steps).  Under another MuJoCo release: the root pose within
    OTHER_VERSION_ATOL (the observation's sum, velocities included, is not compared there)."""
    env, obs = _run("Slither", 100, **SLITHER_NUMERICS)
    golden = [-0.6828341871117489, -0.032897672706659345, 0.02576423846463319, 0.7802366572721483,
              8.380792076008362e-05, -8.914459823053352e-05, 0.6254844072223198]
    assert env.model.nq == 66 and env.model.nu == 19  # free joint + 19 yaw + 20 x (foot slide + foot roll)
    if mujoco.__version__ != GOLDEN_MUJOCO:
        np.testing.assert_allclose(env.data.qpos[:7], golden, rtol=0, atol=OTHER_VERSION_ATOL,
                                   err_msg=f"MuJoCo {mujoco.__version__} against the golden {GOLDEN_MUJOCO}")
        return
    np.testing.assert_allclose(env.data.qpos[:7], golden, rtol=1e-12, atol=1e-15)
    assert float(obs.sum()) == pytest.approx(0.020673510977641918, rel=1e-10)


def test_siblings_reduce_to_slither_at_alpha_one():
    """SlitherTurn's machinery at alpha = 1 with Slither's amplitude and DOFs is Slither, bit for bit."""
    a, _ = _run("Slither", 30, **SLITHER_NUMERICS)
    b, _ = _run("SlitherTurn", 30, alpha=1.0, amplitude=0.2, dofs=("yaw",), **SLITHER_NUMERICS)
    c, _ = _run("Slither", 30, alpha=1.0, disabled=(), **SLITHER_NUMERICS)
    assert np.array_equal(a.data.qpos, b.data.qpos) and np.array_equal(a.data.qpos, c.data.qpos)


def test_alpha_below_one_needs_and_gets_the_axial_dof():
    assert make_spec("Slither").dofs == ("yaw",)
    assert make_spec("Slither", alpha=0.5).dofs == ("yaw", "axial")
    assert MODES["SlitherTurn"].dofs == ("yaw", "axial") and MODES["Spin"].dofs == ("yaw", "axial")
    with pytest.raises(ValueError, match=r"alpha=0\.5 .*'axial'"):
        make_spec("Slither", alpha=0.5, dofs=("yaw",))
    for bad in (-0.1, 1.5, float("nan")):
        with pytest.raises(ValueError, match="alpha"):
            make_spec("SlitherTurn", alpha=bad)


def test_axial_drive_is_the_mean_face_strain():
    """The paper gait's targets: curvature (1 + alpha) T / d and axial strain (1 - alpha) T / 2, with signs."""
    spec = make_spec("SlitherTurn", ramp_cycles=0.0)
    s = np.arange(1, spec.n_segments) / spec.n_segments
    t_bar = 0.3
    ctrl = gait_targets(spec, s, t_bar)
    n1 = s.size
    kappa, eps = ctrl[:n1], ctrl[n1:]
    w = spec.pattern.amplitude * np.sin(2 * np.pi * (t_bar - 2.0 * s))
    np.testing.assert_allclose(kappa, -(1 + 0.5) * w / spec.width, rtol=1e-12)
    np.testing.assert_allclose(eps, (1 - 0.5) * w / 2, rtol=1e-12)
    # extension where the bend is convex on the left (kappa < 0, the strong left face stretched)
    assert np.all(eps[kappa < -1e-9] > 0) and np.all(eps[kappa > 1e-9] < 0)


def test_edge_offsets_follow_each_fibre_strain():
    """After stepping SlitherTurn, every edge sphere sits at the Poisson offset of its own fibre: the slide's actual
    extension plus the actual bend; the axial part is not negligible (it shifts both edges by the same amount)."""
    env, _ = _run("SlitherTurn", 60)
    spec, n, ds = env.mode, env.mode.n_segments, env.layout.ds
    q = env.data.qpos[env.joint_qpos] / ds
    kappa, eps = joint_to_segment(q[: n - 1]), joint_to_segment(q[n - 1 :])
    assert np.max(np.abs(eps)) > 0.03  # the slides stretch: (1 - alpha) T_max / 2 = 0.1 commanded
    env.update_contact_geometry()  # the heights the next step would use, from the current shape
    down_l, down_r = edge_offsets(kappa, eps, spec)
    np.testing.assert_allclose(env.model.geom_pos[env.edge_left, 2], env.edge_rest_z - down_l, atol=1e-15)
    np.testing.assert_allclose(env.model.geom_pos[env.edge_right, 2], env.edge_rest_z - down_r, atol=1e-15)
    # the same edges from the fibre strains directly: eps_left = eps - kappa d / 2, eps_right = eps + kappa d / 2
    k = -spec.poisson * spec.height / 2
    np.testing.assert_allclose(down_l, k * (eps - kappa * spec.width / 2), atol=1e-15)
    bend_only_l, _ = edge_offsets(kappa, np.zeros(n), spec)
    assert np.max(np.abs(down_l - bend_only_l)) > 1e-4  # > 0.1 mm: the axial strain moves the edges


def test_opposed_wave_is_point_symmetric_about_the_middle():
    wave = TravellingWave(amplitude=0.3, n_waves=2.0, alpha=1 / 3, opposed=True)
    s = np.linspace(0.0, 1.0, 41)[21:]  # head half (s > 1/2)
    for t_bar in (0.0, 0.17, 0.6):
        head, tail = wave(s, t_bar), wave(1.0 - s, t_bar)
        np.testing.assert_allclose(head[2], tail[3], atol=1e-15)  # left face of the head half = right face of the tail's
        np.testing.assert_allclose(head[3], tail[2], atol=1e-15)
        np.testing.assert_allclose(wave.rate(s, t_bar), (wave(s, t_bar + 1e-6) - wave(s, t_bar - 1e-6)) / 2e-6,
                                   atol=1e-6)


# --------------------------------------------------------------------------------------------- damaged stretches
def test_disabled_validation_names_the_bad_range():
    for bad, match in (((0.6, 0.4), "inverted"), ((0.1, 1.2), "s1=1.2"), ((-0.1, 0.2), "s0=-0.1"),
                       ((0.31, 0.34), "holds no joint"), ((0.1, 0.2, 0.3), "pair"), ((0.1, (0.2, 0.3)), "pair"), ((0.2, float("nan")), "s1")):
        with pytest.raises(ValueError, match=match):
            make_spec("Slither", disabled=bad)
    assert make_spec("Slither", disabled=(0.4, 0.6)).disabled == ((0.4, 0.6),)
    assert make_spec("Slither", disabled=[(0.0, 0.1), (0.8, 1.0)]).disabled == ((0.0, 0.1), (0.8, 1.0))
    assert make_spec("Slither", disabled=(0.0, 0.1, 0.8, 1.0)).disabled == ((0.0, 0.1), (0.8, 1.0))  # --set a,b,c,d
    assert make_spec("Slither", disabled=None).disabled == ()


@pytest.mark.parametrize("mode", ["SlitherTurn", "Crawl", "SledTurnLoad"])
def test_damaged_joints_get_no_excitation_whatever_the_action(mode):
    env = BeamEnv(mode, disabled=(0.3, 0.55))
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(3):
        env.step(rng.uniform(-1, 1, env.action_space.shape))
    n1 = env.mode.n_segments - 1
    dead = ~np.tile(excitation_mask(env.layout.joint_s_bar, env.mode.disabled), len(env.mode.dofs))
    assert dead.sum() >= len(env.mode.dofs) and env.action_space.shape == (len(env.mode.dofs) * n1,)
    assert np.all(env.data.ctrl[: dead.size][dead] == 0.0) and np.any(env.data.ctrl[: dead.size][~dead] != 0.0)
    if env.mode.sled is not None:  # the sled's second beam is damaged over the same s/L
        s2 = np.arange(1, env.mode.beam2_segments) / env.mode.beam2_segments
        dead2 = ~np.tile(excitation_mask(s2, env.mode.disabled), len(env.mode.dofs))
        ctrl2 = env.data.ctrl[dead.size : env.n_beam_actuators]
        assert np.all(ctrl2[dead2] == 0.0) and np.any(ctrl2[~dead2] != 0.0)
    # the paper gait asks nothing of them either
    action = paper_gait(env)(None)
    assert np.all(action[dead] == 0.0)


def test_listing_names_the_damaged_stretch():
    from beamloco.cli import headline_settings

    assert "damaged = 0-0.1 s/L" in headline_settings(MODES["SlitherDamaged"])
    assert "damaged" not in headline_settings(MODES["Slither"])
    two = make_spec("Slither", disabled=[(0.0, 0.1), (0.8, 1.0)])
    assert "damaged = 0-0.1 0.8-1 s/L" in headline_settings(two)
