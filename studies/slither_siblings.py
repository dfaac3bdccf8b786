"""Slither's siblings in MuJoCo against the quasi-static reference: turning (Fig 6c), spinning (Fig 6d-e) and the
damaged beam (Fig 12).

Every MuJoCo row is the mode's paper gait at its registered numerics, measured after the settling cycle: the steady
turn rate (rad per cycle, + = counter-clockwise), the turn radius (m: centre-of-mass path per radian of heading,
both sampled once per cycle), the speed along the mean heading over the wave speed c = L / (n P), the centre-of-mass
drift per cycle over L, and for a damaged beam the speed kept (damaged / intact).  The reference is
:func:`beamloco.references.slither.slither_reference` (prescribed shape with its axial strain, Poisson contact edge,
Coulomb friction, force and torque balance), which shares nothing with MuJoCo but the actuation patterns.

Parts (``--part``, repeatable; default all):

* ``turn``: SlitherTurn at alpha = 1/4, 1/2, 3/4 (T_max = 0.4); the same curvature without the axial strain (a
  symmetric wave of amplitude (1 + alpha) T_max / 2: what the extension adds); the constraint solve converged; the
  period P = 2 / 4 / 8 / 16 s (the paper gives none), with and without the feet's roll hinges; the reference with
  the foot springs' load sharing.  The
  shape clearance column says where the prescribed shape crosses itself (< 0), where the reference (no
  self-contact) does not apply.
* ``spin``: Spin at alpha = 0, 1/3, 2/3, 1 (T_max = 0.3) and widths d = 0.025 / 0.05 / 0.1 m (h = 0.05 m) at the
  same strain and at the same curvature: the paper's claim that a smaller alpha or a wider beam spins faster; the
  period, with and without the feet's roll hinges; the reference's mirror-image reading of the pattern (wave
  reversed, faces kept), which cannot spin.
* ``roll``: the feet's roll hinges (damping ratio 1 and 10, rigid feet) against the period, for Spin, SlitherTurn
  and Slither at nu = -0.3, 0, +0.3.
* ``damage``: SlitherDamaged (Slither at N = 40) with a damaged stretch of 0.1 / 0.2 / 0.3 L at the tail, the
  middle and the head.
* ``stiffened``: the same stretches held rigid (SlitherStiffened's kind of malfunction).

    beamloco study slither-siblings                 # all parts, ~10 min on one core
    beamloco study slither-siblings --part damage --cycles 3
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from typing import Any

import numpy as np

from beamloco.envs.modes import MODES, make_spec
from beamloco.references.slither import body_shape, slither_reference, spec_reference
from beamloco.envs.runner import run_paper_gait
from beamloco.studies.harness import Case, Study, Table, fmt

PLACES = {"tail": lambda f: (0.0, f), "middle": lambda f: (0.5 - f / 2, 0.5 + f / 2), "head": lambda f: (1.0 - f, 1.0)}
"""Where a damaged stretch of length f (fraction of L) sits."""


def _f(x: float, spec: str = "+.3f") -> str:
    return fmt(x, spec)


def mujoco_row(mode: str, cycles: float, **overrides: Any) -> dict[str, Any]:
    """The steady measurements of one paper-gait run."""
    r = run_paper_gait(mode, cycles=cycles, **overrides)
    spec = r.spec
    c = spec.length / spec.pattern.n_waves / spec.period
    steps_per_cycle = int(round(spec.period / spec.control_dt))
    steady_cycles = max(r.metrics["steady_cycles"], 1e-12)  # the runner's settling (shortened in a short run)
    settle = int(round((r.metrics["cycles"] - r.metrics["steady_cycles"]) * steps_per_cycle))
    xy = r.trajectory[settle::steps_per_cycle, :2]
    path = float(np.sum(np.linalg.norm(np.diff(xy, axis=0), axis=1)))
    turned = r.metrics["steady_turn_rate"] * steady_cycles
    row = {
        "turn_rate": r.metrics["steady_turn_rate"],
        "turn_radius": path / abs(turned) if turned != 0.0 else math.inf,
        "V_over_c": r.metrics["speed_heading"] / c,
        "drift": r.metrics["drift"],
        "real_time_factor": r.real_time_factor,
        "warnings": r.warnings,
    }
    if "speed_kept" in r.metrics:
        row["speed_kept"] = r.metrics["speed_kept"]
    return row


def reference_row(mode: str, load: str = "uniform", flat_contact: str = "centre", **overrides: Any) -> dict[str, Any]:
    """The quasi-static reference of the spec ``mode`` with ``overrides`` (``load="winkler"``: weight shared by foot
    springs of the MuJoCo model's static sink, see :mod:`beamloco.references.slither`; ``flat_contact="edges"``: both
    edges loaded at nu = 0, as the MuJoCo feet)."""
    return spec_reference(make_spec(mode, **overrides), load=load, flat_contact=flat_contact)


def self_clearance(mode: str, n_t: int = 40, **overrides: Any) -> float:
    """Smallest distance (m) between the prescribed centre lines of two parts of the beam more than 3 widths apart
    along it, over one period, minus the width: < 0 means the prescribed shape crosses itself, which the reference
    (no self-contact) allows and MuJoCo's body (self-contact) does not."""

    spec = make_spec(mode, **overrides)
    worst = math.inf
    for t_bar in np.arange(n_t) / n_t:
        sh = body_shape(spec.pattern, t_bar, poisson=spec.poisson, length=spec.length, height=spec.height,
                        width=spec.width, period=spec.period, n_s=201, disabled=spec.disabled or None)
        r, s = sh.r.T, sh.s
        dist = np.linalg.norm(r[:, None] - r[None], axis=-1)
        far = np.abs(s[:, None] - s[None]) > 3 * spec.width
        worst = min(worst, float(dist[far].min()))
    return worst - spec.width


