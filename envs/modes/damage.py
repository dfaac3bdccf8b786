"""Section 4 of the paper: tolerance to partial body malfunction (Fig 12) -- the slithering beam with a damaged
stretch that has lost its excitation (:attr:`ModeSpec.disabled`, which any mode accepts)."""

from __future__ import annotations

import dataclasses

from beamloco.envs.modes.sec2 import slither_checks
from beamloco.envs.modes.config import BenchMode
from beamloco.envs.modes.spec import MODES, Check, add, add_bench

DAMAGED_STRETCH = (0.0, 0.1)
"""Default damaged stretch of SlitherDamaged, s/L from the tail.  The paper gives neither place nor length.  A tenth
of the body, a round share that takes out more than one joint even at N = 20 (4 of the 39 actuated ones at the
default N = 40).  At the tail: the end an animal most often loses or injures (the earthworm of the paper's analogy
regrows its tail), and of the two ends the one the MuJoCo beam misses most.  The whole table -- 0.1 / 0.2 / 0.3 L at
the tail, the middle and the head, against the quasi-static reference -- is published with it
(beamloco study slither-siblings --part damage): a damaged *middle* nearly stops the beam in MuJoCo and reverses it in
the reference, so the paper's "does not lose much of its speed" holds for a damaged end, not for
every place."""

add(
    dataclasses.replace(
        MODES["Slither"],
        name="SlitherDamaged",
        figure="Fig 12",
        description="slithering with a damaged stretch: its joints get no excitation and stay elastic and passive",
        disabled=(DAMAGED_STRETCH,),
        # N = 40: the speed kept (a ratio of two runs) was 6.3 % off the finest (N = 80, dt = 0.5 ms, Newton) at
        # Slither's N = 20, 2.8 % at N = 40, dt = 1 ms (results/speed_error_spin/speed_error.md, measured before the
        # edge contact fix of 2026-12-17 and not re-run since: README Known gaps)
        n_segments=40,
        checks=(
            slither_checks()[0],
            Check("speed_kept", ">", 0.5, paper="does not lose much of its speed (here: keeps more than half of the "
                  "intact beam's speed, measured on the intact twin at the same settings)"),
        ),
        paper_result="slithers on with part of its body unexcited and does not lose much of its speed",
        notes="Slither (Fig 2 / 6b) with its tail tenth unexcited (DAMAGED_STRETCH in envs/modes/damage.py: why "
        "there).  The damaged joints' actuators get 0 whatever the gait or action asks; they stay elastic (E I) and "
        "damped like the rest.  Speed kept against the damaged length and place, MuJoCo beside the quasi-static "
        "reference (which takes the passive stretch straight): beamloco study slither-siblings --part damage "
        "(results/slither_siblings.md).  Damage at either end keeps most of the speed; in the middle it nearly stops "
        "the beam (MuJoCo) or reverses it (reference): there the paper's claim does not hold in this model.",
    )
)

# --- benchmark choices (beamloco study speed-error / overhead) ------------------------------------------------------
add_bench(
    SlitherDamaged=BenchMode(
        metric="speed_kept",
        cycles=3.0,
        formula="slither:speed_kept_for",
        formula_label="no formula in the paper; column: the quasi-static reference's speed kept (references/slither.py)",
        note="speed along the mean heading over cycles 1-3, damaged / intact twin at the same setting",
        reference=(("solver", "Newton"), ("solver_iterations", 20)),
    ),
)

STIFFENED_STRETCH = DAMAGED_STRETCH
"""Default stiffened stretch of SlitherStiffened, s/L from the tail: the damaged stretch's (why there: above), so the
two kinds of malfunction of Section 4 -- a part that "loses excitation" and one that loses "flexibility" -- are
measured on the same tenth of the body."""

add(
    dataclasses.replace(
        MODES["SlitherDamaged"],
        name="SlitherStiffened",
        figure="Sec 4",
        description="slithering with a stiffened stretch: its joints held rigid at their rest angle, unexcited",
        disabled=(),
        stiffened=(STIFFENED_STRETCH,),
        checks=(
            slither_checks()[0],
            Check("speed_kept", ">", 0.5, paper="a part that loses flexibility: the beam slithers on and does not "
                  "lose much of its speed (here: keeps more than half of the intact beam's speed, measured on the "
                  "intact twin at the same settings)"),
        ),
        paper_result="slithers on with part of its body rigid (a stretch that lost its flexibility, Sec 4)",
        notes="Slither (Fig 2 / 6b) at N = 40 with its tail tenth rigid (STIFFENED_STRETCH in envs/modes/damage.py): "
        "every joint in the stretch is held at its rest angle by a joint equality as stiff as the ring's weld and "
        "gets no excitation (ModeSpec.stiffened; any mode takes it).  Speed kept against the stretch's place and "
        "length, beside the damaged (unexcited) stretch's: beamloco study slither-siblings --part damage.",
    )
)
