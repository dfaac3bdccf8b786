"""Section 4 of the paper: the modes on terrain -- uneven ground, an obstacle to go over (a
:class:`~beamloco.envs.modes.config.TerrainConfig` on a ground mode's floor; any ground mode takes one as an
override, e.g. ``gymnasium.make("beamloco/Crawl-v0", block_height=0.05)``)."""

from __future__ import annotations

import dataclasses
import math

from beamloco.envs.modes.config import BenchMode, TerrainConfig
from beamloco.envs.modes.spec import MODES, Check, add, add_bench

ROUGH_RMS = 0.025
"""RMS height (m) of SlitherRough's ground: half the section height h = 0.05 m (the issue's "of order h").  The paper
gives no terrain; half of h is ground the beam's side, h high, still overtops, so the question is whether the
Poisson-edge mechanism survives bumps larger than the edges' offsets (up to 1.5 mm), not whether the beam is walled
in.  How the speed kept falls with the RMS: ``beamloco study terrain-rough`` (docs/modes/terrain.md)."""
ROUGH_CORRELATION = 0.2
"""Correlation length (m) of SlitherRough's ground: two segment lengths at N = 20 (ds = 0.1 m), a fifth of the wave's
length (L / 2 = 1 m): bumps the wave rides over segment by segment, wide enough for MuJoCo's height-field collision
(features large against the geoms that touch them), with RMS slopes of about sqrt(2) RMS / l = 10 degrees."""
ROUGH_EXTENT = 12.0
"""Side (m) of SlitherRough's square of uneven ground: the beam (2 m) slithers ~3 m in its 5 cycles, so it stays on
the bumps, clear of the border's taper."""

add(
    dataclasses.replace(
        MODES["Slither"],
        name="SlitherRough",
        figure="Sec 4",
        description="slithering over uneven ground (a Gaussian random height field, RMS h / 2)",
        terrain=TerrainConfig(rough_rms=ROUGH_RMS, rough_correlation=ROUGH_CORRELATION, rough_extent=ROUGH_EXTENT),
        checks=(
            Check("max_roll", "<", math.pi / 2, paper="slithering ... on uneven terrain (Sec 4): the beam rides the "
                  "bumps on its underside, never tipping onto its side (|roll| < pi / 2)"),
            Check("speed_kept_rough", ">", 0.5, figure=True,
                  paper="the modes \"may overcome moderately uneven terrains\" (Sec 4): here, slithering on keeps at "
                  "least half its flat-floor speed along its heading",
                  reason="the Poisson-edge mechanism rests on edge offsets of up to 1.5 mm, which bumps of every RMS "
                  "tried (2.5-50 mm) swamp: the beam stalls, on some grounds moving backward",
                  evidence="docs/modes/terrain.md#slithering-on-uneven-ground; beamloco study terrain --part rough"),
        ),
        paper_result="the modes \"may overcome moderately uneven terrains\"; slithering on uneven terrain",
        notes="Slither (Fig 2 / 6b) on uneven ground: a Gaussian random surface of RMS height h / 2 and correlation "
        "length 0.2 m (ROUGH_RMS, ROUGH_CORRELATION in envs/modes/sec4.py: why these), seeded (rough_seed), on the "
        "floor.  Every run is measured beside its flat-floor twin at the same settings: speed_kept_rough is its "
        "speed along the heading over the twin's.  The speed kept against the RMS height (0 = flat): beamloco study "
        "terrain-rough.",
    )
)

JUMP_BLOCK_HEIGHT = 0.1
"""Height (m) of JumpObstacle's block: two section heights (2 h), above the issue's "at least h"."""
JUMP_BLOCK_DISTANCE = -0.1
"""Distance (m) from JumpBackward's tail to the block behind it (negative: behind the tail, the way it jumps).  The
paper gives none.  The landing is the jump's least converged quantity, so the block is placed on every resolution's
landing, not the default's alone: the farthest, in 0.05 m steps, that the first jump clears without touching on
every rung of N = 80-160 x dt = 0.25-1 ms (0.15 m is touched at dt = 0.5 ms; beamloco study default-spread
--modes JumpObstacle, and the grid in docs/modes/terrain.md)."""

add(
    dataclasses.replace(
        MODES["JumpBackward"],
        name="JumpObstacle",
        figure="Sec 4",
        description="jumping backward over a block 2h high behind the tail, clearing it in flight",
        terrain=TerrainConfig(block_height=JUMP_BLOCK_HEIGHT, block_distance=JUMP_BLOCK_DISTANCE, block_depth=0.1),
        checks=(
            Check("airborne_time", ">", 0.0, paper="leaves the ground"),
            Check("past_obstacle", ">", 0.0, paper="jumps over the obstacle (Sec 4): the whole beam ends beyond it"),
            Check("obstacle_contact_time", "<", 1e-9, paper="over it in flight: never touches the block"),
        ),
        paper_result="the modes may \"jump ... over an obstacle\" (Sec 4)",
        notes="JumpBackward (Fig 3f-g) with a block 2 h = 0.1 m high and 0.1 m deep 0.1 m behind its tail (the way "
        "it jumps).  Its first jump carries the whole beam over the block without touching it and lands beyond it; "
        "past_obstacle is how far its rearmost segment (the head, which leads the backward jump) ends past the "
        "block's far face.",
    )
)

