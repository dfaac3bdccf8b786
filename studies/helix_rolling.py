"""Helix rolling (Fig 8) in MuJoCo against the numpy references: HelixRoll, PillarClimb and PipeClimb, and how the
choices the paper leaves open change them.

Every MuJoCo row is the mode's paper gait at its registered numerics unless the row says otherwise; per-cycle
figures are measured after the settling cycle.  The references are :mod:`beamloco.references.helix` (the
prescribed helix rolling on the ground, or climbing a coaxial cylinder, without slip where it touches), sharing
nothing with MuJoCo but the actuation pattern.

Parts (``--part``, repeatable; default all):

* ``roll``: HelixRoll's forward and lateral distance per cycle (along and across its mean heading) and their
  ratio over N, the period and the friction, the no-slip references beside them (round section: contact h/2 below
  the centre line; square section: the corner at the half diagonal).
* ``resolution``: HelixRoll's lateral / forward ratio against N (20 to 80 in steps of 10) and the reset seed (the
  start's small joint noise), at the default dt: whether the ratio converges with N.
* ``climb``: PillarClimb's and PipeClimb's climb per cycle (m) and rise over the run, with the wave as the paper
  has it and reversed, against the no-slip climb; the pillar and pipe radius, E, and (pipe) the number of pieces
  doubled.

    beamloco study helix-rolling                 # all parts, ~14 min on one core (resolution: ~6)
    beamloco study helix-rolling --part climb --cycles 3
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from beamloco.envs.modes import make_spec
from beamloco.references.helix import climb_no_slip, helix_roll_no_slip
from beamloco.studies.harness import Case, Study, Table, fmt, paper_run, warned


def part_roll(args: argparse.Namespace) -> Table:
    d = make_spec("HelixRoll")
    p = d.pattern
    round_ = helix_roll_no_slip(p.amplitude, p.n_waves, direction=p.direction, length=d.length, height=d.height)
    corner = helix_roll_no_slip(p.amplitude, p.n_waves, direction=p.direction, length=d.length, height=d.height,
                                contact_offset=0.5 * math.hypot(d.height, d.width))
    cases = [Case(f"default (N = {d.n_segments}, dt = {d.timestep * 1e3:g} ms, P = {d.period:g} s, mu = "
                  f"{d.friction:g})")]
    cases += [Case(f"N = {n}", {"n_segments": n}) for n in (20, 80)]
    cases += [Case(f"P = {q:g} s", {"period": q}) for q in (2.0, 8.0)]
    cases += [Case(f"mu = {mu:g}", {"friction": mu}) for mu in (0.1, 0.8)]
    cases += [Case("wave reversed", {"direction": -1})]
    references = {"reference_round": {"forward": round_.forward, "lateral": round_.lateral},
                  "reference_corner": {"forward": corner.forward, "lateral": corner.lateral}}
    return Table(
        head=["## HelixRoll (Fig 8a-b): distance per cycle (m) along and across the mean heading", "",
              f"No-slip reference: forward {round_.forward:+.4f}, lateral {round_.lateral:+.4f} m per cycle (round "
              f"section, contact h/2 below the centre line), {corner.forward:+.4f} / {corner.lateral:+.4f} with the "
              f"contact at the square section's corner; lateral / forward = k / kappa = {round_.ratio:.3f} either way "
              "(the paper: the lateral motion faster, i.e. > 1).", "",
              "| setting | forward | lateral | lateral / forward | axial roll per cycle (rad) | real time x |",
              "|---|---|---|---|---|---|"],
        cases=cases,
        run=lambda case: paper_run("HelixRoll", args.cycles, **case.settings),
        row=lambda case, r: (f"| {case.label} | {fmt(r['forward'])} | {fmt(r['lateral'])} | {fmt(r['ratio'], '.3f')} "
                             f"| {fmt(r['roll'], '+.2f')} | {r['rt']:.1f} |" + warned(r["warnings"])),
        record=lambda case, r: {"case": case.label, "settings": case.settings, **r, **references},
        tail=["", f"References: {round_.forward:+.4f} / {round_.lateral:+.4f} (round), {corner.forward:+.4f} / "
              f"{corner.lateral:+.4f} (corner). The section spins about the centre line at -2 pi per cycle in both "
              "(the axial roll column)."],
    )


RESOLUTION_SEGMENTS = (20, 30, 40, 50, 60, 70, 80)
RESOLUTION_SEEDS = (0, 1)


def part_resolution(args: argparse.Namespace) -> Table:
    d = make_spec("HelixRoll")
    p = d.pattern
    round_ = helix_roll_no_slip(p.amplitude, p.n_waves, direction=p.direction, length=d.length, height=d.height)
    cases = [Case(f"N = {n}, seed {seed}", {"n_segments": n, "seed": seed})
             for n in RESOLUTION_SEGMENTS for seed in RESOLUTION_SEEDS]
    return Table(
        head=["## HelixRoll (Fig 8a-b): lateral / forward against the resolution and the start", "",
              f"dt = {d.timestep * 1e3:g} ms throughout (the ratio does not move with dt: halving it at N = 40 and 80 "
              f"changes it by under 0.01); the no-slip reference's ratio k / kappa = {round_.ratio:.3f}.", "",
              "| N | seed | forward (m per cycle) | lateral (m per cycle) | lateral / forward | real time x |",
              "|---|---|---|---|---|---|"],
        cases=cases,
        run=lambda case: paper_run("HelixRoll", args.cycles, **case.settings),
        row=lambda case, r: (f"| {case.settings['n_segments']} | {case.settings['seed']} | {fmt(r['forward'])} "
                             f"| {fmt(r['lateral'])} | {fmt(r['ratio'], '.3f')} | {r['rt']:.1f} |"
                             + warned(r["warnings"])),
    )


def climb_cases(mode: str) -> list[Case]:
    d = make_spec(mode)
    where = "pillar" if mode == "PillarClimb" else "pipe"
    cases = [Case(f"default (N = {d.n_segments}, E = {d.young:g} Pa, mu = {d.structure.wall_friction:g}, radius "
                  f"{(d.structure.pillar_radius or d.structure.pipe_radius) * 1e3:g} mm)")]
    cases += [Case("wave reversed", {"direction": -d.pattern.direction})]
    key = f"{where}_radius"
    radii = (0.009, 0.011, 0.012, 0.014) if where == "pillar" else (0.080, 0.083, 0.09)
    cases += [Case(f"radius {r * 1e3:g} mm", {key: r}) for r in radii]
    cases += [Case(f"E = {e:g} Pa", {"young": e}) for e in (1e6, 3e6, 1e7, 3e7) if e != d.young]
    cases += [Case(f"mu = {mu:g}", {"wall_friction": mu}) for mu in (0.6,)]
    cases += [Case(f"N = {n}", {"n_segments": n}) for n in (80,)]
    if where == "pipe":
        cases += [Case(f"pieces {2 * d.structure.pipe_pieces} (doubled)", {"pipe_pieces": 2 * d.structure.pipe_pieces})]
    return [Case(f"{mode} | {c.label}", {"mode": mode, **c.settings}) for c in cases]


def climb(case: Case, cycles: float) -> dict[str, Any]:
    """One climbing row: MuJoCo's climb per cycle and rise, and the no-slip climb of the mode's helix."""
    over = dict(case.settings)
    mode = over.pop("mode")
    d = make_spec(mode)
    p = d.pattern
    # the climb of the helix of the main amplitude, up the cylinder: the wave runs down round the pillar and up in the
    # pipe, whichever end is on top (head_down)
    ref = climb_no_slip("pillar" if mode == "PillarClimb" else "pipe", amplitude=p.amplitude, n_waves=p.n_waves,
                        direction=p.direction, length=d.length, height=d.height)
    sign = (-1.0 if "direction" in over else 1.0) * (-1.0 if d.structure.head_down else 1.0)
    try:
        row = paper_run(mode, cycles, **over)
    except ValueError as err:  # a radius the coiled start cannot clear
        return dict(mode=mode, error=str(err))
    return dict(mode=mode, climb=row["climb"], rise=row["rise"], reference=sign * ref.speed, real_time=row["rt"],
                warnings=row["warnings"])


def climb_row(case: Case, r: dict[str, Any]) -> str:
    if "error" in r:
        return f"| {case.label} | - | - | - | - | {r['error']}"
    return (f"| {case.label} | {fmt(r['climb'])} | {fmt(r['rise'])} | {fmt(r['reference'])} | {r['real_time']:.1f} |"
            + warned(r["warnings"]))


def part_climb(args: argparse.Namespace) -> Table:
    return Table(
        head=["## PillarClimb and PipeClimb (Fig 8c): climb of the centre of mass per cycle (m) and rise over the run "
              "(m)", "", "| mode | setting | climb per cycle | rise | no-slip climb | real time x |",
              "|---|---|---|---|---|---|"],
        cases=climb_cases("PillarClimb") + climb_cases("PipeClimb"),
        run=lambda case: climb(case, args.cycles),
        row=climb_row,
        tail=["", "The no-slip climb is the centre of mass's per cycle for the helix of the actuated curvature "
              "coaxial with the cylinder, touching it along its innermost (pillar) or outermost (pipe) line h/2 from "
              "the centre line: it goes against the wave round a pillar and with it in a pipe, and is larger in the "
              "pipe because its amplitude is (0.24 against 0.12)."],
    )


STUDY = Study(
    name="helix-rolling",
    measures="HelixRoll, PillarClimb and PipeClimb in MuJoCo against the no-slip helix references.",
    writes="results/modes323_helix.md (+ .json)",
    out="results/modes323_helix.md",
    title=lambda args: [
        "# Helix rolling (Fig 8): MuJoCo against the no-slip references",
        "",
        f"{args.cycles:g} periods per run, the first discarded from the per-cycle figures.",
        "",
    ],
    parts={"roll": part_roll, "resolution": part_resolution, "climb": part_climb},
    cycles=5.0,
    cycles_help="periods per MuJoCo run, the first discarded from the per-cycle figures",
    doc=__doc__,
)
