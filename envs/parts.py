"""Scene parts: what a mode builds besides its beam and its medium, each a small object.

A part has ``add(mj, spec, medium)``, called on the MjSpec once the beam is built; :func:`scene_parts` lists the parts
a spec asks for, in build order.  The floor and the lights, which every medium's scene starts from, are functions
here too (:func:`add_floor`, :func:`add_lights`).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Protocol

import mujoco

from beamloco.envs.beam import (
    SECOND_BEAM_PREFIX, add_beam, add_joints, body_colours, child_pose, layout, link_segment, second_beam,
)
from beamloco.envs.constants import BOX_BITS, GROUND_BITS
from beamloco.envs.media.base import Medium
from beamloco.envs.modes import ModeSpec


class ScenePart(Protocol):
    def add(self, mj: mujoco.MjSpec, spec: ModeSpec, medium: Medium) -> None:
        """Build the part into ``mj`` (the beam is already there)."""


# ------------------------------------------------------------------------------------------ floor and lights
def grid_material(mj: mujoco.MjSpec, grid: float, rgb1: list[float], rgb2: list[float], name: str = "grid") -> str:
    """A checker material of ``grid`` metres (name returned)."""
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


SKY_TOP = [0.55, 0.68, 0.85]
"""The sky's colour overhead (RGB): a pale blue, so a view toward the horizon is not black."""
SKY_HORIZON = [0.88, 0.9, 0.92]
"""The sky's colour at and below the horizon."""


def add_lights(mj: mujoco.MjSpec) -> None:
    """The sun, the headlight and the sky (a gradient skybox: a texture, visual only) of every scene."""
    mj.add_texture(name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX, builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
                   rgb1=SKY_TOP, rgb2=SKY_HORIZON, width=256, height=256)
    mj.worldbody.add_light(name="sun", pos=[0.0, 0.0, 4.0], dir=[0.0, 0.3, -1.0],
                           type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, castshadow=False)
    mj.visual.headlight.ambient = [0.35, 0.35, 0.35]
    mj.visual.headlight.diffuse = [0.5, 0.5, 0.5]


def add_floor(mj: mujoco.MjSpec, grid: float = 0.1, z: float = 0.0, collide: bool = True) -> None:
    """An infinite flat ground at height ``z`` (m) with a visible grid of ``grid`` metres (``collide=False``: drawn
    only).  The floor's own friction is 0: MuJoCo takes the larger of the two geoms' coefficients, so the beam's
    per-segment friction is what acts."""
    material = grid_material(mj, grid, [0.82, 0.82, 0.80], [0.72, 0.72, 0.70])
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


# ----------------------------------------------------------------------------------------- climbing structures
WALL_HEIGHT = 2.0
"""Height (m) of the walls of ``walls_gap``: twice the beam's length at the default L = 1 m, room for a climb."""
CLIMB_HEIGHT = 3.0
"""Height (m) of the pillar and the pipe: 1.5 beam lengths at the default L = 2 m (the coil stands ~1.7 m tall)."""


def _climb_geom(friction: float, **fields) -> dict:
    """What walls, a pillar and the pipe's pieces share: static, colliding with the beam, their friction the one that
    acts (geom priority)."""
    return dict(priority=1, contype=GROUND_BITS, conaffinity=GROUND_BITS | BOX_BITS, condim=3,
                friction=[friction, 0.0, 0.0], **fields)


class Walls:
    """Two parallel vertical walls, normal to x, their faces at ``x = +-walls_gap / 2`` (either side of an upright
    beam's tail end at x = 0), standing on the floor: thin boxes 1 m wide (along y), ``WALL_HEIGHT`` high; the far
    wall (+x) drawn translucent so that a camera can look through it."""

    def add(self, mj: mujoco.MjSpec, spec: ModeSpec, medium: Medium) -> None:
        st = spec.structure
        half_t, half_w = 0.02, 0.5
        for name, sign, alpha in (("wall_near", -1.0, 1.0), ("wall_far", 1.0, 0.25)):
            mj.worldbody.add_geom(
                name=name,
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[half_t, half_w, WALL_HEIGHT / 2],
                pos=[sign * (st.walls_gap / 2 + half_t), 0.0, WALL_HEIGHT / 2],
                rgba=[0.6, 0.62, 0.68, alpha],
                **_climb_geom(st.wall_friction),
            )


