"""The beam builder: a chain of N rigid box segments with curvature actuators, built with ``mujoco.MjSpec``.

Layout: segment 0 is the tail and carries the free joint; segment i+1 is a child of segment i, offset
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
  instead of the statically indeterminate load sharing of a rigid chain on a rigid floor; a stiff roll hinge on the
  foot (``spec.feet.foot_roll_sink``) does the same for the two edges of one segment when they are level (nu = 0).
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np

from beamloco.envs.constants import BOX_BITS, GRAVITY, GROUND_BITS
from beamloco.envs.media.base import Medium
from beamloco.envs.modes import ModeSpec, end_segments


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
    """Arc-length position s/L of each joint (tail = 0, head = 1): N - 1 of them, N round a ring (the closing
    joint at s/L = 1, i.e. 0)."""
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
        joint_s_bar=np.arange(1, spec.joints_per_dof + 1) / n,
        segment_s_bar=(np.arange(n) + 0.5) / n,
        edge_radius=0.1 * min(h, d),
    )


def _box_inertia(mass: float, a: float, b: float, c: float) -> list[float]:
    """Principal inertia of a solid box with full side lengths a, b, c."""
    return [mass * (b * b + c * c) / 12.0, mass * (a * a + c * c) / 12.0, mass * (a * a + b * b) / 12.0]


def segment_friction(spec: ModeSpec) -> np.ndarray:
    """Ground friction coefficient of each segment (tail region mu_1, head region, rest mu_2)."""
    n, k = spec.n_segments, end_segments(spec.n_segments, spec.end_fraction)
    mu = np.full(n, spec.friction)
    if spec.tail_friction is not None:
        mu[:k] = spec.tail_friction
    if spec.head_friction is not None:
        mu[n - k :] = spec.head_friction
    return mu


SECOND_BEAM_PREFIX = "beam2_"
"""Name prefix of the second beam's elements (bodies ``beam2_seg<i>``, joints ``beam2_pitch<i>``, ...)."""


def rest_shape(spec: ModeSpec) -> tuple[np.ndarray, np.ndarray]:
    """Stress-free planar shape of the beam: segment centres ``(N, 2)`` (m, xy) and tangent angles ``(N,)`` (rad).

    A straight beam lies along +x centred on the origin.  With ``rest_curvature_yaw = k`` neighbouring segments are
    turned by ``k ds`` about the vertical axis: an arc whose chord is along +x (tail tangent at ``-k L / 2``), with the
    mean of the segment centres at the origin.
    """
    n, ds = spec.n_segments, spec.segment_length
    k = spec.rest_curvature_yaw
    if k == 0.0:
        x = -spec.length / 2 + ds / 2 + ds * np.arange(n)
        return np.stack([x, np.zeros(n)], axis=1), np.zeros(n)
    angles = k * ds * (np.arange(n) - (n - 1) / 2)
    tangents = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    # centre i+1 = centre i + (ds / 2) (t_i + t_{i+1})
    steps = 0.5 * ds * (tangents[:-1] + tangents[1:])
    centres = np.vstack([np.zeros(2), np.cumsum(steps, axis=0)])
    return centres - centres.mean(axis=0), angles


def _zquat(angle: float) -> list[float]:
    return [math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)]


FOOT_FRACTION = 0.1
"""Share of a segment's mass carried by its foot (``contact="edges"``)."""


