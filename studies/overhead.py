"""Environment overhead against raw MuJoCo, the Gymnasium Swimmer-v5 peer, and batched stepping.

* :func:`env_overhead` times ``env.step`` against ``mujoco.mj_step(model, data, nstep=frame_skip)`` on the same model
  and state, for each beamloco mode, and :func:`swimmer_overhead` the same for Gymnasium's ``Swimmer-v5`` as a peer,
  in the same run.
* :func:`batch_speedup` steps several simulations of a sweep (e.g. ``reproduce``'s Poisson-ratio sweep) through
  ``mujoco.batch.Batch`` on 2 threads, chunked per control step, with the Poisson edge update of every simulation in
  between, against the sequential environment loop; it checks the two give identical trajectories.

Command line: ``beamloco study overhead [--modes M,N] [--repeats 5] [--no-batch] ...`` (also ``beamloco bench
overhead``).  Writes ``results/overhead.md`` and ``.json`` (``--out`` names the folder).  Overhead timings are the
process's CPU time, far less disturbed than wall time by other processes on a shared machine; the batch's are wall
time, with the load average beside them.
"""

from __future__ import annotations

import argparse
import math
import os
import time
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence

import mujoco
import numpy as np

from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import gait_targets, paper_gait
from beamloco.envs.modes import MODES
from beamloco.studies.bench_modes import default_modes
from beamloco.studies.harness import Report, Study, clean, fmt, machine, progress, write_report


def _clock() -> float:
    """CPU time of this process (s): the overhead ratios compare two loops of the same process, and CPU time is far
    less disturbed than wall time by other processes on a shared machine.  (Profile parts use it too.)"""
    return time.process_time()


