"""PPO on the batched MuJoCo Warp env: ``scripts/train.py --backend warp`` (skrl's PPO, every tensor on the device).

The GPU counterpart of :func:`beamloco.studies.learning.train` (Stable-Baselines3 on C MuJoCo processes), measured the
same way so that the two learning curves stand side by side: the same training settings
(:func:`beamloco.rl.training_settings`), the same episode, the same policy network (two hidden layers of 64, tanh,
a state-independent Gaussian noise starting at ``log_std_init``), observations and returns normalised by running
statistics (skrl's ``RunningStandardScaler``, as SB3's ``VecNormalize``), and every ``eval_every`` environment steps
the deterministic policy evaluated by :func:`beamloco.rl.evaluate` on the C backend (the paper gait's loop, settling,
episode and metrics).  What differs is the collection: ``envs`` worlds of one :class:`~beamloco.warp_vec.WarpVecEnv`
(same-step autoreset), a rollout of ``rollouts`` steps per world between updates, as GPU PPO runs do (mjlab,
MuJoCo Playground, Isaac Lab: many worlds, short rollouts).

Why skrl: of the two GPU PPO libraries on the registry, skrl needs only gymnasium, tqdm, packaging and tensorboard
beside torch, and takes torch tensors from any env through a small wrapper; rsl-rl-lib also pulls tensordict, onnx,
onnxscript and GitPython and wants its own ``VecEnv`` class.

The run's folder (``results/rl/<Mode>-ppo-warp-<device>/``) holds ``record.json`` (as SB3's: ``history`` with
``train_wall_s`` per evaluation, the final policy's metrics, the paper gait's, the versions), ``policy.pt`` (skrl's
checkpoint: the networks and the scalers), the learning curve and a video of the final policy.
``beamloco study rl-table`` plots any runs' curves against training wall time.
"""

from __future__ import annotations

import dataclasses
import json
import math
import pathlib
import time
from typing import Any, Callable

import numpy as np

from beamloco import rl, warp_vec
from beamloco.envs.modes import make_spec
from beamloco.studies.learning import TrainConfig, plot_curve, train_settings
from beamloco.versions import LEARNING, WARP, versions_record


@dataclasses.dataclass(frozen=True)
class PPOSettings:
    """skrl PPO's settings for the batched env (those not named keep skrl's defaults)."""

    rollouts: int = 32
    """Steps per world between updates (a batch of ``rollouts x envs`` samples)."""
    learning_epochs: int = 5
    """Passes over each batch."""
    mini_batches: int = 4
    """Mini-batches per pass."""
    discount_factor: float = 0.99
    gae_lambda: float = 0.95
    learning_rate: float = 3e-4
    """Adam's step size (SB3's PPO default, as the CPU runs)."""
    ratio_clip: float = 0.2
    value_clip: float = 0.2
    grad_norm_clip: float = 0.5
    entropy_loss_scale: float = 0.0
    value_loss_scale: float = 1.0
    time_limit_bootstrap: bool = True
    """Bootstrap the value at a time-limit truncation (from the episode's last observation, ``final_obs``)."""


def _skrl() -> Any:
    """skrl's pieces, or a clear error naming the extra."""
    try:
        import torch
        from skrl.agents.torch.ppo import PPO, PPO_CFG
        from skrl.memories.torch import RandomMemory
        from skrl.models.torch import DeterministicMixin, GaussianMixin, Model
        from skrl.resources.preprocessors.torch import RunningStandardScaler
    except ImportError as err:
        raise ValueError(f"--backend warp needs skrl, MuJoCo Warp and torch ({err.name} is missing): "
                         "pip install 'beamloco[warp]' (or make warp)") from None
    return torch, PPO, PPO_CFG, RandomMemory, DeterministicMixin, GaussianMixin, Model, RunningStandardScaler


def _mlp(torch: Any, n_in: int, n_out: int) -> Any:
    nn = torch.nn
    return nn.Sequential(nn.Linear(n_in, 64), nn.Tanh(), nn.Linear(64, 64), nn.Tanh(), nn.Linear(64, n_out))


