"""Benchmarks: speed against error over a resolution ladder, environment overhead against raw MuJoCo, batched stepping.

Three measurements, one module, so every mode added to :data:`beamloco.envs.modes.MODES` is measured the moment it is
registered:

* :func:`speed_error` runs a mode's paper gait (:func:`beamloco.envs.runner.run_paper_gait`) over a ladder of
  resolutions -- number of segments N x physics timestep dt, with ``frame_skip`` chosen to keep the control period
  ``timestep * frame_skip`` of the mode's default, plus solver / contact variants at the default resolution -- and
  records the real-time factor (simulated seconds per wall second) and the mode's key metric, with its error relative
  to the finest setting and to the paper's formula where the paper has one.  The *recommended* setting is the cheapest
  one (highest real-time factor) within :data:`TOLERANCE` of the finest, without physics warnings.
* :func:`overhead` times ``env.step`` against ``mujoco.mj_step(model, data, nstep=frame_skip)`` on the same model and
  state, for each beamloco mode and, in the same run, for Gymnasium's ``Swimmer-v5`` as a peer.
* :func:`batch_speedup` steps several simulations of a sweep (e.g. ``reproduce``'s Poisson-ratio sweep) through
  ``mujoco.batch.Batch`` on 2 threads, chunked per control step, with the Poisson edge update vectorised over the
  simulations in between, against the sequential environment loop; it checks the two give identical trajectories.

Command line: ``beamloco bench [speed-error|overhead] ...`` (entry point :func:`main`), or the thin wrappers
``scripts/bench_speed_error.py`` and ``scripts/bench_overhead.py``.  Outputs go to ``results/`` (Markdown + JSON, and
a PNG plot when matplotlib is installed, ``pip install beamloco[plot]``).

Timings are wall-clock on whatever machine runs them; other processes on a shared machine make them noisy (a few
percent to tens of percent), so each file records the machine's CPU count and the settings used.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence

import mujoco
import numpy as np

from beamloco.envs.beam_env import BeamEnv
from beamloco.versions import versions_line, versions_record
from beamloco.envs.gait import gait_targets, paper_gait
from beamloco.envs.modes import MODES, ModeSpec, make_spec
from beamloco.envs.runner import run_paper_gait

TOLERANCE = 0.05
"""Largest relative error of the key metric, against the finest setting, for a setting to count as converged."""

SEGMENTS = (10, 20, 40, 80)
"""Default ladder of segment counts N."""
TIMESTEPS = (0.00025, 0.0005, 0.001, 0.002, 0.004)
"""Default ladder of physics timesteps dt (s)."""
MAX_RELATIVE_COST = 8.0
"""Settings whose estimated cost (N / dt) exceeds this multiple of the mode default's are skipped."""


# ------------------------------------------------------------------------------------------------ per-mode choices
def _slither_formula(spec: ModeSpec) -> float:
    from beamloco.references.slither import eq_speed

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
    from beamloco.references.swim import swim_reference

    r = swim_reference(amplitude=spec.pattern.amplitude, n_waves=spec.pattern.n_waves, length=spec.length,
                       height=spec.height, width=spec.width, period=spec.period, body_density=spec.density,
                       fluid_density=spec.fluid_density, viscosity=spec.fluid_viscosity, n_segments=spec.n_segments,
                       fluidcoef=spec.fluid_coef, lateral_semi_axis=spec.fluid_slice * spec.segment_length / 2)
    return float(r["V"])


def _sibling_reference(metric: str) -> Callable[[ModeSpec], float]:
    """``metric`` (``turn_rate``, rad per cycle, or ``V_heading``, m/s) of the quasi-static reference for a spec."""

    def formula(spec: ModeSpec) -> float:
        from beamloco.references.slither import spec_reference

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
    from beamloco.references.wheel import wheel_no_slip

    return abs(wheel_no_slip(spec.pattern, length=spec.length, height=spec.height, width=spec.width)["speed"])


def _ring_reference(spec: ModeSpec) -> float:
    """RingWheel: no-slip (tank-track) distance per cycle / L (references/wheel.py)."""
    from beamloco.references.wheel import ring_contact_analytic

    p = spec.pattern
    return ring_contact_analytic(p.amplitude, p.alpha, p.n_waves, length=spec.length, height=spec.height)["distance"]


def _wall_reference(spec: ModeSpec) -> float:
    """WallClimb: no-slip climb per cycle (m) of the wave squeezed to the gap (references/wheel.py)."""
    from beamloco.references.wheel import wall_climb_no_slip

    r = wall_climb_no_slip(spec.pattern, gap=spec.walls_gap, length=spec.length, height=spec.height,
                           width=spec.width)
    return r["speed"] * spec.length


def _squirm_reference(spec: ModeSpec) -> float:
    """Squirm: quasi-static distance per cycle / L when the thickened (nu < 0) region sticks, T, or when the rest
    sticks (nu > 0), T delta / L (references/square.py): the Poisson sign picks the part that carries the beam."""
    from beamloco.references.square import squirm_closed_form

    r = squirm_closed_form(spec.pattern.amplitude, spec.pattern.region, share_model="constant")
    return abs(r["region_sticks"] if spec.poisson < 0 else r["outside_sticks"])


def _turnover_reference(spec: ModeSpec) -> float:
    """SquareTurnOver: quasi-static distance per cycle / L of the shape-changing body pivoting on its supports, two
    cycles (an upright and an upside-down one; references/square.py)."""
    from beamloco.references.square import turnover_quasi_static

    p = spec.pattern
    r = turnover_quasi_static(p.amplitude, p.region, n_cycles=2, length=spec.length, height=spec.height)
    return float(abs(np.mean(r["displacement"])))


