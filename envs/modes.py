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

from beamloco.actuation import BendPattern, TravellingWave, check_range, crawl_bend

DOFS = ("pitch", "yaw", "axial")
"""Joint degrees of freedom a mode may use between neighbouring segments: hinge about the lateral axis (out-of-plane
bending), hinge about the vertical axis (in-plane bending), slide along the axis (axial strain)."""


@dataclasses.dataclass(frozen=True)
class Check:
    """One expected outcome: ``measurements[metric] <op> value`` (``op`` in ``>``, ``<``, ``~``).

    ``~`` means ``|measured - value| <= tol``.  ``paper`` is the paper's own statement of the result.
    """

    metric: str
    op: str
    value: float
    tol: float = 0.0
    paper: str = ""

    def passed(self, measured: float) -> bool:
        if not math.isfinite(measured):
            return False
        if self.op == ">":
            return measured > self.value
        if self.op == "<":
            return measured < self.value
        if self.op == "~":
            return abs(measured - self.value) <= self.tol
        raise ValueError(f"unknown check operator {self.op!r}")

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
    """Young's modulus E (Pa).  Paper gives none; must dominate friction, see DESIGN.md."""
    poisson: float = 0.3
    """Poisson's ratio nu, in (-1, 0.5).  Sets which edge of a bend touches the ground (``contact="edges"``)."""
    damping_time: float = 0.01
    """Kelvin-Voigt retardation time tau (s): joint damping = stiffness * tau (material viscosity)."""
    rest_curvature_yaw: float = 0.0
    """In-plane curvature of the stress-free beam (1/m, + = counter-clockwise seen from above, tail to head): the beam
    is built as an arc of central angle ``rest_curvature_yaw * L`` lying on the ground, chord along +x, its segments
    pre-rotated about the vertical axis (Fig 5a); 0 = straight.  ``|rest_curvature_yaw| L`` must stay below 2 pi."""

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
    contact_timeconst: float = 0.005
    """MuJoCo contact ``solref`` time constant (s)."""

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

    # --- numerics ------------------------------------------------------------------------------------------------
    timestep: float = 0.001
    """Physics timestep dt (s)."""
    frame_skip: int = 10
    """Physics steps per environment step (control period = timestep * frame_skip)."""
    integrator: str = "discrete"
    """MuJoCo integrator: ``discrete`` (implicit in joint stiffness and actuator gains), ``implicitfast`` or
    ``Euler``."""
    solver: str = "CG"
    """MuJoCo constraint solver, ``CG`` or ``Newton``, chosen per mode by measurement: CG (at most 20 iterations) is
    faster on Slither's edge contacts, Newton 1.1-1.4x faster than CG at 50 iterations on Crawl, Rise, Hop and the
    sleds with the same result (README "The model")."""
    solver_iterations: int = 50
    """Maximum constraint-solver iterations per step."""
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
    """The paper's expected outcome, checked by ``beamloco reproduce``."""
    paper_result: str = ""
    """The paper's result in words, for the report table."""
    notes: str = ""
    """The choices made where the paper gives no value, why, and what the outcome does when they change."""

    def __post_init__(self) -> None:
        for name, (lo, hi, lo_open, hi_open) in _RANGES.items():
            value = getattr(self, name)
            if value is not None:
                check_range(name, value, lo, hi, lo_open, hi_open)
        if not isinstance(self.n_segments, int) or isinstance(self.n_segments, bool):
            raise ValueError(f"n_segments={self.n_segments!r} must be an integer")
        if not isinstance(self.frame_skip, int) or isinstance(self.frame_skip, bool):
            raise ValueError(f"frame_skip={self.frame_skip!r} must be an integer")
        if self.contact not in ("body", "edges"):
            raise ValueError(f"contact={self.contact!r} must be 'body' or 'edges'")
        if self.solver not in ("CG", "Newton"):
            raise ValueError(f"solver={self.solver!r} must be 'CG' or 'Newton'")
        if self.integrator not in ("discrete", "implicitfast", "Euler"):
            raise ValueError(f"integrator={self.integrator!r} must be 'discrete', 'implicitfast' or 'Euler'")
        bad = [d for d in self.dofs if d not in DOFS] or ([] if self.dofs else ["(none)"])
        if bad or len(set(self.dofs)) != len(self.dofs):
            raise ValueError(f"dofs={self.dofs!r} must be distinct entries of {DOFS}")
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
    "contact_timeconst": (1e-4, 1.0, False, False),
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


