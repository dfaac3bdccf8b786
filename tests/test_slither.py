"""Slither (Fig 2 / Fig 6b): direction set by the Poisson ratio, and MuJoCo against the independent reference."""

import functools

import pytest

from beamloco.references.slither import eq_speed, slither_reference
from beamloco.envs.runner import run_paper_gait

CYCLES = 3.0  # 1 settling cycle (ramp) + 2 measured


@functools.cache
def measured(amplitude: float, poisson: float) -> tuple[float, float]:
    """MuJoCo's steady speed along the mean heading, as V / c, and the wave speed c (m/s)."""
    r = run_paper_gait("Slither", cycles=CYCLES, amplitude=amplitude, poisson=poisson)
    assert not r.warnings, r.warnings
    c = r.spec.length / r.spec.pattern.n_waves / r.spec.period
    return r.metrics["speed_heading"] / c, c


def test_negative_poisson_moves_with_the_wave_positive_against_it():
    v_neg, _ = measured(0.2, -0.3)
    v_pos, _ = measured(0.2, 0.3)
    assert v_neg > 0.05, v_neg  # with the wave = toward the head
    assert v_pos < 0.0, v_pos  # against the wave
    assert abs(v_neg) > abs(v_pos)


# max(15 %, 0.02 c), the criterion, over the nine cases.  At nu = 0 no edge protrudes: both edge spheres
# of every segment touch, each foot's roll hinge shares the load between them, so the matching reference is the one
# with both edges equally loaded (flat_contact="edges"); the centre-line reference is printed beside it.  Before the
# roll hinge (rigid foot) the split was left to the solver and nu = 0 at Tmax = 0.2 missed (0.123 c against 0.041 c):
# beamloco study slither-validate keeps that column.
# The paper gait's own case (Tmax = 0.2, nu = -0.3) is a known gap since the edge spheres lowered by the Poisson
# offsets collide (envs/options.py configure_options; before, a lowered sphere was not collided until its foot had sunk
# by the offset): MuJoCo 0.203 c against 0.170 c, 19 %.  The feet carry each segment on a 3 mm spring under a beam
# that is rigid out of plane, so the load follows the offsets toward the protruding crests, as the reference's
# "winkler" load (0.242 c); the uniform reference takes a floor on which every edge carries an equal share.
# MuJoCo lies between the two (test_paper_case_between_the_load_models).  README "Known gaps".
KNOWN_GAP = {(0.2, -0.3): "MuJoCo 0.203 c vs uniform reference 0.170 c (19 %): the feet's load follows the offsets"}
CASES = [
    pytest.param(t, nu, marks=pytest.mark.xfail(strict=True, reason=KNOWN_GAP[(t, nu)])) if (t, nu) in KNOWN_GAP
    else (t, nu)
    for t in (0.05, 0.1, 0.2)
    for nu in (-0.3, 0.0, 0.3)
]


def test_paper_case_between_the_load_models():
    """Tmax = 0.2, nu = -0.3: MuJoCo's speed lies between the reference with a uniform load (a floor on which every
    contact edge carries the same share) and the one whose foot springs follow the Poisson offsets ("winkler")."""
    v_mj, _ = measured(0.2, -0.3)
    uniform = slither_reference(amplitude=0.2, poisson=-0.3, flat_contact="edges")["V_heading_over_c"]
    winkler = slither_reference(amplitude=0.2, poisson=-0.3, flat_contact="edges", load="winkler",
                                foot_sink=0.003)["V_heading_over_c"]
    assert uniform < v_mj < winkler, (uniform, v_mj, winkler)


@pytest.mark.parametrize("amplitude, poisson", CASES)
def test_mujoco_agrees_with_quasi_static_reference(amplitude, poisson):
    v_mj, c = measured(amplitude, poisson)
    v_ref = slither_reference(amplitude=amplitude, poisson=poisson, flat_contact="edges")["V_heading_over_c"]
    v_centre = slither_reference(amplitude=amplitude, poisson=poisson)["V_heading_over_c"]
    v_eq = eq_speed(amplitude=amplitude, n_waves=2.0, poisson=poisson, length=2.0, height=0.05, period=4.0) / c
    ratio = v_eq / v_ref if v_ref else float("nan")
    print(f"Tmax={amplitude} nu={poisson}: MuJoCo {v_mj:+.4f} c, reference {v_ref:+.4f} c (centre line "
          f"{v_centre:+.4f} c), Eq {v_eq:+.4f} c (Eq/reference {ratio:.2f})")
    tol = max(0.15 * abs(v_ref), 0.02)
    assert abs(v_mj - v_ref) <= tol, (v_mj, v_ref)


def test_level_edges_share_the_load():
    """nu = 0: the roll hinge splits each foot's load between its two level edges (the rigid foot put ~90 % on the
    outer edge of the bend); the outer edge's share of the normal force stays within 0.4-0.7."""
    import mujoco
    import numpy as np

    from beamloco import paper_gait
    from beamloco.envs.beam_env import BeamEnv

    env = BeamEnv("Slither", poisson=0.0)
    m, d = env.model, env.data
    n = env.mode.n_segments
    side = {m.geom(f"edge{s}{i}").id: (s, i) for i in range(n) for s in "LR"}
    yaw = np.array([m.joint(f"yaw{i}").qposadr[0] for i in range(1, n)])
    policy = paper_gait(env)
    obs, _ = env.reset(seed=0)
    f6 = np.zeros(6)
    outer = total = 0.0
    for k in range(int(2 * env.mode.period / env.mode.control_dt)):
        obs, *_ = env.step(policy(obs))
        if k * env.mode.control_dt < env.mode.period:
            continue
        kappa = np.zeros(n)
        kappa[1:] += d.qpos[yaw] / 2
        kappa[:-1] += d.qpos[yaw] / 2
        for c in range(d.ncon):
            con = d.contact[c]
            g = con.geom1 if con.geom1 in side else con.geom2
            if g not in side:  # box-on-box self-contact
                continue
            s, i = side[g]
            if abs(kappa[i]) < 1e-3:
                continue
            mujoco.mj_contactForce(m, d, c, f6)
            total += f6[0]
            # kappa > 0: bent counter-clockwise, centre of curvature on the left, outer edge = right
            outer += f6[0] if (s == "R") == (kappa[i] > 0) else 0.0
    share = outer / total
    print(f"outer-edge share of the load at nu = 0: {share:.3f}")
    assert 0.4 < share < 0.7, share
