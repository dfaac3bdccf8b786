"""Golden paper-gait rollouts of every registered id: the record that pins every mode's behaviour to the digit.

``record(name)`` plays the mode's paper gait for :data:`STEPS` control steps (:data:`STEPS_DEM` in the DEM sand bed,
on the registry tests' 3 cm bed) from ``reset(seed=SEED)`` through ``gymnasium.make`` and returns the observations,
rewards and the final ``qpos`` / ``qvel``.  ``tests/test_rollouts.py`` replays them after every change: bit for bit
under the MuJoCo version that recorded them (the lock's), elsewhere the final ``qpos`` within
``OTHER_VERSION_QPOS_ATOL`` of ``tests/test_rollouts.py``; on another processor (:func:`machine`) under the same
release, within ``OTHER_MACHINE_ATOL`` (rounding, not behaviour).

Write the file anew (only when a change of behaviour is intended, and say so in the commit)::

    python tests/rollouts.py            # -> tests/data/rollouts.npz
    python tests/rollouts.py --add NAME  # a new id added, the others' entries kept
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np

PATH = pathlib.Path(__file__).resolve().parent / "data" / "rollouts.npz"
STEPS = 40
"""Control steps of each mode's rollout."""
STEPS_DEM = 5
"""Control steps in the DEM sand bed (~0.25x real time on the 3 cm test bed)."""
SEED = 0
DEM_OVERRIDES = {"grain_radius": 0.03, "bed_below": 0.07, "bed_width": 0.7}
"""The registry tests' 3 cm SandSwim bed (``tests/conftest.py`` REGISTRY_TEST_OVERRIDES)."""


def overrides(name: str) -> dict:
    return DEM_OVERRIDES if name == "SandSwim" else {}


def record(name: str) -> dict[str, np.ndarray]:
    import gymnasium

    import beamloco
    from beamloco.envs.modes import MODES

    spec = MODES[name]
    env = gymnasium.make(spec.env_id, **overrides(name))
    policy = beamloco.paper_gait(env)
    obs, _ = env.reset(seed=SEED)
    steps = STEPS_DEM if spec.medium == "sand" else STEPS
    observations, rewards = [obs], []
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(policy(obs))
        observations.append(obs)
        rewards.append(reward)
        assert not (terminated or truncated), f"{name}: the paper gait ended its rollout early"
    data = env.unwrapped.data
    out = {
        "obs": np.asarray(observations, dtype=np.float64),
        "reward": np.asarray(rewards, dtype=np.float64),
        "qpos": data.qpos.copy(),
        "qvel": data.qvel.copy(),
    }
    env.close()
    return out


def machine() -> str:
    """The processor a record was made on: architecture, model name and the SIMD extensions that MuJoCo's and
    NumPy's kernels pick at run time (their sums round differently on AVX-512, AVX2 or SSE paths)."""
    import platform

    model, flags = platform.processor() or "unknown", set()
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() == "model name":
                model = value.strip()
            elif key.strip() == "flags":
                flags = set(value.split())
    except OSError:  # not Linux
        pass
    simd = [f for f in ("avx512f", "avx2", "fma", "avx", "sse4_2", "neon", "asimd") if f in flags]
    return f"{platform.machine()} {model} [{' '.join(simd)}]"


def record_all(names=None) -> dict[str, np.ndarray]:
    import mujoco

    from beamloco.envs.modes import MODES

    flat: dict[str, np.ndarray] = {"mujoco_version": np.array(mujoco.__version__), "machine": np.array(machine())}
    for name in names or MODES:
        for key, value in record(name).items():
            flat[f"{name}/{key}"] = value
        print(f"recorded {name}", flush=True)
    return flat


def add_to_record(names) -> dict[str, np.ndarray]:
    """The record with ``names`` recorded (anew, or added: a new id), every other id's entries kept as they are; only
    on the release and processor that made the record, which its kept entries stand for."""
    import mujoco

    kept = dict(np.load(PATH))
    here = (mujoco.__version__, machine())
    made = (str(kept["mujoco_version"]), str(kept["machine"]))
    if here != made:
        raise SystemExit(f"the record was made under MuJoCo {made[0]} on {made[1]}, this is {here[0]} on {here[1]}: "
                         "record every id anew (python tests/rollouts.py)")
    for name in names:
        for key in [k for k in kept if k.startswith(f"{name}/")]:
            del kept[key]
    new = record_all(names)
    return {**kept, **{k: v for k, v in new.items() if "/" in k}}


if __name__ == "__main__":
    # python tests/rollouts.py [NAME ...]: every id (or the named ones alone) anew;
    # python tests/rollouts.py --add NAME ...: the named ids recorded into the existing record, the others kept
    args = sys.argv[1:]
    PATH.parent.mkdir(exist_ok=True)
    flat = add_to_record(args[1:]) if args[:1] == ["--add"] else record_all(args or None)
    np.savez_compressed(PATH, **flat)
    print(f"wrote {PATH}")
