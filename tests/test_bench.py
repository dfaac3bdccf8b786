"""The speed-error and overhead studies on tiny settings: ladder construction, measurement, analysis, writing, the
command line (``beamloco study speed-error`` and its old name ``beamloco bench``)."""

from __future__ import annotations

import json
import math

import pytest

from beamloco.studies import bench_modes, overhead
from beamloco.studies import speed_error as se
from beamloco.envs.modes import MODES


@pytest.mark.parametrize("name", list(MODES))
def test_ladder_holds_control_period_and_includes_default(name: str) -> None:
    spec = MODES[name]
    settings = se.ladder(name)
    assert any(s.is_default(spec) for s in settings)
    for s in settings:
        if not s.extra and s.timestep <= spec.control_dt:
            assert s.timestep * s.frame_skip == pytest.approx(spec.control_dt, rel=0.3)
        assert s.n_segments / s.timestep <= se.MAX_RELATIVE_COST * spec.n_segments / spec.timestep * (1 + 1e-9)


def test_analysis_picks_cheapest_within_tolerance() -> None:
    settings = [se.Setting(10, 0.002, 10), se.Setting(20, 0.002, 10), se.Setting(40, 0.001, 20)]
    rows = [
        {"label": "a", "value": 0.8, "real_time_factor": 50.0, "warnings": []},  # 20 % off: excluded
        {"label": "b", "value": 0.97, "real_time_factor": 10.0, "warnings": []},  # 3 % off: the cheapest converged
        {"label": "c", "value": 1.0, "real_time_factor": 2.0, "warnings": []},  # finest
    ]
    res = se.analyse("Slither", rows, settings)
    assert res["finest"] == "c" and res["recommended"] == "b"
    assert rows[1]["error_finest"] == pytest.approx(0.03)
    assert math.isfinite(rows[0]["error_formula"])  # Slither has a paper formula


def test_reference_setting_is_the_finest_solved_to_convergence() -> None:
    """Slither caps CG at 20 iterations: its errors are measured against the finest grid setting solved by Newton."""
    settings = se.ladder("Slither")
    ref = [s for s in settings if s.reference]
    assert len(ref) == 1 and dict(ref[0].extra) == dict(bench_modes.bench_mode("Slither").reference)
    grid = [s for s in settings if not s.extra]
    assert (ref[0].n_segments, ref[0].timestep) == max((s.n_segments, -s.timestep) for s in grid)[:1] + (
        min(s.timestep for s in grid if s.n_segments == ref[0].n_segments),)
    rows = [{"label": s.label, "value": 1.0, "real_time_factor": 1.0, "warnings": []} for s in settings]
    rows[settings.index(ref[0])]["value"] = 1.1
    res = se.analyse("Slither", rows, settings)
    assert res["finest"] == ref[0].label
    assert rows[0]["error_finest"] == pytest.approx(0.1 / 1.1)


def test_speed_error_end_to_end(tmp_path) -> None:
    res = se.speed_error(["Crawl"], segments=(10,), timesteps=(0.0005, 0.001), variants=False, cycles=1.5,
                            progress=False)
    paths = se.write_speed_error(res, tmp_path, plot=False)
    data = json.loads(paths["json"].read_text())
    crawl = data["modes"]["Crawl"]
    assert sum(r["recommended"] for r in crawl["rows"]) == 1
    assert sum(r["default"] for r in crawl["rows"]) == 1  # the default is always measured
    assert all(r["value"] is not None for r in crawl["rows"])
    text = paths["md"].read_text()
    assert "## Crawl" in text and "**default**" in text and "**recommended**" in text


def test_study_writes_results(tmp_path) -> None:
    se.STUDY.run(["--modes", "Crawl", "--segments", "10", "--timesteps-ms", "4", "--no-variants", "--cycles", "1.5",
                  "--no-plot", "--out", str(tmp_path)])
    data = json.loads((tmp_path / "speed_error.json").read_text())
    assert data["versions"]["mujoco"] and sum(r["default"] for r in data["modes"]["Crawl"]["rows"]) == 1
    assert "Wall time" in (tmp_path / "speed_error.md").read_text()


@pytest.mark.parametrize("command", [["study", "speed-error"], ["bench", "speed-error"], ["bench"]])
def test_beamloco_study_console_command(tmp_path, command) -> None:
    """``beamloco study speed-error ...`` (the main CLI) runs the study; ``beamloco bench [speed-error] ...``, its
    old name, too."""
    from beamloco.cli import main as cli_main

    rc = cli_main([*command, "--modes", "Crawl", "--segments", "10", "--timesteps-ms", "4", "--no-variants",
                   "--cycles", "1.5", "--no-plot", "--out", str(tmp_path)])
    assert rc == 0 and "## Crawl" in (tmp_path / "speed_error.md").read_text()


def test_env_overhead_and_batch_on_tiny_runs() -> None:
    r = overhead.env_overhead("Crawl", steps=20, repeats=1)
    assert 0.1 < r["ratio"] <= 1.5 and r["raw_us_per_step"] > 0
    b = overhead.batch_speedup("Slither", ({"poisson": -0.3}, {"poisson": 0.3}), cycles=0.05, nthread=2, repeats=1)
    assert b["bit_identical"], b["max_abs_diff_qpos_vs_sequential"]
    assert b["env_refined_steps"] == 0


def test_batch_says_when_the_env_refined_its_step() -> None:
    """WallClimb's start (the upright beam settling between its walls) makes the env refine its step (fast motion),
    which one Batch.step cannot do per simulation: the trajectories then differ and the result says why, instead of
    a bare "not identical"."""
    b = overhead.batch_speedup("WallClimb", ({}, {}), cycles=0.1, nthread=2, repeats=1)
    assert b["env_refined_steps"] > 0 and not b["bit_identical"]
    assert "the env refined" in overhead.batch_identity(b)


def test_unknown_mode_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown mode"):
        se.speed_error(["NoSuchMode"], progress=False)


def test_jump_is_measured_on_its_first_apex_from_rest() -> None:
    """The impulsive modes' key metric is the event that converges (the first jump's apex from rest), not the
    multi-cycle landings.  JumpBackward's apex converges in N at about first order (at dt = 0.5 ms the step from
    N = 40 to 80 is under 0.6 of the step from 20 to 40: 1.25 / 0.94 / 0.80 m) and its default (N = 80, dt = 1 ms:
    0.87 m) is within 8 % of the ladder's finest (N = 80, dt = 0.25 ms: 0.85 m).  (At dt = 1 ms the coarse N
    take off refined on the segments' turn rate: 1.13 / 0.97 / 0.87 m, a ratio of 0.63.)"""
    bm = bench_modes.bench_mode("JumpBackward")
    assert bm.metric == "max_clearance" and bench_modes.run_cycles("JumpBackward") == 1.0
    spec = MODES["JumpBackward"]
    assert (spec.n_segments, spec.timestep) == (80, 0.001)
    apex = {n: se.measure("JumpBackward", se.Setting(n, 0.0005, 20))["value"] for n in (20, 40, 80)}
    assert abs(apex[80] - apex[40]) < 0.6 * abs(apex[40] - apex[20])
    default = se.measure("JumpBackward", se.Setting(80, 0.001, 10))["value"]
    finest = se.measure("JumpBackward", se.Setting(80, 0.00025, 40))["value"]
    assert 0.6 < finest < 1.2 and default == pytest.approx(finest, rel=0.08)
