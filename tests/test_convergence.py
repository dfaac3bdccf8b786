"""Speed against error in the main table (beamloco.convergence): the converged rung, its store, the comparison the
tables show, and the shipped rungs measuring the current defaults."""

from __future__ import annotations

import json
import math

import pytest

from beamloco import cli, convergence, report
from beamloco.envs.modes import MODES, make_spec


def test_fine_rung_doubles_segments_halves_timestep_and_keeps_the_control_period() -> None:
    for name in ("Crawl", "Slither", "Squirm"):
        spec = MODES[name]
        fine = convergence.fine_overrides(spec)
        assert fine["n_segments"] == 2 * spec.n_segments and fine["timestep"] == spec.timestep / 2
        assert make_spec(name, **fine).control_dt == pytest.approx(spec.control_dt)
    # a mode whose ladder names a reference solve gets it on its rung too
    assert convergence.fine_overrides(MODES["Slither"])["solver_iterations"] == 20


def _rung(name: str, value: float, cycles: float, **changes) -> dict:
    entry = {"mode": name, "metric": "flip", "unit": "rad", "cycles": cycles, "seed": 0,
             "overrides": convergence.fine_overrides(MODES[name]), "value": value, "metrics": {"flip": value},
             "real_time_factor": 2.0, "wall_seconds": 1.0, "warnings": [],
             "defaults": convergence.defaults_key(MODES[name]), "date": "2026-12-22",
             "versions": convergence.versions.versions(), "cpus": 2}
    return {**entry, **changes}


def test_compare_gives_the_error_and_names_a_stale_rung() -> None:
    spec = MODES["TurnOverLeft"]
    stored = {"TurnOverLeft": _rung("TurnOverLeft", -3.0, 1.0)}
    conv = convergence.compare(spec, {"flip": -3.09}, 1.0, 0, stored)
    assert conv["error"] == pytest.approx(0.03) and conv["within_tolerance"] and conv["stale"] is None
    assert not convergence.compare(spec, {"flip": -2.5}, 1.0, 0, stored)["within_tolerance"]
    assert "cycles" in convergence.compare(spec, {"flip": -3.0}, 2.0, 0, stored)["stale"]
    assert "overrides" in convergence.compare(spec, {"flip": -3.0}, 1.0, 0, stored, {"friction": 0.5})["stale"]
    changed = {"TurnOverLeft": _rung("TurnOverLeft", -3.0, 1.0, defaults={
        **convergence.defaults_key(spec), "n_segments": "10"})}
    assert "n_segments" in convergence.compare(spec, {"flip": -3.0}, 1.0, 0, changed)["stale"]
    other = {"TurnOverLeft": _rung("TurnOverLeft", -3.0, 1.0, versions={"mujoco": "0.0.1", "numpy": "0"})}
    assert "mujoco 0.0.1" in convergence.compare(spec, {"flip": -3.0}, 1.0, 0, other)["stale"]
    assert convergence.compare(spec, {"flip": math.nan}, 1.0, 0, stored)["error"] is None
    assert convergence.compare(spec, {"flip": -3.0}, 1.0, 0, {}) is None


def test_measure_runs_the_rung_and_measure_all_stores_each_and_keeps_fresh_ones(tmp_path) -> None:
    store = tmp_path / "convergence.json"
    entry = convergence.measure("TurnOverLeft", 0.25)  # a quarter period: the rung really runs, at 2N and dt / 2
    assert entry["overrides"]["n_segments"] == 2 * MODES["TurnOverLeft"].n_segments
    assert math.isfinite(entry["value"]) and entry["real_time_factor"] > 0 and entry["metric"] == "flip"
    calls = []

    def worker(name, cycles, seed):
        calls.append(name)
        return {**entry, "mode": name, "cycles": cycles, "defaults": convergence.defaults_key(MODES[name])}

    lines = []
    convergence.measure_all(["TurnOverLeft", "Crawl"], [0.25, 1.0], path=store, worker=worker, say=lines.append)
    assert calls == ["TurnOverLeft", "Crawl"] and set(convergence.load(store)) == {"TurnOverLeft", "Crawl"}
    convergence.measure_all(["TurnOverLeft", "Crawl"], [0.25, 2.0], path=store, worker=worker, skip_fresh=True,
                            say=lines.append)
    assert calls[2:] == ["Crawl"]  # TurnOverLeft's rung still applies; Crawl's was measured over other cycles
    assert any("TurnOverLeft kept" in line for line in lines)
    assert list(json.loads(store.read_text())["modes"]) == ["Crawl", "TurnOverLeft"]  # registry order


def test_the_table_shows_both_real_time_factors_and_the_error(monkeypatch) -> None:
    entry = {"name": "TurnOverLeft", "error": None, "real_time_factor": 7.9,
             "convergence": {"metric": "flip", "error": 0.031, "within_tolerance": True, "converged": -3.0,
                             "converged_rtf": 1.2, "stale": None, "warnings": [], "date": "2026-12-22",
                             "versions": {"mujoco": "4.1.0", "numpy": "2"}}}
    assert report.rtf_cell(entry) == "7.9x / 1.2x"
    assert report.convergence_cell(entry) == "flip 3.1 % ✓"
    over = {**entry, "convergence": {**entry["convergence"], "error": 0.25, "within_tolerance": False}}
    assert report.convergence_cell(over) == "flip 25 % (over 5 %)"
    stale = {**entry, "convergence": {**entry["convergence"], "stale": "the mode's defaults changed since (period)"}}
    assert report.convergence_cell(stale).startswith("stale: ") and report.rtf_cell(stale) == "7.9x"
    missing = {**entry, "name": "Crawl", "convergence": None}
    assert report.convergence_cell(missing) == "not measured"
    note = report.convergence_note({"modes": [entry, missing]})
    assert "2026-12-22 (mujoco 4.1.0, numpy 2): 1 modes" in note
    assert "beamloco reproduce --convergence --modes Crawl" in note


def test_convergence_refuses_overrides_and_other_cycles(capsys) -> None:
    assert cli.main(["reproduce", "--convergence", "--set", "friction=0.5", "--no-video", "--modes", "Crawl"]) == 2
    assert "--set" in capsys.readouterr().err
    assert cli.main(["reproduce", "--convergence", "--cycles", "2", "--no-video", "--modes", "Crawl"]) == 2
    assert "--cycles" in capsys.readouterr().err


def test_every_shipped_rung_measures_the_current_defaults() -> None:
    """A change of a mode's defaults (or its episode) must re-run its rung: ``beamloco reproduce --convergence
    --modes <Mode>``; otherwise the tables would set an error against a rung of another model."""
    stale = {}
    for name, entry in convergence.load().items():
        assert name in MODES, f"{name}: a rung for an unregistered mode"
        spec = MODES[name]
        why = convergence.stale_reason({**entry, "versions": convergence.versions.versions()}, spec,
                                       spec.episode_cycles, 0)
        if why:
            stale[name] = why
    assert not stale, stale
