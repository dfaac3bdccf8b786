"""Run a mode under its paper gait and measure it: the one loop that the CLI, tests and benchmarks share."""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any, Callable

import numpy as np

from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.constants import AIRBORNE_CLEARANCE
from beamloco.envs.gait import paper_gait
from beamloco.envs.modes import ModeSpec
from beamloco.envs.modes.metrics import FLOOR_METRICS, METRIC_NAMES, has_floor
from beamloco.envs.rotations import CONJ, quat_mul, quat_rotvec
from beamloco.envs.terrain import obstacle_span


@dataclasses.dataclass
class RunResult:
    """Outcome of one paper-gait run.  ``metrics`` holds every named scalar the runner measures (for programmatic
    use); :attr:`shown_metrics` those that mean something for the mode (``spec.shown_metrics``), which the command
    line, REPORT.md and results.json show, :attr:`other_metrics` the rest."""

    spec: ModeSpec
    metrics: dict[str, float]
    wall_seconds: float
    """Wall time spent stepping (s), rendering excluded."""
    sim_seconds: float
    warnings: list[str]
    trajectory: np.ndarray
    """Centre of mass (m) at every environment step, shape (steps + 1, 3)."""

    @property
    def shown_metrics(self) -> dict[str, float]:
        """The measured metrics the mode shows (:attr:`ModeSpec.shown_metrics`), in catalogue order."""
        return {n: self.metrics[n] for n in self.spec.shown_metrics if n in self.metrics}

    @property
    def other_metrics(self) -> dict[str, float]:
        """The measured metrics the mode does not show (``beamloco run --all-metrics``), in catalogue order."""
        shown = set(self.spec.shown_metrics)
        order = [n for n in METRIC_NAMES if n in self.metrics] + [n for n in self.metrics if n not in METRIC_NAMES]
        return {n: self.metrics[n] for n in order if n not in shown}

    @property
    def real_time_factor(self) -> float:
        return self.sim_seconds / self.wall_seconds if self.wall_seconds > 0 else math.inf

    def checks(self) -> list[tuple[Any, float, bool]]:
        """Each of the spec's checks with the measured value and whether it is met (a figure: confirmed)."""
        out = []
        for check in self.spec.checks:
            value = check.measure(self.metrics)
            out.append((check, value, check.passed(value)))
        return out

    @property
    def passed(self) -> bool:
        """No physics warning and every qualitative outcome met; paper figures (``Check.figure``) do not count."""
        return not self.warnings and all(ok for check, _, ok in self.checks() if not check.figure)


Policy = Callable[[np.ndarray], np.ndarray]
"""``policy(observation) -> action`` of a :class:`BeamEnv`."""


def run_paper_gait(
    mode: str | ModeSpec,
    *,
    cycles: float | None = None,
    seed: int = 0,
    on_frame: Callable[[BeamEnv], None] | None = None,
    frame_every: int = 1,
    **overrides: Any,
) -> RunResult:
    """Play the paper gait of ``mode`` for ``cycles`` periods (default: the spec's ``episode_cycles``) and measure it:
    :func:`run_policy` with :func:`~beamloco.envs.gait.paper_gait`."""
    return run_policy(mode, cycles=cycles, seed=seed, on_frame=on_frame, frame_every=frame_every, **overrides)


