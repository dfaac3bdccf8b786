#!/usr/bin/env python
"""What MuJoCo's omitted contact term J'v does to a mode: its paper gait with the beam rooted at its tail and in its
middle, each as MuJoCo steps it and with J'v put back into every contact row (docs/benchmarks.md, "The kinematic
root").

    python scripts/jdot_correction.py Crawl                 # two periods
    python scripts/jdot_correction.py Creep --cycles 2 --timestep 0.00025
    python scripts/jdot_correction.py HelixRoll --cycles 5 --metrics lateral_to_forward,speed_heading
    python scripts/jdot_correction.py Crawl --timestep 0.002 --set contact_timeconst=0.004   # Crawl's former numerics

MuJoCo solves each contact for a reference acceleration of ``J a`` and leaves out ``J'(q, v) v`` (its manual,
"Computation"), a term that depends on the kinematic tree.  The corrected step adds it: after ``mj_fwdVelocity`` has
set every row's reference acceleration, each contact row's is lowered by its ``J'v`` (``mj_jacDot`` at the contact
point, in the contact frame), so the solver drives the contact point's true acceleration; then the rest of
``mj_forward`` and MuJoCo's implicit integration (so the corrected runs use ``integrator="implicitfast"``: the
discrete integrator's solve runs inside its step, beyond reach).  Python per contact: several times slower; a probe,
not a backend.  Were J'v the only tree-dependent term, the two corrected runs would agree up to the integrators'
own O(dt) difference; they print next to the two plain ones, the centre-of-mass displacement along x and y after
the run.
"""

from __future__ import annotations

import argparse
import contextlib
import time

import mujoco
import numpy as np

import beamloco.envs.beam_env as beam_env
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.modes import MODES
from beamloco.envs.runner import run_paper_gait
from beamloco.studies.harness import parse_set


def corrected_step(m: mujoco.MjModel, d: mujoco.MjData, nstep: int = 1) -> None:
    """``mj_step`` with every contact row's reference acceleration lowered by the row's J'v (implicit integrators)."""
    jac = np.zeros((3, m.nv))
    for _ in range(nstep):
        mujoco.mj_fwdPosition(m, d)
        mujoco.mj_fwdVelocity(m, d)  # sets efc_aref
        for c in d.contact[:d.ncon]:
            if c.efc_address < 0:
                continue
            jdv = np.zeros(3)
            for body, sign in ((m.geom_bodyid[c.geom2], 1.0), (m.geom_bodyid[c.geom1], -1.0)):
                if body:  # the world's J'v is zero
                    mujoco.mj_jacDot(m, d, jac, None, c.pos, body)
                    jdv += sign * (jac @ d.qvel)
            d.efc_aref[c.efc_address:c.efc_address + c.dim] -= (c.frame.reshape(3, 3) @ jdv)[:c.dim]
        mujoco.mj_fwdActuation(m, d)
        mujoco.mj_fwdAcceleration(m, d)
        mujoco.mj_fwdConstraint(m, d)
        mujoco.mj_implicit(m, d)


class _CorrectedMujoco:
    """The ``mujoco`` module as BeamEnv sees it, with :func:`corrected_step` as its ``mj_step``."""

    def __getattr__(self, name: str):
        return corrected_step if name == "mj_step" else getattr(mujoco, name)


@contextlib.contextmanager
def stepping(corrected: bool):
    """BeamEnv steps with :func:`corrected_step` inside the block (``corrected``), with ``mj_step`` otherwise."""
    beam_env.mujoco = _CorrectedMujoco() if corrected else mujoco
    try:
        yield
    finally:
        beam_env.mujoco = mujoco


def run(name: str, root: str, corrected: bool, cycles: float, **overrides) -> tuple[float, float, float]:
    """(centre-of-mass x and y displacement in m, CPU seconds) of ``cycles`` periods of the paper gait from the rest
    shape without reset noise (under ``implicitfast`` Crawl's displacement moves by 10 % between reset seeds; the discrete
    integrator's by 0.01 %)."""
    with stepping(corrected):
        env = BeamEnv(name, kinematic_root=root, integrator="implicitfast", reset_noise_scale=0.0, **overrides)
        obs, _ = env.reset(seed=0)
        start = env.com()[:2].copy()
        gait, t0 = paper_gait(env), time.process_time()
        for _ in range(int(round(cycles * env.mode.period / env.mode.control_dt))):
            obs, *_ = env.step(gait(obs))
        dx, dy = env.com()[:2] - start
        return float(dx), float(dy), time.process_time() - t0


def metrics(name: str, root: str, corrected: bool, cycles: float, names: list[str], **overrides) -> dict:
    """The runner's metrics ``names`` of ``cycles`` periods of the paper gait (seed 0, no reset noise), as above."""
    with stepping(corrected):
        res = run_paper_gait(name, cycles=cycles, seed=0, kinematic_root=root, integrator="implicitfast",
                             reset_noise_scale=0.0, **overrides)
        return {m: res.metrics[m] for m in names}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], epilog=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=list(MODES))
    ap.add_argument("--cycles", type=float, default=2.0, help="periods of the paper gait (default: %(default)s)")
    ap.add_argument("--timestep", type=float, default=None, help="physics step (s; default: the mode's)")
    ap.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE",
                    help="further spec overrides, e.g. contact_timeconst=0.004")
    ap.add_argument("--metrics", type=lambda v: [m for m in v.split(",") if m], default=None,
                    help="instead of the displacement: these metrics of the runner (its settling and all), "
                         "comma-separated")
    args = ap.parse_args()
    over = {} if args.timestep is None else {"timestep": args.timestep,
                                             "frame_skip": round(MODES[args.mode].control_dt / args.timestep)}
    over |= parse_set("scripts/jdot_correction.py", args.set)
    dt = over.get("timestep", MODES[args.mode].timestep)
    print(f"{args.mode}, {args.cycles:g} periods, implicitfast, dt = {dt:g} s"
          + "".join(f", {k} = {v}" for k, v in over.items() if k not in ("timestep", "frame_skip")))
    for corrected in (False, True):
        label = "with J'v" if corrected else "MuJoCo  "
        if args.metrics:
            got = {root: metrics(args.mode, root, corrected, args.cycles, args.metrics, **over)
                   for root in ("tail", "middle")}
            print(f"{label}: " + "; ".join(f"{m} tail {got['tail'][m]:.5g}, middle {got['middle'][m]:.5g}"
                                          for m in args.metrics))
            continue
        values = {root: run(args.mode, root, corrected, args.cycles, **over) for root in ("tail", "middle")}
        (xt, yt, ct), (xm, ym, cm) = values["tail"], values["middle"]
        print(f"{label}: x tail {xt:.5f} m, middle {xm:.5f} m, middle vs tail {100 * (xm - xt) / abs(xt):+.2f} %; "
              f"y tail {yt:.5f} m, middle {ym:.5f} m (CPU {ct:.1f} / {cm:.1f} s)")


if __name__ == "__main__":
    main()
