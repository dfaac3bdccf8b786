"""The one environment class: every beamloco mode is a :class:`BeamEnv` built from a :class:`ModeSpec`."""

from __future__ import annotations

import math
from typing import Any

import gymnasium
import mujoco
import numpy as np
from gymnasium import spaces

from beamloco.actuation import excitation_mask
from beamloco.envs.beam import SECOND_BEAM_PREFIX, edge_offsets, layout, second_beam
from beamloco.envs.gait import gait_targets
from beamloco.envs.helix import coiled_start, place_coil
from beamloco.envs.media.base import BeamHandles
from beamloco.envs.model import build_model
from beamloco.envs.modes import ModeSpec, make_spec
from beamloco.envs.view import BeamView
from beamloco.progress import Working

# MuJoCo warnings that mean the physics can no longer be trusted; they end the episode (truncated=True).
FATAL_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_CONTACTFULL,
    mujoco.mjtWarning.mjWARN_CNSTRFULL,
    mujoco.mjtWarning.mjWARN_INERTIA,
)

_N_WARN = max(int(w) for w in FATAL_WARNINGS) + 1
"""``data.warning.number[:_N_WARN]`` covers every fatal warning: the step compares that slice as one list."""
MAX_SUBSTEPS = 64
"""Finest refinement of the physics step under fast motion (``ModeSpec.max_step_rotation``): timestep / 64."""
REFINE_MARGIN = 2.0
"""A refined env step resolves this many times the rate that asked for it (r = the power of two at or above
``REFINE_MARGIN * rate * timestep / max_step_rotation``): the refinement is chosen after an env step for the next,
and under bang-bang a segment's rate can double within one control period.  Without the margin the turn-overs'
whipping, a few env steps each under-resolved, pumped energy until they diverged (TurnOverLeft seed 0: 65 kJ after
27 s); calm motion (``rate * timestep <= max_step_rotation``) is never refined, so the paper gaits are not."""
SPEED_LIMIT = 1.0e3
"""Largest norm of qvel (m/s and rad/s) accepted as physics: nothing in these modes moves faster than a few m/s, and
a solver blow-up can grow to 1e17 J without MuJoCo's own (1e10) check firing.  Beyond it the episode truncates."""
_SPEED_LIMIT2 = SPEED_LIMIT * SPEED_LIMIT


def _contiguous_view(array: np.ndarray, index: np.ndarray) -> np.ndarray | None:
    """``array[index]`` as a view when the indices are consecutive (one chain), else None (a sled: index it)."""
    if index.size and np.all(np.diff(index) == 1):
        return array[int(index[0]) : int(index[-1]) + 1]
    return None


