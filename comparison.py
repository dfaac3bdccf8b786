"""Section 4's comparison figures, measured on the runs: Fig 11a, which of ten terrains the modes cover (the cells
:data:`TERRAINS` defines, run by ``beamloco study terrains``), and Fig 11b, every mode's movement efficiency against
its deformation level, from a results document (``reproduce`` draws it beside REPORT.md).

Fig 11a (the paper: "ten representative terrains ... the present beam model covers all of them"): a cell is one run
of a mode's paper gait on a terrain, judged on the terrain's outcome (:class:`Terrain`): on the ground terrains
(flat, uneven, an obstacle, a crevice) any ground mode is tried, with the terrain added to its floor; the climbing
structures, the wire, water and sand are each attempted by the mode built for them (the others cannot start there),
judged on that mode's own checks (climbed, rolled on, swam).  A terrain is covered where one mode's outcome is met.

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

import dataclasses
import math
import pathlib
from typing import Any, Sequence

from beamloco.envs.modes import MODES

# ----------------------------------------------------------------------------------------------------- Fig 11a
MOVES = 0.01
"""Movement efficiency (moving distance per cycle / L) above which a beam is said to make progress on a terrain: a
hundredth of its length a cycle (the slowest paper mode, Creep, makes about 0.015)."""

H = 0.05
"""The section height h (m) of the paper's beams, the scale of the ground terrains below."""


@dataclasses.dataclass(frozen=True)
class Terrain:
    """One of Fig 11a's ten terrains: its ``name``, the ``outcome`` a run must reach there (``"moves"``: movement
    efficiency above :data:`MOVES`; ``"past"``: the whole beam beyond the block; ``"through"``: the leading end out
    beyond the crevice; ``"checks"``: the mode's own qualitative checks, its paper figures aside), the terrain
    fields a ground mode takes to meet it (``overrides``; the ``ahead`` distances signed toward the way the mode goes
    on the flat floor) or the modes built for it (``modes``: their own scene is the terrain), and the outcome in
    words."""

    name: str
    outcome: str
    words: str
    overrides: dict[str, float] = dataclasses.field(default_factory=dict)
    ahead: tuple[str, ...] = ()
    modes: tuple[str, ...] = ()

    @property
    def on_ground(self) -> bool:
        """True for a terrain any ground mode is tried on (it has no modes of its own)."""
        return not self.modes

    def judge(self, name: str, metrics: dict[str, float], passed: bool) -> tuple[float | None, bool]:
        """(the measured value, whether the outcome is met) for mode ``name``'s run here."""
        if self.outcome == "checks":
            return None, passed
        if self.outcome == "moves":
            eta = movement_efficiency(name, metrics)[0]
            return eta, eta > MOVES
        value = metrics["past_obstacle" if self.outcome == "past" else "through_obstacle"]
        return value, value > 0.0


TERRAINS: tuple[Terrain, ...] = (
    Terrain("flat ground", "moves", "moves at least L / 100 a cycle"),
    Terrain("uneven ground", "moves", "moves at least L / 100 a cycle on a Gaussian ground of RMS h / 2 "
            "(correlation 0.2 m, SlitherRough's)",
            overrides=dict(rough_rms=H / 2, rough_correlation=0.2, rough_extent=12.0)),
    Terrain("obstacle", "past", "ends wholly beyond a block h high, 0.1 m deep, 0.1 m ahead",
            overrides=dict(block_height=H, block_depth=0.1, block_distance=0.1, block_width=4.0),
            ahead=("block_distance",)),
    Terrain("crevice", "through", "its leading end comes out beyond a ceiling 2 h over the floor, 0.3 m long, "
            "0.05 m ahead",
            overrides=dict(crevice_clearance=2 * H, crevice_length=0.3, crevice_distance=0.05, crevice_width=4.0),
            ahead=("crevice_distance",)),
    Terrain("parallel walls", "checks", "climbs between them", modes=("WallClimb",)),
    Terrain("pillar or tree", "checks", "climbs round it", modes=("PillarClimb",)),
    Terrain("pipe", "checks", "climbs inside it", modes=("PipeClimb",)),
    Terrain("wire", "checks", "stays coiled on it and rolls along it", modes=("WireRoll",)),
    Terrain("water", "checks", "swims", modes=("Swim",)),
    Terrain("sand", "checks", "swims", modes=("SandSwim",)),
)
"""Fig 11a's ten terrains, in the paper's order of its ordinate (read from the figure)."""

GROUND_MODES: tuple[str, ...] = ("Crawl", "Rise", "JumpForward", "TurnOverRight", "Slither", "Wheel", "RingWheel",
                                 "HelixRoll", "Squirm", "Creep")
