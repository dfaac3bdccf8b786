"""Where a mode's physics step goes: MuJoCo's own timers, the constraint problem's size and the solver's work, on the
paper gait, for the modes that run slowest.

For each case (a mode, optionally with overrides such as another solver), the paper gait runs ``--cycles`` periods
through :class:`~beamloco.envs.beam_env.BeamEnv`; then MuJoCo's timers (``mjData.timer``, accumulated since the
reset) give the microseconds per physics step and the shares of the constraint solve, of collision detection and of
the rest, and each control step samples the solver's iterations, the contacts and the constraint rows of its last
physics step.  The degrees of freedom are counted by kind (joint name without its index: the bending hinges, the
axial slides, the edge feet's slides and rolls).  The wall clock gives the real-time factor and the share of it that
is MuJoCo's step (the rest: the env's Python between physics steps -- media forces, the step refinement, the Poisson
feet).

The part ``tried`` runs the cheaper solver settings tried on the slowest modes (:data:`TRIED`) over each mode's
whole episode and gives their real-time factor and the headline metric's error against the mode's converged rung
(:mod:`beamloco.convergence`), beside the default's: what each setting buys and what it costs.

    beamloco study step-profile [--part profile tried] [--modes Squirm,Creep] [--set solver=CG] [--cycles 1]
"""

from __future__ import annotations

import argparse
import re
import time
from collections import Counter
from typing import Any

import mujoco
import numpy as np

from beamloco import convergence
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.modes import MODES, make_spec
from beamloco.envs.modes.spec import bench_mode
from beamloco.envs.runner import run_paper_gait
from beamloco.studies.harness import Study, Table, check_modes, parse_set

SLOW_MODES = ("Squirm", "Creep", "SquirmCrevice", "CreepCrevice", "SlitherTurn", "SledTurnLoad", "PipeClimb",
              "PillarClimb", "Slither", "Crawl")
"""The modes below 5x real time in the main table, then Slither and Crawl as the fast references."""


WIDTH = {int(mujoco.mjtJoint.mjJNT_FREE): 6, int(mujoco.mjtJoint.mjJNT_BALL): 3}
"""Degrees of freedom of a joint type (slides and hinges: 1)."""


TRIED: tuple[tuple[str, dict[str, Any]], ...] = tuple(
    (name, over) for name in ("Creep", "Squirm") for over in (
        {}, {"solver": "CG"}, {"solver_tolerance": 1e-6}, {"solver_iterations": 10}, {"solver_iterations": 3}))
"""(mode, overrides) of the part ``tried``: the default, then the cheaper constraint solves."""


def _dof_kinds(model: mujoco.MjModel) -> dict[str, int]:
    """Degrees of freedom by joint kind: the joint's name without its trailing index."""
    kinds: Counter[str] = Counter()
    for j in range(model.njnt):
        name = re.sub(r"\d+$", "", model.joint(j).name) or "unnamed"
        kinds[name] += WIDTH.get(int(model.jnt_type[j]), 1)
    return dict(kinds)


def profile(name: str, overrides: dict[str, Any], cycles: float, seed: int = 0) -> dict[str, Any]:
    """One profiled paper-gait run of mode ``name`` (``overrides`` checked by the spec first)."""
    make_spec(name, **overrides)
    env = BeamEnv(name, **overrides)
    obs, _ = env.reset(seed=seed)
    gait = paper_gait(env)
    m, d = env.model, env.data
    n_control = int(round(cycles * env.mode.period / env.mode.control_dt))
    iters, contacts, rows = [], [], []
    t0 = time.perf_counter()
    for _ in range(n_control):
        obs, _, terminated, truncated, _ = env.step(gait(obs))
        iters.append(int(d.solver_niter[0]))
        contacts.append(d.ncon)
        rows.append(d.nefc)
        if terminated or truncated:
            break
    wall = time.perf_counter() - t0
    timer = {t: (d.timer[t].duration, d.timer[t].number) for t in (
        mujoco.mjtTimer.mjTIMER_STEP, mujoco.mjtTimer.mjTIMER_CONSTRAINT, mujoco.mjtTimer.mjTIMER_POS_COLLISION)}
    step_s, steps = timer[mujoco.mjtTimer.mjTIMER_STEP]
    steps = max(steps, 1)
    simulated = float(d.time)
    out = {
        "mode": name, "overrides": overrides, "cycles": cycles,
        "n_segments": env.mode.n_segments, "timestep": float(m.opt.timestep),
        "solver": mujoco.mjtSolver(m.opt.solver).name.removeprefix("mjSOL_"), "iterations_cap": int(m.opt.iterations),
        "nv": int(m.nv), "dofs": _dof_kinds(m),
        "physics_steps": int(steps), "us_per_step": 1e6 * step_s / steps,
        "constraint_share": timer[mujoco.mjtTimer.mjTIMER_CONSTRAINT][0] / step_s if step_s else float("nan"),
        "collision_share": timer[mujoco.mjtTimer.mjTIMER_POS_COLLISION][0] / step_s if step_s else float("nan"),
        "solver_iterations": float(np.mean(iters)), "contacts": float(np.mean(contacts)),
        "constraint_rows": float(np.mean(rows)),
        "real_time_factor": simulated / wall if wall > 0 else float("nan"),
        "mujoco_share": step_s / wall if wall > 0 else float("nan"),
        "wall_seconds": wall,
    }
    env.close()
    return out


