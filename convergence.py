"""Speed against error in the main table: each mode's figures at its default resolution against a converged run.

The *converged rung* of a mode is its paper-gait run, with the main table's cycles and seed, at twice the segments and
half the timestep (``frame_skip`` doubled, so the control period is the default's), with the mode's
:attr:`~beamloco.envs.modes.config.BenchMode.reference` solver settings where it names any (:func:`fine_overrides`).
It costs several times the default run, so it is not run by every ``beamloco reproduce``: ``beamloco reproduce
--convergence`` runs it for the selected modes and stores what it measured in :data:`STORE` (shipped with the
package), with the date, the versions, the machine and the default settings it was measured against.  Every table
the main job writes then gives, per mode, the headline metric's error at the default against the stored converged
value (:func:`compare`), beside both real-time factors.  A stored rung whose mode's defaults or versions have changed
since is shown as stale, never silently compared.

The whole ladder of a mode (N x dt, solver and contact variants) is ``beamloco study speed-error``; this module is its
one rung that the main table needs.
"""

from __future__ import annotations

import dataclasses
import datetime
import json
import math
import os
import pathlib
import sys
import time
from typing import Any, Callable, Sequence

try:
    import fcntl
except ImportError:  # Windows: no advisory locks; the rename alone keeps the file whole
    fcntl = None

from beamloco import versions
from beamloco.envs.modes import MODES, ModeSpec, make_spec
from beamloco.envs.modes.spec import bench_mode
from beamloco.envs.runner import run_paper_gait
from beamloco.executor import run_tasks

STORE = pathlib.Path(__file__).resolve().parent / "assets" / "convergence.json"
"""The converged rungs measured so far, one entry per mode (:func:`measure`), written by ``beamloco reproduce
--convergence``."""
TOLERANCE = 0.05
"""A default counts as converged when its headline metric is within this relative error of the converged rung's
(the speed-error study's tolerance)."""
VERSION_KEYS = ("mujoco", "numpy")
"""The versions that decide a rung's numbers: a stored rung measured under others is stale."""


def fine_overrides(spec: ModeSpec) -> dict[str, Any]:
    """The converged rung's overrides of ``spec``: ``2 N``, ``dt / 2``, ``frame_skip * 2`` (the same control
    period) and the mode's reference solver settings (:attr:`BenchMode.reference`), checked by :func:`make_spec`."""
    out = {"n_segments": 2 * spec.n_segments, "timestep": spec.timestep / 2, "frame_skip": 2 * spec.frame_skip,
           **dict(bench_mode(spec.name).reference)}
    make_spec(spec.name, **out)  # a rung the spec refuses is named here, before anything runs
    return out


def defaults_key(spec: ModeSpec) -> dict[str, str]:
    """``spec``'s settings as a rung records them (every field but the checks, by its ``repr``): a rung measured
    against other defaults is stale, and the fields that changed are named."""
    return {f.name: repr(getattr(spec, f.name)) for f in dataclasses.fields(spec) if f.name != "checks"}


def _plain(value: Any) -> Any:
    """``value`` as JSON holds it: non-finite floats as None, numpy scalars as numbers."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "item"):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def measure(name: str, cycles: float, seed: int = 0) -> dict[str, Any]:
    """Run mode ``name``'s converged rung (``cycles`` periods, ``seed``); the entry :data:`STORE` keeps for it."""
    spec = MODES[name]
    bm = bench_mode(name)
    overrides = fine_overrides(spec)
    t0 = time.perf_counter()
    res = run_paper_gait(name, cycles=cycles, seed=seed, **overrides)
    return _plain({
        "mode": name,
        "metric": bm.metric,
        "unit": bm.unit,
        "cycles": cycles,
        "seed": seed,
        "overrides": overrides,
        "value": res.metrics.get(bm.metric, math.nan),
        "metrics": res.metrics,
        "real_time_factor": res.real_time_factor,
        "wall_seconds": time.perf_counter() - t0,
        "warnings": res.warnings,
        "defaults": defaults_key(spec),
        "date": datetime.date.today().isoformat(),
        "versions": versions.versions(),
        "cpus": os.cpu_count(),
    })


def load(path: pathlib.Path = STORE) -> dict[str, dict[str, Any]]:
    """The stored rungs, by mode name (empty where nothing is stored)."""
    if not path.exists():
        return {}
    return json.loads(path.read_text())["modes"]


