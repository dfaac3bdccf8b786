"""Reports of a reproduce run: results.json, REPORT.md, the README's table, and the verdicts judged again.

One module for everything a run's numbers become: :func:`results_document` (results.json), :func:`report_markdown`
(REPORT.md), :func:`results_table` (the table both REPORT.md and README.md show, :func:`readme_block` for README's
generated block) and :func:`rejudge` (the stored metrics judged by the current checks, for a change of the checks
alone).  Each check is either the paper's qualitative outcome (pass / fail) or a paper figure (measured beside the
paper's value, confirmed / not confirmed, never a failure; see :class:`~beamloco.envs.modes.spec.Check`).
"""

from __future__ import annotations

import dataclasses
import datetime
import json
import math
import os
import pathlib
import re
from typing import Any, Sequence

import imageio.v3 as iio
import mujoco
import numpy as np

import beamloco
from beamloco import comparison, convergence, versions
from beamloco.envs import render, view
from beamloco.envs.modes import MODES, ModeSpec
from beamloco.envs.modes.spec import EDGE_ONLY
from beamloco.envs.modes.metrics import METRIC_NAMES, label, unit
from beamloco.envs.runner import RunResult

METRIC_LABELS: dict[str, tuple[str, str]] = {n: (label(n), unit(n)) for n in METRIC_NAMES}
"""How the runner's metrics are shown: name -> (label, SI unit), from the catalogue
(:data:`beamloco.envs.modes.metrics.METRICS`).  A metric not listed here is shown by its name."""

NAME_WIDTH = max(len(name) for name in MODES)
"""Width of the mode-name column of the log (``reproduce``'s summary lines) and of ``beamloco list``."""


# The settings `list` and the report show for every mode (field, symbol, unit); the full spec is in results.json.
HEADLINE_SETTINGS: tuple[tuple[str, str, str], ...] = (
    ("length", "L", "m"),
    ("n_segments", "N", ""),
    ("young", "E", "Pa"),
    ("poisson", "nu", ""),
    ("friction", "mu", ""),
    ("tail_friction", "mu_tail", ""),
    ("head_friction", "mu_head", ""),
    ("period", "P", "s"),
    ("timestep", "dt", "s"),
    ("episode_cycles", "cycles", ""),
    ("dofs", "dofs", ""),
    ("contact", "contact", ""),
    ("disabled", "damaged", "s/L"),
    ("stiffened", "stiffened", "s/L"),
    ("terrain.rough_rms", "ground RMS", "m"),
    ("terrain.block_height", "block", "m high"),
    ("terrain.crevice_clearance", "crevice", "m clear"),
    ("terrain.wire_radius", "wire radius", "m"),
    ("structure.walls_gap", "walls", "m apart"),
    ("structure.pillar_radius", "pillar radius", "m"),
    ("structure.pipe_radius", "pipe radius", "m"),
)


def format_value(value: Any) -> str:
    if isinstance(value, bool) or value is None:
        return str(value)
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, (tuple, list)):
        return ",".join(format_value(v) for v in value)
    return str(value)


def pattern_summary(pattern: Any) -> str:
    """``TravellingWave(amplitude=0.2, n_waves=2, plane=yaw)``: the pattern's own fields (not the beam's)."""
    if pattern is None:
        return "none"
    if not dataclasses.is_dataclass(pattern):
        return repr(pattern)
    fields = [f"{f.name}={format_value(getattr(pattern, f.name))}" for f in dataclasses.fields(pattern)]
    fields = [f for f in fields if not f.startswith(("height=", "length="))]
    return f"{type(pattern).__name__}({', '.join(fields)})"


def headline_settings(spec: ModeSpec) -> str:
    """One line of the settings that define a mode, e.g. ``L = 1 m, N = 20, E = 1e+07 Pa, ...``."""
    parts = []
    for field, symbol, units in HEADLINE_SETTINGS:
        value = spec
        for name in field.split("."):  # a nested config's field: "structure.walls_gap"
            value = getattr(value, name, None)
        if value is None or value == () or (field in EDGE_ONLY and spec.contact != "edges"):
            continue  # a setting that does not act in this mode (refused as an override) is not shown either
        if field in ("disabled", "stiffened"):
            value = " ".join(f"{s0:g}-{s1:g}" for s0, s1 in value)
        if field == "length" and spec.ring:
            parts.append(f"ring of circumference L = {format_value(value)} m")
            continue
        parts.append(f"{symbol} = {format_value(value)}{' ' + units if units else ''}")
    if spec.kinematic_root != "tail":  # the tail is every other mode's, and moving it moves figures
        parts.append(f"kinematic root = {spec.kinematic_root}")
    return ", ".join(parts) + f"; pattern {pattern_summary(spec.pattern)}"


