#!/usr/bin/env python
"""Train a Stable-Baselines3 policy (PPO or SAC) on a beamloco mode and measure it like the paper gait.

Needs the ``rl`` extra: on a machine without a GPU install a CPU build of PyTorch first (a plain ``torch``
requirement pulls a CUDA build of several GB), e.g. ``pip install torch==2.13.0`` where that CPU build is on disk, or
``pip install torch --index-url https://download.pytorch.org/whl/cpu``, then ``pip install -e .[rl]``.

    python scripts/train.py Crawl --algo ppo --steps 400000          # one worker process per core
    python scripts/train.py Slither --algo sac --steps 100000 --envs 1
    python scripts/train.py Crawl --steps 256 --envs 2 --eval-every 128 --eval-cycles 1   # a smoke run

What it does: the mode under :func:`beamloco.rl.training_settings` (printed; overrides under which 30 s of bang-bang
actions run clean, so exploration never feeds truncated episodes), Stable-Baselines3 vector envs (``SubprocVecEnv``,
one worker per env, seeded ``seed + i``), a progress bar, every ``--eval-every`` steps a deterministic evaluation by
:func:`beamloco.rl.evaluate` (the same loop, metrics and episode as the paper gait's: efficiency per period, speed,
heading) and a checkpoint, then a learning-curve PNG, the final policy, a video of it and a JSON record with the
training cost (env steps, wall time, real-time factor of the training) beside the paper gait measured the same way.
Output folder: ``results/rl/<Mode>-<algo>[-<action_mode>]/``.
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import sys
import time
from typing import Any

ROOT = pathlib.Path(__file__).resolve().parents[1]


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    from beamloco.cli import parse_overrides

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mode", help="a beamloco mode (beamloco list)")
    ap.add_argument("--algo", choices=("ppo", "sac"), default="ppo")
    ap.add_argument("--action-mode", choices=("curvature", "gait"), default="curvature",
                    help="curvature: every joint's target each step; gait: (amplitude, rate, bias) of the paper gait")
    ap.add_argument("--steps", type=int, default=200_000, help="environment steps in all (all workers)")
    ap.add_argument("--envs", type=int, default=os.cpu_count() or 1, help="worker processes (default: one per core)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--eval-every", type=int, default=20_000, help="environment steps between evaluations")
    ap.add_argument("--eval-cycles", type=float, default=None, help="periods per evaluation (default: the episode)")
    ap.add_argument("--set", nargs="*", metavar="FIELD=VALUE", help="ModeSpec / pattern overrides (after the "
                    "training settings)")
    ap.add_argument("--log-std-init", type=float, default=-1.0,
                    help="PPO: log of the initial action noise (-1: std 0.37 of the +-1 range; SB3's 0 is bang-bang)")
    ap.add_argument("--no-normalize", dest="normalize", action="store_false",
                    help="no running normalisation of observations and rewards (VecNormalize)")
    ap.add_argument("--allow-unclean", action="store_true", help="train a mode with no clean bang-bang settings")
    ap.add_argument("--final-seeds", type=int, default=3, help="evaluate the final policy on seeds 1..n too")
    ap.add_argument("--no-video", action="store_true")
    ap.add_argument("--video-cycles", type=float, default=None, help="periods filmed (default: as evaluated)")
    ap.add_argument("--out", default=None, help="output folder (default results/rl/<Mode>-<algo>)")
    args = ap.parse_args(argv)
    args.overrides = parse_overrides(args.set)
    if args.steps <= 0 or args.envs <= 0 or args.eval_every <= 0:
        ap.error(f"--steps {args.steps}, --envs {args.envs} and --eval-every {args.eval_every} must be positive")
    return args


def settings_for(args: argparse.Namespace) -> dict[str, Any]:
    from beamloco import rl

    try:
        settings = rl.training_settings(args.mode)
    except ValueError as err:
        if not args.allow_unclean or args.mode not in rl.NO_CLEAN_SETTINGS:
            raise SystemExit(f"train.py: {err} (--allow-unclean trains on the defaults anyway)") from None
        settings = {}
    settings.update(args.overrides)
    return settings


HYPERPARAMETERS = ("n_steps", "batch_size", "n_epochs", "gamma", "gae_lambda", "learning_rate", "ent_coef",
                   "learning_starts", "buffer_size", "tau", "train_freq", "gradient_steps")
"""The learner's settings kept in record.json (those the algorithm has)."""


