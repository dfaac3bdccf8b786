"""dm_control interface: every beamloco mode as a ``dm_control.rl.control.Environment`` (``pip install beamloco[dm]``).

::

    import beamloco
    from beamloco import dm

    env = dm.load("Crawl", task_kwargs={"random": 0})
    policy = beamloco.paper_gait(env.task.env)  # the paper's gait, on the task's BeamEnv clock
    timestep = env.reset()
    while not timestep.last():
        timestep = env.step(policy(timestep.observation))

:func:`load` takes the same mode overrides as ``gymnasium.make("beamloco/<Name>-v0", ...)`` and gives the same
dynamics: a :class:`BeamTask` builds a :class:`~beamloco.envs.beam_env.BeamEnv` (it owns the compiled model, the
layout, the coiled start and the medium hooks), and a :class:`BeamPhysics` steps that env's own ``MjModel`` and
``MjData``.  With the same seed and the same actions a dm_control rollout and a Gymnasium rollout are the same
trajectory, bit for bit: states, observations (the OrderedDict's entries concatenated in order are the Gymnasium
observation) and rewards.

:data:`SUITE` maps every mode of :data:`~beamloco.envs.modes.MODES` to its environment factory, like a dm_control
suite domain's ``SUITE`` (domain :data:`DOMAIN`; :data:`ALL_TASKS` lists the ``(domain, task)`` pairs).
"""

from __future__ import annotations

import collections
from typing import Any, Callable

import numpy as np

try:
    from dm_control import mujoco as dm_mujoco
    from dm_control.mujoco import wrapper
    from dm_control.rl import control
    from dm_control.suite import base
    from dm_control.utils import containers
    from dm_env import specs
except ImportError as error:  # pragma: no cover - depends on the installation
    raise ImportError("beamloco.dm needs dm_control: pip install 'beamloco[dm]'") from error

from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.modes import MODES

DOMAIN = "beamloco"
"""Domain name of every mode in :data:`ALL_TASKS` (dm_control's ``(domain_name, task_name)`` pairs)."""

OBSERVATION_KEYS = (
    "joint_curvature",
    "joint_rate",
    "com_velocity",
    "yaw_rate",
    "com_height",
    "tail_vertical",
    "gait_phase",
)
"""The observation's entries, in the order of BeamEnv's flat observation (see :meth:`BeamTask.get_observation`)."""

_FIXED_ENVIRONMENT_KWARGS = ("n_sub_steps", "control_timestep", "legacy_step")
"""``control.Environment`` arguments that :func:`load` sets itself: the control step is the mode's."""


class BeamPhysics(dm_mujoco.Physics):
    """A dm_control ``Physics`` on a :class:`BeamEnv`'s own ``MjModel`` and ``MjData`` (the same objects, not copies).

    **Sharing.**  dm_control's ``wrapper.MjData`` accepts an existing ``mujoco.MjData`` and wraps it (no copy), with
    ``MjModel(data.model)`` around the very ``MjModel`` the data was made from (the env's ``model``).  So
    ``physics.data.ptr is env.data`` and ``physics.model.ptr is env.model``: every numpy view the env cached in its
    ``__init__`` (qvel, ctrl, subtree_com, xmat, ...) reads and writes this physics' state, and what the env changes
    in the model between steps (Poisson edge heights, wet fluid coefficients, the refined timestep) is what this
    physics steps.  The other direction (pointing ``env.data`` at a new Physics' MjData) would leave those cached
    views, and the ones the sand ``"rft"`` hook keeps into ``ctrl``, on the old MjData.

    **Step.**  :meth:`step` advances like ``BeamEnv.step``: ``mj_step``, refined to ``timestep / r`` with ``r`` times
    as many steps under fast motion (``r`` = the env's step refinement, chosen after the previous step).  Never
    dm_control's legacy ``mj_step2`` + ``mj_step1`` split: its first step would use contacts found before
    :meth:`BeamTask.before_step` moved the Poisson edges, and its closing ``mj_step1`` would leave the kinematics
    (``xpos``, ``subtree_com``, read by the observation and reward) a physics step ahead of the Gymnasium env's.
    Divergence is not raised here as ``PhysicsError``: :meth:`BeamTask.after_step` checks it with the env's own
    rules and ends the episode.
    """

    def __init__(self, env: BeamEnv) -> None:
        self._env = env
        self.substeps = 1
        """Refinement ``r`` of the last :meth:`step` (1: physics at the mode's timestep)."""
        super().__init__(wrapper.MjData(env.data))

    def step(self, nstep: int = 1) -> None:
        """Advance ``nstep`` physics steps of the mode's timestep (s), each run as ``r`` steps of ``timestep / r``
        when the env's step refinement asks for it (``BeamEnv.step``'s own advance); one control step is
        ``nstep = frame_skip``."""
        self.substeps = self._env.advance(nstep)

    def copy(self, share_model: bool = False) -> BeamPhysics:
        """Not supported: a copy's state would be stepped by the same env; build another with :func:`load`."""
        raise NotImplementedError("a BeamPhysics steps its BeamEnv's MjData: it cannot be copied; use load() again")