RISE_BLOCK_HEIGHT = 0.05
"""Height (m) of RiseObstacle's block: one section height h, the issue's lowest."""

add(
    dataclasses.replace(
        MODES["Rise"],
        name="RiseObstacle",
        figure="Sec 4",
        description="rising toward a block h high ahead of the head: the head rises onto it",
        terrain=TerrainConfig(block_height=RISE_BLOCK_HEIGHT, block_distance=0.25, block_depth=0.2),
        episode_cycles=4.0,
        checks=(
            Check("max_head_height", ">", 1.5 * 0.05, paper="the head rises off the ground on unbending"),
            Check("obstacle_contact_time", ">", 0.0, paper="reaches the obstacle"),
            Check("past_obstacle", ">", 0.0, figure=True,
                  paper="\"may easily crawl over an obstacle\" (Sec 3.1.1): the whole beam ends beyond the block",
                  reason="the head rises onto the block, but the unbent beam then lies across it, and each further "
                  "bend and unbend rocks it there, forward and back, instead of carrying its tail over",
                  evidence="docs/modes/terrain.md#rise-over-a-block"),
        ),
        paper_result="rising \"may easily crawl over an obstacle\" (Sec 3.1.1; envisioned, not shown)",
        notes="Rise (Fig 3a-c) with a block h = 0.05 m high, 0.2 m deep, 0.25 m ahead of the head.  The paper "
        "envisions the crossing and shows none, so it is measured and shown (confirmed / not confirmed), not a "
        "pass condition; the mode passes on what the paper shows of rising (the head rises) and on reaching the "
        "block.",
    )
)

CREVICE_CLEARANCE = 0.1
"""Clearance (m) of SquirmCrevice's and CreepCrevice's crevice, the same for both and for Crawl measured in it: two
section heights (2 h).  Chosen from the gaits' own heights, not from an outcome: the squirming beam stays flat (h
high), the creeping bump's top rises to its centre line's rise (``references.square.bump_rise``) plus h / 2, the
crawl's arch to that of an arc of pi, L / pi, plus h / 2; 2 h lies between (tests/test_sec4_modes.py checks
MuJoCo's heights against both).  How the passage depends on it: ``beamloco study terrain --part crevice``."""

add(
    dataclasses.replace(
        MODES["Squirm"],
        name="SquirmCrevice",
        figure="Sec 4",
        description="squirming through a crevice 2h high and 0.3 m long: the head comes out beyond it",
        terrain=TerrainConfig(crevice_clearance=CREVICE_CLEARANCE, crevice_distance=0.05, crevice_length=0.3,
                              crevice_width=0.5),
        episode_cycles=6.0,
        checks=(
            Check("displacement", ">", 0.0, paper="nu = -0.3: moves in the direction of the travelling wave"),
            Check("through_obstacle", ">", 0.0, paper="\"squirm through a small hole\", \"creeping or squirming "
                  "through a small hole or crevice\" (Sec 4, conclusions): the head comes out beyond the crevice"),
        ),
        paper_result="the beam may \"squirm through a small hole\" (Sec 4; envisioned, not shown)",
        notes="Squirm (Fig 9c-d) toward a crevice: a ceiling 2 h = 0.1 m over the floor (CREVICE_CLEARANCE in "
        "envs/modes/sec4.py: why), 0.3 m long, its mouth 0.05 m ahead of the head, open at both ends.  The flat "
        "squirming beam goes under it untouched; through_obstacle is how far its head ends beyond the far end "
        "(the whole beam needs about ten cycles to clear it; past_obstacle says how far it has to go).  Crawl in "
        "the same crevice: beamloco study terrain --part crevice.",
    )
)

add(
    dataclasses.replace(
        MODES["Creep"],
        name="CreepCrevice",
        figure="Sec 4",
        description="creeping underneath an obstacle 2h over the floor: the head comes out beyond it",
        terrain=TerrainConfig(crevice_clearance=CREVICE_CLEARANCE, crevice_distance=0.02, crevice_length=0.05,
                              crevice_width=0.5),
        episode_cycles=8.0,
        checks=(
            Check("displacement", ">", 0.0, paper="worm-like creeping (forward)"),
            Check("through_obstacle", ">", 0.0, paper="creeping \"is able to drive the soft robot underneath an "
                  "obstacle\" (Sec 3.2.4): the head comes out beyond it"),
        ),
        paper_result="creeping drives the beam \"underneath an obstacle\" (Sec 3.2.4; shown for [5], not here)",
        notes="Creep (Fig 9f-h) toward an obstacle it must pass under: a slab 2 h = 0.1 m over the floor "
        "(CREVICE_CLEARANCE in envs/modes/sec4.py), 0.05 m long, 0.02 m ahead of the head.  The creeping bump runs "
        "under it untouched; creeping is slow (about 0.015 m a cycle), so in 8 cycles the head comes out beyond the "
        "slab and the rest of the beam follows at that pace.  Crawl under the same slab: beamloco study terrain "
        "--part crevice.",
    )
)

