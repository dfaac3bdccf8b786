"""Section 3.2.1 of the paper: turning and spinning by differential excitation (Fig 6c-e), Slither's siblings.

Both are the Slither beam (L = 2 m, h = d = 0.05 m, nu = -0.3, mu = 0.3, E = 1e6 Pa, P = 4 s, two waves; see
:mod:`.sec2`) with the second lateral face driven at ``-alpha T`` instead of ``-T`` (Fig 6a).  Then the centre line
carries the curvature ``(1 + alpha) T / d`` and a mean axial strain ``(1 - alpha) T / 2``: the ``axial`` slide of
every joint is actuated with it, and each edge's Poisson offset follows its own fibre strain (the slide's actual
extension plus the actual bend, :func:`beamloco.envs.beam.edge_offsets`).
"""

from __future__ import annotations

import dataclasses

from beamloco.actuation import TravellingWave
from beamloco.envs.modes.config import OVERHEAD, BenchMode
from beamloco.envs.modes.sec2 import SLITHER_VARIANTS
from beamloco.envs.modes.spec import MODES, Check, add, add_bench

_SLITHER = MODES["Slither"]
"""Beam, material, friction, contact, gait timing and numerics of both modes: Slither's (envs/modes/sec2.py)."""

_TURN_RATE_FLOOR = 0.1
"""rad per cycle: a beam "turns" when its steady heading changes faster than this, 2.5x the heading drift of the
straight Slither gait over its first cycles (0.04 rad per cycle, a transient of the ramp)."""

add(
    dataclasses.replace(
        _SLITHER,
        name="SlitherTurn",
        figure="Fig 6c",
        description="turning on a curved path: the slithering wave with the second lateral face at alpha = 1/2",
        shot=OVERHEAD,
        # N = 40 (Slither's dt = 1 ms, CG <= 20): the curvature (1 + alpha) T_max / d = 12 / m turns a joint by
        # kappa ds = 1.2 rad at N = 20, where the turn rate is unresolved (-0.24 .. -0.41 rad per cycle over dt and
        # solver settings, a converged Newton solve -0.27); at N = 40 every setting lies within 1-7 % of the finest
        # (N = 80, dt = 0.5 ms, Newton: -0.376), this one 3.7 % (results/speed_error_turn/speed_error.md)
        n_segments=40,
        dofs=("yaw", "axial"),
        pattern=TravellingWave(amplitude=0.4, n_waves=2.0, plane="yaw", alpha=0.5),
        episode_cycles=8.0,
        metric_groups=("turn",),
        checks=(
            Check("steady_turn_rate", "<", -_TURN_RATE_FLOOR, paper="travels along a curved path (direction not "
                  "given; here clockwise, toward the weakly driven right face: the bends convex on the left are "
                  "extended, those convex on the right contracted)"),
            Check("speed_heading", ">", 0.0, paper="still slithers with the wave (toward the head) along its curved "
                  "path (m/s along its mean heading: its displacement along the initial axis circles back)"),
        ),
        paper_result="travels along a curved path (alpha = 1/2, T_max = 0.4)",
        notes="The paper's alpha = 1/2, T_max = 0.4, two waves; the rest as Slither (E = 1e6 Pa, P = 4 s: the paper "
        "gives neither).  The turn comes from the mean axial strain alone: the same curvature as a symmetric wave "
        "(no extension) does not turn, in MuJoCo or in the quasi-static reference.  MuJoCo turns slower than the "
        "reference with a uniform load and close to the one whose foot springs follow the Poisson offsets (README "
        "Known gaps); at alpha = 3/4 the prescribed shape crosses itself, which the reference ignores and MuJoCo's "
        "self-contact stops.  Measured by beamloco study slither-siblings --part turn (results/slither_siblings.md).",
    )
)

add(
    dataclasses.replace(
        _SLITHER,
        name="Spin",
        figure="Fig 6d-e",
        description="spinning in place: opposite waves on the two halves, alpha = 1/3",
        shot=OVERHEAD,
        # Slither's numerics: at N = 20 (kappa ds = 0.8 rad) the spin rate was within 0.1-8 % of the finest (N = 80,
        # dt = 0.5 ms, Newton) over dt and solver settings (results/speed_error_spin/, measured before the edge
        # contact fix of 2026-12-17 and not re-run since: README Known gaps)
        dofs=("yaw", "axial"),
        # the head half carries the tail half's field turned by 180 degrees about the middle (TravellingWave.opposed)
        pattern=TravellingWave(amplitude=0.3, n_waves=2.0, plane="yaw", alpha=1.0 / 3.0, opposed=True),
        episode_cycles=8.0,
        metric_groups=("turn",),
        checks=(
            Check("steady_turn_rate", "<", -_TURN_RATE_FLOOR, paper="spins (direction not given; here clockwise, as "
                  "SlitherTurn: each half turns toward its weakly driven face)"),
            Check("drift", "<", 0.05, paper="with the center of the model static (drift < 0.05 body lengths per "
                  "cycle)"),
        ),
        paper_result="spins with its centre static (alpha = 1/3, T_max = 0.3)",
        notes="'The strain field for the right half is reversed' is read as the tail half's field turned by 180 "
        "degrees about the middle: wave reversed and lateral faces swapped.  That point symmetry is the one under "
        "which the halves' thrusts cancel and their turning moments add; the mirror image (wave reversed, faces "
        "kept) cancels the moments too and does not spin (reference).  MuJoCo spins a little faster than the "
        "quasi-static reference; both spin fastest near alpha = 1/3 (not at alpha = 0: the curvature "
        "(1 + alpha) T / d shrinks with alpha).  beamloco study slither-siblings --part spin "
        "(results/slither_siblings.md).",
    )
)

# --- benchmark choices (beamloco study speed-error / overhead) ------------------------------------------------------
def _turning(note: str) -> BenchMode:
    return BenchMode(
        variants=SLITHER_VARIANTS,
        metric="steady_turn_rate",
        unit="rad/cycle",
        cycles=3.0,
        formula="slither:turn_rate_for",
        formula_label="no formula in the paper; column: the quasi-static reference (references/slither.py)",
        note=note,
        reference=(("solver", "Newton"), ("solver_iterations", 20)),
    )


add_bench(
    SlitherTurn=_turning("steady turn rate over cycles 1-3 (ramp 0.5 cycle, 1 cycle discarded)"),
    Spin=dataclasses.replace(
        _turning("steady spin rate over cycles 1-3 (ramp 0.5 cycle, 1 cycle discarded)"),
        unconverged="N = 20 spins faster than N = 40 (the error is N's: halving the timestep hardly moves it); "
        "the spin's check passes at every rung",
        unconverged_evidence="docs/benchmarks.md#defaults-against-the-converged-rung; beamloco study default-spread --modes Spin",
    ),
)
