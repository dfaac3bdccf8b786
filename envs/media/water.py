"""``medium="water"`` (Fig 10a): no floor; the water acts through MuJoCo's ellipsoid fluid model on one slice per
segment (:class:`~beamloco.envs.modes.config.WaterConfig`).

Deep water (``immersion="submerged"``) needs nothing between steps: the beam is neutrally buoyant through MuJoCo's
gravity compensation.  At the free surface (``"surface"``) MuJoCo has no buoyancy: :class:`SurfaceBuoyancy` sets it
once per control step.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from beamloco.envs.constants import FLUID_GROUP, GRAVITY
from beamloco.envs.media.base import BeamHandles, BetweenSteps, Medium, segment_velocities
from beamloco.envs.modes import ModeSpec
from beamloco.envs.parts import grid_material
from beamloco.envs.view import Backdrop

SUBMERGED_DEPTH = 0.5
"""``immersion="submerged"``: depth (m) of the beam's centre line below the water surface z = 0."""


class Water(Medium):
    name = "water"

    def configure(self, mj: mujoco.MjSpec, spec: ModeSpec) -> None:
        """The fluid itself: MuJoCo's ``option density / viscosity``."""
        mj.option.density = spec.water.fluid_density
        mj.option.viscosity = spec.water.fluid_viscosity

    def add_scene(self, mj: mujoco.MjSpec, spec: ModeSpec) -> None:
        """Open water: nothing collides.  Drawn: a grid 0.5 m below the beam as a reference for its motion (it takes
        no part in the physics), and the material of the water surface that pictures draw at z = 0
        (:meth:`backdrop`)."""
        material = grid_material(mj, 0.1, [0.55, 0.70, 0.80], [0.45, 0.60, 0.72], name="seabed")
        below = -SUBMERGED_DEPTH - 0.5 if spec.water.immersion == "submerged" else -0.5
        mj.worldbody.add_geom(
            name="seabed", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0.0, 0.0, 0.05], pos=[0.0, 0.0, below],
            material=material, contype=0, conaffinity=0,
        )
        surface_material(mj)

    def backdrop(self, spec: ModeSpec) -> Backdrop:
        """The water seen: its surface at z = 0 (a translucent sheet with ripples), a blue-green tint growing with
        distance, the trail and the start level with the beam's underside (no ground under it), no shadows."""
        return Backdrop(ground=self.rest_height(spec) - spec.height / 2, surface=0.0, tint=WATER_TINT, shadows=False)

    def rest_height(self, spec: ModeSpec) -> float:
        """In deep water at -SUBMERGED_DEPTH; at the surface floating at its buoyant equilibrium (the immersed
        fraction of the section equals density / fluid_density, surface at z = 0)."""
        if spec.water.immersion == "submerged":
            return -SUBMERGED_DEPTH
        return spec.height * (0.5 - spec.density / spec.water.fluid_density)

    def dress_segment(self, body: mujoco.MjsBody, spec: ModeSpec, ds: float, prefix: str, i: int) -> None:
        """The segment's fluid slice; in deep water, neutral buoyancy (gravity compensation)."""
        if spec.water.fluid_shape == "slice":
            _add_fluid_slice(body, spec, ds, prefix, i)
        if spec.water.immersion == "submerged":
            body.gravcomp = 1.0

    def between_steps(self, beam: BeamHandles) -> BetweenSteps | None:
        return SurfaceBuoyancy(beam) if beam.spec.water.immersion == "surface" else None


WATER_TINT = (0.16, 0.42, 0.52)
"""The colour (RGB) the water mixes into a picture with distance."""


def surface_material(mj: mujoco.MjSpec) -> None:
    """Material ``water_surface``: soft ripples (MuJoCo's builtin gradient texture, repeated every 0.25 m), the
    look of the sheet pictures draw at the surface (a material is visual only)."""
    tex = mj.add_texture(
        name="water_surface", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
        rgb1=[0.75, 0.88, 0.95], rgb2=[0.25, 0.5, 0.75], width=128, height=128,
    )
    mat = mj.add_material(name="water_surface", texrepeat=[4.0, 4.0], texuniform=True, reflectance=0.0)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = tex.name


