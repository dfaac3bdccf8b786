"""The ``beamloco`` command line: list the modes, run one, reproduce the paper (table, JSON, videos, contact sheet).

::

    beamloco list [-v]
    beamloco run MODE [--cycles C | --seconds S] [--video out.mp4] [--set key=value ...]
    beamloco reproduce [--out DIR] [--modes M ...] [--no-video] [--set key=value ...]
    beamloco study [--list | NAME [--help | options]]      (beamloco.studies; "beamloco bench" = its speed-error)

Everything iterates over :data:`beamloco.envs.modes.MODES`: a mode added to the registry is listed, run, checked
against its spec's expectation, filmed and tabulated with no code here.

Each check is either the paper's qualitative outcome (pass / fail) or a paper figure (measured beside the paper's
value, confirmed / not confirmed, never a failure; see :class:`~beamloco.envs.modes.spec.Check`).

Exit codes: 0 every qualitative check passed, 1 a mode failed one, hit a physics warning or crashed (the others still
run and are reported), 2 bad input (unknown mode, unknown ``--set`` key, bad value), 3 no off-screen OpenGL for video.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import datetime
import json
import math
import operator
import os
import pathlib
import subprocess
import sys
import time
import traceback
from typing import Any, Callable, Sequence

import mujoco
import numpy as np
from tqdm import tqdm

import beamloco
from beamloco import versions as versions_mod
from beamloco.envs import render
from beamloco.envs.modes import MODES, ModeSpec, make_spec, override_keys
from beamloco.envs.runner import RunResult, run_paper_gait

EXIT_OK, EXIT_FAIL, EXIT_USAGE, EXIT_RENDER = 0, 1, 2, 3
PROG = "beamloco"

# How the runner's metrics are shown: name -> (label, unit).  A metric not listed here is shown by its name.
METRIC_LABELS: dict[str, tuple[str, str]] = {
    "displacement": ("displacement (steady state, +x)", "m"),
    "efficiency": ("efficiency eta (per cycle / L)", ""),
    "speed": ("speed (steady state, +x)", "m/s"),
    "speed_heading": ("speed along the mean heading", "m/s"),
    "total_displacement": ("total displacement (+x)", "m"),
    "heading_change": ("heading change", "rad"),
    "max_height": ("max height (centre of mass)", "m"),
    "max_clearance": ("max clearance (lowest point)", "m"),
    "lateral": ("lateral drift (+y)", "m"),
    "climb": ("climb per cycle (centre of mass)", "m"),
    "rise": ("rise over the run (centre of mass)", "m"),
    "lateral_speed": ("lateral speed (steady, left of the heading)", "m/s"),
    "lateral_to_forward": ("|lateral| / |along the heading| (steady)", ""),
    "cycles": ("cycles run", ""),
}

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
    ("walls_gap", "walls", "m apart"),
    ("pillar_radius", "pillar radius", "m"),
    ("pipe_radius", "pipe radius", "m"),
)


class UsageError(Exception):
    """Bad command-line input: reported as one line ``beamloco: error: ...`` with exit code 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(f"{message} (see '{self.prog} --help')")


# --------------------------------------------------------------------------------------------- input parsing
_BINOPS: dict[type, Callable[[Any, Any], Any]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}
_NAMES = {"pi": math.pi, "inf": math.inf}


def _eval_number(node: ast.AST) -> float:
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
        return node.value
    if isinstance(node, ast.Name) and node.id in _NAMES:
        return _NAMES[node.id]
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.UAdd, ast.USub)):
        v = _eval_number(node.operand)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
        return _BINOPS[type(node.op)](_eval_number(node.left), _eval_number(node.right))
    raise ValueError("not a number")


def parse_value(text: str) -> Any:
    """A ``--set`` value: ``none`` -> None, ``true``/``false`` -> bool, ``20`` -> int, ``1e7``, ``pi/2`` -> float,
    ``a,b`` -> tuple (of parsed items), anything else -> the string itself."""
    t = text.strip()
    low = t.lower()
    if low in ("none", "null"):
        return None
    if low in ("true", "yes", "on"):
        return True
    if low in ("false", "no", "off"):
        return False
    if "," in t:
        return tuple(parse_value(p) for p in t.split(",") if p.strip())
    try:
        return int(t)
    except ValueError:
        pass
    try:
        value = _eval_number(ast.parse(t, mode="eval").body)
    except (SyntaxError, ValueError, ZeroDivisionError, OverflowError, TypeError):
        return t
    return int(value) if isinstance(value, int) else float(value)


