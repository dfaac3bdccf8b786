#!/usr/bin/env python
"""Measure a learned or optimised gait again at finer and coarser resolutions: is its figure the beam's, or the
setting's?  (extra ``rl`` for a trained policy; a CMA-ES gait needs only the core install)

    python scripts/gait_resolution.py results/rl/JumpForward-cmaes   # -> resolution.md, .json in that folder
    python scripts/gait_resolution.py results/rl/Crawl-ppo --cycles 2     # a trained policy: timestep ladder only

A folder of ``scripts/optimize_gait.py`` (its best constant gait action) or of ``scripts/train.py`` (its saved policy)
is measured by :func:`beamloco.rl.evaluate`, beside the paper gait, at the settings it was found at and at a ladder
around them: half the timestep (same control period), half the timestep and half the contact time constant, half and
twice the segments (twice: at half the timestep).  A trained policy observes every joint, so its observation has the
shape of its own segment count: it is measured on the timestep rungs only.  Prints the table and writes
``resolution.md`` and ``resolution.json`` beside the record.
"""

from __future__ import annotations

import argparse
import json
import pathlib
from typing import Any


def ladder(settings: dict[str, Any], mode: str, segments: bool) -> list[tuple[str, dict[str, Any]]]:
    """The resolutions measured: the record's own settings first, then the rungs around them."""
    from beamloco.envs.modes import make_spec

    spec = make_spec(mode, **settings)
    dt, skip, n, tc = spec.timestep, spec.frame_skip, spec.n_segments, spec.contact_timeconst
    half = {"timestep": dt / 2, "frame_skip": 2 * skip}  # the same control period
    rungs = [
        (f"as found (N {n}, dt {dt * 1e3:g} ms, contact {tc * 1e3:g} ms)", {}),
        (f"dt {dt / 2 * 1e3:g} ms", half),
        (f"dt {dt / 2 * 1e3:g} ms, contact {tc / 2 * 1e3:g} ms", {**half, "contact_timeconst": tc / 2}),
    ]
    if segments:
        rungs.append((f"N {n // 2}", {"n_segments": n // 2}))
        rungs.append((f"N {2 * n}, dt {dt / 2 * 1e3:g} ms", {**half, "n_segments": 2 * n}))
    return [(label, {**settings, **extra}) for label, extra in rungs]


def main(argv: list[str] | None = None) -> int:
    from beamloco import rl
    from beamloco.versions import LEARNING, versions_line, versions_record

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", help="a scripts/optimize_gait.py or scripts/train.py output folder (record.json)")
    ap.add_argument("--cycles", type=float, default=None, help="periods per measurement (default: as recorded)")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    folder = pathlib.Path(args.folder)
    if not (folder / "record.json").exists():
        raise SystemExit(f"gait_resolution.py: {folder} has no record.json (scripts/optimize_gait.py or train.py)")
    record = json.loads((folder / "record.json").read_text())
    mode, settings = record["mode"], record["settings"]
    cycles = args.cycles if args.cycles is not None else record.get("eval_cycles")
    if "best_gait" in record:  # optimize_gait.py: one constant gait action
        policy, action_mode, what = rl.constant_action(record["best"]["action"]), "gait", "CMA-ES gait"
    else:  # train.py
        policy, _ = rl.trained_policy(folder)
        action_mode, what = record["action_mode"], f"{record['algo'].upper()} policy ({record['action_mode']})"
    rows = []
    for label, overrides in ladder(settings, mode, segments="best_gait" in record):
        paper = rl.evaluate(mode, cycles=cycles, seed=args.seed, **overrides)
        gait = rl.evaluate(mode, policy, action_mode=action_mode, cycles=cycles, seed=args.seed, **overrides)
        rows.append({"resolution": label, "overrides": overrides, "paper_gait": paper, "gait": gait})
        print(f"{label:42s} paper gait eta forward {paper['eta_forward']:+.3f} (COM up to {paper['max_height']:.2f} m)"
              f"   {what} {gait['eta_forward']:+.3f} (COM up to {gait['max_height']:.2f} m)"
              + (f"   warnings: {gait['warnings']}" if gait["warnings"] or paper["warnings"] else ""), flush=True)
    lines = [f"# {mode}: {what} of `{folder.name}` at other resolutions", "",
             f"`python scripts/gait_resolution.py {folder}`; every entry by `beamloco.rl.evaluate` (seed {args.seed}).",
             "", "| resolution | paper gait: eta forward | highest centre of mass (m) | "
             f"{what}: eta forward | highest centre of mass (m) | warnings |", "|---|---:|---:|---:|---:|---|"]
    for r in rows:
        p, g = r["paper_gait"], r["gait"]
        warn = "; ".join(w.split(":")[0] for w in p["warnings"] + g["warnings"])
        lines.append(f"| {r['resolution']} | {p['eta_forward']:+.3f} | {p['max_height']:.2f} | {g['eta_forward']:+.3f} "
                     f"| {g['max_height']:.2f} | {warn} |")
    versions = versions_record(*LEARNING)
    lines += ["", f"Versions: {versions_line(versions)}."]
    (folder / "resolution.md").write_text("\n".join(lines) + "\n")
    (folder / "resolution.json").write_text(json.dumps({"versions": versions, "rungs": rows}, indent=1, default=str))
    print(f"-> {folder / 'resolution.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
