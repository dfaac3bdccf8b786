"""Metrics per mode: the catalogue, what each mode shows, results.json's split, per-cycle checks, aligned logs.

Physics-free but for three runs of a tenth of a cycle (the runner measures every catalogued metric).
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from beamloco import report
from beamloco.envs.modes import MODES, Check
from beamloco.envs.modes.metrics import METRIC_GROUP, METRIC_NAMES, METRICS, default_groups
from beamloco.envs.runner import RunResult, run_paper_gait

HEADING = set(METRICS["plane"]) | set(METRICS["sideways"]) | set(METRICS["turn"])


def test_every_metric_has_a_label_and_an_si_unit_and_one_group():
    assert len(METRIC_NAMES) == len(set(METRIC_NAMES)) == sum(len(g) for g in METRICS.values())
    units = {"", "m", "m/s", "s", "rad", "rad/cycle", "m/cycle"}
    for name in METRIC_NAMES:
        text, unit = report.METRIC_LABELS[name]
        assert text and unit in units, name


def test_every_mode_shows_what_its_checks_use():
    for spec in MODES.values():
        assert {c.metric for c in spec.checks} <= set(spec.shown_metrics), spec.name
        assert set(METRICS["core"]) <= set(spec.shown_metrics), spec.name


@pytest.mark.parametrize(("mode", "shown", "hidden"), [
    ("Wheel", {"displacement", "efficiency"}, {"takeoff_vx", "turn_radius", "flip"} | HEADING),
    ("WallClimb", {"climb", "rise", "max_clearance"}, HEADING | set(METRICS["travel"])),
    ("PillarClimb", {"climb", "rise"}, HEADING | set(METRICS["travel"])),
    ("PipeClimb", {"climb", "rise"}, HEADING | set(METRICS["travel"])),
    ("Swim", {"displacement", "heading_change"}, set(METRICS["floor"]) | set(METRICS["leap"])),
    ("SandSwim", {"displacement", "heading_change"}, set(METRICS["floor"])),
    ("Hop", set(METRICS["leap"]), HEADING),
    ("JumpForward", set(METRICS["leap"]), HEADING),
    ("JumpBackward", set(METRICS["leap"]), HEADING),
    ("SlitherTurn", {"turn_radius", "steady_turn_rate"}, {"takeoff_vx"}),
    ("Spin", {"turn_radius", "drift"}, {"takeoff_vx"}),
    ("CurvedTurn", {"turn_radius", "heading_change", "turn_rate"}, {"takeoff_vx", "flip"}),
    ("SledTurnLoad", {"turn_radius", "heading_change"}, {"takeoff_vx"}),
    ("TurnOverLeft", {"flip"}, HEADING | {"takeoff_vx"}),
    ("SledRollOver", {"roll", "max_roll"}, HEADING),
    ("RingWheel", {"flip", "displacement"}, HEADING),
    ("HelixRoll", {"axial_roll", "lateral_speed", "heading_change"}, {"turn_radius", "climb"}),
    ("SlitherDamaged", {"speed_kept", "intact_speed_heading"}, {"takeoff_vx"}),
    ("Crawl", {"displacement", "max_clearance"}, HEADING | set(METRICS["leap"]) | {"speed_kept"}),
])
def test_each_mode_shows_the_metrics_that_mean_something_for_it(mode, shown, hidden):
    spec = MODES[mode]
    assert shown <= set(spec.shown_metrics), shown - set(spec.shown_metrics)
    assert not hidden & set(spec.shown_metrics), hidden & set(spec.shown_metrics)
    assert "task" not in default_groups(spec) and "reward" not in spec.shown_metrics  # the return: on request


def test_an_unknown_metric_group_or_check_metric_is_refused_naming_it():
    crawl = MODES["Crawl"]
    with pytest.raises(ValueError, match=r"metric_groups=\('leaps',\).*unknown metric or metric group 'leaps'.*leap"):
        dataclasses.replace(crawl, metric_groups=("leaps",))
    with pytest.raises(ValueError, match=r"a check on 'distance', which the runner does not measure"):
        dataclasses.replace(crawl, checks=(Check("distance", ">", 0.0),))
    assert dataclasses.replace(crawl, metric_groups="leap").metric_groups == ("leap",)  # one group given bare
    assert "takeoff_vx" in dataclasses.replace(crawl, metric_groups=("leap", "reward")).shown_metrics


def test_the_groups_follow_the_setting_under_overrides():
    """The default is derived from the spec's setting, so an override that changes it changes what is shown."""
    from beamloco.envs.modes import make_spec

    assert "heading_change" in make_spec("Crawl", dofs=("pitch", "yaw")).shown_metrics
    assert "max_clearance" not in make_spec("Slither", medium="water", contact="body").shown_metrics


@pytest.mark.parametrize("mode", ["Crawl", "Swim", "SlitherDamaged", "CrawlBlock"])
def test_the_runner_measures_every_catalogued_metric_and_shown_plus_others_is_all(mode):
    r = (run_paper_gait("Crawl", cycles=0.1, block_height=0.05, rough_rms=0.005, rough_extent=2.0)
         if mode == "CrawlBlock" else run_paper_gait(mode, cycles=0.1))
    groups = default_groups(r.spec)
    expected = {n for n in METRIC_NAMES if METRIC_GROUP[n] not in ("damage", "obstacle", "rough")
                or METRIC_GROUP[n] in groups}
    assert set(r.metrics) == expected
    assert list(r.shown_metrics) == [n for n in r.spec.shown_metrics if n in expected]
    assert set(r.shown_metrics) | set(r.other_metrics) == set(r.metrics)
    assert not set(r.shown_metrics) & set(r.other_metrics)
    if mode == "Swim":  # no floor: nothing to clear or to sink into, not 0.5 m of "penetration"
        assert math.isnan(r.metrics["max_clearance"]) and math.isnan(r.metrics["max_penetration"])
        assert report.format_metric("max_penetration", r.metrics["max_penetration"]) == "n/a"