def build_agent(venv: Any, cfg: TrainConfig, ppo: PPOSettings) -> Any:
    """skrl's PPO for ``venv``'s spaces on its device: the policy and value networks, memory and scalers."""
    torch, PPO, PPO_CFG, RandomMemory, DeterministicMixin, GaussianMixin, Model, Scaler = _skrl()
    obs_space, act_space = venv.single_observation_space, venv.single_action_space
    device = venv.torch_device
    n_obs, n_act = obs_space.shape[0], act_space.shape[0]

    class Policy(GaussianMixin, Model):
        def __init__(self) -> None:
            Model.__init__(self, observation_space=obs_space, action_space=act_space, device=device)
            GaussianMixin.__init__(self, clip_actions=False, clip_log_std=True, min_log_std=-20.0, max_log_std=2.0)
            self.net = _mlp(torch, n_obs, n_act)
            self.log_std_parameter = torch.nn.Parameter(torch.full((n_act,), float(cfg.log_std_init)))

        def compute(self, inputs: dict[str, Any], role: str = "") -> tuple[Any, dict[str, Any]]:
            return self.net(inputs["observations"]), {"log_std": self.log_std_parameter}

    class Value(DeterministicMixin, Model):
        def __init__(self) -> None:
            Model.__init__(self, observation_space=obs_space, action_space=act_space, device=device)
            DeterministicMixin.__init__(self, clip_actions=False)
            self.net = _mlp(torch, n_obs, 1)

        def compute(self, inputs: dict[str, Any], role: str = "") -> tuple[Any, dict[str, Any]]:
            return self.net(inputs["observations"]), {}

    torch.manual_seed(cfg.seed)
    scale = dict(observation_preprocessor=Scaler, observation_preprocessor_kwargs={"size": obs_space, "device": device},
                 value_preprocessor=Scaler, value_preprocessor_kwargs={"size": 1, "device": device}) \
        if cfg.normalize else {}
    agent_cfg = PPO_CFG(**dataclasses.asdict(ppo), **scale)
    agent_cfg.experiment.write_interval = 0  # no TensorBoard files: the record and the curve are the output
    agent_cfg.experiment.checkpoint_interval = 0
    memory = RandomMemory(memory_size=ppo.rollouts, num_envs=venv.num_envs, device=device)
    agent = PPO(models={"policy": Policy().to(device), "value": Value().to(device)}, memory=memory,
                observation_space=obs_space, action_space=act_space, device=device, cfg=agent_cfg)
    agent.init()
    return agent


def policy_factory(agent: Any) -> Callable[[Any], Callable[[np.ndarray], np.ndarray]]:
    """:func:`beamloco.rl.evaluate`'s policy factory: the agent's mean action (its own observation scaler applied)
    for one C-backend observation."""
    torch = _skrl()[0]
    device = agent.device

    def factory(env: Any) -> Callable[[np.ndarray], np.ndarray]:
        def act(obs: np.ndarray) -> np.ndarray:
            x = torch.as_tensor(np.asarray(obs, dtype=np.float32)[None], device=device)
            with torch.no_grad():
                _, out = agent.act(x, None, timestep=0, timesteps=1)
            return out["mean_actions"][0].clamp(-1.0, 1.0).cpu().numpy().astype(np.float64)

        return act

    return factory


