"""Section 3.2.2 of the paper: wheeling -- the slithering wave turned out of plane (Fig 7): on the ground (Wheel), round
a closed ring (RingWheel) and between two walls (WallClimb).

All three are the Crawl beam (L = 1 m, h = d = 0.05 m, rho = 1100 kg/m^3, E = 1e7 Pa, tau = 0.01 s) with uniform
friction 0.4 (no low-friction end: the wave needs none) and body contact: the beam touches the ground with the
bottom face at the troughs of its wave, where the section has turned, and every point of that face can touch, so the
Poisson edge model of the in-plane modes is not needed.  Its Poisson thickening enters here only as a change of the
contact's distance below the centre line, of order nu kappa h^2 / 8 (0.8 mm on h / 2 = 25 mm at T_max = 0.2): the
numpy reference puts the speed's spread over nu = -0.3 .. 0.3 at a few per cent (references/wheel.py), below
the issue's 10 %, and MuJoCo's body contact has none.  The wave is the paper's slithering field
``T_max sin 2 pi (t_bar - 2 s_bar)`` on the top and bottom faces (two waves along the beam, Sec 3.2.2).
Choices where the paper gives none (period, wall gap and friction, start pose) and what they do: README and
beamloco study wheeling (results/modes32_wheel.md).
"""

from __future__ import annotations

import math

from beamloco.actuation import TravellingWave
from beamloco.envs.modes.sec2 import CRAWL_BEAM
from beamloco.envs.modes.config import ALONGSIDE, BenchMode, StructureConfig
from beamloco.envs.modes.spec import Check, add, add_bench, family

_MATERIAL = (
    "Crawl beam: L = 1 m, h = d = 0.05 m, E = 1e7 Pa, rho = 1100 kg/m^3, tau = 0.01 s, mu = 0.4 everywhere; body "
    "contact; N and dt by the speed-error ladder (README)."
)


_wheel_beam = family(
    "A section 3.2.2 mode: the Crawl beam with uniform friction, body contact and the numerics above.",
    **CRAWL_BEAM,
    n_segments=40,
    contact="body",
    dofs=("pitch",),
    # N = 40, dt = 2 ms: within 2.2 % of the finest (N = 80, dt = 0.25 ms) on each mode's key metric
    # (results/speed_error_wheel/speed_error.md); Wheel converges at N = 20 (overridden there)
    timestep=0.002,
    frame_skip=10,
    solver="Newton",
    # P = 2 s, Crawl's: the wheel is quasi-static from P = 2 s on (distance per cycle within 2 % of P = 4 s;
    # P = 1 s loses 8 % to inertia), so the period sets the speed in m/s (beamloco study wheeling --part wheel)
    period=2.0,
    ramp_cycles=0.5,
    episode_cycles=6.0,
    settle_cycles=1.0,
)


add(
    _wheel_beam(
        name="Wheel",
        figure="Fig 7a-b",
        description="wheeling: the slithering wave on the top/bottom faces, the troughs roll the beam along",
        shot=ALONGSIDE,
        # N = 20 (0.2 % from the finest at 1 ms); 2 ms (0.3 %, ~35x) outruns even 2 ms / 16 within 5-17 s of bang-bang
        # random actions (|qvel| 206-241 rad/s, tests/test_stability.py --long), 1 ms runs them clean
        n_segments=20,
        timestep=0.001,
        frame_skip=20,
        # the stiffest contact 1 ms resolves (2 dt): 30 s of bang-bang sank 31 mm into the floor at 5 ms
        contact_timeconst=0.002,
        pattern=TravellingWave(amplitude=0.2, n_waves=2.0, plane="pitch"),
        checks=(
            Check("displacement", ">", 0.0, paper="pushed along like wheels (the paper states no direction)"),
            Check("efficiency", ">", 0.02,
                  paper="no figure in the paper; the no-slip reference: references/wheel.py"),
        ),
        paper_result="moves like wheels; the Poisson ratio no longer affects speed or direction",
        notes=_MATERIAL
        + " It moves with the wave (toward the head): no slip of the bottom face at the troughs, which lies h/2 below "
        "the centre line on a turning section, carries the wave's frame forward (references/wheel.py).",
    )
)

