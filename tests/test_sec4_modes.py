"""Section 4's crevice and wire modes and Fig 11a's matrix: the crevice sits between the low gaits and the crawl's
arch, the coil starts closed round the wire and stays on it, bad coils are refused naming the value, and the coverage
matrix is built from the cells run (the matrix's full run is ``beamloco study terrains``)."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import pytest

from beamloco import comparison
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.helix import START_CLEARANCE
from beamloco.envs.modes import MODES, make_spec
from beamloco.envs.modes.sec4 import CREVICE_CLEARANCE
from beamloco.envs.runner import run_paper_gait
from beamloco.references.helix import climb_no_slip
from beamloco.references.square import bump_rise
from beamloco.studies.terrain import turns_round_wire


def _top(env: BeamEnv, steps: int) -> float:
    """Highest segment centre (m) over ``steps`` steps of the paper gait, plus half the section height."""
    obs, _ = env.reset(seed=0)
    act, top = paper_gait(env), 0.0
    for _ in range(steps):
        obs, *_ = env.step(act(obs))
        top = max(top, float(env.data.xpos[env.all_segment_bodies][:, 2].max()))
    return top + env.mode.height / 2


def test_the_crevice_is_above_the_squirm_and_the_creep_s_bump_and_below_the_crawl_s_arch():
    """The clearance against the gaits' heights, each beside its independent geometry: the squirm is 1-D (flat), the
    creep's bump rises as the quasi-static square-wave shape does, the crawl's arch as a uniform arc of pi."""
    squirm, creep, crawl = BeamEnv("Squirm"), BeamEnv("Creep"), BeamEnv("Crawl")
    try:
        assert _top(squirm, 20) < CREVICE_CLEARANCE  # the squirming beam stays flat
        rise = bump_rise(creep.mode.pattern)  # the region wholly inside the beam
        half = int(creep.mode.period / creep.mode.control_dt / 2)
        mujoco_rise = _top(creep, half) - creep.mode.height
        assert mujoco_rise == pytest.approx(rise, rel=0.15) and rise + creep.mode.height < CREVICE_CLEARANCE
        arc = crawl.mode.length / math.pi * (1 - math.cos(math.pi / 2))  # theta_tail + theta_head = pi
        one = int(crawl.mode.period / crawl.mode.control_dt)
        assert _top(crawl, one) - crawl.mode.height / 2 == pytest.approx(arc, rel=0.05)
        assert arc > 2 * CREVICE_CLEARANCE
    finally:
        for env in (squirm, creep, crawl):
            env.close()
    # and Crawl in SquirmCrevice's crevice hits the ceiling within a cycle
    r = run_paper_gait("Crawl", cycles=1.0, crevice_clearance=CREVICE_CLEARANCE, crevice_distance=0.05,
                       crevice_length=0.3, crevice_width=0.5)
    assert r.metrics["obstacle_contact_time"] > 0.0


def test_the_wire_coil_starts_closed_round_the_wire_clear_of_it():
    env = BeamEnv("WireRoll", reset_noise_scale=0.0)  # the start itself (the reset noise then moves the joints)
    try:
        env.reset(seed=0)
        t = env.mode.terrain
        assert abs(turns_round_wire(env)) > 3.0  # PillarClimb's three waves: over three turns round it
        assert env.com()[1:] == pytest.approx([0.0, t.wire_height], abs=0.01)
        assert abs(env.data.xpos[env.all_segment_bodies][:, 0].mean()) < 1e-9  # centred along the wire
        wire = env.model.geom("wire").id
        boxes = [env.model.geom(f"box{i}").id for i in range(env.mode.n_segments)]
        gap = min(mujoco.mj_geomDistance(env.model, env.data, b, wire, 1.0, None) for b in boxes)
        assert START_CLEARANCE <= gap < 0.05
    finally:
        env.close()


def test_a_coil_that_cannot_fit_or_an_ignored_start_height_is_refused_naming_it():
    with pytest.raises(ValueError, match="wire_radius=0.03 m: the beam's helix does not fit"):
        BeamEnv("WireRoll", wire_radius=0.03)
    with pytest.raises(ValueError, match="init_height=0.1 m: a beam coiled round a wire"):
        make_spec("WireRoll", init_height=0.1)
    # a beam without the helical wave meets the wire as an obstacle, and must pass under it
    assert not make_spec("Crawl", wire_radius=0.01, wire_height=0.5).coiled
    assert MODES["WireRoll"].coiled and MODES["PillarClimb"].coiled and not MODES["PillarClimb"].wire_coil


def test_the_coil_stays_on_the_wire_rolling_as_the_no_slip_screw_and_the_reversed_wave_unwinds_it():
    two = run_paper_gait("WireRoll", cycles=2.0)
    assert two.metrics["rise"] > -0.02
    # the no-slip screw of the coil round a cylinder (numpy, references/helix.py; the wire is the pillar turned
    # horizontal): toward the tail, against the wave; MuJoCo's opened coil is faster (docs/modes/terrain.md)
    p = MODES["WireRoll"].pattern
    screw = climb_no_slip("pillar", amplitude=p.amplitude, n_waves=p.n_waves, direction=p.direction)
    per_cycle = two.metrics["displacement"] / two.metrics["steady_cycles"]
    assert screw.toward == "tail" and 1.0 < per_cycle / screw.speed < 2.0
    spec = MODES["WireRoll"]
    pillar_way = dataclasses.replace(spec, pattern=dataclasses.replace(spec.pattern, direction=-1))
    assert run_paper_gait(pillar_way, cycles=1.0).metrics["rise"] < -0.05  # falling off within the first cycle


def test_the_coverage_cells_and_matrix():
    cells = comparison.coverage_cells(("Crawl", "Slither"))
    ground = [t for t in comparison.TERRAINS if t.on_ground]
    assert len(comparison.TERRAINS) == 10 and len(ground) == 4
    assert len(cells) == 4 * 2 + 6 and ("wire", "WireRoll") in cells and ("sand", "SandSwim") in cells
    obstacle = next(t for t in comparison.TERRAINS if t.name == "obstacle")
    assert comparison.terrain_overrides(obstacle, -1.0)["block_distance"] == -0.1  # toward the way it went
    assert obstacle.judge("Crawl", {"past_obstacle": 0.02}, False) == (0.02, True)
    flat = comparison.TERRAINS[0]
    assert flat.judge("Slither", {"drift": 0.005}, True) == (0.005, False)  # under L / 100 a cycle
    table, covered = comparison.coverage_table({
        ("flat ground", "Crawl"): {"ok": True}, ("flat ground", "Slither"): {"ok": False},
        ("crevice", "Crawl"): {"ok": False}, ("crevice", "Slither"): {"ok": False, "error": "boom"},
    })
    assert covered == 1 and "| flat ground |" in table and "error" in table
    assert "| obstacle |" not in table  # terrains not run are not shown as uncovered


def test_the_terrains_study_runs_its_cells(tmp_path):
    from beamloco.studies import get

    out = tmp_path / "terrains.md"
    text = get("terrains").run(["--modes", "Crawl", "--terrains", "flat ground", "parallel walls", "--cycles",
                                "0.5", "--jobs", "1", "--out", str(out)])
    assert "2 terrains covered" in text or "of 2 terrains covered" in text
    assert "| parallel walls | WallClimb |" in text and out.with_suffix(".json").exists()
    with pytest.raises(SystemExit, match="--terrains 'moon'"):
        get("terrains").run(["--terrains", "moon", "--out", str(out)])
