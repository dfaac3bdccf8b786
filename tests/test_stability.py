"""Stability on hard cases: every registered mode, each case with an outcome that can fail.

Each case asserts a finite state, no MuJoCo warning (``data.warning`` counters, surfaced by ``BeamEnv`` as
``info["physics_warning"]`` with ``truncated=True``), kinetic energy below a physical bound and bounded ground
penetration.  The energy bound is the elastic energy every actuated joint can be given by one full reversal of its
target, ``sum 2 k a^2`` (a = the joint's target limit), plus the potential energy of lifting the whole beam by its
drop height and its own length: a blow-up exceeds it by orders of magnitude (10^4-10^13 J against ~10^3 J).  The
stepping loop, the bound and the penetration limit are :mod:`beamloco.studies.random_actions`'s, whose study
tabulates the 30 s random-action cases.

Fast cases run in the normal ``pytest``; the heavy ones are marked ``long`` (``pytest --long``).
"""

from __future__ import annotations

import dataclasses
import math

import gymnasium
import numpy as np
import pytest

import beamloco  # noqa: F401  (registers the envs)
from beamloco.envs.constants import GRAVITY
from beamloco.envs.beam_env import MAX_SUBSTEPS, BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.modes import MODES, make_spec
from beamloco.rl import BANG_BANG_UNCLEAN, CLEAN_SETTINGS, NO_CLEAN_SETTINGS, training_settings
from beamloco.studies import random_actions
from beamloco.studies.random_actions import play  # the suite's stepping loop, energy bound and penetration limit

MODE_NAMES = list(MODES)


def _frame_skip(name: str, timestep: float) -> int:
    """Frame skip that keeps the mode's control period at ``timestep``."""
    return max(1, int(round(MODES[name].control_dt / timestep)))


# -------------------------------------------------------------------------------------- refusal and truncation
@pytest.mark.parametrize(
    "override, word",
    [
        ({"timestep": 0.02}, "timestep"),
        ({"young": 1e11}, "young"),
        ({"n_segments": 401}, "n_segments"),
        ({"frame_skip": 0}, "frame_skip"),
        ({"integrator": "implicitfast", "timestep": 0.004, "contact_timeconst": 0.005}, "contact_timeconst"),
    ],
)
@pytest.mark.parametrize("name", MODE_NAMES)
def test_out_of_range_settings_are_refused(name: str, override: dict, word: str) -> None:
    with pytest.raises(ValueError, match=word):
        gymnasium.make(MODES[name].env_id, **override)


@pytest.mark.parametrize("name", MODE_NAMES)
@pytest.mark.parametrize("field, value", [("qvel", 1e12), ("qpos", math.nan)])
def test_physics_warning_truncates_with_clean_output(name: str, field: str, value: float) -> None:
    """A diverged state is reported (truncated=True, info names the warning), never returned as garbage."""
    env = BeamEnv(name)
    obs, _ = env.reset(seed=0)
    getattr(env.data, field)[-1] = value
    obs, reward, terminated, truncated, info = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
    assert truncated and not terminated
    assert info["physics_warning"], info
    assert np.all(np.isfinite(obs)) and math.isfinite(reward)


# --------------------------------------------------------------------------------- the limits each mode accepts
TIMESTEP_CANDIDATES = (0.01, 0.005, 0.004, 0.0025, 0.002, 0.00125, 0.001, 0.0005, 0.00025)


def largest_timestep(name: str, **over) -> float:
    """The largest timestep of :data:`TIMESTEP_CANDIDATES` that the spec of ``name`` accepts (with ``over``)."""
    for dt in TIMESTEP_CANDIDATES:
        try:
            make_spec(name, timestep=dt, frame_skip=_frame_skip(name, dt), **over)
        except ValueError:
            continue
        return dt
    raise AssertionError(f"{name}: no timestep accepted")


