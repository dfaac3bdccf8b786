"""Many beams in one batched MuJoCo Warp model: a Gymnasium ``VectorEnv`` of ``num_envs`` worlds of one mode.

``gymnasium.make_vec("beamloco/Crawl-v0", num_envs=1024, vectorization_mode="vector_entry_point", device="cuda")``
returns a :class:`WarpVecEnv`; ``device="cpu"`` runs MuJoCo Warp's CPU device (no GPU: development and the tests).
Without ``device`` the id's vector entry point gives what ``vectorization_mode="sync"`` gives (C MuJoCo, one
:class:`~beamloco.envs.beam_env.BeamEnv` per world), so plain ``gymnasium.make_vec(id, num_envs)`` is unchanged.

**Arrays**: observations, rewards, terminations and truncations are ``torch`` tensors on the env's device (float32,
bool), and actions are taken as tensors (or anything ``torch.as_tensor`` reads); ``numpy=True`` returns numpy
arrays instead (a copy to the host every step: for tools that take numpy, at that cost).  Torch because the GPU learners
(rsl-rl, skrl, SB3) consume tensors; they are zero-copy views of MuJoCo Warp's arrays (``warp.to_torch``).  MuJoCo
Warp computes in float32, so the spaces are float32 too.

**What runs where, per step**: the action is clipped and scaled into ``ctrl`` (the same map as
:class:`BeamEnv`'s curvature actions), ``frame_skip`` MuJoCo Warp steps, then the observation, the reward terms,
the runaway check and the time limit, all on the device.  The one host round trip per step is the step refinement's
decision: the next step's subdivision r (as :class:`BeamEnv`'s, from the fastest segment's turn rate) is chosen per
*batch*, the largest any world needs, which costs one scalar read; a world that needs more than
``MAX_SUBSTEPS`` is truncated with its warning, as in :class:`BeamEnv`.  Resets (``reset`` and the autoreset of
worlds whose episode ended) run :class:`BeamEnv`'s own reset on the host for those worlds, so a world reset with
seed s starts exactly where ``BeamEnv`` reset with seed s starts, then upload that state.

**Autoreset**: Gymnasium 1.x's default (next-step): the step after a world's episode ended resets it and returns its
first observation with reward 0, ignoring its action.  ``autoreset_mode=AutoresetMode.SAME_STEP`` (what GPU learners
such as skrl, rsl-rl and MuJoCo Playground's expect: no step is spent on a reset) resets a world in the step that
ended its episode and returns its first observation, the last one in ``info["final_obs"]`` (rows of the worlds in
``info["_final_obs"]``).  **Episode end**: the id's ``max_episode_steps`` (truncation,
per world), a non-finite state or a velocity above ``SPEED_LIMIT`` (truncation); never termination.

**Supported**: the modes on the ground, on a structure or in water with body contact or the Poisson edge contact, and
curvature actions.  The edge contact's sphere heights are written per world on the device before every control step
(``Model.geom_pos`` batched: every world has its own), from that world's shape, as :class:`BeamEnv` writes its own.
A sled's second beam follows the first's command on the device (:class:`BeamEnv`'s follower map), and
``medium="rft"``'s dampers get their coefficients per world on the device from the same RFT law
(:func:`beamloco.laws.rft.rft_damping` over the tensors).  What MuJoCo Warp or this backend cannot do yet raises
``NotImplementedError`` naming it: a floating beam's surface buoyancy, the DEM bed, the rough ground's height field,
``action_mode="gait"``.

Install: ``pip install 'beamloco[warp]'`` (``make warp``): ``mujoco-warp`` and ``warp-lang`` at the lock's releases.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import gymnasium
import mujoco
import numpy as np
from gymnasium import spaces

from beamloco import versions
from beamloco.envs.beam_env import MAX_SUBSTEPS, REFINE_MARGIN, SPEED_LIMIT, BeamEnv
from beamloco.envs.gait import gait_targets
from beamloco.envs.media.rft import GranularForces
from beamloco.laws.rft import rft_damping
from beamloco.envs.modes import MODES, ModeSpec, make_spec

DEVICES = ("cpu", "cuda")
"""Device names accepted (``"cuda:1"`` names a GPU by index)."""
CONTACTS_PER_GEOM = 4
"""Contact slots per world per colliding geom (``nconmax = CONTACTS_PER_GEOM * ngeom``, at least 64): a box on the
floor makes up to four.  The buffers are checked after every step: an overflow raises with the fix."""
ROWS_PER_CONTACT = 4
"""Constraint rows per contact slot (pyramidal friction with condim 3: 4; elliptic: 3)."""


def _imports():
    try:
        import mujoco_warp
        import torch
        import warp
    except ImportError as err:
        raise ImportError(
            f"the MuJoCo Warp backend needs mujoco-warp, warp-lang and torch ({err.name} is missing): "
            "pip install 'beamloco[warp]' (or make warp)") from err
    return warp, mujoco_warp, torch


def unsupported(spec: ModeSpec, action_mode: str = "curvature", env: BeamEnv | None = None) -> str | None:
    """Why mode ``spec`` cannot run on this backend (None: it can): from the spec alone, then, given the built
    C-backend ``env``, from what its medium adds between steps."""
    if action_mode != "curvature":
        return f"action_mode={action_mode!r} (only 'curvature' on the MuJoCo Warp backend)"
    if spec.medium == "sand":
        # measured with the refusal lifted (docs/warp.md, scripts/warp_dem_probe.py): the suite's 3 cm test bed
        # steps and swims 5 % less far than on C; the default bed does not load on a 24 GB machine: put_model
        # builds a dense nv x nv index map of the mass matrix, whatever the contact buffers
        return ("the DEM sand bed (medium='sand': the default bed's grains are free bodies, and MuJoCo Warp's "
                "put_model builds a dense nv x nv index map of the mass matrix, 4 nv^2 bytes on the host; its 3 cm "
                "test bed swims 5 % less far than on C, docs/warp.md)")
    if spec.terrain is not None and spec.terrain.rough_rms:
        # measured before it was refused: SlitherRough's batched worlds left the C trajectory by 0.04 and 0.31 m
        # within 1 s of the paper gait where C moved 6 mm (MuJoCo Warp 4.1.0's convex height-field contacts)
        return f"the rough ground's height field (rough_rms={spec.terrain.rough_rms:g} m)"
    if env is not None and env.between_steps is not None and not isinstance(env.between_steps, GranularForces):
        return (f"the {spec.medium!r} medium's between-step forces (a floating beam's surface buoyancy scales each "
                "segment's fluid coefficients per world: MuJoCo Warp's put_model cannot batch geom_fluid)")
    return None


def _local_axis(q: Any, k: int) -> tuple[Any, Any, Any]:
    """The world components of a body's local x (``k = 0``) or y (``k = 1``) axis from its quaternions ``q``
    (w, x, y, z in the last dimension): a column of the rotation matrix."""
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    if k == 0:
        return 1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)
    return 2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)


class _TorchArrays:
    """The numpy names :func:`beamloco.laws.rft.rft_damping` uses, over torch tensors on one device (its ``xp``)."""

    def __init__(self, torch: Any, device: Any) -> None:
        self._torch, self._device = torch, device
        self.hypot, self.sqrt, self.abs, self.where = torch.hypot, torch.sqrt, torch.abs, torch.where

    def asarray(self, x: Any, dtype: Any = None) -> Any:
        return self._torch.as_tensor(x, dtype=self._torch.float32, device=self._device)

    def maximum(self, x: Any, floor: float) -> Any:
        return self._torch.clamp(x, min=floor)

    def broadcast_to(self, x: Any, shape: tuple[int, ...]) -> Any:
        return x.broadcast_to(shape)


class WarpVecEnv(gymnasium.vector.VectorEnv):
    """``num_envs`` worlds of mode ``mode`` (with ``overrides``) stepping together in MuJoCo Warp on ``device``."""

    metadata = {"autoreset_mode": gymnasium.vector.AutoresetMode.NEXT_STEP}

    def __init__(self, mode: str = "Crawl", num_envs: int = 1, device: str = "cuda",
                 max_episode_steps: int | None = None, nconmax: int | None = None, njmax: int | None = None,
                 action_mode: str = "curvature",
                 autoreset_mode: gymnasium.vector.AutoresetMode | str = gymnasium.vector.AutoresetMode.NEXT_STEP,
                 numpy: bool = False, **overrides: Any) -> None:
        if not (isinstance(num_envs, int) and num_envs >= 1):
            raise ValueError(f"num_envs={num_envs!r} must be a whole number >= 1")
        if not (isinstance(device, str) and device.split(":")[0] in DEVICES):
            raise ValueError(f"device={device!r}: one of {', '.join(DEVICES)} (or 'cuda:<index>')")
        if max_episode_steps is not None and not (isinstance(max_episode_steps, int) and max_episode_steps >= 1):
            raise ValueError(f"max_episode_steps={max_episode_steps!r} must be a whole number >= 1 or None")
        modes = (gymnasium.vector.AutoresetMode.NEXT_STEP, gymnasium.vector.AutoresetMode.SAME_STEP)
        try:
            autoreset_mode = gymnasium.vector.AutoresetMode(autoreset_mode)
        except ValueError:
            autoreset_mode = None
        if autoreset_mode not in modes:
            raise ValueError(f"autoreset_mode: one of {', '.join(m.value for m in modes)}")
        self.metadata = {**self.metadata, "autoreset_mode": autoreset_mode}
        if not isinstance(numpy, bool):
            raise ValueError(f"numpy={numpy!r} must be True or False")
        self.numpy = numpy
        """Return numpy arrays (copied to the host every step) instead of the device's tensors."""
        wp, mjw, torch = _imports()
        self._wp, self._mjw, self._torch = wp, mjw, torch
        spec = make_spec(mode, **overrides)
        why = unsupported(spec, action_mode)  # before building: a DEM bed takes minutes to load
        if why:
            raise NotImplementedError(f"{spec.name} on MuJoCo Warp: {why} is not supported yet")
        self.template = BeamEnv(spec, action_mode=action_mode)
        """The C-backend env of the same spec: its model, ids and scales, and the resets of every world."""
        why = unsupported(spec, action_mode, self.template)
        if why:
            raise NotImplementedError(f"{spec.name} on MuJoCo Warp: {why} is not supported yet")
        env, m = self.template, self.template.model
        self.mode = env.mode
        self.versions = versions.versions_record(*versions.WARP)
        """The releases this env runs under, MuJoCo Warp's and Warp's among them."""
        self.num_envs = num_envs
        self.device = device
        self.max_episode_steps = max_episode_steps
        self.single_action_space = spaces.Box(-1.0, 1.0, env.action_space.shape, dtype=np.float32)
        self.single_observation_space = spaces.Box(-np.inf, np.inf, env.observation_space.shape, dtype=np.float32)
        self.action_space = gymnasium.vector.utils.batch_space(self.single_action_space, num_envs)
        self.observation_space = gymnasium.vector.utils.batch_space(self.single_observation_space, num_envs)
        ncollide = int(np.count_nonzero((m.geom_contype != 0) | (m.geom_conaffinity != 0)))
        self.nconmax = int(nconmax or max(64, CONTACTS_PER_GEOM * ncollide))
        self.njmax = int(njmax or ROWS_PER_CONTACT * self.nconmax + 6 * m.neq + m.njnt)
        env.reset(seed=0)
        with wp.ScopedDevice(device), warnings.catch_warnings():
            # the floor's friction is 0 by design: MuJoCo takes the larger of a pair's coefficients (fricmix
            # "max", MuJoCo Warp's too), so the segment's acts and the floor's 0 never reaches a contact
            warnings.filterwarnings("ignore", message=r"geom \d+: friction\[0\] \(0\.0\) < MJ_MINMU")
            self.mw = self._put_model(mjw, m, env, num_envs)
            self.mw.opt.warn_overflow = 0  # checked after every step (_overflows), not printed per world
            self.dw = mjw.put_data(m, env.data, nworld=num_envs, nconmax=self.nconmax, njmax=self.njmax)
        t = lambda a: wp.to_torch(a)  # noqa: E731  (zero-copy views)
        d = self.dw
        self._qpos, self._qvel, self._ctrl, self._time = t(d.qpos), t(d.qvel), t(d.ctrl), t(d.time)
        self._subtree_com, self._subtree_linvel = t(d.subtree_com), t(d.subtree_linvel)
        self._xpos, self._xquat, self._cvel = t(d.xpos), t(d.xquat), t(d.cvel)
        self._timestep = t(self.mw.opt.timestep)
        dev = self._qpos.device
        f32 = dict(device=dev, dtype=torch.float32)
        idx = dict(device=dev, dtype=torch.long)
        self._joint_qpos = torch.as_tensor(env.joint_qpos, **idx)
        self._joint_dof = torch.as_tensor(env._joint_dof, **idx)
        self._q_scale = torch.as_tensor(env._q_scale, **f32)
        self._qd_scale = torch.as_tensor(env._qd_scale, **f32)
        self._ctrl_scale = torch.as_tensor(env._ctrl_scale, **f32)
        self._segments = torch.as_tensor(env.all_segment_bodies, **idx)
        self._axial_dof = torch.as_tensor(env._axial_dof, **idx)
        self._axial_scale = torch.as_tensor(env._axial_scale, **f32)
        self._root_body, self._root_dof = env.root_body, env._root_dof
        self._head, self._tail = env._head_body, env._tail_body
        self._n_drive = env.ctrl_limit.size
        self._dt = float(env.mode.timestep)
        self._forward_weight = float(env._forward_weight)
        self._ctrl_cost = float(env.mode.ctrl_cost_weight)
        self._phase_rate = float(env._phase_rate)
        ov = mjw.OverflowType
        self._buffer_bits = int(ov.NEFC | ov.NJMAX_NNZ | ov.BROADPHASE | ov.NARROWPHASE | ov.CCD | ov.HFIELD
                                | ov.NVMAX | ov.EPA_HORIZON)
        self._follow = None
        if env._follow is not None:  # a sled's second beam follows the first's command (BeamEnv._write_ctrl)
            drive2 = env._drive2 if env._drive2 is not None else np.ones(len(env._follow_limit))
            self._follow = (torch.as_tensor(env._follow.T, **f32), torch.as_tensor(env._follow_limit, **f32),
                            torch.as_tensor(drive2, **f32))
        self._granular = None
        if isinstance(env.between_steps, GranularForces):  # medium="rft": the same law, every world at once
            g = env.between_steps
            self._granular = (g, torch.as_tensor(g.bodies, **idx),
                              torch.as_tensor(m.body_rootid[g.bodies], **idx), _TorchArrays(torch, dev))
        self._edges = None
        if env.mode.contact == "edges":  # the Poisson edge heights, per world (Model.geom_pos batched)
            self._edges = (self._geom_pos_z(), torch.as_tensor(env.edge_left, **idx),
                           torch.as_tensor(env.edge_right, **idx), torch.as_tensor(env.edge_rest_z, **f32))
            self._yaw = env._yaw_slice
            self._axial = env._axial_slice
        self._gait: Any = False  # the paper gait's table on the device, made when first asked (_gait_table)
        self._substeps = 1
        self._steps = torch.zeros(num_envs, **idx)
        self._autoreset = torch.zeros(num_envs, device=dev, dtype=torch.bool)
        self._rngs: list[np.random.Generator] = []
        self._x0 = torch.zeros(num_envs, **f32)

    @staticmethod
    def _put_model(mjw: Any, m: Any, env: BeamEnv, num_envs: int) -> Any:
        """The device model.  With the Poisson edge contact, every world gets its own geom positions (the edge
        spheres move with each world's shape), and the C model's disabled midphase is cleared on the way: C MuJoCo's
        midphase tests a body's bounding-volume tree built at compile time, which a lowered edge sphere leaves, so
        the C backend switches it off; MuJoCo Warp has no midphase (its broadphase bounds each geom where it is now)
        and refuses the bit."""
        if env.mode.contact != "edges":
            return mjw.put_model(m)
        flags = int(m.opt.disableflags)
        m.opt.disableflags = flags & ~int(mujoco.mjtDisableBit.mjDSBL_MIDPHASE)
        try:
            return mjw.put_model(m, batch_sizes={"geom_pos": num_envs})
        finally:
            m.opt.disableflags = flags

    def _geom_pos_z(self):
        """Every world's geom heights in their bodies (m), a view of the batched ``Model.geom_pos``."""
        return self._wp.to_torch(self.mw.geom_pos)[..., 2]

    def _update_edges(self) -> None:
        """:meth:`BeamEnv.update_contact_geometry` for every world: the left and right bottom edges lowered by the
        Poisson effect of the current curvature and axial strain (:func:`beamloco.envs.beam.edge_offsets`)."""
        if self._edges is None:
            return
        torch, spec = self._torch, self.mode
        z, left, right, rest = self._edges
        q = self._qpos[:, self._joint_qpos] / self.template.layout.ds

        def per_segment(j):  # BeamEnv's joint_to_segment: the mean of the two neighbouring joints, one at the ends
            return torch.cat([j[:, :1], 0.5 * (j[:, :-1] + j[:, 1:]), j[:, -1:]], dim=1)

        n = spec.n_segments
        zero = torch.zeros((self.num_envs, n), device=q.device, dtype=q.dtype)
        kappa = per_segment(q[:, self._yaw]) if self._yaw is not None else zero
        eps = per_segment(q[:, self._axial]) if self._axial is not None else zero
        half, k = 0.5 * spec.width, -spec.poisson * 0.5 * spec.height
        z[:, left] = rest - k * (eps - kappa * half)
        z[:, right] = rest - k * (eps + kappa * half)

    def _set_granular_damping(self) -> None:
        """:class:`~beamloco.envs.media.rft.GranularForces` for every world: the rft dampers' coefficients from
        each segment's current velocity and depth, by the same law (:func:`beamloco.laws.rft.rft_damping`, here
        on the device's tensors), once per control step."""
        if self._granular is None:
            return
        torch = self._torch
        g, bodies, roots, xp = self._granular
        n = len(g.bodies)
        # each segment's local x axis (MuJoCo Warp keeps quaternions, not xmat)
        tangent = torch.stack(_local_axis(self._xquat[:, bodies], 0), dim=-1)
        w = self._cvel[:, bodies]
        arm = self._xpos[:, bodies] - self._subtree_com[:, roots]
        v = w[..., 3:] + torch.cross(w[..., :3], arm, dim=-1)  # segment_velocities: the origins' velocities
        depth = g.surface - self._xpos[:, bodies, 2]
        c_t, c_n = rft_damping(tangent.reshape(-1, 3), v.reshape(-1, 3), depth.reshape(-1), g.area, g.law, g.v_eps,
                               xp=xp)
        self._ctrl[:, g.first : g.first + n] = c_t.reshape(self.num_envs, n)
        self._ctrl[:, g.first + n : g.first + 2 * n] = c_n.reshape(self.num_envs, n)

    # ----------------------------------------------------------------------------------------------- resets
    def _reset_worlds(self, worlds: list[int]) -> None:
        """Reset the given worlds: :class:`BeamEnv`'s reset on the host with each world's generator, uploaded."""
        torch, env = self._torch, self.template
        qpos, qvel = [], []
        for i in worlds:
            env.np_random = self._rngs[i]
            env.reset()
            qpos.append(env.data.qpos.copy())
            qvel.append(env.data.qvel.copy())
        sel = torch.as_tensor(worlds, device=self._qpos.device, dtype=torch.long)
        mask = self._wp.array(np.isin(np.arange(self.num_envs), worlds), dtype=bool, device=self.device)
        with self._wp.ScopedDevice(self.device):
            self._mjw.reset_data(self.mw, self.dw, reset=mask)
        self._qpos[sel] = torch.as_tensor(np.array(qpos), dtype=torch.float32, device=self._qpos.device)
        self._qvel[sel] = torch.as_tensor(np.array(qvel), dtype=torch.float32, device=self._qpos.device)
        self._time[sel] = 0.0
        self._steps[sel] = 0
        self._update_edges()  # (BeamEnv's reset sets them from the start's shape too)
        with self._wp.ScopedDevice(self.device):
            self._mjw.forward(self.mw, self.dw)
            self._mjw.subtree_vel(self.mw, self.dw)
        self._x0[sel] = self._subtree_com[sel, self._root_body, 0]

    def reset(self, *, seed: int | list[int] | None = None, options: dict | None = None):
        """Reset every world: seeds ``seed + i`` (or the list's), Gymnasium's vector convention."""
        super().reset(seed=seed if isinstance(seed, int) or seed is None else None)
        if seed is None:
            seeds = [None] * self.num_envs
        elif isinstance(seed, int):
            seeds = [seed + i for i in range(self.num_envs)]
        else:
            if len(seed) != self.num_envs:
                raise ValueError(f"seed: {len(seed)} seeds for {self.num_envs} worlds")
            seeds = list(seed)
        if seed is not None or not self._rngs:
            self._rngs = [np.random.default_rng(s) for s in seeds]
        self._reset_worlds(list(range(self.num_envs)))
        self._substeps = 1
        self._timestep[:] = self._dt
        self._autoreset[:] = False
        return self._out(self._observation()), {}

    # ----------------------------------------------------------------------------------------------- step
    def step(self, actions: Any):
        torch = self._torch
        dev = self._qpos.device
        a = torch.as_tensor(actions, dtype=torch.float32, device=dev)
        if a.shape != self.action_space.shape:
            raise ValueError(f"actions have shape {tuple(a.shape)}, expected {self.action_space.shape}")
        if not bool(torch.isfinite(a).all()):
            bad = torch.nonzero(~torch.isfinite(a))[:5].tolist()
            raise ValueError(f"actions contain non-finite values (first [world, index]: {bad})")
        a = a.clamp(-1.0, 1.0)
        restart = torch.nonzero(self._autoreset).flatten().tolist()
        self._ctrl[:, : self._n_drive] = a * self._ctrl_scale
        if self._follow is not None:  # the second beam: the first's command mapped onto its joints, clipped
            follow_t, limit, drive2 = self._follow
            c2 = (self._ctrl[:, : self._n_drive] @ follow_t).clamp(-limit, limit) * drive2
            self._ctrl[:, self._n_drive : self._n_drive + c2.shape[1]] = c2
        x_before = self._subtree_com[:, self._root_body, 0].clone()
        self._update_edges()  # once per control step, from the shape at its start, as BeamEnv
        self._set_granular_damping()
        r = self._substeps
        self._timestep[:] = self._dt / r
        with self._wp.ScopedDevice(self.device):
            for _ in range(self.mode.frame_skip * r):
                self._mjw.step(self.mw, self.dw)
            self._mjw.subtree_vel(self.mw, self.dw)
        self._timestep[:] = self._dt
        badqacc = self._overflows()
        x_com = self._subtree_com[:, self._root_body, 0]
        reward_forward = self._forward_weight * (x_com - x_before)
        reward_ctrl = -self._ctrl_cost * (a * a).sum(dim=1)
        qvel = self._qvel[:, self._root_dof:]
        finite = torch.isfinite(self._qpos).all(dim=1) & torch.isfinite(qvel).all(dim=1) & ~badqacc
        runaway = (qvel * qvel).sum(dim=1) > SPEED_LIMIT**2
        rate2 = self._rate2()
        need = torch.sqrt(rate2) * self._dt / self.mode.max_step_rotation
        too_fast = need > MAX_SUBSTEPS
        self._steps += 1
        truncated = ~finite | runaway | too_fast
        if self.max_episode_steps is not None:
            truncated |= self._steps >= self.max_episode_steps
        terminated = torch.zeros_like(truncated)
        # the next step's refinement, per batch: the finest any live world needs (one scalar to the host)
        live = finite & ~runaway & ~too_fast
        worst = float(torch.where(live, need, torch.zeros_like(need)).max()) if self.num_envs else 0.0
        self._substeps = 1 if worst <= 1.0 else min(MAX_SUBSTEPS, 1 << math.ceil(math.log2(REFINE_MARGIN * worst)))
        reward = torch.where(truncated & (~finite | runaway), reward_ctrl, reward_forward + reward_ctrl)
        info = {"reward_forward": reward_forward, "reward_ctrl": reward_ctrl, "substeps": r,
                "displacement": x_com - self._x0,
                "physics_warning": ~finite | runaway | too_fast}
        if restart:  # next-step autoreset: those worlds start again, their action ignored
            self._reset_worlds(restart)
            sel = torch.as_tensor(restart, device=dev, dtype=torch.long)
            reward[sel] = 0.0
            truncated[sel] = False
            terminated[sel] = False
            info["physics_warning"][sel] = False
        obs = torch.nan_to_num(self._observation(), nan=0.0, posinf=0.0, neginf=0.0)
        done = terminated | truncated
        if self.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.SAME_STEP:
            ended = torch.nonzero(done).flatten().tolist()
            info["final_obs"], info["_final_obs"] = obs.clone(), done.clone()
            if ended:  # those worlds start again now: the observation returned is their first
                self._reset_worlds(ended)
                obs = torch.nan_to_num(self._observation(), nan=0.0, posinf=0.0, neginf=0.0)
        else:
            self._autoreset = done
        if self.numpy:
            info = {k: self._out(v) for k, v in info.items()}
        return self._out(obs), self._out(reward), self._out(terminated), self._out(truncated), info

    def _out(self, value: Any) -> Any:
        """``value`` as returned: the tensor itself, or (``numpy=True``) a numpy copy on the host."""
        if self.numpy and isinstance(value, self._torch.Tensor):
            return value.detach().cpu().numpy()
        return value

    def _overflows(self):
        """MuJoCo Warp's per-world overflow bits since the last step (then cleared).  A buffer overflow drops
        contacts or constraint rows, a silent wrong result: refuse to go on, naming the buffer.  A non-finite
        acceleration (BADQACC, as C MuJoCo's warning) truncates its world.  The solver's iteration-cap bits are not
        failures and pass, as C MuJoCo's capped solves do.  Returns the BADQACC mask."""
        flags = self._wp.to_torch(self.dw.overflow)
        buffers = int(flags.max()) & self._buffer_bits if self.num_envs else 0
        if buffers:
            names = [f.name for f in self._mjw.OverflowType if f.value and buffers & f.value]
            raise RuntimeError(
                f"{self.mode.name} on MuJoCo Warp: buffers overflowed ({', '.join(names)}; nconmax={self.nconmax}, "
                f"njmax={self.njmax} per world): pass larger nconmax= / njmax= to make_vec")
        bad = (flags & int(self._mjw.OverflowType.BADQACC)) != 0
        self.dw.overflow.zero_()
        return bad

    def _rate2(self):
        """Per world: the step refinement's rate squared (:meth:`BeamEnv.step_rate2`), from the last step."""
        w = self._cvel[:, self._segments, :3]
        rate2 = (w * w).sum(dim=2).max(dim=1).values
        if self._axial_dof.numel():
            ax = self._qvel[:, self._axial_dof] * self._axial_scale
            rate2 = rate2.maximum((ax * ax).max(dim=1).values)
        return rate2

    # ----------------------------------------------------------------------------------------------- observation
    def _observation(self):
        """:meth:`BeamEnv.observation` for every world: joint angles and rates (scaled), the centre of mass's
        velocity in the heading frame, yaw rate, height, the tail frame's tilt, the gait phase."""
        torch = self._torch
        heading = self._heading()
        c, s = torch.cos(heading), torch.sin(heading)
        v = self._subtree_linvel[:, self._root_body]
        q = self._xquat[:, self._root_body]
        w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
        tilt = torch.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], dim=1)
        phase = self._phase_rate * self._clock()
        return torch.cat([
            self._qpos[:, self._joint_qpos] * self._q_scale,
            self._qvel[:, self._joint_dof] * self._qd_scale,
            torch.stack([c * v[:, 0] + s * v[:, 1], -s * v[:, 0] + c * v[:, 1], v[:, 2],
                         self._qvel[:, self._root_dof + 5], self._subtree_com[:, self._root_body, 2]], dim=1),
            tilt,
            torch.stack([torch.sin(phase), torch.cos(phase)], dim=1).to(torch.float32),  # the clock is float64
        ], dim=1)

    def _heading(self):
        """:meth:`BeamEnv.heading` per world (from the tail's and head's poses; a ring from its tail's y axis)."""
        torch = self._torch

        if self.mode.ring:
            yx, yy = _local_axis(self._xquat[:, self._tail], 1)[:2]
            return torch.atan2(-yx, yy)
        half = 0.5 * self.template.layout.ds
        hx, hy = _local_axis(self._xquat[:, self._head], 0)[:2]
        tx, ty = _local_axis(self._xquat[:, self._tail], 0)[:2]
        ph, pt = self._xpos[:, self._head], self._xpos[:, self._tail]
        return torch.atan2(ph[:, 1] - pt[:, 1] + half * (hy + ty), ph[:, 0] - pt[:, 0] + half * (hx + tx))

    # ----------------------------------------------------------------------------------------------- measurements
    @property
    def torch_device(self):
        """The ``torch.device`` the tensors live on (``device`` names Warp's)."""
        return self._qpos.device

    def com(self):
        """Centre of mass of every world's beam (m, world frame), shape (num_envs, 3)."""
        return self._subtree_com[:, self._root_body].clone()

    def qpos(self):
        """Every world's ``qpos`` (float32), shape (num_envs, nq)."""
        return self._qpos.clone()

    def _clock(self):
        """Every world's time since its reset (s), as control steps x control period: MuJoCo Warp's float32
        ``time`` drifts from the float64 clock of :class:`BeamEnv` by ~1e-7 s per step."""
        return self._steps.to(self._torch.float64) * self.mode.control_dt

    def sim_time(self):
        """Every world's simulated time since its reset (s), float64."""
        return self._clock()

    def _host_gait(self, steps: np.ndarray) -> np.ndarray:
        """The paper gait's actions at the given control-step clocks, on the host (as :func:`paper_gait`: the
        pattern at the middle of the coming control interval), float32, shape (len(steps), n_actuators)."""
        env, dt = self.template, self.mode.control_dt
        out = np.empty((len(steps), self._n_drive), dtype=np.float32)
        for i, k in enumerate(steps):
            t_bar = (float(k) * dt + 0.5 * dt) / self.mode.period
            out[i] = np.clip(gait_targets(self.mode, env.layout.joint_s_bar, t_bar) / env.ctrl_limit, -1.0, 1.0)
        return out

    def _gait_table(self):
        """The paper gait as a table on the device: the actions of every control step of the ramp and of one period
        after it, ``(rows, ramp_steps, period_steps)``; a later step plays the row a whole number of periods before
        it.  None where that would not be exact: a period that is not a whole number of control steps, or a
        pattern that does not repeat (checked against a second period computed on the host)."""
        spec = self.mode
        period = spec.period / spec.control_dt
        if abs(period - round(period)) > 1e-9:
            return None
        period = int(round(period))
        ramp = int(math.ceil(spec.ramp_cycles * period - 1e-9)) if spec.ramp_cycles > 0 else 0
        rows = self._host_gait(np.arange(ramp + period))
        again = self._host_gait(np.arange(ramp + period, ramp + 2 * period))
        if not np.allclose(again, rows[ramp:], rtol=0.0, atol=1e-6):
            return None
        return self._torch.as_tensor(rows, device=self._qpos.device), ramp, period

    def paper_gait_actions(self):
        """The paper gait's actions for every world at its own clock (the middle of the coming control interval),
        as :func:`beamloco.envs.gait.paper_gait` gives :class:`BeamEnv`.  On the device, from a table of the ramp
        and one period computed once (:meth:`_gait_table`): no host work per step.  A pattern that does not repeat
        is evaluated on the host, once per distinct clock (worlds in step share one), and uploaded."""
        torch = self._torch
        if self._gait is False:
            self._gait = self._gait_table()
        if self._gait is not None:
            rows, ramp, period = self._gait
            k = self._steps
            return rows[torch.where(k < ramp + period, k, ramp + (k - ramp) % period)]
        steps = self._steps.detach().cpu().numpy()
        out = np.empty((self.num_envs, self._n_drive), dtype=np.float32)
        for k in np.unique(steps):
            out[steps == k] = self._host_gait(np.array([k]))[0]
        return torch.as_tensor(out, device=self._qpos.device)

    def close(self, **kwargs: Any) -> None:
        self.template.close()


def make_vec(num_envs: int = 1, mode: str = "Crawl", device: str | None = None, **kwargs: Any):
    """The ids' vector entry point: :class:`WarpVecEnv` where ``device`` is given, else what
    ``vectorization_mode="sync"`` gives (one C-backend env per world, with the id's time limit)."""
    if device is None:
        spec = MODES[mode]
        steps = kwargs.pop("max_episode_steps", None)
        return gymnasium.vector.SyncVectorEnv([
            (lambda: gymnasium.make(spec.env_id, max_episode_steps=steps, **kwargs)) for _ in range(num_envs)])
    return WarpVecEnv(mode=mode, num_envs=num_envs, device=device, **kwargs)