def run_policy(
    mode: str | ModeSpec,
    policy: Callable[[BeamEnv], Policy] | None = None,
    *,
    action_mode: str = "curvature",
    cycles: float | None = None,
    seed: int = 0,
    on_frame: Callable[[BeamEnv], None] | None = None,
    frame_every: int = 1,
    **overrides: Any,
) -> RunResult:
    """Play ``policy(env)`` (a factory: given the env, it returns ``policy(observation) -> action``; default the
    paper gait, :func:`~beamloco.envs.gait.paper_gait`) on ``mode`` in ``action_mode`` for ``cycles`` periods
    (default: the spec's ``episode_cycles``) and measure it.  Every gait -- the paper's, an optimised one, a trained
    policy -- is measured by this one loop, so their numbers compare; "per cycle" is per the mode's ``period`` for
    all of them.

    Steady-state metrics discard the first ``settle_cycles`` (a run shorter than settling plus one steady cycle
    discards less, :meth:`ModeSpec.settle_for`: its last cycle is measured; ``steady_cycles`` says how many cycles
    were): ``displacement`` (m, centre of mass along +x after the
    settling time), ``efficiency`` (|displacement| per cycle / L), ``speed`` (m/s); whole-run metrics:
    ``total_displacement`` (m), ``heading_change`` (rad, unwrapped, + = counter-clockwise), ``max_height`` (m, highest
    centre-of-mass height), ``deformation_level`` (Fig 11b: the beam's size at the start over its smallest size in
    the run, sampled :data:`SIZE_SAMPLES` times a period; size = :func:`body_size`; 1 = never deformed),
    ``max_clearance`` (m, highest lowest point of the beam: > 0 means airborne),
    ``lateral`` (m), ``steady_turn_rate`` (rad per cycle after the settling time, + = counter-clockwise),
    ``drift`` (horizontal centre-of-mass displacement after the settling time per cycle / L: how far a spinning beam
    wanders), ``climb`` (m per cycle: rise of the centre of mass after the settling time, up a wall or a pillar),
    ``rise`` (m: the centre of mass's over the whole run, end minus start), ``lateral_speed`` (m/s, steady
    centre-of-mass speed across the mean heading, + = to its left) and ``lateral_to_forward`` (its magnitude over
    that along the mean heading, ``speed_heading``: > 1 where the beam moves sideways faster than along its own
    axis); a damaged beam (``disabled``, ``stiffened``) is run a second time intact for ``speed_kept`` (its
    ``speed_heading`` over
    the intact beam's) and ``intact_speed_heading`` (m/s); a beam on uneven ground is run a second time on the flat
    floor for ``speed_kept_rough`` and ``flat_speed_heading`` (m/s); a block or a crevice gives ``past_obstacle`` and
    ``obstacle_contact_time`` (:class:`ObstacleTracker`); and the body-motion metrics of :class:`MotionTracker`
    (flip, roll, axial roll, airborne time, take-off velocity, head height, penetration, turning rate and radius);
    ``max_clearance`` and ``max_penetration`` are NaN without a floor (water, sand: z = 0 is no surface there);
    ``reward`` is the episode's return (the env rewards summed).  ``on_frame(env)`` is called every ``frame_every``
    steps (for video).  The wall time (real-time factor) includes the policy's own time.
    """
    env = BeamEnv(mode, render_mode="rgb_array" if on_frame else None, action_mode=action_mode, **overrides)
    spec = env.mode
    cycles = spec.episode_cycles if cycles is None else cycles
    n_steps = int(round(cycles * spec.period / spec.control_dt))
    settle = spec.settle_for(cycles)
    settle_step = min(int(round(settle * spec.period / spec.control_dt)), n_steps)
    act = (policy or paper_gait)(env)
    obs, _ = env.reset(seed=seed)
    trace = _Trace(env)
    warnings: list[str] = []
    wall = 0.0
    if on_frame:
        on_frame(env)
    for k in range(n_steps):
        t0 = time.perf_counter()
        obs, reward, _, truncated, info = env.step(act(obs))
        wall += time.perf_counter() - t0
        trace.update(env, reward, settled=k + 1 == settle_step, steady=k + 1 > settle_step)
        if on_frame and (k + 1) % frame_every == 0:
            on_frame(env)
        if truncated:
            warnings = list(info.get("physics_warning", ["truncated"]))
            break
    m = env.measurements()
    metrics = trace.metrics(env, m, settle)
    env.close()
    if spec.terrain is not None and spec.terrain.rough:  # uneven ground against the flat floor (Section 4)
        flat = run_policy(dataclasses.replace(spec, terrain=dataclasses.replace(spec.terrain, rough_rms=None)), policy,
                          action_mode=action_mode, cycles=cycles, seed=seed)
        metrics["speed_kept_rough"] = _ratio(metrics["speed_heading"], flat.metrics["speed_heading"])
        metrics["flat_speed_heading"] = flat.metrics["speed_heading"]
    if spec.disabled or spec.stiffened:  # a damaged beam is measured against its intact twin (Fig 12, Sec 4)
        intact = run_policy(dataclasses.replace(spec, disabled=(), stiffened=()), policy, action_mode=action_mode,
                            cycles=cycles, seed=seed)
        metrics["speed_kept"] = _ratio(metrics["speed_heading"], intact.metrics["speed_heading"])
        metrics["intact_speed_heading"] = intact.metrics["speed_heading"]
    return RunResult(spec, metrics, wall, m["time"], warnings, np.asarray(trace.traj))