@pytest.mark.parametrize("name", MODE_NAMES)
@pytest.mark.parametrize(
    "case",
    ["stiffest", "largest_timestep", "stiffest_and_largest_timestep"],
)
def test_accepted_limits_run_clean(name: str, case: str, request: pytest.FixtureRequest) -> None:
    """The stiffest material (young = 1e10 Pa) and the largest timestep the spec accepts run one gait period
    cleanly; beyond them the spec refuses (test above)."""
    over: dict = {}
    if "stiffest" in case:
        over["young"] = 1e10
    if "timestep" in case:
        dt = largest_timestep(name, **over)
        over.update(timestep=dt, frame_skip=_frame_skip(name, dt))
        if dt > MODES[name].contact_timeconst / 2:
            # MuJoCo clamps the contact time constant to 2 * timestep (refsafe): at 10 ms a landing sinks 33-47 mm
            request.applymarker(pytest.mark.xfail(
                strict=False,
                reason=f"spec accepts timestep={dt:g} > contact_timeconst / 2 = {MODES[name].contact_timeconst / 2:g}: "
                "MuJoCo silently raises the contact time constant to 2 dt; the spec refuses it (README, Stability)",
            ))
    if "stiffest" in case and MODES[name].medium == "sand":
        if not request.config.getoption("--long"):  # 30-45 s each to confirm a known limit: a heavy case
            pytest.skip("heavy case: run with --long (a steel-stiff beam in the DEM bed, a strict xfail there)")
        request.applymarker(pytest.mark.xfail(
            strict=True,
            reason="a steel-stiff (1e10 Pa) beam pushes the grains 31-32 mm into each other (3 cm grains): MuJoCo's "
            "soft 10 ms contacts cannot hold its push; at the default 1e7 Pa the grains stay within one radius",
        ))
    if "stiffest" in case and MODES[name].structure is not None and MODES[name].structure.walls_gap is not None:
        request.applymarker(pytest.mark.xfail(
            strict=True,
            reason="a steel-stiff (1e10 Pa) beam squeezed into walls 17 mm narrower than its wave: the soft contact is "
            "the only compliance left and gives 10.3 mm (1.2 / 1.7 / 4.0 mm at 1e7 / 1e8 / 1e9 Pa)",
        ))
    if "stiffest" in case and MODES[name].structure is not None and MODES[name].structure.pillar_radius is not None:
        request.applymarker(pytest.mark.xfail(
            strict=True,
            reason="a steel-stiff (1e10 Pa) coil closing onto the 10 mm pillar it grips by 2.4 mm: the soft contact is "
            "the only compliance left, and the 20 mm pillar ends up inside a 50 mm box (the pipe holds it)",
        ))
    if "stiffest" in case and MODES[name].wire_coil:
        request.applymarker(pytest.mark.xfail(
            strict=True,
            reason="the pillar's limit on its horizontal twin: a steel-stiff (1e10 Pa) coil closing onto the 10 mm "
            "wire pushes a box 17 mm into it, the soft contact the only compliance left",
        ))
    env = BeamEnv(name, **over)
    play(env, MODES[name].period).assert_clean()


# ------------------------------------------------------------------------------------------- fast bend release
@pytest.mark.parametrize("fall", [0.02, 0.005])
def test_fast_bend_release_jumps_cleanly(fall: float) -> None:
    """Fig 3d loading: tail half to 7 pi / 6, head half to pi / 2, released in ``fall`` periods of P = 4 s."""
    env = BeamEnv("Crawl", theta_tail=7 * math.pi / 6, theta_head=math.pi / 2, period=4.0, fall=fall)
    out = play(env, 4.0)
    out.assert_clean()


# -------------------------------------------------------------------------------------------------- drop test
@pytest.mark.parametrize("name", MODE_NAMES)
def test_drop_from_20cm_lands_and_rests(name: str) -> None:
    """A straight beam dropped from 0.2 m: kinetic energy never exceeds the potential energy released (no source but
    gravity), penetration stays bounded, and it comes to rest in its starting pose on the ground (lying, a ring
    standing, a beam standing on its tail between walls) -- or, in water, floating at its buoyant equilibrium, or
    (neutrally buoyant, nothing to fall onto) where it was let go; on uneven ground, at rest somewhere on it."""
    spec = MODES[name]
    if spec.medium in ("sand", "rft"):
        pytest.skip("buried in sand: tests/test_sand.py checks the bed at rest instead")
    if spec.coiled:
        pytest.skip("starts coiled round a pillar / in a pipe: the zero action uncoils it, so it has no resting pose "
                    "to land in (tests/test_helix.py checks the start; the random-action cases its stability)")
    rough = spec.terrain is not None and spec.terrain.rough
    env = BeamEnv(name, init_height=0.2, reset_noise_scale=0.0)
    # uneven ground: the beam lands across bumps and rocks on them for longer (at rest after ~2 s)
    out = play(env, 3.0 if rough else 1.5 if spec.medium == "ground" else 4.0, policy="zero")
    out.assert_clean()
    mass = float(np.sum(env.model.body_mass))
    assert out.ke_max <= 1.02 * mass * GRAVITY * 0.2 + 1e-3, out.ke_max
    assert out.ke_final < 1e-3 * mass * GRAVITY * 0.2, f"still moving: {out.ke_final:.3g} J"
    if rough:
        return  # where it rests on uneven ground depends on the bumps it landed on, not only on its start
    neutral = spec.medium == "water" and spec.water.immersion == "submerged"
    # at rest: where the undropped beam starts (lying, standing on its tail, a ring on the floor, floating)
    resting = BeamEnv(name, reset_noise_scale=0.0)
    resting.reset(seed=0)
    assert abs(out.com_final[2] - resting.com()[2] - (0.2 if neutral else 0.0)) < 0.005, out.com_final


