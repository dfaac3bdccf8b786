"""The beam builder: a chain of N rigid box segments with curvature actuators, built with ``mujoco.MjSpec``.

Layout (see DESIGN.md): segment 0 is the tail and carries the free joint; segment i+1 is a child of segment i, offset
by ds along the local x axis.  Between neighbours sit only the joints the mode asks for (``spec.dofs``):

* ``pitch``: hinge about local +y (out-of-plane bending; positive angle = arch, top convex),
* ``yaw``:   hinge about local +z (in-plane bending; positive = counter-clockwise seen from above),
* ``axial``: slide along local +x (axial strain; positive = extension).

Every joint is driven by one position actuator (no tendons) whose control is the *spontaneous* curvature kappa_0
(1/m) or axial strain eps_0, and whose gain is the material's own stiffness: with ``gear = 1/ds`` the actuator length
is the joint's curvature ``q / ds`` and ``kp = E I ds`` gives the joint moment ``E I (kappa_0 - kappa)`` -- the
elastic moment of a beam with spontaneous curvature.  Joint damping ``stiffness * damping_time`` is the material's
Kelvin-Voigt viscosity.  So the actuation force is bounded by the material, as in the paper's strain-driven FEM.

Contact (``spec.contact``):

* ``"body"``: the segment boxes collide with the ground and with each other (self-contact).
* ``"edges"``: each segment has a child "foot" body on a soft, critically damped vertical slide that carries two
  small spheres under the lateral edges.  Their heights follow the Poisson rule (:func:`edge_offsets`): a fibre with
  axial strain eps changes the local thickness by ``-nu eps h``, so the outer edge of a bend protrudes for nu < 0 and
  the inner edge for nu > 0.  The foot gives every segment its own vertical compliance, so each carries its own weight
  instead of the statically indeterminate load sharing of a rigid chain on a rigid floor.
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np

from beamloco.envs.modes import ModeSpec

GRAVITY = 9.81
# Collision groups: ground/scene = 1, segment boxes = 2 (self-contact), edge spheres = 4 (ground only).
GROUND_BITS = 1
BOX_BITS = 2
INTEGRATORS = {
    "discrete": mujoco.mjtIntegrator.mjINT_DISCRETE,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "Euler": mujoco.mjtIntegrator.mjINT_EULER,
}


@dataclasses.dataclass(frozen=True)
class BeamLayout:
    """Derived physical quantities of a beam, and the names of its elements."""

    n: int
    ds: float
    """Segment length (m)."""
    segment_mass: float
    """Mass of one segment (kg)."""
    area: float
    """Section area A = h d (m^2)."""
    inertia_pitch: float
    """Second moment of area about the lateral axis, d h^3 / 12 (m^4)."""
    inertia_yaw: float
    """Second moment of area about the vertical axis, h d^3 / 12 (m^4)."""
    joint_s_bar: np.ndarray
    """Arc-length position s/L of each of the N-1 joints (tail = 0, head = 1)."""
    segment_s_bar: np.ndarray
    """Arc-length position s/L of each segment centre."""
    edge_radius: float
    """Radius of the edge contact spheres (m)."""

    def stiffness(self, dof: str, young: float) -> float:
        """Joint stiffness: E I / ds (N m / rad) for bending, E A / ds (N / m) for the axial slide."""
        if dof == "pitch":
            return young * self.inertia_pitch / self.ds
        if dof == "yaw":
            return young * self.inertia_yaw / self.ds
        return young * self.area / self.ds


def layout(spec: ModeSpec) -> BeamLayout:
    n, L, h, d = spec.n_segments, spec.length, spec.height, spec.width
    ds = L / n
    return BeamLayout(
        n=n,
        ds=ds,
        segment_mass=spec.density * h * d * ds,
        area=h * d,
        inertia_pitch=d * h**3 / 12.0,
        inertia_yaw=h * d**3 / 12.0,
        joint_s_bar=np.arange(1, n) / n,
        segment_s_bar=(np.arange(n) + 0.5) / n,
        edge_radius=0.1 * min(h, d),
    )


def _box_inertia(mass: float, a: float, b: float, c: float) -> list[float]:
    """Principal inertia of a solid box with full side lengths a, b, c."""
    return [mass * (b * b + c * c) / 12.0, mass * (a * a + c * c) / 12.0, mass * (a * a + b * b) / 12.0]


def segment_friction(spec: ModeSpec) -> np.ndarray:
    """Ground friction coefficient of each segment (tail region mu_1, head region, rest mu_2)."""
    s = (np.arange(spec.n_segments) + 0.5) / spec.n_segments
    mu = np.full(spec.n_segments, spec.friction)
    if spec.tail_friction is not None:
        mu[s < spec.end_fraction] = spec.tail_friction
    if spec.head_friction is not None:
        mu[s > 1.0 - spec.end_fraction] = spec.head_friction
    return mu


def add_beam(mj: mujoco.MjSpec, spec: ModeSpec, rgba: np.ndarray | None = None, prefix: str = "") -> BeamLayout:
    """Add the beam of ``spec`` to ``mj`` (straight along +x, centred on the origin, resting on z = 0)."""
    lay = layout(spec)
    n, ds, h, d = lay.n, lay.ds, spec.height, spec.width
    mu = segment_friction(spec)
    edges = spec.contact == "edges"
    foot_fraction = 0.1 if edges else 0.0
    m_seg = lay.segment_mass
    m_body = m_seg * (1.0 - foot_fraction)
    z0 = h / 2 + spec.init_height
    if rgba is None:
        rgba = body_colours(n)
    parent = mj.worldbody
    for i in range(n):
        pos = [-spec.length / 2 + ds / 2, 0.0, z0] if i == 0 else [ds, 0.0, 0.0]
        body = parent.add_body(name=f"{prefix}seg{i}", pos=pos)
        body.explicitinertial = True
        body.ipos = [0.0, 0.0, 0.0]  # MjSpec otherwise copies the body's pos into ipos
        body.iquat = [1.0, 0.0, 0.0, 0.0]
        body.mass = m_body
        body.inertia = _box_inertia(m_body, ds, d, h)
        if i == 0:
            body.add_freejoint(name=f"{prefix}root")
        else:
            for dof in spec.dofs:
                k = lay.stiffness(dof, spec.young)
                jtype = mujoco.mjtJoint.mjJNT_SLIDE if dof == "axial" else mujoco.mjtJoint.mjJNT_HINGE
                axis = {"pitch": [0, 1, 0], "yaw": [0, 0, 1], "axial": [1, 0, 0]}[dof]
                body.add_joint(
                    name=f"{prefix}{dof}{i}",
                    type=jtype,
                    axis=axis,
                    pos=[-ds / 2, 0.0, 0.0],
                    damping=k * spec.damping_time,
                )
        body.add_geom(
            name=f"{prefix}box{i}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[ds / 2, d / 2, h / 2],
            rgba=rgba[i],
            friction=[mu[i] if not edges else spec.self_friction, 0.0, 0.0],
            contype=BOX_BITS if edges else BOX_BITS | GROUND_BITS,
            conaffinity=BOX_BITS if edges else BOX_BITS | GROUND_BITS,
            condim=3,
            density=0.0,
        )
        if edges:
            m_foot = m_seg * foot_fraction
            k_foot = m_body * GRAVITY / spec.foot_sink
            foot = body.add_body(name=f"{prefix}foot{i}", pos=[0.0, 0.0, 0.0])
            foot.explicitinertial = True
            foot.ipos = [0.0, 0.0, 0.0]
            foot.iquat = [1.0, 0.0, 0.0, 0.0]
            foot.mass = m_foot
            foot.inertia = _box_inertia(m_foot, ds, d, lay.edge_radius * 2)
            foot.add_joint(
                name=f"{prefix}foot{i}",
                type=mujoco.mjtJoint.mjJNT_SLIDE,
                axis=[0, 0, 1],
                stiffness=k_foot,
                damping=2.0 * math.sqrt(k_foot * m_seg),
                # spring preloaded by the segment's weight: q = 0 is the static equilibrium, box resting on z = 0
                springref=-spec.foot_sink,
            )
            r = lay.edge_radius
            # sphere centres on the lateral faces: the contact point under each sphere is exactly at y = +-d/2
            for side, y in (("L", d / 2), ("R", -d / 2)):
                foot.add_geom(
                    name=f"{prefix}edge{side}{i}",
                    type=mujoco.mjtGeom.mjGEOM_SPHERE,
                    size=[r],
                    pos=[0.0, y, -h / 2 + r],
                    rgba=[0.2, 0.2, 0.2, 0.0],
                    friction=[mu[i], 0.0, 0.0],
                    contype=GROUND_BITS,
                    conaffinity=0,
                    condim=3,
                    density=0.0,
                )
        parent = body
    # one position actuator per joint DOF, control = spontaneous curvature (1/m) or axial strain
    for dof in spec.dofs:
        limit = 2.0 * spec.strain_limit / (spec.height if dof == "pitch" else spec.width)
        if dof == "axial":
            limit = spec.strain_limit
        k = lay.stiffness(dof, spec.young)
        for i in range(1, n):
            act = mj.add_actuator(
                name=f"{prefix}{dof}{i}",
                target=f"{prefix}{dof}{i}",
                trntype=mujoco.mjtTrn.mjTRN_JOINT,
            )
            # gear 1/ds: actuator length = q/ds = curvature; kp = k ds^2 gives moment k (kappa0 ds - q)
            act.set_to_position(kp=k * ds * ds)
            act.gear = [1.0 / ds, 0, 0, 0, 0, 0]
            act.ctrllimited = True
            act.ctrlrange = [-limit, limit]
    return lay


def body_colours(n: int) -> np.ndarray:
    """The paper's colouring: cyan at the tail (s = 0) to orange at the head (s = L)."""
    cyan, orange = np.array([0.0, 0.8, 0.9, 1.0]), np.array([1.0, 0.55, 0.1, 1.0])
    t = np.linspace(0.0, 1.0, n)[:, None]
    return (1 - t) * cyan + t * orange


