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

from beamloco.actuation import BendPattern, TravellingWave, crawl_bend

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
    """MuJoCo constraint solver, ``CG`` or ``Newton`` (CG was 1.3-1.9x faster on the beam's contact graph, same
    result; see README "Numerics")."""
    solver_iterations: int = 50
    """Maximum constraint-solver iterations per step."""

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

    def __post_init__(self) -> None:
        for name, (lo, hi, lo_open, hi_open) in _RANGES.items():
            value = getattr(self, name)
            if value is None:
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"{name}={value!r} must be a finite number")
            ok = (value > lo if lo_open else value >= lo) and (value < hi if hi_open else value <= hi)
            if not ok:
                lb, rb = "(" if lo_open else "[", ")" if hi_open else "]"
                raise ValueError(f"{name}={value!r} is outside the allowed range {lb}{lo:g}, {hi:g}{rb}")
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
        if self.contact_timeconst < 2 * self.timestep and self.integrator != "discrete":
            raise ValueError(
                f"contact_timeconst={self.contact_timeconst:g} s must be >= 2 * timestep={2 * self.timestep:g} s "
                f"for integrator={self.integrator!r}"
            )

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
    "friction": (0.0, 10.0, False, False),
    "tail_friction": (0.0, 10.0, False, False),
    "head_friction": (0.0, 10.0, False, False),
    "end_fraction": (0.0, 0.5, True, False),
    "self_friction": (0.0, 10.0, False, False),
    "foot_sink": (1e-5, 0.05, False, False),
    "contact_timeconst": (1e-4, 1.0, False, False),
    "period": (0.01, 1000.0, False, False),
    "ramp_cycles": (0.0, 100.0, False, False),
    "strain_limit": (0.0, 1.0, True, False),
    "timestep": (1e-5, 0.01, False, False),
    "frame_skip": (1, 10000, False, False),
    "solver_iterations": (1, 10000, False, False),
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
        timestep=0.0005,
        frame_skip=20,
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
        n_segments=40,
        young=1.0e6,
        poisson=-0.3,
        friction=0.3,
        dofs=("yaw",),
        contact="edges",
        pattern=TravellingWave(amplitude=0.2, n_waves=2.0, plane="yaw"),
        period=4.0,
        ramp_cycles=0.5,
        timestep=0.001,
        frame_skip=20,
        episode_cycles=5.0,
        settle_cycles=1.0,
        checks=_slither_checks(),
        paper_result="nu = -0.3 moves with the wave (toward the head), eta ~ 0.3",
    )
)


def _pattern_fields(pattern: Any) -> set[str]:
    return {f.name for f in dataclasses.fields(pattern)} if dataclasses.is_dataclass(pattern) else set()


def override_keys(name: str) -> list[str]:
    """Every flat keyword :func:`make_spec` accepts for mode ``name``."""
    base = MODES[name]
    fixed = {"name", "figure", "description", "pattern", "checks", "paper_result"}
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
