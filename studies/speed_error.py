"""Speed against error: every mode's paper gait over a ladder of resolutions, the recommended setting of each.

:func:`speed_error` runs a mode's paper gait (:func:`beamloco.envs.runner.run_paper_gait`) over a ladder of
resolutions -- number of segments N x physics timestep dt, with ``frame_skip`` chosen to keep the control period
``timestep * frame_skip`` of the mode's default, plus solver / contact variants at the default resolution -- and
records the real-time factor (simulated seconds per wall second) and the mode's key metric
(:mod:`beamloco.studies.bench_modes`), with its error relative to the finest setting and to the paper's formula (or
an independent reference) where there is one.  The *recommended* setting is the cheapest one (highest real-time
factor) within :data:`TOLERANCE` of the finest, without physics warnings.

Command line: ``beamloco study speed-error [--modes M,N] [--segments 10,20] [--timesteps-ms 1,2] ...`` (also
``beamloco bench speed-error``).  Writes ``results/speed_error.md``, ``.json`` and, when matplotlib is installed
(``pip install beamloco[plot]``), ``.png`` (``--out`` names the folder).  Timings are wall-clock on whatever machine
runs them; other processes on a shared machine make them noisy (a few percent to tens of percent), so the report
records the machine's CPU count and the settings used.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np

from beamloco.envs.modes import MODES, ModeSpec
from beamloco.envs.runner import run_paper_gait
from beamloco.executor import EXECUTORS, run_tasks
from beamloco.studies.bench_modes import bench_mode, default_modes, formula_value, run_cycles
from beamloco.studies.harness import Report, Study, clean, fmt, machine, pct, warned, write_report
from beamloco.studies.harness import progress as report_progress

TOLERANCE = 0.05
"""Largest relative error of the key metric, against the finest setting, for a setting to count as converged."""

SEGMENTS = (10, 20, 40, 80)
"""Default ladder of segment counts N."""
TIMESTEPS = (0.00025, 0.0005, 0.001, 0.002, 0.004)
"""Default ladder of physics timesteps dt (s)."""
MAX_RELATIVE_COST = 8.0
"""Settings whose estimated cost (N / dt) exceeds this multiple of the mode default's are skipped."""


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
    formula = formula_value(bm, spec)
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
    jobs: int = 1,
    executor: str = "process",
) -> dict[str, Any]:
    """Measure every mode (default: :func:`default_modes`) over its ladder; the results :func:`write_speed_error`
    writes.  ``jobs`` > 1 or ``executor="ray"``: the rungs of all modes run ``jobs`` at a time in worker processes or
    on a Ray cluster (:mod:`beamloco.executor`); the metrics are those of a serial run, the real-time factors carry
    the sharing of the cores (serial: one run at a time, the cleanest timings)."""
    modes = default_modes() if modes is None else list(modes)
    for name in modes:
        if name not in MODES:
            raise ValueError(f"unknown mode {name!r}; registered modes: {', '.join(MODES)}")
    out: dict[str, Any] = {"machine": machine(), "tolerance": TOLERANCE, "jobs": jobs, "executor": executor,
                           "modes": {}}
    ladders = {name: ladder(name, segments, timesteps, max_relative_cost, variants) for name in modes}
    tasks = [(name, s, cycles) for name in modes for s in ladders[name]]

    def shown(k: int, row: dict[str, Any], seconds: float) -> None:
        name, s, _ = tasks[k]
        if progress:
            report_progress(f"[{name} {ladders[name].index(s) + 1}/{len(ladders[name])}] {s.label}: "
                            f"{bench_mode(name).metric}={row['value']:.5g} rtf={row['real_time_factor']:.3g} "
                            f"({seconds:.1f} s){warned(row['warnings'])}")

    rows: dict[int, dict[str, Any]] = {}
    t0 = time.perf_counter()
    if jobs == 1 and executor == "process":
        for k, task in enumerate(tasks):
            rows[k] = measure(*task)
            shown(k, rows[k], time.perf_counter() - t0)
            t0 = time.perf_counter()
    else:
        for k, row in run_tasks(measure, tasks, jobs=jobs, executor=executor):
            if isinstance(row, BaseException):  # a rung whose worker died or that raised: no value, the reason
                name, s, _ = tasks[k]
                row = {"label": s.label, **s.overrides, "value": math.nan, "values": [math.nan],
                       "real_time_factor": math.nan, "wall_per_sim_second": math.nan,
                       "warnings": [f"failed: {type(row).__name__}: {row}"]}
            rows[k] = row
            shown(k, row, time.perf_counter() - t0)
    k = 0
    for name in modes:
        n = len(ladders[name])
        out["modes"][name] = analyse(name, [rows[k + j] for j in range(n)], ladders[name])
        k += n
    return out


