"""Square waves (Fig 9) in MuJoCo against the quasi-static references: SquareTurnOver, Squirm and Creep, and how the
choices the paper leaves open change them.

Every MuJoCo row is the mode's paper gait at its registered numerics unless the row says otherwise, measured after
the settling cycle: distance per cycle / L (+ = toward the head, the wave's direction) and for SquareTurnOver the
rotation about the lateral axis per cycle (rad, - = toward the tail).  The references are
:mod:`beamloco.references.square` (quasi-static Coulomb kinematics of the prescribed shapes), sharing nothing with
MuJoCo but the actuation pattern.

Parts (``--part``, repeatable; default all):

* ``activation``: the actuators' response time (0.02 / 0.05 / 0.1 / 0.2 s) for the three modes: how the square
  wave's steps drive the beam when the actuators follow them faster than friction can hold its parts.
* ``squirm``: Squirm at nu = -0.3 / +0.3 over the feet's sink (3 / 1 / 0.2 mm), with passive pitch joints (a beam
  that can bend onto the ground beside the thickened region) and the period; the share of the weight the extended
  region carries.
* ``turnover``: SquareTurnOver over the period, E, friction and the square length delta / L.
* ``creep``: Creep over the period and friction, and the other reading of Fig 9f-g (the same strains on both faces:
  axial extension between contractions).

    beamloco study square-waves --cycles 3      # all parts, ~20 min on one core
    beamloco study square-waves --part squirm --cycles 3
"""

from __future__ import annotations

import argparse
import math
from typing import Any

import mujoco
import numpy as np

from beamloco.envs.beam_env import BeamEnv, joint_to_segment
from beamloco.envs.gait import paper_gait
from beamloco.studies.harness import Case, Study, Table, fmt, paper_run, warned


def region_load_share(cycles: float = 2.0, **overrides: Any) -> float:
    """Squirm: mean share of the ground's normal force carried by the extended segments (strain > T_max / 2), over
    the instants when the region lies wholly on the beam, divided by their share of the length (1 = their weight)."""
    env = BeamEnv("Squirm", **overrides)
    policy = paper_gait(env)
    obs, _ = env.reset(seed=0)
    m, d, spec = env.model, env.data, env.mode
    n = spec.n_segments
    axial = spec.dofs.index("axial") * spec.joints_per_dof
    shares = []
    force = np.zeros(6)
    for _ in range(int(round(cycles * spec.period / spec.control_dt))):
        obs, *_ = env.step(policy(obs))
        load = np.zeros(n)
        for i in range(d.ncon):
            mujoco.mj_contactForce(m, d, i, force)
            g = d.contact[i].geom
            name = m.geom(g[1]).name if m.geom(g[1]).name.startswith("edge") else m.geom(g[0]).name
            if name.startswith("edge"):
                load[int(name[5:])] += force[0]
        q = d.qpos[env.joint_qpos][axial : axial + spec.joints_per_dof] / env.layout.ds
        region = joint_to_segment(q) > 0.5 * spec.pattern.amplitude
        if region.sum() >= 0.9 * spec.pattern.region * n and load.sum() > 0:
            shares.append(load[region].sum() / load.sum() / (region.sum() / n))
    return float(np.mean(shares)) if shares else math.nan


def part_activation(args: argparse.Namespace) -> Table:
    runs = (("SquareTurnOver", {}), ("Squirm", {}), ("Squirm", {"poisson": 0.3}), ("Creep", {}))
    return Table(
        head=["## Actuator response time (distance per cycle / L)", "",
              "| activation time (s) | SquareTurnOver | Squirm nu = -0.3 | Squirm nu = +0.3 | Creep |",
              "|---|---|---|---|---|"],
        cases=(0.02, 0.05, 0.1, 0.2),
        run=lambda tau: [paper_run(mode, args.cycles, activation_time=tau, **over)["eta"] for mode, over in runs],
        row=lambda tau, values: f"| {tau:g} | " + " | ".join(fmt(v) for v in values) + " |",
        record=lambda tau, values: dict(activation_time=tau, values=values),
    )


