"""The MuJoCo Warp backend (:mod:`beamloco.warp_vec`) measured: its throughput against the number of worlds beside
the C backend on every CPU core, and how closely it follows the C backend's trajectories.

Part ``throughput`` (the default; also ``beamloco bench warp``): env steps per second against the number of worlds,
beside the C backend on every CPU core (``gymnasium.make_vec(..., vectorization_mode="async")``), in the same run.

For each mode and each ``--num-envs``, a :class:`~beamloco.warp_vec.WarpVecEnv` on ``--device`` is reset and
stepped ``--steps`` control steps under fixed random actions (drawn once, on the device, so that the loop times the
env and not the policy), after one untimed warm-up step (kernel compilation, CUDA graph capture).  Reported: env
steps per second (worlds x steps / wall s), the real-time factor per world (simulated s per wall s) and the speed-up
against the C backend's async vector env over every CPU core, timed the same way.  Modes the backend refuses (edge
contact, DEM sand) are listed with the reason, not run.

Part ``parity``: every mode the backend runs (or ``--modes``), two worlds from seeds 0 and 3 under the paper gait for
``--seconds``, beside two C-backend envs reset with the same seeds and given the same actions: the largest
centre-of-mass difference (m) and the C backend's displacement over the same time.

    beamloco study warp [--part throughput parity] [--modes Crawl,Swim] [--device cpu|cuda] [--num-envs 1 8 64]
    beamloco bench warp ...       (the throughput part)
"""

from __future__ import annotations

import argparse
import os
import time
from typing import Any

import gymnasium
import numpy as np

from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.modes import MODES
from beamloco.studies.harness import Study, Table, check_modes
from beamloco.warp_vec import WarpVecEnv, unsupported

MODES_DEFAULT = ("Crawl", "Slither", "Swim", "SandSwim")
"""The issue's four: two it runs (Crawl, Swim) and two it refuses so far (Slither's edges, SandSwim's bed)."""
NUM_ENVS_CPU = (1, 8, 64)
"""Worlds per batch on Warp's CPU device (a GPU run asks for up to 8192: ``--num-envs 1 64 1024 8192``)."""


def warp_rate(name: str, num_envs: int, device: str, steps: int, seed: int = 0) -> dict[str, Any]:
    """Env steps per second of ``num_envs`` worlds of ``name`` on ``device`` (one warm-up step untimed)."""
    import torch

    venv = WarpVecEnv(name, num_envs=num_envs, device=device)
    venv.reset(seed=seed)
    gen = torch.Generator(device="cpu").manual_seed(seed)
    actions = (torch.rand(venv.action_space.shape, generator=gen) * 2 - 1).to(venv.com().device)
    venv.step(actions)
    t0 = time.perf_counter()
    for _ in range(steps):
        venv.step(actions)
    if device.startswith("cuda"):
        torch.cuda.synchronize()
    wall = time.perf_counter() - t0
    out = {"backend": f"MuJoCo Warp ({device})", "mode": name, "num_envs": num_envs, "steps": steps,
           "env_steps_per_s": num_envs * steps / wall, "rtf_per_world": steps * venv.mode.control_dt / wall,
           "versions": venv.versions}
    venv.close()
    return out


def c_rate(name: str, num_envs: int, steps: int, seed: int = 0) -> dict[str, Any]:
    """The same for the C backend: ``num_envs`` worker processes (``make_vec`` async)."""
    envs = gymnasium.make_vec(MODES[name].env_id, num_envs=num_envs, vectorization_mode="async")
    envs.reset(seed=seed)
    actions = np.random.default_rng(seed).uniform(-1, 1, envs.action_space.shape).astype(np.float32)
    envs.step(actions)
    t0 = time.perf_counter()
    for _ in range(steps):
        envs.step(actions)
    wall = time.perf_counter() - t0
    envs.close()
    return {"backend": f"C MuJoCo, {num_envs} processes (async)", "mode": name, "num_envs": num_envs,
            "steps": steps, "env_steps_per_s": num_envs * steps / wall,
            "rtf_per_world": steps * MODES[name].control_dt / wall}


def part_throughput(args: argparse.Namespace) -> Table:
    cases: list[tuple[str, str, int]] = []
    refused: list[str] = []
    for name in args.modes or MODES_DEFAULT:
        why = unsupported(MODES[name])
        if why:
            refused.append(f"- {name}: not run, the backend refuses it: {why}.")
            continue
        cases.append((name, "c", args.cpus))
        cases += [(name, "warp", n) for n in args.num_envs]
    baseline: dict[str, float] = {}

    def run(case: tuple[str, str, int]) -> dict[str, Any]:
        name, backend, n = case
        r = c_rate(name, n, args.steps) if backend == "c" else warp_rate(name, n, args.device, args.steps)
        if backend == "c":
            baseline[name] = r["env_steps_per_s"]
        return r

    def row(case: tuple[str, str, int], r: dict[str, Any]) -> str:
        ratio = r["env_steps_per_s"] / baseline[r["mode"]] if r["mode"] in baseline else float("nan")
        return (f"| {r['mode']} | {r['backend']} | {r['num_envs']} | {r['env_steps_per_s']:.4g} | "
                f"{r['rtf_per_world']:.3g} | {ratio:.3g} |")

    return Table(
        head=["## Env steps per second against the number of worlds", "",
              f"{args.steps} control steps under fixed random actions after one warm-up step; device "
              f"`{args.device}`; C baseline: {args.cpus} worker processes.", "",
              "| mode | backend | worlds | env steps / s | real-time factor per world | against C on every core |",
              "|---|---|---|---|---|---|"],
        cases=cases,
        run=run,
        row=row,
        record=lambda case, r: r,
        tail=[""] + refused if refused else [],
    )


