"""Mode specifications: one frozen dataclass per paper mode, one registry.

A mode is data: beam geometry and material, friction, joints, contact model, the paper's actuation pattern, the
numerical settings, the episode length and the paper's expected outcome.  ``make_spec(name, **overrides)`` returns a
validated copy with flat keyword overrides applied (fields of :class:`ModeSpec`, or fields of its ``pattern``), so
``gymnasium.make("beamloco/Slither-v0", poisson=0.3, n_waves=3)`` works.

All quantities are SI (m, kg, s, Pa, rad) unless a field says otherwise.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from beamloco.actuation import HelixWave, check_range, disabled_ranges

MEDIA = ("ground", "water", "sand", "rft")
"""Values of :attr:`ModeSpec.medium`."""

DOFS = ("pitch", "yaw", "axial")
"""Joint degrees of freedom a mode may use between neighbouring segments: hinge about the lateral axis (out-of-plane
bending), hinge about the vertical axis (in-plane bending), slide along the axis (axial strain)."""


@dataclasses.dataclass(frozen=True)
class Check:
    """One expected outcome: ``measurements[metric] <op> value`` (``op`` in ``>``, ``<``, ``~``).

    ``~`` means ``|measured - value| <= tol``.  ``paper`` is the paper's own statement of the result.

    Two kinds.  A qualitative outcome (``figure=False``: direction of motion, leaves the ground, turns over, climbs)
    passes or fails the mode.  A paper figure (``figure=True``: a number the paper states, e.g. eta ~ 2) is
    measured and shown beside the paper's value, marked *confirmed* or *not confirmed*; it never fails the mode, and
    where it is not confirmed ``reason`` says why in one line and ``evidence`` points to the measurement behind it.
    """

    metric: str
    op: str
    value: float
    tol: float = 0.0
    paper: str = ""
    figure: bool = False
    """True: a paper figure (confirmed / not confirmed, never a failure); False: a qualitative outcome (pass/fail)."""
    reason: str = ""
    """For a figure the model does not confirm: why, in one line (shown only when it is not confirmed)."""
    evidence: str = ""
    """Where the measurement behind ``reason`` is: a docs page and section as ``docs/<page>.md#anchor`` (the path
    from the repository root, the anchor MkDocs' slug of the heading; ``tests/test_docs.py`` checks both), then
    optionally ``; <command that measures it>``."""

    def __post_init__(self) -> None:
        if self.op not in (">", "<", "~"):
            raise ValueError(f"unknown check operator {self.op!r}: use '>', '<' or '~'")
        if self.reason and not self.figure:
            raise ValueError(f"check {self.metric!r}: a reason is only for a paper figure (figure=True)")

    def passed(self, measured: float) -> bool:
        """Whether ``measured`` meets the check (for a figure: whether it confirms the paper's value)."""
        if not math.isfinite(measured):
            return False
        if self.op == ">":
            return measured > self.value
        if self.op == "<":
            return measured < self.value
        return abs(measured - self.value) <= self.tol

    def verdict(self, measured: float) -> str:
        """``pass`` / ``FAIL`` for an outcome, ``confirmed`` / ``not confirmed`` for a paper figure."""
        ok = self.passed(measured)
        if self.figure:
            return "confirmed" if ok else "not confirmed"
        return "pass" if ok else "FAIL"

    def ratio(self, measured: float) -> float:
        """Measured over the paper's value (NaN where the value is 0 or the measurement is not finite)."""
        if self.value == 0.0 or not math.isfinite(measured):
            return math.nan
        return measured / self.value

    def describe(self) -> str:
        if self.op == "~":
            return f"{self.metric} = {self.value:g} +- {self.tol:g}"
        return f"{self.metric} {self.op} {self.value:g}"


def end_segments(n_segments: int, end_fraction: float) -> int:
    """Segments of an end region of ``end_fraction`` of the length: those whose centre lies within it."""
    return sum(1 for i in range(n_segments) if (i + 0.5) / n_segments < end_fraction)


@dataclasses.dataclass(frozen=True, kw_only=True)
class ModeSpec:
    """Everything that defines one locomotion mode.  Frozen: use :func:`make_spec` to derive variants."""

    name: str
    """Registry name; the Gymnasium id is ``beamloco/<name>-v0``."""
    figure: str
    """The paper figure it reproduces, e.g. ``"Fig 2"``."""
    description: str
    """One line for ``beamloco list``."""

    # --- beam geometry and material -------------------------------------------------------------------------------
    length: float = 1.0
    """Beam length L (m)."""
    height: float = 0.05
    """Section height h (m), vertical."""
    width: float = 0.05
    """Section width d (m), lateral."""
    n_segments: int = 20
    """Number N of rigid segments the beam is divided into."""
    density: float = 1100.0
    """Mass density rho (kg/m^3); soft elastomers are 1000-1200 (paper gives none)."""
    young: float = 1.0e7
    """Young's modulus E (Pa).  Paper gives none; must dominate friction: ``E I kappa0 k_wave^2 >> mu rho A g``."""
    poisson: float = 0.3
    """Poisson's ratio nu, in (-1, 0.5).  Sets which edge of a bend touches the ground (``contact="edges"``)."""
    damping_time: float = 0.01
    """Kelvin-Voigt retardation time tau (s): joint damping = stiffness * tau (material viscosity)."""
    rest_curvature_yaw: float = 0.0
    """In-plane curvature of the stress-free beam (1/m, + = counter-clockwise seen from above, tail to head): the beam
    is built as an arc of central angle ``rest_curvature_yaw * L`` lying on the ground, chord along +x, its segments
    pre-rotated about the vertical axis (Fig 5a); 0 = straight.  ``|rest_curvature_yaw| L`` must stay below 2 pi."""

    ring: bool = False
    """True: the beam is a closed ring standing vertically (Fig 7c): its stress-free shape is a circle of
    circumference L in the vertical x-z plane (regular N-gon of the segments), top face outward, resting on the floor
    under its lowest segment.  MuJoCo's kinematic tree is open, so the ring is closed by an N-th joint (with every DOF
    of ``dofs``, stiffness and actuator like the others) on a light closure body welded to segment 0 (equality
    constraint); the action has N joints per DOF instead of N - 1.  The pattern must be periodic round the ring
    (a travelling wave needs a whole number of waves)."""
    init_tilt: float = 0.0
    """The beam starts with its axis raised by this angle (rad) about the tail end, tail end on the floor: pi / 2
    stands it upright on its tail (WallClimb, Fig 7d); 0 = lying on the ground."""
    walls_gap: float | None = None
    """Distance (m) between the faces of two parallel vertical walls standing either side of the tail end, normal
    to the world x axis (the plane of a pitch-plane wave of an upright beam, so its crests press on them); None =
    no walls.  Must exceed ``height``, the beam's thickness across the gap."""
    wall_friction: float = 0.8
    """Coulomb friction of the beam on the walls, the pillar or the pipe (their geom priority makes theirs the one
    that acts)."""
    pillar_radius: float | None = None
    """Radius (m) of a vertical pillar standing on the floor at x = y = 0 (Fig 8c); the beam starts coiled round it
    (see :func:`beamloco.envs.helix.coiled_start`).  None = no pillar."""
    pipe_radius: float | None = None
    """Inner radius (m) of a vertical pipe standing on the floor round x = y = 0 (Fig 8c), built of ``pipe_pieces``
    flat boxes (a pipe is concave, which a single convex geom cannot be): the radius of the circle inscribed in
    their inner faces.  The beam starts coiled inside it.  None = no pipe."""
    head_down: bool = False
    """A coiled start (pillar or pipe) with the head at the bottom and the tail at the top (False: tail at the
    bottom)."""
    pipe_pieces: int = 32
    """Number of flat boxes round the pipe's circumference (>= 6)."""

    # --- second, parallel beam (the "sled" of Figs 5c-h) --------------------------------------------------------
    beam2_length: float | None = None
    """Length (m) of a second beam lying parallel to the first on its right (-y) side; None = a single beam.  It has
    the first beam's section, material, friction layout and segment length, and is joined to it by one rigid
    cross-link (see ``link_station``)."""
    beam2_spacing: float = 0.15
    """Lateral distance (m) between the two beams' centre lines; must exceed ``width`` (no overlap)."""
    beam2_load: float = 1.0
    """Loading of the second beam relative to the first: its actuators get the first beam's command (at the same
    s/L) scaled so that its central angles are ``beam2_load`` times the first beam's (theta_Lower / theta_Upper of
    Fig 5; 0 leaves it passive)."""
    link_station: float = 0.5
    """Where the cross-link joins the beams, as s/L on each beam (0 = tails, 0.5 = middles, 1 = heads).  The link is
    rigid except for a hinge about the common lateral axis, so each beam bends to its own arch while the two stay
    parallel and transmit yaw, roll, lift and thrust to each other."""

    # --- contact and friction ------------------------------------------------------------------------------------
    friction: float = 0.4
    """Coulomb friction coefficient mu of the beam on the ground (mu_2 of Fig 1, mu of Fig 2)."""
    tail_friction: float | None = None
    """mu_1 on the tail end (left end of Fig 1); None = same as ``friction``."""
    head_friction: float | None = None
    """Friction on the head end (Fig 3h's "claw"); None = same as ``friction``."""
    end_fraction: float = 0.1
    """Length of each end region that carries ``tail_friction`` / ``head_friction``, as a fraction of L."""
    self_friction: float = 0.4
    """Friction of beam-on-beam (self) contact."""
    contact: str = "body"
    """``"body"``: the segment boxes touch the ground (all out-of-plane modes).  ``"edges"``: two small spheres per
    segment under the lateral edges, raised or lowered by the Poisson effect of the local strain, on a soft
    vertical foot (in-plane modes where the Poisson contact rule is the mechanism)."""
    foot_sink: float = 0.003
    """``contact="edges"``: static sink (m) of each segment's foot under its own weight (local contact compliance of
    the soft body); sets the foot spring ``k = m_segment g / foot_sink``, critically damped."""
    foot_roll_sink: float | None = 2e-5
    """``contact="edges"``: vertical movement (m) of an edge when the whole weight of its segment moves onto it; sets
    a stiff, critically damped roll hinge on each foot, ``k = m_segment g d^2 / (4 foot_roll_sink)`` (about
    69 N m/rad at N = 20).  When both edges are level (nu = 0, or a straight segment) it makes each foot's load split
    determinate (every foot carries an equal share of the beam's roll moment) instead of leaving it to the contact
    solver (which put ~90 % on the outer edge).  2e-5 m is the order of the elastomer's own indentation under its
    weight, rho g h^2 / E = 2.7e-5 m at E = 1e6 Pa, and far below the Poisson offsets (0.375 mm at Tmax = 0.05,
    nu = 0.3), so a protruding edge still carries its segment alone.  nu = -0.3 hardly depends on it, nu = +0.3 by
    8 %, nu = 0 strongly (0.031-0.096 c over 2e-4 .. 5e-6 m at Tmax = 0.2: scripts/slither_validate.py).
    None = no roll hinge (rigid foot)."""
    foot_roll_damping: float = 1.0
    """``contact="edges"``: damping ratio of the feet's roll hinges (1 = critical).  Since the lowered edges collide
    (``envs/beam.py`` ``configure_options``) the turn and spin rates hardly depend on it (nor on rigid feet); the
    level-edge load split of nu = 0 still does, and 10 moves Slither's nu = 0 speed off its reference
    (scripts/slither_siblings.py --part roll, results/slither_siblings.md)."""
    contact_timeconst: float = 0.005
    """MuJoCo contact ``solref`` time constant (s)."""

    # --- medium (Fig 10): what the beam moves in ----------------------------------------------------------------
    medium: str = "ground"
    """``"ground"``: a flat floor (Secs 2-3.1).  ``"water"``: no floor; MuJoCo's ellipsoid fluid model on one
    massless slice geom per segment (``fluid_*``, ``immersion``).  ``"sand"``: buried in a bed of free spherical
    grains, beam-grain and grain-grain contact through MuJoCo (``grain_*``, ``bed_*``).  ``"rft"``: the same sand as
    granular resistive forces on each segment instead of grains (:mod:`beamloco.envs.reference_sand`), for speed."""
    fluid_density: float = 998.0
    """``medium="water"``: fluid density (kg/m^3); water at 20 C."""
    fluid_viscosity: float = 0.89e-3
    """``medium="water"``: MuJoCo ``option viscosity`` (Pa s).  The engine's Stokes term is ``6 pi r beta v`` with no
    density factor, so it takes the dynamic viscosity: 0.89e-3 Pa s for water at 25 C (its manual's "0.89e-4 m^2/s
    kinematic" would be 100x water's 0.89e-6 m^2/s).  At Re ~ 1e5 this term is negligible beside the quadratic ones."""
    fluid_coef: tuple[float, float, float, float, float] = (0.5, 0.25, 1.5, 1.0, 1.0)
    """``medium="water"``: MuJoCo ``fluidcoef`` of every slice (blunt drag, slender drag, angular drag, Kutta lift,
    Magnus lift; MuJoCo's defaults)."""
    fluid_shape: str = "slice"
    """``medium="water"``: ``"slice"``: MuJoCo's ellipsoid model on one slice geom per segment (``fluid_slice``);
    ``"box"``: MuJoCo's inertia model on each segment's equivalent inertia box (the box itself), for comparison."""
    fluid_slice: float = 0.4
    """``medium="water"``: lateral semi-axis of each segment's fluid ellipsoid as a fraction of its half length
    ``ds / 2`` (its other semi-axes are ``ds / 2`` along the beam and ``h / 2`` vertically).  The ellipsoid model
    treats every geom as an isolated body, so a slice must keep one aspect ratio whatever N is, or the forces per
    unit length change with the segmentation (scripts/swim_fluid.py)."""
    immersion: str = "submerged"
    """``medium="water"``: ``"submerged"``: the beam is neutrally buoyant in deep water (buoyancy = weight, through
    MuJoCo's gravity compensation; no free surface).  ``"surface"``: it floats at the free surface z = 0 under a
    depth-dependent buoyancy ``rho_f g A ds phi(z)`` per segment (``phi`` = immersed fraction of the section), its
    fluid coefficients scaled by ``phi``, with heave damping (``heave_damping``); needs ``density < fluid_density``
    (the paper's half immersion: ``density = fluid_density / 2``)."""
    heave_damping: float = 1.0
    """``immersion="surface"``: damping ratio of each segment's heave on its buoyancy spring (1 = critical), standing
    for the wave radiation the fluid model lacks."""
    grain_radius: float = 0.02
    """``medium="sand"``: radius of the free spherical grains (m); the paper's DEM used ~2 cm "to save computational
    cost".  Must be smaller than the beam's section."""
    grain_size_spread: float = 0.1
    """``medium="sand"``: grain radii are uniform in ``grain_radius (1 +- grain_size_spread)`` (the paper: "radius
    ~2 cm"); a monodisperse bed crystallises."""
    grain_density: float = 2500.0
    """``medium="sand"`` / ``"rft"``: grain density (kg/m^3); the paper gives none: glass, as the beads of the
    sand-swimming experiments the paper cites (Maladen et al. 2009)."""
    grain_friction: float = 0.3
    """``medium="sand"`` / ``"rft"``: friction of every grain contact (grain-grain, grain-beam), the paper's 0.3."""
    burial_depth: float = 0.05
    """``medium="sand"`` / ``"rft"``: sand over the beam's top face (m); the paper: "buried ... at the depth of about
    its height (h)"."""
    bed_below: float = 0.05
    """``medium="sand"`` / ``"rft"``: sand under the beam's bottom face, down to the floor of the bed (m): one layer
    of the largest grains (``sand`` needs at least ``2.1 grain_radius (1 + grain_size_spread)``)."""
    bed_length: float = 3.1
    """``medium="sand"`` / ``"rft"``: inner length of the bed along the beam's axis (m): the region the beam sweeps
    in an episode plus a margin (scripts/sand_bed.py)."""
    bed_width: float = 1.1
    """``medium="sand"`` / ``"rft"``: inner width of the bed across the beam (m): the widest affordable (8650 grains
    of 2 cm); 0.7 / 0.9 m beds swim 8 / 5 % faster (the walls), scripts/sand_bed.py ladder."""
    bed_center_x: float = -0.4
    """``medium="sand"`` / ``"rft"``: x of the bed's centre (m); the beam (centred at 0) swims toward its tail, -x."""
    bed_seed: int = 0
    """``medium="sand"``: seed of the grains' initial lattice jitter (a different seed settles a different bed)."""
    rft_packing: float = 0.6
    """``medium="rft"``: solid fraction of the sand in the RFT force scale (the settled DEM bed's, scripts/sand_bed.py)."""
    rft_v_eps: float = 0.01
    """``medium="rft"``: speed (m/s) below which the RFT force fades to zero (regularisation of the rate-independent
    law; the gait's segments move at ~0.3 m/s)."""

    # --- joints and actuation ------------------------------------------------------------------------------------
    dofs: tuple[str, ...] = ("pitch",)
    """Joint DOFs between neighbouring segments, a subset of :data:`DOFS`; each one is actuated."""
    pattern: Any = None
    """The paper's surface-strain pattern (a :mod:`beamloco.actuation` dataclass)."""
    period: float = 2.0
    """Gait period P (s)."""
    ramp_cycles: float = 0.0
    """The paper gait's amplitude ramps linearly from 0 over this many periods (0: start at full amplitude)."""
    activation_time: float = 0.02
    """Response time (s) of the actuators: the spontaneous curvature follows its target through a first-order lag
    (MuJoCo ``filterexact``), as a dielectric or pneumatic actuator does.  Without it, bang-bang random actions at
    100 Hz pumped energy through the ground contact until the solver diverged (tests/test_stability.py)."""
    strain_limit: float = 0.4
    """Largest surface strain an action may ask for; action +-1 maps to curvature +-2 strain_limit / h."""
    disabled: tuple[tuple[float, float], ...] = ()
    """Damaged stretches (Fig 12): ranges ``(s0, s1)`` of arc length as fractions of L (tail 0, head 1; one range or
    a tuple of them), whose joints get no excitation whatever the gait or the action asks: they stay elastic and
    passive (no spontaneous curvature or strain), as a beam whose actuators failed.  A range must hold at least one
    joint (joints sit at ``s/L = k/N``); a sled's second beam is damaged over the same ``s/L``.  () = intact."""

    # --- numerics ------------------------------------------------------------------------------------------------
    timestep: float = 0.001
    """Physics timestep dt (s)."""
    frame_skip: int = 10
    """Physics steps per environment step (control period = timestep * frame_skip)."""
    integrator: str = "discrete"
    """MuJoCo integrator: ``discrete`` (implicit in joint stiffness and actuator gains), ``implicitfast`` or
    ``Euler``."""
    solver: str = "CG"
    """MuJoCo constraint solver, ``CG`` or ``Newton``, chosen per mode by measurement: Newton converges in a few
    iterations where CG runs to its cap (Crawl, Rise, Hop, the sleds, Slither); a CG solve cut off at its cap is
    faster but its answer depends on the solver's internals, so it may change with the MuJoCo version."""
    solver_iterations: int = 50
    """Maximum constraint-solver iterations per step."""
    solver_tolerance: float = 1e-8
    """Constraint-solver tolerance (MuJoCo ``option tolerance``)."""
    max_step_rotation: float = 0.025
    """Largest rotation (rad) per physics step that ``timestep`` is trusted with, measured as ``|qvel| dt`` after
    each environment step (|qvel| bounds the segments' angular speeds to ~20 % under whipping).  Beyond it the next
    environment step runs at ``timestep / r`` (r = 2, 4, ... up to :data:`~beamloco.envs.beam_env.MAX_SUBSTEPS`;
    same control period; ``info["substeps"]`` = r), back to ``timestep`` once the motion calms down; motion too fast
    even for the finest ends the episode with a named warning.  Why: the integrators treat the Coriolis and
    centripetal forces of the jointed chain explicitly, which pumps energy into a fast-whipping beam: under bang-bang
    random actions a beam at 0.5-2 ms steps spun up in free flight to 6-36 kJ, while the converged motion (0.25 ms)
    stays below 240 J at |qvel| <= 300 rad/s.  0.05 rad lagged the onset of whipping by one environment step too many
    (Crawl still reached 6 kJ); at 0.025 every mode but Crawl runs 30 s of bang-bang clean (tests/test_stability.py).
    Of the paper gaits only the jumps' landings refine (25 and 15 of 1200 environment steps, JumpForward and
    JumpBackward).  ``math.inf`` disables refinement."""

    # --- episode, task, expectation ------------------------------------------------------------------------------
    episode_cycles: float = 10.0
    """Length of the paper-gait run and of an episode, in periods."""
    settle_cycles: float = 1.0
    """Periods discarded at the start before steady-state measurements (displacement, efficiency) begin."""
    init_height: float = 0.0
    """Initial clearance of the beam's underside above the ground (m); > 0 drops it."""
    reset_noise_scale: float = 1e-3
    """Std of the uniform noise added to joint angles (rad) and position (m) at reset."""
    forward_reward_weight: float = 1.0
    """Weight of the forward-progress term (per m/s of centre-of-mass speed along +x)."""
    ctrl_cost_weight: float = 1e-3
    """Weight of the control cost (per squared normalised action)."""
    checks: tuple[Check, ...] = ()
    """The paper's expected outcome, checked by ``beamloco reproduce``: qualitative outcomes pass or fail the mode,
    paper figures (``Check.figure``) are measured beside the paper's value and never fail it."""
    paper_result: str = ""
    """The paper's result in words, for the report table."""
    notes: str = ""
    """The choices made where the paper gives no value, why, and what the outcome does when they change."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "disabled", disabled_ranges(self.disabled))  # normalised: a tuple of ranges
        for name, (lo, hi, lo_open, hi_open) in _RANGES.items():
            value = getattr(self, name)
            if value is not None:
                check_range(name, value, lo, hi, lo_open, hi_open)
        if not isinstance(self.n_segments, int) or isinstance(self.n_segments, bool):
            raise ValueError(f"n_segments={self.n_segments!r} must be an integer")
        if not isinstance(self.ring, (bool, np.bool_)):
            raise ValueError(f"ring={self.ring!r} must be True or False")
        if not isinstance(self.bed_seed, int) or isinstance(self.bed_seed, bool):
            raise ValueError(f"bed_seed={self.bed_seed!r} must be an integer")
        if not isinstance(self.frame_skip, int) or isinstance(self.frame_skip, bool):
            raise ValueError(f"frame_skip={self.frame_skip!r} must be an integer")
        if not isinstance(self.head_down, (bool, np.bool_)):
            raise ValueError(f"head_down={self.head_down!r} must be True or False")
        if not isinstance(self.pipe_pieces, int) or isinstance(self.pipe_pieces, bool):
            raise ValueError(f"pipe_pieces={self.pipe_pieces!r} must be an integer")
        if self.contact not in ("body", "edges"):
            raise ValueError(f"contact={self.contact!r} must be 'body' or 'edges'")
        if self.medium not in MEDIA:
            raise ValueError(f"medium={self.medium!r} must be one of {MEDIA}")
        if self.medium != "ground" and self.contact != "body":
            raise ValueError(f"medium={self.medium!r} needs contact='body' (edge contact is a floor's), got {self.contact!r}")
        if self.fluid_shape not in ("slice", "box"):
            raise ValueError(f"fluid_shape={self.fluid_shape!r} must be 'slice' or 'box'")
        if self.medium != "ground" and self.beam2_length is not None:
            raise ValueError(f"medium={self.medium!r} supports a single beam, not a sled (beam2_length)")
        if self.medium in ("sand", "rft"):
            if self.grain_radius * (1 + self.grain_size_spread) >= min(self.height, self.width):
                raise ValueError(
                    f"grain_radius={self.grain_radius:g} m is larger than the beam's section ({self.height:g} x "
                    f"{self.width:g} m): the grains would not resolve it"
                )
            if self.bed_length <= self.length + 4 * self.grain_radius or self.bed_width <= self.width + 4 * self.grain_radius:
                raise ValueError(
                    f"bed_length={self.bed_length:g} m x bed_width={self.bed_width:g} m is an empty bed around the "
                    f"{self.length:g} m x {self.width:g} m beam: it needs more than two grain diameters on each side"
                )
            r_max = self.grain_radius * (1 + self.grain_size_spread)
            if self.medium == "sand" and self.bed_below < 2.1 * r_max:
                raise ValueError(
                    f"bed_below={self.bed_below:g} m holds no grain layer under the beam: grains of radius up to "
                    f"{r_max:g} m need bed_below >= {2.1 * r_max:.3g} m"
                )
            if abs(self.bed_center_x) + self.length / 2 + 2 * self.grain_radius > self.bed_length / 2:
                raise ValueError(f"bed_center_x={self.bed_center_x:g} m puts the beam outside its {self.bed_length:g} m bed")
        if self.medium == "rft" and self.integrator != "implicitfast":
            raise ValueError(
                f"medium='rft' needs integrator='implicitfast' (its granular dampers must be integrated implicitly; "
                f"'discrete' fails to solve them, 'Euler' would be explicit), got integrator={self.integrator!r}"
            )
        if self.immersion not in ("submerged", "surface"):
            raise ValueError(f"immersion={self.immersion!r} must be 'submerged' or 'surface'")
        if len(self.fluid_coef) != 5 or not all(math.isfinite(c) and c >= 0 for c in self.fluid_coef):
            raise ValueError(f"fluid_coef={self.fluid_coef!r} must be 5 finite non-negative numbers (MuJoCo fluidcoef)")
        if self.medium == "water" and self.immersion == "surface" and self.fluid_shape != "slice":
            raise ValueError("immersion='surface' scales the slices' fluid coefficients: it needs fluid_shape='slice'")
        if self.medium == "water" and self.immersion == "surface" and self.density >= self.fluid_density:
            raise ValueError(
                f"immersion='surface' needs density < fluid_density to float, got density={self.density:g} >= "
                f"fluid_density={self.fluid_density:g} kg/m^3 (the paper's half immersion: density = fluid_density / 2)"
            )
        if self.solver not in ("CG", "Newton"):
            raise ValueError(f"solver={self.solver!r} must be 'CG' or 'Newton'")
        if self.integrator not in ("discrete", "implicitfast", "Euler"):
            raise ValueError(f"integrator={self.integrator!r} must be 'discrete', 'implicitfast' or 'Euler'")
        bad = [d for d in self.dofs if d not in DOFS] or ([] if self.dofs else ["(none)"])
        if bad or len(set(self.dofs)) != len(self.dofs):
            raise ValueError(f"dofs={self.dofs!r} must be distinct entries of {DOFS}")
        axial = getattr(self.pattern, "axial_amplitude", None)
        if axial is not None and axial() > 0.0 and "axial" not in self.dofs:
            source = (
                f"alpha={self.pattern.alpha:g} drives a mean axial strain of up to {axial():.3g} ((1 - alpha) T_max / 2)"
                if hasattr(self.pattern, "alpha")
                else f"the pattern drives an axial strain of up to {axial():.3g}"
            )
            raise ValueError(
                f"{source}; the beam needs the 'axial' DOF to carry it: dofs={self.dofs + ('axial',)!r} (dropping it "
                "would leave out the strain the pattern asks for)"
            )
        for s0, s1 in self.disabled:
            if not any(s0 <= k / self.n_segments <= s1 for k in range(1, self.n_segments)):
                raise ValueError(
                    f"disabled range ({s0:g}, {s1:g}) holds no joint at n_segments={self.n_segments} (joints at s/L = "
                    f"k/{self.n_segments}): widen it or use more segments"
                )
        if self.ring:
            self._check_ring()
        if self.coiled:
            self._check_coil()
        if self.init_tilt != 0.0 and (self.rest_curvature_yaw != 0.0 or self.beam2_length is not None):
            raise ValueError("init_tilt needs a single straight beam (no rest_curvature_yaw, no beam2_length)")
        if self.walls_gap is not None:
            if self.walls_gap <= self.height:
                raise ValueError(
                    f"walls_gap={self.walls_gap:g} m is not wider than the beam's thickness height={self.height:g} m: "
                    "the beam would not fit between the walls"
                )
            if self.medium != "ground" or self.contact != "body":
                raise ValueError("walls (walls_gap) need medium='ground' and contact='body'")
        if abs(self.rest_curvature_yaw) * self.length >= 2 * math.pi:
            raise ValueError(
                f"rest_curvature_yaw={self.rest_curvature_yaw:g} 1/m bends the beam by "
                f"{abs(self.rest_curvature_yaw) * self.length:.3g} rad; it must stay below 2 pi (= a closed ring)"
            )
        if self.beam2_length is not None:
            if self.beam2_spacing <= self.width:
                raise ValueError(
                    f"beam2_spacing={self.beam2_spacing:g} m must exceed width={self.width:g} m (the beams would overlap)"
                )
            if self.rest_curvature_yaw != 0.0:
                raise ValueError("a second beam (beam2_length) with rest_curvature_yaw != 0 is not supported")
            if self.contact != "body":
                raise ValueError(f"a second beam (beam2_length) needs contact='body', got contact={self.contact!r}")
        beams = [(self.n_segments, f"n_segments={self.n_segments}")]
        if self.beam2_length is not None:
            beams.append((self.beam2_segments, f"the second beam's {self.beam2_segments} segments "
                                               f"(beam2_length={self.beam2_length:g} m)"))
        uses_ends = self.tail_friction is not None or self.head_friction is not None
        for n, beam in beams:
            if uses_ends and end_segments(n, self.end_fraction) == 0:
                raise ValueError(
                    f"end_fraction={self.end_fraction:g} covers no segment at {beam}: an end region holds the"
                    f" segments whose centre lies within it, the first at s = {0.5 / n:g} of the beam's length; use"
                    f" end_fraction > {0.5 / n:g} or more segments"
                )
        if self.contact_timeconst < 2 * self.timestep:
            raise ValueError(
                f"timestep={self.timestep:g} s is too large for contact_timeconst={self.contact_timeconst:g} s: "
                f"need timestep <= contact_timeconst / 2 (MuJoCo would silently soften the contact to 2 * timestep)"
            )

    @property
    def coiled(self) -> bool:
        """True where the beam climbs a pillar or a pipe: it starts coiled round the vertical axis."""
        return self.pillar_radius is not None or self.pipe_radius is not None

    def _check_coil(self) -> None:
        if self.pillar_radius is not None and self.pipe_radius is not None:
            raise ValueError("pillar_radius and pipe_radius exclude each other: a pillar or a pipe, not both")
        if self.medium != "ground" or self.contact != "body" or self.beam2_length is not None or self.ring:
            raise ValueError("a pillar or a pipe needs medium='ground', contact='body' and a single open beam")
        if self.walls_gap is not None or self.init_tilt != 0.0 or self.rest_curvature_yaw != 0.0:
            raise ValueError("a pillar or a pipe sets the start pose itself: walls_gap, init_tilt and "
                             "rest_curvature_yaw must be unset")
        if not isinstance(self.pattern, HelixWave) or not {"pitch", "yaw"} <= set(self.dofs):
            raise ValueError("a pillar or a pipe needs the helical wave (pattern HelixWave, dofs pitch and yaw): "
                             "the beam starts coiled in its helix")
        if self.ramp_cycles != 0.0:
            raise ValueError(f"ramp_cycles={self.ramp_cycles:g}: a beam that starts coiled round a pillar or in a "
                             "pipe must start in its helix, not straighten into a ramp (use ramp_cycles=0)")
        half_diagonal = 0.5 * math.hypot(self.height, self.width)
        if self.pipe_radius is not None and self.pipe_radius <= half_diagonal:
            raise ValueError(
                f"pipe_radius={self.pipe_radius:g} m is narrower than the beam: its {self.height:g} x {self.width:g} m "
                f"section needs more than its half diagonal, {half_diagonal:.4g} m"
            )
        if self.pipe_pieces < 6:
            raise ValueError(f"pipe_pieces={self.pipe_pieces} must be >= 6 (a polygon close to the circle)")

    def _check_ring(self) -> None:
        """A ring must be buildable: one beam on a floor, body contact, a periodic pattern, no overlapping boxes."""
        if self.contact != "body" or self.medium != "ground" or self.beam2_length is not None:
            raise ValueError("ring=True needs contact='body', medium='ground' and a single beam (no beam2_length)")
        if self.rest_curvature_yaw != 0.0 or self.init_tilt != 0.0 or self.walls_gap is not None:
            raise ValueError("ring=True is its own rest shape: rest_curvature_yaw, init_tilt and walls_gap must be unset")
        if self.n_segments < 8:
            raise ValueError(f"ring=True needs n_segments >= 8 (a polygon close to the circle), got {self.n_segments}")
        n, ds, h = self.n_segments, self.segment_length, self.height
        apothem = 0.5 * ds / math.tan(math.pi / n)
        if apothem <= 0.5 * h or h * math.tan(2 * math.pi / n) >= ds:
            raise ValueError(
                f"a ring of circumference length={self.length:g} m and n_segments={n} is too tight for "
                f"height={h:g} m: its segments would overlap (need the inner radius {apothem:.3g} - h/2 > 0 and "
                f"h tan(2 pi / N) = {h * math.tan(2 * math.pi / n):.3g} < ds = {ds:.3g} m)"
            )
        waves = getattr(self.pattern, "n_waves", None)
        if waves is not None and abs(waves - round(waves)) > 1e-9:
            raise ValueError(
                f"n_waves={waves:g} is not a whole number: a wave round a ring must close on itself (ring=True)"
            )

    @property
    def joints_per_dof(self) -> int:
        """Joints of each DOF: N - 1 along an open beam, N round a ring (the closing joint)."""
        return self.n_segments if self.ring else self.n_segments - 1

    @property
    def beam2_segments(self) -> int | None:
        """Segments of the second (sled) beam: its length in the first beam's segment length, rounded (at least 4);
        None for a single beam."""
        if self.beam2_length is None:
            return None
        return max(4, int(round(self.n_segments * self.beam2_length / self.length)))

    @property
    def segment_length(self) -> float:
        """ds = L / N (m)."""
        return self.length / self.n_segments

    @property
    def control_dt(self) -> float:
        """Duration of one environment step (s)."""
        return self.timestep * self.frame_skip

    @property
    def episode_seconds(self) -> float:
        return self.episode_cycles * self.period

    @property
    def env_id(self) -> str:
        return f"beamloco/{self.name}-v0"


# name: (lo, hi, lo_open, hi_open)
_RANGES: dict[str, tuple[float, float, bool, bool]] = {
    "length": (0.0, 100.0, True, False),
    "height": (0.0, 10.0, True, False),
    "width": (0.0, 10.0, True, False),
    "n_segments": (4, 400, False, False),
    "density": (0.0, 1e5, True, False),
    "young": (1e3, 1e10, False, False),
    "poisson": (-1.0, 0.5, True, True),
    "damping_time": (0.0, 1.0, False, False),
    "rest_curvature_yaw": (-1e3, 1e3, False, False),
    "init_tilt": (-math.pi, math.pi, False, False),
    "walls_gap": (0.0, 10.0, True, False),
    "wall_friction": (0.0, 10.0, False, False),
    "pillar_radius": (0.0, 10.0, True, False),
    "pipe_radius": (0.0, 10.0, True, False),
    "beam2_length": (0.0, 100.0, True, False),
    "beam2_spacing": (0.0, 10.0, True, False),
    "beam2_load": (-10.0, 10.0, False, False),
    "link_station": (0.0, 1.0, False, False),
    "friction": (0.0, 10.0, False, False),
    "tail_friction": (0.0, 10.0, False, False),
    "head_friction": (0.0, 10.0, False, False),
    "end_fraction": (0.0, 0.5, True, False),
    "self_friction": (0.0, 10.0, False, False),
    "foot_sink": (1e-5, 0.05, False, False),
    "foot_roll_sink": (1e-7, 0.05, False, False),
    "foot_roll_damping": (0.0, 100.0, False, False),
    "contact_timeconst": (1e-4, 1.0, False, False),
    "fluid_density": (0.0, 1e5, True, False),
    "fluid_viscosity": (0.0, 1e3, False, False),
    "fluid_slice": (0.0, 10.0, True, False),
    "heave_damping": (0.0, 100.0, False, False),
    "grain_radius": (0.0, 1.0, True, False),
    "grain_density": (0.0, 1e5, True, False),
    "grain_size_spread": (0.0, 0.5, False, False),
    "grain_friction": (0.0, 10.0, False, False),
    "burial_depth": (0.0, 10.0, False, False),
    "bed_below": (0.0, 10.0, False, False),
    "bed_length": (0.0, 100.0, True, False),
    "bed_width": (0.0, 100.0, True, False),
    "bed_center_x": (-100.0, 100.0, False, False),
    "rft_packing": (0.0, 1.0, True, True),
    "rft_v_eps": (1e-6, 10.0, False, False),
    "solver_tolerance": (0.0, 1.0, False, False),
    "period": (0.01, 1000.0, False, False),
    "ramp_cycles": (0.0, 100.0, False, False),
    "activation_time": (1e-4, 1.0, False, False),
    "strain_limit": (0.0, 1.0, True, False),
    "timestep": (1e-5, 0.01, False, False),
    "frame_skip": (1, 10000, False, False),
    "solver_iterations": (1, 10000, False, False),
    "max_step_rotation": (0.0, math.inf, True, False),
    "episode_cycles": (0.0, 10000.0, True, False),
    "settle_cycles": (0.0, 10000.0, False, False),
    "init_height": (0.0, 10.0, False, False),
    "reset_noise_scale": (0.0, 1.0, False, False),
    "forward_reward_weight": (-1e6, 1e6, False, False),
    "ctrl_cost_weight": (0.0, 1e6, False, False),
}


MODES: dict[str, ModeSpec] = {}


def add(spec: ModeSpec) -> None:
    if spec.name in MODES:
        raise ValueError(f"mode {spec.name!r} is registered twice")
    MODES[spec.name] = spec



def _pattern_fields(pattern: Any) -> set[str]:
    return {f.name for f in dataclasses.fields(pattern)} if dataclasses.is_dataclass(pattern) else set()


def override_keys(name: str) -> list[str]:
    """Every flat keyword :func:`make_spec` accepts for mode ``name``."""
    base = MODES[name]
    fixed = {"name", "figure", "description", "pattern", "checks", "paper_result", "notes"}
    keys = [f.name for f in dataclasses.fields(ModeSpec) if f.name not in fixed]
    keys += sorted(_pattern_fields(base.pattern) - {"height", "length"})
    return keys


def make_spec(name: str | ModeSpec, **overrides: Any) -> ModeSpec:
    """The registered spec ``name`` with flat overrides applied and validated.

    Keys are :class:`ModeSpec` fields or fields of the mode's pattern (e.g. ``amplitude``, ``n_waves``,
    ``theta_tail``).  Geometry the pattern depends on (``height``, ``length``) follows the beam.  A pattern override
    that brings in a mean axial strain (``alpha < 1``) adds the ``axial`` DOF unless ``dofs`` is given too, so
    ``make_spec("Slither", alpha=0.5)`` is the differentially excited beam, not a beam bent without its extension.
    """
    if isinstance(name, ModeSpec):
        base = name
    else:
        if name not in MODES:
            raise ValueError(f"unknown mode {name!r}; registered modes: {', '.join(MODES)}")
        base = MODES[name]
    spec_keys = {f.name for f in dataclasses.fields(ModeSpec)} - {"name", "figure", "description"}
    pattern_keys = _pattern_fields(base.pattern) - {"height", "length"}
    spec_over = {k: v for k, v in overrides.items() if k in spec_keys}
    pat_over = {k: v for k, v in overrides.items() if k in pattern_keys and k not in spec_keys}
    unknown = sorted(set(overrides) - set(spec_over) - set(pat_over))
    if unknown:
        raise ValueError(
            f"unknown parameter(s) {unknown} for mode {base.name!r}; allowed: {', '.join(override_keys(base.name))}"
        )
    for key in ("n_segments", "frame_skip", "solver_iterations", "bed_seed", "pipe_pieces"):
        if key in spec_over and isinstance(spec_over[key], float) and float(spec_over[key]).is_integer():
            spec_over[key] = int(spec_over[key])
    if "fluid_coef" in spec_over and isinstance(spec_over["fluid_coef"], (list, tuple)):
        spec_over["fluid_coef"] = tuple(float(c) for c in spec_over["fluid_coef"])
    if "dofs" in spec_over and isinstance(spec_over["dofs"], (list, str)):
        d = spec_over["dofs"]
        spec_over["dofs"] = tuple(d.split(",")) if isinstance(d, str) else tuple(d)
    pattern = base.pattern
    if pattern is not None:
        geo = {k: spec_over.get(k, getattr(base, k)) for k in ("height", "length") if k in _pattern_fields(pattern)}
        pattern = dataclasses.replace(pattern, **geo, **pat_over)
        axial = getattr(pattern, "axial_amplitude", None)
        dofs = tuple(spec_over.get("dofs", base.dofs))
        if "dofs" not in spec_over and axial is not None and axial() > 0.0 and "axial" not in dofs:
            spec_over["dofs"] = dofs + ("axial",)
    return dataclasses.replace(base, **spec_over, pattern=pattern)
