#!/usr/bin/env python
"""CMA-ES over the gait action's parameters (amplitude, rate, bias) of a beamloco mode: the best open-loop gait.

``action_mode="gait"`` drives the paper pattern through three numbers in [-1, 1] (``BeamEnv``): the amplitude scaled
by ``1 + amplitude``, the gait played at ``2**rate`` times its frequency, a uniform steering curvature ``bias``.  A
candidate is one constant action held for the paper run's length; its score is a named measurement of
:func:`beamloco.rl.evaluate` (the loop, settling and episode of the paper gait's own measurement; default
``eta_forward``, the movement efficiency signed in the rewarded direction) or the episode's return.  Needs the
``cma`` package (extra ``rl``).  The search is :func:`beamloco.studies.learning.optimize_gait`.

    python scripts/optimize_gait.py Crawl                  # objective: eta forward (distance per period / L)
    python scripts/optimize_gait.py Slither --objective reward --generations 12
    python scripts/optimize_gait.py Crawl --fix amplitude=0                 # at the paper's amplitude
    python scripts/optimize_gait.py Crawl --generations 1 --popsize 4 --cycles 2   # a smoke run

Candidates are evaluated in parallel (``--workers``, default one per core), in local processes or, with ``--executor
ray``, on a Ray cluster.  Writes ``results/rl/<Mode>-cmaes/``
``record.json`` (best gait, its measurement beside the paper gait's, every generation, the cost) and, unless
``--no-video``, ``gait.mp4``.
"""

from __future__ import annotations

import argparse
import os
import sys


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mode")
    ap.add_argument("--objective", default="eta_forward",
                    help="eta_forward (distance per period / L in the rewarded direction; default), reward (the "
                    "episode return) or a measurement of beamloco.rl.SCORE_METRICS")
    ap.add_argument("--generations", type=int, default=10)
    ap.add_argument("--popsize", type=int, default=8)
    ap.add_argument("--sigma0", type=float, default=0.3, help="initial step size (the action range is [-1, 1])")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cycles", type=float, default=None, help="periods per candidate (default: the paper run)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="candidates scored at once")
    ap.add_argument("--executor", choices=("process", "ray"), default="process",
                    help="score candidates in local processes (default) or on a Ray cluster (RAY_ADDRESS, or a "
                    "local one; pip install 'beamloco[cluster]')")
    ap.add_argument("--fix", nargs="*", metavar="FIELD=VALUE", help="hold gait fields fixed (amplitude, rate, bias)")
    ap.add_argument("--set", nargs="*", metavar="FIELD=VALUE", help="ModeSpec / pattern overrides")
    ap.add_argument("--defaults", action="store_true",
                    help="the mode's defaults instead of rl.training_settings (the settings train.py uses)")
    ap.add_argument("--no-video", action="store_true")
    ap.add_argument("--video-cycles", type=float, default=None, help="periods filmed (default: as evaluated)")
    ap.add_argument("--out", default=None)
    return ap.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    from beamloco.cli import parse_overrides
    from beamloco.studies.learning import OptimizeConfig, optimize_gait, parse_fixed

    args = parse_args(argv)
    try:
        cfg = OptimizeConfig(
            mode=args.mode, objective=args.objective, generations=args.generations, popsize=args.popsize,
            sigma0=args.sigma0, seed=args.seed, cycles=args.cycles, workers=args.workers, executor=args.executor,
            fixed=parse_fixed(args.fix),
            overrides=parse_overrides(args.set), defaults=args.defaults, video=not args.no_video,
            video_cycles=args.video_cycles, out=args.out, argv=list(argv if argv is not None else sys.argv[1:]),
        )
        optimize_gait(cfg)
    except ValueError as err:
        raise SystemExit(f"optimize_gait.py: {err}") from None
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
