"""Learning on beamloco: training settings, the shared measurement of every gait, and the learning code on a tiny
setting (:mod:`beamloco.studies.learning` behind scripts/train.py with PPO and SAC and scripts/optimize_gait.py with
CMA-ES; the studies that read their records) so that they cannot rot."""

from __future__ import annotations

import json
import pathlib

import numpy as np
import pytest

from beamloco import rl
from beamloco.envs.modes import MODES, make_spec
from beamloco.envs.runner import run_paper_gait
from beamloco.studies import evaluate_policy, gait_resolution, learning, rl_table


# ------------------------------------------------------------------------------------------------ settings
@pytest.mark.parametrize("mode, word", [("SandSwim", "'SandSwim': no settings known"), ("Nope", "'Nope'")])
def test_training_settings_refuse_named(mode: str, word: str) -> None:
    with pytest.raises(ValueError, match=word):
        rl.training_settings(mode)


# ----------------------------------------------------------------------------------------------- measurement
def test_evaluate_is_the_paper_gait_measurement() -> None:
    """The same loop as the reproduce run: the paper gait's record equals run_paper_gait's metrics."""
    rec = rl.evaluate("Crawl", cycles=2)
    ref = run_paper_gait("Crawl", cycles=2).metrics
    assert rec["efficiency"] == ref["efficiency"] and rec["speed"] == ref["speed"]
    assert rec["efficiency"] > 0.1 and not rec["warnings"]
    # the return is the env reward summed: forward speed (m/s) per step, less the small control cost
    assert rec["reward"] == pytest.approx(ref["total_displacement"] / MODES["Crawl"].control_dt, rel=0.05)
    assert rl.episode_steps("Crawl") == round(MODES["Crawl"].episode_seconds / MODES["Crawl"].control_dt)


def test_zero_gait_action_is_the_paper_gait() -> None:
    """In action_mode="gait" the zero action plays the paper pattern (evaluated at the step's start instead of its
    middle: within 2 %)."""
    paper = rl.evaluate("Crawl", cycles=3)
    zero = rl.evaluate("Crawl", rl.constant_action([0.0, 0.0, 0.0]), action_mode="gait", cycles=3)
    assert zero["efficiency"] == pytest.approx(paper["efficiency"], rel=0.02)
    bigger = rl.evaluate("Crawl", rl.constant_action([0.5, 0.0, 0.0]), action_mode="gait", cycles=3)
    assert bigger["action_mean"] == [0.5, 0.0, 0.0] and bigger["action_std"] == [0.0, 0.0, 0.0]
    assert bigger["efficiency"] > 1.3 * zero["efficiency"]  # 1.5 x the strain: it crawls farther per cycle


def test_crawl_rate_action_plays_the_gait_at_a_shorter_period() -> None:
    """The gait's rate action at +1 plays the paper gait at twice its frequency: the same crawl as the mode with half
    its period (P = 1 s), per gait cycle played (to the phase's rounding), and so twice as far per period of the
    mode's own P = 2 s.  Crawling is dynamic (docs: crawling, efficiency against the period), so the efficiency per
    gait cycle does move with the rate."""
    fast = rl.evaluate("Crawl", rl.constant_action([0.0, 1.0, 0.0]), action_mode="gait", cycles=4)
    half_period = rl.evaluate("Crawl", rl.constant_action([0.0, 0.0, 0.0]), action_mode="gait", cycles=8,
                              period=0.5 * MODES["Crawl"].period)
    assert fast["gait_cycles"] == pytest.approx(half_period["gait_cycles"]) == pytest.approx(8.0)
    assert fast["eta_per_gait_cycle"] == pytest.approx(half_period["eta_per_gait_cycle"], rel=1e-4)
    assert fast["eta_forward"] == pytest.approx(2 * fast["eta_per_gait_cycle"], rel=1e-9)
    paper = rl.evaluate("Crawl", rl.constant_action([0.0, 0.0, 0.0]), action_mode="gait", cycles=4)
    assert paper["eta_per_gait_cycle"] == pytest.approx(paper["eta_forward"], rel=1e-9)


def test_constant_action_shape_is_checked() -> None:
    with pytest.raises(ValueError, match=r"shape \(2,\), expected \(3,\)"):
        rl.evaluate("Crawl", rl.constant_action([0.0, 0.0]), action_mode="gait", cycles=1)


def test_gait_peak_strain_and_description() -> None:
    paper = rl.gait_peak_strain("Crawl", [0.0, 0.0, 0.0])
    assert 0.0 < paper < 0.5
    assert rl.gait_peak_strain("Crawl", [1.0, 0.0, 0.0]) == pytest.approx(2.0 * paper, rel=1e-9)
    assert rl.gait_peak_strain("Slither", [1.0, 0.0, 0.0]) <= 1.0 + 1e-12  # clipped at the material's limit
    d = rl.describe_gait([0.5, 1.0, -0.4], period=2.0)
    assert d == {"amplitude_scale": 1.5, "gait_period": 1.0, "bias": -0.2}