class BeamTask(base.Task):
    """One beamloco mode as a dm_control task, driving the :class:`BeamEnv` it builds (:attr:`env`).

    ``mode`` and ``overrides`` (ModeSpec or pattern fields, and ``action_mode``: ``"curvature"`` | ``"gait"``) are
    exactly ``BeamEnv(mode, **overrides)``'s; bad values raise its ``ValueError``.

    **Random stream.**  The starting noise is drawn by the env's own Gymnasium generator, as in ``BeamEnv.reset``:
    the first episode seeds it with ``random`` when that is an integer (so ``random=s`` starts like
    ``gymnasium.make(...).reset(seed=s)``), otherwise with an integer drawn from the task's ``RandomState``; later
    episodes continue the stream, like Gymnasium's ``reset()`` after ``reset(seed=s)``.

    **Actions** (``action_spec``): ``BoundedArray`` float32 in [-1, 1], the env's action space (curvature targets of
    every joint, or the gait's amplitude, rate and bias; see :class:`BeamEnv`).

    **Reward**: ``reward_forward + reward_ctrl`` of the Gymnasium step (forward speed of the centre of mass, m/s times
    ``forward_reward_weight``, minus ``ctrl_cost_weight * |action|^2``).

    **Episode end**: the time limit (:func:`load`: the mode's ``episode_seconds``), or broken physics (a fatal MuJoCo
    warning, a runaway velocity, motion too fast even for the finest refinement; the env's checks): then the step is
    LAST with discount 1.0 (a truncation, as the Gymnasium env's ``truncated=True``), ``reward_forward`` is 0, the
    observation has its non-finite entries zeroed and :attr:`physics_warning` names the cause.
    """

    def __init__(self, mode: str, random: Any = None, **overrides: Any) -> None:
        super().__init__(random)
        self.env = BeamEnv(mode, **overrides)
        """The Gymnasium env whose model, state, start and medium hooks this task uses."""
        is_int = isinstance(random, (int, np.integer)) and not isinstance(random, bool)
        self._seed: int | None = int(random) if is_int else int(self.random.randint(2**32))
        self._warnings: list[str] | None = None
        self._begun = (0.0, 0.0)  # (control reward, x before) of the step under way
        self._reward = 0.0
        self._obs = np.zeros(self.env.observation_space.shape)
        k = self.env.n_beam_actuators  # the observation's joint block: one entry per actuated joint
        sizes = (k, k, 3, 1, 1, 3, 2)
        self._split = np.cumsum(sizes)[:-1]
        self._observation_spec = collections.OrderedDict(
            (key, specs.Array((n,), np.float64, name=key)) for key, n in zip(OBSERVATION_KEYS, sizes)
        )

    @property
    def physics_warning(self) -> list[str] | None:
        """Why the last step ended the episode (the Gymnasium env's ``info["physics_warning"]``), or None."""
        return self._warnings

    @base.Task.visualize_reward.setter
    def visualize_reward(self, value: bool) -> None:
        if value:
            raise ValueError("visualize_reward=True is not supported: the beam has no reward-coloured materials")
        base.Task.visualize_reward.fset(self, value)

    def action_spec(self, physics: BeamPhysics) -> specs.BoundedArray:
        return specs.BoundedArray(self.env.action_space.shape, np.float32, -1.0, 1.0, name="action")

    def observation_spec(self, physics: BeamPhysics) -> collections.OrderedDict:
        return self._observation_spec.copy()

    def initialize_episode(self, physics: BeamPhysics) -> None:
        """``BeamEnv.reset``: the mode's start (coiled, in water, in sand, ...) with its noise, medium reset and
        forward pass.  Does not call ``base.Task.initialize_episode`` (it only recolours for ``visualize_reward``)."""
        self._obs = self.env.reset(seed=self._seed)[0]
        self._seed = None
        self._warnings = None

    def before_step(self, action: Any, physics: BeamPhysics) -> None:
        """What ``BeamEnv.step`` does before ``mj_step`` (its first phase): the action checked (shape, finite;
        ``ValueError`` naming it) and clipped, written to ``ctrl``, the Poisson edge heights and the medium's
        between-step forces."""
        self._begun = self.env.begin_step(action)

    def after_step(self, physics: BeamPhysics) -> None:
        """``BeamEnv.step``'s last phase: the reward, the env's physics check (fatal warnings, runaway velocity, the
        next step's refinement) and the observation."""
        obs, self._reward, _, truncated, info = self.env.end_step(*self._begun, physics.substeps)
        self._obs = obs
        self._warnings = info.get("physics_warning") if truncated else None

    def get_reward(self, physics: BeamPhysics) -> float:
        return self._reward

    def get_termination(self, physics: BeamPhysics) -> float | None:
        """1.0 (truncation) when the physics broke in the last step, else None (the episode goes on)."""
        return 1.0 if self._warnings else None

    def get_observation(self, physics: BeamPhysics) -> collections.OrderedDict:
        """BeamEnv's observation as named float64 arrays (their concatenation in order is that observation):

        * ``joint_curvature`` (n_act): curvature (1/m) or axial strain of every actuated joint over its action limit;
        * ``joint_rate`` (n_act): their rates times the gait period, over the same limit;
        * ``com_velocity`` (3): centre-of-mass velocity in the heading frame (forward, lateral, vertical; m/s);
        * ``yaw_rate`` (1): rad/s;  ``com_height`` (1): centre-of-mass height (m);
        * ``tail_vertical`` (3): the world's up axis (+z) in the tail segment's frame;
        * ``gait_phase`` (2): (sin, cos) of ``2 pi t / period``.
        """
        return collections.OrderedDict(zip(OBSERVATION_KEYS, np.split(self._obs, self._split)))


