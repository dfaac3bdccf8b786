"""Wheeling (Fig 7): Wheel on the ground, RingWheel (a closed ring), WallClimb (between two walls)."""

import math

import mujoco
import numpy as np
import pytest

from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.modes import make_spec
from beamloco.references.wheel import ring_contact_analytic, wheel_no_slip
from beamloco.envs.runner import run_paper_gait


# ------------------------------------------------------------------------------------------------------------ Wheel
def test_wheel_moves_with_the_wave():
    r = run_paper_gait("Wheel", cycles=3.0)
    assert not r.warnings
    assert r.metrics["displacement"] / 2.0 / r.spec.length > 0.05  # toward the head, the wave's direction


def test_wheel_has_no_poisson_term_to_vary():
    """The paper: in wheeling the Poisson ratio no longer affects speed or direction.  In this model that holds by
    construction -- body contact has no Poisson effect (it acts only through the edge contact of the in-plane
    modes) -- so runs at several nu would be one run; the override is refused, saying why (the no-slip reference
    puts a number on the thickening's effect: docs/modes/wheeling.md)."""
    with pytest.raises(ValueError, match=r"poisson=0.3 does not apply to mode 'Wheel' \(contact='body'\)"):
        make_spec("Wheel", poisson=0.3)


@pytest.mark.parametrize("overrides", [{}, {"n_segments": 20}, {"period": 4.0}])
def test_wheel_within_10_percent_of_the_no_slip_reference(overrides):
    """The troughs roll without slip (references/wheel.py): MuJoCo within 10 % over N and the period (measured
    0-1 %; at P = 1 s the beam's inertia costs 4 %: results/modes32_wheel.md)."""
    r = run_paper_gait("Wheel", cycles=3.0, **overrides)
    spec = r.spec
    ref = wheel_no_slip(spec.pattern, length=spec.length, height=spec.height, poisson=spec.poisson)["speed"]
    eta = r.metrics["displacement"] / 2.0 / spec.length
    assert eta == pytest.approx(ref, rel=0.1), (eta, ref)


# -------------------------------------------------------------------------------------------------------- RingWheel
def _closure_gap(env):
    """Distance (m) and angle (rad) between the ring's closure body and segment 0 (the weld's violation)."""
    m, d = env.model, env.data
    a, b = m.body("ring_close").id, m.body("seg0").id
    q = np.zeros(4)
    mujoco.mju_mulQuat(q, d.xquat[a], d.xquat[b] * np.array([1.0, -1.0, -1.0, -1.0]))
    return float(np.linalg.norm(d.xpos[a] - d.xpos[b])), 2.0 * math.acos(min(1.0, abs(q[0])))


def test_ring_is_a_closed_circle_at_rest():
    env = BeamEnv("RingWheel")
    env.reset(seed=0)
    spec = env.mode
    assert env.action_space.shape == (2 * spec.n_segments,)  # N joints per DOF round a ring
    gap, angle = _closure_gap(env)
    assert gap < 1e-9 and angle < 1e-9
    centres = env.data.xpos[env.segment_bodies]
    radius = np.linalg.norm(centres[:, [0, 2]] - centres[:, [0, 2]].mean(axis=0), axis=1)
    apothem = 0.5 * spec.segment_length / math.tan(math.pi / spec.n_segments)
    np.testing.assert_allclose(radius, apothem, rtol=1e-9)
    assert abs(env.lowest_point()) < 1e-9  # standing on the floor


def test_ring_rolls_and_stays_closed():
    """The ring rolls (centre moves, ring turns about its axis) and its closing weld holds the gap below 1 % of ds."""
    env = BeamEnv("RingWheel")
    policy = paper_gait(env)
    obs, _ = env.reset(seed=0)
    x0, worst = env.com()[0], 0.0
    for _ in range(int(round(2.0 * env.mode.period / env.mode.control_dt))):
        obs, _, _, truncated, _ = env.step(policy(obs))
        assert not truncated
        worst = max(worst, _closure_gap(env)[0])
    assert worst < 0.01 * env.mode.segment_length, worst
    assert env.com()[0] - x0 < -0.3  # rolls toward -x: measured ~0.5 m per cycle


def test_ring_rolls_without_much_slip():
    """Distance rolled against the rotation: a rolling circle of circumference L covers L per turn."""
    r = run_paper_gait("RingWheel", cycles=3.0)
    m = r.metrics
    rolled = -m["flip"] / (2.0 * math.pi) * r.spec.length
    assert m["total_displacement"] < 0.0
    assert abs(m["total_displacement"]) == pytest.approx(rolled, rel=0.15)


@pytest.mark.parametrize("n_segments", [20, 40])
def test_ring_within_10_percent_of_the_tank_track_reference(n_segments):
    """In the frame where its shape is steady the material circulates; no slip of the outer face where it touches
    gives the distance per cycle (references/wheel.py, ring_contact_analytic): measured 1-7 % above it."""
    r = run_paper_gait("RingWheel", cycles=3.0, n_segments=n_segments)
    p, spec = r.spec.pattern, r.spec
    ref = ring_contact_analytic(p.amplitude, p.alpha, p.n_waves, length=spec.length, height=spec.height)["distance"]
    eta = r.metrics["efficiency"]
    assert eta == pytest.approx(ref, rel=0.1), (eta, ref)


@pytest.mark.parametrize(
    "overrides, match",
    [
        (dict(height=0.4), "overlap"),
        (dict(n_segments=10, height=0.2), "overlap"),
        (dict(n_waves=1.5), "whole number"),
        (dict(n_segments=6), "n_segments >= 8"),
        (dict(contact="edges"), "ring=True needs"),
        (dict(init_tilt=0.3), "ring=True is its own rest shape"),
    ],
)
def test_bad_ring_is_refused(overrides, match):
    with pytest.raises(ValueError, match=match):
        make_spec("RingWheel", **overrides)


# -------------------------------------------------------------------------------------------------------- WallClimb
def test_wall_climb_climbs():
    r = run_paper_gait("WallClimb", cycles=3.0)
    assert not r.warnings
    assert r.metrics["climb"] > 0.03  # m per cycle: measured ~0.12
    assert abs(r.trajectory[-1, 1]) < 0.05  # stays in the slot (no sideways fall)


def test_walls_closer_than_the_beam_are_refused():
    with pytest.raises(ValueError, match="walls_gap"):
        make_spec("WallClimb", walls_gap=0.04)
    with pytest.raises(ValueError, match="walls_gap"):
        make_spec("WallClimb", walls_gap=-0.1)


def test_upright_start_stands_on_its_tail_between_the_walls():
    env = BeamEnv("WallClimb", reset_noise_scale=0.0)
    env.reset(seed=0)
    assert env.tail()[2] == pytest.approx(0.0, abs=1e-9)
    assert env.head()[2] == pytest.approx(env.mode.length, abs=1e-9)
    assert abs(env.lowest_point()) < 1e-9
    assert abs(env.tail()[0]) < 1e-9


def test_wheeling_study_on_a_tiny_setting(tmp_path):
    """beamloco study wheeling (README "Wheeling") runs one part on a short setting and writes its table."""
    from beamloco.studies import wheeling

    out = tmp_path / "wheel.md"
    text = wheeling.STUDY.run(["--part", "walls", "--cycles", "1.2", "--out", str(out)])
    assert "| 0.13 | 0.8 |" in text and out.with_suffix(".json").exists()
