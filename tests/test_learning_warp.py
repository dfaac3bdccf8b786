"""PPO on the batched MuJoCo Warp env (``scripts/train.py --backend warp``, skrl) on Warp's CPU device: a tiny run
updates the policy, evaluates it as the SB3 runs are evaluated and writes the same record; the learned-gaits report
shows it beside SB3 runs, and plots both against training wall time.  Skipped without the warp extra."""

from __future__ import annotations

import json

import numpy as np
import pytest

pytest.importorskip("mujoco_warp")
pytest.importorskip("skrl")

from beamloco import warp_vec  # noqa: E402
from beamloco.studies import rl_table  # noqa: E402
from beamloco.studies.learning import TrainConfig  # noqa: E402
from beamloco.studies.learning_warp import PPOSettings, build_agent, train_warp  # noqa: E402

TINY = PPOSettings(rollouts=4, learning_epochs=1, mini_batches=1)
"""Two updates of a 4-world batch in the run below."""


def _config(tmp_path, **kw) -> TrainConfig:
    return TrainConfig(**{**dict(mode="Crawl", backend="warp", device="cpu", envs=4, steps=32, eval_every=16,
                                 eval_cycles=0.5, final_seeds=1, video=False, out=tmp_path / "run"), **kw})


def test_a_tiny_batched_run_updates_the_policy_and_writes_the_sb3_record(tmp_path) -> None:
    cfg = _config(tmp_path)
    rec = train_warp(cfg, TINY)
    saved = json.loads((tmp_path / "run" / "record.json").read_text())
    assert saved["backend"] == rec["backend"] == "warp" and saved["device"] == "cpu" and saved["envs"] == 4
    assert rec["env_steps"] == 32 and [h["env_steps"] for h in rec["history"]] == [16, 32]
    walls = [h["train_wall_s"] for h in rec["history"]]
    assert 0 < walls[0] < walls[1]
    for h in rec["history"]:  # evaluated on the C backend, as the SB3 runs: finite metrics of a real run
        assert np.isfinite(h["eta_forward"]) and np.isfinite(h["reward"]) and h["sim_seconds"] > 0
    assert rec["paper_gait"]["eta_forward"] > 0
    assert rec["versions"]["skrl"] and rec["versions"]["mujoco-warp"]
    assert len(rec["final_other_seeds"]) == 1
    assert (tmp_path / "run" / "learning_curve.png").stat().st_size > 0
    # the saved policy is not the initial one: the updates ran
    venv = warp_vec.WarpVecEnv("Crawl", num_envs=4, device="cpu")
    fresh = build_agent(venv, cfg, TINY)
    before = [p.detach().clone() for p in fresh.policy.parameters()]
    fresh.load(str(tmp_path / "run" / "policy.pt"))
    after = list(fresh.policy.parameters())
    assert any(not bool((a == b).all()) for a, b in zip(after, before))

    # the report: the run named as a batched one, and the wall-time plot beside the table
    sb3 = {**saved, "backend": None, "device": None, "envs": 2}
    sb3.pop("backend")
    (tmp_path / "sb3").mkdir()
    (tmp_path / "sb3" / "record.json").write_text(json.dumps(sb3))
    records = [("run", saved), ("sb3", sb3)]
    lines = "\n".join(rl_table.table(records))
    assert "skrl on MuJoCo Warp (cpu)" in lines and "32 env steps" in lines and "on 4 worlds" in lines
    assert "on 2 workers" in lines
    assert rl_table.plot_wall(records, tmp_path / "wall.png") and (tmp_path / "wall.png").stat().st_size > 0


def test_what_the_batched_backend_cannot_train_is_refused_up_front(tmp_path) -> None:
    with pytest.raises(ValueError, match="PPO only"):
        train_warp(_config(tmp_path, algo="sac"), TINY)
    with pytest.raises(ValueError, match="height field.*--backend sb3"):
        train_warp(TrainConfig(mode="SlitherRough", backend="warp", device="cpu", envs=2, steps=8, eval_every=8,
                               out=tmp_path / "s"), TINY)
    with pytest.raises(ValueError, match="less than one rollout"):
        train_warp(_config(tmp_path, steps=8), TINY)
    with pytest.raises(ValueError, match="backend='jax'"):
        train_warp(_config(tmp_path, backend="jax"), TINY)
