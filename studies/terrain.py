"""Terrain (the paper's Section 4): how a mode's progress depends on the ground it meets.

``--part rough``: a mode's speed along its heading on uneven ground against the RMS height of the bumps (0 = the
flat floor), each run beside its flat-floor twin (``speed_kept_rough``), over ground seeds.  ``--part block``: a
mode's paper gait toward a block, against the block's height and distance: whether the whole beam ends beyond it
(``past_obstacle`` > 0) and how long it touched it.

    beamloco study terrain [--part rough|block] [--modes Slither] [--rms 0 0.0125 0.025 0.05] [--seeds 0 1]
                           [--heights 0.05 0.1] [--distances 0.1 0.25 0.5] [--cycles C] [--out results/terrain.md]
"""

from __future__ import annotations

import argparse
import itertools
import math

from beamloco.envs.modes import MODES
from beamloco.envs.modes.sec4 import ROUGH_CORRELATION, ROUGH_EXTENT
from beamloco.envs.runner import run_paper_gait
from beamloco.studies.harness import Study, Table

RMS = (0.0, 0.0125, 0.025, 0.05)
"""RMS heights (m) of the rough-ground sweep: flat, h / 4, h / 2 (SlitherRough's), h, at h = 0.05 m."""
SEEDS = (0, 1)
HEIGHTS = (0.05, 0.1)
"""Block heights (m): h and 2 h."""
DISTANCES = (0.1, 0.25, 0.5)
"""Block distances (m) from the leading end (signed by each mode's direction of travel)."""


def _cycles(name: str, args: argparse.Namespace) -> float:
    return args.cycles if args.cycles is not None else MODES[name].episode_cycles


def rough(case: tuple[str, float, int], args: argparse.Namespace) -> dict:
    """``case = (mode, rms, seed)``: the speed along the heading on that ground and on the flat floor."""
    name, rms, seed = case
    cycles = _cycles(name, args)
    if rms == 0:
        r = run_paper_gait(name, cycles=cycles)
        flat = r.metrics["speed_heading"]
        return dict(mode=name, rms=rms, seed=seed, speed=flat, flat=flat, kept=1.0, warnings=r.warnings,
                    rtf=r.real_time_factor)
    r = run_paper_gait(name, cycles=cycles, rough_rms=rms, rough_seed=seed, rough_correlation=ROUGH_CORRELATION,
                       rough_extent=ROUGH_EXTENT)
    m = r.metrics
    return dict(mode=name, rms=rms, seed=seed, speed=m["speed_heading"], flat=m["flat_speed_heading"],
                kept=m["speed_kept_rough"], warnings=r.warnings, rtf=r.real_time_factor)


def rough_row(case, r: dict) -> str:
    return (f"| {r['mode']} | {r['rms'] * 1000:g} | {r['seed']} | {r['speed']:+.4f} | {r['flat']:+.4f} "
            f"| {r['kept']:.3f} | {','.join(r['warnings']) or '-'} | {r['rtf']:.2f} |")


def rough_part(args: argparse.Namespace, modes: list[str]) -> Table:
    seeds = list(args.seeds)
    cases = [(m, rms, s) for m in modes for rms in args.rms for s in (seeds if rms > 0 else seeds[:1])]
    return Table(
        head=["| mode | RMS height (mm) | ground seed | speed along heading (m/s) | flat twin (m/s) | kept "
              "| warnings | real-time factor |", "|---|---|---|---|---|---|---|---|"],
        cases=cases, run=lambda case: rough(case, args), row=rough_row, record=lambda case, r: r,
    )


def block(case: tuple[str, float, float], args: argparse.Namespace) -> dict:
    """``case = (mode, height, distance)``: the mode's paper gait toward a block 0.1 m deep across its way."""
    name, height, distance = case
    spec = MODES[name]
    sign = -1.0 if spec.terrain is not None and spec.terrain.block_distance < 0 else 1.0
    r = run_paper_gait(name, cycles=_cycles(name, args), block_height=height, block_distance=sign * distance,
                       block_depth=0.1)
    m = r.metrics
    return dict(mode=name, height=height, distance=sign * distance, past=m["past_obstacle"],
                touch=m["obstacle_contact_time"], moved=m["total_displacement"], warnings=r.warnings,
                rtf=r.real_time_factor)


def block_row(case, r: dict) -> str:
    over = "yes" if r["past"] > 0 else "no"
    return (f"| {r['mode']} | {r['height'] * 1000:g} | {r['distance']:+g} | {over} | {r['past']:+.3f} "
            f"| {r['touch']:.2f} | {r['moved']:+.3f} | {','.join(r['warnings']) or '-'} | {r['rtf']:.2f} |")


def block_part(args: argparse.Namespace, modes: list[str]) -> Table:
    return Table(
        head=["| mode | block height (mm) | distance (m) | whole beam beyond | past far face (m) | touching (s) "
              "| total displacement (m) | warnings | real-time factor |", "|---|---|---|---|---|---|---|---|---|"],
        cases=list(itertools.product(modes, args.heights, args.distances)),
        run=lambda case: block(case, args), row=block_row, record=lambda case, r: r,
    )


def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--cycles", type=float, default=None, help="periods per run (default: each mode's episode)")
    ap.add_argument("--modes", nargs="*", default=None, help="modes (default: Slither for rough, RiseObstacle, "
                    "JumpObstacle and Crawl for block)")
    ap.add_argument("--rms", type=float, nargs="*", default=RMS, help="RMS heights (m) of the uneven ground")
    ap.add_argument("--seeds", type=int, nargs="*", default=SEEDS, help="ground seeds (rough_seed)")
    ap.add_argument("--heights", type=float, nargs="*", default=HEIGHTS, help="block heights (m)")
    ap.add_argument("--distances", type=float, nargs="*", default=DISTANCES,
                    help="block distances (m) ahead of the leading end")


def _check(args: argparse.Namespace, part: str) -> list[str]:
    modes = args.modes or (["Slither"] if part == "rough" else ["RiseObstacle", "JumpObstacle", "Crawl"])
    for name in modes:
        if name not in MODES or MODES[name].medium != "ground":
            raise SystemExit(f"--modes {name}: not a registered mode on the ground")
    if any(not math.isfinite(v) or v < 0 for v in (*args.rms, *args.heights, *args.distances)):
        raise SystemExit("--rms, --heights and --distances take finite values >= 0")
    return modes


def _part(name: str):
    def make(args: argparse.Namespace) -> Table:
        modes = _check(args, name)
        return rough_part(args, modes) if name == "rough" else block_part(args, modes)
    return make


STUDY = Study(
    name="terrain",
    measures="Section 4's terrain: speed kept on uneven ground against its RMS height; crossing a block.",
    writes="results/terrain.md (+ .json)",
    out="results/terrain.md",
    title=lambda args: [
        "# Terrain (Section 4): uneven ground and a block on the way",
        "",
        "rough: the speed along the mean heading (steady state) on a Gaussian random ground of correlation length "
        f"{ROUGH_CORRELATION:g} m beside the flat-floor twin at the same settings (kept = their ratio). block: the "
        "paper gait toward a block 0.1 m deep; beyond = the rearmost segment ends past its far face.",
        "",
    ],
    parts={"rough": _part("rough"), "block": _part("block")},
    arguments=_arguments,
    doc=__doc__,
)