# ------------------------------------------------------------------------------------------------------- writing
def speed_error_markdown(results: dict[str, Any]) -> str:
    tol = results["tolerance"]
    lines = [
        "# Speed against error",
        "",
        f"Measured on {results['machine']['date']}, {results['machine']['cpus']} CPUs. "
        "Real-time factor (RTF) = simulated seconds per wall second of `env.step` (one run each, on a shared machine: "
        "timings carry a few to tens of percent of noise). "
        f"**recommended** = the cheapest setting within {100 * tol:g} % of the finest, without physics warnings; "
        "**default** = the mode's registered setting; **finest** = the reference.",
        "",
    ]
    for name, res in results["modes"].items():
        lines += mode_section(name, res)
    if results.get("plot"):
        lines += [f"![error against real-time factor]({Path(results['plot']).name})", ""]
    return "\n".join(lines)


def mode_section(name: str, res: dict[str, Any]) -> list[str]:
    """One mode's heading, key metric, verdict and ladder table."""
    unit = f" ({res['unit']})" if res["unit"] else ""
    lines = [f"## {name}", ""]
    lines.append(
        f"Key metric: `{res['metric']}`{unit}, {res['note'] or 'paper gait'}; {res['cycles']:g} cycles per run, "
        f"control period {1e3 * res['control_dt']:g} ms held constant (`frame_skip` = control period / dt). "
        f"Paper formula: {res['formula_label'] or '-'}"
        + (f" = {res['formula']:.4g}{unit}." if res["formula"] is not None else ".")
    )
    lines.append("")
    lines += [f"Finest: {res['finest']}. Recommended: {res['recommended']}. Verdict: {verdict(res)}", ""]
    lines.append(
        f"| N | dt (ms) | skip | other | {res['metric']} | err vs finest | err vs formula | RTF "
        "| wall s / sim s | |"
    )
    lines.append("|---:|---:|---:|---|---:|---:|---:|---:|---:|---|")
    lines += [ladder_row(r) for r in res["rows"]]
    lines.append("")
    return lines


def verdict(res: dict[str, Any]) -> str:
    """Whether the mode's default is the recommended setting, within tolerance, or neither."""
    if res["default_is_recommended"]:
        return "the default **is** the recommended setting."
    within = ("within tolerance but not the cheapest; " if res["default_within_tolerance"]
              else "**not** within tolerance; ")
    return f"the default ({res['default']}) is {within}recommended: {res['recommended']}."


def ladder_row(r: dict[str, Any]) -> str:
    extra = ", ".join(
        f"{k}={r[k]}" for k in r if k in ("contact_timeconst", "solver", "solver_iterations", "integrator")
    )
    marks = [f"**{m}**" for m in ("default", "recommended", "finest") if r.get(m)]
    if r["warnings"]:
        marks.append("warning: " + "; ".join(r["warnings"])[:80])
    return (
        f"| {r['n_segments']} | {1e3 * r['timestep']:g} | {r['frame_skip']} | {extra} | "
        f"{fmt(r['value'], '.4g', '-')} | "
        f"{pct(r['error_finest'])} | {pct(r['error_formula'])} | {fmt(r['real_time_factor'], '.3g', '-')} | "
        f"{fmt(r['wall_per_sim_second'], '.3g', '-')} | {' '.join(marks)} |"
    )