def _creep_reference(spec: ModeSpec) -> float:
    """Creep: the bump's excess length (arc - chord) per L, carried once along the beam per cycle while the flat
    parts stick (references/square.py)."""
    from beamloco.references.square import creep_bump

    p = spec.pattern
    return creep_bump(p.amplitude, p.region, length=spec.length, height=spec.height)["excess"] / spec.length


def _helix_roll_reference(spec: ModeSpec) -> float:
    """HelixRoll: no-slip forward speed (m/s) of the helix rolling on its lowest line, h/2 below the centre line
    (references/helix.py)."""
    from beamloco.references.helix import helix_roll_no_slip

    p = spec.pattern
    r = helix_roll_no_slip(p.amplitude, p.n_waves, direction=p.direction, length=spec.length, height=spec.height)
    return r.forward / spec.period


def _climb_reference(spec: ModeSpec) -> float:
    """PillarClimb / PipeClimb: no-slip climb per cycle (m) of the helix coaxial with the cylinder, touching it h/2
    from the centre line (references/helix.py), counted up the cylinder."""
    from beamloco.references.helix import climb_no_slip

    p = spec.pattern
    where = "pillar" if spec.pillar_radius is not None else "pipe"
    r = climb_no_slip(where, amplitude=p.amplitude, n_waves=p.n_waves, direction=p.direction, length=spec.length,
                      height=spec.height)
    return -r.speed if spec.head_down else r.speed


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
    "SandSwim": "scripts/sand_bed.py (its DEM bed runs at ~0.05x real time: the N x dt ladder here would take hours, "
    "and its cost is the grains', not N's; the sand ladder varies grain radius, solver iterations, dt and N)",
}
"""Modes left out of the all-modes runs of :func:`speed_error` and :func:`overhead` (still measured when named), with
the script that benchmarks them instead."""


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


# --------------------------------------------------------------------------------------------------------- ladder
@dataclasses.dataclass(frozen=True)
class Setting:
    """One resolution: N, dt, frame_skip, and any other spec overrides (solver, contact)."""

    n_segments: int
    timestep: float
    frame_skip: int
    extra: tuple[tuple[str, Any], ...] = ()
    reference: bool = False
    """The reference of the error column (:attr:`BenchMode.reference`)."""

    @property
    def overrides(self) -> dict[str, Any]:
        base = {"n_segments": self.n_segments, "timestep": self.timestep, "frame_skip": self.frame_skip}
        return {**base, **dict(self.extra)}

    @property
    def label(self) -> str:
        s = f"N={self.n_segments} dt={self.timestep * 1e3:g}ms skip={self.frame_skip}"
        return s + "".join(f" {k}={v}" for k, v in self.extra)

    def is_default(self, spec: ModeSpec) -> bool:
        return all(getattr(spec, k) == v for k, v in self.overrides.items())


def ladder(
    name: str,
    segments: Sequence[int] = SEGMENTS,
    timesteps: Sequence[float] = TIMESTEPS,
    max_relative_cost: float = MAX_RELATIVE_COST,
    variants: bool = True,
) -> list[Setting]:
    """The settings measured for mode ``name``: the N x dt grid (control period held at the mode's default) within the
    cost limit, the mode's default, and the :attr:`BenchMode.variants` at the default N and dt."""
    spec = MODES[name]
    control_dt = spec.control_dt
    base_cost = spec.n_segments / spec.timestep
    out: list[Setting] = []
    for n in segments:
        for dt in timesteps:
            if n / dt > max_relative_cost * base_cost * (1 + 1e-9):
                continue
            skip = max(1, int(round(control_dt / dt)))
            out.append(Setting(int(n), float(dt), skip))
    default = Setting(spec.n_segments, spec.timestep, spec.frame_skip)
    if default not in out:
        out.append(default)
    ref = bench_mode(name).reference
    if ref:
        finest = max(out, key=lambda s: (s.n_segments, -s.timestep))
        out.append(dataclasses.replace(finest, extra=tuple(sorted(ref)), reference=True))
    if variants:
        for extra in bench_mode(name).variants:
            if all(getattr(spec, k) == v for k, v in extra.items()):
                continue
            out.append(dataclasses.replace(default, extra=tuple(sorted(extra.items()))))
    return out


# ---------------------------------------------------------------------------------------------------- measurement
def measure(name: str, setting: Setting, cycles: float | None = None, seed: int = 0) -> dict[str, Any]:
    """Run the paper gait of ``name`` at ``setting``; the row of the speed-error table (errors filled in later)."""
    bm = bench_mode(name)
    cycles = run_cycles(name) if cycles is None else cycles
    row: dict[str, Any] = {"label": setting.label, **setting.overrides}
    values = []
    for k, probe in enumerate(bm.probes):
        try:
            res_k = run_paper_gait(name, cycles=cycles, seed=seed, **{**setting.overrides, **probe})
        except ValueError as err:  # the spec refuses the setting
            nan = math.nan
            row.update(value=nan, values=[nan], real_time_factor=nan, wall_per_sim_second=nan,
                       warnings=[f"refused: {err}"])
            return row
        finite_k = bool(np.all(np.isfinite(res_k.trajectory)))
        values.append(float(res_k.metrics.get(bm.metric, math.nan)) if finite_k and not res_k.warnings else math.nan)
        if k == 0:
            res, finite = res_k, finite_k
    value = values[0]
    row.update(
        value=value if finite else math.nan,
        values=values,
        real_time_factor=res.real_time_factor,
        wall_per_sim_second=res.wall_seconds / res.sim_seconds if res.sim_seconds > 0 else math.nan,
        sim_seconds=res.sim_seconds,
        control_dt=setting.timestep * setting.frame_skip,
        warnings=list(res.warnings) + ([] if finite else ["non-finite trajectory"]),
        metrics={k: float(v) for k, v in res.metrics.items()},
    )
    return row


