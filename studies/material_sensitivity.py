"""How the two fundamental modes depend on the values the paper does not give: Young's modulus E and the period P.

Slither: V / c along the mean heading (c = L / (n P)) at E in {3e5, 1e6, 3e6} Pa (P = 4 s) and P in {2, 4, 8} s
(E = 1e6 Pa).  Crawl: eta (distance per cycle / L) at E in {3e6, 1e7, 3e7} Pa (P = 2 s; the P sweep is ``beamloco
study crawl-period``).  Default numerics otherwise; Slither 3 periods, Crawl 5, the first discarded (~1 min).
"""

from __future__ import annotations

import argparse
from typing import Any, NamedTuple

from beamloco.envs.runner import run_paper_gait
from beamloco.studies.harness import Study, Table


def slither(**overrides: Any) -> float:
    """Slither's steady speed along the mean heading over the wave speed, V / c."""
    r = run_paper_gait("Slither", cycles=3.0, **overrides)
    assert not r.warnings, r.warnings
    c = r.spec.length / r.spec.pattern.n_waves / r.spec.period
    return r.metrics["speed_heading"] / c


def crawl(**overrides: Any) -> float:
    """Crawl's efficiency eta (distance per cycle / L)."""
    r = run_paper_gait("Crawl", cycles=5.0, **overrides)
    assert not r.warnings, r.warnings
    return r.metrics["efficiency"]


MEASURES = {"Slither": (slither, "V/c"), "Crawl": (crawl, "eta")}
"""What each mode's sweep measures, and its name in the table."""


class Sweep(NamedTuple):
    """One row: ``mode`` with ``field`` (a spec field, ``varied`` in words) at each of ``values``."""

    mode: str
    varied: str
    field: str
    values: tuple[float, ...]

    @property
    def label(self) -> str:
        return f"{self.mode}: {self.varied}"


SWEEPS = (
    Sweep("Slither", "E (Pa), P = 4 s", "young", (3e5, 1e6, 3e6)),
    Sweep("Slither", "P (s), E = 1e6 Pa", "period", (2.0, 4.0, 8.0)),
    Sweep("Crawl", "E (Pa), P = 2 s", "young", (3e6, 1e7, 3e7)),
)


def measure(sweep: Sweep) -> list[float]:
    fn, _ = MEASURES[sweep.mode]
    return [fn(**{sweep.field: v}) for v in sweep.values]


def row(sweep: Sweep, results: list[float]) -> str:
    name = MEASURES[sweep.mode][1]
    return (f"| {sweep.mode} | {sweep.varied} | {' / '.join(f'{v:g}' for v in sweep.values)} | {name} = "
            + " / ".join(f"{x:.3f}" for x in results) + " |")


def sweeps(args: argparse.Namespace) -> Table:
    return Table(
        head=["| mode | varied | values | result |", "|---|---|---|---|"],
        cases=SWEEPS,
        run=measure,
        row=row,
        record=lambda sweep, results: {**sweep._asdict(), MEASURES[sweep.mode][1]: results},
    )


STUDY = Study(
    name="material-sensitivity",
    measures="Slither's V/c and Crawl's eta against Young's modulus and the period (values the paper does not give).",
    writes="results/material_sensitivity.md (+ .json)",
    out="results/material_sensitivity.md",
    title=lambda args: ["# Sensitivity to the material and the period (values the paper does not give)", ""],
    parts={"sweeps": sweeps},
    reading=lambda args, data: ["(Slither 3 periods, 1 settling; Crawl 5 periods, 1 settling.)"],
    doc=__doc__,
)