def add_beam(
    mj: mujoco.MjSpec,
    spec: ModeSpec,
    medium: Medium,
    rgba: np.ndarray | None = None,
    prefix: str = "",
    *,
    parent: mujoco.MjsBody | None = None,
    root_index: int = 0,
    root_pos: list[float] | None = None,
    root_hinge: dict | None = None,
) -> BeamLayout:
    """Add the beam of ``spec`` to ``mj``: by default its stress-free shape (:func:`rest_shape`) centred on the
    origin at the ``medium``'s rest height, with a free joint ``<prefix>root`` on segment 0; then one actuator per
    joint DOF.

    The kinematic tree grows from segment ``root_index`` toward both ends; the joint between segments ``i - 1`` and
    ``i`` is always named ``<prefix><dof><i>`` and has the same sign convention whichever of the two is the parent.
    ``parent`` / ``root_pos`` (in the parent's frame) / ``root_hinge`` (``dict(pos=..., axis=...)`` in the root
    segment's frame) attach the root segment to another body through a hinge ``<prefix>link`` instead of a free
    joint.  A ring's closure (:class:`beamloco.envs.parts.RingClosure`) is added by the scene parts: its joints are
    the N-th of every DOF, which the actuators here already name.
    """
    lay = layout(spec)
    n = lay.n
    if not 0 <= root_index < n:
        raise ValueError(f"root_index={root_index} must be in [0, {n - 1}]")
    rgba = body_colours(n) if rgba is None else rgba
    mu = segment_friction(spec)
    z0 = medium.rest_height(spec) + spec.init_height
    centres, angles = rest_shape(spec)
    bend_axis, turn = rest_turn(spec)
    bodies: dict[int, mujoco.MjsBody] = {}
    r = root_index
    for i in [*range(r, n), *range(r - 1, -1, -1)]:
        side = 1.0 if i > r else -1.0  # grows toward the head (joint at the child's tail end) or the tail
        if i == r:
            host = mj.worldbody if parent is None else parent
            pos = [float(centres[r, 0]), float(centres[r, 1]), z0] if root_pos is None else list(root_pos)
            quat = _zquat(float(angles[r])) if parent is None else [1.0, 0.0, 0.0, 0.0]
            if parent is None and (spec.ring or spec.init_tilt != 0.0):
                pos, quat = _standing_root_pose(spec)
        else:
            host = bodies[i - 1] if i > r else bodies[i + 1]
            pos, quat = child_pose(bend_axis, side * turn, side, lay.ds)
        body = bodies[i] = _add_segment(host, spec, lay, prefix, i, pos, quat, mu[i], rgba[i])
        if i == r and root_hinge is None:
            body.add_freejoint(name=f"{prefix}root")
        elif i == r:
            body.add_joint(name=f"{prefix}link", type=mujoco.mjtJoint.mjJNT_HINGE, **root_hinge)
        else:
            add_joints(body, spec, lay, prefix, i if side > 0 else i + 1, side, bend_axis, turn)
        body.add_geom(
            name=f"{prefix}box{i}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[lay.ds / 2, spec.width / 2, spec.height / 2],
            rgba=rgba[i],
            friction=[mu[i] if spec.feet is None else spec.self_friction, 0.0, 0.0],
            contype=BOX_BITS if spec.feet is not None else BOX_BITS | GROUND_BITS,
            conaffinity=BOX_BITS if spec.feet is not None else BOX_BITS | GROUND_BITS,
            condim=3,
            density=0.0,
        )
        medium.dress_segment(body, spec, lay.ds, prefix, i)
        if spec.feet is not None:
            _add_foot(body, spec, lay, prefix, i, mu[i])
    _add_actuators(mj, spec, lay, prefix)
    return lay


def rest_turn(spec: ModeSpec) -> tuple[str, float]:
    """The rest rotation (rad) of each segment relative to its tail-side neighbour and its axis: about z for an arc
    on the ground, about y (top face outward) for a ring standing up."""
    if spec.ring:
        return "pitch", 2.0 * math.pi / spec.n_segments
    return "yaw", spec.rest_curvature_yaw * spec.segment_length


def _segment_mass(spec: ModeSpec, lay: BeamLayout) -> float:
    """Mass (kg) of a segment's body: the whole segment, less its foot's share under edge contact."""
    return lay.segment_mass * (1.0 - (FOOT_FRACTION if spec.feet is not None else 0.0))


def _add_segment(host: mujoco.MjsBody, spec: ModeSpec, lay: BeamLayout, prefix: str, i: int, pos: list[float],
                 quat: list[float], mu: float, rgba: np.ndarray) -> mujoco.MjsBody:
    """Segment ``i``'s body under ``host``: explicit box inertia at its centre (its joints and geoms come next)."""
    body = host.add_body(name=f"{prefix}seg{i}", pos=pos)
    if quat != [1.0, 0.0, 0.0, 0.0]:
        body.quat = quat
    body.explicitinertial = True
    body.ipos = [0.0, 0.0, 0.0]  # MjSpec otherwise copies the body's pos into ipos
    body.iquat = [1.0, 0.0, 0.0, 0.0]
    m_body = _segment_mass(spec, lay)
    body.mass = m_body
    body.inertia = _box_inertia(m_body, lay.ds, spec.width, spec.height)
    return body


