"""The batched MuJoCo Warp backend (beamloco.warp_vec) on Warp's CPU device: the same physics as the C backend, the
Gymnasium vector API (seeding, next-step autoreset, the time limit), and clear refusals.  Skipped without the warp
extra (``make warp``); the first model compiles MuJoCo Warp's kernels (about a minute, cached after)."""

from __future__ import annotations

import sys

import gymnasium
import numpy as np
import pytest

pytest.importorskip("mujoco_warp")
pytest.importorskip("torch")

import beamloco  # noqa: E402,F401  (registers the envs: make_vec below)
from beamloco import warp_vec  # noqa: E402
from beamloco.studies import warp_backend  # noqa: E402
from beamloco.envs.beam_env import BeamEnv  # noqa: E402
from beamloco.envs.gait import paper_gait  # noqa: E402
from beamloco.envs.modes import MODES  # noqa: E402

COM_TOLERANCE = 1e-3
"""Centre of mass (m) of every world against the C backend's after :data:`SECONDS` of the paper gait."""
SECONDS = 1.0
SUPPORTED = [n for n in MODES if warp_vec.unsupported(MODES[n]) is None]
"""The modes the backend runs (those with a between-step medium are refused once built; none is registered)."""


def _follow_the_c_backend(name: str, seconds: float = SECONDS, **overrides) -> np.ndarray:
    """Both backends from seeds 0 and 3 under the same paper-gait actions (``beamloco study warp --part parity``'s
    run): the same start, no world ended; the COM difference per world (m)."""
    r = warp_backend.parity(name, seconds, **overrides)
    assert r["start_difference"] <= 1e-5  # the same start, in float32
    assert not r["truncated"]
    return np.array(r["com_differences"])


def test_the_batched_paper_gait_is_the_c_backends() -> None:
    venv = warp_vec.WarpVecEnv("Crawl", num_envs=2, device="cpu")
    venv.reset(seed=0)
    env = BeamEnv("Crawl")
    obs = env.reset(seed=0)[0]
    gait = paper_gait(env)
    for _ in range(30):
        actions, c_action = venv.paper_gait_actions(), gait(obs)
        np.testing.assert_allclose(actions.numpy(), [c_action, c_action], atol=1e-6)
        venv.step(actions)
        obs = env.step(c_action)[0]


FAMILIES = ("Crawl", "SledTurnLength", "Slither", "Wheel", "RingWheel", "PillarClimb", "Swim")
"""One mode of each family, in the fast suite: body contact, a sled's second beam following the first, the Poisson
edge spheres (their heights per world on the device), the wheels, a ring's weld, a structure, the fluid."""


def test_granular_resistance_follows_the_c_backend() -> None:
    """SandSwim on ``medium="rft"``: the dampers' coefficients set per world on the device by the same RFT law."""
    assert (_follow_the_c_backend("SandSwim", medium="rft") < COM_TOLERANCE).all()


@pytest.mark.parametrize("name", ["Crawl", "Slither"])
def test_the_paper_gait_table_on_the_device_is_the_host_pattern(name: str) -> None:
    """Past the ramp and across the table's wrap: every world's row is the pattern at its own clock."""
    venv = warp_vec.WarpVecEnv(name, num_envs=6, device="cpu")
    venv.reset(seed=0)
    rows, ramp, period = venv._gait_table()
    assert rows.shape[0] == ramp + period and (ramp > 0) == (MODES[name].ramp_cycles > 0)
    clocks = np.array([0, 1, ramp + period - 1, ramp + period, ramp + 3 * period + 7, 40 * period + 3])
    venv._steps[:] = venv._torch.as_tensor(clocks)
    np.testing.assert_allclose(venv.paper_gait_actions().numpy(), venv._host_gait(clocks), rtol=0, atol=1e-6)


@pytest.mark.parametrize("name", FAMILIES)
def test_one_mode_of_each_family_follows_the_c_backend(name: str) -> None:
    assert (_follow_the_c_backend(name) < COM_TOLERANCE).all()


def test_every_world_has_its_own_poisson_edge_heights() -> None:
    """Two Slither worlds driven apart: each one's edge spheres sit where BeamEnv puts them for that world's shape."""
    venv = warp_vec.WarpVecEnv("Slither", num_envs=2, device="cpu")
    venv.reset(seed=0)
    a = np.zeros(venv.action_space.shape, dtype=np.float32)
    a[0], a[1] = 1.0, -1.0
    for _ in range(3):
        venv.step(a)
    venv._update_edges()
    z = venv._geom_pos_z().numpy()
    env = venv.template
    for i in range(2):
        env.data.qpos[:] = venv.qpos().numpy()[i]
        env.update_contact_geometry()
        for edges in (env.edge_left, env.edge_right):
            np.testing.assert_allclose(z[i, edges], env.model.geom_pos[edges, 2], atol=1e-7)
    assert not np.allclose(z[0, env.edge_left], z[1, env.edge_left], atol=1e-7)  # bent the other way


