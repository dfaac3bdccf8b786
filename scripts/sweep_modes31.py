"""Section 3.1 modes (Figs 3-5): how each outcome depends on the values the paper does not give.

The paper's Sec 3.1 gives geometry and friction but no material, release rate, pre-curvature or sled connection.
This sweep measures, on short runs of each mode's paper gait (the same lengths as tests/test_modes_31.py):

* ``material``: every mode at E = 3e6 / 1e7 (Crawl's) / 2e7 / 3e7 / 5e7 (default) Pa, with its paper checks passed
  or failed;
* ``segments``: every mode at N = 20 / 40 / 80 (convergence; defaults per mode in envs/modes/);
* ``curvature``: CurvedTurn against its in-plane rest curvature (1/m);
* ``sled``: the sled modes against the cross-link station, the beam spacing and the short beam's length;
* ``tail``: the rise / turn-over boundary (Rise's loading, theta_R swept) for two lengths of the mu_1 tail end.

The release rate of the jumps is in scripts/sweep_release.py.

    python scripts/sweep_modes31.py [--parts material segments curvature sled tail] [--out ...]
"""

from __future__ import annotations

import argparse
import math

from beamloco.bench import write_report
from beamloco.envs.modes import MODES
from beamloco.envs.runner import run_paper_gait

# mode: (cycles of the short run, settle_cycles, headline metric, its unit label)
RUNS = {
    "Rise": (2.0, 1.0, "efficiency", "eta"),
    "JumpForward": (2.0, 1.0, "efficiency", "eta"),
    "JumpBackward": (1.0, 0.0, "efficiency", "eta"),
    "Hop": (1.0, 0.0, "max_clearance", "m"),
    "TurnOverLeft": (1.0, 0.0, "flip", "pi"),
    "TurnOverRight": (1.0, 0.0, "flip", "pi"),
    "CurvedTurn": (3.0, 1.0, "turn_rate", "deg/cycle"),
    "SledTurnLength": (3.0, 1.0, "turn_rate", "deg/cycle"),
    "SledTurnLoad": (3.0, 1.0, "turn_rate", "deg/cycle"),
    "SledRollOver": (1.0, 0.0, "roll", "pi"),
}
YOUNG = (3e6, 1e7, 2e7, 3e7, 5e7)
SOFT_YOUNG = 1e7
"""The softer (Crawl's) material of the sled table's last column (where the quick loading does not roll it over)."""
SEGMENTS = (20, 40, 80)
CURVATURES = (0.1, 0.25, 0.3, 0.5, 1.0, 2.0, 3.0)
STATIONS = (0.0, 0.5, 1.0)
SPACINGS = (0.15, 0.2, 0.3, 0.5)
SHORT_LENGTHS = (0.3, 0.5, 0.75)
"""SledTurnLength's short beam (m); shorter than 0.3 m its 0.1 L mu_1 end would hold no segment at N = 20."""
TAIL_ENDS = (0.05, 0.1)
"""Lengths of the mu_1 tail end (fraction of L) of the ``tail`` part; 0.1 is the default (Crawl's)."""
HEAD_ANGLES = (0.5, 2 / 3, 0.75, 5 / 6, 11 / 12, 1.0)
"""theta_R-max of the ``tail`` part, in units of pi (Rise: 5/6, TurnOverLeft: 1, the jumps: 1/2)."""


def headline(name: str, metrics: dict) -> float:
    value = metrics[RUNS[name][2]]
    unit = RUNS[name][3]
    if unit == "eta":
        return math.copysign(value, metrics["displacement"])
    if unit == "pi":
        return value / math.pi
    if unit == "deg/cycle":
        return math.degrees(value)
    return value


def measure(name: str, **over) -> dict:
    cycles, settle, _, _ = RUNS[name]
    r = run_paper_gait(name, cycles=cycles, settle_cycles=settle, **over)
    m = r.metrics
    failed = [c.describe() for c, _, ok in r.checks() if not ok and not c.figure]
    return dict(
        mode=name,
        over={k: v for k, v in over.items()},
        value=headline(name, m),
        passed=r.passed,
        failed=failed,
        max_roll_deg=math.degrees(m["max_roll"]),
        turn_radius=m["turn_radius"],
        airborne=m["airborne_time"],
        penetration_mm=1e3 * m["max_penetration"],
        warnings=r.warnings,
        rtf=r.real_time_factor,
    )