def turn_cases() -> list[Case]:
    cases = [Case(f"alpha = {a:g}", dict(alpha=a)) for a in (0.25, 0.5, 0.75)]
    base = MODES["SlitherTurn"].pattern
    for a in (0.25, 0.5, 0.75):  # the same curvature amplitude (1 + alpha) T / d as a symmetric wave: no extension
        cases.append(Case(f"alpha = {a:g} bend only (no axial strain)",
                          dict(alpha=1.0, amplitude=(1 + a) * base.amplitude / 2, dofs=("yaw",))))
    cases.append(Case("alpha = 0.5, Newton (converged solve)", dict(solver="Newton")))
    cases += [Case(f"alpha = 0.5, P = {period:g} s", dict(period=period)) for period in (2.0, 8.0, 16.0)]
    cases += [Case(f"alpha = 0.5, P = {p:g} s, rigid feet (no roll hinge)", dict(period=p, foot_roll_sink=None))
              for p in (4.0, 16.0)]
    cases.append(Case("alpha = 0.5, Winkler-loaded reference", dict()))
    return cases


def turn(case: Case, cycles: float) -> dict[str, Any]:
    """SlitherTurn in MuJoCo and in the reference (Winkler-loaded where the case says so), the shape's clearance."""
    over = case.settings
    m = mujoco_row("SlitherTurn", cycles, **over)
    ref = reference_row("SlitherTurn", **over, **({"load": "winkler"} if "Winkler" in case.label else {}))
    return dict(mujoco=m, self_clearance=self_clearance("SlitherTurn", **over), reference={k: ref[k] for k in
                ("turn_rate", "turn_radius", "V_heading_over_c", "drift_per_cycle_over_L")})


