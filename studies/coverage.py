"""Fig 11a measured: which of the paper's ten terrains the modes cover (:data:`beamloco.comparison.TERRAINS`).

Each cell is one run of a mode's paper gait: every ground mode of ``--modes`` (default
:data:`~beamloco.comparison.GROUND_MODES`) on the flat floor, then on uneven ground, toward a block and toward a
crevice placed the way it went on the flat floor; the climbing structures, the wire, water and sand by the mode built
for each.  The paper's claim: the beam "covers all of them".

    beamloco study terrains [--modes Crawl Slither ...] [--terrains "flat ground" crevice ...] [--cycles C]
                            [--jobs N] [--out results/terrains.md]
"""

from __future__ import annotations

import argparse
import concurrent.futures
import math
import multiprocessing
import os
from typing import Any

from beamloco import comparison
from beamloco.envs.modes import MODES
from beamloco.envs.runner import run_paper_gait
from beamloco.studies.harness import Report, Study, progress, warned

BY_NAME = {t.name: t for t in comparison.TERRAINS}


def cell(terrain: str, mode: str, direction: float, cycles: float | None) -> dict[str, Any]:
    """One cell: ``mode``'s paper gait on ``terrain`` (its obstacles placed toward ``direction`` along x)."""
    t = BY_NAME[terrain]
    overrides = comparison.terrain_overrides(t, direction) if t.on_ground else {}
    try:
        r = run_paper_gait(mode, cycles=cycles, **overrides)
    except Exception as e:  # a cell that cannot run is reported, not the study stopped
        return dict(terrain=terrain, mode=mode, ok=False, error=f"{type(e).__name__}: {e}", value=None)
    passed = all(ok for check, _, ok in r.checks() if not check.figure)  # a paper figure never fails a mode
    value, ok = t.judge(mode, r.metrics, passed)
    return dict(terrain=terrain, mode=mode, ok=bool(ok), error=None, value=value,
                direction=math.copysign(1.0, r.metrics["total_displacement"]), warnings=r.warnings,
                rtf=r.real_time_factor)


def _run_all(todo: list[tuple[str, str, float]], cycles: float | None, jobs: int) -> list[dict[str, Any]]:
    """Run the cells ``(terrain, mode, direction)``, in ``jobs`` spawned processes where > 1, reporting each."""
    out = []
    if jobs == 1:
        for k, (t, m, d) in enumerate(todo):
            out.append(cell(t, m, d, cycles))
            progress(f"[terrains {k + 1}/{len(todo)}] {m} on {t}")
        return out
    ctx = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(jobs, mp_context=ctx) as pool:
        futures = {pool.submit(cell, t, m, d, cycles): (t, m) for t, m, d in todo}
        for k, future in enumerate(concurrent.futures.as_completed(futures)):
            out.append(future.result())
            t, m = futures[future]
            progress(f"[terrains {k + 1}/{len(todo)}] {m} on {t}")
    return out


def measure(args: argparse.Namespace) -> Report:
    """The matrix and every cell, from the command line's modes, terrains, cycles and jobs."""
    if args.jobs < 1:
        raise SystemExit(f"--jobs {args.jobs}: at least 1")
    if args.cycles is not None and not (math.isfinite(args.cycles) and args.cycles > 0):
        raise SystemExit(f"--cycles {args.cycles:g}: a positive number of periods")
    modes = list(args.modes)
    for name in modes:
        if name not in MODES or MODES[name].medium != "ground" or MODES[name].structure is not None:
            raise SystemExit(f"--modes {name}: not a registered mode on the open ground")
    terrains = args.terrains or list(BY_NAME)
    for name in terrains:
        if name not in BY_NAME:
            raise SystemExit(f"--terrains {name!r}: not one of {', '.join(map(repr, BY_NAME))}")
    cells = [c for c in comparison.coverage_cells(modes) if c[0] in terrains]
    # first the flat floor and the terrains with modes of their own; the flat runs give each ground mode's way
    first = [(t, m, 1.0) for t, m in cells if t == "flat ground" or not BY_NAME[t].on_ground]
    flat_needed = sorted({m for t, m in cells if BY_NAME[t].on_ground and t != "flat ground"} -
                         {m for t, m, _ in first if t == "flat ground"})
    first += [("flat ground", m, 1.0) for m in flat_needed]
    results = _run_all(first, args.cycles, args.jobs)
    way = {r["mode"]: r.get("direction", 1.0) for r in results if r["terrain"] == "flat ground"}
    rest = [(t, m, way.get(m, 1.0)) for t, m in cells if BY_NAME[t].on_ground and t != "flat ground"]
    results += _run_all(rest, args.cycles, args.jobs)
    kept = {(r["terrain"], r["mode"]): r for r in results if (r["terrain"], r["mode"]) in set(cells)}
    table, covered = comparison.coverage_table({c: kept[c] for c in cells})
    n = len({t for t, _ in cells})
    lines = [
        "# Fig 11a measured: the terrains the modes cover",
        "",
        "The paper: \"Ten representative terrains are listed ... and the present beam model covers all of them, "
        "while the previous (soft) robots usually span 1-4 kinds\" (Sec 4, Fig 11a). Each cell is one run of the "
        "mode's paper gait (its own cycles"
        + ("" if args.cycles is None else f"; here {args.cycles:g}") + "), judged on the terrain's outcome; on "
        "the ground terrains the obstacle lies the way the mode went on the flat floor. Blank: not attempted (the "
        "mode cannot start there).",
        "",
        f"**{covered} of {n} terrains covered** (the paper: all ten).",
        "",
        table,
        "## Every cell",
        "",
        "| terrain | mode | measured | outcome met | warnings | real-time factor |",
        "|---|---|---|---|---|---|",
    ]
    for t, m in cells:
        r = kept[(t, m)]
        if r["error"]:
            lines.append(f"| {t} | {m} | {r['error']} | no | - | - |")
            continue
        value = "-" if r["value"] is None else f"{r['value']:+.4g}"
        lines.append(f"| {t} | {m} | {value} | {'yes' if r['ok'] else 'no'} | "
                     f"{warned(r['warnings']).strip() or '-'} | {r['rtf']:.2f} |")
    lines += ["", "Measured: movement efficiency (moving distance per cycle / L, `beamloco.comparison`) on flat and "
              "uneven ground; past_obstacle (m) at the block; through_obstacle (m) at the crevice.", ""]
    return Report(lines, {"covered": covered, "terrains": n, "cells": [kept[c] for c in cells]})


def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--modes", nargs="*", default=list(comparison.GROUND_MODES),
                    help="ground modes tried on the ground terrains (default: one of each way of moving)")
    ap.add_argument("--terrains", nargs="*", default=None, help="only these terrains (default: all ten)")
    ap.add_argument("--cycles", type=float, default=None, help="periods per run (default: each mode's episode)")
    ap.add_argument("--jobs", type=int, default=min(os.cpu_count() or 1, 8),
                    help="runs at once, each in its own process (default: every core)")


STUDY = Study(
    name="terrains",
    measures="Fig 11a: the terrain-by-mode coverage matrix (ten terrains, a paper-gait run per cell).",
    writes="results/terrains.md (+ .json)",
    out="results/terrains.md",
    measure=measure,
    arguments=_arguments,
    doc=__doc__,
)
