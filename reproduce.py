"""The main job's runs: one mode's paper gait with its video, keyframes and progress (:func:`run_mode`), and every
selected mode in turn with its reports written (:func:`reproduce`).

Everything iterates over :data:`beamloco.envs.modes.MODES`: a mode added to the registry is run, checked against its
spec's expectation, filmed and tabulated with no code here.
"""

from __future__ import annotations

import json
import pathlib
import sys
import time
import traceback
from typing import Any, Callable, Sequence

from tqdm import tqdm

from beamloco.envs import render, view
from beamloco.envs.modes import ModeSpec
from beamloco.envs.runner import run_paper_gait
from beamloco.report import ModeRun, readme_link, report_markdown, results_document, summary_line, verdict_summary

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
    width: int = view.DEFAULT_WIDTH,
    height: int = view.DEFAULT_HEIGHT,
    fps: float = view.DEFAULT_FPS,
    playback: float = 1.0,
    bar: tqdm | None = None,
) -> ModeRun:
    """Run ``spec``'s paper gait for ``cycles`` periods; film it to ``video`` and keep ``keyframes`` frames if asked.

    Exceptions from the simulation are caught and returned in :attr:`ModeRun.error` (a failing mode never stops the
    others); :class:`~beamloco.envs.view.RenderBackendError` is raised (nothing can be filmed at all).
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
        except view.RenderBackendError:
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


def reproduce(specs: Sequence[ModeSpec], cycles: Sequence[float], out: pathlib.Path, overrides: dict[str, Any],
              settings: dict[str, Any], argv: Sequence[str], *, seed: int = 0, video: bool = True, keyframes: int = 4,
              width: int = view.DEFAULT_WIDTH, height: int = view.DEFAULT_HEIGHT, fps: float = view.DEFAULT_FPS,
              playback: float = 1.0, no_progress: bool = False) -> dict[str, Any]:
    """Run every spec's paper gait (``cycles`` periods each) one after another, filmed to ``out/<Mode>.mp4`` if
    ``video``; write ``out/results.json``, ``out/REPORT.md`` and (with video) the contact sheet and frames; print a
    line per mode and a summary.  Returns the results document."""
    out.mkdir(parents=True, exist_ok=True)
    total = sum(c * s.period for s, c in zip(specs, cycles))
    t_start = time.perf_counter()
    runs: list[ModeRun] = []
    with progress_bar(total, no_progress) as bar:
        for i, (spec, c) in enumerate(zip(specs, cycles)):
            bar.set_description(f"[{i + 1}/{len(specs)}] {spec.name}")
            run = run_mode(spec, overrides, c, seed=seed, video=out / f"{spec.name}.mp4" if video else None,
                           keyframes=keyframes if video else 0, width=width, height=height, fps=fps,
                           playback=playback, bar=bar)
            runs.append(run)
            bar.write(summary_line(run))
    wall = time.perf_counter() - t_start
    sheet = _write_frames(runs, out) if video else None
    doc = results_document(runs, settings, wall, list(argv))
    (out / "results.json").write_text(json.dumps(doc, indent=2, allow_nan=False) + "\n")
    (out / "REPORT.md").write_text(report_markdown(doc, sheet.name if sheet else None, readme_link(out)))
    print(f"{verdict_summary(doc)}; wrote {out / 'REPORT.md'}, {out / 'results.json'}"
          + (f", {sum(r.video is not None for r in runs)} videos and {sheet}" if sheet else "")
          + f" in {wall:.1f} s")
    return doc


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
