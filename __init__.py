"""beamloco: one soft elastic beam, driven by simple strain patterns, in MuJoCo Gymnasium environments.

``import beamloco`` registers every mode of :data:`MODES` with Gymnasium as ``beamloco/<Name>-v0``.
"""

import os



def _default_gl_backend() -> str:
    """EGL if libEGL loads (Mesa's llvmpipe on CPU machines), else OSMesa with a warning, else rendering disabled.

    Must run before ``mujoco`` is imported: with ``MUJOCO_GL=egl`` and no libEGL, ``import mujoco`` itself fails.
    """
    import ctypes
    import ctypes.util
    import warnings

    def loads(name: str) -> bool:
        path = ctypes.util.find_library(name)
        try:
            return path is not None and ctypes.CDLL(path) is not None
        except OSError:
            return False

    if loads("EGL"):
        return "egl"
    if loads("OSMesa"):
        warnings.warn(
            "beamloco: libEGL not found, off-screen rendering falls back to OSMesa (MUJOCO_GL=osmesa); "
            "install libegl1 libegl-mesa0 libgl1-mesa-dri for EGL",
            stacklevel=3,
        )
        return "osmesa"
    return "disable"  # mujoco still imports; rendering then raises an error naming the packages


# Off-screen rendering backend, unless the user chose one.
if "MUJOCO_GL" not in os.environ:
    os.environ["MUJOCO_GL"] = _default_gl_backend()

from beamloco.envs.modes import MODES, ModeSpec, make_spec
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.registration import register_all

register_all()

__all__ = ["MODES", "ModeSpec", "BeamEnv", "make_spec", "paper_gait"]
__version__ = "0.1.0"