def parse_overrides(items: Sequence[str] | None) -> dict[str, Any]:
    """``["poisson=-0.3", "n_waves=3"]`` -> ``{"poisson": -0.3, "n_waves": 3}`` (later keys win)."""
    out: dict[str, Any] = {}
    for item in items or ():
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or not key.isidentifier():
            raise UsageError(f"--set expects key=value, got {item!r}")
        out[key] = parse_value(value)
    return out


def resolve_mode(name: str) -> str:
    """A registered mode name from ``name`` (case-insensitive; the Gymnasium id ``beamloco/Name-v0`` works too)."""
    if name in MODES:
        return name
    by_key = {k.lower(): k for k in MODES} | {s.env_id.lower(): k for k, s in MODES.items()}
    if name.lower() in by_key:
        return by_key[name.lower()]
    raise UsageError(f"unknown mode {name!r}; registered modes: {', '.join(MODES)}")


def validate(mode: str, overrides: dict[str, Any]) -> ModeSpec:
    """The spec of ``mode`` with ``overrides``, or :class:`UsageError` naming the bad parameter."""
    try:
        spec = make_spec(mode, **overrides)
        if spec.pattern is not None:  # a pattern field of the wrong type only fails when the pattern is evaluated
            strains = np.asarray(spec.pattern(np.linspace(0.0, 1.0, 5), 0.25), dtype=float)
            if not np.all(np.isfinite(strains)):
                raise ValueError(f"the pattern gives non-finite strains with {overrides}")
    except (ValueError, TypeError) as err:
        raise UsageError(str(err)) from None
    return spec


def _positive(kind: type, name: str, upper: float) -> Callable[[str], Any]:
    def conv(text: str) -> Any:
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a {kind.__name__}, got {text!r}") from None
        if not (0 < value <= upper) or not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{name}={text} must be in (0, {upper:g}]")
        return value

    conv.__name__ = kind.__name__
    return conv


def _frame_size(text: str) -> int:
    value = _positive(int, "frame size", 4096)(text)
    if value < 16 or value % 2:
        raise argparse.ArgumentTypeError(f"frame size {value} must be even and >= 16 pixels (H.264)")
    return value


# ------------------------------------------------------------------------------------------------ formatting
def _fmt(value: Any) -> str:
    if isinstance(value, bool) or value is None:
        return str(value)
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, (tuple, list)):
        return ",".join(_fmt(v) for v in value)
    return str(value)


def pattern_summary(pattern: Any) -> str:
    """``TravellingWave(amplitude=0.2, n_waves=2, plane=yaw)``: the pattern's own fields (not the beam's)."""
    if pattern is None:
        return "none"
    if not dataclasses.is_dataclass(pattern):
        return repr(pattern)
    fields = [f"{f.name}={_fmt(getattr(pattern, f.name))}" for f in dataclasses.fields(pattern)]
    fields = [f for f in fields if not f.startswith(("height=", "length="))]
    return f"{type(pattern).__name__}({', '.join(fields)})"


def headline_settings(spec: ModeSpec) -> str:
    """One line of the settings that define a mode, e.g. ``L = 1 m, N = 20, E = 1e+07 Pa, ...``."""
    parts = []
    for field, symbol, unit in HEADLINE_SETTINGS:
        value = getattr(spec, field, None)
        if value is None or value == ():
            continue
        if field == "disabled":
            value = " ".join(f"{s0:g}-{s1:g}" for s0, s1 in value)
        if field == "length" and spec.ring:
            parts.append(f"ring of circumference L = {_fmt(value)} m")
            continue
        parts.append(f"{symbol} = {_fmt(value)}{' ' + unit if unit else ''}")
    return ", ".join(parts) + f"; pattern {pattern_summary(spec.pattern)}"


def format_metric(name: str, value: float) -> str:
    unit = METRIC_LABELS.get(name, (name, ""))[1]
    if not isinstance(value, (int, float)) or not math.isfinite(value):
        return str(value)
    text = f"{value:.4g}{' ' + unit if unit else ''}"
    if unit == "rad":
        text += f" ({math.degrees(value):.1f} deg)"
    return text


def _md(text: Any) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


# --------------------------------------------------------------------------------------------------- running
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
    keyframes: list[tuple[float, np.ndarray]] = dataclasses.field(default_factory=list)

    @property
    def passed(self) -> bool:
        return self.error is None and self.result is not None and self.result.passed


