"""Section 3.2.3 of the paper: helix rolling (Fig 8) -- the slithering wave on the lateral faces and the same wave on
the top / bottom faces a quarter period later bend the beam in both planes at once into a helix that rolls: on the
ground (HelixRoll), round a vertical pillar (PillarClimb) and inside a vertical pipe (PipeClimb).

All three are the Slither beam (L = 2 m, h = d = 0.05 m, rho = 1100 kg/m^3, E = 1e6 Pa, nu = -0.3, P = 4 s; see
:mod:`.sec2`; PillarClimb at E = 1e7 Pa, :data:`_CLIMB_YOUNG`) with pitch and yaw joints and body contact: the helix lifts the lateral edges off the ground, so the
Poisson edge model of in-plane slithering does not apply (the section's faces touch where the helix turns them
down).  The pattern is :class:`~beamloco.actuation.HelixWave`.  Choices where the paper gives none (pillar and pipe
radius, friction, start pose) and what they do: README and beamloco study helix-rolling (results/modes323_helix.md).
"""

from __future__ import annotations

import math

from beamloco.actuation import HelixWave
from beamloco.envs.modes.config import BenchMode, StructureConfig
from beamloco.envs.modes.spec import MODES, Check, add, add_bench, family

_SLITHER = MODES["Slither"]

_MATERIAL = (
    "Slither beam: L = 2 m, h = d = 0.05 m, E = 1e6 Pa, rho = 1100 kg/m^3, nu = -0.3, tau = 0.01 s, P = 4 s; pitch "
    "and yaw joints, body contact; N and dt by the speed-error ladder (README)."
)


_CLIMB_YOUNG = 1.0e7
"""E (Pa) of PillarClimb's beam: the Crawl beam's.  The climb hangs on the squeeze of the coil on the pillar, an
elastic force (proportional to E) against the weight: on the 1e6 Pa Slither beam, and at 3e6 Pa, the coil slides down
the pillar within the first cycles; at 3e7 Pa its lower end peels off as from a wider pillar
(beamloco study helix-rolling --part climb).  Inside a pipe the coil presses outward
on the wall and grips at 1e6 Pa: PipeClimb keeps the Slither beam."""


_helix_beam = family(
    "A section 3.2.3 mode: the Slither beam bending in both planes, body contact, the numerics below.",
    length=_SLITHER.length,
    height=_SLITHER.height,
    width=_SLITHER.width,
    young=_SLITHER.young,
    density=_SLITHER.density,
    poisson=_SLITHER.poisson,
    damping_time=_SLITHER.damping_time,
    friction=_SLITHER.friction,
    period=_SLITHER.period,
    dofs=("pitch", "yaw"),
    contact="body",
    # N = 40, dt = 1 ms: within 5 % of the finest (N = 80, dt = 0.25 ms) on each mode's key metric; at N = 20 the
    # pillar coil does not climb and the pipe's a quarter as fast, and HelixRoll's speed (1.7 % off at N = 20) is
    # kept at 40 for the helix's shape (results/speed_error_helix/speed_error.md)
    n_segments=40,
    timestep=0.001,
    frame_skip=20,
    # the stiffest contact 1 ms resolves (2 dt): at the default 5 ms, bang-bang random actions whip the head 44 mm
    # into the floor and 33 mm into the pipe's wall within 3 s, at 2 ms 13-15 mm (tests/test_stability.py)
    contact_timeconst=0.002,
    solver="Newton",
    ramp_cycles=0.5,
    episode_cycles=5.0,
    settle_cycles=1.0,
)


add(
    _helix_beam(
        name="HelixRoll",
        figure="Fig 8a-b",
        description="helix rolling: the slithering wave plus the same wave on top / bottom P/4 later; the helix rolls",
        pattern=HelixWave(amplitude=0.2, n_waves=2.0),
        metric_groups=("rotation", "sideways"),
        checks=(
            Check("axial_roll", "<", -math.pi, paper="rolls (about its long axis; direction not given, here the right "
                  "side over the left)"),
            Check("speed_heading", ">", 0.0, paper="moves forward (direction not given; here with the wave, toward "
                  "the head)"),
            Check("lateral_speed", ">", 0.0, paper="moves laterally (direction not given; here to its left)"),
            Check("lateral_to_forward", ">", 1.0, figure=True, paper="the lateral motion faster than the forward one",
                  reason="the no-slip rolling helix (numpy reference) moves sideways at k / kappa = pi n h / (T L) = "
                  "0.79 of its forward speed; MuJoCo's ratio scatters round it with N and the start, no trend "
                  "toward > 1 (0.63-1.01 over N = 20-80 and two seeds, mean 0.79)",
                  evidence="docs/modes/helix.md#helixroll; "
                  "beamloco study helix-rolling --part resolution"),
        ),
        paper_result="rolls, moving laterally and forward, the lateral motion faster",
        notes=_MATERIAL,
    )
)

