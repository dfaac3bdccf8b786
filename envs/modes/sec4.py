"""Section 4 of the paper: the modes on terrain -- uneven ground, an obstacle to go over (a
:class:`~beamloco.envs.modes.config.TerrainConfig` on a ground mode's floor; any ground mode takes one as an
override, e.g. ``gymnasium.make("beamloco/Crawl-v0", block_height=0.05)``)."""

from __future__ import annotations

import dataclasses
import math

from beamloco.envs.modes.config import TerrainConfig
from beamloco.envs.modes.spec import MODES, Check, add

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
JUMP_BLOCK_DISTANCE = -0.2
"""Distance (m) from JumpBackward's tail to the block behind it (negative: behind the tail, the way it jumps)."""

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
        notes="JumpBackward (Fig 3f-g) with a block 2 h = 0.1 m high and 0.1 m deep 0.2 m behind its tail (the way "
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