class _StepHook:
    """``on_frame`` for the runner: feeds the video recorder (if any) and advances the progress bar."""

    def __init__(self, recorder: render.VideoRecorder | None, bar: tqdm | None) -> None:
        self.recorder, self.bar, self._shown = recorder, bar, 0.0

    def __call__(self, env: Any) -> None:
        if self.recorder is not None:
            self.recorder(env)
        if self.bar is not None:
            t = float(env.data.time)
            _advance(self.bar, t - self._shown)
            self._shown = t


def _advance(bar: tqdm, delta: float) -> None:
    """Move the bar by ``delta`` simulated seconds, never past its total (float sums overshoot)."""
    delta = min(delta, bar.total - bar.n)
    if delta > 0:
        bar.update(delta)


def _drawing_progress(bar: tqdm | None) -> Callable[[int, int], None] | None:
    if bar is None:
        return None

    def show(done: int, total: int) -> None:
        if done % 10 == 0 or done == total:
            bar.set_postfix_str(f"drawing frame {done}/{total}" if done < total else "", refresh=True)

    return show


def run_mode(
    spec: ModeSpec,
    overrides: dict[str, Any],
    cycles: float,
    *,
    seed: int = 0,
    video: pathlib.Path | None = None,
    keyframes: int = 0,
    width: int = render.DEFAULT_WIDTH,
    height: int = render.DEFAULT_HEIGHT,
    fps: float = render.DEFAULT_FPS,
    playback: float = 1.0,
    bar: tqdm | None = None,
) -> ModeRun:
    """Run ``spec``'s paper gait for ``cycles`` periods; film it to ``video`` and keep ``keyframes`` frames if asked.

    Exceptions from the simulation are caught and returned in :attr:`ModeRun.error` (a failing mode never stops the
    others); :class:`~beamloco.envs.render.RenderBackendError` is raised (nothing can be filmed at all).
    """
    run = ModeRun(spec, overrides, cycles)
    duration = cycles * spec.period
    recorder = None
    if video is not None or keyframes > 0:
        # keyframes are picked after the run from what happened in it (take-off, apex, turn, gait phases)
        recorder = render.VideoRecorder(video, spec, fps=fps, playback=playback, keyframes=keyframes)
    hook = _StepHook(recorder, bar) if (recorder is not None or bar is not None) else None
    # the recorder decides itself when a frame is due (see VideoRecorder); the bar alone moves every ~0.1 s simulated
    every = 1 if recorder is not None else max(1, int(round(0.1 / spec.control_dt)))
    extra: dict[str, Any] = {"render_width": width, "render_height": height} if recorder is not None else {}
    t0 = time.perf_counter()
    try:
        run.result = run_paper_gait(
            spec.name, cycles=cycles, seed=seed, on_frame=hook, frame_every=every, **extra, **overrides
        )
    except Exception as err:  # noqa: BLE001 - reported in the table, the other modes go on
        run.error = f"{type(err).__name__}: {err}"
        traceback.print_exc(file=sys.stderr)
    if recorder is not None:
        try:
            recorder.close(_drawing_progress(bar))  # draws and encodes the recorded frames (also of a crashed run)
        except render.RenderBackendError:
            raise
        except Exception as err:  # noqa: BLE001
            run.error = (run.error + "; " if run.error else "") + f"video: {type(err).__name__}: {err}"
            traceback.print_exc(file=sys.stderr)
        run.video = video if (video is not None and recorder.n_frames > 0 and video.exists()) else None
        run.video_frames = recorder.n_frames if run.video else 0
        run.keyframes = recorder.keyframes
    run.wall_seconds_total = time.perf_counter() - t0
    if bar is not None and hook is not None:  # a run cut short still fills its share of the bar
        _advance(bar, duration - hook._shown)
    return run


def ensure_rendering(argv: Sequence[str], hint: str = "") -> int | None:
    """None if off-screen rendering works here; otherwise re-run this command under OSMesa (returning its exit
    code) when EGL failed and OSMesa is installed, else print why and return :data:`EXIT_RENDER`.

    The backend is fixed when ``mujoco`` is imported, so the fallback needs a new process."""
    try:
        render.probe_backend()
        return None
    except render.RenderBackendError as err:
        backend = render.gl_backend()
        if backend == "egl" and not os.environ.get("BEAMLOCO_GL_FALLBACK") and render.osmesa_available():
            cause = err.__cause__ or err
            print(
                f"{PROG}: EGL off-screen rendering failed ({type(cause).__name__}: {cause}); "
                "falling back to OSMesa (MUJOCO_GL=osmesa, software rendering, slower)",
                file=sys.stderr,
            )
            env = dict(os.environ, MUJOCO_GL="osmesa", PYOPENGL_PLATFORM="osmesa", BEAMLOCO_GL_FALLBACK="1")
            return subprocess.call([sys.executable, "-m", "beamloco", *argv], env=env)
        print(f"{PROG}: error: {err}{hint}", file=sys.stderr)
        return EXIT_RENDER


