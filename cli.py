"""The ``beamloco`` command line: it parses and dispatches (the work is in :mod:`beamloco.reproduce` and
:mod:`beamloco.report`).

::

    beamloco list [-v]
    beamloco run MODE [--cycles C | --seconds S] [--video out.mp4] [--set key=value ...]
    beamloco reproduce [--out DIR] [--modes M ...] [--jobs N] [--executor process|ray] [--resume] [--convergence]
                       [--no-video] [--set key=value ...]
    beamloco readme [--results DIR] [--rejudge]
    beamloco study [--list | NAME [--help | options]]      (beamloco.studies)

Exit codes: 0 every qualitative check passed, 1 a mode failed one, hit a physics warning or crashed (the others still
run and are reported), 2 bad input (unknown mode, unknown or inapplicable ``--set`` key, bad value), 3 no off-screen
OpenGL for video.
"""

from __future__ import annotations

import argparse
import math
import os
import pathlib
import subprocess
import sys
import textwrap
from typing import Any, Callable, Sequence

import numpy as np

import beamloco
from beamloco.envs import render, view
from beamloco.envs.modes import MODES, ModeSpec, make_spec, override_keys, setting
from beamloco.report import (
    METRIC_LABELS, NAME_WIDTH, format_metric, format_value, headline_settings, short_run_note, update_readme,
)
from beamloco.executor import EXECUTORS, check_executor
from beamloco.reproduce import default_jobs, progress_bar, reproduce, run_mode
from beamloco.studies import main as study_main
from beamloco.studies.harness import BadItem, parse_items, parse_value  # noqa: F401  (parse_value: the CLI's API)

EXIT_OK, EXIT_FAIL, EXIT_USAGE, EXIT_RENDER = 0, 1, 2, 3
PROG = "beamloco"
LIST_WIDTH = 100
"""Characters per line of ``beamloco list`` (a terminal, a slide)."""


class UsageError(Exception):
    """Bad command-line input: reported as one line ``beamloco: error: ...`` with exit code 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(f"{message} (see '{self.prog} --help')")


# --------------------------------------------------------------------------------------------- input parsing
def parse_overrides(items: Sequence[str] | None) -> dict[str, Any]:
    """``["poisson=-0.3", "n_waves=3"]`` -> ``{"poisson": -0.3, "n_waves": 3}`` (later keys win; values by
    :func:`~beamloco.studies.harness.parse_value`)."""
    try:
        return parse_items(items)
    except BadItem as err:
        raise UsageError(f"--set expects key=value, got {err.item!r}") from None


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


# -------------------------------------------------------------------------------------------- rendering check
def ensure_rendering(argv: Sequence[str], hint: str = "") -> int | None:
    """None if off-screen rendering works here; otherwise re-run this command under OSMesa (returning its exit
    code) when EGL failed and OSMesa is installed, else print why and return :data:`EXIT_RENDER`.

    The backend is fixed when ``mujoco`` is imported, so the fallback needs a new process."""
    try:
        view.probe_backend()
        return None
    except view.RenderBackendError as err:
        backend = view.gl_backend()
        if backend == "egl" and not os.environ.get("BEAMLOCO_GL_FALLBACK") and view.osmesa_available():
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


# -------------------------------------------------------------------------------------------------- commands
def _wrapped(text: str, indent: int, first: str = "") -> list[str]:
    """``first`` (``indent`` wide) and ``text`` wrapped to :data:`LIST_WIDTH`, continuation lines indented."""
    return textwrap.wrap(text, LIST_WIDTH, initial_indent=f"{first:<{indent}}", subsequent_indent=" " * indent,
                         break_on_hyphens=False) or [first]


def cmd_list(args: argparse.Namespace) -> int:
    """One entry per mode, every line within :data:`LIST_WIDTH`: name, figure, description; ``-v`` adds the id,
    the headline settings, the paper's result and checks, the metrics shown and every ``--set`` key."""
    fig = max(len(s.figure) for s in MODES.values())
    indent = NAME_WIDTH + 2
    for spec in MODES.values():
        lines = _wrapped(spec.description, indent + fig + 2, f"{spec.name:<{NAME_WIDTH}}  {spec.figure}")
        if args.verbose:
            checks = "; ".join(c.describe() + (" (paper figure)" if c.figure else "") for c in spec.checks) or "-"
            lines += _wrapped(f"{spec.env_id}: {headline_settings(spec)}", indent + 2, " " * indent)
            lines += _wrapped(f"paper: {spec.paper_result or '-'}; checks: {checks}", indent + 2, " " * indent)
            lines += _wrapped(f"metrics shown: {', '.join(spec.shown_metrics)}", indent + 2, " " * indent)
            keys = " ".join(f"{key}={format_value(setting(spec, key))}" for key in override_keys(spec.name))
            lines += _wrapped(f"--set (defaults): {keys}", indent + 2, " " * indent)
        print("\n".join(lines))
    return EXIT_OK