def turn_row(case: Case, r: dict[str, Any]) -> str:
    m, ref = r["mujoco"], r["reference"]
    ok = abs(m["turn_rate"] - ref["turn_rate"]) <= max(0.2 * abs(ref["turn_rate"]), 0.02)
    ratio = m["turn_rate"] / ref["turn_rate"] if ref["turn_rate"] != 0 else math.nan
    return (f"| {case.label} | {_f(m['turn_rate'])} | {_f(ref['turn_rate'])} | {_f(ratio, '.2f')} | "
            f"{'yes' if ok else 'NO'} | {_f(m['turn_radius'], '.3f')} | {_f(ref['turn_radius'], '.3f')} "
            f"| {_f(m['V_over_c'])} | {_f(ref['V_heading_over_c'])} | {r['self_clearance']:+.3f} "
            f"| {m['real_time_factor']:.1f}x |")


def part_turn(args: argparse.Namespace) -> Table:
    return Table(
        head=["## Turning (SlitherTurn, Fig 6c): T_max = 0.4, two waves", "",
              "| case | MuJoCo turn rate (rad/cycle) | reference | MuJoCo / reference | within max(20 %, 0.02 rad) "
              "| MuJoCo radius (m) | reference radius (m) | MuJoCo V/c | reference V/c | shape clearance (m) | real "
              "time |", "|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|"],
        cases=turn_cases(),
        run=lambda case: turn(case, args.cycles),
        row=turn_row,
    )


def spin_cases() -> list[Case]:
    cases = [Case(f"alpha = {a:.3g}", dict(alpha=a)) for a in (0.0, 1 / 3, 2 / 3, 1.0)]
    cases += [Case(f"alpha = 1/3, d = {w:g} m (T_max 0.3)", dict(width=w)) for w in (0.025, 0.1)]
    # the same curvature (1 + alpha) T / d on a wider or narrower beam: T_max scaled with d
    cases += [Case(f"alpha = 1/3, d = {w:g} m (T_max {0.3 * w / 0.05:g}, same curvature)",
                   dict(width=w, amplitude=0.3 * w / 0.05)) for w in (0.025, 0.1)]
    cases += [Case(f"alpha = 1/3, P = {p:g} s", dict(period=p)) for p in (2.0, 8.0, 16.0)]
    cases += [Case(f"alpha = 1/3, P = {p:g} s, rigid feet (no roll hinge)", dict(period=p, foot_roll_sink=None))
              for p in (4.0, 16.0)]
    return cases


def spin(case: Case, cycles: float) -> dict[str, Any]:
    ref = reference_row("Spin", **case.settings)
    return dict(mujoco=mujoco_row("Spin", cycles, **case.settings),
                reference={k: ref[k] for k in ("turn_rate", "drift_per_cycle_over_L")})


def spin_row(case: Case, r: dict[str, Any]) -> str:
    m, ref = r["mujoco"], r["reference"]
    ratio = m["turn_rate"] / ref["turn_rate"] if ref["turn_rate"] != 0 else math.nan
    return (f"| {case.label} | {_f(m['turn_rate'])} | {_f(ref['turn_rate'])} | {_f(ratio, '.2f')} | "
            f"{m['drift']:.4f} | {ref['drift_per_cycle_over_L']:.4f} | {m['real_time_factor']:.1f}x |")


def mirrored_reading(done: list[tuple[Case, Any]]) -> list[str]:
    """The reference with the other reading of Fig 6d (the tail half's field mirrored): no spin."""
    spec = MODES["Spin"]
    mirror = slither_reference(pattern=MirroredHalves(spec.pattern), poisson=spec.poisson, length=spec.length,
                               height=spec.height, width=spec.width, period=spec.period)
    return ["", f"Reference with the other reading of 'the strain field for the right half is reversed' (the tail "
            f"half's field mirrored about the middle: wave reversed, faces kept): turn rate "
            f"{mirror['turn_rate']:+.2e} rad per cycle, drift {mirror['drift_per_cycle_over_L']:.2e} L per cycle "
            "(no spin: the mirror image cancels the halves' turning moments)."]


