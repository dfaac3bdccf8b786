"""Run a mode under its paper gait and measure it: the one loop that the CLI, tests and benchmarks share."""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any, Callable

import numpy as np

from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.modes import ModeSpec


@dataclasses.dataclass
class RunResult:
    """Outcome of one paper-gait run.  ``metrics`` are the named scalars that checks and tables use."""

    spec: ModeSpec
    metrics: dict[str, float]
    wall_seconds: float
    """Wall time spent stepping (s), rendering excluded."""
    sim_seconds: float
    warnings: list[str]
    trajectory: np.ndarray
    """Centre of mass (m) at every environment step, shape (steps + 1, 3)."""

    @property
    def real_time_factor(self) -> float:
        return self.sim_seconds / self.wall_seconds if self.wall_seconds > 0 else math.inf

    def checks(self) -> list[tuple[Any, float, bool]]:
        """Each of the spec's expected outcomes with the measured value and pass/fail."""
        out = []
        for check in self.spec.checks:
            value = self.metrics.get(check.metric, math.nan)
            out.append((check, value, check.passed(value)))
        return out

    @property
    def passed(self) -> bool:
        return not self.warnings and all(ok for _, _, ok in self.checks())


def run_paper_gait(
    mode: str | ModeSpec,
    *,
    cycles: float | None = None,
    seed: int = 0,
    on_frame: Callable[[BeamEnv], None] | None = None,
    frame_every: int = 1,
    **overrides: Any,
) -> RunResult:
    """Play the paper gait of ``mode`` for ``cycles`` periods (default: the spec's ``episode_cycles``).

    Steady-state metrics discard the first ``settle_cycles``: ``displacement`` (m, centre of mass along +x after the
    settling time), ``efficiency`` (|displacement| per cycle / L), ``speed`` (m/s); whole-run metrics:
    ``total_displacement`` (m), ``heading_change`` (rad, unwrapped, + = counter-clockwise), ``max_height`` (m, highest
    centre-of-mass height), ``max_clearance`` (m, highest lowest point of the beam: > 0 means airborne),
    ``lateral`` (m).  ``on_frame(env)`` is called every ``frame_every`` steps (for video).
    """
    env = BeamEnv(mode, render_mode="rgb_array" if on_frame else None, **overrides)
    spec = env.mode
    cycles = spec.episode_cycles if cycles is None else cycles
    n_steps = int(round(cycles * spec.period / spec.control_dt))
    settle_step = min(int(round(spec.settle_cycles * spec.period / spec.control_dt)), n_steps)
    policy = paper_gait(env)
    obs, _ = env.reset(seed=seed)
    traj = [env.com().copy()]
    heading = env.heading()
    turned = 0.0
    max_height = env.com()[2]
    max_clearance = -math.inf
    x_settle = env.com()[0]
    com_settle = env.com().copy()
    mean_dir = np.zeros(2)
    warnings: list[str] = []
    wall = 0.0
    if on_frame:
        on_frame(env)
    for k in range(n_steps):
        t0 = time.perf_counter()
        obs, _, _, truncated, info = env.step(policy(obs))
        wall += time.perf_counter() - t0
        com = env.com()
        traj.append(com.copy())
        h = env.heading()
        turned += (h - heading + math.pi) % (2 * math.pi) - math.pi
        heading = h
        max_height = max(max_height, com[2])
        max_clearance = max(max_clearance, env.lowest_point())
        if k + 1 == settle_step:
            x_settle = com[0]
            com_settle = com.copy()
        if k + 1 > settle_step:
            mean_dir += (math.cos(h), math.sin(h))
        if on_frame and (k + 1) % frame_every == 0:
            on_frame(env)
        if truncated:
            warnings = list(info.get("physics_warning", ["truncated"]))
            break
    m = env.measurements()
    steady_cycles = max(m["cycles"] - spec.settle_cycles, 1e-12)
    steady = float(env.com()[0] - x_settle)
    along = mean_dir / max(float(np.linalg.norm(mean_dir)), 1e-300)
    steady_heading = float((env.com() - com_settle)[:2] @ along)
    metrics = {
        "displacement": steady,
        "efficiency": abs(steady) / steady_cycles / spec.length,
        "speed": steady / (steady_cycles * spec.period),
        "speed_heading": steady_heading / (steady_cycles * spec.period),
        "total_displacement": m["displacement"],
        "heading_change": turned,
        "max_height": float(max_height),
        "max_clearance": float(max_clearance),
        "lateral": m["lateral"],
        "cycles": m["cycles"],
    }
    env.close()
    return RunResult(spec, metrics, wall, m["time"], warnings, np.asarray(traj))
