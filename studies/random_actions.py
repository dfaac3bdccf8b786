"""30 s of maximum-amplitude random actions per mode and seed: what the stability suite's long case asserts, tabulated.

Every actuator target +-1 at random, new each control step (the most energy an action sequence can inject), through
:func:`play`, the stepping loop the stability suite (tests/test_stability.py) runs too: peak kinetic energy against
the physical bound (:func:`energy_bound`), deepest ground penetration, how long the episode ran and the named warning
if it was truncated.

    beamloco study random-actions [--seconds 30] [--seeds 0 3] [--modes Crawl Hop] [--set KEY=VALUE ...]
                                  [--out results/random_actions.md]

``--set`` overrides every mode's spec (``--set timestep=0.001 contact_timeconst=0.002 frame_skip=20``): how a
setting fares before it becomes a default.
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import math
from typing import Any

import mujoco
import numpy as np

from beamloco.envs.constants import GRAVITY
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.modes import MODES
from beamloco.studies.harness import Study, Table, check_modes, parse_set

PENETRATION_LIMIT = 0.010
"""Deepest ground penetration (m) accepted on any case (the beam is 50 mm thick)."""


@dataclasses.dataclass
class Outcome:
    """What one :func:`play` measured."""

    truncated: bool
    warnings: list[str]
    finite: bool
    seconds: float
    ke_max: float
    ke_final: float
    penetration_max: float
    clearance_max: float
    energy_bound: float
    com_final: np.ndarray
    height: float
    """The beam's thickness h (m)."""
    penetration_bound: float = PENETRATION_LIMIT
    """The default penetration limit of the mode (:func:`penetration_bound`)."""
    pipe_escape: float = -math.inf
    """In a pipe: the farthest any segment centre came beyond the pipe's inner radius (m; -inf without a pipe).
    Beyond half the beam's thickness a segment is wholly in the wall, leaving the pipe: a failure the contacts' depth
    cannot show once it is through."""

    def assert_clean(self, penetration_limit: float | None = None) -> None:
        """AssertionError naming the first of: a physics warning, a non-finite observation, kinetic energy over the
        bound, penetration over ``penetration_limit`` (default: the mode's)."""
        penetration_limit = self.penetration_bound if penetration_limit is None else penetration_limit
        assert not self.truncated and not self.warnings, f"physics warning after {self.seconds:.3f} s: {self.warnings}"
        assert self.finite, "non-finite observation"
        assert self.ke_max <= self.energy_bound, f"kinetic energy {self.ke_max:.4g} J > bound {self.energy_bound:.4g} J"
        assert self.penetration_max <= penetration_limit, f"penetration {1e3 * self.penetration_max:.1f} mm"
        assert self.pipe_escape <= 0.5 * self.height, (
            f"a segment centre {1e3 * self.pipe_escape:.1f} mm beyond the pipe's inner radius: leaving the pipe")


def penetration_bound(spec: Any) -> float:
    """Deepest penetration (m) accepted by default: PENETRATION_LIMIT, but one grain radius in a DEM sand bed, whose
    grains are soft MuJoCo contacts pressed into each other (a grain never passes another's centre)."""
    return spec.sand.grain_radius if spec.medium == "sand" else PENETRATION_LIMIT


def energy_bound(env: BeamEnv) -> float:
    """sum over actuated joints of 2 k a^2, plus m g (init_height + L) (J)."""
    m, spec = env.model, env.mode
    # each actuator has gain kp on its length (the joint's curvature q/ds) and target limit a: a target reversal
    # stores at most 0.5 kp (2a)^2
    kp, a = m.actuator_gainprm[:, 0], m.actuator_ctrlrange[:, 1]
    elastic = float(np.sum(2.0 * kp * a**2))
    mass = float(np.sum(m.body_mass))
    return elastic + mass * GRAVITY * (spec.init_height + spec.length)