def part_squirm(args: argparse.Namespace) -> Table:
    cases = [Case("default (rigid out of plane, feet 0.2 mm, N = 40, dt = 0.25 ms, P = 4 s)")]
    cases += [Case(f"feet {s * 1e3:g} mm", {"foot_sink": s}) for s in (3e-3, 1e-3)]
    cases += [Case("passive pitch joints, E = 1e7 Pa", {"dofs": ("pitch", "axial")})]
    cases += [Case(f"P = {p:g} s", {"period": p}) for p in (8.0,)]

    def run(case: Case) -> dict[str, Any]:
        over = case.settings
        neg = paper_run("Squirm", args.cycles, **over)
        pos = paper_run("Squirm", args.cycles, poisson=0.3, **over)
        return dict(negative=neg["eta"], positive=pos["eta"], share_negative=region_load_share(**over),
                    share_positive=region_load_share(poisson=0.3, **over), real_time=neg["rt"],
                    warnings=neg["warnings"] + pos["warnings"])

    return Table(
        head=["## Squirm (Fig 9c-d): distance per cycle / L, + = with the wave", "",
              "| setting | nu = -0.3 | region's load / its weight | nu = +0.3 | region's load / its weight | real "
              "time x |", "|---|---|---|---|---|---|"],
        cases=cases,
        run=run,
        row=lambda case, r: (f"| {case.label} | {fmt(r['negative'])} | {r['share_negative']:.2f} | "
                             f"{fmt(r['positive'])} | {r['share_positive']:.2f} | {r['real_time']:.1f} |"
                             + warned(r["warnings"])),
    )


def part_turnover(args: argparse.Namespace) -> Table:
    cases = [Case("default (N = 20, dt = 1 ms, P = 4 s, E = 1e7 Pa, mu = 0.4, delta = L/3)")]
    cases += [Case(f"P = {p:g} s", {"period": p}) for p in (2.0, 8.0)]
    cases += [Case("E = 5e7 Pa", {"young": 5e7}), Case("mu = 0.2", {"friction": 0.2}),
              Case("mu = 0.8", {"friction": 0.8})]
    cases += [Case(f"delta = {r:g} L", {"region": r}) for r in (0.25, 0.5)]
    cases += [Case(f"N = {n}", {"n_segments": n}) for n in (40, 80)]
    return Table(
        head=["## SquareTurnOver (Fig 9a-b): distance per cycle / L (- = against the wave) and turn per cycle (rad)",
              "", "| setting | distance / L | turn per cycle | highest centre of mass (m) | real time x |",
              "|---|---|---|---|---|"],
        cases=cases,
        run=lambda case: paper_run("SquareTurnOver", args.cycles, **case.settings),
        row=lambda case, r: (f"| {case.label} | {fmt(r['eta'])} | {fmt(r['flip'], '+.3f')} | {r['max_height']:.3f} | "
                             f"{r['rt']:.1f} |" + warned(r["warnings"])),
    )


def part_creep(args: argparse.Namespace) -> Table:
    cases = [Case("default (bending bump, N = 80, dt = 1 ms, P = 4 s, mu = 0.4)")]
    cases += [Case(f"P = {p:g} s", {"period": p}) for p in (2.0, 8.0)]
    cases += [Case("mu = 0.2", {"friction": 0.2}), Case("mu = 0.8", {"friction": 0.8})]
    cases += [Case(f"N = {n}", {"n_segments": n}) for n in (40,)]
    cases += [Case("other reading: both faces the same (axial), body contact",
                   {"surfaces": "same", "dofs": ("pitch", "axial")})]
    return Table(
        head=["## Creep (Fig 9f-h): distance per cycle / L, + = with the wave", "",
              "| setting | distance / L | highest centre of mass (m) | real time x |", "|---|---|---|---|"],
        cases=cases,
        run=lambda case: paper_run("Creep", args.cycles, **case.settings),
        row=lambda case, r: (f"| {case.label} | {fmt(r['eta'])} | {r['max_height']:.3f} | {r['rt']:.1f} |"
                             + warned(r["warnings"])),
    )


STUDY = Study(
    name="square-waves",
    measures="SquareTurnOver, Squirm and Creep in MuJoCo over the open choices (activation, feet, period, friction).",
    writes="results/modes32_square.md (+ .json)",
    out="results/modes32_square.md",
    title=lambda args: [
        "# Square waves (Fig 9): MuJoCo against the quasi-static references",
        "",
        f"Paper gaits at the registered numerics, {args.cycles:g} periods per run, the first discarded.",
        "",
    ],
    parts={"activation": part_activation, "squirm": part_squirm, "turnover": part_turnover, "creep": part_creep},
    cycles=4.0,
    doc=__doc__,
)
