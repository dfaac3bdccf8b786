"""Crawl (Fig 1): net efficiency eta per cycle against the gait period P (and the material damping time).

Quasi-statically the low-friction tail slides forward while bending and back while unbending, so the net motion per
cycle tends to 0; the paper's eta ~ 0.2 needs dynamics (stage II: the centre of mass carries momentum through the
reversal).  This sweep shows where the beam starts to crawl and how eta depends on P and on damping.

    beamloco study crawl-period [--cycles 6] [--periods 0.5 1 2] [--damping 0.01] [--out results/crawl_period.md]
"""

from __future__ import annotations

import argparse
import itertools

from beamloco.envs.runner import run_paper_gait
from beamloco.studies.harness import Study, Table

PERIODS = (0.5, 0.75, 1.0, 1.5, 2.0, 4.0, 8.0)
DAMPING = (0.003, 0.01, 0.03)


def crawl(case: tuple[float, float], cycles: float) -> dict:
    """Crawl's paper gait at ``case = (damping_time, period)``: eta, displacement, warnings, real-time factor."""
    tau, period = case
    r = run_paper_gait("Crawl", cycles=cycles, period=period, damping_time=tau)
    return dict(period=period, damping_time=tau, eta=r.metrics["efficiency"], displacement=r.metrics["displacement"],
                warnings=r.warnings, rtf=r.real_time_factor)


def row(case: tuple[float, float], r: dict) -> str:
    signed = r["eta"] if r["displacement"] >= 0 else -r["eta"]
    return (f"| {r['damping_time']:g} | {r['period']:g} | {signed:+.3f} | {','.join(r['warnings']) or '-'} "
            f"| {r['rtf']:.1f} |")


def sweep(args: argparse.Namespace) -> Table:
    return Table(
        head=["| damping_time (s) | P (s) | signed eta | warnings | real-time factor |", "|---|---|---|---|---|"],
        cases=list(itertools.product(args.damping, args.periods)),
        run=lambda case: crawl(case, args.cycles),
        row=row,
        record=lambda case, r: r,
    )


def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--periods", type=float, nargs="*", default=PERIODS, help="gait periods P (s)")
    ap.add_argument("--damping", type=float, nargs="*", default=DAMPING, help="material damping times (s)")


STUDY = Study(
    name="crawl-period",
    measures="Crawl's efficiency eta against the gait period and the material damping time.",
    writes="results/crawl_period.md (+ .json)",
    out="results/crawl_period.md",
    title=lambda args: [
        "# Crawl: efficiency against period P and damping time (paper: eta ~ 0.2)",
        "",
        f"{args.cycles:g} periods per run; eta = steady displacement per cycle / L (first cycle discarded), + = toward "
        "the high-friction head.",
        "",
    ],
    parts={"sweep": sweep},
    cycles=6.0,
    cycles_help="periods per run, the first discarded",
    arguments=_arguments,
    doc=__doc__,
)