def format_metric(name: str, value: float) -> str:
    """``0.1432 m``, ``-1.57 rad (-90.0 deg)``, ``0.08 rad/cycle (4.6 deg/cycle)``; ``n/a`` for NaN (not measured:
    never off the ground, no floor)."""
    unit = METRIC_LABELS.get(name, (name, ""))[1]
    if not isinstance(value, (int, float)):
        return str(value)
    if math.isnan(value):
        return "n/a"
    if not math.isfinite(value):
        return f"{value}{' ' + unit if unit else ''}"
    text = f"{value:.4g}{' ' + unit if unit else ''}"
    if unit.startswith("rad"):
        text += f" ({math.degrees(value):.1f} deg{unit[3:]})"
    return text


def short_run_note(spec: ModeSpec, metrics: dict[str, Any]) -> str | None:
    """What a run shorter than settling plus one steady cycle measured its steady state over, and for a run under
    one gait cycle that its verdict is only indicative (None for a run long enough, one cut short by a physics
    warning before any steady part, or metrics from before ``steady_cycles`` was kept)."""
    cycles, steady = metrics.get("cycles"), metrics.get("steady_cycles")
    if cycles is None or steady is None or steady <= 0.0:
        return None
    settle = cycles - steady
    if cycles < 1.0 - 1e-6:
        return (f"short run ({cycles:.3g} cycles, under one gait cycle): measured over the whole run; the paper's "
                "outcomes are those of whole cycles, so its verdict is only indicative")
    if settle >= spec.settle_cycles - 1e-9:
        return None
    plural = "" if abs(cycles - 1.0) < 1e-6 else "s"
    return (f"short run ({cycles:.3g} cycle{plural} < settle_cycles + 1 = {spec.settle_cycles + 1:g}): steady state "
            f"over its last cycle, cycles {settle:.3g}-{cycles:.3g} (settling shortened from {spec.settle_cycles:g})")


def _md(text: Any) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


@dataclasses.dataclass
class ModeRun:
    """One mode's run in ``reproduce`` (or ``run``): the result, or the error that stopped it, and what was filmed."""

    spec: ModeSpec
    overrides: dict[str, Any]
    cycles: float
    result: RunResult | None = None
    error: str | None = None
    wall_seconds_total: float = 0.0
    """Wall time (s) of the whole run, rendering and encoding included."""
    video: pathlib.Path | None = None
    video_frames: int = 0
    video_playback: float = 1.0
    """How many times faster than real time the video plays."""
    render_seconds: float = 0.0
    """Wall time (s) spent drawing and encoding the video and keyframes (part of ``wall_seconds_total``)."""
    keyframes: list[tuple[float, np.ndarray]] = dataclasses.field(default_factory=list)

    @property
    def passed(self) -> bool:
        return self.error is None and self.result is not None and self.result.passed


def readme_link(folder: pathlib.Path) -> str:
    """The link to this package's README.md from ``folder`` (relative where both are on one file system)."""
    readme = pathlib.Path(beamloco.__file__).resolve().parent / "README.md"
    try:
        return pathlib.Path(os.path.relpath(readme, folder.resolve())).as_posix()
    except ValueError:  # another drive (Windows)
        return readme.as_uri()


def summary_line(run: ModeRun) -> str:
    """``Crawl          pass  displacement = 1.07 m (ok), ...  (10.9x real time)``: the names padded to the longest
    registered one, so the verdicts stand in one column."""
    name = f"{run.spec.name:<{NAME_WIDTH}}"
    if run.result is None:
        return f"{name} FAIL  error: {run.error}"
    res = run.result
    checks = "; ".join(f"{c.quantity} = {format_metric(c.metric, v)} "
                       f"({c.verdict(v) if c.figure else 'ok' if ok else 'expected ' + c.describe()}"
                       f"{', paper figure ' + c.describe() if c.figure else ''})"
                       for c, v, ok in res.checks())
    warn = f"; physics warnings: {', '.join(res.warnings)}" if res.warnings else ""
    note = short_run_note(run.spec, res.metrics)
    warn += f"; {note}" if note else ""
    return (f"{name} {'pass' if run.passed else 'FAIL'}  {checks}{warn}  "
            f"({res.real_time_factor:.3g}x real time, {run.wall_seconds_total:.1f} s wall)")


