"""Every registered id's paper-gait rollout, against the record in ``tests/data/rollouts.npz`` (``tests/rollouts.py``).

Under the MuJoCo release that recorded it (the lock's: ``requirements/pins.txt``), bit for bit: any change of any
mode's behaviour fails here, so a refactoring that claims none is checked after every commit.  Under another
release the same rollouts are compared at :data:`OTHER_VERSION_QPOS_ATOL` (what the newest MuJoCo changes is
published in docs/mujoco-versions.md).  Bit for bit also needs the processor of the record (``rollouts.machine``):
MuJoCo and NumPy choose SIMD kernels at run time, whose sums round differently, so on another processor the lock's
release is held to :data:`OTHER_MACHINE_ATOL`.  The test never skips.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

import rollouts
from beamloco import versions
from beamloco.envs.modes import MODES

GOLDEN = np.load(rollouts.PATH)
RECORDED_WITH = str(GOLDEN["mujoco_version"])
RECORDED_ON = str(GOLDEN["machine"])
OTHER_MACHINE_ATOL = 1e-6
"""Largest change of any recorded value (observation, reward, final qpos and qvel) accepted under the record's
MuJoCo release on another processor: rounding that 40 control steps grow.  Between two x86-64 machines this project ran on, one mode of the 26
differed, PipeClimb, by 1e-10 in its observation; a change of behaviour moves these by far more."""
OTHER_VERSION_QPOS_ATOL = 0.02
"""Largest change of any final joint coordinate (m or rad) after the short rollout accepted under another MuJoCo
release.  Rounding differences grow to 1e-8..1e-6 in 40 control steps; a contact decided differently (PillarClimb's
coil on the pillar under MuJoCo 4.2.0's reworked convex collision) moves it by millimetres; more than 2 cm or
0.02 rad is a change of behaviour, not of rounding."""


def test_the_record_is_the_locks_mujoco_and_covers_every_id() -> None:
    assert RECORDED_WITH == versions.lock_pins(versions.LOCK)["mujoco"], (
        f"tests/data/rollouts.npz was recorded with MuJoCo {RECORDED_WITH}, the lock pins another: record it "
        "again under the lock (python tests/rollouts.py)"
    )
    assert {k.split("/")[0] for k in GOLDEN.files if "/" in k} == set(MODES)


@pytest.mark.parametrize("name", list(MODES))
def test_paper_gait_rollout_is_unchanged(name: str) -> None:
    now = rollouts.record(name)
    if mujoco.__version__ == RECORDED_WITH and rollouts.machine() != RECORDED_ON:
        for key, value in now.items():
            diff = float(np.max(np.abs(value - GOLDEN[f"{name}/{key}"])))
            assert diff <= OTHER_MACHINE_ATOL, (
                f"{name}: {key} is {diff:.3g} from the record made on {RECORDED_ON} (this processor: "
                f"{rollouts.machine()}; tolerance {OTHER_MACHINE_ATOL}): behaviour changed"
            )
    elif mujoco.__version__ == RECORDED_WITH:
        for key, value in now.items():
            assert np.array_equal(value, GOLDEN[f"{name}/{key}"]), (
                f"{name}: {key} differs from the record (max |diff| "
                f"{np.max(np.abs(value - GOLDEN[f'{name}/{key}'])):.3g}); behaviour changed"
            )
    else:
        diff = float(np.max(np.abs(now["qpos"] - GOLDEN[f"{name}/qpos"])))
        assert diff <= OTHER_VERSION_QPOS_ATOL, (
            f"{name} under MuJoCo {mujoco.__version__}: final qpos {diff:.3g} from the record of MuJoCo "
            f"{RECORDED_WITH} (tolerance {OTHER_VERSION_QPOS_ATOL})"
        )
