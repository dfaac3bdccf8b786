"""Section 3.1 of the paper: modes built on the crawling beam -- rising, jumping, hopping, turning over, turning
(Figs 3-5)."""

from __future__ import annotations

import dataclasses
import math

from beamloco.actuation import BendPattern, crawl_bend
from beamloco.envs.modes.config import FROM_ABOVE, SledConfig, from_rest
from beamloco.envs.modes.spec import Check, add, add_bench, family

# ------------------------------------------------------------------------------------------------------------------
# Section 3.1: modes built on the crawling beam (Figs 3-5).  Every one is the Crawl beam of the paper's Sec 3.1
# (L = 1 m, h = d = 0.05 m, mu_1 = 0.05 on the tail end, mu_2 = 0.4, self-contact 0.4: touching boxes use the larger
# of their coefficients, 0.4), rho = 1100 kg/m^3 and damping time 0.01 s as Crawl, and
# * E = 5e7 Pa, not Crawl's 1e7.  The paper gives no material and calls its value "not essential" here; its
#   kinematics take every bend as the commanded circular arc.  That holds only while the beam's weight does not sag
#   the arc: the elastogravity number rho g A L^3 / (E I) is 5.2 at 1e7 Pa and 1.04 at 5e7 Pa.  Rule: the softest
#   E on the ladder 1e7 / 2e7 / 5e7 Pa at which every commanded arc of the section, bent quasi-statically, rises to
#   >= 90 % of its weightless (1e9 Pa) rise (beamloco study arch-fidelity): Hop's shallow pi/6 arch forms to 54 / 79 /
#   92 %, the pi/3 bends to 85 / 93 / 98 %, the deep bends >= 95 % from 1e7 (the turn-over curl, 88-91 %, is held
#   back by self-contact, not weight, and is left out).  The rule came after seeing Hop fail at 1e7 Pa, so the
#   outcome at every E on the ladder is published with it (results/modes31_sensitivity.md): at 1e7 Pa Hop does not
#   leave the ground and SledRollOver does not roll.  Crawl keeps 1e7 Pa: its arcs form to 97 % there, and its
#   dynamic P = 2 s gait crawls less on a stiffer beam (docs: crawling, the section 3.1 material).
# * N and dt: the cheapest setting within 5 % of the finest (N = 80, dt = 0.25 ms) on each mode's key metric
#   (results/speed_error_sec31/speed_error.md); the impulsive modes are measured on their defining event from rest
#   (a jump's apex, a quick bend's rise speed, the sled's roll), since their multi-cycle landings do not converge.
# * contact time constant 2 ms (as Crawl's): the jumps' landings (1.1 m high backward, 0.44 m forward) sank 16 /
#   11 mm into the floor at 5 ms, 6 / 1 mm at 2 ms, 4 / 1 mm at 1 ms (measured at E = 1e7 Pa, N = 40, dt = 0.5 ms;
#   at the defaults the landings sink <= 4 mm); a timestep of at most 1 ms resolves 2 ms (the spec refuses
#   timestep > contact_timeconst / 2).
# Half angles theta_tail / theta_head are the paper's theta_L-max / theta_R-max (tail = left end, head = right end).

_SEC31_MATERIAL = (
    "Material: E = 5e7 Pa (arcs form under their own weight, see envs/modes/sec31.py), rho = 1100 kg/m^3, tau = 0.01 s"
    " (the paper gives none); contact time constant 2 ms (landing penetration); N and dt by convergence."
)


_sec31 = family(
    "A section 3.1 mode: the common beam, material, friction and numerics above, plus ``fields``.",
    length=1.0,
    height=0.05,
    width=0.05,
    n_segments=40,
    young=5.0e7,
    density=1100.0,
    poisson=0.3,
    damping_time=0.01,
    friction=0.4,
    tail_friction=0.05,
    self_friction=0.4,
    dofs=("pitch",),
    contact="body",
    timestep=0.0005,
    frame_skip=20,
    contact_timeconst=0.002,
)