def _fake_result(name: str) -> RunResult:
    """A result with every catalogued metric, the checks met (no physics)."""
    spec = MODES[name]
    metrics = {n: 0.0 for n in METRIC_NAMES if METRIC_GROUP[n] not in ("damage", "obstacle", "rough")
               or METRIC_GROUP[n] in default_groups(spec)}
    metrics["cycles"] = spec.episode_cycles
    metrics["steady_cycles"] = spec.episode_cycles - spec.settle_cycles
    for c in spec.checks:
        met = c.value + (1.0 if c.op == ">" else -1.0 if c.op == "<" else 0.0)
        metrics[c.metric] = met * (metrics["cycles"] if c.per_cycle else 1.0)
    return RunResult(spec, metrics, 0.5, spec.episode_seconds, [], np.zeros((2, 3)))


def test_results_json_carries_the_shown_metrics_and_the_others_apart_and_old_files_rejudge_alike():
    runs = [report.ModeRun(MODES[n], {}, MODES[n].episode_cycles, result=_fake_result(n))
            for n in ("Wheel", "SquareTurnOver", "Hop")]
    settings = {"video": False, "seed": 0, "overrides": {}}
    doc = json.loads(json.dumps(report.results_document(runs, settings, 1.0, ["reproduce"])))
    by = {e["name"]: e for e in doc["modes"]}
    assert list(by["Wheel"]["metrics"]) == list(runs[0].result.shown_metrics)
    assert "takeoff_vx" in by["Wheel"]["other_metrics"] and "takeoff_vx" not in by["Wheel"]["metrics"]
    assert "takeoff_vx" in by["Hop"]["metrics"] and by["Wheel"]["note"] is None
    assert doc["passed"] and report.rejudge(doc)["n_passed"] == 3
    old = json.loads(json.dumps(doc))  # results.json as written before the split: every metric in "metrics"
    for e in old["modes"]:
        e["metrics"] = {**e.pop("other_metrics"), **e["metrics"]}
        del e["note"]
        for c in e["checks"]:
            del c["per_cycle"]
    again = report.rejudge(old)
    assert again["n_passed"] == 3 and [e["checks"] for e in again["modes"]] == [e["checks"] for e in doc["modes"]]
    text = report.report_markdown(doc, None)
    wheel = next(line for line in text.splitlines() if line.startswith("- **Wheel**"))
    assert "displacement = " in wheel and "takeoff_vx" not in wheel


def test_a_per_cycle_check_judges_a_short_run_on_the_same_outcome():
    """SquareTurnOver turns over once a cycle: one cycle that turned over once passes, as five that did five times."""
    (flip,) = [c for c in MODES["SquareTurnOver"].checks if c.metric == "flip"]
    assert flip.per_cycle and "flip per cycle <" in flip.describe()
    assert flip.passed(flip.measure({"flip": -3.1, "cycles": 1.0}))
    assert flip.passed(flip.measure({"flip": -15.5, "cycles": 5.0}))
    assert not flip.passed(flip.measure({"flip": -3.1, "cycles": 5.0}))  # once in five cycles is not every cycle
    assert math.isnan(flip.measure({"flip": -3.1}))  # no cycles: not judged, not a pass
    assert "flip per cycle = " in report.summary_line(
        report.ModeRun(MODES["SquareTurnOver"], {}, 5.0, result=_fake_result("SquareTurnOver")))


def test_summary_lines_of_long_and_short_names_align():
    names = ["Crawl", "Hop", "SlitherDamaged", "SquareTurnOver", "TurnOverRight"]
    lines = [report.summary_line(report.ModeRun(MODES[n], {}, 1.0, result=_fake_result(n))) for n in names]
    lines.append(report.summary_line(report.ModeRun(MODES["Wheel"], {}, 1.0, error="RuntimeError: boom")))
    columns = {line.index(" pass " if " pass " in line else " FAIL ") for line in lines}
    assert len(columns) == 1, lines
    assert columns == {max(len(n) for n in MODES)}


def test_the_model_page_lists_what_every_mode_shows():
    """docs/model.md's table of the groups per mode is the registry's (a mode added or changed updates it)."""
    import pathlib

    import beamloco

    text = (pathlib.Path(beamloco.__file__).resolve().parent / "docs" / "model.md").read_text()
    table = text.split("| Mode | From its setting | Declared (`metric_groups`) |", 1)[1].split("\n\n", 1)[0]
    seen = {}
    for row in table.strip().splitlines()[1:]:
        modes, setting, declared = (cell.strip() for cell in row.strip("|").split("|"))
        for name in modes.split(", "):
            seen[name] = (setting, declared)
    assert set(seen) == set(MODES)
    for name, spec in MODES.items():
        setting = ", ".join(g for g in default_groups(spec) if g != "core")
        assert seen[name] == (setting, ", ".join(spec.metric_groups) or "-"), name