# ------------------------------------------------------------------------------------------------------ overhead
def env_overhead(mode: str, steps: int = 200, repeats: int = 5, **overrides: Any) -> dict[str, Any]:
    """``BeamEnv.step`` (and through ``gymnasium.make``) against raw ``mj_step(nstep=frame_skip)`` on the same model.

    The actions of one paper-gait episode are recorded, then replayed by the env and, as raw MuJoCo, by writing the same
    controls and Poisson edge positions (``geom_pos``) and calling ``mj_step`` from the same initial state with the
    same step refinement (``info["substeps"]``: the jumps' landings), so both integrate the same trajectory.  Best of
    ``repeats``, interleaved.  ``ratio`` is raw time / env time (1 = no overhead).
    """
    import gymnasium

    env = BeamEnv(mode, **overrides)
    spec = env.mode
    episode = _record_episode(env, steps)
    run_raw = _raw_replay(env, episode)
    wrapped = gymnasium.make(spec.env_id, **overrides)
    t_env, t_raw, t_gym = math.inf, math.inf, math.inf
    for _ in range(repeats):
        t_raw = min(t_raw, run_raw())
        t_env = min(t_env, _env_replay(env, episode["actions"]))
        t_gym = min(t_gym, _env_replay(wrapped, episode["actions"]))
    profile = profile_step(env, episode["actions"][len(episode["actions"]) // 2])
    wrapped.close()
    env.close()
    return {
        "env": spec.env_id,
        "n_segments": spec.n_segments,
        "timestep": spec.timestep,
        "frame_skip": spec.frame_skip,
        "steps": steps,
        "refined_steps": sum(r > 1 for r in episode["substeps"]),
        "raw_us_per_step": 1e6 * t_raw / steps,
        "env_us_per_step": 1e6 * t_env / steps,
        "gym_us_per_step": 1e6 * t_gym / steps,
        "ratio": t_raw / t_env,
        "ratio_gym_make": t_raw / t_gym,
        "profile_us": profile,
    }


def _record_episode(env: BeamEnv, steps: int) -> dict[str, list[Any]]:
    """The paper gait's actions, and what each step wrote: controls, Poisson edge positions, step refinement."""
    policy = paper_gait(env)
    obs, _ = env.reset(seed=0)
    out: dict[str, list[Any]] = {"actions": [], "ctrls": [], "geoms": [], "substeps": []}
    m, d = env.model, env.data
    for _ in range(steps):
        a = policy(obs)
        out["actions"].append(a)
        obs, _, _, _, info = env.step(a)
        out["ctrls"].append(d.ctrl.copy())
        out["geoms"].append(m.geom_pos.copy())  # the Poisson edge heights the step used: raw replays them too
        out["substeps"].append(info["substeps"])
    return out


def _env_replay(env: Any, actions: Sequence[np.ndarray]) -> float:
    env.reset(seed=0)
    t0 = _clock()
    for a in actions:
        env.step(a)
    return _clock() - t0


def _raw_replay(env: BeamEnv, episode: dict[str, list[Any]]) -> Callable[[], float]:
    """A replay of ``episode`` by raw ``mj_step`` from the env's reset state; it returns its CPU time."""
    m, d, spec = env.model, env.data, env.mode
    sig = mujoco.mjtState.mjSTATE_INTEGRATION
    env.reset(seed=0)
    state0 = np.empty(mujoco.mj_stateSize(m, sig))
    mujoco.mj_getState(m, d, state0, sig)
    geom0 = m.geom_pos.copy()

    def run_raw() -> float:
        mujoco.mj_setState(m, d, state0, sig)
        m.geom_pos[:] = geom0
        mujoco.mj_forward(m, d)
        t0 = _clock()
        for c, g, r in zip(episode["ctrls"], episode["geoms"], episode["substeps"]):
            d.ctrl[:] = c
            m.geom_pos[:] = g
            if r == 1:
                mujoco.mj_step(m, d, nstep=spec.frame_skip)
            else:
                m.opt.timestep = spec.timestep / r
                mujoco.mj_step(m, d, nstep=spec.frame_skip * r)
                m.opt.timestep = spec.timestep
        return _clock() - t0

    return run_raw


def profile_step(env: BeamEnv, action: np.ndarray, n: int = 2000) -> dict[str, float]:
    """Microseconds per call of each Python part of ``BeamEnv.step`` at the env's current state (no physics step)."""
    parts = env.step_parts(action)
    out = {}
    for name, fn in parts.items():
        fn()
        t0 = _clock()
        for _ in range(n):
            fn()
        out[name] = 1e6 * (_clock() - t0) / n
    return out


def swimmer_overhead(steps: int = 2000, repeats: int = 5) -> dict[str, Any]:
    """The peer: Gymnasium ``Swimmer-v5`` ``env.step`` against ``mj_step(nstep=frame_skip)`` on its own model."""
    import gymnasium

    env = gymnasium.make("Swimmer-v5")
    base = env.unwrapped
    m, d, skip = base.model, base.data, base.frame_skip
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (steps,) + env.action_space.shape).astype(env.action_space.dtype)

    def run_raw() -> float:
        env.reset(seed=0)
        t0 = _clock()
        for a in actions:
            d.ctrl[:] = a
            mujoco.mj_step(m, d, nstep=skip)
        return _clock() - t0

    t_env, t_raw = math.inf, math.inf
    for _ in range(repeats):
        t_raw = min(t_raw, run_raw())
        t_env = min(t_env, _env_replay(env, actions))
    env.close()
    return {
        "env": "Swimmer-v5 (gymnasium.make)",
        "frame_skip": skip,
        "steps": steps,
        "raw_us_per_step": 1e6 * t_raw / steps,
        "env_us_per_step": 1e6 * t_env / steps,
        "ratio": t_raw / t_env,
    }


# --------------------------------------------------------------------------------------------------------- batch
def batch_speedup(
    mode: str = "Slither",
    sweep: Sequence[dict[str, Any]] = ({"poisson": -0.3}, {"poisson": 0.0}, {"poisson": 0.3}, {"poisson": -0.5}),
    cycles: float = 1.0,
    nthread: int = 2,
    repeats: int = 3,
) -> dict[str, Any]:
    """A ``reproduce``-style sweep of ``mode`` stepped sequentially through ``BeamEnv`` and through
    ``mujoco.batch.Batch`` on ``nthread`` threads.

    ``Batch`` cannot run Python inside ``step(nstep)``, so the batch is stepped one control period at a time
    (``nstep=frame_skip``); in between, the paper gait's controls and the Poisson edge heights of every simulation are
    computed and written into the batch's state and the simulations' own models (``set_models``), exactly as
    ``BeamEnv.step`` does -- so the trajectories match the sequential loop bit for bit (checked) unless the env
    refines its step under fast motion (``info["substeps"] > 1``), which one ``Batch.step`` cannot do per
    simulation: ``env_refined_steps`` counts those env steps, and the comparison then says so.
    """
    envs = [BeamEnv(mode, **over) for over in sweep]
    spec0 = envs[0].mode
    n_ctrl = int(round(cycles * spec0.period / spec0.control_dt))
    _check_batchable(envs)
    t_seq, t_b1, t_bn = math.inf, math.inf, math.inf
    for _ in range(repeats):  # interleaved, best of repeats: the machine may be shared
        t, seq, refined = _sequential(envs, n_ctrl)
        t_seq = min(t_seq, t)
        t, q1 = _batched(envs, n_ctrl, 1)
        t_b1 = min(t_b1, t)
        t, qn = _batched(envs, n_ctrl, nthread)
        t_bn = min(t_bn, t)
    for e in envs:
        e.close()
    return {
        "mode": mode,
        "nsim": len(envs),
        "sweep": [dict(s) for s in sweep],
        "control_steps": n_ctrl,
        "sim_seconds_each": n_ctrl * spec0.control_dt,
        "sequential_env_s": t_seq,
        "batch_1thread_s": t_b1,
        "batch_nthread_s": t_bn,
        "nthread": nthread,
        "repeats": repeats,
        "load_average": os.getloadavg()[0] if hasattr(os, "getloadavg") else None,
        "speedup_vs_sequential_env": t_seq / t_bn,
        "speedup_threads": t_b1 / t_bn,
        "max_abs_diff_qpos_vs_sequential": float(np.max(np.abs(qn - seq))),
        "bit_identical": bool(np.array_equal(qn, seq) and np.array_equal(q1, seq)),
        "env_refined_steps": refined,
        "env_steps": n_ctrl * len(envs),
    }


def _check_batchable(envs: Sequence[BeamEnv]) -> None:
    spec0 = envs[0].mode
    for e in envs:
        key = (e.mode.frame_skip, e.mode.n_segments, e.mode.timestep)
        if key != (spec0.frame_skip, spec0.n_segments, spec0.timestep):
            raise ValueError("a batched sweep needs one N, timestep and frame_skip")
        if e.between_steps is not None:
            raise ValueError(f"{e.mode.name} with medium={e.mode.medium!r}: its medium hook (surface buoyancy, granular "
                             "forces) is not replayed between batched control steps")


def _sequential(envs: Sequence[BeamEnv], n_ctrl: int) -> tuple[float, np.ndarray, int]:
    """The environment loop that reproduce runs: wall time, final qpos of each, env steps run refined (fast
    motion), which Batch cannot replay."""
    t0 = time.perf_counter()
    final, refined = [], 0
    for e in envs:
        policy = paper_gait(e)
        obs, _ = e.reset(seed=0)
        for _ in range(n_ctrl):
            obs, _, _, _, info = e.step(policy(obs))
            refined += info["substeps"] > 1
        final.append(e.data.qpos.copy())
    return time.perf_counter() - t0, np.array(final), refined


def _batched(envs: Sequence[BeamEnv], n_ctrl: int, threads: int) -> tuple[float, np.ndarray]:
    """The same sweep through one ``mujoco.batch.Batch``: wall time, final qpos of each simulation."""
    from mujoco import batch as mjbatch

    for e in envs:
        e.reset(seed=0)
    b = mjbatch.Batch(envs[0].model, nsim=len(envs), nthread=threads)
    b.set_models([e.model for e in envs])
    sig = mujoco.mjtState.mjSTATE_INTEGRATION
    if b.nstate != mujoco.mj_stateSize(envs[0].model, sig):
        raise RuntimeError("unexpected batch state layout")
    for i, e in enumerate(envs):
        mujoco.mj_getState(e.model, e.data, b.state[i], sig)
    qpos, ctrl, times = b.bind("qpos"), b.bind("ctrl"), b.bind("time")
    hook = _EdgeHook(envs)
    limit = envs[0].ctrl_limit
    t0 = time.perf_counter()
    for _ in range(n_ctrl):
        for i, e in enumerate(envs):  # controls: the paper gait at mid control period, as paper_gait + step do
            t_bar = (times[i] + 0.5 * e.mode.control_dt) / e.mode.period
            u = np.clip(gait_targets(e.mode, e.layout.joint_s_bar, t_bar) / limit, -1.0, 1.0).astype(np.float32)
            ctrl[i] = e.actuator_controls(np.clip(u.astype(np.float64), -1.0, 1.0))
        hook(qpos)
        b.step(nstep=envs[0].mode.frame_skip)
    wall = time.perf_counter() - t0
    if np.any(b.warning[:, :, 1] > 0):
        raise RuntimeError("physics warnings in the batch")
    return wall, qpos.copy()


def batch_identity(b: dict[str, Any]) -> str:
    """The "identical to env loop" cell of one :func:`batch_speedup` result, with the reason when it is not."""
    if b["bit_identical"]:
        return "yes"
    why = f"no (max diff {b['max_abs_diff_qpos_vs_sequential']:.2g})"
    if b.get("env_refined_steps"):
        why += f"; the env refined {b['env_refined_steps']} of {b['env_steps']} steps, one Batch.step cannot"
    return why


class _EdgeHook:
    """The Poisson edge update between control steps of a batch: each simulation's own
    :meth:`BeamEnv.update_contact_geometry` on the batch's current ``qpos`` (one implementation, ~10 us each)."""

    def __init__(self, envs: Sequence[BeamEnv]) -> None:
        self.envs = envs
        self.active = envs[0].mode.contact == "edges"

    def __call__(self, qpos: np.ndarray) -> None:
        if not self.active:
            return
        for i, e in enumerate(self.envs):
            e.data.qpos[:] = qpos[i]
            e.update_contact_geometry()


# ------------------------------------------------------------------------------------------------------- writing
def overhead_markdown(res: dict[str, Any]) -> str:
    lines = [
        "# Environment overhead and batched stepping",
        "",
        f"Measured on {res['machine']['date']}, {res['machine']['cpus']} CPUs. Overhead: CPU time of the process "
        f"(`time.process_time`), best of {res['repeats']} interleaved repeats. Batch: wall time.",
        "",
        *overhead_table(res),
    ]
    if res.get("batch"):
        lines += batch_table(res)
    lines.append("")
    return "\n".join(lines)


def overhead_table(res: dict[str, Any]) -> list[str]:
    """env.step against raw mj_step for each mode and the peer, then where the Python time of a step goes."""
    lines = [
        "## env.step against raw mj_step",
        "",
        "ratio = raw time / env time on the same model, state, controls, edge positions and frame skip "
        "(1.0 = no overhead; target >= 0.95).",
        "",
        "| env | N | dt (ms) | skip | raw us/step | env us/step | ratio | via gymnasium.make us/step | ratio |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in res["beamloco"]:
        lines.append(
            f"| {r['env']} | {r['n_segments']} | {1e3 * r['timestep']:g} | {r['frame_skip']} | "
            f"{r['raw_us_per_step']:.1f} | {r['env_us_per_step']:.1f} | **{r['ratio']:.3f}** | "
            f"{r['gym_us_per_step']:.1f} | {r['ratio_gym_make']:.3f} |"
        )
    s = res["peer"]
    lines.append(
        f"| {s['env']} (peer) | - | - | {s['frame_skip']} | {s['raw_us_per_step']:.1f} | {s['env_us_per_step']:.1f} | "
        f"**{s['ratio']:.3f}** | - | - |"
    )
    lines += ["", "### Where the Python time of BeamEnv.step goes (us per call)", ""]
    names = list(res["beamloco"][0]["profile_us"])
    lines.append("| env | " + " | ".join(names) + " |")
    lines.append("|---|" + "---:|" * len(names))
    for r in res["beamloco"]:
        lines.append(f"| {r['env']} | " + " | ".join(f"{r['profile_us'][k]:.1f}" for k in names) + " |")
    return lines


def batch_table(res: dict[str, Any]) -> list[str]:
    first = res["batch"][0]
    lines = [
        "",
        "## Batched stepping (mujoco.batch.Batch), chunked per control step",
        "",
        "A reproduce-style sweep: the simulations of one mode stepped one control period at a time on a thread "
        "pool, the gait controls and Poisson edge heights computed for all simulations in between. Wall time, "
        f"best of {first['repeats']} interleaved repeats; 1-minute load average during the run: "
        f"{fmt(first['load_average'], '.2f', '-')} on {res['machine']['cpus']} CPUs "
        "(a load near the CPU count leaves no core free for the second thread).",
        "",
        "| mode | sims | sim s each | sequential env loop (s) | Batch 1 thread (s) | Batch 2 threads (s) | "
        "speed-up vs env loop | thread speed-up | identical to env loop |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for b in res["batch"]:
        lines.append(
            f"| {b['mode']} {', '.join(f'{k}={v}' for s in b['sweep'][:1] for k, v in s.items())}... | "
            f"{b['nsim']} | "
            f"{b['sim_seconds_each']:g} | {b['sequential_env_s']:.2f} | {b['batch_1thread_s']:.2f} | "
            f"{b['batch_nthread_s']:.2f} | **{b['speedup_vs_sequential_env']:.2f}x** | "
            f"{b['speedup_threads']:.2f}x | {batch_identity(b)} |"
        )
    return lines


# ---------------------------------------------------------------------------------------------------- measuring
BATCH_SWEEPS: dict[str, tuple[dict[str, Any], ...]] = {
    "Slither": ({"poisson": -0.3}, {"poisson": 0.0}, {"poisson": 0.3}, {"poisson": -0.5}),
    "Crawl": tuple({"tail_friction": mu} for mu in (0.05, 0.1, 0.2, 0.4)),
}
"""The sweep batched per mode (``reproduce``-style); any other mode: four copies of its defaults."""


def overhead(
    modes: Iterable[str] | None = None,
    repeats: int = 5,
    steps: dict[str, int] | None = None,
    batch: bool = True,
    batch_cycles: float = 0.5,
    batch_modes: Iterable[str] | None = None,
) -> dict[str, Any]:
    """:func:`env_overhead` of every mode (default :func:`~beamloco.studies.bench_modes.default_modes`), the peer,
    and :func:`batch_speedup` of the ground and water modes (or ``batch_modes``); what :func:`write_overhead`
    writes."""
    modes = default_modes() if modes is None else list(modes)
    batch_modes = [m for m in modes if MODES[m].medium in ("ground", "water")] if batch_modes is None else list(batch_modes)
    steps = steps or {}
    res: dict[str, Any] = {"machine": machine(), "repeats": repeats, "beamloco": []}
    for k, name in enumerate(modes):
        spec = MODES[name]
        n = steps.get(name, max(50, min(500, int(round(3.0 / spec.control_dt)))))
        res["beamloco"].append(env_overhead(name, steps=n, repeats=repeats))
        progress(f"[overhead {k + 1}/{len(modes)}] {name}: ratio {res['beamloco'][-1]['ratio']:.3f}")
    res["peer"] = swimmer_overhead(repeats=repeats)
    if batch:
        res["batch"] = []
        for name in batch_modes:
            spec = MODES[name]
            sweep = BATCH_SWEEPS.get(name, ({}, {}, {}, {}))
            res["batch"].append(batch_speedup(name, sweep, cycles=batch_cycles * max(1.0, 4.0 / spec.period)))
            progress(f"[batch] {name}: {res['batch'][-1]['speedup_vs_sequential_env']:.2f}x")
    return res


def write_overhead(res: dict[str, Any], out_dir: Path | str = "results") -> dict[str, Path]:
    """``overhead.md`` and ``.json`` in ``out_dir`` (:func:`~beamloco.studies.harness.write_report`)."""
    md = write_report(Path(out_dir) / "overhead.md", overhead_markdown(res), clean(res), echo=False)
    return {"md": md, "json": md.with_suffix(".json")}


# ---------------------------------------------------------------------------------------------------------- study
def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--modes", type=lambda s: s.split(","), default=None,
                    help="comma-separated modes (default: all but those with a study of their own)")
    ap.add_argument("--repeats", type=int, default=5, help="interleaved repeats, the best kept")
    ap.add_argument("--no-batch", action="store_true", help="no batched stepping")
    ap.add_argument("--batch-cycles", type=float, default=0.5, help="gait periods (x 4 s / P) per simulation")
    ap.add_argument("--batch-modes", type=lambda s: s.split(","), default=None, help="default: the ground and water "
                    "modes of --modes")


def _measure(args: argparse.Namespace) -> Report:
    res = overhead(args.modes, repeats=args.repeats, batch=not args.no_batch, batch_cycles=args.batch_cycles,
                   batch_modes=args.batch_modes)
    return Report([overhead_markdown(res)], clean(res))


STUDY = Study(
    name="overhead",
    measures="env.step against raw mj_step (and the Swimmer-v5 peer); batched stepping against the env loop.",
    writes="overhead.md and .json in --out",
    out="results",
    arguments=_arguments,
    measure=_measure,
    report_path=lambda args: Path(args.out) / "overhead.md",
    doc=__doc__,
)
