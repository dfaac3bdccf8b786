"""JumpForward / JumpBackward (Figs 3d-g): the jump against the curvature release rate lambda (and what limits eta).

The paper gives no release rate ("released quickly").  The pattern bends over half the period (P = 4 s), releases at
once over ``fall`` periods and lies flat for the rest: lambda = 1 / (fall P), full curvature per second.  The default
``fall = 0.025`` (0.1 s, lambda = 10 / s) is about the beam's first free-free bending period (0.09 s at the section 3.1
E = 5e7 Pa, 0.20 s at Crawl's 1e7 Pa): quick against the period, no quicker than the beam itself unbends.  Also shown:
the jump against the length of the low-friction tail end (``end_fraction``: where the curled left half pushes off)
and against the Young's modulus.

    beamloco study jump-release [--cycles 1] [--falls 0.1 0.025] [--out results/release_sweep.md]
"""

from __future__ import annotations

import argparse
import math

from beamloco.envs.modes import MODES
from beamloco.envs.runner import run_paper_gait
from beamloco.studies.harness import Study, Table

FALLS = (0.2, 0.1, 0.05, 0.025, 0.0125, 0.005, 0.0025)
END_FRACTIONS = (0.025, 0.05, 0.1)
YOUNG = (3e6, 1e7, 3e7, 5e7)


def measure(name: str, cycles: float, **over) -> dict:
    """One run from rest (``settle_cycles = 0``): the first jump, and with ``cycles > 1`` the ones after it."""
    r = run_paper_gait(name, cycles=cycles, settle_cycles=0.0, **over)
    m, spec = r.metrics, r.spec
    signed_eta = math.copysign(m["efficiency"], m["displacement"])
    return dict(
        mode=name,
        fall=spec.pattern.fall,
        release_s=spec.pattern.fall * spec.period,
        lam=1.0 / (spec.pattern.fall * spec.period),
        end_fraction=spec.end_fraction,
        young=spec.young,
        eta=signed_eta,
        airborne_per_cycle=m["airborne_time"] / cycles,
        clearance=m["max_clearance"],
        takeoff_vx=m["takeoff_vx"],
        takeoff_vz=m["takeoff_vz"],
        flip_per_cycle=m["flip"] / cycles,
        penetration_mm=1e3 * m["max_penetration"],
        warnings=r.warnings,
        rtf=r.real_time_factor,
        cycles=cycles,
    )


def _row(r: dict, first: str) -> str:
    vx = "-" if math.isnan(r["takeoff_vx"]) else f"{r['takeoff_vx']:+.2f}"
    vz = "-" if math.isnan(r["takeoff_vz"]) else f"{r['takeoff_vz']:+.2f}"
    return (
        f"| {first} | {r['eta']:+.3f} | {r['airborne_per_cycle']:.2f} | {r['clearance']:.3f} | {vx} | {vz} "
        f"| {r['flip_per_cycle'] / math.pi:+.2f} | {r['penetration_mm']:.1f} | {','.join(r['warnings']) or '-'} "
        f"| {r['rtf']:.1f} |"
    )


HEADER = (
    "signed eta | airborne (s / cycle) | max clearance (m) | take-off vx (m/s) | take-off vz (m/s) "
    "| flips / cycle (pi) | max penetration (mm) | warnings | real-time factor |"
)


def part_release(args: argparse.Namespace) -> Table:
    default_fall = MODES["JumpForward"].pattern.fall

    def row(case: tuple[str, float], r: dict) -> str:
        mark = " (default)" if r["fall"] == default_fall else ""
        return _row(r, f"{r['mode']} | {r['fall']:g}{mark} | {r['release_s']:.3g} | {r['lam']:.3g}")

    return Table(
        head=["## Release rate", "", f"| mode | fall (periods) | release (s) | lambda (1/s) | {HEADER}",
              "|---|---|---|---|" + "---|" * 9],
        cases=[(name, fall) for name in ("JumpForward", "JumpBackward") for fall in args.falls],
        run=lambda case: measure(case[0], args.cycles, fall=case[1]),
        row=row,
        record=lambda case, r: r,
    )


def part_end_fraction(args: argparse.Namespace) -> Table:
    return Table(
        head=["## JumpForward: length of the low-friction tail end (default 0.1 L)", "",
              "The curled left half pushes off near s = 0.09 L: inside a 0.1 L mu_1 = 0.05 end, outside a shorter one.",
              "", f"| end_fraction | {HEADER}", "|---|" + "---|" * 9],
        cases=END_FRACTIONS,
        run=lambda ef: measure("JumpForward", args.cycles, end_fraction=ef),
        row=lambda ef, r: _row(r, f"{r['end_fraction']:g}"),
        record=lambda ef, r: r,
    )


