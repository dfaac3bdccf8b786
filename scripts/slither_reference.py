"""Table of the quasi-static reference slithering speed against the paper's Eq (1)/(2).

Runs :func:`beamloco.references.slither.slither_reference` for Tmax in {0.05, 0.1, 0.2} x nu in {-0.3, 0, +0.3} with two
waves on L = 2 m, h = d = 0.05 m, P = 4 s, prints a Markdown table and writes it to ``results/slither_reference.md``.

Usage: ``/work/venv/bin/python scripts/slither_reference.py``
"""

from __future__ import annotations

import pathlib
import time

from beamloco.bench import write_report
from beamloco.references.slither import eq_speed, slither_reference

AMPLITUDES = (0.05, 0.1, 0.2)
POISSON = (-0.3, 0.0, 0.3)
GEOM = dict(n_waves=2.0, length=2.0, height=0.05, period=4.0)
OUT = pathlib.Path(__file__).resolve().parents[1] / "results" / "slither_reference.md"


def main() -> str:
    rows = [
        "| Tmax | nu | V/c ref (mean heading) | V/c ref (initial axis) | V/c Eq (1)/(2) | ref / Eq | heading (deg) |",
        "|---:|---:|---:|---:|---:|---:|---:|",
    ]
    t0 = time.perf_counter()
    for amp in AMPLITUDES:
        for nu in POISSON:
            r = slither_reference(amplitude=amp, poisson=nu, width=GEOM["height"], **GEOM)
            eq = eq_speed(amplitude=amp, poisson=nu, **GEOM) / r["c"]
            ratio = f"{r['V_heading_over_c'] / eq:+.3f}" if eq != 0.0 else "n/a"
            rows.append(
                f"| {amp:g} | {nu:+g} | {r['V_heading_over_c']:+.4f} | {r['V_over_c']:+.4f} | {eq:+.4f} | {ratio} "
                f"| {r['heading'] * 57.29577951308232:+.1f} |"
            )
    elapsed = time.perf_counter() - t0
    text = "\n".join(
        [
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
            *rows,
            "",
            f"{len(AMPLITUDES) * len(POISSON)} runs in {elapsed:.2f} s.",
            "",
        ]
    )
    write_report(OUT, text)
    print(f"wrote {OUT}")
    return text


if __name__ == "__main__":
    main()