class Pillar:
    """A vertical cylinder of radius ``pillar_radius`` on the floor at x = y = 0, ``CLIMB_HEIGHT`` tall (a cylinder
    is convex: MuJoCo collides it with the boxes directly)."""

    def add(self, mj: mujoco.MjSpec, spec: ModeSpec, medium: Medium) -> None:
        st = spec.structure
        mj.worldbody.add_geom(
            name="pillar",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[st.pillar_radius, CLIMB_HEIGHT / 2, 0.0],
            pos=[0.0, 0.0, CLIMB_HEIGHT / 2],
            rgba=[0.55, 0.42, 0.30, 1.0],
            **_climb_geom(st.wall_friction),
        )


class Pipe:
    """A vertical pipe round x = y = 0 on the floor, ``CLIMB_HEIGHT`` tall, of ``pipe_pieces`` flat boxes whose inner
    faces are tangent to the circle of radius ``pipe_radius`` (a regular polygon; a pipe is concave, which MuJoCo's
    convex collision cannot take as one geom).  Each piece is a little wider than its side of the polygon so
    neighbours overlap and no gap opens at the corners; drawn translucent, so a camera sees the beam inside.  The
    wall is as thick as the beam (``spec.height``): through 10 mm plates the head, whipped by bang-bang actions,
    passed right out of the pipe (its corners 0.13-0.26 m beyond the inner radius within 30 s) while the contacts
    reported 25-36 mm; a segment cannot cross a wall as thick as itself (docs: Benchmarks, Stability)."""

    def add(self, mj: mujoco.MjSpec, spec: ModeSpec, medium: Medium) -> None:
        st = spec.structure
        n, r, wall = st.pipe_pieces, st.pipe_radius, spec.height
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
                **_climb_geom(st.wall_friction),
            )


# ------------------------------------------------------------------------------------------------ ring closure
RING_CLOSURE_SHARE = 0.5
"""Share of segment 0's mass and inertia carried by the ring's closure body, which is welded to it (the two are one
segment).  An equal share makes the weld as stiff as the segments it joins: MuJoCo scales a soft constraint's
stiffness with the mass it acts on, and a closure body of 1 % of a segment let the ring's gap reach 1.1 % of ds at
N = 40 (0.5: see tests/test_wheel.py)."""


@dataclasses.dataclass(frozen=True)
class RingClosure:
    """Close a ring (``spec.ring``): a light body ``<prefix>ring_close`` hangs from the last segment through the N-th
    joint (every DOF, stiffness, damping and actuator as the others), placed where segment 0 is in the rest shape,
    and a weld equality holds it on segment 0.  So every joint of the ring, the closing one included, is an elastic,
    actuated MuJoCo joint, and the constraint only has to hold two coincident frames together (its violation is the
    gap, tests/test_wheel.py).  The two boxes beside the closing joint do not collide, as a parent and child do
    not."""

    prefix: str = ""

    def add(self, mj: mujoco.MjSpec, spec: ModeSpec, medium: Medium) -> None:
        lay, prefix = layout(spec), self.prefix
        n, turn = lay.n, 2.0 * math.pi / lay.n
        pos, quat = child_pose("pitch", turn, 1.0, lay.ds)
        close = mj.body(f"{prefix}seg{n - 1}").add_body(name=f"{prefix}ring_close", pos=pos, quat=quat)
        seg0 = mj.body(f"{prefix}seg0")
        close.explicitinertial = True
        close.ipos = [0.0, 0.0, 0.0]
        close.iquat = [1.0, 0.0, 0.0, 0.0]
        close.mass = RING_CLOSURE_SHARE * seg0.mass
        close.inertia = [RING_CLOSURE_SHARE * i for i in seg0.inertia]
        seg0.mass = (1.0 - RING_CLOSURE_SHARE) * seg0.mass
        seg0.inertia = [(1.0 - RING_CLOSURE_SHARE) * i for i in seg0.inertia]
        add_joints(close, spec, lay, prefix, n, 1.0, "pitch", turn)
        mj.add_equality(
            type=mujoco.mjtEq.mjEQ_WELD,
            objtype=mujoco.mjtObj.mjOBJ_BODY,
            name1=f"{prefix}ring_close",
            name2=f"{prefix}seg0",
            solref=[2.0 * spec.timestep, 1.0],
            # impedance near 1 from zero violation: the weld stands for material, not for a soft contact
            solimp=[0.99, 0.999, 0.001, 0.5, 2.0],
        )
        mj.add_exclude(bodyname1=f"{prefix}seg{n - 1}", bodyname2=f"{prefix}seg0")