def _print_metrics(metrics: dict[str, float], width: int) -> None:
    for name, value in metrics.items():
        print(f"  {METRIC_LABELS.get(name, (name, ''))[0]:<{width}} {format_metric(name, value)}")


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
    with progress_bar(cycles * spec.period, args.no_progress) as bar:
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
        f"{spec.name} ({spec.figure}), {spec.env_id}: {res.metrics.get('cycles', cycles):.4g} cycles = "
        f"{res.sim_seconds:.2f} s simulated in {res.wall_seconds:.2f} s: {res.real_time_factor:.3g}x real time"
    )
    if overrides:
        print(f"  overrides: {', '.join(f'{k}={format_value(v)}' for k, v in overrides.items())}")
    note = short_run_note(spec, res.metrics)
    if note:
        print(f"  note: {note}")
    shown, others = res.shown_metrics, res.other_metrics
    width = max(len(METRIC_LABELS.get(n, (n, ""))[0]) for n in [*shown, *others, "simulation speed"])
    _print_metrics(shown, width)
    print(f"  {'simulation speed':<{width}} {res.real_time_factor:.2f}x real time ({res.sim_seconds:.2f} s simulated)")
    if args.all_metrics and others:
        print(f"  other metrics (measured, not shown for {spec.name} by default):")
        _print_metrics(others, width)
    elif others:
        print(f"  ({len(others)} more metrics measured, not shown for {spec.name}: --all-metrics)")
    judged = res.checks()
    expected = max((len(c.describe()) for c, _, _ in judged), default=0)
    measured = max((len(format_metric(c.metric, v)) for c, v, _ in judged), default=0)
    for check, value, ok in judged:
        kind = "paper figure" if check.figure else "check"
        line = (f"  {kind:<12} {check.describe():<{expected}}  "
                f"measured {format_metric(check.metric, value):<{measured}}  {check.verdict(value)}")
        if check.figure and math.isfinite(check.ratio(value)):
            line += f" ({check.ratio(value):.2f}x the paper's)"
        print(line + f"   paper: {check.paper}")
        if check.figure and not ok and check.reason:
            print(f"    why not: {check.reason} ({check.evidence})")
    for warning in res.warnings:
        print(f"  physics warning: {warning}")
    if run.video is not None:
        speed = f", {run.video_playback:g}x real time" if run.video_playback != 1 else ""
        print(f"  video: {run.video} ({run.video_frames} frames, {args.width}x{args.height}, {args.fps:g} fps{speed})")
    print("PASS" if run.passed else "FAIL")
    return EXIT_OK if run.passed else EXIT_FAIL