_PI = math.pi
_H = 0.05  # section height of the Sec 3.1 beams (m)
_RELEASE = 0.025
"""Default quick release of Figs 3d-g: over 0.025 P = 0.1 s at P = 4 s (release rate lambda = 10 full curvatures per
second).  Chosen at E = 1e7 Pa as half the beam's first free-free bending period (2 pi / (22.4 sqrt(E I / (rho A
L^4))) = 0.20 s there), kept at the section's 5e7 Pa, where it is about one period (0.09 s): quick against the
gait period, no quicker than the beam unbends.  Quicker releases throw higher but turn the forward jump over in the
air (lambda >= 20 / s: half a somersault, landing upside down, 1.1-1.6 L forward), which the paper's theta_R = pi / 2
is chosen to avoid ("to lower the mass center and avoid flipping", Sec 3.1.1); results/release_sweep.md has both
jumps against lambda, the tail length and E."""

add(
    _sec31(
        name="Rise",
        # Newton: 1.12x faster than CG at 50 iterations, same key metric to 3 digits (it converges in a few iterations)
        solver="Newton",
        # the cheapest setting within 5 % of the finest (N = 80, dt = 0.25 ms) on the key metric
        # (results/speed_error_sec31/speed_error.md)
        n_segments=40,
        timestep=0.001,
        frame_skip=10,
        figure="Fig 3a-c",
        description="rising: left half bent to 7pi/6, right half to 5pi/6; the head rises off the ground on unbending",
        pattern=BendPattern(theta_tail=7 * _PI / 6, theta_head=5 * _PI / 6, height=_H, length=1.0),
        period=4.0,
        episode_cycles=3.0,
        settle_cycles=1.0,
        checks=(
            Check("displacement", ">", 0.0, paper="moves toward the head (right)"),
            Check("max_head_height", ">", 1.5 * _H, paper="the head (right end) rises off the ground on unbending"),
            Check("efficiency", ">", 0.5, figure=True, paper="eta > 0.5: over half a body length per cycle (Sec 3.1.1)",
                  reason="eta depends on the material and the tail end the paper does not give",
                  evidence="docs/modes/crawling.md#known-gaps; beamloco study modes31-sensitivity"),
        ),
        paper_result="head rises on unbending; eta > 0.5",
        notes=_SEC31_MATERIAL
        + " Triangle bend/unbend over P = 4 s (paper).  Measured: eta = 0.52 per cycle (N = 20 / 80: 0.31 / 0.52),"
        " the head's centre line 0.31 m up.  eta depends on the material: 0.59 / 0.53 / 0.45 / 0.44 / 0.52 at E ="
        " 3e6 / 1e7 / 2e7 / 3e7 / 5e7 Pa (so the paper's eta > 0.5 is not robust), 0.54 / 0.37 at tau = 0.003 /"
        " 0.03 s, and on the period: 0.77 / 0.16 at P = 2 / 8 s.  With a shorter mu_1 end (end_fraction 0.05"
        " instead of 0.1) the same loading turns the beam over instead (flip -1.1 pi): the rise / turn-over boundary"
        " of Sec 3.1.2 (`beamloco run Rise --cycles 2 --set KEY=VALUE`; E: results/modes31_sensitivity.md).",
    )
)


def _jump_pattern(theta_tail: float, theta_head: float) -> BendPattern:
    """Figs 3d-g: bend over half the period, release at once (``hold = 0``) over ``_RELEASE``, then lie flat."""
    return BendPattern(
        theta_tail=theta_tail, theta_head=theta_head, height=_H, length=1.0, rise=0.5, hold=0.0, fall=_RELEASE
    )