KNOWN_DIVERGENCE = {
    "HelixRoll": "MuJoCo Warp's first step from seed 0 (106 contacts, 318 elliptic-cone rows, Newton) gives a "
    "non-finite acceleration (BADQACC) where C MuJoCo's does not; seed 3 steps",
    "SledRollOver": "0.4 / 4.9 mm after 1 s of its quick roll (seeds 0 / 3), over the 1 mm tolerance (cause not "
    "measured)",
    "SlitherTurn": "MuJoCo Warp's first solve from seed 0 gives a non-finite qacc (the world is truncated) where C "
    "MuJoCo steps: its boxes rest on the floor at zero distance, and MuJoCo Warp's contact set there differs "
    "(72 box-floor contacts against C's 24); seed 3 follows within 0.04 mm",
    "WallClimb": "1.1 / 1.5 mm after 1 s, over the 1 mm tolerance (cause not measured)",
    "WireRoll": "2.5 / 3.2 mm after 1 s of rolling round the 10 mm wire, over the 1 mm tolerance (cause not "
    "measured)",
}
"""Modes whose batched run leaves the C trajectory (measured: docs/warp.md, ``beamloco study warp --part parity``);
strict, so that a fix shows."""


@pytest.mark.long
@pytest.mark.parametrize("name", [
    pytest.param(n, marks=[pytest.mark.xfail(strict=True, reason=KNOWN_DIVERGENCE[n])] if n in KNOWN_DIVERGENCE
                 else []) for n in SUPPORTED if n not in FAMILIES])
def test_every_supported_mode_follows_the_c_backend(name: str) -> None:
    assert (_follow_the_c_backend(name) < COM_TOLERANCE).all()


def test_make_vec_gives_the_batched_env_on_a_device_and_the_c_envs_without() -> None:
    envs = gymnasium.make_vec("beamloco/Crawl-v0", num_envs=2, vectorization_mode="vector_entry_point",
                              device="cpu")
    assert isinstance(envs, warp_vec.WarpVecEnv) and envs.num_envs == 2
    assert envs.max_episode_steps == gymnasium.spec("beamloco/Crawl-v0").max_episode_steps
    assert envs.observation_space.shape == (2, BeamEnv("Crawl").observation_space.shape[0])
    assert envs.versions["mujoco-warp"] == "4.1.0" or envs.versions["mujoco-warp"]
    plain = gymnasium.make_vec("beamloco/Crawl-v0", num_envs=2)  # no device: the C envs, as "sync" gives
    assert isinstance(plain, gymnasium.vector.SyncVectorEnv)
    sync = gymnasium.make_vec("beamloco/Crawl-v0", num_envs=2, vectorization_mode="sync")
    np.testing.assert_array_equal(plain.reset(seed=4)[0], sync.reset(seed=4)[0])


def test_seeding_worlds_like_the_c_backend_and_next_step_autoreset() -> None:
    venv = warp_vec.WarpVecEnv("Crawl", num_envs=3, device="cpu", max_episode_steps=2)
    first, _ = venv.reset(seed=7)
    assert first.dtype == venv._torch.float32  # as the space says
    again, _ = venv.reset(seed=7)
    np.testing.assert_array_equal(first.numpy(), again.numpy())
    for i in range(3):  # world i is BeamEnv reset with seed 7 + i (Gymnasium's vector convention)
        np.testing.assert_allclose(first.numpy()[i], BeamEnv("Crawl").reset(seed=7 + i)[0], atol=1e-5)
    zero = np.zeros(venv.action_space.shape, dtype=np.float32)
    _, _, _, truncated, _ = venv.step(zero)
    assert not truncated.any()
    _, _, _, truncated, _ = venv.step(zero)
    assert truncated.all()  # the time limit, every world
    obs, reward, terminated, truncated, _ = venv.step(np.ones(venv.action_space.shape, dtype=np.float32))
    assert not (truncated.any() or terminated.any()) and (reward.numpy() == 0).all()  # reset, action ignored
    assert (venv.sim_time().numpy() == 0).all()
    np.testing.assert_allclose(obs.numpy()[:, -2:], [[0.0, 1.0]] * 3, atol=1e-6)  # the gait phase restarts


