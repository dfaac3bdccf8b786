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
from typing import Any, Callable

from beamloco.actuation import HelixWave, disabled_ranges
from beamloco.envs.modes import metrics
from beamloco.envs.modes.config import (
    OPTIONAL_PARTS, BenchMode, PART_WHAT, PARTS, EdgeFeet, RFTConfig, SandConfig, Shot, SledConfig, StructureConfig,
    MEDIUM_OPTIONS, TerrainConfig, WaterConfig, bounded, check_fields, choice, flag, parts_allowed, parts_needed,
)

MIN_SEGMENT_MASS = 1e-9
"""kg: the lightest segment accepted (MuJoCo refuses bodies below mjMINVAL = 1e-15 kg; the edge feet weigh 1/20 of a
segment)."""
MIN_SEGMENT_INERTIA = 1e-13
"""kg m^2: the smallest principal inertia of a segment accepted (MuJoCo refuses below 1e-15)."""
MIN_SEGMENT_ASPECT = 1e-6
"""A segment's smallest side over its largest: below it double precision decides the box's inertia triangle
inequality."""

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
    per_cycle: bool = False
    """True: ``value`` (and ``tol``) are per gait cycle: the check compares the metric's whole-run value divided by
    the cycles run, so a run shorter (or longer) than the episode is judged on the same outcome, e.g. "turns over
    once a cycle" (:meth:`measure`)."""

    def __post_init__(self) -> None:
        if self.op not in (">", "<", "~"):
            raise ValueError(f"unknown check operator {self.op!r}: use '>', '<' or '~'")
        if self.reason and not self.figure:
            raise ValueError(f"check {self.metric!r}: a reason is only for a paper figure (figure=True)")

    @property
    def quantity(self) -> str:
        """What is compared: the metric's name, ``"<metric> per cycle"`` for a per-cycle check."""
        return f"{self.metric} per cycle" if self.per_cycle else self.metric

    def measure(self, metrics: dict[str, float]) -> float:
        """The value this check judges in a run's ``metrics`` (NaN where the metric is missing): the metric, per
        cycle run for a per-cycle check."""
        value = metrics.get(self.metric, math.nan)
        if self.per_cycle:
            cycles = metrics.get("cycles", math.nan)
            value = value / cycles if cycles and math.isfinite(cycles) else math.nan
        return value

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
            return f"{self.quantity} = {self.value:g} +- {self.tol:g}"
        return f"{self.quantity} {self.op} {self.value:g}"