def _slither_checks() -> tuple[Check, ...]:
    return (
        Check("displacement", ">", 0.0, paper="nu < 0 slithers in the wave's direction (toward the head)"),
        Check("efficiency", ">", 0.05, paper="movement efficiency ~0.3 (Sec 3.2.1; Eq 1 gives more, see README)"),
    )


MODES: dict[str, ModeSpec] = {}


def _add(spec: ModeSpec) -> None:
    MODES[spec.name] = spec


_add(
    ModeSpec(
        name="Crawl",
        figure="Fig 1",
        description="worm-like crawling: out-of-plane bend/unbend, low friction on the tail end",
        length=1.0,
        height=0.05,
        width=0.05,
        # N = 20, dt = 2 ms: the cheapest setting within 5 % of the finest (N = 80, dt = 0.25 ms) on eta
        # (results/speed_error.md) that also passes the stability suite: N = 10 is within 5 % on eta but whips
        # under bang-bang random actions beyond what 2 ms / 16 resolves within 3 s (|qvel| 276 rad/s: truncated, see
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
        # bending), P <= 2 s crawls with eta 0.11-0.21 (scripts/sweep_crawl_period.py, results/crawl_period.md).
        period=2.0,
        timestep=0.002,
        # the stiffest contact a 2 ms step resolves (2 dt): violent landings (bang-bang actions, ~10 m/s) sank 38 mm
        # at the former 5 ms, 20 mm at 4 ms; eta 0.1426 -> 0.1432
        contact_timeconst=0.004,
        # 20 ms control period (env/raw 0.965, results/overhead.md); 40 ms let bang-bang random actions blow the
        # beam up before the step refinement existed (tests/test_stability.py)
        frame_skip=10,
        # Newton: 1.4x faster than CG at 50 iterations with the same eta to 4 digits (it converges in a few
        # iterations where CG runs to its cap); 10 CG iterations were 1.3x faster too but diverged (BADQACC at
        # 2.9 s) under bang-bang random actions (tests/test_stability.py), Newton passes that suite
        solver="Newton",
        episode_cycles=8.0,
        settle_cycles=1.0,
        checks=(
            Check("displacement", ">", 0.0, paper="moves toward the high-friction (right) end"),
            Check("efficiency", "~", 0.2, tol=0.1, paper="eta ~ 0.2 (Sec 3.1.1)"),
        ),
        paper_result="crawls toward the high-friction end, eta ~ 0.2",
    )
)

_add(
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
        # dt = 1 ms, at most 20 CG iterations: the cheapest setting within 5 % (4.4 %) of the finest solved to
        # convergence (N = 80, dt = 0.25 ms, Newton) on both the nu = -0.3 and nu = +0.3 speeds, ~7x real time
        # (results/speed_error/speed_error.md).  10 iterations run at ~10x but are 6.9 % off (the cap leaves the
        # edge contacts unconverged, worst at nu = +0.3).  dt = 2 ms is within 5 % too (3.9 %, ~14x) but misses the
        # reference at nu = 0, Tmax = 0.2 (0.074 c vs 0.041 c; 1 ms: 0.056 c), so it is not the default.
        timestep=0.001,
        frame_skip=20,
        solver_iterations=20,
        episode_cycles=5.0,
        settle_cycles=1.0,
        checks=_slither_checks(),
        paper_result="nu = -0.3 moves with the wave (toward the head), eta ~ 0.3",
    )
)