def test_same_step_autoreset_returns_the_first_observation_and_keeps_the_last() -> None:
    venv = warp_vec.WarpVecEnv("Crawl", num_envs=2, device="cpu", max_episode_steps=2, autoreset_mode="SameStep")
    assert venv.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.SAME_STEP
    first, _ = venv.reset(seed=3)
    ones = np.ones(venv.action_space.shape, dtype=np.float32)
    obs, _, _, truncated, info = venv.step(ones)
    assert not truncated.any() and not info["_final_obs"].any()
    obs, reward, _, truncated, info = venv.step(ones)
    assert truncated.all() and info["_final_obs"].all()  # ended this step, and already reset
    assert (venv.sim_time().numpy() == 0).all()
    for i in range(2):  # world i's second start: BeamEnv reset with seed 3 + i, then reset again
        env = BeamEnv("Crawl")
        env.reset(seed=3 + i)
        np.testing.assert_allclose(obs.numpy()[i], env.reset()[0], atol=1e-5)
    assert not np.allclose(info["final_obs"].numpy(), first.numpy(), atol=1e-3)  # where the episode ended
    assert (reward.numpy() != 0).all()  # the last step's reward, not a reset's 0
    obs, reward, _, truncated, _ = venv.step(ones)
    assert not truncated.any() and (reward.numpy() != 0).all()  # the action of the next step is not ignored
    with pytest.raises(ValueError, match="autoreset_mode"):
        warp_vec.WarpVecEnv("Crawl", num_envs=1, device="cpu", autoreset_mode="Disabled")


def test_numpy_on_request_gives_the_same_values_on_the_host() -> None:
    host = gymnasium.make_vec("beamloco/Crawl-v0", num_envs=2, vectorization_mode="vector_entry_point",
                              device="cpu", numpy=True)
    dev = warp_vec.WarpVecEnv("Crawl", num_envs=2, device="cpu")
    (a, _), (b, _) = host.reset(seed=1), dev.reset(seed=1)
    assert isinstance(a, np.ndarray) and a.dtype == np.float32 and host.observation_space.contains(a)
    np.testing.assert_array_equal(a, b.numpy())
    actions = np.full(host.action_space.shape, 0.5, dtype=np.float32)
    out_host, out_dev = host.step(actions), dev.step(actions)
    for x, y in zip(out_host[:4], out_dev[:4]):
        assert isinstance(x, np.ndarray)
        np.testing.assert_array_equal(x, y.numpy())
    assert out_host[3].dtype == bool and isinstance(out_host[4]["reward_forward"], np.ndarray)
    with pytest.raises(ValueError, match="numpy='yes'"):
        warp_vec.WarpVecEnv("Crawl", num_envs=1, device="cpu", numpy="yes")


def test_unsupported_modes_and_bad_input_are_refused_by_name() -> None:
    for name, over, feature in (("SandSwim", {}, "DEM sand bed"), ("SlitherRough", {}, "height field"),
                                ("Swim", {"immersion": "surface", "fluid_shape": "slice", "density": 499.0},
                                 "geom_fluid")):
        with pytest.raises(NotImplementedError, match=feature):
            warp_vec.WarpVecEnv(name, num_envs=1, device="cpu", **over)
    with pytest.raises(ValueError, match="device='tpu'"):
        warp_vec.WarpVecEnv("Crawl", num_envs=1, device="tpu")
    with pytest.raises(ValueError, match="num_envs=0"):
        warp_vec.WarpVecEnv("Crawl", num_envs=0, device="cpu")
    venv = warp_vec.WarpVecEnv("Crawl", num_envs=2, device="cpu")
    venv.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        venv.step(np.zeros((3, venv.single_action_space.shape[0]), dtype=np.float32))
    bad = np.zeros(venv.action_space.shape, dtype=np.float32)
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"non-finite.*\[1, 2\]"):
        venv.step(bad)
    with pytest.raises(ValueError, match="seeds for 2 worlds"):
        venv.reset(seed=[1, 2, 3])


def test_overflowing_buffers_raise_and_a_bad_acceleration_truncates_its_world() -> None:
    """MuJoCo Warp's overflow bits, set here by hand (a real overflow needs a crowded scene): a dropped-contact
    buffer stops the env with the fix; a non-finite acceleration (BADQACC) truncates only its world."""
    import mujoco_warp

    with pytest.raises(ValueError, match="nconmax"):  # too small for the start: MuJoCo Warp refuses up front
        warp_vec.WarpVecEnv("Crawl", num_envs=1, device="cpu", nconmax=1)
    venv = warp_vec.WarpVecEnv("Crawl", num_envs=2, device="cpu")
    venv.reset(seed=0)
    flags = venv._wp.to_torch(venv.dw.overflow)
    flags[0] = int(mujoco_warp.OverflowType.BADQACC)
    _, _, _, truncated, info = venv.step(venv.paper_gait_actions())
    assert truncated.tolist() == [True, False] and info["physics_warning"].tolist() == [True, False]
    flags[1] = int(mujoco_warp.OverflowType.NARROWPHASE)
    with pytest.raises(RuntimeError, match="NARROWPHASE.*larger nconmax"):
        venv.step(venv.paper_gait_actions())


def test_without_the_extra_the_error_names_it(monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "mujoco_warp", None)
    with pytest.raises(ImportError, match=r"beamloco\[warp\]"):
        warp_vec.WarpVecEnv("Crawl", num_envs=1, device="cpu")