add(
    _sec31(
        name="JumpForward",
        # the cheapest setting within 5 % of the finest (N = 80, dt = 0.25 ms) on the first jump's apex
        # (results/speed_error_sec31/speed_error.md: N = 40 is 9.6 % low at 5e7 Pa); CG at 10 iterations gave the
        # same apex as 50 to 0.05 % (measured at 1e7 Pa, N = 40)
        n_segments=80,
        solver_iterations=10,
        timestep=0.001,
        frame_skip=10,
        figure="Fig 3d-e",
        description="jumping forward: bend to 7pi/6 (left) and pi/2 (right), then release the curvature quickly",
        pattern=_jump_pattern(7 * _PI / 6, _PI / 2),
        period=4.0,
        episode_cycles=3.0,
        settle_cycles=1.0,
        metric_groups=("leap",),
        checks=(
            Check("airborne_time", ">", 0.0, paper="leaves the ground"),
            Check("displacement", ">", 0.0, paper="lands forward"),
            Check("efficiency", "~", 2.0, tol=0.5, figure=True, paper="eta ~ 2 (Fig 3e)",
                  reason="the curled half pushes off on the low-friction (mu_1) tail end, so the ground force is "
                  "nearly vertical (its takeoff_vx / takeoff_vz); Fig 3c puts mu_2 there",
                  evidence="docs/modes/crawling.md#known-gaps; beamloco study jump-release"),
        ),
        paper_result="jumps off the ground and lands forward, eta ~ 2; may rebound",
        notes=_SEC31_MATERIAL
        + " Release rate (paper: 'quickly'): lambda = 10 / s (release over 0.1 s, see _RELEASE).  Measured: airborne"
        " 0.63 s per jump, 0.53 m clear of the ground, lands forward with eta = 0.35, NOT the paper's ~2: the curled"
        " left half pushes off on the mu_1 = 0.05 end, so the ground force is almost vertical (take-off vx, vz ="
        " 0.39, 2.81 m/s); the paper's force diagram (Fig 3c) has mu_2 at that contact.  The first jump from rest"
        " covers 0.15-1.58 L over lambda = 1.25-100 / s, E = 3e6-5e7 Pa and a mu_1 end of 0.025-0.1 L; above 1 L"
        " only where it flips over (lambda >= 20 / s) or pushes off on mu_2 (an end of 0.025-0.05 L, which turns Rise"
        " over instead of rising); a 2 m flight needs vz >= 5 m/s even with the full mu_2 = 0.4 friction cone"
        " (results/release_sweep.md).",
    )
)

add(
    _sec31(
        name="JumpBackward",
        # the cheapest setting within 5 % of the finest (N = 80, dt = 0.25 ms) on the first jump's apex
        # (results/speed_error_sec31/speed_error.md: N = 20 / 40 are 34 / 11 % high at 5e7 Pa)
        n_segments=80,
        timestep=0.001,
        frame_skip=10,
        figure="Fig 3f-g",
        description="jumping backward: the mirror of JumpForward (pi/2 left, 7pi/6 right), friction unchanged",
        pattern=_jump_pattern(_PI / 2, 7 * _PI / 6),
        period=4.0,
        episode_cycles=1.0,
        settle_cycles=0.0,
        metric_groups=("leap",),
        checks=(
            Check("airborne_time", ">", 0.0, paper="leaves the ground"),
            Check("displacement", "<", 0.0, paper="lands backward despite the friction asymmetry"),
        ),
        paper_result="jumps off the ground and lands backward despite mu_1 < mu_2",
        notes=_SEC31_MATERIAL
        + " Release as JumpForward (lambda = 10 / s).  Measured: the first jump, from rest, takes off at vx, vz ="
        " -2.18, 4.43 m/s (the curled right half pushes off on the mu_2 = 0.4 head), flies 0.87 m clear of the"
        " ground, turns half a somersault (pi) and lands 1.47 m back (eta 1.47), upside down.  The cycles after it"
        " curl the upside-down beam, which creeps on backward (0.13 L per cycle), so one cycle per episode, as the"
        " turn-overs.  It takes off backward at every lambda that leaves the ground (2.5-100 / s of"
        " 1.25-100 / s tried) and somersaults once per jump for lambda >= 20 / s (results/release_sweep.md); at"
        " E = 3e6 Pa it does not jump back.",
    )
)

_HOP_RISE = 0.025
"""Fig 3h's quick bend from flat: over 0.025 P = 0.05 s at P = 2 s (the beam needs ~0.25 s to follow it)."""