def _fmt(r: dict) -> str:
    unit = RUNS[r["mode"]][3]
    v = f"{r['value']:+.3f}" if unit != "deg/cycle" else f"{r['value']:+.2f}"
    return f"{v} {'pass' if r['passed'] else 'FAIL'}"


def part_material() -> tuple[list[str], list[dict]]:
    rows = [measure(name, young=e) for name in RUNS for e in YOUNG]
    lines = [
        f"## Material: Young's modulus (paper: 'not essential'; default {MODES['Hop'].young:g} Pa, Crawl's"
        f" {MODES['Crawl'].young:g} Pa)",
        "",
        "Headline metric per mode and whether its paper checks pass on this short run.",
        "",
        "| mode | metric | " + " | ".join(f"E = {e:g} Pa" for e in YOUNG) + " |",
        "|---|---|" + "---|" * len(YOUNG),
    ]
    for name in RUNS:
        cells = [_fmt(r) for r in rows if r["mode"] == name]
        lines.append(f"| {name} | {RUNS[name][2]} ({RUNS[name][3]}) | " + " | ".join(cells) + " |")
    return lines, rows


def part_segments() -> tuple[list[str], list[dict]]:
    rows = [measure(name, n_segments=n) for name in RUNS for n in SEGMENTS]
    lines = [
        "## Convergence: number of segments N (each mode at its own default dt; defaults: envs/modes/)",
        "",
        "| mode | metric | " + " | ".join(f"N = {n}" for n in SEGMENTS) + " | real-time factor at N = "
        + " / ".join(str(n) for n in SEGMENTS) + " |",
        "|---|---|" + "---|" * (len(SEGMENTS) + 1),
    ]
    for name in RUNS:
        sel = [r for r in rows if r["mode"] == name]
        lines.append(f"| {name} | {RUNS[name][2]} ({RUNS[name][3]}) | " + " | ".join(_fmt(r) for r in sel)
                     + " | " + " / ".join(f"{r['rtf']:.1f}" for r in sel) + " |")
    return lines, rows


def part_curvature() -> tuple[list[str], list[dict]]:
    rows = [measure("CurvedTurn", rest_curvature_yaw=k) for k in CURVATURES]
    lines = [
        "## CurvedTurn: in-plane rest curvature (paper: none given; default 1 /m, a 1 rad arc)",
        "",
        "max tilt = largest roll about the body axis during the run: above ~0.27 /m the arch, whose middle bulges "
        "outside the line between its two end contacts, tips onto its side as it bends and crawls leaning.",
        "",
        "| rest curvature (1/m) | turn (deg/cycle) | cycles for 90 deg | turn radius (m) | max tilt (deg) | checks |",
        "|---|---|---|---|---|---|",
    ]
    for k, r in zip(CURVATURES, rows):
        n90 = 90.0 / abs(r["value"]) if r["value"] else math.inf
        lines.append(f"| {k:g} | {r['value']:+.2f} | {n90:.0f} | {r['turn_radius']:.2f} | {r['max_roll_deg']:.0f} "
                     f"| {'pass' if r['passed'] else 'FAIL: ' + '; '.join(r['failed'])} |")
    return lines, rows


