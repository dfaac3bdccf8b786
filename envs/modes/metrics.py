"""The runner's metrics, in groups, with their labels and SI units, and which of them a mode shows.

:func:`beamloco.envs.runner.run_policy` measures every metric below on every run (one generic loop; each costs a few
operations a step), and ``RunResult.metrics`` keeps them all for programmatic use.  What a person sees --
``beamloco run``, REPORT.md, results.json's ``metrics`` -- is the mode's *shown* set (:func:`shown_metrics`): the
groups its physical setting brings (:func:`default_groups`), the groups its outcome needs
(:attr:`~beamloco.envs.modes.spec.ModeSpec.metric_groups`: a leap's take-off, a turn's radius, a flip) and every
metric its checks use.  The others are shown on request (``beamloco run MODE --all-metrics``; results.json's
``other_metrics``).  A metric that does not apply is never printed as if it did: a heading of -2160 deg for a beam
standing up between walls, a clearance above a floor the water does not have.
"""

from __future__ import annotations

from typing import Any, Iterable

Spec = Any
"""A :class:`~beamloco.envs.modes.spec.ModeSpec` (which imports this module, so it is not imported here)."""

METRICS: dict[str, dict[str, tuple[str, str]]] = {
    "core": {
        "cycles": ("cycles run", ""),
        "steady_cycles": ("steady cycles measured (after settling)", ""),
        "max_height": ("max height (centre of mass)", "m"),
        "deformation_level": ("deformation level (initial size / smallest size)", ""),
    },
    "travel": {
        "displacement": ("displacement (steady state, +x)", "m"),
        "efficiency": ("efficiency eta (per cycle / L)", ""),
        "speed": ("speed (steady state, +x)", "m/s"),
        "total_displacement": ("total displacement (+x)", "m"),
        "lateral": ("lateral drift (+y)", "m"),
    },
    "plane": {
        "speed_heading": ("speed along the mean heading", "m/s"),
        "heading_change": ("heading change", "rad"),
        "turn_rate": ("turn rate (whole run)", "rad/cycle"),
        "steady_turn_rate": ("turn rate (steady state)", "rad/cycle"),
        "drift": ("drift of the centre (steady, per cycle / L)", ""),
    },
    "sideways": {
        "lateral_speed": ("lateral speed (steady, left of heading)", "m/s"),
        "lateral_to_forward": ("|lateral| / |along heading| (steady)", ""),
    },
    "turn": {
        "turn_radius": ("turn radius (path per radian turned)", "m"),
        "path_length": ("path length (centre, per cycle)", "m"),
    },
    "floor": {
        "max_clearance": ("max clearance (lowest point)", "m"),
        "max_penetration": ("max penetration into the floor", "m"),
        "max_head_height": ("max head height (centre line)", "m"),
    },
    "leap": {
        "airborne_time": ("time airborne", "s"),
        "max_flight": ("longest flight", "s"),
        "takeoff_vx": ("take-off speed (+x)", "m/s"),
        "takeoff_vz": ("take-off speed (up)", "m/s"),
        "max_rise_speed": ("max upward speed (centre of mass)", "m/s"),
        "forward_speed_at_max_rise": ("speed (+x) at the max upward speed", "m/s"),
    },
    "climb": {
        "climb": ("climb per cycle (steady, centre of mass)", "m/cycle"),
        "rise": ("rise over the run (centre of mass)", "m"),
    },
    "rotation": {
        "flip": ("flip (about the lateral axis)", "rad"),
        "roll": ("roll (about the long axis)", "rad"),
        "yaw": ("body rotation about the vertical", "rad"),
        "max_roll": ("largest |roll|", "rad"),
        "axial_roll": ("axial roll (middle section's face)", "rad"),
    },
    "damage": {
        "speed_kept": ("speed kept (damaged / intact)", ""),
        "intact_speed_heading": ("intact twin's speed along its heading", "m/s"),
    },
    "obstacle": {
        "past_obstacle": ("rearmost segment past the obstacle's far side", "m"),
        "through_obstacle": ("foremost segment past the obstacle's far side", "m"),
        "obstacle_contact_time": ("time touching the obstacle", "s"),
    },
    "rough": {
        "speed_kept_rough": ("speed kept (uneven / flat ground)", ""),
        "flat_speed_heading": ("flat-ground twin's speed along its heading", "m/s"),
    },
    "task": {
        "reward": ("episode return (rewards summed)", ""),
    },
}
"""Every metric the runner measures, by group: name -> (label, SI unit; "" for a ratio).  The groups:

* ``core`` -- every mode: how long it ran, how much of it was measured as steady state, how high it got, how far its
  shape deformed (Fig 11b's deformation level).
* ``travel`` -- moving along the ground or through a medium (+x is the beam's initial axis, tail to head).
* ``plane`` -- heading and turning in the horizontal plane, for a beam that can turn in it.
* ``sideways`` -- steady motion across the mean heading, for a beam that rolls sideways.
* ``turn`` -- the radius of a turn, for the modes whose outcome is a turn.
* ``floor`` -- clearance above, penetration into, the floor at z = 0 (where the scene has one).
* ``leap`` -- flight and take-off, for jumps and hops.
* ``climb`` -- rise up a wall, a pillar, a pipe.
* ``rotation`` -- rigid turning over, rolling, axial roll.
* ``damage`` -- a damaged beam against its intact twin (measured only where ``disabled`` or ``stiffened`` is set).
* ``obstacle`` -- a block or a crevice on the way, passed or not (measured only where the terrain has one).
* ``rough`` -- uneven ground against its flat-floor twin (measured only where the terrain has it).
* ``task`` -- the environment's reward summed over the run (for learning; shown on request).
"""