add(
    _sec31(
        name="Hop",
        # Newton: 1.18x faster than CG at 50 iterations, same key metric to 3 digits (it converges in a few iterations)
        solver="Newton",
        # the cheapest setting within 5 % of the finest (N = 80, dt = 0.25 ms) on the quick bend's peak rise speed
        # (results/speed_error_sec31/speed_error.md)
        n_segments=20,
        timestep=0.001,
        frame_skip=10,
        figure="Fig 3h-i",
        description="hopping: quick bend from flat to pi/6 + pi/6 with a high-friction (mu_2 = 1) 'claw'",
        pattern=BendPattern(theta_tail=_PI / 6, theta_head=_PI / 6, height=_H, length=1.0, rise=_HOP_RISE, fall=0.5),
        friction=1.0,
        period=2.0,
        episode_cycles=4.0,
        settle_cycles=1.0,
        metric_groups=("leap",),
        checks=(
            Check("takeoff_vx", ">", 0.0, paper="forward speed before leaving the ground"),
            Check("takeoff_vz", ">", 0.0, paper="upward speed before leaving the ground"),
            Check("airborne_time", ">", 0.0, paper="jumps off the ground"),
            Check("displacement", ">", 0.0, paper="jumps forward"),
        ),
        paper_result="forward and upward speed from the quick bend, then leaves the ground (forward jump)",
        notes=_SEC31_MATERIAL
        + " mu_2 = 1.0 is the paper's mu_2 (all but the mu_1 = 0.05 tail end; the bent arch touches only at its ends,"
        " so it is the right end's 'claw').  Quick bend over 0.05 s (_HOP_RISE), hold, slow unbending over P / 2."
        "  Measured: takes off at vx, vz = 0.53, 1.19 m/s, 76 mm clear of the ground and 0.25 s in the air per hop,"
        " 0.14 m forward per cycle.  The energy budget bounds it: the quick bend stores U = E I kappa0^2 L / 2 ="
        " 14.3 J and lifting the arch's centre of mass 85 mm costs 2.29 J, leaving 12.0 J before any damping (test:"
        " test_hop_quick_bend_gives_forward_and_upward_speed).  This is the mode that sets the section's material:"
        " at Crawl's E = 1e7 Pa the arch, held quasi-statically, forms only to 54 % of its weightless rise (92 % at"
        " 5e7; results/arch_fidelity.md), the surplus is 0.57 J (21 mm of flight) and the beam does NOT leave the"
        " ground (the centre of mass gets 0.47 m/s upward, 0.15 m/s forward); it hops from E ~ 2e7 Pa: 21 / 48 /"
        " 76 mm clear at 2e7 / 3e7 / 5e7 Pa (results/modes31_sensitivity.md).",
    )
)

add(
    _sec31(
        name="TurnOverLeft",
        # the cheapest setting within 5 % of the finest (N = 80, dt = 0.25 ms) on the key metric
        # (results/speed_error_sec31/speed_error.md)
        n_segments=20,
        timestep=0.001,
        frame_skip=10,
        figure="Fig 4a-c",
        description="turning over to the left: left half bent to 7pi/6, right half to pi",
        pattern=BendPattern(theta_tail=7 * _PI / 6, theta_head=_PI, height=_H, length=1.0),
        period=4.0,
        episode_cycles=1.0,
        settle_cycles=0.0,
        metric_groups=("rotation",),
        checks=(Check("flip", "~", -_PI, tol=0.5, paper="turns over to the left (orientation changes by pi)"),),
        paper_result="turns over to the left",
        notes=_SEC31_MATERIAL
        + " Triangle bend/unbend over P = 4 s (paper).  Measured: turns over once toward the tail (flip -0.97 pi at"
        " N = 20, -0.98 pi at 80; E = 1e7-5e7 Pa alike) and lies upside down, head now pointing back; the centre of"
        " mass ends 0.06 m back.  At E = 3e6 Pa it does not turn over.  One cycle per episode: the upside-down beam"
        " then curls the other way.",
    )
)

add(
    _sec31(
        name="TurnOverRight",
        # the cheapest setting within 5 % of the finest (N = 80, dt = 0.25 ms) on the key metric
        # (results/speed_error_sec31/speed_error.md)
        n_segments=20,
        timestep=0.001,
        frame_skip=10,
        figure="Fig 4d-e",
        description="turning over to the right: left half bent to pi, right half to 7pi/6",
        pattern=BendPattern(theta_tail=_PI, theta_head=7 * _PI / 6, height=_H, length=1.0),
        period=4.0,
        episode_cycles=1.0,
        settle_cycles=0.0,
        metric_groups=("rotation",),
        checks=(Check("flip", "~", _PI, tol=0.5, paper="turns over to the right (orientation changes by pi)"),),
        paper_result="turns over to the right",
        notes=_SEC31_MATERIAL
        + " Triangle bend/unbend over P = 4 s (paper).  Measured: turns over once toward the head (flip +0.94 pi, at"
        " every N and E tried, 3e6-5e7 Pa), landing 1.11 m forward.  One cycle per episode, as TurnOverLeft.",
    )
)

