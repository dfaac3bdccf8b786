"""Section 3.1 modes (Figs 3-5): how each outcome depends on the values the paper does not give.

The paper's Sec 3.1 gives geometry and friction but no material, release rate, pre-curvature or sled connection.
This sweep measures, on short runs of each mode's paper gait (the same lengths as tests/test_modes_31.py):

* ``material``: every mode at E = 3e6 / 1e7 (Crawl's) / 2e7 / 3e7 / 5e7 (default) Pa, with its paper checks passed
  or failed;
* ``segments``: every mode at N = 20 / 40 / 80 (convergence; defaults per mode in envs/modes/);
* ``curvature``: CurvedTurn against its in-plane rest curvature (1/m);
* ``sled``: the sled modes against the cross-link station, the beam spacing and the short beam's length;
* ``tail``: the rise / turn-over boundary (Rise's loading, theta_R swept) for two lengths of the mu_1 tail end.

The release rate of the jumps is ``beamloco study jump-release``.

    beamloco study modes31-sensitivity [--part material segments curvature sled tail] [--out ...]
"""

from __future__ import annotations

import argparse
import math

from beamloco.envs.modes import MODES
from beamloco.envs.runner import run_paper_gait
from beamloco.studies.harness import Study, Table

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


def metric_label(name: str) -> str:
    """``efficiency (eta)``: the mode's headline metric and its unit."""
    return f"{RUNS[name][2]} ({RUNS[name][3]})"


def headline_cell(r: dict) -> str:
    unit = RUNS[r["mode"]][3]
    v = f"{r['value']:+.3f}" if unit != "deg/cycle" else f"{r['value']:+.2f}"
    return f"{v} {'pass' if r['passed'] else 'FAIL'}"


def part_material(args: argparse.Namespace) -> Table:
    """Each mode's headline at every E of :data:`YOUNG` (one row per mode)."""
    return Table(
        head=[f"## Material: Young's modulus (paper: 'not essential'; default {MODES['Hop'].young:g} Pa, Crawl's"
              f" {MODES['Crawl'].young:g} Pa)", "",
              "Headline metric per mode and whether its paper checks pass on this short run.", "",
              "| mode | metric | " + " | ".join(f"E = {e:g} Pa" for e in YOUNG) + " |",
              "|---|---|" + "---|" * len(YOUNG)],
        cases=list(RUNS),
        run=lambda name: [measure(name, young=e) for e in YOUNG],
        row=lambda name, rows: f"| {name} | {metric_label(name)} | " + " | ".join(map(headline_cell, rows)) + " |",
        record=lambda name, rows: rows,
    )


def part_segments(args: argparse.Namespace) -> Table:
    """Each mode's headline and real-time factor at every N of :data:`SEGMENTS`."""
    return Table(
        head=["## Convergence: number of segments N (each mode at its own default dt; defaults: envs/modes/)", "",
              "| mode | metric | " + " | ".join(f"N = {n}" for n in SEGMENTS) + " | real-time factor at N = "
              + " / ".join(str(n) for n in SEGMENTS) + " |",
              "|---|---|" + "---|" * (len(SEGMENTS) + 1)],
        cases=list(RUNS),
        run=lambda name: [measure(name, n_segments=n) for n in SEGMENTS],
        row=lambda name, rows: (f"| {name} | {metric_label(name)} | " + " | ".join(map(headline_cell, rows))
                                + " | " + " / ".join(f"{r['rtf']:.1f}" for r in rows) + " |"),
        record=lambda name, rows: rows,
    )


def curvature_row(k: float, r: dict) -> str:
    n90 = 90.0 / abs(r["value"]) if r["value"] else math.inf
    return (f"| {k:g} | {r['value']:+.2f} | {n90:.0f} | {r['turn_radius']:.2f} | {r['max_roll_deg']:.0f} "
            f"| {'pass' if r['passed'] else 'FAIL: ' + '; '.join(r['failed'])} |")


def part_curvature(args: argparse.Namespace) -> Table:
    return Table(
        head=["## CurvedTurn: in-plane rest curvature (paper: none given; default 1 /m, a 1 rad arc)", "",
              "max tilt = largest roll about the body axis during the run: above ~0.27 /m the arch, whose middle "
              "bulges outside the line between its two end contacts, tips onto its side as it bends and crawls "
              "leaning.", "",
              "| rest curvature (1/m) | turn (deg/cycle) | cycles for 90 deg | turn radius (m) | max tilt (deg) | "
              "checks |", "|---|---|---|---|---|---|"],
        cases=CURVATURES,
        run=lambda k: measure("CurvedTurn", rest_curvature_yaw=k),
        row=curvature_row,
        record=lambda k, r: r,
    )


