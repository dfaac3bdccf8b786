"""Terrain (the paper's Section 4): how a mode's progress depends on the ground it meets.

``--part rough``: a mode's speed along its heading on uneven ground against the RMS height of the bumps (0 = the
flat floor), each run beside its flat-floor twin (``speed_kept_rough``), over ground seeds.  ``--part block``: a
mode's paper gait toward a block, against the block's height and distance: whether the whole beam ends beyond it
(``past_obstacle`` > 0) and how long it touched it.  ``--part crevice``: a mode's paper gait toward a crevice (a
ceiling open at both ends) against its clearance (0 = no ceiling, the open floor): whether the head comes out beyond
it (``through_obstacle`` > 0), whether it touched the ceiling, how far it moved -- SquirmCrevice's and CreepCrevice's
crevices, and Crawl in SquirmCrevice's.  ``--part wire``: WireRoll's coil against the wire's radius and the wave's
direction (+1 tail -> head, WireRoll's; -1, PillarClimb's): whether it stays on the wire (centre of mass within 5 cm
of its start height), how far it rolls along it, and how many turns round it the beam keeps.

    beamloco study terrain [--part rough|block|crevice|wire] [--modes Slither] [--rms 0 0.0125 0.025 0.05] [--seeds 0 1]
                           [--heights 0.05 0.1] [--distances 0.1 0.25 0.5] [--clearances 0 0.075 0.1 0.2 0.4]
                           [--radii 0.004 0.01 0.014] [--directions 1 -1]
                           [--cycles C] [--out results/terrain.md]
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import math

import numpy as np

from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.modes import MODES
from beamloco.envs.modes.sec4 import ROUGH_CORRELATION, ROUGH_EXTENT
from beamloco.envs.runner import run_paper_gait
from beamloco.studies.harness import Study, Table

RMS = (0.0, 0.0125, 0.025, 0.05)
"""RMS heights (m) of the rough-ground sweep: flat, h / 4, h / 2 (SlitherRough's), h, at h = 0.05 m."""
SEEDS = (0, 1)
HEIGHTS = (0.05, 0.1)
"""Block heights (m): h and 2 h."""
DISTANCES = (0.1, 0.25, 0.5)
"""Block distances (m) from the leading end (signed by each mode's direction of travel)."""
CLEARANCES = (0.0, 0.075, 0.1, 0.2, 0.4)
"""Crevice clearances (m): none (the open floor), 1.5 h, 2 h (the modes'), 4 h, 8 h (above the crawl's arch)."""
RADII = (0.004, 0.01, 0.014)
"""Wire radii (m): a thin wire, WireRoll's (PillarClimb's pillar), the widest its helix fits round."""
DIRECTIONS = (1, -1)
"""Wave directions: WireRoll's (tail -> head) and PillarClimb's."""
CREVICE_FOR_OTHERS = dict(crevice_distance=0.05, crevice_length=0.3, crevice_width=0.5)
"""The crevice a mode without one of its own meets (SquirmCrevice's): mouth 0.05 m ahead, 0.3 m long, 0.5 m wide."""


def _cycles(name: str, args: argparse.Namespace) -> float:
    return args.cycles if args.cycles is not None else MODES[name].episode_cycles


def rough(case: tuple[str, float, int], args: argparse.Namespace) -> dict:
    """``case = (mode, rms, seed)``: the speed along the heading on that ground and on the flat floor."""
    name, rms, seed = case
    cycles = _cycles(name, args)
    if rms == 0:
        r = run_paper_gait(name, cycles=cycles)
        flat = r.metrics["speed_heading"]
        return dict(mode=name, rms=rms, seed=seed, speed=flat, flat=flat, kept=1.0, warnings=r.warnings,
                    rtf=r.real_time_factor)
    r = run_paper_gait(name, cycles=cycles, rough_rms=rms, rough_seed=seed, rough_correlation=ROUGH_CORRELATION,
                       rough_extent=ROUGH_EXTENT)
    m = r.metrics
    return dict(mode=name, rms=rms, seed=seed, speed=m["speed_heading"], flat=m["flat_speed_heading"],
                kept=m["speed_kept_rough"], warnings=r.warnings, rtf=r.real_time_factor)


def rough_row(case, r: dict) -> str:
    return (f"| {r['mode']} | {r['rms'] * 1000:g} | {r['seed']} | {r['speed']:+.4f} | {r['flat']:+.4f} "
            f"| {r['kept']:.3f} | {','.join(r['warnings']) or '-'} | {r['rtf']:.2f} |")


def rough_part(args: argparse.Namespace, modes: list[str]) -> Table:
    seeds = list(args.seeds)
    cases = [(m, rms, s) for m in modes for rms in args.rms for s in (seeds if rms > 0 else seeds[:1])]
    return Table(
        head=["| mode | RMS height (mm) | ground seed | speed along heading (m/s) | flat twin (m/s) | kept "
              "| warnings | real-time factor |", "|---|---|---|---|---|---|---|---|"],
        cases=cases, run=lambda case: rough(case, args), row=rough_row, record=lambda case, r: r,
    )


def block(case: tuple[str, float, float], args: argparse.Namespace) -> dict:
    """``case = (mode, height, distance)``: the mode's paper gait toward a block 0.1 m deep across its way."""
    name, height, distance = case
    spec = MODES[name]
    sign = -1.0 if spec.terrain is not None and spec.terrain.block_distance < 0 else 1.0
    r = run_paper_gait(name, cycles=_cycles(name, args), block_height=height, block_distance=sign * distance,
                       block_depth=0.1)
    m = r.metrics
    return dict(mode=name, height=height, distance=sign * distance, past=m["past_obstacle"],
                touch=m["obstacle_contact_time"], moved=m["total_displacement"], warnings=r.warnings,
                rtf=r.real_time_factor)


def block_row(case, r: dict) -> str:
    over = "yes" if r["past"] > 0 else "no"
    return (f"| {r['mode']} | {r['height'] * 1000:g} | {r['distance']:+g} | {over} | {r['past']:+.3f} "
            f"| {r['touch']:.2f} | {r['moved']:+.3f} | {','.join(r['warnings']) or '-'} | {r['rtf']:.2f} |")


def block_part(args: argparse.Namespace, modes: list[str]) -> Table:
    return Table(
        head=["| mode | block height (mm) | distance (m) | whole beam beyond | past far face (m) | touching (s) "
              "| total displacement (m) | warnings | real-time factor |", "|---|---|---|---|---|---|---|---|---|"],
        cases=list(itertools.product(modes, args.heights, args.distances)),
        run=lambda case: block(case, args), row=block_row, record=lambda case, r: r,
    )


def crevice(case: tuple[str, float], args: argparse.Namespace) -> dict:
    """``case = (mode, clearance)``: the mode's paper gait toward its crevice (or SquirmCrevice's) at that
    clearance; 0 = no ceiling (the mode on the open floor: nothing to pass)."""
    name, clearance = case
    spec = MODES[name]
    place = {} if spec.terrain is not None and spec.terrain.crevice_clearance is not None else CREVICE_FOR_OTHERS
    if clearance == 0:
        r = run_paper_gait(dataclasses.replace(spec, terrain=None), cycles=_cycles(name, args))
    else:
        r = run_paper_gait(name, cycles=_cycles(name, args), crevice_clearance=clearance, **place)
    m = r.metrics
    return dict(mode=name, clearance=clearance, through=m.get("through_obstacle", math.nan),
                past=m.get("past_obstacle", math.nan), touch=m.get("obstacle_contact_time", math.nan),
                moved=m["total_displacement"], warnings=r.warnings, rtf=r.real_time_factor)


def crevice_row(case, r: dict) -> str:
    if r["clearance"] == 0:
        return (f"| {r['mode']} | open floor | - | - | - | {r['moved']:+.3f} | {','.join(r['warnings']) or '-'} "
                f"| {r['rtf']:.2f} |")
    out = "yes" if r["through"] > 0 else "no"
    return (f"| {r['mode']} | {r['clearance'] * 1000:g} | {out} | {r['through']:+.3f} | {r['touch']:.2f} "
            f"| {r['moved']:+.3f} | {','.join(r['warnings']) or '-'} | {r['rtf']:.2f} |")


def crevice_part(args: argparse.Namespace, modes: list[str]) -> Table:
    return Table(
        head=["| mode | clearance (mm) | head out beyond | head past the far end (m) | touching the ceiling (s) "
              "| total displacement (m) | warnings | real-time factor |", "|---|---|---|---|---|---|---|---|"],
        cases=list(itertools.product(modes, args.clearances)),
        run=lambda case: crevice(case, args), row=crevice_row, record=lambda case, r: r,
    )


def turns_round_wire(env) -> float:
    """Turns (signed) the beam's centre line makes round the wire's axis, tail to head."""
    x = env.data.xpos[env.all_segment_bodies]
    a = np.unwrap(np.arctan2(x[:, 2] - env.mode.terrain.wire_height, x[:, 1]))
    return float((a[-1] - a[0]) / (2 * math.pi))


def wire(case: tuple[str, float, int], args: argparse.Namespace) -> dict:
    """``case = (mode, radius, direction)``: the coiled mode on a wire of that radius with the wave that way."""
    name, radius, direction = case
    spec = MODES[name]
    spec = dataclasses.replace(spec, pattern=dataclasses.replace(spec.pattern, direction=direction),
                               terrain=dataclasses.replace(spec.terrain, wire_radius=radius))
    try:
        env = BeamEnv(spec)
    except ValueError as e:  # the helix does not fit round a wire this thick
        return dict(mode=name, radius=radius, direction=direction, error=str(e).split(":")[0])
    obs, _ = env.reset(seed=0)
    act, start, z0, x0 = paper_gait(env), turns_round_wire(env), env.com()[2], env.com()[0]
    warnings: list[str] = []
    for _ in range(int(round(_cycles(name, args) * spec.period / spec.control_dt))):
        obs, _, _, truncated, info = env.step(act(obs))
        if truncated:
            warnings = list(info.get("physics_warning", ["truncated"]))
            break
    out = dict(mode=name, radius=radius, direction=direction, error=None, rise=float(env.com()[2] - z0),
               moved=float(env.com()[0] - x0), start=start, end=turns_round_wire(env), warnings=warnings)
    env.close()
    return out


def wire_row(case, r: dict) -> str:
    head = f"| {r['mode']} | {r['radius'] * 1000:g} | {r['direction']:+d} |"
    if r["error"]:
        return head + f" does not fit round ({r['error']}) | - | - | - | - |"
    on = "yes" if r["rise"] > -0.05 else "no (fell)"
    return head + (f" {on} | {r['rise']:+.3f} | {r['moved']:+.3f} | {r['start']:+.2f} -> {r['end']:+.2f} "
                   f"| {','.join(r['warnings']) or '-'} |")


def wire_part(args: argparse.Namespace, modes: list[str]) -> Table:
    return Table(
        head=["| mode | wire radius (mm) | wave direction | stays on | rise (m) | along the wire (m) "
              "| turns round it (start -> end) | warnings |", "|---|---|---|---|---|---|---|---|"],
        cases=list(itertools.product(modes, args.radii, args.directions)),
        run=lambda case: wire(case, args), row=wire_row, record=lambda case, r: r,
    )


def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--cycles", type=float, default=None, help="periods per run (default: each mode's episode)")
    ap.add_argument("--modes", nargs="*", default=None, help="modes (default: Slither for rough, RiseObstacle, "
                    "JumpObstacle and Crawl for block, SquirmCrevice, CreepCrevice and Crawl for crevice)")
    ap.add_argument("--rms", type=float, nargs="*", default=RMS, help="RMS heights (m) of the uneven ground")
    ap.add_argument("--seeds", type=int, nargs="*", default=SEEDS, help="ground seeds (rough_seed)")
    ap.add_argument("--heights", type=float, nargs="*", default=HEIGHTS, help="block heights (m)")
    ap.add_argument("--distances", type=float, nargs="*", default=DISTANCES,
                    help="block distances (m) ahead of the leading end")
    ap.add_argument("--clearances", type=float, nargs="*", default=CLEARANCES,
                    help="crevice clearances (m; 0 = no ceiling)")
    ap.add_argument("--radii", type=float, nargs="*", default=RADII, help="wire radii (m)")
    ap.add_argument("--directions", type=int, nargs="*", default=DIRECTIONS, choices=(1, -1),
                    help="wave directions (+1 tail -> head)")


def _check(args: argparse.Namespace, part: str) -> list[str]:
    modes = args.modes or {"rough": ["Slither"], "block": ["RiseObstacle", "JumpObstacle", "Crawl"],
                           "crevice": ["SquirmCrevice", "CreepCrevice", "Crawl"], "wire": ["WireRoll"]}[part]
    for name in modes:
        if name not in MODES or MODES[name].medium != "ground":
            raise SystemExit(f"--modes {name}: not a registered mode on the ground")
        if part == "wire" and not MODES[name].wire_coil:
            raise SystemExit(f"--modes {name}: not a mode coiled round a wire")
    if any(not math.isfinite(v) or v < 0 for v in (*args.rms, *args.heights, *args.distances, *args.clearances)):
        raise SystemExit("--rms, --heights, --distances and --clearances take finite values >= 0")
    if any(not math.isfinite(v) or v <= 0 for v in args.radii):
        raise SystemExit("--radii take finite values > 0")
    return modes


def _part(name: str):
    def make(args: argparse.Namespace) -> Table:
        modes = _check(args, name)
        return {"rough": rough_part, "block": block_part, "crevice": crevice_part, "wire": wire_part}[name](args, modes)
    return make


STUDY = Study(
    name="terrain",
    measures="Section 4's terrain: speed kept on uneven ground against its RMS height; crossing a block; passing "
    "through a crevice against its clearance; rolling on a wire against its radius.",
    writes="results/terrain.md (+ .json)",
    out="results/terrain.md",
    title=lambda args: [
        "# Terrain (Section 4): uneven ground, a block, a crevice on the way, a wire",
        "",
        "rough: the speed along the mean heading (steady state) on a Gaussian random ground of correlation length "
        f"{ROUGH_CORRELATION:g} m beside the flat-floor twin at the same settings (kept = their ratio). block: the "
        "paper gait toward a block 0.1 m deep; beyond = the rearmost segment ends past its far face. crevice: the "
        "paper gait toward a ceiling at the clearance; head out beyond = the foremost segment ends past its far end. "
        "wire: the coil round a horizontal wire; stays on = its centre of mass ends within 5 cm of its start height.",
        "",
    ],
    parts={"rough": _part("rough"), "block": _part("block"), "crevice": _part("crevice"), "wire": _part("wire")},
    arguments=_arguments,
    doc=__doc__,
)
