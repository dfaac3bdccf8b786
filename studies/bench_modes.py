"""The per-mode choices of the speed-error ladder (:mod:`beamloco.studies.speed_error`) and the overhead runs
(:mod:`beamloco.studies.overhead`): each mode's key metric, run length, the reference its metric is compared with
(the paper's formula or an independent reference's value) and the solver / contact variants tried.

A mode registered in :data:`beamloco.envs.modes.MODES` without an entry here is measured on generic choices
(:func:`bench_mode`).  (The entries will move next to their mode families; until then they live here.)
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable

import numpy as np

from beamloco.envs.modes import MODES, ModeSpec
from beamloco.references.helix import climb_no_slip, helix_roll_no_slip
from beamloco.references.slither import eq_speed, spec_reference
from beamloco.references.square import creep_bump, squirm_closed_form, turnover_quasi_static
from beamloco.references.swim import swim_reference
from beamloco.references.wheel import ring_contact_analytic, wall_climb_no_slip, wheel_no_slip


def _slither_formula(spec: ModeSpec) -> float:

    p = spec.pattern
    return eq_speed(
        amplitude=p.amplitude,
        n_waves=p.n_waves,
        poisson=spec.poisson,
        length=spec.length,
        height=spec.height,
        period=spec.period,
    )


@dataclasses.dataclass(frozen=True)
class BenchMode:
    """How one mode is benchmarked: its key metric, the run length, and the paper's formula for the metric."""

    metric: str = "efficiency"
    """Key of :attr:`RunResult.metrics` whose error is measured."""
    unit: str = ""
    cycles: float | None = None
    """Gait periods per run (None: ``settle_cycles + 2``, at most the mode's ``episode_cycles``)."""
    formula: Callable[[ModeSpec], float] | None = None
    """The paper's closed-form value of the metric for a spec, if the paper has one."""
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


def _swim_reference(spec: ModeSpec) -> float:
    """Swimming speed (m/s along +x) of the numpy resistive-force reference with the mode's fluid and geometry."""

    r = swim_reference(amplitude=spec.pattern.amplitude, n_waves=spec.pattern.n_waves, length=spec.length,
                       height=spec.height, width=spec.width, period=spec.period, body_density=spec.density,
                       fluid_density=spec.water.fluid_density, viscosity=spec.water.fluid_viscosity, n_segments=spec.n_segments,
                       fluidcoef=spec.water.fluid_coef, lateral_semi_axis=spec.water.fluid_slice * spec.segment_length / 2)
    return float(r["V"])


def _sibling_reference(metric: str) -> Callable[[ModeSpec], float]:
    """``metric`` (``turn_rate``, rad per cycle, or ``V_heading``, m/s) of the quasi-static reference for a spec."""

    def formula(spec: ModeSpec) -> float:

        return float(spec_reference(spec)[metric])

    return formula


def _kept_reference(spec: ModeSpec) -> float:
    """Speed kept (damaged / intact) of the quasi-static reference."""
    v = _sibling_reference("V_heading")
    return v(spec) / v(dataclasses.replace(spec, disabled=()))


SLITHER_VARIANTS: tuple[dict[str, Any], ...] = (
    {"contact_timeconst": 0.01},
    {"solver": "Newton"},
    {"solver_iterations": 10},
    {"solver_iterations": 15},
    {"solver_iterations": 30},
    {"timestep": 0.00125, "frame_skip": 16, "solver_iterations": 15},
    {"timestep": 0.0005, "frame_skip": 40, "solver_iterations": 15},
)
"""Solver and timestep variants of the slithering family at its default N (iteration caps, dt 1.25 ms: 16 steps per
20 ms control period)."""


def _wheel_reference(spec: ModeSpec) -> float:
    """Wheel: no-slip distance per cycle / L of the steady wave rolling on its troughs (references/wheel.py)."""

    return abs(wheel_no_slip(spec.pattern, length=spec.length, height=spec.height, width=spec.width)["speed"])


def _ring_reference(spec: ModeSpec) -> float:
    """RingWheel: no-slip (tank-track) distance per cycle / L (references/wheel.py)."""

    p = spec.pattern
    return ring_contact_analytic(p.amplitude, p.alpha, p.n_waves, length=spec.length, height=spec.height)["distance"]


def _wall_reference(spec: ModeSpec) -> float:
    """WallClimb: no-slip climb per cycle (m) of the wave squeezed to the gap (references/wheel.py)."""

    r = wall_climb_no_slip(spec.pattern, gap=spec.structure.walls_gap, length=spec.length, height=spec.height,
                           width=spec.width)
    return r["speed"] * spec.length


def _squirm_reference(spec: ModeSpec) -> float:
    """Squirm: quasi-static distance per cycle / L when the thickened (nu < 0) region sticks, T, or when the rest
    sticks (nu > 0), T delta / L (references/square.py): the Poisson sign picks the part that carries the beam."""

    r = squirm_closed_form(spec.pattern.amplitude, spec.pattern.region, share_model="constant")
    return abs(r["region_sticks"] if spec.poisson < 0 else r["outside_sticks"])


