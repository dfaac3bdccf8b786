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


def test_a_field_added_after_the_rung_keeps_it_current_at_its_default() -> None:
    """A rung recorded before a spec field existed (here kinematic_root) still measures a mode that keeps the field's
    default, and is stale for a mode that sets another value."""
    older = {k: v for k, v in convergence.defaults_key(MODES["TurnOverLeft"]).items() if k != "kinematic_root"}
    stored = {"TurnOverLeft": _rung("TurnOverLeft", -3.0, 1.0, defaults=older)}
    assert convergence.compare(MODES["TurnOverLeft"], {"flip": -3.0}, 1.0, 0, stored)["stale"] is None
    middle = make_spec("TurnOverLeft", kinematic_root="middle")
    assert "kinematic_root" in convergence.stale_reason(stored["TurnOverLeft"], middle, 1.0, 0)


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


def test_every_shipped_rung_measures_the_current_defaults(registered) -> None:
    """A change of a mode's defaults (or its episode) must re-run its rung: ``beamloco reproduce --convergence
    --modes <Mode>``; otherwise the tables would set an error against a rung of another model.  (The registered
    specs: the suite runs SandSwim on a smaller test bed.)"""
    stale = {}
    assert set(convergence.load()) == set(MODES), "every registered mode has a rung"
    for name, entry in convergence.load().items():
        assert name in MODES, f"{name}: a rung for an unregistered mode"
        spec = registered(name)
        why = convergence.stale_reason({**entry, "versions": convergence.versions.versions()}, spec,
                                       spec.episode_cycles, 0)
        if why:
            stale[name] = why
    assert not stale, stale


def test_every_check_is_judged_on_both_runs_and_a_verdict_the_rung_does_not_share_is_named() -> None:
    """JumpObstacle's three checks on a default that clears the block and a rung that clips it (the numbers are the
    test's): the comparison names the check whose verdict differs, the cell shows it with the mode's reason."""
    spec = MODES["JumpObstacle"]
    default = {"airborne_time": 1.03, "past_obstacle": 0.12, "obstacle_contact_time": 0.0}
    fine = {"airborne_time": 1.07, "past_obstacle": 0.007, "obstacle_contact_time": 0.15}
    rows = convergence.check_rows(spec, default, fine)
    assert [r["quantity"] for r in rows] == [c.quantity for c in spec.checks]
    contact = next(r for r in rows if r["quantity"] == "obstacle_contact_time")
    assert (contact["verdict"], contact["converged_verdict"]) == ("pass", "FAIL") and contact["error"] == 1.0
    stored = {"JumpObstacle": {**_rung("JumpObstacle", 0.15, 1.0), "metric": "obstacle_contact_time",
                               "metrics": fine}}
    conv = convergence.compare(spec, default, 1.0, 0, stored)
    # the headline is the mode's current one (past_obstacle), read from the rung's stored metrics
    assert conv["metric"] == "past_obstacle" and conv["converged"] == 0.007 and not conv["within_tolerance"]
    assert conv["verdicts_differ"] == ["obstacle_contact_time"] and conv["why"] and conv["evidence"]
    cell = report.convergence_cell({"name": "JumpObstacle", "error": None, "real_time_factor": 2.0,
                                    "convergence": conv}, readme="../README.md")
    assert "at the converged rung: obstacle_contact_time = 0.15 FAIL" in cell
    assert "why: where the first jump lands is its least converged quantity" in cell
    assert "(../docs/benchmarks.md#defaults-against-the-converged-rung)" in cell
    # a None (non-finite, as JSON stores it) on either side is judged as NaN: no verdict, no error
    missing = convergence.check_rows(spec, {**default, "past_obstacle": None}, fine)
    assert missing[1]["error"] is None and missing[1]["verdict"] == "FAIL"


def test_the_report_tabulates_every_check_of_every_current_rung() -> None:
    conv = convergence.compare(MODES["TurnOverLeft"], {"flip": -3.09}, 1.0, 0,
                               {"TurnOverLeft": _rung("TurnOverLeft", -3.0, 1.0)})
    table = report.convergence_checks_table({"modes": [{"name": "TurnOverLeft", "convergence": conv},
                                                       {"name": "Crawl", "convergence": None}]})
    assert "| TurnOverLeft | flip | -3.09 | -3 | 3 % | pass / pass |" in table and "Crawl" not in table


def test_the_default_spread_study_splits_the_rung_into_seeds_n_and_dt(tmp_path) -> None:
    from beamloco.studies import default_spread

    labels = [(label, over, seed) for label, over, seed in default_spread.rungs("Spin", (1,))]
    fine = convergence.fine_overrides(MODES["Spin"])
    assert labels[0] == ("default", {}, 0) and labels[1] == ("default, seed 1", {}, 1)
    assert labels[2][1] == {"n_segments": fine["n_segments"]}
    assert labels[3][1] == {"timestep": fine["timestep"], "frame_skip": fine["frame_skip"]} and labels[4][1] == fine
    r = default_spread.measure("TurnOverLeft", {"n_segments": 10}, 0)
    assert r["headline"] == "flip" and r["checks"][0]["verdict"] in ("pass", "FAIL") and math.isfinite(r["value"])
    for name in default_spread.MODES_DEFAULT:
        assert name in MODES


def test_every_stated_reason_names_its_measurement() -> None:
    """A mode that says why its default is not converged says where the spread is measured (test_docs checks the
    link resolves)."""
    from beamloco.envs.modes.spec import bench_mode

    stated = [name for name in MODES if bench_mode(name).unconverged]
    assert {"JumpBackward", "JumpObstacle", "Spin", "HelixRoll"} <= set(stated)
    for name in stated:
        assert bench_mode(name).unconverged_evidence.startswith("docs/"), name