def part_spin(args: argparse.Namespace) -> Table:
    return Table(
        head=["## Spinning (Spin, Fig 6d-e): T_max = 0.3, opposite waves on the two halves", "",
              "| case | MuJoCo turn rate (rad/cycle) | reference | MuJoCo / reference | MuJoCo drift (L/cycle) "
              "| reference drift | real time |", "|---|---:|---:|---:|---:|---:|---:|"],
        cases=spin_cases(),
        run=lambda case: spin(case, args.cycles),
        row=spin_row,
        tail=mirrored_reading,
    )


class MirroredHalves:
    """The head half of ``wave`` mirrored about the middle instead of turned: ``strains(s) = strains_tail(1 - s)``
    for ``s >= 1/2``, lateral faces kept (the reading of Fig 6d that cannot spin)."""

    def __init__(self, wave: Any) -> None:
        self.wave = dataclasses.replace(wave, opposed=False)

    def _map(self, s_bar: np.ndarray) -> np.ndarray:
        s_bar = np.asarray(s_bar, dtype=float).ravel()
        return np.where(s_bar >= 0.5, 1.0 - s_bar, s_bar)

    def __call__(self, s_bar: np.ndarray, t_bar: float) -> np.ndarray:
        return self.wave(self._map(s_bar), t_bar)

    def rate(self, s_bar: np.ndarray, t_bar: float) -> np.ndarray:
        return self.wave.rate(self._map(s_bar), t_bar)


def damage_cases(field: str = "disabled") -> list[Case]:
    """The intact beam, then a stretch of 0.1 / 0.2 / 0.3 L at each place, as ``field`` (``disabled``: unexcited;
    ``stiffened``: held rigid and unexcited)."""
    cases = [Case("0 (intact) | - | -", {field: ()})]
    for frac in (0.1, 0.2, 0.3):
        for place, where in PLACES.items():
            stretch = tuple(round(x, 6) for x in where(frac))
            cases.append(Case(f"{frac:g} L | {place} | {stretch[0]:g}-{stretch[1]:g}", {field: stretch}))
    return cases


def damage(case: Case, cycles: float, intact: dict[str, Any]) -> dict[str, Any]:
    """SlitherDamaged with the case's stretch (unexcited, or held rigid) in MuJoCo and the reference's speed kept
    (``intact``: the intact reference, measured once).  The reference takes a damaged stretch straight, which is
    the stiffened stretch exactly, and the unexcited one where the waves beside it do not bend it."""
    field, stretch = next(iter(case.settings.items()))
    if not intact:
        intact.update(reference_row("SlitherDamaged", disabled=()))
    m = mujoco_row("SlitherDamaged", cycles, **{"disabled": (), field: stretch})
    if not stretch:
        return dict(mujoco=m, reference_kept=1.0, reference_V_over_c=intact["V_heading_over_c"])
    return dict(mujoco=m, reference_kept=reference_row("SlitherDamaged", disabled=stretch)["V_heading"]
                / intact["V_heading"])


def damage_row(case: Case, r: dict[str, Any]) -> str:
    m = r["mujoco"]
    stretch = next(iter(case.settings.values()))
    kept = "1" if not stretch else f"{m['speed_kept']:.3f}"
    kept_ref = "1" if not stretch else f"{r['reference_kept']:.3f}"
    return f"| {case.label} | {kept} | {kept_ref} | {_f(m['V_over_c'])} | {_f(m['turn_rate'])} |"


def _damage_table(args: argparse.Namespace, field: str) -> Table:
    intact: dict[str, Any] = {}
    what = ("a stretch that has lost its excitation (`disabled`)" if field == "disabled" else
            "a stretch that has lost its flexibility (`stiffened`: its joints held rigid, unexcited)")
    title = "Damaged beam (Fig 12)" if field == "disabled" else "Stiffened beam (Sec 4)"
    return Table(
        head=[f"## {title}: Slither (at SlitherDamaged's N = 40) with {what}", "",
              "Speed kept = speed along the mean heading, damaged / intact (MuJoCo: the intact twin at the same "
              "settings).", "",
              "| length | place | stretch (s/L) | MuJoCo speed kept | reference speed kept | MuJoCo V/c "
              "| MuJoCo turn rate (rad/cycle) |", "|---:|---|---|---:|---:|---:|---:|"],
        cases=damage_cases(field),
        run=lambda case: damage(case, args.cycles, intact),
        row=damage_row,
    )


