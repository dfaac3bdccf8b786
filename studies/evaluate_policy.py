"""A policy ``scripts/train.py`` saved, measured again: on several starts, optionally filmed (extra ``rl``).

    beamloco study evaluate-policy results/rl/Crawl-ppo                 # seeds 0-3, prints the measurements
    beamloco study evaluate-policy results/rl/Crawl-ppo --seeds 0 --video crawl_ppo.mp4
    beamloco study evaluate-policy results/rl/Crawl-ppo --update        # rewrite record.json's final evaluations

Each start is measured by :func:`beamloco.rl.evaluate` (the paper gait's loop and episode) under the settings the
policy was trained with.  ``--update`` replaces the record's ``final`` (seed 0) and ``final_other_seeds`` by these
measurements (what a newer ``beamloco.rl.evaluate`` measures, e.g. fields added since the training run).
"""

from __future__ import annotations

import argparse
import json
import pathlib
from typing import Any

from beamloco.studies.harness import Report, Study, Table, tabulate
from beamloco import rl
from beamloco.rl import GAIT_FIELDS


def row(seed: int, rec: dict[str, Any], gait: bool) -> str:

    actions = (", ".join(f"{name} {m:+.2f} +- {sd:.2f}" for name, m, sd in
                         zip(GAIT_FIELDS, rec["action_mean"], rec["action_std"])) if gait else "-")
    return (f"| {seed} | {rec['eta_forward']:+.4f} | {rec['eta_per_gait_cycle']:+.4f} | {rec['speed']:+.4f} | "
            f"{rec['reward']:.1f} | {rec['max_height']:.3f} | {rec['action_rms']:.2f} | "
            f"{100 * rec['action_saturated']:.0f} % | {actions} | {'; '.join(rec['warnings']) or '-'} |")


def update(folder: pathlib.Path, record: dict[str, Any], seeds: list[int], results: list[dict[str, Any]]) -> str:
    """Write the measurements into the record: seed 0's as ``final``, the others as ``final_other_seeds``."""
    by_seed = dict(zip(seeds, results))
    if 0 in by_seed:
        record["final"] = {**record["final"], **by_seed[0]}
    others = [by_seed[s] for s in seeds if s != 0]
    if others:
        record["final_other_seeds"] = others
    record["reevaluated"] = {"by": "beamloco study evaluate-policy", "seeds": seeds}
    (folder / "record.json").write_text(json.dumps(record, indent=1, default=str))
    return f"Updated {folder / 'record.json'}."


def _measure(args: argparse.Namespace) -> Report:

    folder = pathlib.Path(args.folder)
    if not (folder / "record.json").exists() or not (folder / "policy.zip").exists():
        raise SystemExit(f"{folder} has no record.json and policy.zip (scripts/train.py output)")
    factory, record = rl.trained_policy(folder)
    mode, action_mode, settings = record["mode"], record["action_mode"], record["settings"]
    cycles = record.get("eval_cycles")
    table = Table(
        head=[f"# {mode} {record['algo'].upper()} ({action_mode}): `{folder.name}` measured again", "",
              "| seed | eta forward | per gait cycle | speed (m/s) | return | max height (m) | actions rms | at the "
              "bounds | gait actions (mean +- std) | warnings |", "|---:|---:|---:|---:|---:|---:|---:|---:|---|---|"],
        cases=args.seeds,
        run=lambda seed: rl.evaluate(mode, factory, action_mode=action_mode, seed=seed, cycles=cycles, **settings),
        row=lambda seed, rec: row(seed, rec, action_mode == "gait"),
        record=lambda seed, rec: {"seed": seed, **rec},
    )
    lines, results = tabulate(table, "evaluate-policy")
    if args.video:
        film = rl.film(mode, factory, args.video, action_mode=action_mode, seed=args.seeds[0], cycles=cycles,
                       **settings)
        lines += ["", f"Video: {args.video} ({film['video_frames']} frames, seed {args.seeds[0]})."]
    if args.update:
        lines += ["", update(folder, record, args.seeds, [{k: v for k, v in r.items() if k != "seed"}
                                                           for r in results])]
    return Report(lines, results)


def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("folder", help="a scripts/train.py output folder (policy.zip, record.json)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    ap.add_argument("--video", default=None, help="film the first seed to this MP4")
    ap.add_argument("--update", action="store_true", help="write the measurements into record.json")


STUDY = Study(
    name="evaluate-policy",
    measures="A trained policy measured again on several starts (eta, speed, return, actions), optionally filmed.",
    writes="nothing but what it prints; --video an MP4, --update the run's record.json",
    arguments=_arguments,
    measure=_measure,
    doc=__doc__,
)