add(
    _sec31(
        name="CurvedTurn",
        # the cheapest setting within 5 % of the finest (N = 80, dt = 0.25 ms) on the key metric
        # (results/speed_error_sec31/speed_error.md: dt = 1 ms is 12 % slow at 5e7 Pa); it diverged under bang-bang
        # random actions before the step refinement (ModeSpec.max_step_rotation), and passes the stability suite
        n_segments=20,
        timestep=0.0005,
        frame_skip=20,
        figure="Fig 5a-b",
        description="turning of a beam with in-plane (horizontal) initial curvature under out-of-plane bending",
        shot=FROM_ABOVE,
        rest_curvature_yaw=1.0,
        pattern=crawl_bend(2 * _PI / 3, height=_H, length=1.0),
        period=2.0,
        episode_cycles=20.0,
        settle_cycles=1.0,
        metric_groups=("plane", "turn"),
        checks=(
            Check("heading_change", "<", 0.0, paper="turns along a curved path (direction not given; here: clockwise, "
                  "toward the convex side of the counter-clockwise arc)"),
            # "dozens of cycles" for 90 deg read as more than one dozen and fewer than a hundred: a band of rates
            Check(
                "turn_rate",
                "~",
                -math.radians(0.5 * (90.0 / 12.0 + 90.0 / 100.0)),
                tol=math.radians(0.5 * (90.0 / 12.0 - 90.0 / 100.0)),
                paper="90 deg takes dozens of cycles (here: 12 to 100 cycles, 0.9-7.5 deg per cycle)",
                figure=True,
                reason="the rate depends on the pre-curvature and bend angle, which the paper does not give",
                evidence="docs/modes/crawling.md#known-gaps; beamloco study modes31-sensitivity",
            ),
        ),
        paper_result="turns along a curved path; 90 deg takes dozens of cycles and large space",
        notes=_SEC31_MATERIAL
        + " Pre-curvature (paper: none given): rest_curvature_yaw = 1 /m, an arc of 1 rad (57 deg), clearly curved;"
        " theta_max = 2 pi / 3 is the whole beam's angle (pi / 3 per half), P = 2 s.  Measured: turns clockwise,"
        " toward the convex side, 4.7 deg per cycle (90 deg in 19 cycles, 95 deg in the 20-cycle episode), turning"
        " radius 0.51 m, tilting up to 59 deg; N = 20 / 40 / 80: 4.74 / 4.64 / 4.66 deg per cycle at dt = 0.5 ms"
        " (joint axes at the segments' mid orientation, see envs/beam.py).  It depends strongly on the curvature:"
        " below ~0.27 /m the arch stands and turns < 0.3 deg per cycle the other way; above it the arch, its middle"
        " outside the line between its end contacts, tips 22-80 deg onto its side while bending and turns 13.4 /"
        " 5.6 / 4.7 / 3.3 / 2.1 deg per cycle at 0.3 / 0.5 / 1 / 2 / 3 /m (results/modes31_sensitivity.md).",
    )
)

# The sled (Figs 5c-h): two parallel beams, beam 1 = the paper's "upper" beam (+y), beam 2 = "lower" (-y), joined by
# one rigid cross-link between their middles (hinge about the lateral axis only, see SledConfig.link_station).
_SLED_LINK = dict(beam2_spacing=0.3, link_station=0.5)
_SLED_NOTES = (
    _SEC31_MATERIAL
    + " Sled (paper: 'two connected parallel beams'): beam 1 = upper (+y), beam 2 = lower, 0.3 m apart, joined by one"
    " rigid cross-link between their middles, free only to pitch about the common lateral axis (beam 2's tree hangs"
    " from beam 1's middle segment: exact, no constraint to tune).  One link, since two would fight whenever the"
    " beams bend to different chords; at the middles, since of the three stations tried only there all three sled"
    " behaviours appear (at the tails or the heads the sled does not roll over, and the long/short sled turns 3.9 /"
    " 4.2 deg per cycle instead of 9.4).  The middle link holds both middles at one height, so arches of different"
    " height tilt the sled; of the spacings tried (0.15, 0.2, 0.3, 0.5 m) 0.3 m is the widest at which the roll-over"
    " occurs, and at 0.15-0.2 m the differently loaded sled hardly turns (+0.6 / -1.9 deg per cycle)"
    " (results/modes31_sensitivity.md).  Beam 2's actuators follow beam 1's command at the same s/L, scaled to"
    " beam2_load times its central angles."
)