# ------------------------------------------------------------------------------------------------------------------
# Section 3.1: modes built on the crawling beam (Figs 3-5).  Every one is the Crawl beam of the paper's Sec 3.1
# (L = 1 m, h = d = 0.05 m, mu_1 = 0.05 on the tail end, mu_2 = 0.4, self-contact 0.4: touching boxes use the larger
# of their coefficients, 0.4), rho = 1100 kg/m^3 and damping time 0.01 s as Crawl, and
# * E = 5e7 Pa, not Crawl's 1e7.  The paper gives no material and calls its value "not essential" here; its
#   kinematics take every bend as the commanded circular arc.  That holds only while the beam's weight does not sag
#   the arc: the elastogravity number rho g A L^3 / (E I) is 5.2 at 1e7 Pa and 1.04 at 5e7 Pa.  Rule: the softest
#   E on the ladder 1e7 / 2e7 / 5e7 Pa at which every commanded arc of the section, bent quasi-statically, rises to
#   >= 90 % of its weightless (1e9 Pa) rise (scripts/arch_fidelity.py): Hop's shallow pi/6 arch forms to 54 / 79 /
#   92 %, the pi/3 bends to 85 / 93 / 98 %, the deep bends >= 95 % from 1e7 (the turn-over curl, 88-91 %, is held
#   back by self-contact, not weight, and is left out).  The rule came after seeing Hop fail at 1e7 Pa, so the
#   outcome at every E on the ladder is published with it (results/modes31_sensitivity.md): at 1e7 Pa Hop does not
#   leave the ground and SledRollOver does not roll.  Crawl keeps 1e7 Pa: its arcs form to 97 % there, and its
#   dynamic P = 2 s gait crawls less on a stiffer beam (eta 0.143 / 0.106 / 0.085 at 1e7 / 2e7 / 5e7 Pa).
# * N and dt: the cheapest setting within 5 % of the finest (N = 80, dt = 0.25 ms) on each mode's key metric
#   (results/speed_error_sec31/speed_error.md); the impulsive modes are measured on their defining event from rest
#   (a jump's apex, a quick bend's rise speed, the sled's roll), since their multi-cycle landings do not converge.
# * contact time constant 2 ms (Crawl: 4 ms): the jumps' landings (1.1 m high backward, 0.44 m forward) sank 16 /
#   11 mm into the floor at 5 ms, 6 / 1 mm at 2 ms, 4 / 1 mm at 1 ms (measured at E = 1e7 Pa, N = 40, dt = 0.5 ms;
#   at the defaults the landings sink <= 4 mm); a timestep of at most 1 ms resolves 2 ms (the spec refuses
#   timestep > contact_timeconst / 2).
# Half angles theta_tail / theta_head are the paper's theta_L-max / theta_R-max (tail = left end, head = right end).

_SEC31_MATERIAL = (
    "Material: E = 5e7 Pa (arcs form under their own weight, see envs/modes.py), rho = 1100 kg/m^3, tau = 0.01 s"
    " (the paper gives none); contact time constant 2 ms (landing penetration); N and dt by convergence."
)


