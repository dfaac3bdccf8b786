"""Crawl (Fig 1): net efficiency eta per cycle against the gait period P (and the material damping time).

Quasi-statically the low-friction tail slides forward while bending and back while unbending, so the net motion per
cycle tends to 0; the paper's eta ~ 0.2 needs dynamics (stage II: the centre of mass carries momentum through the
reversal).  This sweep shows where the beam starts to crawl and how eta depends on P and on damping.

    python scripts/sweep_crawl_period.py [--cycles 6] [--out results/crawl_period.md]
"""

from __future__ import annotations

import argparse

from beamloco.bench import write_report
from beamloco.envs.runner import run_paper_gait

PERIODS = (0.5, 0.75, 1.0, 1.5, 2.0, 4.0, 8.0)
DAMPING = (0.003, 0.01, 0.03)


def sweep(periods=PERIODS, damping=DAMPING, cycles: float = 6.0) -> list[dict]:
    rows = []
    for tau in damping:
        for period in periods:
            r = run_paper_gait("Crawl", cycles=cycles, period=period, damping_time=tau)
            rows.append(
                dict(period=period, damping_time=tau, eta=r.metrics["efficiency"],
                     displacement=r.metrics["displacement"], warnings=r.warnings, rtf=r.real_time_factor)
            )
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cycles", type=float, default=6.0)
    ap.add_argument("--periods", type=float, nargs="*", default=PERIODS)
    ap.add_argument("--damping", type=float, nargs="*", default=DAMPING)
    ap.add_argument("--out", default="results/crawl_period.md")
    args = ap.parse_args(argv)
    rows = sweep(args.periods, args.damping, args.cycles)
    lines = [
        "# Crawl: efficiency against period P and damping time (paper: eta ~ 0.2)",
        "",
        f"`python scripts/sweep_crawl_period.py --cycles {args.cycles:g}`; eta = steady displacement per cycle / L "
        "(first cycle discarded), + = toward the high-friction head.",
        "",
        "| damping_time (s) | P (s) | signed eta | warnings | real-time factor |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        signed = r["eta"] if r["displacement"] >= 0 else -r["eta"]
        lines.append(f"| {r['damping_time']:g} | {r['period']:g} | {signed:+.3f} | {','.join(r['warnings']) or '-'} "
                     f"| {r['rtf']:.1f} |")
    text = "\n".join(lines) + "\n"
    write_report(args.out, text, rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
