"""The ``beamloco`` command line, run in-process through ``main([...])``: list, run, reproduce, bad input.

Physics-free where the point is the plumbing (a fake runner), real but short runs of Crawl elsewhere.
"""

from __future__ import annotations

import json
import math
import pathlib
import re
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest

import beamloco
from beamloco import cli, report, reproduce
from beamloco.envs.modes import MODES, Check
from beamloco.envs.runner import RunResult

ROOT = pathlib.Path(beamloco.__file__).resolve().parent

REPO = pathlib.Path(beamloco.__file__).resolve().parent


def _one_line_error(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith("beamloco: error: ")
    return err[0]


# ------------------------------------------------------------------------------------------------------ list
def _unwrapped(text: str) -> str:
    return " ".join(text.split())


def test_list_shows_every_registered_mode_within_100_characters(capsys):
    assert cli.main(["list"]) == 0
    out = capsys.readouterr().out
    assert max(len(line) for line in out.splitlines()) <= 100
    flat = _unwrapped(out)
    for spec in MODES.values():
        assert spec.name in flat and spec.figure in flat and _unwrapped(spec.description) in flat
    assert len(out.splitlines()) <= 3 * len(MODES)  # a line or two per mode: the details are under -v


def test_list_verbose_shows_settings_checks_metrics_and_every_override_key_within_100_characters(capsys):
    assert cli.main(["list", "-v"]) == 0
    out = capsys.readouterr().out
    assert max(len(line) for line in out.splitlines()) <= 100
    flat = _unwrapped(out)
    for spec in MODES.values():
        assert spec.env_id in flat and _unwrapped(report.headline_settings(spec)) in flat
        assert ", ".join(spec.shown_metrics) in flat
        assert all(c.describe() in flat for c in spec.checks)
    assert "poisson=-0.3" in flat and "episode_cycles=8" in flat


def test_python_dash_m_and_help():
    proc = subprocess.run([sys.executable, "-m", "beamloco", "list"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert all(name in proc.stdout for name in MODES)
    proc = subprocess.run([sys.executable, "-m", "beamloco", "--help"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and "reproduce" in proc.stdout


def test_console_script_is_installed():
    exe = shutil.which("beamloco", path=str(pathlib.Path(sys.executable).parent))
    if exe is None:
        pytest.skip("package not installed with its console script in this interpreter's bin/")
    proc = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and beamloco.__version__ in proc.stdout


# ---------------------------------------------------------------------------------------------- input parsing
@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("20", 20),
        ("-0.3", -0.3),
        ("1e7", 1e7),
        ("pi/2", math.pi / 2),
        ("none", None),
        ("True", True),
        ("false", False),
        ("pitch,yaw", ("pitch", "yaw")),
        ("0.1,0.2", (0.1, 0.2)),
        ("Newton", "Newton"),
    ],
)
def test_parse_value(text, value):
    assert cli.parse_value(text) == value
    assert type(cli.parse_value(text)) is type(value)


def test_mode_names_are_case_insensitive_and_accept_gym_ids():
    for name, spec in MODES.items():
        assert cli.resolve_mode(name.lower()) == name
        assert cli.resolve_mode(spec.env_id) == name


# ----------------------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "argv",
    [
        ["run", "NoSuchMode"],
        ["reproduce", "--modes", "Crawl", "NoSuchMode", "--no-video"],
        ["run", "Crawl", "--set", "no_such_key=1"],
        ["reproduce", "--modes", "Crawl", "--no-video", "--set", "no_such_key=1"],
        ["run", "Slither", "--set", "poisson=0.7"],
        ["run", "Crawl", "--set", "poisson=0.1"],
        ["run", "Crawl", "--set", "n_segments=many"],
        ["run", "Crawl", "--set", "poisson"],
        ["run", "Crawl", "--width", "33"],
        ["run", "Crawl", "--cycles", "-1"],
        ["frobnicate"],
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(argv, capsys, tmp_path):
    if argv[0] == "reproduce":
        argv = [*argv, "--out", str(tmp_path / "out")]
    t0 = time.perf_counter()
    assert cli.main(argv) == 2
    assert time.perf_counter() - t0 < 5.0, "bad input must be rejected before anything runs"
    line = _one_line_error(capsys)
    if "poisson=0.7" in argv:
        assert "poisson" in line and "0.5" in line
    if "poisson=0.1" in argv:  # Crawl has body contact: Poisson's ratio does not act there
        assert "poisson=0.1 does not apply to mode 'Crawl'" in line and "Slither" in line
    if any("no_such_key" in a for a in argv):
        assert "no_such_key" in line
    if "NoSuchMode" in argv:
        assert "NoSuchMode" in line and "Crawl" in line
    assert not (tmp_path / "out").exists()


def test_bad_input_exit_code_from_a_shell():
    proc = subprocess.run(
        [sys.executable, "-m", "beamloco", "run", "Crawl", "--set", "poisson=0.7"],
        capture_output=True, text=True, timeout=120,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0 and proc.stderr.startswith("beamloco: error:")


# ------------------------------------------------------------------------------------------------------- run
def test_run_prints_the_measurements(capsys):
    code = cli.main(["run", "Crawl", "--cycles", "2"])
    out = capsys.readouterr().out
    assert code in (0, 1)
    for word in ("displacement", "efficiency eta", "height", "real time", "--all-metrics"):
        assert word in out, word
    assert "heading change" not in out and "short run" not in out  # Crawl has no yaw joint; 2 = settling + 1
    assert out.strip().splitlines()[-1] == ("PASS" if code == 0 else "FAIL")


def _label(name: str) -> str:
    return report.METRIC_LABELS[name][0]


@pytest.mark.parametrize(("mode", "shown", "hidden"), [
    ("Wheel", ["displacement", "max_clearance"], ["takeoff_vx", "turn_radius", "heading_change", "flip"]),
    ("WallClimb", ["climb", "rise"], ["heading_change", "steady_turn_rate", "speed_heading", "displacement"]),
    ("Swim", ["displacement", "heading_change"], ["max_clearance", "max_penetration", "takeoff_vx"]),
    ("Hop", ["takeoff_vx", "takeoff_vz", "airborne_time", "max_clearance"], ["turn_radius", "heading_change"]),
    ("SlitherTurn", ["turn_radius", "steady_turn_rate", "speed_heading"], ["takeoff_vx", "climb"]),
])
def test_run_shows_the_metrics_that_apply_and_the_others_on_request(mode, shown, hidden, capsys):
    """A short real run of each: what ``run`` prints is the mode's shown set; ``--all-metrics`` adds the rest."""
    assert cli.main(["run", mode, "--cycles", "0.1", "--no-progress"]) in (0, 1)
    out = capsys.readouterr().out
    for name in shown:
        assert _label(name) in out, name
    for name in hidden:
        assert _label(name) not in out, name
    assert "--all-metrics" in out
    assert cli.main(["run", mode, "--cycles", "0.1", "--no-progress", "--all-metrics"]) in (0, 1)
    out = capsys.readouterr().out
    assert all(_label(name) in out for name in shown + hidden)
    assert out.index(_label(shown[0])) < out.index("other metrics") < out.index(_label(hidden[0]))


def test_a_short_run_measures_its_last_cycle_says_so_and_passes_a_beam_that_crawled(capsys):
    """Crawl for 2 s is one cycle, under settling (1) plus one steady cycle: the steady state is measured over that
    cycle (it crawls 0.14 m in it), the output says so, and the verdict is PASS, not "displacement 0 m"."""
    assert cli.main(["run", "Crawl", "--seconds", "2", "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "note: short run (1 cycle < settle_cycles + 1 = 2): steady state over its last cycle, cycles 0-1" in out
    assert re.search(r"steady cycles measured \(after settling\) +1\n", out)
    displacement = float(re.search(r"displacement \(steady state, \+x\) +([-0-9.e]+) m", out).group(1))
    assert displacement > 0.05
    assert out.strip().splitlines()[-1] == "PASS" and "FAIL" not in out


def test_reproduce_a_short_run_is_judged_on_its_last_cycle_and_says_so(tmp_path, capsys):
    out = tmp_path / "results"
    assert cli.main(["reproduce", "--modes", "Crawl", "--seconds", "2", "--no-video", "--out", str(out),
                     "--no-progress"]) == 0
    (entry,) = json.loads((out / "results.json").read_text())["modes"]
    assert entry["passed"] and entry["metrics"]["steady_cycles"] == pytest.approx(1.0)
    assert entry["metrics"]["displacement"] > 0.05 and "short run" in entry["note"]
    assert "short run" in capsys.readouterr().out  # the log's summary line
    row = next(line for line in (out / "REPORT.md").read_text().splitlines() if line.startswith("- **Crawl**"))
    assert "short run" in row


def test_a_run_long_enough_has_no_note_and_settles_as_the_spec_says():
    spec = MODES["Crawl"]
    assert spec.settle_for(8.0) == spec.settle_for(2.0) == spec.settle_cycles == 1.0
    assert spec.settle_for(1.5) == 0.5 and spec.settle_for(1.0) == 0.0 and spec.settle_for(0.5) == 0.0
    assert report.short_run_note(spec, {"cycles": 2.0, "steady_cycles": 1.0}) is None
    assert "under one gait cycle" in report.short_run_note(spec, {"cycles": 0.5, "steady_cycles": 0.5})
    turn_over = MODES["TurnOverLeft"]  # no settling, one cycle an episode: a part cycle is still said to be one
    assert report.short_run_note(turn_over, {"cycles": 1.0, "steady_cycles": 1.0}) is None
    assert "only indicative" in report.short_run_note(turn_over, {"cycles": 0.5, "steady_cycles": 0.5})
    assert report.short_run_note(spec, {"cycles": 0.5, "steady_cycles": 0.0}) is None  # cut short by a warning


def test_run_applies_overrides(capsys):
    assert cli.main(["run", "Crawl", "--seconds", "1", "--set", "n_segments=10", "tail_friction=0.4"]) in (0, 1)
    out = capsys.readouterr().out
    assert "n_segments=10" in out and "tail_friction=0.4" in out and "= 1.00 s simulated" in out


# ------------------------------------------------------------------------------------------------- reproduce
def test_reproduce_crawl_without_video_is_fast_and_complete(tmp_path):
    out = tmp_path / "results"
    t0 = time.perf_counter()
    code = cli.main(["reproduce", "--modes", "Crawl", "--no-video", "--out", str(out), "--no-progress"])
    elapsed = time.perf_counter() - t0
    assert elapsed < 60.0, f"reproduce --modes Crawl --no-video took {elapsed:.1f} s"
    doc = json.loads((out / "results.json").read_text())
    (entry,) = doc["modes"]
    assert entry["id"] == "beamloco/Crawl-v0" and entry["figure"] == MODES["Crawl"].figure
    assert entry["video"] is None and not list(out.glob("*.mp4")) and not (out / "contact_sheet.png").exists()
    assert {c["metric"] for c in entry["checks"]} == {c.metric for c in MODES["Crawl"].checks}
    for c in entry["checks"]:
        assert set(c) >= {"metric", "expected", "measured", "pass"}
    assert entry["sim_seconds"] == pytest.approx(MODES["Crawl"].episode_seconds, rel=1e-6)
    assert entry["real_time_factor"] > 0 and entry["wall_seconds"] > 0
    assert entry["settings"]["episode_cycles"] == MODES["Crawl"].episode_cycles
    assert code == (0 if doc["passed"] else 1) and doc["passed"] == entry["passed"]
    text = (out / "REPORT.md").read_text()
    header = ("| Mode | Figure | Paper's result | Qualitative checks, measured | Pass/fail | Paper's figures, measured "
              "| Real-time factor | Error vs converged | Video |")
    assert header in text
    row = next(line for line in text.splitlines() if line.startswith("| Crawl |"))
    assert ("pass" if entry["passed"] else "FAIL") in row and "Fig 1" in row
    # the shipped converged rung of Crawl (assets/convergence.json) beside the run: its error and both speeds
    conv = entry["convergence"]
    assert conv["metric"] == "efficiency" and conv["stale"] is None and 0.0 <= conv["error"] < 1.0
    assert f"| {report.convergence_cell(entry)} |" in row and f"| {report.rtf_cell(entry)} |" in row
    assert report.convergence_cell(entry).startswith("efficiency ") and " / " in report.rtf_cell(entry)


def _fake_runner(failing: str):
    """A stand-in for run_paper_gait: instant, ``failing`` raises, every other mode passes its checks."""

    def fake(mode, *, cycles=None, seed=0, on_frame=None, frame_every=1, **overrides):
        spec = MODES[mode]
        if mode == failing:
            raise RuntimeError("simulated crash")
        metrics = {"cycles": cycles}
        for c in spec.checks:
            metrics[c.metric] = (c.value + (1.0 if c.op == ">" else -1.0 if c.op == "<" else 0.0)) * (
                cycles if c.per_cycle else 1.0)
        return RunResult(spec, metrics, 0.5, cycles * spec.period, [], np.zeros((2, 3)))

    return fake


def test_a_paper_figure_not_confirmed_is_shown_with_its_reason_and_never_fails_the_mode(tmp_path, monkeypatch):
    """JumpForward's eta ~ 2 missed, its qualitative outcome met: the mode passes, exit 0, the table shows the
    figure as not confirmed, with the ratio, the reason and a link that resolves, from the report's folder, to the
    docs section of its evidence (tests/test_docs.py checks that the section exists)."""
    spec = MODES["JumpForward"]
    figure = next(c for c in spec.checks if c.figure)

    def fake(mode, *, cycles=None, seed=0, on_frame=None, frame_every=1, **overrides):
        metrics = {c.metric: c.value + (1.0 if c.op == ">" else -1.0 if c.op == "<" else 0.0) for c in spec.checks}
        metrics[figure.metric] = 0.2 * figure.value  # far outside the paper's band
        return RunResult(spec, metrics, 0.5, cycles * spec.period, [], np.zeros((2, 3)))

    monkeypatch.setattr(reproduce, "run_paper_gait", fake)
    out = tmp_path / "results"
    assert cli.main(["reproduce", "--modes", "JumpForward", "--no-video", "--out", str(out), "--cycles", "1"]) == 0
    doc = json.loads((out / "results.json").read_text())
    (entry,) = doc["modes"]
    (c,) = [c for c in entry["checks"] if c["figure"]]
    assert entry["passed"] and c["verdict"] == "not confirmed" and c["ratio"] == pytest.approx(0.2)
    assert doc["n_figures"] == 1 and doc["n_confirmed"] == 0
    row = next(line for line in (out / "REPORT.md").read_text().splitlines() if line.startswith("| JumpForward |"))
    assert "**not confirmed**" in row and figure.reason in row and "0.20x" in row and "| pass |" in row
    link = re.search(r"\[measurement\]\(([^)]*)\)", row).group(1)
    path, _, anchor = link.partition("#")
    page, _, section = figure.evidence.partition(";")[0].strip().partition("#")
    assert (out / path).resolve() == (ROOT / page).resolve() and anchor == section


def test_every_paper_figure_says_why_where_it_may_not_be_confirmed():
    """A figure check carries the paper's words, a one-line reason and evidence that names a docs section (whose
    page and heading tests/test_docs.py checks); a qualitative check carries none (the kinds are not mixed)."""
    figures = [(spec.name, c) for spec in MODES.values() for c in spec.checks if c.figure]
    assert {n for n, _ in figures} >= {"JumpForward", "Slither", "Crawl"}
    for name, c in figures:
        assert c.paper and c.reason and "\n" not in c.reason, name
        where = c.evidence.partition(";")[0].strip()
        assert where.startswith("docs/") and ".md#" in where, (name, where)
    with pytest.raises(ValueError, match="only for a paper figure"):
        Check("efficiency", ">", 0.0, reason="x")
    with pytest.raises(ValueError, match="unknown check operator"):
        Check("efficiency", ">=", 0.0)


def test_a_failing_mode_is_reported_and_never_hides_the_others(tmp_path, monkeypatch, capsys):
    failing = next(iter(MODES))
    monkeypatch.setattr(reproduce, "run_paper_gait", _fake_runner(failing))
    out = tmp_path / "results"
    code = cli.main(["reproduce", "--jobs", "1", "--no-video", "--out", str(out), "--cycles", "2"])
    assert code == 1
    doc = json.loads((out / "results.json").read_text())
    assert [e["name"] for e in doc["modes"]] == list(MODES)
    by_name = {e["name"]: e for e in doc["modes"]}
    assert not by_name[failing]["passed"] and "simulated crash" in by_name[failing]["error"]
    assert all(e["passed"] for n, e in by_name.items() if n != failing)
    text = (out / "REPORT.md").read_text()
    for name in MODES:
        assert any(line.startswith(f"| {name} |") for line in text.splitlines())
    assert "simulated crash" in text and "**FAIL**" in text
    assert "simulated crash" in capsys.readouterr().err  # the traceback is shown


def test_reproduce_exit_code_0_when_everything_passes(tmp_path, monkeypatch):
    monkeypatch.setattr(reproduce, "run_paper_gait", _fake_runner(failing=""))
    assert cli.main(["reproduce", "--jobs", "1", "--no-video", "--out", str(tmp_path), "--no-progress"]) == 0
    assert json.loads((tmp_path / "results.json").read_text())["n_passed"] == len(MODES)


def test_readme_block_is_rewritten_from_results_and_rejudged(tmp_path, monkeypatch):
    """``beamloco readme``: the marked block of a file is replaced by the results' table, naming the versions; the
    rest of the file is untouched; ``--rejudge`` says so in the header."""
    monkeypatch.setattr(reproduce, "run_paper_gait", _fake_runner(failing=""))
    out = tmp_path / "results"
    assert cli.main(["reproduce", "--no-video", "--out", str(out), "--no-progress", "--modes", "Crawl"]) == 0
    page = tmp_path / "page.md"
    page.write_text(f"intro\n{report.START}\nold table\n{report.END}\noutro\n")
    assert report.update_readme(str(out), [str(page)], frames=0, again=True) == ["page.md"]
    text = page.read_text()
    assert text.startswith("intro\n") and text.endswith("outro\n") and "old table" not in text
    assert "| Crawl |" in text and "judged again" in text and "MuJoCo" in text


def test_makefile_and_ci_use_the_two_commands():
    makefile = (REPO / "Makefile").read_text()
    assert "reproduce:" in makefile and "test:" in makefile
    assert "python3 -m venv" in makefile or "-m venv" in makefile
    assert "beamloco reproduce" in makefile and "pytest" in makefile