def jsonable(value: Any) -> Any:
    """``value`` as JSON can hold it: dict keys as strings, tuples as lists, numpy scalars and arrays as numbers and
    lists, non-finite floats as None."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, (np.floating, np.integer, np.bool_)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = {f.name: jsonable(getattr(value, f.name)) for f in dataclasses.fields(value)}
        return {"type": type(value).__name__, **fields}
    return repr(value)


def spec_settings(spec: ModeSpec) -> dict[str, Any]:
    """Every field of the spec (the pattern with its type), for results.json; the checks are reported apart."""
    return {f.name: jsonable(getattr(spec, f.name)) for f in dataclasses.fields(spec) if f.name != "checks"}


def check_entries(spec: ModeSpec, metrics: dict[str, float] | None) -> list[dict[str, Any]]:
    """The spec's checks judged on ``metrics`` (None: the run crashed), as results.json stores them."""
    out = []
    for check in spec.checks:
        value = check.measure(metrics) if metrics is not None else math.nan
        out.append({
            "metric": check.metric,
            "per_cycle": check.per_cycle,
            "op": check.op,
            "value": check.value,
            "tol": check.tol,
            "expected": check.describe(),
            "paper": check.paper,
            "measured": value,
            "pass": bool(metrics is not None and check.passed(value)),
            "figure": check.figure,
            "verdict": check.verdict(value),
            "ratio": check.ratio(value),
            "reason": check.reason,
            "evidence": check.evidence,
        })
    return out


def _stored_metrics(entry: dict[str, Any]) -> dict[str, float]:
    stored = {**entry.get("other_metrics", {}), **entry["metrics"]}  # results.json before the split: all in one
    return {k: (math.nan if v is None else v) for k, v in stored.items()}


def with_convergence(doc: dict[str, Any]) -> dict[str, Any]:
    """A copy of ``doc`` (results.json) with each mode's headline metric set beside the converged rung stored now
    (:func:`beamloco.convergence.compare`): a rung measured after the run shows without re-running it."""
    doc = json.loads(json.dumps(doc))
    rungs = convergence.load()
    for entry in doc["modes"]:
        entry["convergence"] = None if entry["error"] else jsonable(convergence.compare(
            MODES[entry["name"]], _stored_metrics(entry), entry["cycles"], doc["settings"].get("seed", 0), rungs,
            entry.get("overrides")))
    return doc


def rejudge(doc: dict[str, Any]) -> dict[str, Any]:
    """``doc`` (results.json) with every mode's checks, pass/fail and the counts judged again by the registered
    specs' current checks on the stored metrics: for a change of the checks alone, without re-running."""
    doc = with_convergence(doc)
    for entry in doc["modes"]:
        spec = MODES[entry["name"]]
        ran = not entry["error"]
        metrics = _stored_metrics(entry) if ran else None
        entry["checks"] = jsonable(check_entries(spec, metrics))
        entry["passed"] = ran and not entry["warnings"] and all(c["pass"] for c in entry["checks"] if not c["figure"])
    doc["passed"] = all(e["passed"] for e in doc["modes"])
    doc["n_passed"] = sum(e["passed"] for e in doc["modes"])
    doc["n_figures"] = sum(c["figure"] for e in doc["modes"] for c in e["checks"])
    doc["n_confirmed"] = sum(c["figure"] and c["pass"] for e in doc["modes"] for c in e["checks"])
    return doc