def build_model(args: argparse.Namespace, vec_env: Any) -> Any:
    """PPO / SAC with settings for these short-period, continuous-action tasks (SB3 defaults otherwise)."""
    from stable_baselines3 import PPO, SAC

    if args.algo == "ppo":
        n_steps = max(8, min(1024, args.steps // args.envs))  # rollout per worker (2048 samples on two workers)
        batch = min(64, n_steps * args.envs)
        return PPO("MlpPolicy", vec_env, n_steps=n_steps, batch_size=batch, gae_lambda=0.95, gamma=0.99,
                   learning_rate=3e-4, ent_coef=0.0, seed=args.seed, verbose=0, device="cpu",
                   policy_kwargs={"log_std_init": args.log_std_init})
    return SAC("MlpPolicy", vec_env, learning_starts=min(5000, args.steps // 4), batch_size=256, seed=args.seed,
               verbose=0, device="cpu", train_freq=1, gradient_steps=1)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecMonitor, VecNormalize
    from tqdm import tqdm

    from beamloco import rl
    from beamloco.envs.modes import MODES, make_spec
    from beamloco.versions import LEARNING, versions_record

    mode = args.mode
    if mode not in MODES:
        raise SystemExit(f"train.py: mode={mode!r} is not a beamloco mode; known: {', '.join(MODES)}")
    settings = settings_for(args)
    spec = make_spec(mode, **settings)
    tag = f"{mode}-{args.algo}" + ("" if args.action_mode == "curvature" else f"-{args.action_mode}")
    out = pathlib.Path(args.out or ROOT / "results" / "rl" / tag)
    (out / "checkpoints").mkdir(parents=True, exist_ok=True)
    print(f"{mode}: training settings {settings or '(the defaults)'}"
          + (f" -- at the defaults 30 s of bang-bang truncate: {rl.BANG_BANG_TRUNCATES[mode]}"
             if mode in rl.BANG_BANG_TRUNCATES else " -- 30 s of bang-bang run clean at the defaults"))
    print(f"  timestep {spec.timestep * 1e3:g} ms, control period {spec.control_dt * 1e3:g} ms, episode "
          f"{rl.episode_steps(mode)} steps ({spec.episode_seconds:g} s), {args.envs} worker(s), {args.algo.upper()}, "
          f"action_mode={args.action_mode}")

    fns = [rl.make_env(mode, args.action_mode, **settings) for _ in range(args.envs)]
    vec = VecMonitor(SubprocVecEnv(fns) if args.envs > 1 else DummyVecEnv(fns))
    # running mean / std of observations and returns (the usual for MuJoCo locomotion): the joint rates and the
    # velocities differ by orders of magnitude; the policy sees normalised observations, so evaluation does too
    norm = VecNormalize(vec, norm_obs=True, norm_reward=True, gamma=0.99) if args.normalize else None
    model = build_model(args, norm or vec)

    def factory(env: Any):
        if norm is None:
            return lambda obs: model.predict(obs, deterministic=True)[0]
        return lambda obs: model.predict(norm.normalize_obs(obs), deterministic=True)[0]

    def evaluate() -> dict[str, Any]:
        return rl.evaluate(mode, factory, action_mode=args.action_mode, cycles=args.eval_cycles, **settings)

    paper = rl.evaluate(mode, cycles=args.eval_cycles, **settings)
    history: list[dict[str, Any]] = []
    t_start = time.perf_counter()

    class Progress(BaseCallback):
        """Progress bar, periodic evaluation and checkpoints (every ``--eval-every`` env steps)."""

        def _on_training_start(self) -> None:
            self.bar = tqdm(total=args.steps, unit="step", disable=None, desc=tag)
            self.next_eval = args.eval_every
            self.train_wall = 0.0
            self.t0 = time.perf_counter()

        def _on_step(self) -> bool:
            n = self.num_timesteps
            self.bar.update(n - self.bar.n)
            if n >= self.next_eval:
                self.next_eval += args.eval_every
                self.record(n)
            return True

        def record(self, n: int) -> None:
            self.train_wall += time.perf_counter() - self.t0
            ev = evaluate()
            ep = [e["r"] for e in self.model.ep_info_buffer] if self.model.ep_info_buffer else []
            row = {"env_steps": n, "train_wall_s": self.train_wall, "train_episode_return": (
                sum(ep) / len(ep) if ep else None), **ev}
            history.append(row)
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

    cb = Progress()
    model.learn(total_timesteps=args.steps, callback=cb)
    vec.close()
    wall = time.perf_counter() - t_start
    model.save(out / "policy.zip")
    if norm is not None:
        norm.save(str(out / "vecnormalize.pkl"))  # the observation statistics the policy was trained with
    steps = int(model.num_timesteps)
    final = history[-1]
    best = max(history, key=lambda r: r["reward"])
    record: dict[str, Any] = {
        "mode": mode, "algo": args.algo, "action_mode": args.action_mode, "seed": args.seed, "envs": args.envs,
        "settings": settings, "normalize": args.normalize, "log_std_init": args.log_std_init, "env_steps": steps,
        "wall_s": wall, "train_wall_s": cb.train_wall,
        "train_real_time_factor": steps * spec.control_dt / cb.train_wall if cb.train_wall > 0 else None,
        "hyperparameters": {k: getattr(model, k) for k in HYPERPARAMETERS if hasattr(model, k)},
        "eval_cycles": args.eval_cycles, "paper_gait": paper, "final": final, "best": best, "history": history,
        "versions": versions_record(*LEARNING),
        "argv": [str(a) for a in (argv if argv is not None else sys.argv[1:])],
    }
    # the final policy from other starts (the reset noise of seeds 1..n): one evaluation can be a lucky one
    record["final_other_seeds"] = [
        rl.evaluate(mode, factory, action_mode=args.action_mode, cycles=args.eval_cycles, seed=s, **settings)
        for s in range(1, args.final_seeds + 1)
    ]
    if not args.no_video:
        record["video"] = rl.film(mode, factory, out / "policy.mp4", action_mode=args.action_mode,
                                  cycles=args.video_cycles or args.eval_cycles, **settings)
    (out / "record.json").write_text(json.dumps(record, indent=1, default=str))
    plot_curve(history, paper, out / "learning_curve.png", f"{tag}: {steps} env steps, {wall:.0f} s")
    print(f"{tag}: {steps} env steps in {wall:.0f} s (training {cb.train_wall:.0f} s, real-time factor "
          f"{record['train_real_time_factor']:.1f}); final eta forward {final['eta_forward']:+.4f}, speed "
          f"{final['speed']:+.4f} m/s; paper gait eta forward {paper['eta_forward']:+.4f}, speed "
          f"{paper['speed']:+.4f} m/s -> {out}")
    return 0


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
    train = [(xi, r["train_episode_return"]) for xi, r in zip(x, history) if r["train_episode_return"] is not None]
    if train:
        axes[1].plot(*zip(*train), "s:", color="tab:orange", label="training episodes (stochastic, last 100)")
        axes[1].legend(fontsize=8)
    axes[0].legend(fontsize=8)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
