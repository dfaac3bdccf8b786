"""Learning a gait: Stable-Baselines3 training (PPO / SAC) and CMA-ES over the gait action, measured as the paper's.

The logic behind the two scripts users call by path, ``scripts/train.py`` (:func:`train`) and
``scripts/optimize_gait.py`` (:func:`optimize_gait`), which only parse their command lines into a
:class:`TrainConfig` / :class:`OptimizeConfig`.  Both need the ``rl`` extra (Stable-Baselines3 and PyTorch; ``cma``),
imported when a run starts.  Every gait is measured by :func:`beamloco.rl.evaluate` (the paper gait's loop,
settling and episode) beside the paper gait measured the same way, and each run leaves a folder
``results/rl/<Mode>-<algo>[-<action_mode>]/`` (training) or ``results/rl/<Mode>-cmaes/`` (CMA-ES) with its
``record.json`` (the versions it ran under included), which ``beamloco study rl-table``, ``gait-resolution`` and
``evaluate-policy`` read.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import os
import pathlib
import time
from concurrent.futures import ProcessPoolExecutor
from typing import Any, Callable

import numpy as np

from beamloco import rl
from beamloco.executor import check_executor, run_tasks, session
from beamloco.envs.modes import MODES, make_spec
from beamloco.versions import LEARNING, versions_record

HYPERPARAMETERS = ("n_steps", "batch_size", "n_epochs", "gamma", "gae_lambda", "learning_rate", "ent_coef",
                   "learning_starts", "buffer_size", "tau", "train_freq", "gradient_steps")
"""The learner's settings kept in record.json (those the algorithm has)."""


BACKENDS = ("sb3", "warp")
"""Training backends of ``scripts/train.py --backend``."""


def _check_mode(mode: str) -> None:
    if mode not in MODES:
        raise ValueError(f"mode={mode!r} is not a beamloco mode; known: {', '.join(MODES)}")


# ------------------------------------------------------------------------------------------------------ training
@dataclasses.dataclass
class TrainConfig:
    """One training run (``scripts/train.py``'s options)."""

    mode: str
    algo: str = "ppo"
    action_mode: str = "curvature"
    steps: int = 200_000
    """Environment steps in all (all workers)."""
    envs: int = dataclasses.field(default_factory=lambda: os.cpu_count() or 1)
    """Worker processes (``backend="sb3"``), or worlds of the batched env (``"warp"``)."""
    backend: str = "sb3"
    """``"sb3"``: Stable-Baselines3 on C MuJoCo processes (:func:`train`); ``"warp"``: skrl's PPO on one batched
    MuJoCo Warp env (:func:`beamloco.studies.learning_warp.train_warp`)."""
    device: str = "cuda"
    """Warp's device for ``backend="warp"`` (``"cpu"``: Warp's CPU device, no GPU)."""
    seed: int = 0
    eval_every: int = 20_000
    """Environment steps between evaluations (and checkpoints)."""
    eval_cycles: float | None = None
    """Periods per evaluation (None: the paper run's episode)."""
    overrides: dict[str, Any] = dataclasses.field(default_factory=dict)
    """ModeSpec / pattern overrides, after :func:`beamloco.rl.training_settings`."""
    log_std_init: float = -1.0
    """PPO: log of the initial action noise (-1: std 0.37 of the +-1 range; SB3's 0 is bang-bang)."""
    normalize: bool = True
    """Running normalisation of observations and rewards (VecNormalize)."""
    allow_unclean: bool = False
    """Train a mode with no clean bang-bang settings (on its defaults)."""
    final_seeds: int = 3
    """Evaluate the final policy on seeds 1..n too."""
    video: bool = True
    video_cycles: float | None = None
    out: pathlib.Path | str | None = None
    """Output folder (None: results/rl/<tag>)."""
    argv: list[str] = dataclasses.field(default_factory=list)
    """The command line, kept in the record."""

    @property
    def tag(self) -> str:
        return f"{self.mode}-{self.algo}" + ("" if self.action_mode == "curvature" else f"-{self.action_mode}")