def load(
    mode: str,
    task_kwargs: dict[str, Any] | None = None,
    environment_kwargs: dict[str, Any] | None = None,
    **overrides: Any,
) -> control.Environment:
    """The dm_control environment of ``mode`` (a name in :data:`MODES`; ``ValueError`` naming it otherwise).

    ``task_kwargs``: :class:`BeamTask` arguments (``random``: seed or ``RandomState``).  ``environment_kwargs``:
    ``control.Environment`` arguments (``time_limit`` in s, default the mode's ``episode_seconds`` = the Gymnasium
    id's ``max_episode_steps`` control steps; ``flat_observation``); the control step is the mode's
    ``timestep * frame_skip`` (override ``frame_skip`` / ``timestep`` to change it).  ``overrides``: ModeSpec or
    pattern fields and ``action_mode``, as ``gymnasium.make("beamloco/<Name>-v0", **overrides)`` takes them.
    """
    environment_kwargs = dict(environment_kwargs or {})
    fixed = sorted(set(environment_kwargs) & set(_FIXED_ENVIRONMENT_KWARGS))
    if fixed:
        raise ValueError(
            f"environment_kwargs {fixed} are set by beamloco.dm.load: one dm step is one Gymnasium step of "
            "timestep * frame_skip with mj_step (override the mode's frame_skip or timestep instead)"
        )
    task = BeamTask(mode, **(task_kwargs or {}), **overrides)
    environment_kwargs.setdefault("time_limit", task.env.mode.episode_seconds)
    return control.Environment(
        BeamPhysics(task.env), task, n_sub_steps=task.env.mode.frame_skip, legacy_step=False, **environment_kwargs
    )


def _factory(mode: str) -> Callable[..., control.Environment]:
    def factory(
        random: Any = None, environment_kwargs: dict[str, Any] | None = None, **overrides: Any
    ) -> control.Environment:
        return load(mode, {"random": random}, environment_kwargs, **overrides)

    factory.__name__ = factory.__qualname__ = mode
    factory.__doc__ = f"The {mode} mode: ``load({mode!r}, {{'random': random}}, environment_kwargs, **overrides)``."
    return factory


SUITE = containers.TaggedTasks()
"""Mode name -> environment factory ``(random=None, environment_kwargs=None, **overrides)``, in :data:`MODES`'
order, shaped like a dm_control suite domain's ``SUITE``: with this module in ``dm_control.suite._DOMAINS`` as
``"beamloco"``, ``suite.load("beamloco", mode)`` works."""
for _mode in MODES:
    SUITE.add()(_factory(_mode))

ALL_TASKS = tuple((DOMAIN, name) for name in SUITE)
"""Every ``(domain_name, task_name)`` pair, as ``dm_control.suite.ALL_TASKS``."""