def _rel(a: float, b: float | None) -> float:
    if b is None or not (math.isfinite(a) and math.isfinite(b)) or b == 0:
        return math.nan
    return abs(a - b) / abs(b)


def analyse(name: str, rows: list[dict[str, Any]], settings: list[Setting]) -> dict[str, Any]:
    """Fill in errors; pick the finest grid setting and the recommended (cheapest converged) setting."""
    spec = MODES[name]
    bm = bench_mode(name)
    formula = bm.formula(spec) if bm.formula else None
    clean = [i for i, r in enumerate(rows) if not r["warnings"] and math.isfinite(r["value"])]
    grid = [i for i in clean if not settings[i].extra]
    if not grid:
        raise RuntimeError(f"{name}: no grid setting ran without warnings")
    reference = [i for i in clean if settings[i].reference]
    finest = reference[0] if reference else max(grid, key=lambda i: (settings[i].n_segments, -settings[i].timestep))
    refs = rows[finest].get("values", [rows[finest]["value"]])
    for i, r in enumerate(rows):
        # every probe's error is measured on the scale of the mode's own metric (the first probe's value), so a
        # probe whose value is near zero (slithering against the wave) is not judged by a relative error of ~0
        scale0 = abs(refs[0])
        errs = [
            _rel(v, ref) if k == 0 else abs(v - ref) / max(abs(ref), scale0)
            for k, (v, ref) in enumerate(zip(r.get("values", [r["value"]]), refs))
        ]
        r["error_finest"] = max(errs) if errs and all(math.isfinite(e) for e in errs) else math.nan
        r["error_formula"] = _rel(r["value"], formula)
        r["finest"] = i == finest
        r["default"] = settings[i].is_default(spec)
        r["recommended"] = False
    ok = [i for i in clean if rows[i]["error_finest"] <= TOLERANCE]
    best = max(ok, key=lambda i: rows[i]["real_time_factor"])
    rows[best]["recommended"] = True
    default = next((i for i, r in enumerate(rows) if r["default"]), None)
    return {
        "mode": name,
        "metric": bm.metric,
        "unit": bm.unit,
        "cycles": run_cycles(name),
        "settle_cycles": spec.settle_cycles,
        "control_dt": spec.control_dt,
        "note": bm.note,
        "formula": formula,
        "formula_label": bm.formula_label,
        "finest": rows[finest]["label"],
        "recommended": rows[best]["label"],
        "default": rows[default]["label"] if default is not None else None,
        "default_is_recommended": default == best,
        "default_within_tolerance": default is not None and rows[default]["error_finest"] <= TOLERANCE,
        "rows": rows,
    }


def speed_error(
    modes: Iterable[str] | None = None,
    segments: Sequence[int] = SEGMENTS,
    timesteps: Sequence[float] = TIMESTEPS,
    max_relative_cost: float = MAX_RELATIVE_COST,
    variants: bool = True,
    cycles: float | None = None,
    progress: bool = True,
) -> dict[str, Any]:
    """Measure every mode (default: :func:`default_modes`) over its ladder; the results :func:`write_speed_error`
    writes."""
    modes = default_modes() if modes is None else list(modes)
    for name in modes:
        if name not in MODES:
            raise ValueError(f"unknown mode {name!r}; registered modes: {', '.join(MODES)}")
    out: dict[str, Any] = {"machine": _machine(), "tolerance": TOLERANCE, "modes": {}}
    for name in modes:
        settings = ladder(name, segments, timesteps, max_relative_cost, variants)
        rows = []
        for k, s in enumerate(settings):
            t0 = time.perf_counter()
            row = measure(name, s, cycles=cycles)
            rows.append(row)
            if progress:
                warn = f" {row['warnings']}" if row["warnings"] else ""
                print(
                    f"[{name} {k + 1}/{len(settings)}] {s.label}: {bench_mode(name).metric}={row['value']:.5g} "
                    f"rtf={row['real_time_factor']:.3g} ({time.perf_counter() - t0:.1f} s){warn}",
                    file=sys.stderr,
                    flush=True,
                )
        out["modes"][name] = analyse(name, rows, settings)
    return out


def _machine() -> dict[str, Any]:
    return {
        "cpus": os.cpu_count(),
        "processor": platform.processor() or platform.machine(),
        "python": platform.python_version(),
        "mujoco": mujoco.__version__,
        "versions": versions_record(),
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
    }


# ------------------------------------------------------------------------------------------------------- writing
def _fmt(x: Any, spec: str = ".3g") -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return format(x, spec)


def _pct(x: float | None) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{100 * x:.1f} %"


