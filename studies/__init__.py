"""beamloco's studies: each measurement beside the modes' own checks, one module each, on one harness.

``beamloco study --list`` lists them; ``beamloco study NAME [--help | options]`` runs one (also ``python -m
beamloco.studies NAME``).  Each module declares its :class:`~beamloco.studies.harness.Study` as ``STUDY``: what it
measures, its cases, a runner per case and a table writer; :mod:`beamloco.studies.harness` gives all of them the same
command line, progress output, wall-time line and Markdown + JSON report (with the versions they ran under).
"""

from __future__ import annotations

import importlib
import sys
from typing import Sequence

STUDIES: dict[str, str] = {
    "arch-fidelity": "arch_fidelity",
    "crawl-period": "crawl_period",
    "default-spread": "default_spread",
    "evaluate-policy": "evaluate_policy",
    "gait-resolution": "gait_resolution",
    "helix-rolling": "helix_rolling",
    "jump-release": "jump_release",
    "kinematic-root": "kinematic_root",
    "material-sensitivity": "material_sensitivity",
    "modes31-sensitivity": "modes31_sensitivity",
    "mujoco-versions": "mujoco_versions",
    "overhead": "overhead",
    "random-actions": "random_actions",
    "rl-table": "rl_table",
    "sand-bed": "sand_bed",
    "slither-reference": "slither_reference",
    "slither-siblings": "slither_siblings",
    "slither-validate": "slither_validate",
    "speed-error": "speed_error",
    "step-profile": "step_profile",
    "square-waves": "square_waves",
    "swim-fluid": "swim_fluid",
    "terrain": "terrain",
    "warp": "warp_backend",
    "terrains": "coverage",
    "wheeling": "wheeling",
}
"""``beamloco study NAME`` -> the module of :mod:`beamloco.studies` that declares it."""


def get(name: str):
    """The :class:`~beamloco.studies.harness.Study` called ``name`` (KeyError naming the known ones)."""
    if name not in STUDIES:
        raise KeyError(f"unknown study {name!r}; known: {', '.join(STUDIES)}")
    return importlib.import_module(f"beamloco.studies.{STUDIES[name]}").STUDY


def listing() -> str:
    """Every study with its one-line description."""
    width = max(map(len, STUDIES))
    return "\n".join(f"{name:<{width}}  {get(name).measures}" for name in STUDIES)


USAGE = "usage: beamloco study [--list] NAME [--help | options]"


def main(argv: Sequence[str] | None = None) -> int:
    """``beamloco study --list`` / ``beamloco study NAME [args]``; the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(f"{USAGE}\n\n{__doc__.splitlines()[0]}\n\n{listing()}")
        return 0 if argv else 2
    if argv[0] in ("-l", "--list"):
        print(listing())
        return 0
    try:
        study = get(argv[0])
    except KeyError as err:
        print(f"beamloco study: error: {err.args[0]}", file=sys.stderr)
        return 2
    try:
        study.run(argv[1:])
    except SystemExit as exit_:  # --help, a bad option (argparse has said why) or a study's refusal
        if isinstance(exit_.code, str):
            print(f"beamloco study {argv[0]}: {exit_.code}", file=sys.stderr)
            return 1
        return exit_.code or 0
    return 0