def _turnover_reference(spec: ModeSpec) -> float:
    """SquareTurnOver: quasi-static distance per cycle / L of the shape-changing body pivoting on its supports, two
    cycles (an upright and an upside-down one; references/square.py)."""

    p = spec.pattern
    r = turnover_quasi_static(p.amplitude, p.region, n_cycles=2, length=spec.length, height=spec.height)
    return float(abs(np.mean(r["displacement"])))


def _creep_reference(spec: ModeSpec) -> float:
    """Creep: the bump's excess length (arc - chord) per L, carried once along the beam per cycle while the flat
    parts stick (references/square.py)."""

    p = spec.pattern
    return creep_bump(p.amplitude, p.region, length=spec.length, height=spec.height)["excess"] / spec.length


def _helix_roll_reference(spec: ModeSpec) -> float:
    """HelixRoll: no-slip forward speed (m/s) of the helix rolling on its lowest line, h/2 below the centre line
    (references/helix.py)."""

    p = spec.pattern
    r = helix_roll_no_slip(p.amplitude, p.n_waves, direction=p.direction, length=spec.length, height=spec.height)
    return r.forward / spec.period


def _climb_reference(spec: ModeSpec) -> float:
    """PillarClimb / PipeClimb: no-slip climb per cycle (m) of the helix coaxial with the cylinder, touching it h/2
    from the centre line (references/helix.py), counted up the cylinder."""

    p = spec.pattern
    where = "pillar" if spec.structure.pillar_radius is not None else "pipe"
    r = climb_no_slip(where, amplitude=p.amplitude, n_waves=p.n_waves, direction=p.direction, length=spec.length,
                      height=spec.height)
    return -r.speed if spec.structure.head_down else r.speed


def _climbing(note: str) -> BenchMode:
    return BenchMode(
        metric="climb",
        unit="m/cycle",
        cycles=3.0,
        formula=_climb_reference,
        formula_label="no formula in the paper; column: the no-slip climb of the helix coaxial with the cylinder "
        "(references/helix.py)",
        note=note,
    )


def _turning(note: str) -> BenchMode:
    return BenchMode(
        variants=SLITHER_VARIANTS,
        metric="steady_turn_rate",
        unit="rad/cycle",
        cycles=3.0,
        formula=_sibling_reference("turn_rate"),
        formula_label="no formula in the paper; column: the quasi-static reference (references/slither.py)",
        note=note,
        reference=(("solver", "Newton"), ("solver_iterations", 20)),
    )


def _from_rest(metric: str, unit: str, note: str) -> BenchMode:
    """An impulsive mode measured on one period from rest (no settling), on the event that defines it."""
    return BenchMode(metric=metric, unit=unit, cycles=1.0, probes=({"settle_cycles": 0.0},), note=note)


_APEX = (
    "the first jump from rest: apex of the beam's lowest point (m) over one period; the landing and rebounds that "
    "follow do not converge with resolution (see BENCH_MODES)"
)

