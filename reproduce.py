"""The main job's runs: one mode's paper gait with its video, keyframes and progress (:func:`run_mode`), and every
selected mode in turn with its reports written (:func:`reproduce`).

Everything iterates over :data:`beamloco.envs.modes.MODES`: a mode added to the registry is run, checked against its
spec's expectation, filmed and tabulated with no code here.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import pathlib
import sys
import tempfile
import time
import traceback
from typing import Any, Callable, Sequence

import numpy as np
from tqdm import tqdm

from beamloco import comparison, convergence, versions
from beamloco.envs import render, view
from beamloco.envs.modes import ModeSpec
from beamloco.envs.runner import RunResult, run_paper_gait
from beamloco.executor import ATTEMPTS, WorkerDied, check_executor, run_tasks
from beamloco.progress import LOG_EVERY
from beamloco.report import (
    ModeRun, jsonable, mode_entry, readme_link, report_markdown, results_document, spec_settings, summary_line,
    verdict_summary,
)

class _StepHook:
    """``on_frame`` for the runner: feeds the video recorder (if any), advances the progress bar (if any) and, with
    ``heartbeat``, prints a line every :data:`~beamloco.progress.LOG_EVERY` seconds of wall time (a log, or a worker
    process, where no bar is drawn)."""

    def __init__(self, recorder: render.VideoRecorder | None, bar: tqdm | None, heartbeat: str | None = None,
                 duration: float = 0.0) -> None:
        self.recorder, self.bar, self._shown = recorder, bar, 0.0
        self.heartbeat, self.duration = heartbeat, duration
        self._t0 = self._last = time.perf_counter()

    def beat(self, what: str) -> None:
        """Print ``<mode>: <what>, <elapsed> s`` if a heartbeat is due."""
        now = time.perf_counter()
        if self.heartbeat is not None and now - self._last >= LOG_EVERY:
            self._last = now
            print(f"{self.heartbeat}: {what}, {now - self._t0:.0f} s", file=sys.stderr, flush=True)

    def __call__(self, env: Any) -> None:
        if self.recorder is not None:
            self.recorder(env)
        t = float(env.data.time)
        if self.bar is not None:
            _advance(self.bar, t - self._shown)
        self._shown = t
        self.beat(f"{t:.1f} of {self.duration:.1f} simulated s")


def _advance(bar: tqdm, delta: float) -> None:
    """Move the bar by ``delta`` simulated seconds, never past its total (float sums overshoot)."""
    delta = min(delta, bar.total - bar.n)
    if delta > 0:
        bar.update(delta)


def _drawing_progress(bar: tqdm | None, hook: _StepHook | None) -> Callable[[int, int], None] | None:
    if bar is None and hook is None:
        return None

    def show(done: int, total: int) -> None:
        if bar is not None and (done % 10 == 0 or done == total):
            bar.set_postfix_str(f"drawing frame {done}/{total}" if done < total else "", refresh=True)
        if hook is not None:
            hook.beat(f"drawing frame {done} of {total}")

    return show


def run_mode(
    spec: ModeSpec,
    overrides: dict[str, Any],
    cycles: float,
    *,
    seed: int = 0,
    video: pathlib.Path | None = None,
    keyframes: int = 0,
    width: int = view.DEFAULT_WIDTH,
    height: int = view.DEFAULT_HEIGHT,
    fps: float = view.DEFAULT_FPS,
    playback: float | None = None,
    bar: tqdm | None = None,
    heartbeat: bool = False,
) -> ModeRun:
    """Run ``spec``'s paper gait for ``cycles`` periods; film it to ``video`` and keep ``keyframes`` frames if asked.

    ``playback``: how many times faster than real time the video plays; None: real time, or faster for a run longer
    than :data:`~beamloco.envs.render.LONGEST_REAL_TIME_VIDEO` (:func:`~beamloco.envs.render.video_playback`).
    ``heartbeat``: a line on stderr every ~30 s of wall time (where no bar shows: a log, a worker process).
    Exceptions from the simulation are caught and returned in :attr:`ModeRun.error` (a failing mode never stops the
    others); :class:`~beamloco.envs.view.RenderBackendError` is raised (nothing can be filmed at all).
    """
    run = ModeRun(spec, overrides, cycles)
    duration = cycles * spec.period
    recorder = None
    if playback is None:
        playback = render.video_playback(duration)
    run.video_playback = playback
    if video is not None or keyframes > 0:
        # keyframes are picked after the run from what happened in it (take-off, apex, turn, gait phases)
        recorder = render.VideoRecorder(video, spec, fps=fps, playback=playback, keyframes=keyframes)
    beat = spec.name if heartbeat else None
    hook = _StepHook(recorder, bar, beat, duration) if (recorder is not None or bar is not None or beat) else None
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
            recorder.close(_drawing_progress(bar, hook))  # draws and encodes the recorded frames (also of a crashed run)
        except view.RenderBackendError:
            raise
        except Exception as err:  # noqa: BLE001
            run.error = (run.error + "; " if run.error else "") + f"video: {type(err).__name__}: {err}"
            traceback.print_exc(file=sys.stderr)
        run.video = video if (video is not None and recorder.n_frames > 0 and video.exists()) else None
        run.video_frames = recorder.n_frames if run.video else 0
        run.keyframes = recorder.keyframes
        run.render_seconds = recorder.render_seconds
    run.wall_seconds_total = time.perf_counter() - t0
    if bar is not None and hook is not None:  # a run cut short still fills its share of the bar
        _advance(bar, duration - hook._shown)
    return run


def progress_bar(total: float, disable: bool) -> tqdm:
    """A bar over simulated seconds, on stderr; off when stderr is not a terminal (a log gets the summary lines, not
    thousands of carriage-return updates) or with ``disable``."""
    return tqdm(
        total=total,
        disable=True if disable else None,  # None: tqdm turns itself off on a non-terminal
        file=sys.stderr,
        mininterval=0.2 if sys.stderr.isatty() else 10.0,
        bar_format="{desc} {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} simulated s [{elapsed}<{remaining}]{postfix}",
    )



def default_jobs() -> int:
    """Processes ``reproduce`` uses by default: one per CPU core this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


