"""SandSwim: the DEM bed's cost and convergence, the granular RFT medium against its reference, and the material.

Parts (``--part``, default: all but ``settle``):

* ``material``: the beam in the RFT medium at E = 1e6 / 3e6 / 1e7 / 1e8 Pa: how much of the commanded wave forms
  (RMS joint curvature / commanded, after the first cycle) and the speed.  The rule that sets SandSwim's E (the same
  as section 3.1's for weight): the softest E on the ladder at which the wave forms to >= 90 %.
* ``reference``: body lengths per cycle and wave efficiency eta_w = |V| / c (c = L / (n P)) of the DEM bed (default),
  the RFT medium and the independent quasi-static RFT reference (:mod:`beamloco.references.sand`) at
  T_max = 0.1 / 0.2 / 0.3 (DEM at 0.2 only), beside the sandfish and robot figures of Maladen et al.
* ``ladder``: DEM speed against grain radius (3 / 2.5 / 2 cm), solver iterations, dt and N; the default is the
  cheapest within 5 % of the finest affordable bed.
* ``cost``: DEM wall time per physics step against grain count (the bed's width and length varied at 2 cm grains)
  and grain radius, split into collision and constraint solver (MuJoCo's timers), with the beam swimming.
* ``settle``: settle the registered default bed (and the tests' bed, :data:`TEST_BED`) into ``assets/sandbed/``
  (shipped).

Every run is the paper gait from the cached settled bed (settled on first use).

    beamloco study sand-bed --part material --part reference    # ~3 min
    beamloco study sand-bed --part ladder                          # ~60 min on one core
"""

from __future__ import annotations

import argparse
import math
import time
from typing import Any

import mujoco
import numpy as np

from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.modes import MODES, make_spec
from beamloco.studies.harness import Case, Study, Table, chosen_parts
from beamloco.envs.media.sand import SHIPPED, bed_file_name, save_bed, settle_bed
from beamloco.references.sand import sand_swim_reference

TEST_BED = dict(grain_radius=0.03, bed_below=0.07, bed_width=0.7)
"""The bed the registry-wide tests run SandSwim on (tests/conftest.py): 3 cm grains, ~4x cheaper than the default."""
HEAD = ["| case | grains | L per cycle | eta_w = V / c | wave formed | x real time | ms per physics step |",
        "|---|---:|---:|---:|---:|---:|---:|"]


def _grains(model: mujoco.MjModel) -> int:
    return sum(1 for b in range(model.nbody) if model.body(b).name.startswith("grain"))


def run(cycles: float | None = None, **overrides: Any) -> dict[str, float]:
    """The paper gait of SandSwim: steady body lengths per cycle along +x, eta_w, wave fidelity, real-time factor,
    ms per physics step, grain count."""
    t_build = time.perf_counter()
    env = BeamEnv("SandSwim", **overrides)
    build = time.perf_counter() - t_build
    spec = env.mode
    cycles = spec.episode_cycles if cycles is None else cycles
    policy = paper_gait(env)
    obs, _ = env.reset(seed=0)
    n = int(round(cycles * spec.period / spec.control_dt))
    settle = int(round(spec.settle_cycles * spec.period / spec.control_dt))
    kappa0 = 2.0 * spec.pattern.amplitude / spec.width
    x1, curv, wall = None, [], 0.0
    for k in range(n):
        t0 = time.perf_counter()
        obs, _, _, truncated, info = env.step(policy(obs))
        wall += time.perf_counter() - t0
        if truncated:
            raise RuntimeError(f"{overrides}: {info.get('physics_warning')}")
        if k + 1 == settle:
            x1 = float(env.com()[0])
        if k + 1 > settle:
            curv.append(env.data.qpos[env.joint_qpos] / env.layout.ds)
    steady = (n - settle) * spec.control_dt / spec.period
    per_cycle = (float(env.com()[0]) - x1) / steady / spec.length
    fidelity = float(np.sqrt(2.0) * np.mean(np.std(np.array(curv), axis=0)) / kappa0)
    return {
        "L_per_cycle": per_cycle,
        "eta_w": abs(per_cycle) * spec.pattern.n_waves,
        "fidelity": fidelity,
        "rtf": n * spec.control_dt / wall,
        "ms_per_step": 1e3 * wall / (n * spec.frame_skip),
        "grains": _grains(env.model),
        "build_s": build,
    }


