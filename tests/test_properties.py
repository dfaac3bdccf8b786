"""Every accepted configuration builds and steps: a property-based test (Hypothesis) over the declared ranges.

For every registered id, Hypothesis draws a few sets of overrides, each key from the range its field declares
(:func:`~beamloco.envs.modes.config.bounded`, :func:`~beamloco.envs.modes.config.choice` and
:func:`~beamloco.envs.modes.config.flag` metadata of :class:`~beamloco.envs.modes.ModeSpec` and its nested configs,
read here, never copied), builds the env through ``gymnasium.make`` and steps it a few control steps under random
actions.  Each draw must either be refused at construction with a ``ValueError`` that names one of the drawn keys,
or build and step with finite observations and rewards (a truncation with its named physics warning is a valid
outcome: the env says why it stopped).  Anything else -- a MuJoCo ``FatalError``, another exception, a NaN --
fails.

What is not drawn, and why:

* the keys without a declared range: the pattern's own fields (checked in its ``__post_init__``), ``dofs``,
  ``disabled``, ``fluid_coef``, ``sled`` / ``structure`` as a whole;
* the inputs of a DEM sand bed (:func:`beamloco.envs.media.sand.bed_key`: grain and bed fields, and the beam's
  length, section, friction and contact time constant, which the bed is settled around): a shipped bed serves only
  its own inputs and any other is settled on first use, for minutes.  So SandSwim draws only its other keys, on the
  tests' 3 cm bed (``tests/conftest.py``), less those that multiply a DEM step's cost (:data:`SAND_STEP_COST`), and
  no other mode draws ``medium="sand"``;
* what the draws cost is bounded by stepping fewer control steps where a control step holds many physics steps.
"""

from __future__ import annotations

import dataclasses
import math
import os

import gymnasium
import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

import beamloco  # noqa: F401  (registers the envs)
from beamloco.envs.media.sand import bed_key
from beamloco.envs.modes import MODES, ModeSpec
from beamloco.envs.modes.config import PARTS
from beamloco.envs.modes.spec import NESTED_KEYS, override_keys

EXAMPLES = int(os.environ.get("BEAMLOCO_PROPERTY_EXAMPLES", 6))
"""Draws per id: each builds a model (the coiled climbers search their start, SandSwim compiles ~1900 grains);
``BEAMLOCO_PROPERTY_EXAMPLES=200 pytest tests/test_properties.py`` searches deeper."""
PHYSICS_STEPS = 300
FRAME_SKIP_DRAWN = 30
"""Largest ``frame_skip`` drawn (the spec accepts 10000; see the test)."""
"""Physics steps (of the mode's timestep) stepped per draw, in whole control steps: at least 1, at most 3."""
SAND_BED_INPUTS = frozenset(bed_key(MODES["SandSwim"])) - {"version"}
"""Keys that select another DEM bed (settled on first use, for minutes): not drawn."""
SAND_STEP_COST = frozenset({"timestep", "frame_skip", "n_segments", "solver_iterations"})
"""Keys that multiply what one control step in the DEM bed costs (a control step of 10000 physics steps, refined up to
64 times, at ~1 ms each, would take hours): not drawn on SandSwim either; the other ids draw them."""


def _field(name: str, key: str) -> dataclasses.Field:
    """The dataclass field behind flat override ``key`` of mode ``name`` (a ModeSpec setting or a nested config's)."""
    cls = PARTS[NESTED_KEYS[key]] if key in NESTED_KEYS else ModeSpec
    return next(f for f in dataclasses.fields(cls) if f.name == key)


def _values(f: dataclasses.Field, sand: bool) -> st.SearchStrategy | None:
    """The values the field declares (None: it declares none)."""
    meta = f.metadata
    if "choices" in meta:
        choices = [c for c in meta["choices"] if sand or c != "sand"]
        return st.sampled_from(choices)
    if meta.get("boolean"):
        return st.booleans()
    if "range" not in meta:
        return None
    lo, hi, lo_open, hi_open = meta["range"]
    if meta.get("integer"):
        values = st.integers(int(lo) + lo_open, int(hi) - hi_open)
    else:
        values = st.floats(lo, hi, exclude_min=lo_open, exclude_max=hi_open, allow_nan=False,
                           allow_infinity=math.isinf(hi) and not hi_open)
    return st.none() | values if f.default is None else values


def drawn_keys(name: str) -> dict[str, st.SearchStrategy]:
    """Each override key of mode ``name`` that declares its values, with them (SandSwim: not its bed's inputs)."""
    sand = MODES[name].medium == "sand"
    out = {}
    for key in override_keys(name):
        if sand and key in SAND_BED_INPUTS | SAND_STEP_COST:
            continue
        try:
            f = _field(name, key)
        except StopIteration:  # a pattern field: its range lives in its __post_init__, not in metadata
            continue
        values = _values(f, sand)
        if values is not None:
            out[key] = values
    return out


def _step_count(env) -> int:
    return max(1, min(3, PHYSICS_STEPS // env.unwrapped.mode.frame_skip))


@pytest.mark.parametrize("name", list(MODES))
def test_every_accepted_configuration_builds_and_steps(name: str) -> None:
    keys = drawn_keys(name)
    assert keys, name
    if "frame_skip" in keys:
        # one control step is frame_skip physics steps, each refined up to 64-fold: the full range (10000) makes a
        # single step of a long beam take minutes; a few dozen show the same physics at the drawn timestep
        keys["frame_skip"] = st.integers(1, FRAME_SKIP_DRAWN)

    # no shrinking: each shrink step builds a model, and a failure's raw draw already names its overrides
    @settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
              phases=[Phase.explicit, Phase.generate], print_blob=False)
    @given(st.fixed_dictionaries({}, optional=keys).filter(bool))
    def builds_and_steps(overrides: dict) -> None:
        try:
            env = gymnasium.make(MODES[name].env_id, **overrides)
        except ValueError as error:
            assert any(key in str(error) for key in overrides), (
                f"{name} {overrides}: the refusal names none of the drawn keys: {error}"
            )
            return
        try:
            obs, _ = env.reset(seed=0)
            assert np.all(np.isfinite(obs)), (name, overrides, "reset")
            rng = np.random.default_rng(0)
            for _ in range(_step_count(env)):
                action = rng.uniform(-1.0, 1.0, env.action_space.shape).astype(env.action_space.dtype)
                obs, reward, terminated, truncated, info = env.step(action)
                assert np.all(np.isfinite(obs)) and math.isfinite(reward), (name, overrides, info)
                if truncated:
                    assert info["physics_warning"], (name, overrides, info)
                    break
        finally:
            env.close()

    builds_and_steps()


def test_the_drawn_keys_cover_every_declared_setting() -> None:
    """Every override key that declares its values is drawn on some id (SandSwim's bed inputs on the others)."""
    declared = set()
    for name in MODES:
        for key in override_keys(name):
            if key in NESTED_KEYS or key in {f.name for f in dataclasses.fields(ModeSpec)}:
                if _values(_field(name, key), sand=True) is not None:
                    declared.add(key)
    drawn = set().union(*(drawn_keys(name) for name in MODES))
    assert declared - drawn <= SAND_BED_INPUTS  # the bed's own fields: only SandSwim has them, and draws none
    assert {"length", "n_segments", "timestep", "young", "medium", "init_height"} <= drawn
