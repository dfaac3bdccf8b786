"""A learned or optimised gait measured again at finer and coarser resolutions: is its figure the beam's, or the
setting's?  (extra ``rl`` for a trained policy; a CMA-ES gait needs only the core install)

    beamloco study gait-resolution results/rl/JumpForward-cmaes   # -> resolution.md, .json in that folder
    beamloco study gait-resolution results/rl/Crawl-ppo --cycles 2     # a trained policy: timestep ladder only

A folder of ``scripts/optimize_gait.py`` (its best constant gait action) or of ``scripts/train.py`` (its saved policy)
is measured by :func:`beamloco.rl.evaluate`, beside the paper gait, at the settings it was found at and at a ladder
around them: half the timestep (same control period), half the timestep and half the contact time constant, half and
twice the segments (twice: at half the timestep).  A trained policy observes every joint, so its observation has the
shape of its own segment count: it is measured on the timestep rungs only.
"""

from __future__ import annotations

import argparse
import json
import pathlib
from typing import Any

from beamloco.studies.harness import Study, Table
from beamloco.versions import LEARNING
from beamloco import rl
from beamloco.envs.modes import make_spec


def ladder(settings: dict[str, Any], mode: str, segments: bool) -> list[tuple[str, dict[str, Any]]]:
    """The resolutions measured: the record's own settings first, then the rungs around them."""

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


def read_record(folder: pathlib.Path) -> dict[str, Any]:
    if not (folder / "record.json").exists():
        raise SystemExit(f"{folder} has no record.json (scripts/optimize_gait.py or scripts/train.py output)")
    return json.loads((folder / "record.json").read_text())


def gait_of(folder: pathlib.Path, record: dict[str, Any]) -> tuple[Any, str, str]:
    """The recorded gait as a policy factory, its action mode and its name."""

    if "best_gait" in record:  # optimize_gait.py: one constant gait action
        return rl.constant_action(record["best"]["action"]), "gait", "CMA-ES gait"
    policy, _ = rl.trained_policy(folder)  # train.py
    return policy, record["action_mode"], f"{record['algo'].upper()} policy ({record['action_mode']})"


def rungs(args: argparse.Namespace) -> Table:

    folder = pathlib.Path(args.folder)
    record = read_record(folder)
    mode = record["mode"]
    cycles = args.cycles if args.cycles is not None else record.get("eval_cycles")
    policy, action_mode, what = gait_of(folder, record)

    def run(rung: tuple[str, dict[str, Any]]) -> dict[str, Any]:
        label, overrides = rung
        return {"resolution": label, "overrides": overrides,
                "paper_gait": rl.evaluate(mode, cycles=cycles, seed=args.seed, **overrides),
                "gait": rl.evaluate(mode, policy, action_mode=action_mode, cycles=cycles, seed=args.seed, **overrides)}

    def row(rung: tuple[str, dict[str, Any]], r: dict[str, Any]) -> str:
        p, g = r["paper_gait"], r["gait"]
        warn = "; ".join(w.split(":")[0] for w in p["warnings"] + g["warnings"])
        return (f"| {r['resolution']} | {p['eta_forward']:+.3f} | {p['max_height']:.2f} | {g['eta_forward']:+.3f} "
                f"| {g['max_height']:.2f} | {warn} |")

    return Table(
        head=[f"# {mode}: {what} of `{folder.name}` at other resolutions", "",
              f"Every entry by `beamloco.rl.evaluate` (seed {args.seed}).", "",
              "| resolution | paper gait: eta forward | highest centre of mass (m) | "
              f"{what}: eta forward | highest centre of mass (m) | warnings |", "|---|---:|---:|---:|---:|---|"],
        cases=ladder(record["settings"], mode, segments="best_gait" in record),
        run=run,
        row=row,
        record=lambda rung, r: r,
    )


def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("folder", help="a scripts/optimize_gait.py or scripts/train.py output folder (record.json)")
    ap.add_argument("--cycles", type=float, default=None, help="periods per measurement (default: as recorded)")
    ap.add_argument("--seed", type=int, default=0)


STUDY = Study(
    name="gait-resolution",
    measures="A learned or optimised gait's eta and height again at half / twice the timestep and segments.",
    writes="resolution.md (+ .json) in the run's folder",
    parts={"rungs": rungs},
    arguments=_arguments,
    report_path=lambda args: pathlib.Path(args.folder) / "resolution.md",
    versions=LEARNING,
    doc=__doc__,
)