def sled(over: dict) -> list[dict]:
    """The sled modes at one cross-link station or beam spacing: SledTurnLength, SledTurnLoad, SledRollOver (at
    the default and the softer material)."""
    return [measure("SledTurnLength", **over), measure("SledTurnLoad", **over), measure("SledRollOver", **over),
            measure("SledRollOver", young=SOFT_YOUNG, **over)]


def sled_row(over: dict, rows: list[dict]) -> str:
    a, b, c, d = rows
    label = ", ".join(f"{k} = {v:g}" for k, v in over.items())
    return (f"| {label} | {a['value']:+.2f} | {b['value']:+.2f} | {b['max_roll_deg']:.0f} | {c['value']:+.2f} "
            f"| {c['max_roll_deg']:.0f} | {d['value']:+.2f} |")


def part_sled(args: argparse.Namespace) -> list[Table]:
    links = Table(
        head=["## Sled: cross-link station, beam spacing, short beam (defaults: middles, 0.3 m, 0.5 m)", "",
              "turn in deg/cycle (- = clockwise, toward the slower beam); SledRollOver: final roll in units of pi (1 = "
              "rolled over) and the largest tilt.", "",
              "| setting | SledTurnLength turn | SledTurnLoad turn | SledTurnLoad max tilt (deg) | SledRollOver roll "
              f"(pi) | SledRollOver max tilt (deg) | SledRollOver at E = {SOFT_YOUNG:g} Pa: roll (pi) |",
              "|---|---|---|---|---|---|---|"],
        cases=[dict(link_station=s) for s in STATIONS] + [dict(beam2_spacing=w) for w in SPACINGS],
        run=sled,
        row=sled_row,
        record=lambda over, rows: rows,
    )
    short = Table(
        head=["| SledTurnLength short beam (m) | turn (deg/cycle) | turn radius (m) | max tilt (deg) |",
              "|---|---|---|---|"],
        cases=SHORT_LENGTHS,
        run=lambda length: measure("SledTurnLength", beam2_length=length),
        row=lambda length, r: f"| {length:g} | {r['value']:+.2f} | {r['turn_radius']:.2f} | {r['max_roll_deg']:.0f} |",
        record=lambda length, r: r,
    )
    return [links, short]


def rise(th: float, end: float) -> dict:
    """One cycle from rest of Rise's loading with theta_R = ``th`` pi and a mu_1 tail end of ``end`` L."""
    r = run_paper_gait("Rise", cycles=1.0, settle_cycles=0.0, theta_head=th * math.pi, end_fraction=end)
    m = r.metrics
    return dict(theta_head_pi=th, end_fraction=end, flip_pi=m["flip"] / math.pi,
                eta=math.copysign(m["efficiency"], m["displacement"]), warnings=r.warnings)


def part_tail(args: argparse.Namespace) -> Table:
    """One bend / unbend cycle from rest of Rise's loading (theta_L = 7 pi / 6) with theta_R swept."""
    return Table(
        head=["## Rise / turn-over boundary against the length of the mu_1 tail end (paper: Rise at theta_R = 5 pi / "
              "6, turn-over at pi; its Fig 3c gives the push-off point mu_2)", "",
              "One cycle from rest of Rise's loading (theta_L = 7 pi / 6, P = 4 s) with theta_R swept: flip about the"
              " lateral axis (units of pi; about -1 = turned over to the left) and displacement per cycle / L.", "",
              "| theta_R (pi) | " + " | ".join(f"end {e:g} L: flip (pi) | end {e:g} L: eta" for e in TAIL_ENDS)
              + " |", "|---|" + "---|---|" * len(TAIL_ENDS)],
        cases=HEAD_ANGLES,
        run=lambda th: [rise(th, e) for e in TAIL_ENDS],
        row=lambda th, rows: (f"| {th:.3g} | " + " | ".join(f"{r['flip_pi']:+.2f} | {r['eta']:+.2f}" for r in rows)
                              + " |"),
        record=lambda th, rows: rows,
    )


STUDY = Study(
    name="modes31-sensitivity",
    measures="The section 3.1 modes' outcomes against E, N, rest curvature, sled geometry and the tail end.",
    writes="results/modes31_sensitivity.md (+ .json)",
    out="results/modes31_sensitivity.md",
    title=lambda args: [
        "# Section 3.1 modes: sensitivity to the values the paper does not give",
        "",
        "Short runs of each paper gait (cycles: " + ", ".join(f"{n} {RUNS[n][0]:g}" for n in RUNS)
        + "); eta is signed (+ = toward the head).",
        "",
    ],
    parts={"material": part_material, "segments": part_segments, "curvature": part_curvature, "sled": part_sled,
           "tail": part_tail},
    doc=__doc__,
)
