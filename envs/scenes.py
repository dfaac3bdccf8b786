"""Scenes: what the beam moves on or in.  Built into the same MjSpec as the beam; only what a mode needs.

One function per medium (:data:`~beamloco.envs.modes.spec.MEDIA`), chosen by ``spec.medium`` in :func:`add_scene`:
a floor (with two walls for climbing, ``walls_gap``, a pillar, ``pillar_radius``, or a pipe, ``pipe_radius``),
open water (no floor: the fluid acts through MuJoCo's ellipsoid model on the beam's slices), a sand bed of free
grains in a box (:mod:`beamloco.envs.sand`), or sand as resistive forces (nothing to build but a view).
"""

from __future__ import annotations

import math

import mujoco

from beamloco.envs.beam import BOX_BITS, GROUND_BITS, SUBMERGED_DEPTH
from beamloco.envs.modes import ModeSpec


def _grid_material(mj: mujoco.MjSpec, grid: float, rgb1: list[float], rgb2: list[float], name: str = "grid") -> str:
    tex = mj.add_texture(
        name=name,
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        rgb1=rgb1,
        rgb2=rgb2,
        mark=mujoco.mjtMark.mjMARK_EDGE,
        markrgb=[0.35, 0.35, 0.35],
        width=256,
        height=256,
    )
    mat = mj.add_material(name=name, texrepeat=[1.0 / grid, 1.0 / grid], texuniform=True, reflectance=0.0)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = tex.name
    return name


def add_lights(mj: mujoco.MjSpec) -> None:
    mj.worldbody.add_light(name="sun", pos=[0.0, 0.0, 4.0], dir=[0.0, 0.3, -1.0], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, castshadow=False)
    mj.visual.headlight.ambient = [0.35, 0.35, 0.35]
    mj.visual.headlight.diffuse = [0.5, 0.5, 0.5]


def add_floor(mj: mujoco.MjSpec, grid: float = 0.1, z: float = 0.0, collide: bool = True) -> None:
    """An infinite flat ground at height ``z`` with a visible grid of ``grid`` metres (``collide=False``: drawn only).

    The floor's own friction is 0: MuJoCo takes the larger of the two geoms' coefficients, so the beam's per-segment
    friction is what acts.
    """
    material = _grid_material(mj, grid, [0.82, 0.82, 0.80], [0.72, 0.72, 0.70])
    mj.worldbody.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0.0, 0.0, 0.05],
        pos=[0.0, 0.0, z],
        material=material,
        friction=[0.0, 0.0, 0.0],
        contype=GROUND_BITS if collide else 0,
        conaffinity=GROUND_BITS | BOX_BITS if collide else 0,
        condim=3,
    )


def add_water(mj: mujoco.MjSpec, spec: ModeSpec) -> None:
    """Open water: nothing collides.  The fluid itself is ``option density / viscosity`` (set with the other options)
    acting on the beam's slices.  Drawn: a grid 0.5 m below the beam as a reference for its motion, and for
    ``immersion="surface"`` a translucent water surface at z = 0 (neither takes part in the physics)."""
    material = _grid_material(mj, 0.1, [0.55, 0.70, 0.80], [0.45, 0.60, 0.72], name="seabed")
    below = -SUBMERGED_DEPTH - 0.5 if spec.immersion == "submerged" else -0.5
    mj.worldbody.add_geom(
        name="seabed", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0.0, 0.0, 0.05], pos=[0.0, 0.0, below],
        material=material, contype=0, conaffinity=0,
    )
    if spec.immersion == "surface":
        mj.worldbody.add_geom(
            name="water_surface", type=mujoco.mjtGeom.mjGEOM_BOX, size=[20.0, 20.0, 1e-4],
            rgba=[0.2, 0.45, 0.85, 0.25], contype=0, conaffinity=0,
        )


WALL_HEIGHT = 2.0
"""Height (m) of the walls of ``walls_gap``: twice the beam's length at the default L = 1 m, room for a climb."""