def step_profile(steps: int = 50, **overrides: Any) -> dict[str, float]:
    """ms per physics step, split by MuJoCo's timers, with the gait running (after one second of it)."""
    env = BeamEnv("SandSwim", **overrides)
    policy, (obs, _) = paper_gait(env), env.reset(seed=0)
    for _ in range(int(round(1.0 / env.mode.control_dt))):
        obs, *_ = env.step(policy(obs))
    d = env.data
    for t in d.timer:
        t.duration, t.number = 0.0, 0
    t0 = time.perf_counter()
    n = 0
    while n < steps:
        obs, *_ = env.step(policy(obs))
        n += env.mode.frame_skip
    wall = (time.perf_counter() - t0) / n
    timer = {name: d.timer[int(getattr(mujoco.mjtTimer, f"mjTIMER_{key}"))] for name, key in
             (("step", "STEP"), ("collision", "POS_COLLISION"), ("constraint", "CONSTRAINT"))}
    return {"grains": _grains(env.model), "ms_per_step": 1e3 * wall, "rtf": env.mode.timestep / wall,
            **{f"{k}_ms": 1e3 * v.duration / max(v.number, 1) for k, v in timer.items()}}


def run_row(case: Case, r: dict[str, float]) -> str:
    return (f"| {case.label} | {r['grains']} | {r['L_per_cycle']:+.3f} | {r['eta_w']:.3f} | {r['fidelity']:.2f} "
            f"| {r['rtf']:.3g} | {r['ms_per_step']:.3g} |")


def part_material(args: argparse.Namespace) -> Table:
    return Table(
        head=["## Material: does the commanded wave form in sand? (RFT medium, T_max = 0.2)", "", *HEAD],
        cases=[Case(f"E = {e:g} Pa", {"cycles": 3.0, "medium": "rft", "young": e}) for e in (1e6, 3e6, 1e7, 1e8)],
        run=lambda case: run(**case.settings),
        row=run_row,
    )


def reference(amp: float) -> dict[str, Any]:
    """The RFT medium, the independent RFT reference and (at T_max = 0.2) the DEM bed at amplitude ``amp``."""

    spec = MODES["SandSwim"]
    rft = run(cycles=3.0, medium="rft", amplitude=amp)
    ref = sand_swim_reference(amplitude=amp, n_waves=spec.pattern.n_waves, length=spec.length,
                              height=spec.height, width=spec.width, period=spec.period)
    v_ref = math.copysign(ref["body_lengths_per_cycle"], ref["V"])
    dem = run(amplitude=amp) if amp == 0.2 else None
    return {"rft": rft, "reference": v_ref, "dem": dem}


def reference_row(amp: float, r: dict[str, Any]) -> str:
    rft, v_ref, dem = r["rft"], r["reference"], r["dem"]
    n_waves = MODES["SandSwim"].pattern.n_waves
    dem_cell = f"{dem['L_per_cycle']:+.3f} ({dem['eta_w']:.2f})" if dem else "-"
    ratio = f"{dem['L_per_cycle'] / rft['L_per_cycle']:.2f}" if dem else "-"
    return (f"| {amp} | {dem_cell} | {rft['L_per_cycle']:+.3f} ({rft['eta_w']:.2f}) "
            f"| {v_ref:+.3f} ({abs(v_ref) * n_waves:.2f}) | {rft['L_per_cycle'] / v_ref:.2f} | {ratio} |")


def part_reference(args: argparse.Namespace) -> Table:
    return Table(
        head=["## DEM, RFT medium and the independent RFT reference", "",
              "| T_max | DEM L per cycle (eta_w) | RFT medium L per cycle (eta_w) | reference L per cycle (eta_w) "
              "| RFT medium / reference | DEM / RFT medium |", "|---:|---:|---:|---:|---:|---:|"],
        cases=(0.1, 0.2, 0.3),
        run=reference,
        row=reference_row,
        record=lambda amp, r: {"amplitude": amp, **r},
        tail=["", "Measured sand-swimmers: sandfish eta_w ~ 0.5 (animal, and RFT), robot 0.34 +- 0.02 (Maladen et "
              "al. 2009, 2011), best at amplitude / wavelength ~ 0.2."],
    )