def _field_range(name: str) -> tuple:
    """The declared range (lo, hi, lo_open, hi_open) of :class:`ModeSpec` field ``name``."""
    return next(f for f in dataclasses.fields(ModeSpec) if f.name == name).metadata["range"]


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
    shot: Shot | None = None
    """How its video is filmed (:class:`~beamloco.envs.modes.config.Shot`: the camera, the trail, the scales);
    None = derived from the spec (:attr:`filming`).  Identity, not a setting: no override."""

    # --- beam geometry and material -------------------------------------------------------------------------------
    length: float = bounded(1.0, 0.0, 100.0, lo_open=True)
    """Beam length L (m)."""
    height: float = bounded(0.05, 0.0, 10.0, lo_open=True)
    """Section height h (m), vertical."""
    width: float = bounded(0.05, 0.0, 10.0, lo_open=True)
    """Section width d (m), lateral."""
    n_segments: int = bounded(20, 4, 400, integer=True)
    """Number N of rigid segments the beam is divided into."""
    density: float = bounded(1100.0, 0.0, 1e5, lo_open=True)
    """Mass density rho (kg/m^3); soft elastomers are 1000-1200 (paper gives none)."""
    young: float = bounded(1.0e7, 1e3, 1e10)
    """Young's modulus E (Pa).  Paper gives none; must dominate friction: ``E I kappa0 k_wave^2 >> mu rho A g``."""
    poisson: float = bounded(0.3, -1.0, 0.5, lo_open=True, hi_open=True)
    """Poisson's ratio nu, in (-1, 0.5).  Sets which edge of a bend touches the ground (``contact="edges"``)."""
    damping_time: float = bounded(0.01, 0.0, 1.0)
    """Kelvin-Voigt retardation time tau (s): joint damping = stiffness * tau (material viscosity)."""
    rest_curvature_yaw: float = bounded(0.0, -1e3, 1e3)
    """In-plane curvature of the stress-free beam (1/m, + = counter-clockwise seen from above, tail to head): the beam
    is built as an arc of central angle ``rest_curvature_yaw * L`` lying on the ground, chord along +x, its segments
    pre-rotated about the vertical axis (Fig 5a); 0 = straight.  ``|rest_curvature_yaw| L`` must stay below 2 pi."""

    ring: bool = flag(False)
    """True: the beam is a closed ring standing vertically (Fig 7c): its stress-free shape is a circle of
    circumference L in the vertical x-z plane (regular N-gon of the segments), top face outward, resting on the floor
    under its lowest segment.  MuJoCo's kinematic tree is open, so the ring is closed by an N-th joint (with every DOF
    of ``dofs``, stiffness and actuator like the others) on a light closure body welded to segment 0 (equality
    constraint); the action has N joints per DOF instead of N - 1.  The pattern must be periodic round the ring
    (a travelling wave needs a whole number of waves)."""
    init_tilt: float = bounded(0.0, -math.pi, math.pi)
    """The beam starts with its axis raised by this angle (rad) about the tail end, tail end on the floor: pi / 2
    stands it upright on its tail (WallClimb, Fig 7d); 0 = lying on the ground."""
    structure: StructureConfig | None = None
    """Walls, a pillar or a pipe to climb (:class:`~beamloco.envs.modes.config.StructureConfig`); None = none."""
    sled: SledConfig | None = None
    """A second, parallel beam joined by a cross-link: the "sled" of Figs 5c-h
    (:class:`~beamloco.envs.modes.config.SledConfig`); None = a single beam."""
    terrain: TerrainConfig | None = None
    """Uneven ground, a block, a crevice or a wire on the floor of ``medium="ground"`` (the paper's Section 4,
    :class:`~beamloco.envs.modes.config.TerrainConfig`); None = the flat floor alone."""

    # --- contact and friction ------------------------------------------------------------------------------------
    friction: float = bounded(0.4, 0.0, 10.0)
    """Coulomb friction coefficient mu of the beam on the ground (mu_2 of Fig 1, mu of Fig 2)."""
    tail_friction: float | None = bounded(None, 0.0, 10.0)
    """mu_1 on the tail end (left end of Fig 1); None = same as ``friction``."""
    head_friction: float | None = bounded(None, 0.0, 10.0)
    """Friction on the head end (Fig 3h's "claw"); None = same as ``friction``."""
    end_fraction: float = bounded(0.1, 0.0, 0.5, lo_open=True)
    """Length of each end region that carries ``tail_friction`` / ``head_friction``, as a fraction of L."""
    self_friction: float = bounded(0.4, 0.0, 10.0)
    """Friction of beam-on-beam (self) contact."""
    contact: str = choice("body", "body", "edges")
    """``"body"``: the segment boxes touch the ground (all out-of-plane modes).  ``"edges"``: two small spheres per
    segment under the lateral edges, raised or lowered by the Poisson effect of the local strain, on a soft
    vertical foot (in-plane modes where the Poisson contact rule is the mechanism)."""
    feet: EdgeFeet | None = None
    """``contact="edges"``: the feet that carry the edge spheres (:class:`~beamloco.envs.modes.config.EdgeFeet`;
    None there = its defaults).  None for ``contact="body"``."""
    contact_timeconst: float = bounded(0.005, 1e-4, 1.0)
    """MuJoCo contact ``solref`` time constant (s)."""

    # --- medium (Fig 10): what the beam moves in ----------------------------------------------------------------
    medium: str = choice("ground", *MEDIA)
    """``"ground"``: a flat floor (Secs 2-3.1).  ``"water"``: no floor; MuJoCo's ellipsoid fluid model on one
    massless slice geom per segment (``water``).  ``"sand"``: buried in a bed of free spherical grains, beam-grain
    and grain-grain contact through MuJoCo (``sand``).  ``"rft"``: the same bed as granular resistive forces on each
    segment instead of grains (``sand``, ``rft``; :mod:`beamloco.laws.rft`), for speed.  The medium's behaviour is
    :mod:`beamloco.envs.media`."""
    water: WaterConfig | None = None
    """``medium="water"``: the water (:class:`~beamloco.envs.modes.config.WaterConfig`; None there = its defaults)."""
    sand: SandConfig | None = None
    """``medium="sand"`` / ``"rft"``: the sand bed (:class:`~beamloco.envs.modes.config.SandConfig`)."""
    rft: RFTConfig | None = None
    """``medium="rft"``: the resistive force law's settings (:class:`~beamloco.envs.modes.config.RFTConfig`)."""

    # --- joints and actuation ------------------------------------------------------------------------------------
    dofs: tuple[str, ...] = ("pitch",)
    """Joint DOFs between neighbouring segments, a subset of :data:`DOFS`; each one is actuated."""
    pattern: Any = None
    """The paper's surface-strain pattern (a :mod:`beamloco.actuation` dataclass)."""
    period: float = bounded(2.0, 0.01, 1000.0)
    """Gait period P (s)."""
    ramp_cycles: float = bounded(0.0, 0.0, 100.0)
    """The paper gait's amplitude ramps linearly from 0 over this many periods (0: start at full amplitude)."""
    activation_time: float = bounded(0.02, 1e-4, 1.0)
    """Response time (s) of the actuators: the spontaneous curvature follows its target through a first-order lag
    (MuJoCo ``filterexact``), as a dielectric or pneumatic actuator does.  Without it, bang-bang random actions at
    100 Hz pumped energy through the ground contact until the solver diverged (tests/test_stability.py)."""
    strain_limit: float = bounded(0.4, 1e-6, 1.0)
    """Largest surface strain an action may ask for; action +-1 maps to curvature +-2 strain_limit / h."""
    disabled: tuple[tuple[float, float], ...] = ()
    """Damaged stretches (Fig 12): ranges ``(s0, s1)`` of arc length as fractions of L (tail 0, head 1; one range or
    a tuple of them), whose joints get no excitation whatever the gait or the action asks: they stay elastic and
    passive (no spontaneous curvature or strain), as a beam whose actuators failed.  A range must hold at least one
    joint (joints sit at ``s/L = k/N``); a sled's second beam is damaged over the same ``s/L``.  () = intact."""
    stiffened: tuple[tuple[float, float], ...] = ()
    """Stretches that have lost their flexibility (Sec 4): ranges ``(s0, s1)`` as ``disabled``, whose every joint is
    held at its rest angle by a MuJoCo joint equality (as stiff as the ring's weld: solref of two timesteps) and gets
    no excitation, so the stretch moves as one rigid piece while the rest of the beam bends as before.  () = none."""

    # --- numerics ------------------------------------------------------------------------------------------------
    timestep: float = bounded(0.001, 1e-5, 0.01)
    """Physics timestep dt (s)."""
    frame_skip: int = bounded(10, 1, 10000, integer=True)
    """Physics steps per environment step (control period = timestep * frame_skip)."""
    integrator: str = choice("discrete", "discrete", "implicitfast", "Euler")
    """MuJoCo integrator: ``discrete`` (implicit in joint stiffness and actuator gains), ``implicitfast`` or
    ``Euler``."""
    kinematic_root: str = choice("tail", "tail", "middle")
    """Which segment carries the beam's free joint, the root of its kinematic tree: ``"tail"`` (segment 0) or
    ``"middle"`` (segment N // 2; not a ring or a tilted start).  The
    same physics in other coordinates, but not the same simulation: MuJoCo's contact solve leaves out the velocity
    term J'(q, v) v of the contact points' acceleration (its manual: "Computation", the dual problem), and that term
    depends on the tree, so a beam's contacts carry a velocity-dependent bias that grows with the chain's length from
    the root to the contact.  Rooted in the middle, no contact is more than N / 2 joints from the root, and the step
    is cheaper (shorter chains: fewer non-zeros in the mass matrix and the contact Jacobians).  The reset's noise is
    drawn the same on the same joints, but it is the root segment that keeps its rest pose, so a noisy start differs
    slightly between the roots (without noise they start in the same place).  Its effect on every mode's result and
    speed: ``beamloco study kinematic-root``."""
    solver: str = choice("CG", "CG", "Newton")
    """MuJoCo constraint solver, ``CG`` or ``Newton``, chosen per mode by measurement: Newton converges in a few
    iterations where CG runs to its cap (Crawl, Rise, Hop, the sleds, Slither); a CG solve cut off at its cap is
    faster but its answer depends on the solver's internals, so it may change with the MuJoCo version."""
    solver_iterations: int = bounded(50, 1, 10000, integer=True)
    """Maximum constraint-solver iterations per step."""
    solver_tolerance: float = bounded(1e-8, 0.0, 1.0)
    """Constraint-solver tolerance (MuJoCo ``option tolerance``)."""
    max_step_rotation: float = bounded(0.025, 0.0, math.inf, lo_open=True)
    """Largest rotation (rad) per physics step that ``timestep`` is trusted with, measured after each environment
    step on the fastest body: the largest segment angular speed (rad/s) and the largest axial joint speed over its
    segment length (1/s), times ``timestep`` (``BeamEnv.step_rate2``; the 2-norm of the whole qvel it replaced grew
    with N and added m/s to rad/s).  Beyond it the next environment step runs at ``timestep / r``, r the power of two
    that resolves twice that rate (``REFINE_MARGIN``: the rate can double before the next check), up to
    :data:`~beamloco.envs.beam_env.MAX_SUBSTEPS` (64; same control period; ``info["substeps"]`` = r), back to
    ``timestep`` once the motion calms down; motion too fast even for the finest ends the episode with a named
    warning.  Why: the integrators treat the Coriolis and centripetal forces of the jointed chain explicitly, which
    pumps energy into a fast-whipping beam: under bang-bang random actions a beam at 0.5-2 ms steps spun up in free
    flight to 6-36 kJ, while the converged motion (0.25 ms) stays below 240 J.  Under bang-bang the segments turn at
    up to ~450 rad/s (Hop, the turn-overs; the actuators' 20 ms response lets a joint reverse at ~80 rad/s, and a
    segment's rate adds those of the joints behind it), which 1 ms / 32 resolves; without the margin the turn-overs
    gained energy and yaw momentum until they diverged (tests/test_stability.py, docs/benchmarks.md#stability).
    Of the paper gaits only the jumps' landings and WallClimb's start refine (``info["substeps"]`` says when).
    ``math.inf`` disables refinement."""

    # --- episode, task, expectation ------------------------------------------------------------------------------
    episode_cycles: float = bounded(10.0, 0.0, 10000.0, lo_open=True)
    """Length of the paper-gait run and of an episode, in periods."""
    settle_cycles: float = bounded(1.0, 0.0, 10000.0)
    """Periods discarded at the start before steady-state measurements (displacement, efficiency) begin."""
    init_height: float = bounded(0.0, 0.0, 10.0)
    """Initial clearance of the beam's underside above the ground (m); > 0 drops it."""
    reset_noise_scale: float = bounded(1e-3, 0.0, 1.0)
    """Std of the uniform noise added to joint angles (rad) and position (m) at reset."""
    forward_reward_weight: float = bounded(1.0, -1e6, 1e6)
    """Weight of the forward-progress term (per m/s of centre-of-mass speed along +x)."""
    ctrl_cost_weight: float = bounded(1e-3, 0.0, 1e6)
    """Weight of the control cost (per squared normalised action)."""
    metric_groups: tuple[str, ...] = ()
    """Metric groups (or single metrics) of :data:`~beamloco.envs.modes.metrics.METRICS` the mode's outcome needs
    shown beyond those its setting brings (:func:`~beamloco.envs.modes.metrics.default_groups`): ``"leap"`` for a
    jump, ``"turn"`` for a turn, ``"rotation"`` for a turn-over.  ``run``, REPORT.md and results.json show
    :attr:`shown_metrics`; every metric is still measured (``RunResult.metrics``, ``beamloco run --all-metrics``)."""
    checks: tuple[Check, ...] = ()
    """The paper's expected outcome, checked by ``beamloco reproduce``: qualitative outcomes pass or fail the mode,
    paper figures (``Check.figure``) are measured beside the paper's value and never fail it."""
    paper_result: str = ""
    """The paper's result in words, for the report table."""
    notes: str = ""
    """The choices made where the paper gives no value, why, and what the outcome does when they change."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "disabled", disabled_ranges(self.disabled))  # normalised: a tuple of ranges
        object.__setattr__(self, "stiffened", disabled_ranges(self.stiffened, "stiffened"))
        self._fill_parts()
        check_fields(self)
        if self.shot is not None and not isinstance(self.shot, Shot):
            raise ValueError(f"shot={self.shot!r} must be a Shot or None")
        self._check_parts()
        self._check_dofs_and_pattern()
        self._check_segment()
        self._check_shape()
        if self.ring:
            self._check_ring()
        if self.coiled:
            self._check_coil()
        if self.medium in ("sand", "rft"):
            self._check_bed()
        if self.water is not None:
            self._check_water()
        self._check_ends()
        self._check_metrics()
        if self.kinematic_root != "tail":
            self._check_inner_root()
        if self.contact_timeconst < 2 * self.timestep:
            raise ValueError(
                f"timestep={self.timestep:g} s is too large for contact_timeconst={self.contact_timeconst:g} s: "
                f"need timestep <= contact_timeconst / 2 (MuJoCo would silently soften the contact to 2 * timestep)"
            )

    def _check_metrics(self) -> None:
        """``metric_groups`` and the checks name catalogued metrics (:data:`~beamloco.envs.modes.metrics.METRICS`)."""
        if isinstance(self.metric_groups, str):  # one group given bare
            object.__setattr__(self, "metric_groups", (self.metric_groups,))
        try:
            metrics.expand(self.metric_groups)
        except ValueError as err:
            raise ValueError(f"mode {self.name!r}: metric_groups={self.metric_groups!r}: {err}") from None
        for check in self.checks:
            if check.metric not in metrics.METRIC_GROUP:
                raise ValueError(f"mode {self.name!r}: a check on {check.metric!r}, which the runner does not "
                                 f"measure; metrics: {', '.join(metrics.METRIC_NAMES)}")

    @property
    def shown_metrics(self) -> tuple[str, ...]:
        """The metrics ``run``, REPORT.md and results.json show for this mode
        (:func:`~beamloco.envs.modes.metrics.shown_metrics`: its setting's groups, ``metric_groups``, its checks')."""
        return metrics.shown_metrics(self)

    def settle_for(self, cycles: float) -> float:
        """Periods a run of ``cycles`` discards before its steady-state metrics: ``settle_cycles``, shortened where
        the run is shorter than settling plus one steady cycle, so that its last cycle (the whole run, under one
        cycle) is measured.  The run then says so (``steady_cycles`` < 1 or settling shortened)."""
        return min(self.settle_cycles, max(cycles - 1.0, 0.0))

    def _fill_parts(self) -> None:
        """The configs the medium and the contact need, at their defaults where the spec gives none."""
        for part in parts_needed(self.medium, self.contact):
            if getattr(self, part) is None:
                object.__setattr__(self, part, PARTS[part]())

    def _check_parts(self) -> None:
        """Each nested config is of its type, and present only where the mode has the part."""
        for part, cls in PARTS.items():
            value = getattr(self, part)
            if value is not None and not isinstance(value, cls):
                raise ValueError(f"{part}={value!r} must be a {cls.__name__} or None")
        used = parts_allowed(self.medium, self.contact)
        for part in OPTIONAL_PARTS:
            if getattr(self, part) is not None and part not in used:
                which = f"contact={self.contact!r}" if part == "feet" else f"medium={self.medium!r}"
                raise ValueError(f"{part}= is {PART_WHAT[part]}: mode {self.name!r} has {which}")
        if self.medium != "ground" and self.contact != "body":
            raise ValueError(f"medium={self.medium!r} needs contact='body' (edge contact is a floor's), got {self.contact!r}")
        if self.medium != "ground" and self.sled is not None:
            raise ValueError(f"medium={self.medium!r} supports a single beam, not a sled")
        if self.structure is not None and (self.medium != "ground" or self.contact != "body"):
            raise ValueError("walls, a pillar or a pipe (structure) need medium='ground' and contact='body'")
        t = self.terrain
        if t is not None and t.wire_radius is not None and not self.wire_coil and (
                t.wire_height - t.wire_radius < self.height):
            raise ValueError(f"a wire of wire_radius={t.wire_radius:g} m at wire_height={t.wire_height:g} m reaches "
                             f"below the top of the beam lying under it (height={self.height:g} m): raise the wire")
        if self.sled is not None:
            n_max = _field_range("n_segments")[1]
            if self.beam2_segments > n_max:
                raise ValueError(
                    f"beam2_length={self.sled.beam2_length:g} m makes a second beam of {self.beam2_segments} segments "
                    f"of the first beam's {self.segment_length:g} m; at most n_segments = {n_max:g}: a shorter second "
                    "beam or fewer segments"
                )
            if self.sled.beam2_spacing <= self.width:
                raise ValueError(f"beam2_spacing={self.sled.beam2_spacing:g} m must exceed width={self.width:g} m "
                                 "(the beams would overlap)")
            if self.rest_curvature_yaw != 0.0 or self.contact != "body":
                raise ValueError("a sled's second beam needs a straight beam (rest_curvature_yaw = 0) and "
                                 f"contact='body', got rest_curvature_yaw={self.rest_curvature_yaw:g}, "
                                 f"contact={self.contact!r}")

    def _check_inner_root(self) -> None:
        """A beam rooted in its middle: a ring's standing pose and a tilted start are set on segment 0 as the root,
        so those stay rooted at the tail (a coil's start is placed from the tail segment's pose, whatever the root)."""
        why = "a ring" if self.ring else f"init_tilt={self.init_tilt:g}" if self.init_tilt != 0.0 else ""
        if why:
            raise ValueError(f"kinematic_root={self.kinematic_root!r}: this spec has {why}, whose start is posed on "
                             f"segment 0 as the root: use kinematic_root='tail'")

    def _check_dofs_and_pattern(self) -> None:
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
        for field in ("disabled", "stiffened"):
            for s0, s1 in getattr(self, field):
                if not any(s0 <= k / self.n_segments <= s1 for k in range(1, self.n_segments)):
                    raise ValueError(
                        f"{field} range ({s0:g}, {s1:g}) holds no joint at n_segments={self.n_segments} (joints at "
                        f"s/L = k/{self.n_segments}): widen it or use more segments"
                    )

    def _check_segment(self) -> None:
        """A segment MuJoCo can build: mass and inertia above what its compiler accepts (mjMINVAL = 1e-15, with a
        margin for the lighter bodies hung on a segment, such as the edge feet), its box no flatter than double
        precision resolves (an inertia A + B >= C decided by rounding)."""
        ds, h, w = self.segment_length, self.height, self.width
        mass = self.density * ds * h * w
        inertia = mass * min(h * h + w * w, ds * ds + h * h, ds * ds + w * w) / 12.0
        sizes = f"length={self.length:g} m / n_segments={self.n_segments}, height={h:g} m, width={w:g} m"
        if not (mass >= MIN_SEGMENT_MASS and inertia >= MIN_SEGMENT_INERTIA):
            raise ValueError(
                f"a segment of {sizes} at density={self.density:g} kg/m^3 has mass {mass:.3g} kg and smallest inertia "
                f"{inertia:.3g} kg m^2: MuJoCo needs at least {MIN_SEGMENT_MASS:g} kg and {MIN_SEGMENT_INERTIA:g} "
                "kg m^2 (a larger or denser beam, or fewer segments)"
            )
        if min(ds, h, w) < MIN_SEGMENT_ASPECT * max(ds, h, w):
            raise ValueError(f"a segment of {sizes} is flatter than {MIN_SEGMENT_ASPECT:g} (smallest side over "
                             "largest): its inertia is below double precision's resolution")
        # the reset noise (rad on a hinge, m on a slide) bends the start shape: a surface strain of noise * (h / 2) / ds
        # (noise / ds axially).  Beyond the material's strain limit the boxes of a thick section overlap many
        # neighbours at reset (10260 contacts for height=6.7 m on 80 segments: MuJoCo's solver ran out of memory)
        lever = max(h, w) / 2 if not self.ring else 0.0  # a ring's joints get no noise
        if "axial" in self.dofs:
            lever = max(lever, 1.0)
        if self.reset_noise_scale * lever / ds > self.strain_limit:
            raise ValueError(
                f"reset_noise_scale={self.reset_noise_scale:g} bends a segment of {sizes} to a surface strain of "
                f"{self.reset_noise_scale * lever / ds:.3g} at reset, beyond strain_limit={self.strain_limit:g}: "
                "less noise, a thinner section or longer segments"
            )

    def _check_shape(self) -> None:
        """The start shape and pose: tilt, rest curvature, walls wider than the beam."""
        if self.init_tilt != 0.0 and (self.rest_curvature_yaw != 0.0 or self.sled is not None):
            raise ValueError("init_tilt needs a single straight beam (no rest_curvature_yaw, no sled)")
        walls = self.structure.walls_gap if self.structure is not None else None
        if walls is not None and walls <= self.height:
            raise ValueError(
                f"walls_gap={walls:g} m is not wider than the beam's thickness height={self.height:g} m: "
                "the beam would not fit between the walls"
            )
        if abs(self.rest_curvature_yaw) * self.length >= 2 * math.pi:
            raise ValueError(
                f"rest_curvature_yaw={self.rest_curvature_yaw:g} 1/m bends the beam of length={self.length:g} m by "
                f"{abs(self.rest_curvature_yaw) * self.length:.3g} rad; it must stay below 2 pi (= a closed ring)"
            )

    def _check_ends(self) -> None:
        """An end region with its own friction must hold a segment, on each beam."""
        if self.tail_friction is None and self.head_friction is None:
            return
        beams = [(self.n_segments, f"n_segments={self.n_segments}")]
        if self.sled is not None:
            beams.append((self.beam2_segments, f"the second beam's {self.beam2_segments} segments "
                                               f"(beam2_length={self.sled.beam2_length:g} m)"))
        for n, beam in beams:
            if end_segments(n, self.end_fraction) == 0:
                raise ValueError(
                    f"end_fraction={self.end_fraction:g} covers no segment at {beam}: an end region holds the"
                    f" segments whose centre lies within it, the first at s = {0.5 / n:g} of the beam's length; use"
                    f" end_fraction > {0.5 / n:g} or more segments"
                )

    def _check_water(self) -> None:
        w = self.water
        if w.immersion == "surface" and self.density >= w.fluid_density:
            raise ValueError(
                f"immersion='surface' needs density < fluid_density to float, got density={self.density:g} >= "
                f"fluid_density={w.fluid_density:g} kg/m^3 (the paper's half immersion: density = fluid_density / 2)"
            )

    def _check_bed(self) -> None:
        """The sand bed resolves the beam and holds it: grains smaller than the section, room around the beam."""
        b = self.sand
        if b.largest_grain >= min(self.height, self.width):
            raise ValueError(
                f"grain_radius={b.grain_radius:g} m is larger than the beam's section ({self.height:g} x "
                f"{self.width:g} m): the grains would not resolve it"
            )
        if b.bed_length <= self.length + 4 * b.grain_radius or b.bed_width <= self.width + 4 * b.grain_radius:
            raise ValueError(
                f"bed_length={b.bed_length:g} m x bed_width={b.bed_width:g} m is an empty bed around the "
                f"{self.length:g} m x {self.width:g} m beam: it needs more than two grain diameters on each side"
            )
        if self.medium == "sand" and b.bed_below < 2.1 * b.largest_grain:
            raise ValueError(
                f"bed_below={b.bed_below:g} m holds no grain layer under the beam: grains of radius up to "
                f"{b.largest_grain:g} m need bed_below >= {2.1 * b.largest_grain:.3g} m"
            )
        if abs(b.bed_center_x) + self.length / 2 + 2 * b.grain_radius > b.bed_length / 2:
            raise ValueError(f"bed_center_x={b.bed_center_x:g} m puts the beam outside its {b.bed_length:g} m bed")
        if self.medium == "rft" and self.integrator != "implicitfast":
            raise ValueError(
                f"medium='rft' needs integrator='implicitfast' (its granular dampers must be integrated implicitly; "
                f"'discrete' fails to solve them, 'Euler' would be explicit), got integrator={self.integrator!r}"
            )

    @property
    def coiled(self) -> bool:
        """True where the beam starts coiled: round a pillar or in a pipe (the vertical axis), or round a horizontal
        wire where its pattern is the helical wave (a helix rolling on the wire; another pattern meets the wire as an
        obstacle above the floor)."""
        return (self.structure is not None and self.structure.coiled) or self.wire_coil

    @property
    def wire_coil(self) -> bool:
        """True where the beam starts coiled round the terrain's wire (a wire and the helical wave)."""
        return (self.terrain is not None and self.terrain.wire_radius is not None
                and isinstance(self.pattern, HelixWave))

    def _check_coil(self) -> None:
        st = self.structure
        if self.sled is not None or self.ring:
            raise ValueError("a coiled start (a pillar, a pipe, a wire with the helical wave) needs a single open "
                             "beam (no sled, no ring)")
        if self.init_tilt != 0.0 or self.rest_curvature_yaw != 0.0:
            raise ValueError("a coiled start (pillar, pipe, wire) sets the start pose itself: init_tilt and "
                             "rest_curvature_yaw must be 0")
        if not isinstance(self.pattern, HelixWave) or not {"pitch", "yaw"} <= set(self.dofs):
            raise ValueError("a pillar or a pipe needs the helical wave (pattern HelixWave, dofs pitch and yaw): "
                             "the beam starts coiled in its helix")
        if self.wire_coil and self.init_height != 0.0:
            raise ValueError(f"init_height={self.init_height:g} m: a beam coiled round a wire starts with its helix "
                             "on the wire's axis (wire_height sets how high); init_height must be 0")
        if self.ramp_cycles != 0.0:
            raise ValueError(f"ramp_cycles={self.ramp_cycles:g}: a beam that starts coiled round a pillar or a "
                             "wire, or in a pipe, must start in its helix, not straighten into a ramp "
                             "(use ramp_cycles=0)")
        half_diagonal = 0.5 * math.hypot(self.height, self.width)
        if st is not None and st.pipe_radius is not None and st.pipe_radius <= half_diagonal:
            raise ValueError(
                f"pipe_radius={st.pipe_radius:g} m is narrower than the beam: its height={self.height:g} x "
                f"width={self.width:g} m section needs more than its half diagonal, {half_diagonal:.4g} m"
            )

    def _check_ring(self) -> None:
        """A ring must be buildable: one beam on a floor, body contact, a periodic pattern, no overlapping boxes."""
        if self.contact != "body" or self.medium != "ground" or self.sled is not None:
            raise ValueError("ring=True needs contact='body', medium='ground' and a single beam (no sled)")
        if self.rest_curvature_yaw != 0.0 or self.init_tilt != 0.0 or self.structure is not None:
            raise ValueError("ring=True is its own rest shape: rest_curvature_yaw, init_tilt and walls must be unset")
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
    def filming(self) -> Shot:
        """The :attr:`shot`, or the one derived from the spec: a climb (walls, a pillar, a pipe) from the side,
        nearly level, world-anchored so that the climb shows as the beam moving up the frame, with a height ruler; an
        in-plane mode (the ``yaw`` DOF) tracked from higher up, so the body's shape shows; any other tracked from
        the side and above.  Tracked views draw the trail and a ground scale."""
        if self.shot is not None:
            return self.shot
        if self.structure is not None:
            return Shot(framing="fixed", elevation=math.radians(-8.0), trail=False, ground_scale=False,
                        height_scale=True)
        return Shot(elevation=math.radians(-50.0 if "yaw" in self.dofs else -25.0))

    @property
    def joints_per_dof(self) -> int:
        """Joints of each DOF: N - 1 along an open beam, N round a ring (the closing joint)."""
        return self.n_segments if self.ring else self.n_segments - 1

    @property
    def beam2_segments(self) -> int | None:
        """Segments of the second (sled) beam: its length in the first beam's segment length, rounded (at least 4);
        None for a single beam."""
        if self.sled is None:
            return None
        return max(4, int(round(self.n_segments * self.sled.beam2_length / self.length)))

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