def play(env: BeamEnv, seconds: float, policy: str = "gait", seed: int = 0) -> Outcome:
    """Step ``env`` for ``seconds`` under the paper gait, zero action (``"zero"``) or max-amplitude random actions
    (``"random"``: every target +-1 at random, new each control step)."""
    env.model.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    obs, _ = env.reset(seed=seed)
    gait = paper_gait(env)
    rng = np.random.default_rng(seed)
    n = int(round(seconds / env.mode.control_dt))
    ke_max, pen, clear, escape = 0.0, 0.0, -math.inf, -math.inf
    pipe = None if env.mode.structure is None else env.mode.structure.pipe_radius
    segs = env.all_segment_bodies
    truncated, warnings, finite = False, [], True
    for _ in range(n):
        if policy == "gait":
            action = gait(obs)
        elif policy == "zero":
            action = np.zeros(env.action_space.shape, dtype=env.action_space.dtype)
        else:
            action = rng.choice([-1.0, 1.0], env.action_space.shape).astype(env.action_space.dtype)
        obs, reward, terminated, truncated, info = env.step(action)
        finite = finite and bool(np.all(np.isfinite(obs)) and math.isfinite(reward))
        if truncated:
            warnings = list(info.get("physics_warning", ["truncated without a named warning"]))
            break
        d = env.data
        ke_max = max(ke_max, float(d.energy[1]))
        if d.ncon:
            pen = max(pen, -float(np.min(d.contact.dist[: d.ncon])))
        clear = max(clear, env.lowest_point())
        if pipe is not None:
            escape = max(escape, float(np.max(np.hypot(d.xpos[segs, 0], d.xpos[segs, 1]))) - pipe)
    return Outcome(
        truncated=truncated,
        warnings=warnings,
        finite=finite,
        seconds=float(env.data.time),
        ke_max=ke_max,
        ke_final=float(env.data.energy[1]),
        penetration_max=pen,
        clearance_max=clear,
        energy_bound=energy_bound(env),
        com_final=env.com().copy(),
        height=env.mode.height,
        penetration_bound=penetration_bound(env.mode),
        pipe_escape=escape,
    )


def random_actions(case: tuple[str, int], seconds: float, overrides: dict[str, Any] | None = None) -> dict[str, Any]:
    """``seconds`` of random maximum actions on mode ``case[0]`` at its defaults (with ``overrides``), seed
    ``case[1]``."""
    name, seed = case
    env = BeamEnv(name, **(overrides or {}))
    out = play(env, seconds, policy="random", seed=seed)
    env.close()
    try:  # the stability suite's verdict (tests/test_stability.py: penetration up to half the thickness)
        out.assert_clean(penetration_limit=0.5 * env.mode.height)
        verdict = "clean"
    except AssertionError as err:
        verdict = f"not clean: {err}"
    return dict(mode=name, seed=seed, seconds=out.seconds, truncated=out.truncated, warnings=out.warnings,
                ke_max=out.ke_max, energy_bound=out.energy_bound, penetration_mm=1e3 * out.penetration_max,
                verdict=verdict)


def row(case: tuple[str, int], r: dict[str, Any]) -> str:
    end = "truncated: " + "; ".join(w.split(":")[0] for w in r["warnings"]) if r["truncated"] else r["verdict"]
    return (f"| {r['mode']} | {r['seed']} | {r['seconds']:.1f} | {r['ke_max']:.0f} | {r['energy_bound']:.0f} "
            f"| {r['penetration_mm']:.1f} | {end} |")


def cases(args: argparse.Namespace) -> Table:
    check_modes("random-actions", args.modes)
    over = parse_set("beamloco study random-actions", args.set)
    return Table(
        head=["| mode | seed | ran (s) | peak kinetic energy (J) | bound (J) | max penetration (mm) | end |",
              "|---|---:|---:|---:|---:|---:|---|"],
        cases=list(itertools.product(args.modes, args.seeds)),
        run=lambda case: random_actions(case, args.seconds, over),
        row=row,
        record=lambda case, r: r,
    )


def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--seconds", type=float, default=30.0, help="simulated seconds per case (default 30)")
    ap.add_argument("--seeds", type=int, nargs="*", default=[0, 3])
    ap.add_argument("--modes", nargs="*", default=list(MODES))
    ap.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE",
                    help="overrides for every mode, e.g. timestep=0.001 contact_timeconst=0.002 frame_skip=20")


STUDY = Study(
    name="random-actions",
    measures="Random maximum actions per mode and seed: peak kinetic energy against its bound, penetration, warnings.",
    writes="results/random_actions.md (+ .json)",
    out="results/random_actions.md",
    title=lambda args: [
        "# Random maximum actions",
        "",
        f"{args.seconds:g} s per case.  Every target +-1 at random, new each control step, at each mode's defaults"
        + ("" if not args.set else f" with {' '.join(args.set)}") + ";"
        " energy bound = the elastic energy of one full reversal of every actuator target plus m g (drop height + L),"
        " as in tests/test_stability.py; \"clean\": its verdict (no warning, energy within the bound, penetration up"
        " to half the beam's thickness, in a pipe no segment centre beyond half the thickness into the wall).",
        "",
    ],
    parts={"cases": cases},
    arguments=_arguments,
    doc=__doc__,
)