def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--modes", type=lambda s: [m for m in s.split(",") if m], default=None,
                    help=f"comma-separated modes (default: {','.join(MODES_DEFAULT)} for throughput, every mode "
                    "the backend runs for parity)")
    ap.add_argument("--seconds", type=float, default=1.0, help="simulated seconds of the parity runs (default 1)")
    ap.add_argument("--device", default="cpu", help="MuJoCo Warp's device: cpu or cuda (default: cpu)")
    ap.add_argument("--num-envs", type=int, nargs="+", default=list(NUM_ENVS_CPU),
                    help=f"worlds per batch (default: {' '.join(map(str, NUM_ENVS_CPU))})")
    ap.add_argument("--steps", type=int, default=20, help="timed control steps per case (default: 20)")
    ap.add_argument("--cpus", type=int, default=os.cpu_count() or 1,
                    help="worker processes of the C baseline (default: every core)")


def _title(args: argparse.Namespace) -> list[str]:
    check_modes("warp", args.modes)
    if min(args.num_envs) < 1 or args.steps < 1 or args.cpus < 1 or not args.seconds > 0:
        raise SystemExit("beamloco study warp: --num-envs, --steps and --cpus must be >= 1, --seconds > 0")
    return ["# The MuJoCo Warp backend: throughput and parity with C MuJoCo", ""]


def parity(name: str, seconds: float, seeds: tuple[int, ...] = (0, 3), **overrides: Any) -> dict[str, Any]:
    """Two worlds of ``name`` on Warp's CPU device and two C-backend envs, the same seeds and the C backend's
    paper-gait actions for both (a square wave switching exactly at a step's clock may switch one step apart on the
    two clocks: float32 against float64 time): the largest start difference of the observations, each world's
    centre-of-mass difference (m) at the end, whether any world was truncated.  ``overrides`` go to both."""
    venv = WarpVecEnv(name, num_envs=len(seeds), device="cpu", **overrides)
    start, _ = venv.reset(seed=list(seeds))
    envs = [BeamEnv(name, **overrides) for _ in seeds]
    obs = [e.reset(seed=s)[0] for e, s in zip(envs, seeds)]
    start_difference = float(np.abs(start.numpy() - np.array(obs)).max())
    gaits = [paper_gait(e) for e in envs]
    truncated = False
    for _ in range(int(round(seconds / venv.mode.control_dt))):
        actions = [g(o) for g, o in zip(gaits, obs)]
        out = venv.step(np.array(actions, dtype=np.float32))
        obs = [e.step(a)[0] for e, a in zip(envs, actions)]
        truncated = truncated or bool(out[2].any() or out[3].any())
    per_world = np.abs(venv.com().numpy() - np.array([e.com() for e in envs])).max(axis=1)
    moved = max(abs(e.displacement()) for e in envs)
    venv.close()
    return {"mode": name, "seconds": seconds, "start_difference": start_difference,
            "com_difference": float(per_world.max()), "com_differences": per_world.tolist(),
            "c_displacement": float(moved), "truncated": truncated}


def part_parity(args: argparse.Namespace) -> Table:
    names = args.modes or [n for n in MODES if unsupported(MODES[n]) is None]
    return Table(
        head=["## Parity with C MuJoCo", "",
              f"Two worlds (seeds 0 and 3) on Warp's CPU device against two C-backend envs, the same paper-gait "
              f"actions, {args.seconds:g} s; the largest centre-of-mass difference.", "",
              "| mode | COM difference (m) | C displacement (m) | truncated |", "|---|---|---|---|"],
        cases=[n for n in names if unsupported(MODES[n]) is None],
        run=lambda name: parity(name, args.seconds),
        row=lambda name, r: (f"| {name} | {r['com_difference']:.2g} | {r['c_displacement']:.3g} | "
                             f"{'yes' if r['truncated'] else 'no'} |"),
        record=lambda name, r: r,
    )


STUDY = Study(
    name="warp",
    measures="The MuJoCo Warp backend: env steps per second against worlds beside C on every core; parity with C.",
    writes="results/warp.md (+ .json)",
    out="results/warp.md",
    title=_title,
    parts={"throughput": part_throughput, "parity": part_parity},
    default_parts=("throughput",),
    arguments=_arguments,
    versions=("mujoco-warp", "warp-lang", "torch"),
    doc=__doc__,
)