MODES: dict[str, ModeSpec] = {}


def family(doc: str, **base: Any) -> Callable[..., ModeSpec]:
    """The base-spec helper of a mode family: ``make(**fields)`` builds one of its modes from the settings the
    family shares (``base``, copied: no shared mutable default) and the mode's own ``fields``, which win.  ``doc``
    says what the family shares."""
    shared = dict(base)

    def make(**fields: Any) -> ModeSpec:
        return ModeSpec(**{**shared, **fields})

    make.__doc__ = doc
    return make


def add(spec: ModeSpec) -> None:
    if spec.name in MODES:
        raise ValueError(f"mode {spec.name!r} is registered twice")
    MODES[spec.name] = spec


BENCH: dict[str, BenchMode] = {}
"""Each mode's benchmark choices, registered by its family module beside its spec (:func:`add_bench`); a mode
without an entry is benchmarked on generic choices (:func:`bench_mode`)."""


def add_bench(**entries: BenchMode) -> None:
    """Register the benchmark choices of modes by name (each mode registered first, by :func:`add`)."""
    for name, entry in entries.items():
        if name not in MODES or name in BENCH:
            raise ValueError(f"bench entry {name!r}: {'no such mode' if name not in MODES else 'registered twice'}")
        BENCH[name] = entry