def _cycles(spec: ModeSpec, args: argparse.Namespace) -> float:
    if getattr(args, "seconds", None) is not None:
        return args.seconds / spec.period
    if getattr(args, "cycles", None) is not None:
        return float(args.cycles)
    return spec.episode_cycles


def _note_short_run(spec: ModeSpec, cycles: float) -> None:
    if cycles <= spec.settle_cycles:
        print(
            f"{PROG}: note: {spec.name} runs {cycles:g} cycles <= settle_cycles = {spec.settle_cycles:g}: the "
            "steady-state metrics (displacement, efficiency, speed) have no steady part to measure",
            file=sys.stderr,
        )


# -------------------------------------------------------------------------------------------------- commands
def _progress_bar(total: float, disable: bool) -> tqdm:
    """A bar over simulated seconds, on stderr; off when stderr is not a terminal (a log gets the summary lines, not
    thousands of carriage-return updates) or with ``--no-progress``."""
    return tqdm(
        total=total,
        disable=True if disable else None,  # None: tqdm turns itself off on a non-terminal
        file=sys.stderr,
        mininterval=0.2 if sys.stderr.isatty() else 10.0,
        bar_format="{desc} {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} simulated s [{elapsed}<{remaining}]{postfix}",
    )


def cmd_list(args: argparse.Namespace) -> int:
    width = max(len(s.name) for s in MODES.values())
    for spec in MODES.values():
        print(f"{spec.name:<{width}}  {spec.env_id}  [{spec.figure}]  {spec.description}")
        print(f"{'':<{width}}  {headline_settings(spec)}")
        print(f"{'':<{width}}  paper: {spec.paper_result or '-'}; checks: "
              + ("; ".join(c.describe() for c in spec.checks) or "-"))
        if args.verbose:
            for key in override_keys(spec.name):
                value = getattr(spec, key) if hasattr(spec, key) else getattr(spec.pattern, key)
                print(f"{'':<{width}}    {key} = {_fmt(value)}")
    return EXIT_OK


def cmd_run(args: argparse.Namespace, argv: Sequence[str]) -> int:
    mode = resolve_mode(args.mode)
    overrides = parse_overrides(args.set)
    spec = validate(mode, overrides)
    video = pathlib.Path(args.video) if args.video else None
    if video is not None:
        code = ensure_rendering(argv)
        if code is not None:
            return code
    cycles = _cycles(spec, args)
    _note_short_run(spec, cycles)
    with _progress_bar(cycles * spec.period, args.no_progress) as bar:
        bar.set_description(spec.name)
        run = run_mode(
            spec, overrides, cycles, seed=args.seed, video=video, width=args.width, height=args.height,
            fps=args.fps, playback=args.playback, bar=bar,
        )
    if run.result is None:
        print(f"{spec.name}: FAILED: {run.error}")
        return EXIT_FAIL
    res = run.result
    print(
        f"{spec.name} ({spec.figure}), {spec.env_id}: {res.metrics.get('cycles', cycles):g} cycles = "
        f"{res.sim_seconds:.2f} s simulated in {res.wall_seconds:.2f} s: {res.real_time_factor:.3g}x real time"
    )
    if overrides:
        print(f"  overrides: {', '.join(f'{k}={_fmt(v)}' for k, v in overrides.items())}")
    for name, value in res.metrics.items():
        label = METRIC_LABELS.get(name, (name, ""))[0]
        print(f"  {label:<34} {format_metric(name, value)}")
    print(f"  {'simulation speed':<34} {res.real_time_factor:.2f}x real time ({res.sim_seconds:.2f} s simulated)")
    for check, value, ok in res.checks():
        kind = "paper figure" if check.figure else "check"
        line = (f"  {kind} {check.describe():<28} measured {format_metric(check.metric, value):<20} "
                f"{check.verdict(value)}")
        if check.figure and math.isfinite(check.ratio(value)):
            line += f" ({check.ratio(value):.2f}x the paper's)"
        print(line + f"   paper: {check.paper}")
        if check.figure and not ok and check.reason:
            print(f"    why not: {check.reason} ({check.evidence})")
    for warning in res.warnings:
        print(f"  physics warning: {warning}")
    if run.video is not None:
        print(f"  video: {run.video} ({run.video_frames} frames, {args.width}x{args.height}, {args.fps:g} fps)")
    print("PASS" if run.passed else "FAIL")
    return EXIT_OK if run.passed else EXIT_FAIL


