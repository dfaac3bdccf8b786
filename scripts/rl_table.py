#!/usr/bin/env python
"""The learned gaits against the paper's: one table from the records scripts/train.py and scripts/optimize_gait.py
wrote (``results/rl/*/record.json``), every gait measured by the same loop on the same episode.

    python scripts/rl_table.py [--dir results/rl] [--out results/rl/REPORT.md]
"""

from __future__ import annotations

import argparse
import json
import math
import pathlib
from typing import Any

from beamloco.envs.modes import MODES
from beamloco.versions import versions_line

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _row(mode: str, gait: str, rec: dict[str, Any], cost: str, own: float | None = None) -> str:
    warn = "; ".join(w.split(":")[0] for w in rec.get("warnings", [])) or ""
    if own is None:  # per cycle played (the records of runs before it was measured: "-" for gait actions)
        own = rec.get("eta_per_gait_cycle", math.nan if rec.get("gait_actions") else rec["eta_forward"])
    actions = (f"{rec['action_rms']:.2f}, {100 * rec['action_saturated']:.0f} %" if "action_rms" in rec else "")
    own_text = "-" if math.isnan(own) else f"{own:+.3f}"
    return (f"| {mode} | {gait} | {rec['eta_forward']:+.3f} | {own_text} | {rec['speed']:+.4f} | {rec['reward']:.1f}"
            f" | {rec['max_height']:.2f} | {actions} | {cost} | {warn} |")


def table(records: list[tuple[str, dict[str, Any]]]) -> list[str]:
    lines = [
        "| mode | gait | eta forward (distance per period / L) | eta per cycle played | speed (m/s) | episode return "
        "| highest centre of mass (m) | actions: rms, at the bounds | cost | warnings |",
        "|---|---|---:|---:|---:|---:|---:|---|---|---|",
    ]
    seen_paper: set[tuple[str, str]] = set()
    for name, rec in sorted(records, key=lambda r: (r[1]["mode"], r[0])):
        mode = rec["mode"]
        settings = json.dumps(rec["settings"], sort_keys=True)
        if (mode, settings) not in seen_paper:
            seen_paper.add((mode, settings))
            lines.append(_row(mode, f"paper gait (settings {rec['settings'] or 'defaults'})", rec["paper_gait"], "-"))
        if "best_gait" in rec:  # optimize_gait.py
            g = rec["best_gait"]
            fixed = f", fixed {rec['fixed']}" if rec["fixed"] else ""
            own = rec["best"]["eta_forward"] * g["gait_period"] / rec.get("period", MODES[mode].period)
            gait = (f"CMA-ES ({rec['objective']}{fixed}): amplitude x{g['amplitude_scale']:.2f} (peak strain "
                    f"{g['peak_strain']:.2f} of the limit; paper {rec['paper_peak_strain']:.2f}), period "
                    f"{g['gait_period']:.3g} s, bias {g['bias']:+.3f}")
            cost = (f"{rec['evaluations']} episodes, {rec['env_steps']} env steps, {rec['wall_s']:.0f} s on "
                    f"{rec['workers']} workers")
            lines.append(_row(mode, gait, rec["best"], cost, own))
        else:  # train.py
            algo = f"{rec['algo'].upper()} ({rec['action_mode']} actions), final policy"
            others = [r["eta_forward"] for r in rec.get("final_other_seeds", [])]
            if others:
                algo += f" (other starts: eta forward {min(others):+.3f} to {max(others):+.3f})"
            cost = (f"{rec['env_steps']} env steps, {rec['wall_s']:.0f} s on {rec['envs']} workers, real-time factor "
                    f"{rec['train_real_time_factor']:.1f} while training")
            lines.append(_row(mode, algo, rec["final"], cost))
            best = {**rec["best"], "gait_actions": rec["action_mode"] == "gait"}
            if best["env_steps"] != rec["final"]["env_steps"]:
                lines.append(_row(mode, f"{rec['algo'].upper()} ({rec['action_mode']} actions), best checkpoint "
                                        f"({best['env_steps']} steps)", best,
                                  "(same run)"))
    return lines


def versions_lines(records: list[tuple[str, dict[str, Any]]]) -> list[str]:
    """The versions each record ran under (records from before versions were kept say so)."""
    lines = ["Versions of each run:", ""]
    for name, rec in sorted(records):
        lines.append(f"- `{name}`: " + (versions_line(rec["versions"]) if "versions" in rec else "not recorded"))
    return lines


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", default=str(ROOT / "results" / "rl"))
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)
    folder = pathlib.Path(args.dir)
    records = [(p.parent.name, json.loads(p.read_text())) for p in sorted(folder.glob("*/record.json"))]
    if not records:
        raise SystemExit(f"rl_table.py: no record.json under {folder} (run scripts/train.py or optimize_gait.py)")
    text = "\n".join(["# Learned gaits against the paper's", "",
                      "Every gait measured by `beamloco.rl.evaluate` (the reproduce run's loop: first "
                      "`settle_cycles` discarded, per cycle = per the mode's period) on the paper run's episode; "
                      "`python scripts/rl_table.py`.", "", *table(records), "", *versions_lines(records)])
    out = pathlib.Path(args.out or folder / "REPORT.md")
    out.write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
