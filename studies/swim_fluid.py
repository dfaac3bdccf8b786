"""Swim: which fluid model and which of its terms make the beam swim, in MuJoCo.

Parts (``--part``, default all):

* ``shape``: the per-segment fluid geometry against N = 20 / 40 / 80 -- MuJoCo's inertia-box model on each segment
  (``fluid_shape="box"``), the ellipsoid model on the segment's own box (semi-axes ds/2, d/2, h/2), and thin slices
  (``fluid_slice`` 0.4 and 0.2 of ds/2).  Why the slices: see :func:`beamloco.envs.beam.add_fluid_slice`.
* ``terms``: the default Swim with one term of the ellipsoid model switched off at a time (blunt drag, slender drag,
  angular drag, Kutta lift, Magnus lift through ``fluid_coef``; added mass by zeroing ``model.geom_fluid[:, 6:12]``).
* ``reference``: MuJoCo against the independent numpy references (:mod:`beamloco.references.swim`) at
  T_max = 0.1 / 0.2 / 0.3: the resistive-force model with the same ellipsoid terms on the prescribed shape (with the
  body's inertia) and Lighthill's elongated-body theory (reactive thrust only), with the tail amplitude.
* ``amplitude``: T_max = 0.1 / 0.2 / 0.3 at N = 20 and 80, ``period``: P = 2 / 4 / 8 s,
  ``immersion``: submerged against floating half immersed (density = fluid_density / 2), with heading drift.

Speed is reported as body lengths per cycle (V P / L, signed: - = toward the tail, opposite to the wave) and as
V / c (c = L / (n P), the wave speed); measured over the cycles after the first (``settle_cycles``).

    beamloco study swim-fluid                 # ~1 min on one core
    beamloco study swim-fluid --part terms
"""

from __future__ import annotations

import argparse
import math
import time
from typing import Any

import numpy as np

from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.modes import MODES
from beamloco.studies.harness import Case, Study, Table
from beamloco.references.swim import lighthill_speed, swim_reference

CYCLES = 3.0
TERMS = {"blunt drag": 0, "slender drag": 1, "angular drag": 2, "Kutta lift": 3, "Magnus lift": 4}
"""The ellipsoid model's terms: their index in ``fluid_coef``."""
HEAD = ["| case | L per cycle | V / c | heading change (deg per cycle) | x real time |", "|---|---:|---:|---:|---:|"]


def swim(cycles: float = CYCLES, no_added_mass: bool = False, **overrides: Any) -> dict[str, float]:
    """Run Swim's paper gait; steady body lengths per cycle along +x (signed) and along the mean heading, V / c,
    heading change per cycle (rad), wall time."""
    env = BeamEnv("Swim", **overrides)
    if no_added_mass:
        env.model.geom_fluid[:, 6:12] = 0.0
    spec = env.mode
    policy = paper_gait(env)
    obs, _ = env.reset(seed=0)
    n = int(round(cycles * spec.period / spec.control_dt))
    settle = int(round(spec.settle_cycles * spec.period / spec.control_dt))
    t0 = time.perf_counter()
    com0, heading0, heads = None, None, []
    for k in range(n):
        obs, _, _, truncated, info = env.step(policy(obs))
        if truncated:
            raise RuntimeError(f"{overrides}: {info.get('physics_warning')}")
        if k + 1 == settle:
            com0, heading0 = env.com()[:2].copy(), env.heading()
        if k + 1 > settle:
            heads.append(env.heading())
    wall = time.perf_counter() - t0
    steady = (n - settle) * spec.control_dt / spec.period
    move = env.com()[:2] - com0
    mean_heading = math.atan2(np.mean(np.sin(heads)), np.mean(np.cos(heads)))
    along = float(move @ np.array([math.cos(mean_heading), math.sin(mean_heading)]))
    c = spec.length / spec.pattern.n_waves / spec.period
    per_cycle = spec.period / spec.length / (steady * spec.period)
    drift = (heads[-1] - heading0 + math.pi) % (2 * math.pi) - math.pi
    return {
        "L_per_cycle_x": float(move[0]) * per_cycle,
        "L_per_cycle": along * per_cycle,
        "V_over_c": along / (steady * spec.period) / c,
        "heading_per_cycle": drift / steady,
        "rtf": n * spec.control_dt / wall,
        "wall": wall,
    }


def swim_row(case: Case, r: dict[str, float]) -> str:
    return (f"| {case.label} | {r['L_per_cycle']:+.3f} | {r['V_over_c']:+.3f} | "
            f"{math.degrees(r['heading_per_cycle']):+.2f} | {r['rtf']:.1f} |")


def swims(heading: str, cases: list[Case]) -> Table:
    """A table of :func:`swim` runs, one per case (its settings: :func:`swim`'s keywords)."""
    return Table(head=[heading, "", *HEAD], cases=cases, run=lambda case: swim(**case.settings), row=swim_row)


