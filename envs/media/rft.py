"""``medium="rft"``: the sand bed of :mod:`beamloco.envs.media.sand` as granular resistive forces instead of grains.

Granular resistive force theory (:mod:`beamloco.laws.rft`, Maladen et al. 2009's form, the law the independent
reference integrates too) acts on each segment.  The force is rate independent (like Coulomb friction), so a force
held over a control step would chatter; instead it enters MuJoCo as two ``damper`` actuators per segment (along and
across the segment, through a site at its centre) whose damping ``c = |f| / |v|`` is updated once per control step
from the current velocity (the secant of the RFT law) and integrated implicitly.  The bed carries the beam's weight
(gravity compensation; the law is horizontal).
"""

from __future__ import annotations

import mujoco

from beamloco.envs.media.base import BeamHandles, BetweenSteps, Medium, segment_velocities
from beamloco.envs.media.sand import GRAIN_RGBA, bed_extent, bed_surface, nominal_beam_height
from beamloco.envs.modes import ModeSpec
from beamloco.envs.parts import add_floor
from beamloco.laws.rft import GranularRFT, rft_damping


class RFT(Medium):
    name = "rft"

    def add_scene(self, mj: mujoco.MjSpec, spec: ModeSpec) -> None:
        """A translucent view of the bed only: nothing collides."""
        x0, x1, y0, y1 = bed_extent(spec)
        add_floor(mj, collide=False)  # the floor is only a view here: nothing collides
        s = bed_surface(spec)
        mj.worldbody.add_geom(name="sand_view", type=mujoco.mjtGeom.mjGEOM_BOX,
                              pos=[0.5 * (x0 + x1), 0.0, s / 2], size=[(x1 - x0) / 2, (y1 - y0) / 2, s / 2],
                              rgba=list(GRAIN_RGBA[:3]) + [0.2], contype=0, conaffinity=0)

    def rest_height(self, spec: ModeSpec) -> float:
        """Nominal: ``bed_below`` of sand under the beam's bottom face."""
        return nominal_beam_height(spec)

    def dress_segment(self, body: mujoco.MjsBody, spec: ModeSpec, ds: float, prefix: str, i: int) -> None:
        """The bed carries the weight (only horizontal forces are modelled): gravity compensation."""
        body.gravcomp = 1.0

    def finish_beam(self, mj: mujoco.MjSpec, spec: ModeSpec) -> None:
        add_rft_dampers(mj, spec)

    def between_steps(self, beam: BeamHandles) -> BetweenSteps | None:
        return GranularForces(beam)


def add_rft_dampers(mj: mujoco.MjSpec, spec: ModeSpec) -> None:
    """``medium="rft"``: a site at every segment's centre and two damper actuators on it (local x: along the beam,
    local y: across), after the beam's own actuators; their control is the damping (N s/m), set per control step."""
    for i in range(spec.n_segments):
        mj.body(f"seg{i}").add_site(name=f"rft{i}", pos=[0.0, 0.0, 0.0])
    for axis, gear in (("t", [1.0, 0, 0, 0, 0, 0]), ("n", [0, 1.0, 0, 0, 0, 0])):
        for i in range(spec.n_segments):
            act = mj.add_actuator(name=f"rft_{axis}{i}", target=f"rft{i}", trntype=mujoco.mjtTrn.mjTRN_SITE)
            act.set_to_damper(kv=1.0)
            act.gear = gear
            act.ctrllimited = False


class GranularForces:
    """Sets the rft dampers once per control step: ``c_t, c_n`` such that ``-(c_t v_t t + c_n v_n n)`` is the RFT
    force (:func:`beamloco.laws.rft.rft_damping`) at each segment's current velocity, depth (surface minus
    centre height) and side area ``h ds``."""

    def __init__(self, beam: BeamHandles) -> None:
        spec, m = beam.spec, beam.model
        self._mj_model, self._data = beam.model, beam.data
        self.bodies = beam.segment_bodies
        """The segments the law acts on."""
        self.first = first = m.actuator("rft_t0").id
        """The first damper actuator: ``n`` along the segments (``rft_t*``), then ``n`` across (``rft_n*``)."""
        n = spec.n_segments
        self._ct = beam.data.ctrl[first : first + n]
        self._cn = beam.data.ctrl[first + n : first + 2 * n]
        self.law = GranularRFT.from_material(grain_density=spec.sand.grain_density, packing=spec.rft.rft_packing,
                                             friction=spec.sand.grain_friction)
        """The RFT coefficients of the bed's material."""
        self.area = spec.height * beam.ds
        """Each segment's side area (m^2)."""
        self.surface = bed_surface(spec)
        """The bed's free surface height (m); depth = surface - the segment centre's height."""
        self.v_eps = spec.rft.rft_v_eps
        """The law's velocity regularisation (m/s)."""

    def reset(self) -> None:
        self._ct[:] = 0.0
        self._cn[:] = 0.0

    def before_step(self) -> None:
        d = self._data
        tangent = d.xmat[self.bodies][:, [0, 3, 6]]  # local x axis (first column of each xmat)
        v = segment_velocities(self._mj_model, d, self.bodies)
        depth = self.surface - d.xpos[self.bodies, 2]
        self._ct[:], self._cn[:] = rft_damping(tangent, v, depth, self.area, self.law, self.v_eps)