def mode_entry(run: ModeRun, seed: int = 0, stored: dict[str, dict[str, Any]] | None = None) -> dict[str, Any]:
    """One mode's entry of results.json; ``stored``: the converged rungs (:func:`beamloco.convergence.load`)."""
    spec, res = run.spec, run.result
    conv = (convergence.compare(spec, res.metrics, run.cycles, seed, stored, run.overrides)
            if res is not None and stored is not None else None)
    checks = check_entries(spec, res.metrics if res else None)
    return jsonable({
        "id": spec.env_id,
        "name": spec.name,
        "figure": spec.figure,
        "description": spec.description,
        "paper_result": spec.paper_result,
        "passed": run.passed,
        "error": run.error,
        "checks": checks,
        "metrics": res.shown_metrics if res else {},
        "other_metrics": res.other_metrics if res else {},
        "note": short_run_note(spec, res.metrics) if res else None,
        "real_time_factor": res.real_time_factor if res else None,
        "convergence": conv,
        "wall_seconds": res.wall_seconds if res else None,
        "wall_seconds_total": run.wall_seconds_total,
        "render_seconds": run.render_seconds,
        "sim_seconds": res.sim_seconds if res else None,
        "cycles": run.cycles,
        "warnings": res.warnings if res else [],
        "video": run.video.name if run.video else None,
        "video_frames": run.video_frames,
        "video_playback": run.video_playback,
        "frame": f"frames/{spec.name}.png" if run.keyframes else None,
        "keyframe_times": [t for t, _ in run.keyframes],
        "overrides": run.overrides,
        "settings_summary": headline_settings(spec),
        "settings": spec_settings(spec),
    })


def results_document(runs: Sequence[ModeRun], settings: dict[str, Any], wall: float, argv: list[str]) -> dict:
    """The content of results.json; each mode's headline metric beside its stored converged rung
    (:func:`beamloco.convergence.compare`)."""
    stored = convergence.load()
    return jsonable({
        "generated": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "command": ["beamloco", *argv],
        "beamloco": beamloco.__version__,
        "mujoco": mujoco.__version__,
        "versions": versions.versions_record(),
        "gl_backend": view.gl_backend() if settings.get("video") else None,
        "settings": settings,
        "passed": all(r.passed for r in runs),
        "n_modes": len(runs),
        "n_passed": sum(r.passed for r in runs),
        "n_figures": sum(c.figure for r in runs for c in r.spec.checks),
        "n_confirmed": sum(
            c.figure and r.result is not None and c.passed(c.measure(r.result.metrics))
            for r in runs for c in r.spec.checks
        ),
        "wall_seconds": wall,
        "modes": [mode_entry(r, settings.get("seed", 0), stored) for r in runs],
    })


def _expected(check: dict[str, Any]) -> str:
    """``"> 0"`` or ``"0.2 ± 0.1"`` from a results.json check."""
    if check["op"] == "~":
        return f"{check['value']:g} ± {check['tol']:g}"
    return f"{check['op']} {check['value']:g}"


def _measured(check: dict[str, Any]) -> str:
    """``flip per cycle = -3.1 rad (-178.0 deg)`` from a results.json check (``n/a``: not measured)."""
    value = check["measured"]
    shown = format_metric(check["metric"], value) if value is not None else "n/a"
    return f"{check['metric']}{' per cycle' if check.get('per_cycle') else ''} = {shown}"


def measured_cell(entry: dict[str, Any]) -> str:
    """Each qualitative check as ``metric = measured (expected) ✓/✗``, separated by ``<br>``."""
    if entry["error"]:
        return f"error: {_md(entry['error'])}"
    parts = []
    for c in entry["checks"]:
        if c.get("figure"):
            continue
        parts.append(f"{_measured(c)} (expected {_md(_expected(c))}) {'✓' if c['pass'] else '✗'}")
    parts += [f"physics warning: {_md(w)}" for w in entry["warnings"]]
    return "<br>".join(parts) or "-"


def _evidence_link(evidence: str, readme: str) -> str:
    """``[measurement](<link>); `command` `` from ``"docs/<page>.md#anchor; command"`` (``Check.evidence``: a path
    from the repository root).  ``readme`` is the link to README.md from where the table is written, so the path is
    put in README's folder as seen from there: ``../docs/...`` from ``results/REPORT.md``, ``docs/...`` in README."""
    where, _, command = (part.strip() for part in evidence.partition(";"))
    out = []
    if where:
        root = readme.rpartition("/")[0]  # README's folder from the table: "" (beside it), "..", a file:// URI
        out.append(f"[measurement]({root}/{where})" if root else f"[measurement]({where})")
    if command:
        out.append(f"`{_md(command)}`")
    return "; ".join(out)


def figures_cell(entry: dict[str, Any], readme: str = "README.md") -> str:
    """Each paper figure as ``metric = measured, paper value (ratio): confirmed`` or ``**not confirmed**: reason
    (link)``, separated by ``<br>``; ``-`` where the paper gives no figure.  ``readme`` is the link to README.md
    (the evidence links are made relative to its folder)."""
    parts = []
    for c in entry["checks"]:
        if not c.get("figure"):
            continue
        ratio = f", {c['ratio']:.2f}x" if c.get("ratio") is not None else ""
        cell = f"{_measured(c)}, paper {_md(_expected(c))}{ratio}: "
        if c["pass"]:
            cell += "confirmed"
        else:
            cell += "**not confirmed**"
            if c.get("reason"):
                cell += f": {_md(c['reason'])}"
            if c.get("evidence"):
                cell += f" ({_evidence_link(c['evidence'], readme)})"
        parts.append(cell)
    return "<br>".join(parts) or "-"