# ------------------------------------------------------------------------------------------ random max actions
# Fixed by the actuators' first-order response (ModeSpec.activation_time = 20 ms): before it, instantaneous +-1
# target reversals at E = 1e7 pumped energy through the ground contact (Crawl: BADQACC at 1.6 s or a silent blow-up
# to 30 kJ; CurvedTurn: BADQACC within 6 ms).  Known failures of the defaults at 3 s go here (strict xfail).
RANDOM_XFAIL: dict = {}
"""Known failures of the defaults at 3 s, (mode, seed) -> reason, to be removed with the fix (strict: a fix makes the
test XPASS and fail)."""
SANDSWIM_BANG_BANG = (
    "SandSwim (4 ms, E = 1e7 Pa, 3 cm test bed) whips its segments to ~100 rad/s within 0.2 s, which the step "
    "refinement follows (timestep / 16-64, no warning), but the grains it hurls penetrate each other 71.5 mm (more "
    "than two radii) within 3 s, and those 3 s take 12 min: not run (docs/benchmarks.md#stability)"
)
"""Why SandSwim's bang-bang cases are known failures, reported without running (the DEM bed is too slow to run them
only to fail)."""


def _random_params(seconds: float, known: dict, second_seed_long: bool = False) -> list:
    """(mode, seed, seconds) for every mode and seeds 0 and 3; ``known[(mode, seed)]`` is a strict xfail reason;
    SandSwim's are known failures not run (:data:`SANDSWIM_BANG_BANG`).  ``second_seed_long``: seed 3 only with
    ``--long`` (keeps the fast suite within its time budget)."""
    out = []
    for name in MODE_NAMES:
        for seed in (0, 3):
            reason = known.get((name, seed))
            marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
            if MODES[name].medium == "sand":
                marks = [pytest.mark.xfail(run=False, reason=SANDSWIM_BANG_BANG)]
            if second_seed_long and seed == 3:
                marks.append(pytest.mark.long)
            out.append(pytest.param(name, seed, seconds, marks=marks, id=f"{name}-seed{seed}-{seconds:g}s"))
    return out


@pytest.mark.parametrize("name, seed, seconds", _random_params(3.0, RANDOM_XFAIL, second_seed_long=True))
def test_random_max_actions(name: str, seed: int, seconds: float) -> None:
    """Every target +-1 at random, new each control step: the most energy an action sequence can inject.  The beam
    jumps and lands hard, so the penetration limit is half its thickness (its centre line stays above the ground);
    energy, warnings and finiteness as everywhere."""
    env = BeamEnv(name)
    play(env, seconds, policy="random", seed=seed).assert_clean(penetration_limit=0.5 * env.mode.height)


RANDOM_30S_XFAIL = {
    ("PipeClimb", 0): "the head, whipped into the pipe's wall, sinks 32.4 mm into it (limit 25 mm, half the "
    "thickness; energy 27 J of a 1.1 kJ bound, no warning) at the 2 ms contact; clean at half the step with a 1 ms "
    "contact (test_random_max_actions_30s_resolved)",
    ("PipeClimb", 3): "the head, whipped into the pipe's wall, sinks 30.0 mm into it (limit 25 mm; energy 32 J of "
    "a 1.1 kJ bound, no warning) at the 2 ms contact; clean at half the step with a 1 ms contact",
    ("Spin", 3): "the axial strains (+-0.4 per joint at 50 Hz) tilt an edge sphere 26.5 mm into the floor (limit 25 mm; "
    "energy 66 J of a 2.1 kJ bound, no warning) at the 5 ms contact; a finer step refinement scatters it (23.9 / "
    "31.5 mm at max_step_rotation 0.0125 / 0.00625), a 2 ms contact runs it clean (8.3 mm)",
}
"""Known 30 s bang-bang failures at the defaults (strict: a fix shows as XPASS); SandSwim's are not run."""