add(
    _sec31(
        name="SledTurnLength",
        # Newton: 1.2x faster than CG at 50 iterations, same key metric to 3 digits (it converges in a few iterations)
        solver="Newton",
        # the cheapest setting within 5 % of the finest (N = 80, dt = 0.25 ms) on the key metric
        # (results/speed_error_sec31/speed_error.md)
        n_segments=20,
        timestep=0.001,
        frame_skip=10,
        figure="Fig 5c-d",
        description="sled of a long (1 m) and a short (0.5 m) parallel beam, both bent to theta = pi: turns",
        shot=FROM_ABOVE,
        pattern=crawl_bend(_PI, height=_H, length=1.0),
        sled=SledConfig(beam2_length=0.5, beam2_load=1.0, **_SLED_LINK),
        period=2.0,
        episode_cycles=10.0,
        settle_cycles=1.0,
        metric_groups=("plane", "turn"),
        checks=(
            Check("heading_change", "<", 0.0, paper="turns (toward the short, slower beam)"),
            Check("turn_rate", "<", -math.radians(90.0 / 24.0), figure=True, paper="turns faster than the curved "
                  "beam, which needs dozens of cycles for 90 deg: here read as under two dozen",
                  reason="the rate depends on the beams' length or load difference, which the paper does not give",
                  evidence="docs/modes/crawling.md#known-gaps; beamloco study modes31-sensitivity"),
        ),
        paper_result="turns, faster in time and space than the in-plane curved beam",
        notes=_SLED_NOTES
        + "  Short beam 0.5 m (paper: none given), both at theta = pi (so the short beam has twice the curvature)."
        "  Measured: turns clockwise toward the short beam, 9.4 deg per cycle (90 deg in 10 cycles; CurvedTurn: 4.7)"
        " on a 0.41 m radius (CurvedTurn: 0.51 m), tilting up to 28 deg; 9.8 / 6.0 deg per cycle with a 0.3 /"
        " 0.75 m short beam (below 0.3 m its mu_1 end would hold no segment at N = 20).",
    )
)

add(
    _sec31(
        name="SledTurnLoad",
        # Newton: 1.2x faster than CG at 50 iterations, same key metric to 3 digits (it converges in a few iterations)
        solver="Newton",
        # the cheapest setting within 5 % of the finest (N = 80, dt = 0.25 ms) on the key metric
        # (results/speed_error_sec31/speed_error.md): the turn rate converges slowly in dt (N = 20: -0.096 / -0.107 /
        # -0.111 / -0.112 rad per cycle at dt = 1 / 0.5 / 0.25 / 0.125 ms; N = 80 at 0.125 ms: -0.116)
        n_segments=20,
        timestep=0.00025,
        frame_skip=40,
        figure="Fig 5e-f",
        description="sled of two equal beams bent to theta_Upper = pi and theta_Lower = 2pi/3: turns",
        shot=FROM_ABOVE,
        pattern=crawl_bend(_PI, height=_H, length=1.0),
        sled=SledConfig(beam2_length=1.0, beam2_load=2.0 / 3.0, **_SLED_LINK),
        period=2.0,
        episode_cycles=15.0,
        settle_cycles=1.0,
        metric_groups=("plane", "turn"),
        checks=(
            Check("heading_change", "<", 0.0, paper="turns (toward the less loaded, slower lower beam)"),
            Check("turn_rate", "<", -math.radians(90.0 / 24.0), figure=True, paper="turns faster than the curved "
                  "beam, which needs dozens of cycles for 90 deg: here read as under two dozen",
                  reason="the rate depends on the beams' length or load difference, which the paper does not give",
                  evidence="docs/modes/crawling.md#known-gaps; beamloco study modes31-sensitivity"),
        ),
        paper_result="turns, faster in time and space than the in-plane curved beam",
        notes=_SLED_NOTES
        + "  Measured: turns clockwise toward the less loaded beam, 6.2 deg per cycle (90 deg in 15 cycles; CurvedTurn:"
        " 4.7) -- faster in time, but on a 0.65 m radius, wider than CurvedTurn's 0.51 m (the paper says tighter);"
        " tilts up to 14 deg.  Equal loading (beam2_load = 1) goes straight.",
    )
)

