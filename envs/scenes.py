"""Scenes: what the beam moves on.  Built into the same MjSpec as the beam; only what a mode needs."""

from __future__ import annotations

import mujoco

from beamloco.envs.beam import GROUND_BITS, BOX_BITS
from beamloco.envs.modes import ModeSpec


def add_floor(mj: mujoco.MjSpec, grid: float = 0.1) -> None:
    """An infinite flat ground at z = 0 with a visible grid of ``grid`` metres, and lights.

    The floor's own friction is 0: MuJoCo takes the larger of the two geoms' coefficients, so the beam's per-segment
    friction is what acts.
    """
    tex = mj.add_texture(
        name="grid",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        rgb1=[0.82, 0.82, 0.80],
        rgb2=[0.72, 0.72, 0.70],
        mark=mujoco.mjtMark.mjMARK_EDGE,
        markrgb=[0.35, 0.35, 0.35],
        width=256,
        height=256,
    )
    mat = mj.add_material(name="grid", texrepeat=[1.0 / grid, 1.0 / grid], texuniform=True, reflectance=0.0)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = tex.name
    mj.worldbody.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0.0, 0.0, 0.05],
        material="grid",
        friction=[0.0, 0.0, 0.0],
        contype=GROUND_BITS,
        conaffinity=GROUND_BITS | BOX_BITS,
        condim=3,
    )
    mj.worldbody.add_light(name="sun", pos=[0.0, 0.0, 4.0], dir=[0.0, 0.3, -1.0], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, castshadow=False)
    mj.visual.headlight.ambient = [0.35, 0.35, 0.35]
    mj.visual.headlight.diffuse = [0.5, 0.5, 0.5]


def add_scene(mj: mujoco.MjSpec, spec: ModeSpec) -> None:
    add_floor(mj)