# -------------------------------------------------------------------------------------------------------- sled
class Sled:
    """The sled's second beam (:class:`~beamloco.envs.modes.config.SledConfig`), parallel to the first at
    ``beam2_spacing`` on its -y side, tails aligned at ``link_station = 0`` and middles at 0.5 (the station is at the
    same s/L on both beams).

    The cross-link: the second beam's kinematic tree is rooted at its segment holding the station, which is a child
    of the first beam's station segment through one hinge about the common lateral axis through both stations.  So
    the link is exact (no constraint drift, no extra stiffness to choose), each beam bends to its own arch, and the
    two beams share everything else: no relative yaw, roll, lift or slip at the station.
    """

    def add(self, mj: mujoco.MjSpec, spec: ModeSpec, medium: Medium) -> None:
        spec2, sled = second_beam(spec), spec.sled
        k1, x1 = link_segment(spec, sled.link_station)
        k2, x2 = link_segment(spec2, sled.link_station)
        host = mj.body(f"seg{k1}")
        rgba = body_colours(spec2.n_segments)
        rgba[:, :3] *= 0.7  # darker, to tell the beams apart
        add_beam(
            mj,
            spec2,
            medium,
            rgba=rgba,
            prefix=SECOND_BEAM_PREFIX,
            parent=host,
            root_index=k2,
            root_pos=[x1 - x2, -sled.beam2_spacing, 0.0],
            root_hinge=dict(pos=[x2, 0.0, 0.0], axis=[0.0, 1.0, 0.0]),
        )
        # The cross-link drawn: geom "<SECOND_BEAM_PREFIX>crosslink", a bar along the hinge axis from the first
        # beam's station to the second's (both on that axis in the host frame, so it stays on them whatever the
        # hinge angle).  Visual only: no collision (contype = conaffinity = 0), no mass (density 0; the segment
        # bodies' inertia is explicit anyway), group 2 (drawn by default, as the boxes in group 0): the dynamics are
        # bit-identical without it.
        host.add_geom(
            name=f"{SECOND_BEAM_PREFIX}crosslink",
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=[x1, 0.0, 0.0, x1, -sled.beam2_spacing, 0.0],
            size=[0.3 * min(spec.height, spec.width), 0.0, 0.0],
            rgba=[0.15, 0.15, 0.18, 1.0],
            contype=0,
            conaffinity=0,
            density=0.0,
            mass=0.0,
            group=2,
        )


# ---------------------------------------------------------------------------------------------- a stiffened stretch
@dataclasses.dataclass(frozen=True)
class Stiffening:
    """The stiffened stretches (``spec.stiffened``): every joint of a beam whose station ``s/L = k / N`` lies in a
    range is held at its rest angle (0) by a joint equality ``stiff_<joint>``, as stiff as the ring's weld (solref
    of two timesteps, impedance near 1), so the stretch turns and moves as one rigid piece.  The joints stay in the
    model, so the state and the action keep their sizes; their actuators get no excitation (``BeamEnv``).  A sled's
    second beam is stiffened over the same ``s/L``."""

    def add(self, mj: mujoco.MjSpec, spec: ModeSpec, medium: Medium) -> None:
        beams = [("", layout(spec))]
        if spec.sled is not None:
            beams.append((SECOND_BEAM_PREFIX, layout(second_beam(spec))))
        for prefix, lay in beams:
            for k, s_bar in enumerate(lay.joint_s_bar, start=1):
                if not any(s0 <= s_bar <= s1 for s0, s1 in spec.stiffened):
                    continue
                for dof in spec.dofs:
                    joint = f"{prefix}{dof}{k}"
                    mj.add_equality(type=mujoco.mjtEq.mjEQ_JOINT, objtype=mujoco.mjtObj.mjOBJ_JOINT,
                                    name=f"stiff_{joint}", name1=joint, data=[0.0] * 12,
                                    solref=[2.0 * spec.timestep, 1.0], solimp=[0.99, 0.999, 0.001, 0.5, 2.0])


def structure_parts(spec: ModeSpec) -> list[ScenePart]:
    """The climbing structure of ``spec`` (walls, a pillar or a pipe), built before the beam."""
    st = spec.structure
    if st is None:
        return []
    if st.walls_gap is not None:
        return [Walls()]
    return [Pillar()] if st.pillar_radius is not None else [Pipe()]


def beam_parts(spec: ModeSpec) -> list[ScenePart]:
    """What completes the beam of ``spec`` once it is built: a ring's closure, a sled's second beam, the stiffened
    stretches."""
    return ([RingClosure()] if spec.ring else []) + ([Sled()] if spec.sled is not None else []) + (
        [Stiffening()] if spec.stiffened else [])
