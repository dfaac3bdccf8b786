"""Learning on beamloco: the settings training runs under, constant-gait policies, and one measurement for every gait.

The learners themselves (Stable-Baselines3's PPO / SAC and CMA-ES in :mod:`beamloco.studies.learning`, behind
``scripts/train.py`` and ``scripts/optimize_gait.py``) are an optional extra (``pip install -e .[rl]``); this module
needs neither (but :func:`trained_policy`, which loads a saved Stable-Baselines3 policy), so the settings and the
measurement are tested with the core install.

**Training settings.**  Exploration starts near bang-bang (Stable-Baselines3's default Gaussian action noise has unit
width, clipped to +-1; scripts/train.py starts at 0.37).  At the defaults 30 s of them run clean on every mode but
those of :data:`BANG_BANG_UNCLEAN` (``beamloco study random-actions`` measures every mode, ``pytest --long -k
random_max_actions_30s`` asserts it; Crawl's step and contact were moved to 1 ms / 2 ms for it), so
:func:`training_settings` gives, for those, the measured overrides of :data:`CLEAN_SETTINGS` under which they do
(``test_random_max_actions_30s_resolved`` runs exactly these).  SandSwim has none (:data:`NO_CLEAN_SETTINGS`).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Callable

import gymnasium
import numpy as np

from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import gait_targets, paper_gait
from beamloco.envs.render import VideoRecorder
from beamloco.envs.modes import MODES, make_spec
from beamloco.envs.runner import Policy, RunResult, run_policy

BANG_BANG_UNCLEAN: dict[str, str] = {
    "PipeClimb": "its head, whipped into the pipe's wall at several m/s, sinks 30-32 mm into it at the 2 ms contact "
    "(seeds 3 / 0; the limit is 25 mm, half the beam's thickness)",
    "Spin": "its axial strains (+-0.4 per joint, switching at 50 Hz) tilt an edge sphere 26.5 mm into the floor at the "
    "slithering family's 5 ms contact (seed 3); a finer step refinement scatters it (23.9 / 31.5 mm "
    "at max_step_rotation 0.0125 / 0.00625) rather than closing it",
}
"""Modes whose 30 s of bang-bang at the defaults do not run clean (tests/test_stability.py RANDOM_30S_XFAIL), and
how; their defaults stay for the paper gait (PipeClimb at half its timestep runs at half the speed; Spin's stiffer
contact would move the slithering family's figures)."""

CLEAN_SETTINGS: dict[str, dict[str, Any]] = {
    # beamloco study random-actions --modes PipeClimb --set timestep=0.0005 frame_skip=40 contact_timeconst=0.001
    "PipeClimb": {"timestep": 0.0005, "frame_skip": 40, "contact_timeconst": 0.001},
    # beamloco study random-actions --modes Spin --set contact_timeconst=0.002 (docs: Benchmarks, Stability)
    "Spin": {"contact_timeconst": 0.002},
}
"""Overrides, measured, under which the modes of :data:`BANG_BANG_UNCLEAN` run 30 s of bang-bang clean (the same
control period; a stiffer contact, at half the step where the step must resolve it)."""

NO_CLEAN_SETTINGS: dict[str, str] = {
    "SandSwim": "bang-bang whips it to ~100 rad/s within 0.2 s; the step refinement follows (4 ms / 16-64), but the "
    "hurled grains penetrate each other 71.5 mm within 3 s and those 3 s take 12 min on the 3 cm test bed "
    "(tests/test_stability.py SANDSWIM_BANG_BANG)",
}
"""Modes for which no setting is known under which bang-bang runs clean, with the measurement that says so."""


def training_settings(mode: str) -> dict[str, Any]:
    """Overrides of ``mode`` under which 30 s of bang-bang actions run clean (:data:`CLEAN_SETTINGS`; empty where the
    defaults do).

    Raises ``ValueError`` for an unknown mode and for one in :data:`NO_CLEAN_SETTINGS`."""
    if mode not in MODES:
        raise ValueError(f"mode={mode!r} is not a beamloco mode; known: {', '.join(MODES)}")
    if mode in NO_CLEAN_SETTINGS:
        raise ValueError(f"mode={mode!r}: no settings known under which bang-bang actions run clean: "
                         f"{NO_CLEAN_SETTINGS[mode]}")
    return dict(CLEAN_SETTINGS.get(mode, {}))


def constant_action(action: Any) -> Callable[[BeamEnv], Policy]:
    """Policy factory for :func:`~beamloco.envs.runner.run_policy`: the same action every step (in
    ``action_mode="gait"``: one gait, amplitude / rate / bias; the zero action is the paper gait)."""
    a = np.asarray(action, dtype=np.float32)

    def factory(env: BeamEnv) -> Policy:
        if a.shape != env.action_space.shape:
            raise ValueError(f"action has shape {a.shape}, expected {env.action_space.shape}")
        return lambda observation: a

    return factory


GAIT_FIELDS = ("amplitude", "rate", "bias")
"""The gait action's entries (``BeamEnv`` ``action_mode="gait"``)."""


def describe_gait(action: Any, period: float) -> dict[str, float]:
    """What a constant gait action means physically: amplitude scale (x the paper's), period (s), steering bias
    (fraction of the strain limit on the first DOF)."""
    amp, rate, bias = (float(v) for v in np.clip(np.asarray(action, dtype=float), -1.0, 1.0))
    return {"amplitude_scale": 1.0 + amp, "gait_period": period / 2.0**rate, "bias": 0.5 * bias}


def gait_peak_strain(mode: str, action: Any, **overrides: Any) -> float:
    """Peak actuator command of the constant gait ``action`` over one of its cycles, as a fraction of the material's
    limit (``ctrl_limit``, where the env clips): 1 means the gait bends some joint to the strain limit."""
    env = BeamEnv(mode, action_mode="gait", **overrides)
    spec, amp = env.mode, float(np.clip(np.asarray(action, dtype=float)[0], -1.0, 1.0))
    peak = 0.0
    for t_bar in np.linspace(spec.ramp_cycles, spec.ramp_cycles + 1.0, 65):  # after the ramp
        ctrl = gait_targets(spec, env.layout.joint_s_bar, float(t_bar), scale=1.0 + amp)
        peak = max(peak, float(np.max(np.abs(ctrl[: env.ctrl_limit.size]) / env.ctrl_limit)))
    env.close()
    return peak


SCORE_METRICS = ("efficiency", "speed", "speed_heading", "heading_change", "steady_turn_rate", "max_height", "climb")
"""Metrics of :func:`evaluate` kept in the learning scripts' records."""


def evaluate(
    mode: str,
    policy: Callable[[BeamEnv], Policy] | None = None,
    *,
    action_mode: str = "curvature",
    seed: int = 0,
    cycles: float | None = None,
    **overrides: Any,
) -> dict[str, Any]:
    """Measure ``policy`` (default: the paper gait) on ``mode`` over the paper run's length (``episode_cycles``) by
    :func:`~beamloco.envs.runner.run_policy`: the same metrics, the same settling, the same episode for every gait.
    Also ``eta_forward``: the efficiency signed, + in the rewarded direction (``efficiency`` counts |displacement|,
    so a beam going backwards scores too); the episode's return (``reward``: the summed env reward, what a learner
    maximises); the actions' root mean square and the fraction of their entries at the bounds (``action_rms``,
    ``action_saturated``: |a| >= 0.99, bang-bang; in ``action_mode="gait"`` of the three gait numbers), each
    entry's mean and standard deviation over the run (``action_mean``, ``action_std``: lists); in gait
    actions the cycles of the pattern played (``gait_cycles``, at its own rate) and ``eta_per_gait_cycle`` (eta
    forward per cycle played: a gait played faster moves farther per period, not always per cycle); the real-time
    factor and any physics warning."""
    actions: list[np.ndarray] = []
    envs: list[BeamEnv] = []

    def recorded(env: BeamEnv) -> Policy:
        act = (policy or paper_gait)(env)
        envs.append(env)

        def play(observation: np.ndarray) -> np.ndarray:
            a = act(observation)
            actions.append(np.clip(np.asarray(a, dtype=float), -1.0, 1.0))
            return a

        return play

    rec = _record(run_policy(mode, recorded, action_mode=action_mode, seed=seed, cycles=cycles, **overrides))
    played = np.asarray(actions) if actions else np.zeros((1, 1))  # steps x entries (gait: amplitude, rate, bias)
    a = np.abs(played)
    rec.update(action_rms=float(np.sqrt(np.mean(a * a))), action_saturated=float(np.mean(a >= 0.99)),
               action_mean=played.mean(axis=0).tolist(), action_std=played.std(axis=0).tolist())
    env = envs[0]  # (a damaged beam's intact twin is envs[1])
    rec["gait_cycles"] = float(env.gait_cycles())
    rec["eta_per_gait_cycle"] = rec["eta_forward"] * rec["cycles"] / rec["gait_cycles"] if rec["gait_cycles"] else 0.0
    return rec


def _record(result: RunResult) -> dict[str, Any]:
    m, spec = result.metrics, result.spec
    out: dict[str, Any] = {k: float(m[k]) for k in SCORE_METRICS if k in m}
    out.update(
        eta_forward=math.copysign(1.0, spec.forward_reward_weight) * float(m["speed"]) * spec.period / spec.length,
        reward=float(m["reward"]),
        cycles=float(m["cycles"]),
        sim_seconds=float(result.sim_seconds),
        real_time_factor=float(result.real_time_factor),
        warnings=list(result.warnings),
    )
    return out


def episode_steps(mode: str) -> int:
    """Control steps of the paper run's length (``max_episode_steps`` of the registered id)."""
    spec = MODES[mode]
    return int(math.ceil(spec.episode_seconds / spec.control_dt))


@dataclasses.dataclass(frozen=True)
class EnvFactory:
    """Makes the registered ``env_id`` (its time limit: the paper run's length) with ``action_mode`` and
    ``overrides``.  A module-level class, so a worker process unpickles it by reference: that imports beamloco.rl,
    hence beamloco, whose import registers the ids (a closure would be pickled by value and find none)."""

    env_id: str
    action_mode: str
    overrides: dict[str, Any]

    def __call__(self) -> Any:
        return gymnasium.make(self.env_id, action_mode=self.action_mode, **self.overrides)


def make_env(mode: str, action_mode: str = "curvature", **overrides: Any) -> Callable[[], Any]:
    """A picklable factory of the registered ``beamloco/<mode>-v0`` with ``overrides``: the env factory of a vector
    env (Stable-Baselines3's ``SubprocVecEnv`` workers)."""
    return EnvFactory(MODES[mode].env_id, action_mode, dict(overrides))


def film(
    mode: str,
    policy: Callable[[BeamEnv], Policy] | None,
    path: Any,
    *,
    action_mode: str = "curvature",
    seed: int = 0,
    cycles: float | None = None,
    **overrides: Any,
) -> dict[str, Any]:
    """Film ``policy`` on ``mode`` to the MP4 ``path`` through the reproduce run's video code
    (:class:`~beamloco.envs.render.VideoRecorder`); returns :func:`evaluate`'s record of the filmed run plus the
    video's frame count."""
    recorder = VideoRecorder(path, make_spec(mode, **overrides))
    result = run_policy(mode, policy, action_mode=action_mode, seed=seed, cycles=cycles, on_frame=recorder,
                        **overrides)
    recorder.close()
    return {**_record(result), "video": str(path), "video_frames": recorder.n_frames}


def trained_policy(folder: Any) -> tuple[Callable[[BeamEnv], Policy], dict[str, Any]]:
    """The policy ``scripts/train.py`` (:func:`beamloco.studies.learning.train`) saved in ``folder`` (``policy.zip``,
    ``vecnormalize.pkl`` if it normalised, ``record.json``) as a factory for :func:`evaluate` / :func:`film`, deterministic, and its record (mode, action
    mode, settings).  Needs Stable-Baselines3 (extra ``rl``)."""
    import json
    import pathlib
    import pickle

    from stable_baselines3 import PPO, SAC

    folder = pathlib.Path(folder)
    record = json.loads((folder / "record.json").read_text())
    model = {"ppo": PPO, "sac": SAC}[record["algo"]].load(folder / "policy.zip", device="cpu")
    norm = None
    if (folder / "vecnormalize.pkl").exists():
        with open(folder / "vecnormalize.pkl", "rb") as f:
            norm = pickle.load(f)  # a VecNormalize without its venv: only its observation statistics are used

    def factory(env: BeamEnv) -> Policy:
        if norm is None:
            return lambda obs: model.predict(obs, deterministic=True)[0]
        return lambda obs: model.predict(norm.normalize_obs(obs), deterministic=True)[0]

    return factory, record
