"""Helix geometry of the beam's formed shape (Fig 8): fit a helix to centre-line points, and the start pose of a beam
coiled round a vertical axis (PillarClimb, PipeClimb) or a horizontal wire (WireRoll).

A centre line whose curvature vector has constant magnitude ``kappa`` and turns about the line at ``k`` per metre in a
frame carried along without twist (what :class:`~beamloco.actuation.HelixWave` commands of bending-only joints) is a
helix of curvature ``kappa`` and torsion ``k``: radius ``R = kappa / (kappa^2 + k^2)``, axial advance ``b = k /
(kappa^2 + k^2)`` per radian round the axis.  All lengths in m, angles in rad.
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np

from beamloco.envs.gait import gait_targets
from beamloco.envs.modes import ModeSpec


@dataclasses.dataclass(frozen=True)
class HelixFit:
    """A helix fitted to points: axis direction (unit), a point on the axis, radius R (m) and axial advance b (m per
    radian round the axis, signed: > 0 right-handed about ``axis``)."""

    axis: np.ndarray
    centre: np.ndarray
    radius: float
    advance: float

    @property
    def curvature(self) -> float:
        """kappa = R / (R^2 + b^2) (1/m)."""
        return self.radius / (self.radius**2 + self.advance**2)

    @property
    def torsion(self) -> float:
        """tau = b / (R^2 + b^2) (1/m), signed as ``advance``."""
        return self.advance / (self.radius**2 + self.advance**2)


def helix_radius(kappa: float, k: float) -> float:
    """Radius (m) of the helix of curvature ``kappa`` and torsion ``k`` (1/m)."""
    return kappa / (kappa**2 + k**2)


def fit_helix(points: np.ndarray) -> HelixFit:
    """Least-squares helix through centre-line points ``(n, 3)`` sampled at equal arc steps (n >= 5).

    The axis is the direction the second differences are normal to (on a helix they point straight at the axis);
    in the plane normal to it the points lie on a circle (centre and radius by an algebraic least-squares fit); the
    axial coordinate against the unwrapped angle round the centre is a line whose slope is the advance."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 5:
        raise ValueError(f"points must have shape (n >= 5, 3), got {p.shape}")
    second = p[2:] - 2.0 * p[1:-1] + p[:-2]
    axis = np.linalg.svd(second, full_matrices=False)[2][-1]
    if axis @ (p[-1] - p[0]) < 0.0:  # orient the axis from the first point toward the last
        axis = -axis
    e1 = np.linalg.svd(second - np.outer(second @ axis, axis), full_matrices=False)[2][0]
    e1 -= (e1 @ axis) * axis
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    u, v, z = p @ e1, p @ e2, p @ axis
    # circle u^2 + v^2 = 2 a u + 2 c v + d
    a, c, d = np.linalg.lstsq(np.stack([2 * u, 2 * v, np.ones_like(u)], axis=1), u**2 + v**2, rcond=None)[0]
    radius = math.sqrt(max(d + a * a + c * c, 0.0))
    phi = np.unwrap(np.arctan2(v - c, u - a))
    advance = float(np.polyfit(phi, z, 1)[0])
    centre = a * e1 + c * e2 + float(np.mean(z - advance * phi) + advance * phi[0]) * axis
    return HelixFit(axis, centre, radius, advance)


