"""30 s of maximum-amplitude random actions per mode and seed: what the stability suite's long case asserts, printed.

Every actuator target +-1 at random, new each control step (the most energy an action sequence can inject), through
the stability suite's own ``play`` (tests/test_stability.py): peak kinetic energy against the suite's physical bound,
deepest ground penetration, how long the episode ran and the named warning if it was truncated.

    python scripts/stress_random.py [--seconds 30] [--seeds 0 3] [--modes Crawl Hop] [--out results/random_actions.md]
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from test_stability import play  # noqa: E402  (the suite's own stepping loop and energy bound)

from beamloco.bench import write_report  # noqa: E402
from beamloco.envs.beam_env import BeamEnv  # noqa: E402
from beamloco.envs.modes import MODES  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--seeds", type=int, nargs="*", default=[0, 3])
    ap.add_argument("--modes", nargs="*", default=list(MODES))
    ap.add_argument("--out", default=str(ROOT / "results" / "random_actions.md"))
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    rows, data = [], []
    for name in args.modes:
        for seed in args.seeds:
            env = BeamEnv(name)
            out = play(env, args.seconds, policy="random", seed=seed)
            env.close()
            rec = dict(mode=name, seed=seed, seconds=out.seconds, truncated=out.truncated, warnings=out.warnings,
                       ke_max=out.ke_max, energy_bound=out.energy_bound, penetration_mm=1e3 * out.penetration_max)
            data.append(rec)
            end = "truncated: " + "; ".join(w.split(":")[0] for w in out.warnings) if out.truncated else "clean"
            rows.append(f"| {name} | {seed} | {out.seconds:.1f} | {out.ke_max:.0f} | {out.energy_bound:.0f} "
                        f"| {rec['penetration_mm']:.1f} | {end} |")
    text = "\n".join([
        "# Random maximum actions",
        "",
        f"`python scripts/stress_random.py --seconds {args.seconds:g}` ({time.perf_counter() - t0:.0f} s).  Every"
        " target +-1 at random, new each control step, at each mode's defaults; energy bound = the elastic energy of"
        " one full reversal of every actuator target plus m g (drop height + L), as in tests/test_stability.py.",
        "",
        "| mode | seed | ran (s) | peak kinetic energy (J) | bound (J) | max penetration (mm) | end |",
        "|---|---:|---:|---:|---:|---:|---|",
        *rows,
    ])
    write_report(args.out, text, data)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