BENCH_MODES: dict[str, BenchMode] = {
    "Slither": BenchMode(
        metric="speed",
        unit="m/s",
        cycles=3.0,
        formula=_slither_formula,
        formula_label="Eq (1), V = (lam/P)[(k0 lam/4pi)^2 + k0 h/2], lam = L/n, k0 = 2 Tmax/h",
        note="steady speed over cycles 1-3 (ramp 0.5 cycle, 1 cycle discarded); error = the larger of the errors at "
        "nu = -0.3 (the paper gait) and at nu = +0.3 (slithering against the wave, which N = 10 gets wrong)",
        probes=({}, {"poisson": 0.3}),
        # the default caps CG at 20 iterations; the reference is the finest grid setting solved to convergence
        reference=(("solver", "Newton"), ("solver_iterations", 20)),
    ),
    "SlitherTurn": _turning("steady turn rate over cycles 1-3 (ramp 0.5 cycle, 1 cycle discarded)"),
    "Spin": _turning("steady spin rate over cycles 1-3 (ramp 0.5 cycle, 1 cycle discarded)"),
    "SlitherDamaged": BenchMode(
        metric="speed_kept",
        cycles=3.0,
        formula=_kept_reference,
        formula_label="no formula in the paper; column: the quasi-static reference's speed kept (references/slither.py)",
        note="speed along the mean heading over cycles 1-3, damaged / intact twin at the same setting",
        reference=(("solver", "Newton"), ("solver_iterations", 20)),
    ),
    "Wheel": BenchMode(
        metric="efficiency",
        cycles=3.0,
        formula=_wheel_reference,
        formula_label="no formula in the paper; column: the no-slip reference (references/wheel.py)",
        note="distance per cycle / L over cycles 1-3 (ramp 0.5 cycle, 1 cycle discarded)",
    ),
    "RingWheel": BenchMode(
        metric="efficiency",
        cycles=3.0,
        formula=_ring_reference,
        formula_label="no formula in the paper; column: the no-slip (tank-track) reference (references/wheel.py)",
        note="distance rolled per cycle / L over cycles 1-3 (ramp 0.5 cycle, 1 cycle discarded)",
    ),
    "WallClimb": BenchMode(
        metric="climb",
        unit="m/cycle",
        cycles=3.0,
        formula=_wall_reference,
        formula_label="no formula in the paper; column: the no-slip climb of the squeezed wave (references/wheel.py)",
        note="rise of the centre of mass per cycle over cycles 1-3 (1 cycle discarded)",
    ),
    "SquareTurnOver": BenchMode(
        metric="efficiency",
        cycles=3.0,
        formula=_turnover_reference,
        formula_label="no formula in the paper; column: the quasi-static reference, an end-over-end flip about an "
        "end that never slides (references/square.py)",
        note="distance per cycle / L over cycles 1-3 (1 cycle discarded; the beam turns over once per cycle)",
    ),
    "Squirm": BenchMode(
        metric="efficiency",
        cycles=3.0,
        note="distance per cycle / L over cycles 1-3 (1 cycle discarded); error = the larger of the errors at "
        "nu = -0.3 (the paper gait, with the wave) and at nu = +0.3 (against it)",
        probes=({}, {"poisson": 0.3}),
        formula=_squirm_reference,
        formula_label="no formula in the paper; column: the quasi-static reference with the thickened region "
        "sticking, T (references/square.py)",
    ),
    "Creep": BenchMode(
        metric="efficiency",
        cycles=3.0,
        formula=_creep_reference,
        formula_label="no formula in the paper; column: the bump's excess length / L, rug-ruck kinematics "
        "(references/square.py)",
        note="distance per cycle / L over cycles 1-3 (1 cycle discarded)",
    ),
    "HelixRoll": BenchMode(
        metric="speed_heading",
        unit="m/s",
        cycles=3.0,
        formula=_helix_roll_reference,
        formula_label="no formula in the paper; column: the no-slip rolling helix's forward speed "
        "(references/helix.py)",
        note="steady speed along the mean heading over cycles 1-3 (ramp 0.5 cycle, 1 cycle discarded)",
    ),
    "PillarClimb": _climbing("rise of the centre of mass per cycle over cycles 1-3 (1 cycle discarded; the episode)"),
    "PipeClimb": _climbing("rise of the centre of mass per cycle over cycles 1-3 (1 cycle discarded)"),
    "Swim": BenchMode(
        metric="speed",
        unit="m/s",
        cycles=3.0,
        formula=_swim_reference,
        formula_label="no formula in the paper; column: the numpy resistive-force reference (references/swim.py)",
        note="steady speed along +x over cycles 1-3 (ramp 0.5 cycle, 1 cycle discarded; negative: toward the tail)",
    ),
    "Crawl": BenchMode(
        metric="efficiency",
        cycles=4.0,
        formula=None,
        formula_label="no closed formula (the paper states eta ~ 0.2)",
        note="eta = distance per cycle / L over cycles 1-4 (1 cycle discarded)",
    ),
    # The impulsive modes are measured on the event that defines them, from rest (one period, nothing discarded):
    # the jumps' apex, Hop's rise speed, SledRollOver's tilt.  Their multi-cycle outcomes chain landings, rebounds
    # and slides, which depend on the contact resolution without converging on the ladder (measured at E = 1e7 Pa):
    # one jump's landing displacement moved 0.28-0.40 m (JumpForward) and 0.60-0.77 m (JumpBackward) over N = 20-80,
    # dt = 0.25-1 ms and contact time constants 1-4 ms, while the apex moved 0.41-0.46 m and 1.10-1.13 m.
    "JumpForward": _from_rest("max_clearance", "m", _APEX),
    "JumpBackward": _from_rest("max_clearance", "m", _APEX),
    "Hop": _from_rest(
        "max_rise_speed",
        "m/s",
        "the quick bend from rest: peak upward speed of the centre of mass over one period, the push that makes the "
        "hop (it also measures a push that does not lift the beam off, as at E = 1e7 Pa)",
    ),
    "SledRollOver": _from_rest(
        "max_roll",
        "rad",
        "the quick loading from rest: largest roll of the sled (rad) over one period (it also measures a tilt that "
        "falls back, as at E = 1e7 Pa)",
    ),
}
"""Modes with their own benchmark choices; any other registered mode gets :class:`BenchMode` defaults."""


OWN_BENCHMARK = {
    "SandSwim": "beamloco study sand-bed (its DEM bed runs at ~0.05x real time: the N x dt ladder here would take hours, "
    "and its cost is the grains', not N's; the sand ladder varies grain radius, solver iterations, dt and N)",
}
"""Modes left out of the all-modes runs of the speed-error ladder and the overhead study (still measured when named),
with the study that benchmarks them instead."""


def default_modes() -> list[str]:
    """The modes an all-modes benchmark run measures: every registered mode but :data:`OWN_BENCHMARK`'s."""
    return [name for name in MODES if name not in OWN_BENCHMARK]


def bench_mode(name: str) -> BenchMode:
    """The benchmark choices of mode ``name``: its :data:`BENCH_MODES` entry, else defaults whose key metric is the
    metric of the spec's first quantitative check (``~``), else of its last check, else ``efficiency``."""
    if name in BENCH_MODES:
        return BENCH_MODES[name]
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
