"""The per-mode choices of the speed-error ladder (:mod:`beamloco.studies.speed_error`) and the overhead runs
(:mod:`beamloco.studies.overhead`): each mode's :class:`~beamloco.envs.modes.config.BenchMode` lives beside its spec
in its family module (:data:`beamloco.envs.modes.spec.BENCH`); here the modes without one get generic choices
(``beamloco.envs.modes.spec.bench_mode``), the reference value a ``BenchMode.formula`` names is computed (:func:`formula_value`), and the
modes that have a study of their own are left out of the all-modes runs (:data:`OWN_BENCHMARK`).
"""

from __future__ import annotations

import importlib

from beamloco.envs.modes import MODES, ModeSpec
from beamloco.envs.modes.config import BenchMode
from beamloco.envs.modes.spec import bench_mode, run_cycles

__all__ = ["OWN_BENCHMARK", "bench_mode", "default_modes", "formula_value", "run_cycles"]


def formula_value(bm: BenchMode, spec: ModeSpec) -> float | None:
    """The value ``bm.formula`` (``"module:function"`` of :mod:`beamloco.references`) computes for ``spec``, or
    None where the mode has no formula."""
    if not bm.formula:
        return None
    module, _, function = bm.formula.partition(":")
    return float(getattr(importlib.import_module(f"beamloco.references.{module}"), function)(spec))


OWN_BENCHMARK = {
    "SandSwim": "beamloco study sand-bed (its DEM bed runs at ~0.05x real time: the N x dt ladder here would take hours, "
    "and its cost is the grains', not N's; the sand ladder varies grain radius, solver iterations, dt and N)",
}
"""Modes left out of the all-modes runs of the speed-error ladder and the overhead study (still measured when named),
with the study that benchmarks them instead."""


def default_modes() -> list[str]:
    """The modes an all-modes benchmark run measures: every registered mode but :data:`OWN_BENCHMARK`'s."""
    return [name for name in MODES if name not in OWN_BENCHMARK]