def configure_options(mj: mujoco.MjSpec, spec: ModeSpec) -> None:
    """Numerical settings (chosen by measurement, see README "Numerics")."""
    opt = mj.option
    opt.timestep = spec.timestep
    opt.integrator = INTEGRATORS[spec.integrator]
    # elliptic cones: pyramidal cones make Coulomb friction anisotropic and doubled the slithering speed (DESIGN.md)
    opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    opt.solver = mujoco.mjtSolver.mjSOL_CG if spec.solver == "CG" else mujoco.mjtSolver.mjSOL_NEWTON
    # sparse: "auto" picks dense below 60 DOFs, which was 2x slower on the beam's contact-rich constraint rows
    opt.jacobian = mujoco.mjtJacobian.mjJAC_SPARSE
    opt.iterations = spec.solver_iterations
    opt.tolerance = 1e-8
    opt.gravity = [0.0, 0.0, -GRAVITY]
    mj.default.geom.solref = [spec.contact_timeconst, 1.0]


def edge_offsets(kappa_yaw: np.ndarray, eps_axial: np.ndarray, spec: ModeSpec) -> tuple[np.ndarray, np.ndarray]:
    """Downward protrusion (m) of the left and right bottom edges of each segment, from the Poisson effect.

    Axial strain at the lateral edges ``y = +-d/2``: ``eps = eps_axial -+ kappa_yaw d/2``; the vertical thickness there
    changes by ``-nu eps h``, half of it below the centre line, so the bottom edge moves down by ``-nu eps h / 2``.
    """
    half = 0.5 * spec.width
    eps_left = eps_axial - kappa_yaw * half
    eps_right = eps_axial + kappa_yaw * half
    k = -spec.poisson * 0.5 * spec.height
    return k * eps_left, k * eps_right


def build_model(spec: ModeSpec) -> tuple[mujoco.MjSpec, BeamLayout]:
    """The MjSpec of a mode: ground scene + beam + options (compiled by the caller)."""
    from beamloco.envs.scenes import add_scene

    mj = mujoco.MjSpec()
    mj.modelname = spec.name
    configure_options(mj, spec)
    add_scene(mj, spec)
    lay = add_beam(mj, spec)
    return mj, lay