def _run_in_worker(spec: ModeSpec, overrides: dict[str, Any], cycles: float, kwargs: dict[str, Any]) -> ModeRun:
    """One mode in a worker process of :func:`reproduce` (no bar: the parent prints a line per finished mode; a long
    mode prints a line every ~30 s, see :class:`_StepHook`)."""
    return run_mode(spec, overrides, cycles, heartbeat=True, **kwargs)


def _run_in_ray(spec: ModeSpec, overrides: dict[str, Any], cycles: float,
                kwargs: dict[str, Any]) -> tuple[ModeRun, bytes | None]:
    """One mode on a Ray worker, perhaps on another machine: its video is made in the worker's own temporary folder
    and comes back as bytes with the run (the driver writes it where :func:`reproduce` names it)."""
    target = kwargs.get("video")
    if target is None:
        return _run_in_worker(spec, overrides, cycles, kwargs), None
    with tempfile.TemporaryDirectory(prefix="beamloco-") as tmp:
        local = pathlib.Path(tmp) / pathlib.Path(target).name
        run = _run_in_worker(spec, overrides, cycles, {**kwargs, "video": local})
        data = local.read_bytes() if run.video is not None else None
    run.video = pathlib.Path(target) if data is not None else None
    return run, data


def _order(specs: Sequence[ModeSpec], cycles: Sequence[float]) -> list[int]:
    """The order the modes are handed to the workers: the granular bed first (it takes several times any other mode:
    started last, it would run alone at the end), then the longest simulated runs; results are kept in the given
    order whatever the order they finish in."""
    return sorted(range(len(specs)), key=lambda i: (specs[i].medium != "sand", -cycles[i] * specs[i].period))


RUNS = "modes"
"""Folder of ``reproduce``'s output where every finished mode's entry (``<Mode>.json``) and keyframes
(``<Mode>.keyframes.npz``) are kept as it finishes: what ``--resume`` reads."""


