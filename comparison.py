"""Section 4's comparison figures, measured on the runs: Fig 11b, every mode's movement efficiency against its
deformation level, from a results document (``reproduce`` draws it beside REPORT.md).

The paper's definitions (Sec 4): the *movement efficiency* is "the ratio between the moving distance per cycle to the
initial body length", the *deformation level* "the ratio between the initial size and the deformed size after
actuation".  On a beam (:func:`movement_efficiency`, the runner's ``deformation_level``):

* moving distance per cycle -- up a wall, a pillar or a pipe, the centre of mass's rise per steady cycle; for a turn,
  the length of the centre's path (sampled once a cycle) per cycle over the whole run (its net displacement is a
  chord of the circle); for every other mode,
  the centre's net horizontal displacement per steady cycle (along +x, sideways or both: a helix rolls at an angle);
  over the initial body length L;
* size -- the largest distance between two segment centres (:func:`beamloco.envs.runner.body_size`): L for the
  straight beam, the diameter for a ring, the helix's diagonal; the deformation level is the size at the start over
  the smallest size during the run (1 = no deformation; a beam bent into a half circle: pi / 2).
"""

from __future__ import annotations

import math
import pathlib
from typing import Any

from beamloco.envs.modes import MODES

EFFICIENCY_HOW = {
    "climb": "rise per cycle / L",
    "turn": "path per cycle / L",
    "travel": "net displacement per cycle / L",
}
"""How :func:`movement_efficiency` measures each kind of mode's moving distance."""


def movement_efficiency(name: str, metrics: dict[str, Any]) -> tuple[float, str]:
    """Mode ``name``'s movement efficiency (moving distance per cycle / initial length L) from its run's ``metrics``
    (a results.json entry's shown and other metrics together), and which kind of distance it is
    (:data:`EFFICIENCY_HOW`)."""
    spec = MODES[name]
    if spec.structure is not None:
        return abs(metrics["climb"]) / spec.length, "climb"
    if "turn" in spec.metric_groups:
        return metrics["path_length"] / max(metrics["cycles"], 1e-12) / spec.length, "turn"
    return metrics["drift"], "travel"


def efficiency_rows(doc: dict[str, Any]) -> list[dict[str, Any]]:
    """One row per mode of a results document that ran and is registered: name, figure, efficiency, how it was
    measured, deformation level (NaN where the run did not measure it)."""
    rows = []
    for entry in doc["modes"]:
        metrics = {**entry.get("other_metrics", {}), **entry.get("metrics", {})}
        if entry["name"] not in MODES or not metrics:
            continue
        try:
            eta, how = movement_efficiency(entry["name"], metrics)
        except KeyError:  # results written before a metric existed
            continue
        level = metrics.get("deformation_level")
        rows.append({"name": entry["name"], "figure": entry["figure"], "efficiency": eta, "how": how,
                     "deformation_level": math.nan if level is None else level})
    return rows


def efficiency_table(rows: list[dict[str, Any]]) -> str:
    """The rows as a Markdown table, most efficient first."""
    lines = ["| Mode | Figure | Movement efficiency | Measured as | Deformation level |", "|---|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: -r["efficiency"]):
        lines.append(f"| {r['name']} | {r['figure']} | {r['efficiency']:.3f} | {EFFICIENCY_HOW[r['how']]} | "
                     f"{r['deformation_level']:.2f} |")
    return "\n".join(lines) + "\n"


def _family(figure: str) -> str:
    """The paper section a figure belongs to, for the plot's colours."""
    if figure.startswith("Sec 4") or figure.startswith("Fig 12"):
        return "Sec 4 (terrain, damage)"
    number = int("".join(c for c in figure.split()[1] if c.isdigit()) or 0) if figure.startswith("Fig") else 0
    return {1: "Sec 2", 2: "Sec 2", 3: "Sec 3.1", 4: "Sec 3.1", 5: "Sec 3.1"}.get(number, "Sec 3.2")


def efficiency_plot(rows: list[dict[str, Any]], path: pathlib.Path, title: str) -> pathlib.Path:
    """Fig 11b as measured: movement efficiency (log) against deformation level, a labelled point per mode, written
    to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 6), dpi=110)
    families = sorted({_family(r["figure"]) for r in rows})
    for i, family in enumerate(families):
        pts = [r for r in rows if _family(r["figure"]) == family and r["efficiency"] > 0
               and math.isfinite(r["deformation_level"])]
        ax.scatter([r["deformation_level"] for r in pts], [r["efficiency"] for r in pts], s=28,
                   color=plt.cm.tab10(i), label=family, zorder=3)
        for r in pts:
            ax.annotate(r["name"], (r["deformation_level"], r["efficiency"]), fontsize=7, xytext=(3, 2),
                        textcoords="offset points")
    ax.set_yscale("log")
    ax.set_xlabel("deformation level (initial size / smallest size during the run)")
    ax.set_ylabel("movement efficiency (moving distance per cycle / L)")
    ax.set_title(title, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path
