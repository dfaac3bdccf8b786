"""An animated preview of every registered mode's paper gait, and the docs site's gallery page.

    python -m beamloco.gallery                          # every mode -> docs/gallery/<Mode>.webp, docs/gallery.md
    python -m beamloco.gallery --modes Crawl Slither    # only these previews (the page lists every one on disk)
    python -m beamloco.gallery --out /tmp/docs          # previews in /tmp/docs/gallery/, page /tmp/docs/gallery.md
    make gallery                                        # the first, in the lock's .venv

Each mode plays its paper gait for the first :data:`CYCLES` cycles of its paper run (the spec's ``episode_cycles``;
all of it where it is shorter) through the reproduce run's own loop
(:func:`~beamloco.envs.runner.run_paper_gait`) and is filmed by the same machinery as the MP4s of ``beamloco
reproduce`` (:class:`~beamloco.envs.render.VideoRecorder`: states recorded while stepping, each mode's camera
planned over the whole run, mode, time and cycle burned in), here at :data:`FRAMES` fixed times spread over those cycles.
The frames are drawn at twice the preview's size, shrunk (:func:`~beamloco.envs.render.downscale`) and written as one
looping animated WebP (Pillow): the cycles compressed (or a single quick one stretched) to :data:`SECONDS` s.

SandSwim's default bed (8650 grains of 2 cm) takes minutes to simulate and ~3 s to draw a frame, so its preview runs
on the 3 cm test bed of the test suite (:data:`OVERRIDES`, ``tests/conftest.py``); the page says so.  Nothing here
is per mode otherwise: a mode added to the registry gets a preview the next time this runs.
"""

from __future__ import annotations

import argparse
import datetime
import math
import pathlib
import sys
import time
from typing import Any, Sequence

import numpy as np
from PIL import Image

from beamloco.envs import render, view
from beamloco.envs.modes import MODES, ModeSpec
from beamloco.envs.runner import run_paper_gait
from beamloco.versions import versions_line, versions_record

ROOT = pathlib.Path(__file__).resolve().parent
DOCS = ROOT / "docs"
"""Default ``--out``: the docs folder (previews in ``gallery/`` below it, the page ``gallery.md`` in it)."""

WIDTH, HEIGHT = 240, 180
"""Preview size (pixels)."""
SUPERSAMPLE = 2
"""Frames are drawn at this multiple of the preview size and shrunk (smoother edges, a legible overlay)."""
CYCLES = 4.0
"""Gait cycles a preview shows at most (the paper run's first ones): with :data:`FRAMES` over them, at least 12
frames a cycle, so a periodic gait is not strobed into a standstill."""
FRAMES = 50
"""Frames per preview, spread evenly over the cycles shown (first and last state included)."""
SECONDS = 5.0
"""How long a preview plays (s): the cycles shown compressed to it, so FRAMES / SECONDS = 10 frames per second."""
QUALITY = 60
"""WebP quality (0-100): ~50-250 KB a preview at 240x180."""

OVERRIDES: dict[str, dict[str, Any]] = {
    "SandSwim": {"grain_radius": 0.03, "bed_below": 0.07, "bed_width": 0.7},
}
"""Settings of a preview that are not the mode's defaults, and only for drawing cost: SandSwim on the test suite's
bed of 3 cm grains, 0.7 m wide (its shipped bed, ``assets/sandbed/``; the same as ``REGISTRY_TEST_OVERRIDES`` in
``tests/conftest.py``) instead of the default 8650 grains of 2 cm."""


def shown_cycles(spec: ModeSpec) -> float:
    """The gait cycles a preview of ``spec`` shows: its paper run's, at most :data:`CYCLES`."""
    return min(spec.episode_cycles, CYCLES)


def preview_frames(spec: ModeSpec, overrides: dict[str, Any], seed: int = 0) -> tuple[list[np.ndarray], Any]:
    """The paper gait of ``spec`` under ``overrides`` for :func:`shown_cycles` as :data:`FRAMES` RGB frames of
    :data:`WIDTH` x :data:`HEIGHT`, and its :class:`~beamloco.envs.runner.RunResult`."""
    cycles = shown_cycles(spec)
    duration = cycles * spec.period
    times = np.linspace(0.0, duration, FRAMES)
    # the recorder's tolerance (half a frame interval) comes from fps and playback: one preview frame of the run
    playback = duration / (FRAMES - 1)
    recorder = render.VideoRecorder(None, spec, fps=1.0, playback=playback, keyframe_times=times)
    result = run_paper_gait(
        spec.name, cycles=cycles, seed=seed, on_frame=recorder, frame_every=1,
        render_width=WIDTH * SUPERSAMPLE, render_height=HEIGHT * SUPERSAMPLE, **overrides,
    )
    recorder.close()
    frames = [render.downscale(frame, SUPERSAMPLE) for _, frame in recorder.keyframes]
    if not frames:
        raise RuntimeError(f"{spec.name}: the run recorded no frame")
    return frames, result