def part_profile(args: argparse.Namespace) -> Table:
    check_modes("step-profile", args.modes)
    over = parse_set("beamloco study step-profile", args.set)

    def row(name: str, r: dict[str, Any]) -> str:
        dofs = ", ".join(f"{k} {v}" for k, v in sorted(r["dofs"].items(), key=lambda kv: -kv[1]))
        setting = f"N = {r['n_segments']}, dt = {1e3 * r['timestep']:g} ms, {r['solver']} (cap {r['iterations_cap']})"
        return (f"| {name} | {setting} | {r['real_time_factor']:.3g} | {r['us_per_step']:.0f} | "
                f"{100 * r['constraint_share']:.0f} % | {100 * r['collision_share']:.0f} % | "
                f"{r['solver_iterations']:.1f} | {r['contacts']:.0f} | {r['constraint_rows']:.0f} | {r['nv']} ({dofs}) | "
                f"{100 * r['mujoco_share']:.0f} % |")

    extra = f" Overrides: {', '.join(f'`{k}={v}`' for k, v in over.items())}." if over else ""
    return Table(
        head=["## Where the step goes", "",
              f"Paper gait, {args.cycles:g} cycles from seed 0, one process.{extra} Solver iterations, contacts and "
              "constraint rows: means over the control steps' last physics steps.", "",
              "| mode | setting | real-time factor | us per physics step | constraint solve | collision | solver "
              "iterations | contacts | constraint rows | DOFs (by kind) | MuJoCo's share of wall |",
              "|---|---|---|---|---|---|---|---|---|---|---|"],
        cases=list(args.modes),
        run=lambda name: profile(name, over, args.cycles),
        row=row,
        record=lambda name, r: r,
    )


def tried(name: str, overrides: dict[str, Any]) -> dict[str, Any]:
    """Mode ``name``'s paper gait over its episode under ``overrides``: real-time factor and headline metric, with
    its error against the stored converged rung (None where none is stored)."""
    spec = MODES[name]
    res = run_paper_gait(name, cycles=spec.episode_cycles, seed=0, **overrides)
    metric = bench_mode(name).metric
    rung = convergence.load().get(name)
    converged = rung["metrics"].get(metric) if rung else None
    return {"mode": name, "overrides": overrides, "metric": metric, "value": res.metrics.get(metric),
            "converged": converged, "error": convergence.relative_error(res.metrics.get(metric), converged),
            "real_time_factor": res.real_time_factor, "warnings": res.warnings}


def part_tried(args: argparse.Namespace) -> Table:
    def row(case: tuple[str, dict[str, Any]], r: dict[str, Any]) -> str:
        setting = ", ".join(f"`{k}={v}`" for k, v in r["overrides"].items()) or "default"
        err = f"{100 * r['error']:.1f} %" if r["error"] is not None else "no rung stored"
        conv = f"{r['converged']:.5g}" if r["converged"] is not None else "-"
        return (f"| {r['mode']} | {setting} | {r['real_time_factor']:.3g} | `{r['metric']}` = {r['value']:.5g} | "
                f"{conv} | {err} | {', '.join(r['warnings']) or '-'} |")

    return Table(
        head=["## What cheaper solves buy", "",
              "Each mode's whole episode (paper gait, seed 0) under the default and the cheaper constraint solves; "
              "error: the headline metric against the mode's converged rung (2N, dt / 2).", "",
              "| mode | setting | real-time factor | headline | converged | error | warnings |",
              "|---|---|---|---|---|---|---|"],
        cases=[case for case in TRIED if case[0] in args.modes] if args.modes != list(SLOW_MODES) else list(TRIED),
        run=lambda case: tried(*case),
        row=row,
        record=lambda case, r: r,
    )


def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--modes", type=lambda s: [m for m in s.split(",") if m], default=list(SLOW_MODES),
                    help=f"comma-separated modes (default: {','.join(SLOW_MODES)})")
    ap.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE",
                    help="overrides for every mode, e.g. solver=CG solver_iterations=50")


STUDY = Study(
    name="step-profile",
    measures="Where each slow mode's physics step goes: MuJoCo's timers, contacts, constraint rows, solver iterations.",
    writes="results/step_profile.md (+ .json)",
    out="results/step_profile.md",
    title=lambda args: ["# Step profile of the slow modes", ""],
    parts={"profile": part_profile, "tried": part_tried},
    cycles=1.0,
    cycles_help="paper-gait periods per mode",
    arguments=_arguments,
    doc=__doc__,
)