def part_ladder(args: argparse.Namespace) -> Table:
    narrow = dict(bed_width=0.7)
    coarse = dict(grain_radius=0.03, bed_below=0.07)
    cases = (("2 cm grains (default)", dict()),
             ("2 cm, bed 0.9 m wide", dict(bed_width=0.9)),
             ("2 cm, bed 0.7 m wide", narrow),
             ("3 cm grains, bed 0.7 m", {**coarse, **narrow}),
             ("3 cm grains, bed 1.1 m", coarse),
             ("3 cm grains, bed 1.5 m", {**coarse, "bed_width": 1.5}),
             ("2.5 cm grains, bed 0.7 m", dict(grain_radius=0.025, bed_below=0.06, **narrow)),
             ("2 cm, bed 0.7 m, 30 CG iterations", dict(solver_iterations=30, **narrow)),
             ("2 cm, bed 0.7 m, dt = 2 ms", dict(timestep=0.002, frame_skip=10, **narrow)),
             ("2 cm, bed 0.7 m, N = 20", dict(n_segments=20, **narrow)),
             ("2 cm, bed 0.7 m, N = 80", dict(n_segments=80, **narrow)),
             ("2 cm, bed 0.7 m, another bed (seed 1)", dict(bed_seed=1, **narrow)))
    return Table(
        head=["## DEM ladder (T_max = 0.2; default: 2 cm grains, N = 40, dt = 4 ms, 10 CG iterations, bed 1.1 m "
              "wide)", "", *HEAD],
        cases=[Case(label, ov) for label, ov in cases],
        run=lambda case: run(**case.settings),
        row=run_row,
    )


def part_cost(args: argparse.Namespace) -> Table:
    beds = (("2 cm, 2.5 x 0.4 m", dict(bed_length=2.5, bed_width=0.4, bed_center_x=-0.2)),
            ("2 cm, 3.1 x 0.5 m", dict(bed_width=0.5)),
            ("2 cm, 3.1 x 0.7 m", dict(bed_width=0.7)),
            ("2 cm, 3.1 x 1.1 m (default)", dict()),
            ("3 cm, 3.1 x 0.7 m", dict(grain_radius=0.03, bed_below=0.07, bed_width=0.7)),
            ("2.5 cm, 3.1 x 0.7 m", dict(grain_radius=0.025, bed_below=0.06, bed_width=0.7)))
    return Table(
        head=["## DEM cost per physics step (gait running; one core)", "",
              "| bed | grains | ms per step | x real time | collision ms | constraint ms |",
              "|---|---:|---:|---:|---:|---:|"],
        cases=[Case(label, ov) for label, ov in beds],
        run=lambda case: step_profile(**case.settings),
        row=lambda case, r: (f"| {case.label} | {r['grains']} | {r['ms_per_step']:.3g} | {r['rtf']:.3g} "
                             f"| {r['collision_ms']:.3g} | {r['constraint_ms']:.3g} |"),
    )


def settle(case: Case) -> dict[str, Any]:
    """Settle the bed of ``case`` and save it among the shipped beds; what the settling did."""

    spec = make_spec("SandSwim", **case.settings)
    res = settle_bed(spec, verbose=True)
    path = save_bed(SHIPPED / bed_file_name(spec), spec, res)
    return {k: v for k, v in res.items() if k != "grains"} | {"grains": len(res["grains"]), "path": path.name}


def part_settle(args: argparse.Namespace) -> Table:
    return Table(
        head=[],
        cases=[Case("default"), Case("tests", TEST_BED)],
        run=settle,
        row=lambda case, r: (f"- settled the {case.label} bed: {r['grains']} grains ({r['dropped']} dropped), "
                             f"{r['settle_seconds'][0]:.2f} + {r['settle_seconds'][1]:.2f} s simulated, "
                             f"{r['wall']:.0f} s wall -> {r['path']}"),
    )


PARTS = {"settle": part_settle, "material": part_material, "reference": part_reference, "ladder": part_ladder,
         "cost": part_cost}

STUDY = Study(
    name="sand-bed",
    measures="SandSwim: the DEM bed's cost and convergence, the RFT medium against its reference, the material.",
    writes="results/sand_bed.md (+ .json); --part settle also assets/sandbed/*.npz",
    out="results/sand_bed.md",
    title=lambda args: ["# SandSwim: bed, cost, references", "",
                        "Parts: " + ", ".join(chosen_parts(STUDY, args))
                        + ".  Signed: - = toward the tail, opposite to the wave.", ""],
    parts=PARTS,
    default_parts=tuple(p for p in PARTS if p != "settle"),
    doc=__doc__,
)
