"""Swim (Fig 10a): the slithering beam in water, MuJoCo's ellipsoid fluid model on one slice per segment."""

from __future__ import annotations

import math

import gymnasium
import numpy as np
import pytest

import beamloco  # noqa: F401  (registers the envs)
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.runner import run_paper_gait


def per_cycle(cycles: float = 2.0, **overrides) -> float:
    """Body lengths per cycle along +x after the first cycle (signed; - = toward the tail)."""
    r = run_paper_gait("Swim", cycles=cycles, **overrides)
    assert not r.warnings, r.warnings
    return r.metrics["displacement"] / r.metrics["steady_cycles"] / r.spec.length


def test_swims_opposite_to_the_wave():
    """The wave runs tail -> head (cyan -> orange, as in Fig 10); an undulatory swimmer goes the other way: toward the
    tail.  Reversing the wave reverses the swimming, to 5 % (the mirror image of the start is not the same start:
    the wave's phase at the ends differs)."""
    forward = per_cycle()
    backward = per_cycle(direction=-1)
    assert forward < -0.1, forward
    assert backward == pytest.approx(-forward, rel=0.05)


def test_converged_in_segments():
    """The slices keep the fluid forces per unit length independent of N: the default N = 40 within 5 % of N = 80
    (and N = 20 within 10 %)."""
    v40, v80 = per_cycle(), per_cycle(n_segments=80)
    assert v40 == pytest.approx(v80, rel=0.05)
    assert per_cycle(n_segments=20) == pytest.approx(v80, rel=0.10)


def test_the_kutta_lift_makes_the_thrust():
    """Without MuJoCo's Kutta lift term the beam hardly swims (beamloco study swim-fluid, part 'terms')."""
    coef = beamloco.MODES["Swim"].water.fluid_coef
    without = per_cycle(fluid_coef=(coef[0], coef[1], coef[2], 0.0, coef[4]))
    assert abs(without) < 0.3 * abs(per_cycle())


def test_segment_boxes_alone_do_not_converge():
    """MuJoCo's inertia-box model on each segment (no slices) gives speeds that change sign with N: the reason for
    the slices."""
    v20, v80 = per_cycle(fluid_shape="box", n_segments=20), per_cycle(fluid_shape="box", n_segments=80)
    assert abs(v20 - v80) > 0.05 and np.sign(v20) != np.sign(v80), (v20, v80)


def test_floats_half_immersed_and_swims():
    """immersion='surface' with density = fluid_density / 2: the centre line settles at the surface (half the
    section under water) and the beam swims toward the tail as submerged."""
    env = BeamEnv("Swim", immersion="surface", density=499.0, init_height=0.03, reset_noise_scale=0.0)
    env.reset(seed=0)
    zero = np.zeros(env.action_space.shape, dtype=np.float32)
    for _ in range(150):  # 3 s passive: drops 30 mm into the water and comes to rest at the equilibrium
        env.step(zero)
    assert abs(env.com()[2]) < 1e-3, env.com()
    assert per_cycle(immersion="surface", density=499.0) < -0.1


def test_surface_needs_a_lighter_beam():
    with pytest.raises(ValueError, match="density"):
        BeamEnv("Swim", immersion="surface")


@pytest.mark.parametrize(
    "override, word",
    [({"fluid_density": -1.0}, "fluid_density"), ({"fluid_viscosity": -1e-3}, "fluid_viscosity"),
     ({"fluid_slice": 0.0}, "fluid_slice"), ({"fluid_coef": (0.5, 0.25, 1.5, -1.0, 1.0)}, "fluid_coef"),
     ({"immersion": "deep"}, "immersion"), ({"medium": "lava"}, "medium"), ({"fluid_shape": "sphere"}, "fluid_shape")],
)
def test_bad_water_settings_are_refused(override, word):
    with pytest.raises(ValueError, match=word):
        gymnasium.make("beamloco/Swim-v0", **override)


def test_reward_is_progress_toward_the_tail():
    """The paper gait earns positive forward reward: Swim rewards progress along -x (forward_reward_weight = -1)."""
    env = BeamEnv("Swim")
    obs, _ = env.reset(seed=0)
    gait, total = paper_gait(env), 0.0
    for _ in range(int(round(2 * env.mode.period / env.mode.control_dt))):
        obs, r, _, _, info = env.step(gait(obs))
        total += info["reward_forward"]
    assert total > 0 and env.displacement() < 0
    assert math.isfinite(total)


def test_against_the_numpy_reference():
    """The independent resistive-force reference (same ellipsoid terms on the prescribed shape, with the body's
    inertia; references/swim.py) swims at the same speed: default Swim within 10 % at T_max = 0.2 (measured 3 %,
    beamloco study swim-fluid part 'reference'; the issue's bound is 25 %)."""
    from beamloco.references.swim import swim_reference

    spec = beamloco.MODES["Swim"]
    ref = swim_reference(amplitude=0.2, n_waves=2.0, length=spec.length, height=spec.height, width=spec.width,
                         period=spec.period, body_density=spec.density, fluid_density=spec.water.fluid_density,
                         viscosity=spec.water.fluid_viscosity, n_segments=spec.n_segments, fluidcoef=spec.water.fluid_coef,
                         lateral_semi_axis=spec.water.fluid_slice * spec.segment_length / 2, n_periods=3)
    assert per_cycle(cycles=3.0) == pytest.approx(ref["body_lengths_per_cycle"], rel=0.10)