class BeamEnv(gymnasium.Env):
    """A soft elastic beam (chain of N rigid segments) driven by surface-strain patterns, for one paper mode.

    Create through Gymnasium, with flat overrides of the mode's :class:`~beamloco.envs.modes.ModeSpec` fields or of
    its pattern's fields::

        env = gymnasium.make("beamloco/Slither-v0", poisson=0.3, n_waves=3, n_segments=40)

    Bad values raise ``ValueError`` naming the parameter and its allowed range.

    **Action space** (``action_mode``):

    * ``"curvature"`` (default): ``Box(-1, 1, (n_dofs * (N - 1),))`` (``N`` joints per DOF round a ring), the
      spontaneous curvature (or axial strain) target of every joint, for each DOF of the mode in order, tail to head;
      +-1 is the material's limit ``2 strain_limit / h`` (1/m; ``strain_limit`` for axial).  The beam's own
      stiffness pulls each joint toward it.
    * ``"gait"``: ``Box(-1, 1, (3,))`` = (amplitude, rate, bias): the paper pattern scaled by ``1 + amplitude``,
      played at ``2**rate`` times its frequency, plus a uniform curvature ``bias * strain_limit / h`` on the first
      DOF (steering).  The zero action is the paper gait.

    A sled (``sled`` set, Figs 5c-h) has a second beam whose actuators are not in the action: they follow
    the first beam's command at the same s/L, scaled to ``beam2_load`` times its central angles (0: passive).

    The paper's open-loop gait is ``beamloco.paper_gait(env)``.

    A damaged beam (``disabled``, Fig 12) keeps the full action space; the actuators of its damaged stretches get 0
    whatever the action asks, so a policy can be tested on the same interface with part of its body failed.

    **Observation** (float64): joint curvatures / strains normalised by the action limit, every actuated joint (a
    sled's second beam included; n_dofs * (N-1) for one beam); their rates times the period over the same limit;
    centre-of-mass velocity in the heading frame (forward, lateral, vertical; m/s); yaw rate (rad/s);
    centre-of-mass height (m); the world's up axis (+z, against gravity) in the tail segment's frame (3); the gait
    phase as (sin, cos) of 2 pi t / P (2).  (``beamloco.dm`` names these blocks.)  The positions, orientations and
    the centre-of-mass velocity are MuJoCo's kinematics of the last physics step's start (``mj_step`` integrates
    after computing them), one timestep behind the joint angles and rates; the reward's positions lag alike.

    **Reward** = ``reward_forward + reward_ctrl`` (both in ``info``):
    ``reward_forward = forward_reward_weight * (x_com(t+dt) - x_com(t)) / dt`` (m/s along the beam's initial axis,
    positive toward the head) and ``reward_ctrl = -ctrl_cost_weight * sum(action**2)``.

    **Starting state**: the straight beam (or the arc of ``rest_curvature_yaw``, chord along +x; a sled's second beam
    parallel on the -y side) resting on the ground along +x, head at ``x = +L/2``, at rest, with uniform
    noise of ``reset_noise_scale`` on joint angles (rad; not on a ring's, which would open it) and on the horizontal
    position (m); raised by ``init_height``.  A ring (``ring``) stands on the floor, a tilted beam (``init_tilt``)
    on its tail end.  In water (``medium="water"``) it floats at its buoyant equilibrium or hangs neutrally buoyant
    0.5 m deep; in sand (``"sand"``) it lies buried in the shipped (or cached) settled bed, which every reset
    restores; ``"rft"`` holds it at the same depth.

    **Media** (``medium``, Fig 10): water acts through MuJoCo's ellipsoid fluid model on one slice per segment; sand
    through free grains in MuJoCo contact, or granular resistive forces as per-segment dampers; what MuJoCo does not
    model natively (surface buoyancy, the RFT dampers) is set once per control step (:mod:`beamloco.envs.media`).
    The swimming modes reward progress toward the tail (``forward_reward_weight = -1``): undulatory swimmers move
    against their wave.

    **Episode end**: never terminates; the time limit comes only from ``max_episode_steps`` (registered as the
    mode's ``episode_cycles``).  A MuJoCo warning (divergence, bad accelerations, full contact buffers), a
    non-finite state, a runaway velocity or motion too fast even for ``timestep / MAX_SUBSTEPS`` truncates the
    episode (``truncated=True``, ``info["physics_warning"]`` names it).

    **Step refinement**: fast motion (the fastest segment turning, or an axial joint straining, by more than
    ``max_step_rotation`` per ``timestep``: :meth:`step_rate2`) runs the next env step's physics at ``timestep / r``
    with the same control period, r resolving twice the rate (``REFINE_MARGIN``); ``info["substeps"]`` is the r the
    step used (1 for the paper gaits but a few steps of the jumps' landings and of WallClimb's start, up to
    ``MAX_SUBSTEPS`` = 64 under bang-bang actions).

    **Measurements**: :meth:`measurements` (named, SI).

    **Model handles** (public, read them, do not rebind them): ``model``, ``data``, ``mode`` (the spec), ``layout``
    (:class:`~beamloco.envs.beam.BeamLayout`), ``medium`` and ``between_steps`` (:mod:`beamloco.envs.media`),
    ``segment_bodies`` / ``all_segment_bodies`` (body ids, tail to head; both beams of a sled), ``root_body``,
    ``root_qpos``, ``joint_qpos`` / ``joint_ds`` (qpos address and segment length of every actuated joint, in
    actuator order), ``n_beam_actuators``, ``ctrl_limit``, ``edge_left`` / ``edge_right`` / ``edge_rest_z`` (the edge
    spheres' geom ids and rest heights, ``contact="edges"``).  **Step phases** (what :meth:`step` runs, public for the
    dm_control task): :meth:`begin_step`, :meth:`advance`, :meth:`end_step`.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(
        self,
        mode: str | ModeSpec = "Slither",
        render_mode: str | None = None,
        action_mode: str = "curvature",
        render_width: int = 640,
        render_height: int = 480,
        **overrides: Any,
    ) -> None:
        self.mode = make_spec(mode, **overrides)
        if action_mode not in ("curvature", "gait"):
            raise ValueError(f"action_mode={action_mode!r} must be 'curvature' or 'gait'")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode={render_mode!r} must be None or 'rgb_array'")
        self.action_mode = action_mode
        self.render_mode = render_mode
        self.render_size = (int(render_height), int(render_width))
        """(height, width) of rendered frames (px)."""
        self.mjspec, self.layout, self.medium = build_model(self.mode)
        # a bed of thousands of grains compiles for tens of seconds (MuJoCo's compiler: time grows with bodies x
        # DOFs): say so while it runs (silent when it is quick)
        with Working(f"beamloco: compiling {self.mode.name}'s model ({len(self.mjspec.bodies)} bodies)"):
            self.model = self.mjspec.compile()
        self.data = mujoco.MjData(self.model)
        self.metadata = {"render_modes": ["rgb_array"], "render_fps": int(round(1.0 / self.mode.control_dt))}
        self._resolve_ids()

        spec = self.mode
        n_act = self.n_beam_actuators
        if action_mode == "curvature":
            self.action_space = spaces.Box(-1.0, 1.0, (self.ctrl_limit.size,), dtype=np.float32)
        else:
            self.action_space = spaces.Box(-1.0, 1.0, (3,), dtype=np.float32)
        obs_dim = 2 * n_act + 3 + 1 + 1 + 3 + 2
        self.observation_space = spaces.Box(-np.inf, np.inf, (obs_dim,), dtype=np.float64)
        self._view: BeamView | None = None  # created on the first frame()
        self._phase = 0.0
        self._com0 = np.zeros(3)
        self._heading0 = 0.0
        self._ctrl_rate_scale = spec.period / self._act_limit
        # constants of the hot path (step / observation)
        self._action_shape = self.action_space.shape
        self._edges = spec.contact == "edges"
        self._ring = spec.ring
        self._forward_weight = spec.forward_reward_weight / spec.control_dt
        self._warn_counts: list[int] = [0] * _N_WARN  # warning counters at the last check
        self._n_obs_joint = n_act
        self._obs = np.zeros(obs_dim)
        self._q_scale = 1.0 / (self.joint_ds * self._act_limit)
        self._qd_scale = self._ctrl_rate_scale / self.joint_ds
        # views into MjData (they stay valid: MjData never reallocates) and buffers, so that the hot path makes no
        # property lookups and no temporaries
        d = self.data
        self._v_qvel = d.qvel
        # the beam's own DOFs: the last block of qvel (a sand bed's grains, built before the beam, come first); the
        # step refinement and the runaway check look at the beam, not at grains knocked about by it
        self._v_qvel_beam = d.qvel[self._root_dof :]
        self._v_warn = d.warning.number[:_N_WARN]
        self._v_com = d.subtree_com[self.root_body]
        self._v_linvel = d.subtree_linvel[self.root_body]
        self._v_tilt = d.xmat[self.root_body, 6:9]  # world z in the tail frame (third row of its xmat)
        self._v_head_pos, self._v_tail_pos = d.xpos[self._head_body], d.xpos[self._tail_body]
        self._v_head_mat, self._v_tail_mat = d.xmat[self._head_body], d.xmat[self._tail_body]
        self._v_qj = _contiguous_view(d.qpos, self.joint_qpos)
        self._v_qdj = _contiguous_view(d.qvel, self._joint_dof)
        self._yaw_dof = self._root_dof + 5
        self._action = np.zeros(self.action_space.shape)
        # curvature actions write MuJoCo's ctrl in place: the first beam's block, then a sled's follower block
        self._direct_ctrl = action_mode == "curvature"
        n_drive = self.ctrl_limit.size
        self._v_ctrl1, self._v_ctrl2 = d.ctrl[:n_drive], d.ctrl[n_drive : self.n_beam_actuators]
        self._v_ctrl = d.ctrl[: self.n_beam_actuators]
        self._phase_rate = 2.0 * math.pi / spec.period
        # step refinement under fast motion: the fastest segment's turn rate (rad/s) and the fastest axial strain
        # rate (1/s), squared, above which the next env step subdivides the physics step
        self._dt = spec.timestep
        self._rate2_resolved = (spec.max_step_rotation / spec.timestep) ** 2
        self._init_rates()
        self._substeps = 1
        self.between_steps = self.medium.between_steps(BeamHandles(
            self.model, self.data, spec, self.layout.ds, self.layout.segment_mass, self.segment_bodies,
            self.all_segment_bodies))
        """The medium's between-step model (surface buoyancy, granular resistive forces), or None."""
        self.start_scale = 1.0
        """Amplitude scale of the coiled start shape (PillarClimb, PipeClimb: see
        :func:`~beamloco.envs.helix.coiled_start`)."""
        # start coiled round the pillar / in the pipe (not through qpos0: MuJoCo measures hinge angles from it)
        self._start_qpos = coiled_start(self) if spec.coiled else None

    # ------------------------------------------------------------------------------------------------ model ids
    def _resolve_ids(self) -> None:
        m, spec, n = self.model, self.mode, self.mode.n_segments
        self.segment_bodies = np.array([m.body(f"seg{i}").id for i in range(n)])
        self._head_body, self._tail_body = int(self.segment_bodies[-1]), int(self.segment_bodies[0])
        root = m.joint("root")
        self.root_body = int(m.jnt_bodyid[root.id])  # the tree's root: its subtree is the whole body
        self.root_qpos = int(m.jnt_qposadr[root.id])
        self._root_dof = int(m.jnt_dofadr[root.id])
        # every actuated joint, in actuator order (first beam: each DOF tail to head; then the second beam)
        # the beam's actuators come first and drive joints; a medium may add its own after them (sand "rft": the
        # granular resistance as dampers on the segments, envs/media/rft.py), which the action and observation leave out
        joint_act = m.actuator_trntype == mujoco.mjtTrn.mjTRN_JOINT
        self.n_beam_actuators = nb = int(np.count_nonzero(joint_act))
        if not np.all(joint_act[:nb]):
            raise RuntimeError("the beam's joint actuators must come before any other actuator")
        act_joint = m.actuator_trnid[:nb, 0]
        self.joint_qpos = m.jnt_qposadr[act_joint].astype(int)
        self._joint_dof = m.jnt_dofadr[act_joint].astype(int)
        self._act_limit = self.model.actuator_ctrlrange[:nb, 1].copy()
        self._ds = self.layout.ds
        self.joint_ds = np.full(nb, self._ds)  # joint coordinate / ds = curvature (or strain)
        # the sled's second beam: its segments and the fixed map from the first beam's command to its actuators
        spec2 = second_beam(spec)
        n_drive = len(spec.dofs) * spec.joints_per_dof
        self.all_segment_bodies = self.segment_bodies
        self._follow: np.ndarray | None = None
        if spec2 is not None:
            n2 = spec2.n_segments
            body2 = [m.body(f"{SECOND_BEAM_PREFIX}seg{i}").id for i in range(n2)]
            self.all_segment_bodies = np.concatenate([self.segment_bodies, body2])
            lay2 = layout(spec2)
            self._follow = _follower_map(spec, self.layout.joint_s_bar, lay2.joint_s_bar)
            self._follow_limit = self._act_limit[n_drive:].copy()
            self.joint_ds[n_drive:] = lay2.ds
        self.ctrl_limit = self._act_limit[:n_drive].copy()
        """Limits (physical units) of the actuators the action drives: the first beam's; +-1 maps to these."""
        # damaged and stiffened stretches (ModeSpec.disabled, .stiffened): their actuators get 0 whatever the action
        # asks (1 = excited)
        unexcited = spec.disabled + spec.stiffened
        self._drive = np.tile(excitation_mask(self.layout.joint_s_bar, unexcited), len(spec.dofs)).astype(float)
        self._ctrl_scale = self.ctrl_limit * self._drive
        self._drive2 = None
        if spec2 is not None and unexcited:
            self._drive2 = np.tile(excitation_mask(lay2.joint_s_bar, unexcited), len(spec2.dofs)).astype(float)
        if spec.contact == "edges":
            self.edge_left = np.array([m.geom(f"edgeL{i}").id for i in range(n)])
            self.edge_right = np.array([m.geom(f"edgeR{i}").id for i in range(n)])
            self.edge_rest_z = m.geom_pos[self.edge_left, 2].copy()
            self._yaw_slice = self._dof_slice("yaw")
            self._axial_slice = self._dof_slice("axial")

    def _init_rates(self) -> None:
        """Views for :meth:`step_rate2` (the segments' angular velocities, the axial joints' speeds over their
        segment length) and the factor that bounds it by ``|qvel|^2`` (the cheap test of every step)."""
        m, d = self.model, self.data
        segs = self.all_segment_bodies
        self._v_omega = _contiguous_view(d.cvel, segs)  # cvel rows: (angular, linear) velocity, world frame
        self._omega_rows = segs
        self._omega2 = np.zeros(segs.size)
        joint_type = m.jnt_type[m.dof_jntid[self._root_dof :]]
        n_hinge = int(np.count_nonzero(joint_type == mujoco.mjtJoint.mjJNT_HINGE))
        slide = m.jnt_type[m.actuator_trnid[: self.n_beam_actuators, 0]] == mujoco.mjtJoint.mjJNT_SLIDE
        self._axial_dof = self._joint_dof[slide]
        self._axial_scale = 1.0 / self.joint_ds[slide]
        # |omega_i| <= |omega_root| + sum of the hinge rates on the path to segment i <= sqrt(1 + n_hinge) |qvel|,
        # and an axial rate / ds <= |qvel| / ds: below |qvel|^2 * bound nothing can need refining (the paper gaits'
        # steps stop at this one multiplication)
        bound = 1.0 + n_hinge
        if self._axial_dof.size:
            bound = max(bound, float(np.max(self._axial_scale)) ** 2)
        self._rate_bound2 = bound

    def step_rate2(self) -> float:
        """The rate the step refinement resolves, squared: the largest of every segment's angular speed (rad/s)
        and every axial joint's speed over its segment length (strain rate, 1/s), at the last physics step's start
        (MuJoCo's ``cvel``, which ``mj_step`` computes before it integrates).  Each is a body's own rotation (or
        strain) per second, whatever the beam's N, unlike the norm of the whole ``qvel``, which grows with N and
        adds m/s to rad/s."""
        w = self.data.cvel[self._omega_rows, :3] if self._v_omega is None else self._v_omega[:, :3]
        o2 = self._omega2
        np.einsum("ij,ij->i", w, w, out=o2)
        rate2 = float(o2.max())
        if self._axial_dof.size:
            rate2 = max(rate2, float(np.max(np.square(self._v_qvel[self._axial_dof] * self._axial_scale))))
        return rate2

    def _dof_slice(self, dof: str) -> slice | None:
        if dof not in self.mode.dofs:
            return None
        k = self.mode.dofs.index(dof)
        n1 = self.mode.joints_per_dof
        return slice(k * n1, (k + 1) * n1)

    # ------------------------------------------------------------------------------------------- gym interface
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        m, d, spec = self.model, self.data, self.mode
        mujoco.mj_resetData(m, d)
        if self._start_qpos is not None:
            d.qpos[:] = self._start_qpos
        noise = spec.reset_noise_scale
        if noise > 0:
            if spec.ring:  # random joint angles would open a ring (its closure is a weld); only the position is noisy
                self.np_random.uniform(-noise, noise, self.joint_qpos.size)  # same random stream as an open beam
            else:
                d.qpos[self.joint_qpos] += self.np_random.uniform(-noise, noise, self.joint_qpos.size)
            xy = self.np_random.uniform(-noise, noise, 2)
            if spec.coiled:  # round a pillar / in a pipe: the noisy coil placed on the axis again, lifted by the noise
                d.qpos[:] = place_coil(spec, m, d, self.segment_bodies, self.root_qpos, self.joint_qpos,
                                       d.qpos[self.joint_qpos].copy(), abs(xy[0]))
            else:
                d.qpos[self.root_qpos : self.root_qpos + 2] += xy
        self._phase = 0.0
        self._substeps = 1
        m.opt.timestep = self._dt
        self.update_contact_geometry()
        if self.between_steps is not None:
            self.between_steps.reset()
        mujoco.mj_forward(m, d)
        self._com0 = self.com().copy()
        self._x0 = float(self._com0[0])
        self._heading0 = self.heading()
        self._warn_counts = self.data.warning.number[:_N_WARN].tolist()
        return self.observation(), self._info(float(self.com()[0]))

    def step(self, action):
        # The hot path: every line here costs against raw mj_step (bench overhead); checks are one dot product each,
        # MjData is read through views cached at construction, and the action is clipped into a buffer.  Three
        # phases, which beamloco.dm's task and physics call one by one (the same dynamics under dm_control).
        reward_ctrl, x_before = self.begin_step(action)
        r = self.advance(self.mode.frame_skip)
        return self.end_step(reward_ctrl, x_before, r)

    def begin_step(self, action: Any) -> tuple[float, float]:
        """Before the physics: the action checked and written to ``ctrl``, the Poisson edge heights, the medium's
        between-step forces.  Returns the control reward and the centre of mass's x (m) before the step."""
        a = self._checked_action(action)
        self._write_ctrl(a)
        x_before = float(self._v_com[0])
        if self._edges:
            self.update_contact_geometry()
        if self.between_steps is not None:
            self.between_steps.before_step()
        return -self.mode.ctrl_cost_weight * float(a @ a), x_before

    def advance(self, nstep: int) -> int:
        """``nstep`` physics steps of the mode's timestep, each as ``r`` steps of ``timestep / r`` under fast motion
        (``r`` chosen after the previous env step); returns ``r``."""
        m, d, r = self.model, self.data, self._substeps
        if r == 1:
            mujoco.mj_step(m, d, nstep=nstep)
        else:  # fast motion: the same control period in r times finer physics steps
            m.opt.timestep = self._dt / r
            try:
                mujoco.mj_step(m, d, nstep=nstep * r)
            finally:
                m.opt.timestep = self._dt
        return r

    def end_step(self, reward_ctrl: float, x_before: float, r: int):
        """After the physics (refined ``r`` times): reward, physics checks (and the next step's refinement),
        observation and info -- the Gymnasium step's return value."""
        x_com = float(self._v_com[0])
        reward_forward = self._forward_weight * (x_com - x_before)
        qvel = self._v_qvel_beam
        warnings = self._physics_check(float(qvel @ qvel), r)
        info = self._info(x_com)
        info["reward_forward"] = reward_forward
        info["reward_ctrl"] = reward_ctrl
        info["substeps"] = r
        obs = self.observation()
        if warnings:
            info["reward_forward"] = 0.0
            info["physics_warning"] = warnings
            obs = np.nan_to_num(obs, nan=0.0, posinf=0.0, neginf=0.0)
            return obs, reward_ctrl, False, True, info
        return obs, reward_forward + reward_ctrl, False, False, info

    def step_parts(self, action: Any) -> dict[str, Any]:
        """The Python parts of :meth:`step` (physics aside) as callables at the current state, named, for the
        overhead study to time one by one (``beamloco study overhead``): the action check and clip, the control
        written, the Poisson edge update, the physics check (at a calm state it changes nothing), the observation."""
        clipped = self._checked_action(action).copy()
        qvel = self._v_qvel_beam
        return {
            "action checks + clip": lambda: self._checked_action(action),
            "ctrl from action": lambda: self._write_ctrl(clipped),
            "Poisson edge update": self.update_contact_geometry,
            "warning check": lambda: self._physics_check(float(qvel @ qvel), 1),
            "observation": self.observation,
        }

    def _checked_action(self, action: Any) -> np.ndarray:
        """``action`` validated (shape, finite) and clipped to [-1, 1], in the env's buffer."""
        action = np.asarray(action)
        if action.shape != self._action_shape:
            raise ValueError(f"action has shape {action.shape}, expected {self._action_shape}")
        if not math.isfinite(float(action @ action)):  # NaN or inf anywhere (or |a| > 1e19 in float32, clipped)
            bad = np.flatnonzero(~np.isfinite(action))
            if bad.size:
                raise ValueError(
                    f"action contains non-finite values at indices {bad.tolist()}: {action[bad].tolist()}"
                )
        a = self._action
        return np.minimum(np.maximum(action, -1.0, out=a), 1.0, out=a)

    def _write_ctrl(self, a: np.ndarray) -> None:
        """MuJoCo ``ctrl`` for the clipped action ``a``; curvature actions are written in place."""
        if self._direct_ctrl:
            np.multiply(a, self._ctrl_scale, out=self._v_ctrl1)
            if self._follow is not None:  # the sled's second beam follows, clipped to its own limits
                c2, lim = self._v_ctrl2, self._follow_limit
                np.matmul(self._follow, self._v_ctrl1, out=c2)
                np.minimum(np.maximum(c2, -lim, out=c2), lim, out=c2)
                if self._drive2 is not None:
                    c2 *= self._drive2
        else:
            self._v_ctrl[:] = self.actuator_controls(a)

    def actuator_controls(self, action: np.ndarray) -> np.ndarray:
        """MuJoCo ``ctrl`` (physical units, every actuator) for a valid, clipped ``action``; a sled's second beam
        follows the first beam's command (``beam2_load``).  In ``action_mode="gait"`` this advances the gait phase."""
        ctrl = self._ctrl_from_action(action) * self._drive
        if self._follow is not None:
            lim = self._follow_limit
            c2 = np.minimum(np.maximum(self._follow @ ctrl, -lim), lim)
            ctrl = np.concatenate([ctrl, c2 if self._drive2 is None else c2 * self._drive2])
        return ctrl

    def _ctrl_from_action(self, action: np.ndarray) -> np.ndarray:
        if self.action_mode == "curvature":
            return action * self.ctrl_limit
        spec = self.mode
        amp, rate, bias = action
        self._phase += spec.control_dt / spec.period * 2.0**rate
        ctrl = gait_targets(spec, self.layout.joint_s_bar, self._phase, scale=1.0 + amp)
        n1 = spec.joints_per_dof
        ctrl[:n1] += 0.5 * bias * self.ctrl_limit[:n1]
        return np.clip(ctrl, -self.ctrl_limit, self.ctrl_limit)

    def update_contact_geometry(self) -> None:
        """Poisson edge heights from the current shape (once per control step, vectorised)."""
        if self.mode.contact != "edges":
            return
        q = self.data.qpos[self.joint_qpos] / self._ds
        n = self.mode.n_segments
        kappa = np.zeros(n)
        if self._yaw_slice is not None:
            kappa = joint_to_segment(q[self._yaw_slice])
        eps = np.zeros(n) if self._axial_slice is None else joint_to_segment(q[self._axial_slice])
        down_l, down_r = edge_offsets(kappa, eps, self.mode)
        self.model.geom_pos[self.edge_left, 2] = self.edge_rest_z - down_l
        self.model.geom_pos[self.edge_right, 2] = self.edge_rest_z - down_r

    def _physics_check(self, v2: float, r: int) -> list[str] | None:
        """After a step (``v2 = |qvel|^2``, ``r`` its refinement): new fatal MuJoCo warnings (MuJoCo catches
        non-finite states itself: BADQACC/BADQPOS/BADQVEL, and resets the state), a runaway |qvel| beyond SPEED_LIMIT,
        and the next step's refinement -- one list compare and three float compares when all is well."""
        warnings = None
        if self._v_warn.tolist() != self._warn_counts or v2 > _SPEED_LIMIT2:
            warnings = self._new_warnings(v2)
        if r != 1 or v2 * self._rate_bound2 > self._rate2_resolved:
            rate2 = self.step_rate2()
            if rate2 > self._rate2_resolved or r != 1 or not math.isfinite(rate2):
                warnings = self._refine(rate2, warnings)
        return warnings

    def _refine(self, rate2: float, warnings: list[str] | None) -> list[str] | None:
        """Choose the next env step's refinement r (a power of two) so that the fastest segment turns (or strains)
        at most ``max_step_rotation`` per physics step of ``timestep / r`` (``rate2``: :meth:`step_rate2`); motion too
        fast even for ``timestep / MAX_SUBSTEPS`` ends the episode, named."""
        rate = math.sqrt(rate2)
        need = rate * self._dt / self.mode.max_step_rotation
        if need <= 1.0:
            r = 1
        elif need <= MAX_SUBSTEPS:
            r = min(MAX_SUBSTEPS, 1 << math.ceil(math.log2(REFINE_MARGIN * need)))
        else:  # too fast (or non-finite)
            r = MAX_SUBSTEPS
            warnings = warnings or [  # (a diverged state already has its warning)
                f"motion too fast for the timestep: the fastest segment turns at {rate:.3g} rad/s, "
                f"{rate * self._dt / r:.3g} rad per physics step even at timestep / {MAX_SUBSTEPS} "
                f"(max_step_rotation = {self.mode.max_step_rotation:g} rad); lower timestep"
            ]
        self._substeps = r
        return warnings

    def _new_warnings(self, v2: float) -> list[str]:
        """Names of the fatal MuJoCo warnings raised since the last call (MuJoCo itself catches non-finite
        states: it raises BADQACC/BADQPOS/BADQVEL and resets the state), and a runaway velocity (``v2 = |qvel|^2``)."""
        counts = self._v_warn.tolist()
        new = [w.name for w in FATAL_WARNINGS if counts[int(w)] > self._warn_counts[int(w)]]
        if v2 > _SPEED_LIMIT2:
            new.append(
                f"velocity above {SPEED_LIMIT:g} (m/s or rad/s): the solution diverged (lower timestep, or "
                "max_step_rotation if it was raised)"
            )
        self._warn_counts = counts
        return new

    def observation(self) -> np.ndarray:
        d, k, o = self.data, self._n_obs_joint, self._obs
        qj, qdj = self._v_qj, self._v_qdj
        np.multiply(d.qpos[self.joint_qpos] if qj is None else qj, self._q_scale, out=o[:k])
        np.multiply(d.qvel[self._joint_dof] if qdj is None else qdj, self._qd_scale, out=o[k : 2 * k])
        mujoco.mj_subtreeVel(self.model, d)
        vx, vy, vz = self._v_linvel.tolist()
        heading = self.heading()
        c, s = math.cos(heading), math.sin(heading)
        phase = self._phase_rate * d.time
        gx, gy, gz = self._v_tilt.tolist()
        o[2 * k :] = (
            c * vx + s * vy,
            -s * vx + c * vy,
            vz,
            self._v_qvel[self._yaw_dof],  # yaw rate
            self._v_com[2],  # centre-of-mass height
            gx,
            gy,
            gz,
            math.sin(phase),
            math.cos(phase),
        )
        return o.copy()

    def _info(self, x_com: float) -> dict:
        return {"time": self.data.time, "x_com": x_com, "displacement": x_com - self._x0}

    # -------------------------------------------------------------------------------------------- measurements
    @property
    def dt(self) -> float:
        """Control period (s): simulated time per :meth:`step`, ``timestep * frame_skip`` (as Gymnasium's MuJoCo
        environments name it)."""
        return self.mode.control_dt

    def com(self) -> np.ndarray:
        """Centre of mass of the beam (m, world)."""
        return self.data.subtree_com[self.root_body]

    def com_velocity(self) -> np.ndarray:
        """Centre-of-mass velocity of the beam (m/s, world)."""
        mujoco.mj_subtreeVel(self.model, self.data)
        return self.data.subtree_linvel[self.root_body].copy()

    def head(self) -> np.ndarray:
        """Position of the head end (s = L) of the beam's centre line (m)."""
        b = self.segment_bodies[-1]
        return self.data.xpos[b] + self.data.xmat[b].reshape(3, 3)[:, 0] * (0.5 * self._ds)

    def tail(self) -> np.ndarray:
        """Position of the tail end (s = 0) of the beam's centre line (m)."""
        b = self.segment_bodies[0]
        return self.data.xpos[b] - self.data.xmat[b].reshape(3, 3)[:, 0] * (0.5 * self._ds)

    def lowest_point(self) -> float:
        """Height (m) of the lowest corner of any segment box (of both beams of a sled); > 0 means the beam is off the
        ground."""
        rot = self.data.xmat[self.all_segment_bodies].reshape(-1, 3, 3)
        half = np.array([0.5 * self._ds, 0.5 * self.mode.width, 0.5 * self.mode.height])
        return float(np.min(self.data.xpos[self.all_segment_bodies, 2] - np.abs(rot[:, 2, :]) @ half))

    def ground_contacts(self) -> int:
        """Number of active contacts between the body and the scene (geoms of the world body: floor, walls, ...);
        0 means airborne."""
        d = self.data
        if d.ncon == 0:
            return 0
        bodies = self.model.geom_bodyid[d.contact.geom[: d.ncon]]
        return int(np.count_nonzero(np.any(bodies == 0, axis=1)))

    def segment_quaternions(self) -> np.ndarray:
        """World orientation (w, x, y, z) of every segment, shape (N, 4) (both beams of a sled: first beam, then the
        second).  Segment axes: local x = tangent toward the head, y = lateral (left), z = up when lying flat."""
        return self.data.xquat[self.all_segment_bodies].copy()

    def heading(self) -> float:
        """Yaw (rad) of the tail-to-head axis, 0 along +x (= head() - tail(), on the hot path of every step).  A ring,
        whose head meets its tail, heads where it rolls: perpendicular to its axis (the segments' common lateral
        axis y), ``y x z_world``, 0 along +x at the start."""
        if self._ring:
            rt = self._v_tail_mat.tolist()  # local y = second column of xmat: entries 1, 4 (x, y)
            return math.atan2(-rt[1], rt[4])
        half = 0.5 * self._ds
        ph, pt = self._v_head_pos.tolist(), self._v_tail_pos.tolist()
        rh, rt = self._v_head_mat.tolist(), self._v_tail_mat.tolist()
        # the segments' local x axes are the first columns of xmat (entries 0 and 3 in the flat row-major layout)
        vx = ph[0] - pt[0] + half * (rh[0] + rt[0])
        vy = ph[1] - pt[1] + half * (rh[3] + rt[3])
        return math.atan2(vy, vx)

    def displacement(self) -> float:
        """Centre-of-mass displacement (m) since reset along the initial axis (+x, toward the head)."""
        return float(self.com()[0] - self._com0[0])

    def cycles(self) -> float:
        """Elapsed gait periods."""
        return self.data.time / self.mode.period

    def gait_cycles(self) -> float:
        """Gait cycles played: in ``action_mode="gait"`` the pattern's phase (periods of the pattern as played, at
        ``2**rate`` times its frequency), else :meth:`cycles`."""
        return self._phase if self.action_mode == "gait" else self.cycles()

    def measurements(self) -> dict[str, Any]:
        """Named measurements (SI): time (s), com / head / tail (m, xyz), heading (rad), heading_change (rad,
        unwrapped is up to the caller), displacement (m, +x), lateral (m, +y), cycles, efficiency (eta = |displacement|
        per cycle / body length), height (m, centre of mass), speed (m/s, mean along +x)."""
        t = float(self.data.time)
        cyc = self.cycles()
        disp = self.displacement()
        com = self.com().copy()
        return {
            "time": t,
            "com": com,
            "head": self.head().copy(),
            "tail": self.tail().copy(),
            "heading": self.heading(),
            "heading_change": _wrap(self.heading() - self._heading0),
            "displacement": disp,
            "lateral": float(com[1] - self._com0[1]),
            "cycles": cyc,
            "efficiency": abs(disp) / cyc / self.mode.length if cyc > 0 else 0.0,
            "height": float(com[2]),
            "speed": disp / t if t > 0 else 0.0,
        }

    # --------------------------------------------------------------------------------------------------- render
    def render(self):
        """An RGB frame ``(render_height, render_width, 3)`` (uint8) from a camera that tracks the centre of mass, or
        None unless ``render_mode="rgb_array"``.  Off-screen through ``MUJOCO_GL`` (EGL by default); see
        :mod:`beamloco.envs.view`."""
        if self.render_mode != "rgb_array":
            return None
        return self.frame()

    def frame(self, title: str | None = None) -> np.ndarray:
        """The current state drawn from the tracking camera (whatever ``render_mode``), ``title`` burned in."""
        if self._view is None:
            self._view = self.make_view(*self.render_size)
        return self._view.render(self.data, self.com(), title)

    def make_view(self, height: int, width: int) -> BeamView:
        """A new renderer, camera and marks of this env's model, ``height`` x ``width`` px, its medium's backdrop
        (close it after use)."""
        return BeamView(self.model, self.mode, self.all_segment_bodies, self.layout.ds, height, width,
                        self.medium.backdrop(self.mode))

    def close(self) -> None:
        if self._view is not None:
            self._view.close()
            self._view = None


