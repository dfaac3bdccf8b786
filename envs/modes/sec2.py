"""Section 2 of the paper: the two fundamental models, worm-like crawling (Fig 1) and snake-like slithering (Fig 2)."""

from __future__ import annotations

import math

from beamloco.actuation import TravellingWave, crawl_bend
from beamloco.envs.modes.config import BenchMode
from beamloco.envs.modes.spec import Check, ModeSpec, add, add_bench

CRAWL_BEAM: dict = dict(
    length=1.0, height=0.05, width=0.05, young=1.0e7, density=1100.0, poisson=0.3, damping_time=0.01, friction=0.4,
    self_friction=0.4,
)
"""The Crawl beam of Fig 1 (geometry, material, friction without the low-friction tail end): the beam of the
wheeling and square-wave modes (envs/modes/sec322.py, sec324.py; the paper: "L = 1.0 m in all figures here")."""


def slither_checks() -> tuple[Check, ...]:
    return (
        Check("displacement", ">", 0.0, paper="nu < 0 slithers in the wave's direction (toward the head)"),
        Check("efficiency", "~", 0.3, tol=0.1, figure=True, paper="movement efficiency ~ 0.3 (Sec 3.2.1)",
              reason="the independent quasi-static Coulomb reference moves about as fast as MuJoCo, a third of the "
              "paper's figure; Eq 1, which assumes anchored crests, overshoots both",
              evidence="docs/modes/slithering.md#mujoco-against-the-independent-reference"
              "; beamloco study slither-validate"),
    )



add(
    ModeSpec(
        name="Crawl",
        figure="Fig 1",
        description="worm-like crawling: out-of-plane bend/unbend, low friction on the tail end",
        length=1.0,
        height=0.05,
        width=0.05,
        # N = 20: the cheapest N within 5 % of the finest (N = 80, dt = 0.25 ms) on eta (beamloco study speed-error)
        # that also passes the stability suite: N = 10 is within 5 % on eta but whips under bang-bang random actions
        # beyond what timestep / 16 resolves within 3 s (|qvel| 276 rad/s: truncated, see
        # ModeSpec.max_step_rotation), and its arch sags 6 % more (theta 2.66 vs 2.82 rad).
        n_segments=20,
        young=1.0e7,
        poisson=0.3,
        friction=0.4,
        tail_friction=0.05,
        dofs=("pitch",),
        contact="body",
        # theta_max = pi: the paper gives none for Fig 1; the arch holds there (at pi/2 it sags onto the ground).
        pattern=crawl_bend(math.pi, height=0.05, length=1.0),
        # P = 2 s (the paper's period for Figs 3h and 5): quasi-static P >= 4 s gives eta ~ 0 (unbending undoes
        # bending), P <= 2 s crawls with eta 0.11-0.21 (beamloco study crawl-period, results/crawl_period.md).
        period=2.0,
        # dt = 1 ms with a 2 ms contact (2 dt, the stiffest it resolves): the longest step whose 30 s of bang-bang
        # random actions pass the stability suite with room.  The beam slaps into itself at ~10 m/s, and a softer
        # contact lets the boxes overlap more than half the thickness: 2 ms / 4 ms fails, 1.25 ms / 2.5 ms passes by
        # half a millimetre on one seed (beamloco study random-actions --modes Crawl --set timestep=...
        # contact_timeconst=... frame_skip=...; docs: Benchmarks, Stability).  Within 5 % of the converged rung.
        timestep=0.001,
        contact_timeconst=0.002,
        # 20 ms control period (results/overhead.md); 40 ms let bang-bang random actions blow the beam up before
        # the step refinement existed (tests/test_stability.py)
        frame_skip=20,
        # Newton: 1.4x faster than CG at 50 iterations with the same eta to 4 digits (it converges in a few
        # iterations where CG runs to its cap); 10 CG iterations were 1.3x faster too but diverged (BADQACC at
        # 2.9 s) under bang-bang random actions (tests/test_stability.py), Newton passes that suite
        solver="Newton",
        episode_cycles=8.0,
        settle_cycles=1.0,
        checks=(
            Check("displacement", ">", 0.0, paper="moves toward the high-friction (right) end"),
            Check("efficiency", "~", 0.2, tol=0.1, figure=True, paper="eta ~ 0.2 (Sec 3.1.1)",
                  reason="a dynamic effect: quasi-statically the unbending undoes the bending, and eta depends on "
                  "the period the paper does not give",
                  evidence="docs/modes/crawling.md#efficiency-against-the-period"
                  "; beamloco study crawl-period --cycles 5"),
        ),
        paper_result="crawls toward the high-friction end, eta ~ 0.2",
    )
)