def write_webp(path: pathlib.Path, frames: Sequence[np.ndarray], seconds: float = SECONDS) -> int:
    """``frames`` as a looping animated WebP lasting ``seconds``; returns the file's size in bytes."""
    path.parent.mkdir(parents=True, exist_ok=True)
    images = [Image.fromarray(f) for f in frames]
    per_frame = max(1, int(round(1000.0 * seconds / len(images))))
    partial = path.with_name(f".{path.stem}.partial{path.suffix}")
    images[0].save(partial, format="WEBP", save_all=True, append_images=images[1:], duration=per_frame, loop=0,
                   quality=QUALITY, method=6)
    partial.replace(path)
    return path.stat().st_size


def _md(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _fmt(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def page(folder: pathlib.Path, command: str) -> str:
    """The gallery page: every registered mode whose preview lies in ``folder``, in registry order."""
    rows = []
    for spec in MODES.values():
        preview = folder / f"{spec.name}.webp"
        if not preview.exists():
            continue
        over = OVERRIDES.get(spec.name, {})
        cycles = shown_cycles(spec)
        shown = (f"{cycles:g} of {spec.episode_cycles:g} cycles of {spec.period:g} s, "
                 f"{cycles * spec.period / SECONDS:.2g}x real time")
        if over:
            shown += "; " + ", ".join(f"`{k}={_fmt(v)}`" for k, v in over.items())
        rows.append(f"| **{spec.name}** ({_md(spec.figure)})<br>{_md(spec.paper_result or spec.description)}<br>"
                    f"_shown: {shown}_ | ![{spec.name}]({folder.name}/{preview.name}) |")
    total = sum((folder / f"{n}.webp").stat().st_size for n in MODES if (folder / f"{n}.webp").exists())
    return "\n".join([
        "# Gallery",
        "",
        f"Every registered mode playing its paper gait, {len(rows)} of {len(MODES)} modes. _Generated by `{command}` "
        f"on {datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')} under "
        f"{versions_line(versions_record())}; {total / 1e6:.1f} MB in all._",
        "",
        f"Each preview is the start of the mode's paper run (the spec's `episode_cycles`, what `beamloco reproduce` "
        f"films), at most {CYCLES:g} gait cycles, played in {SECONDS:g} s: {FRAMES} frames, {WIDTH}x{HEIGHT}, "
        "looping, drawn by the reproduce run's "
        "camera and marks (each mode's shot: [Videos](videos.md)) with the mode, the simulated time and the gait "
        "cycle burned in. The beam is coloured cyan "
        "at the tail (s = 0) to orange at the head (s = L). The full-size, real-time videos are `results/<Mode>.mp4` "
        "after `make reproduce`.",
        "",
        "SandSwim's preview runs on the 3 cm test bed (`grain_radius=0.03, bed_below=0.07, bed_width=0.7`, the "
        "bed the test suite uses), not the default bed of 8650 grains of 2 cm, which simulates at ~0.03x real time "
        "and draws its grains slowly; [Swimming](modes/swimming.md) has the default bed's figures.",
        "",
        "| Mode (figure), paper's result, what the preview shows | Preview |",
        "|---|---|",
        *rows,
        "",
    ])


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m beamloco.gallery", description=__doc__.split("\n\n")[0])
    parser.add_argument("--modes", nargs="+", metavar="MODE", help="only these modes (default: every registered one)")
    parser.add_argument("--out", type=pathlib.Path, default=DOCS,
                        help="folder of the page gallery.md; the previews go to its gallery/ (default: docs/)")
    parser.add_argument("--seed", type=int, default=0, help="reset seed (default 0, as beamloco reproduce)")
    args = parser.parse_args(argv)
    names = args.modes or list(MODES)
    unknown = [n for n in names if n not in MODES]
    if unknown:
        parser.error(f"unknown mode(s) {', '.join(unknown)}: choose from {', '.join(MODES)}")
    folder = args.out / "gallery"
    failed = []
    for name in names:
        spec = MODES[name]
        t0 = time.perf_counter()
        try:
            frames, result = preview_frames(spec, OVERRIDES.get(name, {}), seed=args.seed)
        except view.RenderBackendError:
            raise
        except Exception as err:  # noqa: BLE001 - the other modes go on; the exit status says it
            print(f"{name:16s} failed: {type(err).__name__}: {err}", file=sys.stderr, flush=True)
            failed.append(name)
            continue
        size = write_webp(folder / f"{name}.webp", frames)
        moved = result.metrics.get("displacement", math.nan)
        print(f"{name:16s} {len(frames)} frames, {size / 1e3:6.1f} kB, displacement {moved:+.3f} m, "
              f"{time.perf_counter() - t0:6.1f} s", flush=True)
    command = "python -m beamloco.gallery" + (f" --modes {' '.join(names)}" if args.modes else "")
    (args.out / "gallery.md").write_text(page(folder, command))
    print(f"wrote {args.out / 'gallery.md'}" + (f"; failed: {', '.join(failed)}" if failed else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