class _Trace:
    """What :func:`run_policy` accumulates step by step: the centre of mass's path, the unwrapped heading, the
    highest centre of mass and lowest point, the state at the end of the settling time and the mean heading after
    it, the return, and the body motion (:class:`MotionTracker`)."""

    def __init__(self, env: BeamEnv) -> None:
        self.traj = [env.com().copy()]
        self.heading = env.heading()
        self.turned = 0.0
        self.max_height = env.com()[2]
        self.max_clearance = -math.inf
        self.x_settle = env.com()[0]
        self.com_settle = env.com().copy()
        self.turned_settle = 0.0
        self.mean_dir = np.zeros(2)
        self.reward = 0.0
        self.tracker = MotionTracker(env)
        self.obstacle = ObstacleTracker(env) if obstacle_span(env.mode) is not None else None
        self.size0 = self.min_size = body_size(env)
        self._steps = 0
        self._size_every = max(1, round(env.mode.period / env.mode.control_dt / SIZE_SAMPLES))

    def update(self, env: BeamEnv, reward: float, settled: bool, steady: bool) -> None:
        """After one env step: ``settled`` on the step that ends the settling time, ``steady`` on every one after."""
        self.reward += reward
        com = env.com()
        self.traj.append(com.copy())
        h = env.heading()
        self.turned += (h - self.heading + math.pi) % (2 * math.pi) - math.pi
        self.heading = h
        self.max_height = max(self.max_height, com[2])
        self.max_clearance = max(self.max_clearance, env.lowest_point())
        self.tracker.update(env)
        self._steps += 1
        if self._steps % self._size_every == 0:
            self.min_size = min(self.min_size, body_size(env))
        if self.obstacle is not None:
            self.obstacle.update(env)
        if settled:
            self.x_settle = com[0]
            self.com_settle = com.copy()
            self.turned_settle = self.turned
        if steady:
            self.mean_dir += (math.cos(h), math.sin(h))

    def metrics(self, env: BeamEnv, m: dict[str, Any], settle: float) -> dict[str, float]:
        """The run's metrics (:func:`run_policy` names them) from the trace, the env's final measurements ``m`` and
        the periods discarded as settling."""
        spec = env.mode
        steady_cycles = max(m["cycles"] - settle, 1e-12)
        steady = float(env.com()[0] - self.x_settle)
        along = self.mean_dir / max(float(np.linalg.norm(self.mean_dir)), 1e-300)
        moved = (env.com() - self.com_settle)[:2]
        steady_heading = float(moved @ along)
        steady_left = float(moved @ np.array([-along[1], along[0]]))
        metrics = {
            "displacement": steady,
            "efficiency": abs(steady) / steady_cycles / spec.length,
            "speed": steady / (steady_cycles * spec.period),
            "speed_heading": steady_heading / (steady_cycles * spec.period),
            "total_displacement": m["displacement"],
            "heading_change": self.turned,
            "steady_turn_rate": (self.turned - self.turned_settle) / steady_cycles,
            "drift": float(np.linalg.norm(moved)) / steady_cycles / spec.length,
            "climb": float(env.com()[2] - self.com_settle[2]) / steady_cycles,
            "rise": float(env.com()[2] - self.traj[0][2]),
            "lateral_speed": steady_left / (steady_cycles * spec.period),
            "lateral_to_forward": _ratio(abs(steady_left), abs(steady_heading)),
            "max_height": float(self.max_height),
            "deformation_level": _ratio(self.size0, self.min_size),
            "max_clearance": float(self.max_clearance),
            "lateral": m["lateral"],
            "cycles": m["cycles"],
            "steady_cycles": max(m["cycles"] - settle, 0.0),
            "reward": self.reward,
        }
        metrics.update(self.tracker.metrics(self.turned, m["cycles"]))
        if self.obstacle is not None:
            metrics.update(self.obstacle.metrics(env))
        if not has_floor(spec):
            metrics.update(dict.fromkeys(FLOOR_METRICS, math.nan))
        return metrics


