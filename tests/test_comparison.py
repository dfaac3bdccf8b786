"""Fig 11b measured: the beam's size and deformation level, each kind of mode's movement efficiency, the table and
the plot that ``reproduce`` writes."""

from __future__ import annotations

import math
import warnings

import imageio.v3 as iio
import numpy as np
import pytest

from beamloco import comparison
from beamloco import BeamEnv
from beamloco.envs.modes import MODES
from beamloco.envs.runner import body_size, run_paper_gait, run_policy


def test_a_straight_beam_is_its_length_and_a_ring_its_diameter():
    env = BeamEnv("Crawl")
    env.reset(seed=0)
    spec = env.mode
    # segment centres span L - ds
    assert body_size(env) == pytest.approx(spec.length * (1 - 1 / spec.n_segments), rel=1e-6)
    env.close()
    env = BeamEnv("RingWheel")
    env.reset(seed=0)
    spec = env.mode
    n = spec.n_segments
    # a regular n-gon of side L / n; the segment centres are its sides' midpoints, on the inscribed circle, and
    # with n even two of them face each other across it
    assert n % 2 == 0
    assert body_size(env) == pytest.approx(spec.length / (n * math.tan(math.pi / n)), rel=1e-4)
    env.close()


def test_an_unactuated_beam_does_not_deform_and_the_crawl_arch_does():
    still = run_policy("Crawl", lambda env: (lambda obs: np.zeros(env.action_space.shape)), cycles=1.0)
    assert still.metrics["deformation_level"] == pytest.approx(1.0, abs=1e-3)
    crawl = run_paper_gait("Crawl", cycles=1.0)
    # the arch's chord is well short of L at full bend (the paper's Fig 1: the beam folds to an arch)
    assert crawl.metrics["deformation_level"] > 1.2


def test_each_kind_of_mode_has_its_moving_distance():
    base = {"climb": 0.2, "path_length": 3.0, "cycles": 10.0, "drift": 0.05}
    eta, how = comparison.movement_efficiency("WallClimb", base)
    assert how == "climb" and eta == pytest.approx(0.2 / MODES["WallClimb"].length)
    eta, how = comparison.movement_efficiency("CurvedTurn", base)
    assert how == "turn" and eta == pytest.approx(3.0 / 10.0 / MODES["CurvedTurn"].length)
    eta, how = comparison.movement_efficiency("Slither", base)
    assert how == "travel" and eta == 0.05


def test_rows_table_and_plot_from_a_results_document(tmp_path):
    doc = {"modes": [
        {"name": "Crawl", "figure": "Fig 1", "metrics": {"deformation_level": 1.5}, "other_metrics": {"drift": 0.14}},
        {"name": "WallClimb", "figure": "Fig 7d", "metrics": {"climb": 0.11, "deformation_level": 1.1},
         "other_metrics": {}},
        {"name": "Gone", "figure": "Fig 99", "metrics": {"drift": 1.0}, "other_metrics": {}},  # no longer registered
        {"name": "Slither", "figure": "Fig 2 / Fig 6b", "metrics": {}, "other_metrics": {}},  # it failed to run
    ]}
    rows = comparison.efficiency_rows(doc)
    assert [r["name"] for r in rows] == ["Crawl", "WallClimb"]
    table = comparison.efficiency_table(rows)
    assert table.index("| Crawl |") < table.index("| WallClimb |")  # most efficient first
    assert "| 1.50 |" in table and "rise per cycle / L" in table
    path = comparison.efficiency_plot(rows, tmp_path / "fig11b.png", "test")
    image = iio.imread(path)
    assert image.shape[0] > 300 and image.std() > 5  # drawn, not blank


def test_readme_writes_the_docs_fig11b_block_and_image(tmp_path):
    from beamloco import report

    root = tmp_path / "repo"
    (root / "docs").mkdir(parents=True)
    page = root / report.FIG11B_PAGE
    page.write_text(f"# page\n\n{report.FIG11B_START}\nold\n{report.FIG11B_END}\n\nafter\n")
    doc = {"command": ["beamloco", "reproduce"], "generated": "2026-12-22T00:00:00+00:00", "mujoco": "4.1.0",
           "modes": [{"name": "Crawl", "figure": "Fig 1", "metrics": {"deformation_level": 1.5},
                      "other_metrics": {"drift": 0.14}}]}
    assert not report.update_fig11b({**doc, "modes": []}, root)  # nothing measured: nothing written
    assert report.update_fig11b(doc, root)
    text = page.read_text()
    assert "old" not in text and "| Crawl | Fig 1 | 0.140 |" in text and text.endswith("after\n")
    assert iio.imread(root / "docs" / "assets" / "fig11b.png").std() > 5


def test_coinciding_points_share_a_label_and_tiny_efficiencies_sit_on_the_axis(tmp_path):
    rows = [dict(name=n, figure="Sec 4", efficiency=e, deformation_level=d, how="travel")
            for n, e, d in (("Squirm", 0.159, 1.003), ("SquirmCrevice", 0.160, 1.004), ("Rise", 0.52, 2.57),
                            ("RiseObstacle", 1e-5, 2.58))]
    groups = [[r["name"] for r in g] for g in comparison._clusters(rows)]
    assert ["Squirm", "SquirmCrevice"] in groups and ["Rise"] in groups and ["RiseObstacle"] in groups
    comparison.efficiency_plot(rows, tmp_path / "f.png", "t")  # the 1e-5 point drawn on the axis, not off it
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # only points on the axis: no empty legend asked for
        comparison.efficiency_plot(rows[-1:], tmp_path / "g.png", "t")
