"""Helix rolling (Fig 8): the helical wave, the material curvature of two-plane bending, HelixRoll on the ground,
PillarClimb round a pillar and PipeClimb inside a pipe, their scenes, start poses and bad values."""

from __future__ import annotations

import dataclasses
import functools
import math

import mujoco
import numpy as np
import pytest

from beamloco.actuation import HelixWave, surface_to_curvature
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import gait_targets
from beamloco.envs.modes.config import StructureConfig
from beamloco.envs.helix import START_CLEARANCE, fit_helix, helix_radius
from beamloco.envs.modes import MODES, make_spec
from beamloco.envs.runner import run_paper_gait

H = 0.05


# ------------------------------------------------------------------------------------------------------ pattern
def test_helix_wave_turns_a_curvature_of_constant_magnitude_along_the_body():
    """Lateral wave plus the top / bottom wave P/4 later: |kappa| = 2 T / h everywhere, its direction turning by
    2 pi n along the body; the top wave lags the lateral one by a quarter period."""
    wave = HelixWave(amplitude=0.2, n_waves=2.0)
    s = np.linspace(0.0, 1.0, 401)
    kp, ky, eps = surface_to_curvature(wave(s, 0.3), H, H)
    np.testing.assert_allclose(np.hypot(kp, ky), 2 * 0.2 / H, rtol=1e-12)
    np.testing.assert_allclose(eps, 0.0)
    turn = np.unwrap(np.arctan2(ky, kp))
    assert abs(turn[-1] - turn[0]) == pytest.approx(2 * math.pi * 2.0, rel=1e-3)
    # the top face at t is the left face a quarter period earlier
    np.testing.assert_allclose(wave(s, 0.55)[0], wave(s, 0.30)[2], atol=1e-12)
    np.testing.assert_allclose(wave.rate(s, 0.3), (wave(s, 0.3 + 1e-6) - wave(s, 0.3 - 1e-6)) / 2e-6, atol=1e-5)
    # the reversed wave travels the other way
    back = HelixWave(amplitude=0.2, n_waves=2.0, direction=-1)
    np.testing.assert_allclose(back(s, 0.1), wave(1.0 - s, 0.1), atol=1e-12)


def test_helix_wave_head_amplitude_on_the_last_half_wavelength():
    wave = HelixWave(amplitude=0.12, n_waves=3.0, head_amplitude=0.24)
    s = np.array([0.0, 0.5, 0.8, 0.84, 0.9, 1.0])
    np.testing.assert_allclose(wave.amplitudes(s), [0.12, 0.12, 0.12, 0.24, 0.24, 0.24])


@pytest.mark.parametrize("field, value", [("amplitude", 1.5), ("n_waves", 0.0), ("direction", 0), ("lag", 2.0),
                                          ("head_amplitude", -2.0)])
def test_helix_wave_bad_values_are_named(field, value):
    with pytest.raises(ValueError, match=field):
        HelixWave(**{"amplitude": 0.2, field: value})


# ------------------------------------------------------------------------------------------ material curvature
def _formed(env: BeamEnv, t_bar: float) -> None:
    """Set ``env``'s joints to the actuator targets at ``t_bar`` (no ramp) and compute the kinematics."""
    m, d = env.model, env.data
    d.qpos[:] = m.qpos0
    d.qpos[env.joint_qpos] = gait_targets(env.mode, env.layout.joint_s_bar, t_bar) * env.joint_ds
    mujoco.mj_kinematics(m, d)


def _frame_curvature_torsion(rotations: np.ndarray, ds: float) -> tuple[np.ndarray, float]:
    """Curvature (1/m) at each joint and the mean torsion (1/m) from consecutive segment frames: the rotation between
    neighbours as a rotation vector over ds (the material Darboux vector); its component across the axis is the
    curvature vector, whose turning along the body plus the twist about the axis is the torsion."""
    omega = []
    for a, b in zip(rotations[:-1], rotations[1:]):
        quat, vel = np.empty(4), np.empty(3)
        mujoco.mju_mat2Quat(quat, (a.T @ b).ravel())
        mujoco.mju_quat2Vel(vel, quat, 1.0)
        omega.append(vel / ds)
    omega = np.array(omega)
    kappa = np.linalg.norm(omega[:, 1:], axis=1)
    turn = np.unwrap(np.arctan2(omega[:, 2], omega[:, 1]))
    return kappa, (turn[-1] - turn[0]) / (ds * (len(omega) - 1)) + float(omega[:, 0].mean())


