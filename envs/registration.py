"""One registration loop: every mode of :data:`MODES` becomes ``beamloco/<Name>-v0``."""

from __future__ import annotations

import math

import gymnasium

from beamloco.envs.modes import MODES


def register_all() -> None:
    for name, spec in MODES.items():
        if spec.env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=spec.env_id,
            entry_point="beamloco.envs.beam_env:BeamEnv",
            # make_vec(..., device="cpu" | "cuda"): many worlds in one MuJoCo Warp model; without device, the same
            # envs as vectorization_mode="sync" (beamloco.warp_vec.make_vec)
            vector_entry_point="beamloco.warp_vec:make_vec",
            kwargs={"mode": name},
            # default episode: the paper run's length at the default control step (time limit only from here)
            max_episode_steps=int(math.ceil(spec.episode_seconds / spec.control_dt)),
        )