def part_sled() -> tuple[list[str], list[dict]]:
    rows: list[dict] = []
    lines = [
        "## Sled: cross-link station, beam spacing, short beam (defaults: middles, 0.3 m, 0.5 m)",
        "",
        "turn in deg/cycle (- = clockwise, toward the slower beam); SledRollOver: final roll in units of pi (1 = "
        "rolled over) and the largest tilt.",
        "",
        "| setting | SledTurnLength turn | SledTurnLoad turn | SledTurnLoad max tilt (deg) | SledRollOver roll (pi) "
        f"| SledRollOver max tilt (deg) | SledRollOver at E = {SOFT_YOUNG:g} Pa: roll (pi) |",
        "|---|---|---|---|---|---|---|",
    ]
    settings = [dict(link_station=s) for s in STATIONS] + [dict(beam2_spacing=w) for w in SPACINGS]
    for over in settings:
        a = measure("SledTurnLength", **over)
        b = measure("SledTurnLoad", **over)
        c = measure("SledRollOver", **over)
        d = measure("SledRollOver", young=SOFT_YOUNG, **over)
        rows += [a, b, c, d]
        label = ", ".join(f"{k} = {v:g}" for k, v in over.items())
        lines.append(f"| {label} | {a['value']:+.2f} | {b['value']:+.2f} | {b['max_roll_deg']:.0f} | {c['value']:+.2f} "
                     f"| {c['max_roll_deg']:.0f} | {d['value']:+.2f} |")
    lines += ["", "| SledTurnLength short beam (m) | turn (deg/cycle) | turn radius (m) | max tilt (deg) |",
              "|---|---|---|---|"]
    for length in SHORT_LENGTHS:
        r = measure("SledTurnLength", beam2_length=length)
        rows.append(r)
        lines.append(f"| {length:g} | {r['value']:+.2f} | {r['turn_radius']:.2f} | {r['max_roll_deg']:.0f} |")
    return lines, rows


def part_tail() -> tuple[list[str], list[dict]]:
    """One bend / unbend cycle from rest of Rise's loading (theta_L = 7 pi / 6) with theta_R swept."""
    rows: list[dict] = []
    lines = [
        "## Rise / turn-over boundary against the length of the mu_1 tail end (paper: Rise at theta_R = 5 pi / 6,"
        " turn-over at pi; its Fig 3c gives the push-off point mu_2)",
        "",
        "One cycle from rest of Rise's loading (theta_L = 7 pi / 6, P = 4 s) with theta_R swept: flip about the"
        " lateral axis (units of pi; about -1 = turned over to the left) and displacement per cycle / L.",
        "",
        "| theta_R (pi) | " + " | ".join(f"end {e:g} L: flip (pi) | end {e:g} L: eta" for e in TAIL_ENDS) + " |",
        "|---|" + "---|---|" * len(TAIL_ENDS),
    ]
    for th in HEAD_ANGLES:
        cells = []
        for e in TAIL_ENDS:
            r = run_paper_gait("Rise", cycles=1.0, settle_cycles=0.0, theta_head=th * math.pi, end_fraction=e)
            m = r.metrics
            rows.append(dict(theta_head_pi=th, end_fraction=e, flip_pi=m["flip"] / math.pi,
                             eta=math.copysign(m["efficiency"], m["displacement"]), warnings=r.warnings))
            cells += [f"{m['flip'] / math.pi:+.2f}", f"{rows[-1]['eta']:+.2f}"]
        lines.append(f"| {th:.3g} | " + " | ".join(cells) + " |")
    return lines, rows


PARTS = {
    "material": part_material,
    "segments": part_segments,
    "curvature": part_curvature,
    "sled": part_sled,
    "tail": part_tail,
}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", nargs="*", choices=list(PARTS), default=list(PARTS))
    ap.add_argument("--out", default="results/modes31_sensitivity.md")
    args = ap.parse_args(argv)
    lines = [
        "# Section 3.1 modes: sensitivity to the values the paper does not give",
        "",
        f"`python scripts/sweep_modes31.py --parts {' '.join(args.parts)}`.  Short runs of each paper gait "
        "(cycles: " + ", ".join(f"{n} {RUNS[n][0]:g}" for n in RUNS) + "); eta is signed (+ = toward the head).",
        "",
    ]
    data = {}
    for part in args.parts:
        part_lines, rows = PARTS[part]()
        lines += part_lines + [""]
        data[part] = rows
        print("\n".join(part_lines), flush=True)
    write_report(args.out, "\n".join(lines), data, echo=False)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