def rtf_cell(entry: dict[str, Any]) -> str:
    """``11.7x / 1.25x``: the run's real-time factor and its converged rung's (the rung's alone where stale)."""
    rtf = f"{entry['real_time_factor']:.3g}x" if entry["real_time_factor"] is not None else "-"
    conv = entry.get("convergence")
    if conv and conv.get("converged_rtf") is not None and not conv["stale"]:
        rtf += f" / {conv['converged_rtf']:.3g}x"
    return rtf


def _percent(error: float) -> str:
    return f"{100 * error:.2g} %" if error < 0.1 else f"{100 * error:.0f} %"


def convergence_cell(entry: dict[str, Any], readme: str = "README.md") -> str:
    """The headline metric's error against the converged rung (2N, dt / 2): ``efficiency 3.1 % ✓`` (within
    :data:`~beamloco.convergence.TOLERANCE`), ``12 % (over 5 %)``, ``stale: <why>`` or ``not measured``; then each
    check whose verdict the rung does not share (``at the converged rung: past_obstacle = 0.0066 m FAIL``), and
    where either is so, the mode's stated reason with its measurement (:attr:`BenchMode.unconverged`)."""
    conv = entry.get("convergence")
    if entry["error"] or conv is None:
        return "not measured"
    if conv["stale"]:
        return f"stale: {_md(conv['stale'])}"
    head = f"{_md(conv['metric'])} "
    if conv["error"] is None:
        cell = head + f"n/a (default {format_value(conv['value'])}, converged {format_value(conv['converged'])})"
    else:
        cell = head + _percent(conv["error"]) + (
            " ✓" if conv["within_tolerance"] else f" (over {100 * convergence.TOLERANCE:g} %)")
    rows = {c["quantity"]: c for c in conv.get("checks", ())}
    differ = [rows[q] for q in conv.get("verdicts_differ", ()) if q in rows]
    if differ:
        cell += "<br>at the converged rung: " + ", ".join(
            f"{_md(c['quantity'])} = {format_value(c['converged'])} {c['converged_verdict']}" for c in differ)
    if conv.get("why") and (differ or not conv["within_tolerance"]):
        cell += f"<br>why: {_md(conv['why'])}"
        if conv.get("evidence"):
            cell += f" ({_evidence_link(conv['evidence'], readme)})"
    if conv.get("warnings"):
        cell += f"<br>the rung warned: {_md(conv['warnings'][0])}"
    return cell


def convergence_note(doc: dict[str, Any]) -> str:
    """The paragraph under the table: what the error column compares, when and under which versions each stored rung
    was measured, and the command that measures the modes without one."""
    groups: dict[tuple[str, str], list[str]] = {}
    missing = []
    for e in doc["modes"]:
        conv = e.get("convergence")
        if conv is None or conv["stale"]:
            missing.append(e["name"])
            continue
        key = (conv["date"], ", ".join(f"{k} {v}" for k, v in conv["versions"].items()))
        groups.setdefault(key, []).append(e["name"])
    text = ("Error vs converged: the headline metric at the default against the same run at twice the segments and "
            "half the timestep (with the mode's reference solver settings), stored in `assets/convergence.json`; "
            "real-time factor: the run's / the converged rung's. The rung keeps the mode's kinematic tree, so the "
            "error leaves out how far a figure moves with the tree's root (several per cent where the beam creeps or "
            "slides on many contacts: `beamloco study kinematic-root`, docs/benchmarks.md, \"The kinematic root\").")
    for (date, vers), names in groups.items():
        text += f" Rungs measured {date} ({vers}): {len(names)} modes."
    if missing:
        text += (f" No current rung for {', '.join(missing)}: "
                 f"`beamloco reproduce --convergence --modes {' '.join(missing)}` measures them.")
    return text