add(
    _wheel_beam(
        name="RingWheel",
        figure="Fig 7c",
        description="a closed ring standing up, an out-of-plane wave travelling round it: it rolls",
        ring=True,
        dofs=("pitch", "axial"),
        # outer (top) face 0.2, inner (bottom) face 0.1: alpha = 1/2; two waves round the ring (the paper's field)
        pattern=TravellingWave(amplitude=0.2, alpha=0.5, n_waves=2.0, plane="pitch"),
        checks=(
            Check("displacement", "<", 0.0, paper="self-actuated wheeling (the paper states no direction)"),
            Check("flip", "<", -math.pi, paper="the ring turns about its axis as it rolls"),
        ),
        paper_result="the ring rolls (self-actuated wheeling)",
        notes=_MATERIAL
        + " The ring starts with segment 0 on top heading +x; the wave runs clockwise (seen from +y), i.e. toward "
        "-x along the bottom, and the ring rolls that way, like a tank track: in the frame where its shape is steady "
        "the material circulates and does not slip where it touches (references/wheel.py).",
    )
)

add(
    _wheel_beam(
        name="WallClimb",
        figure="Fig 7d",
        description="the wheeling wave on a beam standing between two walls: its crests press on them and it climbs",
        init_tilt=math.pi / 2,
        # 0.13 m between the walls: the straight beam (0.05 m) stands free and the formed wave (free outer extent
        # 0.147 m) is squeezed by 17 mm, enough for the crests' friction to carry its weight; the climb stops where
        # the squeeze fades (none at 0.145 m) and slows as the walls flatten the wave (the no-slip reference), so
        # the default sits between, where MuJoCo climbs at the no-slip rate.  Friction 0.8 (rubber on a rough wall).
        # The climb against both: beamloco study wheeling --part walls (results/modes32_wheel.md)
        structure=StructureConfig(walls_gap=0.13, wall_friction=0.8),
        # the stiffest contact a 2 ms step resolves (2 dt): a steel-stiff beam (1e10 Pa) squeezed into the gap sank
        # 10.4 mm into the walls at 5 ms (tests/test_stability.py); the climb moves by < 1 % (results/speed_error_wheel)
        contact_timeconst=0.004,
        # the wave forms at once (no ramp): an upright beam tips sideways within a few seconds unless its crests hold it
        ramp_cycles=0.0,
        pattern=TravellingWave(amplitude=0.2, n_waves=2.0, plane="pitch"),
        checks=(
            Check("climb", ">", 0.0, paper="crawls up through two close parallel vertical walls"),
        ),
        paper_result="crawls up between two parallel vertical walls",
        notes=_MATERIAL
        + " Start: standing on its tail end between the walls, the wave formed within the first activation time.",
    )
)

# --- benchmark choices (beamloco study speed-error / overhead) ------------------------------------------------------
add_bench(
    Wheel=BenchMode(
        metric="efficiency",
        cycles=3.0,
        formula="wheel:wheel_efficiency_for",
        formula_label="no formula in the paper; column: the no-slip reference (references/wheel.py)",
        note="distance per cycle / L over cycles 1-3 (ramp 0.5 cycle, 1 cycle discarded)",
    ),
    RingWheel=BenchMode(
        metric="efficiency",
        cycles=3.0,
        formula="wheel:ring_efficiency_for",
        formula_label="no formula in the paper; column: the no-slip (tank-track) reference (references/wheel.py)",
        note="distance rolled per cycle / L over cycles 1-3 (ramp 0.5 cycle, 1 cycle discarded)",
    ),
    WallClimb=BenchMode(
        metric="climb",
        unit="m/cycle",
        cycles=3.0,
        formula="wheel:wall_climb_for",
        formula_label="no formula in the paper; column: the no-slip climb of the squeezed wave (references/wheel.py)",
        note="rise of the centre of mass per cycle over cycles 1-3 (1 cycle discarded)",
    ),
)