def save(entries: dict[str, dict[str, Any]], path: pathlib.Path = STORE) -> None:
    """Store ``entries`` (by mode) over the rungs in ``path``, the others kept; registry order.  The file is
    replaced whole (written beside it, then renamed), under a lock where the platform has one, so that two runs
    storing at once lose neither's rung and a reader never sees half a file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(".lock"), "w") as lock:
        if fcntl is not None:
            fcntl.flock(lock, fcntl.LOCK_EX)
        stored = {**load(path), **entries}
        order = [n for n in MODES if n in stored] + sorted(n for n in stored if n not in MODES)
        doc = {
            "about": "converged rungs of the main table (2N, dt/2): beamloco reproduce --convergence [--modes ...]",
            "tolerance": TOLERANCE,
            "modes": {n: stored[n] for n in order},
        }
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n")
        os.replace(tmp, path)


def _added_since(recorded: dict[str, str]) -> dict[str, str]:
    """The fields ``ModeSpec`` has gained since ``recorded`` was taken, at their declared defaults: every run before a
    setting existed ran as its default does (a new field's default keeps the behaviour it adds a choice to), so a
    rung does not go stale by a field added after it."""
    return {f.name: repr(f.default) for f in dataclasses.fields(ModeSpec)
            if f.name != "checks" and f.name not in recorded and f.default is not dataclasses.MISSING}


def stale_reason(entry: dict[str, Any], spec: ModeSpec, cycles: float, seed: int) -> str | None:
    """Why the stored rung ``entry`` no longer measures ``spec``'s default run of ``cycles`` periods from ``seed``
    (its defaults, the run or the versions differ), or None where it still does."""
    now_defaults = defaults_key(spec)
    stored = {**_added_since(entry["defaults"]), **entry["defaults"]}
    if stored != now_defaults:
        changed = sorted(k for k in {*now_defaults, *stored} if stored.get(k) != now_defaults.get(k))
        return f"the mode's defaults changed since ({', '.join(changed)})"
    if not math.isclose(entry["cycles"], cycles) or entry["seed"] != seed:
        return f"measured over {entry['cycles']:g} cycles from seed {entry['seed']}, this run {cycles:g} from {seed}"
    now = versions.versions()
    moved = [f"{k} {entry['versions'].get(k)} -> {now.get(k)}" for k in VERSION_KEYS
             if entry["versions"].get(k) != now.get(k)]
    return f"measured under other versions ({', '.join(moved)})" if moved else None


def compare(spec: ModeSpec, metrics: dict[str, Any], cycles: float, seed: int, stored: dict[str, dict[str, Any]],
            overrides: dict[str, Any] | None = None) -> dict[str, Any] | None:
    """The headline metric of a default run (``metrics``, ``cycles`` periods from ``seed``) against ``spec``'s stored
    converged rung: ``{metric, value, converged, error, converged_rtf, rung, date, versions, stale, checks,
    verdicts_differ, why}`` for results.json (``error``: relative, None where it cannot be formed; ``stale``: the
    reason the rung does not apply, or None; a run with ``overrides`` is not the default the rung measures).
    ``checks``: every check of the mode judged on both runs (:func:`check_rows`); ``verdicts_differ``: the
    quantities whose verdict the converged rung does not share; ``why``: the mode's stated reason where its default
    is not converged (:attr:`~beamloco.envs.modes.config.BenchMode.unconverged`).  None where no rung is stored."""
    entry = stored.get(spec.name)
    if entry is None:
        return None
    bm = bench_mode(spec.name)
    metric = bm.metric  # the rung keeps every metric: a headline chosen since is compared too
    value, converged = metrics.get(metric), entry["metrics"].get(metric)
    error = relative_error(value, converged)
    checks = check_rows(spec, metrics, entry["metrics"])
    stale = (f"this run overrides the defaults ({', '.join(sorted(overrides))})" if overrides
             else stale_reason(entry, spec, cycles, seed))
    return _plain({
        "metric": metric,
        "unit": bm.unit,
        "value": value,
        "converged": converged,
        "error": error,
        "within_tolerance": error is not None and error <= TOLERANCE,
        "converged_rtf": entry["real_time_factor"],
        "rung": entry["overrides"],
        "warnings": entry["warnings"],
        "date": entry["date"],
        "versions": {k: entry["versions"].get(k) for k in VERSION_KEYS},
        "stale": stale,
        "checks": checks,
        "verdicts_differ": [c["quantity"] for c in checks if c["verdict"] != c["converged_verdict"]],
        "why": bm.unconverged,
        "evidence": bm.unconverged_evidence,
    })


def relative_error(value: Any, converged: Any) -> float | None:
    """``|value - converged| / |converged|``; None where either is not a finite number or ``converged`` is 0."""
    finite = all(isinstance(v, (int, float)) and math.isfinite(v) for v in (value, converged))
    return abs(value - converged) / abs(converged) if finite and converged != 0 else None


def check_rows(spec: ModeSpec, metrics: dict[str, Any], converged: dict[str, Any]) -> list[dict[str, Any]]:
    """Every check of ``spec`` (qualitative outcomes and paper figures) judged on a default run's ``metrics`` and
    on the converged rung's: ``{quantity, figure, value, converged, error, verdict, converged_verdict}``.  The
    verdicts are the convergence that matters most: a pass, or a confirmed figure, that the converged run does not
    share is a resolution artefact.  The stored metrics hold None for a non-finite value."""
    def finite(d: dict[str, Any]) -> dict[str, float]:
        return {k: (math.nan if v is None else v) for k, v in d.items()}

    metrics, converged = finite(metrics), finite(converged)
    rows = []
    for c in spec.checks:
        value, fine = c.measure(metrics), c.measure(converged)
        rows.append({"quantity": c.quantity, "figure": c.figure, "value": value, "converged": fine,
                     "error": relative_error(value, fine), "verdict": c.verdict(value),
                     "converged_verdict": c.verdict(fine)})
    return rows


def _worker(name: str, cycles: float, seed: int) -> dict[str, Any]:
    return measure(name, cycles, seed)


def measure_all(names: Sequence[str], cycles: Sequence[float], seed: int = 0, jobs: int = 1,
                path: pathlib.Path = STORE, skip_fresh: bool = False,
                say: Callable[[str], None] = lambda line: print(line, file=sys.stderr, flush=True),
                worker: Callable[[str, float, int], dict[str, Any]] = _worker,
                executor: str = "process") -> dict[str, dict[str, Any]]:
    """Run the converged rung of every mode in ``names`` (``cycles[i]`` periods each), ``jobs`` at a time on
    ``executor`` (:func:`beamloco.executor.run_tasks`; one job and ``"process"``: in this process), storing each in
    ``path`` as soon as it finishes (a run stopped part-way keeps what finished); ``skip_fresh``: modes whose stored
    rung still applies (:func:`stale_reason`) are not run again.  A line per mode to ``say``; a rung that fails is
    named and the others go on (its error is raised at the end)."""
    stored = load(path)
    todo = [(n, c) for n, c in zip(names, cycles)
            if not (skip_fresh and n in stored and stale_reason(stored[n], MODES[n], c, seed) is None)]
    for n in names:
        if n not in dict(todo):
            say(f"convergence: {n} kept (its stored rung of {stored[n]['date']} still applies)")
    done: dict[str, dict[str, Any]] = {}
    t0 = time.perf_counter()

    def finished(entry: dict[str, Any]) -> None:
        done[entry["mode"]] = entry
        save({entry["mode"]: entry}, path)
        say(f"convergence: {entry['mode']} {entry['metric']} = {entry['value']:.5g} at {entry['overrides']} "
            f"({entry['real_time_factor']:.3g}x real time, {entry['wall_seconds']:.0f} s; "
            f"{len(done)} of {len(todo)} in {time.perf_counter() - t0:.0f} s)")

    if jobs <= 1 and executor == "process":
        for n, c in todo:
            finished(worker(n, c, seed))
        return done
    failed = []
    for k, result in run_tasks(worker, [(n, c, seed) for n, c in todo], jobs=jobs, executor=executor):
        if isinstance(result, BaseException):
            failed.append((todo[k][0], result))
            say(f"convergence: {todo[k][0]} failed: {type(result).__name__}: {result}")
        else:
            finished(result)
    if failed:
        raise RuntimeError("convergence: no rung for " + ", ".join(f"{n} ({type(e).__name__}: {e})" for n, e in failed))
    return done
