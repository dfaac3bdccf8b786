"""Terrain parts (the paper's Section 4): uneven ground, a block, a crevice and a wire on any ground mode's floor --
built where the config says, of the stated statistics, seeded, with bad values named, and nothing at all for a flat
floor (the physics bit for bit the same)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from beamloco.envs import terrain
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.model import build_model
from beamloco.envs.modes import make_spec
from beamloco.envs.modes.config import TerrainConfig


def _geom(model: mujoco.MjModel, name: str) -> int:
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)


def test_bad_values_are_refused_naming_them():
    for kwargs, match in (
        (dict(rough_rms=-0.01), "rough_rms=-0.01"),
        (dict(rough_rms=0.01, rough_extent=0.2), "rough_extent=0.2"),
        (dict(wire_radius=0.05, wire_height=0.04), "wire_height=0.04"),
        (dict(block_height=0.0), "block_height=0"),
        (dict(rough_seed=1.5), "rough_seed=1.5"),
    ):
        with pytest.raises(ValueError, match=match):
            TerrainConfig(**kwargs)
    with pytest.raises(ValueError, match="rough_extent=100 m at rough_correlation=0.01 m needs"):
        build_model(make_spec("Crawl", rough_rms=0.01, rough_correlation=0.01, rough_extent=100.0))
    with pytest.raises(ValueError, match="below the top of the beam"):
        make_spec("Crawl", wire_radius=0.02, wire_height=0.06)


def test_a_terrain_is_a_ground_modes_and_refused_elsewhere():
    assert make_spec("Slither", rough_rms=0.01).terrain.rough_rms == 0.01
    assert make_spec("Crawl").terrain is None
    refused = "rough_rms=0.01 does not apply to mode 'Swim'.*medium='ground'.*modes that take it: Crawl"
    with pytest.raises(ValueError, match=refused):
        make_spec("Swim", rough_rms=0.01)


def test_a_flat_terrain_builds_nothing_and_steps_bit_for_bit():
    flat = BeamEnv("Crawl")
    zero = BeamEnv("Crawl", rough_rms=0.0)
    try:
        assert zero.model.ngeom == flat.model.ngeom and zero.model.nhfield == 0
        trajectories = []
        for env in (flat, zero):
            env.reset(seed=0)
            for _ in range(20):
                env.step(np.full(env.action_space.shape, 0.5))
            trajectories.append(env.data.qpos.copy())
        assert np.array_equal(*trajectories)
    finally:
        flat.close(), zero.close()


def test_the_uneven_ground_has_its_rms_and_correlation_and_its_seed():
    cfg = TerrainConfig(rough_rms=0.01, rough_correlation=0.1, rough_extent=12.0)
    grid = terrain.rough_grid(cfg, 1.0)
    h = grid.heights
    taper = int(math.ceil(2 * cfg.rough_correlation / grid.cell))
    inner = h[taper + 1:-taper - 1, taper + 1:-taper - 1]
    assert inner.std() == pytest.approx(0.01, rel=0.02) and h.min() == pytest.approx(0.0, abs=1e-12)
    assert np.all(h[0] == 0) and np.all(h[:, -1] == 0)  # tapered onto the floor at the border
    # autocorrelation exp(-r^2 / l^2): at a lag of one correlation length, e^-1 (a sampled field: within 0.08)
    lag = int(round(cfg.rough_correlation / grid.cell))
    d = inner - inner.mean()
    rho = float((d[:, :-lag] * d[:, lag:]).mean() / d.var())
    assert rho == pytest.approx(math.exp(-1.0), abs=0.08), rho
    same = terrain.rough_grid(cfg, 1.0).heights
    other = terrain.rough_grid(TerrainConfig(rough_rms=0.01, rough_extent=12.0, rough_seed=1), 1.0).heights
    assert np.array_equal(h, same) and not np.allclose(h, other)


def test_mujoco_s_height_field_is_the_surface_we_computed_and_the_beam_starts_on_it():
    spec = make_spec("Crawl", rough_rms=0.01, rough_extent=2.0)
    env = BeamEnv(spec)
    try:
        env.reset(seed=0)
        m, d = env.model, env.data
        grid = terrain.rough_grid(spec.terrain, spec.length)
        rng = np.random.default_rng(1)
        xy = rng.uniform([-1.0, 0.15], [1.0, 0.95], size=(200, 2))
        xy[::2, 1] *= -1  # both sides of the beam, clear of it
        geomid = np.zeros(1, np.int32)
        for x, y in xy:
            dist = mujoco.mj_ray(m, d, np.array([x, y, 1.0]), np.array([0.0, 0.0, -1.0]), None, 1, -1, geomid)
            assert geomid[0] == _geom(m, "rough")
            assert 1.0 - dist == pytest.approx(float(terrain.surface_height(grid, x, y)), abs=1e-6)
        # the start rests on the bumps: no box starts inside the ground
        lift = terrain.start_lift(spec)
        assert lift > 0.02
        assert all(d.contact[i].dist > -1e-3 for i in range(d.ncon))
    finally:
        env.close()


def test_block_crevice_and_wire_stand_where_the_config_puts_them():
    spec = make_spec("Crawl", block_height=0.06, block_distance=0.3, block_depth=0.2, crevice_clearance=0.08,
                     crevice_distance=-0.4, crevice_length=0.5, wire_radius=0.01, wire_height=0.5)
    env = BeamEnv(spec)
    try:
        env.reset(seed=0)
        m, d = env.model, env.data
        block, crevice, wire = (_geom(m, n) for n in ("block", "crevice", "wire"))
        # the block's near face 0.3 m ahead of the head (x = L / 2 = 0.5 m), 0.2 m deep, 0.06 m high on the floor
        assert d.geom_xpos[block][0] - m.geom_size[block][0] == pytest.approx(0.8)
        assert 2 * m.geom_size[block][0] == pytest.approx(0.2) and d.geom_xpos[block][2] == pytest.approx(0.03)
        # the crevice's mouth 0.4 m behind the tail, 0.5 m long, its ceiling's underside 0.08 m up
        assert d.geom_xpos[crevice][0] + m.geom_size[crevice][0] == pytest.approx(-0.9)
        assert d.geom_xpos[crevice][2] - m.geom_size[crevice][2] == pytest.approx(0.08)
        # the wire along x at 0.5 m
        assert np.allclose(d.geom_xmat[wire].reshape(3, 3)[:, 2], [1.0, 0.0, 0.0])
        assert d.geom_xpos[wire][2] == pytest.approx(0.5)
        for g in (block, crevice, wire):  # the scene's collision group, the beam's friction acting
            assert m.geom_contype[g] == m.geom_contype[_geom(m, "floor")] and m.geom_friction[g][0] == 0.0
    finally:
        env.close()
