"""The studies package: its registry, ``beamloco study`` (--list, each study's --help), the harness's command line
and report (parts, wall-time line, JSON beside, versions) on real runs of the cheap studies."""

from __future__ import annotations

import importlib
import json
import pathlib
import subprocess
import sys

import pytest

from beamloco import studies
from beamloco.cli import main as cli_main
from beamloco.studies import crawl_period, harness, mujoco_versions, slither_reference

STUDIES_DIR = pathlib.Path(studies.__file__).parent


def test_every_study_module_is_registered_under_its_name() -> None:
    declared = {}
    for path in sorted(STUDIES_DIR.glob("*.py")):
        module = importlib.import_module(f"beamloco.studies.{path.stem}")
        if isinstance(getattr(module, "STUDY", None), harness.Study):
            declared[module.STUDY.name] = path.stem
    assert declared == studies.STUDIES


def test_list_names_every_study_with_what_it_measures(capsys) -> None:
    assert cli_main(["study", "--list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == list(studies.STUDIES)
    for line, name in zip(lines, studies.STUDIES):
        assert line.split(maxsplit=1)[1] == studies.get(name).measures


@pytest.mark.parametrize("name", list(studies.STUDIES))
def test_help_says_what_a_study_measures_and_writes(name: str, capsys) -> None:
    study = studies.get(name)
    assert cli_main(["study", name, "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())  # argparse wraps the description
    assert " ".join(study.measures.split()) in text and " ".join(study.writes.split()) in text
    assert f"beamloco study {name}" in text


def test_unknown_study_and_bad_option_are_usage_errors(capsys) -> None:
    assert cli_main(["study", "no-such-study"]) == 2
    assert "unknown study 'no-such-study'" in capsys.readouterr().err
    assert cli_main(["study", "crawl-period", "--no-such-option"]) == 2
    assert cli_main(["study", "wheeling", "--part", "no-such-part"]) == 2


def test_python_m_beamloco_studies_lists_them() -> None:
    out = subprocess.run([sys.executable, "-m", "beamloco.studies", "--list"], capture_output=True, text=True,
                         check=True).stdout
    assert out.split()[0] == next(iter(studies.STUDIES))


def test_slither_reference_report_and_json(tmp_path) -> None:
    """The reference slithers with the wave at nu < 0 and against it at nu > 0, slower than Eq (1) claims at
    nu = -0.3; the Markdown rows and the JSON records are the same measurements."""
    out = tmp_path / "ref.md"
    text = slither_reference.STUDY.run(["--out", str(out)])
    data = json.loads(out.with_suffix(".json").read_text())
    records = data["reference"]
    assert len(records) == 9 and data["versions"]["mujoco"]
    for r in records:
        if r["poisson"] < 0:
            assert r["V_heading_over_c"] > 0 and 0 < r["V_heading_over_c"] / r["eq_over_c"] < 1
        elif r["poisson"] > 0:
            assert r["V_heading_over_c"] < 0
        row = f"| {r['amplitude']:g} | {r['poisson']:+g} | {r['V_heading_over_c']:+.4f} |"
        assert row in text
    lines = out.read_text().splitlines()
    assert lines[-3].startswith("Wall time ") and "`beamloco study slither-reference --out " in lines[-3]
    assert lines[-1].startswith("Versions: beamloco ")


def test_crawl_period_parts_and_options(tmp_path) -> None:
    """Crawl crawls toward its high-friction head at P = 2 s; the study's own options pick the cases."""
    out = tmp_path / "crawl.md"
    text = crawl_period.STUDY.run(["--cycles", "2", "--periods", "2", "--damping", "0.01", "--out", str(out)])
    (r,) = json.loads(out.with_suffix(".json").read_text())["sweep"]
    assert (r["period"], r["damping_time"]) == (2.0, 0.01) and not r["warnings"]
    assert r["displacement"] > 0 and r["eta"] > 0.1
    assert f"| 0.01 | 2 | {r['eta']:+.3f} | - |" in text and "2 periods per run" in text


def test_mujoco_versions_table_from_two_runs(tmp_path) -> None:
    """The lock-against-newest table (make versions) from two reproduce runs' results.json: here the same run twice,
    so no metric changes and no verdict differs."""
    assert cli_main(["reproduce", "--no-video", "--no-progress", "--modes", "Hop", "--out", str(tmp_path / "a")]) == 0
    out = tmp_path / "versions.md"
    mujoco_versions.STUDY.run(["--lock-results", str(tmp_path / "a"), "--latest-results", str(tmp_path / "a"),
                               "--out", str(out)])
    text = out.read_text()
    assert "- Verdicts that differ: 0." in text and "| Hop | " in text and "+0.00 %" in text
    pairs = json.loads(out.with_suffix(".json").read_text())["checked_metrics"]
    assert pairs and all(p["lock"] == p["newest"] and p["verdict_lock"] == p["verdict_newest"] for p in pairs)


def test_harness_runs_the_chosen_parts_in_order(tmp_path) -> None:
    """``--part`` picks parts (repeatable, several at once); each part's records go under its name."""
    study = harness.Study(
        name="squares",
        measures="Squares of integers.",
        writes="a test report",
        out=str(tmp_path / "sq.md"),
        title=lambda args: ["# Squares", ""],
        parts={
            "small": lambda args: harness.Table(head=["| n | n^2 |", "|---|---|"], cases=[1, 2], run=lambda n: n * n,
                                                row=lambda n, r: f"| {n} | {r} |"),
            "large": lambda args: harness.Table(head=["| n | n^2 |", "|---|---|"], cases=[10], run=lambda n: n * n,
                                                row=lambda n, r: f"| {n} | {r} |"),
        },
        default_parts=("small",),
    )
    text = study.run([])
    assert "| 2 | 4 |" in text and "| 10 |" not in text
    text = study.run(["--part", "large", "small"])
    assert text.index("| 10 | 100 |") < text.index("| 1 | 1 |")
    data = json.loads((tmp_path / "sq.json").read_text())
    assert data["large"] == [{"case": 10, "value": 100}] and [r["value"] for r in data["small"]] == [1, 4]


def test_step_profile_accounts_for_every_dof_and_times_the_step(tmp_path) -> None:
    from beamloco.studies import step_profile

    r = step_profile.profile("Slither", {}, 0.25)
    assert sum(r["dofs"].values()) == r["nv"] and r["dofs"]["root"] == 6 and r["dofs"]["foot"] == 20
    assert r["physics_steps"] == round(0.25 * 4.0 / 0.001) and r["us_per_step"] > 0
    assert 0 < r["constraint_share"] < 1 and 0 <= r["collision_share"] < 1 and 0 < r["mujoco_share"] <= 1.01
    assert r["contacts"] > 0 and r["constraint_rows"] >= r["contacts"] and r["solver_iterations"] >= 1
    cg = step_profile.profile("Crawl", {"solver": "CG"}, 0.25)
    assert cg["solver"] == "CG"
    with pytest.raises(ValueError, match="solver"):
        step_profile.profile("Crawl", {"solver": "Jacobi"}, 0.25)
    text = studies.get("step-profile").run(["--part", "profile", "--modes", "Crawl", "--cycles", "0.25",
                                             "--set", "solver_iterations=10", "--out", str(tmp_path / "p.md")])
    assert "| Crawl | N = 20, dt = 1 ms, NEWTON (cap 10) |" in text and "`solver_iterations=10`" in text


def test_step_profile_tried_gives_the_error_against_the_stored_rung() -> None:
    from beamloco import convergence
    from beamloco.studies import step_profile

    r = step_profile.tried("TurnOverLeft", {"solver_iterations": 10})
    stored = convergence.load()["TurnOverLeft"]["metrics"]["flip"]
    assert r["converged"] == stored and r["error"] == pytest.approx(abs(r["value"] - stored) / abs(stored))
