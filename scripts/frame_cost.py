#!/usr/bin/env python
"""What a video frame costs to draw and encode, with and without the marks beside the beam (docs/videos.md).

    python scripts/frame_cost.py                       # Crawl, JumpForward, Swim at 640 x 480
    python scripts/frame_cost.py Hop --seconds 2 --width 320 --height 240
    python scripts/frame_cost.py --render-threads 1    # Mesa's rasterizer on one thread
    python scripts/frame_cost.py --preset medium       # x264's default preset instead of the videos' own
    python scripts/frame_cost.py --always-sky          # the sky drawn also where the ground hides all of it

Each case films the mode's paper gait for ``--seconds`` at 30 fps with :class:`beamloco.envs.render.VideoRecorder`
and times every frame it draws and encodes (its ``progress`` callback); printed is the median wall time, and the CPU
time per frame of this process (all its threads) and of the encoder (``ffmpeg``, a child process) together: what
processes drawing side by side share.  Cases: ``no marks``
(:meth:`beamloco.envs.view.Marks.add` replaced by nothing), ``marks`` (what the videos draw) and ``shadow maps``
(the marks plus MuJoCo's own shadows: every light's ``castshadow`` on, which the videos do not use).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import resource
import time

import beamloco  # noqa: F401  first: picks the off-screen GL backend before mujoco is imported
import numpy as np

from beamloco.envs import render, view
from beamloco.envs.modes import MODES
from beamloco.envs.runner import run_paper_gait

CASES = ("no marks", "marks", "shadow maps")


def cpu_seconds() -> float:
    """CPU time (s) of this process and its finished children (the encoder)."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def frame_cost(name: str, case: str, seconds: float, width: int, height: int) -> tuple[float, float, int]:
    """Median wall seconds and mean CPU seconds per drawn and encoded frame of ``name``'s paper gait under ``case``,
    and the frame count."""
    spec = MODES[name]
    add, init = view.Marks.add, view.FrameRenderer.__init__
    if case == "no marks":
        view.Marks.add = lambda self, scene, data, camera: None
    elif case == "shadow maps":
        def with_shadows(self, model, *args, **kwargs):
            model.light_castshadow[:] = 1
            init(self, model, *args, **kwargs)

        view.FrameRenderer.__init__ = with_shadows
    stamps: list[float] = []
    try:
        with tempfile.TemporaryDirectory() as folder:
            rec = render.VideoRecorder(os.path.join(folder, "cost.mp4"), spec, fps=30.0)
            run_paper_gait(name, cycles=seconds / spec.period, on_frame=rec, frame_every=1, render_width=width,
                           render_height=height)
            cpu = cpu_seconds()
            rec.close(progress=lambda done, total: stamps.append(time.perf_counter()))
            cpu = cpu_seconds() - cpu
    finally:
        view.Marks.add, view.FrameRenderer.__init__ = add, init
    return float(np.median(np.diff(stamps))), cpu / max(rec.n_frames, 1), rec.n_frames


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("modes", nargs="*", default=["Crawl", "JumpForward", "Swim"])
    parser.add_argument("--seconds", type=float, default=4.0)
    parser.add_argument("--width", type=int, default=640)
    parser.add_argument("--height", type=int, default=480)
    parser.add_argument("--render-threads", type=int, default=None,
                        help="Mesa llvmpipe's threads (LP_NUM_THREADS; default: Mesa's, one per core)")
    parser.add_argument("--preset", default=render.ENCODER_PRESET, help="libx264's speed preset")
    parser.add_argument("--always-sky", action="store_true",
                        help="draw the sky in every frame, also where the ground hides all of it")
    args = parser.parse_args()
    if args.render_threads is not None:
        os.environ["LP_NUM_THREADS"] = str(args.render_threads)  # read by Mesa at the first GL context
    render.ENCODER_PRESET = args.preset
    if args.always_sky:
        init = view.FrameRenderer.__init__

        def sky(self, *a, **k):
            init(self, *a, **k)
            self.always_sky = True

        view.FrameRenderer.__init__ = sky
    threads = os.environ.get("LP_NUM_THREADS", "Mesa's default")
    print(f"{args.width} x {args.height}, {args.seconds:g} s at 30 fps; LP_NUM_THREADS={threads}, "
          f"x264 preset {args.preset}{', sky always drawn' if args.always_sky else ''}; each cell: median wall ms / mean CPU ms (drawing + encoder) per frame")
    print(f"| mode (segments) | {' | '.join(CASES)} |")
    print(f"|---|{'---|' * len(CASES)}")
    for name in args.modes:
        cells = []
        for case in CASES:
            seconds, cpu, frames = frame_cost(name, case, args.seconds, args.width, args.height)
            cells.append(f"{seconds * 1000:.0f} / {cpu * 1000:.0f} ms")
        print(f"| {name} ({MODES[name].n_segments}) | {' | '.join(cells)} |", flush=True)


if __name__ == "__main__":
    main()
