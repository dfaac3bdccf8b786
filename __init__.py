"""beamloco: one soft elastic beam, driven by simple strain patterns, in MuJoCo Gymnasium environments.

``import beamloco`` registers every mode of :data:`MODES` with Gymnasium as ``beamloco/<Name>-v0``.
"""

import os

# Off-screen rendering through EGL (Mesa's llvmpipe on CPU machines) unless the user chose a backend.
os.environ.setdefault("MUJOCO_GL", "egl")

from beamloco.envs.modes import MODES, ModeSpec, make_spec
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.registration import register_all

register_all()

__all__ = ["MODES", "ModeSpec", "BeamEnv", "make_spec", "paper_gait"]
__version__ = "0.1.0"