def convergence_checks_table(doc: dict[str, Any]) -> str:
    """REPORT.md's section on convergence check by check: every check's quantity at the default and at the converged
    rung (2N, dt / 2), the relative error and both verdicts, a verdict the rung does not share in bold."""
    lines = ["## Convergence, check by check", "",
             "Every check of every mode with a current converged rung: the quantity at the default and at the rung "
             "(twice the segments, half the timestep; `assets/convergence.json`), its relative error, and the verdict "
             "of each. A verdict the converged run does not share is in bold: that outcome is the resolution's, not "
             "the model's.", "",
             "| Mode | Quantity | Default | Converged | Error | Verdict: default / converged |",
             "|---|---|---|---|---|---|"]
    for e in doc["modes"]:
        conv = e.get("convergence")
        if not conv or conv["stale"]:
            continue
        for c in conv.get("checks", ()):
            err = _percent(c["error"]) if c["error"] is not None else "n/a"
            verdicts = f"{c['verdict']} / {c['converged_verdict']}"
            if c["verdict"] != c["converged_verdict"]:
                verdicts = f"**{verdicts}**"
            lines.append(f"| {_md(e['name'])} | {_md(c['quantity'])} | {format_value(c['value'])} | "
                         f"{format_value(c['converged'])} | {err} | {verdicts} |")
    return "\n".join(lines) + "\n"