def part_damage(args: argparse.Namespace) -> Table:
    return _damage_table(args, "disabled")


def part_stiffened(args: argparse.Namespace) -> Table:
    return _damage_table(args, "stiffened")


ROLL_FEET = ({"foot_roll_damping": 1.0}, {"foot_roll_damping": 10.0}, {"foot_roll_sink": None})
"""The feet of the ``roll`` part's columns: damping ratio 1 (default) and 10, rigid (no roll hinge)."""


def roll_cases() -> list[Case]:
    cases = [Case(f"{mode} | turn rate (rad/cycle)", {"mode": mode, "key": "turn_rate"})
             for mode in ("Spin", "SlitherTurn")]
    cases += [Case(f"Slither | V/c at nu = {nu:+g}", {"mode": "Slither", "key": "V_over_c", "poisson": nu})
              for nu in (-0.3, 0.0, 0.3)]
    return cases


def roll(case: Case, cycles: float) -> dict[str, Any]:
    """One mode's measurement at each of :data:`ROLL_FEET` x P = 4 and 16 s, and the reference's."""
    over = dict(case.settings)
    mode, key = over.pop("mode"), over.pop("key")
    values = [mujoco_row(mode, min(cycles, 3.0), period=period, **feet, **over)[key]
              for feet in ROLL_FEET for period in (4.0, 16.0)]
    ref = reference_row(mode, flat_contact="edges", **over) if mode == "Slither" else reference_row(mode, **over)
    return dict(mode=mode, metric=key, overrides=over, values=values,
                reference=ref["turn_rate"] if key == "turn_rate" else ref["V_heading_over_c"])


def part_roll(args: argparse.Namespace) -> Table:
    """The feet's roll hinges against the period: damping ratio 1 (default) and 10, P = 4 and 16 s."""
    return Table(
        head=["## The feet's roll hinges: rate dependence", "",
              "Quasi-static physics makes the motion per cycle independent of the period; MuJoCo's depends on it "
              "through the roll hinges' damping ratio (`foot_roll_damping`; rigid feet: `foot_roll_sink=None`).", "",
              "| case | measured | damping 1, P = 4 s | damping 1, P = 16 s | damping 10, P = 4 s | damping 10, P = "
              "16 s | rigid feet, P = 4 s | rigid feet, P = 16 s | reference |",
              "|---|---|---:|---:|---:|---:|---:|---:|---:|"],
        cases=roll_cases(),
        run=lambda case: roll(case, args.cycles),
        row=lambda case, r: (f"| {case.label} | " + " | ".join(_f(v) for v in r["values"])
                             + f" | {_f(r['reference'])} |"),
        record=lambda case, r: r,
    )


STUDY = Study(
    name="slither-siblings",
    measures="SlitherTurn, Spin and SlitherDamaged in MuJoCo against the quasi-static reference; the feet's roll "
    "hinges.",
    writes="results/slither_siblings.md (+ .json)",
    out="results/slither_siblings.md",
    title=lambda args: [
        "# Slither's siblings: MuJoCo against the quasi-static reference",
        "",
        f"Paper gaits at the registered numerics, {args.cycles:g} periods per run, the first discarded; reference: "
        "`beamloco.references.slither.slither_reference`.  + turn rate = counter-clockwise seen from above.",
        "",
    ],
    parts={"turn": part_turn, "spin": part_spin, "damage": part_damage, "stiffened": part_stiffened,
           "roll": part_roll},
    cycles=5.0,
    doc=__doc__,
)