def bench_mode(name: str) -> BenchMode:
    """The benchmark choices of mode ``name``: its entry beside its spec (:data:`beamloco.envs.modes.spec.BENCH`),
    else defaults whose key metric is the metric of the spec's first quantitative check (``~``), else of its last
    check, else ``efficiency``."""
    if name in BENCH:
        return BENCH[name]
    checks = MODES[name].checks
    approx = [c for c in checks if c.op == "~"]
    metric = approx[0].metric if approx else (checks[-1].metric if checks else "efficiency")
    return BenchMode(metric=metric, note=f"`{metric}` of the mode's paper-gait run (generic choice: its checks)")


def run_cycles(name: str) -> float:
    """Gait periods per benchmark run of mode ``name``."""
    spec, bm = MODES[name], bench_mode(name)
    if bm.cycles is not None:
        return bm.cycles
    return min(spec.episode_cycles, spec.settle_cycles + 2.0)


FIXED = ("name", "figure", "description", "shot", "pattern", "metric_groups", "checks", "paper_result", "notes")
"""ModeSpec fields that are the mode's identity and expectation, not settings: no override."""
EDGE_ONLY = {"poisson": "Poisson's ratio acts on the ground through the edge contact (contact='edges')",
             "self_friction": "beam-on-beam friction of the edge contact's boxes (contact='edges')"}