SIZE_SAMPLES = 50
"""How many times per period the beam's size is sampled for ``deformation_level`` (its shape changes on the scale of
a period; the exact size of all segment pairs costs O(N^2), so not every step)."""


def body_size(env: BeamEnv) -> float:
    """The beam's size (m): the largest distance between two of its segment centres (both beams of a sled) -- its
    length when straight, a ring's diameter, a helix's diagonal; the size Fig 11b's deformation level compares."""
    x = env.data.xpos[env.all_segment_bodies]
    return float(np.sqrt(((x[:, None, :] - x[None, :, :]) ** 2).sum(-1).max()))


class ObstacleTracker:
    """A block or a crevice on the way (:func:`~beamloco.envs.terrain.obstacle_span`): ``obstacle_contact_time`` (s,
    time with any contact between the beam and the block or the crevice's ceiling, sampled per step) and, at the end,
    ``past_obstacle`` (m, how far the beam's rearmost segment centre is past the obstacle's far side, along the way
    from the start to it: > 0 means the whole beam is beyond it) and ``through_obstacle`` (m, the same for its
    foremost segment centre: > 0 means its leading end has come out beyond it, through a crevice or over a block)."""

    def __init__(self, env: BeamEnv) -> None:
        self._dt = env.mode.control_dt
        self.name, (self._x0, self._x1), self._forward = obstacle_span(env.mode)
        self._geom = env.model.geom(self.name).id
        self.contact_time = 0.0

    def update(self, env: BeamEnv) -> None:
        d = env.data
        if d.ncon and np.any(d.contact.geom[: d.ncon] == self._geom):
            self.contact_time += self._dt

    def metrics(self, env: BeamEnv) -> dict[str, float]:
        x = env.data.xpos[env.all_segment_bodies][:, 0]
        past = float(x.min() - self._x1) if self._forward else float(self._x0 - x.max())
        through = float(x.max() - self._x1) if self._forward else float(self._x0 - x.min())
        return {"past_obstacle": past, "through_obstacle": through, "obstacle_contact_time": self.contact_time}


def _ratio(a: float, b: float) -> float:
    return a / b if b != 0.0 else math.nan


