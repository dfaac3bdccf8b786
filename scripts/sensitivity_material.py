"""How the two fundamental modes depend on the values the paper does not give: Young's modulus E and the period P.

Slither: V / c along the mean heading (c = L / (n P)) at E in {3e5, 1e6, 3e6} Pa (P = 4 s) and P in {2, 4, 8} s
(E = 1e6 Pa).  Crawl: eta (distance per cycle / L) at E in {3e6, 1e7, 3e7} Pa (P = 2 s; the P sweep is
``scripts/sweep_crawl_period.py``).  Default numerics otherwise.  Writes ``results/material_sensitivity.md`` and prints
it.  Usage: ``python scripts/sensitivity_material.py`` (~1 min).
"""

from __future__ import annotations

import pathlib
import time

from beamloco.bench import write_report
from beamloco.envs.runner import run_paper_gait

OUT = pathlib.Path(__file__).resolve().parents[1] / "results" / "material_sensitivity.md"


def slither(**overrides) -> float:
    r = run_paper_gait("Slither", cycles=3.0, **overrides)
    assert not r.warnings, r.warnings
    c = r.spec.length / r.spec.pattern.n_waves / r.spec.period
    return r.metrics["speed_heading"] / c


def crawl(**overrides) -> float:
    r = run_paper_gait("Crawl", cycles=5.0, **overrides)
    assert not r.warnings, r.warnings
    return r.metrics["efficiency"]


def main() -> str:
    t0 = time.perf_counter()
    rows = ["| mode | varied | values | result |", "|---|---|---|---|"]
    es = (3e5, 1e6, 3e6)
    rows.append(f"| Slither | E (Pa), P = 4 s | {' / '.join(f'{e:g}' for e in es)} | V/c = "
                + " / ".join(f"{slither(young=e):.3f}" for e in es) + " |")
    ps = (2.0, 4.0, 8.0)
    rows.append(f"| Slither | P (s), E = 1e6 Pa | {' / '.join(f'{p:g}' for p in ps)} | V/c = "
                + " / ".join(f"{slither(period=p):.3f}" for p in ps) + " |")
    es = (3e6, 1e7, 3e7)
    rows.append(f"| Crawl | E (Pa), P = 2 s | {' / '.join(f'{e:g}' for e in es)} | eta = "
                + " / ".join(f"{crawl(young=e):.3f}" for e in es) + " |")
    text = "\n".join(
        [
            "# Sensitivity to the material and the period (values the paper does not give)",
            "",
            *rows,
            "",
            f"Produced by `python scripts/sensitivity_material.py` in {time.perf_counter() - t0:.0f} s "
            "(Slither 3 periods, 1 settling; Crawl 5 periods, 1 settling).",
        ]
    )
    write_report(OUT, text)
    return text


if __name__ == "__main__":
    main()