def _sec31(**fields: Any) -> ModeSpec:
    """A section 3.1 mode: the common beam, material, friction and numerics above, plus ``fields``."""
    common: dict[str, Any] = dict(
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
    common.update(fields)
    return ModeSpec(**common)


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

_add(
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
            Check("efficiency", ">", 0.5, paper="eta > 0.5: over half a body length per cycle (Sec 3.1.1)"),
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


_add(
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
        checks=(
            Check("airborne_time", ">", 0.0, paper="leaves the ground"),
            Check("displacement", ">", 0.0, paper="lands forward"),
            Check("efficiency", "~", 2.0, tol=0.5, paper="eta ~ 2 (Fig 3e)"),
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

_add(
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

_add(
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

_add(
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
        checks=(Check("flip", "~", -_PI, tol=0.5, paper="turns over to the left (orientation changes by pi)"),),
        paper_result="turns over to the left",
        notes=_SEC31_MATERIAL
        + " Triangle bend/unbend over P = 4 s (paper).  Measured: turns over once toward the tail (flip -0.97 pi at"
        " N = 20, -0.98 pi at 80; E = 1e7-5e7 Pa alike) and lies upside down, head now pointing back; the centre of"
        " mass ends 0.06 m back.  At E = 3e6 Pa it does not turn over.  One cycle per episode: the upside-down beam"
        " then curls the other way.",
    )
)

_add(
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
        checks=(Check("flip", "~", _PI, tol=0.5, paper="turns over to the right (orientation changes by pi)"),),
        paper_result="turns over to the right",
        notes=_SEC31_MATERIAL
        + " Triangle bend/unbend over P = 4 s (paper).  Measured: turns over once toward the head (flip +0.94 pi, at"
        " every N and E tried, 3e6-5e7 Pa), landing 1.11 m forward.  One cycle per episode, as TurnOverLeft.",
    )
)

_add(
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
        rest_curvature_yaw=1.0,
        pattern=crawl_bend(2 * _PI / 3, height=_H, length=1.0),
        period=2.0,
        episode_cycles=20.0,
        settle_cycles=1.0,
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
# one rigid cross-link between their middles (hinge about the lateral axis only, see ModeSpec.link_station).
_SLED = dict(beam2_spacing=0.3, link_station=0.5, period=2.0)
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

_add(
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
        pattern=crawl_bend(_PI, height=_H, length=1.0),
        beam2_length=0.5,
        beam2_load=1.0,
        episode_cycles=10.0,
        settle_cycles=1.0,
        checks=(
            Check("heading_change", "<", 0.0, paper="turns (toward the short, slower beam)"),
            Check("turn_rate", "<", -math.radians(90.0 / 24.0), paper="turns faster than the curved beam, which "
                  "needs dozens of cycles for 90 deg: here read as under two dozen"),
        ),
        paper_result="turns, faster in time and space than the in-plane curved beam",
        notes=_SLED_NOTES
        + "  Short beam 0.5 m (paper: none given), both at theta = pi (so the short beam has twice the curvature)."
        "  Measured: turns clockwise toward the short beam, 9.4 deg per cycle (90 deg in 10 cycles; CurvedTurn: 4.7)"
        " on a 0.41 m radius (CurvedTurn: 0.51 m), tilting up to 28 deg; 9.8 / 6.0 deg per cycle with a 0.3 /"
        " 0.75 m short beam (below 0.3 m its mu_1 end would hold no segment at N = 20).",
        **_SLED,
    )
)

_add(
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
        pattern=crawl_bend(_PI, height=_H, length=1.0),
        beam2_length=1.0,
        beam2_load=2.0 / 3.0,
        episode_cycles=15.0,
        settle_cycles=1.0,
        checks=(
            Check("heading_change", "<", 0.0, paper="turns (toward the less loaded, slower lower beam)"),
            Check("turn_rate", "<", -math.radians(90.0 / 24.0), paper="turns faster than the curved beam, which "
                  "needs dozens of cycles for 90 deg: here read as under two dozen"),
        ),
        paper_result="turns, faster in time and space than the in-plane curved beam",
        notes=_SLED_NOTES
        + "  Measured: turns clockwise toward the less loaded beam, 6.2 deg per cycle (90 deg in 15 cycles; CurvedTurn:"
        " 4.7) -- faster in time, but on a 0.65 m radius, wider than CurvedTurn's 0.51 m (the paper says tighter);"
        " tilts up to 14 deg.  Equal loading (beam2_load = 1) goes straight.",
        **_SLED,
    )
)

_add(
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
        beam2_length=1.0,
        beam2_load=0.0,
        episode_cycles=1.0,
        settle_cycles=0.0,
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
        **_SLED,
    )
)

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
    ``theta_tail``).  Geometry the pattern depends on (``height``, ``length``) follows the beam.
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
    for key in ("n_segments", "frame_skip", "solver_iterations"):
        if key in spec_over and isinstance(spec_over[key], float) and float(spec_over[key]).is_integer():
            spec_over[key] = int(spec_over[key])
    if "dofs" in spec_over and isinstance(spec_over["dofs"], (list, str)):
        d = spec_over["dofs"]
        spec_over["dofs"] = tuple(d.split(",")) if isinstance(d, str) else tuple(d)
    spec = dataclasses.replace(base, **spec_over)
    pattern = spec.pattern
    if pattern is not None:
        geo = {k: getattr(spec, k) for k in ("height", "length") if k in _pattern_fields(pattern)}
        pattern = dataclasses.replace(pattern, **geo, **pat_over)
    return dataclasses.replace(spec, pattern=pattern)