def reproduce(specs: Sequence[ModeSpec], cycles: Sequence[float], out: pathlib.Path, overrides: dict[str, Any],
              settings: dict[str, Any], argv: Sequence[str], *, seed: int = 0, video: bool = True, keyframes: int = 4,
              width: int = view.DEFAULT_WIDTH, height: int = view.DEFAULT_HEIGHT, fps: float = view.DEFAULT_FPS,
              playback: float | None = None, no_progress: bool = False, jobs: int = 1, resume: bool = False,
              converge: bool = False, executor: str = "process") -> dict[str, Any]:
    """Run every spec's paper gait (``cycles`` periods each), filmed to ``out/<Mode>.mp4`` if ``video``; write
    ``out/results.json``, ``out/REPORT.md`` and (with video) the contact sheet and frames; print a line per mode and a
    summary.  Returns the results document.

    ``jobs`` > 1 runs the modes in that many worker processes (spawned: each has its own MuJoCo and GL context), a
    mode per task: every mode's run is deterministic and independent of the others, so the table, the videos and the
    contact sheet are those of a serial run; only the wall times differ (modes share the cores).  ``executor="ray"``
    runs them on a Ray cluster instead, ``jobs`` at a time (:mod:`beamloco.executor`), with the same outputs.

    Every mode that finishes is kept at once in ``out/modes/`` (:data:`RUNS`).  ``resume``: a mode kept there from
    an earlier call with the same spec, run settings, versions and code, that finished without error and whose video is
    in ``out``, is taken from there and not run again (a run killed part-way goes on where it stopped); the others
    run.

    ``converge``: first run every spec's converged rung (:mod:`beamloco.convergence`: 2N, dt / 2, the same cycles and
    seed) and store it in :data:`~beamloco.convergence.STORE`, so that the tables give each mode's error against it;
    only for the registered defaults (no ``overrides``).  With ``resume``, a mode whose stored rung still applies is
    not run again."""
    if not (isinstance(jobs, int) and jobs >= 1):
        raise ValueError(f"jobs={jobs!r} must be a whole number >= 1")
    check_executor(executor)
    if converge and overrides:
        raise ValueError(f"converge: the converged rungs measure the registered defaults; this run overrides "
                         f"{', '.join(sorted(overrides))}")
    out.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    kwargs = dict(seed=seed, keyframes=keyframes if video else 0, width=width, height=height, fps=fps,
                  playback=playback)
    videos = [out / f"{spec.name}.mp4" if video else None for spec in specs]
    keys = [_resume_key(spec, c, {**kwargs, "video": video}) for spec, c in zip(specs, cycles)]
    runs: dict[int, ModeRun] = {}
    if resume:
        for i, spec in enumerate(specs):
            kept = _load_run(out, spec, overrides, cycles[i], keys[i])
            if kept is not None:
                runs[i] = kept
                print(f"{summary_line(kept)}  [kept from an earlier run: {out / RUNS / (spec.name + '.json')}]")
    todo = [i for i in range(len(specs)) if i not in runs]
    if converge:
        convergence.measure_all([s.name for s in specs], list(cycles), seed=seed, jobs=jobs, skip_fresh=resume,
                                executor=executor)

    def finished(i: int, run: ModeRun) -> None:
        runs[i] = run
        _save_run(out, run, keys[i])

    jobs = min(jobs, len(todo)) if todo else 1
    if jobs == 1 and executor == "process":
        _serial(specs, cycles, overrides, videos, kwargs, no_progress, todo, finished)
    else:
        _parallel(specs, cycles, overrides, videos, kwargs, jobs, no_progress, todo, finished, executor=executor)
    ordered = [runs[i] for i in range(len(specs))]
    wall = time.perf_counter() - t_start
    sheet = _write_frames(ordered, out) if video else None
    doc = results_document(ordered, {**settings, "jobs": jobs, "executor": executor,
                                     "resumed": len(specs) - len(todo)}, wall, list(argv))
    (out / "results.json").write_text(json.dumps(doc, indent=2, allow_nan=False) + "\n")
    rows = comparison.efficiency_rows(doc)
    fig11b = comparison.efficiency_plot(rows, out / "fig11b.png", f"Fig 11b measured: {' '.join(doc['command'])}, "
                                        f"{doc['generated'][:10]}, MuJoCo {doc['mujoco']}") if rows else None
    (out / "REPORT.md").write_text(report_markdown(doc, sheet.name if sheet else None, readme_link(out),
                                                   fig11b.name if fig11b else None))
    print(f"{verdict_summary(doc)}; wrote {out / 'REPORT.md'}, {out / 'results.json'}"
          + (f", {sum(r.video is not None for r in ordered)} videos and {sheet}" if sheet else "")
          + f" in {wall:.1f} s ({jobs} {'Ray task' if executor == 'ray' else 'process'}"
          + f"{'' if jobs == 1 else 'es' if executor == 'process' else 's'} at a time"
          + (f", {_count(len(specs) - len(todo), 'mode')} kept from an earlier run" if len(todo) < len(specs) else "")
          + ")")
    return doc


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'' if n == 1 else 's'}"