def _add_foot(body: mujoco.MjsBody, spec: ModeSpec, lay: BeamLayout, prefix: str, i: int, mu: float) -> None:
    """``contact="edges"``: segment ``i``'s foot on a soft, critically damped vertical slide, its stiff roll hinge
    and its two edge spheres (:class:`~beamloco.envs.modes.config.EdgeFeet`)."""
    feet, ds, d, h = spec.feet, lay.ds, spec.width, spec.height
    m_seg = lay.segment_mass
    m_body = _segment_mass(spec, lay)
    m_foot = m_seg * FOOT_FRACTION
    k_foot = m_body * GRAVITY / feet.foot_sink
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
        springref=-feet.foot_sink,
    )
    if feet.foot_roll_sink is not None:
        # Stiff roll hinge at the centre line: makes the split between two level edges determinate.  Its armature is
        # the roll inertia of the whole section (m_seg (d^2 + h^2) / 12): the foot alone is 20x lighter in roll,
        # which left CG at its 10-iteration cap 60 % off the converged speed at nu = +0.3; the relative roll stays
        # < 1e-3 rad, so the extra inertia (roll period ~8 ms) does not enter the gait.
        k_roll = m_body * GRAVITY * d * d / (4.0 * feet.foot_roll_sink)
        arm_roll = m_seg * (d * d + h * h) / 12.0
        i_roll = m_foot * (d * d + 4 * lay.edge_radius**2) / 12.0 + arm_roll
        foot.add_joint(
            name=f"{prefix}footroll{i}",
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=[1, 0, 0],
            stiffness=k_roll,
            armature=arm_roll,
            damping=2.0 * feet.foot_roll_damping * math.sqrt(k_roll * i_roll),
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
            friction=[mu, 0.0, 0.0],
            contype=GROUND_BITS,
            conaffinity=0,
            condim=3,
            density=0.0,
        )


def _add_actuators(mj: mujoco.MjSpec, spec: ModeSpec, lay: BeamLayout, prefix: str) -> None:
    """One position actuator per joint DOF, control = spontaneous curvature (1/m) or axial strain, gain = the
    material's stiffness, through a first-order response (``activation_time``)."""
    ds = lay.ds
    for dof in spec.dofs:
        limit = 2.0 * spec.strain_limit / (spec.height if dof == "pitch" else spec.width)
        if dof == "axial":
            limit = spec.strain_limit
        k = lay.stiffness(dof, spec.young)
        for i in range(1, spec.joints_per_dof + 1):
            act = mj.add_actuator(
                name=f"{prefix}{dof}{i}",
                target=f"{prefix}{dof}{i}",
                trntype=mujoco.mjtTrn.mjTRN_JOINT,
            )
            # gear 1/ds: actuator length = q/ds = curvature; kp = k ds^2 gives moment k (kappa0 ds - q)
            act.set_to_position(kp=k * ds * ds)
            act.gear = [1.0 / ds, 0, 0, 0, 0, 0]
            # first-order actuator response (activation_time): the actuator acts on its filtered target
            act.dyntype = mujoco.mjtDyn.mjDYN_FILTEREXACT
            act.dynprm = [spec.activation_time] + [0.0] * 9
            act.actlimited = False
            act.ctrllimited = True
            act.ctrlrange = [-limit, limit]


def _rotation(axis: str, angle: float) -> np.ndarray:
    """Rotation matrix by ``angle`` (rad) about local z (``"yaw"``) or local y (``"pitch"``)."""
    c, s = math.cos(angle), math.sin(angle)
    if axis == "yaw":
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def child_pose(axis: str, a: float, side: float, ds: float) -> tuple[list[float], list[float]]:
    """Position and orientation of a segment in its neighbour's frame, turned by its rest rotation ``a`` about
    ``axis``; the joint sits at the neighbour's end ``side * ds / 2`` (side = +1 toward the head)."""
    c, s = math.cos(a), math.sin(a)
    if axis == "yaw":
        return [side * (ds / 2 + ds / 2 * c), side * ds / 2 * s, 0.0], _zquat(a)
    return [side * (ds / 2 + ds / 2 * c), 0.0, -side * ds / 2 * s], [math.cos(a / 2), 0.0, math.sin(a / 2), 0.0]