@pytest.mark.long
@pytest.mark.parametrize("name, seed, seconds", _random_params(30.0, RANDOM_30S_XFAIL))
def test_random_max_actions_30s(name: str, seed: int, seconds: float) -> None:
    """30 s of bang-bang at the defaults, clean: the step refinement follows the whipping (up to timestep / 64, with
    its margin), so no case ends early and none gains energy beyond the bound."""
    env = BeamEnv(name)
    play(env, seconds, policy="random", seed=seed).assert_clean(penetration_limit=0.5 * env.mode.height)


@pytest.mark.long
@pytest.mark.parametrize("name, seed", [(name, seed) for name in sorted(CLEAN_SETTINGS) for seed in (0, 3)])
def test_random_max_actions_30s_resolved(name: str, seed: int) -> None:
    """What training runs under (``beamloco.rl.training_settings``) where the defaults are not clean: the measured
    overrides of ``CLEAN_SETTINGS``, at the mode's control period."""
    settings = training_settings(name)
    env = BeamEnv(name, **settings)
    assert env.mode.control_dt == pytest.approx(MODES[name].control_dt)
    play(env, 30.0, policy="random", seed=seed).assert_clean(penetration_limit=0.5 * env.mode.height)


def test_training_settings_name_every_unclean_mode() -> None:
    """``beamloco.rl`` knows the same modes as this suite: those not clean at the defaults get measured settings,
    every other mode trains at its defaults, SandSwim, whose bang-bang no setting runs clean, is refused."""
    unclean = {name for name, _ in RANDOM_30S_XFAIL}
    assert set(BANG_BANG_UNCLEAN) == set(CLEAN_SETTINGS) == unclean
    assert set(NO_CLEAN_SETTINGS) == {name for name in MODE_NAMES if MODES[name].medium == "sand"}
    for name in MODE_NAMES:
        if name not in unclean | set(NO_CLEAN_SETTINGS):
            assert training_settings(name) == {}, name
    for name in unclean:
        assert training_settings(name) == CLEAN_SETTINGS[name], name


def test_fast_motion_refines_the_step_and_calms_back() -> None:
    """Bang-bang whipping subdivides the physics step (info["substeps"] > 1, a power of two, same control period)
    and the paper gait of the same mode never does; refinement is deterministic and can be switched off."""
    def substeps(env: BeamEnv, policy: str, seconds: float, seed: int = 0) -> tuple[list[int], np.ndarray]:
        obs, _ = env.reset(seed=seed)
        gait, rng, used = paper_gait(env), np.random.default_rng(seed), []
        for _ in range(int(round(seconds / env.mode.control_dt))):
            a = gait(obs) if policy == "gait" else rng.choice([-1.0, 1.0], env.action_space.shape).astype(np.float32)
            obs, _, _, truncated, info = env.step(a)
            assert not truncated and env.model.opt.timestep == env.mode.timestep
            used.append(info["substeps"])
        return used, obs

    env = BeamEnv("TurnOverLeft")
    used, obs = substeps(env, "random", 1.0)
    assert max(used) >= 4 and set(used) <= {1 << k for k in range(MAX_SUBSTEPS.bit_length())}
    calm = [env.step(np.zeros(env.action_space.shape, dtype=np.float32))[4]["substeps"] for _ in range(200)]
    assert calm[-1] == 1 and env.model.opt.timestep == env.mode.timestep  # back to the mode's step once at rest
    assert substeps(env, "random", 1.0)[1] == pytest.approx(obs, abs=0.0)  # same seed, same trajectory
    assert set(substeps(env, "gait", MODES["TurnOverLeft"].period)[0]) == {1}
    assert set(substeps(BeamEnv("TurnOverLeft", max_step_rotation=math.inf), "random", 1.0)[0]) == {1}