WIRE_RADIUS = 0.01
"""Radius (m) of WireRoll's wire: PillarClimb's pillar radius, the thickness that beam's helix grips.  Round a thinner
wire the coil hangs loose and unwinds off; a little thicker still holds, thicker again it sags off half unwound, and
past that it does not fit round at any opening (``beamloco study terrain --part wire``)."""
WIRE_HEIGHT = 0.5
"""Height (m) of WireRoll's wire over the floor: the coil hanging from it (its ends up to 0.3 m below the axis while
it settles) stays clear of the floor."""

add(
    dataclasses.replace(
        MODES["PillarClimb"],
        name="WireRoll",
        figure="Sec 4",
        description="helix rolling round and along a horizontal wire, the beam coiled round it",
        structure=None,
        terrain=TerrainConfig(wire_radius=WIRE_RADIUS, wire_height=WIRE_HEIGHT, wire_length=4.0),
        # PillarClimb's helix with its wave running tail -> head: the pillar's direction (head -> tail) unwinds the
        # coil off a horizontal wire in its first cycles, where nothing (the floor, gravity along the axis) holds its
        # ends; run tail -> head the coil stays closed round the wire and rolls along it, against the wave, as the
        # pillar climb moves against its wave (beamloco study terrain --part wire)
        pattern=dataclasses.replace(MODES["PillarClimb"].pattern, direction=1),
        checks=(
            Check("axial_roll", "<", -2 * math.pi, paper="rolls round the wire: its sections turn about it (here "
                  "the right side over the left, the middle section more than a turn)"),
            Check("rise", ">", -0.05, paper="rolls \"around a wire\" (Sec 4): stays coiled on it -- the centre of "
                  "mass ends within 5 cm of its start height (an unwound coil falls to the floor, 0.5 m below)"),
            Check("displacement", "<", 0.0, paper="and along it (direction not given; here toward the tail, against "
                  "the wave, as PillarClimb climbs against its wave)"),
        ),
        paper_result="the helix may \"roll around a wire or a tree\" (Sec 4; envisioned, not shown)",
        notes="PillarClimb's beam (E = 1e7 Pa) and helix (T = 0.12, 3 waves, the head's 0.24), its wave reversed "
        "(tail -> head), coiled round a horizontal wire 10 mm in radius 0.5 m over the floor (WIRE_RADIUS, "
        "WIRE_HEIGHT in envs/modes/sec4.py: why), the wire's friction the beam's 0.3.  Start: the pattern's helix "
        "at t = 0 on the wire's axis, opened just enough to clear it (envs/helix.py coiled_start).  The coil hangs "
        "closed round the wire and screws along it toward its tail; with PillarClimb's wave direction, or round a "
        "wire of 2-4 mm, it unwinds and falls.",
    )
)


# --- benchmark choices (beamloco study speed-error, and the main table's error column) ------------------------------
add_bench(
    SlitherRough=BenchMode(
        metric="speed_kept_rough",
        note="steady speed along the heading over the flat-floor twin's (the paper figure)",
        unconverged="the beam stalls on the bumps and what is left of its speed is noise: the ratio scatters over "
        "seeds, N and dt, every value far under the paper's half",
        unconverged_evidence="docs/benchmarks.md#defaults-against-the-converged-rung; beamloco study default-spread --modes SlitherRough",
    ),
    SquirmCrevice=BenchMode(
        metric="through_obstacle",
        unit="m",
        note="how far the foremost segment ends past the crevice's far side",
        unconverged="the error is N's (halving the timestep hardly moves it): N = 40 squirms through slower than "
        "N = 80, which costs several times the default's time; the checks pass at every rung",
        unconverged_evidence="docs/benchmarks.md#defaults-against-the-converged-rung; beamloco study default-spread --modes SquirmCrevice",
    ),
    CreepCrevice=BenchMode(
        metric="through_obstacle",
        unit="m",
        note="how far the foremost segment ends past the crevice's far side",
        unconverged="the error is N's (halving the timestep moves it the other way, by less): N = 80 creeps into "
        "the crevice a little less far than N = 160, and the distance in is a small part of the creep; the "
        "checks pass at every rung",
        unconverged_evidence="docs/benchmarks.md#defaults-against-the-converged-rung; beamloco study default-spread --modes CreepCrevice",
    ),
    JumpObstacle=BenchMode(
        metric="past_obstacle",
        unit="m",
        note="how far the leading end lands past the block's far face (its first jump)",
        unconverged="where the first jump lands is its least converged quantity (JumpBackward's apex and landing "
        "are not monotone in the timestep), so how far past the block it lands moves several-fold between rungs; "
        "the block is placed where every rung clears it, so the checks pass at each",
        unconverged_evidence="docs/benchmarks.md#defaults-against-the-converged-rung; beamloco study default-spread --modes JumpObstacle",
    ),
)