def _add_fluid_slice(body: mujoco.MjsBody, spec: ModeSpec, ds: float, prefix: str, i: int) -> mujoco.MjsGeom:
    """The segment's share of the water's forces: one massless, non-colliding, invisible ellipsoid geom with
    ``fluidshape="ellipsoid"`` (MuJoCo's doc ``computation/fluid.rst``), semi-axes ``(ds / 2, fluid_slice ds / 2,
    h / 2)``: along the beam, lateral, vertical.

    Why a thin slice and not the segment's box: MuJoCo's fluid models treat each geom (or body) as an isolated body.
    A segment's box is short and thick (at N = 80, 25 mm long and 50 mm wide), so on its own it resists motion along
    the beam as much as across it, and the chain swam backwards or barely (``beamloco study swim-fluid``).  A slice with a
    fixed aspect ratio keeps the forces per unit length independent of N: across the beam its projected area is
    ``pi (ds / 2) (h / 2)`` (the beam's side, per length ``pi h / 4``), along it mostly the slender-drag term.
    """
    return body.add_geom(
        name=f"{prefix}fluid{i}",
        type=mujoco.mjtGeom.mjGEOM_ELLIPSOID,
        size=[ds / 2, spec.water.fluid_slice * ds / 2, spec.height / 2],
        fluid_ellipsoid=1,
        fluid_coefs=list(spec.water.fluid_coef),
        contype=0,
        conaffinity=0,
        density=0.0,
        group=FLUID_GROUP,
        rgba=[0.3, 0.5, 1.0, 0.0],
    )


class SurfaceBuoyancy:
    """``immersion="surface"``: the beam floats at the free surface z = 0.

    Per segment, with ``phi = clip(1/2 - z / h, 0, 1)`` the immersed fraction of its section (centre height z, the
    section taken level: the gait bends the beam in the horizontal plane only):

    * buoyancy ``rho_f g A ds phi`` upward, minus heave damping ``c v_z`` with ``c = 2 zeta sqrt(k m)``,
      ``k = rho_f g A ds / h`` the buoyancy's stiffness, ``m`` the segment mass (``heave_damping`` = zeta, scaled
      by ``phi (1 - phi) 4`` so that it vanishes out of the water and fully under it): both through ``xfrc_applied``;
    * the slice's fluid coefficients (drag, lift, added mass: ``model.geom_fluid``) times ``phi``: only the wet part
      of the section meets the water.

    Held over the control step (zero-order hold); the heave's natural period ``2 pi sqrt(m / k)`` is 0.3 s at the
    paper's half immersion, 15x the 20 ms control step.
    """

    def __init__(self, beam: BeamHandles) -> None:
        spec, m = beam.spec, beam.model
        self._model, self._data = beam.model, beam.data
        self._bodies = beam.all_segment_bodies
        self._fluid = np.array([m.geom(f"{m.body(int(b)).name.replace('seg', 'fluid')}").id for b in self._bodies])
        self._fluid0 = m.geom_fluid[self._fluid].copy()
        self._h = spec.height
        self._lift = spec.water.fluid_density * GRAVITY * spec.height * spec.width * beam.ds  # full immersion (N)
        k = self._lift / spec.height
        self._damp = 2.0 * spec.water.heave_damping * math.sqrt(k * beam.segment_mass)

    def reset(self) -> None:
        """Nothing to restore: ``mj_resetData`` clears ``xfrc_applied`` and the coefficients are set every step."""

    def before_step(self) -> None:
        d, m = self._data, self._model
        z = d.xpos[self._bodies, 2]
        phi = np.clip(0.5 - z / self._h, 0.0, 1.0)
        vz = segment_velocities(m, d, self._bodies)[:, 2]
        d.xfrc_applied[self._bodies, 2] = self._lift * phi - self._damp * 4.0 * phi * (1.0 - phi) * vz
        m.geom_fluid[self._fluid, 1:] = self._fluid0[:, 1:] * phi[:, None]
