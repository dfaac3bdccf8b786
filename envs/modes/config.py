"""The nested parts of a mode's configuration: what only some modes have (a medium, a structure, a sled, edge feet).

A :class:`~beamloco.envs.modes.spec.ModeSpec` holds one of these configs for each part it has and ``None`` for the
rest, so a setting of a part lives in that part's config, its unit and range beside it (:func:`bounded`), and a
mode without the part has no such setting: ``gymnasium.make("beamloco/Crawl-v0", fluid_density=500)`` is refused
(:func:`beamloco.envs.modes.spec.make_spec`) instead of ignored.  The flat keywords of ``gymnasium.make`` are the
configs' field names, unique across all of them and the spec.

All quantities are SI (m, kg, s, Pa, rad) unless a field says otherwise.  Imports no MuJoCo.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from beamloco.actuation import check_range


def bounded(default: Any, lo: float, hi: float, *, lo_open: bool = False, hi_open: bool = False,
            integer: bool = False) -> Any:
    """A dataclass field whose value (unless None) must lie in ``[lo, hi]`` (``lo_open`` / ``hi_open``: the bound
    excluded), and be an ``int`` if ``integer``: the range sits beside the field and :func:`check_fields` checks
    it."""
    return dataclasses.field(default=default, metadata={"range": (lo, hi, lo_open, hi_open), "integer": integer})


def choice(default: str, *choices: str) -> Any:
    """A dataclass field that must be one of ``choices``."""
    return dataclasses.field(default=default, metadata={"choices": choices})


def flag(default: bool) -> Any:
    """A dataclass field that must be True or False."""
    return dataclasses.field(default=default, metadata={"boolean": True})


def check_fields(obj: Any) -> None:
    """Check every :func:`bounded` / :func:`choice` / :func:`flag` field of the dataclass ``obj``: a ValueError naming
    the field and its value otherwise."""
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        meta = f.metadata
        if value is None and "range" in meta:
            continue
        if meta.get("integer") and (not isinstance(value, int) or isinstance(value, bool)):
            raise ValueError(f"{f.name}={value!r} must be an integer")
        if "range" in meta:
            check_range(f.name, value, *meta["range"])
        if "choices" in meta and value not in meta["choices"]:
            raise ValueError(f"{f.name}={value!r} must be one of {meta['choices']}")
        if meta.get("boolean") and not isinstance(value, bool):
            raise ValueError(f"{f.name}={value!r} must be True or False")


@dataclasses.dataclass(frozen=True, kw_only=True)
class WaterConfig:
    """The water of ``medium="water"`` (Fig 10a): MuJoCo's ellipsoid fluid model on one massless slice per segment,
    the beam neutrally buoyant in deep water or floating at the surface."""

    fluid_density: float = bounded(998.0, 0.0, 1e5, lo_open=True)
    """Fluid density (kg/m^3); water at 20 C."""
    fluid_viscosity: float = bounded(0.89e-3, 0.0, 1e3)
    """MuJoCo ``option viscosity`` (Pa s).  The engine's Stokes term is ``6 pi r beta v`` with no density factor, so
    it takes the dynamic viscosity: 0.89e-3 Pa s for water at 25 C (its manual's "0.89e-4 m^2/s kinematic" would be
    100x water's 0.89e-6 m^2/s).  At Re ~ 1e5 this term is negligible beside the quadratic ones."""
    fluid_coef: tuple[float, float, float, float, float] = (0.5, 0.25, 1.5, 1.0, 1.0)
    """MuJoCo ``fluidcoef`` of every slice (blunt drag, slender drag, angular drag, Kutta lift, Magnus lift;
    MuJoCo's defaults), dimensionless."""
    fluid_shape: str = choice("slice", "slice", "box")
    """``"slice"``: MuJoCo's ellipsoid model on one slice geom per segment (``fluid_slice``); ``"box"``: MuJoCo's
    inertia model on each segment's equivalent inertia box (the box itself), for comparison."""
    fluid_slice: float = bounded(0.4, 0.0, 10.0, lo_open=True)
    """Lateral semi-axis of each segment's fluid ellipsoid as a fraction of its half length ``ds / 2`` (its other
    semi-axes are ``ds / 2`` along the beam and ``h / 2`` vertically).  The ellipsoid model treats every geom as an
    isolated body, so a slice must keep one aspect ratio whatever N is, or the forces per unit length change with
    the segmentation (``beamloco study swim-fluid``)."""
    immersion: str = choice("submerged", "submerged", "surface")
    """``"submerged"``: the beam is neutrally buoyant in deep water (buoyancy = weight, through MuJoCo's gravity
    compensation; no free surface).  ``"surface"``: it floats at the free surface z = 0 under a depth-dependent
    buoyancy ``rho_f g A ds phi(z)`` per segment (``phi`` = immersed fraction of the section), its fluid
    coefficients scaled by ``phi``, with heave damping (``heave_damping``); needs ``density < fluid_density`` (the
    paper's half immersion: ``density = fluid_density / 2``)."""
    heave_damping: float = bounded(1.0, 0.0, 100.0)
    """``immersion="surface"``: damping ratio of each segment's heave on its buoyancy spring (1 = critical),
    standing for the wave radiation the fluid model lacks."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "fluid_coef", tuple(float(c) for c in self.fluid_coef))
        check_fields(self)
        if len(self.fluid_coef) != 5 or not all(math.isfinite(c) and c >= 0 for c in self.fluid_coef):
            raise ValueError(f"fluid_coef={self.fluid_coef!r} must be 5 finite non-negative numbers (MuJoCo fluidcoef)")
        if self.immersion == "surface" and self.fluid_shape != "slice":
            raise ValueError("immersion='surface' scales the slices' fluid coefficients: it needs fluid_shape='slice'")


@dataclasses.dataclass(frozen=True, kw_only=True)
class SandConfig:
    """The sand bed of ``medium="sand"`` (free spherical grains in MuJoCo contact, Fig 10b) and ``medium="rft"``
    (the same bed as granular resistive forces): its grains and its extent."""

    grain_radius: float = bounded(0.02, 0.0, 1.0, lo_open=True)
    """Radius of the free spherical grains (m); the paper's DEM used ~2 cm "to save computational cost".  Must be
    smaller than the beam's section."""
    grain_size_spread: float = bounded(0.1, 0.0, 0.5)
    """Grain radii are uniform in ``grain_radius (1 +- grain_size_spread)`` (the paper: "radius ~2 cm"); a
    monodisperse bed crystallises.  Dimensionless."""
    grain_density: float = bounded(2500.0, 0.0, 1e5, lo_open=True)
    """Grain density (kg/m^3); the paper gives none: glass, as the beads of the sand-swimming experiments the paper
    cites (Maladen et al. 2009)."""
    grain_friction: float = bounded(0.3, 0.0, 10.0)
    """Friction of every grain contact (grain-grain, grain-beam), the paper's 0.3."""
    burial_depth: float = bounded(0.05, 0.0, 10.0)
    """Sand over the beam's top face (m); the paper: "buried ... at the depth of about its height (h)"."""
    bed_below: float = bounded(0.05, 0.0, 10.0)
    """Sand under the beam's bottom face, down to the floor of the bed (m): one layer of the largest grains (``sand``
    needs at least ``2.1 grain_radius (1 + grain_size_spread)``)."""
    bed_length: float = bounded(3.1, 0.0, 100.0, lo_open=True)
    """Inner length of the bed along the beam's axis (m): the region the beam sweeps in an episode plus a margin
    (``beamloco study sand-bed``)."""
    bed_width: float = bounded(1.1, 0.0, 100.0, lo_open=True)
    """Inner width of the bed across the beam (m): the widest affordable bed of 2 cm grains; narrower beds swim
    faster (the walls), ``beamloco study sand-bed``."""
    bed_center_x: float = bounded(-0.4, -100.0, 100.0)
    """x of the bed's centre (m); the beam (centred at 0) swims toward its tail, -x."""
    bed_seed: int = bounded(0, -2**63, 2**63 - 1, integer=True)
    """``medium="sand"``: seed of the grains' initial lattice jitter (a different seed settles a different bed)."""

    def __post_init__(self) -> None:
        check_fields(self)

    @property
    def largest_grain(self) -> float:
        """Radius (m) of the largest grain, ``grain_radius (1 + grain_size_spread)``."""
        return self.grain_radius * (1 + self.grain_size_spread)


@dataclasses.dataclass(frozen=True, kw_only=True)
class RFTConfig:
    """``medium="rft"``: granular resistive force theory (:mod:`beamloco.laws.rft`, Maladen et al. 2009's form) on
    each segment in the bed of :class:`SandConfig`, instead of grains."""

    rft_packing: float = bounded(0.6, 0.0, 1.0, lo_open=True, hi_open=True)
    """Solid fraction of the sand in the RFT force scale (the settled DEM bed's, ``beamloco study sand-bed``)."""
    rft_v_eps: float = bounded(0.01, 1e-6, 10.0)
    """Speed (m/s) below which the RFT force fades to zero (regularisation of the rate-independent law; the gait's
    segments move at ~0.3 m/s)."""

    def __post_init__(self) -> None:
        check_fields(self)


@dataclasses.dataclass(frozen=True, kw_only=True)
class StructureConfig:
    """A structure the beam climbs (Figs 7d, 8c): two parallel walls, a pillar or a pipe, exactly one of them."""

    walls_gap: float | None = bounded(None, 0.0, 10.0, lo_open=True)
    """Distance (m) between the faces of two parallel vertical walls standing either side of the tail end, normal
    to the world x axis (the plane of a pitch-plane wave of an upright beam, so its crests press on them); None =
    no walls.  Must exceed ``height``, the beam's thickness across the gap."""
    pillar_radius: float | None = bounded(None, 0.0, 10.0, lo_open=True)
    """Radius (m) of a vertical pillar standing on the floor at x = y = 0 (Fig 8c); the beam starts coiled round it
    (see :func:`beamloco.envs.helix.coiled_start`).  None = no pillar."""
    pipe_radius: float | None = bounded(None, 0.0, 10.0, lo_open=True)
    """Inner radius (m) of a vertical pipe standing on the floor round x = y = 0 (Fig 8c), built of ``pipe_pieces``
    flat boxes (a pipe is concave, which a single convex geom cannot be): the radius of the circle inscribed in
    their inner faces.  The beam starts coiled inside it.  None = no pipe."""
    wall_friction: float = bounded(0.8, 0.0, 10.0)
    """Coulomb friction of the beam on the walls, the pillar or the pipe (their geom priority makes theirs the one
    that acts)."""
    head_down: bool = flag(False)
    """A coiled start (pillar or pipe) with the head at the bottom and the tail at the top (False: tail at the
    bottom)."""
    pipe_pieces: int = bounded(32, 6, 100000, integer=True)
    """Number of flat boxes round the pipe's circumference (>= 6: a polygon close to the circle)."""

    def __post_init__(self) -> None:
        check_fields(self)
        given = [k for k in ("walls_gap", "pillar_radius", "pipe_radius") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(f"walls (walls_gap), a pillar (pillar_radius) and a pipe (pipe_radius) exclude each other: "
                             f"a structure is exactly one of them, got {given or 'none'}")

    @property
    def coiled(self) -> bool:
        """True for a pillar or a pipe: the beam starts coiled round the vertical axis."""
        return self.walls_gap is None


@dataclasses.dataclass(frozen=True, kw_only=True)
class TerrainConfig:
    """What lies on a flat floor besides the beam (the paper's Section 4): uneven ground, a block to go over, a
    crevice to go through, a horizontal wire; any of them, each absent while its defining field is None.  Any mode
    on ``medium="ground"`` can take it (``gymnasium.make("beamloco/Slither-v0", rough_rms=0.01)``).

    Positions are in the world frame of the beam's start: the beam lies along +x from its tail at x = -L / 2 to its
    head at x = L / 2, centred on y = 0, on the floor at z = 0.  Built by :mod:`beamloco.envs.terrain` (static geoms
    that collide with the beam as the floor does: the beam's friction acts, theirs is 0)."""

    rough_rms: float | None = bounded(None, 0.0, 1.0)
    """RMS height (m) of uneven ground round the start: a Gaussian random surface (a MuJoCo height field) over a
    square of side ``rough_extent``, this RMS inside its border's taper; None or 0 = flat (no height field is
    built)."""
    rough_correlation: float = bounded(0.1, 1e-3, 10.0)
    """Correlation length (m) of the uneven ground: the heights' autocorrelation is exp(-r^2 / l^2), so bumps are
    about this wide."""
    rough_extent: float = bounded(6.0, 0.01, 100.0)
    """Side (m) of the square of uneven ground, centred on the beam's start; the heights taper to the floor over
    two correlation lengths at its border, so a beam that leaves it steps onto the floor, not off a cliff."""
    rough_seed: int = bounded(0, 0, 2**31 - 1, integer=True)
    """Seed of the uneven ground's heights (the same seed, the same ground; independent of the episode's seed)."""
    block_height: float | None = bounded(None, 0.0, 10.0, lo_open=True)
    """Height (m) of a block standing on the floor across the path, to go over; None = no block."""
    block_distance: float = bounded(0.2, -100.0, 100.0)
    """Distance (m) along x from the beam's end to the block's near face: positive ahead of the head (x > L / 2),
    negative behind the tail (x < -L / 2, for a mode that moves backward)."""
    block_depth: float = bounded(0.1, 0.0, 100.0, lo_open=True)
    """Extent (m) of the block along x, the direction of travel."""
    block_width: float = bounded(2.0, 0.0, 100.0, lo_open=True)
    """Extent (m) of the block along y, centred on the beam's axis."""
    crevice_clearance: float | None = bounded(None, 0.0, 10.0, lo_open=True)
    """Height (m) of a ceiling's underside over the floor, making a crevice open at both ends (a slab held in
    place, with nothing under it but the floor); None = no crevice."""
    crevice_distance: float = bounded(0.2, -100.0, 100.0)
    """Distance (m) along x from the beam's end to the crevice's mouth, signed as ``block_distance``."""
    crevice_length: float = bounded(1.0, 0.0, 100.0, lo_open=True)
    """Length (m) of the crevice along x."""
    crevice_width: float = bounded(1.0, 0.0, 100.0, lo_open=True)
    """Width (m) of the crevice's ceiling along y, centred on the beam's axis."""
    wire_radius: float | None = bounded(None, 0.0, 10.0, lo_open=True)
    """Radius (m) of a horizontal wire or branch along x (a cylinder through y = 0); None = no wire."""
    wire_height: float = bounded(0.3, 0.0, 100.0)
    """Height (m) of the wire's axis over the floor; it must clear the floor (``wire_height > wire_radius``)."""
    wire_length: float = bounded(4.0, 0.0, 1000.0, lo_open=True)
    """Length (m) of the wire, centred on x = 0."""

    def __post_init__(self) -> None:
        check_fields(self)
        if self.wire_radius is not None and self.wire_height <= self.wire_radius:
            raise ValueError(f"wire_height={self.wire_height:g} m must exceed wire_radius={self.wire_radius:g} m "
                             "(the wire would cut into the floor)")
        if self.rough and self.rough_extent < 4 * self.rough_correlation:
            raise ValueError(f"rough_extent={self.rough_extent:g} m must be at least four correlation lengths "
                             f"(rough_correlation={self.rough_correlation:g} m): the border's taper takes two a side")

    @property
    def rough(self) -> bool:
        """True when there is uneven ground (``rough_rms`` > 0)."""
        return bool(self.rough_rms)

    @property
    def empty(self) -> bool:
        """True when nothing is built: a flat floor, as without a terrain."""
        return not self.rough and self.block_height is None and self.crevice_clearance is None and (
            self.wire_radius is None)


@dataclasses.dataclass(frozen=True, kw_only=True)
class SledConfig:
    """A second, parallel beam joined to the first by one cross-link: the "sled" of Figs 5c-h."""

    beam2_length: float = bounded(dataclasses.MISSING, 0.0, 100.0, lo_open=True)
    """Length (m) of the second beam, lying parallel to the first on its right (-y) side.  It has the first beam's
    section, material, friction layout and segment length, and is joined to it by one rigid cross-link (see
    ``link_station``)."""
    beam2_spacing: float = bounded(0.15, 0.0, 10.0, lo_open=True)
    """Lateral distance (m) between the two beams' centre lines; must exceed ``width`` (no overlap)."""
    beam2_load: float = bounded(1.0, -10.0, 10.0)
    """Loading of the second beam relative to the first, dimensionless: its actuators get the first beam's command
    (at the same s/L) scaled so that its central angles are ``beam2_load`` times the first beam's (theta_Lower /
    theta_Upper of Fig 5; 0 leaves it passive)."""
    link_station: float = bounded(0.5, 0.0, 1.0)
    """Where the cross-link joins the beams, as s/L on each beam (0 = tails, 0.5 = middles, 1 = heads).  The link
    is rigid except for a hinge about the common lateral axis, so each beam bends to its own arch while the two stay
    parallel and transmit yaw, roll, lift and thrust to each other."""

    def __post_init__(self) -> None:
        check_fields(self)


@dataclasses.dataclass(frozen=True, kw_only=True)
class EdgeFeet:
    """``contact="edges"``: each segment's soft foot carrying the two edge contact spheres (the Poisson contact)."""

    foot_sink: float = bounded(0.003, 1e-5, 0.05)
    """Static sink (m) of each segment's foot under its own weight (local contact compliance of the soft body);
    sets the foot spring ``k = m_segment g / foot_sink``, critically damped."""
    foot_roll_sink: float | None = bounded(2e-5, 1e-7, 0.05)
    """Vertical movement (m) of an edge when the whole weight of its segment moves onto it; sets a stiff, critically
    damped roll hinge on each foot, ``k = m_segment g d^2 / (4 foot_roll_sink)``.  When both edges are level
    (nu = 0, or a straight segment) it makes each foot's load split determinate (every foot carries an equal share
    of the beam's roll moment) instead of leaving it to the contact solver (which put most of it on the outer
    edge).  2e-5 m is the order of the elastomer's own indentation under its weight, rho g h^2 / E = 2.7e-5 m at
    E = 1e6 Pa, and far below the Poisson offsets (0.375 mm at Tmax = 0.05, nu = 0.3), so a protruding edge still
    carries its segment alone.  nu = -0.3 hardly depends on it, nu = 0 strongly (``beamloco study
    slither-validate``).  None = no roll hinge (rigid foot)."""
    foot_roll_damping: float = bounded(1.0, 0.0, 100.0)
    """Damping ratio of the feet's roll hinges (1 = critical).  Since the lowered edges collide the turn and spin
    rates hardly depend on it (nor on rigid feet); the level-edge load split of nu = 0 still does (``beamloco study
    slither-siblings --part roll``)."""

    def __post_init__(self) -> None:
        check_fields(self)


PARTS: dict[str, type] = {
    "water": WaterConfig,
    "sand": SandConfig,
    "rft": RFTConfig,
    "structure": StructureConfig,
    "sled": SledConfig,
    "feet": EdgeFeet,
    "terrain": TerrainConfig,
}
"""The nested configs, by the name of the :class:`~beamloco.envs.modes.spec.ModeSpec` field that holds each."""

PART_WHAT: dict[str, str] = {
    "water": "the water of medium='water'",
    "sand": "the sand bed of medium='sand' or 'rft'",
    "rft": "the granular resistive forces of medium='rft'",
    "structure": "the walls, pillar or pipe a climbing mode climbs",
    "sled": "the sled's second beam",
    "feet": "the edge feet of contact='edges'",
    "terrain": "the uneven ground, block, crevice or wire of medium='ground'",
}
"""What each part is, for error messages."""

MEDIUM_PARTS: dict[str, tuple[str, ...]] = {"ground": (), "water": ("water",), "sand": ("sand",),
                                            "rft": ("sand", "rft")}
"""The configs each medium needs (a medium's defaults fill one that is missing)."""


@dataclasses.dataclass(frozen=True, kw_only=True)
class Shot:
    """How a mode's video is filmed: where the camera stands and what is drawn beside the beam to show the outcome.

    Drawn at render time only (extra geoms in the frame, :mod:`beamloco.envs.view`): none of it is in the physics.
    A mode that declares none is filmed by :attr:`~beamloco.envs.modes.spec.ModeSpec.filming`'s default, derived
    from the spec.  Angles are MuJoCo's free-camera angles, in radians."""

    framing: str = choice("track", "track", "fixed")
    """``"track"``: the camera follows the centre of mass over the ground (never in height, so a leap rises in the
    frame), the path drawn as a trail; ``"fixed"``: one world-anchored camera frames everything the beam reaches in
    the run (its start, its whole path, the top of a climb), so the motion shows as the beam's image moving."""
    elevation: float = bounded(math.radians(-50.0), -math.pi / 2, 0.0, hi_open=True)
    """Camera elevation (rad): 0 looks level, -pi/2 straight down (an overhead view)."""
    azimuth: float = bounded(math.pi / 2, -2 * math.pi, 2 * math.pi)
    """Camera azimuth (rad) about the vertical: pi/2 looks along +y, so the beam's initial axis (+x, toward the
    head) runs left to right in the frame."""
    trail: bool = flag(True)
    """Draw the centre of mass's path so far as a line on the ground."""
    start: bool = flag(True)
    """Mark the start: a ring on the ground under the starting centre of mass and a translucent ghost of the start
    pose, which the beam leaves behind as it moves."""
    ground_scale: bool = flag(True)
    """Draw a labelled scale bar on the ground (a round length, at most a fifth of the frame's width)."""
    height_scale: bool = flag(False)
    """Draw a labelled vertical ruler beside the beam from the ground up (a climb's scale)."""

    def __post_init__(self) -> None:
        check_fields(self)


OVERHEAD = Shot(framing="fixed", elevation=-math.pi / 2)
"""Straight down on the whole path, world-anchored: an in-plane turn's curve, a spin's fixed centre."""
FROM_ABOVE = Shot(framing="fixed", elevation=math.radians(-60.0))
"""Steeply from above on the whole path, world-anchored: the curve of a turn made by out-of-plane arches, which still
show."""
ALONGSIDE = Shot(framing="fixed", elevation=math.radians(-25.0))
"""From the side on the whole path, world-anchored: slow progress shows as the beam moving across a still frame,
away from the ghost of its start."""


@dataclasses.dataclass(frozen=True)
class BenchMode:
    """How a mode is benchmarked (``beamloco study speed-error``, ``overhead``): its key metric, the run length, the
    value the metric is compared with (the paper's formula or an independent reference's) and the solver / contact
    variants tried.  Data beside the mode's spec in its family module; the studies run it."""

    metric: str = "efficiency"
    """Key of the run's metrics (``RunResult.metrics``) whose error is measured."""
    unit: str = ""
    cycles: float | None = None
    """Gait periods per run (None: ``settle_cycles + 2``, at most the mode's ``episode_cycles``)."""
    formula: str = ""
    """The function computing the compared value from a spec, ``"module:function"`` of :mod:`beamloco.references`
    (e.g. ``"slither:eq_speed_for"``); named, not imported, so that the modes never import the references."""
    formula_label: str = ""
    variants: tuple[dict[str, Any], ...] = (
        {"contact_timeconst": 0.002},
        {"contact_timeconst": 0.01},
        {"solver": "Newton"},
        {"solver_iterations": 10},
        {"solver_iterations": 20},
    )
    """Overrides tried at the mode's default N and dt (solver, contact)."""
    note: str = ""
    reference: tuple[tuple[str, Any], ...] = ()
    """Overrides that turn the finest grid setting into the reference the errors are measured against (e.g. a
    converged constraint solve where the mode's default caps the solver's iterations); empty: the finest grid
    setting itself."""
    probes: tuple[dict[str, Any], ...] = ({},)
    """Overrides of the runs whose metric is measured at every setting; a setting's error is the largest over them
    (the first probe is the paper gait itself; more probes catch a resolution that only the default gait hides).
    A further probe's error is taken relative to ``max(|its finest value|, |the first probe's finest value|)``."""
    unconverged: str = ""
    """Why this mode's default is knowingly not converged (its headline metric more than 5 % from the converged rung,
    or a check whose verdict the rung does not share), in one line; the main table shows it beside the measured
    error.  Empty: the default is meant to be converged, and a miss is shown as a miss."""
    unconverged_evidence: str = ""
    """Where the spread behind :attr:`unconverged` is measured: ``docs/<page>.md#anchor``, then optionally
    ``; <command>`` (as :attr:`~beamloco.envs.modes.spec.Check.evidence`; ``tests/test_docs.py`` checks both)."""


def from_rest(metric: str, unit: str, note: str) -> BenchMode:
    """An impulsive mode measured on one period from rest (no settling), on the event that defines it."""
    return BenchMode(metric=metric, unit=unit, cycles=1.0, probes=({"settle_cycles": 0.0},), note=note)

OPTIONAL_PARTS = ("water", "sand", "rft", "feet", "terrain")
"""The parts that come and go with ``medium`` and ``contact`` (a structure or a sled is the mode's own)."""


def parts_needed(medium: str, contact: str) -> tuple[str, ...]:
    """The :data:`OPTIONAL_PARTS` a spec with ``medium`` and ``contact`` has: its medium's, and the edge feet of
    ``contact="edges"``."""
    return MEDIUM_PARTS.get(medium, ()) + (("feet",) if contact == "edges" else ())


MEDIUM_OPTIONS: dict[str, tuple[str, ...]] = {"ground": ("terrain",)}
"""The configs a medium may have and goes without by default (None: a flat floor)."""


def parts_allowed(medium: str, contact: str) -> tuple[str, ...]:
    """The :data:`OPTIONAL_PARTS` a spec with ``medium`` and ``contact`` may have: :func:`parts_needed` and the
    medium's options (a terrain on the ground)."""
    return parts_needed(medium, contact) + MEDIUM_OPTIONS.get(medium, ())