"""Top-level settings that act only where ``contact="edges"``: overriding them elsewhere is refused."""
NESTED_KEYS: dict[str, str] = {f.name: part for part, cls in PARTS.items() for f in dataclasses.fields(cls)}
"""Flat keyword -> the nested config (ModeSpec field) that holds it."""


def _pattern_fields(pattern: Any) -> set[str]:
    return {f.name for f in dataclasses.fields(pattern)} if dataclasses.is_dataclass(pattern) else set()


def _spec_keys() -> set[str]:
    return {f.name for f in dataclasses.fields(ModeSpec)} - set(FIXED) - set(PARTS)


def override_keys(name: str) -> list[str]:
    """Every flat keyword :func:`make_spec` accepts for mode ``name``: its settings, the fields of the nested
    configs it has (and of those a ``medium`` / ``contact`` override brings), its pattern's fields."""
    base = MODES[name]
    keys = [k for k in (f.name for f in dataclasses.fields(ModeSpec)) if k in _spec_keys()
            and (k not in EDGE_ONLY or base.contact == "edges")]
    keys += [k for k, part in NESTED_KEYS.items() if getattr(base, part) is not None]
    keys += sorted(_pattern_fields(base.pattern) - {"height", "length"})
    return keys


def modes_with(part: str) -> list[str]:
    """The registered modes that have the nested config ``part`` or may take it (a terrain: every ground mode)."""
    return [n for n, s in MODES.items()
            if getattr(s, part) is not None or part in MEDIUM_OPTIONS.get(s.medium, ())]