def _standing_root_pose(spec: ModeSpec) -> tuple[list[float], list[float]]:
    """World pose of segment 0 for a ring (the top of the ring, heading +x, the ring's lowest face on z = 0) or a
    beam tilted up by ``init_tilt`` about its tail end (tail end centred on x = 0 for an upright beam, its lowest
    corner on z = 0)."""
    n, ds, h = spec.n_segments, spec.segment_length, spec.height
    if spec.ring:
        apothem = 0.5 * ds / math.tan(math.pi / n)  # centre of the N-gon to each segment's centre
        return [0.0, 0.0, 2.0 * apothem + 0.5 * h + spec.init_height], [1.0, 0.0, 0.0, 0.0]
    t = spec.init_tilt
    tail = np.array([-0.5 * spec.length * math.cos(t), 0.0, 0.5 * h * abs(math.cos(t)) + spec.init_height])
    centre = tail + 0.5 * ds * np.array([math.cos(t), 0.0, math.sin(t)])
    return centre.tolist(), [math.cos(-t / 2), 0.0, math.sin(-t / 2), 0.0]


def add_joints(
    body: mujoco.MjsBody, spec: ModeSpec, lay: BeamLayout, prefix: str, index: int, side: float, bend_axis: str,
    turn: float,
) -> None:
    """The joints between a segment ``body`` and its parent, named ``<prefix><dof><index>``.

    Their axes are the beam's material axes at the joint, i.e. halfway between the two segments' rest orientations:
    the relative rotation of a head-ward child is Q(turn / 2) J_1(q_1) ... J_n(q_n) Q(turn / 2) (Q: rest turn about
    ``bend_axis``), second-order accurate for a pre-curved beam (with the joint axes of the child frame,
    Q(turn) J_1 ... J_n, a pre-curved beam bent out of plane turned at half the converged rate at N = 40).  A
    tail-ward child (side = -1) carries the inverse, Q(-turn) prod_k R(-Q(turn / 2) a_k, q_k): the same joints in
    reverse order, axes negated, so q keeps its meaning (curvature * ds) whichever segment is the parent.

    A joint that bends in both planes (pitch and yaw hinges in sequence) turns its child by R_y(a) R_z(b), which is
    the material rotation exp(a y + b z) up to a twist ab / 2 about the axis.  Along a helix (Fig 8) that twist has
    the same sign over half a wavelength and builds into a travelling wobble of the frames (the radius of an N = 40
    helix then spans 62-96 mm instead of 77, references/helix.py), so every other joint takes the two hinges in the
    opposite order, R_z(b) R_y(a), whose twist is -ab / 2: neighbours cancel to third order.
    """
    ds = lay.ds
    dofs = list(spec.dofs)
    if index % 2 and "pitch" in dofs and "yaw" in dofs:  # every other joint: yaw before pitch (see below)
        i, j = dofs.index("pitch"), dofs.index("yaw")
        dofs[i], dofs[j] = dofs[j], dofs[i]
    dofs = dofs if side > 0 else dofs[::-1]
    half = _rotation(bend_axis, -side * turn / 2)
    for dof in dofs:
        k = lay.stiffness(dof, spec.young)
        jtype = mujoco.mjtJoint.mjJNT_SLIDE if dof == "axial" else mujoco.mjtJoint.mjJNT_HINGE
        axis = np.array({"pitch": [0.0, 1.0, 0.0], "yaw": [0.0, 0.0, 1.0], "axial": [1.0, 0.0, 0.0]}[dof])
        axis = side * (half @ axis)
        body.add_joint(
            name=f"{prefix}{dof}{index}",
            type=jtype,
            axis=axis.tolist(),
            pos=[-side * ds / 2, 0.0, 0.0],
            damping=k * spec.damping_time,
        )


def body_colours(n: int) -> np.ndarray:
    """The paper's colouring: cyan at the tail (s = 0) to orange at the head (s = L)."""
    cyan, orange = np.array([0.0, 0.8, 0.9, 1.0]), np.array([1.0, 0.55, 0.1, 1.0])
    t = np.linspace(0.0, 1.0, n)[:, None]
    return (1 - t) * cyan + t * orange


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


def second_beam(spec: ModeSpec) -> ModeSpec | None:
    """The second (sled) beam of ``spec`` as a beam spec of its own (length ``sled.beam2_length``, the first beam's
    segment length rounded to a whole number of segments), or None for a single beam."""
    if spec.sled is None:
        return None
    return dataclasses.replace(spec, length=spec.sled.beam2_length, n_segments=spec.beam2_segments, sled=None)


def link_segment(spec: ModeSpec, s_bar: float) -> tuple[int, float]:
    """The segment holding arc-length station ``s_bar`` and the station's x in that segment's frame (m)."""
    n, ds = spec.n_segments, spec.segment_length
    k = min(int(s_bar * n), n - 1)
    return k, s_bar * spec.length - (k + 0.5) * ds