def cmd_reproduce(args: argparse.Namespace, argv: Sequence[str]) -> int:
    if args.keyframes < 0:
        raise UsageError(f"--keyframes={args.keyframes} must be >= 0")
    names = list(dict.fromkeys(resolve_mode(m) for m in (args.modes or list(MODES))))
    overrides = parse_overrides(args.set)
    try:
        check_executor(args.executor)
    except ValueError as err:
        raise UsageError(str(err)) from None
    if args.convergence and (overrides or args.cycles is not None or args.seconds is not None):
        raise UsageError("--convergence measures the registered defaults over their own episodes: drop "
                         + ", ".join(f for f, v in (("--set", overrides), ("--cycles", args.cycles),
                                                    ("--seconds", args.seconds)) if v not in (None, {})))
    specs = [validate(name, overrides) for name in names]  # every input checked before anything runs
    if not args.no_video:
        code = ensure_rendering(argv, " (--no-video)")
        if code is not None:
            return code
    cycles = [_cycles(spec, args) for spec in specs]
    settings = {"seed": args.seed, "video": not args.no_video, "width": args.width, "height": args.height,
                "fps": args.fps, "playback": args.playback, "overrides": overrides, "cycles": args.cycles,
                "seconds": args.seconds}
    doc = reproduce(specs, cycles, pathlib.Path(args.out), overrides, settings, argv, seed=args.seed,
                    video=not args.no_video, keyframes=args.keyframes, width=args.width, height=args.height,
                    fps=args.fps, playback=args.playback, no_progress=args.no_progress,
                    jobs=args.jobs or default_jobs(), resume=args.resume, converge=args.convergence,
                    executor=args.executor)
    return EXIT_OK if doc["passed"] else EXIT_FAIL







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
        p.add_argument("--width", type=_frame_size, default=view.DEFAULT_WIDTH, help="video width (px, 640)")
        p.add_argument("--height", type=_frame_size, default=view.DEFAULT_HEIGHT, help="video height (px, 480)")
        p.add_argument("--fps", type=_positive(float, "--fps", 240), default=view.DEFAULT_FPS,
                       help="video frame rate (30)")
        p.add_argument("--playback", type=_positive(float, "--playback", 1000), default=None,
                       help="video speed relative to real time (default: 1, or the smallest whole factor that "
                            f"keeps a video within {render.LONGEST_REAL_TIME_VIDEO:g} s)")
        p.add_argument("--no-progress", action="store_true", help="no progress bar")

    # listed for --help only: main() hands "study ..." (and its old name "bench ...") to beamloco.studies.main
    sub.add_parser("study", help="run a study: 'beamloco study --list' names them, 'beamloco study NAME -h' says what "
                   "one measures and writes ('beamloco bench [speed-error|overhead|warp]' is 'beamloco study ...')",
                   add_help=False)

    p_run = sub.add_parser("run", help="run one mode's paper gait and print its measurements")
    p_run.add_argument("mode", metavar="MODE", help=f"one of: {', '.join(MODES)}")
    p_run.add_argument("--video", metavar="OUT.mp4", help="write an MP4 of the run")
    p_run.add_argument("--all-metrics", action="store_true", help="also the metrics that do not apply to the mode's "
                       "setting (a take-off without a leap, a clearance without a floor)")
    common(p_run)

    p_rep = sub.add_parser("reproduce", help="run every mode, compare with the paper: REPORT.md, results.json, "
                           "videos, contact sheet")
    p_rep.add_argument("--out", default="results", help="output folder (default: results)")
    p_rep.add_argument("--modes", nargs="+", metavar="MODE", help="only these modes (default: all registered)")
    p_rep.add_argument("--no-video", action="store_true", help="no rendering at all: no MP4s, no contact sheet")
    p_rep.add_argument("--keyframes", type=int, default=4, help="frames per mode in the contact sheet (4)")
    p_rep.add_argument("--jobs", type=_positive(int, "--jobs", 4096), default=None, metavar="N",
                       help=f"modes run at once, each in its own process (default: every core, {default_jobs()} "
                       "here); the outputs are those of a serial run (--jobs 1)")
    p_rep.add_argument("--resume", action="store_true",
                       help="keep the modes an earlier, stopped run in --out finished with the same settings and "
                       "versions (OUT/modes/), run the others")
    p_rep.add_argument("--executor", choices=EXECUTORS, default="process",
                       help="where the modes run: local worker processes (process, default) or a Ray cluster (ray: "
                       "RAY_ADDRESS, or a local one started for the run; pip install 'beamloco[cluster]')")
    p_rep.add_argument("--convergence", action="store_true",
                       help="also run each mode's converged rung (2N, dt/2; several times a mode's cost) and store it "
                       "in assets/convergence.json: the tables give the error against it (defaults only, no --set)")
    common(p_rep)

    p_readme = sub.add_parser("readme", help="after 'reproduce': rewrite README.md's generated results table and "
                              "frames (assets/frame_*.png) from results/results.json")
    p_readme.add_argument("--results", default="results", help="folder written by 'beamloco reproduce' (results)")
    p_readme.add_argument("--files", nargs="+", default=["README.md"],
                          help="repository files whose marked block is replaced (those without the markers are "
                          "left alone)")
    p_readme.add_argument("--frames", type=int, default=2, help="frames copied to assets/ (first N modes; 2)")
    p_readme.add_argument("--rejudge", action="store_true",
                          help="judge the stored metrics by the registered specs' current checks (after a change of "
                          "the checks alone, without re-running); the table's header says so")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``beamloco`` console script and ``python -m beamloco``; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["bench"]:  # studies of speed: bench [speed-error (default) | overhead | warp] ...
        if argv[1:2] == ["warp"]:
            argv = ["study", "warp", *argv[2:]]
        else:
            argv = ["study", *([] if argv[1:2] in (["speed-error"], ["overhead"]) else ["speed-error"]), *argv[1:]]
    if argv[:1] == ["study"]:
        return study_main(argv[1:])
    try:
        args = build_parser().parse_args(argv)
        if args.command == "list":
            return cmd_list(args)
        if args.command == "run":
            return cmd_run(args, argv)
        if args.command == "readme":
            updated = update_readme(args.results, args.files, args.frames, again=args.rejudge)
            print(f"table updated in: {', '.join(updated) or '(no file with markers)'}")
            return EXIT_OK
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