def _refuse_edge_only(base: ModeSpec, spec_over: dict) -> None:
    """A ValueError for a top-level setting that acts only through the edge contact, on a mode without it."""
    contact = spec_over.get("contact", base.contact)
    for key, why in EDGE_ONLY.items():
        if key in spec_over and contact != "edges":
            edges = [n for n, s in MODES.items() if s.contact == "edges"]
            raise ValueError(f"{key}={spec_over[key]!r} does not apply to mode {base.name!r} (contact="
                             f"{contact!r}): {why}; modes that take it: {', '.join(edges)}")


def _normalise(spec_over: dict) -> dict:
    """Overrides given as floats, lists or strings where the field takes ints or tuples (command lines, JSON)."""
    for key in ("n_segments", "frame_skip", "solver_iterations", "bed_seed", "pipe_pieces"):
        if key in spec_over and isinstance(spec_over[key], float) and float(spec_over[key]).is_integer():
            spec_over[key] = int(spec_over[key])
    if "fluid_coef" in spec_over and isinstance(spec_over["fluid_coef"], list):
        spec_over["fluid_coef"] = tuple(spec_over["fluid_coef"])
    if "dofs" in spec_over and isinstance(spec_over["dofs"], (list, str)):
        d = spec_over["dofs"]
        spec_over["dofs"] = tuple(d.split(",")) if isinstance(d, str) else tuple(d)
    return spec_over


