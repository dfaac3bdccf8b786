#!/usr/bin/env python
"""SandSwim's DEM bed on MuJoCo Warp with its refusal lifted, on the suite's 3 cm test bed (docs/warp.md).

    python scripts/warp_dem_probe.py                 # parity after 0.2 and 1 s, then the 8 s episode's displacement
    python scripts/warp_dem_probe.py --seconds 8     # only the episode
    python scripts/warp_dem_probe.py --default-bed   # the default bed at one world, buffers sized from C's counts

``beamloco.warp_vec`` refuses ``medium="sand"`` (the default bed's batched buffers outgrow a 24 GB machine at one
world); this probe lets the bed through in its own process only, to measure what the refusal would cost once the
buffers are sized: how far the two backends' trajectories part (a granular bed is chaotic), and how far the beam
swims on each over the paper gait's episode (MuJoCo Warp seeds 0 and 3; C seeds 0-3). Warp's CPU device: minutes.
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np

import beamloco.warp_vec as warp_vec
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.studies import warp_backend

TEST_BED = {"grain_radius": 0.03, "bed_below": 0.07, "bed_width": 0.7}
"""The suite's SandSwim bed (tests/conftest.py): 1709 grains of 3 cm."""


def _let_the_bed_through() -> None:
    refuse = warp_vec.unsupported

    def unsupported(spec, action_mode="curvature", env=None):
        return None if spec.medium == "sand" else refuse(spec, action_mode, env)

    warp_vec.unsupported = warp_backend.unsupported = unsupported


def _peak_gb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6  # kB on Linux


def default_bed() -> None:
    """The default bed (8689 bodies) at one world: C's contact and row counts over 0.5 s of the paper gait, then
    MuJoCo Warp with buffers of 1.5x those; what fails, if anything, and the peak memory."""
    env = BeamEnv("SandSwim")
    obs = env.reset(seed=0)[0]
    gait, d = paper_gait(env), env.data
    ncon, nefc = d.ncon, d.nefc
    for _ in range(int(round(0.5 / env.mode.control_dt))):
        obs = env.step(gait(obs))[0]
        ncon, nefc = max(ncon, d.ncon), max(nefc, d.nefc)
    print(f"C MuJoCo: nv = {env.model.nv}, up to {ncon} contacts and {nefc} constraint rows in 0.5 s "
          f"(peak {_peak_gb():.1f} GB)", flush=True)
    t0 = time.perf_counter()
    try:
        venv = warp_vec.WarpVecEnv("SandSwim", num_envs=1, device="cpu", nconmax=int(1.5 * ncon),
                                   njmax=int(1.5 * nefc))
        venv.reset(seed=[0])
        venv.step(venv.paper_gait_actions())
        print(f"MuJoCo Warp: built and stepped in {time.perf_counter() - t0:.0f} s (peak {_peak_gb():.1f} GB)")
    except MemoryError as err:  # numpy's allocation error is one
        print(f"MuJoCo Warp: out of memory after {time.perf_counter() - t0:.0f} s (peak {_peak_gb():.1f} GB): {err}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, nargs="+", default=[0.2, 1.0, 8.0],
                    help="parity runs of these lengths; the last is the displacement run (default 0.2 1 8)")
    ap.add_argument("--default-bed", action="store_true",
                    help="instead: build the default bed at one world, its contact buffers 1.5x C's largest counts "
                         "over 0.5 s, and report how far it gets and the memory it took")
    args = ap.parse_args()
    import warp

    warp.config.log_level = warp.LOG_WARNING
    _let_the_bed_through()
    if args.default_bed:
        default_bed()
        return
    *parities, episode = args.seconds
    for seconds in parities:
        r = warp_backend.parity("SandSwim", seconds, **TEST_BED)
        print(f"after {seconds:g} s: COM difference per world {np.round(r['com_differences'], 6).tolist()} m, C moved "
              f"{r['c_displacement']:.4f} m", flush=True)
    t0 = time.perf_counter()
    venv = warp_vec.WarpVecEnv("SandSwim", num_envs=2, device="cpu", **TEST_BED)
    venv.reset(seed=[0, 3])
    n = int(round(episode / venv.mode.control_dt))
    x0 = venv.com().numpy()[:, 0].copy()
    truncated = False
    for _ in range(n):
        truncated = truncated or bool(venv.step(venv.paper_gait_actions())[3].any())
    moved = venv.com().numpy()[:, 0] - x0
    print(f"MuJoCo Warp, seeds 0 and 3: {np.round(moved, 3).tolist()} m in {episode:g} s (truncated: {truncated}; "
          f"{time.perf_counter() - t0:.0f} s)", flush=True)
    for seed in range(4):
        env = BeamEnv("SandSwim", **TEST_BED)
        obs = env.reset(seed=seed)[0]
        gait, x = paper_gait(env), env.com()[0]
        for _ in range(n):
            obs = env.step(gait(obs))[0]
        print(f"C MuJoCo, seed {seed}: {env.com()[0] - x:.3f} m", flush=True)


if __name__ == "__main__":
    main()