def speed_error_markdown(results: dict[str, Any]) -> str:
    tol = results["tolerance"]
    lines = [
        "# Speed against error",
        "",
        f"Produced by `scripts/bench_speed_error.py` (`beamloco bench speed-error`) on {results['machine']['date']}, "
        f"{results['machine']['cpus']} CPUs; {versions_line(results['machine']['versions'])}. "
        "Real-time factor (RTF) = simulated seconds per wall second of `env.step` (one run each, on a shared machine: "
        "timings carry a few to tens of percent of noise). "
        f"**recommended** = the cheapest setting within {100 * tol:g} % of the finest, without physics warnings; "
        "**default** = the mode's registered setting; **finest** = the reference.",
        "",
    ]
    for name, res in results["modes"].items():
        unit = f" ({res['unit']})" if res["unit"] else ""
        lines += [f"## {name}", ""]
        lines.append(
            f"Key metric: `{res['metric']}`{unit}, {res['note'] or 'paper gait'}; {res['cycles']:g} cycles per run, "
            f"control period {1e3 * res['control_dt']:g} ms held constant (`frame_skip` = control period / dt). "
            f"Paper formula: {res['formula_label'] or '-'}"
            + (f" = {res['formula']:.4g}{unit}." if res["formula"] is not None else ".")
        )
        lines.append("")
        verdict = (
            "the default **is** the recommended setting."
            if res["default_is_recommended"]
            else (
                f"the default ({res['default']}) is "
                + (
                    "within tolerance but not the cheapest; "
                    if res["default_within_tolerance"]
                    else "**not** within tolerance; "
                )
                + f"recommended: {res['recommended']}."
            )
        )
        lines += [f"Finest: {res['finest']}. Recommended: {res['recommended']}. Verdict: {verdict}", ""]
        lines.append(
            f"| N | dt (ms) | skip | other | {res['metric']} | err vs finest | err vs formula | RTF "
            "| wall s / sim s | |"
        )
        lines.append("|---:|---:|---:|---|---:|---:|---:|---:|---:|---|")
        for r in res["rows"]:
            extra = ", ".join(
                f"{k}={r[k]}" for k in r if k in ("contact_timeconst", "solver", "solver_iterations", "integrator")
            )
            marks = [m for m in ("default", "recommended", "finest") if r.get(m)]
            marks = [f"**{m}**" for m in marks]
            if r["warnings"]:
                marks.append("warning: " + "; ".join(r["warnings"])[:80])
            lines.append(
                f"| {r['n_segments']} | {1e3 * r['timestep']:g} | {r['frame_skip']} | {extra} | "
                f"{_fmt(r['value'], '.4g')} | "
                f"{_pct(r['error_finest'])} | {_pct(r['error_formula'])} | {_fmt(r['real_time_factor'])} | "
                f"{_fmt(r['wall_per_sim_second'])} | {' '.join(marks)} |"
            )
        lines.append("")
    if results.get("plot"):
        lines += [f"![error against real-time factor]({Path(results['plot']).name})", ""]
    return "\n".join(lines)


def plot_speed_error(results: dict[str, Any], path: Path) -> Path | None:
    """Error against real-time factor, one curve per mode (the Pareto front joined; default starred)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (pip install beamloco[plot]); no plot", file=sys.stderr)
        return None
    fig, ax = plt.subplots(figsize=(7, 4.5))
    floor = 1e-3  # the finest setting has error 0: draw it at the floor of the log axis
    for k, (name, res) in enumerate(results["modes"].items()):
        colour = f"C{k}"
        rows = [r for r in res["rows"] if math.isfinite(r["error_finest"]) and not r["warnings"]]
        x = np.array([r["real_time_factor"] for r in rows])
        y = np.maximum([r["error_finest"] for r in rows], floor)
        ax.scatter(x, y, s=14, color=colour, alpha=0.5)
        order = np.argsort(-x)  # Pareto front: from fastest to slowest, keep points that lower the error
        front, best = [], math.inf
        for i in order:
            if y[i] < best:
                front.append(i)
                best = y[i]
        ax.plot(x[front], y[front], "-", color=colour, label=f"{name} ({res['metric']})")
        for r in rows:
            if r["default"]:
                ax.scatter([r["real_time_factor"]], [max(r["error_finest"], floor)], marker="*", s=160, color=colour,
                           edgecolor="k", zorder=5)
            if r["recommended"] and not r["default"]:
                ax.scatter([r["real_time_factor"]], [max(r["error_finest"], floor)], marker="o", s=70,
                           facecolor="none", edgecolor="k", zorder=5)
    ax.axhline(results["tolerance"], color="grey", ls="--", lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("real-time factor (simulated s per wall s)")
    ax.set_ylabel("relative error of key metric vs finest")
    ax.set_title("beamloco: speed against error (star = default, circle = recommended)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _json_default(x: Any) -> Any:
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    return str(x)


def _clean(obj: Any) -> Any:
    """NaN/inf -> None so the JSON is standard."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    return obj