# ------------------------------------------------------------------------------------ learning, tiny runs
def test_train_ppo_tiny(tmp_path: pathlib.Path) -> None:
    pytest.importorskip("stable_baselines3")
    out = tmp_path / "ppo"
    learning.train(learning.TrainConfig("Crawl", steps=256, envs=2, eval_every=128, eval_cycles=2, video_cycles=0.25,
                                        final_seeds=1, out=out))
    rec = json.loads((out / "record.json").read_text())
    assert rec["env_steps"] >= 256 and rec["settings"] == rl.training_settings("Crawl")
    assert [r["env_steps"] for r in rec["history"]] == [128, 256]
    assert rec["paper_gait"]["efficiency"] > 0.1  # measured, not a placeholder
    assert np.isfinite(rec["final"]["efficiency"]) and rec["train_real_time_factor"] > 0
    assert rec["video"]["video_frames"] > 0 and (out / "policy.mp4").stat().st_size > 0
    assert (out / "learning_curve.png").stat().st_size > 0
    assert sorted(p.name for p in (out / "checkpoints").iterdir()) == ["step_128.zip", "step_256.zip"]
    # the saved policy reloads and acts on the env's observation
    from stable_baselines3 import PPO

    model = PPO.load(out / "policy.zip", device="cpu")
    assert model.predict(np.zeros(model.observation_space.shape), deterministic=True)[0].shape == (19,)
    # measured again from the saved policy and its observation statistics: the record's own numbers
    text = evaluate_policy.STUDY.run([str(out), "--seeds", "0", "1", "--update"])
    again = json.loads((out / "record.json").read_text())
    assert again["final"]["eta_forward"] == rec["final"]["eta_forward"]
    assert again["final_other_seeds"][0]["eta_forward"] == rec["final_other_seeds"][0]["eta_forward"]
    assert f"| 0 | {rec['final']['eta_forward']:+.4f} |" in text


def test_train_sac_tiny_in_gait_mode(tmp_path: pathlib.Path) -> None:
    pytest.importorskip("stable_baselines3")
    out = tmp_path / "sac"
    learning.train(learning.TrainConfig("Slither", algo="sac", action_mode="gait", steps=120, envs=1, eval_every=120,
                                        eval_cycles=1, final_seeds=0, video=False, out=out))
    rec = json.loads((out / "record.json").read_text())
    assert rec["algo"] == "sac" and rec["action_mode"] == "gait" and rec["env_steps"] >= 120


def test_train_refuses_a_mode_without_clean_settings() -> None:
    with pytest.raises(ValueError, match="'SandSwim': no settings known"):
        learning.train_settings(learning.TrainConfig("SandSwim", steps=10))
    assert learning.train_settings(learning.TrainConfig("SandSwim", allow_unclean=True, overrides={"period": 4.0})) \
        == {"period": 4.0}  # on the defaults, with the overrides


def test_optimize_gait_tiny(tmp_path: pathlib.Path) -> None:
    pytest.importorskip("cma")
    out = tmp_path / "cma"
    learning.optimize_gait(learning.OptimizeConfig("Crawl", generations=2, popsize=4, cycles=2, workers=2,
                                                   objective="eta_forward", video=False, out=out))
    rec = json.loads((out / "record.json").read_text())
    assert rec["evaluations"] == 8 and len(rec["history"]) == 2
    best = rec["best"]
    assert best["objective"] == max(g["best_objective"] for g in rec["history"])
    # the record is what the gait does: measured again, the same number (deterministic physics)
    again = rl.evaluate("Crawl", rl.constant_action(best["action"]), action_mode="gait", cycles=2,
                        **rl.training_settings("Crawl"))
    assert again["eta_forward"] == best["eta_forward"] == best["objective"]
    # the comparison table: the paper gait's row and the CMA-ES gait's, from the record
    rl_table.STUDY.run(["--dir", str(tmp_path)])
    rows = (tmp_path / "REPORT.md").read_text().splitlines()
    paper_row = next(r for r in rows if "| paper gait" in r)
    cma_row = next(r for r in rows if "| CMA-ES (eta_forward)" in r)
    assert f"{rec['paper_gait']['eta_forward']:+.3f}" in paper_row and f"{best['eta_forward']:+.3f}" in cma_row
    # the same gait at other resolutions: its first rung is the record's own setting, measured again
    gait_resolution.STUDY.run([str(out), "--cycles", "2"])
    resolution = json.loads((out / "resolution.json").read_text())
    assert resolution["versions"]["stable-baselines3"] == rec["versions"]["stable-baselines3"] != "not installed"
    measured = resolution["rungs"]
    assert measured[0]["gait"]["eta_forward"] == best["eta_forward"]
    assert measured[0]["paper_gait"]["eta_forward"] == rec["paper_gait"]["eta_forward"]
    assert len(measured) == 5 and (out / "resolution.md").read_text().count("\n| ") == 6  # header + 5 rungs


def test_resolution_ladder_keeps_the_control_period() -> None:
    settings = rl.training_settings("Crawl")
    rungs = gait_resolution.ladder(settings, "Crawl", segments=True)
    assert [label for label, _ in rungs] == ["as found (N 20, dt 1 ms, contact 2 ms)", "dt 0.5 ms",
                                             "dt 0.5 ms, contact 1 ms", "N 10", "N 40, dt 0.5 ms"]
    for _, overrides in rungs:
        s = make_spec("Crawl", **overrides)  # (valid: the spec refuses a timestep over contact_timeconst / 2)
        assert s.timestep * s.frame_skip == pytest.approx(MODES["Crawl"].control_dt)
    assert len(gait_resolution.ladder(settings, "Crawl", segments=False)) == 3  # a trained policy: timestep rungs only


def test_optimize_gait_fix_is_validated() -> None:
    with pytest.raises(ValueError, match="'speed' is not one of amplitude, rate, bias"):
        learning.parse_fixed(["speed=0"])
    with pytest.raises(ValueError, match="outside"):
        learning.parse_fixed(["amplitude=2"])
    assert learning.parse_fixed(["rate=0", "bias=-0.5"]) == {1: 0.0, 2: -0.5}
    fixed = learning.OptimizeConfig("Crawl", fixed={0: 0.25, 1: 0.0, 2: 0.5})
    with pytest.raises(ValueError, match="nothing to optimise"):
        learning.check_optimize(fixed)
    assert learning.OptimizeConfig("Crawl", fixed={1: 0.5}).full([0.1, -0.2]) == [0.1, 0.5, -0.2]
