#!/usr/bin/env python
"""CMA-ES over the gait action's parameters (amplitude, rate, bias) of a beamloco mode: the best open-loop gait.

``action_mode="gait"`` drives the paper pattern through three numbers in [-1, 1] (``BeamEnv``): the amplitude scaled
by ``1 + amplitude``, the gait played at ``2**rate`` times its frequency, a uniform steering curvature ``bias``.  A
candidate is one constant action held for the paper run's length; its score is a named measurement of
:func:`beamloco.rl.evaluate` (the loop, settling and episode of the paper gait's own measurement; default
``eta_forward``, the movement efficiency signed in the rewarded direction) or the episode's return.  Needs the
``cma`` package (extra ``rl``).

    python scripts/optimize_gait.py Crawl                  # objective: eta forward (distance per period / L)
    python scripts/optimize_gait.py Slither --objective reward --generations 12
    python scripts/optimize_gait.py Crawl --fix amplitude=0                 # at the paper's amplitude
    python scripts/optimize_gait.py Crawl --generations 1 --popsize 4 --cycles 2   # a smoke run

Candidates are evaluated in parallel (``--workers``, default one per core).  Writes ``results/rl/<Mode>-cmaes/``
``record.json`` (best gait, its measurement beside the paper gait's, every generation, the cost) and, unless
``--no-video``, ``gait.mp4``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]


def score(mode: str, action: list[float], objective: str, cycles: float | None, settings: dict[str, Any],
          seed: int) -> dict[str, Any]:
    """One candidate: the constant gait ``action`` measured (a worker process runs this)."""
    from beamloco import rl

    rec = rl.evaluate(mode, rl.constant_action(action), action_mode="gait", cycles=cycles, seed=seed, **settings)
    value = rec.get(objective, math.nan)
    rec["objective"] = value if (math.isfinite(value) and not rec["warnings"]) else -math.inf
    return rec


def parse_fixed(items: list[str] | None) -> dict[int, float]:
    from beamloco.rl import GAIT_FIELDS

    out: dict[int, float] = {}
    for item in items or []:
        name, _, value = item.partition("=")
        if name not in GAIT_FIELDS:
            raise SystemExit(f"optimize_gait.py: --fix {item!r}: {name!r} is not one of {', '.join(GAIT_FIELDS)}")
        try:
            v = float(value)
        except ValueError:
            raise SystemExit(f"optimize_gait.py: --fix {item!r}: value {value!r} is not a number") from None
        if not -1.0 <= v <= 1.0:
            raise SystemExit(f"optimize_gait.py: --fix {item!r}: {v} outside [-1, 1]")
        out[GAIT_FIELDS.index(name)] = v
    return out


def main(argv: list[str] | None = None) -> int:
    from beamloco import rl
    from beamloco.cli import parse_overrides
    from beamloco.envs.modes import MODES, make_spec
    from beamloco.versions import LEARNING, versions_record

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mode")
    ap.add_argument("--objective", default="eta_forward",
                    help="eta_forward (distance per period / L in the rewarded direction; default), reward (the "
                    f"episode return) or a measurement: {', '.join(rl.SCORE_METRICS)}")
    ap.add_argument("--generations", type=int, default=10)
    ap.add_argument("--popsize", type=int, default=8)
    ap.add_argument("--sigma0", type=float, default=0.3, help="initial step size (the action range is [-1, 1])")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cycles", type=float, default=None, help="periods per candidate (default: the paper run)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--fix", nargs="*", metavar="FIELD=VALUE", help="hold gait fields fixed (amplitude, rate, bias)")
    ap.add_argument("--set", nargs="*", metavar="FIELD=VALUE", help="ModeSpec / pattern overrides")
    ap.add_argument("--defaults", action="store_true",
                    help="the mode's defaults instead of rl.training_settings (the settings train.py uses)")
    ap.add_argument("--no-video", action="store_true")
    ap.add_argument("--video-cycles", type=float, default=None, help="periods filmed (default: as evaluated)")
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)
    import cma

    mode = args.mode
    if mode not in MODES:
        raise SystemExit(f"optimize_gait.py: mode={mode!r} is not a beamloco mode; known: {', '.join(MODES)}")
    if args.objective not in ("eta_forward", "reward", *rl.SCORE_METRICS):
        raise SystemExit(f"optimize_gait.py: --objective {args.objective!r} is not eta_forward, reward or one of "
                         f"{', '.join(rl.SCORE_METRICS)}")
    if args.generations < 1 or args.popsize < 2 or args.workers < 1 or not 0 < args.sigma0 <= 1:
        raise SystemExit("optimize_gait.py: --generations >= 1, --popsize >= 2, --workers >= 1, 0 < --sigma0 <= 1")
    settings = {} if args.defaults else rl.training_settings(mode)
    settings.update(parse_overrides(args.set))
    spec = make_spec(mode, **settings)
    fixed = parse_fixed(args.fix)
    free = [i for i in range(3) if i not in fixed]
    if not free:
        raise SystemExit("optimize_gait.py: every gait field is fixed: nothing to optimise")
    out = pathlib.Path(args.out or ROOT / "results" / "rl" / f"{mode}-cmaes")
    out.mkdir(parents=True, exist_ok=True)
    print(f"{mode}: settings {settings or '(the defaults)'}; maximise {args.objective} over "
          f"{', '.join(rl.GAIT_FIELDS[i] for i in free)}"
          + (f" ({', '.join(f'{rl.GAIT_FIELDS[i]}={v:g}' for i, v in fixed.items())} fixed)" if fixed else ""))

    def full(x: np.ndarray) -> list[float]:
        a = np.zeros(3)
        a[free] = x
        for i, v in fixed.items():
            a[i] = v
        return [float(v) for v in a]

    t0 = time.perf_counter()
    # the paper gait as the reproduce run plays it (joint targets at each step's middle), the row every gait is
    # compared with; CMA-ES starts from the zero gait action, the same pattern sampled at each step's start (close for
    # slow gaits, less so for a quick release: the record keeps both, "paper_gait" and "zero_action")
    paper = rl.evaluate(mode, cycles=args.cycles, seed=args.seed, **settings)
    paper["objective"] = paper.get(args.objective, math.nan)
    zero = score(mode, [0.0, 0.0, 0.0], args.objective, args.cycles, settings, args.seed)
    # one dimension needs no covariance: CMA-ES wants >= 2, so a lone free field gets a dummy second coordinate
    dim = max(2, len(free))
    es = cma.CMAEvolutionStrategy(np.zeros(dim), args.sigma0, {
        "bounds": [-1.0, 1.0], "popsize": args.popsize, "seed": args.seed + 1, "maxiter": args.generations,
        "verbose": -9,
    })
    generations: list[dict[str, Any]] = []
    best: dict[str, Any] | None = None
    n_eval, sim = 0, 0.0  # candidates run, simulated seconds of them
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        while not es.stop():
            xs = es.ask()
            actions = [full(np.asarray(x)[: len(free)]) for x in xs]
            recs = list(pool.map(score, [mode] * len(xs), actions, [args.objective] * len(xs),
                                 [args.cycles] * len(xs), [settings] * len(xs), [args.seed] * len(xs)))
            n_eval += len(xs)
            sim += sum(r["sim_seconds"] for r in recs)
            es.tell(xs, [-r["objective"] if math.isfinite(r["objective"]) else 1e9 for r in recs])
            i = int(np.argmax([r["objective"] for r in recs]))
            gen = {"generation": len(generations) + 1, "best_objective": recs[i]["objective"],
                   "mean_objective": float(np.mean([r["objective"] for r in recs if math.isfinite(r["objective"])]
                                                   or [math.nan])),
                   "best_action": actions[i], "wall_s": time.perf_counter() - t0}
            generations.append(gen)
            if best is None or recs[i]["objective"] > best["objective"]:
                best = {**recs[i], "action": actions[i]}
            print(f"  generation {gen['generation']:>3d}: best {args.objective} {gen['best_objective']:.4g} at "
                  f"{np.round(actions[i], 3).tolist()}  (paper gait {paper['objective']:.4g}, zero action "
                  f"{zero['objective']:.4g})", flush=True)
    assert best is not None
    wall = time.perf_counter() - t0
    record: dict[str, Any] = {
        "mode": mode, "objective": args.objective, "settings": settings, "fixed": {rl.GAIT_FIELDS[i]: v for i, v in
                                                                                   fixed.items()},
        "versions": versions_record(*LEARNING),
        "popsize": args.popsize, "generations": len(generations), "evaluations": n_eval, "workers": args.workers,
        "env_steps": int(round(sim / spec.control_dt)), "wall_s": wall, "period": spec.period,
        "real_time_factor": sim / wall / args.workers if wall > 0 else None,
        "best_gait": {**dict(zip(rl.GAIT_FIELDS, best["action"])), **rl.describe_gait(best["action"], spec.period),
                      "peak_strain": rl.gait_peak_strain(mode, best["action"], **settings)},
        "paper_peak_strain": rl.gait_peak_strain(mode, [0.0, 0.0, 0.0], **settings),
        "best": best, "paper_gait": paper, "zero_action": zero, "history": generations, "eval_cycles": args.cycles,
        "argv": [str(a) for a in (argv if argv is not None else sys.argv[1:])],
    }
    if not args.no_video:
        record["video"] = rl.film(mode, rl.constant_action(best["action"]), out / "gait.mp4", action_mode="gait",
                                  cycles=args.video_cycles or args.cycles, seed=args.seed, **settings)
    (out / "record.json").write_text(json.dumps(record, indent=1, default=str))
    g = record["best_gait"]
    print(f"{mode}: best gait amplitude x{g['amplitude_scale']:.3f} (peak strain {g['peak_strain']:.2f} of the "
          f"limit, paper {record['paper_peak_strain']:.2f}), period {g['gait_period']:.3g} s, bias {g['bias']:+.3f}: "
          f"{args.objective} {best['objective']:.4g} (eta forward {best['eta_forward']:.4f}, speed "
          f"{best['speed']:+.4f} m/s) against the paper gait's {paper['objective']:.4g} (eta forward "
          f"{paper['eta_forward']:.4f}); {n_eval} evaluations, {record['env_steps']} env steps, {wall:.0f} s -> {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
