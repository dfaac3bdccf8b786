"""Wheeling (Fig 7) in MuJoCo against the no-slip reference: Wheel, RingWheel and WallClimb, and how the choices the
paper leaves open change them.

Every MuJoCo row is the mode's paper gait at its registered numerics unless the row says otherwise, measured after
the settling cycle.  The reference is :mod:`beamloco.references.wheel` (the prescribed shape rolling without
slip on its contacts, which lie h/2 below the centre line on turning sections), sharing nothing with MuJoCo but the
actuation pattern.

Parts (``--part``, repeatable; default all):

* ``wheel``: Wheel's distance per cycle / L over N = 20 / 40 / 80, the period P = 1 / 2 / 4 s, the Poisson ratio
  nu = -0.3 / 0 / +0.3 (the reference with the Poisson shift of the contact beside it), friction 0.2 / 0.4 / 0.8 and
  E = 1e7 / 5e7 Pa; the reference's no-slip speed and its finite-beam quasi-static value.
* ``ring``: RingWheel's distance per cycle / L and turn per cycle over N and P; the distance a rolling circle covers
  for the measured turn (slip check), and the tank-track reference.
* ``walls``: WallClimb's climb per cycle (m) over the gap (0.10 .. 0.16 m) and the wall friction (0.4 / 0.8 / 1.2),
  the no-slip climb of the wave squeezed into the gap beside it; the period.

    beamloco study wheeling                 # all parts, ~6 min on one core
    beamloco study wheeling --part walls --cycles 3
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from beamloco.envs.modes import make_spec
from beamloco.references.wheel import (
    ring_contact_analytic,
    wall_climb_no_slip,
    wheel_no_slip,
    wheel_quasi_static,
)
from beamloco.studies.harness import Case, Study, Table, fmt, paper_run, warned


def part_wheel(args: argparse.Namespace) -> Table:
    d = make_spec("Wheel")
    cases = [Case(f"default (N = {d.n_segments}, dt = {d.timestep * 1e3:g} ms, P = {d.period:g} s, nu = "
                  f"{d.poisson:g}, mu = {d.friction:g}, E = {d.young:g} Pa)")]
    cases += [Case(f"N = {n}", {"n_segments": n}) for n in (10, 20, 40, 80) if n != d.n_segments]
    cases += [Case(f"P = {p:g} s", {"period": p}) for p in (1.0, 4.0)]
    # body contact has no Poisson term: MuJoCo's run is the default's, only the reference's thickening moves
    cases += [Case(f"nu = {nu:+g} (reference only; MuJoCo: the default run)", {"poisson": nu}) for nu in (-0.3, 0.0)]
    cases += [Case(f"mu = {mu:g}", {"friction": mu}) for mu in (0.2, 0.8)]
    cases += [Case("E = 5e7 Pa", {"young": 5e7})]

    def run(case: Case) -> dict[str, Any]:
        over = {k: v for k, v in case.settings.items() if k != "poisson"}
        spec = make_spec("Wheel", **over)
        row = paper_run("Wheel", args.cycles, **over)
        nu = case.settings.get("poisson", spec.poisson)
        ref = wheel_no_slip(spec.pattern, length=spec.length, height=spec.height, poisson=nu)["speed"]
        qs = wheel_quasi_static(spec.pattern, n_segments=spec.n_segments, length=spec.length,
                                height=spec.height)["speed"] if "n_segments" in over or not over else math.nan
        return dict(mujoco=row["eta"], reference=ref, quasi_static=qs, real_time=row["rt"], warnings=row["warnings"])

    return Table(
        head=["## Wheel (Fig 7a-b): distance per cycle / L, + = with the wave (toward the head)", "",
              "| setting | MuJoCo | no-slip reference | quasi-static finite beam (nu = 0) | real time x |",
              "|---|---|---|---|---|"],
        cases=cases,
        run=run,
        row=lambda case, r: (f"| {case.label} | {fmt(r['mujoco'])} | {fmt(r['reference'])} | "
                             f"{fmt(r['quasi_static'])} | {r['real_time']:.1f} |" + warned(r["warnings"])),
        tail=["", "The reference's nu column is its contact shift (the bottom face sits h/2 + nu kappa h^2 / 8 below "
              "the centre line); MuJoCo's body contact has no Poisson effect, so its nu rows differ only by "
              "round-off."],
    )


def part_ring(args: argparse.Namespace) -> Table:
    d = make_spec("RingWheel")
    cases = [Case(f"default (N = {d.n_segments}, dt = {d.timestep * 1e3:g} ms, P = {d.period:g} s)")]
    cases += [Case(f"N = {n}", {"n_segments": n}) for n in (20, 40, 80) if n != d.n_segments]
    cases += [Case(f"P = {p:g} s", {"period": p}) for p in (1.0, 4.0)]
    cases += [Case("E = 5e7 Pa", {"young": 5e7})]

    def run(case: Case) -> dict[str, Any]:
        row = paper_run("RingWheel", args.cycles, **case.settings)
        spec = make_spec("RingWheel", **case.settings)
        p = spec.pattern
        ref = -ring_contact_analytic(p.amplitude, p.alpha, p.n_waves, length=spec.length,
                                     height=spec.height)["distance"]
        rolled = row["flip"] / (2 * math.pi)  # a circle of circumference L rolls L per turn; flip < 0 rolls to -x
        return dict(mujoco=row["eta"], flip_per_cycle=row["flip"], rolled=rolled, reference=ref, real_time=row["rt"],
                    warnings=row["warnings"])

    return Table(
        head=["## RingWheel (Fig 7c): distance per cycle / L (- = toward -x, the wave's direction along the floor)", "",
              "| setting | MuJoCo | turn per cycle (rad) | rolled for that turn / L | tank-track reference | real "
              "time x |", "|---|---|---|---|---|---|"],
        cases=cases,
        run=run,
        row=lambda case, r: (f"| {case.label} | {fmt(r['mujoco'])} | {fmt(r['flip_per_cycle'], '+.3f')} | "
                             f"{fmt(r['rolled'])} | {fmt(r['reference'])} | {r['real_time']:.1f} |"
                             + warned(r["warnings"])),
    )


def part_walls(args: argparse.Namespace) -> Table:
    base = make_spec("WallClimb")
    cases = [Case(f"{gap:g} | {mu:g}", {"walls_gap": gap, "wall_friction": mu})
             for gap in (0.10, 0.12, 0.13, 0.14, 0.145, 0.16) for mu in (0.4, 0.8, 1.2)
             if mu == base.structure.wall_friction or gap in (0.12, 0.13, 0.14)]
    cases += [Case(f"{base.structure.walls_gap:g} (P = {p:g} s) | {base.structure.wall_friction:g}", {"period": p}) for p in (1.0, 4.0)]

    def run(case: Case) -> dict[str, Any]:
        row = paper_run("WallClimb", args.cycles, **case.settings)
        spec = make_spec("WallClimb", **case.settings)
        ref = None
        if "walls_gap" in case.settings:
            ref = wall_climb_no_slip(spec.pattern, gap=spec.structure.walls_gap, length=spec.length,
                                     height=spec.height)["speed"] * spec.length
        return dict(gap=spec.structure.walls_gap, wall_friction=spec.structure.wall_friction, period=spec.period, mujoco=row["climb"],
                    reference=ref, real_time=row["rt"], warnings=row["warnings"])

    def row(case: Case, r: dict[str, Any]) -> str:
        if r["reference"] is None:  # a period row: the default gap and friction
            return f"| {case.label} | {fmt(r['mujoco'])} | (as the default) | {r['real_time']:.1f} |"
        return (f"| {case.label} | {fmt(r['mujoco'])} | {fmt(r['reference'])} | {r['real_time']:.1f} |"
                + warned(r["warnings"]))

    return Table(
        head=["## WallClimb (Fig 7d): climb of the centre of mass per cycle (m)", "",
              "| gap (m) | wall friction | MuJoCo climb | no-slip climb of the squeezed wave | real time x |",
              "|---|---|---|---|---|"],
        cases=cases,
        run=run,
        row=row,
        tail=["", f"The default gap is {base.structure.walls_gap:g} m; the straight beam is {base.height:g} m thick and its free "
              f"wave {wall_climb_no_slip(base.pattern)['free_extent']:.4f} m across (outer extent): wider gaps let "
              "the crests lose the walls."],
    )


STUDY = Study(
    name="wheeling",
    measures="Wheel, RingWheel and WallClimb in MuJoCo against the no-slip references, over the open choices.",
    writes="results/modes32_wheel.md (+ .json)",
    out="results/modes32_wheel.md",
    title=lambda args: [
        "# Wheeling (Fig 7): MuJoCo against the no-slip reference",
        "",
        f"Paper gaits at the registered numerics, {args.cycles:g} periods per run, the first discarded; reference: "
        "`beamloco.references.wheel`.",
        "",
    ],
    parts={"wheel": part_wheel, "ring": part_ring, "walls": part_walls},
    cycles=4.0,
    doc=__doc__,
)