def add_walls(mj: mujoco.MjSpec, spec: ModeSpec) -> None:
    """Two parallel vertical walls, normal to x, their faces at ``x = +-walls_gap / 2`` (either side of an upright
    beam's tail end at x = 0), standing on the floor: thin boxes 1 m wide (along y), ``WALL_HEIGHT`` high.

    Their friction ``wall_friction`` acts on the beam through geom priority (MuJoCo otherwise takes the larger of the
    two geoms' coefficients); the far wall (+x) is drawn translucent so that a camera can look through it."""
    half_t, half_w = 0.02, 0.5
    for name, sign, alpha in (("wall_near", -1.0, 1.0), ("wall_far", 1.0, 0.25)):
        mj.worldbody.add_geom(
            name=name,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[half_t, half_w, WALL_HEIGHT / 2],
            pos=[sign * (spec.walls_gap / 2 + half_t), 0.0, WALL_HEIGHT / 2],
            rgba=[0.6, 0.62, 0.68, alpha],
            friction=[spec.wall_friction, 0.0, 0.0],
            priority=1,
            contype=GROUND_BITS,
            conaffinity=GROUND_BITS | BOX_BITS,
            condim=3,
        )


CLIMB_HEIGHT = 3.0
"""Height (m) of the pillar and the pipe: 1.5 beam lengths at the default L = 2 m (the coil stands ~1.7 m tall)."""


def _climb_geom(**fields) -> dict:
    """What a pillar and the pipe's pieces share: static, colliding with the beam, their friction the one that acts."""
    return dict(priority=1, contype=GROUND_BITS, conaffinity=GROUND_BITS | BOX_BITS, condim=3, **fields)


def add_pillar(mj: mujoco.MjSpec, spec: ModeSpec) -> None:
    """A vertical cylinder of radius ``pillar_radius`` on the floor at x = y = 0, ``CLIMB_HEIGHT`` tall (a
    cylinder is convex: MuJoCo collides it with the boxes directly)."""
    mj.worldbody.add_geom(
        name="pillar",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[spec.pillar_radius, CLIMB_HEIGHT / 2, 0.0],
        pos=[0.0, 0.0, CLIMB_HEIGHT / 2],
        rgba=[0.55, 0.42, 0.30, 1.0],
        **_climb_geom(friction=[spec.wall_friction, 0.0, 0.0]),
    )


def add_pipe(mj: mujoco.MjSpec, spec: ModeSpec) -> None:
    """A vertical pipe round x = y = 0 on the floor, ``CLIMB_HEIGHT`` tall, of ``pipe_pieces`` flat boxes whose
    inner faces are tangent to the circle of radius ``pipe_radius`` (a regular polygon; a pipe is concave, which
    MuJoCo's convex collision cannot take as one geom).  Each piece is a little wider than its side of the polygon
    so neighbours overlap and no gap opens at the corners; drawn translucent, so a camera sees the beam inside."""
    n, r, wall = spec.pipe_pieces, spec.pipe_radius, 0.01
    half_side = r * math.tan(math.pi / n) + wall
    for i in range(n):
        phi = 2.0 * math.pi * i / n
        mj.worldbody.add_geom(
            name=f"pipe{i}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[wall / 2, half_side, CLIMB_HEIGHT / 2],
            pos=[(r + wall / 2) * math.cos(phi), (r + wall / 2) * math.sin(phi), CLIMB_HEIGHT / 2],
            quat=[math.cos(phi / 2), 0.0, 0.0, math.sin(phi / 2)],
            rgba=[0.55, 0.62, 0.72, 0.22],
            **_climb_geom(friction=[spec.wall_friction, 0.0, 0.0]),
        )


def add_scene(mj: mujoco.MjSpec, spec: ModeSpec) -> None:
    add_lights(mj)
    if spec.medium == "ground":
        add_floor(mj)
        if spec.walls_gap is not None:
            add_walls(mj, spec)
        if spec.pillar_radius is not None:
            add_pillar(mj, spec)
        if spec.pipe_radius is not None:
            add_pipe(mj, spec)
    elif spec.medium == "water":
        add_water(mj, spec)
    else:
        from beamloco.envs.sand import add_sand

        add_sand(mj, spec)
