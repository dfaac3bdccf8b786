"""Square waves (Fig 9): the pattern, SquareTurnOver, Squirm and Creep, and the Poisson edge contact they rely on."""

import math

import mujoco
import numpy as np
import pytest

from beamloco.actuation import SquareWave, surface_to_curvature
from beamloco.envs.beam_env import BeamEnv, joint_to_segment
from beamloco.envs.modes import make_spec
from beamloco.envs.runner import run_paper_gait


# ------------------------------------------------------------------------------------------------------ the pattern
def test_square_wave_is_the_papers_h():
    """region = 1/3: H = 1 exactly where 4 (t_bar - n) - 3 s_bar lies in (0, 1] (Fig 9e), zero elsewhere."""
    wave = SquareWave(amplitude=0.24)
    s = np.linspace(0.0, 1.0, 301)
    for t in (0.05, 0.2, 0.25, 0.5, 0.77, 0.99, 1.3, 2.6):
        u = 4.0 * (t - math.floor(t)) - 3.0 * s
        expected = ((u > 1e-12) & (u <= 1.0 + 1e-12)).astype(float)
        strains = wave(s, t)
        inside = strains[0] / 0.24
        # points on the region's edges may fall either side in floating point; compare away from them
        away = np.abs(u) > 1e-9
        away &= np.abs(u - 1.0) > 1e-9
        np.testing.assert_array_equal(inside[away], expected[away])
        np.testing.assert_array_equal(strains[1], -strains[0])  # opposite faces: bending
        assert not strains[2:].any()


def test_region_sweeps_the_beam_once_per_period_at_the_papers_speed():
    wave = SquareWave(amplitude=0.1)
    assert wave.speed == pytest.approx(4.0 / 3.0)  # v = delta / (P / 4) in L per period
    s = np.linspace(0.0, 1.0, 1001)
    front = [s[wave.profile_at(s, t) > 0].max() for t in (0.3, 0.5, 0.7)]
    np.testing.assert_allclose(np.diff(front), 0.2 * 4.0 / 3.0, atol=2e-3)
    assert not wave.profile_at(s, 0.0).any()  # enters at the start of the period, from the tail
    back = SquareWave(amplitude=0.1, direction=-1)
    assert back.profile_at(s, 0.1)[-1] == 1.0 and back.profile_at(s, 0.1)[0] == 0.0  # from the head


def test_same_sign_is_pure_axial_and_creep_bump_has_zero_net_angle():
    s = np.linspace(0.0, 1.0, 3001)
    k_pitch, _, eps = surface_to_curvature(SquareWave(amplitude=0.24, surfaces="same")(s, 0.5), 0.05, 0.05)
    assert not k_pitch.any() and eps.max() == pytest.approx(0.24)
    creep = SquareWave(amplitude=0.16, profile="extend-middle")
    assert creep.axial_amplitude() == 0.0
    k_pitch, _, eps = surface_to_curvature(creep(s, 0.5), 0.05, 0.05)
    assert not eps.any() and k_pitch.max() == pytest.approx(2 * 0.16 / 0.05)
    assert abs(np.trapezoid(k_pitch, s)) < 0.01 * np.trapezoid(np.abs(k_pitch), s)  # the bump turns by zero


@pytest.mark.parametrize("field, value", [("region", 0.0), ("region", 1.5), ("region", -0.2), ("surfaces", "both"),
                                          ("profile", "ramp"), ("direction", 0)])
def test_bad_square_wave_is_refused(field, value):
    with pytest.raises(ValueError, match=field):
        SquareWave(amplitude=0.2, **{field: value})


def test_bad_square_length_through_the_env_names_it():
    with pytest.raises(ValueError, match="region"):
        make_spec("SquareTurnOver", region=1.2)


def test_axial_square_wave_needs_the_axial_dof():
    with pytest.raises(ValueError, match="axial"):
        make_spec("Squirm", dofs=("pitch",))


# --------------------------------------------------------------------------------------- Poisson contact (edges)
def test_lowered_edges_take_the_load():
    """An extended stretch whose edges the Poisson effect lowers (nu < 0) carries the beam.  MuJoCo's midphase
    tests bounding boxes built at compile time, so a sphere moved below its box at run time was not collided until
    the whole foot sank by the offset; envs/beam.py turns the midphase off for edge contact."""
    env = BeamEnv("Squirm", n_segments=20, reset_noise_scale=0.0)
    env.reset(seed=0)
    n1 = env.mode.joints_per_dof
    action = np.zeros(n1)
    action[7:12] = 0.24 / env.mode.strain_limit
    m, d = env.model, env.data
    for _ in range(60):
        env.step(action)
    load = np.zeros(env.mode.n_segments)
    for i in range(d.ncon):
        force = np.zeros(6)
        mujoco.mj_contactForce(m, d, i, force)
        name = m.geom(d.contact[i].geom[1]).name
        if not name.startswith("edge"):
            name = m.geom(d.contact[i].geom[0]).name
        load[int(name[5:])] += force[0]
    eps = joint_to_segment(d.qpos[env.joint_qpos] / env.layout.ds)
    extended = eps > 0.2
    assert extended.sum() >= 4
    assert load[extended].sum() > 0.9 * load.sum(), load.round(2)


# ---------------------------------------------------------------------------------------------------- the modes
def test_square_turn_over_turns_over_every_cycle_against_the_wave():
    r = run_paper_gait("SquareTurnOver", cycles=3.0)
    assert not r.warnings
    m = r.metrics
    assert m["displacement"] < -0.5  # toward the tail, against the wave: measured -0.85 L per cycle
    assert m["flip"] == pytest.approx(-3 * math.pi, abs=0.5)  # one half turn toward the tail per cycle


@pytest.mark.parametrize("poisson, sign", [(-0.3, 1.0), (0.3, -1.0)])
def test_squirm_direction_follows_the_sign_of_poisson(poisson, sign):
    """nu = -0.3: the thickened region carries the beam, which moves with the wave; nu = +0.3 the thinned region
    lifts off, the rest carries it and it moves against the wave (the paper's "opposite direction")."""
    r = run_paper_gait("Squirm", cycles=3.0, poisson=poisson, n_segments=20)
    assert not r.warnings
    assert sign * r.metrics["displacement"] > 0.02, r.metrics["displacement"]


def test_creep_creeps_forward():
    r = run_paper_gait("Creep", cycles=3.0)
    assert not r.warnings
    assert r.metrics["displacement"] > 0.0
    assert r.metrics["max_height"] < 0.1  # a low bump, not a turnover


def test_square_waves_study_on_a_tiny_setting(tmp_path):
    """beamloco study square-waves (README "Square waves") runs one part on a short setting and writes its table."""
    from beamloco.studies import square_waves

    out = tmp_path / "square.md"
    text = square_waves.STUDY.run(["--part", "turnover", "--cycles", "1.2", "--out", str(out)])
    assert "## SquareTurnOver" in text and "| default" in text and out.exists()
