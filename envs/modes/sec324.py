"""Section 3.2.4 of the paper: square waves (Fig 9) -- turning over, 1-D squirming and creeping.

A region of length delta = L / 3 sweeps the beam once per period (:class:`~beamloco.actuation.SquareWave`, the paper's
``4 (t_bar - n) - 3 s_bar in (0, 1]``).  All three are the Crawl beam (L = 1 m, h = d = 0.05 m, rho = 1100 kg/m^3,
E = 1e7 Pa, tau = 0.01 s) with uniform friction 0.4.  The square wave switches each joint's strain on and off; the
actuators follow through their first-order response (``activation_time``), 0.1 s here (P / 40, the order of a
pneumatic or dielectric actuator's response): at Crawl's 0.02 s a 0.24 strain step accelerates the beam's parts
faster than friction can hold them (6 mm in 20 ms, ~15 m/s^2 against mu g = 4 m/s^2), and the steps' impulses add a
motion the quasi-static references (references/square.py) do not have.  All three modes keep their direction
over 0.02-0.2 s; the table is beamloco study square-waves --part activation (README "Square waves").
"""

from __future__ import annotations

import math

from beamloco.actuation import SquareWave
from beamloco.envs.modes.sec2 import CRAWL_BEAM
from beamloco.envs.modes.config import ALONGSIDE, BenchMode, EdgeFeet
from beamloco.envs.modes.spec import Check, add, add_bench, family

_MATERIAL = (
    "Crawl beam: L = 1 m, h = d = 0.05 m, E = 1e7 Pa, rho = 1100 kg/m^3, tau = 0.01 s, mu = 0.4; actuator response "
    "0.1 s (see envs/modes/sec324.py); N and dt by the speed-error ladder (README)."
)


_square_beam = family(
    "A section 3.2.4 mode: the Crawl beam with uniform friction, P = 4 s and the numerics above.",
    **CRAWL_BEAM,
    n_segments=40,
    contact="body",
    dofs=("pitch",),
    # P = 4 s: the region passes a point in P / 4 = 1 s, ten actuator response times
    period=4.0,
    activation_time=0.1,
    timestep=0.0005,
    frame_skip=40,
    contact_timeconst=0.002,
    solver="Newton",
    episode_cycles=5.0,
    settle_cycles=1.0,
)


add(
    _square_beam(
        name="SquareTurnOver",
        figure="Fig 9a-b",
        description="square-wave bending region (top +T, bottom -T) sweeping the beam: it turns over every cycle",
        # N = 20, dt = 1 ms: 2.5 % from the finest (N = 80, dt = 0.25 ms; results/speed_error_square/speed_error.md)
        n_segments=20,
        timestep=0.001,
        frame_skip=20,
        pattern=SquareWave(amplitude=0.24),
        metric_groups=("rotation",),
        checks=(
            Check("displacement", "<", 0.0, paper="moves opposite to the wave propagation direction"),
            Check("flip", "<", -0.9 * math.pi, per_cycle=True,
                  paper="stable turnover locomotion, cycle after cycle"),
        ),
        paper_result="turns over stably, moving against the wave",
        notes=_MATERIAL
        + " The region bends to 2 T delta / h = 3.2 rad: the beam folds over itself and lands upside down once per "
        "period, each turnover a half turn toward the tail (flip -pi per cycle).",
    )
)

