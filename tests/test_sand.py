"""SandSwim (Fig 10b): the beam buried in free grains (DEM through MuJoCo contact) or in granular RFT forces."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

import beamloco  # noqa: F401  (registers the envs)
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.modes import MODES
from beamloco.references.sand import sand_swim_reference
from beamloco.envs.runner import run_paper_gait

RFT = dict(medium="rft")


def rft_per_cycle(cycles: float = 2.0, **overrides) -> tuple[float, object]:
    r = run_paper_gait("SandSwim", cycles=cycles, **{**RFT, **overrides})
    assert not r.warnings, r.warnings
    return r.metrics["displacement"] / r.metrics["steady_cycles"] / r.spec.length, r


def test_rft_swims_opposite_to_the_wave():
    """Granular RFT: toward the tail (the wave runs tail -> head), reversed with the wave (to 10 %: the reversed
    wave's start is not the mirror image of the forward one's).  Its speed is a benchmark (``beamloco study
    sand-bed``), not a test: a timing on a shared machine is not an outcome."""
    forward, _ = rft_per_cycle(cycles=3.0)
    assert forward < -0.1, forward
    backward, _ = rft_per_cycle(cycles=3.0, direction=-1)
    assert backward == pytest.approx(-forward, rel=0.10)


def test_rft_against_the_numpy_reference():
    """MuJoCo with the RFT forces against the quasi-static reference on the prescribed shape (same force law,
    references/sand.py): within 20 % (measured ~10 %: the simulated beam forms 98 % of the commanded wave)."""
    spec = MODES["SandSwim"]
    ref = sand_swim_reference(amplitude=0.2, n_waves=2.0, length=spec.length, height=spec.height, width=spec.width,
                              period=spec.period, n_t=100, n_s=201)
    v, _ = rft_per_cycle()
    assert v == pytest.approx(ref["body_lengths_per_cycle"] * np.sign(ref["V"]), rel=0.20)


def test_soft_beam_cannot_form_its_wave_in_sand():
    """Why SandSwim's E is 1e7 Pa, not Slither's 1e6: at 1e6 the granular resistance holds the wave to a fraction of
    its commanded curvature and the beam hardly moves (beamloco study sand-bed, part 'material')."""
    soft, _ = rft_per_cycle(young=1.0e6)
    stiff, _ = rft_per_cycle()
    assert abs(soft) < 0.2 * abs(stiff), (soft, stiff)


@pytest.mark.parametrize(
    "override, word",
    [({"grain_radius": 0.06}, "grain_radius"), ({"grain_radius": -0.01}, "grain_radius"),
     ({"bed_width": 0.1}, "empty bed"), ({"bed_length": 2.0}, "empty bed"), ({"grain_density": -1.0}, "grain_density"),
     ({"burial_depth": -0.01}, "burial_depth"), ({"bed_center_x": 5.0}, "bed_center_x"),
     ({"rft_v_eps": 0.0}, "rft_v_eps")],
)
def test_bad_sand_settings_are_refused(override, word):
    with pytest.raises(ValueError, match=word):
        gymnasium.make("beamloco/SandSwim-v0", **{**RFT, **override})


def grain_bodies(env: BeamEnv) -> np.ndarray:
    m = env.model
    return np.array([b for b in range(m.nbody) if m.body(b).name.startswith("grain")])


def test_bed_is_settled_at_reset(registered, monkeypatch):
    """The env starts from the shipped settled bed (no settling at reset: the grains are built at their settled
    positions): with a passive beam 99 % of the grains move less than 10 % of their radius in the first 0.1 s and none
    more than half a radius, the beam sinks by less than 1 mm, and every reset gives the same bed."""
    from beamloco.envs.media import sand

    def no_settling(*args, **kwargs):
        raise AssertionError("the registered bed must be loaded from assets/sandbed, not settled")

    monkeypatch.setattr(sand, "settle_bed", no_settling)
    spec = registered("SandSwim")
    env = BeamEnv(spec)
    env.reset(seed=0)
    grains, d = grain_bodies(env), env.data
    assert len(grains) > 1000
    start, z0 = d.xpos[grains].copy(), float(env.com()[2])
    zero = np.zeros(env.action_space.shape, dtype=np.float32)
    for _ in range(int(round(0.1 / env.mode.control_dt))):
        env.step(zero)
    moved = np.linalg.norm(d.xpos[grains] - start, axis=1) / spec.sand.grain_radius
    # measured on the default 8650-grain bed: 99 % below 5 % of a radius, the largest 46 % (a few grains give way in
    # the first steps; the 5439-grain 0.7 m bed: 6 % / 12 %): creep on MuJoCo's soft friction, ~1 mm/s, and the 1 mm
    # reset noise of the beam; noslip would stop the creep at 2.5x the cost
    assert np.quantile(moved, 0.99) < 0.1 and moved.max() < 0.5, (np.quantile(moved, 0.99), moved.max())
    assert abs(float(env.com()[2]) - z0) < 1e-3, env.com()[2] - z0
    env.reset(seed=0)
    np.testing.assert_array_equal(d.xpos[grains], start)


def _dem_swims(spec) -> None:
    r = run_paper_gait(spec, cycles=1.25, settle_cycles=0.5)
    assert not r.warnings, r.warnings
    assert r.metrics["displacement"] < -0.05 * spec.length, r.metrics["displacement"]


def test_dem_swims_toward_the_tail():
    """On the registry tests' bed (3 cm grains, tests/conftest.py): swims opposite to the wave within 1.25 cycles
    (ramp half a cycle), the grains pushed about by the beam."""
    _dem_swims(MODES["SandSwim"])


@pytest.mark.long
def test_dem_default_bed_swims_toward_the_tail(registered):
    """The same on the registered default bed (2 cm grains, ~90 s)."""
    _dem_swims(registered("SandSwim"))


def test_the_registered_beds_are_shipped(registered) -> None:
    """The default bed and the registry tests' 3 cm bed are found in the package (``assets/sandbed``), never settled
    on first use: settling the default takes minutes."""
    from beamloco.envs.media import sand
    from beamloco.envs.modes import make_spec

    default = registered("SandSwim")
    for spec in (default, make_spec(default, grain_radius=0.03, bed_below=0.07, bed_width=0.7)):
        assert (sand.SHIPPED / sand.bed_file_name(spec)).exists(), sand.bed_key(spec)


def test_every_grain_of_the_shipped_beds_lies_inside_its_bed():
    """Grains that jumped the walls while a bed settled are no part of it (``sand.inside_bed``): the default bed had
    two on the floor outside, in every frame of its video."""
    from beamloco.envs.media import sand
    from beamloco.envs.modes import make_spec
    from beamloco.studies.sand_bed import TEST_BED

    for spec in (MODES["SandSwim"], make_spec("SandSwim", **TEST_BED)):
        grains = sand.settled_grains(spec)
        x0, x1, y0, y1 = sand.bed_extent(spec)
        assert len(grains) > 1000
        assert np.all((grains[:, 0] > x0) & (grains[:, 0] < x1) & (grains[:, 1] > y0) & (grains[:, 1] < y1))


def test_a_frame_draws_the_top_layer_and_the_grains_by_the_beam_only():
    """What a viewer sees of the bed: its top layer and the grains beside the beam; the rest is hidden from the
    frame (drawing is most of a filmed run's time in the bed) and drawing leaves the physics alone."""
    from beamloco.envs.constants import HIDDEN_GROUP
    from beamloco.envs.media.sand import VisibleGrains, bed_surface
    from beamloco.studies.sand_bed import TEST_BED

    env, twin = BeamEnv("SandSwim", **TEST_BED), BeamEnv("SandSwim", **TEST_BED)
    for e in (env, twin):
        e.reset(seed=0)
    backdrop = env.medium.backdrop(env.mode)
    assert isinstance(backdrop.cull, VisibleGrains) and backdrop.ground == pytest.approx(bed_surface(env.mode))
    segments = env.data.xpos[env.segment_bodies]
    backdrop.cull(env.model, env.data, segments)
    grains = np.array([g for g in range(env.model.ngeom) if env.model.geom(g).name.startswith("grain")])
    shown = env.model.geom_group[grains] == 0
    assert np.all((env.model.geom_group[grains] == 0) | (env.model.geom_group[grains] == HIDDEN_GROUP))
    p = env.data.geom_xpos[grains]
    near = np.min(np.linalg.norm(p[:, None, :2] - segments[None, :, :2], axis=2), axis=1) < env.mode.width / 2
    assert np.all(shown[p[:, 2] > backdrop.cull.top]) and np.all(shown[near])
    assert 0.2 < shown.mean() < 0.9, shown.mean()  # the buried grains away from the beam are left out
    policy, twin_policy = beamloco.paper_gait(env), beamloco.paper_gait(twin)
    for _ in range(3):
        env.step(policy(None))
        twin.step(twin_policy(None))
        backdrop.cull(env.model, env.data, env.data.xpos[env.segment_bodies])
    assert np.array_equal(env.data.qpos, twin.data.qpos)
