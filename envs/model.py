"""The model of a mode: one MjSpec from its spec -- options, the medium's scene, the structure, the terrain, the beam,
the parts that complete it (a ring's closure, a sled's second beam) -- and the medium object the environment asks.

The only place that maps ``spec.medium`` to a medium (:data:`MEDIA`); everything above asks the object.
"""

from __future__ import annotations

import mujoco

from beamloco.envs.beam import BeamLayout, add_beam
from beamloco.envs.media.base import Medium
from beamloco.envs.media.ground import Ground
from beamloco.envs.media.rft import RFT
from beamloco.envs.media.sand import Sand
from beamloco.envs.media.water import Water
from beamloco.envs.modes import ModeSpec
from beamloco.envs.options import configure_options
from beamloco.envs.parts import add_lights, beam_parts, structure_parts
from beamloco.envs.terrain import terrain_parts

MEDIA: dict[str, type[Medium]] = {m.name: m for m in (Ground, Water, Sand, RFT)}
"""The medium of each value of ``ModeSpec.medium``."""


def medium_for(spec: ModeSpec) -> Medium:
    """The medium object of ``spec`` (a ValueError naming the value if none implements it)."""
    if spec.medium not in MEDIA:
        raise ValueError(f"medium={spec.medium!r} has no implementation; known: {', '.join(MEDIA)}")
    return MEDIA[spec.medium]()


def root_segment(spec: ModeSpec) -> int:
    """Index of the segment that carries the free joint (``spec.kinematic_root``)."""
    return 0 if spec.kinematic_root == "tail" else spec.n_segments // 2


def build_model(spec: ModeSpec) -> tuple[mujoco.MjSpec, BeamLayout, Medium]:
    """The MjSpec of a mode (compiled by the caller), the first beam's layout and the medium."""
    medium = medium_for(spec)
    mj = mujoco.MjSpec()
    mj.modelname = spec.name
    configure_options(mj, spec)
    medium.configure(mj, spec)
    add_lights(mj)
    medium.add_scene(mj, spec)
    for part in structure_parts(spec) + terrain_parts(spec):
        part.add(mj, spec, medium)
    lay = add_beam(mj, spec, medium, root_index=root_segment(spec))
    for part in beam_parts(spec):
        part.add(mj, spec, medium)
    medium.finish_beam(mj, spec)
    return mj, lay, medium