"""The ground modes tried on the ground terrains: one of each way of moving on the ground (crawling, rising,
jumping, turning over, slithering, wheeling, the ring, helix rolling, squirming, creeping)."""


def terrain_overrides(terrain: Terrain, direction: float) -> dict[str, float]:
    """The fields a ground mode takes for ``terrain``, its ``ahead`` distances signed by ``direction`` (the sign of
    the mode's travel along x on the flat floor: an obstacle lies where it goes)."""
    return {k: (math.copysign(v, direction) if k in terrain.ahead else v) for k, v in terrain.overrides.items()}


def coverage_cells(modes: Sequence[str] = GROUND_MODES) -> list[tuple[str, str]]:
    """Every (terrain name, mode) cell of the matrix: each ground terrain with each of ``modes``, each other terrain
    with its own modes."""
    return [(t.name, m) for t in TERRAINS for m in (modes if t.on_ground else t.modes)]


def coverage_table(cells: dict[tuple[str, str], dict[str, Any]]) -> tuple[str, int]:
    """The terrain-by-mode matrix as Markdown (yes / no per cell run, blank where not attempted) with a "covered"
    column, and the number of terrains covered.  ``cells[(terrain, mode)]`` holds ``ok`` (and ``error`` for a run
    that did not finish)."""
    modes = list(dict.fromkeys(m for _, m in cells))
    lines = ["| terrain | outcome | " + " | ".join(modes) + " | covered |",
             "|---|---|" + "---|" * len(modes) + "---|"]
    covered = 0
    for t in [t for t in TERRAINS if any(name == t.name for name, _ in cells)]:
        row = [cells.get((t.name, m)) for m in modes]
        marks = ["" if c is None else "error" if c.get("error") else "**yes**" if c["ok"] else "no" for c in row]
        hit = any(c is not None and c.get("ok") for c in row)
        covered += hit
        lines.append(f"| {t.name} | {t.words} | " + " | ".join(marks) + f" | {'yes' if hit else 'no'} |")
    return "\n".join(lines) + "\n", covered


# ----------------------------------------------------------------------------------------------------- Fig 11b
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


FLOOR = 1e-3
"""Lowest movement efficiency the plot's axis shows: a mode below it (one that rocks in place) is drawn on the axis
with a downward marker and its value in the label."""


def _clusters(rows: list[dict[str, Any]]) -> list[list[dict[str, Any]]]:
    """The rows grouped where their points coincide on the plot (a mode and its sibling on the same run: Squirm and
    SquirmCrevice, JumpBackward and JumpObstacle), so that one label names them all."""
    groups: list[list[dict[str, Any]]] = []
    for r in sorted(rows, key=lambda r: (r["deformation_level"], r["efficiency"])):
        y = math.log10(max(r["efficiency"], FLOOR))
        for g in groups:
            if abs(g[0]["deformation_level"] - r["deformation_level"]) < 0.03 and abs(
                    math.log10(max(g[0]["efficiency"], FLOOR)) - y) < 0.06:
                g.append(r)
                break
        else:
            groups.append([r])
    return groups


def efficiency_plot(rows: list[dict[str, Any]], path: pathlib.Path, title: str) -> pathlib.Path:
    """Fig 11b as measured: movement efficiency (log) against deformation level, a labelled point per mode (points
    that coincide share a label; efficiencies under :data:`FLOOR` sit on the axis), written to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 6.5), dpi=110)
    families = sorted({_family(r["figure"]) for r in rows})
    colour = {f: plt.cm.tab10(i) for i, f in enumerate(families)}
    shown = [r for r in rows if math.isfinite(r["deformation_level"]) and math.isfinite(r["efficiency"])]
    for family in families:
        pts = [r for r in shown if _family(r["figure"]) == family]
        for low in (False, True):
            sel = [r for r in pts if (r["efficiency"] < FLOOR) == low]
            if sel:
                ax.scatter([r["deformation_level"] for r in sel], [max(r["efficiency"], FLOOR) for r in sel],
                           s=30, marker="v" if low else "o", color=colour[family], zorder=3,
                           label=None if low else family)
    for group in _clusters(shown):
        r = group[0]
        names = ", ".join(g["name"] for g in group)
        if r["efficiency"] < FLOOR:
            names += f" ({r['efficiency']:.0e})"
        ax.annotate(names, (r["deformation_level"], max(r["efficiency"], FLOOR)), fontsize=7, xytext=(4, 3),
                    textcoords="offset points")
    ax.set_yscale("log")
    ax.set_ylim(bottom=FLOOR * 0.8)
    ax.set_xlabel("deformation level (initial size / smallest size during the run)")
    ax.set_ylabel("movement efficiency (moving distance per cycle / L)")
    ax.set_title(title, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    if ax.get_legend_handles_labels()[0]:  # every point on the axis: no family to name
        ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path