def train_settings(cfg: TrainConfig) -> dict[str, Any]:
    """The overrides a run trains under: :func:`beamloco.rl.training_settings` (ValueError where none are known,
    unless ``allow_unclean``: the defaults), then ``cfg.overrides``."""
    _check_mode(cfg.mode)
    if cfg.backend not in BACKENDS:
        raise ValueError(f"backend={cfg.backend!r}: one of {', '.join(BACKENDS)}")
    if cfg.steps <= 0 or cfg.envs <= 0 or cfg.eval_every <= 0:
        raise ValueError(f"steps {cfg.steps}, envs {cfg.envs} and eval_every {cfg.eval_every} must be positive")
    try:
        settings = rl.training_settings(cfg.mode)
    except ValueError as err:
        if not cfg.allow_unclean or cfg.mode not in rl.NO_CLEAN_SETTINGS:
            raise ValueError(f"{err} (--allow-unclean trains on the defaults anyway)") from None
        settings = {}
    return {**settings, **cfg.overrides}


def build_model(cfg: TrainConfig, vec_env: Any) -> Any:
    """PPO / SAC with settings for these short-period, continuous-action tasks (SB3 defaults otherwise)."""
    from stable_baselines3 import PPO, SAC

    if cfg.algo == "ppo":
        n_steps = max(8, min(1024, cfg.steps // cfg.envs))  # rollout per worker (2048 samples on two workers)
        batch = min(64, n_steps * cfg.envs)
        return PPO("MlpPolicy", vec_env, n_steps=n_steps, batch_size=batch, gae_lambda=0.95, gamma=0.99,
                   learning_rate=3e-4, ent_coef=0.0, seed=cfg.seed, verbose=0, device="cpu",
                   policy_kwargs={"log_std_init": cfg.log_std_init})
    return SAC("MlpPolicy", vec_env, learning_starts=min(5000, cfg.steps // 4), batch_size=256, seed=cfg.seed,
               verbose=0, device="cpu", train_freq=1, gradient_steps=1)


def _announce(cfg: TrainConfig, settings: dict[str, Any]) -> None:
    mode, spec = cfg.mode, make_spec(cfg.mode, **settings)
    if mode in rl.NO_CLEAN_SETTINGS:
        why = f" -- bang-bang does not run clean: {rl.NO_CLEAN_SETTINGS[mode]}"
    elif mode in rl.BANG_BANG_UNCLEAN:
        why = f" -- at the defaults 30 s of bang-bang are not clean: {rl.BANG_BANG_UNCLEAN[mode]}"
    else:
        why = " -- 30 s of bang-bang run clean at the defaults"
    print(f"{mode}: training settings {settings or '(the defaults)'}{why}")
    print(f"  timestep {spec.timestep * 1e3:g} ms, control period {spec.control_dt * 1e3:g} ms, episode "
          f"{rl.episode_steps(mode)} steps ({spec.episode_seconds:g} s), {cfg.envs} worker(s), {cfg.algo.upper()}, "
          f"action_mode={cfg.action_mode}")


@dataclasses.dataclass
class _Learner:
    """A model on its (normalised) vector env; ``factory`` gives :func:`beamloco.rl.evaluate` its deterministic
    policy, on normalised observations where the training normalised them."""

    model: Any
    vec: Any
    norm: Any

    def factory(self, env: Any) -> Callable[[np.ndarray], np.ndarray]:
        if self.norm is None:
            return lambda obs: self.model.predict(obs, deterministic=True)[0]
        return lambda obs: self.model.predict(self.norm.normalize_obs(obs), deterministic=True)[0]


def _learner(cfg: TrainConfig, settings: dict[str, Any]) -> _Learner:
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecMonitor, VecNormalize

    fns = [rl.make_env(cfg.mode, cfg.action_mode, **settings) for _ in range(cfg.envs)]
    vec = VecMonitor(SubprocVecEnv(fns) if cfg.envs > 1 else DummyVecEnv(fns))
    # running mean / std of observations and returns (the usual for MuJoCo locomotion): the joint rates and the
    # velocities differ by orders of magnitude; the policy sees normalised observations, so evaluation does too
    norm = VecNormalize(vec, norm_obs=True, norm_reward=True, gamma=0.99) if cfg.normalize else None
    return _Learner(build_model(cfg, norm or vec), vec, norm)


def _progress(cfg: TrainConfig, out: pathlib.Path, evaluate: Callable[[], dict[str, Any]],
              history: list[dict[str, Any]]) -> Any:
    """The training callback: a progress bar, and every ``eval_every`` steps an evaluation (into ``history``) and a
    checkpoint; the final policy evaluated when training ends."""
    from stable_baselines3.common.callbacks import BaseCallback
    from tqdm import tqdm

    class Progress(BaseCallback):
        def _on_training_start(self) -> None:
            self.bar = tqdm(total=cfg.steps, unit="step", disable=None, desc=cfg.tag)
            self.next_eval = cfg.eval_every
            self.train_wall = 0.0
            self.t0 = time.perf_counter()

        def _on_step(self) -> bool:
            n = self.num_timesteps
            self.bar.update(n - self.bar.n)
            if n >= self.next_eval:
                self.next_eval += cfg.eval_every
                self.record(n)
            return True

        def record(self, n: int) -> None:
            self.train_wall += time.perf_counter() - self.t0
            ev = evaluate()
            ep = [e["r"] for e in self.model.ep_info_buffer] if self.model.ep_info_buffer else []
            history.append({"env_steps": n, "train_wall_s": self.train_wall,
                            "train_episode_return": sum(ep) / len(ep) if ep else None, **ev})
            self.model.save(out / "checkpoints" / f"step_{n}.zip")
            self.bar.write(f"  {n:>8d} steps  eval eta forward {ev['eta_forward']:+.4f}  speed {ev['speed']:+.4f} m/s  "
                           f"return {ev['reward']:.1f}" + (f"  ({ev['warnings'][0][:60]})" if ev["warnings"] else ""))
            self.t0 = time.perf_counter()

        def _on_training_end(self) -> None:
            # the final policy, evaluated: an evaluation at this step count ran before the rollout's last update
            if history and history[-1]["env_steps"] == self.num_timesteps:
                history.pop()
            self.record(self.num_timesteps)
            self.bar.close()

    return Progress()


def train(cfg: TrainConfig) -> dict[str, Any]:
    """Train, save (``policy.zip``, ``vecnormalize.pkl``, checkpoints), measure the final policy on further starts,
    film it, plot the learning curve and write ``record.json`` in the run's folder; the record."""
    settings = train_settings(cfg)
    out = pathlib.Path(cfg.out or pathlib.Path("results") / "rl" / cfg.tag)
    (out / "checkpoints").mkdir(parents=True, exist_ok=True)
    _announce(cfg, settings)
    learner = _learner(cfg, settings)

    def evaluate(seed: int = 0) -> dict[str, Any]:
        return rl.evaluate(cfg.mode, learner.factory, action_mode=cfg.action_mode, cycles=cfg.eval_cycles, seed=seed,
                           **settings)

    paper = rl.evaluate(cfg.mode, cycles=cfg.eval_cycles, **settings)
    history: list[dict[str, Any]] = []
    t_start = time.perf_counter()
    callback = _progress(cfg, out, evaluate, history)
    learner.model.learn(total_timesteps=cfg.steps, callback=callback)
    learner.vec.close()
    wall = time.perf_counter() - t_start
    learner.model.save(out / "policy.zip")
    if learner.norm is not None:
        learner.norm.save(str(out / "vecnormalize.pkl"))  # the observation statistics the policy was trained with
    record = _train_record(cfg, settings, learner.model, callback.train_wall, wall, paper, history)
    # the final policy from other starts (the reset noise of seeds 1..n): one evaluation can be a lucky one
    record["final_other_seeds"] = [evaluate(s) for s in range(1, cfg.final_seeds + 1)]
    if cfg.video:
        record["video"] = rl.film(cfg.mode, learner.factory, out / "policy.mp4", action_mode=cfg.action_mode,
                                  cycles=cfg.video_cycles or cfg.eval_cycles, **settings)
    (out / "record.json").write_text(json.dumps(record, indent=1, default=str))
    plot_curve(history, paper, out / "learning_curve.png", f"{cfg.tag}: {record['env_steps']} env steps, {wall:.0f} s")
    final = record["final"]
    print(f"{cfg.tag}: {record['env_steps']} env steps in {wall:.0f} s (training {callback.train_wall:.0f} s, "
          f"real-time factor {record['train_real_time_factor']:.1f}); final eta forward {final['eta_forward']:+.4f}, "
          f"speed {final['speed']:+.4f} m/s; paper gait eta forward {paper['eta_forward']:+.4f}, speed "
          f"{paper['speed']:+.4f} m/s -> {out}")
    return record


def _train_record(cfg: TrainConfig, settings: dict[str, Any], model: Any, train_wall: float, wall: float,
                  paper: dict[str, Any], history: list[dict[str, Any]]) -> dict[str, Any]:
    steps = int(model.num_timesteps)
    control_dt = make_spec(cfg.mode, **settings).control_dt
    return {
        "mode": cfg.mode, "algo": cfg.algo, "action_mode": cfg.action_mode, "seed": cfg.seed, "envs": cfg.envs,
        "settings": settings, "normalize": cfg.normalize, "log_std_init": cfg.log_std_init, "env_steps": steps,
        "wall_s": wall, "train_wall_s": train_wall,
        "train_real_time_factor": steps * control_dt / train_wall if train_wall > 0 else None,
        "hyperparameters": {k: getattr(model, k) for k in HYPERPARAMETERS if hasattr(model, k)},
        "eval_cycles": cfg.eval_cycles, "paper_gait": paper, "final": history[-1],
        "best": max(history, key=lambda r: r["reward"]), "history": history,
        "versions": versions_record(*LEARNING), "argv": [str(a) for a in cfg.argv],
    }


def plot_curve(history: list[dict[str, Any]], paper: dict[str, Any], path: pathlib.Path, title: str) -> None:
    """Learning curve: evaluation efficiency and return against env steps, the paper gait as a line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = [r["env_steps"] / 1e3 for r in history]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.2))
    for ax, key, label in ((axes[0], "eta_forward", "eta forward (distance per period / L)"),
                           (axes[1], "reward", "episode return")):
        ax.plot(x, [r[key] for r in history], "o-", label="policy (deterministic evaluation)")
        ax.axhline(paper[key], color="k", ls="--", label="paper gait")
        ax.set_xlabel("environment steps (thousands)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    train_returns = [(xi, r["train_episode_return"]) for xi, r in zip(x, history)
                     if r["train_episode_return"] is not None]
    if train_returns:
        axes[1].plot(*zip(*train_returns), "s:", color="tab:orange", label="training episodes (stochastic, last 100)")
        axes[1].legend(fontsize=8)
    axes[0].legend(fontsize=8)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ----------------------------------------------------------------------------------------------------- CMA-ES
@dataclasses.dataclass
class OptimizeConfig:
    """One CMA-ES search over the gait action (``scripts/optimize_gait.py``'s options)."""

    mode: str
    objective: str = "eta_forward"
    """eta_forward (distance per period / L in the rewarded direction), reward (the episode return) or one of
    :data:`beamloco.rl.SCORE_METRICS`."""
    generations: int = 10
    popsize: int = 8
    sigma0: float = 0.3
    """Initial step size (the action range is [-1, 1])."""
    seed: int = 0
    cycles: float | None = None
    """Periods per candidate (None: the paper run)."""
    workers: int = dataclasses.field(default_factory=lambda: os.cpu_count() or 1)
    """Candidates scored at once."""
    executor: str = "process"
    """Where candidates are scored: ``"process"`` (local worker processes) or ``"ray"`` (a Ray cluster,
    :mod:`beamloco.executor`)."""
    fixed: dict[int, float] = dataclasses.field(default_factory=dict)
    """Gait fields held fixed: index in :data:`beamloco.rl.GAIT_FIELDS` -> value (:func:`parse_fixed`)."""
    overrides: dict[str, Any] = dataclasses.field(default_factory=dict)
    defaults: bool = False
    """The mode's defaults instead of :func:`beamloco.rl.training_settings` (the settings training uses)."""
    video: bool = True
    video_cycles: float | None = None
    out: pathlib.Path | str | None = None
    """Output folder (None: results/rl/<Mode>-cmaes)."""
    argv: list[str] = dataclasses.field(default_factory=list)

    @property
    def free(self) -> list[int]:
        return [i for i in range(3) if i not in self.fixed]

    def full(self, x: Any) -> list[float]:
        """The whole gait action from the free coordinates ``x`` and the fixed ones."""
        a = np.zeros(3)
        a[self.free] = np.asarray(x)[: len(self.free)]
        for i, v in self.fixed.items():
            a[i] = v
        return [float(v) for v in a]


def parse_fixed(items: list[str] | None) -> dict[int, float]:
    """``["amplitude=0"]`` -> ``{0: 0.0}``; ValueError for an unknown field or a value outside [-1, 1]."""
    out: dict[int, float] = {}
    for item in items or []:
        name, _, value = item.partition("=")
        if name not in rl.GAIT_FIELDS:
            raise ValueError(f"--fix {item!r}: {name!r} is not one of {', '.join(rl.GAIT_FIELDS)}")
        try:
            v = float(value)
        except ValueError:
            raise ValueError(f"--fix {item!r}: value {value!r} is not a number") from None
        if not -1.0 <= v <= 1.0:
            raise ValueError(f"--fix {item!r}: {v} outside [-1, 1]")
        out[rl.GAIT_FIELDS.index(name)] = v
    return out


def check_optimize(cfg: OptimizeConfig) -> None:
    """ValueError naming what is wrong with ``cfg`` (mode, objective, sizes, nothing left free)."""
    _check_mode(cfg.mode)
    if cfg.objective not in ("eta_forward", "reward", *rl.SCORE_METRICS):
        raise ValueError(f"--objective {cfg.objective!r} is not eta_forward, reward or one of "
                         f"{', '.join(rl.SCORE_METRICS)}")
    if cfg.generations < 1 or cfg.popsize < 2 or cfg.workers < 1 or not 0 < cfg.sigma0 <= 1:
        raise ValueError("--generations >= 1, --popsize >= 2, --workers >= 1, 0 < --sigma0 <= 1")
    if not cfg.free:
        raise ValueError("every gait field is fixed: nothing to optimise")
    check_executor(cfg.executor)


def score(mode: str, action: list[float], objective: str, cycles: float | None, settings: dict[str, Any],
          seed: int) -> dict[str, Any]:
    """One candidate: the constant gait ``action`` measured (a worker process runs this)."""
    rec = rl.evaluate(mode, rl.constant_action(action), action_mode="gait", cycles=cycles, seed=seed, **settings)
    value = rec.get(objective, math.nan)
    rec["objective"] = value if (math.isfinite(value) and not rec["warnings"]) else -math.inf
    return rec


def _failed(err: BaseException) -> dict[str, Any]:
    """A candidate whose worker died or raised: scored as the worst (the search goes on), the reason kept."""
    return {"objective": -math.inf, "sim_seconds": 0.0, "warnings": [f"{type(err).__name__}: {err}"]}


def _search(cfg: OptimizeConfig, settings: dict[str, Any],
            baseline: str) -> tuple[dict[str, Any], list[dict[str, Any]], int, float]:
    """The CMA-ES loop, candidates scored in ``cfg.workers`` processes: the best candidate (with its ``action``),
    the generations, the candidates run and their simulated seconds."""
    import cma

    # one dimension needs no covariance: CMA-ES wants >= 2, so a lone free field gets a dummy second coordinate
    es = cma.CMAEvolutionStrategy(np.zeros(max(2, len(cfg.free))), cfg.sigma0, {
        "bounds": [-1.0, 1.0], "popsize": cfg.popsize, "seed": cfg.seed + 1, "maxiter": cfg.generations,
        "verbose": -9,
    })
    generations: list[dict[str, Any]] = []
    best: dict[str, Any] = {"objective": -math.inf}
    n_eval, sim, t0 = 0, 0.0, time.perf_counter()
    with contextlib.ExitStack() as stack:
        stack.enter_context(session(cfg.executor, cfg.workers))
        # local processes: one pool kept warm over the generations; Ray keeps its own workers
        pool = stack.enter_context(ProcessPoolExecutor(max_workers=cfg.workers)) if cfg.executor == "process" else None
        while not es.stop():
            xs = es.ask()
            actions = [cfg.full(x) for x in xs]
            tasks = [(cfg.mode, a, cfg.objective, cfg.cycles, settings, cfg.seed) for a in actions]
            if pool is not None:
                recs = list(pool.map(score, *zip(*tasks)))
            else:
                done = dict(run_tasks(score, tasks, jobs=cfg.workers, executor=cfg.executor))
                recs = [_failed(done[k]) if isinstance(done[k], BaseException) else done[k] for k in range(len(xs))]
            n = len(xs)
            n_eval, sim = n_eval + n, sim + sum(r["sim_seconds"] for r in recs)
            es.tell(xs, [-r["objective"] if math.isfinite(r["objective"]) else 1e9 for r in recs])
            i = int(np.argmax([r["objective"] for r in recs]))
            finite = [r["objective"] for r in recs if math.isfinite(r["objective"])]
            generations.append({"generation": len(generations) + 1, "best_objective": recs[i]["objective"],
                                "mean_objective": float(np.mean(finite or [math.nan])), "best_action": actions[i],
                                "wall_s": time.perf_counter() - t0})
            if "action" not in best or recs[i]["objective"] > best["objective"]:
                best = {**recs[i], "action": actions[i]}
            print(f"  generation {len(generations):>3d}: best {cfg.objective} {recs[i]['objective']:.4g} at "
                  f"{np.round(actions[i], 3).tolist()}  ({baseline})", flush=True)
    return best, generations, n_eval, sim


def optimize_gait(cfg: OptimizeConfig) -> dict[str, Any]:
    """CMA-ES over the constant gait action of ``cfg.mode``: the best gait beside the paper gait and the zero
    action, every generation and the cost in ``record.json`` (and ``gait.mp4`` unless ``video`` is off); the
    record."""
    check_optimize(cfg)
    settings = {} if cfg.defaults else rl.training_settings(cfg.mode)
    settings.update(cfg.overrides)
    spec = make_spec(cfg.mode, **settings)
    out = pathlib.Path(cfg.out or pathlib.Path("results") / "rl" / f"{cfg.mode}-cmaes")
    out.mkdir(parents=True, exist_ok=True)
    print(f"{cfg.mode}: settings {settings or '(the defaults)'}; maximise {cfg.objective} over "
          f"{', '.join(rl.GAIT_FIELDS[i] for i in cfg.free)}"
          + (f" ({', '.join(f'{rl.GAIT_FIELDS[i]}={v:g}' for i, v in cfg.fixed.items())} fixed)" if cfg.fixed else ""))
    t0 = time.perf_counter()
    # the paper gait as the reproduce run plays it (joint targets at each step's middle), the row every gait is
    # compared with; CMA-ES starts from the zero gait action, the same pattern sampled at each step's start (close for
    # slow gaits, less so for a quick release: the record keeps both, "paper_gait" and "zero_action")
    paper = rl.evaluate(cfg.mode, cycles=cfg.cycles, seed=cfg.seed, **settings)
    paper["objective"] = paper.get(cfg.objective, math.nan)
    zero = score(cfg.mode, [0.0, 0.0, 0.0], cfg.objective, cfg.cycles, settings, cfg.seed)
    best, generations, n_eval, sim = _search(cfg, settings, f"paper gait {paper['objective']:.4g}, zero action "
                                             f"{zero['objective']:.4g}")
    wall = time.perf_counter() - t0
    record: dict[str, Any] = {
        "mode": cfg.mode, "objective": cfg.objective, "settings": settings,
        "fixed": {rl.GAIT_FIELDS[i]: v for i, v in cfg.fixed.items()}, "versions": versions_record(*LEARNING),
        "popsize": cfg.popsize, "generations": len(generations), "evaluations": n_eval, "workers": cfg.workers,
        "env_steps": int(round(sim / spec.control_dt)), "wall_s": wall, "period": spec.period,
        "real_time_factor": sim / wall / cfg.workers if wall > 0 else None,
        "best_gait": {**dict(zip(rl.GAIT_FIELDS, best["action"])), **rl.describe_gait(best["action"], spec.period),
                      "peak_strain": rl.gait_peak_strain(cfg.mode, best["action"], **settings)},
        "paper_peak_strain": rl.gait_peak_strain(cfg.mode, [0.0, 0.0, 0.0], **settings),
        "best": best, "paper_gait": paper, "zero_action": zero, "history": generations, "eval_cycles": cfg.cycles,
        "argv": [str(a) for a in cfg.argv],
    }
    if cfg.video:
        record["video"] = rl.film(cfg.mode, rl.constant_action(best["action"]), out / "gait.mp4", action_mode="gait",
                                  cycles=cfg.video_cycles or cfg.cycles, seed=cfg.seed, **settings)
    (out / "record.json").write_text(json.dumps(record, indent=1, default=str))
    _summarise(record, out)
    return record


def _summarise(record: dict[str, Any], out: pathlib.Path) -> None:
    g, best, paper, objective = record["best_gait"], record["best"], record["paper_gait"], record["objective"]
    print(f"{record['mode']}: best gait amplitude x{g['amplitude_scale']:.3f} (peak strain {g['peak_strain']:.2f} of "
          f"the limit, paper {record['paper_peak_strain']:.2f}), period {g['gait_period']:.3g} s, bias "
          f"{g['bias']:+.3f}: {objective} {best['objective']:.4g} (eta forward {best['eta_forward']:.4f}, speed "
          f"{best['speed']:+.4f} m/s) against the paper gait's {paper['objective']:.4g} (eta forward "
          f"{paper['eta_forward']:.4f}); {record['evaluations']} evaluations, {record['env_steps']} env steps, "
          f"{record['wall_s']:.0f} s -> {out}")