@pytest.mark.parametrize("value", [0.0, -0.1, math.nan])
def test_bad_max_step_rotation_is_refused(value: float) -> None:
    with pytest.raises(ValueError, match="max_step_rotation"):
        BeamEnv("Crawl", max_step_rotation=value)


# ------------------------------------------------------------------------------------------------ N = 80 segments
def test_80_segments_crawl_one_period() -> None:
    play(BeamEnv("Crawl", n_segments=80), MODES["Crawl"].period).assert_clean()


@pytest.mark.long
@pytest.mark.parametrize("name", MODE_NAMES)
def test_80_segments_full_episode(name: str) -> None:
    spec = MODES[name]
    play(BeamEnv(name, n_segments=80), spec.episode_seconds).assert_clean()


# ------------------------------------------------------------------------------------------------ heavy variants
@pytest.mark.long
@pytest.mark.parametrize("name", MODE_NAMES)
def test_drop_with_gait_running(name: str) -> None:
    play(BeamEnv(name, init_height=0.2), 2 * MODES[name].period).assert_clean()


@pytest.mark.long
@pytest.mark.parametrize("name", MODE_NAMES)
def test_largest_timestep_full_episode(name: str) -> None:
    spec = MODES[name]
    if spec.medium == "sand":
        pytest.xfail("a 1e10 Pa beam pushes the grains beyond one radius into each other (test_accepted_limits_run_clean)")
    dt = largest_timestep(name, young=1e10)
    if dt > spec.contact_timeconst / 2:
        pytest.xfail(f"timestep={dt:g} > contact_timeconst / 2 (MuJoCo clamps the time constant; see above)")
    if spec.structure is not None and spec.structure.walls_gap is not None:
        pytest.xfail("a 1e10 Pa beam squeezed into walls narrower than its wave sinks 10 mm into them "
                     "(test_accepted_limits_run_clean)")
    env = BeamEnv(name, young=1e10, timestep=dt, frame_skip=_frame_skip(name, dt))
    play(env, spec.episode_seconds).assert_clean()


def test_random_actions_study_on_a_tiny_setting(tmp_path) -> None:
    """beamloco study random-actions (the 30 s table of results/random_actions.md) runs and reports a short case."""
    out = tmp_path / "random.md"
    random_actions.STUDY.run(["--seconds", "0.2", "--modes", "Hop", "--seeds", "0", "--out", str(out)])
    text = out.read_text()
    assert "| Hop | 0 | 0.2 |" in text and "| clean |" in text


def test_random_actions_study_applies_its_overrides(tmp_path) -> None:
    """``--set`` reaches the env (an out-of-range value is refused by the spec, named) and the table's header names
    it; a malformed item or an unknown mode is refused, named."""
    out = tmp_path / "random.md"
    random_actions.STUDY.run(["--seconds", "0.1", "--modes", "Hop", "--seeds", "0", "--out", str(out),
                              "--set", "timestep=0.00025", "frame_skip=80"])
    text = out.read_text()
    assert "with timestep=0.00025 frame_skip=80;" in text and "| Hop | 0 | 0.1 |" in text
    with pytest.raises(ValueError, match="young"):
        random_actions.random_actions(("Hop", 0), 0.02, {"young": -1.0})
    with pytest.raises(SystemExit, match="'timestep'"):
        random_actions.STUDY.run(["--seconds", "0.1", "--modes", "Hop", "--out", str(out), "--set", "timestep"])
    with pytest.raises(SystemExit, match="Hopp"):
        random_actions.STUDY.run(["--seconds", "0.1", "--modes", "Hopp", "--out", str(out)])


def test_a_segment_leaving_the_pipe_is_not_clean() -> None:
    """In the pipe the suite also watches the segment centres: a head whipped through the wall (as through the 10 mm
    plates the pipe had: 0.13-0.26 m out within 30 s of bang-bang) fails however shallow the contacts read; inside,
    the distance is measured (negative: the centres stay off the wall)."""
    env = BeamEnv("PipeClimb")
    out = play(env, 0.1, policy="random", seed=0)
    assert -env.mode.structure.pipe_radius < out.pipe_escape < 0.0
    out.assert_clean(penetration_limit=0.5 * env.mode.height)
    with pytest.raises(AssertionError, match="leaving the pipe"):
        dataclasses.replace(out, pipe_escape=0.6 * env.mode.height).assert_clean()
    assert play(BeamEnv("Hop"), 0.02, policy="random", seed=0).pipe_escape == -math.inf