def reference(amp: float) -> dict[str, Any]:
    """MuJoCo's default Swim at T_max = ``amp`` and the numpy references: resistive force (with and without the
    Kutta lift) and Lighthill's."""

    spec = MODES["Swim"]
    geo = dict(n_waves=spec.pattern.n_waves, length=spec.length, height=spec.height, width=spec.width,
               period=spec.period, fluid_density=spec.water.fluid_density, viscosity=spec.water.fluid_viscosity,
               n_segments=spec.n_segments, fluidcoef=spec.water.fluid_coef,
               lateral_semi_axis=spec.water.fluid_slice * spec.segment_length / 2)
    r = swim(amplitude=amp)
    ref = swim_reference(amplitude=amp, body_density=spec.density, **geo)
    terms = ("blunt", "slender", "magnus", "viscous", "angular", "added_mass")  # all but the Kutta lift
    no_k = swim_reference(amplitude=amp, body_density=spec.density, terms=terms, **geo)
    lh = lighthill_speed(amplitude=amp, **geo)
    return {"mujoco": r, "reference": ref["body_lengths_per_cycle"],
            "reference_no_kutta": no_k["body_lengths_per_cycle"], "lighthill": lh["body_lengths_per_cycle"],
            "tail_amplitude_over_L": lh["tail_amplitude_over_L"]}


def reference_row(amp: float, r: dict[str, Any]) -> str:
    ratio = r["mujoco"]["L_per_cycle_x"] / r["reference"]
    return (f"| {amp} | {r['mujoco']['L_per_cycle_x']:+.3f} | {r['reference']:+.3f} | {ratio:.2f} "
            f"| {'yes' if abs(ratio - 1) <= 0.25 else 'NO'} | {r['reference_no_kutta']:+.3f} "
            f"| {r['lighthill']:+.3f} | {r['tail_amplitude_over_L']:.3f} |")


def part_reference(args: argparse.Namespace) -> Table:
    return Table(
        head=["## MuJoCo (default Swim) against the numpy references", "",
              "| T_max | MuJoCo L per cycle | resistive-force reference | MuJoCo / reference | within 25 % "
              "| reference without Kutta lift | Lighthill (reactive only) | tail amplitude / L |",
              "|---:|---:|---:|---:|---|---:|---:|---:|"],
        cases=(0.1, 0.2, 0.3),
        run=reference,
        row=reference_row,
        record=lambda amp, r: {"amplitude": amp, **r},
        tail=["", "Real anguilliform swimmers: 0.26-0.5 body lengths per undulation cycle, eel tail amplitude ~0.08 "
              "L."],
    )


def part_shape(args: argparse.Namespace) -> Table:
    cases = []
    for n in (20, 40, 80):
        ds = 2.0 / n
        for label, ov in (("inertia box (fluid_shape='box')", dict(fluid_shape="box")),
                          ("ellipsoid on the segment's box (ds/2, d/2, h/2)", dict(fluid_slice=0.05 / ds)),
                          ("slice 0.4 ds/2 (default)", dict()),
                          ("slice 0.2 ds/2", dict(fluid_slice=0.2))):
            cases.append(Case(f"N = {n}: {label}", {"n_segments": n, **ov}))
    return swims("## Per-segment fluid geometry against N (T_max = 0.2, P = 4 s)", cases)


def part_terms(args: argparse.Namespace) -> Table:
    coef = MODES["Swim"].water.fluid_coef
    cases = [Case("all terms (default)")]
    cases += [Case(f"without {label}", {"fluid_coef": tuple(0.0 if j == k else c for j, c in enumerate(coef))})
              for label, k in TERMS.items()]
    cases += [Case("without added mass", {"no_added_mass": True}),
              Case("without viscous (Stokes) resistance", {"fluid_viscosity": 0.0})]
    return swims("## Which term makes the thrust (default Swim, one term off at a time)", cases)


def part_amplitude(args: argparse.Namespace) -> Table:
    return swims("## Amplitude T_max", [Case(f"T_max = {amp}", {"amplitude": amp}) for amp in (0.1, 0.2, 0.3)])


def part_period(args: argparse.Namespace) -> Table:
    return swims("## Period P (T_max = 0.2)", [Case(f"P = {p:g} s", {"period": p}) for p in (2.0, 4.0, 8.0)])


def part_immersion(args: argparse.Namespace) -> Table:
    return swims("## Immersion", [
        Case("submerged, neutrally buoyant (default)"),
        Case("floating half immersed (density 499 kg/m^3)", dict(immersion="surface", density=499.0)),
        Case("floating 90 % immersed (density 898 kg/m^3)", dict(immersion="surface", density=898.0)),
    ])


STUDY = Study(
    name="swim-fluid",
    measures="Swim's speed over the fluid geometry and terms, amplitude, period, immersion; the numpy references.",
    writes="results/swim_fluid.md (+ .json)",
    out="results/swim_fluid.md",
    title=lambda args: ["# Swim: fluid model and terms (MuJoCo)", "",
                        "Signed: - = toward the tail, opposite to the wave (tail -> head).", ""],
    parts={"reference": part_reference, "shape": part_shape, "terms": part_terms, "amplitude": part_amplitude,
           "period": part_period, "immersion": part_immersion},
    doc=__doc__,
)
