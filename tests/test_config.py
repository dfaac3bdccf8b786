"""Configs that say what applies: nested parts (medium, structure, sled, edge feet), ranges beside the fields, and
overrides refused where they do not act."""

from __future__ import annotations

import dataclasses
import math

import gymnasium
import pytest

import beamloco  # noqa: F401  (registers the ids)
from beamloco.envs.modes import MODES, ModeSpec, make_spec, override_keys, setting
from beamloco.envs.modes.config import PARTS, EdgeFeet, SandConfig, StructureConfig, WaterConfig
from beamloco.envs.modes.spec import EDGE_ONLY, FIXED, NESTED_KEYS, modes_with


def _settings(cls: type) -> list[dataclasses.Field]:
    return [f for f in dataclasses.fields(cls) if f.name not in ModeSpec.__dataclass_fields__ or cls is ModeSpec]


@pytest.mark.parametrize("cls", [ModeSpec, *PARTS.values()], ids=lambda c: c.__name__)
def test_every_numeric_setting_carries_its_range(cls: type) -> None:
    """A number a user may set has its range beside it (``bounded``), so validation cannot drift from the field."""
    # identity fields (FIXED) are not settings; disabled and stiffened ranges are checked by disabled_ranges
    skip = {*FIXED, "dofs", "disabled", "stiffened", "fluid_coef", *PARTS}
    for f in dataclasses.fields(cls):
        if f.name in skip:
            continue
        assert f.metadata.get("range") or f.metadata.get("choices") or f.metadata.get("boolean"), (
            f"{cls.__name__}.{f.name} has no range, choices or flag beside it"
        )


def test_flat_keywords_are_unique_across_the_parts_and_the_spec() -> None:
    spec_fields = {f.name for f in dataclasses.fields(ModeSpec)}
    seen: dict[str, str] = {}
    for part, cls in PARTS.items():
        for f in dataclasses.fields(cls):
            assert f.name not in spec_fields and f.name not in seen, (f.name, part, seen.get(f.name))
            seen[f.name] = part
    assert seen == NESTED_KEYS


@pytest.mark.parametrize("key, value, part", [
    ("fluid_density", 500.0, "water"), ("immersion", "surface", "water"), ("grain_radius", 0.03, "sand"),
    ("rft_packing", 0.5, "rft"), ("walls_gap", 0.2, "structure"), ("pillar_radius", 0.02, "structure"),
    ("beam2_length", 0.5, "sled"), ("foot_sink", 1e-3, "feet"),
])
def test_an_override_of_a_part_the_mode_lacks_is_refused_naming_the_modes_that_have_it(key, value, part) -> None:
    lacking = next(n for n, s in MODES.items() if getattr(s, part) is None)
    having = modes_with(part)
    with pytest.raises(ValueError, match=rf"{key}=.* does not apply to mode '{lacking}'.*{having[0] if having else ''}"):
        gymnasium.make(MODES[lacking].env_id, **{key: value})


def test_crawl_refuses_water_and_body_contact_refuses_poisson() -> None:
    """The two cases a user met: both ran without a word before."""
    with pytest.raises(ValueError, match=r"fluid_density=500 does not apply to mode 'Crawl'.*Swim"):
        gymnasium.make("beamloco/Crawl-v0", fluid_density=500)
    with pytest.raises(ValueError, match=r"poisson=0.1 does not apply to mode 'Crawl'.*contact='body'.*Slither"):
        gymnasium.make("beamloco/Crawl-v0", poisson=0.1)
    assert make_spec("Crawl", contact="edges", poisson=0.1).poisson == 0.1  # with the edge contact it acts


def test_flat_keywords_land_in_their_part_and_reach_the_model() -> None:
    env = gymnasium.make("beamloco/Swim-v0", fluid_density=500.0, fluid_viscosity=1e-3).unwrapped
    assert env.mode.water.fluid_density == 500.0 and env.model.opt.density == 500.0
    assert env.model.opt.viscosity == 1e-3
    spec = make_spec("PipeClimb", pipe_pieces=40, wall_friction=0.5)
    assert spec.structure == dataclasses.replace(MODES["PipeClimb"].structure, pipe_pieces=40, wall_friction=0.5)
    spec = make_spec("SledTurnLoad", beam2_load=0.5)
    assert spec.sled.beam2_load == 0.5 and spec.sled.beam2_length == MODES["SledTurnLoad"].sled.beam2_length


def test_changing_the_medium_or_the_contact_brings_and_drops_its_parts() -> None:
    rft = make_spec("SandSwim", medium="rft")
    assert rft.rft is not None and rft.sand == MODES["SandSwim"].sand
    assert make_spec("SandSwim", medium="rft", rft_packing=0.5).rft.rft_packing == 0.5
    with pytest.raises(ValueError, match="rft_packing=0.5 does not apply to mode 'SandSwim'"):
        make_spec("SandSwim", rft_packing=0.5)  # the DEM bed has no resistive-force law
    edges = make_spec("Crawl", contact="edges")
    assert edges.feet == EdgeFeet() and make_spec("Slither", contact="body").feet is None


def test_override_keys_list_only_what_applies() -> None:
    crawl, swim, slither = override_keys("Crawl"), override_keys("Swim"), override_keys("Slither")
    assert "fluid_density" in swim and "fluid_density" not in crawl
    assert "poisson" in slither and "foot_sink" in slither and "poisson" not in crawl and "foot_sink" not in crawl
    for name in MODES:  # every listed key is accepted as it is
        spec = MODES[name]
        for key in override_keys(name):
            assert make_spec(name, **{key: setting(spec, key)}) == spec, (name, key)


@pytest.mark.parametrize("part, bad, match", [
    (WaterConfig, dict(fluid_density=0.0), "fluid_density"),
    (WaterConfig, dict(immersion="floating"), "immersion"),
    (WaterConfig, dict(fluid_coef=(1.0, 2.0)), "fluid_coef"),
    (SandConfig, dict(grain_radius=math.nan), "grain_radius"),
    (SandConfig, dict(bed_seed=1.5), "bed_seed"),
    (StructureConfig, dict(walls_gap=0.2, pipe_radius=0.1), "exclude each other"),
    (StructureConfig, dict(), "exclude each other"),
    (EdgeFeet, dict(foot_sink=1.0), "foot_sink"),
])
def test_a_part_refuses_bad_values_naming_them(part, bad, match) -> None:
    with pytest.raises(ValueError, match=match):
        part(**bad)


def test_a_spec_refuses_a_part_its_medium_or_contact_does_not_use() -> None:
    with pytest.raises(ValueError, match=r"water= is the water of medium='water'.*medium='ground'"):
        dataclasses.replace(MODES["Crawl"], water=WaterConfig())
    with pytest.raises(ValueError, match="contact='body'"):
        dataclasses.replace(MODES["Crawl"], feet=EdgeFeet())
    assert set(EDGE_ONLY) == {"poisson", "self_friction"}