@pytest.mark.parametrize("amplitude, n_waves", [(0.2, 2.0), (0.12, 3.0), (0.24, 3.0)])
@pytest.mark.parametrize("t_bar", [0.0, 0.37])
def test_actuators_set_the_material_curvature_of_a_helix(amplitude, n_waves, t_bar):
    """A helix prescribed through the actuator targets (curvature 2 T / h, torsion 2 pi n / L) is what the pitch and
    yaw joints build: measured from the segment frames within 2 % (HelixRoll's N = 40), and the helix fitted to the
    segment centres within 3 % (the two hinges of a joint compose with a twist of second order in kappa ds that
    oscillates along the body and averages out: 1.6 % at N = 80)."""
    env = BeamEnv("HelixRoll", amplitude=amplitude, n_waves=n_waves, ramp_cycles=0.0)
    _formed(env, t_bar)
    kappa, k = 2 * amplitude / H, 2 * math.pi * n_waves / env.mode.length
    measured, torsion = _frame_curvature_torsion(env.data.xmat[env.segment_bodies].reshape(-1, 3, 3), env.layout.ds)
    assert measured.mean() == pytest.approx(kappa, rel=0.02)
    assert abs(torsion) == pytest.approx(k, rel=0.02)
    fit = fit_helix(env.data.xpos[env.segment_bodies])
    assert fit.curvature == pytest.approx(kappa, rel=0.03)
    assert abs(fit.torsion) == pytest.approx(k, rel=0.03)
    assert fit.radius == pytest.approx(helix_radius(kappa, k), rel=0.03)


