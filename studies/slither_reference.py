"""The quasi-static reference slithering speed against the paper's Eq (1)/(2).

Runs :func:`beamloco.references.slither.slither_reference` for Tmax in {0.05, 0.1, 0.2} x nu in {-0.3, 0, +0.3} with two
waves on L = 2 m, h = d = 0.05 m, P = 4 s (a second or so: no MuJoCo).
"""

from __future__ import annotations

import argparse
import itertools
import math
from typing import Any

from beamloco.references.slither import eq_speed, slither_reference
from beamloco.studies.harness import Study, Table

AMPLITUDES = (0.05, 0.1, 0.2)
POISSON = (-0.3, 0.0, 0.3)
GEOM = dict(n_waves=2.0, length=2.0, height=0.05, period=4.0)


def reference(case: tuple[float, float]) -> dict[str, Any]:
    """The reference at ``case = (Tmax, nu)``: V / c along the mean heading and the initial axis, Eq (1)/(2)'s."""
    amp, nu = case
    r = slither_reference(amplitude=amp, poisson=nu, width=GEOM["height"], **GEOM)
    eq = eq_speed(amplitude=amp, poisson=nu, **GEOM) / r["c"]
    return {"amplitude": amp, "poisson": nu, "V_heading_over_c": r["V_heading_over_c"], "V_over_c": r["V_over_c"],
            "eq_over_c": eq, "heading": r["heading"]}


def row(case: tuple[float, float], r: dict[str, Any]) -> str:
    eq = r["eq_over_c"]
    ratio = f"{r['V_heading_over_c'] / eq:+.3f}" if eq != 0.0 else "n/a"
    return (f"| {r['amplitude']:g} | {r['poisson']:+g} | {r['V_heading_over_c']:+.4f} | {r['V_over_c']:+.4f} "
            f"| {eq:+.4f} | {ratio} | {math.degrees(r['heading']):+.1f} |")


def table(args: argparse.Namespace) -> Table:
    return Table(
        head=["| Tmax | nu | V/c ref (mean heading) | V/c ref (initial axis) | V/c Eq (1)/(2) | ref / Eq | heading "
              "(deg) |", "|---:|---:|---:|---:|---:|---:|---:|"],
        cases=list(itertools.product(AMPLITUDES, POISSON)),
        run=reference,
        row=row,
        record=lambda case, r: r,
    )


STUDY = Study(
    name="slither-reference",
    measures="The quasi-static slithering reference's V/c against the paper's Eq (1)/(2) over Tmax x nu.",
    writes="results/slither_reference.md (+ .json)",
    out="results/slither_reference.md",
    title=lambda args: [
        "# Quasi-static slithering reference vs Eq (1)/(2)",
        "",
        "n = 2 waves, L = 2 m, h = d = 0.05 m, P = 4 s, alpha = 1; c = L / (n P) = 0.25 m/s; + = toward the head "
        "(with the wave).",
        "Model: prescribed shape, one Poisson contact edge per point, isotropic Coulomb friction, force and torque "
        "balance at each instant (`beamloco.references.slither`, default resolution).",
        "Eq (1)/(2) read with the wavelength L/n in place of L and kappa0 = 2 Tmax / h; 0 for nu = 0.",
        "'mean heading': displacement per period along the time-mean heading (phase independent); "
        "'initial axis': along the body axis at t = 0.",
        "",
    ],
    parts={"reference": table},
    reading=lambda args, data: [f"{len(AMPLITUDES) * len(POISSON)} runs."],
    doc=__doc__,
)
