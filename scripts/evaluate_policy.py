#!/usr/bin/env python
"""Measure a policy that scripts/train.py saved, again: on several starts, optionally filmed (extra ``rl``).

    python scripts/evaluate_policy.py results/rl/Crawl-ppo                 # seeds 0-3, prints the measurements
    python scripts/evaluate_policy.py results/rl/Crawl-ppo --seeds 0 --video crawl_ppo.mp4
    python scripts/evaluate_policy.py results/rl/Crawl-ppo --update        # rewrite record.json's final evaluations

Each start is measured by :func:`beamloco.rl.evaluate` (the paper gait's loop and episode) under the settings the
policy was trained with.  ``--update`` replaces the record's ``final`` (seed 0) and ``final_other_seeds`` by these
measurements (what a newer ``beamloco.rl.evaluate`` measures, e.g. fields added since the training run).
"""

from __future__ import annotations

import argparse
import json
import pathlib


def main(argv: list[str] | None = None) -> int:
    from beamloco import rl

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", help="a scripts/train.py output folder (policy.zip, record.json)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    ap.add_argument("--video", default=None, help="film the first seed to this MP4")
    ap.add_argument("--update", action="store_true", help="write the measurements into record.json")
    args = ap.parse_args(argv)
    folder = pathlib.Path(args.folder)
    if not (folder / "record.json").exists() or not (folder / "policy.zip").exists():
        raise SystemExit(f"evaluate_policy.py: {folder} has no record.json and policy.zip (scripts/train.py output)")
    factory, record = rl.trained_policy(folder)
    mode, action_mode, settings = record["mode"], record["action_mode"], record["settings"]
    cycles = record.get("eval_cycles")
    results = []
    for seed in args.seeds:
        rec = rl.evaluate(mode, factory, action_mode=action_mode, seed=seed, cycles=cycles, **settings)
        results.append(rec)
        print(f"{mode} {record['algo'].upper()} ({action_mode}) seed {seed}: eta forward {rec['eta_forward']:+.4f} "
              f"(per gait cycle {rec['eta_per_gait_cycle']:+.4f}), speed {rec['speed']:+.4f} m/s, return "
              f"{rec['reward']:.1f}, max height {rec['max_height']:.3f} m, actions rms {rec['action_rms']:.2f} "
              f"({100 * rec['action_saturated']:.0f} % at the bounds)" + (f", {rec['warnings']}" if rec["warnings"]
                                                                          else ""))
        if action_mode == "gait":  # what the policy does with the pattern: mean and spread of each gait number
            print("  gait actions over the run (mean +- std): " + ", ".join(
                f"{name} {m:+.2f} +- {sd:.2f}" for name, m, sd in zip(rl.GAIT_FIELDS, rec["action_mean"],
                                                                       rec["action_std"])))
    if args.video:
        film = rl.film(mode, factory, args.video, action_mode=action_mode, seed=args.seeds[0], cycles=cycles,
                       **settings)
        print(f"video: {args.video} ({film['video_frames']} frames)")
    if args.update:
        by_seed = dict(zip(args.seeds, results))
        if 0 in by_seed:
            record["final"] = {**record["final"], **by_seed[0]}
        others = [by_seed[s] for s in args.seeds if s != 0]
        if others:
            record["final_other_seeds"] = others
        record["reevaluated"] = {"by": "scripts/evaluate_policy.py", "seeds": args.seeds}
        (folder / "record.json").write_text(json.dumps(record, indent=1, default=str))
        print(f"updated {folder / 'record.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