add(
    _square_beam(
        name="Squirm",
        figure="Fig 9c-d",
        description="square-wave axial extension (both faces +T) sweeping the beam, Poisson contact: 1-D squirming",
        shot=ALONGSIDE,
        pattern=SquareWave(amplitude=0.24, surfaces="same"),
        poisson=-0.3,
        # the Poisson edge contact with the axial strain: an extended segment's edges drop by -nu T h / 2 = 1.8 mm
        contact="edges",
        dofs=("axial",),
        # 0.2 mm: the feet's own compliance must be small beside the 1.8 mm Poisson thickening, or every segment
        # keeps its share of the weight and the thickened region cannot take the load (3 mm, the slithering beam's,
        # moves against the wave at both signs of nu); 0.2 mm keeps the foot's natural period, 28 ms, 56 steps
        feet=EdgeFeet(foot_sink=2e-4),
        # N = 40, dt = 0.25 ms: the cheapest setting within 5 % of the finest (N = 80) on both nu = -0.3 and +0.3
        # (4.2 %; 0.5 ms: 6.0 %, results/speed_error_square/speed_error.md): slow (~0.5-1x real time), the feet
        timestep=0.00025,
        frame_skip=80,
        # rooted in its middle: the shorter chains make the step cheaper, and every check's quantity (here and in
        # SquirmCrevice) stays where the tail-rooted beam put it, within its seeds' spread (beamloco study
        # kinematic-root; ModeSpec.kinematic_root says why the root can matter)
        kinematic_root="middle",
        # rigid out of plane (no pitch joints): the paper's squirm is 1-D; a beam bending under its weight onto the
        # ground beside the thickened region hands the load back to the rest (beamloco study square-waves)
        checks=(
            Check("displacement", ">", 0.0, paper="nu = -0.3: moves in the direction of the travelling wave"),
            Check("efficiency", ">", 0.01,
                  paper="no figure in the paper; the quasi-static reference: references/square.py"),
        ),
        paper_result="nu = -0.3 squirms with the wave; nu > 0 against it",
        notes=_MATERIAL
        + " Edge contact with the axial strain (nu = -0.3: the extended region thickens by -nu T h = 3.6 mm, its "
        "bottom edges drop 1.8 mm, and it carries the beam), feet of 0.2 mm sink, no pitch joints (see envs/modes/sec324.py).",
    )
)

add(
    _square_beam(
        name="Creep",
        figure="Fig 9f-h",
        description="square-wave bump (top face: extension in the middle, contraction on both sides) creeping forward",
        shot=ALONGSIDE,
        # read from Fig 9f-g: on the top face +T over the region's middle half and -T over its two outer quarters,
        # the bottom face the opposite: a bump with zero net turning angle that runs along the beam like a ruck in
        # a rug (make_spec("Creep", surfaces="same") is the other reading, axial extension and contraction)
        pattern=SquareWave(amplitude=0.16, profile="extend-middle"),
        # N = 80, dt = 1 ms: the bump's outer quarters are L / 12 long and need segments of L / 80 (N = 40 creeps
        # 15 % slower, N = 20 45 %; 0.1 % from the finest at 0.25 ms: results/speed_error_square/speed_error.md)
        n_segments=80,
        timestep=0.001,
        frame_skip=20,
        checks=(
            Check("displacement", ">", 0.0, paper="worm-like creeping (forward)"),
        ),
        paper_result="creeps forward like some worms",
        notes=_MATERIAL
        + " The bump's excess length (arc minus chord) is carried along the beam each period, so the flat parts "
        "that stick on the ground step forward by it (references/square.py).",
    )
)

# --- benchmark choices (beamloco study speed-error / overhead) ------------------------------------------------------
add_bench(
    SquareTurnOver=BenchMode(
        metric="efficiency",
        cycles=3.0,
        formula="square:turnover_efficiency_for",
        formula_label="no formula in the paper; column: the quasi-static reference, an end-over-end flip about an "
        "end that never slides (references/square.py)",
        note="distance per cycle / L over cycles 1-3 (1 cycle discarded; the beam turns over once per cycle)",
    ),
    Squirm=BenchMode(
        metric="efficiency",
        cycles=3.0,
        note="distance per cycle / L over cycles 1-3 (1 cycle discarded); error = the larger of the errors at "
        "nu = -0.3 (the paper gait, with the wave) and at nu = +0.3 (against it)",
        probes=({}, {"poisson": 0.3}),
        formula="square:squirm_efficiency_for",
        formula_label="no formula in the paper; column: the quasi-static reference with the thickened region "
        "sticking, T (references/square.py)",
    ),
    Creep=BenchMode(
        metric="efficiency",
        cycles=3.0,
        formula="square:creep_efficiency_for",
        formula_label="no formula in the paper; column: the bump's excess length / L, rug-ruck kinematics "
        "(references/square.py)",
        note="distance per cycle / L over cycles 1-3 (1 cycle discarded)",
    ),
)
