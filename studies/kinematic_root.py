"""The kinematic root: every mode's paper-gait result with the beam's tree rooted at its tail (the default) and in its
middle -- the same bodies, joints and forces in other coordinates.

MuJoCo's constraint solve takes a contact's acceleration as ``J a`` and leaves out ``J'(q, v) v`` (its manual,
"Computation": "its omission in the forward dynamics introduces a velocity-dependent bias for any constraint whose
Jacobian varies with configuration ... For contacts, the term remains omitted").  That term depends on the tree: from
the same state the two trees hand the solver the same ``A = J M^-1 J^T``, regularisation and reference acceleration
but unconstrained contact accelerations that differ by exactly the difference of their ``J'v``
(``tests/test_kinematic_root.py`` pins it).  A beam's contacts therefore carry a velocity-dependent bias that grows
with the chain from the root to the contact, and the resolution ladders (N, dt) cannot see it: they keep the root.
This study shows how far each mode's headline metric and verdicts move with the root, and what the shorter chains
of a middle root buy in speed (both runs of a mode side by side, under the same load).

    beamloco study kinematic-root [--modes Crawl,Creep] [--jobs 2] [--out results/kinematic_root.md]
"""

from __future__ import annotations

import argparse
from typing import Any

from beamloco.executor import run_tasks
from beamloco.envs.modes import MODES, make_spec
from beamloco.studies.harness import Study, Table, check_modes, checks_run, fmt

ROOTS = ("tail", "middle")
"""The two trees compared: ``ModeSpec.kinematic_root``."""
SKIPPED = {"SandSwim": "its DEM bed runs at ~0.07x real time: ask for it with --modes SandSwim"}
"""Modes left out of the default list, and why."""


def measure(name: str, root: str) -> dict[str, Any]:
    """One paper-gait run of the main table's length (seed 0) with the tree rooted at ``root``; a root the spec
    refuses is returned as ``{"refused": reason}``."""
    try:
        make_spec(name, kinematic_root=root)
    except ValueError as exc:
        return {"mode": name, "root": root, "refused": str(exc)}
    r = checks_run(name, {"kinematic_root": root}, 0)
    checks = r.pop("checks")
    return {**r, "root": root, "checks": {c["quantity"]: c["verdict"] for c in checks},
            "check_values": {c["quantity"]: c["value"] for c in checks}}


def both(name: str, jobs: int) -> dict[str, dict[str, Any]]:
    """Both roots of mode ``name``, in ``jobs`` processes (2: side by side, under the same load)."""
    tasks = [(name, root) for root in ROOTS]
    if jobs <= 1:
        return {root: measure(name, root) for _, root in tasks}
    out = {}
    for i, result in run_tasks(measure, tasks, jobs=min(jobs, len(tasks))):
        if isinstance(result, BaseException):
            raise result
        out[tasks[i][1]] = result
    return out


def row(name: str, r: dict[str, dict[str, Any]]) -> str:
    tail, mid = r["tail"], r["middle"]
    if "refused" in mid:
        reason = mid["refused"].split("this spec has ")[-1].split(",")[0]
        return (f"| {name} | `{tail['headline']}` | {fmt(tail['value'], '.4g')} | not built ({reason}) | - | - | - | "
                f"{tail['real_time_factor']:.3g}x / - | - |")
    a, b = tail["value"], mid["value"]
    diff = "-" if a in (None, 0) or b is None else f"{100.0 * (b - a) / abs(a):+.1f} %"
    moved = [q for q in tail["checks"] if tail["checks"][q] != mid["checks"].get(q)]
    shifts = [abs(mid["check_values"][q] - v) / abs(v) for q, v in tail["check_values"].items()
              if v is not None and v != 0 and mid["check_values"].get(q) is not None]
    largest = f"{100.0 * max(shifts):.1f} %" if shifts else "-"
    verdicts = ", ".join(f"`{q}` {tail['checks'][q]} -> {mid['checks'][q]}" for q in moved) or "-"
    speed = mid["real_time_factor"] / tail["real_time_factor"]
    return (f"| {name} | `{tail['headline']}` | {fmt(a, '.4g')} | {fmt(b, '.4g')} | {diff} | {largest} | {verdicts} | "
            f"{tail['real_time_factor']:.3g}x / {mid['real_time_factor']:.3g}x | {speed:.2f} |")


def part_roots(args: argparse.Namespace) -> Table:
    return Table(
        head=["| mode | headline metric | tail root | middle root | middle vs tail | largest move of a check's "
              "quantity | verdicts that move | real-time factor, tail / middle | speed-up |",
              "|---|---|---:|---:|---:|---:|---|---|---:|"],
        cases=list(args.modes),
        run=lambda name: both(name, args.jobs),
        row=row,
        record=lambda name, r: {"mode": name, **r},
    )


def _arguments(ap: argparse.ArgumentParser) -> None:
    default = [m for m in MODES if m not in SKIPPED]
    ap.add_argument("--modes", type=lambda s: [m for m in s.split(",") if m], default=default,
                    help="comma-separated modes (default: every mode but " + ", ".join(SKIPPED) + ")")
    ap.add_argument("--jobs", type=int, default=2,
                    help="processes per mode: 2 runs its two roots side by side, 1 one after the other "
                         "(default: %(default)s)")


def _title(args: argparse.Namespace) -> list[str]:
    check_modes("kinematic-root", args.modes)
    if args.jobs < 1:
        raise SystemExit(f"beamloco study kinematic-root: --jobs {args.jobs} must be at least 1")
    return ["# The kinematic root: tail against middle", "",
            "Each mode's paper-gait run (the main table's cycles, seed 0) with the beam's free joint on its tail "
            "segment (the default) and on its middle one (`kinematic_root='middle'`); the difference is MuJoCo's "
            "omitted contact term J'v, which depends on the tree. A mode whose spec cannot be rooted in the middle "
            "says why.", ""]


STUDY = Study(
    name="kinematic-root",
    measures="Every mode's headline and verdicts with the beam rooted at its tail and in its middle, and the speed.",
    writes="results/kinematic_root.md (+ .json)",
    out="results/kinematic_root.md",
    title=_title,
    parts={"roots": part_roots},
    arguments=_arguments,
    doc=__doc__,
)