def plot_speed_error(results: dict[str, Any], path: Path) -> Path | None:
    """Error against real-time factor, one curve per mode (the Pareto front joined; default starred)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        report_progress("matplotlib is not installed (pip install beamloco[plot]); no plot")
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


def write_speed_error(results: dict[str, Any], out_dir: Path | str = "results", plot: bool = True) -> dict[str, Path]:
    """``speed_error.md`` and ``.json`` (:func:`~beamloco.studies.harness.write_report`) and, when ``plot`` and
    matplotlib is installed, ``speed_error.png`` in ``out_dir``."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {}
    if plot:
        p = plot_speed_error(results, out_dir / "speed_error.png")
        if p is not None:
            results["plot"] = str(p)
            paths["png"] = p
    paths["md"] = write_report(out_dir / "speed_error.md", speed_error_markdown(results), clean(results), echo=False)
    paths["json"] = paths["md"].with_suffix(".json")
    return paths


# ---------------------------------------------------------------------------------------------------------- study
def _floats(text: str) -> list[float]:
    return [float(x) for x in text.split(",") if x]


def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--modes", type=lambda s: s.split(","), default=None, help="comma-separated modes (default: all "
                    "but those with a study of their own)")
    ap.add_argument("--segments", type=lambda s: [int(x) for x in s.split(",")], default=list(SEGMENTS),
                    help="comma-separated segment counts N")
    ap.add_argument("--timesteps-ms", type=_floats, default=[1e3 * t for t in TIMESTEPS],
                    help="comma-separated physics timesteps (ms)")
    ap.add_argument("--max-cost", type=float, default=MAX_RELATIVE_COST,
                    help="skip settings costlier (N / dt) than this x the default")
    ap.add_argument("--no-variants", action="store_true", help="only the N x dt grid")
    ap.add_argument("--cycles", type=float, default=None, help="gait periods per run (default: per mode)")
    ap.add_argument("--no-plot", action="store_true")
    ap.add_argument("--jobs", type=int, default=1, help="rungs run at once (default 1: the cleanest timings)")
    ap.add_argument("--executor", choices=EXECUTORS, default="process",
                    help="local worker processes (default) or a Ray cluster (RAY_ADDRESS, or a local one)")


def _measure(args: argparse.Namespace) -> Report:
    res = speed_error(args.modes, segments=args.segments, timesteps=[t * 1e-3 for t in args.timesteps_ms],
                      max_relative_cost=args.max_cost, variants=not args.no_variants, cycles=args.cycles,
                      jobs=args.jobs, executor=args.executor)
    if not args.no_plot:
        p = plot_speed_error(res, Path(args.out) / "speed_error.png")
        if p is not None:
            res["plot"] = str(p)
    for name, r in res["modes"].items():  # the verdicts in a line each, beside the report's tables
        rec = next(x for x in r["rows"] if x["recommended"])
        report_progress(f"{name}: recommended {r['recommended']} (rtf {rec['real_time_factor']:.3g}, "
                        f"err {pct(rec['error_finest'])}); default {r['default']}"
                        f"{' = recommended' if r['default_is_recommended'] else ''}")
    return Report([speed_error_markdown(res)], clean(res))


STUDY = Study(
    name="speed-error",
    measures="Each mode's key metric and real-time factor over a ladder of N x dt and solver variants.",
    writes="speed_error.md, .json and .png (matplotlib) in --out",
    out="results",
    arguments=_arguments,
    measure=_measure,
    report_path=lambda args: Path(args.out) / "speed_error.md",
    doc=__doc__,
)
