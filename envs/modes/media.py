"""Section 3.2.5 of the paper: the slithering beam swimming in water and in sand (Fig 10)."""

from __future__ import annotations

from beamloco.actuation import TravellingWave
from beamloco.envs.modes.config import BenchMode
from beamloco.envs.modes.spec import Check, ModeSpec, add, add_bench

# The Fig 2 / Fig 6b beam and wave (L = 2 m, h = d = 0.05 m, T_max = 0.2, two waves travelling tail -> head, cyan
# to orange in the paper's colouring), as Slither, with Slither's material (E = 1e6 Pa, tau = 0.01 s, P = 4 s).
_WAVE = TravellingWave(amplitude=0.2, n_waves=2.0, plane="yaw")
_BEAM = dict(length=2.0, height=0.05, width=0.05, young=1.0e6, poisson=-0.3, dofs=("yaw",), contact="body")

add(
    ModeSpec(
        name="Swim",
        figure="Fig 10a",
        description="swimming in water: the slithering wave, MuJoCo's ellipsoid fluid forces, no floor",
        **_BEAM,
        # N = 40, dt = 2 ms: the cheapest setting within 5 % of the finest (N = 80, dt = 0.5 ms) on the swimming
        # speed (2.1 %; N = 20 is 5.7 % slow), results/speed_error_media/speed_error.md
        n_segments=40,
        density=998.0,
        medium="water",
        pattern=_WAVE,
        period=4.0,
        ramp_cycles=0.5,
        # Euler: the same speed as discrete / implicitfast to 1-2 % at 8x (N = 20) to 27x (N = 40) less cost; the
        # implicit integrators differentiate the fluid forces of every slice (beamloco study swim-fluid, README)
        integrator="Euler",
        timestep=0.002,
        frame_skip=10,
        solver_iterations=20,
        episode_cycles=5.0,
        settle_cycles=1.0,
        # the paper gait swims toward the tail (-x): forward progress is rewarded along -x
        forward_reward_weight=-1.0,
        checks=(
            Check("displacement", "<", 0.0, paper="swims opposite to the wave (the wave runs cyan -> orange, tail -> "
                  "head): toward the tail, as undulatory swimmers do"),
            Check("efficiency", ">", 0.02, paper="swims (no figure given; eta reported beside references)"),
        ),
        paper_result="swims in water (half immersed; deeper gives similar results), slightly off its initial axis",
        notes="Water through MuJoCo's ellipsoid fluid model only: density 998 kg/m^3, viscosity 0.89e-3 Pa s (the"
        " engine's Stokes term takes a dynamic viscosity), MuJoCo's default coefficients, on one thin slice geom per"
        " segment (fluid_slice = 0.4: the per-segment boxes swim backwards or barely, and change sign with N;"
        " beamloco study swim-fluid).  The thrust is the Kutta lift term: without it the beam swims 7x slower.  Beam"
        " density = water's (neutrally buoyant, submerged; the paper's floating, half-immersed beam is"
        " immersion='surface', density=499, and swims at the same speed).  Material and period as Slither (E = 1e6"
        " Pa, P = 4 s: the speed in body lengths per cycle is the same at P = 2-8 s).  Measured: 0.22 body lengths"
        " per cycle toward the tail (V / c = 0.43), within 3 % of the independent resistive-force reference"
        " (references/swim.py) and 3x Lighthill's reactive thrust alone; below real anguilliform swimmers"
        " (0.26-0.5) with an eel-like tail amplitude (0.084 L); heading drift < 0.1 deg per cycle"
        " (results/swim_fluid.md).",
    )
)

add(
    ModeSpec(
        name="SandSwim",
        figure="Fig 10b",
        description="sand-swimming: the slithering wave buried at depth h in a bed of free spherical grains (DEM)",
        **{**_BEAM, "young": 1.0e7},
        # N = 40: within 1 % of N = 80 (N = 20 is 8 % slow), at the cost of N = 20: the grains dominate it
        # (results/sand_bed.md, ladder)
        n_segments=40,
        density=1100.0,
        friction=0.3,
        self_friction=0.3,
        medium="sand",
        pattern=_WAVE,
        period=4.0,
        ramp_cycles=0.5,
        # implicitfast: the rft medium's dampers (~1e4 N s/m on a 0.28 kg segment) need the direct implicit solve;
        # discrete's iterative effective-metric solve fails on them (mjWARN_INERTIA)
        integrator="implicitfast",
        timestep=0.004,
        frame_skip=5,
        contact_timeconst=0.01,
        solver_iterations=10,
        solver_tolerance=1e-6,
        episode_cycles=2.0,
        settle_cycles=1.0,
        forward_reward_weight=-1.0,
        checks=(
            Check("displacement", "<", 0.0, paper="swims in sand opposite to the wave (toward the tail)"),
            Check("efficiency", ">", 0.02, paper="swims (no figure given; eta reported beside references)"),
        ),
        paper_result="swims inside sand (buried at depth ~h; deeper gives similar results)",
        notes="DEM through MuJoCo contact (envs/media/sand.py): 8650 free spheres of radius 2 cm +- 10 % (the paper's ~2 cm),"
        " glass density 2500 kg/m^3 (the paper gives none), friction 0.3 and one 10 ms contact time constant for every"
        " pair (the paper's 'uniform normal parameters'), in a 3.1 m x 1.1 m box: its length covers the 2-cycle"
        " episode's sweep plus >= 0.15 m, its width is the widest affordable (0.7 / 0.9 / 1.1 m beds swim 0.275 /"
        " 0.266 / 0.252 body lengths per cycle: the walls); one grain layer (5 cm) under the beam, h = 5 cm of sand"
        " over it; settled once and shipped (assets/sandbed/).  E = 1e7 Pa, not Slither's 1e6: in sand the commanded"
        " wave forms to 19 / 80 / 98 % at 1e6 / 3e6 / 1e7 Pa (the softest E forming >= 90 %, section 3.1's rule).  CG"
        " at 10 iterations, dt = 4 ms, N = 40 (on a 0.7 m bed: N = 20 is 8 % slow, N = 80 within 1 %, 30 iterations"
        " 3.6 %, 2 ms 1.8 %; the grains set the cost, not N).  Measured: 0.25 body lengths per cycle toward the tail,"
        " wave efficiency eta_w = V / c = 0.50, beside the RFT reference's 0.44, the sandfish's ~0.5 and the"
        " sand-swimming robot's 0.34.  ~0.03x real time on one core (the 0.5x goal is not met: 13-16 us per grain per"
        " step, three quarters in the constraint solver).  medium='rft' is the same mode with granular RFT forces"
        " instead of grains at ~25x, 15 % slower than this bed (results/sand_bed.md).",
    )
)

# --- benchmark choices (beamloco study speed-error / overhead) ------------------------------------------------------
# SandSwim has its own study (beamloco study sand-bed): its DEM bed runs at a few hundredths of real time, and its
# cost is the grains', not N's.
add_bench(
    Swim=BenchMode(
        metric="speed",
        unit="m/s",
        cycles=3.0,
        formula="swim:swim_speed_for",
        formula_label="no formula in the paper; column: the numpy resistive-force reference (references/swim.py)",
        note="steady speed along +x over cycles 1-3 (ramp 0.5 cycle, 1 cycle discarded; negative: toward the tail)",
    ),
)
