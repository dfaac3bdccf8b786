"""Slither in MuJoCo against the independent quasi-static reference, the issue's nine cases.

For Tmax in {0.05, 0.1, 0.2} x nu in {-0.3, 0, +0.3} (two waves, L = 2 m, P = 4 s) it runs the paper gait for three
periods (one settling) at the default settings and at a converged constraint solve (Newton, up to 20 iterations),
and prints the speed along the mean heading as V / c (c = L / (n P)) beside the reference
(:func:`beamloco.references.slither.slither_reference`) and the paper's Eq (1)/(2).  At nu = 0 the MuJoCo beam touches
the ground with both edges of every segment, so the matching reference is ``flat_contact="edges"`` (both edges equally
loaded); the centre-line reference is printed beside it.  A last column repeats the default run with a rigid foot
(``foot_roll_sink=None``: no roll hinge), the model before the roll hinge came in.  A second table shows how the
speeds at Tmax = 0.2 depend on the roll hinge's compliance ``foot_roll_sink`` (a modelling choice: the edge's
movement under its segment's whole weight).

Writes ``results/slither_validation.md`` and prints it.  Usage::

    python scripts/slither_validate.py            # ~1.5 min on one core
    python scripts/slither_validate.py --quick    # Tmax = 0.2 only
"""

from __future__ import annotations

import argparse
import pathlib
import time

from beamloco.bench import write_report
from beamloco.references.slither import eq_speed, slither_reference
from beamloco.envs.runner import run_paper_gait

OUT = pathlib.Path(__file__).resolve().parents[1] / "results" / "slither_validation.md"
CYCLES = 3.0
CONVERGED = dict(solver="Newton", solver_iterations=20)


def speed(amplitude: float, poisson: float, **overrides) -> float:
    """MuJoCo's steady speed along the mean heading, V / c."""
    r = run_paper_gait("Slither", cycles=CYCLES, amplitude=amplitude, poisson=poisson, **overrides)
    if r.warnings:
        raise RuntimeError(f"Tmax={amplitude} nu={poisson} {overrides}: {r.warnings}")
    c = r.spec.length / r.spec.pattern.n_waves / r.spec.period
    return r.metrics["speed_heading"] / c


def main(argv: list[str] | None = None) -> str:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="Tmax = 0.2 only")
    args = ap.parse_args(argv)
    amplitudes = (0.2,) if args.quick else (0.05, 0.1, 0.2)
    rows = [
        "| Tmax | nu | MuJoCo default | MuJoCo converged | reference | reference, centre line | Eq (1)/(2) "
        "| Eq / reference | default within max(15 %, 0.02 c) | rigid foot (no roll hinge) |",
        "|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|",
    ]
    t0 = time.perf_counter()
    for amp in amplitudes:
        for nu in (-0.3, 0.0, 0.3):
            ref = slither_reference(amplitude=amp, poisson=nu, flat_contact="edges")["V_heading_over_c"]
            centre = slither_reference(amplitude=amp, poisson=nu)["V_heading_over_c"] if nu == 0 else ref
            eq = eq_speed(amplitude=amp, n_waves=2.0, poisson=nu, length=2.0, height=0.05, period=4.0) / 0.25
            v, v_conv, v_rigid = speed(amp, nu), speed(amp, nu, **CONVERGED), speed(amp, nu, foot_roll_sink=None)
            ok = abs(v - ref) <= max(0.15 * abs(ref), 0.02)
            ratio = f"{eq / ref:.2f}" if eq else "-"
            rows.append(
                f"| {amp:g} | {nu:+g} | {v:+.4f} | {v_conv:+.4f} | {ref:+.4f} | {centre:+.4f} | {eq:+.4f} | {ratio} "
                f"| {'yes' if ok else '**no**'} | {v_rigid:+.4f} |"
            )
            print(rows[-1], flush=True)
    sens = [
        "| foot_roll_sink (m) | nu = -0.3 | nu = 0 | nu = +0.3 |",
        "|---:|---:|---:|---:|",
    ]
    for sink in (5e-6, 2e-5, 5e-5, 2e-4, None):
        vs = [speed(0.2, nu, foot_roll_sink=sink) for nu in (-0.3, 0.0, 0.3)]
        label = "rigid foot" if sink is None else f"{sink:g}" + (" (default)" if sink == 2e-5 else "")
        sens.append(f"| {label} | " + " | ".join(f"{v:+.4f}" for v in vs) + " |")
        print(sens[-1], flush=True)
    text = "\n".join(
        [
            "# Slither: MuJoCo against the quasi-static reference (V / c along the mean heading)",
            "",
            "Default: N = 20, dt = 1 ms, CG at most 20 iterations; converged: Newton, up to 20 iterations.  Two waves,",
            "L = 2 m, h = d = 0.05 m, P = 4 s, mu = 0.3, 3 periods (1 settling).  Reference: `references/slither.py`",
            "(both edges equally loaded at nu = 0).",
            "",
            *rows,
            "",
            "Sensitivity to the roll hinge's compliance (Tmax = 0.2, default solver settings, V / c):",
            "",
            *sens,
            "",
            f"Produced by `python scripts/slither_validate.py` in {time.perf_counter() - t0:.0f} s.",
        ]
    )
    write_report(OUT, text)
    return text


if __name__ == "__main__":
    main()