def write_report(path: Path | str, text: str, data: Any = None, echo: bool = True) -> Path:
    """A script's Markdown report: written to ``path`` (folders made) with a last line naming the versions it ran
    under (:mod:`beamloco.versions`), ``data`` as JSON beside it (same name, ``.json``, with a ``versions`` entry)
    when given, and the text printed unless ``echo`` is False."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    record = versions_record()
    text = f"{text.rstrip()}\n\nVersions: {versions_line(record)}.\n"
    path.write_text(text)
    if data is not None:
        data = {**data, "versions": record} if isinstance(data, dict) else {"versions": record, "data": data}
        path.with_suffix(".json").write_text(json.dumps(data, indent=1, default=str))
    if echo:
        print(text)
    return path


def parts_report(argv: list[str] | None, doc: str, parts: dict[str, Callable[[float], tuple[list[str], Any]]],
                 header: Callable[[float], list[str]], out: Path, cycles: float, script: str) -> str:
    """The shared command line of the analysis scripts made of parts: ``--part`` (repeatable; default all),
    ``--cycles`` (periods per run), ``--out``; runs each chosen ``parts[name](cycles) -> (lines, data)`` below
    ``header(cycles)``, appends the wall time and writes the report (:func:`write_report`)."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--part", action="append", choices=list(parts), help="which part (repeatable; default all)")
    ap.add_argument("--cycles", type=float, default=cycles, help="periods per MuJoCo run (first one discarded)")
    ap.add_argument("--out", type=Path, default=out)
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    lines = header(args.cycles)
    data: dict[str, Any] = {}
    for name in args.part or list(parts):
        part_lines, data[name] = parts[name](args.cycles)
        lines += part_lines + [""]
    lines.append(f"Wall time {time.perf_counter() - t0:.0f} s (`python {script}`).")
    text = "\n".join(lines)
    write_report(args.out, text, data)
    return text


def write_speed_error(results: dict[str, Any], out_dir: Path | str = "results", plot: bool = True) -> dict[str, Path]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {}
    if plot:
        p = plot_speed_error(results, out_dir / "speed_error.png")
        if p is not None:
            results["plot"] = str(p)
            paths["png"] = p
    paths["md"] = out_dir / "speed_error.md"
    paths["md"].write_text(speed_error_markdown(results))
    paths["json"] = out_dir / "speed_error.json"
    paths["json"].write_text(json.dumps(_clean(results), indent=1, default=_json_default))
    return paths


# ------------------------------------------------------------------------------------------------------ overhead
def _clock() -> float:
    """CPU time of this process (s): the overhead ratios compare two loops of the same process, and CPU time is far
    less disturbed than wall time by other processes on a shared machine.  (Profile parts use it too.)"""
    return time.process_time()