add(
    _sec31(
        name="SledRollOver",
        # the cheapest setting within 5 % of the finest (N = 80, dt = 0.25 ms) on the largest roll of the quick loading
        # (results/speed_error_sec31/speed_error.md)
        n_segments=20,
        timestep=0.001,
        frame_skip=10,
        figure="Fig 5g-h",
        description="sled of two equal beams, the upper one bent quickly to 2pi/3, the lower one not: rolls over",
        pattern=BendPattern(theta_tail=_PI / 3, theta_head=_PI / 3, height=_H, length=1.0, rise=_HOP_RISE, fall=0.5),
        sled=SledConfig(beam2_length=1.0, beam2_load=0.0, **_SLED_LINK),
        period=2.0,
        episode_cycles=1.0,
        settle_cycles=0.0,
        metric_groups=("rotation",),
        checks=(Check("roll", "~", _PI, tol=0.5, paper="rolls over in the lateral direction (over the lower beam)"),),
        paper_result="rolls over laterally under quick loading of one beam",
        notes=_SLED_NOTES
        + "  Quick loading as Hop's quick bend (0.05 s).  Measured: the upper beam's side lifts over the lower beam"
        " and the sled rolls over (roll +pi, at N = 20 / 40 / 80 alike), at spacings 0.15-0.3 m (not at 0.5 m: 76"
        " deg) and only with the middle link.  Energy estimate: the quick bend stores E I kappa0^2 L / 2 = 57 J, the"
        " arch's centre of mass takes 4.2 J, and tipping the 5.5 kg sled over the lower beam's outer edge needs"
        " ~8.2 J.  At Crawl's E = 1e7 Pa (11.4 J stored: short by ~1 J before any damping) it tilts up to 49 deg and"
        " falls back, at 3e7 (34 J) it tips up to 102 deg and comes to rest on its side at 73 deg: energy is"
        " necessary, not sufficient"
        " (results/modes31_sensitivity.md).",
    )
)

# --- benchmark choices (beamloco study speed-error / overhead) ------------------------------------------------------
# The impulsive modes are measured on the event that defines them, from rest (one period, nothing discarded): the
# jumps' apex, Hop's rise speed, SledRollOver's tilt.  Their multi-cycle outcomes chain landings, rebounds and
# slides, which depend on the contact resolution without converging on the ladder (beamloco study speed-error).
_APEX = (
    "the first jump from rest: apex of the beam's lowest point (m) over one period; the landing and rebounds that "
    "follow do not converge with resolution"
)
add_bench(
    JumpForward=from_rest("max_clearance", "m", _APEX),
    JumpBackward=dataclasses.replace(
        from_rest("max_clearance", "m", _APEX),
        unconverged="the first apex is not monotone in the timestep (one halving lowers it, the next raises it, at "
        "N = 80 and at 160): it scatters in a band round its mean, the default at the band's top and the converged "
        "rung at its bottom",
        unconverged_evidence="docs/benchmarks.md#defaults-against-the-converged-rung; "
        "beamloco study default-spread --modes JumpBackward",
    ),
    Hop=from_rest(
        "max_rise_speed",
        "m/s",
        "the quick bend from rest: peak upward speed of the centre of mass over one period, the push that makes the "
        "hop (it also measures a push that does not lift the beam off, as at E = 1e7 Pa)",
    ),
    SledRollOver=from_rest(
        "max_roll",
        "rad",
        "the quick loading from rest: largest roll of the sled (rad) over one period (it also measures a tilt that "
        "falls back, as at E = 1e7 Pa)",
    ),
)