def cmd_reproduce(args: argparse.Namespace, argv: Sequence[str]) -> int:
    if args.keyframes < 0:
        raise UsageError(f"--keyframes={args.keyframes} must be >= 0")
    names = [resolve_mode(m) for m in (args.modes or list(MODES))]
    names = list(dict.fromkeys(names))
    overrides = parse_overrides(args.set)
    specs = [validate(name, overrides) for name in names]  # every input checked before anything runs
    out = pathlib.Path(args.out)
    with_video = not args.no_video
    if with_video:
        code = ensure_rendering(argv, " (--no-video)")
        if code is not None:
            return code
    out.mkdir(parents=True, exist_ok=True)
    cycles = [_cycles(spec, args) for spec in specs]
    for spec, c in zip(specs, cycles):
        _note_short_run(spec, c)
    total = sum(c * s.period for s, c in zip(specs, cycles))
    t_start = time.perf_counter()
    runs: list[ModeRun] = []
    with _progress_bar(total, args.no_progress) as bar:
        for i, (spec, c) in enumerate(zip(specs, cycles)):
            bar.set_description(f"[{i + 1}/{len(specs)}] {spec.name}")
            run = run_mode(
                spec,
                overrides,
                c,
                seed=args.seed,
                video=out / f"{spec.name}.mp4" if with_video else None,
                keyframes=args.keyframes if with_video else 0,
                width=args.width,
                height=args.height,
                fps=args.fps,
                playback=args.playback,
                bar=bar,
            )
            runs.append(run)
            bar.write(summary_line(run))
    wall = time.perf_counter() - t_start
    sheet = None
    if with_video and any(r.keyframes for r in runs):
        rows = [[f for _, f in r.keyframes] for r in runs if r.keyframes]
        sheet = out / "contact_sheet.png"
        render.contact_sheet(rows, sheet)
        for r in runs:
            if r.keyframes:
                render.write_png(out / "frames" / f"{r.spec.name}.png", r.keyframes[len(r.keyframes) // 2][1])
    settings = {
        "seed": args.seed,
        "video": with_video,
        "width": args.width,
        "height": args.height,
        "fps": args.fps,
        "playback": args.playback,
        "overrides": overrides,
        "cycles": args.cycles,
        "seconds": args.seconds,
    }
    doc = results_document(runs, settings, wall, list(argv))
    (out / "results.json").write_text(json.dumps(doc, indent=2, allow_nan=False) + "\n")
    (out / "REPORT.md").write_text(report_markdown(doc, sheet.name if sheet else None, readme_link(out)))
    n_pass = sum(r.passed for r in runs)
    print(f"{verdict_summary(doc)}; wrote {out / 'REPORT.md'}, {out / 'results.json'}"
          + (f", {sum(r.video is not None for r in runs)} videos and {sheet}" if sheet else "")
          + f" in {wall:.1f} s")
    return EXIT_OK if n_pass == len(runs) else EXIT_FAIL


def readme_link(folder: pathlib.Path) -> str:
    """The link to this package's README.md from ``folder`` (relative where both are on one file system)."""
    readme = pathlib.Path(beamloco.__file__).resolve().parent / "README.md"
    try:
        return pathlib.Path(os.path.relpath(readme, folder.resolve())).as_posix()
    except ValueError:  # another drive (Windows)
        return readme.as_uri()


def summary_line(run: ModeRun) -> str:
    """``Crawl     pass  displacement = 1.07 m (> 0), ...  (10.9x real time)``."""
    if run.result is None:
        return f"{run.spec.name:<10} FAIL  error: {run.error}"
    res = run.result
    checks = "; ".join(f"{c.metric} = {format_metric(c.metric, v)} "
                       f"({c.verdict(v) if c.figure else 'ok' if ok else 'expected ' + c.describe()}"
                       f"{', paper figure ' + c.describe() if c.figure else ''})"
                       for c, v, ok in res.checks())
    warn = f"; physics warnings: {', '.join(res.warnings)}" if res.warnings else ""
    return (f"{run.spec.name:<10} {'pass' if run.passed else 'FAIL'}  {checks}{warn}  "
            f"({res.real_time_factor:.3g}x real time, {run.wall_seconds_total:.1f} s wall)")


# ---------------------------------------------------------------------------------------------------- output
def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, (np.floating, np.integer, np.bool_)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = {f.name: _jsonable(getattr(value, f.name)) for f in dataclasses.fields(value)}
        return {"type": type(value).__name__, **fields}
    return repr(value)


def spec_settings(spec: ModeSpec) -> dict[str, Any]:
    """Every field of the spec (the pattern with its type), for results.json; the checks are reported apart."""
    return {f.name: _jsonable(getattr(spec, f.name)) for f in dataclasses.fields(spec) if f.name != "checks"}


def check_entries(spec: ModeSpec, metrics: dict[str, float] | None) -> list[dict[str, Any]]:
    """The spec's checks judged on ``metrics`` (None: the run crashed), as results.json stores them."""
    out = []
    for check in spec.checks:
        value = metrics.get(check.metric, math.nan) if metrics is not None else math.nan
        out.append({
            "metric": check.metric,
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


def rejudge(doc: dict[str, Any]) -> dict[str, Any]:
    """``doc`` (results.json) with every mode's checks, pass/fail and the counts judged again by the registered
    specs' current checks on the stored metrics: for a change of the checks alone, without re-running."""
    doc = json.loads(json.dumps(doc))
    for entry in doc["modes"]:
        spec = MODES[entry["name"]]
        ran = not entry["error"]
        metrics = {k: (math.nan if v is None else v) for k, v in entry["metrics"].items()} if ran else None
        entry["checks"] = _jsonable(check_entries(spec, metrics))
        entry["passed"] = ran and not entry["warnings"] and all(c["pass"] for c in entry["checks"] if not c["figure"])
    doc["passed"] = all(e["passed"] for e in doc["modes"])
    doc["n_passed"] = sum(e["passed"] for e in doc["modes"])
    doc["n_figures"] = sum(c["figure"] for e in doc["modes"] for c in e["checks"])
    doc["n_confirmed"] = sum(c["figure"] and c["pass"] for e in doc["modes"] for c in e["checks"])
    return doc


def mode_entry(run: ModeRun) -> dict[str, Any]:
    spec, res = run.spec, run.result
    checks = check_entries(spec, res.metrics if res else None)
    return _jsonable({
        "id": spec.env_id,
        "name": spec.name,
        "figure": spec.figure,
        "description": spec.description,
        "paper_result": spec.paper_result,
        "passed": run.passed,
        "error": run.error,
        "checks": checks,
        "metrics": res.metrics if res else {},
        "real_time_factor": res.real_time_factor if res else None,
        "wall_seconds": res.wall_seconds if res else None,
        "wall_seconds_total": run.wall_seconds_total,
        "sim_seconds": res.sim_seconds if res else None,
        "cycles": run.cycles,
        "warnings": res.warnings if res else [],
        "video": run.video.name if run.video else None,
        "video_frames": run.video_frames,
        "frame": f"frames/{spec.name}.png" if run.keyframes else None,
        "keyframe_times": [t for t, _ in run.keyframes],
        "overrides": run.overrides,
        "settings_summary": headline_settings(spec),
        "settings": spec_settings(spec),
    })


def results_document(runs: Sequence[ModeRun], settings: dict[str, Any], wall: float, argv: list[str]) -> dict:
    """The content of results.json."""
    return _jsonable({
        "generated": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "command": ["beamloco", *argv],
        "beamloco": beamloco.__version__,
        "mujoco": mujoco.__version__,
        "versions": versions_mod.versions_record(),
        "gl_backend": render.gl_backend() if settings.get("video") else None,
        "settings": settings,
        "passed": all(r.passed for r in runs),
        "n_modes": len(runs),
        "n_passed": sum(r.passed for r in runs),
        "n_figures": sum(c.figure for r in runs for c in r.spec.checks),
        "n_confirmed": sum(
            c.figure and r.result is not None and c.passed(r.result.metrics.get(c.metric, math.nan))
            for r in runs for c in r.spec.checks
        ),
        "wall_seconds": wall,
        "modes": [mode_entry(r) for r in runs],
    })


def _expected(check: dict[str, Any]) -> str:
    """``"> 0"`` or ``"0.2 ± 0.1"`` from a results.json check."""
    if check["op"] == "~":
        return f"{check['value']:g} ± {check['tol']:g}"
    return f"{check['op']} {check['value']:g}"


def measured_cell(entry: dict[str, Any]) -> str:
    """Each qualitative check as ``metric = measured (expected) ✓/✗``, separated by ``<br>``."""
    if entry["error"]:
        return f"error: {_md(entry['error'])}"
    parts = []
    for c in entry["checks"]:
        if c.get("figure"):
            continue
        value = c["measured"]
        shown = format_metric(c["metric"], value) if value is not None else "n/a"
        parts.append(f"{c['metric']} = {shown} (expected {_md(_expected(c))}) {'✓' if c['pass'] else '✗'}")
    parts += [f"physics warning: {_md(w)}" for w in entry["warnings"]]
    return "<br>".join(parts) or "-"


def _evidence_link(evidence: str, readme: str) -> str:
    """``[measurement](<readme>#anchor); `command` `` from ``"README.md#anchor; command"``."""
    where, _, command = (part.strip() for part in evidence.partition(";"))
    out = []
    if where:
        target = readme + where[len("README.md"):] if where.startswith("README.md") else where
        out.append(f"[measurement]({target})")
    if command:
        out.append(f"`{_md(command)}`")
    return "; ".join(out)


def figures_cell(entry: dict[str, Any], readme: str = "README.md") -> str:
    """Each paper figure as ``metric = measured, paper value (ratio): confirmed`` or ``**not confirmed**: reason
    (link)``, separated by ``<br>``; ``-`` where the paper gives no figure.  ``readme`` is the link to README.md."""
    parts = []
    for c in entry["checks"]:
        if not c.get("figure"):
            continue
        value = c["measured"]
        shown = format_metric(c["metric"], value) if value is not None else "n/a"
        ratio = f", {c['ratio']:.2f}x" if c.get("ratio") is not None else ""
        cell = f"{c['metric']} = {shown}, paper {_md(_expected(c))}{ratio}: "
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


def results_table(doc: dict[str, Any], link_prefix: str = "", readme: str = "README.md") -> str:
    """The Markdown table of ``doc`` (results.json): mode, paper figure, paper's result, the qualitative checks
    measured, pass/fail on them, the paper's figures measured beside the paper's (confirmed or not, never a
    failure), real-time factor, video.  ``link_prefix`` is put before video file names (e.g. ``"results/"``),
    ``readme`` is the link to README.md from where the table is written (``""`` inside README itself)."""
    lines = [
        "| Mode | Figure | Paper's result | Qualitative checks, measured | Pass/fail | Paper's figures, measured "
        "| Real-time factor | Video |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for e in doc["modes"]:
        rtf = f"{e['real_time_factor']:.3g}x" if e["real_time_factor"] is not None else "-"
        video = f"[{e['video']}]({link_prefix}{e['video']})" if e["video"] else "-"
        lines.append(
            f"| {_md(e['name'])} | {_md(e['figure'])} | {_md(e['paper_result'] or e['description'])} | "
            f"{measured_cell(e)} | {'pass' if e['passed'] else '**FAIL**'} | {figures_cell(e, readme)} | {rtf} | "
            f"{video} |"
        )
    return "\n".join(lines) + "\n"


def verdict_summary(doc: dict[str, Any]) -> str:
    """``22 of 23 modes pass; 4 of 7 paper figures confirmed``."""
    text = f"{doc['n_passed']} of {doc['n_modes']} modes pass"
    if doc.get("n_figures"):
        text += f"; {doc['n_confirmed']} of {doc['n_figures']} paper figures confirmed"
    return text


def report_markdown(doc: dict[str, Any], sheet: str | None, readme: str = "README.md") -> str:
    """REPORT.md: the table, the contact sheet, the settings used and every metric; ``readme``: link to README.md
    from the report's folder."""
    s = doc["settings"]
    lines = [
        "# beamloco: the paper's modes, reproduced",
        "",
        f"Generated by `{' '.join(doc['command'])}` on {doc['generated']}. "
        f"**{verdict_summary(doc)}**; wall time {doc['wall_seconds']:.1f} s.",
        "",
        f"Versions: {versions_mod.versions_line(doc['versions'])}.",
        "",
        "A mode passes on the paper's qualitative outcome; the paper's figures are measured beside the paper's value "
        "and marked confirmed or not confirmed (with the reason and the measurement behind it), never a failure. "
        "Real-time factor = simulated time / wall time of the simulation steps (rendering excluded).",
        "",
        results_table(doc, readme=readme),
    ]
    if sheet:
        lines += [f"![Contact sheet: frames of every mode]({sheet})", ""]
    video = (f"videos {s['width']}x{s['height']} at {s['fps']:g} fps, {s['playback']:g}x real time, "
             f"via MUJOCO_GL={doc['gl_backend']}") if s["video"] else "no video"
    over = ", ".join(f"`{k}={_fmt(v)}`" for k, v in s["overrides"].items()) or "none"
    lines += [
        "## Settings used",
        "",
        f"Seed {s['seed']}; {video}; overrides: {over}. Each mode runs its paper gait for the number of cycles its "
        "spec names (unless overridden); steady-state metrics discard the first `settle_cycles`. The full spec of "
        "every mode is in `results.json`.",
        "",
        "| Mode | Cycles | Simulated (s) | Wall, with video (s) | Settings |",
        "|---|---|---|---|---|",
    ]
    for e in doc["modes"]:
        sim = f"{e['sim_seconds']:.2f}" if e["sim_seconds"] is not None else "-"
        lines.append(f"| {_md(e['name'])} | {e['cycles']:g} | {sim} | {e['wall_seconds_total']:.1f} | "
                     f"{_md(e['settings_summary'])} |")
    lines += ["", "## All metrics", ""]
    for e in doc["modes"]:
        shown = ", ".join(f"{n} = {format_metric(n, v) if v is not None else 'n/a'}" for n, v in e["metrics"].items())
        lines.append(f"- **{_md(e['name'])}**: {shown or '-'}")
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------------------------------------------ main
def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog=PROG,
        description="Soft-beam locomotion in MuJoCo: list the paper's modes, run one, reproduce them all.",
        epilog="Exit codes: 0 all checks pass, 1 a mode fails, 2 bad input, 3 no off-screen OpenGL for video.",
    )
    parser.add_argument("--version", action="version", version=f"beamloco {beamloco.__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    p_list = sub.add_parser("list", help="every registered mode: id, paper figure, description, default settings")
    p_list.add_argument("-v", "--verbose", action="store_true", help="also every --set key with its default")

    def common(p: argparse.ArgumentParser) -> None:
        length = p.add_mutually_exclusive_group()
        length.add_argument("--cycles", type=_positive(float, "--cycles", 1e6), help="gait periods to run "
                            "(default: the mode's episode_cycles)")
        length.add_argument("--seconds", type=_positive(float, "--seconds", 1e7), help="simulated seconds to run")
        p.add_argument("--set", action="extend", nargs="+", metavar="KEY=VALUE", default=[],
                       help="override a spec or pattern field (see 'beamloco list -v'), e.g. poisson=0.3 n_waves=3")
        p.add_argument("--seed", type=int, default=0, help="reset seed (default 0)")
        p.add_argument("--width", type=_frame_size, default=render.DEFAULT_WIDTH, help="video width (px, 640)")
        p.add_argument("--height", type=_frame_size, default=render.DEFAULT_HEIGHT, help="video height (px, 480)")
        p.add_argument("--fps", type=_positive(float, "--fps", 240), default=render.DEFAULT_FPS,
                       help="video frame rate (30)")
        p.add_argument("--playback", type=_positive(float, "--playback", 1000), default=1.0,
                       help="video speed relative to real time (1)")
        p.add_argument("--no-progress", action="store_true", help="no progress bar")

    # listed for --help only: main() hands "study ..." (and its old name "bench ...") to beamloco.studies.main
    sub.add_parser("study", help="run a study: 'beamloco study --list' names them, 'beamloco study NAME -h' says what "
                   "one measures and writes ('beamloco bench [speed-error|overhead]' is 'beamloco study ...')",
                   add_help=False)

    p_run = sub.add_parser("run", help="run one mode's paper gait and print its measurements")
    p_run.add_argument("mode", metavar="MODE", help=f"one of: {', '.join(MODES)}")
    p_run.add_argument("--video", metavar="OUT.mp4", help="write an MP4 of the run")
    common(p_run)

    p_rep = sub.add_parser("reproduce", help="run every mode, compare with the paper: REPORT.md, results.json, "
                           "videos, contact sheet")
    p_rep.add_argument("--out", default="results", help="output folder (default: results)")
    p_rep.add_argument("--modes", nargs="+", metavar="MODE", help="only these modes (default: all registered)")
    p_rep.add_argument("--no-video", action="store_true", help="no rendering at all: no MP4s, no contact sheet")
    p_rep.add_argument("--keyframes", type=int, default=4, help="frames per mode in the contact sheet (4)")
    common(p_rep)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``beamloco`` console script and ``python -m beamloco``; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["bench"]:  # the old name of two studies: bench [speed-error (default) | overhead] ...
        argv = ["study", *([] if argv[1:2] in (["speed-error"], ["overhead"]) else ["speed-error"]), *argv[1:]]
    if argv[:1] == ["study"]:
        from beamloco.studies import main as study_main

        return study_main(argv[1:])
    try:
        args = build_parser().parse_args(argv)
        if args.command == "list":
            return cmd_list(args)
        if args.command == "run":
            return cmd_run(args, argv)
        return cmd_reproduce(args, argv)
    except UsageError as err:
        print(f"{PROG}: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except SystemExit as exit_:  # --help, --version
        return int(exit_.code or 0) if not isinstance(exit_.code, str) else EXIT_USAGE
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
