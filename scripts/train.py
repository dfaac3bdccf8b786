#!/usr/bin/env python
"""Train a Stable-Baselines3 policy (PPO or SAC) on a beamloco mode and measure it like the paper gait.

Needs the ``rl`` extra: on a machine without a GPU install a CPU build of PyTorch first (a plain ``torch``
requirement pulls a CUDA build of several GB), e.g. ``pip install torch==2.13.0`` where that CPU build is on disk, or
``pip install torch --index-url https://download.pytorch.org/whl/cpu``, then ``pip install -e .[rl]``.

    python scripts/train.py Crawl --algo ppo --steps 400000          # one worker process per core
    python scripts/train.py Slither --algo sac --steps 100000 --envs 1
    python scripts/train.py Crawl --steps 256 --envs 2 --eval-every 128 --eval-cycles 1   # a smoke run
    python scripts/train.py Crawl --backend warp --envs 4096 --steps 20000000   # skrl PPO on MuJoCo Warp, one GPU
    python scripts/train.py Crawl --backend warp --device cpu --envs 8 --rollouts 8 --steps 128 --eval-every 64  # no GPU

What it does (:func:`beamloco.studies.learning.train`): the mode under :func:`beamloco.rl.training_settings`
(printed; overrides under which 30 s of bang-bang actions run clean, so exploration never feeds truncated episodes),
Stable-Baselines3 vector envs (``SubprocVecEnv``, one worker per env, seeded ``seed + i``), a progress bar, every
``--eval-every`` steps a deterministic evaluation by :func:`beamloco.rl.evaluate` (the same loop, metrics and episode
as the paper gait's: efficiency per period, speed, heading) and a checkpoint, then a learning-curve PNG, the final
policy, a video of it and a JSON record with the training cost (env steps, wall time, real-time factor of the
training) beside the paper gait measured the same way.  Output folder: ``results/rl/<Mode>-<algo>[-<action_mode>]/``.

``--backend warp`` (:func:`beamloco.studies.learning_warp.train_warp`; the ``warp`` extra) trains skrl's PPO on
``--envs`` worlds of one batched MuJoCo Warp env on ``--device``, with the same settings, network, normalisation and
evaluation, into ``results/rl/<Mode>-ppo-warp-<device>/``: the learning curves of both against training wall time,
``beamloco study rl-table``.
"""

from __future__ import annotations

import argparse
import os
import sys

WARP_WORLDS = 1024
"""Worlds of the batched env by default (``--backend warp``): a GPU's usual batch for PPO on MuJoCo Warp."""


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mode", help="a beamloco mode (beamloco list)")
    ap.add_argument("--algo", choices=("ppo", "sac"), default="ppo")
    ap.add_argument("--action-mode", choices=("curvature", "gait"), default="curvature",
                    help="curvature: every joint's target each step; gait: (amplitude, rate, bias) of the paper gait")
    ap.add_argument("--steps", type=int, default=200_000, help="environment steps in all (all workers)")
    ap.add_argument("--backend", choices=("sb3", "warp"), default="sb3",
                    help="sb3: Stable-Baselines3 on C MuJoCo worker processes; warp: skrl's PPO on one batched "
                         "MuJoCo Warp env (the warp extra)")
    ap.add_argument("--device", default="cuda", help="--backend warp: Warp's device (cuda, cuda:N, or cpu)")
    ap.add_argument("--rollouts", type=int, default=None,
                    help="--backend warp: steps per world between PPO updates (default 32)")
    ap.add_argument("--envs", type=int, default=None,
                    help="worker processes (sb3; default: one per core) or worlds (warp; default 1024)")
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
    return ap.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    from beamloco.cli import parse_overrides
    from beamloco.studies.learning import TrainConfig, train
    from beamloco.studies.learning_warp import PPOSettings, train_warp

    args = parse_args(argv)
    envs = args.envs or (WARP_WORLDS if args.backend == "warp" else os.cpu_count() or 1)
    cfg = TrainConfig(
        mode=args.mode, algo=args.algo, action_mode=args.action_mode, steps=args.steps, envs=envs,
        backend=args.backend, device=args.device,
        seed=args.seed, eval_every=args.eval_every, eval_cycles=args.eval_cycles, overrides=parse_overrides(args.set),
        log_std_init=args.log_std_init, normalize=args.normalize, allow_unclean=args.allow_unclean,
        final_seeds=args.final_seeds, video=not args.no_video, video_cycles=args.video_cycles, out=args.out,
        argv=list(argv if argv is not None else sys.argv[1:]),
    )
    try:
        if cfg.backend == "warp":
            train_warp(cfg, PPOSettings(**({"rollouts": args.rollouts} if args.rollouts else {})))
        elif args.rollouts is not None:
            raise ValueError("--rollouts is for --backend warp (Stable-Baselines3 sizes its own rollouts)")
        else:
            train(cfg)
    except ValueError as err:
        raise SystemExit(f"train.py: {err}") from None
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