def env_overhead(mode: str, steps: int = 200, repeats: int = 5, **overrides: Any) -> dict[str, Any]:
    """``BeamEnv.step`` (and through ``gymnasium.make``) against raw ``mj_step(nstep=frame_skip)`` on the same model.

    The actions of one paper-gait episode are recorded, then replayed by the env and, as raw MuJoCo, by writing the same
    controls and Poisson edge positions (``geom_pos``) and calling ``mj_step`` from the same initial state with the
    same step refinement (``info["substeps"]``: the jumps' landings), so both integrate the same trajectory.  Best of
    ``repeats``, interleaved.  ``ratio`` is raw time / env time (1 = no overhead).
    """
    import gymnasium

    env = BeamEnv(mode, **overrides)
    spec = env.mode
    policy = paper_gait(env)
    obs, _ = env.reset(seed=0)
    actions, ctrls, geoms, substeps = [], [], [], []
    m, d = env.model, env.data
    for _ in range(steps):
        a = policy(obs)
        actions.append(a)
        obs, _, _, _, info = env.step(a)
        ctrls.append(d.ctrl.copy())
        geoms.append(m.geom_pos.copy())  # the Poisson edge heights the step used: raw replays them too
        substeps.append(info["substeps"])

    def run_env(e: Any) -> float:
        e.reset(seed=0)
        t0 = _clock()
        for a in actions:
            e.step(a)
        return _clock() - t0

    sig = mujoco.mjtState.mjSTATE_INTEGRATION
    env.reset(seed=0)
    state0 = np.empty(mujoco.mj_stateSize(m, sig))
    mujoco.mj_getState(m, d, state0, sig)
    geom0 = m.geom_pos.copy()

    def run_raw() -> float:
        mujoco.mj_setState(m, d, state0, sig)
        m.geom_pos[:] = geom0
        mujoco.mj_forward(m, d)
        t0 = _clock()
        for c, g, r in zip(ctrls, geoms, substeps):
            d.ctrl[:] = c
            m.geom_pos[:] = g
            if r == 1:
                mujoco.mj_step(m, d, nstep=spec.frame_skip)
            else:
                m.opt.timestep = spec.timestep / r
                mujoco.mj_step(m, d, nstep=spec.frame_skip * r)
                m.opt.timestep = spec.timestep
        return _clock() - t0

    wrapped = gymnasium.make(spec.env_id, **overrides)
    t_env, t_raw, t_gym = math.inf, math.inf, math.inf
    for _ in range(repeats):
        t_raw = min(t_raw, run_raw())
        t_env = min(t_env, run_env(env))
        t_gym = min(t_gym, run_env(wrapped))
    profile = profile_step(env, actions[len(actions) // 2])
    wrapped.close()
    env.close()
    return {
        "env": spec.env_id,
        "n_segments": spec.n_segments,
        "timestep": spec.timestep,
        "frame_skip": spec.frame_skip,
        "steps": steps,
        "refined_steps": sum(r > 1 for r in substeps),
        "raw_us_per_step": 1e6 * t_raw / steps,
        "env_us_per_step": 1e6 * t_env / steps,
        "gym_us_per_step": 1e6 * t_gym / steps,
        "ratio": t_raw / t_env,
        "ratio_gym_make": t_raw / t_gym,
        "profile_us": profile,
    }


def profile_step(env: BeamEnv, action: np.ndarray, n: int = 2000) -> dict[str, float]:
    """Microseconds per call of each Python part of ``BeamEnv.step`` at the env's current state (no physics step)."""
    clipped = env._checked_action(action).copy()
    qvel = env._v_qvel

    def warning_check() -> Any:  # BeamEnv.step's own check (at a calm state it changes nothing)
        return env._physics_check(float(qvel @ qvel), 1)

    parts: dict[str, Callable[[], Any]] = {
        "action checks + clip": lambda: env._checked_action(action),
        "ctrl from action": lambda: env._write_ctrl(clipped),
        "Poisson edge update": env._update_contact_geometry,
        "warning check": warning_check,
        "observation": env._get_obs,
    }
    out = {}
    for name, fn in parts.items():
        fn()
        t0 = _clock()
        for _ in range(n):
            fn()
        out[name] = 1e6 * (_clock() - t0) / n
    return out


def swimmer_overhead(steps: int = 2000, repeats: int = 5) -> dict[str, Any]:
    """The peer: Gymnasium ``Swimmer-v5`` ``env.step`` against ``mj_step(nstep=frame_skip)`` on its own model."""
    import gymnasium

    env = gymnasium.make("Swimmer-v5")
    base = env.unwrapped
    m, d, skip = base.model, base.data, base.frame_skip
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (steps,) + env.action_space.shape).astype(env.action_space.dtype)

    def run_env() -> float:
        env.reset(seed=0)
        t0 = _clock()
        for a in actions:
            env.step(a)
        return _clock() - t0

    def run_raw() -> float:
        env.reset(seed=0)
        t0 = _clock()
        for a in actions:
            d.ctrl[:] = a
            mujoco.mj_step(m, d, nstep=skip)
        return _clock() - t0

    t_env, t_raw = math.inf, math.inf
    for _ in range(repeats):
        t_raw = min(t_raw, run_raw())
        t_env = min(t_env, run_env())
    env.close()
    return {
        "env": "Swimmer-v5 (gymnasium.make)",
        "frame_skip": skip,
        "steps": steps,
        "raw_us_per_step": 1e6 * t_raw / steps,
        "env_us_per_step": 1e6 * t_env / steps,
        "ratio": t_raw / t_env,
    }


# --------------------------------------------------------------------------------------------------------- batch
def batch_speedup(
    mode: str = "Slither",
    sweep: Sequence[dict[str, Any]] = ({"poisson": -0.3}, {"poisson": 0.0}, {"poisson": 0.3}, {"poisson": -0.5}),
    cycles: float = 1.0,
    nthread: int = 2,
    repeats: int = 3,
) -> dict[str, Any]:
    """A ``reproduce``-style sweep of ``mode`` stepped sequentially through ``BeamEnv`` and through
    ``mujoco.batch.Batch`` on ``nthread`` threads.

    ``Batch`` cannot run Python inside ``step(nstep)``, so the batch is stepped one control period at a time
    (``nstep=frame_skip``); in between, the paper gait's controls and the Poisson edge heights of every simulation are
    computed at once with numpy and written into the batch's state and the simulations' own models (``set_models``),
    exactly as ``BeamEnv.step`` does -- so the trajectories match the sequential loop bit for bit (checked) unless
    the env refines its step under fast motion (``info["substeps"] > 1``), which one ``Batch.step`` cannot do per
    simulation: ``env_refined_steps`` counts those env steps, and the comparison then says so.
    """
    envs = [BeamEnv(mode, **over) for over in sweep]
    spec0 = envs[0].mode
    n_ctrl = int(round(cycles * spec0.period / spec0.control_dt))
    for e in envs:
        key = (e.mode.frame_skip, e.mode.n_segments, e.mode.timestep)
        if key != (spec0.frame_skip, spec0.n_segments, spec0.timestep):
            raise ValueError("a batched sweep needs one N, timestep and frame_skip")
        if e._medium is not None:
            raise ValueError(f"{e.mode.name} with medium={e.mode.medium!r}: its medium hook (surface buoyancy, granular "
                             "forces) is not replayed between batched control steps")

    refined = 0  # env steps the sequential loop ran refined (fast motion), which Batch cannot replay

    def sequential() -> tuple[float, np.ndarray]:  # the environment loop that reproduce runs
        nonlocal refined
        t0 = time.perf_counter()
        final, refined = [], 0
        for e in envs:
            policy = paper_gait(e)
            obs, _ = e.reset(seed=0)
            for _ in range(n_ctrl):
                obs, _, _, _, info = e.step(policy(obs))
                refined += info["substeps"] > 1
            final.append(e.data.qpos.copy())
        return time.perf_counter() - t0, np.array(final)

    def batched(threads: int) -> tuple[float, np.ndarray]:
        from mujoco import batch as mjbatch

        for e in envs:
            e.reset(seed=0)
        b = mjbatch.Batch(envs[0].model, nsim=len(envs), nthread=threads)
        b.set_models([e.model for e in envs])
        sig = mujoco.mjtState.mjSTATE_INTEGRATION
        if b.nstate != mujoco.mj_stateSize(envs[0].model, sig):
            raise RuntimeError("unexpected batch state layout")
        for i, e in enumerate(envs):
            mujoco.mj_getState(e.model, e.data, b.state[i], sig)
        qpos, ctrl, times = b.bind("qpos"), b.bind("ctrl"), b.bind("time")
        hook = _EdgeHook(envs)
        limit = envs[0].ctrl_limit
        t0 = time.perf_counter()
        for _ in range(n_ctrl):
            for i, e in enumerate(envs):  # controls: the paper gait at mid control period, as paper_gait + step do
                t_bar = (times[i] + 0.5 * e.mode.control_dt) / e.mode.period
                u = np.clip(gait_targets(e.mode, e.layout.joint_s_bar, t_bar) / limit, -1.0, 1.0).astype(np.float32)
                ctrl[i] = e.actuator_controls(np.clip(u.astype(np.float64), -1.0, 1.0))
            hook(qpos)
            b.step(nstep=spec0.frame_skip)
        wall = time.perf_counter() - t0
        if np.any(b.warning[:, :, 1] > 0):
            raise RuntimeError("physics warnings in the batch")
        return wall, qpos.copy()

    t_seq, t_b1, t_bn = math.inf, math.inf, math.inf
    for _ in range(repeats):  # interleaved, best of repeats: the machine may be shared
        t, seq = sequential()
        t_seq = min(t_seq, t)
        t, q1 = batched(1)
        t_b1 = min(t_b1, t)
        t, qn = batched(nthread)
        t_bn = min(t_bn, t)
    for e in envs:
        e.close()
    return {
        "mode": mode,
        "nsim": len(envs),
        "sweep": [dict(s) for s in sweep],
        "control_steps": n_ctrl,
        "sim_seconds_each": n_ctrl * spec0.control_dt,
        "sequential_env_s": t_seq,
        "batch_1thread_s": t_b1,
        "batch_nthread_s": t_bn,
        "nthread": nthread,
        "repeats": repeats,
        "load_average": os.getloadavg()[0] if hasattr(os, "getloadavg") else None,
        "speedup_vs_sequential_env": t_seq / t_bn,
        "speedup_threads": t_b1 / t_bn,
        "max_abs_diff_qpos_vs_sequential": float(np.max(np.abs(qn - seq))),
        "bit_identical": bool(np.array_equal(qn, seq) and np.array_equal(q1, seq)),
        "env_refined_steps": refined,
        "env_steps": n_ctrl * len(envs),
    }


def batch_identity(b: dict[str, Any]) -> str:
    """The "identical to env loop" cell of one :func:`batch_speedup` result, with the reason when it is not."""
    if b["bit_identical"]:
        return "yes"
    why = f"no (max diff {b['max_abs_diff_qpos_vs_sequential']:.2g})"
    if b.get("env_refined_steps"):
        why += f"; the env refined {b['env_refined_steps']} of {b['env_steps']} steps, one Batch.step cannot"
    return why


class _EdgeHook:
    """The Poisson edge update between control steps of a batch: each simulation's own
    :meth:`BeamEnv._update_contact_geometry` on the batch's current ``qpos`` (one implementation, ~10 us each)."""

    def __init__(self, envs: Sequence[BeamEnv]) -> None:
        self.envs = envs
        self.active = envs[0].mode.contact == "edges"

    def __call__(self, qpos: np.ndarray) -> None:
        if not self.active:
            return
        for i, e in enumerate(self.envs):
            e.data.qpos[:] = qpos[i]
            e._update_contact_geometry()


def overhead_markdown(res: dict[str, Any]) -> str:
    lines = [
        "# Environment overhead and batched stepping",
        "",
        f"Produced by `scripts/bench_overhead.py` (`beamloco bench overhead`) on {res['machine']['date']}, "
        f"{res['machine']['cpus']} CPUs; {versions_line(res['machine']['versions'])}. Overhead: CPU time of the process "
        f"(`time.process_time`), best of {res['repeats']} interleaved repeats. Batch: wall time.",
        "",
        "## env.step against raw mj_step",
        "",
        "ratio = raw time / env time on the same model, state, controls, edge positions and frame skip "
        "(1.0 = no overhead; target >= 0.95).",
        "",
        "| env | N | dt (ms) | skip | raw us/step | env us/step | ratio | via gymnasium.make us/step | ratio |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in res["beamloco"]:
        lines.append(
            f"| {r['env']} | {r['n_segments']} | {1e3 * r['timestep']:g} | {r['frame_skip']} | "
            f"{r['raw_us_per_step']:.1f} | {r['env_us_per_step']:.1f} | **{r['ratio']:.3f}** | "
            f"{r['gym_us_per_step']:.1f} | {r['ratio_gym_make']:.3f} |"
        )
    s = res["peer"]
    lines.append(
        f"| {s['env']} (peer) | - | - | {s['frame_skip']} | {s['raw_us_per_step']:.1f} | {s['env_us_per_step']:.1f} | "
        f"**{s['ratio']:.3f}** | - | - |"
    )
    lines += ["", "### Where the Python time of BeamEnv.step goes (us per call)", ""]
    names = list(res["beamloco"][0]["profile_us"])
    lines.append("| env | " + " | ".join(names) + " |")
    lines.append("|---|" + "---:|" * len(names))
    for r in res["beamloco"]:
        lines.append(f"| {r['env']} | " + " | ".join(f"{r['profile_us'][k]:.1f}" for k in names) + " |")
    if res.get("batch"):
        lines += [
            "",
            "## Batched stepping (mujoco.batch.Batch), chunked per control step",
            "",
            "A reproduce-style sweep: the simulations of one mode stepped one control period at a time on a thread "
            "pool, "
            "the gait controls and Poisson edge heights computed for all simulations with numpy in between. Wall time, "
            f"best of {res['batch'][0]['repeats'] if res['batch'] else '-'} interleaved repeats; 1-minute load average "
            f"during the run: {_fmt(res['batch'][0]['load_average'], '.2f') if res['batch'] else '-'} on "
            f"{res['machine']['cpus']} CPUs "
            "(a load near the CPU count leaves no core free for the second thread).",
            "",
            "| mode | sims | sim s each | sequential env loop (s) | Batch 1 thread (s) | Batch 2 threads (s) | "
            "speed-up vs env loop | thread speed-up | identical to env loop |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---|",
        ]
        for b in res["batch"]:
            same = batch_identity(b)
            lines.append(
                f"| {b['mode']} {', '.join(f'{k}={v}' for s in b['sweep'][:1] for k, v in s.items())}... | "
                f"{b['nsim']} | "
                f"{b['sim_seconds_each']:g} | {b['sequential_env_s']:.2f} | {b['batch_1thread_s']:.2f} | "
                f"{b['batch_nthread_s']:.2f} | **{b['speedup_vs_sequential_env']:.2f}x** | "
                f"{b['speedup_threads']:.2f}x | {same} |"
            )
    lines.append("")
    return "\n".join(lines)


def overhead(
    modes: Iterable[str] | None = None,
    repeats: int = 5,
    steps: dict[str, int] | None = None,
    batch: bool = True,
    batch_cycles: float = 0.5,
    batch_modes: Iterable[str] | None = None,
) -> dict[str, Any]:
    modes = default_modes() if modes is None else list(modes)
    batch_modes = [m for m in modes if MODES[m].medium in ("ground", "water")] if batch_modes is None else list(batch_modes)
    steps = steps or {}
    res: dict[str, Any] = {"machine": _machine(), "repeats": repeats, "beamloco": []}
    for name in modes:
        spec = MODES[name]
        n = steps.get(name, max(50, min(500, int(round(3.0 / spec.control_dt)))))
        res["beamloco"].append(env_overhead(name, steps=n, repeats=repeats))
    res["peer"] = swimmer_overhead(repeats=repeats)
    if batch:
        res["batch"] = []
        for name in batch_modes:
            spec = MODES[name]
            if name == "Slither":
                sweep = ({"poisson": -0.3}, {"poisson": 0.0}, {"poisson": 0.3}, {"poisson": -0.5})
            elif name == "Crawl":
                sweep = tuple({"tail_friction": mu} for mu in (0.05, 0.1, 0.2, 0.4))
            else:
                sweep = ({}, {}, {}, {})
            res["batch"].append(batch_speedup(name, sweep, cycles=batch_cycles * max(1.0, 4.0 / spec.period)))
    return res


def write_overhead(res: dict[str, Any], out_dir: Path | str = "results") -> dict[str, Path]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    md, js = out_dir / "overhead.md", out_dir / "overhead.json"
    md.write_text(overhead_markdown(res))
    js.write_text(json.dumps(_clean(res), indent=1, default=_json_default))
    return {"md": md, "json": js}


# ---------------------------------------------------------------------------------------------------------- CLI
def _floats(text: str) -> list[float]:
    return [float(x) for x in text.split(",") if x]


def main(argv: Sequence[str] | None = None) -> int:
    """``beamloco bench [speed-error|overhead] [options]``."""
    p = argparse.ArgumentParser(prog="beamloco bench", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="what")
    se = sub.add_parser("speed-error", help="speed against error over N x dt (default)")
    se.add_argument("--modes", type=lambda s: s.split(","), default=None, help="comma-separated modes (default: all)")
    se.add_argument("--segments", type=lambda s: [int(x) for x in s.split(",")], default=list(SEGMENTS))
    se.add_argument("--timesteps-ms", type=_floats, default=[1e3 * t for t in TIMESTEPS])
    se.add_argument(
        "--max-cost", type=float, default=MAX_RELATIVE_COST, help="skip settings costlier than this x default"
    )
    se.add_argument("--no-variants", action="store_true", help="only the N x dt grid")
    se.add_argument("--cycles", type=float, default=None, help="gait periods per run (default: per mode)")
    se.add_argument("--out", default="results")
    se.add_argument("--no-plot", action="store_true")
    ov = sub.add_parser("overhead", help="env.step vs raw mj_step, Swimmer-v5 peer, batched stepping")
    ov.add_argument("--modes", type=lambda s: s.split(","), default=None)
    ov.add_argument("--repeats", type=int, default=5)
    ov.add_argument("--no-batch", action="store_true")
    ov.add_argument("--batch-cycles", type=float, default=0.5, help="gait periods (x 4 s / P) per simulation")
    ov.add_argument("--batch-modes", type=lambda s: s.split(","), default=None, help="default: --modes")
    ov.add_argument("--out", default="results")
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] not in ("speed-error", "overhead", "-h", "--help"):
        argv = ["speed-error", *argv]
    args = p.parse_args(argv)
    if args.what == "overhead":
        res = overhead(args.modes, repeats=args.repeats, batch=not args.no_batch, batch_cycles=args.batch_cycles,
                       batch_modes=args.batch_modes)
        paths = write_overhead(res, args.out)
        print(paths["md"].read_text())
        return 0
    res = speed_error(
        args.modes,
        segments=args.segments,
        timesteps=[t * 1e-3 for t in args.timesteps_ms],
        max_relative_cost=args.max_cost,
        variants=not args.no_variants,
        cycles=args.cycles,
    )
    paths = write_speed_error(res, args.out, plot=not args.no_plot)
    for name, r in res["modes"].items():
        rec = next(x for x in r["rows"] if x["recommended"])
        print(f"{name}: recommended {r['recommended']} (rtf {rec['real_time_factor']:.3g}, "
              f"err {_pct(rec['error_finest'])}); "
              f"default {r['default']}{' = recommended' if r['default_is_recommended'] else ''}")
    print("wrote " + ", ".join(str(v) for v in paths.values()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