def part_young(args: argparse.Namespace) -> Table:
    return Table(
        head=[f"## JumpForward: Young's modulus (default {MODES['JumpForward'].young:g} Pa)", "",
              f"| E (Pa) | {HEADER}", "|---|" + "---|" * 9],
        cases=YOUNG,
        run=lambda e: measure("JumpForward", args.cycles, young=e),
        row=lambda e, r: _row(r, f"{r['young']:g}"),
        record=lambda e, r: r,
    )


def reading(args: argparse.Namespace, rows: dict[str, list[dict]]) -> list[str]:
    """What limits eta, from every part's runs (nothing unless all three ran with the default release among them)."""
    default_fall = MODES["JumpForward"].pattern.fall
    if set(rows) != {"release", "end_fraction", "young"} or default_fall not in args.falls:
        return []
    fwd = [r for part in rows.values() for r in part if r["mode"] == "JumpForward"]
    back = [r for r in rows["release"] if r["mode"] == "JumpBackward"]
    jf = next(r for r in rows["release"] if r["mode"] == "JumpForward" and r["fall"] == default_fall)
    jb = next(r for r in back if r["fall"] == default_fall)
    short_end = rows["end_fraction"][0]
    quick = [r for r in fwd if r["fall"] <= default_fall]
    quick_back = [r for r in back if r["fall"] <= default_fall]
    heights = " / ".join(f"{r['clearance']:.2f}" for r in rows["release"] if r["mode"] == "JumpForward")

    def ratio(r: dict) -> float:
        return abs(r["takeoff_vx"] / r["takeoff_vz"])

    return [
        "Reading: a quicker release throws the beam higher (max clearance forward "
        f"{heights} m from"
        f" the slowest to the quickest release), but forward eta stays at {min(r['eta'] for r in fwd):.2f}-"
        f"{max(r['eta'] for r in fwd):.2f} against the paper's ~2 at every rate, tail length and material tried.  The"
        " ground pushes the beam forward only through friction: over a push of t_c seconds, vx <= mu (vz + g t_c)."
        f"  Take-off |vx| / vz is {ratio(jf):.2f} forward, where the curled left half pushes off mostly on the"
        f" mu_1 = 0.05 end ({ratio(short_end):.2f}, eta {short_end['eta']:.2f}, when that end is shortened to"
        f" {short_end['end_fraction']:g} L), and {ratio(jb):.2f} backward, where the curled right half pushes off on the"
        f" mu_2 = 0.4 head and the beam flies back (turning {abs(jb['flip_per_cycle']) / math.pi:.1f} pi in the air"
        " per cycle at the default release).  A 2 m flight (eta = 2) needs vx vz = g: at |vx| / vz = 0.4 that is"
        f" vz = 5 m/s (an apex 1.25 m up), against {min(r['takeoff_vz'] for r in quick):.1f}-"
        f"{max(r['takeoff_vz'] for r in quick):.1f} m/s forward and {min(r['takeoff_vz'] for r in quick_back):.1f}-"
        f"{max(r['takeoff_vz'] for r in quick_back):.1f} m/s backward at releases of 0.1 s and quicker; the quicker"
        " releases that throw higher also turn the beam over in the air (flips / cycle).",
    ]


def title(args: argparse.Namespace) -> list[str]:
    default_fall = MODES["JumpForward"].pattern.fall
    return [
        "# JumpForward / JumpBackward: the jump against the release rate (paper: eta ~ 2 forward, Fig 3e)",
        "",
        f"{args.cycles:g} period(s) from rest per run.  P = 4 s; the beam bends over 2 s, releases at once over `fall` "
        "periods, then lies flat.  eta = displacement per cycle / L from rest (with one cycle: the first jump; + = "
        "forward, toward the head); take-off velocity = centre of mass at the first step off the ground; flips = "
        "rotation about the lateral axis (+ = top toward the head).  Default: "
        f"fall = {default_fall:g} (lambda = {1 / (default_fall * 4.0):g} / s).",
        "",
    ]


STUDY = Study(
    name="jump-release",
    measures="JumpForward's and JumpBackward's jump against the release rate, the tail end's length and E.",
    writes="results/release_sweep.md (+ .json)",
    out="results/release_sweep.md",
    title=title,
    parts={"release": part_release, "end_fraction": part_end_fraction, "young": part_young},
    cycles=1.0,
    cycles_help="periods from rest (1: the first jump)",
    arguments=lambda ap: ap.add_argument("--falls", type=float, nargs="*", default=FALLS,
                                         help="release times, in periods"),
    reading=reading,
    doc=__doc__,
)