def _follower_map(spec: ModeSpec, s1: np.ndarray, s2: np.ndarray) -> np.ndarray:
    """Linear map from the first beam's actuator command to the second beam's (``beam2_load``).

    Per DOF, the second beam's joint at ``s2`` gets the first beam's command linearly interpolated at the same s/L,
    times ``beam2_load``; bending commands are also scaled by ``L1 / L2`` so that a part of the second beam bends to
    ``beam2_load`` times the central angle of the same part of the first beam (the "same loading theta_max" of
    Fig 5c for beams of different lengths).
    """
    n1, n2 = s1.size, s2.size
    interp = np.zeros((n2, n1))
    for j, s in enumerate(s2):
        k = int(np.clip(np.searchsorted(s1, s) - 1, 0, n1 - 2))
        w = float(np.clip((s - s1[k]) / (s1[k + 1] - s1[k]), 0.0, 1.0))
        interp[j, k], interp[j, k + 1] = 1.0 - w, w
    ratio = spec.length / spec.sled.beam2_length
    blocks = [interp * spec.sled.beam2_load * (1.0 if dof == "axial" else ratio) for dof in spec.dofs]
    out = np.zeros((len(blocks) * n2, len(blocks) * n1))
    for b, block in enumerate(blocks):
        out[b * n2 : (b + 1) * n2, b * n1 : (b + 1) * n1] = block
    return out


def joint_to_segment(per_joint: np.ndarray) -> np.ndarray:
    """Per-segment value from the N-1 joint values: mean of the two neighbouring joints (one at the ends)."""
    out = np.empty(per_joint.size + 1)
    out[0], out[-1] = per_joint[0], per_joint[-1]
    out[1:-1] = 0.5 * (per_joint[:-1] + per_joint[1:])
    return out


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi
