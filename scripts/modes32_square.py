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

Writes ``results/modes32_square.md`` (+ ``.json``) and prints it.  Usage::

    python scripts/modes32_square.py --cycles 3      # all parts, ~20 min on one core
    python scripts/modes32_square.py --part squirm --cycles 3
"""

from __future__ import annotations

import math
import pathlib
from typing import Any

import mujoco
import numpy as np

from beamloco.bench import parts_report
from beamloco.envs.beam_env import BeamEnv, _joint_to_segment
from beamloco.envs.gait import paper_gait
from beamloco.envs.runner import run_paper_gait

OUT = pathlib.Path(__file__).resolve().parents[1] / "results" / "modes32_square.md"
CYCLES = 4.0
"""Periods per MuJoCo run (the first is discarded)."""


def _f(x: float, spec: str = "+.4f") -> str:
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def _run(mode: str, cycles: float, **overrides: Any) -> dict[str, Any]:
    r = run_paper_gait(mode, cycles=cycles, **overrides)
    steady = max(r.metrics["cycles"] - r.spec.settle_cycles, 1e-12)
    return dict(eta=r.metrics["displacement"] / steady / r.spec.length, flip=r.metrics["flip"] / r.metrics["cycles"],
                max_height=r.metrics["max_height"], rt=r.real_time_factor, warnings=r.warnings)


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
        q = d.qpos[env._joint_qpos][axial : axial + spec.joints_per_dof] / env._ds
        region = _joint_to_segment(q) > 0.5 * spec.pattern.amplitude
        if region.sum() >= 0.9 * spec.pattern.region * n and load.sum() > 0:
            shares.append(load[region].sum() / load.sum() / (region.sum() / n))
    return float(np.mean(shares)) if shares else math.nan


def part_activation(cycles: float) -> tuple[list[str], list[dict]]:
    lines = [
        "## Actuator response time (distance per cycle / L)",
        "",
        "| activation time (s) | SquareTurnOver | Squirm nu = -0.3 | Squirm nu = +0.3 | Creep |",
        "|---|---|---|---|---|",
    ]
    data = []
    for tau in (0.02, 0.05, 0.1, 0.2):
        row = [
            _run("SquareTurnOver", cycles, activation_time=tau)["eta"],
            _run("Squirm", cycles, activation_time=tau)["eta"],
            _run("Squirm", cycles, activation_time=tau, poisson=0.3)["eta"],
            _run("Creep", cycles, activation_time=tau)["eta"],
        ]
        lines.append(f"| {tau:g} | " + " | ".join(_f(v) for v in row) + " |")
        data.append(dict(activation_time=tau, values=row))
    return lines, data


def part_squirm(cycles: float) -> tuple[list[str], list[dict]]:
    lines = [
        "## Squirm (Fig 9c-d): distance per cycle / L, + = with the wave",
        "",
        "| setting | nu = -0.3 | region's load / its weight | nu = +0.3 | region's load / its weight | real time x |",
        "|---|---|---|---|---|---|",
    ]
    data = []
    rows = [("default (rigid out of plane, feet 0.2 mm, N = 40, dt = 0.25 ms, P = 4 s)", {})]
    rows += [(f"feet {s * 1e3:g} mm", {"foot_sink": s}) for s in (3e-3, 1e-3)]
    rows += [("passive pitch joints, E = 1e7 Pa", {"dofs": ("pitch", "axial")})]
    rows += [(f"P = {p:g} s", {"period": p}) for p in (8.0,)]
    for label, over in rows:
        neg = _run("Squirm", cycles, **over)
        pos = _run("Squirm", cycles, poisson=0.3, **over)
        share_n = region_load_share(**over)
        share_p = region_load_share(poisson=0.3, **over)
        lines.append(f"| {label} | {_f(neg['eta'])} | {share_n:.2f} | {_f(pos['eta'])} | {share_p:.2f} | "
                     f"{neg['rt']:.1f} |" + (f" {neg['warnings'] + pos['warnings']}" if neg["warnings"] or pos["warnings"] else ""))
        data.append(dict(label=label, overrides={k: list(v) if isinstance(v, tuple) else v for k, v in over.items()},
                         negative=neg["eta"], positive=pos["eta"], share_negative=share_n, share_positive=share_p,
                         real_time=neg["rt"]))
    return lines, data


def part_turnover(cycles: float) -> tuple[list[str], list[dict]]:
    lines = [
        "## SquareTurnOver (Fig 9a-b): distance per cycle / L (- = against the wave) and turn per cycle (rad)",
        "",
        "| setting | distance / L | turn per cycle | highest centre of mass (m) | real time x |",
        "|---|---|---|---|---|",
    ]
    data = []
    rows = [("default (N = 20, dt = 1 ms, P = 4 s, E = 1e7 Pa, mu = 0.4, delta = L/3)", {})]
    rows += [(f"P = {p:g} s", {"period": p}) for p in (2.0, 8.0)]
    rows += [("E = 5e7 Pa", {"young": 5e7}), ("mu = 0.2", {"friction": 0.2}), ("mu = 0.8", {"friction": 0.8})]
    rows += [(f"delta = {r:g} L", {"region": r}) for r in (0.25, 0.5)]
    rows += [(f"N = {n}", {"n_segments": n}) for n in (40, 80)]
    for label, over in rows:
        row = _run("SquareTurnOver", cycles, **over)
        lines.append(f"| {label} | {_f(row['eta'])} | {_f(row['flip'], '+.3f')} | {row['max_height']:.3f} | "
                     f"{row['rt']:.1f} |" + (f" {row['warnings']}" if row["warnings"] else ""))
        data.append(dict(label=label, overrides=over, **{k: v for k, v in row.items() if k != "warnings"}))
    return lines, data


def part_creep(cycles: float) -> tuple[list[str], list[dict]]:
    lines = [
        "## Creep (Fig 9f-h): distance per cycle / L, + = with the wave",
        "",
        "| setting | distance / L | highest centre of mass (m) | real time x |",
        "|---|---|---|---|",
    ]
    data = []
    rows = [("default (bending bump, N = 80, dt = 1 ms, P = 4 s, mu = 0.4)", {})]
    rows += [(f"P = {p:g} s", {"period": p}) for p in (2.0, 8.0)]
    rows += [("mu = 0.2", {"friction": 0.2}), ("mu = 0.8", {"friction": 0.8})]
    rows += [(f"N = {n}", {"n_segments": n}) for n in (40,)]
    rows += [("other reading: both faces the same (axial), body contact",
              {"surfaces": "same", "dofs": ("pitch", "axial")})]
    for label, over in rows:
        row = _run("Creep", cycles, **over)
        lines.append(f"| {label} | {_f(row['eta'])} | {row['max_height']:.3f} | {row['rt']:.1f} |"
                     + (f" {row['warnings']}" if row["warnings"] else ""))
        data.append(dict(label=label, overrides={k: list(v) if isinstance(v, tuple) else v for k, v in over.items()},
                         **{k: v for k, v in row.items() if k != "warnings"}))
    return lines, data


def main(argv: list[str] | None = None) -> str:
    def header(cycles: float) -> list[str]:
        return [
            "# Square waves (Fig 9): MuJoCo against the quasi-static references",
            "",
            f"Paper gaits at the registered numerics, {cycles:g} periods per run, the first discarded.",
            "",
        ]

    parts = {"activation": part_activation, "squirm": part_squirm, "turnover": part_turnover, "creep": part_creep}
    return parts_report(argv, __doc__, parts, header, OUT, CYCLES, "scripts/modes32_square.py")


if __name__ == "__main__":
    main()