METRIC_GROUP: dict[str, str] = {name: group for group, names in METRICS.items() for name in names}
"""Metric name -> its group."""
METRIC_NAMES: tuple[str, ...] = tuple(METRIC_GROUP)
"""Every metric, in display order."""
FLOOR_METRICS = ("max_clearance", "max_penetration")
"""Metrics measured against the floor at z = 0: NaN in a scene without a floor (water, sand), where z = 0 is no
surface the beam could clear or sink into."""


def has_floor(spec: Spec) -> bool:
    """Whether the beam moves on a flat floor at z = 0 (``medium="ground"``; walls, a pillar, a pipe and a block
    stand on one), which uneven ground covers (clearance over z = 0 is no clearance there)."""
    terrain = getattr(spec, "terrain", None)
    return spec.medium == "ground" and not (terrain is not None and terrain.rough)


def default_groups(spec: Spec) -> tuple[str, ...]:
    """The metric groups ``spec``'s physical setting brings: ``core``; ``travel`` unless it climbs a structure;
    ``plane`` where it moves in the horizontal plane (no structure, no ring, a ``yaw`` DOF); ``floor`` on a floor;
    ``climb`` on a structure; ``rotation`` for a ring (it rolls about its axis); ``damage`` for a damaged beam;
    ``obstacle`` and ``rough`` where the terrain has a block or a crevice, and uneven ground."""
    groups = ["core"]
    if spec.structure is None:
        groups.append("travel")
        if not spec.ring and "yaw" in spec.dofs:
            groups.append("plane")
    if has_floor(spec):
        groups.append("floor")
    if spec.structure is not None:
        groups.append("climb")
    if spec.ring:
        groups.append("rotation")
    if spec.disabled or getattr(spec, "stiffened", ()):
        groups.append("damage")
    terrain = getattr(spec, "terrain", None)
    if terrain is not None and (terrain.block_height is not None or terrain.crevice_clearance is not None):
        groups.append("obstacle")
    if terrain is not None and terrain.rough:
        groups.append("rough")
    return tuple(groups)


def expand(entries: Iterable[str]) -> list[str]:
    """Metric names of ``entries`` (group names or metric names), in catalogue order; a ValueError names an entry
    that is neither."""
    entries = tuple(entries)
    for entry in entries:
        if entry not in METRICS and entry not in METRIC_GROUP:
            raise ValueError(
                f"unknown metric or metric group {entry!r}; groups: {', '.join(METRICS)}; metrics: "
                f"{', '.join(METRIC_NAMES)}"
            )
    wanted = {n for e in entries for n in (METRICS[e] if e in METRICS else (e,))}
    return [n for n in METRIC_NAMES if n in wanted]


def shown_metrics(spec: Spec) -> tuple[str, ...]:
    """The metrics ``spec`` shows, in catalogue order: its setting's groups, its declared ``metric_groups`` and every
    metric its checks use."""
    return tuple(expand((*default_groups(spec), *spec.metric_groups, *(c.metric for c in spec.checks))))


def label(name: str) -> str:
    """The metric's label (its name where it is not catalogued)."""
    return METRICS.get(METRIC_GROUP.get(name, ""), {}).get(name, (name, ""))[0]


def unit(name: str) -> str:
    """The metric's SI unit ("" for a ratio or an uncatalogued metric)."""
    return METRICS.get(METRIC_GROUP.get(name, ""), {}).get(name, (name, ""))[1]