add(
    ModeSpec(
        name="Slither",
        figure="Fig 2 / Fig 6b",
        description="snake-like slithering: in-plane travelling wave, Poisson edge contact, isotropic friction",
        length=2.0,
        height=0.05,
        width=0.05,
        # N = 20: N = 10 gets slithering against the wave (nu > 0) wrong by a factor 2.7 (results/speed_error/).
        n_segments=20,
        young=1.0e6,
        poisson=-0.3,
        friction=0.3,
        dofs=("yaw",),
        contact="edges",
        pattern=TravellingWave(amplitude=0.2, n_waves=2.0, plane="yaw"),
        period=4.0,
        ramp_cycles=0.5,
        # dt = 1 ms: within 5 % of the finest ladder rung (N = 80, dt = 0.25 ms, Newton) on both the nu = -0.3 and
        # nu = +0.3 speeds (beamloco's speed-error ladder, beamloco study speed-error); dt = 2 ms misses the
        # reference at nu = 0 (the level-edge load split on the roll hinges depends on dt).
        timestep=0.001,
        frame_skip=20,
        # Newton, solved to convergence (4-7 iterations a step).  CG capped at 20 iterations ran to its cap on most
        # steps: its unconverged contact forces depended on the solver's internals, so MuJoCo 4.2.0's reworked CG
        # gave another trajectory than 4.1.0 (bit-identical for 706 physics steps, then apart), and 3 s of bang-bang
        # seed 0 then peaked past what timestep / 16 resolves.  Converged, both versions give one trajectory (to
        # rounding) and the headline metrics are unchanged to 4 digits, for ~1.1-1.3x the cost at N = 20 (1.4-1.6x
        # at N = 40: SlitherTurn, SlitherDamaged, which inherit it).  docs: "MuJoCo versions".
        solver="Newton",
        episode_cycles=5.0,
        settle_cycles=1.0,
        checks=slither_checks(),
        paper_result="nu = -0.3 moves with the wave (toward the head), eta ~ 0.3",
    )
)

# --- benchmark choices (beamloco study speed-error / overhead) ------------------------------------------------------
SLITHER_VARIANTS: tuple[dict, ...] = (
    {"contact_timeconst": 0.01},
    {"solver": "CG", "solver_iterations": 20},
    {"solver_iterations": 10},
    {"solver_iterations": 15},
    {"solver_iterations": 30},
    {"timestep": 0.00125, "frame_skip": 16, "solver_iterations": 15},
    {"timestep": 0.0005, "frame_skip": 40, "solver_iterations": 15},
)
"""Solver and timestep variants of the slithering family at its default N (iteration caps, CG cut off at 20, dt
1.25 ms: 16 steps per 20 ms control period)."""

add_bench(
    Slither=BenchMode(
        metric="speed",
        unit="m/s",
        cycles=3.0,
        formula="slither:eq_speed_for",
        formula_label="Eq (1), V = (lam/P)[(k0 lam/4pi)^2 + k0 h/2], lam = L/n, k0 = 2 Tmax/h",
        note="steady speed over cycles 1-3 (ramp 0.5 cycle, 1 cycle discarded); error = the larger of the errors at "
        "nu = -0.3 (the paper gait) and at nu = +0.3 (slithering against the wave, which N = 10 gets wrong)",
        probes=({}, {"poisson": 0.3}),
        # the reference is the finest grid setting solved to convergence
        reference=(("solver", "Newton"), ("solver_iterations", 20)),
    ),
    Crawl=BenchMode(
        metric="efficiency",
        cycles=4.0,
        formula_label="no closed formula (the paper states eta ~ 0.2)",
        note="eta = distance per cycle / L over cycles 1-4 (1 cycle discarded)",
    ),
)
