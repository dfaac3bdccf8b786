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

Writes ``results/modes32_wheel.md`` (+ ``.json``) and prints it.  Usage::

    python scripts/modes32_wheel.py                 # all parts, ~6 min on one core
    python scripts/modes32_wheel.py --part walls --cycles 3
"""

from __future__ import annotations

import math
import pathlib
from typing import Any

from beamloco.bench import parts_report
from beamloco.envs.modes import make_spec
from beamloco.references.wheel import (
    ring_contact_analytic,
    wall_climb_no_slip,
    wheel_no_slip,
    wheel_quasi_static,
)
from beamloco.envs.runner import run_paper_gait

OUT = pathlib.Path(__file__).resolve().parents[1] / "results" / "modes32_wheel.md"
CYCLES = 4.0
"""Periods per MuJoCo run (the first, with the amplitude ramp, is discarded)."""


def _f(x: float, spec: str = "+.4f") -> str:
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def _run(mode: str, cycles: float, **overrides: Any) -> dict[str, Any]:
    r = run_paper_gait(mode, cycles=cycles, **overrides)
    steady = max(r.metrics["cycles"] - r.spec.settle_cycles, 1e-12)
    return dict(
        eta=r.metrics["displacement"] / steady / r.spec.length,
        flip=r.metrics["flip"] / r.metrics["cycles"],
        climb=r.metrics["climb"],
        rt=r.real_time_factor,
        warnings=r.warnings,
        spec=r.spec,
    )


def part_wheel(cycles: float) -> tuple[list[str], list[dict]]:
    lines = [
        "## Wheel (Fig 7a-b): distance per cycle / L, + = with the wave (toward the head)",
        "",
        "| setting | MuJoCo | no-slip reference | quasi-static finite beam (nu = 0) | real time x |",
        "|---|---|---|---|---|",
    ]
    data = []
    d = make_spec("Wheel")
    rows = [(f"default (N = {d.n_segments}, dt = {d.timestep * 1e3:g} ms, P = {d.period:g} s, nu = {d.poisson:g}, "
             f"mu = {d.friction:g}, E = {d.young:g} Pa)", {})]
    rows += [(f"N = {n}", {"n_segments": n}) for n in (10, 20, 40, 80) if n != d.n_segments]
    rows += [(f"P = {p:g} s", {"period": p}) for p in (1.0, 4.0)]
    rows += [(f"nu = {nu:+g}", {"poisson": nu}) for nu in (-0.3, 0.0)]
    rows += [(f"mu = {mu:g}", {"friction": mu}) for mu in (0.2, 0.8)]
    rows += [("E = 5e7 Pa", {"young": 5e7})]
    for label, over in rows:
        row = _run("Wheel", cycles, **over)
        spec = row.pop("spec")
        ref = wheel_no_slip(spec.pattern, length=spec.length, height=spec.height, poisson=spec.poisson)["speed"]
        qs = wheel_quasi_static(spec.pattern, n_segments=spec.n_segments, length=spec.length,
                                height=spec.height)["speed"] if "n_segments" in over or not over else math.nan
        lines.append(f"| {label} | {_f(row['eta'])} | {_f(ref)} | {_f(qs)} | {row['rt']:.1f} |"
                     + (f" {row['warnings']}" if row["warnings"] else ""))
        data.append(dict(label=label, overrides=over, mujoco=row["eta"], reference=ref, quasi_static=qs,
                         real_time=row["rt"], warnings=row["warnings"]))
    lines += [
        "",
        "The reference's nu column is its contact shift (the bottom face sits h/2 + nu kappa h^2 / 8 below the centre "
        "line); MuJoCo's body contact has no Poisson effect, so its nu rows differ only by round-off.",
    ]
    return lines, data


def part_ring(cycles: float) -> tuple[list[str], list[dict]]:
    lines = [
        "## RingWheel (Fig 7c): distance per cycle / L (- = toward -x, the wave's direction along the floor)",
        "",
        "| setting | MuJoCo | turn per cycle (rad) | rolled for that turn / L | tank-track reference | real time x |",
        "|---|---|---|---|---|---|",
    ]
    data = []
    d = make_spec("RingWheel")
    rows = [(f"default (N = {d.n_segments}, dt = {d.timestep * 1e3:g} ms, P = {d.period:g} s)", {})]
    rows += [(f"N = {n}", {"n_segments": n}) for n in (20, 40, 80) if n != d.n_segments]
    rows += [(f"P = {p:g} s", {"period": p}) for p in (1.0, 4.0)]
    rows += [("E = 5e7 Pa", {"young": 5e7})]
    for label, over in rows:
        row = _run("RingWheel", cycles, **over)
        spec = row.pop("spec")
        p = spec.pattern
        ref = -ring_contact_analytic(p.amplitude, p.alpha, p.n_waves, length=spec.length,
                                     height=spec.height)["distance"]
        rolled = row["flip"] / (2 * math.pi)  # a circle of circumference L rolls L per turn; flip < 0 rolls to -x
        lines.append(f"| {label} | {_f(row['eta'])} | {_f(row['flip'], '+.3f')} | {_f(rolled)} | {_f(ref)} | "
                     f"{row['rt']:.1f} |" + (f" {row['warnings']}" if row["warnings"] else ""))
        data.append(dict(label=label, overrides=over, mujoco=row["eta"], flip_per_cycle=row["flip"],
                         rolled=rolled, reference=ref, real_time=row["rt"], warnings=row["warnings"]))
    return lines, data


def part_walls(cycles: float) -> tuple[list[str], list[dict]]:
    lines = [
        "## WallClimb (Fig 7d): climb of the centre of mass per cycle (m)",
        "",
        "| gap (m) | wall friction | MuJoCo climb | no-slip climb of the squeezed wave | real time x |",
        "|---|---|---|---|---|",
    ]
    data = []
    base = make_spec("WallClimb")
    for gap in (0.10, 0.12, 0.13, 0.14, 0.145, 0.16):
        for mu in (0.4, 0.8, 1.2):
            if mu != base.wall_friction and gap not in (0.12, 0.13, 0.14):
                continue
            row = _run("WallClimb", cycles, walls_gap=gap, wall_friction=mu)
            spec = row.pop("spec")
            ref = wall_climb_no_slip(spec.pattern, gap=gap, length=spec.length, height=spec.height)["speed"]
            ref *= spec.length
            lines.append(f"| {gap:g} | {mu:g} | {_f(row['climb'])} | {_f(ref)} | {row['rt']:.1f} |"
                         + (f" {row['warnings']}" if row["warnings"] else ""))
            data.append(dict(gap=gap, wall_friction=mu, mujoco=row["climb"], reference=ref, real_time=row["rt"],
                             warnings=row["warnings"]))
    for p in (1.0, 4.0):
        row = _run("WallClimb", cycles, period=p)
        lines.append(f"| {base.walls_gap:g} (P = {p:g} s) | {base.wall_friction:g} | {_f(row['climb'])} | "
                     f"(as the default) | {row['rt']:.1f} |")
        data.append(dict(gap=base.walls_gap, period=p, mujoco=row["climb"], real_time=row["rt"]))
    lines += [
        "",
        f"The default gap is {base.walls_gap:g} m; the straight beam is {base.height:g} m thick and its free wave "
        f"{wall_climb_no_slip(base.pattern)['free_extent']:.4f} m across (outer extent): wider gaps let the crests "
        "lose the walls.",
    ]
    return lines, data


def main(argv: list[str] | None = None) -> str:
    def header(cycles: float) -> list[str]:
        return [
            "# Wheeling (Fig 7): MuJoCo against the no-slip reference",
            "",
            f"Paper gaits at the registered numerics, {cycles:g} periods per run, the first discarded; reference: "
            "`beamloco.references.wheel`.",
            "",
        ]

    parts = {"wheel": part_wheel, "ring": part_ring, "walls": part_walls}
    return parts_report(argv, __doc__, parts, header, OUT, CYCLES, "scripts/modes32_wheel.py")


if __name__ == "__main__":
    main()
