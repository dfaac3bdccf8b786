"""Slither in MuJoCo against the independent quasi-static reference, the issue's nine cases.

For Tmax in {0.05, 0.1, 0.2} x nu in {-0.3, 0, +0.3} (two waves, L = 2 m, P = 4 s) it runs the paper gait for three
periods (one settling) at the default settings and at a converged constraint solve (Newton, up to 20 iterations),
and tabulates the speed along the mean heading as V / c (c = L / (n P)) beside the reference
(:func:`beamloco.references.slither.slither_reference`) and the paper's Eq (1)/(2).  At nu = 0 the MuJoCo beam touches
the ground with both edges of every segment, so the matching reference is ``flat_contact="edges"`` (both edges equally
loaded); the centre-line reference is shown beside it.  A last column repeats the default run with a rigid foot
(``foot_roll_sink=None``: no roll hinge), the model before the roll hinge came in.  A second table shows how the
speeds at Tmax = 0.2 depend on the roll hinge's compliance ``foot_roll_sink`` (a modelling choice: the edge's
movement under its segment's whole weight).

    beamloco study slither-validate            # ~1.5 min on one core
    beamloco study slither-validate --quick    # Tmax = 0.2 only
"""

from __future__ import annotations

import argparse
import itertools
from typing import Any

from beamloco.references.slither import eq_speed, slither_reference
from beamloco.envs.runner import run_paper_gait
from beamloco.studies.harness import Study, Table

CYCLES = 3.0
CONVERGED = dict(solver="Newton", solver_iterations=20)
POISSON = (-0.3, 0.0, 0.3)
SINKS = (5e-6, 2e-5, 5e-5, 2e-4, None)
"""Roll-hinge compliances ``foot_roll_sink`` (m) of the second table; None: a rigid foot."""


def speed(amplitude: float, poisson: float, **overrides: Any) -> float:
    """MuJoCo's steady speed along the mean heading, V / c."""
    r = run_paper_gait("Slither", cycles=CYCLES, amplitude=amplitude, poisson=poisson, **overrides)
    if r.warnings:
        raise RuntimeError(f"Tmax={amplitude} nu={poisson} {overrides}: {r.warnings}")
    c = r.spec.length / r.spec.pattern.n_waves / r.spec.period
    return r.metrics["speed_heading"] / c


def validate(case: tuple[float, float]) -> dict[str, Any]:
    """One case ``(Tmax, nu)``: MuJoCo at the defaults, converged and with a rigid foot; the references."""
    amp, nu = case
    ref = slither_reference(amplitude=amp, poisson=nu, flat_contact="edges")["V_heading_over_c"]
    centre = slither_reference(amplitude=amp, poisson=nu)["V_heading_over_c"] if nu == 0 else ref
    eq = eq_speed(amplitude=amp, n_waves=2.0, poisson=nu, length=2.0, height=0.05, period=4.0) / 0.25
    return dict(amplitude=amp, poisson=nu, default=speed(amp, nu), converged=speed(amp, nu, **CONVERGED),
                rigid_foot=speed(amp, nu, foot_roll_sink=None), reference=ref, reference_centre=centre, eq=eq)


def validate_row(case: tuple[float, float], r: dict[str, Any]) -> str:
    ref, eq, v = r["reference"], r["eq"], r["default"]
    ok = abs(v - ref) <= max(0.15 * abs(ref), 0.02)
    ratio = f"{eq / ref:.2f}" if eq else "-"
    return (f"| {r['amplitude']:g} | {r['poisson']:+g} | {v:+.4f} | {r['converged']:+.4f} | {ref:+.4f} "
            f"| {r['reference_centre']:+.4f} | {eq:+.4f} | {ratio} | {'yes' if ok else '**no**'} "
            f"| {r['rigid_foot']:+.4f} |")


def sink_row(sink: float | None, speeds: list[float]) -> str:
    label = "rigid foot" if sink is None else f"{sink:g}" + (" (default)" if sink == 2e-5 else "")
    return f"| {label} | " + " | ".join(f"{v:+.4f}" for v in speeds) + " |"


def cases(args: argparse.Namespace) -> list[Table]:
    amplitudes = (0.2,) if args.quick else (0.05, 0.1, 0.2)
    validation = Table(
        head=["| Tmax | nu | MuJoCo default | MuJoCo converged | reference | reference, centre line | Eq (1)/(2) "
              "| Eq / reference | default within max(15 %, 0.02 c) | rigid foot (no roll hinge) |",
              "|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|"],
        cases=list(itertools.product(amplitudes, POISSON)),
        run=validate,
        row=validate_row,
        record=lambda case, r: r,
    )
    sensitivity = Table(
        head=["Sensitivity to the roll hinge's compliance (Tmax = 0.2, default solver settings, V / c):", "",
              "| foot_roll_sink (m) | nu = -0.3 | nu = 0 | nu = +0.3 |", "|---:|---:|---:|---:|"],
        cases=SINKS,
        run=lambda sink: [speed(0.2, nu, foot_roll_sink=sink) for nu in POISSON],
        row=sink_row,
        record=lambda sink, vs: {"foot_roll_sink": sink, "V_over_c": dict(zip(map(str, POISSON), vs))},
    )
    return [validation, sensitivity]


STUDY = Study(
    name="slither-validate",
    measures="Slither's V/c in MuJoCo (default, converged, rigid foot) against the quasi-static reference and Eq (1).",
    writes="results/slither_validation.md (+ .json)",
    out="results/slither_validation.md",
    title=lambda args: [
        "# Slither: MuJoCo against the quasi-static reference (V / c along the mean heading)",
        "",
        "Default: N = 20, dt = 1 ms, CG at most 20 iterations; converged: Newton, up to 20 iterations.  Two waves,",
        "L = 2 m, h = d = 0.05 m, P = 4 s, mu = 0.3, 3 periods (1 settling).  Reference: `references/slither.py`",
        "(both edges equally loaded at nu = 0).",
        "",
    ],
    parts={"cases": cases},
    arguments=lambda ap: ap.add_argument("--quick", action="store_true", help="Tmax = 0.2 only"),
    doc=__doc__,
)