CODE = ("*.py", "envs/**/*.py", "actuation/**/*.py", "laws/**/*.py", "references/**/*.py", "studies/**/*.py")
"""beamloco's own source, relative to the package's folder (:func:`code_digest`)."""


def code_digest() -> str:
    """A digest of beamloco's own source (:data:`CODE`): a kept run made by other code is not this code's result,
    whatever its settings."""
    root = pathlib.Path(__file__).resolve().parent
    digest = hashlib.sha1()
    for path in sorted({p for pattern in CODE for p in root.glob(pattern)}):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:16]


def _resume_key(spec: ModeSpec, cycles: float, run_settings: dict[str, Any]) -> dict[str, Any]:
    """What a kept run must have been made with to stand for a new one: the spec's settings, the run's length, seed
    and filming, the versions it ran under and beamloco's code (:func:`code_digest`)."""
    return jsonable({"settings": spec_settings(spec), "cycles": cycles, "run": run_settings,
                     "versions": versions.versions_record(), "code": code_digest()})


def _save_run(out: pathlib.Path, run: ModeRun, key: dict[str, Any]) -> None:
    """Keep a finished mode in ``out/modes/``: its keyframes, then its entry (written last and atomically: an entry
    on disk means everything of the mode is)."""
    folder = out / RUNS
    folder.mkdir(parents=True, exist_ok=True)
    name = run.spec.name
    frames = np.stack([f for _, f in run.keyframes]) if run.keyframes else np.zeros((0, 1, 1, 3), np.uint8)
    tmp = folder / f".{name}.keyframes.npz"
    with open(tmp, "wb") as f:
        np.savez_compressed(f, times=np.array([t for t, _ in run.keyframes], dtype=np.float64), frames=frames)
    os.replace(tmp, folder / f"{name}.keyframes.npz")
    tmp = folder / f".{name}.json"
    tmp.write_text(json.dumps({"key": key, "entry": mode_entry(run)}, indent=1, allow_nan=False) + "\n")
    os.replace(tmp, folder / f"{name}.json")


def _load_run(out: pathlib.Path, spec: ModeSpec, overrides: dict[str, Any], cycles: float,
              key: dict[str, Any]) -> ModeRun | None:
    """The mode kept by :func:`_save_run` if it stands for this run (see :func:`reproduce`), else None."""
    folder = out / RUNS
    try:
        kept = json.loads((folder / f"{spec.name}.json").read_text())
        with np.load(folder / f"{spec.name}.keyframes.npz") as f:
            times, frames = f["times"], f["frames"]
    except (OSError, ValueError, KeyError):
        return None
    entry = kept.get("entry", {})
    if kept.get("key") != key or entry.get("error") or entry.get("sim_seconds") is None:
        return None
    video = out / entry["video"] if entry.get("video") else None
    if key["run"]["video"] and (video is None or not video.exists()):
        return None
    stored = {**entry.get("other_metrics", {}), **entry["metrics"]}
    metrics = {k: (math.nan if v is None else float(v)) for k, v in stored.items()}
    result = RunResult(spec, metrics, entry["wall_seconds"], entry["sim_seconds"], list(entry["warnings"]),
                       np.zeros((0, 3)))
    return ModeRun(spec, overrides, cycles, result=result, wall_seconds_total=entry["wall_seconds_total"],
                   video=video, video_frames=entry["video_frames"], render_seconds=entry.get("render_seconds", 0.0),
                   video_playback=entry.get("video_playback", 1.0),
                   keyframes=list(zip((float(t) for t in times), frames)))