def _rotation_onto(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The rotation matrix taking unit vector ``a`` onto unit vector ``b`` (Rodrigues; antiparallel: the half turn
    about x, which takes +-z to -+z and +-x to itself, so only used where a is off the x axis or b is z)."""
    v, c = np.cross(a, b), float(a @ b)
    vx = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    if c > -1.0 + 1e-12:
        return np.eye(3) + vx + vx @ vx / (1.0 + c)
    return np.diag([1.0, -1.0, -1.0]) if abs(b[0]) < 0.5 else np.diag([-1.0, -1.0, 1.0])


def _formed(model: mujoco.MjModel, data: mujoco.MjData, segment_bodies: np.ndarray, root_qpos: int,
            joint_qpos: np.ndarray, joint_angles: np.ndarray) -> tuple[np.ndarray, HelixFit]:
    """``qpos`` of the beam formed to ``joint_angles`` with its tail segment at the origin in the world's orientation
    (whichever segment carries the free joint, :attr:`ModeSpec.kinematic_root`), and the helix fitted to its segment
    centres."""
    qpos = model.qpos0.copy()
    qpos[joint_qpos] = joint_angles
    qpos[root_qpos : root_qpos + 7] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    tail = segment_bodies[0]
    if model.jnt_bodyid[_free_joint(model, root_qpos)] != tail:  # root elsewhere: move it so the tail sits as above
        rot = data.xmat[tail].reshape(3, 3).T
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, rot.ravel())
        qpos[root_qpos : root_qpos + 3] = -rot @ data.xpos[tail]
        qpos[root_qpos + 3 : root_qpos + 7] = quat
        data.qpos[:] = qpos
        mujoco.mj_kinematics(model, data)
    return qpos, fit_helix(data.xpos[segment_bodies])


def _free_joint(model: mujoco.MjModel, root_qpos: int) -> int:
    """The id of the free joint whose qpos starts at ``root_qpos``."""
    return int(np.flatnonzero((model.jnt_qposadr == root_qpos) & (model.jnt_type == mujoco.mjtJoint.mjJNT_FREE))[0])


def _place(model: mujoco.MjModel, data: mujoco.MjData, qpos: np.ndarray, root_qpos: int, rot: np.ndarray,
           shift: np.ndarray) -> np.ndarray:
    """``qpos`` with the free joint at ``root_qpos`` set to rotate the formed beam (:func:`_formed`) by ``rot`` about
    the origin and move it by ``shift``; kinematics run on it."""
    pos, formed = qpos[root_qpos : root_qpos + 3].copy(), qpos[root_qpos + 3 : root_qpos + 7].copy()
    if np.any(pos != 0.0) or np.any(formed != [1.0, 0.0, 0.0, 0.0]):  # a root other than the tail: compose
        mat = np.empty(9)
        mujoco.mju_quat2Mat(mat, formed)
        shift, rot = rot @ pos + shift, rot @ mat.reshape(3, 3)
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, rot.ravel())
    qpos[root_qpos : root_qpos + 3] = shift
    qpos[root_qpos + 3 : root_qpos + 7] = quat
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    return qpos


def coil_on_vertical_axis(
    model: mujoco.MjModel, data: mujoco.MjData, segment_bodies: np.ndarray, root_qpos: int, joint_qpos: np.ndarray,
    joint_angles: np.ndarray, bottom: float, head_down: bool = False,
) -> np.ndarray:
    """``qpos`` of the beam formed to ``joint_angles`` (rad or m per joint, at ``joint_qpos``) and placed with its
    helix axis on the world z axis, tail at the bottom (``head_down``: at the top), and its lowest box corner at
    height ``bottom`` (m).

    The formed shape's helix is fitted to the segment centres (:func:`fit_helix`); the free joint at ``root_qpos``
    (position, then quaternion w x y z) is set so the fitted axis maps onto x = y = 0."""
    qpos, fit = _formed(model, data, segment_bodies, root_qpos, joint_qpos, joint_angles)
    # rotation taking the fitted axis (tail -> head) to +z or -z, then the axis onto the origin
    rot = _rotation_onto(fit.axis, np.array([0.0, 0.0, -1.0 if head_down else 1.0]))
    qpos = _place(model, data, qpos, root_qpos, rot, -(rot @ fit.centre))
    qpos[root_qpos + 2] += bottom - _lowest_corner(model, data, segment_bodies)
    return qpos


def coil_on_wire(
    model: mujoco.MjModel, data: mujoco.MjData, segment_bodies: np.ndarray, root_qpos: int, joint_qpos: np.ndarray,
    joint_angles: np.ndarray, height: float, x: float = 0.0,
) -> np.ndarray:
    """``qpos`` of the beam formed to ``joint_angles`` and placed with its helix axis on a horizontal wire along +x
    at ``height`` (m) over y = 0, tail toward -x, its segment centres' mean at ``x`` (m) along the wire."""
    qpos, fit = _formed(model, data, segment_bodies, root_qpos, joint_qpos, joint_angles)
    rot = _rotation_onto(fit.axis, np.array([1.0, 0.0, 0.0]))
    qpos = _place(model, data, qpos, root_qpos, rot, np.array([0.0, 0.0, height]) - rot @ fit.centre)
    qpos[root_qpos] += x - float(data.xpos[segment_bodies][:, 0].mean())
    return qpos


def place_coil(spec: ModeSpec, model: mujoco.MjModel, data: mujoco.MjData, segment_bodies: np.ndarray, root_qpos: int,
               joint_qpos: np.ndarray, joint_angles: np.ndarray, offset: float = 0.0) -> np.ndarray:
    """``qpos`` of the coiled start of ``spec`` (:attr:`ModeSpec.coiled`) formed to ``joint_angles``: round the
    pillar or in the pipe, its lowest corner ``init_height + offset`` over the floor; round the wire, centred at
    ``x = offset``."""
    if spec.structure is None:  # round a horizontal wire
        return coil_on_wire(model, data, segment_bodies, root_qpos, joint_qpos, joint_angles,
                            spec.terrain.wire_height, offset)
    return coil_on_vertical_axis(model, data, segment_bodies, root_qpos, joint_qpos, joint_angles,
                                 spec.init_height + offset, spec.structure.head_down)


def _lowest_corner(model: mujoco.MjModel, data: mujoco.MjData, segment_bodies: np.ndarray) -> float:
    """Lowest z (m) of the segments' box geoms."""
    low = math.inf
    for b in segment_bodies:
        for g in range(model.body_geomadr[b], model.body_geomadr[b] + model.body_geomnum[b]):
            if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_BOX:
                continue
            half = model.geom_size[g]
            corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
            world = data.geom_xpos[g] + corners @ data.geom_xmat[g].reshape(3, 3).T
            low = min(low, float(world[:, 2].min()))
    return low


START_CLEARANCE = 0.002
"""Gap (m) between the coiled beam and the pillar or pipe at the start: it touches nothing but the floor."""


def coiled_start(env) -> np.ndarray:
    """``qpos`` of a beam that starts coiled round the pillar or inside the pipe of its spec, near the floor, or round
    its terrain's wire (:func:`place_coil`).

    The beam takes the helix of its pattern at t = 0 (of its main amplitude everywhere) scaled by the factor closest
    to 1 that leaves it :data:`START_CLEARANCE` clear of the pillar or the pipe (a coil whose own helix would cut into
    the pillar or the pipe wall starts opened or closed just enough not to; its actuators then press it on), with its
    axis on the pillar's or pipe's (world z, tail at the bottom, or the head for ``head_down``) and its lowest corner
    ``init_height`` above the floor, or on the wire's (world x at ``wire_height``, tail toward -x, centred along it).
    Scales tried: 0.05 .. 3 in steps of 0.01; none fits -> ``ValueError`` naming
    the radius.  Sets ``env.start_scale``."""
    spec, model, data = env.mode, env.model, env.data
    st = spec.structure
    if st is None:
        names = ["wire"]
    else:
        names = ["pillar"] if st.pillar_radius is not None else [f"pipe{i}" for i in range(st.pipe_pieces)]
    obstacles = [model.geom(n).id for n in names]
    boxes = [model.geom(f"box{i}").id for i in range(spec.n_segments)]
    # one uniform helix, of the main amplitude (PillarClimb's larger head amplitude forms once it runs: its own
    # helix has another axis and would start inside the pillar)
    uniform = dataclasses.replace(spec, pattern=dataclasses.replace(spec.pattern, head_amplitude=None))
    angles = gait_targets(uniform, env.layout.joint_s_bar, 0.0) * env.joint_ds
    best: tuple[float, np.ndarray] | None = None
    for scale in sorted(np.round(np.arange(0.05, 3.0 + 1e-9, 0.01), 2), key=lambda s: (abs(s - 1.0), s)):
        qpos = place_coil(spec, model, data, env.segment_bodies, env.root_qpos, env.joint_qpos, scale * angles)
        data.qpos[:] = qpos
        mujoco.mj_kinematics(model, data)
        gap = min(mujoco.mj_geomDistance(model, data, b, o, 1.0, None) for b in boxes for o in obstacles)
        if gap >= START_CLEARANCE:
            best = (scale, qpos)
            break
    if best is None:
        what = (f"wire_radius={spec.terrain.wire_radius:g} m" if st is None else
                f"pillar_radius={st.pillar_radius:g} m" if st.pillar_radius is not None
                else f"pipe_radius={st.pipe_radius:g} m")
        raise ValueError(f"{what}: the beam's helix does not fit round the pillar / in the pipe at any amplitude "
                         "scale 0.05-3 (a thinner pillar or wire, or a wider pipe)")
    env.start_scale = best[0]
    return best[1]
