"""The learned gaits against the paper's: one table from the records ``scripts/train.py`` and
``scripts/optimize_gait.py`` wrote (``results/rl/*/record.json``), every gait measured by the same loop on the same
episode (no simulation here: the records' own measurements).

    beamloco study rl-table [--dir results/rl] [--out results/rl/REPORT.md]

Beside the table, ``learning_wall.png``: every training run's evaluations against its training wall time, so that a
Stable-Baselines3 run on CPU workers and a batched MuJoCo Warp run of the same mode compare by what they cost.
"""

from __future__ import annotations

import argparse
import json
import math
import pathlib
from typing import Any

from beamloco.envs.modes import MODES
from beamloco.studies.harness import Report, Study
from beamloco.versions import versions_line


WALL_PLOT = "learning_wall.png"
"""The learning curves against training wall time, beside the report."""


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
        if "best_gait" in rec:  # scripts/optimize_gait.py
            g = rec["best_gait"]
            fixed = f", fixed {rec['fixed']}" if rec["fixed"] else ""
            own = rec["best"]["eta_forward"] * g["gait_period"] / rec.get("period", MODES[mode].period)
            gait = (f"CMA-ES ({rec['objective']}{fixed}): amplitude x{g['amplitude_scale']:.2f} (peak strain "
                    f"{g['peak_strain']:.2f} of the limit; paper {rec['paper_peak_strain']:.2f}), period "
                    f"{g['gait_period']:.3g} s, bias {g['bias']:+.3f}")
            cost = (f"{rec['evaluations']} episodes, {rec['env_steps']} env steps, {rec['wall_s']:.0f} s on "
                    f"{rec['workers']} workers")
            lines.append(_row(mode, gait, rec["best"], cost, own))
        else:  # scripts/train.py
            where = _backend(rec)
            algo = f"{rec['algo'].upper()} ({rec['action_mode']} actions{where}), final policy"
            others = [r["eta_forward"] for r in rec.get("final_other_seeds", [])]
            if others:
                algo += f" (other starts: eta forward {min(others):+.3f} to {max(others):+.3f})"
            on = (f"{rec['envs']} worlds" if rec.get("backend") == "warp" else f"{rec['envs']} workers")
            cost = (f"{rec['env_steps']} env steps, {rec['wall_s']:.0f} s on {on}, real-time factor "
                    f"{rec['train_real_time_factor']:.2f} while training")
            lines.append(_row(mode, algo, rec["final"], cost))
            best = {**rec["best"], "gait_actions": rec["action_mode"] == "gait"}
            if best["env_steps"] != rec["final"]["env_steps"]:
                lines.append(_row(mode, f"{rec['algo'].upper()} ({rec['action_mode']} actions{where}), best checkpoint "
                                        f"({best['env_steps']} steps)", best,
                                  "(same run)"))
    return lines


def _backend(rec: dict[str, Any]) -> str:
    """", skrl on MuJoCo Warp (cuda)" for a batched run; "" for Stable-Baselines3 on C MuJoCo."""
    return f", skrl on MuJoCo Warp ({rec['device']})" if rec.get("backend") == "warp" else ""


def plot_wall(records: list[tuple[str, dict[str, Any]]], path: pathlib.Path) -> bool:
    """Every training run's evaluations against training wall time (one line per run, per mode a panel), the paper
    gait as a dashed line; False (nothing written) where no record has a learning curve."""
    runs = [(name, rec) for name, rec in sorted(records) if rec.get("history") and "best_gait" not in rec]
    if not runs:
        return False
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    modes = sorted({rec["mode"] for _, rec in runs})
    fig, axes = plt.subplots(1, len(modes), figsize=(4.5 * len(modes), 3.4), squeeze=False)
    for ax, mode in zip(axes[0], modes):
        for name, rec in runs:
            if rec["mode"] != mode:
                continue
            h = rec["history"]
            on = (f"{rec['envs']} worlds, MuJoCo Warp {rec['device']}" if rec.get("backend") == "warp"
                  else f"{rec['envs']} CPU workers, SB3")
            ax.plot([r["train_wall_s"] for r in h], [r["eta_forward"] for r in h], "o-", ms=3,
                    label=f"{name} ({on})")
        paper = next(rec["paper_gait"]["eta_forward"] for _, rec in runs if rec["mode"] == mode)
        ax.axhline(paper, color="k", ls="--", label="paper gait")
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())  # decades only: the minor labels overlap
        ax.set_xlabel("training wall time (s)")
        ax.set_ylabel("eta forward (distance per period / L)")
        ax.set_title(mode)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def versions_lines(records: list[tuple[str, dict[str, Any]]]) -> list[str]:
    """The versions each record ran under (records from before versions were kept say so)."""
    lines = ["Versions of each run:", ""]
    for name, rec in sorted(records):
        lines.append(f"- `{name}`: " + (versions_line(rec["versions"]) if "versions" in rec else "not recorded"))
    return lines


def _measure(args: argparse.Namespace) -> Report:
    folder = pathlib.Path(args.dir)
    records = [(p.parent.name, json.loads(p.read_text())) for p in sorted(folder.glob("*/record.json"))]
    if not records:
        raise SystemExit(f"no record.json under {folder} (run scripts/train.py or scripts/optimize_gait.py)")
    wall = pathlib.Path(args.out).parent / WALL_PLOT if args.out else folder / WALL_PLOT
    curves = ([f"![Evaluations against training wall time]({WALL_PLOT})", "",
               f"`{WALL_PLOT}`: every training run's deterministic evaluations against its training wall time "
               "(evaluations excluded), whatever it ran on (`--backend sb3` on CPU workers, `--backend warp` on "
               "MuJoCo Warp's worlds).", ""] if plot_wall(records, wall) else [])
    return Report(["# Learned gaits against the paper's", "",
                   "Every gait measured by `beamloco.rl.evaluate` (the reproduce run's loop: first `settle_cycles` "
                   "discarded, per cycle = per the mode's period) on the paper run's episode.", "", *table(records),
                   "", *curves, *versions_lines(records)])


def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--dir", default="results/rl", help="the runs' folders (default: %(default)s)")
    ap.add_argument("--out", default=None, help="the report (default: DIR/REPORT.md)")


STUDY = Study(
    name="rl-table",
    measures="The learned and optimised gaits against the paper gait, from the runs' records.",
    writes="REPORT.md in --dir (or --out)",
    arguments=_arguments,
    measure=_measure,
    report_path=lambda args: pathlib.Path(args.out or pathlib.Path(args.dir) / "REPORT.md"),
    doc=__doc__,
)