class MotionTracker:
    """Whole-run body-motion measurements, updated once per environment step (vectorised, no per-mode code).

    Rotation of the body: every step, the rotation of each segment since the previous step (world frame, from the
    segment quaternions) is averaged over the segments and projected on a horizontal frame that follows the body's
    yaw.  Summed over the run this gives

    * ``flip`` (rad): rotation about the body's lateral axis; + turns the top toward the head (turning over to the
      right, forward), - toward the tail (to the left).  About +-pi for a beam that turned over once.
    * ``roll`` (rad): rotation about the body's longitudinal axis; + lifts the left (+y) side over the right side.
    * ``yaw`` (rad): rotation about the vertical, + counter-clockwise.
    * ``max_roll`` (rad): the largest ``|roll|`` reached during the run (how far a body that did not roll over
      tilted).
    * ``axial_roll`` (rad): rotation of the middle segment's top face about the heading axis, unwrapped step by step
      (+ lifts the left side over the right, as ``roll``).  The mean over segments drifts where the segments turn
      about different axes all the time (a helix, whose every section circles its axis: the per-step rotations do not
      commute); one section's face, sampled at whole cycles, returns to the same place in a periodic shape, so its
      change over whole cycles is the body's rigid roll.

    The mean over segments removes the shape change once the beam has returned to its shape (bending and unbending
    cancel), so at the end of whole cycles these are rigid-body rotations, unwrapped (two turns over read 2 pi).

    Ground contact: ``airborne_time`` (s, total time with no contact with the scene and every box corner higher than
    :data:`AIRBORNE_CLEARANCE` above z = 0, sampled per step),
    ``max_flight`` (s, the longest such interval), ``takeoff_vx`` / ``takeoff_vz`` (m/s, centre-of-mass velocity
    along +x and up at the first step without contact; NaN if it never leaves the ground), ``max_rise_speed`` (m/s,
    highest upward centre-of-mass velocity, airborne or not) and ``forward_speed_at_max_rise`` (m/s, along +x then).  ``max_head_height`` (m,
    highest point of the head end's centre line; h/2 at rest), ``max_penetration`` (m, deepest box corner below the
    ground).  Turning: ``turn_rate`` (rad per cycle, from the run's unwrapped ``heading_change``), ``path_length``
    (m, centre-of-mass path in the ground plane sampled once per cycle), ``turn_radius`` (m, path length per radian
    of heading change; inf if it does not turn).
    """

    def __init__(self, env: BeamEnv) -> None:
        self._dt = env.mode.control_dt
        self._period = env.mode.period
        self._quat = env.segment_quaternions()
        self._yaw0 = env.heading()
        self.flip = self.roll = self.yaw = self.max_roll = 0.0
        self._mid = len(self._quat) // 2
        self.axial_roll = 0.0
        self._face_angle = self._top_face_angle(env)
        self.airborne_time = self.max_flight = self._flight = 0.0
        self.takeoff = (math.nan, math.nan)
        self.max_head_height = float(env.head()[2])
        self.max_rise_speed = (0.0, 0.0)
        self.max_penetration = max(0.0, -env.lowest_point())
        self._next_cycle = 1
        self._last_xy = env.com()[:2].copy()
        self.path_length = 0.0

    def update(self, env: BeamEnv) -> None:
        quat = env.segment_quaternions()
        # world-frame rotation of each segment over the step: q_now * conj(q_before)
        step = quat_rotvec(quat_mul(quat, self._quat * CONJ)).mean(axis=0)
        self._quat = quat
        psi = self._yaw0 + self.yaw
        self.flip += float(step @ np.array([-math.sin(psi), math.cos(psi), 0.0]))
        self.roll += float(step @ np.array([math.cos(psi), math.sin(psi), 0.0]))
        self.yaw += float(step[2])
        self.max_roll = max(self.max_roll, abs(self.roll))
        angle = self._top_face_angle(env)
        self.axial_roll += (angle - self._face_angle + math.pi) % (2.0 * math.pi) - math.pi
        self._face_angle = angle
        if env.ground_contacts() == 0 and env.lowest_point() > AIRBORNE_CLEARANCE:
            if math.isnan(self.takeoff[0]):
                v = env.com_velocity()
                self.takeoff = (float(v[0]), float(v[2]))
            self.airborne_time += self._dt
            self._flight += self._dt
            self.max_flight = max(self.max_flight, self._flight)
        else:
            self._flight = 0.0
        self.max_head_height = max(self.max_head_height, float(env.head()[2]))
        v = env.com_velocity()
        if v[2] > self.max_rise_speed[1]:
            self.max_rise_speed = (float(v[0]), float(v[2]))
        self.max_penetration = max(self.max_penetration, -env.lowest_point())
        if env.data.time >= self._next_cycle * self._period - 0.5 * self._dt:
            xy = env.com()[:2].copy()
            self.path_length += float(np.linalg.norm(xy - self._last_xy))
            self._last_xy = xy
            self._next_cycle += 1

    def _top_face_angle(self, env: BeamEnv) -> float:
        """Angle (rad) of the middle segment's top-face normal about the heading axis: 0 up, + toward the right of
        the heading (the left side going over)."""
        w, x, y, z = self._quat[self._mid]
        normal = np.array([2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y)])
        psi = env.heading()
        right = np.array([math.sin(psi), -math.cos(psi), 0.0])
        return math.atan2(float(normal @ right), float(normal[2]))

    def metrics(self, heading_change: float, cycles: float) -> dict[str, float]:
        """The tracked metrics; ``heading_change`` (rad, unwrapped) and ``cycles`` come from the run."""
        return {
            "flip": self.flip,
            "roll": self.roll,
            "yaw": self.yaw,
            "max_roll": self.max_roll,
            "axial_roll": self.axial_roll,
            "airborne_time": self.airborne_time,
            "max_flight": self.max_flight,
            "takeoff_vx": self.takeoff[0],
            "takeoff_vz": self.takeoff[1],
            "max_head_height": self.max_head_height,
            "max_rise_speed": self.max_rise_speed[1],
            "forward_speed_at_max_rise": self.max_rise_speed[0],
            "max_penetration": self.max_penetration,
            "turn_rate": heading_change / cycles if cycles > 0 else 0.0,
            "path_length": self.path_length,
            "turn_radius": self.path_length / abs(heading_change) if heading_change != 0.0 else math.inf,
        }