def results_table(doc: dict[str, Any], link_prefix: str = "", readme: str = "README.md") -> str:
    """The Markdown table of ``doc`` (results.json): mode, paper figure, paper's result, the qualitative checks
    measured, pass/fail on them, the paper's figures measured beside the paper's (confirmed or not, never a
    failure), real-time factors (default / converged), the headline metric's error against converged, video, and
    the paragraph on the converged rungs.  ``link_prefix`` is put before video file names (e.g. ``"results/"``),
    ``readme`` is the link to README.md from where the table is written (``""`` inside README itself)."""
    lines = [
        "| Mode | Figure | Paper's result | Qualitative checks, measured | Pass/fail | Paper's figures, measured "
        "| Real-time factor | Error vs converged | Video |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for e in doc["modes"]:
        video = f"[{e['video']}]({link_prefix}{e['video']})" if e["video"] else "-"
        lines.append(
            f"| {_md(e['name'])} | {_md(e['figure'])} | {_md(e['paper_result'] or e['description'])} | "
            f"{measured_cell(e)} | {'pass' if e['passed'] else '**FAIL**'} | {figures_cell(e, readme)} | {rtf_cell(e)} | "
            f"{convergence_cell(e, readme)} | {video} |"
        )
    return "\n".join(lines) + "\n\n" + convergence_note(doc) + "\n"


def verdict_summary(doc: dict[str, Any]) -> str:
    """``22 of 23 modes pass; 4 of 7 paper figures confirmed``."""
    text = f"{doc['n_passed']} of {doc['n_modes']} modes pass"
    if doc.get("n_figures"):
        text += f"; {doc['n_confirmed']} of {doc['n_figures']} paper figures confirmed"
    return text


def report_markdown(doc: dict[str, Any], sheet: str | None, readme: str = "README.md",
                    fig11b: str | None = None) -> str:
    """REPORT.md: the table, the contact sheet, Fig 11b (``fig11b``: its image beside the report), the settings used
    and every metric; ``readme``: link to README.md from the report's folder."""
    s = doc["settings"]
    lines = [
        "# beamloco: the paper's modes, reproduced",
        "",
        f"Generated by `{' '.join(doc['command'])}` on {doc['generated']}. "
        f"**{verdict_summary(doc)}**; wall time {doc['wall_seconds']:.1f} s.",
        "",
        f"Versions: {versions.versions_line(doc['versions'])}.",
        "",
        "A mode passes on the paper's qualitative outcome; the paper's figures are measured beside the paper's value "
        "and marked confirmed or not confirmed (with the reason and the measurement behind it), never a failure. "
        "Real-time factor = simulated time / wall time of the simulation steps (rendering excluded).",
        "",
        results_table(doc, readme=readme),
    ]
    if sheet:
        lines += [f"![Contact sheet: frames of every mode]({sheet})", ""]
    rows = comparison.efficiency_rows(doc)
    if rows:
        lines += ["## Fig 11b: movement efficiency against deformation level", "",
                  "The paper's definitions, measured on each run (how: `beamloco.comparison`): movement efficiency = "
                  "moving distance per cycle / initial length L; deformation level = the beam's initial size / its "
                  "smallest size during the run (size: the largest distance between two segment centres). The "
                  "paper plots other robots beside its modes and gives no numbers for its own.", ""]
        if fig11b:
            lines += [f"![Fig 11b measured: movement efficiency against deformation level]({fig11b})", ""]
        lines += [comparison.efficiency_table(rows)]
    lines += [convergence_checks_table(doc)]
    if s.get("playback") is None:  # each mode's own (render.video_playback)
        fast = [f"{e['name']} {e['video_playback']:g}x" for e in doc["modes"] if e.get("video_playback", 1) != 1]
        speed = (f"real time, runs over {render.LONGEST_REAL_TIME_VIDEO:g} s faster ({', '.join(fast)})" if fast
                 else "real time")
    else:
        speed = f"{s['playback']:g}x real time"
    video = (f"videos {s['width']}x{s['height']} at {s['fps']:g} fps, {speed}, "
             f"via MUJOCO_GL={doc['gl_backend']}") if s["video"] else "no video"
    over = ", ".join(f"`{k}={format_value(v)}`" for k, v in s["overrides"].items()) or "none"
    lines += [
        "## Settings used",
        "",
        f"Seed {s['seed']}; {video}; overrides: {over}. Each mode runs its paper gait for the number of cycles its "
        "spec names (unless overridden); steady-state metrics discard the first `settle_cycles` (a run shorter than "
        "that plus one cycle measures its last cycle and says so below). The full spec of every mode is in "
        "`results.json`.",
        "",
        "| Mode | Cycles | Simulated (s) | Wall, with video (s) | Drawing (ms per frame) | Settings |",
        "|---|---|---|---|---|---|",
    ]
    for e in doc["modes"]:
        sim = f"{e['sim_seconds']:.2f}" if e["sim_seconds"] is not None else "-"
        frames = e.get("video_frames") or 0  # results written before drawing was timed have no render_seconds
        draw = f"{1e3 * e['render_seconds'] / frames:.0f}" if frames and e.get("render_seconds") else "-"
        lines.append(f"| {_md(e['name'])} | {e['cycles']:g} | {sim} | {e['wall_seconds_total']:.1f} | {draw} | "
                     f"{_md(e['settings_summary'])} |")
    lines += ["", "## Metrics", "",
              "Each mode's metrics that mean something for it (its setting's groups, the groups its outcome needs, "
              "every metric its checks use; `docs/model.md`, \"Metrics\"); the others are in `results.json` under "
              "`other_metrics`.", ""]
    for e in doc["modes"]:
        shown = ", ".join(f"{n} = {format_metric(n, v) if v is not None else 'n/a'}" for n, v in e["metrics"].items())
        note = f" ({_md(e['note'])})" if e.get("note") else ""
        lines.append(f"- **{_md(e['name'])}**: {shown or '-'}{note}")
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------------------------------------ README
ROOT = pathlib.Path(__file__).resolve().parent
"""The repository (the package's root)."""
START, END = "<!-- beamloco:results:start -->", "<!-- beamloco:results:end -->"


def frames_table(doc: dict, frames: list[pathlib.Path]) -> str:
    """A one-row Markdown table of the copied frames, headed by mode and figure."""
    if not frames:
        return ""
    entries = {f"frame_{e['name'].lower()}.png": e for e in doc["modes"]}
    heads = [f"{entries[p.name]['name']} ({entries[p.name]['figure']})" for p in frames]
    cells = [f"![{entries[p.name]['name']}]({p.relative_to(ROOT).as_posix()})" for p in frames]
    return (f"\n| {' | '.join(heads)} |\n|{'---|' * len(frames)}\n| {' | '.join(cells)} |\n\n"
            f"Frames from the videos. The beam is coloured as in the paper, cyan at the tail (s = 0) to orange at "
            f"the head (s = L); every mode is on `{doc.get('results_dir', 'results')}/contact_sheet.png`.\n")


def _versions(doc: dict) -> str:
    """The versions the run was made under (results from before they were kept name MuJoCo only)."""
    return versions.versions_line(doc["versions"]) if "versions" in doc else f"MuJoCo {doc['mujoco']}"


def readme_block(doc: dict, results_dir: str, frames: list[pathlib.Path]) -> str:
    """README's generated block: the header line, the results table (video links into ``results_dir``), the frames."""
    prefix = results_dir.rstrip("/") + "/"
    return (
        f"{START}\n"
        f"_Generated from `{prefix}results.json` by `beamloco readme` (run `make reproduce`, then "
        f"`make readme`): `{' '.join(doc['command'])}` on {doc['generated']}, {_versions(doc)}, "
        f"{verdict_summary(doc)}, {doc['wall_seconds']:.0f} s wall time. A mode passes on the paper's "
        "qualitative outcome; the paper's figures are measured beside the paper's value, confirmed or not (with the "
        "reason and the measurement behind it), never a failure. "
        "Real-time factor = simulated time / wall time of the simulation steps._\n\n"
        f"{results_table(doc, link_prefix=prefix, readme='')}"
        f"{frames_table(doc, frames)}"
        f"{END}"
    )


def copy_frames(doc: dict, results: pathlib.Path, n: int) -> list[pathlib.Path]:
    """The middle frame of the first ``n`` modes, half size, to ``assets/frame_<mode>.png`` (``results/`` is not
    committed)."""
    written = []
    for entry in [e for e in doc["modes"] if e.get("frame")][:n]:
        frame = iio.imread(results / entry["frame"])
        path = ROOT / "assets" / f"frame_{entry['name'].lower()}.png"
        render.write_png(path, render.downscale(frame, 2))
        written.append(path)
    return written


FIG11B_START, FIG11B_END = "<!-- beamloco:fig11b:start -->", "<!-- beamloco:fig11b:end -->"
FIG11B_PAGE = "docs/comparison.md"
"""The docs page whose generated Fig 11b block :func:`update_fig11b` rewrites (its image: docs/assets/fig11b.png)."""


def update_fig11b(doc: dict, root: pathlib.Path = ROOT) -> bool:
    """Draw ``doc``'s Fig 11b to ``root/docs/assets/fig11b.png`` and rewrite ``root``'s :data:`FIG11B_PAGE` block
    between the markers with its table; False (nothing written) where the run has no Fig 11b or the page no
    markers."""
    rows = comparison.efficiency_rows(doc)
    page = root / FIG11B_PAGE
    if not rows or not page.exists():
        return False
    text = page.read_text()
    if FIG11B_START not in text or FIG11B_END not in text:
        return False
    comparison.efficiency_plot(rows, root / "docs" / "assets" / "fig11b.png",
                               f"Fig 11b measured: {' '.join(doc['command'])}, {doc['generated'][:10]}, "
                               f"MuJoCo {doc['mujoco']}")
    results = doc.get("results_dir", "results")
    block = (f"{FIG11B_START}\n_Generated from `{results}/results.json` by `beamloco readme`: "
             f"`{' '.join(doc['command'])}` on {doc['generated']}, {_versions(doc)}, {len(rows)} modes._\n\n"
             f"![Fig 11b measured: movement efficiency against deformation level](assets/fig11b.png)\n\n"
             f"{comparison.efficiency_table(rows)}{FIG11B_END}")
    pattern = re.compile(re.escape(FIG11B_START) + ".*?" + re.escape(FIG11B_END), re.S)
    page.write_text(pattern.sub(lambda _: block, text))
    return True


def update_readme(results: str = "results", files: Sequence[str] = ("README.md",), frames: int = 2,
                  again: bool = False) -> list[str]:
    """Replace the block between :data:`START` and :data:`END` in each of ``files`` (repository paths; those without
    the markers are left alone) with the table of ``results/results.json`` and copy its frames, and the docs' Fig 11b
    (:func:`update_fig11b`), each mode beside its converged rung stored now (:func:`with_convergence`); ``again``:
    the stored metrics judged by the current checks first (:func:`rejudge`).  Returns the files updated."""
    folder = pathlib.Path(results)
    if not folder.is_absolute():
        folder = ROOT / folder
    doc = with_convergence(json.loads((folder / "results.json").read_text()))
    if again:
        doc = rejudge(doc)
        doc["command"] = [*doc["command"], "(verdicts judged again on its stored metrics by the current checks: "
                          "beamloco readme --rejudge)"]
    doc["results_dir"] = results.rstrip("/")
    copied = copy_frames(doc, folder, frames)
    block = readme_block(doc, results, copied)
    pattern = re.compile(re.escape(START) + ".*?" + re.escape(END), re.S)
    updated = []
    for name in files:
        path = ROOT / name
        if path.exists() and START in (text := path.read_text()) and END in text:
            path.write_text(pattern.sub(lambda _: block, text))
            updated.append(path.name)
    if update_fig11b(doc):
        updated.append(FIG11B_PAGE)
    return updated