def _parts(base: ModeSpec, spec_over: dict, nested_over: dict) -> dict[str, Any]:
    """The nested configs of the overridden spec, with ``nested_over`` applied.  A ``medium`` or ``contact``
    override drops the parts the new one does not use and brings the ones it needs (at their defaults unless
    overridden too); an override of a part the mode does not have is refused, naming the modes that have it."""
    medium = spec_over.get("medium", base.medium)
    contact = spec_over.get("contact", base.contact)
    uses = set(parts_allowed(medium, contact)) | {p for p in ("structure", "sled") if getattr(base, p) is not None}
    out: dict[str, Any] = {p: None for p in OPTIONAL_PARTS if p not in uses}
    by_part: dict[str, dict] = {}
    for key, value in _normalise(dict(nested_over)).items():
        by_part.setdefault(NESTED_KEYS[key], {})[key] = value
    for part, kv in by_part.items():
        if part not in uses:
            key = next(iter(kv))
            raise ValueError(
                f"{key}={kv[key]!r} does not apply to mode {base.name!r}: it sets {PART_WHAT[part]}, which "
                f"{base.name} does not have; modes that take it: {', '.join(modes_with(part)) or 'none'}"
            )
        out[part] = dataclasses.replace(getattr(base, part) or PARTS[part](), **kv)
    return out