def _serial(specs: Sequence[ModeSpec], cycles: Sequence[float], overrides: dict[str, Any],
            videos: Sequence[pathlib.Path | None], kwargs: dict[str, Any], no_progress: bool, todo: Sequence[int],
            finished: Callable[[int, ModeRun], None]) -> None:
    """The modes ``todo`` in this process, one bar over their simulated seconds; ``finished(i, run)`` after each."""
    with progress_bar(sum(cycles[i] * specs[i].period for i in todo), no_progress) as bar:
        for k, i in enumerate(todo):
            spec = specs[i]
            bar.set_description(f"[{k + 1}/{len(todo)}] {spec.name}")
            run = run_mode(spec, overrides, cycles[i], video=videos[i], bar=bar,
                           heartbeat=bar.disable and not no_progress, **kwargs)
            finished(i, run)
            bar.write(summary_line(run))


def _parallel(specs: Sequence[ModeSpec], cycles: Sequence[float], overrides: dict[str, Any],
              videos: Sequence[pathlib.Path | None], kwargs: dict[str, Any], jobs: int, no_progress: bool,
              todo: Sequence[int], finished: Callable[[int, ModeRun], None],
              worker: Callable[..., Any] | None = None, executor: str = "process") -> None:
    """The modes ``todo`` on ``executor`` (:func:`beamloco.executor.run_tasks`: ``jobs`` spawned processes, or a Ray
    cluster), ``jobs`` at a time; ``finished(i, run)`` and a line per mode as it finishes, a bar over the modes on a
    terminal.  A mode whose worker dies (killed, out of memory) is started again, at most :data:`ATTEMPTS` times in
    all, then reported failed with the error.  ``worker`` (a module-level function, as :func:`_run_in_worker`) runs
    one mode; on Ray the default is :func:`_run_in_ray`, which brings the video back from the worker's machine."""
    worker = worker or (_run_in_ray if executor == "ray" else _run_in_worker)
    order = [todo[k] for k in _order([specs[i] for i in todo], [cycles[i] for i in todo])]
    tasks = [(specs[i], overrides, cycles[i], {**kwargs, "video": videos[i]}) for i in order]
    where = "on Ray" if executor == "ray" else f"{jobs} processes"
    with tqdm(total=len(todo), disable=True if no_progress else None, file=sys.stderr, unit="mode",
              desc=f"{len(todo)} modes, {where}") as bar:

        def retry(ks: list[int]) -> None:
            names = ", ".join(specs[i].name for i in sorted(order[k] for k in ks))
            bar.write(f"a worker process died: running {names} again")

        for k, result in run_tasks(worker, tasks, jobs=jobs, executor=executor, attempts=ATTEMPTS, on_retry=retry):
            i = order[k]
            if isinstance(result, view.RenderBackendError):
                raise result
            if isinstance(result, WorkerDied):
                run = ModeRun(specs[i], overrides, cycles[i], error=str(result))
            elif isinstance(result, BaseException):  # reported in the table, the other modes go on
                run = ModeRun(specs[i], overrides, cycles[i], error=f"{type(result).__name__}: {result}")
            else:
                run, video = result if isinstance(result, tuple) else (result, None)
                if video is not None:
                    videos[i].write_bytes(video)
            finished(i, run)
            bar.write(summary_line(run))
            bar.update(1)


def _write_frames(runs: Sequence[ModeRun], out: pathlib.Path) -> pathlib.Path | None:
    """The contact sheet (``out/contact_sheet.png``) and one frame per mode (``out/frames/<Mode>.png``)."""
    if not any(r.keyframes for r in runs):
        return None
    rows = [[f for _, f in r.keyframes] for r in runs if r.keyframes]
    sheet = out / "contact_sheet.png"
    render.contact_sheet(rows, sheet)
    for r in runs:
        if r.keyframes:
            render.write_png(out / "frames" / f"{r.spec.name}.png", r.keyframes[len(r.keyframes) // 2][1])
    return sheet
