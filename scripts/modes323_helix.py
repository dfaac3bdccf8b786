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
* ``climb``: PillarClimb's and PipeClimb's climb per cycle (m) and rise over the run, with the wave as the paper
  has it and reversed, against the no-slip climb; the pillar and pipe radius, E, and (pipe) the number of pieces
  doubled.

Writes ``results/modes323_helix.md`` (+ ``.json``) and prints it.  Usage::

    python scripts/modes323_helix.py                 # all parts, ~8 min on one core
    python scripts/modes323_helix.py --part climb --cycles 3
"""

from __future__ import annotations

import math
import pathlib
from typing import Any

import numpy as np

from beamloco.bench import parts_report
from beamloco.envs.modes import make_spec
from beamloco.references.helix import climb_no_slip, helix_roll_no_slip
from beamloco.envs.runner import run_paper_gait

OUT = pathlib.Path(__file__).resolve().parents[1] / "results" / "modes323_helix.md"
CYCLES = 5.0
"""Periods per MuJoCo run (the first is discarded from the per-cycle figures)."""


def _f(x: float | None, spec: str = "+.4f") -> str:
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def _run(mode: str, cycles: float, **overrides: Any) -> dict[str, Any]:
    r = run_paper_gait(mode, cycles=cycles, **overrides)
    m = r.metrics
    steady = max(m["cycles"] - r.spec.settle_cycles, 1e-12)
    period = r.spec.period
    return dict(
        forward=m["speed_heading"] * period,
        lateral=m["lateral_speed"] * period,
        ratio=m["lateral_to_forward"],
        roll=m["axial_roll"] / m["cycles"],
        climb=m["climb"],
        rise=m["rise"],
        cycles=steady,
        rt=r.real_time_factor,
        warnings=r.warnings,
        spec=r.spec,
    )


def part_roll(cycles: float) -> tuple[list[str], list[dict]]:
    d = make_spec("HelixRoll")
    p = d.pattern
    round_ = helix_roll_no_slip(p.amplitude, p.n_waves, direction=p.direction, length=d.length, height=d.height)
    corner = helix_roll_no_slip(p.amplitude, p.n_waves, direction=p.direction, length=d.length, height=d.height,
                                contact_offset=0.5 * math.hypot(d.height, d.width))
    lines = [
        "## HelixRoll (Fig 8a-b): distance per cycle (m) along and across the mean heading",
        "",
        f"No-slip reference: forward {round_.forward:+.4f}, lateral {round_.lateral:+.4f} m per cycle (round section,"
        f" contact h/2 below the centre line), {corner.forward:+.4f} / {corner.lateral:+.4f} with the contact at the "
        f"square section's corner; lateral / forward = k / kappa = {round_.ratio:.3f} either way (the paper: the "
        "lateral motion faster, i.e. > 1).",
        "",
        "| setting | forward | lateral | lateral / forward | axial roll per cycle (rad) | real time x |",
        "|---|---|---|---|---|---|",
    ]
    data = []
    rows = [(f"default (N = {d.n_segments}, dt = {d.timestep * 1e3:g} ms, P = {d.period:g} s, mu = {d.friction:g})",
             {})]
    rows += [(f"N = {n}", {"n_segments": n}) for n in (20, 80)]
    rows += [(f"P = {q:g} s", {"period": q}) for q in (2.0, 8.0)]
    rows += [(f"mu = {mu:g}", {"friction": mu}) for mu in (0.1, 0.8)]
    rows += [("wave reversed", {"direction": -1})]
    for label, over in rows:
        row = _run("HelixRoll", cycles, **over)
        row.pop("spec")
        lines.append(f"| {label} | {_f(row['forward'])} | {_f(row['lateral'])} | {_f(row['ratio'], '.3f')} | "
                     f"{_f(row['roll'], '+.2f')} | {row['rt']:.1f} |" + (f" {row['warnings']}" if row["warnings"] else ""))
        data.append(dict(label=label, overrides=over, **{k: v for k, v in row.items() if k != "warnings"},
                         warnings=row["warnings"]))
    lines += [
        "",
        f"References: {round_.forward:+.4f} / {round_.lateral:+.4f} (round), {corner.forward:+.4f} / "
        f"{corner.lateral:+.4f} (corner). The section spins about the centre line at -2 pi per cycle in both (the "
        "axial roll column).",
    ]
    return lines, [dict(reference_round=vars(round_) | {"helix": None}, reference_corner=vars(corner) | {"helix": None}),
                   *data]


def part_climb(cycles: float) -> tuple[list[str], list[dict]]:
    lines = [
        "## PillarClimb and PipeClimb (Fig 8c): climb of the centre of mass per cycle (m) and rise over the run (m)",
        "",
        "| mode | setting | climb per cycle | rise | no-slip climb | real time x |",
        "|---|---|---|---|---|---|",
    ]
    data = []
    for mode, where in (("PillarClimb", "pillar"), ("PipeClimb", "pipe")):
        d = make_spec(mode)
        p = d.pattern
        # the climb of the helix of the main amplitude, up the cylinder: the wave runs down round the pillar and up in
        # the pipe, whichever end is on top (head_down)
        ref = climb_no_slip(where, amplitude=p.amplitude, n_waves=p.n_waves, direction=p.direction,
                            length=d.length, height=d.height)
        up = -1.0 if d.head_down else 1.0
        rows = [(f"default (N = {d.n_segments}, E = {d.young:g} Pa, mu = {d.wall_friction:g}, radius "
                 f"{(d.pillar_radius or d.pipe_radius) * 1e3:g} mm)", {})]
        rows += [("wave reversed", {"direction": -p.direction})]
        key = "pillar_radius" if where == "pillar" else "pipe_radius"
        radii = (0.009, 0.011, 0.012, 0.014) if where == "pillar" else (0.080, 0.083, 0.09)
        rows += [(f"radius {r * 1e3:g} mm", {key: r}) for r in radii]
        rows += [(f"E = {e:g} Pa", {"young": e}) for e in (1e6, 3e6, 1e7, 3e7) if e != d.young]
        rows += [(f"mu = {mu:g}", {"wall_friction": mu}) for mu in (0.6,)]
        rows += [(f"N = {n}", {"n_segments": n}) for n in (80,)]
        if where == "pipe":
            rows += [(f"pieces {2 * d.pipe_pieces} (doubled)", {"pipe_pieces": 2 * d.pipe_pieces})]
        for label, over in rows:
            try:
                row = _run(mode, cycles, **over)
            except ValueError as err:  # a radius the coiled start cannot clear
                lines.append(f"| {mode} | {label} | - | - | - | - | {err}")
                continue
            row.pop("spec")
            sign = 1.0 if "direction" not in over else -1.0
            lines.append(f"| {mode} | {label} | {_f(row['climb'])} | {_f(row['rise'])} | {_f(sign * up * ref.speed)} | "
                         f"{row['rt']:.1f} |" + (f" {row['warnings']}" if row["warnings"] else ""))
            data.append(dict(mode=mode, label=label, overrides=over, climb=row["climb"], rise=row["rise"],
                             reference=sign * up * ref.speed, real_time=row["rt"], warnings=row["warnings"]))
    lines += [
        "",
        "The no-slip climb is the centre of mass's per cycle for the helix of the actuated curvature coaxial with the "
        "cylinder, touching it along its innermost (pillar) or outermost (pipe) line h/2 from the centre line: it "
        "goes against the wave round a pillar and with it in a pipe, and is larger in the pipe because its amplitude "
        "is (0.24 against 0.12).",
    ]
    return lines, data


def main(argv: list[str] | None = None) -> str:
    def header(cycles: float) -> list[str]:
        return [
            "# Helix rolling (Fig 8): MuJoCo against the no-slip references",
            "",
            f"Generated by `python scripts/modes323_helix.py` ({cycles:g} periods per run, the first discarded from "
            "the per-cycle figures).",
            "",
        ]

    text = parts_report(argv, __doc__, {"roll": part_roll, "climb": part_climb}, header, OUT, CYCLES,
                        "scripts/modes323_helix.py")
    print(text)
    return text


if __name__ == "__main__":
    main()