def make_spec(name: str | ModeSpec, **overrides: Any) -> ModeSpec:
    """The registered spec ``name`` with flat overrides applied and validated.

    Keys are :class:`ModeSpec` settings, fields of the nested configs the mode has (``fluid_density`` sets
    ``spec.water.fluid_density``, ...), or fields of the mode's pattern (e.g. ``amplitude``, ``n_waves``,
    ``theta_tail``).  A key that does not act on the mode is refused with a ValueError naming the modes it acts on.
    Geometry the pattern depends on (``height``, ``length``) follows the beam.  A pattern override that brings in a
    mean axial strain (``alpha < 1``) adds the ``axial`` DOF unless ``dofs`` is given too, so
    ``make_spec("Slither", alpha=0.5)`` is the differentially excited beam, not a beam bent without its extension.
    """
    if isinstance(name, ModeSpec):
        base = name
    else:
        if name not in MODES:
            raise ValueError(f"unknown mode {name!r}; registered modes: {', '.join(MODES)}")
        base = MODES[name]
    pattern_keys = _pattern_fields(base.pattern) - {"height", "length"}
    spec_over = _normalise({k: v for k, v in overrides.items() if k in _spec_keys()})
    nested_over = {k: v for k, v in overrides.items() if k in NESTED_KEYS}
    pat_over = {k: v for k, v in overrides.items() if k in pattern_keys and k not in spec_over}
    unknown = sorted(set(overrides) - set(spec_over) - set(nested_over) - set(pat_over))
    if unknown:
        raise ValueError(
            f"unknown parameter(s) {unknown} for mode {base.name!r}; allowed: {', '.join(override_keys(base.name))}"
        )
    pattern = base.pattern
    if pattern is not None:
        geo = {k: spec_over.get(k, getattr(base, k)) for k in ("height", "length") if k in _pattern_fields(pattern)}
        pattern = dataclasses.replace(pattern, **geo, **pat_over)
        axial = getattr(pattern, "axial_amplitude", None)
        dofs = tuple(spec_over.get("dofs", base.dofs))
        if "dofs" not in spec_over and axial is not None and axial() > 0.0 and "axial" not in dofs:
            spec_over["dofs"] = dofs + ("axial",)
    _refuse_edge_only(base, spec_over)
    return dataclasses.replace(base, **spec_over, **_parts(base, spec_over, nested_over), pattern=pattern)


def setting(spec: ModeSpec, key: str) -> Any:
    """The value of flat keyword ``key`` (one of :func:`override_keys`) in ``spec``: a setting, a nested config's
    field or a pattern field."""
    if key in NESTED_KEYS:
        part = getattr(spec, NESTED_KEYS[key])
        if part is None:
            raise ValueError(f"mode {spec.name!r} has no {PART_WHAT[NESTED_KEYS[key]]} ({key})")
        return getattr(part, key)
    return getattr(spec, key) if key in _spec_keys() else getattr(spec.pattern, key)
