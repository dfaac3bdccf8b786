"""Where a default misses its converged rung: each check's quantity at the default, at other reset seeds, at twice
the segments alone, at half the timestep alone and at both (the converged rung, :mod:`beamloco.convergence`).

The main table gives one number per mode, the headline metric's error at the default against the converged rung
(2N and dt / 2 together).  This study splits it: the seeds show the spread the start's noise alone gives (a figure
that moves as much between seeds is not a resolution error), 2N alone and dt / 2 alone show which of the two the
error comes from, and every check's verdict is given on each run, so an outcome that holds only at the default is
seen.  The modes it runs by default are those the main table finds over the 5 % tolerance or with a verdict the
converged rung does not share.

    beamloco study default-spread [--modes JumpBackward,Spin] [--seeds 1 2] [--out results/default_spread.md]
"""

from __future__ import annotations

import argparse
from typing import Any

from beamloco.convergence import fine_overrides
from beamloco.envs.modes import MODES
from beamloco.envs.modes.spec import bench_mode
from beamloco.studies.harness import Study, Table, check_modes, checks_run, fmt

MODES_DEFAULT = ("JumpBackward", "JumpObstacle", "Spin", "SlitherRough", "SquirmCrevice", "CreepCrevice",
                 "HelixRoll")
"""The modes whose default the main table finds unconverged (measured: docs/benchmarks.md, "Defaults against the
converged rung")."""
SEEDS = (1, 2)
"""Reset seeds run at the default besides the main table's seed 0."""


def rungs(name: str, seeds: tuple[int, ...]) -> list[tuple[str, dict[str, Any], int]]:
    """``(label, overrides, seed)`` of every run of mode ``name``: the default at seed 0 and at ``seeds``, 2N alone,
    dt / 2 alone (``frame_skip`` doubled: the same control period) and the converged rung."""
    fine = fine_overrides(MODES[name])
    half_dt = {"timestep": fine["timestep"], "frame_skip": fine["frame_skip"]}
    return ([("default", {}, 0)] + [(f"default, seed {s}", {}, s) for s in seeds]
            + [("2N", {"n_segments": fine["n_segments"]}, 0), ("dt / 2", half_dt, 0), ("2N and dt / 2", fine, 0)])


measure = checks_run
"""One paper-gait run of the main table's length: every check's quantity and verdict, the headline metric."""


def part_spread(args: argparse.Namespace) -> list[Table]:
    tables = []
    for name in args.modes:
        spec = MODES[name]
        metric = bench_mode(name).metric
        quantities = [c.quantity for c in spec.checks]
        columns = [metric] + [q for q in quantities if q != metric]

        def row(case: tuple[str, dict[str, Any], int], r: dict[str, Any], columns=columns) -> str:
            found = {c["quantity"]: c for c in r["checks"]}
            cells = []
            for q in columns:
                if q in found:
                    cells.append(f"{fmt(found[q]['value'], '.4g')} ({found[q]['verdict']})")
                else:
                    cells.append(fmt(r["value"], ".4g"))
            warn = ", ".join(r["warnings"]) or "-"
            return f"| {case[0]} | {' | '.join(cells)} | {r['real_time_factor']:.3g} | {warn} |"

        tables.append(Table(
            head=[f"## {name}", "",
                  f"Default N = {spec.n_segments}, dt = {1e3 * spec.timestep:g} ms; {spec.episode_cycles:g} cycles; "
                  f"headline metric `{metric}`.", "",
                  "| run | " + " | ".join(f"`{q}`" for q in columns) + " | real-time factor | warnings |",
                  "|---|" + "---|" * (len(columns) + 2)],
            cases=rungs(name, tuple(args.seeds)),
            run=lambda case, name=name: measure(name, case[1], case[2]),
            row=row,
            record=lambda case, r: {"run": case[0], **r},
        ))
    return tables


def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--modes", type=lambda s: [m for m in s.split(",") if m], default=list(MODES_DEFAULT),
                    help=f"comma-separated modes (default: {','.join(MODES_DEFAULT)})")
    ap.add_argument("--seeds", type=int, nargs="*", default=list(SEEDS),
                    help="reset seeds run at the default besides seed 0 (default: %(default)s)")


def _title(args: argparse.Namespace) -> list[str]:
    check_modes("default-spread", args.modes)
    return ["# Defaults against the converged rung, split", "",
            "Each check's quantity (and its verdict) at the default, at other reset seeds, at 2N alone, at dt / 2 "
            "alone and at both (the converged rung); the main table's cycles.", ""]


STUDY = Study(
    name="default-spread",
    measures="Where a default misses its converged rung: the seeds' spread, 2N alone, dt / 2 alone, every verdict.",
    writes="results/default_spread.md (+ .json)",
    out="results/default_spread.md",
    title=_title,
    parts={"spread": part_spread},
    arguments=_arguments,
    doc=__doc__,
)
