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
* ``settle``: settle the registered default bed (and the tests' bed) into ``assets/sandbed/`` (shipped).

Every run is the paper gait from the cached settled bed (settled on first use).  Writes ``results/sand_bed.md``
(+ .json) and prints it.  Usage::

    python scripts/sand_bed.py --part material --part reference    # ~3 min
    python scripts/sand_bed.py --part ladder                          # ~60 min on one core
"""

from __future__ import annotations

import argparse
import math
import pathlib
import time
from typing import Any

import mujoco
import numpy as np

from beamloco.bench import write_report
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.modes import MODES, make_spec

OUT = pathlib.Path(__file__).resolve().parents[1] / "results" / "sand_bed.md"
PARTS = ("material", "reference", "ladder", "cost", "settle")
TEST_BED = dict(grain_radius=0.03, bed_below=0.07, bed_width=0.7)
"""The bed the registry-wide tests run SandSwim on (tests/conftest.py): 3 cm grains, ~4x cheaper than the default."""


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
            curv.append(env.data.qpos[env._joint_qpos] / env.layout.ds)
    steady = (n - settle) * spec.control_dt / spec.period
    per_cycle = (float(env.com()[0]) - x1) / steady / spec.length
    fidelity = float(np.sqrt(2.0) * np.mean(np.std(np.array(curv), axis=0)) / kappa0)
    grains = sum(1 for b in range(env.model.nbody) if env.model.body(b).name.startswith("grain"))
    return {
        "L_per_cycle": per_cycle,
        "eta_w": abs(per_cycle) * spec.pattern.n_waves,
        "fidelity": fidelity,
        "rtf": n * spec.control_dt / wall,
        "ms_per_step": 1e3 * wall / (n * spec.frame_skip),
        "grains": grains,
        "build_s": build,
    }


def _row(label: str, r: dict[str, float]) -> str:
    return (f"| {label} | {r['grains']} | {r['L_per_cycle']:+.3f} | {r['eta_w']:.3f} | {r['fidelity']:.2f} "
            f"| {r['rtf']:.3g} | {r['ms_per_step']:.3g} |")


HEAD = ("| case | grains | L per cycle | eta_w = V / c | wave formed | x real time | ms per physics step |\n"
        "|---|---:|---:|---:|---:|---:|---:|")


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
    grains = sum(1 for b in range(env.model.nbody) if env.model.body(b).name.startswith("grain"))
    return {"grains": grains, "ms_per_step": 1e3 * wall, "rtf": env.mode.timestep / wall,
            **{f"{k}_ms": 1e3 * v.duration / max(v.number, 1) for k, v in timer.items()}}


def main(argv: list[str] | None = None) -> str:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", choices=PARTS, action="append", help="parts to run (default: all but settle)")
    ap.add_argument("--out", default=str(OUT))
    args = ap.parse_args(argv)
    parts = args.part or [p for p in PARTS if p != "settle"]
    text = ["# SandSwim: bed, cost, references", "", "Rerun: `python scripts/sand_bed.py` (parts: "
            + ", ".join(parts) + ").  Signed: - = toward the tail, opposite to the wave.", ""]
    data: dict[str, Any] = {}
    if "settle" in parts:
        from beamloco.envs.sand import SHIPPED, _key_name, save_bed, settle_bed

        for label, ov in (("default", {}), ("tests", TEST_BED)):
            spec = make_spec("SandSwim", **ov)
            res = settle_bed(spec, verbose=True)
            path = save_bed(SHIPPED / _key_name(spec), spec, res)
            data[f"settle/{label}"] = {k: v for k, v in res.items() if k != "grains"} | {"grains": len(res["grains"])}
            text.append(f"- settled the {label} bed: {len(res['grains'])} grains ({res['dropped']} dropped), "
                        f"{res['settle_seconds'][0]:.2f} + {res['settle_seconds'][1]:.2f} s simulated, "
                        f"{res['wall']:.0f} s wall -> {path.name}")
        text.append("")
    if "material" in parts:
        text += ["## Material: does the commanded wave form in sand? (RFT medium, T_max = 0.2)", "", HEAD]
        for e in (1e6, 3e6, 1e7, 1e8):
            r = run(cycles=3.0, medium="rft", young=e)
            data[f"material/{e:g}"] = r
            text.append(_row(f"E = {e:g} Pa", r))
        text.append("")
    if "reference" in parts:
        from beamloco.references.sand import sand_swim_reference

        spec = MODES["SandSwim"]
        text += ["## DEM, RFT medium and the independent RFT reference", "",
                 "| T_max | DEM L per cycle (eta_w) | RFT medium L per cycle (eta_w) | reference L per cycle (eta_w) "
                 "| RFT medium / reference | DEM / RFT medium |", "|---:|---:|---:|---:|---:|---:|"]
        for amp in (0.1, 0.2, 0.3):
            rft = run(cycles=3.0, medium="rft", amplitude=amp)
            ref = sand_swim_reference(amplitude=amp, n_waves=spec.pattern.n_waves, length=spec.length,
                                      height=spec.height, width=spec.width, period=spec.period)
            v_ref = math.copysign(ref["body_lengths_per_cycle"], ref["V"])
            dem = run(amplitude=amp) if amp == 0.2 else None
            data[f"reference/{amp}"] = {"rft": rft, "reference": v_ref, "dem": dem}
            dem_cell = f"{dem['L_per_cycle']:+.3f} ({dem['eta_w']:.2f})" if dem else "-"
            ratio = f"{dem['L_per_cycle'] / rft['L_per_cycle']:.2f}" if dem else "-"
            text.append(f"| {amp} | {dem_cell} | {rft['L_per_cycle']:+.3f} ({rft['eta_w']:.2f}) "
                        f"| {v_ref:+.3f} ({abs(v_ref) * spec.pattern.n_waves:.2f}) "
                        f"| {rft['L_per_cycle'] / v_ref:.2f} | {ratio} |")
        text += ["", "Measured sand-swimmers: sandfish eta_w ~ 0.5 (animal, and RFT), robot 0.34 +- 0.02 (Maladen et "
                 "al. 2009, 2011), best at amplitude / wavelength ~ 0.2.", ""]
    if "ladder" in parts:
        text += ["## DEM ladder (T_max = 0.2; default: 2 cm grains, N = 40, dt = 4 ms, 10 CG iterations, bed 1.1 m "
                 "wide)", "", HEAD]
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
        for label, ov in cases:
            r = run(**ov)
            data[f"ladder/{label}"] = r
            text.append(_row(label, r))
        text.append("")
    if "cost" in parts:
        text += ["## DEM cost per physics step (gait running; one core)", "",
                 "| bed | grains | ms per step | x real time | collision ms | constraint ms |", "|---|---:|---:|---:|---:|---:|"]
        for label, ov in (("2 cm, 2.5 x 0.4 m", dict(bed_length=2.5, bed_width=0.4, bed_center_x=-0.2)),
                          ("2 cm, 3.1 x 0.5 m", dict(bed_width=0.5)),
                          ("2 cm, 3.1 x 0.7 m", dict(bed_width=0.7)),
                          ("2 cm, 3.1 x 1.1 m (default)", dict()),
                          ("3 cm, 3.1 x 0.7 m", dict(grain_radius=0.03, bed_below=0.07, bed_width=0.7)),
                          ("2.5 cm, 3.1 x 0.7 m", dict(grain_radius=0.025, bed_below=0.06, bed_width=0.7))):
            r = step_profile(**ov)
            data[f"cost/{label}"] = r
            text.append(f"| {label} | {r['grains']} | {r['ms_per_step']:.3g} | {r['rtf']:.3g} | {r['collision_ms']:.3g} "
                        f"| {r['constraint_ms']:.3g} |")
        text.append("")
    out = "\n".join(text)
    write_report(args.out, out, data)
    return out


if __name__ == "__main__":
    main()