add(
    _helix_beam(
        name="PillarClimb",
        figure="Fig 8c",
        description="climbing a vertical pillar: the beam coiled round it, the helical wave travelling down",
        young=_CLIMB_YOUNG,
        # 10 mm: the middle of the radii round which the climb is steady (9-11 mm: 0.095-0.100 m per cycle).  The
        # coil, closed by its actuators to the T = 0.12 helix (corners 7.6 mm from the axis), grips it by 2.4 mm; from
        # 12 mm on (up to 14 mm, the widest the coil can start round: opened to its widest helix, radius 1 / (2 k) =
        # 53 mm, its corners reach 17 mm from the axis) its lower end peels off and the beam falls within 3-4 cycles,
        # although the numpy squeeze budget (references/helix.py) grows with the radius
        # (beamloco study helix-rolling --part climb)
        # wall friction: the paper's one friction coefficient of section 3.2
        structure=StructureConfig(pillar_radius=0.010, wall_friction=_SLITHER.friction),
        ramp_cycles=0.0,
        # tail at the bottom, the wave running head -> tail, i.e. down: the paper's prescription for climbing up; the
        # larger head amplitude at the top (without it the coil slides off within two cycles, although the head's
        # wider helix does not touch the pillar: README Known gaps).  Head at the bottom with the wave tail -> head (also down) slides
        # off within two cycles: the T = 0.24 helix is the wider one (R = 53 against 43 mm) and does not grip
        pattern=HelixWave(amplitude=0.12, n_waves=3.0, head_amplitude=0.24, direction=-1),
        checks=(
            Check("rise", ">", 0.0, paper="climbs up round a vertical pillar (the wave travelling downward)"),
            Check("climb", ">", 0.0, paper="still climbing after the first cycle"),
        ),
        paper_result="climbs round a vertical pillar when the wave travels downward",
        notes=_MATERIAL.replace("E = 1e6 Pa", "E = 1e7 Pa (see _CLIMB_YOUNG)")
        + " Start: coiled round the pillar, axis on its axis, tail end on the floor, opened just enough to clear it "
        "(envs/helix.py coiled_start).  Pillar 10 mm in radius, friction 0.3.  The wave reversed (running up) slides "
        "down the pillar instead.",
    )
)

add(
    _helix_beam(
        name="PipeClimb",
        figure="Fig 8c",
        description="climbing inside a vertical pipe: the beam coiled in it, the helical wave travelling up",
        # 86.5 mm: 3 mm inside the free T = 0.24 helix's outer corners (89.7 mm from the axis at N = 40): squeezed
        # enough to carry the weight several times over (references/helix.py squeeze) and little enough to leave
        # the helix near its actuated shape; the climb against the radius: beamloco study helix-rolling --part climb
        structure=StructureConfig(pipe_radius=0.0865, wall_friction=_SLITHER.friction),
        ramp_cycles=0.0,
        pattern=HelixWave(amplitude=0.24, n_waves=3.0, direction=1),
        checks=(
            Check("rise", ">", 0.0, paper="climbs up inside a vertical pipe (the wave travelling the same way)"),
            Check("climb", ">", 0.0, paper="climbs steadily, cycle after cycle"),
        ),
        paper_result="climbs inside a vertical pipe, the wave travelling the way it climbs, faster than round a pillar",
        notes=_MATERIAL
        + " Start: coiled inside the pipe, axis on its axis, tail end on the floor, closed just enough to clear its "
        "wall (envs/helix.py coiled_start).  The pipe: 32 flat boxes round a circle of 86.5 mm (a pipe is concave, "
        "which MuJoCo's convex collision cannot take as one geom); friction 0.3.  The wave reversed slides down.",
    )
)

# --- benchmark choices (beamloco study speed-error / overhead) ------------------------------------------------------
def _climbing(note: str) -> BenchMode:
    return BenchMode(
        metric="climb",
        unit="m/cycle",
        cycles=3.0,
        formula="helix:climb_for",
        formula_label="no formula in the paper; column: the no-slip climb of the helix coaxial with the cylinder "
        "(references/helix.py)",
        note=note,
    )


add_bench(
    HelixRoll=BenchMode(
        metric="speed_heading",
        unit="m/s",
        cycles=3.0,
        formula="helix:helix_roll_speed_for",
        formula_label="no formula in the paper; column: the no-slip rolling helix's forward speed "
        "(references/helix.py)",
        note="steady speed along the mean heading over cycles 1-3 (ramp 0.5 cycle, 1 cycle discarded)",
        unconverged="its lateral rolling, and so the paper's lateral-to-forward figure, scatters with N and the start "
        "with no trend (the forward speed is converged): no N converges it, and the converged rung's value is one "
        "draw of that scatter",
        unconverged_evidence="docs/modes/helix.md#helixroll; beamloco study helix-rolling --part resolution",
    ),
    PillarClimb=_climbing("rise of the centre of mass per cycle over cycles 1-3 (1 cycle discarded; the episode)"),
    PipeClimb=_climbing("rise of the centre of mass per cycle over cycles 1-3 (1 cycle discarded)"),
)