def test_fit_helix_recovers_an_exact_helix():
    phi = np.linspace(0.0, 7.0, 60)
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    e1 = np.cross(axis, [0.0, 0.0, 1.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    centre = np.array([0.3, -0.2, 0.5])
    pts = centre + 0.04 * (np.outer(np.cos(phi), e1) + np.outer(np.sin(phi), e2)) + np.outer(0.07 * phi, axis)
    fit = fit_helix(pts)
    assert fit.radius == pytest.approx(0.04, rel=1e-9) and fit.advance == pytest.approx(0.07, rel=1e-9)
    np.testing.assert_allclose(fit.axis, axis, atol=1e-9)
    with pytest.raises(ValueError, match="shape"):
        fit_helix(pts[:3])


# ------------------------------------------------------------------------------------------------------ HelixRoll
@functools.cache
def _run(mode: str, cycles: float | None = None, **overrides):
    return run_paper_gait(mode, cycles=cycles, **overrides)


def test_helix_roll_rolls_and_moves_forward_and_sideways():
    """The paper's outcome: it rolls (its sections turn about the axis, one turn per cycle) and moves forward and
    laterally; the speeds within 30 % of the no-slip rolling helix of the numpy reference (square section: the
    contact between the face, h/2, and the corner, the half diagonal, below the centre line)."""
    from beamloco.references.helix import helix_roll_no_slip

    r = _run("HelixRoll")
    m, spec = r.metrics, r.spec
    assert r.passed, r.checks()
    assert m["axial_roll"] / m["cycles"] == pytest.approx(-2 * math.pi, rel=0.1)
    p = spec.pattern
    lo = helix_roll_no_slip(p.amplitude, p.n_waves, length=spec.length, height=H)
    hi = helix_roll_no_slip(p.amplitude, p.n_waves, length=spec.length, height=H, contact_offset=H / math.sqrt(2))
    forward, lateral = m["speed_heading"] * spec.period, m["lateral_speed"] * spec.period
    assert 0.7 * lo.forward < forward < 1.3 * hi.forward
    assert 0.7 * lo.lateral < lateral < 1.3 * hi.lateral
    # the paper's "lateral faster" is a figure the model does not confirm: forward is faster, as in the reference
    assert m["lateral_to_forward"] < 1.0 and lo.ratio < 1.0


# --------------------------------------------------------------------------------------------- pillar and pipe
@pytest.mark.parametrize("mode", ["PillarClimb", "PipeClimb"])
def test_coiled_start_clears_the_cylinder_and_stands_on_the_floor(mode):
    env = BeamEnv(mode)
    env.reset(seed=0)
    m, d, spec = env.model, env.data, env.mode
    names = ["pillar"] if spec.structure.pillar_radius else [f"pipe{i}" for i in range(spec.structure.pipe_pieces)]
    gap = min(mujoco.mj_geomDistance(m, d, m.geom(f"box{i}").id, m.geom(n).id, 1.0, None)
              for i in range(spec.n_segments) for n in names)
    assert gap >= 0.5 * START_CLEARANCE
    assert env.lowest_point() == pytest.approx(spec.init_height, abs=2e-3)
    fit = fit_helix(d.xpos[env.segment_bodies])
    assert abs(fit.axis[2]) > 0.999 and np.hypot(*fit.centre[:2]) < 2e-3  # on the cylinder's axis
    tail_low = d.xpos[env.segment_bodies[0], 2] < d.xpos[env.segment_bodies[-1], 2]
    assert tail_low != spec.structure.head_down


def test_pillar_climb_climbs_with_the_wave_down_and_not_with_it_up():
    up = _run("PillarClimb")
    assert up.passed and up.metrics["rise"] > 0.1 and up.metrics["climb"] > 0.02, up.metrics
    spec = MODES["PillarClimb"]
    down = _run("PillarClimb", cycles=2.0, direction=-spec.pattern.direction)
    assert down.metrics["rise"] < 0.0 and down.metrics["climb"] < 0.0


def test_pipe_climb_climbs_with_the_wave_faster_than_round_the_pillar_and_not_reversed():
    pipe = _run("PipeClimb", cycles=3.0)
    assert pipe.passed and pipe.metrics["climb"] > 0.05, pipe.metrics
    assert pipe.metrics["climb"] > _run("PillarClimb").metrics["climb"]
    back = _run("PipeClimb", cycles=2.0, direction=-1)
    assert back.metrics["rise"] < 0.0


def test_pipe_pieces_doubled_change_the_climb_by_under_5_percent():
    spec = MODES["PipeClimb"]
    coarse = _run("PipeClimb", cycles=3.0)
    fine = _run("PipeClimb", cycles=3.0, pipe_pieces=2 * spec.structure.pipe_pieces)
    assert fine.metrics["climb"] == pytest.approx(coarse.metrics["climb"], rel=0.05)


@pytest.mark.parametrize("overrides, match", [
    (dict(pillar_radius=0.0), "pillar_radius"),
    (dict(pillar_radius=-0.01), "pillar_radius"),
    (dict(pipe_radius=0.03), "pipe_radius=0.03 m is narrower than the beam"),
    (dict(pipe_radius=0.1, pillar_radius=0.01), "exclude each other"),
    (dict(ramp_cycles=0.5), "ramp_cycles"),
    (dict(pipe_pieces=4), "pipe_pieces"),
    (dict(head_down="yes"), "head_down"),
])
def test_bad_climbing_scenes_are_named(overrides, match):
    base = "PillarClimb" if "pipe_radius" not in overrides else "PipeClimb"
    if "pipe_radius" in overrides and "pillar_radius" in overrides:
        base = "PipeClimb"
    with pytest.raises(ValueError, match=match):
        make_spec(base, **overrides)


def test_a_pillar_too_thick_for_the_coil_is_a_named_error():
    with pytest.raises(ValueError, match="pillar_radius=0.03 m"):
        BeamEnv("PillarClimb", pillar_radius=0.03)


def test_a_pillar_needs_the_helical_wave():
    with pytest.raises(ValueError, match="HelixWave"):
        dataclasses.replace(MODES["Wheel"], structure=StructureConfig(pillar_radius=0.01), ramp_cycles=0.0)


def test_a_pillar_on_a_mode_without_one_is_refused_naming_the_modes_with_one():
    with pytest.raises(ValueError, match=r"pillar_radius=0.01 does not apply to mode 'Wheel'.*PillarClimb"):
        make_spec("Wheel", pillar_radius=0.01)