def train_warp(cfg: TrainConfig, ppo: PPOSettings = PPOSettings()) -> dict[str, Any]:
    """Train skrl's PPO on ``cfg.envs`` worlds of a :class:`~beamloco.warp_vec.WarpVecEnv` on ``cfg.device``; save
    the policy, evaluate it on further starts, film it, plot the curve and write ``record.json``; the record."""
    if cfg.algo != "ppo":
        raise ValueError(f"--backend warp trains PPO only (algo={cfg.algo!r})")
    settings = train_settings(cfg)
    if cfg.steps < ppo.rollouts * cfg.envs:
        raise ValueError(f"steps={cfg.steps} is less than one rollout ({ppo.rollouts} steps x {cfg.envs} worlds = "
                         f"{ppo.rollouts * cfg.envs}): the policy would never be updated")
    torch = _skrl()[0]
    import warp

    warp.config.log_level = warp.LOG_WARNING  # not a line per kernel module loaded: the run's lines are its output
    try:
        venv = warp_vec.WarpVecEnv(cfg.mode, num_envs=cfg.envs, device=cfg.device,
                                   max_episode_steps=rl.episode_steps(cfg.mode), action_mode=cfg.action_mode,
                                   autoreset_mode="SameStep", **settings)
    except NotImplementedError as err:
        raise ValueError(f"{err} (train it with --backend sb3)") from None
    out = pathlib.Path(cfg.out or pathlib.Path("results") / "rl" / f"{cfg.tag}-warp-{cfg.device.split(':')[0]}")
    out.mkdir(parents=True, exist_ok=True)
    spec = make_spec(cfg.mode, **settings)
    print(f"{cfg.mode}: training settings {settings or '(the defaults)'}; {cfg.envs} worlds on MuJoCo Warp "
          f"({cfg.device}), skrl PPO, rollouts of {ppo.rollouts} steps, episode {rl.episode_steps(cfg.mode)} steps")
    agent = build_agent(venv, cfg, ppo)
    factory = policy_factory(agent)

    def evaluate(seed: int = 0) -> dict[str, Any]:
        agent.enable_training_mode(False)
        try:
            return rl.evaluate(cfg.mode, factory, action_mode=cfg.action_mode, cycles=cfg.eval_cycles, seed=seed,
                               **settings)
        finally:
            agent.enable_training_mode(True)

    paper = rl.evaluate(cfg.mode, cycles=cfg.eval_cycles, **settings)
    history: list[dict[str, Any]] = []
    returns: list[float] = []
    running = torch.zeros(cfg.envs, device=agent.device)
    timesteps = max(1, math.ceil(cfg.steps / cfg.envs))
    next_eval, train_wall = cfg.eval_every, 0.0
    t_start = time.perf_counter()

    def record(n: int) -> None:
        ev = evaluate()
        recent = returns[-100:]
        history.append({"env_steps": n, "train_wall_s": train_wall,
                        "train_episode_return": sum(recent) / len(recent) if recent else None, **ev})
        print(f"  {n:>8d} steps  {train_wall:7.1f} s  eval eta forward {ev['eta_forward']:+.4f}  speed "
              f"{ev['speed']:+.4f} m/s  return {ev['reward']:.1f}", flush=True)

    obs, _ = venv.reset(seed=cfg.seed)
    agent.enable_training_mode(True)
    t0 = time.perf_counter()
    for t in range(timesteps):
        agent.pre_interaction(timestep=t, timesteps=timesteps)
        with torch.no_grad():
            actions, _ = agent.act(obs, None, timestep=t, timesteps=timesteps)
            next_obs, reward, terminated, truncated, info = venv.step(actions)
            ended = info["_final_obs"]
            # the value is bootstrapped from where the episode ended, not from the next episode's start
            last = torch.where(ended[:, None], info["final_obs"], next_obs)
            agent.record_transition(observations=obs, states=None, actions=actions, rewards=reward[:, None],
                                    next_observations=last, next_states=None, terminated=terminated[:, None],
                                    truncated=truncated[:, None], infos=info, timestep=t, timesteps=timesteps)
            running += reward
            if bool(ended.any()):
                returns.extend(running[ended].tolist())
                running[ended] = 0.0
        agent.post_interaction(timestep=t, timesteps=timesteps)
        obs = next_obs
        n = (t + 1) * cfg.envs
        if n >= next_eval or t == timesteps - 1:
            train_wall += time.perf_counter() - t0
            next_eval += cfg.eval_every * max(1, math.ceil((n - next_eval + 1) / cfg.eval_every))
            record(n)
            t0 = time.perf_counter()
    wall = time.perf_counter() - t_start
    venv.close()
    agent.save(str(out / "policy.pt"))
    steps = timesteps * cfg.envs
    rec: dict[str, Any] = {
        "mode": cfg.mode, "algo": "ppo", "backend": "warp", "device": cfg.device, "action_mode": cfg.action_mode,
        "seed": cfg.seed, "envs": cfg.envs, "settings": settings, "normalize": cfg.normalize,
        "log_std_init": cfg.log_std_init, "env_steps": steps, "wall_s": wall, "train_wall_s": train_wall,
        "train_real_time_factor": steps * spec.control_dt / train_wall if train_wall > 0 else None,
        "hyperparameters": {**dataclasses.asdict(ppo), "library": "skrl"}, "eval_cycles": cfg.eval_cycles,
        "paper_gait": paper, "final": history[-1], "best": max(history, key=lambda r: r["reward"]),
        "history": history, "versions": versions_record(*LEARNING, *WARP, "skrl"),
        "argv": [str(a) for a in cfg.argv],
    }
    agent.enable_training_mode(False)
    rec["final_other_seeds"] = [evaluate(s) for s in range(1, cfg.final_seeds + 1)]
    if cfg.video:
        rec["video"] = rl.film(cfg.mode, factory, out / "policy.mp4", action_mode=cfg.action_mode,
                               cycles=cfg.video_cycles or cfg.eval_cycles, **settings)
    (out / "record.json").write_text(json.dumps(rec, indent=1, default=str))
    plot_curve(history, paper, out / "learning_curve.png",
               f"{cfg.tag} on MuJoCo Warp ({cfg.device}): {steps} env steps, {wall:.0f} s")
    final = rec["final"]
    print(f"{cfg.tag} (warp, {cfg.device}, {cfg.envs} worlds): {steps} env steps in {wall:.0f} s (training "
          f"{train_wall:.0f} s, real-time factor {rec['train_real_time_factor']:.2f}); final eta forward "
          f"{final['eta_forward']:+.4f}; paper gait eta forward {paper['eta_forward']:+.4f} -> {out}")
    return rec
